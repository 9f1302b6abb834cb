#!/usr/bin/env bash
# bench/bem/cost.sh for two builds interleaved, ROUNDS times each (default
# 7), under nice -n 10: the best CPU time of one evaluation and of
# bem_field's accel alone for each build, with the load average before and
# after (a shared machine: compare the two, not the absolute figures).
#   bash bench/bem/cost-ab.sh BUILD_A BUILD_B [N] [ROUNDS]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
a=${1:?build A}
b=${2:?build B}
n=${3:-150}
rounds=${4:-7}
out=$(mktemp -d)
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
for ((k = 0; k < rounds; k++)); do
	for x in a b; do
		d=$a
		[ "$x" = b ] && d=$b
		nice -n 10 bash "$here/cost.sh" "$d" "$n" | head -1 >> "$out/$x"
	done
done
echo "load after:  $(cut -d' ' -f1-3 /proc/loadavg)"
for x in a b; do
	d=$a
	[ "$x" = b ] && d=$b
	# "... one evaluation E us, bem_field F us (P% of it)"
	awk -v d="$d" -v n="$n" '{
		for (i = 1; i <= NF; i++) {
			if ($i == "evaluation") e = $(i + 1)
			if ($i == "bem_field") f = $(i + 1)
		}
		if (NR == 1 || e < be) be = e
		if (NR == 1 || f < bf) bf = f
		p = 100 * f / e
		if (NR == 1 || p < lp) lp = p
		if (NR == 1 || p > hp) hp = p
	} END {
		printf "%s: N = %s, best of %d: one evaluation %.3g us, " \
		    "bem_field %.3g us CPU (%.1f%%; per round %.1f..%.1f%%)\n",
		    d, n, NR, be, bf, 100 * bf / be, lp, hp}' "$out/$x"
done
rm -rf "$out"
