#!/usr/bin/env bash
# Draws the pictures of a run folder with gnuplot after the run (the `plot`
# output draws them while it goes): the jet of the last frame (side view
# x-y and end view y-z), coloured by the radius of its elements when the
# run wrote traj.extxyz, else from traj.xyz; and the statistics of
# statout.dat against time.
#
#   plot.sh RUN_FOLDER [XYZ_RESCALE]
#
# traj.xyz holds cm times [output.xyz] rescale, which the file does not
# record: give that rescale (default 1) when the run has no traj.extxyz
# (always cm), so that the axes are in cm.
set -euo pipefail
dir=${1:?usage: plot.sh RUN_FOLDER [XYZ_RESCALE]}
rescale=${2:-1}
command -v gnuplot >/dev/null || {
	echo "plot.sh: gnuplot not found (Debian: apt-get install gnuplot-nox)" >&2
	exit 1
}
stat=$dir/statout.dat
ext=$dir/traj.extxyz
traj=$dir/traj.xyz
if [ -f "$ext" ]; then
	# last complete frame: x y z radius, from the nozzle to the leading
	# bead (gnuplot colours a segment by its end point, so each element
	# gets its own radius)
	awk 'state == 0 { n = $1; c = 0; state = 1; next }
	     state == 1 { hdr = $0; state = n > 0 ? 2 : 0; next }
	     state == 2 { row[++c] = $2 " " $3 " " $4 " " $5
	                  if (c == n) { state = 0; last = n; lhdr = hdr
	                                for (i = 1; i <= n; i++) keep[i] = row[i] } }
	     END { for (i = last; i >= 1; i--) print keep[i]
	           if (match(lhdr, /Time=[^ ]+/))
	                   print substr(lhdr, RSTART + 5, RLENGTH - 5) > "/dev/stderr" }' \
		"$ext" > "$dir/jet_last.dat" 2> "$dir/jet_last.time"
	t=$(cat "$dir/jet_last.time")
	rm -f "$dir/jet_last.time"
	gnuplot <<GP
set terminal pngcairo size 1200,500 noenhanced
set output "$dir/jet.png"
set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')
set cblabel "radius (cm)" offset 1,0; set grid
# both views centred on the nozzle axis, at least as wide as the jet
stats "$dir/jet_last.dat" using 2 nooutput name "Y"
stats "$dir/jet_last.dat" using 3 nooutput name "Z"
stats "$dir/jet_last.dat" using 4 nooutput name "R"
max(a, b) = a > b ? a : b
e = 1.1 * max(max(max(abs(Y_min), abs(Y_max)), max(abs(Z_min), abs(Z_max))), R_max)
h = e / 1.5; p = 10**floor(log10(h)); m = h / p
step = (m >= 5 ? 5 : m >= 2 ? 2 : 1) * p
# colour bar: four intervals, with the digits that tell its labels apart
# (the radius varies by 1e-4 of itself in a young jet)
dr = R_max - R_min
set cbtics 1.0 * (dr > 0 ? dr / 4 : 1)
nd = dr > 0 ? ceil(log10(R_max / dr)) + 2 : 3
set format cb sprintf("%%.%dg", nd)
set multiplot title "jet at t = $t s"
set origin 0,0; set size 0.56,0.93
set yrange [-e:e]; set ytics step
set title "side view"; set xlabel "x (cm)"; set ylabel "y (cm)"
plot "$dir/jet_last.dat" using 1:2:4 with linespoints lc palette lw 1.5 pt 7 ps 0.8 notitle
unset colorbox; set origin 0.66,0; set size ratio -1 0.34,0.93
# every other tick when there are five or more: the labels of the narrow
# view would touch
set xrange [-e:e]; set xtics 1.0 * (2 * e / step >= 4 ? 2 * step : step)
set title "end view"; set xlabel "y (cm)"; set ylabel "z (cm)"
plot "$dir/jet_last.dat" using 2:3:4 with linespoints lc palette lw 1.5 pt 7 ps 0.8 notitle
unset multiplot
GP
elif [ -f "$traj" ]; then
	# last frame: its header line tells how many atoms follow
	awk 'NR==FNR { if ($0 ~ /^frame at time/) last = FNR; next }
	     FNR > last && NF == 4 && !($2 == 0 && $3 == 0 && $4 == 0) {
	             print $2 / f, $3 / f, $4 / f }' f="$rescale" \
		"$traj" "$traj" > "$dir/jet_last.dat"
	t=$(grep "^frame at time" "$traj" | tail -1 | awk '{print $4}')
	gnuplot <<GP
set terminal pngcairo size 1200,500 noenhanced
set output "$dir/jet.png"
set multiplot layout 1,2 title "jet at t = $t s"
set title "side view"; set xlabel "x (cm)"; set ylabel "y (cm)"; set grid
plot "$dir/jet_last.dat" using 1:2 with linespoints pt 7 ps 0.6 lc rgb "#1f77b4" title "beads"
set title "end view"; set xlabel "y (cm)"; set ylabel "z (cm)"; set size ratio -1
plot "$dir/jet_last.dat" using 2:3 with linespoints pt 7 ps 0.6 lc rgb "#d62728" title "beads"
unset multiplot
GP
fi
if [ -f "$stat" ]; then
	# columns: step then the keys of the header line
	cols=$(head -1 "$stat" | sed 's/^#//')
	gnuplot <<GP
set terminal pngcairo size 1200,800 noenhanced
set output "$dir/stats.png"
set key off; set grid
# digits enough to tell the tick labels of a slowly changing key apart
set format y "%.8g"
keys = "$cols"
n = words(keys) - 2
set multiplot layout 2, (n + 1) / 2 title "statistics against time"
# about four time ticks, whatever the length of the run
stats "$stat" using 2 nooutput name "T"
ht = T_max > 0 ? T_max / 4 : 1; pt = 10**floor(log10(ht)); mt = ht / pt
set xtics 0, (mt >= 5 ? 5 : mt >= 2 ? 2 : 1) * pt
set xtics rotate by 30 right; set format x "%.2g"; set bmargin 4
do for [i = 3:words(keys)] {
	set title word(keys, i); set xlabel "t (s)"
	plot "$stat" using 2:i with lines lw 2
}
unset multiplot
GP
fi
ls "$dir"/*.png 2>/dev/null || true
