#!/bin/bash
# A run whose stable step falls below 'min time step' must stop with exit code 4 and a
# message that says so, instead of creeping on with ever smaller steps. The 2D dam
# break at a/8 needs steps below 2e-3 s once its surge passes 0.8 m/s.
set -u
riprap="$1"
scene="$2"
source "$(dirname "$0")/../enter_scratch_dir.sh"
sed -e 's/set initial time step = .*/set initial time step = 2.5e-3\n  set min time step = 2e-3/' \
    -e 's/set every = 0.01/set every = 0/' "$scene" > scene.prm
message="$("$riprap" scene.prm 2>&1 >/dev/null)"
code=$?
# deal.II folds the message's lines wherever its numbers end: match it unfolded.
message="$(printf '%s' "$message" | tr -s ' \n' '  ')"
if [ $code -ne 4 ]; then
  echo "FAILED: exit code $code, expected 4"; exit 1
fi
if [[ "$message" != *"below 'min time step' (0.002 s): the flow has diverged"* ]]; then
  echo "FAILED: message '$message'"; exit 1
fi
echo "ok: $(printf '%s\n' "$message" | grep -o "at t = .*diverged")"
