"""Read `pydy-gen eom --format sympy` back with SymPy and compare it with `pydy-gen eval`.

Usage: check_eom_sympy.py SCRIPT.py CASES.json [--exec] [--same-as PLAIN.py]

* Every expression of SCRIPT.py is parsed by `sympify` one line at a time: the header
  (imports, symbols) is run, each shared subexpression `xK = ...` is sympified with the
  earlier names as plain symbols and evaluated at each case at 30 digits, and so is every
  row of `mass_matrix` and `forcing`. CASES.json is {"names": {"params", "q", "u", "r"},
  "cases": [{"params", "q", "u", "r", "t", "mass_matrix", "forcing"}]} with `eval`'s results;
  the printed matrices must agree with them to 1e-12 relative to each matrix's largest entry.
* --exec also runs SCRIPT.py as Python: its matrices must contain no Float (rationals are
  exact) and agree with the line-by-line reading at the cases.
* --same-as PLAIN.py: the matrices of SCRIPT.py (run as Python) equal those of PLAIN.py
  exactly (simplify of the difference is 0): the CSE'd form is the plain form.
Exits non-zero with a message on any mismatch.
"""
import json
import re
import sys

import sympy as sm

DEF = re.compile(r"^(x+\d+) = (.*)$")
TOL = 1e-12


def read(path):
    header, defs, mats, cur = [], [], {}, None
    for line in open(path).read().splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        if cur is not None:
            if line == "])":
                mats[cur[0]] = cur[1]
                cur = None
            else:
                cur[1].append(line.strip().rstrip(","))
            continue
        m = DEF.match(line)
        if m:
            defs.append((m.group(1), m.group(2)))
        elif line.endswith(" = Matrix(["):
            cur = (line[: -len(" = Matrix([")], [])
        else:
            header.append(line)
    return header, defs, mats


def main():
    script, cases_path = sys.argv[1], sys.argv[2]
    data = json.load(open(cases_path))
    header, defs, mats = read(script)
    ns = {}
    for line in header:
        exec(line, ns)
    t = ns["t"]
    local = {k: v for k, v in ns.items() if not k.startswith("__")}
    names = data["names"]

    def point(c):
        vals = {t: sm.Float(repr(c["t"]), 30)}
        for n, v in zip(names["params"], c["params"]):
            vals[ns[n]] = sm.Float(repr(v), 30)
        for key in ("q", "u", "r"):
            for n, v in zip(names[key], c[key]):
                vals[ns[n](t)] = sm.Float(repr(v), 30)
        return vals

    points = [point(c) for c in data["cases"]]
    for name, rhs in defs:
        e = sm.sympify(rhs, locals=local)
        sym = sm.Symbol(name)
        local[name] = sym
        for vals in points:
            vals[sym] = e.xreplace(vals)
    parsed = {}
    for key in ("mass_matrix", "forcing"):
        rows = [sm.sympify(r, locals=local) for r in mats[key]]
        parsed[key] = rows
        for c, vals in zip(data["cases"], points):
            got = [float(sm.N(x.xreplace(vals), 30)) for row in rows for x in row]
            want = [x for row in c[key] for x in (row if isinstance(row, list) else [row])]
            if len(got) != len(want):
                sys.exit("%s: %d entries printed, %d evaluated" % (key, len(got), len(want)))
            scale = max([1e-300] + [abs(x) for x in want])
            err = max([0.0] + [abs(a - b) for a, b in zip(got, want)]) / scale
            if not err < TOL:
                sys.exit("%s: printed vs eval relative error %.3e" % (key, err))
    if "--exec" in sys.argv or "--same-as" in sys.argv:
        run = {}
        exec(open(script).read(), run)
        for key in ("mass_matrix", "forcing"):
            m = run[key]
            if m.atoms(sm.Float):
                sys.exit("%s: Float atoms under exec: %s" % (key, m.atoms(sm.Float)))
            for vals, c in zip(points, data["cases"]):
                a = [float(sm.N(x.xreplace(vals), 30)) for x in m]
                b = [float(sm.N(x.xreplace(vals), 30)) for row in parsed[key] for x in row]
                scale = max([1e-300] + [abs(x) for x in b])
                if max([0.0] + [abs(x - y) for x, y in zip(a, b)]) / scale > 1e-25:
                    sys.exit("%s: exec and sympify disagree" % key)
        if "--same-as" in sys.argv:
            plain = {}
            exec(open(sys.argv[sys.argv.index("--same-as") + 1]).read(), plain)
            for key in ("fr", "frstar", "mass_matrix", "forcing"):
                d = (run[key] - plain[key]).applyfunc(sm.simplify)
                if d != sm.zeros(*d.shape):
                    sys.exit("%s: the CSE'd form differs from the plain form: %s" % (key, d))
    print("ok %d definitions" % len(defs))


main()
