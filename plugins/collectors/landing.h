/* landing.h - the deposition record every collector keeps (ABI 2.1
 * js_landing_log): one row per bead that landed, the segment from the
 * previous landing, and the mat's running statistics behind the print keys
 * nland, mats, matse and matr. Shared by the collector plugins; each one
 * computes where on its surface a bead landed, this file the rest.
 *
 * Memory: one js_landing (about 130 bytes) per landed bead for the whole
 * run, because the output draws the mat at the end from every row; with
 * several jets also the jet of each row (ABI 2.3 js_landing_log.jet).
 */
#ifndef JS_COLLECTOR_LANDING_H
#define JS_COLLECTOR_LANDING_H

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <jetspin/jetspin.h>

/* The component a drying model publishes (the evaporation issue): the dry
 * radius of element i, a length. */
#define JS_LAND_DRY_NAME "dry_radius"

/* Batches of the standard error of S: consecutive segments of one jet are
 * correlated, so the error comes from the spread of batch means. */
#define JS_LAND_BATCHES 16

typedef struct js_land_log {
	js_landing_log pub;
	js_landing *rows;
	unsigned *jet; /* the jet of each row (several jets only, ABI 2.3) */
	int several;   /* host->jet_count > 1 */
	size_t cap;
	double L0; /* cm per internal length (matr) */
	int has_dry;
	js_bead_comp dry;
	double sum_r;  /* sum of the landed radii */
	double sum_c2; /* sum of cos 2 theta over segments */
	size_t nseg;
} js_land_log;

/* Set-up: what (u, w) mean, the period of u (0: none), and where the radius
 * comes from: the dry-radius component when some plugin declares one, the
 * wet radius otherwise. */
static inline int js_land_init(js_land_log *g, const js_host *host, js_ctx *ctx,
			       const char *surface, double period)
{
	memset(g, 0, sizeof *g);
	g->pub.size = sizeof g->pub;
	g->pub.surface = surface;
	g->pub.period_u = period;
	g->pub.radius_from = "wet radius sqrt(V/(pi l)) (no dry_radius "
			     "component in this run)";
	g->L0 = host->units(ctx)->L0;
	g->several = host->jet_count(ctx) > 1;
	size_t nb = host->bead_count(ctx);
	for (size_t k = 0; k < nb; k++) {
		js_bead_info bi;
		host->bead_info(ctx, k, &bi);
		if (strcmp(bi.name, JS_LAND_DRY_NAME) != 0)
			continue;
		if (bi.dim != JS_DIM_LENGTH)
			return host->error(ctx, JS_ERR_CONFIG,
					   "the component '%s' of [%s] is not "
					   "a length; expected the dry radius "
					   "in cm",
					   bi.name, bi.owner);
		g->has_dry = 1;
		g->dry = bi.bead;
		g->pub.radius_from = "dry radius (component dry_radius)";
	}
	return JS_OK;
}

static inline void js_land_free(js_land_log *g)
{
	free(g->rows);
	free(g->jet);
	g->rows = NULL;
	g->jet = NULL;
	g->pub.rows = NULL;
	g->pub.jet = NULL;
	g->pub.n = g->cap = 0;
}

/* The radius of element i (bead i to its upstream neighbour). */
static inline double js_land_radius(const js_land_log *g, const js_jet *jet,
				    size_t i)
{
	if (g->has_dry)
		return js_bead_values(jet, g->dry)[i];
	js_state_view v = js_jet_view(jet);
	size_t up = i + 1;
	double dx = v.x[i] - v.x[up], l2 = dx * dx;
	if (jet->dim == 3) {
		double dy = v.y[i] - v.y[up], dz = v.z[i] - v.z[up];
		l2 += dy * dy + dz * dz;
	}
	return l2 > 0.0 ? sqrt(jet->vol[i] / (M_PI * sqrt(l2))) : 0.0;
}

/* The segment of row r from the landed neighbour's surface point `from`
 * (NULL: none), the shorter way round when u is periodic. */
static inline void js_land_segment(const js_land_log *g, js_landing *r,
				   const double *from)
{
	r->has_segment = 0;
	r->du = r->dw = r->theta = r->cos2theta = 0.0;
	if (!from)
		return;
	double du = r->u - from[0], dw = r->w - from[1], P = g->pub.period_u;
	if (P > 0.0)
		du -= P * floor(du / P + 0.5);
	double l2 = du * du + dw * dw;
	if (!(l2 > 0.0))
		return;
	r->has_segment = 1;
	r->du = du;
	r->dw = dw;
	r->theta = atan2(dw, du);
	r->cos2theta = (du * du - dw * dw) / l2;
}

/* Which neighbour of bead i a segment joins: the downstream one if it has
 * landed, else the upstream one (not the nozzle), else none (JS_NONE). */
static inline size_t js_land_neighbour(const js_jet *jet, size_t i)
{
	if (i > 0 && jet->frozen[i - 1])
		return i - 1;
	if (i + 2 < jet->n && jet->frozen[i + 1])
		return i + 1;
	return JS_NONE;
}

/* Appends the landing of bead i: time t, surface point (u, w), lab point
 * hit[3], the bead's velocity at impact vel[3] and the surface's there,
 * and the surface point of the landed neighbour (NULL: none). */
static inline int js_land_add(js_land_log *g, const js_host *host, js_ctx *ctx,
			      const js_jet *jet, size_t i, double t, double u,
			      double w, const double *hit, const double *vel,
			      const double *vsurf, const double *from)
{
	if (g->pub.n == g->cap) {
		size_t cap = g->cap ? 2 * g->cap : 256;
		js_landing *p = realloc(g->rows, cap * sizeof *p);
		if (p)
			g->rows = p;
		unsigned *q =
		    p && g->several ? realloc(g->jet, cap * sizeof *q) : g->jet;
		if (!p || (g->several && !q))
			return host->error(ctx, JS_ERR_NOMEM,
					   "out of memory "
					   "(deposition record)");
		g->jet = q;
		g->cap = cap;
	}
	if (g->several) {
		g->jet[g->pub.n] = (unsigned)jet->index;
		g->pub.jet = g->jet;
	}
	js_landing r;
	memset(&r, 0, sizeof r);
	r.t = t;
	double P = g->pub.period_u;
	r.u = P > 0.0 ? u - P * floor(u / P) : u;
	r.w = w;
	r.x = hit[0];
	r.y = hit[1];
	r.z = hit[2];
	r.radius = js_land_radius(g, jet, i);
	r.q = jet->q[i];
	r.vx = vel[0];
	r.vy = vel[1];
	r.vz = vel[2];
	double d0 = vel[0] - vsurf[0], d1 = vel[1] - vsurf[1],
	       d2 = vel[2] - vsurf[2];
	r.v_rel = sqrt(d0 * d0 + d1 * d1 + d2 * d2);
	js_land_segment(g, &r, from);
	g->rows[g->pub.n++] = r;
	g->pub.rows = g->rows;
	g->sum_r += r.radius;
	if (r.has_segment) {
		g->sum_c2 += r.cos2theta;
		g->nseg++;
	}
	return JS_OK;
}

/* Standard error of S from JS_LAND_BATCHES batch means of the segments in
 * landing order (0 with fewer than two segments a batch). */
static inline double js_land_s_error(const js_land_log *g)
{
	size_t nb = JS_LAND_BATCHES, per = g->nseg / nb;
	if (per < 2)
		return 0.0;
	double mean[JS_LAND_BATCHES] = {0}, all = 0.0;
	size_t k = 0, seen = 0;
	for (size_t i = 0; i < g->pub.n && k < nb; i++) {
		if (!g->rows[i].has_segment)
			continue;
		mean[k] += g->rows[i].cos2theta / (double)per;
		if (++seen == per) {
			all += mean[k] / (double)nb;
			k++;
			seen = 0;
		}
	}
	double var = 0.0;
	for (k = 0; k < nb; k++)
		var += (mean[k] - all) * (mean[k] - all);
	return sqrt(var / ((double)nb * (double)(nb - 1)));
}

static inline int js_land_observe(const js_land_log *g, const char *key,
				  double *value)
{
	if (!strcmp(key, "nland"))
		*value = (double)g->pub.n;
	else if (!strcmp(key, "mats"))
		*value = g->nseg ? g->sum_c2 / (double)g->nseg : 0.0;
	else if (!strcmp(key, "matse"))
		*value = js_land_s_error(g);
	else if (!strcmp(key, "matr"))
		*value = g->pub.n ? g->sum_r / (double)g->pub.n * g->L0 : 0.0;
	else
		return 0;
	return 1;
}

static inline int js_land_save(const js_land_log *g, const js_host *host,
			       js_ckpt *ck)
{
	size_t n = g->pub.n;
	int rc = host->ckpt_write(ck, &n, sizeof n);
	if (rc == JS_OK && n)
		rc = host->ckpt_write(ck, g->rows, n * sizeof *g->rows);
	if (rc == JS_OK && n && g->several)
		rc = host->ckpt_write(ck, g->jet, n * sizeof *g->jet);
	return rc;
}

/* Reads the rows back and recomputes the sums from them. */
static inline int js_land_load(js_land_log *g, const js_host *host, js_ctx *ctx,
			       js_ckpt *ck)
{
	size_t n = 0;
	int rc = host->ckpt_read(ck, &n, sizeof n);
	if (rc != JS_OK)
		return rc;
	js_land_free(g);
	g->sum_r = g->sum_c2 = 0.0;
	g->nseg = 0;
	if (!n)
		return JS_OK;
	if (n > ((size_t)-1) / sizeof *g->rows / 2)
		return host->error(ctx, JS_ERR_CONFIG,
				   "checkpoint: a "
				   "deposition record of %zu rows",
				   n);
	g->rows = malloc(n * sizeof *g->rows);
	g->jet = g->several ? malloc(n * sizeof *g->jet) : NULL;
	if (!g->rows || (g->several && !g->jet))
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	g->cap = n;
	if ((rc = host->ckpt_read(ck, g->rows, n * sizeof *g->rows)) != JS_OK)
		return rc;
	if (g->several &&
	    (rc = host->ckpt_read(ck, g->jet, n * sizeof *g->jet)) != JS_OK)
		return rc;
	g->pub.n = n;
	g->pub.rows = g->rows;
	g->pub.jet = g->jet;
	for (size_t i = 0; i < n; i++) {
		g->sum_r += g->rows[i].radius;
		if (g->rows[i].has_segment) {
			g->sum_c2 += g->rows[i].cos2theta;
			g->nseg++;
		}
	}
	return JS_OK;
}

#endif
