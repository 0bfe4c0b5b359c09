"""Check the SymPy printing of abs, sign, heaviside, min and max, and their derivatives.

Reads JSON from stdin: {"cases": [{"text": T, "sympy": S, "dx": DX, "dy": DY}, ...]} where T
is an expression as pydy-codegen prints it in the model language (Style::Text), S the same
expression printed for SymPy (Style::Sympy), and DX, DY its derivatives with respect to x
and y taken by pydy-codegen, printed for SymPy. The meaning of T is the model file's:
tools/model_sympy.py's SCALAR_FUNCS, with x and y real. Each S must sympify to T's meaning,
and DX, DY to SymPy's own derivatives of it, at 30 digits at random points (away from every
switch with probability 1, where SymPy's DiracDelta terms vanish). Exits non-zero on any
mismatch.
"""
import json
import os
import random
import sys

import sympy as sm
from sympy.parsing.sympy_parser import auto_number, parse_expr, rationalize

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "..", "tools"))
from model_sympy import SCALAR_FUNCS  # noqa: E402

x, y = sm.symbols("x y", real=True)
names = {"x": x, "y": y}
sympy_names = dict(names, Abs=sm.Abs, sign=sm.sign, Heaviside=sm.Heaviside, Min=sm.Min,
                   Max=sm.Max)
data = json.load(sys.stdin)
rng = random.Random(7)
points = [{x: sm.Float(rng.uniform(-2, 2), 30), y: sm.Float(rng.uniform(-2, 2), 30)}
          for _ in range(6)]
bad = count = 0
for case in data["cases"]:
    meaning = parse_expr(case["text"], local_dict=dict(SCALAR_FUNCS, **names),
                         transformations=(auto_number, rationalize))
    want = {"sympy": meaning, "dx": sm.diff(meaning, x), "dy": sm.diff(meaning, y)}
    for key, theirs in want.items():
        ours = sm.sympify(case[key], locals=sympy_names)
        for p in points:
            a = sm.N(ours.subs(p), 30)
            b = sm.N(theirs.subs(p), 30)
            count += 1
            if not (abs(a - b) <= sm.Float("1e-25") * max(1, abs(b))):
                bad += 1
                print(f"{case['text']} [{key}]: ours {a} ({case[key]}) != sympy {b} ({theirs})",
                      file=sys.stderr)
if bad:
    sys.exit(1)
print(f"ok: {count} comparisons")
