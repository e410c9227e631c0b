#!/bin/bash
# Run riprap on every bad_*.prm here. Each must stop before any computation with exit
# code 1 and one message containing the text of its first line '# expect: ...'
# (which names the file, the line and the key).
set -u
riprap="$1"
folder="$2"
failures=0
source "$(dirname "$0")/../enter_scratch_dir.sh"
for input in "$folder"/bad_*.prm; do
  expected="$(head -n 1 "$input" | sed -n 's/^# expect: //p')"
  # Messages name the file as given; give it relative to the folder.
  message="$(cd "$folder" && "$riprap" "$(basename "$input")" 2>&1 >/dev/null)"
  code=$?
  if [ $code -ne 1 ]; then
    echo "FAILED $(basename "$input"): exit code $code, expected 1"; failures=$((failures + 1))
  elif [[ "$message" != *"$expected"* ]]; then
    echo "FAILED $(basename "$input"): message '$message' lacks '$expected'"; failures=$((failures + 1))
  elif [ "$(printf '%s\n' "$message" | wc -l)" -ne 1 ]; then
    echo "FAILED $(basename "$input"): more than one line: $message"; failures=$((failures + 1))
  elif [ -e "$folder/results" ]; then
    echo "FAILED $(basename "$input"): output written before the error"; failures=$((failures + 1))
  else
    echo "ok $(basename "$input"): $message"
  fi
done
# A file that does not exist.
message="$("$riprap" no_such_scene.prm 2>&1 >/dev/null)"; code=$?
if [ $code -ne 1 ] || [[ "$message" != *"no_such_scene.prm: cannot open"* ]]; then
  echo "FAILED missing file: exit $code, '$message'"; failures=$((failures + 1))
else
  echo "ok missing file: $message"
fi
exit $failures
