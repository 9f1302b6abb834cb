#!/usr/bin/env python3
"""Three jets in a line (configs/multijet-line3.ini) for needle spacings
0.5, 1, 2 and 4 cm against the single jet (configs/case3.ini).

For each run, over the window T0 <= t <= T:
- the deflection angle of each jet: the mean over the print rows (every
  1e-4 s) of the angle between the x axis and the direction from the jet's
  needle to its leading bead, in the plane of the line (x, y), from the
  per-jet print keys x.J, y.J (docs/output.md "Several jets"); positive
  outward (away from the middle needle) for the outer jets, towards +y for
  the middle and the single jet. Its standard error comes from 10 batch
  means of the rows (the tip whips round with the rotating nozzle; rows
  every 7.2e-5 s, off the nozzle's period of 1e-4 s).
- the deposited spread from the deposition record (deposit.csv, its jet
  column): per jet the rms distance of its landings from their centroid,
  the centroid's offset from the needle's axis (y), and over all jets the
  rms distance of every landing from the array's axis (the x axis).

    python3 bench/multijet/deflection.py BUILD [T [T0 [DT [OUT [single]]]]]

T (default 0.04 s), T0 (0.02 s: the single jet is steady from about
0.015 s), DT the fixed Heun step (2e-7 s; the manual's 1e-8 s is the
reference, see README.md); a run that goes unstable is repeated at half
its step (down to DT/8), and the table gives the step each run used. The runs go to OUT (default a new temporary
folder); a run whose statout.dat is complete there is not repeated, so
the command can be rerun to print the table again (a run that went
further than T is cut at T); `single` runs the single jet only (the
time-step check), a list of spacings (1,2) those and the single jet. Runs with nice -n 10.
RATIO=v in the environment sets run.max_path_ratio, INTEGRATOR=name the
integrator (dp54: adaptive, DT then only its first step). A run stopped because
the other jets press a jet onto the needle plane (0.5 cm) is a result: its
row gives the stop. Last, the landings of each jet in four equal parts of
the window (steady state: about equal counts).
"""
import csv
import math
import os
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
src = os.path.join(here, "..", "..")
build = sys.argv[1]
T = float(sys.argv[2]) if len(sys.argv) > 2 else 0.04
T0 = float(sys.argv[3]) if len(sys.argv) > 3 else 0.02
DT = float(sys.argv[4]) if len(sys.argv) > 4 else 2e-7
out = sys.argv[5] if len(sys.argv) > 5 else tempfile.mkdtemp(prefix="mj-bench-")
# print rows every 7.2e-5 s: not a multiple of the nozzle's period (1e-4 s),
# so that the rows sample every phase of the whipping tip
PRINT = 7.2e-5
# the 6th argument: `single` (the single jet only) or spacings, e.g. 1,2
ONLY = sys.argv[6].split(",") if len(sys.argv) > 6 else None
ONLY_SINGLE = ONLY == ["single"]
SPACINGS = [float(v) for v in ONLY] if ONLY and not ONLY_SINGLE else [1.0, 2.0, 4.0, 0.5]


def run(name, cfg, K, extra, dt=None):
    """Runs cfg into out/name unless done (a run that goes unstable is run
    again at half the step, down to DT/8); returns (rows, landings, dt)."""
    dt = dt or DT
    d = os.path.join(out, name)
    stat = os.path.join(d, "statout.dat")
    keys = ["t"]
    for k in range(1, K + 1):
        keys += ["x.%d" % k, "y.%d" % k, "z.%d" % k]
    def done():
        if not os.path.exists(stat):
            return False
        last = open(stat).readlines()[-1].split()
        return last[0] != "#" and float(last[1]) >= T - 1e-9
    used = os.path.join(d, "timestep")
    if os.path.exists(os.path.join(d, "stopped")):
        return None, None, dt
    if done() and os.path.exists(used):
        dt = float(open(used).read())
    elif not done():
        args = ["nice", "-n", "10", os.path.join(build, "jetspin"), "--config", cfg,
                "--quiet", "--set", "run.final_time=%g" % T,
                "--set", "run.timestep=%g" % dt, "--set", "run.print_time=%g" % PRINT,
                "--set", "output.statdat.keys=" + " ".join(keys),
                "--set", "output.xyz.every=%g" % T,
                "--set", "output.log.keys=t x n",
                "--set", "output.deposit.file=deposit.csv",
                "--set", "run.output_dir=" + d] + extra
        if os.environ.get("INTEGRATOR"):  # e.g. dp54 (adaptive: DT unused)
            args += ["--set", "integrator.plugin=" + os.environ["INTEGRATOR"]]
        if os.environ.get("RATIO"):  # run.max_path_ratio (the run-away guard)
            args += ["--set", "run.max_path_ratio=" + os.environ["RATIO"]]
        p = subprocess.run(args, capture_output=True, text=True)
        if p.returncode != 0:
            if "pressed flat onto the needle plane" in p.stderr:
                # the other jets shield the field at the needles: a result,
                # not a step-size problem (docs/model.md, Several jets)
                open(os.path.join(d, "stopped"), "w").write(p.stderr.strip().splitlines()[-1])
                return None, None, dt
            if "instability" in p.stderr and dt > DT / 8 * 1.01:
                print("# %s: unstable at dt = %g s (%s), again at %g s"
                      % (name, dt, p.stderr.strip().split(": ", 2)[-1][:80], dt / 2))
                sys.stdout.flush()
                return run(name, cfg, K, extra, dt / 2)
            sys.exit("%s failed: %s" % (name, p.stderr))
        open(used, "w").write("%g\n" % dt)
    rows = []
    for line in open(stat):
        if line.startswith("#"):
            continue
        v = [float(x) for x in line.split()]
        if v[1] <= T + 1e-9:
            rows.append(v[1:])  # drop the step column
    land = []
    with open(os.path.join(d, "deposit.csv")) as f:
        r = csv.reader(l for l in f if not l.startswith("#"))
        head = next(r)
        it, iy, iz = head.index("t_s"), head.index("y_cm"), head.index("z_cm")
        ij = head.index("jet") if "jet" in head else None
        for row in r:
            land.append((float(row[it]), float(row[iy]), float(row[iz]),
                         int(row[ij]) if ij is not None else 1))
    return rows, land, dt


def mean_se(v, nb=10):
    m = sum(v) / len(v)
    per = len(v) // nb
    if per < 1:
        return m, float("nan")
    b = [sum(v[i * per:(i + 1) * per]) / per for i in range(nb)]
    mb = sum(b) / nb
    return m, math.sqrt(sum((x - mb) ** 2 for x in b) / (nb * (nb - 1)))


def angles(rows, k, yn):
    """Tip angles (deg) of jet k (0-based) in (x, y), rows in the window."""
    a = []
    for v in rows:
        if v[0] < T0 - 1e-12:
            continue
        x, y = v[1 + 3 * k], v[2 + 3 * k]
        a.append(math.degrees(math.atan2(y - yn, x)))
    return a


def spread(land, k, yn):
    """Landings of jet k+1 in the window: count, centroid y offset from the
    needle, rms distance from the centroid (cm)."""
    p = [(y, z) for t, y, z, j in land if j == k + 1 and T0 <= t <= T]
    if not p:
        return 0, float("nan"), float("nan")
    cy = sum(y for y, _ in p) / len(p)
    cz = sum(z for _, z in p) / len(p)
    rms = math.sqrt(sum((y - cy) ** 2 + (z - cz) ** 2 for y, z in p) / len(p))
    return len(p), cy - yn, rms


def rms_axis(land):
    p = [(y, z) for t, y, z, j in land if T0 <= t <= T]
    return math.sqrt(sum(y * y + z * z for y, z in p) / len(p)) if p else float("nan")


def bins(land, k, nb=4):
    c = [0] * nb
    for t, y, z, j in land:
        if j == k and T0 <= t <= T:
            c[min(nb - 1, int((t - T0) / (T - T0) * nb))] += 1
    return c


steady = []
print("# T = %g s, window %g .. %g s, %s, runs in %s"
      % (T, T0, T, "%s (adaptive)" % os.environ["INTEGRATOR"] if os.environ.get("INTEGRATOR")
         else "Heun dt = %g s" % DT, out))
rows, land, dt = run("single", os.path.join(src, "configs", "case3.ini"), 1, [],
                     DT if ONLY is None or ONLY_SINGLE else None)
a, se = mean_se(angles(rows, 0, 0.0))
nl, off, rms = spread(land, 0, 0.0)
land1 = land
print("# single jet (case 3, dt %g s): tip angle %.3f +- %.3f deg; %d landings, "
      "centroid offset %.4f cm, rms spread %.4f cm, rms radius from the axis %.4f cm"
      % (dt, a, se, nl, off, rms, rms_axis(land)))
if ONLY_SINGLE:
    sys.exit(0)
print("# angles in deg (+- standard error of 10 batch means), positive outward "
      "for the outer jets; lengths in cm")
print("# spacing  outer_1_deg      outer_3_deg      middle_deg       "
      "off_1   off_2   off_3   rms_1   rms_2   rms_3   rms_all  landings  dt_s")
for s in SPACINGS:
    rows, land, dt = run("s%g" % s, os.path.join(src, "configs", "multijet-line3.ini"), 3,
                     ["--set", "nozzle_array.spacing=%g" % s])
    if rows is None:
        msg = open(os.path.join(out, "s%g" % s, "stopped")).read()
        print("%8g  stopped: %s" % (s, msg.split("error: ", 1)[-1][:400]))
        continue
    yn = [-s, 0.0, s]
    a = [mean_se(angles(rows, k, yn[k])) for k in range(3)]
    sp = [spread(land, k, yn[k]) for k in range(3)]
    print("%8g  %6.3f +- %5.3f  %6.3f +- %5.3f  %6.3f +- %5.3f  %6.3f  %6.3f  %6.3f  "
          "%6.3f  %6.3f  %6.3f  %7.3f  %8d  %g"
          % (s, -a[0][0], a[0][1], a[2][0], a[2][1], a[1][0], a[1][1],
             -sp[0][1], sp[1][1], sp[2][1], sp[0][2], sp[1][2], sp[2][2],
             rms_axis(land), sum(x[0] for x in sp), dt))
    steady.append((s, land))
    sys.stdout.flush()
# steady state: the landings of each jet in four equal parts of the window
# (a jet that lands at a steady rate lands about as often in each)
print("# landings per jet in 4 equal parts of %g .. %g s (single jet: %s)"
      % (T0, T, " ".join(str(c) for c in bins(land1, 1))))
for s, land in steady:
    print("%8g  %s" % (s, "   ".join("jet %d: %s" % (k, " ".join(str(c) for c in bins(land, k)))
                                    for k in (1, 2, 3))))
