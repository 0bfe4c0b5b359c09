#!/usr/bin/env bash
# benches/compare/compare.sh -- SymPy/PyDy/python-control vs pydy-rs, same machine, one run.
#
# Usage:
#   benches/compare/compare.sh --setup      create benches/compare/.venv and pip-install
#                                           sympy==1.14.0 numpy scipy control pydy cython
#   benches/compare/compare.sh [options]    run the comparison and print a table of medians
#     --python-only | --rust-only           run one side only
#     --quick                               one repetition per Python timing, 3 per CLI timing
#     --reps N                              repetitions of each CLI command (default 5)
#     --no-bench                            skip `cargo bench` (rhs of pydy-rs then n/a)
#
# What is timed (medians; ratios are python / pydy-rs):
#   derive   n = 5, 10, 15  SymPy KanesMethod.kanes_equations  vs  pydy-gen eom --links N --format text
#   linearize+lqr  n = 5    kane.linearize + control.lqr(ones, 1) vs  pydy-gen lqr --links 5
#   rhs      n = 5, 10      lambdify(cse=True) + numpy solve, and PyDy's ODEFunctionGenerator
#                           (cython backend if it builds, else lambdify; the table says which)
#                           vs criterion's median for rhs/N (cargo bench -p pydy --bench eval)
#   closed_loop_sim n = 5   odeint, seed closed loop (Q = ones, R = 1, u0 = 1), 1000 points
#                           vs pydy-gen simulate --links 5 --lqr --json F
# CLI timings are wall-clock medians of repeated process runs of target/release/pydy-gen with
# the median of `pydy-gen --help` (process start-up) subtracted.  A Rust step that fails prints
# "n/a: <reason>" and the rest still runs.  Not part of the test command (.ci/run).
# Environment: PYTHON overrides the interpreter (default: .venv/bin/python, else python3);
# PYDY_GEN=/path/to/pydy-gen uses that binary instead of building target/release/pydy-gen.
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="$here/.venv"

setup() {
    python3 -m venv "$venv" || { echo "python3 -m venv failed" >&2; exit 1; }
    "$venv/bin/pip" install --upgrade pip >/dev/null
    "$venv/bin/pip" install 'sympy==1.14.0' numpy scipy control pydy cython || exit 1
    "$venv/bin/python" -c 'import sympy, numpy, scipy, control, pydy; print("ok: sympy", sympy.__version__, "pydy", pydy.__version__, "control", control.__version__)'
}

py_side=1 rs_side=1 quick="" reps=5 bench=1
while [ $# -gt 0 ]; do
    case "$1" in
        --setup) setup; exit 0 ;;
        --python-only) rs_side=0 ;;
        --rust-only) py_side=0 ;;
        --quick) quick="--quick"; reps=3 ;;
        --reps) reps="$2"; shift ;;
        --no-bench) bench=0 ;;
        -h|--help) sed -n '2,25p' "$0"; exit 0 ;;
        *) echo "unknown option $1" >&2; exit 2 ;;
    esac
    shift
done

py="${PYTHON:-}"
if [ -z "$py" ]; then
    if [ -x "$venv/bin/python" ]; then py="$venv/bin/python"; else
        py=python3; echo "# no $venv (run --setup); using $(command -v python3)" >&2; fi
fi
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
: > "$out/py.jsonl"; : > "$out/rs.jsonl"

if [ "$py_side" = 1 ]; then
    echo "# python side ($py) ..." >&2
    "$py" "$here/py_bench.py" $quick | tee "$out/py.jsonl" >&2
fi

if [ "$rs_side" = 1 ]; then
    echo "# rust side ..." >&2
    bin="${PYDY_GEN:-$root/target/release/pydy-gen}"
    if [ -n "${PYDY_GEN:-}" ]; then
        :
    elif ! (cd "$root" && cargo build --release -p pydy --bin pydy-gen >&2); then
        echo "# n/a: cargo build --release failed" >&2
        bin="/nonexistent/pydy-gen"
    fi
    crit=()
    if [ "$bench" = 1 ]; then
        if (cd "$root" && cargo bench -p pydy --bench eval -- 'rhs/' >&2); then
            crit=(--criterion "$root/target/criterion")
        else
            echo "# n/a: cargo bench -p pydy --bench eval failed" >&2
            crit=(--criterion "/nonexistent")
        fi
    fi
    python3 "$here/rust_bench.py" --bin "$bin" --reps "$reps" "${crit[@]}" | tee "$out/rs.jsonl" >&2
    if [ -x "$here/cbench.sh" ] && command -v gcc >/dev/null; then
        echo "# C baseline (SymPy cse -> C, what PyDy's Cython backend compiles):"
        "$here/cbench.sh" 5 10 || echo "# n/a: cbench.sh failed"
    fi
fi

python3 "$here/report.py" "$out/py.jsonl" "$out/rs.jsonl"
