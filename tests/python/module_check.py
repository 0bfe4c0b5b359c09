#!/usr/bin/env python3
"""Checks a module written by `pydy-gen --python` from inside Python (run by
tests/python_module.rs, which compares what this prints with the Rust crate bit for bit).

Usage: module_check.py INPUT.json   (INPUT written by the Rust test:)
  {"module": NAME, "cases": [{"q", "u", "r", "t", "p", "v"}],
   "reference": [cases of tests/data/reference_public.json for this model] | null,
   "closed_loop": {"K", "x_eq", "x0", "final_state"} | null}

Prints one JSON object: {"functions": FUNCTIONS, "constants": {...},
"cases": [{function name: row-major output as u64 bit patterns}]}, so the Rust side
compares bits. Everything
checked here raises AssertionError (exit 1) with a message:
  * rhs_batch equals rhs row by row, bit for bit: t scalar or per row, r and p per row or
    shared, inputs C-contiguous (read in place), strided, Fortran-order, sliced, read-only
    or memoryviews (copied), small and large (GIL-free) batches;
  * wrong shapes and dtypes raise ValueError naming the argument and the expected shape;
  * the docstrings are the contract's text, line for line;
  * the seed reference (SymPy, 30 digits rounded to binary64) at 1e-12 relative;
  * the seed's LQR closed loop through scipy.integrate.solve_ivp balances.
"""
import json
import sys

import numpy as np
from scipy.integrate import solve_ivp


def call(m, name, case):
    """Call the contract function `name` with the arguments its signature names."""
    fn = getattr(m, name)
    args = fn.__text_signature__.strip("()").split(", ")
    x = np.array(case["q"] + case["u"])
    values = {"q": np.array(case["q"]), "u": np.array(case["u"]), "x": x,
              "r": np.array(case["r"]), "t": case["t"], "p": np.array(case["p"]),
              "v": np.array(case["v"])}
    return fn(*[values[a] for a in args])


def flat(out):
    """The output's doubles, row-major, as their IEEE-754 bit patterns (unsigned integers):
    JSON readers need not round decimal floats correctly, integers they read exactly."""
    if isinstance(out, float):
        out = np.array([out])
    assert isinstance(out, np.ndarray) and out.dtype == np.float64, type(out)
    return [int(b) for b in np.ascontiguousarray(out).ravel().view(np.uint64)]


def same_bits(a, b):
    return a.shape == b.shape and a.tobytes() == b.tobytes()


def check_batch(m, cases):
    k = len(cases)
    X = np.array([c["q"] + c["u"] for c in cases])
    R = np.array([c["r"] for c in cases]).reshape(k, m.NR)
    P = np.array([c["p"] for c in cases])
    T = np.array([c["t"] for c in cases])
    rows = np.array([m.rhs(c["t"], X[i], R[i], P[i]) for i, c in enumerate(cases)])
    got = m.rhs_batch(T, X, R, P)
    assert got.shape == (k, m.NX) and got.dtype == np.float64, got.shape
    assert same_bits(got, rows), "rhs_batch(T, X, R, P) differs from rhs row by row"
    # Aligned C-contiguous float64 arrays are read in place, anything else is copied: every
    # layout gives the same bits. Strided (every other row of a bigger array, Fortran order):
    big = np.asfortranarray(np.repeat(X, 2, axis=0))[::2]
    assert not big.flags.c_contiguous
    assert same_bits(m.rhs_batch(T, big, R, P), rows), "strided X"
    # Fortran-contiguous (the transpose of a C array): contiguous, but not row-major.
    xt = X.T.copy().T
    assert xt.flags.f_contiguous and not xt.flags.c_contiguous
    assert same_bits(m.rhs_batch(T, xt, R, P), rows), "transposed (Fortran-order) X"
    # Column slices of wider arrays, a strided t, read-only inputs, and memoryviews (buffers
    # that are not numpy arrays).
    wide = np.hstack([X, X])[:, :m.NX]
    tw = np.repeat(T, 2)[::2]
    assert not (wide.flags.c_contiguous or tw.flags.c_contiguous)
    assert same_bits(m.rhs_batch(tw, wide, np.hstack([R, R])[:, :m.NR], np.hstack([P, P])[:, m.NP:]),
                     rows), "sliced X, R, P, t"
    ro = X.copy()
    ro.flags.writeable = False
    assert same_bits(m.rhs_batch(T, ro, R, P), rows), "read-only X"
    assert same_bits(m.rhs_batch(T, memoryview(X), memoryview(R), P), rows), "memoryview X, R"
    # Shared r and p, scalar t: against rhs with the first row's r, p and t; also shared
    # vectors that are strided views.
    shared = np.array([m.rhs(T[0], X[i], R[0], P[0]) for i in range(k)])
    assert same_bits(m.rhs_batch(float(T[0]), X, R[0], P[0]), shared), "shared r, p"
    assert same_bits(m.rhs_batch(T[0], X, np.repeat(R[0], 2)[::2], np.repeat(P[0], 2)[::2]),
                     shared), "shared strided r, p"
    # Many states (the GIL-free path): shared r, p and scalar t, then every argument per row,
    # then r shared and p per row.
    many = np.tile(X, (50, 1))
    assert same_bits(m.rhs_batch(T[0], many, R[0], P[0]),
                     np.array([m.rhs(T[0], xi, R[0], P[0]) for xi in many])), "large batch"
    Tm, Rm, Pm = np.tile(T, 50), np.tile(R, (50, 1)), np.tile(P, (50, 1))
    each = np.array([m.rhs(Tm[i], many[i], Rm[i], Pm[i]) for i in range(len(many))])
    assert same_bits(m.rhs_batch(Tm, many, Rm, Pm), each), "large batch, per-row t, r, p"
    half = np.array([m.rhs(Tm[i], many[i], R[0], Pm[i]) for i in range(len(many))])
    assert same_bits(m.rhs_batch(Tm, many, R[0], Pm), half), "large batch, shared r"
    out = m.rhs_batch(0.0, many, R[0], P[0])
    assert out.flags.c_contiguous and out.flags.writeable and out.flags.owndata, out.flags
    assert m.rhs_batch(0.0, np.zeros((0, m.NX)), R[0], P[0]).shape == (0, m.NX)


def raises(fn, *needles):
    try:
        fn()
    except ValueError as e:
        text = str(e)
        for n in needles:
            assert n in text, "ValueError %r does not say %r" % (text, n)
        return text
    raise AssertionError("no ValueError; expected one saying %s" % (needles,))


def check_errors(m, case):
    nx, nr, np_ = m.NX, m.NR, m.NP
    x = np.array(case["q"] + case["u"])
    r = np.array(case["r"])
    p = np.array(case["p"])
    raises(lambda: m.rhs(0.0, x[:-1], r, p), "x:", "(%d,)" % nx, "(%d,)" % (nx - 1))
    raises(lambda: m.rhs(0.0, x.reshape(1, nx), r, p), "x:", "(%d,)" % nx, "(1, %d)" % nx)
    raises(lambda: m.rhs(0.0, x.astype(np.float32), r, p), "x:", "float64", "float32")
    raises(lambda: m.rhs(0.0, np.arange(nx), r, p), "x:", "float64", "int64")
    raises(lambda: m.rhs(0.0, list(x), r, p), "x:", "list")
    # Big-endian float64 (numpy's ">f8", a buffer of format ">d"): not this machine's doubles.
    raises(lambda: m.rhs(0.0, x.astype(">f8"), r, p), "x:", "float64", ">f8")
    raises(lambda: m.rhs(0.0, memoryview(x.astype(">f8")), r, p), "x:", "memoryview")
    raises(lambda: m.rhs(0.0, x, r, p[1:]), "p:", "(%d,)" % np_)
    raises(lambda: m.rhs("now", x, r, p), "t:", "a float")
    raises(lambda: m.mass_matrix(np.zeros(m.NQ + 1), p), "q:", "(%d,)" % m.NQ)
    X = np.tile(x, (3, 1))
    raises(lambda: m.rhs_batch(0.0, x, r, p), "x:", "(k, %d)" % nx)
    raises(lambda: m.rhs_batch(0.0, X[:, 1:], r, p), "x:", "(k, %d)" % nx)
    raises(lambda: m.rhs_batch(0.0, X, np.zeros((2, nr)), p), "r:", "(3, %d)" % nr)
    raises(lambda: m.rhs_batch(np.zeros(2), X, r, p), "t:", "(3,)")
    raises(lambda: m.rhs_batch(0.0, X.astype(np.int32), r, p), "x:", "float64")
    raises(lambda: m.rhs_batch(0.0, X.astype(">f8"), r, p), "x:", "float64", ">f8")
    raises(lambda: m.rhs_batch(0.0, memoryview(X.astype(">f8")), r, p), "x:", "memoryview")
    raises(lambda: m.rhs_batch(0.0, X, r, p.astype(np.float32)), "p:", "float64", "float32")
    raises(lambda: m.rhs_batch(0.0, X, r.reshape(1, nr), p), "r:", "(3, %d)" % nr)
    raises(lambda: m.rhs_batch(np.zeros((3, 1)), X, r, p), "t:", "(3,)")
    raises(lambda: m.rhs_batch(0.0, list(X), r, p), "x:", "list")
    raises(lambda: m.rhs_batch(0.0, X.reshape(3, nx, 1), r, p), "x:", "(k, %d)" % nx)
    # A float64 array at an odd address: not read in place, not a valid buffer either.
    raw = np.zeros(X.size * 8 + 1, dtype=np.uint8)
    odd = np.ndarray(X.shape, dtype=np.float64, buffer=raw, offset=1)
    assert not odd.flags.aligned
    raises(lambda: m.rhs_batch(0.0, odd, r, p), "x:", "(k, %d)" % nx)
    d = m.DEFAULT_PARAMETERS
    assert d.dtype == np.float64 and d.shape == (np_,) and not d.flags.writeable


def rel_close(got, want, tol):
    got, want = np.asarray(got, float), np.asarray(want, float)
    scale = max(1.0, float(np.max(np.abs(want))))
    err = float(np.max(np.abs(got - want))) / scale
    return err <= tol, err


def check_reference(m, ref_cases):
    """Seed cases: parameters by name, state (q, u), input f."""
    worst = 0.0
    for c in ref_cases:
        p = np.array([c["params"][n] for n in m.PARAMETERS])
        x = np.array(c["q"] + c["u"])
        r = np.array([c["f"]])
        # The reference README's tolerances: 1e-12 relative on M_full, F_full, M, F and the
        # Jacobians, 1e-11 on xdot scaled by max(1, |xdot|_inf) (cond M_full up to ~1e3).
        pairs = [(m.mass_matrix_full(x, p), c["M_full"], 1e-12),
                 (m.forcing_full(x, r, 0.0, p), c["F_full"], 1e-12),
                 (m.mass_matrix(x[:m.NQ], p), c["M"], 1e-12),
                 (m.forcing(x[:m.NQ], x[m.NQ:], r, 0.0, p), c["F"], 1e-12),
                 (m.forcing_full_jacobian_x(x, r, 0.0, p), c["dF_full_dx"], 1e-12),
                 (m.forcing_full_jacobian_r(x, r, 0.0, p)[:, 0], c["dF_full_df"], 1e-12),
                 (m.rhs(0.0, x, r, p), c["xdot"], 1e-11)]
        for got, want, tol in pairs:
            ok, err = rel_close(got, want, tol)
            assert ok, "reference case n=%d index=%d: error %.3e > %g" % (c["n"], c["index"], err, tol)
            worst = max(worst, err)
    return worst


def check_closed_loop(m, cl):
    K = np.array(cl["K"])
    x_eq = np.array(cl["x_eq"])
    p = np.array(m.DEFAULT_PARAMETERS)
    sol = solve_ivp(fun=lambda t, x: m.rhs(t, x, K @ (x_eq - x), p), t_span=(0.0, 10.0),
                    y0=np.array(cl["x0"]), method="DOP853", rtol=1e-10, atol=1e-12,
                    t_eval=np.linspace(9.0, 10.0, 101))
    assert sol.success, sol.message
    dev = float(np.max(np.abs(sol.y.T - x_eq)))
    # Balanced: within 1e-3 of upright over the last second (the reference run ends at 1.7e-4).
    assert dev < 1e-3, "closed loop does not balance: max |x - x_eq| over [9, 10] s = %g" % dev
    # Against the reference's odeint run at rtol = atol = 1e-10 (which agrees with its 1e-12
    # run to 5e-10): both integrators' errors and the gains' 1e-12 difference stay far below 1e-7.
    diff = float(np.max(np.abs(sol.y[:, -1] - np.array(cl["final_state"]))))
    assert diff < 1e-7, "final state differs from the reference by %g" % diff
    return {"max_dev_last_second": dev, "final_vs_reference": diff, "nfev": int(sol.nfev)}


def check_docs(m):
    """Every function and the module have a docstring as written (no line starts with the
    space of a Rust doc line), naming the arrays for contract functions."""
    for name in list(m.FUNCTIONS) + ["rhs_batch"]:
        doc = getattr(m, name).__doc__
        assert doc, "%s has no docstring" % name
        assert not any(line.startswith(" ") for line in doc.split("\n")), "%s: %r" % (name, doc)
        assert "float64" in doc, "%s: %r" % (name, doc)
    assert m.__doc__.startswith("Equations of motion of `%s`" % m.NAME), m.__doc__


def main():
    spec = json.load(open(sys.argv[1]))
    m = __import__(spec["module"])
    assert m.NAME == spec["module"]
    out = {"functions": list(m.FUNCTIONS),
           "constants": {k: getattr(m, k) for k in ("NQ", "NU", "NR", "NP", "NX")},
           "names": {k: list(getattr(m, k)) for k in ("PARAMETERS", "COORDINATES", "SPEEDS", "INPUTS")},
           "defaults": flat(m.DEFAULT_PARAMETERS),
           "cases": [{name: flat(call(m, name, c)) for name in m.FUNCTIONS} for c in spec["cases"]]}
    check_batch(m, spec["cases"])
    check_docs(m)
    check_errors(m, spec["cases"][0])
    if spec.get("reference"):
        out["reference_worst"] = check_reference(m, spec["reference"])
    if spec.get("closed_loop"):
        out["closed_loop"] = check_closed_loop(m, spec["closed_loop"])
    print(json.dumps(out))


if __name__ == "__main__":
    main()
