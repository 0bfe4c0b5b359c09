"""Check pydy-codegen's SymPy-syntax printing against SymPy's own derivation.

Reads JSON from stdin: {"n": N, "exprs": {"M": [[...]], "F": [...], "fr": [...], "frstar": [...]}}
with every entry printed by `Context::print(e, Style::Sympy)`. Each string is parsed with
`sympify` (dynamic symbols as functions of t), then compared with the entry of SymPy 1.x's
own `KanesMethod` result for the seed (seed_model.py, a copy of the reference script) at
random numeric points, at 30 digits. Exits non-zero with a message on any mismatch.
"""
import json
import random
import sys

import sympy as sm
from sympy.physics.mechanics import dynamicsymbols

from seed_model import derive

data = json.load(sys.stdin)
n = data["n"]
d = derive(n)
kane = d["kane"]
t = d["t"]
ours = data["exprs"]
theirs = {
    "M": kane.mass_matrix,
    "F": kane.forcing,
    "fr": d["fr"],
    "frstar": d["frstar"],
}
q, u, f = d["q"], d["u"], d["f"]
names = {str(s): s for s in [d["g"], t] + d["m"] + d["l"]}
names.update({str(x.func): x.func for x in q + u + [f]})
names["Derivative"] = sm.Derivative

rng = random.Random(1)
points = []
for _ in range(3):
    vals = {}
    for s in [d["g"]] + d["m"] + d["l"]:
        vals[s] = sm.Float(rng.uniform(0.2, 2.0), 30)
    # Replace derivatives before functions.
    for x in q + u:
        vals[x.diff(t)] = sm.Float(rng.uniform(-2, 2), 30)
    for x in q + u + [f]:
        vals[x] = sm.Float(rng.uniform(-2, 2), 30)
    points.append(vals)


def num(e, vals):
    derivs = {k: v for k, v in vals.items() if isinstance(k, sm.Derivative)}
    rest = {k: v for k, v in vals.items() if not isinstance(k, sm.Derivative)}
    return sm.N(e.subs(derivs).subs(rest), 30)


bad = 0
count = 0
for key, theirs_m in theirs.items():
    rows = ours[key]
    flat_ours = [x for r in rows for x in (r if isinstance(r, list) else [r])]
    flat_theirs = list(theirs_m)
    assert len(flat_ours) == len(flat_theirs), (key, len(flat_ours), len(flat_theirs))
    for i, (s, e) in enumerate(zip(flat_ours, flat_theirs)):
        parsed = sm.sympify(s, locals=names)
        for vals in points:
            a, b = num(parsed, vals), num(e, vals)
            count += 1
            if abs(a - b) > sm.Float("1e-20") * max(1, abs(b)):
                bad += 1
                print(f"{key}[{i}]: ours {a} != sympy {b}\n  ours: {s}", file=sys.stderr)
if bad:
    sys.exit(1)
print(f"ok: {count} comparisons")
