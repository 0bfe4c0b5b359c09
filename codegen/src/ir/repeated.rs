//! Repeated operands of n-ary instructions, merged.
//!
//! Every n-ary instruction between two passes names each operand once (the verifier checks
//! it): `Prod{c, [(b, j), …, (b, k)]}` is written `Prod{c, [(b, j + k), …]}` and
//! `Sum{c₀, [(t, a), …, (t, b)]}` is written `Sum{c₀, [(t, a + b), …]}`. The passes rely
//! on it: [`super::factor`] divides a base out of a term by its exponent there, and
//! [`super::partial_sums`] treats operands as a set, so a repeated base would be divided
//! out twice (or dropped) and the value silently change. A pass that assembles an
//! instruction from parts (`partial_sums` joins the reused sums and products with the
//! operands left over, and a part can be one of them) merges them here.

use super::{F64, Val};

/// Does `items` name some operand twice? (Quadratic for the short lists of most
/// instructions, sorted otherwise.)
pub(crate) fn has_repeats<T>(items: &[(Val, T)]) -> bool {
    if items.len() <= 16 {
        return items
            .iter()
            .enumerate()
            .any(|(i, a)| items[..i].iter().any(|b| b.0 == a.0));
    }
    let mut vals: Vec<Val> = items.iter().map(|x| x.0).collect();
    vals.sort_unstable();
    vals.windows(2).any(|w| w[0] == w[1])
}

/// Merge repeated operands with `add`, keeping the first occurrence's place, and drop the
/// entries `zero` says vanish. No allocation when nothing repeats.
fn merge<T: Copy>(items: &mut Vec<(Val, T)>, add: impl Fn(T, T) -> T, zero: impl Fn(T) -> bool) {
    if !has_repeats(items) {
        return;
    }
    let mut out: Vec<(Val, T)> = Vec::with_capacity(items.len());
    for &(v, k) in items.iter() {
        match out.iter_mut().find(|x| x.0 == v) {
            Some(x) => x.1 = add(x.1, k),
            None => out.push((v, k)),
        }
    }
    out.retain(|x| !zero(x.1));
    *items = out;
}

/// `b^j · b^k = b^(j+k)`; a base whose exponents cancel is dropped.
pub(crate) fn merge_factors(factors: &mut Vec<(Val, i32)>) {
    merge(factors, |a, b| a + b, |k| k == 0);
}

/// `a·t + b·t = (a + b)·t`; a term whose coefficients cancel is dropped.
pub(crate) fn merge_terms(terms: &mut Vec<(Val, F64)>) {
    merge(terms, |a, b| F64(a.0 + b.0), |c| c.0 == 0.0);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Repeats are merged in place of their first occurrence, cancelled ones dropped, and a
    /// list without repeats is left as it is (long lists take the sorted route).
    #[test]
    fn repeats_merge_and_cancel() {
        let mut f = vec![(11, 1), (0, 1), (11, 1), (3, 2), (3, -2)];
        merge_factors(&mut f);
        assert_eq!(f, vec![(11, 2), (0, 1)]);
        let mut t = vec![(4, F64(1.0)), (2, F64(0.5)), (4, F64(2.0))];
        merge_terms(&mut t);
        assert_eq!(t, vec![(4, F64(3.0)), (2, F64(0.5))]);
        let long: Vec<(Val, i32)> = (0..40).map(|i| (i, 1)).collect();
        assert!(!has_repeats(&long));
        let mut with = long.clone();
        with.push((17, 2));
        assert!(has_repeats(&with));
        merge_factors(&mut with);
        assert_eq!(with.len(), 40);
        assert_eq!(with[17], (17, 3));
    }
}
