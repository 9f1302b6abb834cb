/* tests/test_bem.c - the boundary-element solver of bem_field
 * (plugins/forces/bem_solve.h, bem_table.h, bem_geom.h) against exact
 * electrostatics:
 *  (1) a sphere of radius R at potential V, centre at s above a grounded
 *      plane: its charge from the exact image series C = R sinh(a) sum
 *      1/sinh(n a), cosh(a) = s/R, and the field on the axis between
 *      sphere and plane from the image charges themselves;
 *  (2) an isolated sphere: E = V R / d^2 outside;
 *  (3) the order at which the error of (1) falls with the panels;
 *  (4) a needle with a hemispherical tip against the hyperboloid estimate
 *      E_tip = 2 V / (R ln(4 d / R));
 *  (5) a needle on a wide plate: the field on the collector far from the
 *      axis tends to the parallel-plate V / (h + L);
 *  (6) the plugin bem_field: its (r, x) table against its panel sum, and
 *      its scaling against static_field far from the needle;
 *  (7) the plugin coulomb_images: with the images, the field of a charged
 *      jet on the grounded plane is normal to it and its potential 0;
 *  (8) the lazily filled table gives the same doubles as the one built at
 *      once, whatever the order of the points, and computes only the
 *      nodes their stencils need.
 * Lengths cm, potentials statV, fields statV cm^-1.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jetspin/testkit.h>

#include "../plugins/forces/bem_geom.h"
#include "../plugins/forces/bem_table.h"
#include "check.h"
#include "tk_check.h"

/* Sphere of radius R about x = 0 at potential V, n arc panels from pole
 * to pole; a grounded plane at x = s if plane. */
static int sphere(bem_problem *b, double R, double s, int plane, size_t n)
{
	*b = (bem_problem){0};
	b->plane = plane;
	b->h = s;
	if (bem_add_arc(b, 0.0, 0.0, R, 0.0, M_PI, n, 1.0))
		return -1;
	return bem_solve(b);
}

/* The image charges of the sphere (centre 0, radius R, potential 1) and
 * the plane at s: q_k at z_k inside the sphere, -q_k at 2 s - z_k. */
#define NIMG 200
static void images(double R, double s, double *q, double *z)
{
	q[0] = R;
	z[0] = 0.0;
	for (int k = 0; k + 1 < NIMG; k++) {
		q[k + 1] = q[k] * R / (2.0 * s - z[k]);
		z[k + 1] = R * R / (2.0 * s - z[k]);
	}
}

static double exact_charge(double R, double s)
{
	double a = acosh(s / R), C = 0.0;
	for (int n = 1; n < 400; n++)
		C += 1.0 / sinh(n * a);
	return R * sinh(a) * C;
}

static double axis_field(const double *q, const double *z, double s, double x)
{
	double E = 0.0;
	for (int j = 0; j < NIMG; j++)
		E += q[j] * (1.0 / ((x - z[j]) * (x - z[j])) +
			     1.0 / ((2 * s - z[j] - x) * (2 * s - z[j] - x)));
	return E;
}

/* Relative errors of the charge and of the axis field half way between
 * sphere and plane, n panels. */
static void sphere_errors(double R, double s, size_t n, double *eq, double *ef)
{
	bem_problem b;
	double q[NIMG], z[NIMG], ex, er, x = 0.5 * (R + s);
	images(R, s, q, z);
	*eq = *ef = INFINITY;
	if (sphere(&b, R, s, 1, n) == 0) {
		bem_quad qd;
		bem_quad_init(&qd);
		*eq = fabs(bem_charge(&b, 0, b.n) / exact_charge(R, s) - 1.0);
		if (bem_field_at(&b, &qd, x, 0.0, &ex, &er) == 0)
			*ef = fabs(ex / axis_field(q, z, s, x) - 1.0);
		bem_quad_free(&qd);
	}
	bem_free(&b);
}

static double fit_slope(const double *X, const double *Y, int n)
{
	double lx = 0, ly = 0, lxx = 0, lxy = 0;
	for (int k = 0; k < n; k++) {
		lx += log(X[k]);
		ly += log(Y[k]);
		lxx += log(X[k]) * log(X[k]);
		lxy += log(X[k]) * log(Y[k]);
	}
	return (n * lxy - lx * ly) / (n * lxx - lx * lx);
}

static void test_sphere_plane(void)
{
	const double R = 1.0, s = 2.0;
	double q[NIMG], z[NIMG], Qi = 0.0;
	images(R, s, q, z);
	for (int k = 0; k < NIMG; k++)
		Qi += q[k];
	double Qx = exact_charge(R, s);
	/* the two exact forms agree to rounding: 2e-16 */
	CHECK(fabs(Qi / Qx - 1.0) < 1e-13, "image sum %.15g vs series %.15g",
	      Qi, Qx);
	bem_problem b;
	CHECK(sphere(&b, R, s, 1, 96) == 0, "sphere solve");
	double Q = bem_charge(&b, 0, b.n);
	/* measured: 1.8e-8 at 96 panels */
	CHECK(fabs(Q / Qx - 1.0) < 1e-7, "sphere charge %.10g vs %.10g (%.2e)",
	      Q, Qx, Q / Qx - 1.0);
	printf("sphere above plane, 96 panels: charge error %.2e\n",
	       Q / Qx - 1.0);
	bem_quad qd;
	bem_quad_init(&qd);
	double worst = 0.0;
	for (int k = 1; k < 10; k++) {
		double x = R + (s - R) * k / 10.0, ex, er;
		double E = axis_field(q, z, s, x);
		bem_field_at(&b, &qd, x, 0.0, &ex, &er);
		worst = fmax(worst, fabs(ex / E - 1.0));
		CHECK(fabs(er) < 1e-12, "E_r on the axis %g", er);
	}
	/* measured: 5.5e-7 at 96 panels */
	CHECK(worst < 5e-6, "axis field between sphere and plane: %.2e", worst);
	printf("sphere above plane, 96 panels: axis field error %.2e\n", worst);
	bem_quad_free(&qd);
	bem_free(&b);
}

static void test_isolated_sphere(void)
{
	const double R = 0.7;
	bem_problem b;
	CHECK(sphere(&b, R, 0.0, 0, 32) == 0, "isolated sphere solve");
	bem_quad qd;
	bem_quad_init(&qd);
	double worst = 0.0;
	for (int k = 0; k < 12; k++) {
		double d = R * (1.05 + 0.4 * k), th = 0.27 * k;
		double x = d * cos(th), r = d * sin(th), ex, er;
		bem_field_at(&b, &qd, x, r, &ex, &er);
		double E = R / (d * d);
		double e = hypot(ex - E * cos(th), er - E * sin(th)) / E;
		worst = fmax(worst, e);
	}
	/* measured: 1.7e-15 at 32 panels (uniform density is exact on
	 * exact arcs; what is left is quadrature) */
	CHECK(worst < 2e-14, "isolated sphere field: %.2e", worst);
	printf("isolated sphere, 32 panels: field error %.2e\n", worst);
	bem_quad_free(&qd);
	bem_free(&b);
}

static void test_convergence(void)
{
	double ns[] = {8, 16, 32, 64}, eq[4], ef[4];
	for (int k = 0; k < 4; k++) {
		sphere_errors(1.0, 1.5, (size_t)ns[k], &eq[k], &ef[k]);
		printf("sphere above plane (s = 1.5 R): %3.0f panels, charge "
		       "error %.3e, axis field error %.3e\n",
		       ns[k], eq[k], ef[k]);
	}
	double sq = fit_slope(ns, eq, 4), sf = fit_slope(ns, ef, 4);
	printf("convergence slopes: charge %.3f, axis field %.3f\n", sq, sf);
	/* piecewise-constant densities collocated at the midpoints of exact
	 * arcs: the density is second order, its moments (the charge, the
	 * field away from the surface) third; measured -3.09 and -2.80 */
	CHECK(sq < -2.8 && sq > -3.4, "charge slope %.3f", sq);
	CHECK(sf < -2.5 && sf > -3.4, "field slope %.3f", sf);
}

/* A needle of radius 0.035 cm (configs/needle-plate.ini's), length L (cm,
 * the hemispherical cap included), tip 16 cm from the collector, V = 1
 * statV, on a plate of radius `plate` (0: none). */
static int needle_len(bem_problem *b, double L, double plate, int hemi,
		      size_t tip)
{
	bem_needle nd = {0.035, L, hemi, tip, 1.15, 0.5, plate, 1.0};
	*b = (bem_problem){0};
	b->plane = 1;
	b->h = 16.0;
	if (bem_add_needle(b, &nd))
		return -1;
	return bem_solve(b);
}

/* The needle of configs/needle-plate.ini: L = 3 cm. */
static int needle(bem_problem *b, double plate, int hemi, size_t tip)
{
	return needle_len(b, 3.0, plate, hemi, tip);
}

/* A hyperboloid of revolution, tip radius rho at x = 0, facing its
 * mirror plane x = d (the grounded collector), truncated at r = rt and
 * closed by a disc: the geometry of the estimate E = 2V/(rho ln(4d/rho)). */
static int hyperboloid(bem_problem *B, double rho, double d, double rt)
{
	double a = d, b = sqrt(rho * d), u = 0.0, du = rho / (16.0 * b);
	double umax = asinh(rt / b), xp = 0.0, rp = 0.0;
	*B = (bem_problem){0};
	B->plane = 1;
	B->h = d;
	while (u < umax) {
		double un = fmin(u + du, umax);
		bem_panel p = {0};
		p.x0 = xp;
		p.r0 = rp;
		p.x1 = xp = d - a * cosh(un);
		p.r1 = rp = b * sinh(un);
		p.pot = 1.0;
		if (bem_add(B, p))
			return -1;
		u = un;
		du = fmin(du * 1.1, 0.05);
	}
	if (bem_add_segment(B, xp, rp, xp, 0.0, rho, rho, 1.15,
			    fmax(0.05 * rp, 0.5), 1.0))
		return -1;
	return bem_solve(B);
}

static void test_needle_tip(void)
{
	const double R = 0.035, d = 16.0;
	double est = 2.0 / (R * log(4.0 * d / R));
	bem_problem b;
	CHECK(hyperboloid(&b, R, d, 160.0) == 0, "hyperboloid solve");
	double E = 4.0 * M_PI * b.sigma[0];
	printf("hyperboloid tip: %zu panels, tip field %.5g statV/cm, "
	       "estimate %.5g (ratio %.4f)\n",
	       b.n, E, est, E / est);
	/* measured: ratio 1.0065 (the estimate drops terms O(rho/d)) */
	CHECK(fabs(E / est - 1.0) < 0.02, "hyperboloid tip %g vs %g", E, est);
	bem_free(&b);
	/* the needles of configs/needle-plate.ini (on its plate) and alone:
	 * converged in the tip panels (24 against 48) */
	double Ecfg[2];
	for (int plate = 0; plate < 2; plate++) {
		double Et[2];
		for (int k = 0; k < 2; k++) {
			CHECK(needle(&b, plate ? 114.0 : 0.0, 1, 24 << k) == 0,
			      "needle solve");
			Et[k] = 4.0 * M_PI * b.sigma[0];
			bem_free(&b);
		}
		Ecfg[plate] = Et[0];
		printf("needle%s: tip field %.5g statV/cm (%.2e from 48 tip "
		       "panels), estimate %.5g, ratio %.4f\n",
		       plate ? " on a plate" : " alone", Et[0],
		       Et[0] / Et[1] - 1.0, est, Et[0] / est);
		/* measured: 4.7e-5 */
		CHECK(fabs(Et[0] / Et[1] - 1.0) < 4e-4, "tip field %g vs %g",
		      Et[0], Et[1]);
	}
	/* A needle on a plate is the "hemisphere on a post" of field
	 * emission: tip field beta V / (h + L), beta a function of L/R alone
	 * while the counter-electrode is far. Independent numerics (CPO2D,
	 * electronoptics.com example xmpl2d30, posts of l/a = 31 .. 3001,
	 * anode 9 post heights away) fit beta = 1.0782 (L/R + 4.7)^0.9152 to
	 * 0.3 %; Edgcombe and Valdre (Solid-State Electron. 45 (2001) 857)
	 * 1.2 (L/R + 2.15)^0.9. Plates of radius 6 (h + L). And the
	 * hyperboloid estimate: the post's field grows almost as L/R while
	 * the plate's V/(h + L) falls slowly, so the ratio to the estimate
	 * rises through 1 near L = 10 cm = 0.6 h: within 20 % for L from 7
	 * to 15 cm, where beta(L/R) / (h + L) = 2 / (R ln(4h/R)); a shorter
	 * needle is shielded by its plate (0.46 at L = 3 cm), a longer one
	 * or one without a plate is a thin rod whose charge crowds at its
	 * end (2.46 at 3 cm alone, 2.09 for a rod 1000 cm long, bench/bem/
	 * results.txt): a capped cylinder is a hyperboloid in no limit. */
	const double Ls[] = {1.0, 3.0, 8.0, 10.0, 14.0};
	for (size_t k = 0; k < sizeof Ls / sizeof *Ls; k++) {
		double L = Ls[k], a = L / R;
		CHECK(needle_len(&b, L, 6.0 * (16.0 + L), 1, 24) == 0,
		      "needle solve L = %g", L);
		double Et = 4.0 * M_PI * b.sigma[0];
		double beta = Et * (16.0 + L),
		       cpo = 1.0782 * pow(a + 4.7, 0.9152);
		double ev = 1.2 * pow(a + 2.15, 0.9);
		printf("needle on a plate, L = %4.1f cm: beta %.2f, CPO2D fit "
		       "%.2f (%.4f), Edgcombe-Valdre %.2f (%.4f), tip field "
		       "%.4g = %.4f x estimate\n",
		       L, beta, cpo, beta / cpo, ev, beta / ev, Et, Et / est);
		/* measured: 0.9974, 1.0042, 0.9997, 0.9997, 1.0011 */
		CHECK(fabs(beta / cpo - 1.0) < 0.01, "L = %g: beta %g vs %g", L,
		      beta, cpo);
		if (L == 3.0) /* the same needle as above, plate 114 cm */
			CHECK(fabs(Et / Ecfg[1] - 1.0) < 1e-9,
			      "L = 3: %g vs %g", Et, Ecfg[1]);
		/* measured: 0.8673, 0.9784, 1.1504 for L = 8, 10, 14 (0.8033
		 * at 7, 1.2184 at 16) */
		if (L >= 8.0)
			CHECK(fabs(Et / est - 1.0) < 0.2,
			      "L = %g: %g = %g x the estimate", L, Et,
			      Et / est);
		bem_free(&b);
	}
}

/* Far from the axis a needle on a plate of radius 6 (d + L) is a
 * parallel-plate capacitor: E_x -> V / (d + L) on the collector. */
static void test_far_field(void)
{
	bem_problem b;
	CHECK(needle(&b, 114.0, 1, 24) == 0, "needle on a plate");
	bem_quad q;
	bem_quad_init(&q);
	double worst = 0.0;
	for (int k = 0; k < 3; k++) {
		double r = 19.0 * (1.0 + k), ex, er;
		bem_field_at(&b, &q, 16.0, r, &ex, &er);
		printf("collector at r = %4.0f cm: E_x (h + L) / V = %.7f, "
		       "E_r / E_x = %.1e\n",
		       r, ex * 19.0, er / ex);
		if (k > 0) /* the needle's own field still shows at 19 cm */
			worst = fmax(
			    worst, fmax(fabs(ex * 19.0 - 1.0), fabs(er / ex)));
	}
	/* measured: 4.4e-5 at 38 and 57 cm (the plate's edge is at 114) */
	CHECK(worst < 3e-4, "far field off V/(h+L) by %.2e", worst);
	bem_quad_free(&q);
	bem_free(&b);
}

/* ---- the plugins, through the test kit ---------------------------------- */

static const char *bindir;

static js_tk *kit(const char *names[])
{
	return tk_kit(bindir, "[run]\nmodel = 3d\n" JS_TK_DEMO_JET, names);
}

/* n beads spread over the gap: x from 0 to 15.9 cm, r up to 9 cm. */
static void spread_chain(js_tk *tk, size_t n)
{
	const js_units *u = js_tk_units(tk);
	js_tk_chain(tk, n);
	js_jet *j = js_tk_jet(tk);
	js_state_view v = js_jet_view(j);
	for (size_t i = 0; i < n; i++) {
		double f = (double)(n - 1 - i) / (double)(n - 1);
		double r = 9.0 * f * f * fabs(sin(7.3 * (double)i)),
		       t = 2.1 * i;
		v.x[i] = 15.9 * f / u->L0;
		v.y[i] = r * cos(t) / u->L0;
		v.z[i] = r * sin(t) / u->L0;
	}
	js_tk_chain_changed(tk);
}

static void test_field_plugin(void)
{
	const char *names[] = {"bem_field", "static_field", NULL};
	js_tk *tk = kit(names);
	if (!tk)
		return;
	const char *geo = "plugin = bem_field\npotential = 30\n"
			  "plate_radius = 114\n";
	char pan[256];
	snprintf(pan, sizeof pan, "%smethod = panels\n", geo);
	js_ctx *t = tk_instance(tk, "field", geo);
	js_ctx *p = tk_instance(tk, "force.check", pan);
	js_ctx *s = tk_instance(tk, "force.uniform",
				"plugin = static_field\npotential = 30\n");
	if (!t || !p || !s) {
		js_tk_free(tk);
		return;
	}
	size_t n = 150;
	spread_chain(tk, n);
	js_jet *jj = js_tk_jet(tk);
	jj->state[n] = 40.0 / js_tk_units(tk)->L0; /* bead 0 at y = 40 cm */
	size_t m = js_tk_size(tk);
	double *ft = calloc(m, sizeof *ft), *fp = calloc(m, sizeof *fp);
	double *fs = calloc(m, sizeof *fs);
	CHECK(js_tk_accel(tk, t, 0, n - 1, ft) == JS_OK, "table accel");
	CHECK(js_tk_accel(tk, p, 0, n - 1, fp) == JS_OK, "panel accel");
	CHECK(js_tk_accel(tk, s, 0, n - 1, fs) == JS_OK, "uniform accel");
	double worst = 0.0;
	for (size_t i = 0; i < n - 1; i++) {
		double *a = ft + 3 * n + i, *b = fp + 3 * n + i;
		double dn =
		    hypot(hypot(a[0] - b[0], a[n] - b[n]), a[2 * n] - b[2 * n]);
		double bn = hypot(hypot(b[0], b[n]), b[2 * n]);
		worst = fmax(worst, dn / bn);
	}
	printf("bem_field: table against panel sum at %zu beads: %.2e\n", n - 1,
	       worst);
	/* measured: 2.2e-7 at the default table_step 0.05 */
	CHECK(worst < 2e-6, "table off the panel sum by %.2e", worst);
	/* bead 0 is at 15.9 cm, 40 cm off the axis: the plate field V/19 cm,
	 * static_field's is V/16 cm */
	double ratio = ft[3 * n] / fs[3 * n];
	printf("bem_field / static_field at x = 15.9 cm, r = %.1f cm: %.5f "
	       "(16/19 = %.5f)\n",
	       hypot(js_tk_jet(tk)->state[n], js_tk_jet(tk)->state[2 * n]) *
		   js_tk_units(tk)->L0,
	       ratio, 16.0 / 19.0);
	/* measured: 1e-5 */
	CHECK(fabs(ratio / (16.0 / 19.0) - 1.0) < 1e-4, "ratio %.6f", ratio);
	free(ft);
	free(fp);
	free(fs);
	js_tk_free(tk);
}

/* Bad geometry: exit-2 errors with what to change. */
static void test_bad_geometry(void)
{
	const char *names[] = {"bem_field", NULL};
	const char *bad[][2] = {
	    {"tip_panels = 4", "use tip_panels >= 7"},
	    {"needle_length = 0.03", "must exceed needle_radius"},
	    {"plate_radius = 0.01", "must exceed needle_radius"},
	    {"ring_position = 1\nring_radius = 0.5\nring_thickness = "
	     "0.1\nring_potential = 10\nmethod = panels",
	     NULL},
	    {"ring_position = -1\nring_radius = 0.07\nring_thickness = "
	     "0.05\nring_potential = 10",
	     "overlaps the needle"},
	    {"ring_position = 15.95\nring_radius = 1\nring_thickness = "
	     "0.1\nring_potential = 0",
	     "reaches the collector"},
	    {"ring_position = 1\nring_radius = 0.5", "a ring needs"},
	};
	for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
		js_tk *tk = kit(names);
		if (!tk)
			return;
		char pars[512];
		snprintf(pars, sizeof pars,
			 "plugin = bem_field\npotential = 30\n%s\n", bad[k][0]);
		js_ctx *c = NULL;
		int rc = js_tk_plugin(tk, "field", pars, &c);
		if (!bad[k][1]) /* a ring that fits */
			CHECK(rc == JS_OK, "good ring refused: %s",
			      js_tk_error(tk));
		else
			CHECK(rc == JS_ERR_CONFIG &&
				  strstr(js_tk_error(tk), bad[k][1]),
			      "case %zu: rc %d, '%s'", k, rc, js_tk_error(tk));
		js_tk_free(tk);
	}
}

static void test_images(void)
{
	const char *names[] = {"coulomb_images", NULL};
	js_tk *tk = kit(names);
	js_ctx *c =
	    tk ? tk_instance(tk, "force.images", "plugin = coulomb_images")
	       : NULL;
	if (!c) {
		js_tk_free(tk);
		return;
	}
	/* 4 probes frozen on the plane (beads 0-3, qc = 0), then a wavy jet
	 * of 60 charged beads from 0.5 cm above the plane up to the nozzle */
	size_t np = 4, n = 64;
	const js_units *u = js_tk_units(tk);
	double H = u->H;
	js_tk_chain(tk, n);
	js_jet *j = js_tk_jet(tk);
	js_state_view v = js_jet_view(j);
	for (size_t i = 0; i < n; i++) {
		double f =
		    i < np ? 0.0 : (double)(i - np) / (double)(n - np - 1);
		v.x[i] = i < np ? H : (15.5 * (1.0 - f)) / u->L0;
		v.y[i] = (i < np ? 3.0 * i - 4.0 : 2.0 * sin(9.0 * f)) / u->L0;
		v.z[i] = (i < np ? 1.0 - 2.0 * i : cos(5.0 * f) - 1.0) / u->L0;
		j->frozen[i] = i < np;
	}
	js_tk_chain_changed(tk);
	const js_eval *ev;
	CHECK(js_tk_eval(tk, &ev) == JS_OK, "eval");
	size_t m = js_tk_size(tk);
	double *f = calloc(m, sizeof *f);
	CHECK(js_tk_accel(tk, c, 0, n, f) == JS_OK, "images accel");
	js_tk_eval(tk, &ev);
	double Q = (u->q0 * u->q0) * (u->mu * u->mu) /
		   ((u->L0 * u->L0 * u->L0) * u->m0 * (u->G * u->G));
	double worst_t = 0.0, worst_p = 0.0, worst_a = 0.0;
	for (size_t i = 0; i < n; i++) {
		double a = ev->q[i] / ev->m[i], E[3] = {0, 0, 0}, I[3] = {0};
		double phi = 0.0, scale = 0.0;
		for (size_t k = 0; k < n; k++) {
			double d[3] = {v.x[i] - v.x[k], v.y[i] - v.y[k],
				       v.z[i] - v.z[k]};
			double e[3] = {v.x[i] - (2 * H - v.x[k]), d[1], d[2]};
			double R =
			    sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
			double Ri =
			    sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
			double q = ev->qc[k];
			if (q == 0.0) /* the probes */
				continue;
			for (int c3 = 0; c3 < 3; c3++) {
				E[c3] += k == i ? 0.0 : q * d[c3] / (R * R * R);
				I[c3] -= q * e[c3] / (Ri * Ri * Ri);
			}
			phi += k == i ? 0.0 : q / R - q / Ri;
			scale += k == i ? 0.0 : fabs(q) / R;
		}
		double got[3] = {f[3 * n + i], f[4 * n + i], f[5 * n + i]};
		double In = sqrt(I[0] * I[0] + I[1] * I[1] + I[2] * I[2]);
		for (int c3 = 0; c3 < 3; c3++)
			worst_a =
			    fmax(worst_a, fabs(got[c3] / (Q * a) - I[c3]) / In);
		if (i >= np)
			continue;
		/* on the plane: jet + images (as the plugin applies them) */
		double Et =
		    hypot(E[1] + got[1] / (Q * a), E[2] + got[2] / (Q * a));
		worst_t = fmax(worst_t, Et / fabs(E[0] + got[0] / (Q * a)));
		worst_p = fmax(worst_p, fabs(phi) / scale);
	}
	printf("coulomb_images: accel against the image sum %.2e; on the "
	       "plane tangential/normal field %.2e, potential %.2e\n",
	       worst_a, worst_t, worst_p);
	/* measured: 1.6e-16, 2.4e-16, 0 */
	CHECK(worst_a < 1e-13, "image accel off by %.2e", worst_a);
	CHECK(worst_t < 1e-12, "field on the plane not normal: %.2e", worst_t);
	CHECK(worst_p < 1e-12, "potential on the plane %.2e", worst_p);
	free(f);
	js_tk_free(tk);
}

/* The table at its default step (0.05) against the panel sum at 300
 * points most near the tip (x in [0, 2] cm, r in [0, 1] cm), all looked up
 * in one call of bem_table_eval_n (five blocks): the worst relative error
 * of |E|; each point also the same bits by bem_table_eval. And
 * bem_asinh, the look-up's mapping, against libm's asinh. */
static void test_table_accuracy(void)
{
	double wa = 0.0;
	for (int i = 0; i <= 2000; i++) {
		double s = pow(10.0, -8.0 + 13.0 * i / 2000.0);
		wa = fmax(wa,
			  fabs(bem_asinh(s) - asinh(s)) / fmax(1.0, asinh(s)));
		wa = fmax(wa, fabs(bem_asinh(1e-3 * i) - asinh(1e-3 * i)));
	}
	printf("bem_asinh against asinh: %.2e of max(1, asinh)\n", wa);
	/* measured: 1.2e-14 (over 2e7 random points, 1.19e-14) */
	CHECK(wa < 1e-13, "bem_asinh off by %.2e", wa);
	bem_problem b;
	if (needle(&b, 114.0, 1, 24)) {
		CHECK(0, "needle solve");
		return;
	}
	enum { NPT = 300 };
	double px[NPT], pr[NPT], tx[NPT], tr[NPT];
	for (size_t i = 0; i < NPT; i++) {
		double f = fabs(sin(12.9898 * (double)(i + 1)));
		double g = fabs(sin(78.233 * (double)(i + 1)));
		px[i] = 2.0 * f * f * f;
		pr[i] = g * g * g;
	}
	bem_table t = {0};
	bem_quad q = {0};
	int st = bem_table_init(&t, &b, 0.035, 64.0, 16.0, 0.05) ||
		 bem_quad_init(&q);
	st = st ? st : bem_table_eval_n(&t, NPT, px, pr, tx, tr);
	double worst = 0.0;
	size_t same = 0;
	for (size_t i = 0; i < NPT && !st; i++) {
		double ex = 0, er = 0, sx = 0, sr = 0;
		st = bem_field_node(&b, &q, px[i], pr[i], &ex, &er) ||
		     bem_table_eval(&t, px[i], pr[i], &sx, &sr);
		worst =
		    fmax(worst, hypot(tx[i] - ex, tr[i] - er) / hypot(ex, er));
		same += !memcmp(&sx, &tx[i], sizeof sx) &&
			!memcmp(&sr, &tr[i], sizeof sr);
	}
	printf("table (step 0.05) against panel sum at %d points near the "
	       "tip: %.2e (%zu nodes computed)\n",
	       NPT, worst, t.filled);
	/* measured: 1.18e-5, the same to three digits as the scalar look-up
	 * of main before bem_table_eval_n (asinh, Lagrange weights by
	 * division) */
	CHECK(st == 0 && worst < 1e-4, "table off by %.2e (status %d)", worst,
	      st);
	CHECK(same == NPT, "%zu of %d points the same bits one by one", same,
	      NPT);
	bem_table_free(&t);
	bem_quad_free(&q);
	bem_free(&b);
}

/* Points in x in [0, 2] cm, r in [0, 1] cm (a part of the table), visited
 * forwards by one lazy table and backwards by another: every field the
 * same bits as the eagerly built table's, the same nodes computed with
 * the same bits, and fewer than half the table's. */
static void test_lazy_table(void)
{
	bem_problem b;
	if (needle(&b, 114.0, 1, 24)) {
		CHECK(0, "needle solve");
		return;
	}
	enum { NPT = 300 };
	double px[NPT], pr[NPT];
	for (size_t i = 0; i < NPT; i++) {
		double f = fabs(sin(12.9898 * (double)(i + 1)));
		double g = fabs(sin(78.233 * (double)(i + 1)));
		px[i] = 2.0 * f * f * f; /* most near the tip */
		pr[i] = g * g * g;
	}
	bem_table e = {0}, a = {0}, z = {0};
	int st = bem_table_build(&e, &b, 0.035, 64.0, 16.0, 0.3);
	st = st ? st : bem_table_init(&a, &b, 0.035, 64.0, 16.0, 0.3);
	st = st ? st : bem_table_init(&z, &b, 0.035, 64.0, 16.0, 0.3);
	CHECK(st == 0, "tables: %d", st);
	size_t same = 0;
	for (size_t i = 0; i < NPT && !st; i++) {
		size_t j = NPT - 1 - i;
		double ex = 0, er = 0, ax = 1, ar = 1, zx = 0, zr = 0, wx = 1,
		       wr = 1;
		st = bem_table_eval(&e, px[i], pr[i], &ex, &er) ||
		     bem_table_eval(&a, px[i], pr[i], &ax, &ar) ||
		     bem_table_eval(&e, px[j], pr[j], &wx, &wr) ||
		     bem_table_eval(&z, px[j], pr[j], &zx, &zr);
		same += !memcmp(&ex, &ax, sizeof ex) &&
			!memcmp(&er, &ar, sizeof er) &&
			!memcmp(&wx, &zx, sizeof wx) &&
			!memcmp(&wr, &zr, sizeof wr);
	}
	CHECK(st == 0 && same == NPT, "lazy table: %zu of %d points the same",
	      same, NPT);
	size_t n = e.nu * e.nv, nodes = 0;
	for (size_t m = 0; m < n && !st; m++)
		nodes += a.done[m] == z.done[m] &&
			 (!a.done[m] ||
			  !memcmp(&a.f[2 * m], &e.f[2 * m], 2 * sizeof *a.f));
	printf("lazy table: %zu of %zu nodes computed for %d points\n",
	       a.filled, n, NPT);
	CHECK(nodes == n && a.filled == z.filled && e.filled == n &&
		  a.filled < n / 2,
	      "lazy nodes: %zu of %zu the same, %zu and %zu computed", nodes, n,
	      a.filled, z.filled);
	bem_table_free(&e);
	bem_table_free(&a);
	bem_table_free(&z);
	bem_free(&b);
}

int main(int argc, char **argv)
{
	bindir = argc > 1 ? argv[1] : getenv("JS_BINARY_DIR");
	if (!bindir) {
		fprintf(stderr, "set JS_BINARY_DIR (or give the build "
				"directory)\n");
		return 2;
	}
	gsl_set_error_handler_off();
	test_sphere_plane();
	test_isolated_sphere();
	test_convergence();
	test_needle_tip();
	test_far_field();
	test_field_plugin();
	test_bad_geometry();
	test_images();
	test_lazy_table();
	test_table_accuracy();
	printf("%d passed, %d failed\n", n_pass, n_fail);
	return n_fail ? 1 : 0;
}
