#!/usr/bin/env bash
# Node counts, derivation time and peak memory (max RSS) of the n-link cart pendulum's
# derivation, one process per n so that each peak is its own.
# Usage: benches/derive_memory.sh [N ...]   (default: 10 20 50 100)
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p pydy-codegen --example derive_stats
ns=("$@"); [ ${#ns[@]} -gt 0 ] || ns=(10 20 50 100)
for n in "${ns[@]}"; do
  out=$( { /usr/bin/time -v target/release/examples/derive_stats "$n"; } 2>&1 )
  echo "$out" | grep '^n ='
  echo "$out" | awk -F: '/Maximum resident set size/ {printf "        peak RSS %.1f MiB\n", $2/1024}'
done
