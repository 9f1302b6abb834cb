#!/usr/bin/env bash
# Parallel efficiency of the replicated-data MPI layer on this machine: a
# fixed jet of N = 500 .. 4000 beads, RK4, on 1 and 2 ranks, time per step
# from the run summary (best of REPEAT runs each, default 3, same machine,
# same build; about 2e9 pair interactions per run, so that the set-up and
# the first step do not weigh).
# Usage: bench/scaling/run.sh [build-dir]   (the build must have MPI)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:-$root/build}
bin=$build/jetspin
"$bin" --version | grep -q MPI || { echo "$bin is not an MPI build" >&2; exit 2; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
out=$(mktemp -d)
printf "%6s %6s %14s %14s %10s %10s\n" N steps "1 rank s/step" "2 ranks s/step" speedup efficiency
for n in 500 1000 2000 4000; do
	# about 2e9 pair interactions per run and rank count
	steps=$(( 2000000000 / (4 * n * n) ))
	[ "$steps" -lt 5 ] && steps=5
	len=$(awk -v n="$n" 'BEGIN { print n * 0.01 }')
	tend=$(awk -v s="$steps" 'BEGIN { printf "%.10g", s * 1e-9 }')
	for np in 1 2; do
		: > "$out/t-$n-$np.all"
		for r in $(seq "${REPEAT:-3}"); do
			mpirun -np "$np" --bind-to core "$bin" --config "$here/fixed_jet.ini" \
				--set jet.points="$n" --set jet.initial_length="$len" \
				--set run.final_time="$tend" --set run.print_time="$tend" \
				--set run.output_dir="$out" > "$out/log-$n-$np.txt"
			awk '/time per step/ { print $4 }' "$out/log-$n-$np.txt" >> "$out/t-$n-$np.all"
		done
		sort -g "$out/t-$n-$np.all" | head -1 > "$out/t-$n-$np"
	done
	t1=$(cat "$out/t-$n-1"); t2=$(cat "$out/t-$n-2")
	awk -v n="$n" -v s="$steps" -v a="$t1" -v b="$t2" \
		'BEGIN { printf "%6d %6d %14.4g %14.4g %10.3f %10.3f\n", n, s, a, b, a / b, a / b / 2 }'
done
rm -rf "$out"
