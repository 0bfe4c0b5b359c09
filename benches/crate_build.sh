#!/usr/bin/env bash
# Time and peak memory of `cargo build --release` of the generated seed crate, one fresh
# target directory per n (what a user who runs `pydy-gen --links N -o DIR` and then builds
# the crate waits for). Prints a Markdown table: wall and CPU (user + system) time and the
# peak RSS of the build, and the size of the generated src/lib.rs.
# PYDY_GEN=/path/to/an/older/pydy-gen generates the crates with that binary instead (a
# baseline to compare with in the same session).
# Usage: benches/crate_build.sh [N ...]   (default: 20 50 100)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -z "${PYDY_GEN:-}" ]; then
  cargo build --release -q --bin pydy-gen
  PYDY_GEN=target/release/pydy-gen
fi
ns=("$@"); [ ${#ns[@]} -gt 0 ] || ns=(20 50 100)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "| n | build wall | build CPU | peak RSS | lib.rs |"
echo "|---|---|---|---|---|"
for n in "${ns[@]}"; do
  "$PYDY_GEN" -q --links "$n" --max-links "$((n > 100 ? n : 100))" -o "$tmp/crate_$n" >/dev/null
  out=$( { /usr/bin/time -v cargo build --release -q --manifest-path "$tmp/crate_$n/Cargo.toml" \
           --target-dir "$tmp/target_$n"; } 2>&1 )
  wall=$(echo "$out" | awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, t, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + t[i]; printf "%.1f s", s}')
  cpu=$(echo "$out" | awk -F': ' '/User time/ {u = $2} /System time/ {s = $2} END {printf "%.1f s", u + s}')
  rss=$(echo "$out" | awk -F': ' '/Maximum resident set size/ {printf "%.0f MB", $2 / 1000}')
  size=$(stat -c %s "$tmp/crate_$n/src/lib.rs" | awk '{printf "%.1f MB", $1 / 1e6}')
  echo "| $n | $wall | $cpu | $rss | $size |"
  rm -rf "$tmp/crate_$n" "$tmp/target_$n"
done
