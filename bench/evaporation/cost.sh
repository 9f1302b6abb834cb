#!/usr/bin/env bash
# bench/evaporation/cost.sh [BUILD]: CPU seconds per right-hand-side
# evaluation of a 150-bead jet (cost.ini) without and with [force.evaporation]
# (6 % polymer, Yarin's constants), RUNS alternating pairs of runs (off, on),
# from the process's user+system time (a loaded machine inflates wall time,
# not CPU time), each run nice -n 10. Prints the best of the runs and the
# median of the pairs' ratios, the load average before and after, and the
# percentage evaporation adds (the issue's limit: 15 %).
#   STEPS=6000 (RK4 steps a run, 4 evaluations each; at most about 7000
#   before this jet goes unstable), RUNS=7 (pairs)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
ini=$root/bench/evaporation/cost.ini
tmp=$(mktemp -d)
cpu() { # extra args: prints the CPU seconds of one run

	/usr/bin/time -f "%U %S" -o "$tmp/time" nice -n 10 "$build/jetspin" --config "$ini" --quiet \
		--set run.output_dir="$tmp/out" "$@" > /dev/null 2>&1
	awk '{print $1 + $2}' "$tmp/time"
}
EVAP=(--set force.evaporation.polymer_fraction=0.06 --set force.evaporation.relative_humidity=0.165)
steps=${STEPS:-6000}
runs=${RUNS:-7}
LEN=(--set run.final_time=$(awk -v n="$steps" 'BEGIN{print n * 1e-8}')
     --set run.print_time=$(awk -v n="$steps" 'BEGIN{print n * 1e-8}'))
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
offs="" ons=""
for k in $(seq "$runs"); do
	offs="$offs $(cpu "${LEN[@]}")"
	ons="$ons $(cpu "${LEN[@]}" "${EVAP[@]}")"
done
echo "load after:  $(cut -d' ' -f1-3 /proc/loadavg)"
# RK4: 4 evaluations per step
python3 - "$((4 * steps))" "$offs" "$ons" <<'PY'
import statistics, sys
e, off, on = int(sys.argv[1]), [float(x) for x in sys.argv[2].split()], [float(x) for x in sys.argv[3].split()]
a, b = min(off), min(on)
print("CPU s, without:", " ".join("%.3f" % x for x in off))
print("CPU s, with:   ", " ".join("%.3f" % x for x in on))
print("without evaporation: best %.3g s CPU, %.3g us per evaluation" % (a, a / e * 1e6))
print("with evaporation:    best %.3g s CPU, %.3g us per evaluation" % (b, b / e * 1e6))
med = statistics.median(y / x - 1 for x, y in zip(off, on)) * 100
print("evaporation adds %.1f %% per evaluation (best of %d), %.1f %% (median of the pairs)" % ((b / a - 1) * 100, len(off), med))
PY
rm -rf "$tmp"
