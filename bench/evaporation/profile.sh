#!/usr/bin/env bash
# bench/evaporation/profile.sh OUT [PNG]: the radius and the polymer fraction
# along the jet in the last frame of OUT/traj.extxyz (a run with
# [force.evaporation] and [output.extxyz]), against the arc length from the
# nozzle: the radius without solvent loss (V0, the extxyz radius), the
# present radius sqrt(V/(pi l)) = dry_radius/sqrt(cp), the dry radius
# sqrt(cp0 V0/(pi l)), and cp on the right axis. Draws PNG (default
# OUT/profile.png) with gnuplot.
set -euo pipefail
out=${1:?output folder of a run}
png=${2:-$out/profile.png}
dat=$(mktemp)
awk '
	/Properties=/ {
		n = split($0, w, " "); split(w[1], p, ":"); k = 0; delete col
		for (i = 1; i + 2 <= length(p) + 1; i += 3) {
			name = p[i]; sub("Properties=", "", name); col[name] = k + 1; k += p[i + 2]
		}
		for (i = 2; i <= n; i++) if (w[i] ~ /^Time=/) { t = w[i]; sub("Time=", "", t) }
		frame++; nb = 0; next
	}
	NF > 5 && frame { nb++; x[frame, nb] = $(col["pos"]); y[frame, nb] = $(col["pos"] + 1)
		z[frame, nb] = $(col["pos"] + 2); r[frame, nb] = $(col["radius"])
		cp[frame, nb] = $(col["polymer_fraction"]); dr[frame, nb] = $(col["dry_radius"])
		cnt[frame] = nb; tt[frame] = t }
	END {
		f = frame; m = cnt[f]; s = 0
		printf "# t = %s s, %d beads: arc length from the nozzle (cm), radius V0, radius V, dry radius (um), cp\n", tt[f], m
		for (i = m - 1; i >= 1; i--) {
			dx = x[f, i] - x[f, i + 1]; dy = y[f, i] - y[f, i + 1]; dz = z[f, i] - z[f, i + 1]
			s += sqrt(dx * dx + dy * dy + dz * dz)
			if (cp[f, i] > 0) printf "%g %g %g %g %g\n", s, r[f, i] * 1e4, dr[f, i] / sqrt(cp[f, i]) * 1e4, dr[f, i] * 1e4, cp[f, i]
		}
	}' "$out/traj.extxyz" > "$dat"
title=$(head -1 "$dat" | sed 's/^# //; s/:.*//')
gnuplot <<GP
set terminal pngcairo size 1100,550 font ",11"
set output "$png"
set title "Drying jet, $title (configs/evaporation.ini)"
set xlabel "arc length from the nozzle (cm)"
set ylabel "radius (um)"
set logscale y
set y2label "polymer fraction cp"
set y2range [0:1.4]
set yrange [0.5:500]
set y2tics 0, 0.2, 1
set ytics nomirror
set key top right
plot "$dat" u 1:2 w l lw 2 t "radius without solvent loss (V0)", \
     "$dat" u 1:3 w l lw 2 t "radius sqrt(V/(pi l))", \
     "$dat" u 1:4 w l lw 2 dt 2 t "dry radius sqrt(cp0 V0/(pi l))", \
     "$dat" u 1:5 axes x1y2 w l lw 2 t "polymer fraction (right axis)"
GP
rm -f "$dat"
echo "profile: $png"
