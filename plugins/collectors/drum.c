/* drum - a rotating cylinder as the collector (3-D runs): radius R, its
 * axis a across the jet axis x at x = axis_distance (default h + R, so that
 * the drum's front touches the plane x = h of [jet] collector_distance),
 * turning at rpm (or a given surface speed) and optionally traversing
 * along its axis, steadily or back and forth.
 *
 * A free bead that reaches the surface (within `capture`) sticks where its
 * straight path of the last step crossed it: it is frozen (no force, out
 * of the Coulomb sum), its surface coordinates are kept in the carried
 * components dep_u, dep_w, dep_t, and after every step it is put back on
 * the surface where the surface has carried it, with the surface's
 * velocity, so that its element pulls the free jet (mechanical drawing).
 * The leading bead is removed once it has been carried remove_after along
 * the surface, whether the next bead is stuck or not (a stuck bead must not
 * drag a free one round the drum); a drum at rest removes as the plane
 * does, once the next bead is stuck too. Surface coordinates: u = R
 * (omega t - phi), the unrolled drum (u grows as the surface passes under
 * the nozzle, wrapped into [0, 2 pi R) in the record), w along a, the
 * traverse taken out; phi is the angle from the front point (facing the
 * nozzle) towards b = a x e_x, the direction the front moves for rpm > 0.
 * See docs/model.md, "Moving collectors". */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <jetspin/jetspin.h>

#include "landing.h"
#include "surface.h"

typedef struct drum {
	const js_host *host;
	js_ctx *ctx;
	double R, Rc;	   /* radius, capture radius R + capture */
	double omega;	   /* angular velocity, internal */
	double C[3];	   /* a point of the axis: (axis_distance, 0, 0) */
	double a[3], b[3]; /* axis, take-up direction at the front */
	double path_speed; /* speed of a point of the surface */
	double remove_after;
	js_traverse tr; /* along a */
	js_surf_cols col;
	double t_prev; /* time of the previous after_step */
	double nmiss;  /* free leading beads removed behind the drum */
	js_land_log log;
} drum;

static const js_param_decl params[] = {
    {"radius", JS_PT_DOUBLE, NULL, JS_DIM_LENGTH, JS_PF_MIN | JS_PF_MIN_OPEN, 0,
     0, NULL, "radius R of the drum"},
    {"axis", JS_PT_LIST, "0 0 1", JS_DIM_NONE, 0, 0, 0, NULL,
     "direction x y z of the drum's axis, across the jet axis x (0 0 1: "
     "along z, 0 1 0: along y)"},
    {"axis_distance", JS_PT_DOUBLE, "", JS_DIM_LENGTH, 0, 0, 0, NULL,
     "distance of the axis from the nozzle along x (default: "
     "collector_distance + radius, the front of the drum at h)"},
    {"rpm", JS_PT_DOUBLE, "0", JS_DIM_NONE, 0, 0, 0, NULL,
     "revolutions per minute (> 0: the front moves along axis x e_x)"},
    {"surface_speed", JS_PT_DOUBLE, "", JS_DIM_VELOCITY, 0, 0, 0, NULL,
     "surface speed omega R instead of rpm (sign as rpm)"},
    {"traverse_speed", JS_PT_DOUBLE, "0", JS_DIM_VELOCITY, 0, 0, 0, NULL,
     "speed of the drum along its axis"},
    {"traverse_stroke", JS_PT_DOUBLE, "0", JS_DIM_LENGTH, JS_PF_MIN, 0, 0, NULL,
     "0: a steady traverse; > 0: back and forth over this length"},
    {"capture", JS_PT_DOUBLE, "0", JS_DIM_LENGTH, JS_PF_MIN, 0, 0, NULL,
     "a bead sticks within this distance of the surface"},
    {"remove_after", JS_PT_DOUBLE, "", JS_DIM_LENGTH, JS_PF_MIN, 0, 0, NULL,
     "a stuck leading bead is removed once carried this far along "
     "the surface, less than pi R (default: R, a radian; a drum at rest "
     "removes as the plane)"},
};

static const js_bead_decl beads[] = {JS_SURF_BEADS};

static int set_speed(drum *c, const js_params *p, const js_units *u)
{
	const js_value *rpm = c->host->param(p, "rpm");
	const js_value *us = c->host->param(p, "surface_speed");
	if (us->set && strcmp(rpm->file, "(default)") != 0)
		return c->host->error(c->ctx, JS_ERR_CONFIG,
				      "%s:%d: give rpm or surface_speed, not "
				      "both",
				      us->file, us->line);
	c->omega = us->set ? us->s / c->R : 2.0 * M_PI * rpm->d / 60.0 * u->t0;
	c->path_speed = hypot(c->omega * c->R, c->tr.V);
	return JS_OK;
}

static int set_geometry(drum *c, const js_params *p, const js_units *u)
{
	const js_host *h = c->host;
	int rc = js_surf_direction(h, c->ctx, p, "axis", 1, c->a);
	if (rc != JS_OK)
		return rc;
	c->b[0] = 0.0; /* a x e_x */
	c->b[1] = c->a[2];
	c->b[2] = -c->a[1];
	const js_value *d = h->param(p, "axis_distance");
	c->C[0] = d->set ? d->s : u->H + c->R;
	c->C[1] = c->C[2] = 0.0;
	if (c->C[0] - c->R <= u->Lstep)
		return h->error(c->ctx, JS_ERR_CONFIG,
				"%s:%d: the drum (radius %g cm, axis at x = %g "
				"cm) reaches the nozzle or the initial jet "
				"(%g cm long); expected axis_distance > "
				"radius + %g cm",
				d->file, d->line, c->R * u->L0, c->C[0] * u->L0,
				u->lstep, u->lstep);
	if (c->remove_after >= M_PI * c->R)
		return h->error(c->ctx, JS_ERR_CONFIG,
				"remove_after = %g cm carries beads past the "
				"back of the drum; expected less than pi R = "
				"%g cm",
				c->remove_after * u->L0, M_PI * c->R * u->L0);
	return JS_OK;
}

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	if (host->dim(ctx) != 3)
		return host->error(ctx, JS_ERR_CONFIG,
				   "the drum collector needs run.model = 3d");
	drum *c = calloc(1, sizeof *c);
	if (!c)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	*self = c;
	c->host = host;
	c->ctx = ctx;
	const js_units *u = host->units(ctx);
	c->R = host->param(p, "radius")->s;
	c->Rc = c->R + host->param(p, "capture")->s;
	const js_value *ra = host->param(p, "remove_after");
	c->remove_after = ra->set ? ra->s : c->R;
	c->tr.V = host->param(p, "traverse_speed")->s;
	c->tr.stroke = host->param(p, "traverse_stroke")->s;
	int rc = set_geometry(c, p, u);
	if (rc == JS_OK)
		rc = set_speed(c, p, u);
	if (rc == JS_OK)
		rc = js_surf_cols_find(host, ctx, &c->col);
	if (rc == JS_OK)
		rc = js_land_init(&c->log, host, ctx,
				  "the unrolled drum: u = R (omega t - phi) "
				  "(take-up direction), w along the axis",
				  2.0 * M_PI * c->R);
	return rc;
}

/* The point of the surface at angle phi and axial coordinate w (traverse
 * included) at time t, and its velocity. */
static void surface_point(const drum *c, double phi, double w, double t,
			  double p[3], double v[3])
{
	double cs = cos(phi), sn = sin(phi), wr = c->omega * c->R;
	double va = js_trav_vel(&c->tr, t);
	for (int k = 0; k < 3; k++) {
		double ex = k == 0 ? 1.0 : 0.0;
		p[k] = c->C[k] + c->R * (-cs * ex + sn * c->b[k]) + w * c->a[k];
		v[k] = wr * (sn * ex + cs * c->b[k]) + va * c->a[k];
	}
}

/* Distance of p from the axis, and r = p - C without its axial part. */
static double from_axis(const drum *c, const double p[3], double rp[3])
{
	double r[3] = {p[0] - c->C[0], p[1] - c->C[1], p[2] - c->C[2]};
	double ra = js_dot3(r, c->a);
	for (int k = 0; k < 3; k++)
		rp[k] = r[k] - ra * c->a[k];
	return sqrt(js_dot3(rp, rp));
}

/* Puts the stuck bead i where the surface has carried it by time t. */
static void carry(const drum *c, js_jet *jet, size_t i, double t)
{
	double um = js_bead_values(jet, c->col.u)[i];
	double wm = js_bead_values(jet, c->col.w)[i];
	double p[3], v[3];
	surface_point(c, c->omega * t - um / c->R, wm + js_trav_pos(&c->tr, t),
		      t, p, v);
	js_surf_put(jet, i, p, v);
}

/* Bead i reached the capture radius: the point where its straight path of
 * the last step crossed it (s earlier), on the surface, is where it sticks
 * and is recorded. */
static int stick(drum *c, js_jet *jet, size_t i)
{
	double p[3], v[3], rp[3], vp[3];
	js_surf_get(jet, i, p, v);
	double d = from_axis(c, p, rp), va = js_dot3(v, c->a);
	for (int k = 0; k < 3; k++)
		vp[k] = v[k] - va * c->a[k];
	double A = js_dot3(vp, vp), B = js_dot3(rp, vp);
	double disc = B * B - A * (d * d - c->Rc * c->Rc), s = 0.0;
	if (A > 0.0)
		s = (B + sqrt(fmax(disc, 0.0))) / A;
	s = fmin(fmax(s, 0.0), jet->t - c->t_prev);
	double hit[3], hp[3];
	for (int k = 0; k < 3; k++)
		hit[k] = p[k] - s * v[k];
	double dh = from_axis(c, hit, hp), wl = js_dot3(hit, c->a);
	double phi = atan2(js_dot3(hp, c->b), -hp[0]);
	if (dh > 0.0) /* onto the surface itself when capture > 0 */
		for (int k = 0; k < 3; k++)
			hit[k] += (c->R / dh - 1.0) * hp[k];
	double tl = jet->t - s, um = c->R * (c->omega * tl - phi);
	double wm = wl - js_trav_pos(&c->tr, tl), ps[3], vs[3];
	surface_point(c, phi, wl, tl, ps, vs);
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

/* Whether the leading bead leaves the chain: stuck and carried far enough
 * (on a drum at rest: stuck with the next bead, as on the plane), or free
 * beyond the axis plane: it went past the drum (a jet that whips wider than
 * the drum) and would fly on, holding up every removal behind it. */
static int leading_done(const drum *c, const js_jet *jet)
{
	if (!jet->frozen[0])
		return jet->state[0] >= c->C[0];
	double carried =
	    c->path_speed * (jet->t - js_bead_values(jet, c->col.t)[0]);
	return carried >= c->remove_after ||
	       (c->path_speed == 0.0 && jet->frozen[1]);
}

static int after_step(void *self, js_jet *jet, int *changed)
{
	drum *c = self;
	int rc = JS_OK;
	for (size_t i = 0; rc == JS_OK && i + 1 < jet->n; i++) {
		double p[3], v[3], rp[3];
		if (jet->frozen[i])
			continue;
		js_surf_get(jet, i, p, v);
		if (from_axis(c, p, rp) <= c->Rc)
			rc = stick(c, jet, i);
	}
	c->t_prev = jet->t;
	if (rc != JS_OK)
		return rc;
	int any = 0;
	for (size_t i = 0; i + 1 < jet->n; i++)
		if (jet->frozen[i]) {
			carry(c, jet, i, jet->t);
			any = 1;
		}
	*changed |= any;
	while (jet->n > 2 && leading_done(c, jet)) {
		c->nmiss += !jet->frozen[0];
		if ((rc = c->host->jet_remove_leading(c->ctx, jet)) != JS_OK)
			return rc;
		*changed = 1;
	}
	return JS_OK;
}

/* The largest capture radius minus distance from the axis of the free
 * beads: reaching the surface is the drum's only event. */
static double event(void *self, const js_jet *jet)
{
	const drum *c = self;
	double g = -INFINITY;
	for (size_t i = 0; i + 1 < jet->n; i++) {
		double p[3], v[3], rp[3];
		if (jet->frozen[i])
			continue;
		js_surf_get(jet, i, p, v);
		g = fmax(g, c->Rc - from_axis(c, p, rp));
	}
	return g;
}

static void destroy(void *self)
{
	drum *c = self;
	js_land_free(&c->log);
	free(c);
}

static int save(void *self, js_ckpt *ck)
{
	const drum *c = self;
	int rc = c->host->ckpt_write(ck, &c->t_prev, sizeof c->t_prev);
	if (rc == JS_OK)
		rc = c->host->ckpt_write(ck, &c->nmiss, sizeof c->nmiss);
	return rc == JS_OK ? js_land_save(&c->log, c->host, ck) : rc;
}

static int load(void *self, js_ckpt *ck)
{
	drum *c = self;
	int rc = c->host->ckpt_read(ck, &c->t_prev, sizeof c->t_prev);
	if (rc == JS_OK)
		rc = c->host->ckpt_read(ck, &c->nmiss, sizeof c->nmiss);
	return rc == JS_OK ? js_land_load(&c->log, c->host, c->ctx, ck) : rc;
}

static const js_landing_log *landings(void *self)
{
	return &((drum *)self)->log.pub;
}

static int observe(void *self, const char *key, double *value)
{
	const drum *c = self;
	if (!strcmp(key, "nmiss")) {
		*value = c->nmiss;
		return 1;
	}
	return js_land_observe(&c->log, key, value);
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
    .name = "drum",
    .version = "1.0",
    .summary = "rotating drum collector: beads stick to the turning "
	       "surface and are carried with it",
    .params = params,
    .nparams = JS_NPARAMS(params),
    .ops = &ops,
    .beads = beads,
    .nbeads = JS_NPARAMS(beads),
};

JS_PLUGIN_MODULE(&plugin)
