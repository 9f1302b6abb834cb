#!/usr/bin/env bash
# bench/evaporation/humidity.sh [BUILD]: dry radius and polymer fraction at
# the collector against the relative humidity and the temperature, on the
# short-gap jet of tests/e2e/check_evaporation.py (the demo's PVP jet over
# 0.3 cm at 2.25 statV, 6 % polymer, Yarin's constants, 4 ms): cheap enough
# to sweep, unlike case 3. Prints one line a run: T, RH, the means over the
# printed rows of the last 2 ms of cpc (polymer fraction of the collected
# beads), drc (their dry radius) and rc (the collector radius from V0, no
# solvent loss), and evf.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
tmp=$(mktemp -d)
printf "%8s %6s %10s %12s %12s %8s\n" "T(K)" "RH" "cpc" "drc(um)" "rc(um)" "evf"
for tr in "293.15 0" "293.15 0.165" "293.15 0.5" "293.15 0.9" "313.15 0.165" "273.15 0.165"; do
	set -- $tr
	"$build/jetspin" --config "$root/configs/demo.ini" --quiet \
		--set run.final_time=4e-3 --set run.print_time=1e-4 \
		--set jet.collector_distance=0.3 --set field.potential=2.25 \
		--set air.viscosity=0.15 --set force.evaporation.polymer_fraction=0.06 \
		--set force.evaporation.temperature="$1" \
		--set force.evaporation.relative_humidity="$2" \
		--set "output.statdat.keys=t cpc drc rc evf" \
		--set run.output_dir="$tmp/run" > /dev/null 2>&1
	awk -v T="$1" -v RH="$2" '!/^#/ && $2 >= 2e-3 && $3 > 0 { n++; a += $3; b += $4; c += $5; d += $6 }
		END { printf "%8s %6s %10.4f %12.4g %12.4g %8.4f\n", T, RH, a / n, b / n * 1e4, c / n * 1e4, d / n }' \
		"$tmp/run/statout.dat"
done
rm -rf "$tmp"
