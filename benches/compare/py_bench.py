#!/usr/bin/env python3
"""Python side of benches/compare/compare.sh: times SymPy / PyDy / python-control
on the n-link cart pendulum (seed parameters g = 9.81, masses 0.01/n, lengths 1/n)
and prints one JSON object per measurement on stdout:
  {"task": ..., "n": ..., "median_s": ..., "runs": ..., "detail": ...}

Usage: py_bench.py [--derive 5,10,15] [--rhs 5,10] [--lqr 5] [--sim 5] [--quick]
Timings are wall-clock medians (time.perf_counter) of repeated runs; each task
is skipped with {"task": ..., "error": "..."} if it fails, the rest still run.
"""
import argparse
import json
import math
import statistics
import sys
import time
import timeit


def emit(**kw):
    print(json.dumps(kw), flush=True)


def median_time(fn, runs):
    ts = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), ts


def cart_chain(n):
    """The seed system with sympy.physics.mechanics; returns (kane, bodies,
    loads, q, u, f, params)."""
    import sympy as sm
    import sympy.physics.mechanics as me
    q = me.dynamicsymbols('q:%d' % (n + 1))
    u = me.dynamicsymbols('u:%d' % (n + 1))
    f = me.dynamicsymbols('f')
    m = sm.symbols('m:%d' % (n + 1))
    l = sm.symbols('l:%d' % n)
    g, t = sm.symbols('g t')
    N = me.ReferenceFrame('I')
    origin = me.Point('O')
    origin.set_vel(N, 0)
    cart = origin.locatenew('P0', q[0] * N.x)
    cart.set_vel(N, u[0] * N.x)
    bodies = [me.Particle('Pa0', cart, m[0])]
    loads = [(cart, f * N.x - m[0] * g * N.y)]
    prev = cart
    for i in range(1, n + 1):
        B = N.orientnew('B%d' % (i - 1), 'Axis', [q[i], N.z])
        B.set_ang_vel(N, u[i] * N.z)
        P = prev.locatenew('P%d' % i, l[i - 1] * B.x)
        P.v2pt_theory(prev, N, B)
        bodies.append(me.Particle('Pa%d' % i, P, m[i]))
        loads.append((P, -m[i] * g * N.y))
        prev = P
    kd = [qi.diff(t) - ui for qi, ui in zip(q, u)]
    kane = me.KanesMethod(N, q_ind=q, u_ind=u, kd_eqs=kd)
    params = [g] + [s for pair in zip(m, list(l) + [None]) for s in pair if s is not None]
    return kane, bodies, loads, q, u, f, params


def seed_values(params, n):
    vals = []
    for p in params:
        s = str(p)
        vals.append(9.81 if s == 'g' else (0.01 / n if s[0] == 'm' else 1.0 / n))
    return vals


def task_derive(n, runs):
    def once():
        kane, bodies, loads, *_ = cart_chain(n)
        kane.kanes_equations(bodies, loads)
    med, ts = median_time(once, runs)
    emit(task='derive', n=n, median_s=med, runs=len(ts),
         detail='KanesMethod.kanes_equations (build + derive)')


def derived(n):
    kane, bodies, loads, q, u, f, params = cart_chain(n)
    kane.kanes_equations(bodies, loads)
    return kane, bodies, loads, q, u, f, params


def task_lqr(n, runs):
    import numpy as np
    import sympy as sm
    import control
    kane, bodies, loads, q, u, f, params = derived(n)
    vals = seed_values(params, n)
    op = {q[0]: 0}
    op.update({qi: sm.pi / 2 for qi in q[1:]})
    op.update({ui: 0 for ui in u})

    def once():
        A, B, _ = kane.linearize(new_method=True, A_and_B=True,
                                 op_point=[op, dict(zip(params, vals))])
        A = np.array(A.evalf(), dtype=float)
        B = np.array(B.evalf(), dtype=float)
        control.lqr(A, B, np.ones(A.shape), 1)
    med, ts = median_time(once, runs)
    emit(task='linearize+lqr', n=n, median_s=med, runs=len(ts),
         detail='kane.linearize(A_and_B=True) + control.lqr(Q=ones, R=1)')


def rhs_lambdify(n):
    import numpy as np
    import sympy as sm
    kane, bodies, loads, q, u, f, params = derived(n)
    Mf = kane.mass_matrix_full
    Ff = kane.forcing_full
    args = list(q) + list(u) + [f] + list(params)
    Mfun = sm.lambdify(args, Mf, cse=True)
    Ffun = sm.lambdify(args, Ff, cse=True)
    vals = seed_values(params, n)

    def rhs(x, t, K=None, xeq=None):
        r = 0.0 if K is None else float(K @ (xeq - x))
        a = list(x) + [r] + vals
        return np.linalg.solve(Mfun(*a), Ffun(*a)).ravel()
    return rhs, kane, q, u, f, params, vals


def time_call(fn, target=0.3):
    """Median per-call seconds over 5 batches sized to ~target/5 s each."""
    t = timeit.Timer(fn)
    k, _ = t.autorange()
    k = max(1, int(k * (target / 5) / 0.2))
    return statistics.median(x / k for x in t.repeat(repeat=5, number=k))


def task_rhs(n):
    import numpy as np
    rhs, kane, q, u, f, params, vals = rhs_lambdify(n)
    x = np.array([0.1] + [1.5 + 0.01 * i for i in range(1, n + 1)] + [1.0] * (n + 1))
    emit(task='rhs', n=n, median_s=time_call(lambda: rhs(x, 0.0)),
         detail='sympy lambdify(cse=True) of M_full, F_full + numpy.linalg.solve')
    # PyDy
    try:
        from pydy.codegen.ode_function_generators import generate_ode_function
    except Exception as e:  # noqa: BLE001
        emit(task='rhs_pydy', n=n, error='pydy not importable: %s' % e)
        return
    specified = [f]
    for backend in ('cython', 'lambdify'):
        try:
            fn = generate_ode_function(kane.forcing_full, q, u, params,
                                       mass_matrix=kane.mass_matrix_full,
                                       specifieds=specified, generator=backend)
            pv = np.array(vals)
            r = np.array([0.25])
            fn(x, 0.0, r, pv)
            emit(task='rhs_pydy', n=n,
                 median_s=time_call(lambda: fn(x, 0.0, r, pv)),
                 detail='pydy ODEFunctionGenerator backend=%s' % backend)
            return
        except Exception as e:  # noqa: BLE001
            emit(task='rhs_pydy_%s' % backend, n=n,
                 error='%s: %s' % (type(e).__name__, str(e).splitlines()[0][:200] if str(e) else ''))


def task_sim(n, runs):
    import numpy as np
    import sympy as sm
    import control
    from scipy.integrate import odeint
    rhs, kane, q, u, f, params, vals = rhs_lambdify(n)
    op = {q[0]: 0}
    op.update({qi: sm.pi / 2 for qi in q[1:]})
    op.update({ui: 0 for ui in u})
    A, B, _ = kane.linearize(new_method=True, A_and_B=True,
                             op_point=[op, dict(zip(params, vals))])
    A = np.array(A.evalf(), dtype=float)
    B = np.array(B.evalf(), dtype=float)
    K = np.asarray(control.lqr(A, B, np.ones(A.shape), 1)[0]).ravel()
    xeq = np.array([0.0] + [math.pi / 2] * n + [0.0] * (n + 1))
    x0 = np.array([0.0] + [math.pi / 2] * n + [1.0] * (n + 1))
    tt = np.linspace(0, 10, 1000)
    out = {}

    def once():
        y, info = odeint(rhs, x0, tt, args=(K, xeq), full_output=True)
        out['nfe'] = int(info['nfe'][-1])
        out['final_dev'] = float(np.max(np.abs(y[-1] - xeq)))
    c0 = time.process_time()
    med, ts = median_time(once, runs)
    emit(task='closed_loop_sim', n=n, median_s=med, runs=len(ts),
         cpu_s_per_run=(time.process_time() - c0) / len(ts),
         detail='odeint default tol, 1000 points, lambdify(cse) rhs; nfe=%d final |x-x_eq|=%.2e'
         % (out['nfe'], out['final_dev']))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--derive', default='5,10,15')
    ap.add_argument('--rhs', default='5,10')
    ap.add_argument('--lqr', default='5')
    ap.add_argument('--sim', default='5')
    ap.add_argument('--quick', action='store_true', help='one run per timing')
    a = ap.parse_args()
    ns = lambda s: [int(v) for v in s.split(',') if v]  # noqa: E731
    import sympy
    ver = {'python': sys.version.split()[0], 'sympy': sympy.__version__}
    for mod in ('numpy', 'scipy', 'control', 'pydy', 'Cython'):
        try:
            ver[mod] = __import__(mod).__version__
        except Exception:  # noqa: BLE001
            ver[mod] = None
    emit(task='versions', detail=ver)
    jobs = []
    for n in ns(a.derive):
        jobs.append(('derive', n, lambda n=n: task_derive(n, 1 if (a.quick or n >= 15) else 3)))
    for n in ns(a.lqr):
        jobs.append(('linearize+lqr', n, lambda n=n: task_lqr(n, 1 if a.quick else 3)))
    for n in ns(a.rhs):
        jobs.append(('rhs', n, lambda n=n: task_rhs(n)))
    for n in ns(a.sim):
        jobs.append(('closed_loop_sim', n, lambda n=n: task_sim(n, 1 if a.quick else 3)))
    for name, n, job in jobs:
        try:
            job()
        except Exception as e:  # noqa: BLE001
            emit(task=name, n=n, error='%s: %s' % (type(e).__name__, e))


if __name__ == '__main__':
    main()
