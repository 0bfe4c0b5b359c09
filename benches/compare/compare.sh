#!/usr/bin/env bash
# Run the Rust evaluation benchmarks and the C baseline back to back (same session), and
# print rhs medians side by side. Usage: benches/compare/compare.sh [N ...] (default 1 2 5 10 20)
set -euo pipefail
cd "$(dirname "$0")/../.."
ns=("$@")
[ ${#ns[@]} -gt 0 ] || ns=(1 2 5 10 20)
cargo bench --offline -p pydy --bench eval -- --warm-up-time 1 --measurement-time 3 2>/dev/null \
    | awk '/^(rhs|mass)/ {name=$1} /time:/ {sub(/.*time: +/, ""); print "rust " name ": " $0}'
echo "rust, timed like the C baseline (best of 5):"
cargo bench --offline -p pydy --bench rhs_loop 2>/dev/null | grep rhs_ns
echo "C baseline:"
bash benches/compare/cbench.sh "${ns[@]}"
