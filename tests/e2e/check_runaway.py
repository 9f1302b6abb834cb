"""The run-away guard (run.max_path_ratio, run.max_beads; core/plausible.c):
the development line's drying jet (bench/evaporation/input.dat at 1e-7 s)
coils with its dried head, its path length and bead count growing without
bound. With a low limit the guard stops it within 5 ms of jet time: exit
status 4, a message naming the time, the tip bead, the quantity, its value
against the limit, the physical reason and what to change; the outputs
written so far are intact (no NaN), and the checkpoint continues the run
with a raised limit. Case 3 runs to its end under the default limit, which
leaves the manual's cases (their logs) a wide margin.

The gap the path is measured against is the jet's reach, the largest
distance of a bead from its nozzle, at least the nozzle-collector distance
h: case 3 in a tilted field (static_field type 3 at 1e-6 Hz: E_y = 20/16
statV/cm against E_x = 30/16) lands about 13 cm off the axis with a path
of 19-20 h but 13.7-14.4 reaches (about 22 cm) from 17 ms on (frames every
1 ms to 30 ms, measured); with max_path_ratio = 18 it runs to its end (the
limit against h alone stopped it at 17 ms), and with 12 it stops at 12.4-12.6
ms, the message naming the reach."""
import math
import os
import re
import shutil
from jstest import SRC, Tally, read_table, run, tmpdir

t = Tally()
INPUT = os.path.join(SRC, "bench", "evaporation", "input.dat")
COMMON = ["--quiet", "--set", "run.timestep=1e-7", "--set", "remesh.spacing=0.4",
          "--set", "run.final_time=0.05", "--set", "output.statdat.keys=t x yz n lp cpc"]


def case(name, extra):
    d = tmpdir(name)
    shutil.copy(INPUT, d)
    code, out, err = run(["input.dat"] + COMMON + extra, cwd=d)
    return d, code, err.strip().splitlines()[-1] if err.strip() else ""


def intact(d, t_stop):
    header, rows = read_table(os.path.join(d, "statout.dat"))
    ok = len(rows) >= 3 and all(all(math.isfinite(v) for v in r) for r in rows)
    last = rows[-1][header.index("t")] if rows else -1
    return ok and last <= t_stop + 1e-12, len(rows), last


def stop_time(msg):
    m = re.search(r"stopped at t = ([0-9.eE+-]+) s", msg)
    return float(m.group(1)) if m else float("nan")


# path length: 3 gaps (48 cm) is passed at 4.05 ms (the dried head at cp 0.9)
d, code, msg = case("runaway-lp", ["--set", "run.max_path_ratio=3"])
t.check(code == 4, "max_path_ratio 3: exit %d, expected 4 (%s)" % (code, msg))
for part in ("run-away guard: stopped at t = ", "(step ", "the jet in flight is ",
             "times the nozzle-collector distance 16 cm, above run.max_path_ratio = 3",
             "its tip, the leading free bead (bead 1 of the ", "polymer_fraction = 0.9", "coiling on itself",
             "no contact between crossing segments", "checkpoint written to ",
             "--set run.max_path_ratio=6", "jet.density_charge"):
    t.check(part in msg, "the message names %r: %r" % (part, msg))
ts = stop_time(msg)
t.check(0.003 < ts < 0.005, "it stops at t = %g s, within 3..5 ms" % ts)
lp = float(re.search(r"in flight is ([0-9.eE+-]+) cm long", msg).group(1))
t.check(48.0 < lp < 50.0, "the path length %g cm is just above 3 x 16 cm" % lp)
ok, nrows, last = intact(d, ts)
t.check(ok, "statout.dat intact: %d rows to t = %g s, no NaN" % (nrows, last))
t.check(os.path.exists(os.path.join(d, "checkpoint.jsck")), "checkpoint written")
# continue past it with a raised limit: it runs on and stops again at 10
# gaps (5.3 ms), past the print time 5 ms
code, out, err = run(["--restart", "checkpoint.jsck", "--quiet", "--set", "run.max_path_ratio=10"], cwd=d)
msg2 = err.strip().splitlines()[-1] if err.strip() else ""
t.check(code == 4 and "above run.max_path_ratio = 10" in msg2,
        "the restart with max_path_ratio 10 goes on and stops at 10 gaps: %d %s" % (code, msg2))
t.check(stop_time(msg2) > ts, "later: t = %g s > %g s" % (stop_time(msg2), ts))
ok, nrows2, last2 = intact(d, stop_time(msg2))
t.check(ok and nrows2 > nrows, "statout.dat continued: %d rows to t = %g s" % (nrows2, last2))

# bead count
d, code, msg = case("runaway-n", ["--set", "run.max_beads=50"])
t.check(code == 4, "max_beads 50: exit %d, expected 4 (%s)" % (code, msg))
m = re.search(r"the jet has ([0-9]+) beads \(nozzle included\), above run.max_beads = 50", msg)
t.check(m is not None and int(m.group(1)) > 50, "the message names the bead count: %r" % msg)
t.check("needs this many beads" in msg and "--set run.max_beads=100" in msg,
        "and the reason and the key: %r" % msg)
ok, nrows, last = intact(d, stop_time(msg))
t.check(ok, "statout.dat intact: %d rows to t = %g s" % (nrows, last))

# case 3 itself (dp54, 15,000 steps) runs to 0.1 s, steady from 0.03 s on,
# under the default guard:
# its jet is 218 cm long, 13.6 gaps
d = tmpdir("runaway-case3")
code, out, err = run(["--config", os.path.join(SRC, "configs", "case3.ini"), "--quiet",
                      "--set", "integrator.plugin=dp54", "--set", "run.output_dir=" + d,
                      "--set", "run.final_time=0.1",
                      "--set", "output.statdat.keys=t lp n"])
header, rows = read_table(os.path.join(d, "statout.dat"))
t.check(code == 0 and abs(rows[-1][header.index("t")] - 0.1) < 1e-12, "case 3 runs to 0.1 s: exit %d %s" % (code, err.strip()[-300:]))
lp3 = max(r[header.index("lp")] for r in rows)
t.check(200.0 < lp3 < 30.0 * 16.0, "case 3's path length %g cm stays below 30 gaps" % lp3)

# the default (30 gaps) against the manual's cases: their largest path
# length over the gap, from the original's logs (case 3 13.6, case 4 17.4)
ref = os.path.join(SRC, "..", "shared", "reference", "manual-examples")
worst = 0.0
for k in (3, 4):
    path = os.path.join(ref, "input-%d" % k, "log.txt")
    if not os.path.exists(path):
        continue
    lps = [float(w[8]) for w in (line.split() for line in open(path))
           if len(w) > 9 and w[0].isdigit()]
    worst = max(worst, max(lps) / 16.0)
if worst:
    t.check(worst < 30.0 / 1.5, "the manual's cases reach %.3g gaps, the default 30 is 1.5x above" % worst)
# a jet pushed sideways: the path against its reach
TILT = ["--config", os.path.join(SRC, "configs", "case3.ini"), "--quiet",
        "--set", "integrator.plugin=dp54", "--set", "run.final_time=0.03",
        "--set", "run.print_time=5e-4", "--set", "field.type=3",
        "--set", "field.frequency=1e-6", "--set", "field.potential_y=20",
        "--set", "output.statdat.keys=t yz lp"]
d = tmpdir("runaway-tilt")
code, out, err = run(TILT + ["--set", "run.output_dir=" + d, "--set", "run.max_path_ratio=18"])
header, rows = read_table(os.path.join(d, "statout.dat"))
lpt = max(r[header.index("lp")] for r in rows)
yzt = sum(r[header.index("yz")] for r in rows if r[header.index("t")] > 0.02) / \
    sum(1 for r in rows if r[header.index("t")] > 0.02)
t.check(code == 0 and abs(rows[-1][header.index("t")] - 0.03) < 1e-12,
        "the tilted jet runs to 0.03 s under max_path_ratio 18: exit %d %s" % (code, err.strip()[-300:]))
# measured: 325 cm (20.3 h), landing 13 cm off the axis
t.check(lpt > 18.5 * 16.0 and yzt > 10.0,
        "its path %g cm is above 18 h (%.3g h), its tip %g cm off the axis: "
        "only its reach keeps it going" % (lpt, lpt / 16.0, yzt))
d = tmpdir("runaway-tilt12")
code, out, err = run(TILT + ["--set", "run.output_dir=" + d, "--set", "run.max_path_ratio=12"])
msg = err.strip().splitlines()[-1] if err.strip() else ""
m = re.search(r"([0-9.]+) times the reach ([0-9.]+) cm of the jet \(the largest distance of a bead "
              r"from its nozzle, at least the nozzle-collector distance 16 cm\), above run.max_path_ratio = 12", msg)
# the ratio is printed with the digits that show it above the limit
t.check(code == 4 and m is not None and float(m.group(1)) > 12.0 and float(m.group(2)) > 16.0,
        "with 12 it stops against the reach: exit %d %r" % (code, msg))
print("stopped at %g s with lp %g cm; case 3 reaches %g cm; manual cases reach %.3g gaps" % (ts, lp, lp3, worst))
t.finish()
