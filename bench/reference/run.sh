#!/usr/bin/env bash
# The long reference runs that the default suite (scripts/test.sh) leaves
# out: ctest's `long` label, today case2_log (manual case 2 through its
# input.dat to 0.22 s against the version-1.20 log; 207 s on a Zen 3).
# Usage: bash bench/reference/run.sh [BUILD_DIR]   (default: build)
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$here/build}
[ -f "$build/CTestTestfile.cmake" ] || bash "$here/scripts/build.sh" "$build"
cd "$build" && ctest --output-on-failure -L long
