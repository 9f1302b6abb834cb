#!/usr/bin/env bash
# The direct pair kernels of two builds side by side (issue 21): ns per
# distinct pair (each pair computed once) and distinct pairs per second per
# core at N = 100 .. 3000 (bench_coulomb --pairs: thread CPU time, best of
# its batches), for AVX2 with 1/R^3 by sqrt and division, AVX2 with the
# refined estimate (JETSPIN_AVX2_FACTOR), AVX2 with the version-1.21
# profile (--v121: softening = radius, pair_mass = downstream) and SSE2.
# Each table is run REPS times, the two builds alternately, and the best
# of the runs is printed, with the load average before and after.
#   bash bench/coulomb/kernels.sh BASE_BUILD NEW_BUILD [REPS]
# A build before JETSPIN_AVX2_FACTOR ignores it (its AVX2 kernel has one
# factor, the estimate).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
base=$(cd "${1:?base build}" && pwd)
new=$(cd "${2:?new build}" && pwd)
reps=${3:-3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"${CC:-cc}" -std=gnu11 -O2 -Wall -Wextra -I"$root/include" -I"$new/include" \
	-I"$root/tests" "$root/bench/coulomb/bench_coulomb.c" \
	-o "$tmp/bench_coulomb" -ldl -lm
echo "# $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), family $(grep -m1 'cpu family' /proc/cpuinfo | cut -d: -f2 | tr -d ' '), $(date -u '+%Y-%m-%d %H:%M') UTC, load $(cut -d' ' -f1-3 /proc/loadavg)"
table() { # title simd factor [--v121]
	local title=$1 simd=$2 factor=$3
	shift 3
	: > "$tmp/rows"
	for r in $(seq 1 "$reps"); do
		for b in base new; do
			local dir=$base
			[ $b = new ] && dir=$new
			JETSPIN_SIMD=$simd JETSPIN_AVX2_FACTOR=$factor BENCH_OUT=$tmp \
				"$tmp/bench_coulomb" --quick --pairs "$@" "$b=$dir" 2>&1 |
				awk -v b=$b '$1 ~ /^[0-9]+$/ && NF == 4 { print b, $1, $4 }' >> "$tmp/rows"
		done
	done
	python3 - "$title" "$tmp/rows" <<'PY'
import sys
best = {}
for line in open(sys.argv[2]):
    b, n, t = line.split()
    k = (b, int(n))
    best[k] = min(best.get(k, 1e30), float(t))
print("\n" + sys.argv[1])
print("%6s %12s %12s %12s %12s" % ("N", "base ns", "new ns", "base pairs/s", "new pairs/s"))
for n in sorted({n for _, n in best}):
    a, b = best[("base", n)], best[("new", n)]
    print("%6d %12.3f %12.3f %12.3e %12.3e" % (n, a, b, 1e9 / a, 1e9 / b))
PY
}
table "avx2, 1/R^3 by sqrt and division (ns per distinct pair, best of $reps)" avx2 divide
table "avx2, 1/R^3 by the refined estimate" avx2 estimate
table "avx2, --v121 (softening = radius, pair_mass = downstream)" avx2 auto --v121
table "sse2" sse2 auto
echo "# load at the end $(cut -d' ' -f1-3 /proc/loadavg)"
