#!/usr/bin/env bash
# bench/evaporation/table.sh [BUILD] [OUT]: the tables of issue 16 on the
# manual's case 3 (configs/case3.ini) and the same jet drying
# (configs/evaporation.ini), every run dp54 to 0.05 s (FINAL), the keys of
# the row at FINAL (interval means over the last print interval, 0.04..0.05 s,
# and the state at 0.05 s):
#  1. case 3 with and without evaporation, at RTOL (default 1e-6, atol 1e-9)
#     and at 1e-8 (the difference is the integration error of the figures);
#  2. the drying jet at relative humidities RHS (default 0 0.165 0.5 0.9,
#     20 C) and temperatures TS (default 273.15 283.15 293.15 303.15
#     313.15 K, RH 0.165), the saturation ratio and diffusivity at their
#     defaults (Seaver's c_eq(T), D_a(T)).
# Each run is nice -n 10, two at a time (JOBS); a run takes 2-20 s of CPU.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
out=${2:-/tmp/evaporation-table}
T=${FINAL:-0.05}
rtol=${RTOL:-1e-6}
rhs=${RHS:-0 0.165 0.5 0.9}
ts=${TS:-273.15 283.15 293.15 303.15 313.15}
jobs=${JOBS:-2}
keys="t x vn vc yz n angl lp rc curc"
ekeys="$keys cpc drc evf mut"
mkdir -p "$out"
run() { # name config rtol extra...
	local name=$1 cfg=$2 tol=$3 k=$keys
	shift 3
	[ "$cfg" = evaporation ] && k=$ekeys
	nice -n 10 "$build/jetspin" --config "$root/configs/$cfg.ini" --quiet \
		--set integrator.plugin=dp54 --set integrator.rtol="$tol" \
		--set run.final_time="$T" --set run.print_time=0.01 \
		--set "output.statdat.keys=$k" --set run.output_dir="$out/$name" \
		"$@" > "$out/$name.out" 2>&1 || echo "table.sh: $name failed (exit $?)" >&2
}
list=("case3 case3 $rtol" "evap evaporation $rtol" "case3-ref case3 1e-8" "evap-ref evaporation 1e-8")
for rh in $rhs; do list+=("rh-$rh evaporation $rtol --set force.evaporation.relative_humidity=$rh"); done
for t in $ts; do list+=("T-$t evaporation $rtol --set force.evaporation.temperature=$t"); done
i=0
for item in "${list[@]}"; do
	# shellcheck disable=SC2086
	run $item &
	i=$((i + 1))
	[ $((i % jobs)) -eq 0 ] && wait
done
wait
python3 - "$out" "$T" "$rhs" "$ts" <<'PY'
import math, os, sys
out, T, rhs, ts = sys.argv[1], float(sys.argv[2]), sys.argv[3].split(), sys.argv[4].split()
def last(name):
    rows, head = [], None
    for line in open(os.path.join(out, name, "statout.dat")):
        if line.startswith("#"):
            head = [w.split("[")[0] for w in line[1:].split()]
        elif line.strip():
            rows.append([float(v) for v in line.split()])
    r = {k: v for k, v in zip(head, rows[-1])}
    p = {k: v for k, v in zip(head, rows[-2])} if len(rows) > 1 else r
    assert abs(r["t"] - T) < 1e-9, (name, r["t"])
    for k, v in r.items():
        assert math.isfinite(v), (name, k)
    return r, p
rows = [("beads n", "n", 1, "%.0f"), ("collector speed vc (cm/s)", "vc", 1, "%.5g"),
        ("current at the collector curc (statC/s)", "curc", 1, "%.4g"),
        ("whipping: opening angle angl (deg)", "angl", 1, "%.4g"),
        ("tip distance from the axis yz (cm)", "yz", 1, "%.4g"),
        ("path length lp (cm)", "lp", 1, "%.4g"),
        ("rc from V0, no solvent loss (um)", "rc", 1e4, "%.4g"),
        ("polymer fraction at the collector cpc", "cpc", 1, "%.4g"),
        ("dry radius at the collector drc (um)", "drc", 1e4, "%.4g"),
        ("evaporated fraction of the solvent in the jet evf", "evf", 1, "%.4g"),
        ("mu/mu0 at the tip mut", "mut", 1, "%.4g")]
c, cp = last("case3"); e, ep = last("evap"); cr, _ = last("case3-ref"); er, _ = last("evap-ref")
def rel(a, b, k):
    return abs(a[k] - b[k]) / abs(b[k]) if b.get(k) else 0.0
print("| at %g s (means over the last 0.01 s) | case 3 | with evaporation | rel. diff. of rtol %s from 1e-8 (case 3 / evap.) | rel. change 0.04 -> 0.05 s (case 3 / evap.) |" % (T, os.environ.get("RTOL", "1e-6")))
print("|---|---|---|---|---|")
for label, k, s, f in rows:
    cv = (f % (c[k] * s)) if k in c else "-"
    ev = (f % (e[k] * s)) if k in e else "-"
    d1 = "%.1e" % rel(c, cr, k) if k in c else "-"
    d2 = "%.1e" % rel(e, er, k) if k in e else "-"
    s1 = "%.1e" % rel(c, cp, k) if k in c else "-"
    s2 = "%.1e" % rel(e, ep, k) if k in e else "-"
    print("| %s | %s | %s | %s / %s | %s / %s |" % (label, cv, ev, d1, d2, s1, s2))
print("| radius with its remaining solvent drc/sqrt(cpc) (um) | %.4g | %.4g | | |" % (c["rc"] * 1e4, e["drc"] / math.sqrt(e["cpc"]) * 1e4))
print()
print("%8s %6s %8s %10s %10s %9s %9s %8s %6s %8s" % ("T(K)", "RH", "cpc", "drc(um)", "wet(um)", "vc", "curc", "angl", "n", "evf"))
for name, T_, rh in [("rh-%s" % r, "293.15", r) for r in rhs] + [("T-%s" % t, t, "0.165") for t in ts]:
    r, _ = last(name)
    print("%8s %6s %8.4f %10.4g %10.4g %9.5g %9.4g %8.4g %6.0f %8.4f" % (T_, rh, r["cpc"], r["drc"] * 1e4,
          r["drc"] / math.sqrt(r["cpc"]) * 1e4 if r["cpc"] > 0 else float("nan"), r["vc"], r["curc"], r["angl"], r["n"], r["evf"]))
PY
