/* bem_table.h - the field of a solved bem_problem tabulated on a grid in
 * (r, x), r = c sinh(u), x = c sinh(v) with u and v uniform, so that the
 * nodes are dense near the needle tip (r = x = 0) where the field changes
 * over the tip radius c, and spaced in proportion to the distance from it
 * elsewhere. Interpolated by tensor cubic Lagrange polynomials in (u, v):
 * the error is O(du^4) relative to the field's own scale everywhere.
 * Lengths cm, fields statV cm^-1. Header-only, see bem_solve.h.
 */
#ifndef JS_PLUGINS_BEM_TABLE_H
#define JS_PLUGINS_BEM_TABLE_H

#include <time.h>

#include "bem_solve.h"

typedef struct bem_table {
	size_t nu, nv;	   /* nodes in r and x (>= 4 each) */
	double c;	   /* mapping length, cm */
	double iu, iv;	   /* 1/du, 1/dv */
	double rmax, xmax; /* table extent, cm */
	double *ex, *er;   /* ex[k * nu + i]: node r_i, x_k */
	/* Filled lazily: done[k * nu + i] once node (i, k) is computed, ready
	 * once the 4x4 stencil starting there is (bem_table_eval's only
	 * check). A node's value depends on (i, k) alone, never on the order
	 * of the requests. */
	unsigned char *done, *ready;
	size_t filled;	      /* nodes computed */
	double seconds;	      /* CPU spent computing them */
	const bem_problem *b; /* the solved problem (the caller keeps it) */
	bem_quad q;
} bem_table;

static inline void bem_table_free(bem_table *t)
{
	free(t->ex);
	free(t->er);
	free(t->done);
	free(t->ready);
	bem_quad_free(&t->q);
	t->ex = t->er = NULL;
	t->done = t->ready = NULL;
	t->q = (bem_quad){0};
}

/* Field of all panels at (x, r) with both components per quadrature node
 * on far panels (half the kernel calls of bem_field_at), 4 Gauss points
 * beyond 10 panel lengths, 2 beyond 40: the integrand's nearest
 * singularity is then 20 (80) half-lengths away, the rule's relative
 * error below 40^-8 (160^-4 = 2e-9). */
static inline int bem_field_fast(const bem_problem *b, bem_quad *q, double x,
				 double r, double *ex, double *er)
{
	double sx = 0.0, sr = 0.0;
	int st = 0;
	for (size_t j = 0; j < b->n && !st; j++) {
		const bem_panel *p = &b->p[j];
		double vx = 0.0, vr = 0.0;
		double dist = hypot(x - p->xm, r - p->rm);
		if (dist > 4.0 * p->len) {
			gsl_integration_glfixed_table *gl =
			    dist > 40.0 * p->len   ? q->gl2
			    : dist > 10.0 * p->len ? q->gl4
						   : q->gl;
			for (size_t g = 0; g < gl->n; g++) {
				double t, w, xs, rs, ds, fx, fr;
				gsl_integration_glfixed_point(0.0, 1.0, g, &t,
							      &w, gl);
				bem_point(p, t, &xs, &rs, &ds);
				double a = w * 2.0 * M_PI * rs * ds;
				bem_ring_field(x, r, xs, rs, &fx, &fr);
				vx += a * fx;
				vr += a * fr;
				if (!b->plane)
					continue;
				bem_ring_field(x, r, 2.0 * b->h - xs, rs, &fx,
					       &fr);
				vx -= a * fx;
				vr -= a * fr;
			}
		} else {
			st = bem_panel_integral(b, q, j, x, r, 1, 4.0, -1.0,
						&vx);
			if (!st)
				st = bem_panel_integral(b, q, j, x, r, 2, 4.0,
							-1.0, &vr);
		}
		sx += b->sigma[j] * vx;
		sr += b->sigma[j] * vr;
	}
	*ex = sx;
	*er = sr;
	return st;
}

/* Field at a point: on a panel (the needle's apex, a flat tip's face) the
 * field just outside a conductor, 4 pi sigma along the outward normal;
 * elsewhere the panel sum. */
static inline int bem_field_node(const bem_problem *b, bem_quad *q, double x,
				 double r, double *ex, double *er)
{
	size_t j = bem_on_panel(b, x, r, 1e-12 * (1.0 + fabs(x) + r));
	if (j == b->n)
		return bem_field_fast(b, q, x, r, ex, er);
	const bem_panel *p = &b->p[j];
	double nx, nr;
	bem_normal(p, 0.5, &nx, &nr);
	if (p->arc) { /* the normal at the point itself (the apex: along x) */
		double th = atan2(r - p->rc, x - p->xc);
		nx = cos(th);
		nr = sin(th);
	}
	*ex = 4.0 * M_PI * b->sigma[j] * nx;
	*er = 4.0 * M_PI * b->sigma[j] * nr;
	return 0;
}

/* Sets up the table over r in [0, rmax], x in [0, xmax] with mapped steps
 * of at most `step`, no node computed yet; keeps b, which must outlive
 * it. Returns 0 or -1 out of memory (then bem_table_free). */
static inline int bem_table_init(bem_table *t, const bem_problem *b, double c,
				 double rmax, double xmax, double step)
{
	*t = (bem_table){0};
	double U = asinh(rmax / c), V = asinh(xmax / c);
	t->nu = (size_t)ceil(U / step) + 1;
	t->nv = (size_t)ceil(V / step) + 1;
	t->nu = t->nu < 4 ? 4 : t->nu;
	t->nv = t->nv < 4 ? 4 : t->nv;
	t->c = c;
	t->iu = (double)(t->nu - 1) / U;
	t->iv = (double)(t->nv - 1) / V;
	t->rmax = rmax;
	t->xmax = xmax;
	t->b = b;
	size_t n = t->nu * t->nv;
	t->ex = malloc(n * sizeof *t->ex);
	t->er = malloc(n * sizeof *t->er);
	t->done = calloc(n, 1);
	t->ready = calloc(n, 1);
	return t->ex && t->er && t->done && t->ready && !bem_quad_init(&t->q)
		   ? 0
		   : -1;
}

/* Computes node (i, k) unless done. Returns 0 or a GSL status. */
static inline int bem_table_node(bem_table *t, size_t i, size_t k)
{
	size_t m = k * t->nu + i;
	if (t->done[m])
		return 0;
	double x = t->c * sinh((double)k / t->iv);
	double r = t->c * sinh((double)i / t->iu);
	int st = bem_field_node(t->b, &t->q, x, r, &t->ex[m], &t->er[m]);
	if (!st) {
		t->done[m] = 1;
		t->filled++;
	}
	return st;
}

/* Computes the nodes of the 4x4 stencil starting at node (i0, k0) that are
 * not done yet (off the hot path: once per stencil; unused in a file
 * that includes this header for the panel sum alone). */
static __attribute__((unused, noinline, cold)) int
bem_table_fill(bem_table *t, size_t i0, size_t k0)
{
	clock_t c0 = clock();
	int st = 0;
	for (size_t k = k0; k < k0 + 4 && !st; k++)
		for (size_t i = i0; i < i0 + 4 && !st; i++)
			st = bem_table_node(t, i, k);
	if (!st)
		t->ready[k0 * t->nu + i0] = 1;
	t->seconds += (double)(clock() - c0) / CLOCKS_PER_SEC;
	return st;
}

/* The whole table at once (checks: the same doubles as filled lazily).
 * Returns 0, -1 out of memory, or a GSL status. */
static inline int bem_table_build(bem_table *t, const bem_problem *b, double c,
				  double rmax, double xmax, double step)
{
	int st = bem_table_init(t, b, c, rmax, xmax, step);
	for (size_t k = 0; k + 4 <= t->nv && !st; k++)
		for (size_t i = 0; i + 4 <= t->nu && !st; i++)
			st = bem_table_fill(t, i, k);
	return st;
}

/* Cubic Lagrange weights for nodes 0..3 at s in [0, 3]. */
static inline void bem_lagrange4(double s, double w[4])
{
	double a = s, b = s - 1.0, c = s - 2.0, d = s - 3.0;
	w[0] = -b * c * d / 6.0;
	w[1] = a * c * d / 2.0;
	w[2] = -a * b * d / 2.0;
	w[3] = a * b * c / 6.0;
}

/* Start of the 4-node stencil around mapped coordinate s (clamped to the
 * table, so points outside extrapolate from its edge: the caller keeps
 * them inside) and the offset of s from it. */
static inline size_t bem_stencil(double s, size_t n, double *off)
{
	double i0 = fmin(fmax(floor(s) - 1.0, 0.0), (double)(n - 4));
	*off = s - i0;
	return (size_t)i0;
}

/* The interpolated field at (x, r), cm, computing the stencil's nodes the
 * first time it is used; no branch on the values. Returns 0 or a GSL
 * status. */
static inline int bem_table_eval(bem_table *t, double x, double r, double *ex,
				 double *er)
{
	double ou, ov, wu[4], wv[4];
	size_t i0 = bem_stencil(asinh(r / t->c) * t->iu, t->nu, &ou);
	size_t k0 = bem_stencil(asinh(x / t->c) * t->iv, t->nv, &ov);
	if (__builtin_expect(!t->ready[k0 * t->nu + i0], 0)) {
		int st = bem_table_fill(t, i0, k0);
		if (st)
			return st;
	}
	bem_lagrange4(ou, wu);
	bem_lagrange4(ov, wv);
	double sx = 0.0, sr = 0.0;
	for (size_t k = 0; k < 4; k++) {
		const double *rx = t->ex + (k0 + k) * t->nu + i0;
		const double *rr = t->er + (k0 + k) * t->nu + i0;
		double ax = wu[0] * rx[0] + wu[1] * rx[1] + wu[2] * rx[2] +
			    wu[3] * rx[3];
		double ar = wu[0] * rr[0] + wu[1] * rr[1] + wu[2] * rr[2] +
			    wu[3] * rr[3];
		sx += wv[k] * ax;
		sr += wv[k] * ar;
	}
	*ex = sx;
	*er = sr;
	return 0;
}

#endif
