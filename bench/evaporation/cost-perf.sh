#!/usr/bin/env bash
# bench/evaporation/cost-perf.sh [BUILD] [RUNS]: the cost of evaporation at
# 150 beads (cost.ini, 6000 RK4 steps) from perf's samples instead of CPU
# time, which a loaded machine inflates unevenly from run to run. The work
# of the code that evaporation does not touch (the Coulomb tiles, the
# geometry, the surface tension) is the same in both runs, so the ratio of
# the totals is share_off(those) / share_on(those). Prints one line a pair.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
runs=${2:-3}
tmp=$(mktemp -d)
EVAP=(--set force.evaporation.polymer_fraction=0.06 --set force.evaporation.relative_humidity=0.165)
share() {
	perf report -i "$1" --stdio --sort sym 2>/dev/null |
		grep -E "tiles_avx2|tiles_scalar|js_geom_compute|st_accel" |
		awk '{gsub("%", "", $1); s += $1} END {print s}'
}
for k in $(seq "$runs"); do
	for ev in off on; do
		extra=()
		[ $ev = on ] && extra=("${EVAP[@]}")
		perf record -q -o "$tmp/perf.$ev" -F 4000 "$build/jetspin" \
			--config "$root/bench/evaporation/cost.ini" --quiet \
			--set run.output_dir="$tmp/out" --set run.final_time=6e-5 \
			--set run.print_time=6e-5 "${extra[@]}" > /dev/null 2>&1
	done
	awk -v a="$(share "$tmp/perf.off")" -v b="$(share "$tmp/perf.on")" 'BEGIN {
		printf "unchanged code: %.2f %% of the samples without, %.2f %% with evaporation: evaporation adds %.1f %%\n", a, b, (a / b - 1) * 100 }'
done
rm -rf "$tmp"
