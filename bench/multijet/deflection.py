#!/usr/bin/env python3
"""Three jets in a line (configs/multijet-line3.ini) for needle spacings
0.5, 1, 2 and 4 cm against the single jet (configs/case3.ini), short runs:
the outer jets' deflection angle, the mean over the frames (every 1e-4 s
after T0) of the angle between the x axis and the direction from the
needle to the jet's tip, in the plane of the line (y), with the single
jet's angle (its own drift under the perturbation) subtracted. Also the
middle jet's angle against the single jet's.

    python3 bench/multijet/deflection.py BUILD [FINAL_TIME [T0]]
Prints one row per spacing. Runs with nice -n 10."""
import math
import os
import re
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
src = os.path.join(here, "..", "..")
build = sys.argv[1]
T = float(sys.argv[2]) if len(sys.argv) > 2 else 2e-3
T0 = float(sys.argv[3]) if len(sys.argv) > 3 else 5e-4
tmp = tempfile.mkdtemp(prefix="mj-bench-")


def run(cfg, out, extra):
    args = ["nice", "-n", "10", os.path.join(build, "jetspin"), "--config", cfg, "--quiet",
            "--set", "run.final_time=%g" % T, "--set", "run.print_time=1e-4",
            "--set", "output.xyz.every=%g" % T, "--set", "output.frames.every=1e-4",
            "--set", "output.frames.rescale=1e8", "--set", "run.output_dir=" + out] + extra
    subprocess.run(args, check=True)
    fr = []
    k = 1
    while os.path.exists(os.path.join(out, "frame%06d.xyz" % k)):
        lines = open(os.path.join(out, "frame%06d.xyz" % k)).read().split("\n")
        n = int(lines[0])
        P = [[float(v) / 1e8 for v in re.findall(r"-?\d+\.\d{5}", l)] for l in lines[2:2 + n]]
        fr.append((k * 1e-4, P))
        k += 1
    return fr


def chains(P):
    starts = [0] + [i + 1 for i, p in enumerate(P[:-1]) if p[0] == 0.0]
    ends = starts[1:] + [len(P)]
    return [P[a:b] for a, b in zip(starts, ends)]


def angle(c):
    tip, noz = c[0], c[-1]
    return math.degrees(math.atan2(tip[1] - noz[1], tip[0] - noz[0]))


single = run(os.path.join(src, "configs", "case3.ini"), os.path.join(tmp, "single"), [])
a1 = {t: angle(P) for t, P in single}
print("# T = %g s, mean over frames t >= %g s; angles in degrees, positive: towards +y" % (T, T0))
print("# spacing[cm]  outer_-y[deg]  outer_+y[deg]  middle[deg]  single[deg]  tips_y_at_T[cm]")
for s in (0.5, 1.0, 2.0, 4.0):
    fr = run(os.path.join(src, "configs", "multijet-line3.ini"), os.path.join(tmp, "s%g" % s),
             ["--set", "nozzle_array.spacing=%g" % s])
    rows = [(t, chains(P)) for t, P in fr if t >= T0 - 1e-12]
    d = [[], [], []]
    for t, cs in rows:
        for k in range(3):
            d[k].append(angle(cs[k]) - a1[min(a1, key=lambda u: abs(u - t))])
    m = [sum(v) / len(v) for v in d]
    s1 = sum(a1[t] for t, _ in rows) / len(rows)
    tips = " ".join("%.4f" % c[0][1] for c in rows[-1][1])
    print("%8g  %12.4f  %12.4f  %11.4f  %11.4f  %s" % (s, m[0], m[2], m[1], s1, tips))
