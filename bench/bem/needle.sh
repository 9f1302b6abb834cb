#!/usr/bin/env bash
# The needle's tip field against the hyperboloid estimate and the
# hemisphere-on-a-post fits (bench/bem/needle.c): the needle of
# configs/needle-plate.ini (R = 0.035 cm, L = 3 cm, d = 16 cm) refined in
# panels, then swept in L (alone and on a plate of radius 6 (d + L)) and in
# d (alone, L = 3 and 1000 cm).
#   bash bench/bem/needle.sh
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
exe=$(mktemp -d)/needle
cc -O2 -std=gnu11 -Wall -Wextra "$here/needle.c" -o "$exe" -lgsl -lgslcblas -lm
echo "# R L d plate panels E_tip(statV/cm per statV) E/estimate beta beta/CPO2D beta/EV charge(statC)"
echo "# panels: tip panels, growth, largest panel (cm)"
for p in "24 1.15 0.5" "48 1.15 0.5" "48 1.03 0.02"; do
	for plate in 0 -1; do
		# shellcheck disable=SC2086
		"$exe" 0.035 3 16 $plate $p
	done
done
echo "# L sweep, d = 16 cm: alone, then on the plate"
for plate in 0 -1; do
	for L in 0.3 1 3 5 7 8 10 12 14 16 20 30 100 300; do
		"$exe" 0.035 "$L" 16 $plate
	done
done
echo "# d sweep, alone: L = 3 cm, then L = 1000 cm (a semi-infinite rod)"
for L in 3 1000; do
	for d in 0.35 1 3 16 50 160; do
		"$exe" 0.035 "$L" "$d" 0
	done
done
