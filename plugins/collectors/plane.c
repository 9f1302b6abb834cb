/* plane - the collector plane x = H, as the original (1.20 and 1.21) treats
 * it: a bead that reaches the plane is frozen there (x clamped to H, it
 * takes no more force and leaves the Coulomb sum, but its element still
 * pulls its upstream neighbour); the leading bead is removed once it and the
 * next bead are both frozen, at most one bead per step. Removal feeds the
 * collector keys (curc, mfc, vc, svc, rc). Every bead that freezes is also
 * written into the deposition record (landing.h): surface coordinates
 * (u, w) = (y, z), the take-up direction y; the record changes nothing of
 * the run. */
#include <math.h>
#include <stdlib.h>

#include <jetspin/jetspin.h>

#include "landing.h"

typedef struct plane {
	const js_host *host;
	js_ctx *ctx;
	double H, capture;
	int remove;
	double t_prev; /* time of the previous after_step */
	js_land_log log;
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
	return js_land_init(
	    &c->log, host, ctx,
	    "the plane x = h: u = y, w = z (take-up direction y)", 0.0);
}

/* Records bead i, which reached the plane during the step that ended at
 * t: it crossed x = H - capture (s) earlier, on its straight path. */
static int record(plane *c, const js_jet *jet, size_t i)
{
	js_state_view v = js_jet_view(jet);
	double x_c = c->H - c->capture, s = 0.0, span = jet->t - c->t_prev;
	if (v.vx[i] > 0.0)
		s = fmin(fmax((v.x[i] - x_c) / v.vx[i], 0.0), span);
	int d3 = jet->dim == 3;
	double y = d3 ? v.y[i] : 0.0, z = d3 ? v.z[i] : 0.0;
	double hit[3] = {c->H, y, z}, zero[3] = {0.0, 0.0, 0.0};
	double vel[3] = {v.vx[i], d3 ? v.vy[i] : 0.0, d3 ? v.vz[i] : 0.0};
	size_t k = js_land_neighbour(jet, i);
	double from[2] = {d3 && k != JS_NONE ? v.y[k] : 0.0,
			  d3 && k != JS_NONE ? v.z[k] : 0.0};
	return js_land_add(&c->log, c->host, c->ctx, jet, i, jet->t - s, y, z,
			   hit, vel, zero, k != JS_NONE ? from : NULL);
}

static int after_step(void *self, js_jet *jet, int *changed)
{
	plane *c = self;
	double *x = jet->state; /* x is the first component block */
	for (size_t i = 0; i + 1 < jet->n; i++) {
		if (!jet->frozen[i] && x[i] >= c->H - c->capture) {
			int rc = record(c, jet, i);
			if (rc != JS_OK)
				return rc;
			jet->frozen[i] = 1;
			x[i] = c->H;
			*changed = 1;
		}
	}
	c->t_prev = jet->t;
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
	plane *c = self;
	js_land_free(&c->log);
	free(c);
}

static int save(void *self, js_ckpt *ck)
{
	const plane *c = self;
	int rc = c->host->ckpt_write(ck, &c->t_prev, sizeof c->t_prev);
	return rc == JS_OK ? js_land_save(&c->log, c->host, ck) : rc;
}

static int load(void *self, js_ckpt *ck)
{
	plane *c = self;
	int rc = c->host->ckpt_read(ck, &c->t_prev, sizeof c->t_prev);
	return rc == JS_OK ? js_land_load(&c->log, c->host, c->ctx, ck) : rc;
}

static const js_landing_log *landings(void *self)
{
	return &((plane *)self)->log.pub;
}

static int observe(void *self, const char *key, double *value)
{
	return js_land_observe(&((plane *)self)->log, key, value);
}

static const js_collector_ops ops = {
    .create = create,
    .after_step = after_step,
    .destroy = destroy,
    .event = event,
    .save = save,
    .load = load,
    .landings = landings,
    .observe = observe,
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
