#!/bin/bash
# The clump state file: a scene of particles writes it at its end; a scene that starts
# its clumps from it (insertion method = file) starts where the first one ended. Run
# on: the shared falling-rocks scene for 0.2 s; then a scene from its state file for
# 1e-12 s. Positions and quaternions must agree to 1e-9; the second scene's first
# row (its initial state) must have the first one's last kinetic energy, translational
# and rotational (so the velocities and the orientations in the principal frame came
# back), to 1e-10, and every one of its contacts.
set -u
riprap="$1"
scene="$2"
source "$(dirname "$0")/../enter_scratch_dir.sh"
cat "$scene" - > first.prm <<'PRM'
subsection output
  set directory = first
  set every = 0
  set time series every = 0.01
end
PRM
"$riprap" first.prm > first.log 2>&1 || { echo "FAILED: the first run"; cat first.log; exit 1; }
# The same scene with its clumps from the first run's state file.
sed 's|^  set end time = 0.2$|  set end time = 1e-12|' "$scene" |
  sed '/^  subsection insertion cube$/,/^  end$/c\  subsection insertion pile\n    set method = file\n    set file = first/clump_state.csv\n  end' > second.prm
cat >> second.prm <<'PRM'
subsection output
  set directory = second
  set every = 0
end
PRM
"$riprap" second.prm > second.log 2>&1 || { echo "FAILED: the second run"; cat second.log; exit 1; }
failures=0
# Line 1 names the time; template, position and quaternion must agree.
tail -n +2 first/clump_state.csv | cut -d, -f1-8 > first.csv
tail -n +2 second/clump_state.csv | cut -d, -f1-8 > second.csv
if [ "$(grep -c '^rock,' first.csv)" -ne 40 ]; then
  echo "FAILED: the state file holds $(grep -c '^rock,' first.csv) clumps, not 40"; failures=1
elif ! numdiff -q -s ',\n' -a 1e-9 -r 0 first.csv second.csv > /dev/null; then
  echo "FAILED: the states differ"; numdiff -s ',\n' -a 1e-9 -r 0 first.csv second.csv | head
  failures=1
fi
# kinetic_energy and contacts: the 4th and 5th columns of the DEM time series.
tail -n 1 first/time_series.csv | cut -d, -f4,5 | tr , '\n' > end_of_first
sed -n 2p second/time_series.csv | cut -d, -f4,5 | tr , '\n' > start_of_second
contacts="$(tail -n 1 end_of_first)"
if ! numdiff -q -r 1e-10 end_of_first start_of_second > /dev/null || [ "${contacts%.*}" -lt 40 ]; then
  echo "FAILED: kinetic energy and contacts at the end $(paste -sd' ' end_of_first), from the state file $(paste -sd' ' start_of_second)"
  failures=1
fi
[ $failures -eq 0 ] && echo "ok: 40 clumps written and read back, kinetic energy $(head -n 1 end_of_first) J and $contacts contacts in both"
exit $failures
