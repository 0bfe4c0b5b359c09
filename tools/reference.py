#!/usr/bin/env python3
"""reference.py -- numerical reference values for the n-link cart pendulum.

Usage: python3 reference.py --seed 1 --ns 1-8 --out reference_public.json
       (other seeds and ranges give further independent sets)

For every n, the equations are derived once (model.derive), then for each of
--points random cases (parameters AND state drawn per case) we evaluate
  M_full (2(n+1) square, kane.mass_matrix_full), F_full (kane.forcing_full),
  M (kane.mass_matrix, (n+1) square), F (kane.forcing),
  xdot = M_full^-1 F_full, dF_full/dx (x = q + u), dF_full/df.
Primary values are computed with lambdify(modules='mpmath', cse=True) at
mp.dps = 30 from the exact binary64 inputs and rounded to binary64; they are
cross-checked against a float64 numpy lambdify(cse=True) evaluation and the
Jacobians against central finite differences (both recorded per case under
"checks").

Random draw order (numpy.random.default_rng(seed)), for n in the order given,
for each point: g ~ U[9,10]; m0..mn ~ U[0.1,2] (one call, size n+1);
l0..l(n-1) ~ U[0.2,1.5] (size n); q0..qn ~ U[-pi,pi] (size n+1);
u0..un ~ U[-2,2] (size n+1); f ~ U[-1,1].
"""
import argparse
import json
import math
import time

import mpmath as mp
import numpy as np
import sympy as sm
from sympy.physics.mechanics import find_dynamicsymbols

import os
import sys

# The seed's SymPy model (PyDy's n-link pendulum on a cart) lives with the tests.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                '..', 'codegen', 'tests', 'python'))
import seed_model as model  # noqa: E402


def parse_ns(s):
    out = []
    for part in s.split(','):
        if '-' in part:
            a, b = part.split('-')
            out += list(range(int(a), int(b) + 1))
        else:
            out.append(int(part))
    return out


def prepare(n):
    t0 = time.perf_counter()
    d = model.derive(n)
    kane = d['kane']
    t_der = time.perf_counter() - t0
    q, u, f = d['q'], d['u'], d['f']
    kd = kane.kindiffdict()
    exprs = {
        'M_full': kane.mass_matrix_full.subs(kd),
        'F_full': kane.forcing_full.subs(kd),
        'M': kane.mass_matrix.subs(kd),
        'F': kane.forcing.subs(kd),
    }
    allowed = set(q) | set(u) | {f}
    for k, e in exprs.items():
        extra = find_dynamicsymbols(e) - allowed
        assert not extra, (k, extra)
    t1 = time.perf_counter()
    exprs['dF_full_dx'] = exprs['F_full'].jacobian(q + u)
    exprs['dF_full_df'] = exprs['F_full'].jacobian([f])
    t_jac = time.perf_counter() - t1
    psyms, pnames = model.param_symbols(d)
    # plain symbols for the dynamic variables
    xs = sm.symbols('x0:%d' % (2 * (n + 1)))
    fs = sm.Symbol('f_in')
    rep = dict(zip(q + u, xs))
    rep[f] = fs
    args = list(xs) + [fs] + list(psyms)
    names = list(exprs)
    mats = [exprs[k].xreplace(rep) for k in names]
    t2 = time.perf_counter()
    fn_mp = sm.lambdify(args, mats, modules='mpmath', cse=True)
    fn_np = sm.lambdify(args, mats, modules='numpy', cse=True)
    t_lam = time.perf_counter() - t2
    timing = {'derive_s': round(t_der, 3), 'jacobian_s': round(t_jac, 3),
              'lambdify_s': round(t_lam, 3)}
    return names, fn_mp, fn_np, pnames, timing


def to_list(a):
    a = np.asarray(a, dtype=float)
    return a.tolist()


def mp_to_float_mat(Mm):
    return [[float(Mm[i, j]) for j in range(Mm.cols)] for i in range(Mm.rows)]


def independent_MF(n, params, q, u, f):
    """Hand-written Kane/virtual-work formulation in numpy (independent of
    SymPy mechanics) of the reduced M and forcing: M udot = F."""
    g = params['g']
    m = [params['m%d' % i] for i in range(n + 1)]
    l = [params['l%d' % i] for i in range(n)]
    N = n + 1
    # partial velocities of point P_j w.r.t. u_r: (2,) vectors
    def pv(j, r):
        if r == 0:
            return np.array([1.0, 0.0])
        if 1 <= r <= j:
            return l[r - 1] * np.array([-math.sin(q[r]), math.cos(q[r])])
        return np.zeros(2)
    M = np.zeros((N, N))
    F = np.zeros(N)
    for j in range(N):
        # acceleration of P_j with udot = 0 (centripetal terms)
        a0 = np.zeros(2)
        for i in range(1, j + 1):
            a0 += l[i - 1] * u[i] ** 2 * np.array([-math.cos(q[i]), -math.sin(q[i])])
        force = np.array([f if j == 0 else 0.0, -m[j] * g])
        for r in range(N):
            vr = pv(j, r)
            F[r] += force @ vr - m[j] * (a0 @ vr)
            for s_ in range(N):
                M[r, s_] += m[j] * (pv(j, s_) @ vr)
    return M, F


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--seed', type=int, required=True)
    ap.add_argument('--ns', default='1-8')
    ap.add_argument('--points', type=int, default=5)
    ap.add_argument('--out', required=True)
    ap.add_argument('--dps', type=int, default=30)
    a = ap.parse_args()
    mp.mp.dps = a.dps
    rng = np.random.default_rng(a.seed)
    ns = parse_ns(a.ns)
    cases = []
    per_n = {}
    out = {
        'schema_version': 1,
        'description': 'n-link pendulum on a cart (PyDy seed), KanesMethod '
                       'with q_ind=q0..qn, u_ind=u0..un, kd_eqs qi\'-ui; see README.md',
        'state_order': 'x = [q0..qn, u0..un]',
        'generator': {'script': 'reference.py', 'seed': a.seed, 'ns': ns,
                      'points_per_n': a.points, 'mpmath_dps': a.dps,
                      'sympy': sm.__version__, 'numpy': np.__version__,
                      'mpmath': mp.__version__},
        'per_n_timing': per_n,
        'cases': cases,
    }
    for n in ns:
        names, fn_mp, fn_np, pnames, timing = prepare(n)
        t_eval = time.perf_counter()
        for k in range(a.points):
            g = float(rng.uniform(9.0, 10.0))
            ms = rng.uniform(0.1, 2.0, n + 1)
            ls = rng.uniform(0.2, 1.5, n)
            qv = rng.uniform(-math.pi, math.pi, n + 1)
            uv = rng.uniform(-2.0, 2.0, n + 1)
            fv = float(rng.uniform(-1.0, 1.0))
            params = {'g': g}
            params.update({'m%d' % i: float(ms[i]) for i in range(n + 1)})
            params.update({'l%d' % i: float(ls[i]) for i in range(n)})
            pv = [params[nm] for nm in pnames]
            xv = list(map(float, qv)) + list(map(float, uv))
            argv = xv + [fv] + pv
            # high precision evaluation
            res_mp = fn_mp(*[mp.mpf(v) for v in argv])
            R = {}
            for nm, val in zip(names, res_mp):
                R[nm] = mp.matrix(val.tolist()) if hasattr(val, 'tolist') else mp.matrix(val)
            xdot_mp = mp.lu_solve(R['M_full'], R['F_full'])
            case = {'n': n, 'index': k, 'params': params,
                    'q': xv[:n + 1], 'u': xv[n + 1:], 'f': fv}
            case['M_full'] = mp_to_float_mat(R['M_full'])
            case['F_full'] = [float(v) for v in R['F_full']]
            case['M'] = mp_to_float_mat(R['M'])
            case['F'] = [float(v) for v in R['F']]
            case['xdot'] = [float(v) for v in xdot_mp]
            case['dF_full_dx'] = mp_to_float_mat(R['dF_full_dx'])
            case['dF_full_df'] = [float(v) for v in R['dF_full_df']]
            # float64 cross-check
            res_np = dict(zip(names, fn_np(*argv)))
            chk = {}
            for nm in ['M_full', 'F_full', 'M', 'F', 'dF_full_dx', 'dF_full_df']:
                ref = np.array(case[nm], dtype=float).reshape(-1)
                got = np.asarray(res_np[nm], dtype=float).reshape(-1)
                chk['f64_maxabs_' + nm] = float(np.max(np.abs(ref - got)))
            xd64 = np.linalg.solve(np.asarray(res_np['M_full'], float),
                                   np.asarray(res_np['F_full'], float).reshape(-1))
            chk['f64_maxabs_xdot'] = float(np.max(np.abs(xd64 - np.array(case['xdot']))))
            chk['M_full_symmetry_maxabs'] = float(np.max(np.abs(
                np.array(case['M_full']) - np.array(case['M_full']).T)))
            # central finite differences of float64 F_full for the Jacobians
            h = 1e-6
            J = np.zeros((2 * (n + 1), 2 * (n + 1)))
            for j in range(2 * (n + 1)):
                ap_ = list(argv); am_ = list(argv)
                ap_[j] += h; am_[j] -= h
                Fp = np.asarray(dict(zip(names, fn_np(*ap_)))['F_full'], float).reshape(-1)
                Fm = np.asarray(dict(zip(names, fn_np(*am_)))['F_full'], float).reshape(-1)
                J[:, j] = (Fp - Fm) / (2 * h)
            chk['fd_maxabs_dF_full_dx'] = float(np.max(np.abs(J - np.array(case['dF_full_dx']))))
            ap_ = list(argv); am_ = list(argv)
            ip = 2 * (n + 1)
            ap_[ip] += h; am_[ip] -= h
            Fp = np.asarray(dict(zip(names, fn_np(*ap_)))['F_full'], float).reshape(-1)
            Fm = np.asarray(dict(zip(names, fn_np(*am_)))['F_full'], float).reshape(-1)
            chk['fd_maxabs_dF_full_df'] = float(np.max(np.abs((Fp - Fm) / (2 * h)
                                                              - np.array(case['dF_full_df']))))
            Mi, Fi = independent_MF(n, params, case['q'], case['u'], fv)
            chk['indep_maxabs_M'] = float(np.max(np.abs(Mi - np.array(case['M']))))
            chk['indep_maxabs_F'] = float(np.max(np.abs(Fi - np.array(case['F']))))
            chk['cond_M_full'] = float(np.linalg.cond(np.array(case['M_full'])))
            case['checks'] = chk
            cases.append(case)
        timing['eval_s'] = round(time.perf_counter() - t_eval, 3)
        per_n[str(n)] = timing
        print(json.dumps({'n': n, **timing}), flush=True)
        # write partial results after every n
        with open(a.out, 'w') as fh:
            json.dump(out, fh)
    with open(a.out, 'w') as fh:
        json.dump(out, fh)


if __name__ == '__main__':
    main()
