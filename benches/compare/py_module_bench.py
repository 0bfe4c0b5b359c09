#!/usr/bin/env python3
"""The Python module of `pydy-gen --python` against PyDy's Cython rhs and the seed's
lambdify rhs, from Python, in one run (run by compare.sh after it built the modules
cart_pendulum_N into this interpreter's environment).

Usage: py_module_bench.py [--ns 5,10] [--build-times FILE] [--quick]
  FILE: JSON lines {"n": N, "build_s": seconds} written by compare.sh (pydy-gen --python,
  maturin build, pip install, import; dependencies already compiled).

Prints one JSON object per measurement ("per_s": [wall, cpu]), then a table. Per-call times
are medians of 5 batches (timeit) of one call, wall clock and process CPU time; rhs_batch is
per state (the batch time / k: a C-contiguous x for k = 1, 100, 10 000, read in place, and
a Fortran-order x for k = 10 000, which rhs_batch copies); ratios are of the CPU medians.
The inputs are the seed parameters and the state of py_bench.py's rhs task.
"""
import argparse
import importlib
import json
import statistics
import sys
import time
import timeit

import numpy as np

import py_bench as pb


def time_call(fn, target=0.3):
    """(wall, cpu) median seconds per call over 5 batches of about target/5 s each; the CPU
    time (time.process_time) is less disturbed by other jobs on a shared machine."""
    t = timeit.Timer(fn)
    k, _ = t.autorange()
    k = max(1, int(k * (target / 5) / 0.2))
    wall = statistics.median(x / k for x in t.repeat(repeat=5, number=k))
    cpu = statistics.median(x / k for x in timeit.Timer(fn, timer=time.process_time).repeat(repeat=5, number=k))
    return wall, cpu


def emit(rows, **kw):
    rows.append(kw)
    print(json.dumps(kw), flush=True)


def bench_n(n, rows, build_s):
    rhs, kane, q, u, f, params, vals = pb.rhs_lambdify(n)
    x = np.array([0.1] + [1.5 + 0.01 * i for i in range(1, n + 1)] + [1.0] * (n + 1))
    r = np.array([0.25])
    pv = np.array(vals)
    m = importlib.import_module('cart_pendulum_%d' % n)
    assert list(m.PARAMETERS) == [str(s) for s in params], (m.PARAMETERS, params)
    assert np.allclose(m.DEFAULT_PARAMETERS, pv, rtol=1e-15, atol=0)
    emit(rows, task='lambdify rhs', n=n, per_s=time_call(lambda: rhs(x, 0.0)))
    from pydy.codegen.ode_function_generators import generate_ode_function
    t0 = time.perf_counter()
    cy = generate_ode_function(kane.forcing_full, q, u, params, mass_matrix=kane.mass_matrix_full,
                               specifieds=[f], generator='cython')
    gen_s = time.perf_counter() - t0
    emit(rows, task='pydy cython codegen', n=n, per_s=[gen_s, None],
         detail='generate_ode_function(generator="cython") on the derived KanesMethod')
    # Same model, same inputs: PyDy's rhs and ours agree (LU vs LDLT solve: rounding only).
    ours = m.rhs(0.0, x, r, pv)
    theirs = cy(x, 0.0, r, pv)
    assert np.allclose(ours, theirs, rtol=1e-9, atol=1e-9), (ours, theirs)
    emit(rows, task='pydy cython rhs', n=n, per_s=time_call(lambda: cy(x, 0.0, r, pv)))
    emit(rows, task='ours rhs', n=n, per_s=time_call(lambda: m.rhs(0.0, x, r, pv)))
    for k in (1, 100, 10000):
        X = np.tile(x, (k, 1))
        per = [v / k for v in time_call(lambda: m.rhs_batch(0.0, X, r, pv))]
        emit(rows, task='ours rhs_batch k=%d' % k, n=n, per_s=per, detail='per state')
    # The copy path: a Fortran-order x is not read in place but copied once.
    X = np.asfortranarray(np.tile(x, (10000, 1)))
    per = [v / 10000 for v in time_call(lambda: m.rhs_batch(0.0, X, r, pv))]
    emit(rows, task='ours rhs_batch k=10000 F-order x', n=n, per_s=per,
         detail='per state, x copied (not C-contiguous)')
    if build_s is not None:
        emit(rows, task='ours pydy-gen --python to import', n=n, per_s=[build_s, None],
             detail='pydy-gen + maturin build --release + pip install + import, pyo3/numpy compiled')


def table(rows):
    """Medians (wall and CPU) and the ratios of the CPU medians."""
    by = {(d['task'], d['n']): d['per_s'] for d in rows}
    print('\n%-34s %3s %10s %10s %10s %10s' % ('task', 'n', 'wall', 'cpu', 'vs cython', 'vs lambdify'))
    for d in rows:
        wall, cpu = d['per_s']
        cy = by.get(('pydy cython rhs', d['n']))
        lam = by.get(('lambdify rhs', d['n']))

        def rel(base):
            return '%.3g' % (cpu / base[1]) if base and cpu else ''
        print('%-34s %3d %10s %10s %10s %10s' % (d['task'], d['n'], fmt(wall), fmt(cpu) if cpu else '',
                                                 rel(cy), rel(lam)))
    for n in sorted({d['n'] for d in rows}):
        g = by.get(('pydy cython codegen', n))
        b = by.get(('ours pydy-gen --python to import', n))
        if g and b:
            print('n = %d: time to an importable module (wall), ours / PyDy Cython codegen = %.3g'
                  % (n, b[0] / g[0]))


def fmt(s):
    for unit, k in (('s', 1), ('ms', 1e-3), ('us', 1e-6), ('ns', 1e-9)):
        if s >= k:
            return '%.3g %s' % (s / k, unit)
    return '%.3g ns' % (s * 1e9)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--ns', default='5,10')
    ap.add_argument('--build-times')
    a = ap.parse_args()
    builds = {}
    if a.build_times:
        for ln in open(a.build_times):
            d = json.loads(ln)
            builds[d['n']] = d['build_s']
    import pydy
    import Cython
    print(json.dumps({'task': 'versions', 'python': sys.version.split()[0], 'numpy': np.__version__,
                      'pydy': pydy.__version__, 'Cython': Cython.__version__}))
    rows = []
    for n in [int(v) for v in a.ns.split(',') if v]:
        bench_n(n, rows, builds.get(n))
    table(rows)


if __name__ == '__main__':
    main()
