#!/usr/bin/env bash
# The alignment of the segments that landed in a time window, from a
# deposit.csv: S = <cos 2 theta> per segment (each landing's segment from
# its landed chain neighbour counts once, as the print key mats), and S_len
# = sum l cos 2 theta / sum l weighted by the segment's length l on the
# surface (the orientation of the fibre's length, what a picture of the mat
# shows), each with its standard error from 16 batch means of consecutive
# segments (as the print key matse; for S_len the ratio of the batch sums),
# the mean landed radius and the number of landings.
#   bash bench/drum/analyse.sh deposit.csv [T0 T1]   (seconds; default all)
# prints: n_land n_seg S se_S S_len se_S_len mean_radius_cm
set -euo pipefail
f=${1:?deposit.csv}
t0=${2:-0}
t1=${3:-1e300}
awk -F, -v t0="$t0" -v t1="$t1" 'BEGIN { ns = 0 }
	/^#/ || /^t_s/ { next }
	$1 >= t0 && $1 <= t1 {
		nl++; sr += $7
		if ($13 > 0) { c[ns] = $17; l[ns++] = sqrt($14 * $14 + $15 * $15) }
	}
	function se(wt,   k, i, per, m, w, all, v) {
		per = int(ns / nb)
		if (per < 2)
			return 0
		for (k = 0; k < nb; k++) {
			m[k] = w[k] = 0
			for (i = k * per; i < (k + 1) * per; i++) {
				m[k] += (wt ? l[i] : 1) * c[i]; w[k] += wt ? l[i] : 1
			}
			m[k] /= w[k]; all += m[k] / nb
		}
		for (k = 0; k < nb; k++) v += (m[k] - all) ^ 2
		return sqrt(v / (nb * (nb - 1)))
	}
	END {
		nb = 16; s = sl = sw = 0
		for (i = 0; i < ns; i++) { s += c[i]; sl += l[i] * c[i]; sw += l[i] }
		printf "%d %d %.4f %.4f %.4f %.4f %.6g\n", nl, ns, (ns ? s / ns : 0),
			se(0), (sw > 0 ? sl / sw : 0), se(1), (nl ? sr / nl : 0)
	}' "$f"
