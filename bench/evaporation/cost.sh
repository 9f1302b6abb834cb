#!/usr/bin/env bash
# bench/evaporation/cost.sh [BUILD]: CPU seconds per right-hand-side
# evaluation of a 150-bead jet (cost.ini) without and with [force.evaporation]
# (6 % polymer, Yarin's constants), the best of 5 alternating runs each, from
# the process's user+system time (a loaded machine inflates wall time, not
# CPU time). Prints both and the ratio.
#   STEPS=4000 (RK4 steps a run, 4 evaluations each), RUNS=5 (pairs)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
ini=$root/bench/evaporation/cost.ini
tmp=$(mktemp -d)
cpu() { # extra args: prints the CPU seconds of one run
	local t0 t1
	t0=$(awk '{print $14 + $15 + $16 + $17}' /proc/self/stat 2>/dev/null || echo 0)
	/usr/bin/time -f "%U %S" -o "$tmp/time" "$build/jetspin" --config "$ini" --quiet \
		--set run.output_dir="$tmp/out" "$@" > /dev/null 2>&1
	awk '{print $1 + $2}' "$tmp/time"
}
EVAP=(--set force.evaporation.polymer_fraction=0.06 --set force.evaporation.relative_humidity=0.165)
steps=${STEPS:-4000}
runs=${RUNS:-5}
LEN=(--set run.final_time=$(awk -v n="$steps" 'BEGIN{print n * 1e-8}')
     --set run.print_time=$(awk -v n="$steps" 'BEGIN{print n * 1e-8}'))
best_off=1e9 best_on=1e9
for k in $(seq "$runs"); do
	a=$(cpu "${LEN[@]}")
	b=$(cpu "${LEN[@]}" "${EVAP[@]}")
	best_off=$(awk -v x="$a" -v y="$best_off" 'BEGIN{print (x < y) ? x : y}')
	best_on=$(awk -v x="$b" -v y="$best_on" 'BEGIN{print (x < y) ? x : y}')
done
# RK4: 4 evaluations per step
awk -v a="$best_off" -v b="$best_on" -v e="$((4 * steps))" 'BEGIN {
	printf "without evaporation: %.3g s CPU, %.3g us per evaluation\n", a, a / e * 1e6
	printf "with evaporation:    %.3g s CPU, %.3g us per evaluation\n", b, b / e * 1e6
	printf "evaporation adds %.1f %% per evaluation\n", (b / a - 1) * 100 }'
rm -rf "$tmp"
