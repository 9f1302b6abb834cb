/* bem_solve.h - an axisymmetric boundary-element solver for conductors at
 * fixed potentials above an optional grounded plane x = h (the collector).
 *
 * The generatrix of each conductor (in the meridian half-plane (x, r), r >=
 * 0, x the symmetry axis) is split into panels, straight segments or
 * circular arcs, each carrying a uniform unknown surface charge density
 * sigma_j (statC cm^-2). A ring of total charge Q at (x', r') makes
 *     phi = (2 Q / pi) K(k) / sqrt(D+),  D+- = (r +- r')^2 + (x - x')^2,
 *     k^2 = 4 r r' / D+,
 * with K the complete elliptic integral of the first kind, evaluated as
 * Carlson's R_F(0, k'^2, 1) (k'^2 = D- / D+ exactly, no cancellation near
 * the panel itself). The grounded plane is the image ring -Q at 2h - x'.
 * Collocation at panel midpoints gives a dense system A sigma = V, solved
 * once by LU (GSL). Lengths in cm, potentials in statV, fields in statV
 * cm^-1 (CGS, Gaussian). Header-only: the plugin bem_field, its tests and
 * its field-map tool include it (every .c under plugins/ is a module).
 */
#ifndef JS_PLUGINS_BEM_SOLVE_H
#define JS_PLUGINS_BEM_SOLVE_H

#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_sf_ellint.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* One panel: a straight segment (arc = 0) from (x0, r0) to (x1, r1), or an
 * arc (arc = 1) of radius rho about (xc, rc) from angle th0 to th1 (the
 * point at angle th is (xc + rho cos th, rc + rho sin th)). Panels are
 * listed along the generatrix so that the outward normal of a segment is
 * (t_r, -t_x), t the unit tangent in (x, r) components; an arc's is
 * radial, away from its centre. */
typedef struct bem_panel {
	int arc;
	double x0, r0, x1, r1;
	double xc, rc, rho, th0, th1;
	double pot;    /* potential of its conductor, statV */
	double len;    /* generatrix length, cm */
	double xm, rm; /* midpoint (collocation point) */
} bem_panel;

typedef struct bem_problem {
	bem_panel *p;
	size_t n, cap;
	int plane;     /* 1: grounded plane x = h (image charges) */
	double h;      /* plane position, cm */
	double *sigma; /* solution, statC cm^-2 */
} bem_problem;

/* Position and |d(x, r)/dt| of panel p at t in [0, 1]. */
static inline void bem_point(const bem_panel *p, double t, double *x, double *r,
			     double *ds)
{
	if (p->arc) {
		double th = p->th0 + t * (p->th1 - p->th0);
		*x = p->xc + p->rho * cos(th);
		*r = p->rc + p->rho * sin(th);
		*ds = p->rho * fabs(p->th1 - p->th0);
	} else {
		*x = p->x0 + t * (p->x1 - p->x0);
		*r = p->r0 + t * (p->r1 - p->r0);
		*ds = p->len;
	}
	*r = fmax(*r, 0.0); /* a pole of an arc may round below the axis */
}

/* Unit outward normal (nx, nr) at t. */
static inline void bem_normal(const bem_panel *p, double t, double *nx,
			      double *nr)
{
	if (p->arc) {
		/* arcs bound the conductor they belong to from outside */
		double th = p->th0 + t * (p->th1 - p->th0);
		*nx = cos(th);
		*nr = sin(th);
	} else {
		*nx = (p->r1 - p->r0) / p->len;
		*nr = -(p->x1 - p->x0) / p->len;
	}
}

static inline int bem_add(bem_problem *b, bem_panel q)
{
	if (b->n == b->cap) {
		size_t cap = b->cap ? 2 * b->cap : 64;
		bem_panel *np = realloc(b->p, cap * sizeof *np);
		if (!np)
			return -1;
		b->p = np;
		b->cap = cap;
	}
	double ds;
	if (q.arc)
		q.len = q.rho * fabs(q.th1 - q.th0);
	else
		q.len = hypot(q.x1 - q.x0, q.r1 - q.r0);
	bem_point(&q, 0.5, &q.xm, &q.rm, &ds);
	b->p[b->n++] = q;
	return 0;
}

static inline void bem_free(bem_problem *b)
{
	free(b->p);
	free(b->sigma);
	b->p = NULL;
	b->sigma = NULL;
	b->n = b->cap = 0;
}

/* ---- the ring kernels -------------------------------------------------- */

/* Potential at (x, r) of a ring of unit charge at (xs, rs). */
static inline double bem_ring_phi(double x, double r, double xs, double rs)
{
	double dx = x - xs, dp = (r + rs) * (r + rs) + dx * dx;
	double dm = (r - rs) * (r - rs) + dx * dx;
	/* k'^2 > 0: a collocation point is never a quadrature node */
	double m1 = fmax(dm / dp, 1e-300);
	return (2.0 / M_PI) * gsl_sf_ellint_RF(0.0, m1, 1.0, GSL_PREC_DOUBLE) /
	       sqrt(dp);
}

/* Field (ex, er) at (x, r) of a ring of unit charge at (xs, rs). Near the
 * axis (r^2 < 1e-8 D-) the bracket of E_r cancels; there the first term of
 * its expansion, -(r/2) dE_x/dx on the axis, is exact to O(r^2 / D-). */
static inline void bem_ring_field(double x, double r, double xs, double rs,
				  double *ex, double *er)
{
	double dx = x - xs, dp = (r + rs) * (r + rs) + dx * dx;
	double dm = fmax((r - rs) * (r - rs) + dx * dx, 1e-300);
	double m1 = dm / dp, k2 = 1.0 - m1;
	double K = gsl_sf_ellint_RF(0.0, m1, 1.0, GSL_PREC_DOUBLE);
	double E =
	    K - (k2 / 3.0) * gsl_sf_ellint_RD(0.0, m1, 1.0, GSL_PREC_DOUBLE);
	double sp = sqrt(dp);
	*ex = (2.0 / M_PI) * dx * E / (dm * sp);
	if (r * r < 1e-8 * dm) {
		double a2 = rs * rs + dx * dx;
		*er =
		    -0.5 * r * (rs * rs - 2.0 * dx * dx) / (a2 * a2 * sqrt(a2));
		return;
	}
	*er = (K - (rs * rs - r * r + dx * dx) * E / dm) / (M_PI * r * sp);
}

/* ---- panel integrals --------------------------------------------------- */

typedef struct bem_quad {
	gsl_integration_workspace *ws;
	gsl_integration_glfixed_table *gl, *gl4, *gl2;
} bem_quad;

static inline int bem_quad_init(bem_quad *q)
{
	q->ws = gsl_integration_workspace_alloc(200);
	q->gl = gsl_integration_glfixed_table_alloc(8);
	q->gl4 = gsl_integration_glfixed_table_alloc(4);
	q->gl2 = gsl_integration_glfixed_table_alloc(2);
	return q->ws && q->gl && q->gl4 && q->gl2 ? 0 : -1;
}

static inline void bem_quad_free(bem_quad *q)
{
	if (q->ws)
		gsl_integration_workspace_free(q->ws);
	if (q->gl)
		gsl_integration_glfixed_table_free(q->gl);
	if (q->gl4)
		gsl_integration_glfixed_table_free(q->gl4);
	if (q->gl2)
		gsl_integration_glfixed_table_free(q->gl2);
}

typedef struct bem_integrand {
	const bem_panel *p;
	double x, r; /* evaluation point */
	int plane;
	double h;
	int what; /* 0 potential, 1 E_x, 2 E_r */
} bem_integrand;

/* The contribution of unit density at parameter t of the panel: 2 pi r' ds
 * times the ring kernel, minus the image ring's. */
static inline double bem_integrand_at(double t, void *arg)
{
	const bem_integrand *I = arg;
	double xs, rs, ds;
	bem_point(I->p, t, &xs, &rs, &ds);
	double w = 2.0 * M_PI * rs * ds, v, ex, er;
	if (I->what == 0) {
		v = bem_ring_phi(I->x, I->r, xs, rs);
		if (I->plane)
			v -= bem_ring_phi(I->x, I->r, 2.0 * I->h - xs, rs);
		return w * v;
	}
	bem_ring_field(I->x, I->r, xs, rs, &ex, &er);
	v = I->what == 1 ? ex : er;
	if (I->plane) {
		bem_ring_field(I->x, I->r, 2.0 * I->h - xs, rs, &ex, &er);
		v -= I->what == 1 ? ex : er;
	}
	return w * v;
}

/* Integral over panel j of the kernel `what` at (x, r): Gauss-Legendre
 * (8 points) when the point is farther than `far` panel lengths from the
 * panel's midpoint, adaptive (GSL QAGS, or QAGP with a break at `tsing`
 * in (0, 1) where the integrand is singular) otherwise. Returns a GSL
 * status. */
static inline int bem_panel_integral(const bem_problem *b, bem_quad *q,
				     size_t j, double x, double r, int what,
				     double far, double tsing, double *out)
{
	const bem_panel *p = &b->p[j];
	bem_integrand I = {p, x, r, b->plane, b->h, what};
	gsl_function F = {bem_integrand_at, &I};
	double d = hypot(x - p->xm, r - p->rm), err;
	if (d > far * p->len) {
		*out = gsl_integration_glfixed(&F, 0.0, 1.0, q->gl);
		return GSL_SUCCESS;
	}
	int st;
	if (tsing > 0.0 && tsing < 1.0) {
		double pts[3] = {0.0, tsing, 1.0};
		st = gsl_integration_qagp(&F, pts, 3, 1e-14, 1e-11, 200, q->ws,
					  out, &err);
	} else {
		st = gsl_integration_qags(&F, 0.0, 1.0, 1e-14, 1e-11, 200,
					  q->ws, out, &err);
	}
	/* roundoff: the result is as good as doubles make it (a wide panel
	 * whose integral reaches 1e-11 only to within a few ulps) */
	return st == GSL_EROUND && isfinite(*out) && err < 1e-8 * fabs(*out)
		   ? GSL_SUCCESS
		   : st;
}

/* Assembles and solves A sigma = pot: b->sigma set. Returns 0, -1 when out
 * of memory, or a GSL status (quadrature or a singular matrix). */
static inline int bem_solve(bem_problem *b)
{
	size_t n = b->n;
	gsl_matrix *A = gsl_matrix_alloc(n, n);
	gsl_vector *rhs = gsl_vector_alloc(n), *sol = gsl_vector_alloc(n);
	gsl_permutation *perm = gsl_permutation_alloc(n);
	bem_quad q = {0};
	int st = (!A || !rhs || !sol || !perm || bem_quad_init(&q)) ? -1 : 0;
	for (size_t i = 0; i < n && !st; i++) {
		gsl_vector_set(rhs, i, b->p[i].pot);
		for (size_t j = 0; j < n && !st; j++) {
			double v;
			st =
			    bem_panel_integral(b, &q, j, b->p[i].xm, b->p[i].rm,
					       0, 1.5, i == j ? 0.5 : -1.0, &v);
			gsl_matrix_set(A, i, j, v);
		}
	}
	int sign;
	if (!st)
		st = gsl_linalg_LU_decomp(A, perm, &sign);
	if (!st)
		st = gsl_linalg_LU_solve(A, perm, rhs, sol);
	if (!st) {
		free(b->sigma);
		b->sigma = malloc(n * sizeof *b->sigma);
		st = b->sigma ? 0 : -1;
		for (size_t i = 0; i < n && !st; i++)
			b->sigma[i] = gsl_vector_get(sol, i);
	}
	bem_quad_free(&q);
	gsl_permutation_free(perm);
	gsl_vector_free(sol);
	gsl_vector_free(rhs);
	gsl_matrix_free(A);
	return st;
}

/* Area 2 pi int r' ds of panel j (cm^2). */
static inline double bem_area(const bem_panel *p)
{
	if (p->arc)
		return 2.0 * M_PI * p->rho *
		       fabs(p->rc * (p->th1 - p->th0) -
			    p->rho * (cos(p->th1) - cos(p->th0)));
	return 2.0 * M_PI * p->len * 0.5 * (p->r0 + p->r1);
}

/* Total charge (statC) of panels [lo, hi). */
static inline double bem_charge(const bem_problem *b, size_t lo, size_t hi)
{
	double Q = 0.0;
	for (size_t j = lo; j < hi; j++)
		Q += b->sigma[j] * bem_area(&b->p[j]);
	return Q;
}

/* Field (ex, er) at (x, r) by the panel sum, adaptive on panels within
 * four panel lengths. The point must not lie on a panel (bem_on_panel). */
static inline int bem_field_at(const bem_problem *b, bem_quad *q, double x,
			       double r, double *ex, double *er)
{
	double sx = 0.0, sr = 0.0, v;
	int st = 0;
	for (size_t j = 0; j < b->n && !st; j++) {
		st = bem_panel_integral(b, q, j, x, r, 1, 4.0, -1.0, &v);
		sx += b->sigma[j] * v;
		if (!st)
			st =
			    bem_panel_integral(b, q, j, x, r, 2, 4.0, -1.0, &v);
		sr += b->sigma[j] * v;
	}
	*ex = sx;
	*er = sr;
	return st;
}

/* Potential at (x, r) by the panel sum. */
static inline int bem_potential_at(const bem_problem *b, bem_quad *q, double x,
				   double r, double *phi)
{
	double s = 0.0, v;
	int st = 0;
	for (size_t j = 0; j < b->n && !st; j++) {
		st = bem_panel_integral(b, q, j, x, r, 0, 1.5, -1.0, &v);
		s += b->sigma[j] * v;
	}
	*phi = s;
	return st;
}

/* The panel that (x, r) lies on (within tol cm), or b->n. */
static inline size_t bem_on_panel(const bem_problem *b, double x, double r,
				  double tol)
{
	for (size_t j = 0; j < b->n; j++) {
		const bem_panel *p = &b->p[j];
		double d;
		if (p->arc) {
			double th = atan2(r - p->rc, x - p->xc);
			double lo = fmin(p->th0, p->th1),
			       hi = fmax(p->th0, p->th1);
			if (th < lo || th > hi)
				continue;
			d = fabs(hypot(x - p->xc, r - p->rc) - p->rho);
		} else {
			double tx = (p->x1 - p->x0) / p->len;
			double tr = (p->r1 - p->r0) / p->len;
			double s = (x - p->x0) * tx + (r - p->r0) * tr;
			if (s < 0.0 || s > p->len)
				continue;
			d = fabs((x - p->x0) * tr - (r - p->r0) * tx);
		}
		if (d <= tol)
			return j;
	}
	return b->n;
}

#endif
