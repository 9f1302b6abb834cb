#!/usr/bin/env bash
# bench/case4/run.sh - manual case 4 (configs/case4.ini: the stochastic 3-D
# jet with air drag, lift and the random force, Platen) over several seeds;
# the steady-state means of each seed over T0..T_END are averaged and
# compared with the means of the version-1.20 log (tests/data/log-input-4.txt,
# one realisation, 0.03..0.5 s) within 3 standard errors of the difference.
#
# usage: bench/case4/run.sh [-b BUILD] [-d DT_S] [-t T_END_S] [-j JOBS]
#                           [-o OUTDIR] [-x "JETSPIN ARGS"] [SEED ...]
#   defaults: build, dt 2e-7 s, T_END 0.1 s, 1 job, out/case4, seeds 317 1 2 3
#   -x  more jetspin arguments, e.g. "--set force.airdrag.direction=original"
#       (the original's drag sign, which the log was made with)
# The original's log used dt = 1e-8 s for 0.5 s (5e7 steps, 20364 s on 24
# CPUs); Platen is strong order 1.5, so a coarser step changes the statistics
# of the jet little, except vn, whose release times are quantised by dt.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
build=$here/build dt=2e-7 t_end=0.1 jobs=1 out=$here/out/case4 extra=
while getopts "b:d:t:j:o:x:" opt; do
	case $opt in
	b) build=$OPTARG ;; d) dt=$OPTARG ;; t) t_end=$OPTARG ;;
	j) jobs=$OPTARG ;; o) out=$OPTARG ;; x) extra=$OPTARG ;;
	*) sed -n '2,16p' "$0"; exit 2 ;;
	esac
done
shift $((OPTIND - 1))
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(317 1 2 3)
mkdir -p "$out"
# the case without its trajectory writers: only the log table is used
sed '/^\[output.xyz\]/,$d' "$here/configs/case4.ini" >"$out/case4.ini"
one() {
	local s=$1 d=$out/seed-$1
	mkdir -p "$d"
	[ -s "$d/log.txt" ] && grep -q "Run summary" "$d/log.txt" && return 0
	(cd "$d" && /usr/bin/time -f "%e" -o time.txt "$build/jetspin" --config "$out/case4.ini" \
		--set run.seed="$s" --set run.timestep="$dt" --set run.final_time="$t_end" \
		--set run.print_time=1e-3 --set run.output_dir="$d" $extra >log.txt 2>err.txt)
}
export -f one
export out build dt t_end extra
printf '%s\n' "${seeds[@]}" | xargs -P "$jobs" -I{} bash -c 'one {}'
python3 "$here/bench/case4/stats.py" "$here/tests/data/log-input-4.txt" "$out" "${seeds[@]}"
