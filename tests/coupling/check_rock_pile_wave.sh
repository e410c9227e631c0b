#!/bin/bash
# The paper's dam-break wave on the pile of 299 rocks (parameter_files/
# rock_pile_dam_break.prm, as shipped) over its first second on 2 ranks, about three
# hours here: the water's volume holds to round-off, no clump leaves the channel (exit
# code 4), none is flung (5 m/s), the surge loads the rocks (the mean fluid force per
# clump rises above 0.1 N and stays below 1 N; the paper's peak is 0.24 N) and water
# seeps into the pile (at least 0.2 l in its envelope, at most the 8.73 l of pores).
set -u
riprap="$1"
scene="$2"
source "$(dirname "$0")/../enter_scratch_dir.sh"
mpirun -np 2 "$riprap" "$scene" --set "simulation/end time = 1" \
  --set "simulation/checkpoint every = 0" --set "output/every = 0" \
  --set "quantities of interest/checks = max volume_balance -1e-10 1e-10; min volume_balance -1e-10 1e-10; max max_clump_speed 0 5; max mean_fluid_force 0.1 1; max pore_water 2e-4 8.73e-3" \
  > log 2>&1
code=$?
grep '^check ' log
[ $code -eq 0 ] || { echo "FAILED: riprap exited with $code"; tail -20 log; exit 1; }
echo "ok: the wave's first second in bounds"
