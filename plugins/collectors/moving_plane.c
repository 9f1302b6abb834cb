/* moving_plane - the collector plane x = h moving in its own plane (3-D
 * runs): along `direction` (across x) at `speed`, steadily or back and
 * forth over `stroke` (a programmed zig-zag), plus an optional steady
 * `cross_speed` along e_x x direction (a raster). Beads stick where their
 * straight path of the last step crossed x = h - capture and are carried
 * with the plate and removed once carried remove_after, as on the drum (drum.c,
 * docs/model.md "Moving collectors"). Surface coordinates: u along `direction`
 * (the take-up direction), w along e_x x direction, both fixed to the plate. */
#include <math.h>
#include <stdlib.h>

#include <jetspin/jetspin.h>

#include "landing.h"
#include "surface.h"

typedef struct mplane {
	const js_host *host;
	js_ctx *ctx;
	double H, capture;
	double e1[3], e2[3]; /* take-up direction, across */
	js_traverse tr;	     /* along e1 */
	double cross;	     /* steady speed along e2 */
	double path_speed, remove_after;
	js_surf_cols col;
	double t_prev;
	js_land_log log;
} mplane;

static const js_param_decl params[] = {
    {"direction", JS_PT_LIST, "0 1 0", JS_DIM_NONE, 0, 0, 0, NULL,
     "direction x y z of the motion, in the plane (across the jet axis x)"},
    {"speed", JS_PT_DOUBLE, "0", JS_DIM_VELOCITY, 0, 0, 0, NULL,
     "speed of the plate along direction"},
    {"stroke", JS_PT_DOUBLE, "0", JS_DIM_LENGTH, JS_PF_MIN, 0, 0, NULL,
     "0: steady motion; > 0: back and forth over this length (zig-zag)"},
    {"cross_speed", JS_PT_DOUBLE, "0", JS_DIM_VELOCITY, 0, 0, 0, NULL,
     "steady speed along e_x x direction (the raster's slow axis)"},
    {"capture", JS_PT_DOUBLE, "0", JS_DIM_LENGTH, JS_PF_MIN, 0, 0, NULL,
     "a bead sticks within this distance of the plane"},
    {"remove_after", JS_PT_DOUBLE, "1", JS_DIM_LENGTH, JS_PF_MIN, 0, 0, NULL,
     "a stuck leading bead is removed once carried this far (a "
     "plate at rest removes as the plane, once the next bead is stuck)"},
};

static const js_bead_decl beads[] = {JS_SURF_BEADS};

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	if (host->dim(ctx) != 3)
		return host->error(ctx, JS_ERR_CONFIG,
				   "the moving_plane "
				   "collector needs run.model = 3d");
	mplane *c = calloc(1, sizeof *c);
	if (!c)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	*self = c;
	c->host = host;
	c->ctx = ctx;
	c->H = host->units(ctx)->H;
	c->capture = host->param(p, "capture")->s;
	c->tr.V = host->param(p, "speed")->s;
	c->tr.stroke = host->param(p, "stroke")->s;
	c->cross = host->param(p, "cross_speed")->s;
	c->remove_after = host->param(p, "remove_after")->s;
	c->path_speed = hypot(c->tr.V, c->cross);
	int rc = js_surf_direction(host, ctx, p, "direction", 1, c->e1);
	if (rc != JS_OK)
		return rc;
	c->e2[0] = 0.0; /* e_x x e1 */
	c->e2[1] = -c->e1[2];
	c->e2[2] = c->e1[1];
	if ((rc = js_surf_cols_find(host, ctx, &c->col)) != JS_OK)
		return rc;
	return js_land_init(&c->log, host, ctx,
			    "the plate x = h: u along direction (take-up "
			    "direction), w along e_x x direction, fixed to "
			    "the plate",
			    0.0);
}

/* Where the plate's origin is at t along e1 and e2, and its velocity. */
static void plate(const mplane *c, double t, double d[2], double v[2])
{
	d[0] = js_trav_pos(&c->tr, t);
	d[1] = c->cross * t;
	v[0] = js_trav_vel(&c->tr, t);
	v[1] = c->cross;
}

static void surface_point(const mplane *c, double u, double w, double t,
			  double p[3], double v[3])
{
	double d[2], dv[2];
	plate(c, t, d, dv);
	for (int k = 0; k < 3; k++) {
		p[k] = (u + d[0]) * c->e1[k] + (w + d[1]) * c->e2[k];
		v[k] = dv[0] * c->e1[k] + dv[1] * c->e2[k];
	}
	p[0] = c->H;
}

static void carry(const mplane *c, js_jet *jet, size_t i, double t)
{
	double p[3], v[3];
	surface_point(c, js_bead_values(jet, c->col.u)[i],
		      js_bead_values(jet, c->col.w)[i], t, p, v);
	js_surf_put(jet, i, p, v);
}

/* Bead i crossed x = h - capture s before the step's end on its straight
 * path: it sticks there, on the plane. */
static int stick(mplane *c, js_jet *jet, size_t i)
{
	double p[3], v[3], hit[3], d[2], dv[2], ps[3], vs[3];
	js_surf_get(jet, i, p, v);
	double s = v[0] > 0.0 ? (p[0] - (c->H - c->capture)) / v[0] : 0.0;
	s = fmin(fmax(s, 0.0), jet->t - c->t_prev);
	for (int k = 0; k < 3; k++)
		hit[k] = p[k] - s * v[k];
	hit[0] = c->H;
	double tl = jet->t - s;
	plate(c, tl, d, dv);
	double um = js_dot3(hit, c->e1) - d[0], wm = js_dot3(hit, c->e2) - d[1];
	surface_point(c, um, wm, tl, ps, vs);
	size_t k = js_land_neighbour(jet, i);
	double from[2] = {k != JS_NONE ? js_bead_values(jet, c->col.u)[k] : 0.0,
			  k != JS_NONE ? js_bead_values(jet, c->col.w)[k]
				       : 0.0};
	int rc = js_land_add(&c->log, c->host, c->ctx, jet, i, tl, um, wm, hit,
			     v, vs, k != JS_NONE ? from : NULL);
	if (rc != JS_OK)
		return rc;
	js_bead_values(jet, c->col.u)[i] = um;
	js_bead_values(jet, c->col.w)[i] = wm;
	js_bead_values(jet, c->col.t)[i] = tl;
	jet->frozen[i] = 1;
	return JS_OK;
}

static int after_step(void *self, js_jet *jet, int *changed)
{
	mplane *c = self;
	const double *x = jet->state;
	int rc = JS_OK;
	for (size_t i = 0; rc == JS_OK && i + 1 < jet->n; i++)
		if (!jet->frozen[i] && x[i] >= c->H - c->capture)
			rc = stick(c, jet, i);
	c->t_prev = jet->t;
	if (rc != JS_OK)
		return rc;
	for (size_t i = 0; i + 1 < jet->n; i++)
		if (jet->frozen[i]) {
			carry(c, jet, i, jet->t);
			*changed = 1;
		}
	const double *tl = js_bead_values(jet, c->col.t);
	while (jet->n > 2 && jet->frozen[0] &&
	       (c->path_speed * (jet->t - tl[0]) >= c->remove_after ||
		(c->path_speed == 0.0 && jet->frozen[1]))) {
		if ((rc = c->host->jet_remove_leading(c->ctx, jet)) != JS_OK)
			return rc;
		tl = js_bead_values(jet, c->col.t);
		*changed = 1;
	}
	return JS_OK;
}

/* As the plane's: the largest x - (h - capture) of the free beads. */
static double event(void *self, const js_jet *jet)
{
	const mplane *c = self;
	const double *x = jet->state;
	double xc = c->H - c->capture, g = -INFINITY;
	for (size_t i = 0; i + 1 < jet->n; i++)
		if (!jet->frozen[i])
			g = fmax(g, x[i] - xc);
	return g;
}

static void destroy(void *self)
{
	mplane *c = self;
	js_land_free(&c->log);
	free(c);
}

static int save(void *self, js_ckpt *ck)
{
	const mplane *c = self;
	int rc = c->host->ckpt_write(ck, &c->t_prev, sizeof c->t_prev);
	return rc == JS_OK ? js_land_save(&c->log, c->host, ck) : rc;
}

static int load(void *self, js_ckpt *ck)
{
	mplane *c = self;
	int rc = c->host->ckpt_read(ck, &c->t_prev, sizeof c->t_prev);
	return rc == JS_OK ? js_land_load(&c->log, c->host, c->ctx, ck) : rc;
}

static const js_landing_log *landings(void *self)
{
	return &((mplane *)self)->log.pub;
}

static int observe(void *self, const char *key, double *value)
{
	return js_land_observe(&((mplane *)self)->log, key, value);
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
    .flags = JS_COLLECT_STUCK_STRESS,
};

static const js_plugin plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_COLLECTOR,
    .name = "moving_plane",
    .version = "1.0",
    .summary = "collector plane x = h moving in its plane (steady or "
	       "zig-zag): beads stick and are carried with it",
    .params = params,
    .nparams = JS_NPARAMS(params),
    .ops = &ops,
    .beads = beads,
    .nbeads = JS_NPARAMS(beads),
};

JS_PLUGIN_MODULE(&plugin)
