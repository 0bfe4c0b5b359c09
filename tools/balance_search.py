#!/usr/bin/env python3
"""balance_search.py -- find LQR weights / initial states that balance the
n-link cart pendulum (seed parameters: g = 9.81, masses 0.01/n, lengths 1/n).

Self-contained: the equations of motion are written out in closed form with
numpy (a point-mass chain on a cart, M = sum_k m_k J_k^T J_k), no SymPy
derivation, so n = 10 costs microseconds per rhs call.  `--check` verifies
them against tests/data/reference_public.json and lqr_reference.json (SymPy 1.14 values of M, F for n = 1..8 and
kane.linearize's A, B for n = 1..6).

Usage (python3 with numpy + scipy):
  python3 tools/balance_search.py --check
  python3 tools/balance_search.py seed --ns 1-10            # seed table
  python3 tools/balance_search.py scale --n 6               # largest u0 scale, seed Q/R
  python3 tools/balance_search.py weights --n 6             # weight families, u0 = 1
  python3 tools/balance_search.py validate --n 6 --q identity --r 1e4 --u0 1
  python3 tools/balance_search.py validate --n 6 --qdiag 1,1,10 --r 1 --u0 0.1
  ... add --json FILE to any command to write its results.

State x = [q0..qn, u0..un]; q0 cart position, qi absolute angle of link i
from the inertial x axis (upright: pi/2); input f (force on the cart);
controller f = K (x_eq - x), K from the CARE with weights Q, R.

Convergence test (`classify`): the integration reaches t_end, every value is
finite, and the final deviation max|x(t_end) - x_eq| is below 0.1 and below
a tenth of the run's maximum deviation.  Divergence is declared as soon as
max|x - x_eq| exceeds 1e3 (a terminal event), or when the integrator gives
up (step-size underflow), whichever comes first; its time is reported.
"""
import argparse
import json
import math
import os
import sys
import time

import numpy as np
import scipy.linalg as sla
from scipy.integrate import solve_ivp, odeint

DIVERGE = 1e3


# --------------------------------------------------------------------------
# model
# --------------------------------------------------------------------------
class Chain:
    """n-link cart pendulum with point masses m[0] (cart), m[1..n] (bobs)
    and link lengths l[0..n-1]."""

    def __init__(self, n, g=9.81, m=None, l=None):
        self.n = n
        self.g = g
        self.m = np.full(n + 1, 0.01 / n) if m is None else np.asarray(m, float)
        self.l = np.full(n, 1.0 / n) if l is None else np.asarray(l, float)
        # S[j] = sum_{k >= j} m_k for j = 1..n  (mass carried by link j)
        self.S = np.cumsum(self.m[::-1])[::-1][1:]
        self.mtot = float(np.sum(self.m))
        idx = np.arange(n)
        self.Smax = self.S[np.maximum.outer(idx, idx)]        # S_{max(i,j)}
        self.LL = np.outer(self.l, self.l) * self.Smax
        self.nx = 2 * (n + 1)
        self.x_eq = np.concatenate(([0.0], np.full(n, math.pi / 2),
                                    np.zeros(n + 1)))

    def mass_forcing(self, q, u, f):
        """Kane's M(q) and F(q, u, f) (M u' = F), size n+1."""
        n = self.n
        th = q[1:]
        w = u[1:]
        s, c = np.sin(th), np.cos(th)
        M = np.empty((n + 1, n + 1))
        M[0, 0] = self.mtot
        M[0, 1:] = -self.l * s * self.S
        M[1:, 0] = M[0, 1:]
        d = th[:, None] - th[None, :]
        M[1:, 1:] = self.LL * np.cos(d)
        F = np.empty(n + 1)
        lw2 = self.l * w * w
        F[0] = f + np.sum(lw2 * c * self.S)
        # F_i = -g l_i cos th_i S_i - l_i sum_j l_j w_j^2 sin(th_i - th_j) S_max
        F[1:] = (-self.g * self.l * c * self.S
                 - (self.LL * np.sin(d)) @ (w * w))
        return M, F

    def xdot(self, x, f):
        n1 = self.n + 1
        M, F = self.mass_forcing(x[:n1], x[n1:], f)
        return np.concatenate((x[n1:], np.linalg.solve(M, F)))

    def linearize_upright(self):
        """A, B at the upright equilibrium (u = 0, f = 0), in closed form:
        dF/du = 0 there (F is quadratic in u), dF_i/dq_i = g l_i S_i."""
        n1 = self.n + 1
        M, _ = self.mass_forcing(self.x_eq[:n1], self.x_eq[n1:], 0.0)
        dFdq = np.zeros((n1, n1))
        dFdq[1:, 1:] = np.diag(self.g * self.l * self.S)
        A = np.zeros((self.nx, self.nx))
        A[:n1, n1:] = np.eye(n1)
        A[n1:, :n1] = np.linalg.solve(M, dFdq)
        e0 = np.zeros(n1)
        e0[0] = 1.0
        B = np.zeros((self.nx, 1))
        B[n1:, 0] = np.linalg.solve(M, e0)
        return A, B


# --------------------------------------------------------------------------
# LQR
# --------------------------------------------------------------------------
def make_q(nx, n, spec):
    """spec: 'ones' | 'identity' | ('diag', [cart, angle, cartspeed, speed])
    | ndarray."""
    if isinstance(spec, np.ndarray):
        return spec
    if spec == 'ones':
        return np.ones((nx, nx))
    if spec == 'identity':
        return np.eye(nx)
    if isinstance(spec, tuple) and spec[0] == 'diag':
        w = spec[1]
        if len(w) == 2:           # (angles+cart, speeds)
            w = [w[0], w[0], w[1], w[1]]
        d = [w[0]] + [w[1]] * n + [w[2]] + [w[3]] * n
        return np.diag(np.asarray(d, float))
    raise ValueError(spec)


def lqr(A, B, Q, R):
    """K, X, closed-loop eigenvalues, relative CARE residual.  SciPy's
    solve_continuous_are, then Newton-Kleinman refinement steps while they
    reduce the residual (the CARE is badly conditioned for large n)."""
    R = np.atleast_2d(R)
    Ri = np.linalg.inv(R)

    def resid(X):
        XB = X @ B
        T = [A.T @ X, X @ A, XB @ Ri @ XB.T, Q]
        Rm = T[0] + T[1] - T[2] + T[3]
        den = sum(np.linalg.norm(t, 1) for t in T)
        return np.linalg.norm(Rm, 1) / den

    X = sla.solve_continuous_are(A, B, Q, R)
    X = 0.5 * (X + X.T)
    r = resid(X)
    for _ in range(4):
        K = Ri @ B.T @ X
        Acl = A - B @ K
        try:
            Xn = sla.solve_continuous_lyapunov(Acl.T, -(Q + K.T @ R @ K))
        except Exception:
            break
        Xn = 0.5 * (Xn + Xn.T)
        rn = resid(Xn)
        if not np.isfinite(rn) or rn >= r:
            break
        X, r = Xn, rn
    K = Ri @ B.T @ X
    eig = np.linalg.eigvals(A - B @ K)
    return K, X, eig, r


# --------------------------------------------------------------------------
# closed-loop simulation
# --------------------------------------------------------------------------
class Budget(Exception):
    pass


def closed_loop(chain, K, x0, t_end=10.0, method='Radau', rtol=1e-8,
                atol=1e-8, points=1000, budget=60.0):
    """Integrate f = K (x_eq - x).  Returns a dict of margins.  `budget`
    caps the CPU seconds (status 'budget'; a wildly swinging closed loop
    that never crosses the divergence bound makes the step size tiny)."""
    k = np.asarray(K, float).reshape(-1)
    xe = chain.x_eq
    nx = chain.nx
    tstart = time.process_time()
    tlast = [0.0]

    def rhs(t, x):
        tlast[0] = t
        if budget and time.process_time() - tstart > budget:
            raise Budget()
        return chain.xdot(x, float(k @ (xe - x)))

    def jac(t, x):
        # central finite differences (cheap: nx <= 22); Radau/BDF/LSODA
        # only use it to build their Newton matrix.
        J = np.empty((nx, nx))
        h0 = 1e-7
        for j in range(nx):
            h = h0 * max(1.0, abs(x[j]))
            xp = x.copy(); xp[j] += h
            xm = x.copy(); xm[j] -= h
            J[:, j] = (rhs(t, xp) - rhs(t, xm)) / (2 * h)
        return J

    def blow(t, x):
        return DIVERGE - np.max(np.abs(x - xe))
    blow.terminal = True

    tt = np.linspace(0.0, t_end, points)
    t0 = time.process_time()
    out = {'method': method, 'rtol': rtol, 'atol': atol}
    try:
        return _integrate(out, rhs, jac, blow, x0, tt, t_end, t0, method,
                          rtol, atol, xe, k)
    except Budget:
        out.update(status='budget', t_reached=tlast[0],
                   cpu_s=round(time.process_time() - t0, 3))
        return out


def _integrate(out, rhs, jac, blow, x0, tt, t_end, t0, method, rtol, atol,
               xe, k):
    if method == 'odeint':
        nfe = [0]

        def f2(x, t):
            nfe[0] += 1
            return rhs(t, x)
        y, info = odeint(f2, x0, tt, Dfun=lambda x, t: jac(t, x),
                         rtol=rtol, atol=atol, mxstep=200000,
                         full_output=True)
        ok = info['message'] == 'Integration successful.'
        out['cpu_s'] = round(time.process_time() - t0, 3)
        out['nfev'] = int(info['nfe'][-1]) if ok else nfe[0]
        if not ok:
            out.update(status='failed', message=info['message'],
                       t_fail=float(np.max(info['tcur'])))
            return out
        T, Y = tt, y
        out['status'] = 'finished'
    else:
        kw = {}
        if method in ('Radau', 'BDF', 'LSODA'):
            kw['jac'] = jac
        sol = solve_ivp(rhs, (0.0, t_end), x0, method=method, rtol=rtol,
                        atol=atol, t_eval=tt, events=blow, **kw)
        out['cpu_s'] = round(time.process_time() - t0, 3)
        out['nfev'] = int(sol.nfev)
        T, Y = sol.t, sol.y.T
        if sol.status == 1:
            out.update(status='diverged', t_diverge=float(sol.t_events[0][0]))
            return out
        if sol.status == -1:
            out.update(status='failed', message=sol.message,
                       t_fail=float(T[-1]) if len(T) else 0.0)
            return out
        out['status'] = 'finished'
    dev = np.max(np.abs(Y - xe), axis=1)
    if not np.all(np.isfinite(Y)):
        out['status'] = 'failed'
        out['message'] = 'non-finite state'
        return out
    if np.max(dev) > DIVERGE:
        out['status'] = 'diverged'
        out['t_diverge'] = float(T[np.argmax(dev > DIVERGE)])
        return out
    f = (xe - Y) @ k
    cdev = np.max(np.abs(Y - xe), axis=0)
    out.update(max_dev=float(np.max(dev)), t_max_dev=float(T[np.argmax(dev)]),
               max_dev_per_component=cdev.tolist(),
               final_dev=float(dev[-1]),
               max_dev_last_second=float(np.max(dev[T >= t_end - 1.0])),
               max_abs_force=float(np.max(np.abs(f))),
               final_state=Y[-1].tolist())
    return out


def classify(res):
    if res['status'] != 'finished':
        return False
    return res['final_dev'] < 0.1 and res['final_dev'] < 0.1 * res['max_dev']


def seed_x0(n, scale=1.0, links_only=False):
    x0 = np.concatenate(([0.0], np.full(n, math.pi / 2), np.full(n + 1, scale)))
    if links_only:
        x0[n + 1] = 0.0
    return x0


def poles_summary(eig):
    re = np.real(eig)
    i = int(np.argmin(re))
    j = int(np.argmax(re))
    return {'most_negative': [float(re[i]), float(np.imag(eig[i]))],
            'slowest': [float(re[j]), float(np.imag(eig[j]))],
            'stiffness_ratio': float(re[i] / re[j])}


def design(n, qspec, r):
    ch = Chain(n)
    A, B = ch.linearize_upright()
    Q = make_q(ch.nx, n, qspec)
    K, X, eig, res = lqr(A, B, Q, r)
    return ch, A, B, Q, K, X, eig, res


# --------------------------------------------------------------------------
# commands
# --------------------------------------------------------------------------
def cmd_check(a):
    here = os.path.dirname(os.path.abspath(__file__))
    ref = a.ref or os.path.join(here, '..', 'tests', 'data')
    pub = json.load(open(os.path.join(ref, 'reference_public.json')))
    worst = 0.0
    for c in pub['cases']:
        n = c['n']
        p = c['params']
        ch = Chain(n, p['g'], [p['m%d' % i] for i in range(n + 1)],
                   [p['l%d' % i] for i in range(n)])
        M, F = ch.mass_forcing(np.array(c['q']), np.array(c['u']), c['f'])
        eM = np.max(np.abs(M - np.array(c['M']))) / max(1, np.max(np.abs(c['M'])))
        eF = np.max(np.abs(F - np.array(c['F']))) / max(1, np.max(np.abs(c['F'])))
        worst = max(worst, eM, eF)
    print('M, F vs SymPy (40 cases, n = 1..8): max scaled error %.2e' % worst)
    lq = json.load(open(os.path.join(ref, 'lqr_reference.json')))
    for c in lq['cases']:
        n = c['n']
        ch = Chain(n)
        A, B = ch.linearize_upright()
        eA = np.max(np.abs(A - np.array(c['A']))) / np.max(np.abs(c['A']))
        eB = np.max(np.abs(B - np.array(c['B']))) / np.max(np.abs(c['B']))
        K, X, eig, res = lqr(A, B, np.ones(A.shape), 1.0)
        eK = np.max(np.abs(K.ravel() - np.array(c['K_ones']))) / np.max(np.abs(c['K_ones']))
        print('n=%d  A rel %.1e  B rel %.1e  K_ones rel %.1e  CARE rel resid %.1e'
              % (n, eA, eB, eK, res))
    # closed loop n = 5 against the reference's tight odeint run
    c = lq['cases'][4]
    ch, A, B, Q, K, X, eig, res = design(5, 'ones', 1.0)
    r = closed_loop(ch, K, seed_x0(5), rtol=1e-10, atol=1e-10)
    ref_fs = np.array(c['simulations']['closed_loop_tol1e-12']['final_state'])
    print('n=5 seed closed loop, Radau 1e-10 vs reference odeint 1e-12: '
          'max |dx(10)| = %.2e' % np.max(np.abs(np.array(r['final_state']) - ref_fs)))


def parse_ns(s):
    a, b = s.split('-') if '-' in s else (s, s)
    return list(range(int(a), int(b) + 1))


def cmd_seed(a):
    rows = []
    for n in parse_ns(a.ns):
        ch, A, B, Q, K, X, eig, res = design(n, 'ones', 1.0)
        ps = poles_summary(eig)
        r = closed_loop(ch, K, seed_x0(n), rtol=a.tol, atol=a.tol)
        row = {'n': n, 'converges': classify(r), 'status': r['status'],
               'pole_most_negative': ps['most_negative'],
               'pole_slowest': ps['slowest'],
               'care_rel_residual': res,
               'max_abs_K': float(np.max(np.abs(K))),
               't_diverge': r.get('t_diverge', r.get('t_fail')),
               'final_dev': r.get('final_dev'), 'max_dev': r.get('max_dev'),
               'cpu_s': r['cpu_s']}
        rows.append(row)
        print(json.dumps(row), flush=True)
    return rows


def run_cfg(n, qspec, r, x0, tol=1e-8, method='Radau', budget=60.0):
    ch, A, B, Q, K, X, eig, res = design(n, qspec, r)
    if np.max(np.real(eig)) >= 0:
        return {'status': 'unstable-linear'}, eig, K
    return closed_loop(ch, K, x0, rtol=tol, atol=tol, method=method,
                       budget=budget), eig, K


def cmd_scale(a):
    """Bisection on s in u0 = s * ones (or links only) with Q, R fixed."""
    n = a.n
    qspec = qspec_from(a)
    lo, hi = 0.0, 1.0
    r1, _, _ = run_cfg(n, qspec, a.r, seed_x0(n, 1.0, a.links_only))
    if classify(r1):
        print(json.dumps({'n': n, 'works_at': 1.0}))
        return {'n': n, 'largest_scale': 1.0}
    for it in range(a.iters):
        mid = math.sqrt(lo * hi) if lo > 0 else (hi / 10 if it < 4 else hi / 2)
        res, _, _ = run_cfg(n, qspec, a.r, seed_x0(n, mid, a.links_only),
                            budget=a.budget)
        ok = classify(res)
        print(json.dumps({'n': n, 's': mid, 'ok': ok, 'status': res['status'],
                          't': res.get('t_diverge', res.get('t_fail')),
                          'max_dev': res.get('max_dev')}), flush=True)
        if ok:
            lo = mid
        else:
            hi = mid
        if lo > 0 and hi / lo < 1.02:
            break
    out = {'n': n, 'largest_scale_ok': lo, 'smallest_scale_failed': hi}
    print(json.dumps(out))
    return out


def cmd_weights(a):
    """Try weight families at the seed's initial state (u0 = a.u0)."""
    n = a.n
    x0 = seed_x0(n, a.u0, a.links_only)
    fams = []
    for r in [1e-2, 1, 1e2, 1e4, 1e6]:
        fams.append(('ones', r))
    for r in [1e-2, 1, 1e2, 1e4, 1e6]:
        fams.append(('identity', r))
    for wq, wu in [(1, 0.01), (100, 1), (1, 100), (1e4, 1)]:
        for r in [1, 1e3]:
            fams.append((('diag', [wq, wu]), r))
    out = []
    for qspec, r in fams:
        res, eig, K = run_cfg(n, qspec, r, x0, budget=a.budget)
        ok = classify(res)
        row = {'q': qspec if isinstance(qspec, str) else list(qspec[1]),
               'r': r, 'ok': ok, 'status': res['status'],
               'pole_min': float(np.min(np.real(eig))),
               'pole_max': float(np.max(np.real(eig))),
               'max_abs_K': float(np.max(np.abs(K))),
               't': res.get('t_diverge', res.get('t_fail')),
               'max_dev': res.get('max_dev'), 'final_dev': res.get('final_dev'),
               'cpu_s': res.get('cpu_s')}
        out.append(row)
        print(json.dumps(row), flush=True)
    return out


def qspec_from(a):
    if getattr(a, 'qdiag', None):
        return ('diag', [float(v) for v in a.qdiag.split(',')])
    return a.q


def cmd_validate(a):
    n = a.n
    qspec = qspec_from(a)
    ch, A, B, Q, K, X, eig, res = design(n, qspec, a.r)
    x0 = seed_x0(n, a.u0, a.links_only)
    runs = {}
    for m in a.methods.split(','):
        runs[m] = closed_loop(ch, K, x0, rtol=a.tol, atol=a.tol, method=m,
                              t_end=a.t_end, budget=0)
        print(m, json.dumps({k: v for k, v in runs[m].items()
                             if k != 'final_state'}), flush=True)
    ms = list(runs)
    agree = None
    if len(ms) >= 2 and all('final_state' in runs[m] for m in ms):
        agree = float(np.max(np.abs(np.array(runs[ms[0]]['final_state'])
                                    - np.array(runs[ms[1]]['final_state']))))
    srt = eig[np.lexsort((np.imag(eig), np.real(eig)))]
    out = {'n': n, 'q': qspec if isinstance(qspec, str) else list(qspec[1]),
           'r': a.r, 'u0_scale': a.u0, 'links_only': a.links_only,
           'x0': x0.tolist(), 'K': K.ravel().tolist(),
           'care_rel_residual': res, 'poles': {'re': np.real(srt).tolist(),
                                               'im': np.imag(srt).tolist()},
           'poles_summary': poles_summary(eig), 'runs': runs,
           'final_state_agreement': agree,
           'converges': all(classify(runs[m]) for m in ms)}
    print(json.dumps({k: out[k] for k in ('n', 'q', 'r', 'u0_scale',
                                          'care_rel_residual', 'poles_summary',
                                          'final_state_agreement',
                                          'converges')}))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    ap.add_argument('--check', action='store_true')
    ap.add_argument('--ref', default=None, help='reference data directory')
    ap.add_argument('cmd', nargs='?', choices=['seed', 'scale', 'weights',
                                               'validate'])
    ap.add_argument('--ns', default='1-10')
    ap.add_argument('--n', type=int, default=6)
    ap.add_argument('--q', default='ones')
    ap.add_argument('--qdiag', default=None,
                    help='diag weights "wq,wu" or "cart,angle,cartspeed,speed"')
    ap.add_argument('--r', type=float, default=1.0)
    ap.add_argument('--u0', type=float, default=1.0)
    ap.add_argument('--links-only', action='store_true',
                    help='perturb only the link speeds (cart speed 0)')
    ap.add_argument('--tol', type=float, default=1e-10)
    ap.add_argument('--t-end', type=float, default=10.0)
    ap.add_argument('--iters', type=int, default=14)
    ap.add_argument('--methods', default='Radau,odeint')
    ap.add_argument('--json', default=None)
    ap.add_argument('--budget', type=float, default=60.0,
                    help='CPU seconds per simulation (search commands)')
    a = ap.parse_args()
    if a.check:
        cmd_check(a)
    res = None
    if a.cmd == 'seed':
        res = cmd_seed(a)
    elif a.cmd == 'scale':
        res = cmd_scale(a)
    elif a.cmd == 'weights':
        res = cmd_weights(a)
    elif a.cmd == 'validate':
        res = cmd_validate(a)
    if a.json and res is not None:
        with open(a.json, 'w') as fh:
            json.dump(res, fh, indent=1)


if __name__ == '__main__':
    main()
