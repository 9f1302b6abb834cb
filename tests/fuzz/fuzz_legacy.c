/* tests/fuzz/fuzz_legacy.c - libFuzzer target: bytes as a JETSPIN input.dat,
 * through js_legacy_read_stream (in memory) and the validation of
 * js_run_setup().
 * Built by scripts/fuzz.sh (clang -fsanitize=fuzzer,address,undefined). */
#include <stdlib.h>

#include "harness.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
	if (jsf_init(NULL) != 0)
		abort();
	return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	jsf_check(data, size, JSF_LEGACY, NULL, 0);
	return 0;
}
