#!/usr/bin/env bash
# The needle's field against one whole evaluation (bench/bem/cost.c):
#   bash bench/bem/cost.sh BUILD [N] [METHOD]
set -euo pipefail
build=$(cd "${1:?build folder}" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
exe=$(mktemp -d)/cost
cc -O2 -std=gnu11 -Wall -Wextra -I "$root/include" -I "$build/include" \
	"$here/cost.c" -o "$exe" -L "$build/lib" -Wl,-rpath,"$build/lib" \
	-ljetspin_testkit -lm
"$exe" "$build/plugins" "${2:-150}" "${3:-table}"
