#!/usr/bin/env bash
# Seven jets on a hexagonal patch 1 cm apart (configs/multijet-hex7.ini),
# Heun at 2e-7 s to T (default 0.03 s), with the deposition record; draws
# the landings coloured by jet (OUT/mat_jets.png, with the mat pictures) and
# prints the landings per jet after 0.02 s (bench/multijet/landings.py).
#   bash bench/multijet/hex7.sh BUILD OUT [T]
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:?build folder}" && pwd)
out=${2:?output folder}
T=${3:-0.03}
mkdir -p "$out"
nice -n 10 "$build/jetspin" --config "$here/configs/multijet-hex7.ini" \
	--set run.final_time="$T" --set run.timestep=2e-7 --set run.print_time=1e-3 \
	--set output.xyz.every="$T" --set output.deposit.file=deposit.csv \
	--set output.deposit.draw=yes --set run.output_dir="$out" > "$out/run.log"
python3 "$here/bench/multijet/landings.py" "$out" 0.02
