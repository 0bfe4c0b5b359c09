//! `pydy-gen … --functions LIST -o DIR`: the crate has the functions asked for (and those
//! they call) and says so; a bad list is one line naming the problem, exit 2, nothing
//! written (an unknown name lists the valid ones; a function the model lacks; `--python`).

mod common;

use common::{Scratch, fails_with, run_in};

/// The subset crate is written with only `rhs` (and `step_rk4`), its docs naming the list.
#[test]
fn writes_the_subset_crate() {
    let dir = Scratch::new("functions");
    let r = run_in(
        dir.path(),
        &["-q", "--links", "2", "--functions", "rhs", "-o", "cp2"],
        "",
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let lib = std::fs::read_to_string(dir.path().join("cp2/src/lib.rs")).unwrap();
    assert!(lib.contains("//! A subset of the contract (`--functions rhs`): `rhs`;"));
    assert!(lib.contains("pub fn rhs(") && lib.contains("pub fn step_rk4("));
    for absent in [
        "mass_matrix_full",
        "forcing_full_jacobian_x",
        "total_energy",
    ] {
        assert!(!lib.contains(&format!("pub fn {absent}(")), "{absent}");
    }
}

/// Unknown names, empty entries, functions the model does not have and `--python` are
/// refused before anything is written.
#[test]
fn bad_lists_are_refused() {
    let out = ["--links", "2", "-o", "cp2", "--functions"];
    let with = |list: &'static str| [&out[..], &[list]].concat();
    fails_with(
        &with("rhs,rhs_jacobain_x"),
        "",
        &[],
        2,
        "unknown function `rhs_jacobain_x` in the function list; the contract's functions are: mass_matrix, forcing,",
    );
    fails_with(&with("rhs,,forcing"), "", &[], 2, "empty entry");
    fails_with(
        &with("velocity_constraints"),
        "",
        &[],
        2,
        "--functions: the model `cart_pendulum_2` has no function `velocity_constraints`: it has no constraints",
    );
    fails_with(
        &[&with("rhs")[..], &["--python"]].concat(),
        "",
        &[],
        2,
        "--python",
    );
}
