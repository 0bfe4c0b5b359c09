#!/usr/bin/env bash
# Runs the CLI over every shipped model (and `--links 1 2 5`) and writes everything it prints
# or writes into OUT_DIR: one file per command and model, with the exit status and stderr
# beside stdout, and every written file (crates, reports, GIFs, HTML, JSON, CSV) copied in.
# Two snapshots taken with binaries from two commits, compared with `diff -r`, show that a
# refactoring changed no output byte:
#
#   tools/cli_snapshot.sh OLD/pydy-gen /tmp/snap_old
#   tools/cli_snapshot.sh target/release/pydy-gen /tmp/snap_new
#   diff -r /tmp/snap_old /tmp/snap_new && echo identical
#
# Usage: tools/cli_snapshot.sh PYDY_GEN OUT_DIR   (run from the repository root)
set -uo pipefail
gen="$(realpath "$1")"
out="$2"
root="$(cd "$(dirname "$0")/.." && pwd)"
rm -rf "$out"
mkdir -p "$out"
out="$(realpath "$out")"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT

# run NAME CMD...: stdout, stderr and the exit status of one command, run in a fresh
# scratch directory whose files are then moved into OUT_DIR/NAME.files.
run() {
  local name="$1"
  shift
  local dir="$scratch/$name"
  mkdir -p "$dir"
  (cd "$dir" && "$gen" "$@" >"$out/$name.stdout" 2>"$out/$name.stderr" </dev/null)
  echo $? >"$out/$name.status"
  if [ -n "$(ls -A "$dir")" ]; then
    mv "$dir" "$out/$name.files"
  else
    rmdir "$dir"
  fi
}

# each model: by file, and the seed by --links
targets=()
for f in "$root"/models/*.toml; do targets+=("file:$f"); done
for n in 1 2 5; do targets+=("links:$n"); done

for t in "${targets[@]}"; do
  case "$t" in
    file:*) src=("${t#file:}"); name="$(basename "${t#file:}" .toml)" ;;
    links:*) src=(--links "${t#links:}"); name="links_${t#links:}" ;;
  esac
  # `MODEL.toml` comes before the subcommand; --links after it
  if [ "${src[0]}" = --links ]; then pre=(); post=("${src[@]}"); else pre=("${src[@]}"); post=(); fi
  run "$name.crate" -q "${pre[@]}" "${post[@]}" -o crate
  run "$name.eom" "${pre[@]}" eom "${post[@]}"
  run "$name.eom_latex" "${pre[@]}" eom "${post[@]}" --format latex
  run "$name.stats" "${pre[@]}" stats "${post[@]}"
  run "$name.expand" "${pre[@]}" expand "${post[@]}"
  run "$name.linearize" "${pre[@]}" linearize "${post[@]}"
  run "$name.lqr" "${pre[@]}" lqr "${post[@]}" --rust gain.rs
  run "$name.sim" "${pre[@]}" simulate "${post[@]}" --t-end 1 --points 51 --json sim.json --csv sim.csv
  run "$name.sim_lqr" "${pre[@]}" simulate "${post[@]}" --lqr --t-end 1 --points 51 --json sim.json
  run "$name.animate" "${pre[@]}" simulate "${post[@]}" --t-end 0.5 --points 11 --animate a.gif --html a.html --plot a.svg
  run "$name.report" "${pre[@]}" report "${post[@]}" -o report
done
# a few flags that take other paths
run bicycle_sweep "$root"/models/whipple_bicycle.toml linearize --sweep v=0:10:51
run bicycle_param "$root"/models/whipple_bicycle.toml linearize --param v=7
run links_3_dense --links 3 --rhs dense -q -o crate
run links_3_subset --links 3 --functions rhs,forcing_full_jacobian_x -q -o crate
run links_2_nostd --links 2 --no-std -q -o crate
run links_2_python --links 2 --python -q -o crate
echo '{"cases": [{"q": [0, 1], "u": [0, 0], "r": [0]}]}' >"$scratch/case.json"
(cd "$scratch" && "$gen" eval --links 1 <case.json >"$out/links_1.eval.stdout" 2>"$out/links_1.eval.stderr")
echo $? >"$out/links_1.eval.status"
echo "snapshot of $(ls "$out" | wc -l) entries in $out"
