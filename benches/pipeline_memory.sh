#!/usr/bin/env bash
# Time and peak memory (max RSS) of the whole `pydy-gen --links N -o DIR` pipeline (derive,
# compile to IR, emit, format and write the crate), one process per n so that each peak is
# its own. Prints a Markdown table: wall and CPU (user + system) time, peak RSS, the size of
# the written src/lib.rs, and the phase times of `pydy-gen -v` (wall, from the start).
# PYDY_THREADS=1 runs the compiler and the emitter on one thread.
# Usage: benches/pipeline_memory.sh [N ...]   (default: 10 20 50 100 200)
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q --bin pydy-gen
ns=("$@"); [ ${#ns[@]} -gt 0 ] || ns=(10 20 50 100 200)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "| n | wall | CPU | peak RSS | lib.rs | derived at | compiled at |"
echo "|---|---|---|---|---|---|---|"
for n in "${ns[@]}"; do
  out=$( { /usr/bin/time -v target/release/pydy-gen -v --links "$n" --max-links "$((n > 100 ? n : 100))" \
           -o "$tmp/crate_$n" --force; } 2>&1 )
  wall=$(echo "$out" | awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, t, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + t[i]; printf "%.2f s", s}')
  cpu=$(echo "$out" | awk -F': ' '/User time/ {u = $2} /System time/ {s = $2} END {printf "%.2f s", u + s}')
  rss=$(echo "$out" | awk -F': ' '/Maximum resident set size/ {printf "%.0f MB", $2 / 1000}')
  size=$(stat -c %s "$tmp/crate_$n/src/lib.rs" | awk '{printf "%.1f MB", $1 / 1e6}')
  derived=$(echo "$out" | awk -F'[][]' '/derived:/ {gsub(/ /, "", $2); print $2}')
  compiled=$(echo "$out" | awk -F'[][]' '/compiled to IR/ {gsub(/ /, "", $2); print $2}')
  echo "| $n | $wall | $cpu | $rss | $size | $derived | $compiled |"
  rm -rf "$tmp/crate_$n"
done
