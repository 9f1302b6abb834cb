/* surface.h - what the moving collectors (drum, moving_plane) share: a
 * direction read from the config across the jet axis, the traverse (steady
 * or zig-zag), and the per-bead components that hold where a stuck bead sits
 * on the moving surface, so that the core carries them with their bead
 * through removal, remeshing and checkpoints. */
#ifndef JS_COLLECTOR_SURFACE_H
#define JS_COLLECTOR_SURFACE_H

#include <math.h>
#include <stdlib.h>

#include <jetspin/jetspin.h>

/* The components of a stuck bead: its surface coordinates (u, w), fixed to
 * the surface, and its landing time; carried, so that plugins set them. */
#define JS_SURF_BEADS                                                          \
	{"dep_u", JS_DIM_LENGTH, 0, 0.0,                                       \
	 "surface coordinate u (take-up direction) of a stuck bead"},          \
	    {"dep_w", JS_DIM_LENGTH, 0, 0.0,                                   \
	     "surface coordinate w (across) of a stuck bead"},                 \
	{                                                                      \
		"dep_t", JS_DIM_TIME, 0, 0.0, "landing time of a stuck bead"   \
	}

typedef struct js_surf_cols {
	js_bead_comp u, w, t;
} js_surf_cols;

static inline int js_surf_cols_find(const js_host *host, js_ctx *ctx,
				    js_surf_cols *c)
{
	int rc = host->bead_find(ctx, "dep_u", &c->u);
	if (rc == JS_OK)
		rc = host->bead_find(ctx, "dep_w", &c->w);
	if (rc == JS_OK)
		rc = host->bead_find(ctx, "dep_t", &c->t);
	return rc;
}

/* A unit vector from a list of three numbers: perpendicular to the jet
 * axis x (to 1e-12 of its length) when `across` is set. */
static inline int js_surf_direction(const js_host *host, js_ctx *ctx,
				    const js_params *p, const char *key,
				    int across, double out[3])
{
	const js_value *v = host->param(p, key);
	double a[3], len2 = 0.0;
	int ok = v->nitems == 3;
	for (size_t k = 0; ok && k < 3; k++) {
		char *end;
		a[k] = strtod(v->items[k], &end);
		ok = *end == '\0' && isfinite(a[k]);
		len2 += ok ? a[k] * a[k] : 0.0;
	}
	if (!ok || !(len2 > 0.0))
		return host->error(ctx, JS_ERR_CONFIG,
				   "%s:%d: %s = '%s': expected three numbers "
				   "x y z of a direction, not all 0",
				   v->file, v->line, key, v->str);
	double len = sqrt(len2);
	if (across && fabs(a[0]) > 1e-12 * len)
		return host->error(ctx, JS_ERR_CONFIG,
				   "%s:%d: %s = '%s' is not perpendicular to "
				   "the jet axis x; expected a direction "
				   "0 y z (e.g. 0 0 1)",
				   v->file, v->line, key, v->str);
	for (int k = 0; k < 3; k++)
		out[k] = a[k] / len;
	if (across)
		out[0] = 0.0;
	return JS_OK;
}

/* The traverse: a displacement along one direction at speed V, steady
 * (stroke 0) or back and forth over [0, stroke] starting forwards. */
typedef struct js_traverse {
	double V, stroke;
} js_traverse;

static inline double js_trav_pos(const js_traverse *tr, double t)
{
	if (!(tr->stroke > 0.0))
		return tr->V * t;
	double s = tr->stroke, ph = fmod(fabs(tr->V) * t, 2.0 * s);
	double d = ph < s ? ph : 2.0 * s - ph;
	return tr->V < 0.0 ? -d : d;
}

static inline double js_trav_vel(const js_traverse *tr, double t)
{
	if (!(tr->stroke > 0.0))
		return tr->V;
	double ph = fmod(fabs(tr->V) * t, 2.0 * tr->stroke);
	return ph < tr->stroke ? tr->V : -tr->V;
}

static inline double js_dot3(const double *a, const double *b)
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* Position and velocity of bead i as three numbers. */
static inline void js_surf_get(const js_jet *jet, size_t i, double p[3],
			       double v[3])
{
	js_state_view s = js_jet_view(jet);
	p[0] = s.x[i];
	p[1] = s.y[i];
	p[2] = s.z[i];
	v[0] = s.vx[i];
	v[1] = s.vy[i];
	v[2] = s.vz[i];
}

static inline void js_surf_put(js_jet *jet, size_t i, const double p[3],
			       const double v[3])
{
	js_state_view s = js_jet_view(jet);
	s.x[i] = p[0];
	s.y[i] = p[1];
	s.z[i] = p[2];
	s.vx[i] = v[0];
	s.vy[i] = v[1];
	s.vz[i] = v[2];
}

#endif
