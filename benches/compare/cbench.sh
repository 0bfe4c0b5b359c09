#!/usr/bin/env bash
# The C baseline for benches/eval.rs: SymPy's joint `cse` of M and F printed as C (what
# PyDy's Cython backend compiles) with a numeric Cholesky solve, timed per rhs call.
# Usage: benches/compare/cbench.sh [N ...]   (default: 1 2 5 10 20)
# Needs python3 with sympy and numpy (pip install sympy numpy) and gcc. The C program is
# written by make_cbench.py (beside this script; the seed's SymPy model is the tests' own,
# codegen/tests/python/seed_model.py).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
tools="$here"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
ns=("$@")
[ ${#ns[@]} -gt 0 ] || ns=(1 2 5 10 20)
for n in "${ns[@]}"; do
    ref=()
    if [ "$n" -gt 8 ]; then
        # The reference data covers n <= 8: time with a synthetic state (maxerr is then
        # meaningless and printed against zeros).
        python3 - "$n" "$work/ref$n.json" <<'PY'
import json, sys
n, out = int(sys.argv[1]), sys.argv[2]
params = {"g": 9.81}
params.update({f"m{i}": 0.01 / n for i in range(n + 1)})
params.update({f"l{i}": 1.0 / n for i in range(n)})
case = {"n": n, "params": params, "q": [0.1] + [1.5 + 0.01 * i for i in range(1, n + 1)],
        "u": [1.0] * (n + 1), "f": 0.25, "xdot": [0.0] * (2 * n + 2)}
json.dump({"cases": [case]}, open(out, "w"))
PY
        ref=("$work/ref$n.json")
    fi
    python3 "$tools/make_cbench.py" "$n" "$work/cb$n.c" "${ref[@]}" >/dev/null
    gcc -O2 -o "$work/cb$n" "$work/cb$n.c" -lm
    echo "n = $n: $("$work/cb$n" | tr '\n' ' ')"
done
