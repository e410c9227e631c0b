#!/bin/bash
# A real SIGTERM: riprap must finish its step, write a checkpoint and exit with code 3;
# 'set resume = true' must then finish the run with the same CSV rows (wall times and
# iteration counts aside, values to 1e-8) as a run that was never interrupted.
set -u
riprap="$1"
source "$(dirname "$0")/../enter_scratch_dir.sh"
cat > scene.prm <<'PRM'
set dimension = 2
subsection simulation
  set end time = 0.4
  set time step = 0.002
  set resume = RESUME
end
subsection mesh
  set box = 0, 0 : 1, 1
  set repetitions = 8, 8
  set initial refinement = 1
  subsection boundary 0
    set condition = wall
  end
  subsection boundary 1
    set condition = wall
  end
  subsection boundary 2
    set condition = wall
  end
  subsection boundary 3
    set condition = inlet
    set velocity = 1; 0
  end
end
subsection fluid
  set density = 1
  set viscosity = 0.01
  set linear tolerance = 1e-12
end
subsection output
  set directory = OUT
end
PRM
sed 's/RESUME/false/; s/OUT/full/' scene.prm > full.prm
sed 's/RESUME/false/; s/OUT/split/' scene.prm > first.prm
sed 's/RESUME/true/; s/OUT/split/' scene.prm > second.prm

"$riprap" full.prm > full.log 2>&1 || { echo "FAILED: the full run"; exit 1; }
"$riprap" first.prm > first.log 2>&1 &
pid=$!
# Interrupt once the run is under way (some rows written), not at once.
for _ in $(seq 1 200); do
  [ -f split/time_series.csv ] && [ "$(wc -l < split/time_series.csv)" -gt 20 ] && break
  sleep 0.05
done
kill -TERM $pid
wait $pid
code=$?
if [ $code -ne 3 ]; then
  echo "FAILED: the interrupted run exited with $code, expected 3"; cat first.log; exit 1
fi
[ -f split/latest ] || { echo "FAILED: no checkpoint after SIGTERM"; exit 1; }
interrupted_rows=$(($(wc -l < split/time_series.csv) - 1))
"$riprap" second.prm > second.log 2>&1 || { echo "FAILED: the resumed run"; cat second.log; exit 1; }
# Compare all columns but wall_per_step (column 12) and iteration counts (9-11), to
# solver tolerance: the resumed run rebuilds the preconditioners the other one kept.
cut -d, -f1-8 full/time_series.csv > full.csv
cut -d, -f1-8 split/time_series.csv > split.csv
if ! numdiff -q -s ',\n' -r 1e-8 -a 1e-12 full.csv split.csv > diff.txt; then
  echo "FAILED: the CSV rows differ"; numdiff -s ',\n' -r 1e-8 -a 1e-12 full.csv split.csv | head; exit 1
fi
echo "ok: interrupted after $interrupted_rows rows, resumed, $(($(wc -l < full/time_series.csv) - 1)) rows identical"
