//! The non-smooth functions in `f64`, as the generated code computes them: this file is the
//! one implementation. [`super::Func::eval`] (hence the interpreter and the reference
//! evaluator) calls these functions, and the emitter copies the very same items from
//! [`SOURCE`] into a generated module that uses them, so both agree bit for bit. Only
//! `core` operations, branch-free: `sign` is `signum` (±1 at ±0, NaN at NaN) times `[x ≠ 0]`,
//! `heaviside` is `(1 + sign x)/2` exactly, and `nan_min`/`nan_max` are a comparison and a
//! select (LLVM emits no jump) that, unlike `f64::min`, keep a NaN argument.

/// This file's source text (the emitter extracts the helpers from it).
pub(crate) const SOURCE: &str = include_str!("nonsmooth_f64.rs");

/// `sign x` (SymPy's `sign`), branch-free: `x.signum()` is ±1 at ±0 and
/// NaN at NaN, the factor `[x ≠ 0]` makes `sign(±0) = ±0` as SymPy's `sign(0) = 0` and keeps
/// NaN (`NaN ≠ 0`).
pub(crate) fn sign(x: f64) -> f64 {
    x.signum() * f64::from(x != 0.0)
}

/// `H(x) = (1 + sign x) / 2`: 0, ½, 1 exactly, and NaN at NaN.
pub(crate) fn heaviside(x: f64) -> f64 {
    0.5 * sign(x) + 0.5
}

/// `min(a, b)` that propagates NaN (`f64::min` would drop it): a comparison and a select.
pub(crate) fn nan_min(a: f64, b: f64) -> f64 {
    if a < b || a.is_nan() { a } else { b }
}

/// `max(a, b)` that propagates NaN.
pub(crate) fn nan_max(a: f64, b: f64) -> f64 {
    if a > b || a.is_nan() { a } else { b }
}
