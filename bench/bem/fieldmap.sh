#!/usr/bin/env bash
# The field map of a case: builds bench/bem/fieldmap.c against a build's
# test kit, writes OUT/fieldmap.csv (|E|, E_x, E_y and the potential on the
# plane through the axis, statV cm^-1 and statV) and draws OUT/fieldmap.png:
# log10 |E| in colour, equipotentials every V0/20 (and V0/100 near the
# needle), and the jet of an xyz file (its last frame, projected on the
# plane z = 0) on top.
#   bash bench/bem/fieldmap.sh BUILD CONFIG OUT [JET.xyz] [RMAX_cm]
set -euo pipefail
build=$(cd "${1:?build folder}" && pwd)
config=${2:?config file}
mkdir -p "${3:?output folder}"
out=$(cd "$3" && pwd)
jet=${4:-}
rmax=${5:-8}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
cc -O2 -std=gnu11 -Wall -Wextra -I "$root/include" -I "$build/include" \
	"$here/fieldmap.c" -o "$out/fieldmap" -L "$build/lib" \
	-Wl,-rpath,"$build/lib" -ljetspin_testkit -lm
"$out/fieldmap" "$config" "$build/plugins" "$out/fieldmap.csv" 321 301 "$rmax" |
	tee "$out/fieldmap.txt"
V=$(awk -F= '/^\[field\]/{f=1} f && $1 ~ /^potential/ {print $2+0; exit}' "$config")
# the last frame of the xyz file: its beads' x and y in cm
: > "$out/jet.dat"
if [ -n "$jet" ]; then
	awk 'NR == 1 {n = $1} /^ *[0-9]+ *$/ {start = NR} {line[NR] = $0}
	     END {for (i = start + 2; i <= start + 1 + n && i in line; i++)
		  {split(line[i], a, " "); print a[2], a[3]}}' "$jet" > "$out/jet.dat"
fi
gnuplot <<GP
set datafile separator ','
set table '$out/contours.dat'
unset surface
set contour base
set view map
set cntrparam levels discrete $(awk -v V="$V" 'BEGIN {s = ""; for (k = 1; k < 20; k++) s = s (k > 1 ? "," : "") V * k / 20; for (k = 96; k < 100; k++) s = s "," V * k / 100; print s}')
splot '$out/fieldmap.csv' every ::1 using 2:1:6 with lines
unset table
reset
set datafile separator ','
set terminal pngcairo size 900,1100 font ',11'
set output '$out/fieldmap.png'
set title 'applied field on the plane through the axis: log_{10} |E| (statV cm^{-1}), equipotentials every V_0/20 (V_0/100 near V_0), jet'
set xlabel 'y (cm)'
set ylabel 'x (cm), nozzle at 0, collector at h'
set yrange [*:*] reverse
set size ratio -1
set cblabel 'log_{10} |E| / (statV cm^{-1})'
set palette rgb 33,13,10
plot '$out/fieldmap.csv' every ::1 using 2:1:(log10(\$3)) with image notitle, \
     '$out/contours.dat' using 1:2 with lines lc rgb 'white' lw 1 notitle, \
     '$out/jet.dat' using 2:1 with points pt 7 ps 0.4 lc rgb 'black' title 'jet'
GP
echo "fieldmap.sh: $out/fieldmap.csv, $out/fieldmap.png"
