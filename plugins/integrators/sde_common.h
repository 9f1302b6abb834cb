/* sde_common.h - bookkeeping shared by the stochastic schemes (platen,
 * euler_maruyama): work vectors that follow the jet's size, the per-bead
 * normals, and the counter that names each step's draws.
 *
 * Draws: every step asks host->sys_normals for 2 dim normals per bead, so
 * that all stochastic schemes see the same Brownian path for the same seed
 * and step size: for velocity component c (0 = x, 1 = y, 2 = z) of bead i,
 * U1 = g[i 2dim + 2c] gives dW = sqrt(h) U1 and U2 = g[i 2dim + 2c + 1] the
 * part of dZ = int (W - W_t) ds independent of it. The core keys the draws
 * by the run's step count, so a restarted run draws what the uninterrupted
 * one would have.
 */
#ifndef JS_SDE_COMMON_H
#define JS_SDE_COMMON_H

#include <stdlib.h>

#include <jetspin/jetspin.h>

#define SDE_MAX_VEC 8

typedef struct sde_work {
	const js_host *host;
	js_ctx *ctx;
	int dim;
	int nvec;
	size_t cap, gcap;
	double *v[SDE_MAX_VEC]; /* state-sized work vectors */
	double *g;		/* normals, 2 dim per bead */
} sde_work;

static inline int sde_work_init(sde_work *w, const js_host *host, js_ctx *ctx,
				int nvec)
{
	w->host = host;
	w->ctx = ctx;
	w->dim = host->dim(ctx);
	if (w->dim != 1 && w->dim != 3)
		return host->error(ctx, JS_ERR_PLUGIN,
				   "unsupported dimension %d", w->dim);
	w->nvec = nvec;
	return JS_OK;
}

/* Grows the vectors to the system's size, `size` values of n beads (the
 * jet grows between steps). */
static inline int sde_work_fit(sde_work *w, size_t size, size_t n)
{
	if (size > w->cap) {
		size_t cap = size * 2;
		for (int i = 0; i < w->nvec; i++) {
			double *p = realloc(w->v[i], cap * sizeof *p);
			if (!p)
				return w->host->error(w->ctx, JS_ERR_NOMEM,
						      "out of memory");
			w->v[i] = p;
		}
		w->cap = cap;
	}
	size_t ng = n * 2 * (size_t)w->dim;
	if (ng > w->gcap) {
		size_t cap = ng * 2;
		double *p = realloc(w->g, cap * sizeof *p);
		if (!p)
			return w->host->error(w->ctx, JS_ERR_NOMEM,
					      "out of memory");
		w->g = p;
		w->gcap = cap;
	}
	return JS_OK;
}

static inline void sde_work_free(sde_work *w)
{
	for (int i = 0; i < w->nvec; i++)
		free(w->v[i]);
	free(w->g);
}

/* Wiener process of state entry e = c n + i: the index into the normals of
 * its bead's velocity component for position and velocity entries (a
 * position's drift is its velocity, so it integrates the same path), -1
 * for stress entries. */
static inline long sde_wiener(const sde_work *w, size_t e, size_t n,
			      unsigned char kind)
{
	size_t c = e / n, i = e % n, d = (size_t)w->dim;
	if (kind == JS_KIND_POSITION && c < d)
		return (long)(i * 2 * d + 2 * c);
	if (kind == JS_KIND_VELOCITY && c >= d && c < 2 * d)
		return (long)(i * 2 * d + 2 * (c - d));
	return -1;
}

#endif
