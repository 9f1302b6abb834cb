/* rk_fixed.h - work vectors shared by the fixed-step explicit schemes (each
 * scheme is its own plugin file; this keeps their bookkeeping identical). */
#ifndef JS_RK_FIXED_H
#define JS_RK_FIXED_H

#include <stdlib.h>

#include <jetspin/jetspin.h>

#define RK_MAX_STAGES 5

typedef struct rk_work {
	const js_host *host;
	js_ctx *ctx;
	size_t cap;
	double *k[RK_MAX_STAGES]; /* stage derivatives */
	double *ys;		  /* stage state */
	int nk;
} rk_work;

static inline int rk_work_create(const js_host *host, js_ctx *ctx, int nk,
				 void **self)
{
	rk_work *w = calloc(1, sizeof *w);
	if (!w)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	w->host = host;
	w->ctx = ctx;
	w->nk = nk;
	*self = w;
	return JS_OK;
}

/* Grows the vectors to the system's size (the jet grows between steps). */
static inline int rk_work_fit(rk_work *w, size_t size)
{
	if (size <= w->cap)
		return JS_OK;
	size_t cap = size * 2;
	for (int i = 0; i < w->nk; i++) {
		double *p = realloc(w->k[i], cap * sizeof *p);
		if (!p)
			return w->host->error(w->ctx, JS_ERR_NOMEM,
					      "out of memory");
		w->k[i] = p;
	}
	double *p = realloc(w->ys, cap * sizeof *p);
	if (!p)
		return w->host->error(w->ctx, JS_ERR_NOMEM, "out of memory");
	w->ys = p;
	w->cap = cap;
	return JS_OK;
}

static inline void rk_work_destroy(void *self)
{
	rk_work *w = self;
	if (!w)
		return;
	for (int i = 0; i < w->nk; i++)
		free(w->k[i]);
	free(w->ys);
	free(w);
}

/* Fixed-step schemes keep no state between steps. */
static inline void rk_work_reset(void *self)
{
	(void)self;
}

#endif
