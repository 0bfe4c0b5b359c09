#!/usr/bin/env python3
"""aux_sympy.py -- constraint forces of a model file by SymPy's auxiliary speeds.

The reference for `[constraint_forces]` (docs/model-format.md): the model is built by
model_sympy.py's Model (the executable meaning of the file), once as it is and once with an
auxiliary speed ua_k along each direction d_k added to the named point's velocity the moment
it is set (so that every velocity derived from it, by v2pt or from a position, carries it, as
`P.set_vel(N, v + ua1*d1 + ...)` in a SymPy script does). Then

    KanesMethod(N, q_ind, u_ind, kd_eqs, ..., u_auxiliary=[ua...]).kanes_equations(bodies, loads)

gives `auxiliary_eqs` = F_aux + F*_aux at ua = ua' = 0, without the unknown force; the force R
the constraint exerts on the bodies beyond the point satisfies R.d_k + auxiliary_eqs[k] = 0.
At random consistent states (drawn as model_sympy.py draws them) the accelerations u' come
from the plain model's M_full^-1 F_full, and R.d_k = -auxiliary_eqs[k] is printed as JSON with
the state, at 30 significant digits rounded to binary64.

Usage:
  python3 aux_sympy.py MODEL.toml [--cases 5] [--seed 7] [--out FILE]
"""
import argparse
import json
import os
import random
import sys
import tomllib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import mpmath as mp  # noqa: E402
import sympy as sm  # noqa: E402
from sympy.physics.mechanics import KanesMethod, Point, dynamicsymbols  # noqa: E402

import model_sympy  # noqa: E402
from model_sympy import Model, ModelError, T  # noqa: E402


class AuxModel(Model):
    """The model with the auxiliary speeds of `forces` [(name, point, [direction], [ua])]."""

    def __init__(self, doc, overrides, forces):
        self.aux_forces = forces
        self.aux_done = set()
        original = Point.set_vel
        model = self

        def set_vel(pt, frame, value):
            original(pt, frame, value)
            if frame is not getattr(model, 'N', None):
                return
            for name, point, dirs, uas in model.aux_forces:
                if pt.name != point or name in model.aux_done:
                    continue
                model.aux_done.add(name)
                v = pt.vel(frame)
                for d, ua in zip(dirs, uas):
                    v = v + ua * model.vector(d, 'constraint_forces.%s directions' % name)
                original(pt, frame, v)

        Point.set_vel = set_vel
        try:
            super().__init__(doc, overrides)
        finally:
            Point.set_vel = original
        for name, point, _, _ in forces:
            if name not in self.aux_done:
                model_sympy.fail('constraint_forces.%s: point %s has no velocity' % (name, point))

    def auxiliary_eqs(self):
        uas = [ua for f in self.aux_forces for ua in f[3]]
        kw = dict(q_ind=self.q_ind, u_ind=self.u_ind, kd_eqs=self.kd, u_auxiliary=uas)
        if self.q_dep:
            kw.update(q_dependent=self.q_dep, configuration_constraints=self.f_c)
        if self.u_dep:
            kw.update(u_dependent=self.u_dep, velocity_constraints=self.f_v,
                      constraint_solver='CRAMER')
        km = KanesMethod(self.N, **kw)
        km.kanes_equations(self.bodies, self.loads)
        return km.auxiliary_eqs, km.kindiffdict()


def forces_of(doc):
    out, k = [], 0
    for name, e in doc.get('constraint_forces', {}).items():
        dirs = list(e['directions'])
        uas = [dynamicsymbols('ua%d' % (k + i)) for i in range(len(dirs))]
        k += len(dirs)
        out.append((name, e['point'], dirs, uas))
    if not out:
        model_sympy.fail('the model has no [constraint_forces]')
    return out


def run(a, doc):
    forces = forces_of(doc)
    plain = Model(doc)
    plain.numeric()
    aux = AuxModel(doc, None, forces)
    eqs, kd = aux.auxiliary_eqs()
    udot = [u.diff(T) for u in plain.u]
    args = plain.q + plain.u + udot + plain.rsyms + [T] + plain.psyms
    dummies = sm.symbols('_a0:%d' % len(args))
    rep = dict(zip(args, dummies))
    f_aux = sm.lambdify(dummies, sm.Matrix(eqs).subs(kd).xreplace(rep), modules='mpmath', cse=True)
    rng = random.Random(a.seed)
    p = plain.param_values()
    q_op, _, _, _ = plain.op_point()
    f = float
    names = ['%s[%d]' % (name, i) for name, _, dirs, _ in forces for i in range(len(dirs))]
    cases = []
    for _ in range(a.cases):
        qi = [q_op[i] + mp.mpf(repr(rng.uniform(-1, 1))) for i in range(len(plain.q_ind))]
        ui = [mp.mpf(repr(rng.uniform(-1, 1))) for _ in plain.u_ind]
        r = [mp.mpf(repr(rng.uniform(-1, 1))) for _ in plain.rsyms]
        t = mp.mpf(repr(rng.uniform(0, 1)))
        q, u = plain.complete(qi, ui, r, t, p, q_op)
        xd = plain.xdot(q, u, r, t, p)
        ud = [xd[len(q) + i] for i in range(len(u))]
        v = f_aux(*(q + u + ud + r + [t] + p))
        cases.append({
            't': f(t), 'q': [f(x) for x in q], 'u': [f(x) for x in u], 'r': [f(x) for x in r],
            'udot': [f(x) for x in ud],
            'forces': [f(-v[i, 0]) for i in range(v.rows)],
        })
    return {
        'schema_version': 1, 'model': plain.name,
        'generator': 'aux_sympy.py (sympy %s, KanesMethod u_auxiliary)' % sm.__version__,
        'parameters': {s.name: f(x) for s, x in zip(plain.psyms, p)},
        'coordinates': [s.name for s in plain.q], 'speeds': [s.name for s in plain.u],
        'inputs': plain.inputs, 'names': names,
        'constraint_forces': [{'name': n, 'point': pt, 'directions': d}
                              for n, pt, d, _ in forces],
        'cases': cases,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('model')
    ap.add_argument('--cases', type=int, default=5)
    ap.add_argument('--seed', type=int, default=7)
    ap.add_argument('--out')
    a = ap.parse_args()
    with open(a.model, 'rb') as fh:
        doc = tomllib.load(fh)
    try:
        out = run(a, doc)
    except ModelError as e:
        print('aux_sympy: %s: %s' % (a.model, e), file=sys.stderr)
        sys.exit(2)
    text = json.dumps(out, indent=1)
    if a.out:
        with open(a.out, 'w') as fh:
            fh.write(text + '\n')
    else:
        print(text)


if __name__ == '__main__':
    main()
