#!/usr/bin/env python3
"""Export SciPy's CAREX test cases for `solve_continuous_are` as data.

The CAREX collection (P. Benner, A. J. Laub, V. Mehrmann, "A collection of benchmark
examples for the numerical solution of algebraic Riccati equations I: continuous-time
case", TU Chemnitz SPC 95_22, 1995) is what SciPy's own
`scipy/linalg/tests/test_solvers.py::TestSolveContinuousAre` runs, with a per-case
minimum number of decimals for the residual and a few cases marked as known failures.

This script imports SciPy's installed test module only to read its data (the `cases`
list, with matrices partly loaded from `scipy/linalg/tests/data/carex_*.npz`, and
`min_decimal`); no SciPy code is copied. It also records, for comparison, SciPy's own
solution and the residual it achieves on the machine that ran the export.

SciPy's acceptance criterion (reproduced by runtime/tests/carex.rs) is
`numpy.testing.assert_array_almost_equal(res, 0, decimal=dec)` with
`res = X A + Aᴴ X + Q − X B R⁻¹ Bᴴ X`, i.e. `max |res_ij| < 1.5 · 10^(−dec)`.

Usage: python3 export_carex.py [OUT.json]   (needs numpy, scipy, pytest importable)
"""
import json
import sys

import numpy as np
import scipy
import scipy.linalg
from scipy.linalg.tests import test_solvers as ts


def mat(a):
    a = np.atleast_2d(np.asarray(a, dtype=float))
    return a.tolist()


def residual(a, b, q, r, x):
    res = x @ a + a.T @ x + q
    xb = x @ b
    res -= xb @ np.linalg.solve(np.atleast_2d(r), xb.T)
    return res


def main():
    out_path = sys.argv[1] if len(sys.argv) > 1 else 'carex.json'
    cls = ts.TestSolveContinuousAre
    cases = []
    for j, (a, b, q, r, known_failure) in enumerate(cls.cases):
        a = np.asarray(a, dtype=float)
        b = np.atleast_2d(np.asarray(b, dtype=float))
        if b.shape[0] != a.shape[0]:
            b = b.T
        q = np.atleast_2d(np.asarray(q, dtype=float))
        r = np.atleast_2d(np.asarray(r, dtype=float))
        rec = {
            'index': j,
            'carex': j + 1,
            'n': int(a.shape[0]),
            'm': int(b.shape[1]),
            'A': mat(a), 'B': mat(b), 'Q': mat(q), 'R': mat(r),
            'min_decimal': cls.min_decimal[j],
            'known_failure': known_failure,
        }
        try:
            x = scipy.linalg.solve_continuous_are(a, b, q, r)
            res = residual(a, b, q, r, x)
            g = b @ np.linalg.solve(r, b.T)
            denom = (np.linalg.norm(a.T @ x) + np.linalg.norm(x @ a)
                     + np.linalg.norm(x @ g @ x) + np.linalg.norm(q))
            rec['scipy'] = {
                # X itself only for the smaller cases, to keep the file small
                'X': mat(x) if a.shape[0] <= 100 else None,
                'residual_max_abs': float(np.max(np.abs(res))),
                'residual_rel_fro': float(np.linalg.norm(res) / denom),
                'max_abs_X': float(np.max(np.abs(x))),
                'finite': bool(np.all(np.isfinite(x))),
            }
        except Exception as e:  # a case SciPy cannot solve at all
            rec['scipy'] = {'error': repr(e)}
        cases.append(rec)
    doc = {
        'schema_version': 1,
        'description': "CAREX cases of scipy/linalg/tests/test_solvers.py::TestSolveContinuousAre "
                       "(index j = test case j = carex #j+1); acceptance: max|res| < 1.5e-min_decimal "
                       "with res = XA + A'X + Q - XBR^-1B'X; 'scipy' is SciPy's own result on export",
        'versions': {'scipy': scipy.__version__, 'numpy': np.__version__},
        'cases': cases,
    }
    with open(out_path, 'w') as fh:
        json.dump(doc, fh)
    for c in cases:
        s = c['scipy']
        print(c['index'], c['n'], c['m'], c['min_decimal'], c['known_failure'],
              s.get('residual_max_abs'), s.get('residual_rel_fro'), s.get('error', ''))


if __name__ == '__main__':
    main()
