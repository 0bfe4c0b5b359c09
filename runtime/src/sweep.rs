//! Parameter sweeps of a linearization: eigenvalues against one parameter, the ranges where
//! the motion is asymptotically stable, and their ends refined by root finding (Meijaard
//! et al. 2007, Fig. 3 and Table 2, for the bicycle's forward speed).
//!
//! Ignorable coordinates and speeds (a bicycle's position, heading and wheel angles) give
//! eigenvalues that are zero at every parameter value; they are neutral, not unstable. The
//! sweep counts them as the smallest number `k` of eigenvalues with `|λ| ≤ zero_tol` seen at
//! any value, and at every value leaves out the `k` eigenvalues of smallest modulus. The
//! **growth rate** is the largest real part of the others, and the motion is stable where
//! it is negative. A stable range's ends lie between two samples of opposite sign; bisection
//! on the growth rate narrows each to `tol`.

use nalgebra::Complex;

/// Eigenvalues at one parameter value.
pub type Spectrum = Vec<Complex<f64>>;

/// How many eigenvalues are structurally zero: the fewest with `|λ| ≤ zero_tol` at any value.
pub fn structural_zeros(spectra: &[Spectrum], zero_tol: f64) -> usize {
    spectra
        .iter()
        .map(|s| s.iter().filter(|z| z.norm() <= zero_tol).count())
        .min()
        .unwrap_or(0)
}

/// The largest real part after leaving out the `zeros` eigenvalues of smallest modulus;
/// `−∞` if none is left.
pub fn growth_rate(spectrum: &[Complex<f64>], zeros: usize) -> f64 {
    let mut by_modulus: Vec<&Complex<f64>> = spectrum.iter().collect();
    by_modulus.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
    by_modulus[zeros.min(by_modulus.len())..]
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The maximal runs of consecutive sample indices where the growth rate is negative, as
/// `(first, last)` index pairs.
pub fn stable_runs(rates: &[f64]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, &g) in rates.iter().enumerate() {
        match (g < 0.0, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                out.push((s, i - 1));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((s, rates.len() - 1));
    }
    out
}

/// A zero of the growth rate between `a` and `b` (where it has opposite signs, or is
/// negative at one end and not at the other), by bisection to `|b − a| ≤ tol`.
pub fn refine<E>(
    mut rate: impl FnMut(f64) -> Result<f64, E>,
    mut a: f64,
    mut b: f64,
    tol: f64,
) -> Result<f64, E> {
    let mut ga = rate(a)? < 0.0;
    for _ in 0..200 {
        if (b - a).abs() <= tol {
            break;
        }
        let m = 0.5 * (a + b);
        let gm = rate(m)? < 0.0;
        if gm == ga {
            a = m;
            ga = gm;
        } else {
            b = m;
        }
    }
    Ok(0.5 * (a + b))
}

/// The stable ranges `[from, to]` of a sweep over `values`, their inner ends refined with
/// `rate` (the growth rate as a function of the parameter) to `tol`; an end at the first
/// or last sample stays there.
pub fn stable_ranges<E>(
    values: &[f64],
    rates: &[f64],
    mut rate: impl FnMut(f64) -> Result<f64, E>,
    tol: f64,
) -> Result<Vec<(f64, f64)>, E> {
    let mut out = Vec::new();
    for (s, e) in stable_runs(rates) {
        let from = if s == 0 {
            values[0]
        } else {
            refine(&mut rate, values[s - 1], values[s], tol)?
        };
        let to = if e + 1 == values.len() {
            values[e]
        } else {
            refine(&mut rate, values[e], values[e + 1], tol)?
        };
        out.push((from, to));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// λ(v) = {2 − v, v − 5 ± i, 0}: the growth rate max(2 − v, v − 5) is negative for
    /// 2 < v < 5, with one structural zero; a coarse grid (step 0.7) brackets both ends,
    /// which bisection finds to its tolerance.
    #[test]
    fn ranges_and_ends() {
        let spec = |v: f64| -> Spectrum {
            vec![
                Complex::new(2.0 - v, 0.0),
                Complex::new(0.0, 0.0),
                Complex::new(v - 5.0, 1.0),
                Complex::new(v - 5.0, -1.0),
            ]
        };
        let values: Vec<f64> = (0..=10).map(|i| i as f64 * 0.7).collect();
        let spectra: Vec<Spectrum> = values.iter().map(|&v| spec(v)).collect();
        let k = structural_zeros(&spectra, 1e-8);
        assert_eq!(k, 1);
        let rates: Vec<f64> = spectra.iter().map(|s| growth_rate(s, k)).collect();
        let rate = |v: f64| Ok::<f64, ()>(growth_rate(&spec(v), k));
        let r = stable_ranges(&values, &rates, rate, 1e-12).unwrap();
        assert_eq!(r.len(), 1, "{r:?}");
        assert!((r[0].0 - 2.0).abs() < 1e-11, "{r:?}");
        assert!((r[0].1 - 5.0).abs() < 1e-11, "{r:?}");
    }

    #[test]
    fn runs_cover_the_ends() {
        assert_eq!(stable_runs(&[-1.0, -1.0, 1.0, -1.0]), vec![(0, 1), (3, 3)]);
        assert!(stable_runs(&[1.0, 0.0]).is_empty());
    }
}
