#!/usr/bin/env bash
# scripts/fuzz.sh - builds the libFuzzer targets of tests/fuzz/ with clang
# (AddressSanitizer, LeakSanitizer, UndefinedBehaviorSanitizer) into
# build-fuzz/, and runs each for a bounded time on a seed corpus made from
# configs/*.ini and examples/input-*/input.dat (plus the regression inputs
# and the bad-input catalogue).
#
#   scripts/fuzz.sh [SECONDS]      run each target SECONDS (default 60)
#   scripts/fuzz.sh --build        build only
#
# Environment: FUZZ_OUT (build folder, default <repo>/build-fuzz),
# FUZZ_JOBS (targets run at once, default 1), FUZZ_TARGETS (default
# "ini legacy"), FUZZ_FORK (default 1: libFuzzer's -fork=N mode, which goes on after
# a crash and collects every distinct one; empty: the plain mode, which stops
# at the first), FUZZ_CORPUS (a folder kept
# between runs, outside the repository; default: a temporary one),
# FUZZ_RUNS (stop after this many executions, within SECONDS; default: no
# limit), CC (default clang, else clang-14).
#
# Without FUZZ_CORPUS the corpora live in a temporary folder that is removed
# at the end; crash/leak/timeout artifacts are kept in build-fuzz/artifacts/. Each one
# found is to be copied to tests/fuzz/regressions/ini/ or legacy/ (the
# fuzz_replay ctest replays them). Exit status: 0 when no target found
# anything, 1 otherwise, 2 when the build failed.
set -euo pipefail

SRC=$(cd "$(dirname "$0")/.." && pwd)
OUT=${FUZZ_OUT:-$SRC/build-fuzz}
TIME=60
BUILD_ONLY=0
case "${1:-}" in
--build) BUILD_ONLY=1 ;;
'') ;;
*[!0-9]*) echo "usage: $0 [SECONDS|--build]" >&2; exit 2 ;;
*) TIME=$1 ;;
esac
TARGETS=${FUZZ_TARGETS:-ini legacy}
JOBS=${FUZZ_JOBS:-1}
FUZZ_FORK=${FUZZ_FORK-1}

CC=${CC:-}
if [ -z "$CC" ] || ! "$CC" --version 2>/dev/null | grep -q clang; then
	CC=$(command -v clang || command -v clang-14 || true)
fi
if [ -z "$CC" ]; then
	echo "fuzz.sh: clang not found (Debian: apt-get install clang)" >&2
	exit 2
fi

mkdir -p "$OUT/include/jetspin" "$OUT/obj" "$OUT/plugins" "$OUT/artifacts"
VERSION=$(sed -n 's/^project(jetspin VERSION \([0-9.]*\).*/\1/p' "$SRC/CMakeLists.txt")
sed -e "s/@PROJECT_VERSION@/${VERSION:-0}/" -e 's/@JS_WITH_MPI@/0/' \
	"$SRC/include/jetspin/version.h.in" >"$OUT/include/jetspin/version.h.new"
if ! cmp -s "$OUT/include/jetspin/version.h.new" "$OUT/include/jetspin/version.h"; then
	mv "$OUT/include/jetspin/version.h.new" "$OUT/include/jetspin/version.h"
else
	rm -f "$OUT/include/jetspin/version.h.new"
fi

SAN="-fsanitize=address,undefined -fno-sanitize-recover=undefined \
 -fsanitize-coverage-ignorelist=$SRC/tests/fuzz/coverage-ignore.txt"
CFLAGS="-std=gnu11 -g -O1 -fno-omit-frame-pointer -ffp-contract=off $SAN \
 -Wall -Wextra -Wno-unused-parameter \
 -I$SRC/include -I$OUT/include -I$SRC/core"
INIH_CFLAGS=$(pkg-config --cflags inih 2>/dev/null || true)
INIH_LIBS=$(pkg-config --libs inih 2>/dev/null || echo -linih)
LIBS="$INIH_LIBS -lgsl -lgslcblas -ldl -lm"

# Rebuilds out when a source (or a header of the folders) is newer.
stale() {
	local out=$1
	shift
	[ -e "$out" ] || return 0
	local f
	for f in "$@" "$SRC"/include/jetspin/*.h "$SRC"/core/*.h \
		"$SRC"/tests/fuzz/coverage-ignore.txt "$0"; do
		[ "$f" -nt "$out" ] && return 0
	done
	return 1
}

echo "fuzz.sh: building with $CC into $OUT"
# Plugins: built like the CMake modules, instrumented for coverage.
for src in "$SRC"/plugins/*/*.c; do
	base=$(basename "$src" .c)
	so="$OUT/plugins/js_$base.so"
	extra=""
	case "$base" in gsl_* | akima) extra="-lgsl -lgslcblas" ;; esac
	if stale "$so" "$src" "$(dirname "$src")"/*.h; then
		$CC $CFLAGS -fsanitize=fuzzer-no-link -fPIC -shared \
			-fvisibility=hidden -o "$so" "$src" $extra -lm
	fi
done
# Core: every source but the command line and the MPI layer.
OBJS=()
for src in "$SRC"/core/*.c "$SRC"/tests/fuzz/harness.c; do
	base=$(basename "$src" .c)
	case "$base" in main | comm_mpi) continue ;; esac
	obj="$OUT/obj/$base.o"
	if stale "$obj" "$src" "$SRC"/tests/fuzz/*.h; then
		$CC $CFLAGS $INIH_CFLAGS -fsanitize=fuzzer-no-link \
			-DJS_PLUGIN_RELDIR_INSTALL='"../lib/jetspin/plugins"' \
			-c -o "$obj" "$src"
	fi
	OBJS+=("$obj")
done
for t in ini legacy; do
	$CC $CFLAGS -fsanitize=fuzzer -o "$OUT/fuzz_$t" \
		"$SRC/tests/fuzz/fuzz_$t.c" "${OBJS[@]}" $LIBS
done
echo "fuzz.sh: built $OUT/fuzz_ini and $OUT/fuzz_legacy ($(ls "$OUT"/plugins/*.so | wc -l) plugins)"
[ "$BUILD_ONLY" = 1 ] && exit 0

if [ -n "${FUZZ_CORPUS:-}" ]; then
	WORK=$FUZZ_CORPUS
else
	WORK=$(mktemp -d "${TMPDIR:-/tmp}/jetspin-fuzz.XXXXXX")
	trap 'rm -rf "$WORK"' EXIT
fi
mkdir -p "$WORK/ini" "$WORK/legacy"
n=0
for f in "$SRC"/configs/*.ini "$SRC"/tests/fuzz/regressions/ini/* \
	"$SRC"/tests/bad-input/*.ini; do
	[ -f "$f" ] && cp "$f" "$WORK/ini/seed-$(basename "$f")"
done
for f in "$SRC"/examples/input-*/input.dat "$SRC"/tests/fuzz/regressions/legacy/* \
	"$SRC"/tests/bad-input/*.dat; do
	[ -f "$f" ] && cp "$f" "$WORK/legacy/seed$((n++))-$(basename "$f")"
done

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1:quarantine_size_mb=8:malloc_context_size=12}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export JETSPIN_FUZZ_PLUGINS="$OUT/plugins"

run_target() {
	local t=$1
	local log="$OUT/fuzz_$t.log"
	local maxlen=8192 fork=() runs=()
	[ -n "${FUZZ_RUNS:-}" ] && runs=(-runs="$FUZZ_RUNS")
	[ "$t" = legacy ] && maxlen=4096
	if [ -n "${FUZZ_FORK:-}" ]; then
		fork=(-fork="$FUZZ_FORK" -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1)
	fi
	local before
	before=$(ls "$OUT"/artifacts/ | grep -c "^$t-" || true)
	echo "fuzz.sh: fuzz_$t for ${TIME} s (log: $log)"
	set +e
	"$OUT/fuzz_$t" -max_total_time="$TIME" -timeout=10 -rss_limit_mb=2560 \
		-max_len="$maxlen" -print_final_stats=1 -dict="$SRC/tests/fuzz/$t.dict" \
		"${fork[@]}" "${runs[@]}" -artifact_prefix="$OUT/artifacts/$t-" "$WORK/$t" >"$log" 2>&1
	local rc=$?
	set -e
	local execs
	execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
	# fork mode prints "#N: cov: ..." lines instead of the final stats
	[ -z "$execs" ] && execs=$(sed -n 's/^#\([0-9]*\): cov:.*/\1/p' "$log" | tail -1)
	local after
	after=$(ls "$OUT"/artifacts/ | grep -c "^$t-" || true)
	[ "$after" != "$before" ] && rc=1
	echo "fuzz.sh: fuzz_$t: exit $rc, ${execs:-?} executions," \
		"$(grep -c -E '^==[0-9]+==ERROR|runtime error|^SUMMARY' "$log" || true) sanitizer lines"
	return $rc
}

status=0
npass=0
nfail=0
pids=()
if [ "$JOBS" -gt 1 ]; then
	for t in $TARGETS; do
		run_target "$t" &
		pids+=($!)
	done
	for p in "${pids[@]}"; do
		if wait "$p"; then npass=$((npass + 1)); else nfail=$((nfail + 1)); status=1; fi
	done
else
	for t in $TARGETS; do
		if run_target "$t"; then npass=$((npass + 1)); else nfail=$((nfail + 1)); status=1; fi
	done
fi
if [ "$status" != 0 ]; then
	echo "fuzz.sh: FINDINGS (crash, leak, timeout or out-of-memory inputs):" >&2
	for f in "$OUT"/artifacts/*; do
		[ -f "$f" ] && echo "fuzz.sh: artifact: $f ($(stat -c %s "$f") bytes)" >&2
	done
	for t in $TARGETS; do
		grep -m 3 -E '^==[0-9]+==ERROR|runtime error|^SUMMARY|Test unit written' 			"$OUT/fuzz_$t.log" >&2 || true
	done
	echo "fuzz.sh: copy each to tests/fuzz/regressions/{ini,legacy}/ (fuzz_replay replays them)" >&2
fi
# one line per run that CI logs can read: a target passes when it ran its
# time without a finding
echo "fuzz: $npass passed, $nfail failed"
exit $status
