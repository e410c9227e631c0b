#!/usr/bin/python3
"""`riprap study` on the 2D-1 cylinder of parameter_files/studies/cylinder_2d1.prm at
refinement levels 0 and 1, three cases each: as it is, with a bad value (its run stops
with exit code 1) and too long for the study's time limit per run (10 s; stopped). Checked:

* the study's exit code is 2 (a run failed) and study.csv has all six rows, the failed
  ones with their reason; study.png is written;
* a finished row holds the run's summary: its drag and its error against the
  reference, the tolerance, and on level 1 the observed order from level 0 (the
  errors' ratio over the DoF ratio);
* run again, the study does not redo the finished runs (their summaries are
  untouched) and runs the failed ones again;
* a bad study file stops with exit code 1 and one message naming the key.
Usage: check_study.py RIPRAP SCENE
"""
import csv
import math
import os
import subprocess
import sys
import tempfile

from verdicts import check, finish

riprap, scene = sys.argv[1], os.path.abspath(sys.argv[2])


def study(text):
    with open("study.prm", "w") as out:
        out.write(text)
    done = subprocess.run([riprap, "study", "study.prm"], capture_output=True, text=True)
    return done.returncode, done.stdout + done.stderr


os.chdir(tempfile.mkdtemp())
text = f"""set scene = {scene}
set output directory = out
set settings = simulation/max cfl = 4.5
set time limit per run = 10
subsection sweep level
  set parameter = mesh/initial refinement
  set values = 0, 1
  set refinement = true
end
subsection sweep case
  set variants = plain: | bad value: fluid/viscosity = -1 | too long: simulation/end time = 1e6; simulation/max time step = 1e-3
end
"""
code, log = study(text)
print(log)
check(code == 2, f"a failed run gives the study exit code 2 (got {code})")
with open("out/study.csv") as table:
    rows = {row["run"]: row for row in csv.DictReader(table)}
check(len(rows) == 6, f"{len(rows)} rows")
plain = [rows[f"level-{level}_case-plain"] for level in (0, 1)]
check(all(row["status"] in ("finished", "outside tolerance") for row in plain),
      "the plain runs finished: " + ", ".join(row["status"] for row in plain))
for level in (0, 1):
    bad = rows[f"level-{level}_case-bad-value"]
    check(bad["status"] == "failed" and bad["exit_status"] == "1"
          and "viscosity must be positive" in bad["message"],
          f"bad value: {bad['status']}, exit {bad['exit_status']}: {bad['message']}")
    long = rows[f"level-{level}_case-too-long"]
    check(long["status"] == "failed" and "time limit of 10 s" in long["message"],
          f"too long: {long['status']}: {long['message']}")
drag = [float(row["drag"]) for row in plain]
errors = [float(row["drag error"]) for row in plain]
reference = float(plain[0]["drag reference"])
check(all(abs(e - abs(d - reference) / reference) < 1e-9 for d, e in zip(drag, errors)),
      f"drag {drag}, errors {errors} against {reference}")
check(abs(float(plain[0]["drag tolerance"]) - 0.01 / reference) < 1e-12, "the relative tolerance")
dofs = [float(row["dofs_mean"]) for row in plain]
order = 2 * math.log(errors[0] / errors[1]) / math.log(dofs[1] / dofs[0])
check(plain[0]["drag order"] == "" and abs(float(plain[1]["drag order"]) - order) < 1e-6
      and order > 2, f"observed drag order {plain[1]['drag order']} ({order:.4f})")
check(all(float(row["core_seconds"]) > 0 and float(row["steps"]) > 0 for row in plain),
      "cost figures from the summaries")
check(os.path.getsize("out/study.png") > 1000, "study.png")

summaries = [f"out/runs/level-{level}_case-plain/summary.json" for level in (0, 1)]
written = [os.path.getmtime(name) for name in summaries]
bad_log = os.path.getmtime("out/runs/level-0_case-bad-value/log")
code, log = study(text)
check(code == 2 and log.count("(done before)") == 2,
      f"again: exit code {code}, {log.count('(done before)')} runs done before")
check([os.path.getmtime(name) for name in summaries] == written, "their summaries untouched")
check(os.path.getmtime("out/runs/level-0_case-bad-value/log") > bad_log, "the failed runs again")

for bad, expected in (
        ("subsection sweep a\n  set parameter = mesh/initial refinement\nend\n",
         "'sweep a/values': a sweep needs values or variants, not both"),
        ("subsection sweep a\n  set variants = x: mesh/initial refinement = {b}\nend\n",
         "'sweep a/variants': '{b}' names no sweep")):
    code, log = study(f"set scene = {scene}\n" + bad)
    check(code == 1 and expected in log and len(log.strip().splitlines()) == 1,
          f"bad study: exit code {code}, {log.strip()}")

finish()
