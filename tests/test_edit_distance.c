/* tests/test_edit_distance.c - the bit-parallel js_edit_distance against
 * the textbook table, on fixed pairs and on random strings of every length
 * up to the 64 characters the bit vectors hold (small alphabets, so that
 * the distances are not all maximal, and arbitrary bytes). */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "params.h"

static size_t table(const char *a, size_t la, const char *b, size_t lb)
{
	size_t row[65];
	for (size_t j = 0; j <= lb; j++)
		row[j] = j;
	for (size_t i = 1; i <= la; i++) {
		size_t diag = row[0];
		row[0] = i;
		for (size_t j = 1; j <= lb; j++) {
			size_t up = row[j];
			size_t best = diag + (a[i - 1] != b[j - 1]);
			if (up + 1 < best)
				best = up + 1;
			if (row[j - 1] + 1 < best)
				best = row[j - 1] + 1;
			row[j] = best;
			diag = up;
		}
	}
	return row[lb];
}

static void fill(char *s, size_t n, int alphabet)
{
	for (size_t i = 0; i < n; i++)
		s[i] = alphabet ? (char)('a' + rand() % alphabet)
				: (char)(1 + rand() % 255);
	s[n] = '\0';
}

int main(void)
{
	static const struct {
		const char *a, *b;
		size_t d;
	} fixed[] = {
	    {"", "", 0},
	    {"", "abc", 3},
	    {"abc", "", 3},
	    {"kitten", "sitting", 3},
	    {"flaw", "lawn", 2},
	    {"density", "density mass", 5},
	    {"viscosty", "viscosity", 1},
	    {"integrator", "integrator", 0},
	    {"ab", "ba", 2},
	};
	for (size_t k = 0; k < sizeof fixed / sizeof fixed[0]; k++) {
		size_t d = js_edit_distance(fixed[k].a, fixed[k].b);
		CHECK(d == fixed[k].d, "'%s' '%s': %zu, expected %zu",
		      fixed[k].a, fixed[k].b, d, fixed[k].d);
	}
	/* beyond 64 characters the hint gives up: the longer length */
	char longer[80];
	memset(longer, 'x', 70);
	longer[70] = '\0';
	CHECK(js_edit_distance(longer, "x") == 70, "70 characters");

	srand(12345);
	char a[65], b[65];
	int bad = 0;
	for (int it = 0; it < 200000; it++) {
		int alphabet = it % 5 == 4 ? 0 : 2 + it % 4;
		size_t la = (size_t)(rand() % 65), lb = (size_t)(rand() % 65);
		fill(a, la, alphabet);
		fill(b, lb, alphabet);
		size_t want = table(a, la, b, lb);
		size_t got = js_edit_distance(a, b);
		if (got != want && bad++ < 10)
			CHECK(0, "'%s' (%zu) '%s' (%zu): %zu, expected %zu", a,
			      la, b, lb, got, want);
	}
	CHECK(bad == 0, "%d random pairs differ from the table", bad);
	printf("%d passed, %d failed\n", n_pass, n_fail);
	return n_fail != 0;
}
