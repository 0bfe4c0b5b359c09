#!/usr/bin/env bash
# Regenerate the SymPy reference values of the general model files (models/*.toml that are
# not first-version `[system]` files) into tests/data/models/NAME.reference.json, with the
# executable meaning of the format (tools/model_sympy.py, SymPy 1.14). Not needed at test
# time; the JSON files are committed.
#   tools/make_model_refs.sh              # every general model
#   tools/make_model_refs.sh four_bar     # only these (names without .toml)
# MODEL_SYMPY overrides the script's location. The Whipple bicycle takes about 4 minutes;
# BICYCLE_SPEEDS="0 3 8" also writes whipple_bicycle_vV.reference.json (linearization only,
# --cases 0) at those speeds, as committed (about 4 minutes each).
set -euo pipefail
cd "$(dirname "$0")/.."
script=${MODEL_SYMPY:-tools/model_sympy.py}
mkdir -p tests/data/models
if [ $# -gt 0 ]; then
  files=(); for n in "$@"; do files+=("models/$n.toml"); done
else
  files=(models/*.toml)
fi
for f in "${files[@]}"; do
  if grep -q '^\[system\]' "$f"; then continue; fi
  n=$(basename "$f" .toml)
  start=$(date +%s.%N)
  python3 "$script" "$f" --cases 6 --seed 3 --out "tests/data/models/$n.reference.json"
  printf '%-32s %7.1f s\n' "$n" "$(echo "$(date +%s.%N) - $start" | bc)"
done
for v in ${BICYCLE_SPEEDS:-}; do
  start=$(date +%s.%N)
  python3 "$script" models/whipple_bicycle.toml --cases 0 --param "v=$v" \
    --out "tests/data/models/whipple_bicycle_v$v.reference.json"
  printf '%-32s %7.1f s\n' "whipple_bicycle v=$v" "$(echo "$(date +%s.%N) - $start" | bc)"
done
