#!/usr/bin/env bash
# benches/compare/compare.sh -- SymPy/PyDy/python-control vs pydy-rs, same machine, one run.
#
# Usage:
#   benches/compare/compare.sh --setup      create benches/compare/.venv and pip-install
#                                           sympy==1.14.0 numpy scipy control pydy cython maturin
#   benches/compare/compare.sh [options]    run the comparison and print a table of medians
#     --python-only | --rust-only           run one side only
#     --quick                               one repetition per Python timing, 3 per CLI timing
#     --reps N                              repetitions of each CLI command (default 5)
#     --no-bench                            skip `cargo bench` (rhs of pydy-rs then n/a)
#     --module-only                         only the Python-module comparison (below)
#
# What is timed (medians; ratios are python / pydy-rs):
#   derive   n = 5, 10, 15  SymPy KanesMethod.kanes_equations  vs  pydy-gen eom --links N --format text
#   linearize+lqr  n = 5    kane.linearize + control.lqr(ones, 1) vs  pydy-gen lqr --links 5
#   rhs      n = 5, 10      lambdify(cse=True) + numpy solve, and PyDy's ODEFunctionGenerator
#                           (cython backend if it builds, else lambdify; the table says which)
#                           vs criterion's median for rhs/N (cargo bench -p pydy --bench eval)
#   closed_loop_sim n = 5   odeint, seed closed loop (Q = ones, R = 1, u0 = 1), 1000 points
#                           vs pydy-gen simulate --links 5 --lqr --json F
#   python module n = 5, 10 (py_module_bench.py, needs maturin in the venv): from Python,
#                           `pydy-gen --python`'s rhs per call and rhs_batch per state
#                           (k = 1, 100, 10000) vs PyDy's Cython rhs and lambdify; and the
#                           time from `pydy-gen --python` to an importable module (maturin
#                           build --release + pip install, pyo3/numpy already compiled in
#                           target/python-bench) vs PyDy's Cython code generation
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
    "$venv/bin/pip" install 'sympy==1.14.0' numpy scipy control pydy cython maturin || exit 1
    "$venv/bin/python" -c 'import sympy, numpy, scipy, control, pydy; print("ok: sympy", sympy.__version__, "pydy", pydy.__version__, "control", control.__version__)'
}

py_side=1 rs_side=1 quick="" reps=5 bench=1 module=1
while [ $# -gt 0 ]; do
    case "$1" in
        --setup) setup; exit 0 ;;
        --python-only) rs_side=0 ;;
        --rust-only) py_side=0 ;;
        --quick) quick="--quick"; reps=3 ;;
        --reps) reps="$2"; shift ;;
        --no-bench) bench=0 ;;
        --module-only) py_side=0; rs_side=0 ;;
        -h|--help) sed -n '2,32p' "$0"; exit 0 ;;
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

# The Python module: build cart_pendulum_N with pydy-gen --python + maturin into the venv.
if [ "$module" = 1 ]; then
    echo "# python module ..." >&2
    bin="${PYDY_GEN:-$root/target/release/pydy-gen}"
    [ -x "$bin" ] || (cd "$root" && cargo build --release -p pydy --bin pydy-gen >&2)
    maturin="$(dirname "$py")/maturin"
    export CARGO_TARGET_DIR="$root/target/python-bench"
    build_module() { # N DIR: generate, build, install; prints nothing on success
        "$bin" -q --links "$1" --python -o "$2" --force \
            && (cd "$2" && "$maturin" build --release --quiet -i "$py" -o "$2/wheels" >&2) \
            && "$py" -m pip install --quiet --no-deps --force-reinstall "$2"/wheels/*.whl \
            && "$py" -c "import cart_pendulum_$1"
    }
    if [ ! -x "$maturin" ]; then
        echo "# n/a: no maturin next to $py (run --setup)" >&2
    elif build_module 5 "$out/warm5"; then  # compiles pyo3 and numpy once, untimed
        : > "$out/build.jsonl"
        for n in 5 10; do
            t0=$(date +%s.%N)
            if build_module "$n" "$out/timed$n"; then
                t1=$(date +%s.%N)
                echo "{\"n\": $n, \"build_s\": $(python3 -c "print($t1 - $t0)")}" >> "$out/build.jsonl"
            else
                echo "# n/a: building the module for n = $n failed" >&2
            fi
        done
        (cd "$here" && "$py" "$here/py_module_bench.py" --ns 5,10 --build-times "$out/build.jsonl")
    else
        echo "# n/a: building the n = 5 module failed" >&2
    fi
fi
