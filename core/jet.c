/* core/jet.c - bead storage: packed structure of arrays, growth, insertion
 * near the nozzle, erasure at the collector end.
 *
 * The state vector is kept packed (y[c*n + i]) so that integrators can treat
 * it as one flat vector. Insertion and erasure therefore move O(n) values;
 * they happen once per thousands of steps, far from the hot path.
 */
#include "jetcore.h"

#include <stdlib.h>
#include <string.h>

int js_jet_alloc(js_jet *j, int dim, int extra, size_t cap)
{
	memset(j, 0, sizeof *j);
	j->size = sizeof *j;
	j->dim = dim;
	j->nbase = dim == 1 ? 3 : 7;
	j->ncomp = j->nbase + extra;
	j->blocked = JS_NONE;
	j->njets = 1;
	return js_jet_reserve(j, cap < 8 ? 8 : cap);
}

void js_jet_free(js_jet *j)
{
	free(j->state);
	free(j->m);
	free(j->q);
	free(j->vol);
	free(j->frozen);
	memset(j, 0, sizeof *j);
}

static int grow(void **p, size_t bytes)
{
	void *q = realloc(*p, bytes);
	if (!q)
		return JS_ERR_NOMEM;
	*p = q;
	return JS_OK;
}

int js_jet_reserve(js_jet *j, size_t cap)
{
	if (cap <= j->cap)
		return JS_OK;
	size_t c = j->cap ? j->cap : 8;
	if (cap > ((size_t)-1) / 16 / sizeof(double))
		return JS_ERR_NOMEM; /* the doubling below would wrap */
	while (c < cap)
		c *= 2;
	if (grow((void **)&j->state, c * (size_t)j->ncomp * sizeof(double)) ||
	    grow((void **)&j->m, c * sizeof(double)) ||
	    grow((void **)&j->q, c * sizeof(double)) ||
	    grow((void **)&j->vol, c * sizeof(double)) ||
	    grow((void **)&j->frozen, c))
		return JS_ERR_NOMEM;
	j->cap = c;
	return JS_OK;
}

int js_jet_set_count(js_jet *j, size_t n)
{
	if (js_jet_reserve(j, n) != JS_OK)
		return JS_ERR_NOMEM;
	j->n = n;
	return JS_OK;
}

int js_jet_insert(js_jet *j, size_t at)
{
	size_t n = j->n;
	if (at > n)
		return JS_ERR;
	if (js_jet_reserve(j, n + 1) != JS_OK)
		return JS_ERR_NOMEM;
	size_t n1 = n + 1;
	double *y = j->state;
	/* Destinations never precede their sources: move the highest pieces
	 * first so nothing is overwritten before it is copied. */
	for (int c = j->ncomp - 1; c >= 0; c--) {
		size_t src = (size_t)c * n, dst = (size_t)c * n1;
		memmove(y + dst + at + 1, y + src + at,
			(n - at) * sizeof(double));
		memmove(y + dst, y + src, at * sizeof(double));
		y[dst + at] = 0.0;
	}
	memmove(j->m + at + 1, j->m + at, (n - at) * sizeof(double));
	memmove(j->q + at + 1, j->q + at, (n - at) * sizeof(double));
	memmove(j->vol + at + 1, j->vol + at, (n - at) * sizeof(double));
	memmove(j->frozen + at + 1, j->frozen + at, n - at);
	j->m[at] = j->q[at] = j->vol[at] = 0.0;
	j->frozen[at] = 0;
	if (j->blocked != JS_NONE && j->blocked >= at)
		j->blocked++;
	j->n = n1;
	return JS_OK;
}

int js_jet_erase_first(js_jet *j)
{
	size_t n = j->n;
	if (n < 2)
		return JS_ERR;
	size_t n1 = n - 1;
	double *y = j->state;
	for (int c = 0; c < j->ncomp; c++)
		memmove(y + (size_t)c * n1, y + (size_t)c * n + 1,
			n1 * sizeof(double));
	memmove(j->m, j->m + 1, n1 * sizeof(double));
	memmove(j->q, j->q + 1, n1 * sizeof(double));
	memmove(j->vol, j->vol + 1, n1 * sizeof(double));
	memmove(j->frozen, j->frozen + 1, n1);
	if (j->blocked != JS_NONE)
		j->blocked = j->blocked ? j->blocked - 1 : JS_NONE;
	j->n = n1;
	return JS_OK;
}

int js_jet_resize_state(js_jet *j, size_t n)
{
	/* Re-packs the component blocks for a new count, keeping rows
	 * 0..min(n, old)-1 (remeshers rewrite the rows afterwards). */
	size_t old = j->n;
	if (js_jet_reserve(j, n) != JS_OK)
		return JS_ERR_NOMEM;
	double *y = j->state;
	size_t keep = n < old ? n : old;
	if (n > old) {
		for (int c = j->ncomp - 1; c >= 0; c--)
			memmove(y + (size_t)c * n, y + (size_t)c * old,
				keep * sizeof(double));
	} else {
		for (int c = 0; c < j->ncomp; c++)
			memmove(y + (size_t)c * n, y + (size_t)c * old,
				keep * sizeof(double));
	}
	for (size_t i = keep; i < n; i++) {
		for (int c = 0; c < j->ncomp; c++)
			y[(size_t)c * n + i] = 0.0;
		j->m[i] = j->q[i] = j->vol[i] = 0.0;
		j->frozen[i] = 0;
	}
	j->n = n;
	return JS_OK;
}
