#!/usr/bin/env bash
# Speed of the Coulomb plugins: builds the plugins in a portable (x86-64
# baseline) and, unless NATIVE=0, a -march=native (JETSPIN_NATIVE=ON) build,
# builds bench_coulomb.c (libdl and libm only) and prints its tables; draws
# them with gnuplot in $OUT/coulomb.png.
#
#   bench/coulomb/run.sh            # everything (a few minutes)
#   QUICK=1 bench/coulomb/run.sh    # no N = 1e5 (the direct sum there
#                                   # takes seconds per evaluation)
#   PAIRS=1 bench/coulomb/run.sh    # table 1 only (direct pair rates)
# JETSPIN_SIMD=avx2 (or sse2, avx512) measures that variant instead of the
# fastest the CPU has.
# Environment: OUT (default build/bench-coulomb), PORTABLE_DIR, NATIVE_DIR
# (existing build trees to use instead of building), NATIVE=0.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
out=${OUT:-$root/build/bench-coulomb}
mkdir -p "$out"

build() { # dir, extra cmake options
	local dir=$1
	shift
	cmake -S "$root" -B "$dir" -DCMAKE_BUILD_TYPE=Release \
		-DJETSPIN_MPI=OFF -DJETSPIN_TESTS=OFF "$@" > "$dir.configure.log" 2>&1 ||
		{ cat "$dir.configure.log"; exit 1; }
	cmake --build "$dir" -j"$(nproc)" --target js_coulomb_direct js_coulomb_tree \
		> "$dir.build.log" 2>&1 || { cat "$dir.build.log"; exit 1; }
}

portable=${PORTABLE_DIR:-$out/portable}
[ -n "${PORTABLE_DIR:-}" ] || build "$portable" -DJETSPIN_NATIVE=OFF
builds=("portable=$portable")
if [ "${NATIVE:-1}" != 0 ]; then
	native=${NATIVE_DIR:-$out/native}
	[ -n "${NATIVE_DIR:-}" ] || build "$native" -DJETSPIN_NATIVE=ON
	builds+=("native=$native")
fi

cc=${CC:-cc}
"$cc" -std=gnu11 -O2 -Wall -Wextra -I"$root/include" -I"$portable/include" \
	-I"$root/tests" "$root/bench/coulomb/bench_coulomb.c" \
	-o "$out/bench_coulomb" -ldl -lm

echo "# $(uname -m), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(date -u +%Y-%m-%d)"
quick=()
[ "${QUICK:-0}" = 0 ] || quick=(--quick)
[ "${PAIRS:-0}" = 0 ] || quick+=(--pairs)
BENCH_OUT=$out "$out/bench_coulomb" "${quick[@]}" "${builds[@]}" | tee "$out/bench.txt"

if command -v gnuplot > /dev/null; then
	nb=${#builds[@]}
	labels=""
	for b in "${builds[@]}"; do labels="$labels ${b%%=*}"; done
	gnuplot <<GP
set terminal pngcairo size 1300,560 noenhanced
set output "$out/coulomb.png"
labels = "$labels"
set multiplot layout 1,2 title "jetspin Coulomb plugins (whipping jet)"
set logscale xy; set grid; set key top left
set format y "%.0e"
set title "time per force evaluation"
set xlabel "beads N"; set ylabel "CPU seconds"
set xrange [700:1.5e5]
plot for [k = 1:$nb] "$out/times.dat" using 1:(column(3*k-1)) with linespoints pt 7 lw 2 title word(labels, k)." direct", \
     for [k = 1:$nb] "$out/times.dat" using 1:(column(3*k)) with linespoints pt 5 lw 2 title word(labels, k)." tree 1e-4", \
     for [k = 1:$nb] "$out/times.dat" using 1:(column(3*k+1)) with linespoints pt 9 lw 2 title word(labels, k)." tree 1e-6"
set title "coulomb_direct"
set ylabel "pair interactions per second per core"
set format y "%.1e"
set xrange [70:4500]
set yrange [1e8:*]
plot for [k = 1:$nb] "$out/pairs.dat" using 1:(column(k+1)) with linespoints pt 7 lw 2 title word(labels, k), \
     5e8 with lines dt 2 lc rgb "black" title "goal 5e8"
unset multiplot
GP
	echo "plot: $out/coulomb.png"
fi
