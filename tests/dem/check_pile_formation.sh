#!/bin/bash
# The paper's rock pile formed from scratch in its two stages
# (parameter_files/rock_pile/fill.prm, then settle.prm from fill's final state): the
# settle stage's own checks assert the pile at rest in the bands of the paper's shape
# (exit code 2 when one is outside). Also: the shipped states are the ones these scenes
# produce (the wave scene starts from pile_state.csv).
set -u
riprap="$1"
scenes="$2"
source "$(dirname "$0")/../enter_scratch_dir.sh"
mkdir fill settle
filled="$PWD/fill/results/clump_state.csv"
(cd fill && "$riprap" "$scenes/fill.prm" > log 2>&1) || { echo "FAILED: fill.prm"; tail fill/log; exit 1; }
(cd settle && "$riprap" "$scenes/settle.prm" \
  --set "particles/insertion pile/file = $filled" > log 2>&1)
code=$?
grep '^check ' settle/log
[ $code -eq 0 ] || { echo "FAILED: settle.prm exited with $code"; exit 1; }
# Line 1 names the time; the clumps must agree to 1e-9 with the shipped states.
for pair in "fill/results/clump_state.csv filled_state.csv" "settle/results/clump_state.csv pile_state.csv"; do
  set -- $pair
  tail -n +2 "$1" > produced.csv
  tail -n +2 "$scenes/$2" > shipped.csv
  if ! numdiff -q -s ',\n' -a 1e-9 -r 0 produced.csv shipped.csv > /dev/null; then
    echo "FAILED: $1 differs from the shipped $2 (rerun scripts/validate_dem --install)"; exit 1
  fi
done
echo "ok: the pile formed in the paper's bands, as shipped"
