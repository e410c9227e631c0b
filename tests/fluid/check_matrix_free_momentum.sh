#!/bin/bash
# The momentum operator without a matrix (sum factorisation) against the assembled
# matrix, both with Jacobi, on a 3D two-phase scene whose adaptive mesh has hanging
# nodes, Nitsche walls and an open top: the same step sizes, energies and water fronts
# to solver tolerance. Wrong point data, face terms or constraints differ by far more.
set -u
riprap="$1"
scene="$2"
source "$(dirname "$0")/../enter_scratch_dir.sh"
for kind in jacobi matrix-free; do
  { cat "$scene"
    printf 'subsection fluid\n  set momentum preconditioner = %s\nend\n' "$kind"
    printf 'subsection output\n  set directory = %s\nend\n' "$kind"; } > "$kind.prm"
  mpirun -np 2 "$riprap" "$kind.prm" > "$kind.log" 2>&1 ||
    { echo "FAILED: the run with '$kind'"; tail -20 "$kind.log"; exit 1; }
  # step .. dofs, max_speed, water_volume .. water_front: all but the iteration counts,
  # the wall time and the count of coarse surface cells (a threshold on alpha).
  cut -d, -f1-8,12,14-23 "$kind/time_series.csv" > "$kind.csv"
done
if ! numdiff -q -s ',\n' -r 1e-6 -a 1e-9 jacobi.csv matrix-free.csv > diff.txt; then
  echo "FAILED: the runs differ"; numdiff -s ',\n' -r 1e-6 -a 1e-9 jacobi.csv matrix-free.csv | head -20
  exit 1
fi
iterations() { cut -d, -f9 "$1/time_series.csv" | tail -n +2 | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
echo "ok: $(($(wc -l < jacobi.csv) - 1)) steps agree; median momentum iterations" \
  "assembled $(iterations jacobi), matrix-free $(iterations matrix-free)"
