#!/usr/bin/env bash
# bench/evaporation/humidity.sh [BUILD] [OUT]: the dry radius and polymer
# fraction at the collector of the drying case 3 (configs/evaporation.ini,
# dp54 to 0.05 s) against the relative humidity (RHS) and the temperature
# (TS): bench/evaporation/table.sh, which runs them with case 3 with and
# without evaporation and prints both tables (README.md).
set -euo pipefail
exec bash "$(dirname "$0")/table.sh" "$@"
