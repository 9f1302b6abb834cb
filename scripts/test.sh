#!/usr/bin/env bash
# Builds jetspin and runs the test suite twice: the release build, then a
# build with AddressSanitizer and UndefinedBehaviorSanitizer.
# Labels: `long` tests are the whole-span reference runs (bench/reference/
# run.sh runs them); `heavy` tests repeat code the others cover over long
# loops, so the sanitizer pass, 3-5x slower, skips them.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bash "$here/scripts/setup-debian.sh"
bash "$here/scripts/build.sh" "$here/build"
(cd "$here/build" && ctest --output-on-failure -j"$(nproc)" -LE long)
# serial: Open MPI itself leaks at MPI_Init/MPI_Finalize, which LeakSanitizer
# would report as ours
# -g1: line tables, all a sanitizer report needs; full -g doubles the
# compile time of the unrolled pair kernels (variable tracking)
bash "$here/scripts/build.sh" "$here/build-sanitize" -DJETSPIN_SANITIZE=ON -DJETSPIN_MPI=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	-DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG"
# plugins stay mapped so that sanitizer reports can name their frames
(cd "$here/build-sanitize" &&
	JETSPIN_NO_DLCLOSE=1 ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
	UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	ctest --output-on-failure -j"$(nproc)" -LE "long|heavy")
