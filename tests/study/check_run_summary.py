#!/usr/bin/python3
"""summary.json checked against the run it summarises, on 2 ranks: the 2D dam break of
tests/scenes/dam_break_band.prm (adaptive, so its cells vary), with a quantity of
interest given by --set overrides.

* A quantity outside its tolerance: exit code 2, status "outside tolerance", the
  quantity's value, reference and relative error, the checks of the scene file too.
* The summary's figures are the run's: steps and final time (the CSV's last row),
  min/mean/max of the CSV's cells and DoFs, two ranks with a peak memory each, core
  seconds = 2 x wall time, the scene's SHA-256, the overrides as given, timer sections.
* Within its tolerance: exit code 0, status "finished".
* Stopped after 20 steps (exit code 3, status "stopped") and resumed: the resumed
  summary counts all steps and the wall time of both parts.
* A run that fails (its step falls below 'min time step'): exit code 4, status
  "failed" with the reason.
* A bad --set: exit code 1, one message naming the override, no summary.
Usage: check_run_summary.py RIPRAP SCENE
"""
import csv
import hashlib
import json
import os
import subprocess
import sys
import tempfile

from verdicts import check, finish

riprap, scene = sys.argv[1], os.path.abspath(sys.argv[2])


def run(*overrides, ranks=2):
    command = ["mpirun", "-np", str(ranks), riprap, scene]
    for override in overrides:
        command += ["--set", override]
    done = subprocess.run(command, capture_output=True, text=True)
    return done.returncode, done.stdout + done.stderr


def summary(folder):
    with open(os.path.join(folder, "summary.json")) as text:
        return json.load(text)


def column(folder, name):
    with open(os.path.join(folder, "time_series.csv")) as table:
        return [float(row[name]) for row in csv.DictReader(table)]


quantity = "quantities of interest/quantity energy"
os.chdir(tempfile.mkdtemp())

# Outside the tolerance.
overrides = ["output/directory = outside",
             f"{quantity}/value = max kinetic_energy after 0.1",
             f"{quantity}/reference = 10",
             f"{quantity}/relative tolerance = 0.01"]
code, log = run(*overrides)
check(code == 2, f"a quantity outside its tolerance gives exit code 2 (got {code})")
s = summary("outside")
check(s["status"] == "outside tolerance", "status " + s["status"])
energy = [q for q in s["quantities of interest"] if q["name"] == "energy"][0]
largest = max(e for t, e in zip(column("outside", "time"), column("outside", "kinetic_energy"))
              if t >= 0.1)
check(abs(energy["value"] - largest) <= 1e-9 * largest,
      f"the quantity's value {energy['value']} is the CSV's {largest}")
check(energy["reference"] == 10 and energy["within tolerance"] is False
      and abs(energy["relative error"] - abs(largest - 10) / 10) < 1e-9,
      f"reference 10, relative error {energy['relative error']}, not within")
checks = [q for q in s["quantities of interest"] if q["name"].startswith("check ")]
check(len(checks) == 6 and all(q["within tolerance"] for q in checks),
      f"the scene's {len(checks)} checks are there and pass")

# The figures are the run's.
steps = column("outside", "step")
cells = column("outside", "cells")
dofs = column("outside", "dofs")
check(s["steps"] == steps[-1] == len(steps) - 1 and s["csv rows"] == len(steps),
      f"steps {s['steps']} = the CSV's last step {steps[-1]:.0f}")
check(abs(s["final time"] - 0.3) < 1e-12, f"final time {s['final time']}")
check(s["cells"]["min"] == min(cells) and s["cells"]["max"] == max(cells)
      and abs(s["cells"]["mean"] - sum(cells) / len(cells)) < 1e-6 and min(cells) < max(cells),
      f"cells {s['cells']} = the CSV's {min(cells):.0f} / {sum(cells) / len(cells):.1f} / {max(cells):.0f}")
check(s["dofs"]["min"] == min(dofs) and s["dofs"]["max"] == max(dofs),
      f"DoFs {s['dofs']['min']:.0f} to {s['dofs']['max']:.0f}")
check(s["mpi ranks"] == 2 and s["threads per rank"] == 1
      and len(s["peak memory per rank MiB"]) == 2
      and all(m > 10 for m in s["peak memory per rank MiB"]),
      f"2 ranks, peak memory {s['peak memory per rank MiB']} MiB")
check(abs(s["core seconds"] - 2 * s["wall time"]) < 1e-6 * s["core seconds"] and s["wall time"] > 0,
      f"core seconds {s['core seconds']:.3f} = 2 x wall time {s['wall time']:.3f}")
with open(scene, "rb") as text:
    check(s["scene sha256"] == hashlib.sha256(text.read()).hexdigest(), "the scene's SHA-256")
check(s["scene"] == scene and s["overrides"] == overrides and s["dimension"] == 2,
      "the scene file and the overrides as given")
check("fluid: pressure" in s["timer sections on rank 0"] and s["riprap version"] != "",
      f"timer sections ({len(s['timer sections on rank 0'])}), version {s['riprap version']}")

# Within the tolerance.
code, log = run("output/directory = within", f"{quantity}/value = max kinetic_energy after 0.1",
                f"{quantity}/reference = {largest}", f"{quantity}/tolerance = 1e-6")
check(code == 0 and summary("within")["status"] == "finished",
      f"within its tolerance: exit code {code}, status {summary('within')['status']}")

# Stopped and resumed.
code, log = run("output/directory = resumed", "simulation/interrupt after steps = 20")
first = summary("resumed")
check(code == 3 and first["status"] == "stopped" and first["steps"] == 20,
      f"stopped: exit code {code}, status {first['status']}, {first['steps']} steps")
code, log = run("output/directory = resumed", "simulation/resume = true")
second = summary("resumed")
check(code == 0 and second["steps"] == s["steps"] and second["wall time"] > first["wall time"],
      f"resumed: {second['steps']} steps in all, wall time {second['wall time']:.3f} s "
      f"after {first['wall time']:.3f} s")

# A run that fails.
code, log = run("output/directory = failed", "simulation/min time step = 0.01")
failed = summary("failed")
check(code == 4 and failed["status"] == "failed" and "min time step" in failed["message"],
      f"failed: exit code {code}, status {failed['status']}: {failed.get('message', '')}")

# A bad override.
code, log = run("output/directory = refused", "fluid/viscosity = -1", ranks=1)
check(code == 1 and "--set on the command line: 'fluid/viscosity'" in log
      and not os.path.exists("refused/summary.json"),
      f"a bad --set: exit code {code}, {log.strip()}")

finish()
