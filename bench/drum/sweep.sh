#!/usr/bin/env bash
# The drum bench: configs/sweep-drum.ini (case 3 onto a drum of R = 5 cm at
# 0 .. 32000 rpm) and case 3 on the static plane (plane-case3.ini), then per
# case S = <cos 2 theta> of the segments landed in 0.02 .. 0.03 s with its
# standard error and the mean landed radius (analyse.sh), into OUT/table.txt
# and the plot OUT/sweep.png (S and the radius against the surface speed
# over the jet's arrival speed on the plane).
#   bash bench/drum/sweep.sh BUILD OUT [--reuse]   (--reuse: only analyse)
set -euo pipefail
build=$(cd "${1:?build folder}" && pwd)
mkdir -p "${2:?output folder}"
out=$(cd "$2" && pwd)
here=$(cd "$(dirname "$0")/../.." && pwd)
if [ "${3:-}" != --reuse ]; then
	(cd "$out" && "$build/jetspin" --config "$here/configs/sweep-drum.ini" \
		--quiet > sweep.log 2>&1)
	"$build/jetspin" --config "$here/bench/drum/plane-case3.ini" --quiet \
		--set run.output_dir="$out/plane" > "$out/plane.log" 2>&1
fi
a="$here/bench/drum/analyse.sh"
# the jet's speed where it lands on the static plane, mean of vc over the window
# (the run log's rows: step, t, x, vc, ...)
vjet=$(awk '$2 ~ /^[0-9.e-]+$/ && $2 >= 0.02 && $2 <= 0.03 { s += $4; n++ }
	END { printf "%.6g", s / n }' "$out/plane.log")
{
	echo "# case 3, landings in 0.02 .. 0.03 s; v_jet = $vjet cm/s (vc on the plane)"
	echo "# collector rpm U_cm_s U/v_jet n_land n_seg S se_S mean_radius_cm"
	echo "plane - 0 0 $($a "$out/plane/deposit.csv" 0.02 0.03)"
	k=0
	for rpm in $(sed -n 's/^collector.rpm = //p' "$here/configs/sweep-drum.ini"); do
		d=$(printf "%s/sweep-drum/case_%04d" "$out" $k)
		U=$(awk -v r=$rpm 'BEGIN { printf "%.1f", 2 * 3.14159265358979 * 5 * r / 60 }')
		echo "drum $rpm $U $(awk -v u=$U -v v=$vjet 'BEGIN { printf "%.3f", u / v }') $($a "$d/deposit.csv" 0.02 0.03)"
		k=$((k + 1))
	done
} > "$out/table.txt"
cat "$out/table.txt"
gnuplot <<GP
set terminal pngcairo size 900,700
set output '$out/sweep.png'
set multiplot layout 2,1 title 'case 3 onto a drum (R = 5 cm): landings in 0.02 .. 0.03 s'
set xlabel 'drum surface speed / jet speed at landing (v_{jet} = $vjet cm/s)'
set ylabel 'S = <cos 2 theta>'
set yrange [-0.2:1.05]
set key bottom right
plot '$out/table.txt' using (strcol(1) eq "drum" ? \$4 : 1/0):7:8 with yerrorlines pt 7 title 'drum', \
     '' using (strcol(1) eq "plane" ? 0 : 1/0):7:8 with yerrorbars pt 5 ps 1.5 title 'static plane'
set ylabel 'mean landed radius (um)'
set autoscale y
plot '$out/table.txt' using (strcol(1) eq "drum" ? \$4 : 1/0):(1e4 * \$9) with linespoints pt 7 title 'drum', \
     '' using (strcol(1) eq "plane" ? 0 : 1/0):(1e4 * \$9) with points pt 5 ps 1.5 title 'static plane'
unset multiplot
GP
echo "sweep.sh: $out/table.txt, $out/sweep.png"
