#!/usr/bin/env bash
# Case 3 to 0.05 s with the adaptive integrators (issue 21): steps, rhs
# evaluations, evaluations per accepted step, user CPU seconds and the worst
# relative error of the 0.03..0.05 s means of vn vc yz n angl lp rc (the rows
# at 0.04 and 0.05 s: the interval keys cover 0.03..0.05 s), against the
# original's log (Heun at 1e-8 s, tests/data/log-input-3.txt) and against
# jetspin's own dp54 at rtol 1e-9. atol = rtol 1e-3 throughout. The xyz
# frames (case3.ini: every 1e-4 s) are written at the print times only:
# the measurement reads the log, and each frame time is a stop of the
# adaptive step (500 stops in 0.05 s, 22 % of bs32's run at rtol 1e-3).
#   bash bench/events/run.sh [BUILD] [OUT]
# REPEAT=N (default 1) runs the whole list N times, round after round (the
# settings interleaved), and reports the least user CPU of each.
# JETSPIN_SIMD in the environment chooses the Coulomb kernel as for a run.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
out=${2:-$build/bench-events}
mkdir -p "$out"
run() { # plugin rtol
	local o=$out/$1-$2
	/usr/bin/time -f "%U" -o "$o.cpu1" "$build/jetspin" \
		--config "$root/configs/case3.ini" --set run.output_dir="$o" \
		--set run.final_time=0.05 --set run.print_time=0.01 \
		--set output.xyz.every=0.01 \
		--set integrator.plugin="$1" --set integrator.rtol="$2" \
		--set integrator.atol="$(python3 -c "print($2 * 1e-3)")" \
		> "$o.log" 2>&1
	if [ -f "$o.cpu" ] && [ "$round" -gt 1 ]; then
		python3 -c "import sys; a, b = (float(open(f).read().split()[-1]) for f in sys.argv[1:]); print(min(a, b))" \
			"$o.cpu" "$o.cpu1" > "$o.cpu2" && mv "$o.cpu2" "$o.cpu"
	else
		tail -n1 "$o.cpu1" > "$o.cpu"
	fi
}
echo "# $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(date -u '+%Y-%m-%d %H:%M'), load $(cut -d' ' -f1-3 /proc/loadavg)"
CASES="he21 3e-2 he21 2.5e-2 he21 2e-2 he21 1.5e-2 he21 1e-2 he21 3e-3 he21 1e-3 bs32 1e-2 bs32 2e-3 bs32 1.5e-3 bs32 1e-3 bs32 7e-4 bs32 5e-4 bs32 3e-4 bs32 1e-4 dp54 1e-3 dp54 1e-4 dp54 1e-5 dp54 1e-6"
export CASES
round=1
run dp54 1e-9
for round in $(seq 1 "${REPEAT:-1}"); do
	set -- $CASES
	while [ $# -gt 0 ]; do
		run "$1" "$2"
		shift 2
	done
done
python3 - "$root" "$out" <<'PY'
import os, sys
root, out = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(root, "tests", "e2e"))
from logref import log_rows, jetspin_rows
keys = ["vn", "vc", "yz", "n", "angl", "lp", "rc"]
def means(rows):
    sel = [r for r in rows if 0.031 < r["t"] < 0.051]
    return {k: sum(r[k] for r in sel) / len(sel) for k in keys}
def worst(run, ref):
    e = {k: abs(run[k] - ref[k]) / abs(ref[k]) for k in keys}
    k = max(e, key=e.get)
    return "%8.3g%% %-4s" % (100 * e[k], k)
orig = means(log_rows(os.path.join(root, "tests", "data", "log-input-3.txt")))
ref = means(jetspin_rows(os.path.join(out, "dp54-1e-9.log")))
print("%-6s %6s %7s %8s %7s %7s  %-14s %-14s" % ("method", "rtol", "steps", "rhs", "rhs/st",
      "cpu s", "vs original", "vs dp54 1e-9"))
w = os.environ["CASES"].split() + ["dp54", "1e-9"]
for p, rt in zip(w[0::2], w[1::2]):
    base = os.path.join(out, "%s-%s" % (p, rt))
    steps = rhs = 0
    for line in open(base + ".log"):
        w = line.split()
        if line.startswith("  steps "):
            steps = int(w[1])
        if line.startswith("  rhs evaluations"):
            rhs = int(w[2])
    cpu = float(open(base + ".cpu").read().split()[-1])
    run = means(jetspin_rows(base + ".log"))
    print("%-6s %6s %7d %8d %7.2f %7.2f  %s %s" % (p, rt, steps, rhs, rhs / steps, cpu,
          worst(run, orig), worst(run, ref)))
PY
