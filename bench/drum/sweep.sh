#!/usr/bin/env bash
# The drum bench: case 3 (configs/drum.ini: dp54 at rtol 1e-8, 0.03 s) onto
# drums of radius R (RADII, default "5 50" cm) whose front is 16 cm from the
# nozzle, axis along z, at the surface speeds U of SPEEDS (cm/s, default the
# 0 .. 32000 rpm of configs/sweep-drum.ini on R = 5 cm), and case 3 on the
# static plane (plane-case3.ini). Per case, from deposit.csv, the segments
# landed in WINDOW (default 0.02 0.03 s): S = <cos 2 theta> per segment and
# S_len weighted by segment length, with standard errors (analyse.sh), the
# mean landed radius; into OUT/table.txt and the plot OUT/sweep.png (S
# against U over the jet's arrival speed on the plane). Two runs at a time
# (JOBS), each `nice -n 10`.
#   bash bench/drum/sweep.sh BUILD OUT [--reuse]   (--reuse: only analyse;
# without it, runs whose OUT/NAME/deposit.csv exists are not run again)
set -euo pipefail
build=$(cd "${1:?build folder}" && pwd)
mkdir -p "${2:?output folder}"
out=$(cd "$2" && pwd)
here=$(cd "$(dirname "$0")/../.." && pwd)
radii=${RADII:-5 50}
speeds=${SPEEDS:-0 523.6 1047.2 2094.4 4188.8 8377.6 16755.2 22000 44000 88000 176000 352000}
window=${WINDOW:-0.02 0.03}
T=${T:-0.03}
jobs=${JOBS:-2}
run() { # name, extra --set arguments
	local name=$1
	shift
	nice -n 10 "$build/jetspin" --config "$here/configs/drum.ini" --quiet \
		--set run.final_time="$T" --set run.output_dir="$out/$name" "$@" \
		> "$out/$name.log" 2>&1 || echo "sweep.sh: $name failed" >&2
}
if [ "${3:-}" != --reuse ]; then
	[ -f "$out/plane/deposit.csv" ] ||
		nice -n 10 "$build/jetspin" --config "$here/bench/drum/plane-case3.ini" \
			--quiet --set run.final_time="$T" --set run.output_dir="$out/plane" \
			--set output.statdat.keys="t x vc yz n rc nland mats matse matr" \
			> "$out/plane.log" 2>&1 &
	for R in $radii; do
		for U in $speeds; do
			[ -f "$out/drum_R${R}_U$U/deposit.csv" ] && continue
			while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do sleep 1; done
			rpm=$(awk -v u="$U" -v r="$R" 'BEGIN { printf "%.6g", u * 60 / (2 * 3.14159265358979 * r) }')
			run "drum_R${R}_U$U" --set collector.radius="$R" \
				--set collector.rpm="$rpm" &
		done
	done
	wait
fi
a="$here/bench/drum/analyse.sh"
# the jet's speed where it lands on the static plane, mean of vc over the
# window (statout.dat: step, t, x, vc, ...), and the speed at which fibre
# length lands there, v_dep = the length of the landed segments over the
# time they took (deposit.csv: t, ..., du, dw in columns 1, 14, 15)
read -r w0 w1 <<< "$window"
vjet=$(awk -v a="$w0" -v b="$w1" '!/^#/ && $2 >= a && $2 <= b { s += $4; n++ }
	END { printf "%.6g", s / n }' "$out/plane/statout.dat")
vdep=$(awk -F, -v a="$w0" -v b="$w1" '!/^#/ && !/^t_s/ && $1 >= a && $1 <= b {
	if (!n++) t0 = $1; t1 = $1; if ($13 > 0) l += sqrt($14 * $14 + $15 * $15) }
	END { printf "%.6g", l / (t1 - t0) }' "$out/plane/deposit.csv")
{
	echo "# case 3, landings in $w0 .. $w1 s; on the static plane v_jet = $vjet cm/s (vc), v_dep = $vdep cm/s"
	echo "# collector R_cm U_cm_s U/v_jet U/v_dep n_land n_seg S se_S S_len se_S_len mean_radius_cm"
	echo "plane - 0 0 0 $($a "$out/plane/deposit.csv" "$w0" "$w1")"
	for R in $radii; do
		for U in $speeds; do
			echo "drum $R $U $(awk -v u="$U" -v v="$vjet" -v w="$vdep" 'BEGIN { printf "%.3f %.4f", u / v, u / w }') $($a "$out/drum_R${R}_U$U/deposit.csv" "$w0" "$w1")"
		done
	done
} > "$out/table.txt"
cat "$out/table.txt"
# the kinematic model: loops laid at v_dep in every direction onto a surface
# moving at U = a v_dep; the segment's direction is that of a + e^(i phi),
# phi uniform: S = 0 for a <= 1, 1 - 1/a^2 above (per segment, each one a
# time step); S_len weighted by |a + e^(i phi)|
awk 'BEGIN { for (a = 0; a <= 10.0001; a += 0.02) { s = w = 0
	for (k = 0; k < 4000; k++) { p = 2 * 3.14159265358979 * (k + 0.5) / 4000
		x = a + cos(p); y = sin(p); l = sqrt(x * x + y * y)
		if (l > 0) { s += (x * x - y * y) / l; w += l } }
	printf "%.3f %.5f %.5f\n", a, (a > 1 ? 1 - 1 / (a * a) : 0), s / w } }' > "$out/kinematic.txt"
plots=""
for R in $radii; do
	plots="$plots '$out/table.txt' using (strcol(1) eq \"drum\" && \$2 == $R ? \$5 : 1/0):COL:ERR with yerrorlines pt 7 title 'drum R = $R cm',"
done
gnuplot <<GP
set terminal pngcairo size 900,800
set output '$out/sweep.png'
set multiplot layout 2,1 title 'case 3 onto drums (front 16 cm from the nozzle): landings in $w0 .. $w1 s'
set xlabel 'drum surface speed U / fibre deposition speed on the plane (v_{dep} = $vdep cm/s = $(awk -v a="$vdep" -v b="$vjet" 'BEGIN { printf "%.1f", a / b }') v_{jet})'
set ylabel 'S_{len} = <cos 2 theta> by length'
set yrange [-0.2:1.05]
set xrange [-0.2:*]
set key bottom right
plot $(echo "$plots" | sed 's/COL/10/g; s/ERR/11/g') \
     '$out/table.txt' using (strcol(1) eq "plane" ? 0 : 1/0):10:11 with yerrorbars pt 5 ps 1.5 title 'static plane', \
     '$out/kinematic.txt' using 1:3 with lines dt 2 lc rgb 'black' title 'kinematic model, by length', \
     '$out/kinematic.txt' using 1:2 with lines dt 3 lc rgb 'gray40' title 'kinematic model, per segment'
set ylabel 'mean landed radius (um)'
set autoscale y
plot $(echo "$plots" | sed 's/:COL:ERR with yerrorlines/:(1e4 * \$12) with linespoints/g') \
     '$out/table.txt' using (strcol(1) eq "plane" ? 0 : 1/0):(1e4 * \$12) with points pt 5 ps 1.5 title 'static plane'
unset multiplot
GP
echo "sweep.sh: $out/table.txt, $out/sweep.png"
