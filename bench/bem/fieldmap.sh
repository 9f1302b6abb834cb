#!/usr/bin/env bash
# The field map of a case: builds bench/bem/fieldmap.c against a build's
# test kit, writes OUT/fieldmap.csv (the whole gap) and OUT/fieldmap-tip.csv
# (the first TIP cm below the needle): |E|, E_x, E_y (statV cm^-1) and the
# potential (statV) on the plane through the axis, and draws
# OUT/fieldmap.png: log10 |E| in colour, equipotentials in white, and the
# jet of an xyz file (its last frame, projected on the plane z = 0) on top.
#   bash bench/bem/fieldmap.sh BUILD CONFIG OUT [JET.xyz] [RMAX_cm] [TIP_cm]
set -euo pipefail
build=$(cd "${1:?build folder}" && pwd)
config=${2:?config file}
mkdir -p "${3:?output folder}"
out=$(cd "$3" && pwd)
jet=${4:-}
rmax=${5:-8}
tip=${6:-0.5}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
cc -O2 -std=gnu11 -Wall -Wextra -I "$root/include" -I "$build/include" \
	"$here/fieldmap.c" -o "$out/fieldmap" -L "$build/lib" \
	-Wl,-rpath,"$build/lib" -ljetspin_testkit -lm
"$out/fieldmap" "$config" "$build/plugins" "$out/fieldmap" "$rmax" "$tip" |
	tee "$out/fieldmap.txt"
# gnuplot's grids: the CSV files without header, whitespace separated
for m in fieldmap fieldmap-tip; do
	tail -n +2 "$out/$m.csv" | tr ',' ' ' > "$out/$m.dat"
done
V=$(awk -F= '/^\[field\]/ {f = 1} f && $1 ~ /^potential/ {print $2 + 0; exit}' "$config")
# the last frame of the xyz file: its beads' x and y in cm (the padding
# rows at the origin left out)
: > "$out/jet.dat"
if [ -n "$jet" ]; then
	awk 'NR == 1 {n = $1} /^ *[0-9]+ *$/ {start = NR} {line[NR] = $0}
	     END {for (i = start + 2; i <= start + 1 + n && i in line; i++) {
		  split(line[i], a, " ");
		  if (a[2] + 0 != 0 || a[3] + 0 != 0 || a[4] + 0 != 0)
			print a[2], a[3]}}' "$jet" > "$out/jet.dat"
fi
levels() { # fractions of V0
	awk -v V="$V" -v list="$1" 'BEGIN {n = split(list, f, " "); s = "";
		for (k = 1; k <= n; k++) s = s (k > 1 ? "," : "") V * f[k]; print s}'
}
gnuplot <<GP
set table '$out/contours.dat'
unset surface
set contour base
set view map
set cntrparam levels discrete $(levels "0.05 0.1 0.15 0.2 0.25 0.3 0.35 0.4 0.45 0.5 0.55 0.6 0.65 0.7 0.75 0.8 0.82 0.84 0.86 0.88 0.9 0.92 0.94 0.96 0.98")
splot '$out/fieldmap.dat' using 2:1:6 with lines
set cntrparam levels discrete $(levels "0.84 0.85 0.86 0.87 0.88 0.89 0.9 0.91 0.92 0.93 0.94 0.95 0.96 0.97 0.98 0.99")
set table '$out/contours-tip.dat'
splot '$out/fieldmap-tip.dat' using 2:1:6 with lines
unset table
reset
set terminal pngcairo size 1500,820 font ',11'
set output '$out/fieldmap.png'
set multiplot layout 1,2 title 'applied field on the plane through the axis ($(basename "$config")): log_{10} |E| / (statV cm^{-1}), equipotentials (white, in units of V_0 = $V statV), jet (black)'
set palette rgb 33,13,10
set cblabel 'log_{10} |E| / (statV cm^{-1})'
set xlabel 'y (cm)'
set ylabel 'x (cm): nozzle at 0, collector at $(awk -F= '/^collector_distance/ {print $2 + 0}' "$config") cm'
set yrange [*:*] reverse
set size ratio -1
set title 'the gap (levels every 0.05 V_0, every 0.02 V_0 above 0.8 V_0)'
plot '$out/fieldmap.dat' using 2:1:(log10(\$3)) with image notitle, \
     '$out/contours.dat' using 1:2 with lines lc rgb 'white' lw 1 notitle, \
     '$out/jet.dat' using 2:1 with linespoints pt 7 ps 0.3 lw 1.5 lc rgb 'black' title 'jet'
set title 'below the needle tip (levels every 0.01 V_0 from 0.84 V_0)'
set xrange [-$tip/2:$tip/2]
set yrange [$tip:0]
plot '$out/fieldmap-tip.dat' using 2:1:(log10(\$3)) with image notitle, \
     '$out/contours-tip.dat' using 1:2 with lines lc rgb 'white' lw 1 notitle, \
     '$out/jet.dat' using 2:1 with linespoints pt 7 ps 0.5 lw 1.5 lc rgb 'black' title 'jet'
unset multiplot
GP
echo "fieldmap.sh: $out/fieldmap.csv, $out/fieldmap-tip.csv, $out/fieldmap.png"
