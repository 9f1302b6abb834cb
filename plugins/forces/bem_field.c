/* bem_field - the applied field of a needle held at V0 above the grounded
 * collector plane x = h, by an axisymmetric boundary-element method
 * (bem_solve.h): the needle's tip is at the nozzle (x = 0) and its body
 * runs back to x = -L; optionally a plate at x = -L (the needle's mount,
 * at V0) and a ring electrode at a potential of its own. Solved once in
 * create(); the field at a bead comes from a table in (r, x) (bem_table.h)
 * or, with method = panels, from the panel sum (slow, for checks). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <jetspin/jetspin.h>

#include "bem_geom.h"
#include "bem_table.h"

typedef struct field {
	bem_problem b;
	bem_table t;
	int panels; /* method = panels */
	double L0;  /* cm per internal length */
	double K;   /* internal acceleration per (q/m) per statV cm^-1 */
	double h;   /* collector, cm */
	double V;   /* statV (print key v) */
	double R, rmax, step; /* the table: mapping length, extent, step */
	const js_host *host;
	js_ctx *ctx; /* for the message of a bead leaving the table */
} field;

static const js_param_decl params[] = {
    {"potential", JS_PT_DOUBLE, NULL, JS_DIM_POTENTIAL, 0, 0, 0, NULL,
     "potential V0 of the needle (and plate); the collector is grounded"},
    {"needle_radius", JS_PT_DOUBLE, "0.035", JS_DIM_LENGTH,
     JS_PF_MIN | JS_PF_MIN_OPEN, 0, 0, NULL,
     "outer radius R of the needle (a solid rod)"},
    {"needle_length", JS_PT_DOUBLE, "3", JS_DIM_LENGTH,
     JS_PF_MIN | JS_PF_MIN_OPEN, 0, 0, NULL,
     "length L of the needle, from its tip at the nozzle (x = 0) back"},
    {"tip", JS_PT_CHOICE, "hemispherical", JS_DIM_NONE, 0, 0, 0,
     "hemispherical|flat", "shape of the needle's tip"},
    {"tip_panels", JS_PT_INT, "24", JS_DIM_NONE, JS_PF_MIN | JS_PF_MAX, 1, 1000,
     NULL, "boundary elements on the tip (its panels must be <= R/4)"},
    {"growth", JS_PT_DOUBLE, "1.15", JS_DIM_NONE,
     JS_PF_MIN | JS_PF_MIN_OPEN | JS_PF_MAX, 1, 2, NULL,
     "panel size factor from one panel to the next away from the tip "
     "and the edges"},
    {"max_panel", JS_PT_DOUBLE, "0.5", JS_DIM_LENGTH,
     JS_PF_MIN | JS_PF_MIN_OPEN, 0, 0, NULL,
     "largest panel on the needle (the plate's: also up to 5% of its "
     "radius)"},
    {"plate_radius", JS_PT_DOUBLE, "", JS_DIM_LENGTH,
     JS_PF_MIN | JS_PF_MIN_OPEN, 0, 0, NULL,
     "radius of a thin plate at the needle's base (x = -L) at V0; "
     "default none"},
    {"ring_position", JS_PT_DOUBLE, "", JS_DIM_LENGTH, 0, 0, 0, NULL,
     "axial position x of a ring electrode (a torus); default none"},
    {"ring_radius", JS_PT_DOUBLE, "", JS_DIM_LENGTH, JS_PF_MIN | JS_PF_MIN_OPEN,
     0, 0, NULL, "radius of the ring's centre line"},
    {"ring_thickness", JS_PT_DOUBLE, "", JS_DIM_LENGTH,
     JS_PF_MIN | JS_PF_MIN_OPEN, 0, 0, NULL,
     "radius of the ring's cross-section"},
    {"ring_potential", JS_PT_DOUBLE, "", JS_DIM_POTENTIAL, 0, 0, 0, NULL,
     "potential of the ring"},
    {"ring_panels", JS_PT_INT, "32", JS_DIM_NONE, JS_PF_MIN | JS_PF_MAX, 8,
     1000, NULL, "boundary elements around the ring's cross-section"},
    {"method", JS_PT_CHOICE, "table", JS_DIM_NONE, 0, 0, 0, "table|panels",
     "table: interpolate a table of the field in (r, x); panels: sum the "
     "panels at every bead (slow, for checks)"},
    {"table_radius", JS_PT_DOUBLE, "", JS_DIM_LENGTH,
     JS_PF_MIN | JS_PF_MIN_OPEN, 0, 0, NULL,
     "largest distance from the axis the table covers; default 4 h"},
    {"table_step", JS_PT_DOUBLE, "0.05", JS_DIM_NONE, JS_PF_MIN | JS_PF_MAX,
     0.01, 0.5, NULL, "table spacing in asinh(r/R) and asinh(x/R)"},
};

#define PARAM(key) host->param(p, key)

/* a dense system of this many panels takes 128 MB and minutes */
#define BEM_MAX_PANELS 4000

/* Bad geometry: exit 2 with "file:line: key: what to change". */
static int bad(const js_host *host, js_ctx *ctx, const js_params *p,
	       const char *key, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
static int bad(const js_host *host, js_ctx *ctx, const js_params *p,
	       const char *key, const char *fmt, ...)
{
	char what[512];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(what, sizeof what, fmt, ap);
	va_end(ap);
	const js_value *v = PARAM(key);
	return host->error(ctx, JS_ERR_CONFIG, "%s:%d: %s: %s", v->file,
			   v->line, key, what);
}

/* Ring keys: all four or none. Checks its place against the needle, the
 * plate and the collector. */
static int add_ring(const js_host *host, js_ctx *ctx, const js_params *p,
		    field *f, const bem_needle *nd, long n)
{
	const char *keys[4] = {"ring_position", "ring_radius", "ring_thickness",
			       "ring_potential"};
	int set = 0;
	for (int k = 0; k < 4; k++)
		set += PARAM(keys[k])->set;
	if (set == 0)
		return JS_OK;
	if (set != 4)
		return bad(host, ctx, p, "ring_radius",
			   "a ring needs ring_position, ring_radius, "
			   "ring_thickness and ring_potential");
	double xr = PARAM("ring_position")->d, rr = PARAM("ring_radius")->d;
	double a = PARAM("ring_thickness")->d;
	/* distance from the ring's centre line to the needle's rod */
	double dx = fmax(fmax(-nd->L - xr, xr), 0.0),
	       dr = fmax(rr - nd->R, 0.0);
	if (a >= rr)
		return bad(host, ctx, p, "ring_thickness",
			   "ring_thickness %g cm must be below "
			   "ring_radius %g cm (the ring would cross "
			   "the axis)",
			   a, rr);
	if (hypot(dx, dr) <= a)
		return bad(host, ctx, p, "ring_position",
			   "the ring (x = %g cm, radius %g +- %g cm) "
			   "overlaps the needle (radius %g cm, x from "
			   "%g to 0 cm): move it or make it thinner",
			   xr, rr, a, nd->R, -nd->L);
	if (xr + a >= f->h)
		return bad(host, ctx, p, "ring_position",
			   "the ring (x = %g +- %g cm) reaches the "
			   "collector at %g cm",
			   xr, a, f->h);
	if (nd->plate > 0.0 && xr - a <= -nd->L)
		return bad(host, ctx, p, "ring_position",
			   "the ring (x = %g +- %g cm) reaches the "
			   "plate at x = %g cm",
			   xr, a, -nd->L);
	if (bem_add_arc(&f->b, xr, rr, a, 0.0, 2.0 * M_PI, (size_t)n,
			PARAM("ring_potential")->d))
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	return JS_OK;
}

static int read_needle(const js_host *host, js_ctx *ctx, const js_params *p,
		       bem_needle *nd)
{
	nd->R = PARAM("needle_radius")->d;
	nd->L = PARAM("needle_length")->d;
	nd->hemi = PARAM("tip")->str[0] == 'h';
	nd->tip_panels = (size_t)PARAM("tip_panels")->i;
	nd->growth = PARAM("growth")->d;
	nd->hmax = PARAM("max_panel")->d;
	nd->plate = PARAM("plate_radius")->set ? PARAM("plate_radius")->d : 0;
	nd->pot = PARAM("potential")->d;
	if (nd->hemi && nd->L <= nd->R)
		return bad(host, ctx, p, "needle_length",
			   "needle_length %g cm must exceed "
			   "needle_radius %g cm for a hemispherical "
			   "tip",
			   nd->L, nd->R);
	if (nd->plate > 0.0 && nd->plate <= nd->R)
		return bad(host, ctx, p, "plate_radius",
			   "plate_radius %g cm must exceed "
			   "needle_radius %g cm",
			   nd->plate, nd->R);
	if (bem_tip_panel(nd) > 0.25 * nd->R) {
		size_t need = nd->hemi ? 7 : 4;
		return bad(host, ctx, p, "tip_panels",
			   "tip_panels = %zu makes panels of %g cm "
			   "on a tip of radius %g cm (at most R/4): "
			   "use tip_panels >= %zu",
			   nd->tip_panels, bem_tip_panel(nd), nd->R, need);
	}
	if (nd->hmax < bem_tip_panel(nd))
		return bad(host, ctx, p, "max_panel",
			   "max_panel %g cm is below the tip's "
			   "panels (%g cm): raise it or tip_panels",
			   nd->hmax, bem_tip_panel(nd));
	return JS_OK;
}

static int solve(const js_host *host, js_ctx *ctx, const js_params *p, field *f)
{
	bem_needle nd;
	int st = read_needle(host, ctx, p, &nd);
	if (st)
		return st;
	f->b.plane = 1;
	f->b.h = f->h;
	if (bem_add_needle(&f->b, &nd))
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	size_t nn = f->b.n;
	st = add_ring(host, ctx, p, f, &nd, PARAM("ring_panels")->i);
	if (st)
		return st;
	if (f->b.n > BEM_MAX_PANELS)
		return bad(host, ctx, p, "growth",
			   "the geometry makes %zu panels (at most %d): raise "
			   "growth or max_panel, or lower tip_panels",
			   f->b.n, BEM_MAX_PANELS);
	clock_t c0 = clock();
	st = bem_solve(&f->b);
	if (st)
		return host->error(ctx, st < 0 ? JS_ERR_NOMEM : JS_ERR,
				   "boundary-element solve failed: %s",
				   st < 0 ? "out of memory" : gsl_strerror(st));
	f->rmax =
	    PARAM("table_radius")->set ? PARAM("table_radius")->d : 4.0 * f->h;
	f->R = nd.R;
	f->step = PARAM("table_step")->d;
	host->info(ctx,
		   "%zu panels (%zu on the needle and plate), their charge "
		   "%.6g statC, field at the tip's centre %.6g statV cm^-1 "
		   "(V0/h = %.6g), solved in %.2f s",
		   f->b.n, nn, bem_charge(&f->b, 0, nn),
		   4.0 * M_PI * f->b.sigma[0], f->V / f->h,
		   (double)(clock() - c0) / CLOCKS_PER_SEC);
	return JS_OK;
}

/* The table, at the first evaluation: create() validates and solves
 * (fast), so that checking a config (the fuzz harness) does not pay for
 * the table; its nodes are computed as beads first need them
 * (bem_table_eval), so that a run pays only for the part of the gap its
 * jet visits. */
static int init_table(field *f)
{
	if (bem_table_init(&f->t, &f->b, f->R, f->rmax, f->h, f->step)) {
		size_t nu = f->t.nu, nv = f->t.nv;
		bem_table_free(&f->t);
		return f->host->error(f->ctx, JS_ERR_NOMEM,
				      "out of memory for the %zu x %zu field "
				      "table (at most 2^31 nodes): raise "
				      "table_step or lower table_radius",
				      nu, nv);
	}
	f->host->info(f->ctx,
		      "%zu x %zu field table, its nodes computed as the beads "
		      "need them",
		      f->t.nu, f->t.nv);
	return JS_OK;
}

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	field *f = calloc(1, sizeof *f);
	if (!f)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	*self = f;
	f->host = host;
	f->ctx = ctx;
	const js_units *u = host->units(ctx);
	f->V = PARAM("potential")->d;
	f->h = u->h;
	f->L0 = u->L0;
	f->panels = PARAM("method")->str[0] == 'p';
	/* static_field's Phi = K V0 / h: the same scaling of a field */
	f->K = (u->q0 * (u->mu * u->mu)) / ((u->L0 * u->m0) * (u->G * u->G));
	gsl_error_handler_t *old = gsl_set_error_handler_off();
	int st = solve(host, ctx, p, f);
	gsl_set_error_handler(old);
	return st;
}

/* The field at every row by the table, a block of beads at a time:
 * their (x, r), the table at all of them (bem_table_eval_n), the
 * accelerations; no branch but the check that a bead's stencil is
 * computed (in bem_table_eval_n) and that of the table's radius after the
 * loop. */
static int accel_table(field *f, const js_eval *ev, js_state_view *d, size_t lo,
		       size_t hi)
{
	const js_cstate_view *s = &ev->s;
	const double L0 = f->L0, h = f->h, rt = f->t.rmax, K = f->K;
	double rmax = 0.0, x[BEM_BLOCK], r[BEM_BLOCK], ex[BEM_BLOCK],
	       er[BEM_BLOCK];
	for (size_t b0 = lo; b0 < hi; b0 += BEM_BLOCK) {
		size_t nb = hi - b0 < BEM_BLOCK ? hi - b0 : BEM_BLOCK;
		const double *sx = s->x + b0;
		if (ev->dim == 3) {
			const double *sy = s->y + b0, *sz = s->z + b0;
			for (size_t j = 0; j < nb; j++)
				r[j] = L0 * sqrt(sy[j] * sy[j] + sz[j] * sz[j]);
		} else {
			for (size_t j = 0; j < nb; j++)
				r[j] = 0.0;
		}
		for (size_t j = 0; j < nb; j++) {
			/* behind the tip's plane a bead sees the field at
			 * x = 0 */
			double xj = L0 * sx[j];
			xj = xj > 0.0 ? xj : 0.0;
			x[j] = xj < h ? xj : h;
			rmax = rmax > r[j] ? rmax : r[j];
			r[j] = r[j] < rt ? r[j] : rt;
		}
		int st = bem_table_eval_n(&f->t, nb, x, r, ex, er);
		if (st)
			return f->host->error(
			    f->ctx, JS_ERR,
			    "field table failed for a bead "
			    "among %zu..%zu (x %g..%g cm): %s",
			    b0, b0 + nb - 1, x[0], x[nb - 1], gsl_strerror(st));
		const double *q = ev->q + b0, *mm = ev->m + b0;
		double *dx = d->vx + b0;
		for (size_t j = 0; j < nb; j++) {
			x[j] =
			    (q[j] / mm[j]) * K; /* x done with: a = (q/m) K */
			dx[j] += x[j] * ex[j];
		}
		if (ev->dim == 3) {
			const double *sy = s->y + b0, *sz = s->z + b0;
			double *dy = d->vy + b0, *dz = d->vz + b0;
			for (size_t j = 0; j < nb; j++) {
				double rj = r[j] > 1e-300 ? r[j] : 1e-300;
				double c = x[j] * (er[j] / rj);
				dy[j] += c * L0 * sy[j];
				dz[j] += c * L0 * sz[j];
			}
		}
	}
	if (rmax > f->t.rmax)
		return f->host->error(f->ctx, JS_ERR_UNSTABLE,
				      "at t = %g s a bead is %g cm from the "
				      "axis, beyond the field table "
				      "(table_radius = %g cm): raise "
				      "table_radius",
				      ev->t * ev->u->t0, rmax, f->t.rmax);
	return JS_OK;
}

static int accel_panels(field *f, const js_eval *ev, js_state_view *d,
			size_t lo, size_t hi)
{
	bem_quad q = {0};
	int st = bem_quad_init(&q) ? JS_ERR_NOMEM : JS_OK;
	const js_cstate_view *s = &ev->s;
	for (size_t i = lo; i < hi && !st; i++) {
		double y = ev->dim == 3 ? s->y[i] : 0.0;
		double z = ev->dim == 3 ? s->z[i] : 0.0;
		double r = f->L0 * sqrt(y * y + z * z), ex, er;
		double x = fmin(fmax(f->L0 * s->x[i], 0.0), f->h);
		if (bem_field_node(&f->b, &q, x, r, &ex, &er))
			st = f->host->error(f->ctx, JS_ERR,
					    "panel sum failed at x = %g cm, "
					    "r = %g cm",
					    x, r);
		double a = (ev->q[i] / ev->m[i]) * f->K,
		       c = er / fmax(r, 1e-300);
		d->vx[i] += a * ex;
		if (ev->dim == 3) {
			d->vy[i] += a * c * f->L0 * y;
			d->vz[i] += a * c * f->L0 * z;
		}
	}
	bem_quad_free(&q);
	return st;
}

static int accel(void *self, const js_eval *ev, js_state_view *d, size_t lo,
		 size_t hi)
{
	field *f = self;
	gsl_error_handler_t *old = gsl_set_error_handler_off();
	int st = !f->panels && !f->t.f ? init_table(f) : JS_OK;
	if (!st)
		st = f->panels ? accel_panels(f, ev, d, lo, hi)
			       : accel_table(f, ev, d, lo, hi);
	gsl_set_error_handler(old);
	return st;
}

static void destroy(void *self)
{
	field *f = self;
	if (!f)
		return;
	bem_free(&f->b);
	bem_table_free(&f->t);
	free(f);
}

/* print key v: the needle's potential V0 */
static int observe(void *self, const char *key, double *value)
{
	const field *f = self;
	if (strcmp(key, "v") != 0)
		return 0;
	*value = f->V;
	return 1;
}

static const js_force_ops ops = {
    .needs = 0,
    .create = create,
    .accel = accel,
    .noise = NULL,
    .destroy = destroy,
    .observe = observe,
};

static const js_plugin plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_FORCE,
    .name = "bem_field",
    .version = "1.0",
    .summary = "field of a needle above the grounded collector by "
	       "axisymmetric boundary elements",
    .params = params,
    .nparams = JS_NPARAMS(params),
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
