#!/usr/bin/env bash
# Needle-plate against the uniform field: runs configs/case3.ini and
# configs/needle-plate.ini (same voltage, same 16 cm) to T (default 0.05 s)
# and prints, side by side, over the last 0.02 s:
#  - where the straight segment ends: the distance from the nozzle at which
#    the jet first strays more than R_THR (0.1 cm) from the axis, mean over
#    the xyz frames;
#  - the whipping angle angl (deg), the current at the collector curc
#    (statC s^-1) and the radius at the collector rc (cm), means of the
#    print intervals (log and statout.dat).
#   bash bench/bem/compare.sh BUILD OUT [T] [JETSPIN OPTION...]
# Options after T go to both runs, e.g. the adaptive integrator:
#   bash bench/bem/compare.sh build OUT 0.05 --set integrator.plugin=dp54 \
#     --set integrator.rtol=1e-8
# RUN=0 reuses the runs in OUT (OUT/CASE.log and OUT/CASE/), summed over
# (T - 0.02 s, T] even if they went on longer.
set -euo pipefail
build=$(cd "${1:?build folder}" && pwd)
mkdir -p "${2:?output folder}"
out=$(cd "$2" && pwd)
T=${3:-0.05}
shift $(($# < 3 ? $# : 3))
root=$(cd "$(dirname "$0")/../.." && pwd)
for c in case3 needle-plate; do
	[ "${RUN:-1}" = 0 ] && continue
	rm -rf "${out:?}/$c"
	nice -n 10 "$build/jetspin" --config "$root/configs/$c.ini" \
		--set run.final_time="$T" --set run.output_dir="$out/$c" "$@" \
		> "$out/$c.log" 2>&1 &
done
wait
from=$(awk -v T="$T" 'BEGIN {print T - 0.02}')
summary() { # case
	local d=$out/$1
	# log rows: step t x vn vc yz n angl lp rc
	awk -v a="$from" -v b="$T" '$1 ~ /^[0-9]+$/ && $2 + 0 > a + 1e-12 &&
		$2 + 0 < b + 1e-12 {
		n++; angl += $8; rc += $10} END {
		printf "%.2f %.3g ", angl / n, rc / n}' "$out/$1.log"
	# statout.dat: step t x vn yz n curn curc
	awk -v a="$from" -v b="$T" '$1 !~ /^#/ && $2 + 0 > a + 1e-12 &&
		$2 + 0 < b + 1e-12 {n++; c += $8}
		END {printf "%.4g ", c / n}' "$d/statout.dat"
	# xyz frames: "frame at time T", then "C x y z" rows (cm)
	awk -v a="$from" -v b="$T" -v thr="${R_THR:-0.1}" '
		/frame at time/ {flush(); t = $4; k = 0; next}
		NF == 4 && $1 == "C" {if ($2 + 0 || $3 + 0 || $4 + 0) {
			k++; x[k] = $2; r[k] = sqrt($3 * $3 + $4 * $4)}}
		function flush(  i, s) {
			if (k == 0 || t + 0 <= a + 1e-12 || t + 0 > b + 1e-12)
				return
			s = 1e30
			for (i = 1; i <= k; i++) if (r[i] > thr && x[i] < s) s = x[i]
			if (s < 1e30) {m++; ls += s}}
		END {flush(); printf "%.3g\n", m ? ls / m : -1}' "$d/traj.xyz"
}
echo "means over ($from, $T] s"
printf "%-14s %12s %12s %14s %16s\n" case "angl(deg)" "rc(cm)" \
	"curc(statC/s)" "straight(cm)"
for c in case3 needle-plate; do
	read -r angl rc curc straight < <(summary "$c")
	printf "%-14s %12s %12s %14s %16s\n" "$c" "$angl" "$rc" "$curc" "$straight"
done
