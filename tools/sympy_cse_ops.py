#!/usr/bin/env python3
"""SymPy's operation count of M_full and F_full after one joint `cse`, for model files.

Builds each model with the shared executable meaning of the format (model_sympy.py,
KanesMethod; MODEL_SYMPY overrides its location), substitutes the kinematic differential
equations as model_sympy.py does for its numbers, runs `sympy.cse` on [M_full, F_full]
together and counts `count_ops` over the replacements and the reduced matrices. Prints
one JSON object {model: {"ops": N, "sympy": version, "seconds": s}}; with --out, merges it
into that file (tests/data/sympy_cse_ops.json, read by the op-count test and by
`pydy-gen stats`).

  tools/sympy_cse_ops.py models/rolling_disc.toml models/gimbal_zxy.toml \
      --out tests/data/sympy_cse_ops.json
"""
import argparse
import importlib.util
import json
import os
import sys
import time
import tomllib

import sympy as sm


def load_meaning():
    path = os.environ.get('MODEL_SYMPY', os.path.join(os.path.dirname(os.path.abspath(__file__)), 'model_sympy.py'))
    spec = importlib.util.spec_from_file_location('model_sympy', path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def ops(meaning, path):
    with open(path, 'rb') as fh:
        doc = tomllib.load(fh)
    t0 = time.perf_counter()
    m = meaning.Model(doc, {})
    kd = m.kane.kindiffdict()
    mats = [sm.Matrix(m.kane.mass_matrix_full).subs(kd), sm.Matrix(m.kane.forcing_full).subs(kd)]
    repl, reduced = sm.cse(mats)
    n = sum(sm.count_ops(e) for _, e in repl) + sum(sm.count_ops(e) for e in reduced)
    return doc['name'], int(n), time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('models', nargs='+')
    ap.add_argument('--out')
    a = ap.parse_args()
    meaning = load_meaning()
    result = {}
    for f in a.models:
        name, n, s = ops(meaning, f)
        result[name] = {'ops': n, 'sympy': sm.__version__, 'seconds': round(s, 1)}
        print('%-28s %8d ops  (%.1f s)' % (name, n, s), file=sys.stderr)
    if a.out:
        old = {}
        if os.path.exists(a.out):
            with open(a.out) as fh:
                old = json.load(fh)
        old.update(result)
        with open(a.out, 'w') as fh:
            json.dump(dict(sorted(old.items())), fh, indent=1)
            fh.write('\n')
    print(json.dumps(result))


if __name__ == '__main__':
    main()
