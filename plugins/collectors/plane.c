/* plane - the collector plane x = H, as the original (1.20 and 1.21) treats
 * it: a bead that reaches the plane is frozen there (x clamped to H, it
 * takes no more force and leaves the Coulomb sum, but its element still
 * pulls its upstream neighbour); the leading bead is removed once it and the
 * next bead are both frozen, at most one bead per step. Removal feeds the
 * collector keys (curc, mfc, vc, svc, rc). */
#include <stdlib.h>

#include <jetspin/jetspin.h>

typedef struct plane {
	const js_host *host;
	js_ctx *ctx;
	double H, capture;
	int remove;
} plane;

static const js_param_decl params[] = {
	{"remove", JS_PT_BOOL, "yes", JS_DIM_NONE, 0, 0, 0, NULL,
	 "remove frozen beads at the collector (no: they stay frozen)"},
	{"capture", JS_PT_DOUBLE, "0", JS_DIM_LENGTH, JS_PF_MIN, 0, 0, NULL,
	 "a bead is collected within this distance of the plane (0: at the "
	 "plane, as the original). In 1-D a free bead closing on a frozen one "
	 "feels a pull ~ 1/l that no adaptive step can cross: give adaptive "
	 "1-D runs a small capture distance, e.g. 1e-3 of the bead spacing"},
};

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	plane *c = calloc(1, sizeof *c);
	if (!c)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	c->host = host;
	c->ctx = ctx;
	c->H = host->units(ctx)->H;
	c->capture = host->param(p, "capture")->s;
	c->remove = host->param(p, "remove")->b;
	*self = c;
	return JS_OK;
}

static int after_step(void *self, js_jet *jet, int *changed)
{
	plane *c = self;
	double *x = jet->state; /* x is the first component block */
	for (size_t i = 0; i + 1 < jet->n; i++) {
		if (!jet->frozen[i] && x[i] >= c->H - c->capture) {
			jet->frozen[i] = 1;
			x[i] = c->H;
			*changed = 1;
		}
	}
	/* keep at least one bead besides the nozzle */
	if (c->remove && jet->n > 2 && jet->frozen[0] && jet->frozen[1]) {
		int rc = c->host->jet_remove_leading(c->ctx, jet);
		if (rc != JS_OK)
			return rc;
		*changed = 1;
	}
	return JS_OK;
}

/* The largest x - H of the beads still free: reaching the plane is the
 * collector's only event. */
static double event(void *self, const js_jet *jet)
{
	const plane *c = self;
	const double *x = jet->state;
	double plane_x = c->H - c->capture, g = -plane_x;
	for (size_t i = 0; i + 1 < jet->n; i++)
		if (!jet->frozen[i] && x[i] - plane_x > g)
			g = x[i] - plane_x;
	return g;
}

static void destroy(void *self)
{
	free(self);
}

static const js_collector_ops ops = {
	.create = create,
	.after_step = after_step,
	.destroy = destroy,
	.event = event,
};

static const js_plugin plugin = {
	.abi_major = JS_ABI_MAJOR,
	.abi_minor = JS_ABI_MINOR,
	.abi_flags = JS_ABI_FLAGS,
	.kind = JS_PLUGIN_COLLECTOR,
	.name = "plane",
	.version = "1.0",
	.summary = "collector plane x = h: freeze arriving beads, remove them "
		   "in pairs",
	.params = params,
	.nparams = JS_NPARAMS(params),
	.ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
