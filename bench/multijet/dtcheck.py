#!/usr/bin/env python3
"""The single jet of case 3 at a coarse Heun step against the version-1.20
log (1e-8 s, tests/data/log-input-3.txt): means of the log's keys over
T0 .. T (the log's rows after T0, each an instant or a mean over its 0.01 s
interval; ours every 1 ms).

    python3 bench/multijet/dtcheck.py BUILD [DT [OUT]]

DT default 2e-7 s; the run (to 0.05 s, about 4 minutes) goes to OUT and is
not repeated when OUT/statout.dat is complete. Runs with nice -n 10."""
import os
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
src = os.path.join(here, "..", "..")
sys.path.insert(0, os.path.join(src, "tests", "e2e"))
from logref import log_rows  # noqa: E402

build = sys.argv[1]
DT = float(sys.argv[2]) if len(sys.argv) > 2 else 2e-7
out = sys.argv[3] if len(sys.argv) > 3 else tempfile.mkdtemp(prefix="mj-dt-")
T0, T = 0.02, 0.05
KEYS = ["x", "vn", "vc", "yz", "n", "angl", "lp", "rc"]
stat = os.path.join(out, "statout.dat")
if not (os.path.exists(stat) and float(open(stat).read().rstrip().split("\n")[-1].split()[1]) >= T - 1e-9):
    subprocess.run(["nice", "-n", "10", os.path.join(build, "jetspin"), "--config",
                    os.path.join(src, "configs", "case3.ini"), "--quiet",
                    "--set", "run.final_time=%g" % T, "--set", "run.timestep=%g" % DT,
                    "--set", "run.print_time=1e-3", "--set", "output.xyz.every=%g" % T,
                    "--set", "output.statdat.keys=t " + " ".join(KEYS),
                    "--set", "run.output_dir=" + out], check=True)
rows = []
for line in open(stat):
    if not line.startswith("#"):
        v = [float(x) for x in line.split()]
        if T0 + 1e-9 < v[1] <= T + 1e-9:
            rows.append(dict(zip(["step", "t"] + KEYS, v)))
ref = [r for r in log_rows(os.path.join(src, "tests", "data", "log-input-3.txt"))
       if T0 + 1e-9 < r["t"] <= T + 1e-9]
print("# case 3, means over %g < t <= %g s: Heun %g s (%d rows) against the 1.20 log at 1e-8 s "
      "(%d rows)" % (T0, T, DT, len(rows), len(ref)))
print("# key        dt_%g        log_1e-8     relative" % DT)
for k in KEYS:
    a = sum(r[k] for r in rows) / len(rows)
    b = sum(r[k] for r in ref) / len(ref)
    print("%-5s  %14.6g  %14.6g  %+10.2e" % (k, a, b, (a - b) / b))
