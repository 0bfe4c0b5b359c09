//! The sharing passes on small programs: [`super::common_args`], [`super::radicals`] and
//! [`super::differences`] (each result printed, verified and interpreted as in
//! [`super::pass_tests`]).

use super::pass_tests::check;
use super::verify::Stage;

/// Two products with three common factors share them: `a·b·c·x` and `a·b·c·y²` become
/// `C·x` and `C·y²` with `C = a·b·c` (SymPy's `match_common_args`), and `a·b·c·x·y` reuses
/// `C·x` (the common part is matched again, nested).
#[test]
fn common_args_shares_common_factors() {
    check(
        super::common_args::run,
        "%0 = input q0\n%1 = input q1\n%2 = input q2\n%3 = input u0\n%4 = input u1\n\
         %5 = prod 1.0 %0^1 %1^1 %2^1 %3^1\n%6 = prod 2.0 %0^1 %1^1 %2^1 %4^2\n\
         %7 = prod 1.0 %0^1 %1^1 %2^1 %3^1 %4^1\nout m 1x3: %5 %6 %7\n",
        "%0 = input q0\n%1 = input q1\n%2 = input q2\n%3 = input u0\n%4 = input u1\n\
         %5 = prod 1.0 %0^1 %1^1 %2^1\n%6 = prod 1.0 %3^1 %5^1\n%7 = prod 2.0 %4^2 %5^1\n\
         %8 = prod 1.0 %4^1 %6^1\nout m 1x3: %6 %7 %8\n",
        Stage::Nary,
        false,
    );
}

/// Sums share terms up to one sign: `p + q − s + x` and `s − p − q + y` share
/// `C = p + q − s`, the second taking `−C`.
#[test]
fn common_args_shares_sums_up_to_sign() {
    check(
        super::common_args::run,
        "%0 = input q0\n%1 = input q1\n%2 = input q2\n%3 = input u0\n%4 = input u1\n\
         %5 = sum 0.0 1.0*%0 1.0*%1 -1.0*%2 1.0*%3\n%6 = sum 0.0 -1.0*%0 -1.0*%1 1.0*%2 1.0*%4\n\
         out m 1x2: %5 %6\n",
        "%0 = input q0\n%1 = input q1\n%2 = input q2\n%3 = input u0\n%4 = input u1\n\
         %5 = sum 0.0 1.0*%0 1.0*%1 -1.0*%2\n%6 = sum 0.0 1.0*%3 1.0*%5\n\
         %7 = sum 0.0 1.0*%4 -1.0*%5\nout m 1x2: %6 %7\n",
        Stage::Nary,
        false,
    );
}

/// `(√a)² = a`, and a square root's argument that is a product is merged into the outer
/// product, so `x²·(√(x²))⁻²·y` is `y`.
#[test]
fn radicals_square_roots_back() {
    check(
        super::radicals::run,
        "%0 = input q0\n%1 = input q1\n%2 = prod 1.0 %0^2\n%3 = sqrt %2\n\
         %4 = prod 1.0 %0^2 %3^-2 %1^1\n%5 = prod 3.0 %3^3\nout m 1x2: %4 %5\n",
        "%0 = input q0\n%1 = input q1\n%2 = prod 1.0 %0^2\n%3 = sqrt %2\n%4 = prod 3.0 %3^3\n\
         out m 1x2: %1 %4\n",
        Stage::Nary,
        false,
    );
}

/// `a + (y − x)` with `x − y` at hand is `a − (x − y)`, and `b − (y − x)` is `b + (x − y)`:
/// `y − x` is dropped (left dead for `dce`; exact: the two differences differ in sign only).
#[test]
fn differences_share_opposite_subtractions() {
    check(
        super::differences::run,
        "%0 = input q0\n%1 = input q1\n%2 = input u0\n%3 = input u1\n%4 = sub %0 %1\n\
         %5 = sub %1 %0\n%6 = add %2 %5\n%7 = sub %3 %5\n%8 = mul %4 %2\n\
         out m 1x3: %6 %7 %8\n",
        "%0 = input q0\n%1 = input q1\n%2 = input u0\n%3 = input u1\n%4 = sub %0 %1\n\
         %5 = sub %1 %0\n%6 = sub %2 %4\n%7 = add %3 %4\n%8 = mul %4 %2\n\
         out m 1x3: %6 %7 %8\n",
        Stage::Binary,
        true,
    );
}
