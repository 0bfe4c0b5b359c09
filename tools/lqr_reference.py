#!/usr/bin/env python3
"""lqr_reference.py -- linearization, LQR and simulation references for the
seed parameters (g=9.81, all masses 0.01/n, all lengths 1/n), n = 1..6.

Usage: python3 lqr_reference.py [--ns 1-6] [--out lqr_reference.json]

Per n it records (state x = [q0..qn, u0..un], input r = [f]):
  A, B  from kane.linearize(new_method=True, A_and_B=True,
        op_point=[equilibrium, numeric params])          ("A", "B")
  and the max abs differences to
   * the seed's approach A = M_full^-1 dF_full/dx, B = M_full^-1 dF_full/df
     evaluated at the equilibrium ("seed_jacobian")
   * kane.linearize(new_method=True, A_and_B=False, op_point=eq) -> M, A, B,
     then M^-1 A, M^-1 B with numeric params ("linearize_MAB")
  controllability matrix rank (numpy.linalg.matrix_rank, default tol) and its
  singular values; PBH test min_lam sigma_min([A - lam I, B]) (absolute and
  relative to ||[A B]||_2), numerically much better conditioned;
  K_ones  = control.lqr(A, B, ones(A.shape), 1)[0] and its closed-loop eigs;
  K_identity from scipy.linalg.solve_continuous_are(A, B, I, [[1]]):
  K = R^-1 B^T P, closed-loop eigenvalues of A - B K; plus cross-checks
  (control.lqr with Q=I, scipy CARE with Q=ones).
Simulations (scipy.integrate.odeint, rhs = numpy.linalg.solve(M_func, F_func)
with M_func/F_func from plain sympy.lambdify (cse=False) like the seed):
  closed loop: f = K_ones (x_eq - x), x0 = [0, pi/2.., 1, 1, ..],
               t = linspace(0, 10, 1000); default tolerances and
               rtol=atol=1e-10;
  open loop:   f = 0, x0 = [0, pi/2.., 1e-3, ...]; default, 1e-10 and 1e-12
               tolerances; total mechanical energy KE + sum m g y drift.
"""
import argparse
import json
import math
import time

import numpy as np
import scipy
import scipy.linalg
from scipy.integrate import odeint
import sympy as sm
import control

import os
import sys

# The seed's SymPy model (PyDy's n-link pendulum on a cart) lives with the tests.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                '..', 'codegen', 'tests', 'python'))
import seed_model as model  # noqa: E402


MXSTEP_TIGHT = 100000  # odeint mxstep for the extra rtol=atol=1e-12 runs only


def parse_ns(s):
    a, b = s.split('-') if '-' in s else (s, s)
    return list(range(int(a), int(b) + 1))


def lst(a):
    a = np.asarray(a)
    if np.iscomplexobj(a):
        return {'re': np.real(a).tolist(), 'im': np.imag(a).tolist()}
    return a.astype(float).tolist()


def sorted_eigs(ev):
    ev = np.asarray(ev, dtype=complex)
    idx = np.lexsort((np.imag(ev), np.real(ev)))
    return ev[idx]


def do_n(n, tol_list_cl, tol_list_ol):
    rec = {'n': n}
    t0 = time.perf_counter()
    d = model.derive(n)
    kane = d['kane']
    q, u, f = d['q'], d['u'], d['f']
    psyms, pnames = model.param_symbols(d)
    pvals = model.seed_params(n)
    pv = [pvals[nm] for nm in pnames]
    pnum = dict(zip(psyms, pv))
    eq = model.equilibrium_sym(d)
    x_eq = np.array(model.equilibrium(n))
    rec['params'] = pvals
    rec['x_eq'] = x_eq.tolist()
    rec['derive_s'] = round(time.perf_counter() - t0, 4)

    # --- modern linearization -------------------------------------------
    t1 = time.perf_counter()
    A_s, B_s, r = kane.linearize(new_method=True, A_and_B=True,
                                 op_point=[eq, pnum])
    rec['linearize_AB_s'] = round(time.perf_counter() - t1, 4)
    assert list(r) == [f], r
    A = np.array(A_s.evalf(), dtype=float)
    B = np.array(B_s.evalf(), dtype=float)
    rec['A'] = A.tolist()
    rec['B'] = B.tolist()

    # --- seed approach: A = M^-1 dF/dx, B = M^-1 dF/df at equilibrium -----
    kd = kane.kindiffdict()
    Mf = kane.mass_matrix_full.subs(kd)
    Ff = kane.forcing_full.subs(kd)
    sub = dict(eq)
    sub.update(pnum)
    sub[f] = 0
    M0 = np.array(Mf.subs(sub).evalf(), dtype=float)
    FA = np.array(Ff.jacobian(q + u).subs(sub).evalf(), dtype=float)
    FB = np.array(Ff.jacobian([f]).subs(sub).evalf(), dtype=float)
    F0 = np.array(Ff.subs(sub).evalf(), dtype=float)
    A2 = np.linalg.solve(M0, FA)
    B2 = np.linalg.solve(M0, FB)
    # --- kane.linearize(A_and_B=False) -> M, A, B -------------------------
    Ml, Al, Bl, _ = kane.linearize(new_method=True, A_and_B=False, op_point=eq)
    Ml = np.array(Ml.subs(pnum).evalf(), dtype=float)
    Al = np.array(Al.subs(pnum).evalf(), dtype=float)
    Bl = np.array(Bl.subs(pnum).evalf(), dtype=float)
    A3 = np.linalg.solve(Ml, Al)
    B3 = np.linalg.solve(Ml, Bl)
    rec['compare'] = {
        'F_full_at_eq_maxabs': float(np.max(np.abs(F0))),
        'seed_jacobian_maxabs_dA': float(np.max(np.abs(A - A2))),
        'seed_jacobian_maxabs_dB': float(np.max(np.abs(B - B2))),
        'linearize_MAB_maxabs_dA': float(np.max(np.abs(A - A3))),
        'linearize_MAB_maxabs_dB': float(np.max(np.abs(B - B3))),
        'max_abs_A': float(np.max(np.abs(A))),
    }
    rec['open_loop_eigs'] = lst(sorted_eigs(np.linalg.eigvals(A)))

    # --- controllability --------------------------------------------------
    C = np.asarray(control.ctrb(A, B))
    sv = np.linalg.svd(C, compute_uv=False)
    rec['ctrb_rank'] = int(np.linalg.matrix_rank(C))
    rec['ctrb_dim'] = int(A.shape[0])
    rec['ctrb_singular_values'] = sv.tolist()
    # PBH test: smallest singular value of [A - lam I, B] per eigenvalue lam
    nx_ = A.shape[0]
    pbh = []
    for lam in np.linalg.eigvals(A):
        H = np.hstack((A - lam * np.eye(nx_), B.astype(complex)))
        pbh.append(float(np.linalg.svd(H, compute_uv=False)[-1]))
    rec['pbh_min_singular_value'] = float(min(pbh))
    rec['pbh_min_singular_value_rel'] = float(min(pbh) / np.linalg.norm(
        np.hstack((A, B)), 2))

    # --- LQR ----------------------------------------------------------------
    nx = A.shape[0]
    Qones = np.ones(A.shape)
    K1, S1, E1 = control.lqr(A, B, Qones, 1)
    K1 = np.asarray(K1, dtype=float)
    rec['K_ones'] = K1.reshape(-1).tolist()
    rec['S_ones'] = np.asarray(S1).tolist()
    ecl1 = sorted_eigs(np.linalg.eigvals(A - B @ K1))
    rec['eig_cl_ones'] = lst(ecl1)
    rec['eig_cl_ones_control_E_maxabs_diff'] = float(
        np.max(np.abs(sorted_eigs(E1) - ecl1)))
    P = scipy.linalg.solve_continuous_are(A, B, np.eye(nx), np.array([[1.0]]))
    KI = (B.T @ P) / 1.0
    rec['K_identity'] = KI.reshape(-1).tolist()
    rec['P_identity'] = P.tolist()
    rec['eig_cl_identity'] = lst(sorted_eigs(np.linalg.eigvals(A - B @ KI)))
    # cross checks
    KIc = np.asarray(control.lqr(A, B, np.eye(nx), 1)[0], dtype=float)
    P1s = scipy.linalg.solve_continuous_are(A, B, Qones, np.array([[1.0]]))
    K1s = B.T @ P1s
    rec['crosscheck'] = {
        'K_identity_scipy_vs_control_maxabs': float(np.max(np.abs(KI - KIc))),
        'K_ones_control_vs_scipy_maxabs': float(np.max(np.abs(K1 - K1s))),
        'max_abs_K_ones': float(np.max(np.abs(K1))),
        'max_abs_K_identity': float(np.max(np.abs(KI))),
        'care_residual_identity_maxabs': float(np.max(np.abs(
            A.T @ P + P @ A - P @ B @ B.T @ P + np.eye(nx)))),
    }

    # --- simulation (seed's lambdify approach) -----------------------------
    xs = [sm.Dummy() for _ in q + u]
    fsym = sm.Dummy()
    rep = dict(zip(q + u, xs))
    rep[f] = fsym
    t2 = time.perf_counter()
    M_func = sm.lambdify(xs + [fsym] + psyms, Mf.xreplace(rep))
    F_func = sm.lambdify(xs + [fsym] + psyms, Ff.xreplace(rep))
    KE, PE = model.energy_exprs(d)
    E_func = sm.lambdify(xs + psyms, (KE + PE).subs(kd).xreplace(rep))
    rec['lambdify_s'] = round(time.perf_counter() - t2, 4)
    pv_arr = np.array(pv)

    def rhs_cl(x, t, args):
        uin = np.dot(K1, x_eq - x)
        arguments = np.hstack((x, uin, args))
        return np.array(np.linalg.solve(M_func(*arguments),
                                        F_func(*arguments))).T[0]

    def rhs_ol(x, t, args):
        arguments = np.hstack((x, 0.0, args))
        return np.array(np.linalg.solve(M_func(*arguments),
                                        F_func(*arguments))).T[0]

    tt = np.linspace(0, 10, 1000)
    last = tt >= 9.0
    sims = {}
    traj = {}
    x0c = np.hstack((0, np.pi / 2 * np.ones(n), np.ones(n + 1)))
    for tol in tol_list_cl:
        kw = {} if tol is None else {'rtol': tol, 'atol': tol}
        if tol is not None and tol < 1e-10:
            kw['mxstep'] = MXSTEP_TIGHT
        ts = time.perf_counter()
        cs = time.process_time()
        y, info = odeint(rhs_cl, x0c, tt, args=(pv_arr,), full_output=True,
                         **kw)
        wall = time.perf_counter() - ts
        cpu = time.process_time() - cs
        key = 'closed_loop_' + ('default_tol' if tol is None else 'tol%g' % tol)
        ok = info['message'] == 'Integration successful.'
        if not ok:
            # odeint leaves the output rows after a failure uninitialised
            sims[key] = {'x0': x0c.tolist(), 'rtol_atol': tol,
                         'mxstep': kw.get('mxstep', 'default(500)'),
                         'success': False, 'odeint_message': info['message'],
                         'wall_s': round(wall, 4), 'cpu_s': round(cpu, 4),
                         'tcur_max': float(np.max(info['tcur']))}
            continue
        sims[key] = {'success': True, 'mxstep': kw.get('mxstep', 'default(500)'),
            'x0': x0c.tolist(), 'rtol_atol': tol, 'wall_s': round(wall, 4), 'cpu_s': round(cpu, 4),
            'loadavg_1m': round(__import__('os').getloadavg()[0], 2),
            'nfe': int(info['nfe'][-1]), 'odeint_message': info['message'],
            'final_state': y[-1].tolist(),
            'max_abs_dev_last_second': float(np.max(np.abs(y[last] - x_eq))),
            'max_abs_dev_final': float(np.max(np.abs(y[-1] - x_eq))),
            'finite': bool(np.all(np.isfinite(y))),
        }
    x0o = np.hstack((0, np.pi / 2 * np.ones(n), 1e-3 * np.ones(n + 1)))
    for tol in tol_list_ol:
        kw = {} if tol is None else {'rtol': tol, 'atol': tol}
        if tol is not None and tol < 1e-10:
            kw['mxstep'] = MXSTEP_TIGHT
        ts = time.perf_counter()
        cs = time.process_time()
        y, info = odeint(rhs_ol, x0o, tt, args=(pv_arr,), full_output=True,
                         **kw)
        wall = time.perf_counter() - ts
        cpu = time.process_time() - cs
        key = 'open_loop_' + ('default_tol' if tol is None else 'tol%g' % tol)
        ok = info['message'] == 'Integration successful.'
        if not ok:
            sims[key] = {'x0': x0o.tolist(), 'rtol_atol': tol,
                         'mxstep': kw.get('mxstep', 'default(500)'),
                         'success': False, 'odeint_message': info['message'],
                         'wall_s': round(wall, 4), 'cpu_s': round(cpu, 4),
                         'tcur_max': float(np.max(info['tcur']))}
            continue
        E = np.array([E_func(*np.hstack((yy, pv_arr))) for yy in y])
        traj[key] = y
        sims[key] = {'success': True, 'mxstep': kw.get('mxstep', 'default(500)'),
            'x0': x0o.tolist(), 'rtol_atol': tol, 'wall_s': round(wall, 4), 'cpu_s': round(cpu, 4),
            'loadavg_1m': round(__import__('os').getloadavg()[0], 2),
            'nfe': int(info['nfe'][-1]), 'odeint_message': info['message'],
            'final_state': y[-1].tolist(),
            'energy_initial': float(E[0]),
            'energy_max_abs_drift': float(np.max(np.abs(E - E[0]))),
            'energy_final_drift': float(E[-1] - E[0]),
            'finite': bool(np.all(np.isfinite(y))),
        }
    # independent tight reference: solve_ivp DOP853, rtol=atol=1e-13
    from scipy.integrate import solve_ivp
    ts = time.perf_counter()
    cs = time.process_time()
    sol = solve_ivp(lambda t, x: rhs_ol(x, t, pv_arr), (0.0, 10.0), x0o,
                    method='DOP853', rtol=1e-13, atol=1e-13, t_eval=tt)
    wall = time.perf_counter() - ts
    cpu = time.process_time() - cs
    yd = sol.y.T
    Ed = np.array([E_func(*np.hstack((yy, pv_arr))) for yy in yd])
    sims['open_loop_DOP853_tol1e-13'] = {'success': bool(sol.success),
        'x0': x0o.tolist(), 'rtol_atol': 1e-13, 'wall_s': round(wall, 4), 'cpu_s': round(cpu, 4),
            'loadavg_1m': round(__import__('os').getloadavg()[0], 2),
        'nfe': int(sol.nfev), 'message': sol.message,
        'final_state': yd[-1].tolist(),
        'energy_initial': float(Ed[0]),
        'energy_max_abs_drift': float(np.max(np.abs(Ed - Ed[0]))),
        'energy_final_drift': float(Ed[-1] - Ed[0]),
        'finite': bool(np.all(np.isfinite(yd))),
    }
    ck = [100 * k - 1 for k in range(1, 11)]
    traj['open_loop_DOP853_tol1e-13'] = yd
    sims['open_loop_checkpoints'] = {
        'indices': ck, 't': [float(tt[i]) for i in ck],
        'states_DOP853_tol1e-13': [yd[i].tolist() for i in ck],
    }
    for key, lab in [('open_loop_tol1e-12', 'odeint1e-12'),
                     ('open_loop_tol1e-10', 'odeint1e-10'),
                     ('open_loop_default_tol', 'odeint_default')]:
        if key in traj:
            sims['open_loop_checkpoints']['maxabs_diff_%s_vs_DOP853_1e-13' % lab] = [
                float(np.max(np.abs(traj[key][i] - yd[i]))) for i in ck]
    if 'open_loop_tol1e-12' in traj:
        sims['open_loop_checkpoints']['states_odeint_tol1e-12'] = [
            traj['open_loop_tol1e-12'][i].tolist() for i in ck]
    if 'open_loop_tol1e-10' in traj and 'open_loop_tol1e-12' in traj:
        a_ = np.array(sims['open_loop_tol1e-10']['final_state'])
        b_ = np.array(sims['open_loop_tol1e-12']['final_state'])
        sims['open_loop_final_state_maxabs_diff_1e-10_vs_1e-12'] = float(
            np.max(np.abs(a_ - b_)))
    for a1, b1 in [('default_tol', 'tol1e-10'), ('tol1e-10', 'tol1e-12')]:
        ka, kb = 'closed_loop_' + a1, 'closed_loop_' + b1
        if sims.get(ka, {}).get('success') and sims.get(kb, {}).get('success'):
            a_ = np.array(sims[ka]['final_state'])
            b_ = np.array(sims[kb]['final_state'])
            sims['closed_loop_final_state_maxabs_diff_%s_vs_%s' % (a1, b1)] = \
                float(np.max(np.abs(a_ - b_)))
    if 'open_loop_DOP853_tol1e-13' in sims:
        for a1 in ['default_tol', 'tol1e-10', 'tol1e-12']:
            if not sims['open_loop_' + a1].get('success'):
                continue
            a_ = np.array(sims['open_loop_' + a1]['final_state'])
            b_ = np.array(sims['open_loop_DOP853_tol1e-13']['final_state'])
            sims['open_loop_final_state_maxabs_diff_%s_vs_DOP853_1e-13' % a1] = \
                float(np.max(np.abs(a_ - b_)))
    rec['simulations'] = sims
    return rec


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--ns', default='1-6')
    ap.add_argument('--out', default='lqr_reference.json')
    a = ap.parse_args()
    out = {'schema_version': 1,
           'description': 'seed-parameter linearization/LQR/simulation '
                          'references, see lqr_reference.py docstring and README.md',
           'state_order': 'x = [q0..qn, u0..un]; input f',
           'versions': {'sympy': sm.__version__, 'numpy': np.__version__,
                        'scipy': scipy.__version__,
                        'control': control.__version__},
           'cases': []}
    for n in parse_ns(a.ns):
        rec = do_n(n, [None, 1e-10, 1e-12], [None, 1e-10, 1e-12])
        out['cases'].append(rec)
        s = rec['simulations']
        print(json.dumps({'n': n, 'ctrb_rank': rec['ctrb_rank'],
                          'cmp': rec['compare'],
                          'sim_wall': {k: v['wall_s'] for k, v in s.items()
                                       if isinstance(v, dict) and 'wall_s' in v}}), flush=True)
        with open(a.out, 'w') as fh:
            json.dump(out, fh)


if __name__ == '__main__':
    main()
