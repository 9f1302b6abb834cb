#!/bin/bash
# bench/multijet/speed.sh - hex7 (configs/multijet-hex7.ini) to T_END with
# the tree-code Coulomb sum and with the direct sum, interleaved, best of
# RUNS: CPU time (user + system of the run, rusage), jet 1's bead count at
# the end (the log's n; hex7's seven jets hold about 7 times that), and the tree's error on the steady-state means (window T_WIN..T_END)
# of the log's keys against the direct sum's. Run from anywhere:
#   nice -n 10 bash bench/multijet/speed.sh            # dt 2e-7 s, heun
#   INTEGRATOR=dp54 nice -n 10 bash bench/multijet/speed.sh
# env: BUILD (build dir, default ./build), T_END (0.05 s), T_WIN (0.03 s),
# DT (2e-7 s, fixed-step integrators), RUNS (1), OUT (/tmp/mj-speed),
# INTEGRATOR (heun), PLUGINS ("coulomb_tree coulomb_tree:direct_below=0
# coulomb_direct coulomb_direct:jet_sum=merged"; each ":key=value" suffix
# sets force.coulomb.key; the first coulomb_direct is the reference).
set -euo pipefail
SRC=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${BUILD:-$SRC/build}
T_END=${T_END:-0.05}
T_WIN=${T_WIN:-0.03}
DT=${DT:-2e-7}
RUNS=${RUNS:-1}
OUT=${OUT:-/tmp/mj-speed}
INTEGRATOR=${INTEGRATOR:-heun}
PLUGINS=${PLUGINS:-coulomb_tree coulomb_tree:direct_below=0 coulomb_direct coulomb_direct:jet_sum=merged}
mkdir -p "$OUT"
echo "load before: $(uptime)"
python3 - "$BUILD/jetspin" "$SRC/configs/multijet-hex7.ini" "$OUT" "$T_END" \
	"$T_WIN" "$DT" "$RUNS" "$INTEGRATOR" $PLUGINS <<'PY'
import os, resource, subprocess, sys
exe, cfg, out, t_end, t_win, dt, runs, integ = sys.argv[1:9]
plugins = sys.argv[9:]
t_end, t_win, runs = float(t_end), float(t_win), int(runs)
best, means, beads = {}, {}, {}
for r in range(runs):
    for p in plugins:  # interleaved
        d = os.path.join(out, "%s-%d" % (p.replace(":", "_").replace("=", "_"), r))
        args = [exe, "--config", cfg, "--quiet",
                "--set", "run.final_time=%g" % t_end,
                "--set", "run.print_time=1e-3",
                "--set", "integrator.plugin=" + integ,
                "--set", "force.coulomb.plugin=" + p.split(":")[0],
                "--set", "output.xyz.every=%g" % t_end,
                "--set", "output.log.keys=t x vn vc yz n angl lp rc",
                "--set", "run.output_dir=" + d]
        for kv in p.split(":")[1:]:  # coulomb_direct:jet_sum=merged
            args += ["--set", "force.coulomb." + kv]
        if integ in ("heun", "rk4", "euler"):
            args += ["--set", "run.timestep=" + dt]
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        pr = subprocess.run(args, capture_output=True, text=True)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        if pr.returncode != 0:
            sys.exit("%s failed: %s" % (p, pr.stderr[-2000:]))
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        best[p] = min(best.get(p, 1e300), cpu)
        # the log: a header line of keys, then rows
        rows, keys = [], None
        for line in open(os.path.join(d, "statout.dat")):
            f = line.split()
            if not f:
                continue
            try:
                v = [float(x) for x in f]
            except ValueError:
                keys = f
                continue
            rows.append(v)
        print("%s run %d: %.1f s CPU, %d rows" % (p, r, cpu, len(rows)), flush=True)
        means[p] = (keys, rows)
        beads[p] = int(rows[-1][5]) if rows else -1  # n of jet 1 at the end
# the log's columns: statout.dat as configured (t x vn yz n curn curc)
cols = ["step", "t", "x", "vn", "yz", "n", "curn", "curc"]
def window_means(rows):
    w = [r for r in rows if r[1] >= t_win - 1e-12]
    return [sum(r[c] for r in w) / len(w) for c in range(len(cols))], len(w)
for p in plugins:
    print("%-15s best CPU %.1f s over %d run(s), %d beads in jet 1 at %g s"
          % (p, best[p], runs, beads[p], t_end))
ref = "coulomb_direct"
for p in plugins:
    if p == ref or ref not in means:
        continue
    mt, nw = window_means(means[p][1])
    md, _ = window_means(means[ref][1])
    print("steady-state means over %g..%g s (%d rows), jet 1 (the log's keys), %s against %s:"
          % (t_win, t_end, nw, p, ref))
    for c in range(2, len(cols)):
        rel = abs(mt[c] - md[c]) / abs(md[c]) if md[c] else float("nan")
        print("  %-5s %s %.6g  %s %.6g  rel. diff %.2e" % (cols[c], ref, md[c], p, mt[c], rel))
    print("CPU %s / %s: %.3f" % (p, ref, best[p] / best[ref]))
PY
echo "load after: $(uptime)"
