//! Each pass on small programs written in the IR text form ([`super::text`]).
//!
//! Every test states a program, runs one pass, and compares the result with the program
//! the pass's documented rule gives, written out by hand; then it checks that the verifier
//! accepts the result and that the interpreter computes the same outputs before and after
//! at a few inputs (bit for bit where the rule is exact in IEEE arithmetic, to rounding
//! where the doc says it reassociates).

use super::text::parse;
use super::verify::{Stage, verify};
use super::{Args, Pass, Program, interpret};

/// The inputs the interpreter checks at: varied signs and magnitudes, no special values.
const POINTS: [[f64; 3]; 3] = [[0.3, -1.7, 2.25], [-0.9, 0.4, 1.5], [1.1, 2.0, -0.35]];

fn run_at(p: &Program, x: &[f64; 3]) -> Vec<Vec<f64>> {
    let args = Args {
        q: x,
        u: x,
        p: x,
        t: x[0],
        ..Args::default()
    };
    interpret(p, &args)
}

/// Run `pass` on `input`; the result must print as `expected`, verify in `stage`, and
/// compute what `input` computes (`exact`: bit for bit; otherwise to 1e-14 relative, the
/// rounding of a few reassociated operations on values of order one).
pub(super) fn check(pass: Pass, input: &str, expected: &str, stage: Stage, exact: bool) {
    let before = parse(input).expect("input parses");
    verify(&before, Stage::Nary).expect("input verifies");
    let after = pass(&before);
    assert_eq!(after.to_string(), expected, "pass result");
    verify(&after, stage).expect("result verifies");
    for x in &POINTS {
        let (a, b) = (run_at(&before, x), run_at(&after, x));
        for (ra, rb) in a.iter().flatten().zip(b.iter().flatten()) {
            if exact {
                assert_eq!(ra.to_bits(), rb.to_bits(), "at {x:?}: {ra} vs {rb}");
            } else {
                assert!(
                    (ra - rb).abs() <= 1e-14 * ra.abs().max(1.0),
                    "at {x:?}: {ra} vs {rb}"
                );
            }
        }
    }
}

/// `dce` drops what no output reads and renumbers in order.
#[test]
fn dce_removes_dead_values() {
    check(
        super::dce::run,
        "%0 = input q0\n%1 = input q1\n%2 = sin %1\n%3 = cos %0\nout m 1x1: %3\n",
        "%0 = input q0\n%1 = cos %0\nout m 1x1: %1\n",
        Stage::Nary,
        true,
    );
}

/// `partial_sums` rewrites a sum containing another sum's terms to reuse it: the suffix
/// sums `m1 + m2` and `m0 + m1 + m2` become an incremental chain.
#[test]
fn partial_sums_reuse_contained_sums() {
    check(
        super::partial_sums::run,
        "%0 = input p0\n%1 = input p1\n%2 = input p2\n%3 = sum 0.0 1.0*%1 1.0*%2\n\
         %4 = sum 0.0 1.0*%0 1.0*%1 1.0*%2\nout m 1x2: %3 %4\n",
        "%0 = input p0\n%1 = input p1\n%2 = input p2\n%3 = sum 0.0 1.0*%1 1.0*%2\n\
         %4 = sum 0.0 1.0*%3 1.0*%0\nout m 1x2: %3 %4\n",
        Stage::Nary,
        false,
    );
}

/// `factor` pulls the base shared by most terms out of a sum:
/// `a·b + a·c` = `a·(b + c)` (the old products stay until `dce`).
#[test]
fn factor_pulls_out_common_bases() {
    check(
        super::factor::run,
        "%0 = input q0\n%1 = input q1\n%2 = input q2\n%3 = prod 1.0 %0^1 %1^1\n\
         %4 = prod 1.0 %0^1 %2^1\n%5 = sum 0.0 1.0*%3 1.0*%4\nout m 1x1: %5\n",
        "%0 = input q0\n%1 = input q1\n%2 = input q2\n%3 = prod 1.0 %0^1 %1^1\n\
         %4 = prod 1.0 %0^1 %2^1\n%5 = sum 0.0 1.0*%1 1.0*%2\n%6 = prod 1.0 %0^1 %5^1\n\
         out m 1x1: %6\n",
        Stage::Nary,
        false,
    );
}

/// `factor` replaces `c·sin²a + c·cos²a` by `c` (the old values stay until `dce`).
#[test]
fn factor_uses_the_pythagorean_identity() {
    check(
        super::factor::run,
        "%0 = input q0\n%1 = sin %0\n%2 = cos %0\n%3 = prod 1.0 %1^2\n%4 = prod 1.0 %2^2\n\
         %5 = sum 0.0 3.0*%3 3.0*%4\nout m 1x1: %5\n",
        "%0 = input q0\n%1 = sin %0\n%2 = cos %0\n%3 = prod 1.0 %1^2\n%4 = prod 1.0 %2^2\n\
         %5 = const 3.0\nout m 1x1: %5\n",
        Stage::Nary,
        false,
    );
}

/// `linearize` writes n-ary sums and products as binary chains, naive on purpose:
/// `2·q0 + (−1)·q1 + 1.5` and `3 · (q0² / q1)`.
#[test]
fn linearize_makes_binary_chains() {
    check(
        super::binarize::run,
        "%0 = input q0\n%1 = input q1\n%2 = sum 1.5 2.0*%0 -1.0*%1\n\
         %3 = prod 3.0 %0^2 %1^-1\nout m 1x2: %2 %3\n",
        "%0 = input q0\n%1 = input q1\n%2 = const 2.0\n%3 = mul %2 %0\n%4 = const -1.0\n\
         %5 = mul %4 %1\n%6 = add %3 %5\n%7 = const 1.5\n%8 = add %6 %7\n%9 = powi %0 2\n\
         %10 = const 3.0\n%11 = div %9 %1\n%12 = mul %10 %11\nout m 1x2: %8 %12\n",
        Stage::Binary,
        // The interpreter multiplies an n-ary product in its own order.
        false,
    );
}

/// `fold` evaluates constant operations and applies `1·x = x`, `x + 0 = x`, `(−1)·x = −x`.
#[test]
fn fold_evaluates_constants_and_identities() {
    check(
        super::fold::run,
        "%0 = input q0\n%1 = const 1.0\n%2 = const 0.0\n%3 = const -1.0\n%4 = const 2.0\n\
         %5 = mul %1 %0\n%6 = add %5 %2\n%7 = mul %3 %6\n%8 = mul %4 %4\n%9 = add %7 %8\n\
         out m 1x1: %9\n",
        "%0 = input q0\n%1 = const 1.0\n%2 = const 0.0\n%3 = const -1.0\n%4 = const 2.0\n\
         %5 = neg %0\n%6 = const 4.0\n%7 = add %5 %6\nout m 1x1: %7\n",
        Stage::Binary,
        true,
    );
}

/// `negation` folds `a + (−b)` into `a − b` and `−(−a)` into `a`.
#[test]
fn negation_folds_into_subtraction() {
    check(
        super::negation::run,
        "%0 = input q0\n%1 = input q1\n%2 = neg %1\n%3 = add %0 %2\n%4 = neg %0\n\
         %5 = neg %4\n%6 = mul %3 %5\nout m 1x1: %6\n",
        "%0 = input q0\n%1 = input q1\n%2 = neg %1\n%3 = sub %0 %1\n%4 = neg %0\n\
         %5 = mul %3 %0\nout m 1x1: %5\n",
        Stage::Binary,
        true,
    );
}

/// `powers` writes `x³` as `x²·x` and `x⁻²` as `1/x²`, sharing the square.
#[test]
fn powers_become_multiplications() {
    check(
        super::powers::run,
        "%0 = input q0\n%1 = powi %0 3\n%2 = powi %0 -2\n%3 = add %1 %2\nout m 1x1: %3\n",
        "%0 = input q0\n%1 = mul %0 %0\n%2 = mul %1 %0\n%3 = const 1.0\n%4 = div %3 %1\n\
         %5 = add %2 %4\nout m 1x1: %5\n",
        Stage::Binary,
        false,
    );
}

/// `sin_cos` pairs `sin a` and `cos a` of one argument; a lone `cos` stays a call.
#[test]
fn sin_cos_pairs_calls_of_one_argument() {
    check(
        super::sin_cos::run,
        "%0 = input q0\n%1 = input q1\n%2 = sin %0\n%3 = cos %1\n%4 = cos %0\n\
         %5 = mul %2 %4\n%6 = add %5 %3\nout m 1x1: %6\n",
        "%0 = input q0\n%1 = input q1\n%2 = sincos %0\n%3 = cosof %2\n%4 = cos %1\n\
         %5 = mul %2 %3\n%6 = add %5 %4\nout m 1x1: %6\n",
        Stage::Binary,
        true,
    );
}

/// `cse` gives `a·b` and `b·a` one value.
#[test]
fn cse_shares_commuted_operations() {
    check(
        super::cse::run,
        "%0 = input q0\n%1 = input q1\n%2 = mul %0 %1\n%3 = mul %1 %0\n%4 = sub %2 %3\n\
         out m 1x1: %4\n",
        "%0 = input q0\n%1 = input q1\n%2 = mul %0 %1\n%3 = sub %2 %2\nout m 1x1: %3\n",
        Stage::Binary,
        true,
    );
}

/// `diff` differentiates forward: d/dq0 of `q0²·q1` is `2·q0·q1` (checked numerically
/// against the rule, since the program's form is the pass's own).
#[test]
fn diff_is_the_forward_derivative() {
    let p =
        parse("%0 = input q0\n%1 = input q1\n%2 = prod 1.0 %0^2 %1^1\nout m 1x1: %2\n").unwrap();
    let j = super::diff::jacobian(&p, &[super::Var::Q(0), super::Var::Q(1)], "j");
    verify(&j, Stage::Nary).expect("verifies");
    for x in &POINTS {
        let got = run_at(&j, x).concat();
        let want = [2.0 * x[0] * x[1], x[0] * x[0]];
        for (g, w) in got.iter().zip(want) {
            assert!(
                (g - w).abs() <= 1e-15 * w.abs().max(1.0),
                "at {x:?}: {got:?}"
            );
        }
    }
}

/// `partial_sums` reuses a product that is also one of the factors left over
/// (`q0·q1·q2⁻¹·P` with `P = q1·q2⁻¹` is `P·q0·P`): the result names `P` once, squared,
/// so the passes after it (which treat a product's bases as a set) see its true value.
#[test]
fn partial_sums_merge_a_part_equal_to_a_factor_left_over() {
    check(
        super::partial_sums::run,
        "%0 = input q0\n%1 = input q1\n%2 = input q2\n%3 = prod 1.0 %1^1 %2^-1\n\
         %4 = prod 1.0 %0^1 %1^1 %2^-1 %3^1\nout m 1x2: %3 %4\n",
        "%0 = input q0\n%1 = input q1\n%2 = input q2\n%3 = prod 1.0 %1^1 %2^-1\n\
         %4 = prod 1.0 %3^2 %0^1\nout m 1x2: %3 %4\n",
        Stage::Nary,
        false,
    );
}

/// `factor` divides a base out of a product that names it twice by its exponent there
/// once: `q0·q1·q0 + q0·q2 = q0·(q0·q1 + q2)`, not `q0·(q1 + q2)` (the wrong Jacobian of
/// `joints_cylindrical_collar`, whose product `P·k·P` came from `partial_sums`). The input
/// breaks the verifier's once-only rule on purpose: the pass must not change the value.
#[test]
fn factor_keeps_the_value_of_a_product_with_a_repeated_base() {
    let before = parse(
        "%0 = input q0\n%1 = input q1\n%2 = input q2\n%3 = prod 1.0 %0^1 %1^1 %0^1\n\
         %4 = prod 1.0 %0^1 %2^1\n%5 = sum 0.0 1.0*%3 1.0*%4\nout m 1x1: %5\n",
    )
    .unwrap();
    let after = super::factor::run(&before);
    for x in &POINTS {
        let (a, b) = (run_at(&before, x)[0][0], run_at(&after, x)[0][0]);
        assert!(
            (a - b).abs() <= 1e-14 * a.abs().max(1.0),
            "at {x:?}: {a} vs {b}"
        );
    }
}

/// The collar's spring force along z, `f = k z (L0 − L)/L` with `L = √(z² + r²)` (`q0 = z`,
/// `p0 = k`, `p1 = r`, `p2 = L0`), through the n-ary stage, `diff` and the n-ary stage
/// again, as `compile` takes `∂F_full/∂x`: the result is `k (L0 r²/L³ − 1)`. Before repeated
/// operands were merged, `partial_sums` wrote a term of the derivative as `P·k·P` and
/// `factor` divided `P` out twice: −29.336 instead of −28.934 at the collar's state.
#[test]
fn the_collar_spring_derivative_survives_the_passes() {
    let f = parse(
        "%0 = input p0\n%1 = input q0\n%2 = prod 1.0 %1^2\n%3 = input p1\n%4 = prod 1.0 %3^2\n\
         %5 = sum 0.0 1.0*%2 1.0*%4\n%6 = sqrt %5\n%7 = input p2\n%8 = sum 0.0 1.0*%7 -1.0*%6\n\
         %9 = prod 1.0 %0^1 %1^1 %6^-1 %8^1\nout f 1x1: %9\n",
    )
    .unwrap();
    let none = &mut |_: &'static str, _: &Program| {};
    let (f, _) = super::optimize_nary(f, "lower", none);
    let j = super::diff::jacobian(&f, &[super::Var::Q(0)], "j");
    let (j, _) = super::optimize_nary(j, "diff", none);
    verify(&j, Stage::Nary).expect("verifies");
    for x in &POINTS {
        let (z, k, r, l0) = (x[0], x[0], x[1], x[2]);
        let l = (z * z + r * r).sqrt();
        let want = k * (l0 * r * r / l.powi(3) - 1.0);
        let got = run_at(&j, x)[0][0];
        assert!(
            (got - want).abs() <= 1e-14 * want.abs().max(1.0),
            "at {x:?}: {got} vs {want}"
        );
    }
}
