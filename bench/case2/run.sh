#!/usr/bin/env bash
# bench/case2/run.sh BUILD [OUT] [jetspin args]: manual case 2 (1-D, insertion
# and removal, RK4 at the log's 1e-7 s) through examples/input-2/input.dat for
# the whole 2 s, compared with the version-1.20 log at every print time: the
# bead count n and the collector current curc exactly, the tip x to 1e-6
# relative while it has not reached the collector. 2e7 RK4 steps.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:?usage: $0 BUILD [OUT] [jetspin args]}
out=${2:-$PWD/case2-out}
shift $(($# > 1 ? 2 : 1))
mkdir -p "$out"
cp "$here/examples/input-2/input.dat" "$out/"
(cd "$out" && /usr/bin/time -f "%e s wall" -o time.txt "$build/jetspin" input.dat "$@" >log.txt 2>err.txt)
python3 "$here/bench/case2/compare.py" "$out" "$here"
