/* bem_geom.h - generatrices of the conductors bem_field models, as panels
 * of a bem_problem: a needle (a solid rod of outer radius R from its tip
 * at x = 0 back to x = -L, tip flat or hemispherical), a plate (a thin
 * disc at x = -L from the needle out to its radius), a ring (a torus).
 * Lengths cm, potentials statV. Header-only, see bem_solve.h.
 */
#ifndef JS_PLUGINS_BEM_GEOM_H
#define JS_PLUGINS_BEM_GEOM_H

#include "bem_solve.h"

/* The panel size at distance s from the start of a segment of length S:
 * h grows by the factor g per panel away from each end (h_a at the start,
 * h_b at the end) up to hmax. */
static inline double bem_grade(double s, double S, double ha, double hb,
			       double g, double hmax)
{
	return fmin(fmin(ha + (g - 1.0) * s, hb + (g - 1.0) * (S - s)), hmax);
}

/* Straight panels from (x0, r0) to (x1, r1), graded as bem_grade says and
 * stretched to end exactly at (x1, r1). */
static inline int bem_add_segment(bem_problem *b, double x0, double r0,
				  double x1, double r1, double ha, double hb,
				  double g, double hmax, double pot)
{
	double S = hypot(x1 - x0, r1 - r0), s = 0.0;
	size_t n = 0;
	while (s < S * (1.0 - 1e-9)) {
		s += bem_grade(s, S, ha, hb, g, hmax);
		n++;
	}
	double scale = S / s, a = 0.0;
	for (size_t k = 0; k < n; k++) {
		double e = a + bem_grade(a, S, ha, hb, g, hmax);
		double t0 = a * scale / S, t1 = fmin(e * scale / S, 1.0);
		bem_panel p = {0};
		p.x0 = x0 + t0 * (x1 - x0);
		p.r0 = r0 + t0 * (r1 - r0);
		p.x1 = x0 + t1 * (x1 - x0);
		p.r1 = r0 + t1 * (r1 - r0);
		p.pot = pot;
		if (bem_add(b, p))
			return -1;
		a = e;
	}
	return 0;
}

/* n arc panels of equal angle about (xc, rc), radius rho, th0 to th1. */
static inline int bem_add_arc(bem_problem *b, double xc, double rc, double rho,
			      double th0, double th1, size_t n, double pot)
{
	for (size_t k = 0; k < n; k++) {
		bem_panel p = {0};
		p.arc = 1;
		p.xc = xc;
		p.rc = rc;
		p.rho = rho;
		p.th0 = th0 + (th1 - th0) * (double)k / (double)n;
		p.th1 = th0 + (th1 - th0) * (double)(k + 1) / (double)n;
		p.pot = pot;
		if (bem_add(b, p))
			return -1;
	}
	return 0;
}

typedef struct bem_needle {
	double R, L;	   /* outer radius, length, cm */
	int hemi;	   /* 1 hemispherical tip, 0 flat */
	size_t tip_panels; /* panels on the tip (arc or face) */
	double growth;	   /* panel growth factor away from tip and edges */
	double hmax;	   /* largest panel, cm */
	double plate;	   /* radius of the plate at x = -L, 0 for none */
	double pot;	   /* statV */
} bem_needle;

/* Length of one tip panel (the largest, for a flat tip), cm. */
static inline double bem_tip_panel(const bem_needle *nd)
{
	double n = (double)nd->tip_panels;
	return nd->hemi ? 0.5 * M_PI * nd->R / n : nd->R * sin(0.5 * M_PI / n);
}

/* The needle and, if nd->plate > 0, its plate. The flat face has panels
 * at r_k = R sin(pi k / 2n), fine towards its edge, where the density
 * is singular. */
static inline int bem_add_needle(bem_problem *b, const bem_needle *nd)
{
	double R = nd->R, L = nd->L, g = nd->growth, hm = nd->hmax;
	double h0 = bem_tip_panel(nd), xs = nd->hemi ? -R : 0.0, he;
	size_t n = nd->tip_panels;
	if (nd->hemi) {
		if (bem_add_arc(b, -R, 0.0, R, 0.0, 0.5 * M_PI, n, nd->pot))
			return -1;
		he = h0;
	} else {
		for (size_t k = 0; k < n; k++) {
			bem_panel p = {0};
			p.r0 = R * sin(0.5 * M_PI * (double)k / (double)n);
			p.r1 =
			    R * sin(0.5 * M_PI * (double)(k + 1) / (double)n);
			p.pot = nd->pot;
			if (bem_add(b, p))
				return -1;
		}
		he = b->p[b->n - 1].len;
	}
	if (bem_add_segment(b, xs, R, -L, R, he, h0, g, hm, nd->pot))
		return -1;
	if (nd->plate > 0.0)
		return bem_add_segment(b, -L, R, -L, nd->plate, h0, h0, g,
				       fmax(hm, 0.05 * nd->plate), nd->pot);
	return bem_add_segment(b, -L, R, -L, 0.0, h0, h0, g, hm, nd->pot);
}

#endif
