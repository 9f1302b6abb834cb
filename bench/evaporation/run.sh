#!/usr/bin/env bash
# bench/evaporation/run.sh [BUILD] [OUT] [FINAL_TIME]: the comparisons of
# issue 16, each a run of its own into OUT (default /tmp/evaporation-bench):
#  - case3: configs/case3.ini (no evaporation), the baseline;
#  - evap:  configs/evaporation.ini (case 3 with 6 % PEO in water at 20 C and
#           16.5 % humidity);
#  - failing: bench/evaporation/input.dat, the development line's failing
#           configuration (Platen air drag at -1000 cm/s, refinement, Yarin's
#           evaporation) through the legacy adapter, with the remesher's
#           new elements at the threshold as the development line spaces
#           them (remesh.spacing = 0.4 cm; jetspin's default l_step makes
#           the second remesh at 3 ms give 1762 beads), Platen at DT
#           (default 1e-7 s; the input's 5e-9 s is 20 times slower), with
#           the run-away guard's default (it stops at 6.9 ms, exit 4: see
#           README.md);
# all to FINAL_TIME (default 0.05 s), then prints the last rows of their
# logs and the collector means (table.sh). Long: case 3 takes 5e6 steps.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
out=${2:-/tmp/evaporation-bench}
T=${3:-0.05}
keys="t x vn vc yz n angl lp rc curc"
mkdir -p "$out"
"$build/jetspin" --config "$root/configs/case3.ini" --quiet --set run.final_time="$T" \
	--set run.output_dir="$out/case3" --set "output.log.keys=$keys" > "$out/case3.log" 2>&1 &
"$build/jetspin" --config "$root/configs/evaporation.ini" --quiet --set run.final_time="$T" \
	--set run.output_dir="$out/evap" > "$out/evap.log" 2>&1 &
mkdir -p "$out/failing"
cp "$root/bench/evaporation/input.dat" "$out/failing/"
(cd "$out/failing" && "$build/jetspin" input.dat --set run.final_time="$T" --set remesh.spacing=0.4 \
	--set run.timestep="${DT:-1e-7}" \
	--set "output.log.keys=$keys nref cpc drc evf mut" \
	--set "output.statdat.keys=t x vn yz n curn curc nref cpc drc evf mut" \
	--set output.extxyz.every=1e-3 > run.out 2>&1) &
wait
for r in case3 evap failing/; do echo "== $r"; tail -3 "$out/$r"*/statout.dat 2>/dev/null || true; done
