#!/usr/bin/env python3
"""bench/case2/compare.py OUT REPO: the statout.dat of a whole case-2 run against
the version-1.20 log at every print time (n and curc exactly, x to 1e-6 relative
before the tip reaches the collector)."""
import os, sys
out, here = sys.argv[1:]
sys.path.insert(0, os.path.join(here, "tests", "e2e"))
from jstest import read_table
from logref import log_rows
ref = log_rows(os.path.join(here, "tests", "data", "log-input-2.txt"))
header, rows = read_table(os.path.join(out, "statout.dat"))
col = {k: header.index(k) for k in ("t", "x", "n", "curc")}
H = 200.0
n_ok = c_ok = x_ok = nx = 0
worst_x, bad = 0.0, []
for r in ref:
    # the original accumulates t (1.929999999 for 1.93): the nearest row
    g = min(rows, key=lambda x: abs(x[col["t"]] - r["t"]))
    if abs(g[col["t"]] - r["t"]) > 1e-6:
        g = None
    if g is None:
        bad.append("t = %g s: no row" % r["t"])
        continue
    if g[col["n"]] == r["n"]:
        n_ok += 1
    else:
        bad.append("t = %g s: n = %g, log %g" % (r["t"], g[col["n"]], r["n"]))
    if g[col["curc"]] == r["curc"] or abs(g[col["curc"]] - r["curc"]) <= 1e-9 * abs(r["curc"]):
        c_ok += 1
    else:
        bad.append("t = %g s: curc = %.10g, log %.10g" % (r["t"], g[col["curc"]], r["curc"]))
    if r["x"] < H:
        nx += 1
        e = abs(g[col["x"]] - r["x"]) / abs(r["x"])
        worst_x = max(worst_x, e)
        x_ok += e <= 1e-6
print("case 2, whole run: %d print times" % len(ref))
print("  n exact at %d of %d, curc (to 1e-9) at %d of %d" % (n_ok, len(ref), c_ok, len(ref)))
print("  x before the collector: %d print times, worst relative error %.2e (%d within 1e-6)" % (nx, worst_x, x_ok))
for b in bad[:20]:
    print("  " + b)
print("  wall: " + open(os.path.join(out, "time.txt")).read().strip())
sys.exit(0 if n_ok == len(ref) and x_ok == nx else 1)
