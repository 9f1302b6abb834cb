/* comps.h - the plugins' per-bead components (js_bead_decl) as columns of
 * the trajectory writers: names, CGS scales and values by jet row. Looked
 * up once in create(); the writers know nothing of what they mean. */
#ifndef JS_OUTPUT_COMPS_H
#define JS_OUTPUT_COMPS_H

#include <stdlib.h>

#include <jetspin/jetspin.h>

typedef struct js_out_comps {
	size_t n;
	js_bead_info *info;
	double *scale; /* CGS per internal unit */
} js_out_comps;

static inline int js_out_comps_init(js_out_comps *c, const js_host *host,
				    js_ctx *ctx)
{
	const js_units *u = host->units(ctx);
	c->n = host->bead_count(ctx);
	c->info = calloc(c->n ? c->n : 1, sizeof *c->info);
	c->scale = calloc(c->n ? c->n : 1, sizeof *c->scale);
	if (!c->info || !c->scale)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	for (size_t k = 0; k < c->n; k++) {
		host->bead_info(ctx, k, &c->info[k]);
		c->scale[k] = js_units_scale(u, c->info[k].dim);
	}
	return JS_OK;
}

/* Component k of jet row `row`, CGS. */
static inline double js_out_comp(const js_out_comps *c, const js_jet *jet,
				 size_t k, size_t row)
{
	return js_bead_values(jet, c->info[k].bead)[row] * c->scale[k];
}

static inline void js_out_comps_free(js_out_comps *c)
{
	free(c->info);
	free(c->scale);
	c->info = NULL;
	c->scale = NULL;
	c->n = 0;
}

#endif
