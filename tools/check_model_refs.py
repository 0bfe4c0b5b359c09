#!/usr/bin/env python3
"""check_model_refs.py -- check the committed model references against their sources.

For each general model in models/ (references in tests/data/models/), compare the reference
values with what the originating SymPy test asserts (closed-form right-hand sides, stated
matrices, numeric values at stated states) or, for the project's own gimbal_zxy, with an
independent Newton-Euler formulation. Run by hand (needs sympy 1.14, mpmath, numpy):

    python3 tools/check_model_refs.py [NAME ...]

Some checks rebuild a model with the shared script (model_sympy.py, location overridable by
MODEL_SYMPY) to evaluate it at the test's own states. Exit status 1 if any check fails.
Not used at test time.
"""
import json
import math
import os
import sys
import tomllib

import mpmath as mp
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCRIPT = os.environ.get('MODEL_SYMPY', os.path.join(ROOT, 'tools', 'model_sympy.py'))
SHARED = os.path.join(ROOT, 'tests', 'data', 'shared_examples')  # copies of the design's example references
sys.path.insert(0, os.path.dirname(SCRIPT))

FAILED = []


def ref(name, suffix=''):
    with open(os.path.join(ROOT, 'tests/data/models', name + suffix + '.reference.json')) as fh:
        return json.load(fh)


def model(name, **over):
    import model_sympy
    with open(os.path.join(ROOT, 'models', name + '.toml'), 'rb') as fh:
        doc = tomllib.load(fh)
    m = model_sympy.Model(doc, over)
    m.numeric()
    return m


def check(name, what, err, tol):
    ok = err <= tol
    print('%-30s %-58s %9.2e (tol %.0e) %s' % (name, what, err, tol, 'ok' if ok else 'FAIL'))
    if not ok:
        FAILED.append((name, what))


def maxabs(a, b):
    return float(np.max(np.abs(np.asarray(a, dtype=float) - np.asarray(b, dtype=float)))) if np.size(a) else 0.0


def eig_abs_max(lin):
    return max((math.hypot(*e) for e in lin['eigenvalues']), default=0.0)


# ---- unconstrained ---------------------------------------------------------------------------
def one_dof():
    d = ref('one_dof')
    p = d['parameters']
    m, c, k = p['m'], p['c'], p['k']
    err = max(abs(cs['xdot'][1] - (-(k * cs['q'][0] + c * cs['u'][0]) / m)) for cs in d['cases'])
    check('one_dof', "u' = -(k q + c u)/m at the reference states", err, 1e-14)
    check('one_dof', 'A = [[0, 1], [-k/m, -c/m]]', maxabs(d['linearization']['A'], [[0, 1], [-k / m, -c / m]]), 1e-14)


def two_dof():
    d = ref('two_dof')
    p = d['parameters']
    m, c1, c2, k1, k2 = (p[n] for n in ('m', 'c1', 'c2', 'k1', 'k2'))
    err = 0.0
    for cs in d['cases']:
        (q1, q2), (u1, u2) = cs['q'], cs['u']
        exp = [u1, u2, (-k1 * q1 - c1 * u1 + k2 * q2 + c2 * u2) / m,
               (k1 * q1 + c1 * u1 - 2 * k2 * q2 - 2 * c2 * u2) / m]
        err = max(err, maxabs(cs['xdot'], exp))
    check('two_dof', "xdot = test's rhs (scaled kinematics) at the reference states", err, 1e-14)


def pendulum():
    d = ref('pendulum')
    p = d['parameters']
    err = max(abs(cs['xdot'][1] + p['g'] / p['l'] * math.sin(cs['q'][0])) for cs in d['cases'])
    check('pendulum', "u' = -(g/l) sin q at the reference states", err, 1e-14)


def rolling_disc():
    d = ref('rolling_disc')
    p = d['parameters']
    r, g = p['r'], p['g']
    err = 0.0
    for cs in d['cases']:
        q1, q2, q3 = cs['q']
        u1, u2, u3 = cs['u']
        exp = [(6 * u2 * u3 * r - u3 ** 2 * r * math.tan(q2) + 4 * g * math.sin(q2)) / (5 * r),
               -2 * u1 * u3 / 3, u1 * (-2 * u2 + u3 * math.tan(q2))]
        err = max(err, maxabs(cs['xdot'][3:], exp))
    check('rolling_disc', "u' = test_rolling_disc's closed form at the ref. states", err, 1e-13)
    check('rolling_disc', 'all eigenvalues 0 at u2 = 1/sqrt(3), r = g = m = 1', eig_abs_max(d['linearization']), 1e-12)
    sh = json.load(open(os.path.join(SHARED, 'rolling_disc.reference.json')))
    same = all(sh[k] == d[k] for k in sh if k != 'generator')
    check('rolling_disc', 'identical to the shared example reference', 0.0 if same else 1.0, 0.0)


def cart_pendulum_2_general():
    d = ref('cart_pendulum_2_general')
    sh = json.load(open(os.path.join(SHARED, 'cart_pendulum_2.reference.json')))
    same = all(sh[k] == d[k] for k in sh if k not in ('generator', 'model'))
    check('cart_pendulum_2_general', 'identical to the shared example reference', 0.0 if same else 1.0, 0.0)


def parallel_axis():
    d = ref('parallel_axis')
    p = d['parameters']
    err = max(abs(cs['mass_matrix_full'][3][3] - p['Iz']) for cs in d['cases'])
    check('parallel_axis', 'M_full[3][3] = Iz (inertia about the hinge)', err, 1e-15)
    # independent: Lagrange for cart + pendulum with hinge inertia Iz (planar, angle -q2)
    err = 0.0
    for cs in d['cases']:
        q1, q2 = cs['q']
        u1, u2 = cs['u']
        F = cs['r'][0]
        a, mA, mC, Iz, k, ls, g = (p[n] for n in ('a', 'mA', 'mC', 'Iz', 'k', 'ls', 'g'))
        # Ao = (q1 + a sin q2, a cos q2): T = (mA+mC) u1^2/2 + mA a cos(q2) u1 u2 + Iz u2^2/2
        M = np.array([[mA + mC, mA * a * math.cos(q2)], [mA * a * math.cos(q2), Iz]])
        f = np.array([F - k * (q1 - ls) + mA * a * math.sin(q2) * u2 ** 2, mA * g * a * math.sin(q2)])
        err = max(err, maxabs(cs['xdot'][2:], np.linalg.solve(M, f)))
    check('parallel_axis', "u' = hand-written Lagrange equations at the ref. states", err, 1e-13)


def double_pendulum_spring_damper():
    d = ref('double_pendulum_spring_damper')
    p = d['parameters']
    l, m, sig, de = p['l'], p['m'], p['sigma'], p['delta']
    em = ef = 0.0
    for cs in d['cases']:
        q1, q2 = cs['q']
        u1, u2 = cs['u']
        M = [[2 * m * l ** 2, m * l ** 2 * math.cos(q2)], [m * l ** 2 * math.cos(q2), m * l ** 2]]
        f = [m * l ** 2 * math.sin(q2) * u2 ** 2 + sig * q2 + de * (u2 - u1),
             -m * l ** 2 * math.sin(q2) * u1 ** 2 - sig * q2 - de * (u2 - u1)]
        em, ef = max(em, maxabs(cs['mass_matrix'], M)), max(ef, maxabs(cs['forcing'], f))
    check('double_pendulum_spring_damper', "M = test_kane4's mass_matrix_expected", em, 1e-14)
    check('double_pendulum_spring_damper', "f = test_kane4's forcing_matrix_expected", ef, 1e-14)


def multi_mass_spring_damper():
    d = ref('multi_mass_spring_damper')
    p = d['parameters']
    m = [p['m0'], p['m1'], p['m2']]
    k = [p['k0'], p['k1'], p['k2']]
    c = [p['c0'], p['c1'], p['c2']]
    M = [[m[0] + m[1] + m[2], m[1] + m[2], m[2]], [m[1] + m[2], m[1] + m[2], m[2]], [m[2], m[2], m[2]]]
    em = ef = 0.0
    for cs in d['cases']:
        x, v, fin = cs['q'], cs['u'], cs['r']
        f = [-k[i] * x[i] - c[i] * v[i] + sum(m[j] * p['g'] + fin[j] for j in range(i, 3)) for i in range(3)]
        em, ef = max(em, maxabs(cs['mass_matrix'], M)), max(ef, maxabs(cs['forcing'], f))
    check('multi_mass_spring_damper', "M = test_models' mass matrix (n = 3)", em, 1e-15)
    check('multi_mass_spring_damper', 'f = -k x - c v + sum below (m g + f): models.py', ef, 1e-13)
    lin = d['linearization']
    xs = [(m[0] + m[1] + m[2]) * p['g'] / k[0], (m[1] + m[2]) * p['g'] / k[1], m[2] * p['g'] / k[2]]
    check('multi_mass_spring_damper', 'operating point = static deflection', maxabs(lin['q'], xs), 1e-15)
    check('multi_mass_spring_damper', 'stable: max Re(eig) < 0', max(e[0] for e in lin['eigenvalues']) + 1e-3, 1e-3)


def gimbal_zxy():
    import sympy as sm
    from sympy.physics.mechanics import ReferenceFrame
    d = ref('gimbal_zxy')
    p = d['parameters']
    # (1) the kinematic equations are SymPy's own Z-X-Y body-fixed angular velocity
    mdl = model('gimbal_zxy')
    q = mdl.q
    N = ReferenceFrame('N')
    B = N.orientnew('B', 'Body', q, 'ZXY')
    w = B.ang_vel_in(N)
    w_from_map = [sm.simplify(w.dot(e).subs(mdl.qd_map)) for e in (B.x, B.y, B.z)]
    err = max(abs(sm.N((wm - ui).subs({q[0]: 0.3, q[1]: -0.4, q[2]: 0.7, mdl.u[0]: 0.2, mdl.u[1]: -1.1, mdl.u[2]: 0.5})))
              for wm, ui in zip(w_from_map, mdl.u))
    check('gimbal_zxy', "kinematics = SymPy Body('ZXY') angular velocity", float(err), 1e-14)
    # (2) Euler's equations about the fixed pivot, in B: I_O w' + w x I_O w = r x m g + T
    m, dd, g = p['m'], p['d'], p['g']
    IG = np.array([[p['Ixx'], p['Ixy'], p['Izx']], [p['Ixy'], p['Iyy'], p['Iyz']], [p['Izx'], p['Iyz'], p['Izz']]])
    rG = np.array([0.0, 0.0, -dd])
    IO = IG + m * (rG @ rG * np.eye(3) - np.outer(rG, rG))
    err = 0.0
    for cs in d['cases']:
        q1, q2, q3 = cs['q']
        wv = np.array(cs['u'])
        # N.z in B for body ZXY: R = Rz(q1) Rx(q2) Ry(q3); N.z components in B = third row of R
        Rz = np.array([[math.cos(q1), -math.sin(q1), 0], [math.sin(q1), math.cos(q1), 0], [0, 0, 1]])
        Rx = np.array([[1, 0, 0], [0, math.cos(q2), -math.sin(q2)], [0, math.sin(q2), math.cos(q2)]])
        Ry = np.array([[math.cos(q3), 0, math.sin(q3)], [0, 1, 0], [-math.sin(q3), 0, math.cos(q3)]])
        nz = (Rz @ Rx @ Ry)[2, :]
        tau = np.cross(rG, -m * g * nz) + np.array(cs['r'])
        wd = np.linalg.solve(IO, tau - np.cross(wv, IO @ wv))
        err = max(err, maxabs(cs['xdot'][3:], wd))
    check('gimbal_zxy', "u' = Euler's equations about the pivot (numpy)", err, 1e-13)
    lin = d['linearization']
    check('gimbal_zxy', 'hanging: eigenvalues on the imaginary axis', max(abs(e[0]) for e in lin['eigenvalues']), 1e-12)


# ---- constrained -----------------------------------------------------------------------------
def rolling_disc_dependent():
    d = ref('rolling_disc_dependent')
    mdl = model('rolling_disc_dependent')
    pv = mdl.param_values()  # the test's (g, r, m) = (9.81, 0.26, 3.43)
    tests = [((0.3, 0.1, 1.97, -0.35, 2.27), (-0.2, 1.3, 0.15),
              [0.126603940595934, 0.215942571601660, 1.28736069604936, 0.319764288376543,
               0.0989146857254898, -0.925848952664489, -0.0181350656532944, 2.91695398184589,
               -0.00992793421754526, 0.0412861634829171]),
             ((3.97, -0.28, 8.2, -0.35, 2.27), (-0.25, -2.2, 0.62),
              [0.0259159090798597, 0.668041660387416, -2.19283799213811, 0.385441810852219,
               0.420109283790573, 1.45030568179066, -0.0110924422400793, -8.35617840186040,
               -0.154098542632173, -0.146102664410010])]
    for i, (qv, uv, exp) in enumerate(tests):
        qv = [mp.mpf(repr(x)) for x in qv]
        uv = [mp.mpf(repr(x)) for x in uv]
        q, u = mdl.complete(qv, uv, [], 0, pv, qv)
        xd = mdl.xdot(q, u, [], 0, pv)
        check('rolling_disc_dependent', "xdot = test_kane5's expected, state %d" % (i + 1),
              maxabs([float(xd[j]) for j in range(10)], exp), 1e-10)
    lin = d['linearization']
    p = d['parameters']
    s = math.sqrt(4 * p['g'] / (5 * p['r']))
    ev = sorted(e[0] for e in lin['eigenvalues'])
    check('rolling_disc_dependent', 'upright at rest: eigenvalues +-sqrt(4g/5r), rest 0',
          maxabs(ev, [-s] + [0.0] * 6 + [s]) + max(abs(e[1]) for e in lin['eigenvalues']), 1e-12)
    check('rolling_disc_dependent', 'velocity residual at the reference states',
          max(max(abs(x) for x in cs['velocity_residual']) for cs in d['cases']), 1e-14)


def rolling_disc_nonminimal():
    d = ref('rolling_disc_nonminimal')
    lin = d['linearization']
    w = 1 / math.sqrt(3)   # q3' at the operating point; q1 = 0
    s1, c1 = 0.0, 1.0
    A_sol = [[0, 0, 0, 0, 0, 0, 0, 1],
             [0, 0, 0, 0, 0, 1, 0, 0],
             [0, 0, 0, 0, 0, 0, 1, 0],
             [s1 * w, 0, 0, 0, 0, -s1, -c1, 0],
             [-c1 * w, 0, 0, 0, 0, c1, -s1, 0],
             [0, 4 / 5, 0, 0, 0, 0, 0, 6 * w / 5],
             [0, 0, 0, 0, 0, 0, 0, 0],
             [0, 0, 0, 0, 0, -2 * w, 0, 0]]
    check('rolling_disc_nonminimal', "A = test_linearize's A_sol (q1 = 0, q3' = 1/sqrt 3)", maxabs(lin['A'], A_sol), 1e-14)
    check('rolling_disc_nonminimal', 'all eigenvalues 0 at the critical speed', eig_abs_max(lin), 1e-12)
    check('rolling_disc_nonminimal', 'operating point q6 = -r cos q2 = -1', abs(lin['q'][5] + 1), 1e-15)
    err = max(max(abs(x) for x in cs['configuration_residual'] + cs['velocity_residual']) for cs in d['cases'])
    check('rolling_disc_nonminimal', 'constraint residuals at the reference states', err, 1e-14)


def four_bar():
    d = ref('four_bar')
    mdl = model('four_bar')
    pv = mdl.param_values()   # the test's p_vals
    q = [mp.mpf(x) for x in ('2.1', '0.6655470375077588', '2.527408138024188')]
    u = [mp.mpf(x) for x in ('0.2', '-0.17963733938852067', '0.1309060540601612')]
    a = q + u + [0] + pv
    M = mdl.f_M(*a)
    f = mdl.f_F(*a)
    Mt = [[3.452709815256506e+01, 7.003948798374735e+00, -4.939690970641498e+00],
          [-2.203792703880936e-14, 2.071702479957077e-01, 2.842917573033711e-01],
          [-1.300000000000123e-01, -8.836934896046506e-03, 1.864891330060847e-01]]
    ft = [-0.031211821321648, -0.00066022608181, 0.001813559741243]
    Mv = [[float(M[i, j]) for j in range(3)] for i in range(3)]
    fv = [float(f[i, 0]) for i in range(3)]
    check('four_bar', "M = the test's mass_check at its state (abs, as the test)", maxabs(Mv, Mt), 1e-10)
    check('four_bar', "f = the test's forcing_check at its state (abs)", maxabs(fv, ft), 1e-10)
    check('four_bar', "u' from M, f = from the test's M, f (rel)",
          maxabs(np.linalg.solve(Mv, fv), np.linalg.solve(Mt, ft)) / np.max(np.abs(np.linalg.solve(Mt, ft))), 1e-9)
    fc = mdl.f_fc(*a)
    fvr = mdl.f_fv(*a)
    check('four_bar', "the test's state satisfies the loop (position, velocity)",
          max(abs(float(fc[i, 0])) for i in range(2)) + max(abs(float(fvr[i, 0])) for i in range(2)), 1e-13)
    err = max(max(abs(x) for x in cs['configuration_residual'] + cs['velocity_residual']) for cs in d['cases'])
    check('four_bar', 'constraint residuals at the reference states', err, 1e-14)
    # the reference states lie on the test's assembly branch: q2 decreases with q1 there
    # (0.666 at 2.1, 1.078 at 1.6; see the continuation in the file header)
    br = all(0.0 < cs['q'][1] < 2.2 and 1.5 < cs['q'][2] < 3.1 for cs in d['cases'])
    check('four_bar', "reference states on the test's assembly branch", 0.0 if br else 1.0, 0.0)


def two_wheeled_cart_incline():
    d = ref('two_wheeled_cart_incline')
    p = d['parameters']
    R, Mg, e, f, th, a, b, mA, mB, IA, J, K = (p[n] for n in ('R', 'M', 'e', 'f', 'theta', 'a', 'b', 'mA', 'mB', 'IA', 'J', 'K'))
    Mg *= p['g']
    M11 = IA + 2 * J * b ** 2 / R ** 2 + 2 * K + mA * a ** 2 + 2 * mB * b ** 2
    M22 = mA + 2 * mB + 2 * J / R ** 2
    err = 0.0
    for cs in d['cases']:
        q1 = cs['q'][0]
        u1, u2 = cs['u'][:2]
        Q1, Q2, Q3 = cs['r']
        # generalized active forces (weight at S* = e A.y, force at Q = f A.y - R A.x)
        F1 = Mg * e * math.sin(th) * math.cos(q1) + f * Q3
        F2 = Mg * math.sin(th) * math.sin(q1) + Q2
        exp = [(F1 - mA * a * u1 * u2) / M11, (F2 + mA * a * u1 ** 2) / M22]
        err = max(err, maxabs(cs['xdot'][3:5], exp))
    check('two_wheeled_cart_incline', "u1', u2' = test_kane2's Fr* (and hand Fr) at ref. states", err, 1e-13)
    err = max(max(abs(x) for x in cs['velocity_residual']) for cs in d['cases'])
    check('two_wheeled_cart_incline', 'velocity residual at the reference states', err, 1e-14)
    lin = d['linearization']
    mdl = model('two_wheeled_cart_incline')
    pv = mdl.param_values()
    q, u = mdl.complete([mp.mpf(x) for x in lin['q']], [0, 0], [mp.mpf(x) for x in lin['r']], 0, pv, lin['q'])
    xd = mdl.xdot(q, u, [mp.mpf(x) for x in lin['r']], 0, pv)
    check('two_wheeled_cart_incline', 'operating point is an equilibrium (|xdot|)', max(abs(float(x)) for x in xd), 1e-14)


MEIJAARD_M = np.array([[80.81722, 2.31941332208709], [2.31941332208709, 0.29784188199686]])


def whipple_bicycle():
    mj = json.load(open(os.path.join(ROOT, 'tests/data/bicycle_meijaard.json')))
    for suffix in ('_v0', '_v3', '', '_v8'):
        path = os.path.join(ROOT, 'tests/data/models', 'whipple_bicycle' + suffix + '.reference.json')
        if not os.path.exists(path):
            print('whipple_bicycle: %s missing (skipped)' % os.path.basename(path))
            continue
        d = ref('whipple_bicycle', suffix)
        v = d['parameters']['v']
        lin = d['linearization']
        ev = sorted(lin['eigenvalues'], key=lambda z: (z[0], z[1]))
        nz = [z for z in ev if math.hypot(*z) > 1e-9]
        zs = [z for z in ev if math.hypot(*z) <= 1e-9]
        if v == 0:
            exp = sorted([[x, 0.0] for x in mj['v0']])
        else:
            s = mj['by_speed'][str(int(v))]
            exp = sorted([[s['weave'][0], -s['weave'][1]], [s['weave'][0], s['weave'][1]],
                          [s['capsize'], 0.0], [s['castor'], 0.0]])
        ok = len(nz) == 4 and len(zs) == 2
        err = maxabs(sorted(nz), exp) if ok else 1.0
        check('whipple_bicycle', 'v = %g: 4 eigenvalues = Meijaard Table 2, 2 zero' % v, err, 1e-12)
        # test_kane3's A (lean, steer, lean rate, steer rate rows/columns of [q1 q2 q5 u2 u3 u5])
        Res = [[0, 0, 1.0, 0], [0, 0, 0, 1.0],
               [9.48977444677355, -0.891197738059089 * v ** 2 - 0.571523173729245, -0.105522449805691 * v, -0.330515398992311 * v],
               [11.7194768719633, -1.97171508499972 * v ** 2 + 30.9087533932407, 3.67680523332152 * v, -3.08486552743311 * v]]
        A = np.array(lin['A'])[np.ix_([1, 2, 3, 5], [1, 2, 3, 5])]
        check('whipple_bicycle', "v = %g: lean/steer block of A = test_kane3's Res" % v, maxabs(A, Res), 1e-12)
        # lean and steer torques: accelerations = Meijaard's M^-1
        B = np.array(lin['B'])[[3, 5], :]
        check('whipple_bicycle', 'v = %g: B rows (u2, u5) = inv(M) of Meijaard (A 1)' % v,
              maxabs(B, np.linalg.inv(MEIJAARD_M)), 1e-12)
        check('whipple_bicycle', 'v = %g: u3 = v / rR, u6 = v / rF at the operating point' % v,
              maxabs([lin['u'][1], lin['u'][5]], [v / 0.3, v / 0.35]), 1e-12)
        if d['cases']:
            err = max(max(abs(x) for x in cs['configuration_residual'] + cs['velocity_residual']) for cs in d['cases'])
            check('whipple_bicycle', 'constraint residuals at the reference states', err, 1e-13)


ALL = [one_dof, two_dof, pendulum, rolling_disc, parallel_axis, double_pendulum_spring_damper,
       multi_mass_spring_damper, gimbal_zxy, cart_pendulum_2_general, rolling_disc_dependent,
       rolling_disc_nonminimal, four_bar, two_wheeled_cart_incline, whipple_bicycle]

if __name__ == '__main__':
    want = set(sys.argv[1:])
    for fn in ALL:
        if not want or fn.__name__ in want:
            fn()
    print('%d check(s) failed' % len(FAILED) if FAILED else 'all checks passed')
    sys.exit(1 if FAILED else 0)
