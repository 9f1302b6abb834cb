#!/usr/bin/env python3
"""Work-precision report: every integrator at four or more steps or
tolerances on case 1 (error against the exact solution), case 2 to 0.1 s
and case 3 to 0.02 s (error against a reference computed once at a much
tighter setting, whose own convergence is shown). Prints a table
(integrator, setting, steps, rhs evaluations, CPU seconds of the run
(user + system, from the child's rusage: robust to a loaded machine,
unlike wall time), relative error of each compared quantity) and draws
work-precision.png (CPU time against error, one curve per integrator).
The first line names the CPU and the Coulomb kernel's SIMD variant
(JETSPIN_SIMD in the environment chooses it as for a run). Usage: bench/work-precision/run.py [build]
or bench/work-precision/run.py --plot results.txt (draws the PNG again from a printed table,
without running anything). REUSE=results.txt in the environment copies the fixed-step rows
(euler, heun, rk4: their steps do not depend on the adaptive controller or the event stops)
from that earlier table instead of running them again (they take most of the ~33 minutes).
"""
import math
import os
import subprocess
import sys
import tempfile
import resource
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
PLOT_ONLY = sys.argv[2] if len(sys.argv) > 2 and sys.argv[1] == "--plot" else None
BUILD = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 and not PLOT_ONLY else os.path.join(ROOT, "build")
JETSPIN = os.path.join(BUILD, "jetspin")
OUT = tempfile.mkdtemp(prefix="js-wp-")
SIMD = None

CASES = {
    "case1": dict(cfg="configs/case1.ini", t_end=0.1, keys="ts xs sts vxs", cmp=("xs", "sts", "vxs")),
    "case2": dict(cfg="configs/case2.ini", t_end=0.1, keys="t x st vx n", cmp=("x", "st", "vx", "n"),
                  extra=["--set", "collector.capture=1e-4"]),
    "case3": dict(cfg="configs/case3.ini", t_end=0.02, keys="t x yz n vn lp angl", cmp=("yz", "n", "vn", "lp", "angl")),
}
# fixed steps (s) and tolerances per integrator and case
FIXED = {"case1": [1e-5, 3e-6, 1e-6, 3e-7, 1e-7], "case2": [4e-7, 2e-7, 1e-7, 5e-8],
         "case3": [4e-8, 2e-8, 1e-8, 5e-9]}
TOLS = {"case1": [1e-6, 1e-8, 1e-10, 1e-12], "case2": [1e-6, 1e-8, 1e-10, 1e-12],
        "case3": [1e-5, 1e-6, 1e-7, 1e-8, 1e-9]}
# he21 (order 2) at looser tolerances: at the others' it would take 10^6-10^7 steps
TOLS_OF = {"he21": {"case1": [1e-4, 1e-5, 1e-6, 1e-7], "case2": [1e-4, 1e-5, 1e-6, 1e-7],
                    "case3": [1e-2, 1e-3, 1e-4, 1e-5]}}
PLAN = [("euler", "fixed"), ("heun", "fixed"), ("rk4", "fixed"), ("he21", "tol"), ("bs32", "tol"),
        ("dp54", "tol"), ("gsl_odeiv2", "tol")]


def run(case, plugin, setting, kind, tag):
    c = CASES[case]
    out = os.path.join(OUT, "%s-%s-%s" % (case, plugin, tag))
    args = [JETSPIN, "--config", os.path.join(ROOT, c["cfg"]),
            "--set", "run.output_dir=" + out, "--set", "run.final_time=%g" % c["t_end"],
            "--set", "run.print_time=%g" % c["t_end"], "--set", "output.statdat.keys=" + c["keys"],
            "--set", "integrator.plugin=" + plugin] + c.get("extra", [])
    if kind == "fixed":
        args += ["--set", "run.timestep=%g" % setting]
    else:
        args += ["--set", "integrator.rtol=%g" % setting, "--set", "integrator.atol=%g" % (setting * 1e-3)]
        if plugin == "gsl_odeiv2":
            args += ["--set", "integrator.method=rk8pd"]
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    p = subprocess.run(args, capture_output=True, text=True)
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    wall = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    global SIMD
    for line in p.stdout.splitlines() + p.stderr.splitlines():
        if "pair kernel:" in line and SIMD is None:
            SIMD = line.split("pair kernel:")[1].split(",")[0].strip()
    if p.returncode != 0:
        return None
    steps = rhs = 0
    for line in p.stdout.splitlines():
        s = line.split()
        if line.strip().startswith("steps ") and len(s) > 1:
            steps = int(s[1])
        if line.strip().startswith("rhs evaluations"):
            rhs = int(s[2])
    with open(os.path.join(out, "statout.dat")) as f:
        lines = [l for l in f if l.strip()]
    head = [w.split("[")[0] for w in lines[0][1:].split()]
    last = dict(zip(head, map(float, lines[-1].split())))
    return dict(steps=steps, rhs=rhs, wall=wall, values=last)


def exact_case1():
    with open(os.path.join(ROOT, "tests", "data", "case1-exact.txt")) as f:
        for line in f:
            v = line.split()
            if v and not v[0].startswith("#") and abs(float(v[0]) - 10.0) < 1e-9:
                return dict(xs=float(v[1]), sts=float(v[2]), vxs=float(v[3]))


def relerr(values, ref, keys):
    return {k: abs(values[k] - ref[k]) / max(abs(ref[k]), 1e-300) for k in keys}


# One colour per integrator in every panel, so that one key serves all three.
COLOUR = {"euler": "#9400d3", "heun": "#009e73", "rk4": "#56b4e9", "he21": "#e69f00",
          "bs32": "#d4c000", "dp54": "#0072b2", "gsl_odeiv2": "#d55e00"}


def draw(rows, out_dir):
    """CPU time against the largest relative error, one panel per case. A run with error 0
    is the reference itself (dp54 rtol 1e-12 in cases 2 and 3) and is left out."""
    gp = os.path.join(out_dir, "wp.gp")
    with open(gp, "w") as g:
        g.write("set terminal pngcairo size 1500,500 noenhanced\nset output '%s'\n"
                % os.path.join(ROOT, "bench", "work-precision", "work-precision.png"))
        g.write("set multiplot layout 1,3 title 'work-precision: CPU time (user + system) against "
                "the largest relative error of the compared quantities'\n")
        g.write("set logscale xy\nset grid\nset format x '%.0e'\nset format y '%g'\n"
                "set xlabel 'largest relative error'\nset ylabel 'CPU time (s)'\n")
        for k, case in enumerate(CASES):
            ref = "exact solution" if case == "case1" else "dp54 rtol 1e-12"
            g.write("set title '%s to %g s (against the %s)'\n" % (case, CASES[case]["t_end"], ref))
            # the key in the first panel, above its highest point (room made by its y range)
            g.write("set key top right\nset yrange [*:100]\n" if k == 0
                    else "unset key\nset autoscale y\n")
            parts = []
            for plugin, _ in PLAN:
                data = os.path.join(out_dir, "%s-%s.dat" % (case, plugin))
                pts = [(max(e.values()), w) for (c, p, s, w, e) in rows
                       if c == case and p == plugin and max(e.values()) > 0]
                if not pts:
                    continue
                with open(data, "w") as f:
                    for e, w in sorted(pts):
                        f.write("%g %g\n" % (e, w))
                parts.append("'%s' using 1:2 with linespoints lw 2 pt 7 lc rgb '%s' title '%s'"
                             % (data, COLOUR[plugin], plugin))
            g.write("plot " + ", ".join(parts) + "\n")
        g.write("unset multiplot\n")
    subprocess.run(["gnuplot", gp])


def parse(path):
    """The rows of a printed table: (case, integrator, setting, cpu s, {key: error})."""
    rows = []
    for line in open(path):
        v = line.split()
        if len(v) < 7 or v[0] not in CASES or v[3] == "failed":
            continue
        errs = dict((kv.split("=")[0], float(kv.split("=")[1])) for kv in v[6:])
        rows.append((v[0], v[1], float(v[2]), float(v[5]), errs))
    return rows


if PLOT_ONLY:
    draw(parse(PLOT_ONLY), OUT)
    print("diagram: bench/work-precision/work-precision.png (from %s)" % PLOT_ONLY)
    sys.exit(0)

REUSED = {}
if os.environ.get("REUSE"):
    for line in open(os.environ["REUSE"]):
        v = line.split()
        if len(v) < 7 or v[0] not in CASES or v[3] == "failed":
            continue
        errs = dict((kv.split("=")[0], float(kv.split("=")[1])) for kv in v[6:])
        REUSED[(v[0], v[1], float(v[2]))] = (dict(steps=int(v[3]), rhs=int(v[4]), wall=float(v[5])), errs)

rows = []
for case in CASES:
    keys = CASES[case]["cmp"]
    if case == "case1":
        ref = exact_case1()
        print("%s: reference = exact solution (tests/data/case1-exact.txt)" % case)
    else:
        r1 = run(case, "dp54", 1e-12, "tol", "ref12")
        r2 = run(case, "dp54", 1e-11, "tol", "ref11")
        ref = r1["values"]
        conv = relerr(r2["values"], ref, keys)
        print("%s: reference = dp54 rtol 1e-12 (%d steps); dp54 rtol 1e-11 differs by %s"
              % (case, r1["steps"], " ".join("%s %.1e" % kv for kv in conv.items())))
    for plugin, kind in PLAN:
        settings = FIXED[case] if kind == "fixed" else TOLS_OF.get(plugin, TOLS)[case]
        if plugin == "euler" and case != "case1":
            continue  # first order: needs steps far below the others' to be accurate
        for s in settings:
            key = (case, plugin, float("%.3g" % s))
            if kind == "fixed" and key in REUSED:
                rows.append((case, plugin, s) + REUSED[key])
                continue
            r = run(case, plugin, s, kind, "%g" % s)
            if r is None:
                rows.append((case, plugin, s, None))
                continue
            err = relerr(r["values"], ref, keys)
            rows.append((case, plugin, s, r, err))

print()
cpu = [l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")][:1]
fam = [l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("cpu family")][:1]
print("# %s, CPU family %s, Coulomb kernel %s, %s, load %s" % (
    (cpu or ["?"])[0], (fam or ["?"])[0], SIMD or "?", time.strftime("%Y-%m-%d", time.gmtime()),
    open("/proc/loadavg").read().split()[0]))
print("%-6s %-11s %9s %10s %10s %9s  %s" % ("case", "integrator", "setting", "steps", "rhs", "cpu s", "relative errors"))
for row in rows:
    case, plugin, s = row[:3]
    if row[3] is None:
        print("%-6s %-11s %9.3g %10s" % (case, plugin, s, "failed"))
        continue
    r, err = row[3], row[4]
    print("%-6s %-11s %9.3g %10d %10d %9.3f  %s" % (case, plugin, s, r["steps"], r["rhs"], r["wall"],
                                                   " ".join("%s=%.2e" % kv for kv in err.items())))

draw([(c, p, s, r["wall"], e) for (c, p, s, r, e) in [x for x in rows if x[3] is not None]], OUT)
print("\ndiagram: bench/work-precision/work-precision.png; runs in %s" % OUT)
