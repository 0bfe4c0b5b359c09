#!/usr/bin/env python3
"""SymPy's operation count of M_full and F_full after one joint `cse`, for model files.

Builds each model with the shared executable meaning of the format (model_sympy.py,
KanesMethod; MODEL_SYMPY overrides its location), substitutes the kinematic differential
equations as model_sympy.py does for its numbers, runs `sympy.cse` on [M_full, F_full]
together and counts the operations of the replacements and the reduced matrices as our
emitter would write them (`emitted_ops`: the rule of `OpCounts` in codegen/src/ir/stats.rs,
so that "ops" compares like for like with `pydy-gen stats`' joint count; SymPy's own
`count_ops`, which counts `q1(t)` as a call and a Rational as a division, is kept as
"count_ops"). Prints one JSON object
{model: {"ops": N, "count_ops": C, "sympy": version, "seconds": s}}; with --out, merges it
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
from sympy.core.function import AppliedUndef


def load_meaning():
    path = os.environ.get('MODEL_SYMPY', os.path.join(os.path.dirname(os.path.abspath(__file__)), 'model_sympy.py'))
    spec = importlib.util.spec_from_file_location('model_sympy', path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def pow_chain(k):
    """Multiplications in `ir/powers.rs`'s chain for x^k (repeated squaring)."""
    if k <= 1:
        return 0
    return 1 + pow_chain(k // 2 if k % 2 == 0 else k - 1)


def power_cost(k):
    """x^|k| as the emitter writes it: a multiplication chain up to 8, else one `powi`."""
    k = abs(k)
    return pow_chain(k) if k <= 8 else 1


def unit_negative(t):
    """`t` is `-(something)` with coefficient exactly -1 (its sign costs a negation unless a
    sum turns it into a subtraction)."""
    return not t.is_Number and t.as_coeff_Mul()[0] == -1


def emitted_ops(e):
    """Operations of `e` written as straight-line code by our emitter, counted as `OpCounts`
    counts our programs (codegen/src/ir/stats.rs): each `+ - * /`, negation and function call
    is one. Free: numbers (folded to f64: SymPy's count_ops counts a Rational as a DIV),
    symbols, and coordinates, speeds and their derivatives (`q1(t)`: inputs; count_ops counts
    each as a call). x^k for integer 2 <= |k| <= 8 is the multiplication chain of
    `ir/powers.rs` (count_ops: one POW), a negative power a division, a half-integer power a
    `sqrt` (count_ops: DIV + POW). A sum of n terms is n - 1 additions or subtractions, plus
    one negation when every term is -1 times something; a numeric coefficient other than +-1
    is one multiplication."""
    if e.is_Number or e.is_Symbol or e.is_NumberSymbol or isinstance(e, (AppliedUndef, sm.Derivative)):
        return 0
    if e.is_Add:
        terms = e.args
        n = len(terms) - 1 + int(all(unit_negative(t) for t in terms))
        return n + sum(emitted_ops(-t if unit_negative(t) else t) for t in terms)
    if e.is_Mul:
        coeff, factors = e.as_coeff_mul()
        num = [f for f in factors if not (f.is_Pow and f.exp.is_negative)]
        den = [1 / f for f in factors if f.is_Pow and f.exp.is_negative]
        n = sum(emitted_ops(f) for f in num + den)
        n += max(len(num) - 1, 0) + max(len(den) - 1, 0) + int(bool(den))
        if num and coeff == -1:
            n += 1
        elif abs(coeff) != 1 and (num or not den):
            n += 1
        return n
    if e.is_Pow:
        b, k = e.args
        if k.is_Integer:
            return emitted_ops(b) + power_cost(int(k)) + int(bool(k < 0))
        if k.is_Rational and k.q == 2:
            return emitted_ops(b) + 1 + power_cost(int(k.p)) + int(bool(k < 0))
        return emitted_ops(b) + emitted_ops(k) + 1
    if isinstance(e, (sm.Max, sm.Min)):
        return len(e.args) - 1 + sum(emitted_ops(a) for a in e.args)
    if isinstance(e, sm.Function):
        return 1 + sum(emitted_ops(a) for a in e.args)
    raise ValueError('no op-count rule for %s' % type(e).__name__)


def ops(meaning, path):
    with open(path, 'rb') as fh:
        doc = tomllib.load(fh)
    t0 = time.perf_counter()
    m = meaning.Model(doc, {})
    kd = m.kane.kindiffdict()
    mats = [sm.Matrix(m.kane.mass_matrix_full).subs(kd), sm.Matrix(m.kane.forcing_full).subs(kd)]
    repl, reduced = sm.cse(mats)
    exprs = [e for _, e in repl] + [x for r in reduced for x in r]
    n = sum(emitted_ops(e) for e in exprs)
    own = sum(sm.count_ops(e) for e in exprs)
    return doc['name'], int(n), int(own), time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('models', nargs='+')
    ap.add_argument('--out')
    a = ap.parse_args()
    meaning = load_meaning()
    result = {}
    for f in a.models:
        name, n, own, s = ops(meaning, f)
        result[name] = {'ops': n, 'count_ops': own, 'sympy': sm.__version__, 'seconds': round(s, 1)}
        print('%-28s %8d ops  (count_ops %d, %.1f s)' % (name, n, own, s), file=sys.stderr)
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
