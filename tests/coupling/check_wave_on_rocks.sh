#!/bin/bash
# The small wave scene (tests/scenes/wave_on_rocks.prm, clumps in a two-phase surge)
# three ways: on 2 ranks; on 1 rank; on 2 ranks stopped by 'interrupt after steps'
# (exit code 3, a checkpoint with the particles' state) and resumed. Each must pass the
# scene's own checks, and the CSV rows of the last two must match the first's: the
# fluid's, the water's and the clumps' columns, to the tolerance given below.
set -u
riprap="$1"
scene="$2"
source "$(dirname "$0")/../enter_scratch_dir.sh"
cp -r "$(dirname "$scene")/wave_on_rocks" .
sed 's|^  set initial time step = 1e-4$|  set initial time step = 1e-4\n  set resume = RESUME\n  set interrupt after steps = INTERRUPT|' \
  "$scene" | sed 's|^  set directory = results$|  set directory = OUT|' > scene.prm
sed "s/RESUME/false/; s/INTERRUPT/0/; s/OUT/two/" scene.prm > two.prm
sed "s/RESUME/false/; s/INTERRUPT/0/; s/OUT/one/" scene.prm > one.prm
sed "s/RESUME/false/; s/INTERRUPT/60/; s/OUT/split/" scene.prm > first.prm
sed "s/RESUME/true/; s/INTERRUPT/0/; s/OUT/split/" scene.prm > second.prm
mpirun -np 2 "$riprap" two.prm > two.log 2>&1 || { echo "FAILED: 2 ranks"; tail two.log; exit 1; }
"$riprap" one.prm > one.log 2>&1 || { echo "FAILED: 1 rank"; tail one.log; exit 1; }
mpirun -np 2 "$riprap" first.prm > first.log 2>&1
code=$?
[ $code -eq 3 ] || { echo "FAILED: the interrupted run exited with $code, expected 3"; tail first.log; exit 1; }
mpirun -np 2 "$riprap" second.prm > second.log 2>&1 || { echo "FAILED: the resumed run"; tail second.log; exit 1; }
python3 - <<'PY'
import csv
import sys
columns = ["step", "time", "dt", "kinetic_energy", "cells", "water_volume", "water_front",
           "mean_fluid_force", "mean_contact_force", "mean_clump_contact_force",
           "max_clump_speed", "moved_clumps", "contacts"]
def rows(folder):
    with open(folder + "/time_series.csv") as f:
        return list(csv.DictReader(f))
reference = rows("two")
failed = False
# Another partition sums in another order: the clumps' contacts then drift apart by
# round-off that the collisions amplify; a resumed run repeats the same sums.
for folder, tolerance in (("one", 1e-6), ("split", 1e-9)):
    other = rows(folder)
    if len(other) != len(reference):
        print("FAILED: %s has %d rows, 2 ranks %d" % (folder, len(other), len(reference)))
        failed = True
        continue
    worst = (0, "", 0)
    for k, (a, b) in enumerate(zip(reference, other)):
        for c in columns:
            x, y = float(a[c]), float(b[c])
            error = abs(x - y) / max(abs(x), abs(y), 1e-3)
            if error > worst[0]:
                worst = (error, c, k)
    status = "FAILED" if worst[0] > tolerance else "ok"
    failed |= worst[0] > tolerance
    print("%s %s against 2 ranks: %d rows, largest relative difference %.2e (%s, row %d), tolerance %g"
          % (status, folder, len(other), worst[0], worst[1], worst[2], tolerance))
sys.exit(1 if failed else 0)
PY
