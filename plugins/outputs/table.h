/* table.h - rows of print keys, shared by the terminal table (log) and the
 * statistics file (statdat): one column per key, 10 significant digits. */
#ifndef JS_OUTPUT_TABLE_H
#define JS_OUTPUT_TABLE_H

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jetspin/jetspin.h>

#define JS_TABLE_DIGITS(def)                                                   \
	{                                                                      \
		"digits", JS_PT_INT, def, JS_DIM_NONE, JS_PF_MIN | JS_PF_MAX,  \
		    6, 17, NULL, "significant digits of every number"          \
	}

typedef struct js_table {
	const js_host *host;
	js_ctx *ctx;
	js_obs_key *keys;
	size_t nkeys;
	int csv;
	int digits; /* significant digits of every number */
	unsigned long rows;
} js_table;

static inline int js_table_init(js_table *t, const js_host *host, js_ctx *ctx,
				const js_params *p)
{
	const js_value *k = host->param(p, "keys");
	t->host = host;
	t->ctx = ctx;
	t->digits = (int)host->param(p, "digits")->i;
	t->nkeys = k->nitems;
	if (!t->nkeys)
		return host->error(ctx, JS_ERR_CONFIG,
				   "%s:%d: keys: empty; give at least one "
				   "print key (t x n ...)",
				   k->file, k->line);
	t->keys = calloc(t->nkeys, sizeof *t->keys);
	if (!t->keys)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	for (size_t i = 0; i < t->nkeys; i++) {
		int rc = host->obs_find(ctx, k->items[i], &t->keys[i]);
		if (rc != JS_OK)
			return rc;
	}
	return JS_OK;
}

/* "vx (cm s^-1)" -> "vx[cm.s^-1]": one word per column, so that any tool
 * that splits on blanks finds as many names as columns. */
static inline void js_table_word(const char *label, char *out, size_t n)
{
	size_t k = 0;
	int in_unit = 0;
	for (const char *p = label; *p && k + 2 < n; p++) {
		if (*p == '(') {
			in_unit = 1;
			if (k && out[k - 1] == ' ')
				k--;
			out[k++] = '[';
		} else if (*p == ')') {
			in_unit = 0;
			out[k++] = ']';
		} else if (*p == ' ')
			out[k++] = in_unit ? '.' : ' ';
		else
			out[k++] = *p;
	}
	out[k] = '\0';
}

static inline void js_table_header(const js_table *t, FILE *f)
{
	char word[64];
	int w = t->digits + 9;
	fprintf(f, t->csv ? "step" : "#%9s", "step");
	for (size_t i = 0; i < t->nkeys; i++) {
		js_table_word(t->host->obs_label(t->ctx, t->keys[i]), word,
			      sizeof word);
		if (t->csv)
			fprintf(f, ",%s", word);
		else
			fprintf(f, " %*s", w, word);
	}
	fputc('\n', f);
}

static inline void js_table_number(FILE *f, double v, int csv, int digits)
{
	if (csv) {
		fprintf(f, ",%.*g", digits, v);
		return;
	}
	int w = digits + 9;
	if (isinf(v))
		fprintf(f, " %*s", w, v > 0 ? "Infinity" : "-Infinity");
	else
		fprintf(f, " %*.*g", w, digits, v);
}

/* Writes one row to f; `what` names f in a failure ("standard output",
 * the file's path). */
static inline int js_table_row(js_table *t, FILE *f, const char *what,
			       const js_jet *jet)
{
	fprintf(f, t->csv ? "%llu" : "%10llu", jet->nstep);
	for (size_t i = 0; i < t->nkeys; i++)
		js_table_number(f, t->host->obs_value(t->ctx, t->keys[i]),
				t->csv, t->digits);
	fputc('\n', f);
	t->rows++;
	/* a crash loses at most the row being written; errno is read right
	 * after the fflush that failed (the observables may set it too) */
	errno = 0;
	int bad = fflush(f) != 0;
	int e = errno;
	if (bad || ferror(f))
		return t->host->error(
		    t->ctx, JS_ERR_IO, "cannot write row %lu to %s: %s",
		    t->rows, what, bad && e ? strerror(e) : "write error");
	return JS_OK;
}

static inline void js_table_free(js_table *t)
{
	free(t->keys);
}

#endif
