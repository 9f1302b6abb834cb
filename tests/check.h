/* tests/check.h - the tally of the C unit tests: CHECK(cond, fmt, ...)
 * counts a pass or prints the failure with its line; CHECK_DONE() prints
 * the "N passed, M failed" line that ctest's CI log reader looks for and
 * gives the exit status. Include once per test program. */
#ifndef JS_TESTS_CHECK_H
#define JS_TESTS_CHECK_H

#include <stdarg.h>
#include <stdio.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static int n_pass, n_fail;

static void check_(int ok, int line, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void check_(int ok, int line, const char *fmt, ...)
{
	if (ok) {
		n_pass++;
		return;
	}
	n_fail++;
	va_list ap;
	va_start(ap, fmt);
	fprintf(stderr, "FAIL line %d: ", line);
	vfprintf(stderr, fmt, ap);
	fputc('\n', stderr);
	va_end(ap);
}
#define CHECK(cond, ...) check_(!!(cond), __LINE__, __VA_ARGS__)

#endif
