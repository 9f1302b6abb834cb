#!/usr/bin/env bash
# bench/case5/run.sh - manual case 5 (configs/case5.ini: case 3 with RK4
# and dynamic refinement) over a short window, compared row by row with the
# shipped version-1.21 log (tests/data/log-input-5.txt).
#
# The whole case is 0.2 s at dt = 1e-8 s (2e7 steps, several hundred
# beads): by default this runs the first 2e-3 s, where the log has rows at
# 1e-3 and 2e-3 s; the log's first refinement comes between 4e-3 and
# 5e-3 s, so -t 6e-3 shows a few of them.
#
# usage: bench/case5/run.sh [-b BUILD] [-t T_END] [-p v121|v120]
#                           [-s SPACING_CM] [-c mts|direct] [-o OUTDIR]
#                           [-- jetspin args]
#   -b  build directory holding jetspin (default: build)
#   -t  final time, s (default 2e-3)
#   -p  v121 (default): as the version that wrote the log - Coulomb
#       softening by the radius, both Coulomb forces of a pair divided by
#       the collector-side bead's mass, no dragging velocity, new elements
#       spaced at the threshold (0.4 cm), one bead's volume lost per remesh,
#       remeshes decided by the whole jet's bead estimate (remesh.guard);
#       v120: the file as it is (the manual's model; spacing l_step: ten
#       times the beads, far slower)
#   -s  [remesh] spacing in cm (overrides the profile's)
#   -c  mts (default: configs/case5.ini, the input's multiple-time-step
#       Coulomb) or direct (coulomb_direct, all pairs at every stage)
#   -o  output directory (default: out/case5)
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
build=$here/build
t_end=2e-3
profile=v121
spacing=
out=$here/out/case5
coulomb=mts
while getopts "b:t:p:s:c:o:" opt; do
	case $opt in
	b) build=$OPTARG ;;
	t) t_end=$OPTARG ;;
	p) profile=$OPTARG ;;
	s) spacing=$OPTARG ;;
	c) coulomb=$OPTARG ;;
	o) out=$OPTARG ;;
	*) sed -n '2,27p' "$0"; exit 2 ;;
	esac
done
shift $((OPTIND - 1))

mkdir -p "$out"
config=$here/configs/case5.ini
case $coulomb in
mts) ;;
direct) # the same case with the plain direct sum
	config=$out/case5-direct.ini
	sed -e '/^\[force.coulomb\]/,/^\[/{s/^plugin = coulomb_mts/plugin = coulomb_direct/;/^every\|^primary_cutoff\|^max_displacement/d}' \
		"$here/configs/case5.ini" >"$config" ;;
*) echo "unknown Coulomb $coulomb (mts or direct)" >&2; exit 2 ;;
esac
args=(--config "$config" --set "run.final_time=$t_end"
      --set "run.output_dir=$out")
case $profile in
v121) args+=(--set force.coulomb.softening=radius
             --set force.coulomb.pair_mass=downstream
             --set remesh.volume_loss=original
             --set remesh.guard=original
             --set nozzle.drag_velocity=no)
      [ -n "$spacing" ] || spacing=0.4 ;;
v120) ;;
*) echo "unknown profile $profile (v121 or v120)" >&2; exit 2 ;;
esac
[ -n "$spacing" ] && args+=(--set "remesh.spacing=$spacing")

mkdir -p "$out"
echo "jetspin ${args[*]} $*"
start=$(date +%s.%N)
"$build/jetspin" "${args[@]}" "$@" > "$out/log.txt"
end=$(date +%s.%N)
echo "wall time $(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }') s; log in $out/log.txt"

python3 - "$out/log.txt" "$here/tests/data/log-input-5.txt" "$t_end" \
	"$here/tests/e2e" <<'EOF'
import sys
log, ref_path, t_end, e2e = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4]
sys.path.insert(0, e2e)
from logref import log_rows

header, rows = None, []
with open(log) as f:
    for line in f:
        if line.startswith("#") and "step" in line:
            header = [w.split("[")[0] for w in line[1:].split()]
            continue
        s = line.split()
        if header and len(s) == len(header) and s[0].isdigit():
            rows.append(dict(zip(header, map(float, s))))
got = {round(r["t"], 9): r for r in rows}
ref = [r for r in log_rows(ref_path) if 0 < r["t"] <= t_end + 1e-12]
keys = ["x", "vn", "vc", "yz", "n", "nref", "angl"]
print("%-8s %-5s %18s %18s %10s" % ("t (s)", "key", "jetspin", "log 1.21", "rel diff"))
for r in ref:
    g = got.get(round(r["t"], 9))
    if g is None:
        print("%-8g missing in the run" % r["t"])
        continue
    for k in keys:
        a, b = g[k], r[k]
        rel = abs(a - b) / abs(b) if b else abs(a - b)
        print("%-8g %-5s %18.10g %18.10g %10.2e" % (r["t"], k, a, b, rel))
EOF
