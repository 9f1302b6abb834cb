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

#include <limits.h>
#include <stdint.h>
#include <string.h>
#include <time.h>

#include "bem_solve.h"

typedef struct bem_table {
	size_t nu, nv;	   /* nodes in r and x (>= 4 each) */
	double c, ic;	   /* mapping length, cm, and 1/c */
	double iu, iv;	   /* 1/du, 1/dv */
	double rmax, xmax; /* table extent, cm */
	double *f;	   /* f[2 m], f[2 m + 1]: E_x, E_r at node m = k nu + i,
			    * node r_i, x_k (a stencil's row: 64 bytes in a row) */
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
	free(t->f);
	free(t->done);
	free(t->ready);
	bem_quad_free(&t->q);
	t->f = NULL;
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
 * it. Returns 0 or -1 out of memory or for 2^31 nodes or more (then
 * bem_table_free). */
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
	t->ic = 1.0 / c;
	t->iu = (double)(t->nu - 1) / U;
	t->iv = (double)(t->nv - 1) / V;
	t->rmax = rmax;
	t->xmax = xmax;
	t->b = b;
	size_t n = t->nu * t->nv;
	if (n > INT_MAX)
		return -1;
	t->f = malloc(2 * n * sizeof *t->f);
	t->done = calloc(n, 1);
	t->ready = calloc(n, 1);
	return t->f && t->done && t->ready && !bem_quad_init(&t->q) ? 0 : -1;
}

/* Computes node (i, k) unless done. Returns 0 or a GSL status. */
static inline int bem_table_node(bem_table *t, size_t i, size_t k)
{
	size_t m = k * t->nu + i;
	if (t->done[m])
		return 0;
	double x = t->c * sinh((double)k / t->iv);
	double r = t->c * sinh((double)i / t->iu);
	int st =
	    bem_field_node(t->b, &t->q, x, r, &t->f[2 * m], &t->f[2 * m + 1]);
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

/* asinh(s) for s >= 0 with no library call and no branch, so that a
 * loop of it vectorises: log(w), w = s + sqrt(s^2 + 1) >= 1, from w's
 * exponent k and mantissa m in [sqrt(1/2), sqrt(2)) (the bits of w moved
 * by those of sqrt(1/2), as musl's log does) as k ln 2 + 2 atanh(z),
 * z = (m - 1) / (m + 1), |z| < 0.172, by its series to z^15 (the next
 * term below 3.5e-14 of the sum) in Estrin's scheme. Within 1.2e-14
 * max(1, asinh s) of libm's asinh (measured over 2e7 points, s from 1e-8
 * to 1e5; test_bem checks it): it moves the mapped coordinate by ~2e-13
 * of a cell, far below the interpolation's error. */
static inline double bem_asinh(double s)
{
	double w = s + sqrt(s * s + 1.0);
	uint64_t iw, im, ik;
	memcpy(&iw, &w, sizeof iw);
	uint64_t ix = iw - 0x3fe6a09e667f3bcdULL; /* w / sqrt(1/2) */
	ik = (ix >> 52) | 0x4330000000000000ULL;  /* 2^52 + k */
	im = (ix & 0x000fffffffffffffULL) + 0x3fe6a09e667f3bcdULL;
	double m, kd;
	memcpy(&m, &im, sizeof m);
	memcpy(&kd, &ik, sizeof kd);
	kd -= 4503599627370496.0;
	double z = (m - 1.0) / (m + 1.0), z2 = z * z, z4 = z2 * z2;
	double z8 = z4 * z4;
	double p01 = 1.0 + z2 * (1.0 / 3.0), p23 = 1.0 / 5.0 + z2 * (1.0 / 7.0);
	double p45 = 1.0 / 9.0 + z2 * (1.0 / 11.0),
	       p67 = 1.0 / 13.0 + z2 * (1.0 / 15.0);
	double p = (p01 + z4 * p23) + z8 * (p45 + z4 * p67);
	return kd * 0.6931471805599453094 + 2.0 * z * p;
}

/* Start of the 4-node stencil around mapped coordinate s >= 0 (clamped
 * to the table, so points outside extrapolate from its edge: the caller
 * keeps them inside), as a double, and the offset of s from it. */
static inline double bem_stencil(double s, double last, double *off)
{
	int i = (int)s - 1, l = (int)last; /* floor, 0 <= s < 2^31 */
	i = i > 0 ? i : 0;
	i = i < l ? i : l;
	double i0 = (double)i;
	*off = s - i0;
	return i0;
}

enum { BEM_BLOCK = 64 };

/* A node's (E_x, E_r) as one vector of two doubles (GCC and Clang vector
 * extension), loaded unaligned; the interpolation then does both
 * components in each operation. */
typedef double bem_v2d __attribute__((vector_size(2 * sizeof(double))));

static inline bem_v2d bem_v2d_at(const double *p)
{
	bem_v2d v;
	memcpy(&v, p, sizeof v);
	return v;
}

/* Cubic Lagrange weights w[0..3] for nodes 0..3 at s in [0, 3], for the
 * two offsets in s at once (r and x). */
static inline void bem_lagrange4v(bem_v2d s, bem_v2d w[4])
{
	bem_v2d a = s, b = s - 1.0, c = s - 2.0, d = s - 3.0;
	w[0] = -b * c * d * (1.0 / 6.0);
	w[1] = a * c * d * 0.5;
	w[2] = -a * b * d * 0.5;
	w[3] = a * b * c * (1.0 / 6.0);
}

/* The interpolated field at the n points (x[j], r[j]), cm, x >= 0 and
 * r >= 0, into ex[j], er[j] (statV cm^-1), computing a stencil's nodes
 * the first time it is used. Three loops over a block of points: the
 * mapped coordinates and stencils (no branch: it vectorises), the check
 * that each stencil is computed (one byte), the interpolation. The table
 * has fewer than 2^31 nodes (the stencil index is an int). Returns 0 or a
 * GSL status. */
static inline int bem_table_eval_n(bem_table *t, size_t n, const double *x,
				   const double *r, double *ex, double *er)
{
	double ou[BEM_BLOCK], ov[BEM_BLOCK];
	int m0[BEM_BLOCK];
	const double lu = (double)(t->nu - 4), lv = (double)(t->nv - 4),
		     nu = (double)t->nu;
	for (size_t b0 = 0; b0 < n; b0 += BEM_BLOCK) {
		size_t nb = n - b0 < BEM_BLOCK ? n - b0 : BEM_BLOCK;
		const double *xb = x + b0, *rb = r + b0;
		for (size_t j = 0; j < nb; j++) {
			double i0 = bem_stencil(
			    bem_asinh(rb[j] * t->ic) * t->iu, lu, &ou[j]);
			double k0 = bem_stencil(
			    bem_asinh(xb[j] * t->ic) * t->iv, lv, &ov[j]);
			m0[j] = (int)(k0 * nu + i0);
		}
		for (size_t j = 0; j < nb; j++) {
			size_t m = (size_t)m0[j];
			if (__builtin_expect(!t->ready[m], 0)) {
				int st =
				    bem_table_fill(t, m % t->nu, m / t->nu);
				if (st)
					return st;
			}
		}
		for (size_t j = 0; j < nb; j++) {
			bem_v2d w[4]; /* w[i] = (wu[i], wv[i]) */
			bem_lagrange4v((bem_v2d){ou[j], ov[j]}, w);
			const double *row = t->f + 2 * (size_t)m0[j];
			bem_v2d s = {0.0, 0.0};
			for (size_t k = 0; k < 4; k++, row += 2 * t->nu) {
				bem_v2d a = bem_v2d_at(row) * w[0][0] +
					    bem_v2d_at(row + 2) * w[1][0] +
					    bem_v2d_at(row + 4) * w[2][0] +
					    bem_v2d_at(row + 6) * w[3][0];
				s += a * w[k][1];
			}
			ex[b0 + j] = s[0];
			er[b0 + j] = s[1];
		}
	}
	return 0;
}

/* The interpolated field at one point (x, r), cm: bem_table_eval_n's
 * doubles. Returns 0 or a GSL status. */
static inline int bem_table_eval(bem_table *t, double x, double r, double *ex,
				 double *er)
{
	return bem_table_eval_n(t, 1, &x, &r, ex, er);
}

#endif
