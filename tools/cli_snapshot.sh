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
  run "$name.crate" -q "${src[@]}" -o crate
  run "$name.eom" eom "${src[@]}"
  run "$name.eom_latex" eom "${src[@]}" --format latex
  run "$name.stats" stats "${src[@]}"
  run "$name.expand" expand "${src[@]}"
  run "$name.linearize" linearize "${src[@]}"
  run "$name.lqr" lqr "${src[@]}" --rust gain.rs
  run "$name.sim" simulate "${src[@]}" --t-end 1 --points 51 --json sim.json --csv sim.csv
  run "$name.sim_lqr" simulate "${src[@]}" --lqr --t-end 1 --points 51 --json sim.json
  run "$name.animate" simulate "${src[@]}" --t-end 0.5 --points 11 --animate a.gif --html a.html --plot a.svg
  run "$name.report" report "${src[@]}" -o report
done
# a few flags that take other paths
run bicycle_sweep linearize "$root"/models/whipple_bicycle.toml --sweep v=0:10:51
run bicycle_param linearize "$root"/models/whipple_bicycle.toml --param v=7
run links_3_dense --links 3 --rhs dense -q -o crate
run links_3_subset --links 3 --functions rhs,forcing_full_jacobian_x -q -o crate
run links_2_nostd --links 2 --no-std -q -o crate
run links_2_python --links 2 --python -q -o crate
echo '{"cases": [{"q": [0, 1], "u": [0, 0], "r": [0]}]}' >"$scratch/case.json"
(cd "$scratch" && "$gen" eval --links 1 <case.json >"$out/links_1.eval.stdout" 2>"$out/links_1.eval.stderr")
echo $? >"$out/links_1.eval.status"
echo "snapshot of $(ls "$out" | wc -l) entries in $out"
