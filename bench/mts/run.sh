#!/usr/bin/env bash
# bench/mts/run.sh - coulomb_mts against coulomb_direct on manual case 5
# (configs/case5.ini, version-1.21 profile as bench/case5/run.sh: softening
# by the radius, no dragging velocity, new elements spaced 0.4 cm) over a
# short window: wall time, and the deviation of x, n, rc, lp at the last
# print from the direct run, for a few `every` values (primary cutoff 1 cm,
# maximum displacement 0.1 cm, as the input).
#
# usage: bench/mts/run.sh [-b BUILD] [-t T_END] [-s SPACING_CM]
#                         [-e "EVERY..."] [-o OUTDIR]
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
build=$here/build
t_end=4e-3
spacing=0.4
everies="3 10 100"
out=$here/out/mts
while getopts "b:t:s:e:o:" opt; do
	case $opt in
	b) build=$OPTARG ;;
	t) t_end=$OPTARG ;;
	s) spacing=$OPTARG ;;
	e) everies=$OPTARG ;;
	o) out=$OPTARG ;;
	*) sed -n '2,12p' "$0"; exit 2 ;;
	esac
done
mkdir -p "$out"
# the direct run: case5.ini with the multiple-step keys of [force.coulomb]
# dropped (coulomb_direct does not declare them)
awk '/^\[/ { sec = $0 }
     sec == "[force.coulomb]" && /^(every|primary_cutoff|max_displacement) =/ { next }
     sec == "[force.coulomb]" && /^plugin =/ { print "plugin = coulomb_direct"; next }
     { print }' "$here/configs/case5.ini" > "$out/case5-direct.ini"
base=(--set "run.final_time=$t_end" --set "run.final_time=$t_end"
      --set force.coulomb.softening=radius --set nozzle.drag_velocity=no
      --set "remesh.spacing=$spacing" --set "output.log.keys=t x n rc lp nms erms"
      --set output.xyz.every=1 --set output.frames.every=1
      --set output.pdb.every=1)

run() { # name, extra args...
	local name=$1; shift
	local start end
	start=$(date +%s.%N)
	local cfg=$here/configs/case5.ini
	[ "$name" = direct ] && cfg=$out/case5-direct.ini
	"$build/jetspin" --config "$cfg" "${base[@]}" \
		--set "run.output_dir=$out/$name" "$@" \
		> "$out/$name.log"
	end=$(date +%s.%N)
	awk -v a="$start" -v b="$end" 'BEGIN { printf "%.2f", b - a }' > "$out/$name.time"
}

run direct
for e in $everies; do
	run "every$e" --set "force.coulomb.every=$e"
done

python3 - "$out" "$t_end" "$spacing" direct $(for e in $everies; do echo "every$e"; done) <<'PY'
import sys
out, t_end, spacing, names = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
def last_row(path):
    rows = []
    for line in open(path):
        f = line.split()
        if len(f) == 8 and f[0].isdigit():
            rows.append([float(v) for v in f[1:]])
    return rows
ref = last_row("%s/direct.log" % out)
tref = float(open("%s/direct.time" % out).read())
print("case 5 (v121 profile, spacing %s cm) to t = %s s; deviations at the "
      "last print from coulomb_direct" % (spacing, t_end))
print("%-8s %8s %8s %12s %6s %12s %12s %8s %12s" % (
    "run", "wall s", "speedup", "x (cm)", "dn", "drc (cm)", "dlp (cm)",
    "nms", "erms (dyne)"))
for nm in names:
    rows = last_row("%s/%s.log" % (out, nm))
    t = float(open("%s/%s.time" % (out, nm)).read())
    r, q = rows[-1], ref[-1]
    # columns: t x n rc lp nms erms
    print("%-8s %8.2f %8.2f %12.4g %6d %12.4g %12.4g %8.4g %12.4g" % (
        nm, t, tref / t, r[1] - q[1], int(r[2] - q[2]), r[3] - q[3],
        r[4] - q[4], r[5], r[6]))
    if nm != "direct":
        # the largest deviation of x and lp over all prints
        mx = max(abs(a[1] - b[1]) for a, b in zip(rows, ref))
        ml = max(abs(a[4] - b[4]) for a, b in zip(rows, ref))
        print("%-8s max over prints: |dx| %.4g cm, |dlp| %.4g cm" % ("", mx, ml))
PY
