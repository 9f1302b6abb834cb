#!/bin/bash
# bench/multijet/speed.sh - hex7 (configs/multijet-hex7.ini) to T_END with
# the tree-code Coulomb sum and with the direct sum, interleaved, best of
# RUNS: CPU time (user + system of the run, rusage), the beads of all jets
# at the end, and the error of each setting's steady-state means (window
# T_WIN..T_END, print rows every 1 ms) against the direct sum's: the keys
# vn vc yz n angl lp rc over all jets and per jet (KEY.J, J = 1..7; the
# largest relative difference over the seven jets, and over the six outer
# ones). Run from anywhere:
#   nice -n 10 bash bench/multijet/speed.sh            # dt 2e-7 s, heun
#   INTEGRATOR=dp54 PLUGINS="coulomb_tree coulomb_direct" nice -n 10 bash bench/multijet/speed.sh
# env: BUILD (build dir, default ./build), T_END (0.05 s), T_WIN (0.03 s),
# DT (2e-7 s, fixed-step integrators), RUNS (1), OUT (/tmp/mj-speed),
# INTEGRATOR (heun), PLUGINS ("coulomb_tree coulomb_tree:direct_below=0
# coulomb_direct coulomb_direct:jet_sum=merged"; each ":key=value" suffix
# sets force.coulomb.key; the first plain coulomb_direct is the reference),
# RATIO (run.max_path_ratio, default 0: no run-away guard; the outer jets'
# paths grow through 0.05 s, bench/multijet/README.md), PARALLEL (1: the
# settings of one round run side by side, each timed by its own rusage;
# default 0, one after the other).
# A run that exists complete in OUT (statout.dat to T_END and its cpu file)
# is not repeated, so the command can be rerun to print the table again.
set -euo pipefail
SRC=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${BUILD:-$SRC/build}
T_END=${T_END:-0.05}
T_WIN=${T_WIN:-0.03}
DT=${DT:-2e-7}
RUNS=${RUNS:-1}
OUT=${OUT:-/tmp/mj-speed}
INTEGRATOR=${INTEGRATOR:-heun}
RATIO=${RATIO:-0}
PARALLEL=${PARALLEL:-0}
PLUGINS=${PLUGINS:-coulomb_tree coulomb_tree:direct_below=0 coulomb_direct coulomb_direct:jet_sum=merged}
mkdir -p "$OUT"
echo "load before: $(uptime)"
python3 - "$BUILD/jetspin" "$SRC/configs/multijet-hex7.ini" "$OUT" "$T_END" \
	"$T_WIN" "$DT" "$RUNS" "$INTEGRATOR" "$RATIO" "$PARALLEL" $PLUGINS <<'PY'
import os, subprocess, sys
exe, cfg, out, t_end, t_win, dt, runs, integ, ratio, par = sys.argv[1:11]
plugins = sys.argv[11:]
t_end, t_win, runs, par = float(t_end), float(t_win), int(runs), par == "1"
JETS = 7
KEYS = ["vn", "vc", "yz", "n", "angl", "lp", "rc"]
keys = ["t", "x"] + KEYS + ["%s.%d" % (k, j) for j in range(1, JETS + 1) for k in KEYS]


def args_of(p, d):
    a = [exe, "--config", cfg, "--quiet",
         "--set", "run.final_time=%g" % t_end,
         "--set", "run.print_time=1e-3",
         "--set", "run.max_path_ratio=" + ratio,
         "--set", "integrator.plugin=" + integ,
         "--set", "force.coulomb.plugin=" + p.split(":")[0],
         "--set", "output.xyz.every=1e-3", "--set", "output.xyz.maxnum=4000",
         "--set", "output.deposit.file=deposit.csv",
         "--set", "output.statdat.keys=" + " ".join(keys),
         "--set", "run.output_dir=" + d]
    for kv in p.split(":")[1:]:  # coulomb_direct:jet_sum=merged
        a += ["--set", "force.coulomb." + kv]
    if integ in ("heun", "rk4", "euler"):
        a += ["--set", "run.timestep=" + dt]
    return a


def table(d):
    """statout.dat: {key: column} (units dropped from the header), rows."""
    head, rows = None, []
    for line in open(os.path.join(d, "statout.dat")):
        f = line.split()
        if not f:
            continue
        if f[0] == "#":
            head = [k.split("[")[0] for k in f[1:]]
            continue
        rows.append([float(x) for x in f])
    return {k: i for i, k in enumerate(head)}, rows


def complete(d):
    try:
        col, rows = table(d)
        return rows and rows[-1][col["t"]] >= t_end - 1e-9 and \
            os.path.exists(os.path.join(d, "cpu"))
    except (OSError, ValueError, TypeError):
        return False


best, dirs = {}, {}
for r in range(runs):
    todo = []
    for p in plugins:  # interleaved
        d = os.path.join(out, "%s-%s-%d" % (integ, p.replace(":", "_").replace("=", "_"), r))
        dirs.setdefault(p, d)
        if not complete(d):
            todo.append((p, d))
    def finish(q, dq, prq):
        _, status, ru = os.wait4(prq.pid, 0)  # this child's own rusage
        err = open(dq + ".err").read()
        if status:
            sys.exit("%s failed: %s" % (q, err[-2000:]))
        open(os.path.join(dq, "cpu"), "w").write("%.3f\n" % (ru.ru_utime + ru.ru_stime))
    procs = []
    for p, d in todo:
        pr = subprocess.Popen(args_of(p, d), stdout=subprocess.DEVNULL,
                              stderr=open(d + ".err", "w"))
        if par:
            procs.append((p, d, pr))
        else:
            finish(p, d, pr)
    for q, dq, prq in procs:
        finish(q, dq, prq)
    for p in plugins:
        d = os.path.join(out, "%s-%s-%d" % (integ, p.replace(":", "_").replace("=", "_"), r))
        cpu = float(open(os.path.join(d, "cpu")).read())
        best[p] = min(best.get(p, 1e300), cpu)
        print("%s run %d: %.1f s CPU" % (p, r, cpu), flush=True)


def means(d):
    col, rows = table(d)
    w = [row for row in rows if row[col["t"]] >= t_win - 1e-9]
    return {k: sum(row[c] for row in w) / len(w) for k, c in col.items()}, len(w), rows[-1]


ref = "coulomb_direct"
mref, nw, last = means(dirs[ref]) if ref in dirs else (None, 0, None)
col, _ = table(dirs[plugins[0]])
for p in plugins:
    m, _, lastp = means(dirs[p])
    print("%-32s best CPU %8.1f s over %d run(s), %d beads in all at %g s (%s)"
          % (p, best[p], runs, int(lastp[col["n"]]), t_end, integ))
if mref is None:
    sys.exit(0)
print("steady-state means over %g..%g s (%d print rows), relative difference from %s:"
      % (t_win, t_end, nw, ref))
print("%-32s %s" % ("setting", " ".join("%9s" % k for k in KEYS)))
print("%-32s %s" % (ref + " (value, all jets)", " ".join("%9.4g" % mref[k] for k in KEYS)))
for p in plugins:
    if p == ref:
        continue
    m, _, _ = means(dirs[p])
    rel = lambda k: abs(m[k] - mref[k]) / abs(mref[k]) if mref[k] else float("nan")
    print("%-32s %s" % (p + " all jets", " ".join("%9.2e" % rel(k) for k in KEYS)))
    print("%-32s %s" % ("  centre jet (1)", " ".join("%9.2e" % rel("%s.1" % k) for k in KEYS)))
    print("%-32s %s" % ("  outer jets, largest of 2..7", " ".join(
        "%9.2e" % max(rel("%s.%d" % (k, j)) for j in range(2, JETS + 1)) for k in KEYS)))
    print("CPU %s / %s: %.3f" % (p, ref, best[p] / best[ref]))
# the spread among the six outer jets of the reference itself (they are
# images of each other up to the rotating nozzle's phase and rounding)
# the statistical error of the reference's own means: the standard error
# of 4 batch means of its window's rows, relative
cr, rr = table(dirs[ref])
wr = [row for row in rr if row[cr["t"]] >= t_win - 1e-9]
def se(k, nb=4):
    per = len(wr) // nb
    if per < 1 or not mref[k]:
        return float("nan")
    b = [sum(row[cr[k]] for row in wr[i * per:(i + 1) * per]) / per for i in range(nb)]
    mb = sum(b) / nb
    return (sum((x - mb) ** 2 for x in b) / (nb * (nb - 1))) ** 0.5 / abs(mref[k])
print("%-32s %s" % (ref + " standard error, all", " ".join("%9.2e" % se(k) for k in KEYS)))
print("%-32s %s" % ("  largest of the 7 jets", " ".join(
    "%9.2e" % max(se("%s.%d" % (k, j)) for j in range(1, JETS + 1)) for k in KEYS)))


def spread(k):
    v = [mref["%s.%d" % (k, j)] for j in range(2, JETS + 1)]
    mean = sum(v) / len(v)
    return (max(v) - min(v)) / abs(mean) if mean else float("nan")
print("%-32s %s" % (ref + " outer jets' spread", " ".join("%9.2e" % spread(k) for k in KEYS)))
PY
echo "load after: $(uptime)"
