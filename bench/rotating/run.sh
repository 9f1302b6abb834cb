#!/usr/bin/env bash
# bench/rotating/run.sh - issue 17's bench of the rotating field: the
# manual's test case 3 with `external potential type 3`, potential vector
# (30, 150, 150) statV, f = 2.5e4 Hz (bench/rotating/input.dat, the legacy
# input, read by the adapter), run to 0.05 s with the tip's position printed
# every 2e-6 s; tipfreq.py then checks that no number is NaN and measures
# the frequency and sense at which the tip's y-z motion turns.
#
# usage: bench/rotating/run.sh [-b BUILD] [-o OUTDIR] [-t T_END_S] [-x "ARGS"]
#   defaults: build, out/rotating, 0.05 s
#   -x  more jetspin arguments (e.g. the evaporation plugin's section once
#       it is merged: "--set force.evaporation.plugin=...")
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
build=$here/build out=$here/out/rotating t_end=0.05 extra=
while getopts "b:o:t:x:" opt; do
	case $opt in
	b) build=$OPTARG ;; o) out=$OPTARG ;; t) t_end=$OPTARG ;;
	x) extra=$OPTARG ;;
	*) sed -n '2,13p' "$0"; exit 2 ;;
	esac
done
mkdir -p "$out"
# shellcheck disable=SC2086
/usr/bin/time -f "%e s wall, %U s user" -o "$out/time.txt" \
	"$build/jetspin" "$here/bench/rotating/input.dat" \
	--set run.final_time="$t_end" --set run.print_time=2e-6 \
	--set output.statdat.keys="t x y z n" --set output.statdat.digits=17 \
	--set run.output_dir="$out" --quiet $extra >"$out/log.txt" 2>"$out/err.txt"
cat "$out/time.txt"
python3 "$here/bench/rotating/tipfreq.py" "$out/statout.dat" 2.5e4 | tee "$out/result.txt"
