"""Manual case 2 (1-D, insertion and removal, RK4) through its input.dat to
0.22 s (or to the time given as the first argument) against the version-1.20
log: at every print time the bead count n
exactly, the tip position x to 1.5e-8 relative (achieved 1.5e-9 at 0.21 s,
2026-12-16; 10x), and the collector current curc to the log's 10 printed
digits. The tip reaches the collector (200 cm) between 0.21 and 0.22 s:
the last row is the first with a current (132.9340388 statC/s), where the
comparison of curc means something. The default suite runs the prefix to
0.1 s (case2_prefix, about 16 s: the cost grows as t^3, the bead count
with t and the Coulomb sum with its square); the whole span is case2_log,
labelled `long` (207 s release on a Zen 3), run by bench/reference/run.sh."""
import os
import shutil
import sys
from jstest import SRC, Tally, read_table, run, tmpdir
from logref import log_rows

T_END = float(sys.argv[1]) if len(sys.argv) > 1 else 0.22
WHOLE = T_END >= 0.22 - 1e-12
ref = [r for r in log_rows(os.path.join(SRC, "tests", "data", "log-input-2.txt")) if r["t"] <= T_END + 1e-12]
t = Tally()
d = tmpdir("case2")
shutil.copy(os.path.join(SRC, "examples", "input-2", "input.dat"), d)
code, out, err = run(["input.dat", "--set", "run.final_time=%g" % T_END], cwd=d)
t.check(code == 0, "case 2 runs: %s" % err)
header, rows = read_table(os.path.join(d, "statout.dat"))
got = {round(r[header.index("t")], 9): r for r in rows}
worst = 0.0
for r in ref:
    g = got.get(round(r["t"], 9))
    if not t.check(g is not None, "row at t = %g s present" % r["t"]):
        continue
    x = g[header.index("x")]
    err_x = abs(x - r["x"]) / abs(r["x"])
    worst = max(worst, err_x)
    t.check(err_x <= 1.5e-8, "t = %g s: x = %.10g cm, log %.10g (rel %.1e)" % (r["t"], x, r["x"], err_x))
    t.check(g[header.index("n")] == r["n"], "t = %g s: n = %g, log %g" % (r["t"], g[header.index("n")], r["n"]))
    # the log prints 10 digits: within half a unit of the last one
    c = g[header.index("curc")]
    t.check(abs(c - r["curc"]) <= 5e-10 * max(abs(r["curc"]), 1e-300) or c == r["curc"],
            "t = %g s: curc = %.12g, log %.10g" % (r["t"], c, r["curc"]))
print("%d print times to %g s, worst relative error of x %.2e" % (len(ref), T_END, worst))
t.check(len(ref) == round(T_END / 0.01) + 1, "the log has the rows 0 .. %g s" % T_END)
if WHOLE:
    t.check(ref[-1]["curc"] > 0, "the last row compared has a collector current")
t.finish()
