#!/bin/bash
# A scene of particles only, stopped by 'interrupt after steps' (exit code 3, a
# checkpoint written), then resumed: the CSV rows must be those of a run that was never
# interrupted (wall time aside), on 1 rank and on 2.
set -u
riprap="$1"
scene="$2"
source "$(dirname "$0")/../enter_scratch_dir.sh"
# The shared falling-rocks scene, with this test's restart and output settings added.
sed 's|^  set end time = 0.2$|  set end time = 0.2\n  set resume = RESUME\n  set interrupt after steps = INTERRUPT|' \
  "$scene" > scene.prm
cat >> scene.prm <<'PRM'
subsection output
  set directory = OUT
  set every = 0.05
  set time series every = 0.005
end
PRM
failures=0
for ranks in 1 2; do
  run=("$riprap")
  [ "$ranks" -gt 1 ] && run=(mpirun -np "$ranks" "$riprap")
  sed "s/RESUME/false/; s/INTERRUPT/0/; s/OUT/full$ranks/" scene.prm > full.prm
  sed "s/RESUME/false/; s/INTERRUPT/1000/; s/OUT/split$ranks/" scene.prm > first.prm
  sed "s/RESUME/true/; s/INTERRUPT/0/; s/OUT/split$ranks/" scene.prm > second.prm
  "${run[@]}" full.prm > full.log 2>&1 || { echo "FAILED ($ranks): the full run"; cat full.log; exit 1; }
  "${run[@]}" first.prm > first.log 2>&1
  code=$?
  if [ $code -ne 3 ]; then
    echo "FAILED ($ranks): the interrupted run exited with $code, expected 3"; cat first.log; exit 1
  fi
  "${run[@]}" second.prm > second.log 2>&1 || { echo "FAILED ($ranks): the resumed run"; cat second.log; exit 1; }
  # All columns but wall_per_step (the 12th).
  cut -d, -f1-11 "full$ranks/time_series.csv" > full.csv
  cut -d, -f1-11 "split$ranks/time_series.csv" > split.csv
  if ! numdiff -q -s ',\n' -r 1e-12 -a 1e-15 full.csv split.csv > /dev/null; then
    echo "FAILED ($ranks): the CSV rows differ"; numdiff -s ',\n' -r 1e-12 -a 1e-15 full.csv split.csv | head
    failures=$((failures + 1))
  elif ! cmp -s "full$ranks/clumps.pvd" "split$ranks/clumps.pvd"; then
    echo "FAILED ($ranks): the clump series differ"; failures=$((failures + 1))
  else
    echo "ok ($ranks ranks): interrupted after 1000 steps, resumed, $(($(wc -l < full.csv) - 1)) rows identical"
  fi
done
exit $failures
