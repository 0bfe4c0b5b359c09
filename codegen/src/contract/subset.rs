//! Subsets of the generated-code contract: a user who needs only some functions asks for
//! them by name (`pydy-gen … --functions rhs,forcing_full -o DIR`, [`crate::Build::functions`]).
//!
//! Everything here reads the contract table ([`FnKind::ALL`], [`FnKind::name`],
//! [`FnKind::rates_from`]), so a function added to the table can be asked for at once.
//! A function that calls another in the generated code brings it along: `outputs` calls
//! `outputs_at` and `rhs`; `rhs` by a numeric solve calls the matrices it solves with, and a
//! function that embeds another's block calls that one. The compiler closes the list over
//! these ([`crate::compile::compile_subset`]: which calls a model's code makes depends on the
//! model, e.g. [`crate::contract::RhsSolve`]), and the emitter writes exactly the closed
//! list, whose first part, the functions asked for, the generated docs name.

use crate::contract::FnKind;
use crate::error::CodegenError;

/// The contract function named `name` (its name in generated code).
pub(crate) fn kind_named(name: &str) -> Option<FnKind> {
    FnKind::ALL.into_iter().find(|k| k.name() == name)
}

/// Every function of the contract, comma-separated, for error messages.
pub(crate) fn all_names() -> String {
    FnKind::ALL.map(FnKind::name).join(", ")
}

/// Parse a comma-separated list of contract function names (spaces around names allowed,
/// repeats ignored) into kinds in contract order. An unknown name is one error naming it
/// and listing the valid ones; an empty list or entry is refused.
pub fn parse_functions(list: &str) -> Result<Vec<FnKind>, CodegenError> {
    let names: Vec<&str> = list.split(',').map(str::trim).collect();
    functions_named(&names)
}

/// [`parse_functions`] for names already split.
pub(crate) fn functions_named<S: AsRef<str>>(names: &[S]) -> Result<Vec<FnKind>, CodegenError> {
    if names.is_empty() || names.iter().all(|n| n.as_ref().trim().is_empty()) {
        return Err(CodegenError::Subset(format!(
            "the function list is empty; name one or more of: {}",
            all_names()
        )));
    }
    let mut kinds = Vec::with_capacity(names.len());
    for n in names {
        let n = n.as_ref().trim();
        if n.is_empty() {
            return Err(CodegenError::Subset(
                "the function list has an empty entry (two commas in a row, or a trailing comma)"
                    .into(),
            ));
        }
        let kind = kind_named(n).ok_or_else(|| CodegenError::UnknownFunction {
            name: n.to_string(),
            valid: all_names(),
        })?;
        kinds.push(kind);
    }
    kinds.sort_unstable();
    kinds.dedup();
    Ok(kinds)
}

/// The functions that `kind`'s generated code calls whatever the model (the
/// model-dependent calls, the `rhs` solve's and embedded blocks', the compiler adds):
/// a function evaluated at the rate `rhs` gives ([`FnKind::rates_from`]) calls that
/// function and `rhs`.
pub(crate) fn calls(kind: FnKind) -> Vec<FnKind> {
    match kind.rates_from() {
        Some(inner) => vec![inner, FnKind::Rhs],
        None => Vec::new(),
    }
}

/// The doc sentence of a subset crate or module: the functions asked for, and those
/// included because they call them (`closed` is the closed list, in contract order).
pub(crate) fn describe(asked: &[FnKind], closed: &[FnKind]) -> String {
    let quote = |ks: &mut dyn Iterator<Item = &FnKind>| {
        ks.map(|k| format!("`{}`", k.name()))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut s = format!(
        "A subset of the contract (`--functions {}`): {}",
        asked.iter().map(|k| k.name()).collect::<Vec<_>>().join(","),
        quote(&mut asked.iter())
    );
    let extra: Vec<&FnKind> = closed.iter().filter(|k| !asked.contains(k)).collect();
    if !extra.is_empty() {
        s.push_str(&format!(
            ", with {} that they call",
            quote(&mut extra.into_iter())
        ));
    }
    s.push_str("; the other functions of the contract are not generated.");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Names parse to kinds in contract order, repeats and spaces ignored.
    #[test]
    fn parses_names() {
        assert_eq!(
            parse_functions(" rhs ,mass_matrix,rhs").unwrap(),
            vec![FnKind::MassMatrix, FnKind::Rhs]
        );
        for k in FnKind::ALL {
            assert_eq!(parse_functions(k.name()).unwrap(), vec![k]);
        }
    }

    /// An unknown name is named in one line that lists every valid one; empty lists and
    /// entries are refused.
    #[test]
    fn refuses_bad_lists() {
        let e = parse_functions("rhs,rhs_jacobean_x")
            .unwrap_err()
            .to_string();
        assert!(e.contains("`rhs_jacobean_x`"), "{e}");
        for k in FnKind::ALL {
            assert!(e.contains(k.name()), "{e}");
        }
        assert!(!e.contains('\n'));
        assert!(parse_functions("").is_err());
        assert!(parse_functions("rhs,,forcing").is_err());
        assert!(parse_functions("rhs,").is_err());
    }
}
