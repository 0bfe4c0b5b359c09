"""Check that Pinocchio and MuJoCo compute the same dynamics as pydy-rs on the seed's chain.

Usage: python3 anchor_check.py CASES.json

CASES.json (written by tests/anchor_check.rs from pydy-rs's interpreter, which runs the very
programs the generated crate compiles): {"cases": [{"n", "params", "q", "u", "f", "udot",
"mass_matrix", "jacobian_x"}]}, all in pydy-rs's absolute angles; `jacobian_x` is
d(xdot)/dx = M_full^-1 (dF_full/dx - d(M_full v)/dx at v = xdot).

Compared, after converting Pinocchio's and MuJoCo's relative joint angles
(anchor_models.py):
  udot        against Pinocchio's `aba` and MuJoCo's `mj_forward` (qacc);
  jacobian_x  against Pinocchio's `computeABADerivatives` (ddq_dq, ddq_dv).

Tolerance: both sides solve M a = b with a backward-stable method (LDL^T / the articulated
body recursion), so their forward errors are bounded by a modest multiple of
kappa(M) * eps relative to the solution's norm (Higham, Accuracy and Stability of Numerical
Algorithms, 2nd ed., Thm. 7.2): we accept max|ours - theirs| <= 8 (n + 1) kappa_inf(M) eps
max|ours|, kappa from pydy-rs's mass matrix. A modelling difference (a mass or length in the
wrong place, a sign, a relative angle taken as absolute) gives errors of order one.

Prints one line per case and engine; exits 1 if any check fails, 2 on bad input.
"""

import json
import sys

import numpy as np

import anchor_models as am

EPS = np.finfo(float).eps


def rel_err(ours, theirs):
    ours, theirs = np.asarray(ours, float), np.asarray(theirs, float)
    return float(np.abs(ours - theirs).max() / max(np.abs(ours).max(), np.finfo(float).tiny))


def main():
    if len(sys.argv) != 2:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    with open(sys.argv[1]) as fh:
        cases = json.load(fh)["cases"]
    failed = 0
    for k, c in enumerate(cases):
        n, p, q, u, f = c["n"], c["params"], c["q"], c["u"], c["f"]
        m = np.asarray(c["mass_matrix"], float)
        kappa = float(np.linalg.cond(m, np.inf))
        tol = 8 * (n + 1) * kappa * EPS
        pin_udot, pin_jac = am.pinocchio_eval(p, q, u, f)
        mj_udot = am.mujoco_eval(p, q, u, f)
        for what, ours, theirs in [
            ("pinocchio aba", c["udot"], pin_udot),
            ("mujoco mj_forward", c["udot"], mj_udot),
            ("pinocchio computeABADerivatives", c["jacobian_x"], pin_jac),
        ]:
            err = rel_err(ours, theirs)
            ok = err <= tol
            failed += not ok
            print(
                f"case {k} n={n}: {what}: relative error {err:.2e} "
                f"(tolerance {tol:.2e}, kappa {kappa:.2e}) {'ok' if ok else 'FAILED'}"
            )
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
