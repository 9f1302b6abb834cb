#!/usr/bin/env bash
# bench/rotating/run.sh - issue 17's bench of the rotating field: the
# manual's test case 3 with `external potential type 3`, potential vector
# (30, 150, 150) statV, f = 2.5e4 Hz (bench/rotating/input.dat, the legacy
# input, read by the adapter), run to T_END (0.05 s) in two parts: to
# T_END - WINDOW with a checkpoint, then continued (--restart) with an
# extxyz frame every 2e-6 s (12.5 per field period) over the last WINDOW
# (4 ms). tipfreq.py checks statout.dat and the frames for NaN and measures
# how the tip turns in the y-z plane (the spectrum of its acceleration and
# its angle about the x axis).
#
# usage: bench/rotating/run.sh [-b BUILD] [-o OUTDIR] [-t T_END_S] [-w WINDOW_S]
#                              [-x "ARGS"]
#   defaults: build, out/rotating, 0.05 s, 0.004 s
#   -x  more jetspin arguments for the first part (e.g. the evaporation
#       plugin's section once it is merged)
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
build=$here/build out=$here/out/rotating t_end=0.05 window=0.004 extra=
while getopts "b:o:t:w:x:" opt; do
	case $opt in
	b) build=$OPTARG ;; o) out=$OPTARG ;; t) t_end=$OPTARG ;;
	w) window=$OPTARG ;; x) extra=$OPTARG ;;
	*) sed -n '2,17p' "$0"; exit 2 ;;
	esac
done
mkdir -p "$out"
t_ck=$(python3 -c "print(repr($t_end - $window))")
# shellcheck disable=SC2086
/usr/bin/time -f "part 1 to $t_ck s: %e s wall, %U s user" -o "$out/time.txt" \
	"$build/jetspin" "$here/bench/rotating/input.dat" \
	--set run.final_time="$t_ck" --set output.checkpoint.every="$t_ck" \
	--set run.output_dir="$out" --quiet $extra >"$out/log.txt" 2>"$out/err.txt"
/usr/bin/time -a -f "part 2 to $t_end s: %e s wall, %U s user" -o "$out/time.txt" \
	"$build/jetspin" --restart "$out/checkpoint.jsck" --set run.final_time="$t_end" \
	--set output.tip.plugin=extxyz --set output.tip.every=2e-6 \
	--set output.tip.file=tip.extxyz --quiet >>"$out/log.txt" 2>>"$out/err.txt"
cat "$out/time.txt"
python3 "$here/bench/rotating/tipfreq.py" "$out/statout.dat" "$out/tip.extxyz" 2.5e4 |
	tee "$out/result.txt"
