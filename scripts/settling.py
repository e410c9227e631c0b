"""What the settling validations share: Eq. 37-39 of Shen et al. 2022, the steady speed of
a velocity history, and riprap runs kept in a folder so that a table can be made again
without running them."""
import csv
import math
import os
import re
import subprocess
import sys
import tempfile

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# RIPRAP names another build's executable (a copy that a rebuild does not touch).
riprap = os.environ.get("RIPRAP", os.path.join(root, "build", "riprap"))
gravity = 9.81
table1 = os.path.join(root, "doc", "reference", "sphere_settling_table1.csv")


def read_table1():
    """The cases of Shen et al. 2022, Table 1, by number: box, fluid, sphere, the paper's
    U, Re, C_d and its C_d of Eq. 39."""
    cases = {}
    with open(table1) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            v = [float(x) for x in line.split(",")]
            cases[int(v[0])] = dict(box=(v[1], v[2], v[3]), rho_f=v[4], mu=v[5], rho_p=v[6],
                                    d=v[7], paper_u=v[8], paper_re=v[9], paper_cd=v[10],
                                    paper_cd_exp=v[11])
    return cases


def resolution_settings(scene, cells_per_diameter, repetitions=None):
    """Overrides that take @p scene, refined to 8 cells per diameter at its max level, to
    4, 16 or 32 (a level less, one or two more) or to 6, 12 or 24 (three times the coarse
    cells, a level below 8, 16 or 32); None for other numbers. A free-surface
    band held at its own level moves by as many levels, so that the surface's cells keep
    their ratio to the sphere's. @p repetitions: the coarse cells where they are not the
    scene's. With them the max level is the list's last item."""
    with open(scene) as f:
        text = f.read()
    if repetitions is None:
        repetitions = [int(v)
                       for v in re.search(r"set repetitions = (.*)", text).group(1).split(",")]
    level = int(re.search(r"set max level = (\d+)", text).group(1))
    thirds = cells_per_diameter % 3 == 0
    doublings = math.log2(cells_per_diameter / (12 if thirds else 8))
    if doublings != round(doublings) or level + doublings - thirds < 0:
        return None
    shift = int(doublings) - thirds
    surface = re.search(r"set free surface max level = (\d+)", text)
    return (["mesh/repetitions = " + ", ".join(str(3 * r) for r in repetitions)]
            if thirds else []) + (
        ["refinement/free surface max level = %d" % (int(surface.group(1)) + shift)]
        if surface else []) + ["refinement/max level = %d" % (level + shift)]


def drag_law(re):
    """Eq. 39 (Brown & Lawler 2003)."""
    return 24 / re * (1 + 0.15 * re ** 0.681) + 0.407 / (1 + 8710 / re)


def standard_drag_curve(re):
    """The standard drag curve of Clift, Grace & Weber (1978, Bubbles, Drops and Particles,
    Table 5.2), Re up to 1500: a second reading of the drag that Eq. 39 fits, 1.5 to 4 %
    from it between Re 0.3 and 300."""
    w = math.log10(re)
    if re <= 0.01:
        return 3 / 16 + 24 / re
    if re <= 20:
        return 24 / re * (1 + 10 ** (-0.881 + 0.82 * w - 0.05 * w * w))
    if re <= 260:
        return 24 / re * (1 + 10 ** (-0.7133 + 0.6305 * w))
    return 10 ** (1.6435 - 1.1242 * w + 0.1558 * w * w)


def drag_coefficient(rho_f, rho_p, d, u):
    """Eq. 37: the C_d at which weight less buoyancy balances the drag at speed u."""
    return 4 / 3 * (rho_p - rho_f) / rho_f * gravity * d / u ** 2


def unbounded_velocity(rho_f, mu, rho_p, d, drag_factor=1):
    """The terminal velocity Eq. 37 and Eq. 39 agree on, by fixed-point iteration; with
    @p drag_factor, the speed at which Eq. 37's C_d is that factor times Eq. 39's (the
    edges of a band of C_d around the law)."""
    u = (rho_p - rho_f) * gravity * d * d / (18 * mu)
    for _ in range(200):
        u = math.sqrt(4 / 3 * (rho_p - rho_f) / rho_f * gravity * d /
                      (drag_factor * drag_law(rho_f * u * d / mu)))
    return u


def wall_factor(re, d, width):
    """The terminal speed in a tube over the unbounded one, after Di Felice (1996, Int. J.
    Multiphase Flow 22, 527): ((1 - l)/(1 - 0.33 l))^a, l = d/D, a = (3.3 + 0.085 Re)/(1 +
    0.1 Re), which tends to Haberman & Sayre's Stokes-flow factor at low Re. A square box
    of side @p width counts as the tube of the same cross-section, D = 2 width/sqrt(pi)."""
    ratio = d * math.sqrt(math.pi) / (2 * width)
    exponent = (3.3 + 0.085 * re) / (1 + 0.1 * re)
    return ((1 - ratio) / (1 - 0.33 * ratio)) ** exponent


def bounded_velocity(rho_f, mu, rho_p, d, width):
    """The unbounded terminal velocity times the wall factor at the bounded Re."""
    free = unbounded_velocity(rho_f, mu, rho_p, d)
    u = free
    for _ in range(50):
        u = free * wall_factor(rho_f * u * d / mu, d, width)
    return u


def scene_setting(scene, key):
    """The text of the first 'set @p key = ...' in the parameter file @p scene."""
    with open(scene) as f:
        return re.search(r"set %s = (.*)" % re.escape(key), f.read()).group(1).strip()


def box_corners(box):
    """The lower and upper corners of a 'x0, y0, z0 : x1, y1, z1' box setting."""
    return [[float(v) for v in corner.split(",")] for corner in box.split(":")]


def box_width(scene, overrides):
    """The smaller side of the cross-section of a scene's box, @p overrides applied."""
    box = next((o.split("=", 1)[1] for o in overrides if o.startswith("mesh/box")), None)
    low, high = box_corners(box if box is not None else scene_setting(scene, "box"))
    return min(high[0] - low[0], high[1] - low[1])


def steady_velocity(times, speeds):
    """Mean settling speed over the last fifth of the run (before the last step), the
    relative spread there (a speed still rising shows in the spread) and the window's
    first time."""
    times, speeds = times[:-1], speeds[:-1]
    first = next(i for i, t in enumerate(times) if t >= 0.8 * times[-1])
    mean = window_mean(times[first:], speeds[first:])
    return mean, (max(speeds[first:]) - min(speeds[first:])) / mean, times[first]


def window_mean(times, values):
    """Time average of a piecewise linear history."""
    return sum(0.5 * (values[i] + values[i - 1]) * (times[i] - times[i - 1])
               for i in range(1, len(values))) / (times[-1] - times[0])


def finished_run(work):
    """The rows and the wall time of a finished run kept in @p work, or None (also for a
    run stopped by a signal, which prints its timings too)."""
    try:
        with open(os.path.join(work, "riprap.log")) as log:
            text = log.read()
        if "resume with 'set resume = true'" in text:
            return None
        wall = re.search(r"Total wallclock time elapsed\s*\|\s*([0-9.e+-]+)s", text)
        with open(os.path.join(work, "results", "time_series.csv")) as f:
            return (list(csv.DictReader(f)), float(wall.group(1))) if wall else None
    except OSError:
        return None


def run(scene, overrides, np, work):
    """Run @p scene with @p overrides on @p np ranks in @p work; its rows and wall time."""
    command = ["mpirun", "-np", str(np), riprap, scene]
    for item in overrides + ["output/every = 0"]:
        command += ["--set", item]
    result = subprocess.run(command, cwd=work, capture_output=True, text=True,
                            env=dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1",
                                     OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1"))
    with open(os.path.join(work, "riprap.log"), "w") as log:
        log.write(result.stdout + result.stderr)
    # Exit code 2: the run finished with a check outside its bounds (the table shows it).
    if result.returncode not in (0, 2):
        sys.exit("%s failed:\n%s%s" % (scene, result.stdout[-3000:], result.stderr))
    return finished_run(work)


def add_run_arguments(parser):
    """--np, --keep and --reuse, as every settling validation takes them."""
    parser.add_argument("--np", type=int, default=2)
    parser.add_argument("--keep", help="keep each run's results in this folder")
    parser.add_argument("--reuse", action="store_true",
                        help="take the runs that finished in --keep instead of running them "
                             "again (wall time: riprap's own)")


def kept_or_run(args, name, scene, overrides, run_missing=True):
    """The rows and wall time of the run @p name: kept in args.keep (with --reuse), or
    run now (unless not @p run_missing: then None)."""
    work = os.path.join(args.keep, name) if args.keep else tempfile.mkdtemp()
    os.makedirs(work, exist_ok=True)
    reused = finished_run(work) if args.reuse else None
    if not reused and not run_missing:
        return None
    print("%s %s ..." % ("reusing" if reused else "running", name), file=sys.stderr,
          flush=True)
    return reused or run(scene, overrides, args.np, work)
