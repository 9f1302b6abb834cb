#!/usr/bin/env bash
# Runs shortened versions of the manual's cases 1-6 (and the demo) with one
# build and writes every output into OUT/caseN/, so that two builds (before
# and after a change that must not move any number) can be compared byte for
# byte with bench/abi2/compare.sh.
#   bash bench/abi2/cases.sh BUILD OUT [SRC]
# SRC (default: this tree) gives configs/ and examples/: a build of an older
# commit runs that commit's case files (the [air] section is ABI 2's).
set -euo pipefail
build=$(cd "${1:?build folder}" && pwd)
mkdir -p "${2:?output folder}"
out=$(cd "$2" && pwd)
here=$(cd "${3:-$(dirname "$0")/../..}" && pwd)
run() {
	local name=$1; shift
	rm -rf "$out/$name"
	"$build/jetspin" --config "$here/configs/$name.ini" --quiet \
		--set run.output_dir="$out/$name" "$@" > "$out/$name.log" 2>&1
}
run case1
run case2 --set run.final_time=0.05
run case3 --set run.final_time=0.01
run case4 --set run.final_time=0.005 --set run.print_time=1e-3
run case5 --set run.final_time=0.004
run case6 --set run.final_time=0.002
run demo --set run.final_time=0.003
# the manual's input.dat files through the legacy adapter, 2 ms each
for k in 1 2 3 4 5 6; do
	rm -rf "$out/input-$k"
	mkdir -p "$out/input-$k"
	cp "$here/examples/input-$k/input.dat" "$out/input-$k/"
	(cd "$out/input-$k" && "$build/jetspin" input.dat --quiet \
		--set run.final_time=0.002 --set run.print_time=2e-4 \
		> ../input-$k.log 2>&1)
	rm "$out/input-$k/input.dat"
done
echo "cases.sh: outputs in $out"
