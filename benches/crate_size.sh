#!/usr/bin/env bash
# Size and `cargo build --release` time of the generated seed crate for subsets of the
# contract (`pydy-gen --links N --functions LIST`), beside the whole contract, in one run:
# what a user who needs only some functions generates and waits for. One fresh target
# directory per crate (the crates have no dependencies, so that is the crate's own build).
# Prints a Markdown table: the source size in bytes (every file under src/), the build's
# wall and CPU time. Targets (issue 22) for the n = 100 subsets: < 1 MB, < 10 s.
# Each LIST is a --functions value, or `all` for the whole contract; the default lists are
# `rhs`, `rhs,rhs_jacobian_x` when this pydy-gen has `rhs_jacobian_x`, and `all`.
# PYDY_GEN=/path/to/pydy-gen uses that binary (default: build target/release/pydy-gen).
# Usage: benches/crate_size.sh [N [LIST ...]]   (default N: 100)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -z "${PYDY_GEN:-}" ]; then
  cargo build --release -q --bin pydy-gen
  PYDY_GEN=target/release/pydy-gen
fi
n=${1:-100}
shift || true
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
lists=("$@")
if [ ${#lists[@]} -eq 0 ]; then
  lists=(rhs)
  if "$PYDY_GEN" -q --links 1 --functions rhs_jacobian_x -o "$tmp/probe" >/dev/null 2>&1; then
    lists+=(rhs,rhs_jacobian_x)
  fi
  lists+=(all)
fi
echo "| n | functions | source (bytes) | build wall | build CPU |"
echo "|---|---|---:|---:|---:|"
for list in "${lists[@]}"; do
  dir="$tmp/crate"
  if [ "$list" = all ]; then
    "$PYDY_GEN" -q --links "$n" --max-links "$((n > 100 ? n : 100))" -o "$dir" >/dev/null
  else
    "$PYDY_GEN" -q --links "$n" --max-links "$((n > 100 ? n : 100))" --functions "$list" -o "$dir" >/dev/null
  fi
  bytes=$(find "$dir/src" -type f -printf '%s\n' | awk '{s += $1} END {print s}')
  out=$( { /usr/bin/time -v cargo build --release -q --manifest-path "$dir/Cargo.toml" \
           --target-dir "$tmp/target"; } 2>&1 )
  wall=$(echo "$out" | awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, t, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + t[i]; printf "%.1f s", s}')
  cpu=$(echo "$out" | awk -F': ' '/User time/ {u = $2} /System time/ {s = $2} END {printf "%.1f s", u + s}')
  echo "| $n | \`$list\` | $bytes | $wall | $cpu |"
  rm -rf "$dir" "$tmp/target"
done
