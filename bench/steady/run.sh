#!/usr/bin/env bash
# bench/steady/run.sh BUILD [OUT]: case 3 to 0.05 s with Heun at the manual's
# fixed 1e-8 s and with the adaptive dp54 at rtol 1e-7 and 1e-8 (events
# located), printing every 1e-3 s; then the steady-state means over
# 0.03..0.05 s of vn, vc, yz, n, angl, lp, rc of each adaptive run against
# the Heun run's (issue 4's 0.1 % goal). The Heun run takes a few minutes.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:?usage: $0 BUILD [OUT]}
out=${2:-$PWD/steady-out}
mkdir -p "$out"
# the case without its trajectory writer: only the log table is compared
sed '/^\[output.xyz\]/,$d' "$here/configs/case3.ini" >"$out/case3.ini"
common=(--config "$out/case3.ini" --set run.final_time=0.05 --set run.print_time=1e-3
	--set "output.log.keys=t x vn vc yz n angl lp rc")
run() {
	local name=$1
	shift
	(cd "$out" && mkdir -p "$name" && cd "$name" &&
		/usr/bin/time -f "%e s wall" -o time.txt "$build/jetspin" "${common[@]}" "$@" >log.txt 2>err.txt)
}
[ -s "$out/heun-1e-8/log.txt" ] && grep -q "Run summary" "$out/heun-1e-8/log.txt" ||
	run heun-1e-8 --set integrator.plugin=heun --set run.timestep=1e-8
run dp54-1e-7 --set integrator.plugin=dp54 --set integrator.rtol=1e-7
run dp54-1e-8 --set integrator.plugin=dp54 --set integrator.rtol=1e-8
python3 "$here/bench/steady/compare.py" "$out" heun-1e-8 dp54-1e-7 dp54-1e-8
