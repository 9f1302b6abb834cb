#!/usr/bin/env bash
# S = <cos 2 theta> of the segments that landed in a time window, its
# standard error from 16 batch means (as the print key matse), the mean
# landed radius and the number of landings, from a deposit.csv.
#   bash bench/drum/analyse.sh deposit.csv [T0 T1]   (seconds; default all)
# prints: n_land n_seg S se_S mean_radius_cm
set -euo pipefail
f=${1:?deposit.csv}
t0=${2:-0}
t1=${3:-1e300}
awk -F, -v t0="$t0" -v t1="$t1" '
	/^#/ || /^t_s/ { next }
	$1 >= t0 && $1 <= t1 {
		nl++; sr += $7
		if ($13 > 0) c[ns++] = $17
	}
	END {
		nb = 16; per = int(ns / nb); s = 0
		for (i = 0; i < ns; i++) s += c[i]
		S = ns ? s / ns : 0; se = 0
		if (per >= 2) {
			all = 0
			for (k = 0; k < nb; k++) {
				m[k] = 0
				for (i = k * per; i < (k + 1) * per; i++) m[k] += c[i] / per
				all += m[k] / nb
			}
			for (k = 0; k < nb; k++) se += (m[k] - all) ^ 2
			se = sqrt(se / (nb * (nb - 1)))
		}
		printf "%d %d %.4f %.4f %.6g\n", nl, ns, S, se, nl ? sr / nl : 0
	}' "$f"
