/* core/multijet.c - several jets in one run (docs/model.md, "Several
 * jets"): one chain per nozzle of [nozzle_array], each with its own nozzle
 * instance, all sharing the forces, the collector and the integrator.
 *
 * Chain 0 is the run's jet (r->jet), so that a run of one jet takes the
 * code path it always took. With several, the integrator advances y, the
 * chains' packed states one after the other (chain k at off[k]); the loop
 * copies the chains into y before a step and back after it, and runs the
 * events of each chain on that chain alone.
 */
#include <stdlib.h>
#include <string.h>

#include "jetcore.h"
#include "run.h"

static int grow(void **p, size_t bytes)
{
	void *q = realloc(*p, bytes ? bytes : 1);
	if (!q)
		return JS_ERR_NOMEM;
	*p = q;
	return JS_OK;
}

/* Sizes, offsets and buffers after a change of any chain. */
int js_multi_resize(js_run *r)
{
	js_multi *M = r->multi;
	const size_t nc = (size_t)r->jet.ncomp;
	M->off[0] = M->boff[0] = 0;
	for (size_t k = 0; k < M->K; k++) {
		if (js_system_resize(&M->sub[k]) != JS_OK)
			return JS_ERR_NOMEM;
		M->off[k + 1] = M->off[k] + M->sub[k].size;
		M->boff[k + 1] = M->boff[k] + M->sub[k].jet->n;
	}
	size_t N = M->boff[M->K], size = M->off[M->K];
	if (size > M->ycap) {
		size_t cap = 2 * size;
		if (grow((void **)&M->y, cap * sizeof *M->y) != JS_OK ||
		    grow((void **)&M->kinds, cap) != JS_OK)
			return JS_ERR_NOMEM;
		M->ycap = cap;
	}
	if (N > M->mcap) {
		size_t cap = 2 * N;
		double **bufs[] = {&M->mm, &M->mq, &M->mvol, &M->mqc,
				   &M->mfree};
		for (size_t b = 0; b < sizeof bufs / sizeof bufs[0]; b++)
			if (grow((void **)bufs[b], cap * sizeof(double)) !=
			    JS_OK)
				return JS_ERR_NOMEM;
		if (grow((void **)&M->ms, nc * cap * sizeof(double)) != JS_OK ||
		    grow((void **)&M->md, nc * cap * sizeof(double)) != JS_OK ||
		    grow((void **)&M->mg, 11 * cap * sizeof(double)) != JS_OK ||
		    grow((void **)&M->mrole, cap) != JS_OK)
			return JS_ERR_NOMEM;
		M->mcap = cap;
	}
	for (size_t k = 0; k < M->K; k++)
		memcpy(M->kinds + M->off[k], M->sub[k].kinds, M->sub[k].size);
	r->sys.size = size; /* host->sys_kinds reads M->kinds */
	r->sys.chain++;
	return JS_OK;
}

void js_multi_pack(js_run *r)
{
	js_multi *M = r->multi;
	for (size_t k = 0; k < M->K; k++) {
		const js_jet *j = js_run_chain(r, k);
		memcpy(M->y + M->off[k], j->state,
		       M->sub[k].size * sizeof *M->y);
	}
}

void js_multi_unpack(js_run *r)
{
	js_multi *M = r->multi;
	for (size_t k = 0; k < M->K; k++) {
		js_jet *j = js_run_chain(r, k);
		memcpy(j->state, M->y + M->off[k],
		       M->sub[k].size * sizeof *M->y);
		j->t = r->jet.t;
		j->nstep = r->jet.nstep;
	}
}

void js_multi_constrain(js_run *r, double *y)
{
	js_multi *M = r->multi;
	for (size_t k = 0; k < M->K; k++)
		js_system_constrain(&M->sub[k], y + M->off[k]);
}

/* Every chain in one jet, in chain order, for the outputs: component c of
 * bead i of chain k at c * N + boff[k] + i. */
const js_jet *js_multi_all(js_run *r)
{
	js_multi *M = r->multi;
	js_jet *a = &M->all;
	size_t N = M->boff[M->K], nc = (size_t)r->jet.ncomp;
	if (js_jet_reserve(a, N) != JS_OK || js_jet_set_count(a, N) != JS_OK)
		return NULL;
	for (size_t k = 0; k < M->K; k++) {
		const js_jet *j = js_run_chain(r, k);
		size_t b = M->boff[k], nk = j->n;
		for (size_t c = 0; c < nc; c++)
			memcpy(a->state + c * N + b, j->state + c * nk,
			       nk * sizeof(double));
		memcpy(a->m + b, j->m, nk * sizeof(double));
		memcpy(a->q + b, j->q, nk * sizeof(double));
		memcpy(a->vol + b, j->vol, nk * sizeof(double));
		memcpy(a->frozen + b, j->frozen, nk);
	}
	a->blocked = JS_NONE;
	a->t = r->jet.t;
	a->nstep = r->jet.nstep;
	return a;
}

/* ABI 2.3: the chains know their jet, and the outputs' merged jet its
 * chains (jet.h: index, njets, first, chains). */
static int js_multi_views(js_run *r)
{
	js_multi *M = r->multi;
	M->chainp = calloc(M->K, sizeof *M->chainp);
	M->jo = calloc(M->K, sizeof *M->jo);
	if (!M->chainp || !M->jo)
		return JS_ERR_NOMEM;
	for (size_t k = 0; k < M->K; k++) {
		js_jet *j = js_run_chain(r, k);
		j->index = k;
		M->chainp[k] = j;
	}
	M->all.njets = M->K;
	M->all.first = M->boff;
	M->all.chains = M->chainp;
	return JS_OK;
}

/* A copy of chain 0's initial jet (before any nozzle's init). */
static int copy_jet(js_jet *dst, const js_jet *src)
{
	if (js_jet_alloc(dst, src->dim, src->ncomp - src->nbase, src->cap) !=
		JS_OK ||
	    js_jet_set_count(dst, src->n) != JS_OK)
		return JS_ERR_NOMEM;
	size_t n = src->n;
	memcpy(dst->state, src->state, (size_t)src->ncomp * n * sizeof(double));
	memcpy(dst->m, src->m, n * sizeof(double));
	memcpy(dst->q, src->q, n * sizeof(double));
	memcpy(dst->vol, src->vol, n * sizeof(double));
	memcpy(dst->frozen, src->frozen, n);
	dst->blocked = src->blocked;
	dst->t = src->t;
	dst->nstep = src->nstep;
	return JS_OK;
}

/* Called by setup_jet with chain 0's initial jet made but not yet placed
 * nor given to its nozzle; creates the other chains and their nozzles,
 * places every chain at its site and runs every nozzle's init. */
int js_multi_setup(js_run *r)
{
	js_diag *d = r->d;
	size_t K = r->nsites;
	const js_integrator_ops *io = r->integrator->plugin->ops;
	if (io->flags & JS_INT_STOCHASTIC) {
		const js_cfg_entry *e =
		    js_config_find(&r->cfg, "integrator", "plugin");
		return js_diag_set(
		    d, JS_ERR_CONFIG,
		    "%s:%d: integrator.plugin: %s is stochastic, but %zu "
		    "jets ([nozzle_array]) need a deterministic integrator "
		    "in this build; expected heun, rk4, euler, bs32 or dp54",
		    e ? e->file : "(config)", e ? e->line : 0,
		    r->integrator->plugin->name, K);
	}
	js_multi *M = calloc(1, sizeof *M);
	if (!M)
		return js_diag_set(d, JS_ERR_NOMEM, "out of memory");
	r->multi = M;
	M->K = K;
	M->jets = calloc(K, sizeof *M->jets);
	M->sub = calloc(K, sizeof *M->sub);
	M->noz = calloc(K, sizeof *M->noz);
	M->off = calloc(K + 1, sizeof *M->off);
	M->boff = calloc(K + 1, sizeof *M->boff);
	M->ev = calloc(K, sizeof *M->ev);
	M->g = calloc(K, sizeof *M->g);
	if (!M->jets || !M->sub || !M->noz || !M->off || !M->boff || !M->ev ||
	    !M->g ||
	    js_jet_alloc(&M->all, r->jet.dim, r->jet.ncomp - r->jet.nbase,
			 K * r->jet.cap) != JS_OK)
		return js_diag_set(d, JS_ERR_NOMEM, "out of memory");
	M->noz[0] = r->nozzle;
	for (size_t k = 1; k < K; k++) {
		if (copy_jet(&M->jets[k], &r->jet) != JS_OK)
			return js_diag_set(d, JS_ERR_NOMEM, "out of memory");
		js_ctx *c = NULL;
		if (js_run_bind_section(r, r->nozzle->section, &c) != JS_OK)
			return d->status;
		c->site = k;
		M->noz[k] = c;
		if (js_run_create_ctx(r, c) != JS_OK)
			return d->status;
	}
	for (size_t k = 0; k < K; k++) {
		js_jet *j = js_run_chain(r, k);
		js_nozzle_array_place(r, j, k);
		const js_nozzle_ops *no = M->noz[k]->plugin->ops;
		if (no->init && no->init(M->noz[k]->self, j) != JS_OK)
			return d->status ? d->status : JS_ERR;
	}
	if (js_multi_views(r) != JS_OK)
		return js_diag_set(d, JS_ERR_NOMEM, "out of memory");
	for (size_t k = 0; k < r->nforces; k++) {
		const js_force_ops *o = r->forces[k]->plugin->ops;
		M->any_all |= r->forces[k]->plugin->abi_minor >= 2 &&
			      o->scope == JS_SCOPE_ALL_JETS;
	}
	return JS_OK;
}

/* After js_system_init of r->sys: the chains' systems and the sizes. */
int js_multi_start(js_run *r)
{
	js_multi *M = r->multi;
	for (size_t k = 0; k < M->K; k++) {
		if (js_system_init(&M->sub[k], r) != JS_OK)
			return JS_ERR_NOMEM;
		M->sub[k].jet = js_run_chain(r, k);
		M->sub[k].nozzle = M->noz[k];
	}
	return js_multi_resize(r);
}

void js_multi_free(js_run *r)
{
	js_multi *M = r->multi;
	if (!M)
		return;
	for (size_t k = 0; k < M->K; k++) {
		if (M->sub)
			js_system_free(&M->sub[k]);
		if (k && M->jets)
			js_jet_free(&M->jets[k]);
		if (k && M->noz && M->noz[k])
			js_run_free_ctx(M->noz[k]);
	}
	js_jet_free(&M->all);
	free(M->chainp);
	free(M->jo);
	free(M->jets);
	free(M->sub);
	free(M->noz);
	free(M->off);
	free(M->boff);
	free(M->y);
	free(M->kinds);
	free(M->ms);
	free(M->md);
	free(M->mm);
	free(M->mq);
	free(M->mvol);
	free(M->mqc);
	free(M->mfree);
	free(M->mg);
	free(M->mrole);
	free(M->ev);
	free(M->g);
	free(M);
	r->multi = NULL;
}
