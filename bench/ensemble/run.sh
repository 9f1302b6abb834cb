#!/usr/bin/env bash
# bench/ensemble/run.sh - ensembles through the sweep (issue 23).
#
#   bash bench/ensemble/run.sh [-b BUILD] [-o OUT] [-n RANKS] case4|chaos
#
# case4: manual case 4 (stochastic: air drag, lift, the random force;
#   Platen) as bench/case4/run.sh runs it (dt 2e-7 s, the original's drag
#   rule, force.airdrag.direction = original, print every 1e-3 s, no
#   trajectory writers), 8 seeds (317 1 2 ... 7) to 0.1 s, window
#   0.03..0.1 s; then stats.py: the ensemble means and standard errors of
#   n yz angl lp rc vc vn against the shipped version-1.20 log's (one run,
#   0.03..0.5 s, batch-means error), z with the ensemble's error.
# chaos: case 3 at twice the charge density (88000 statC cm^-3; Heun,
#   dt 2e-7 s, print every 5e-4 s), chaotic: two runs whose nozzle phases
#   differ by 1e-9 rad part by O(1) in yz within 9 ms (results.txt). 8
#   realizations differing only in the nozzle's perturbation phase
#   (realizations = 8, vary = phase: shifts 2 pi k / 8) to 0.04 s, window
#   0.015..0.04 s; then stats.py: each key's spread across realizations and
#   which keys are realization-independent to 1 %.
# The realizations run as the sweep's cases on RANKS MPI ranks (default 2,
# one realization per rank), under nice.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
build=$here/build out=$here/out/ensemble ranks=2
while getopts "b:o:n:" opt; do
	case $opt in
	b) build=$OPTARG ;; o) out=$OPTARG ;; n) ranks=$OPTARG ;;
	*) sed -n '2,24p' "$0"; exit 2 ;;
	esac
done
shift $((OPTIND - 1))
what=${1:?case4 or chaos}
mkdir -p "$out"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
mpi() { if [ "$ranks" -gt 1 ]; then mpirun -np "$ranks" "$@"; else "$@"; fi; }
case $what in
case4)
	{ printf '[sweep]\nseeds = 317 1 2 3 4 5 6 7\nkeys = n yz angl lp rc vc vn x\n'
	  printf 'window = 0.03 0.1\noutput_dir = %s/case4\n\n' "$out"
	  sed '/^\[output.xyz\]/,$d' "$here/configs/case4.ini"; } > "$out/case4.ini"
	nice -n 10 mpi "$build/jetspin" --config "$out/case4.ini" --set run.timestep=2e-7 \
		--set run.final_time=0.1 --set run.print_time=1e-3 \
		--set force.airdrag.direction=original
	python3 "$here/bench/ensemble/stats.py" case4 "$out/case4" \
		"$here/tests/data/log-input-4.txt" ;;
chaos)
	{ printf '[sweep]\nrealizations = 8\nvary = phase\nwindow = 0.015 0.04\n'
	  printf 'output_dir = %s/chaos\n\n' "$out"
	  sed '/^\[output.xyz\]/,$d' "$here/configs/case3.ini"; } > "$out/chaos.ini"
	nice -n 10 mpi "$build/jetspin" --config "$out/chaos.ini" --set jet.density_charge=88000 \
		--set run.timestep=2e-7 --set run.final_time=0.04 --set run.print_time=5e-4
	python3 "$here/bench/ensemble/stats.py" chaos "$out/chaos" ;;
*) echo "run.sh: expected case4 or chaos, not '$what'" >&2; exit 2 ;;
esac
