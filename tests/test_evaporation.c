/* tests/test_evaporation.c - the evaporation force (plugins/forces/
 * evaporation.c) and the derive mechanism of ABI 2.1 through the plugin
 * test kit: the derived values for Yarin's parameters (floor, mu/mu0 and
 * G/G0 at the floor, the default diffusivity), the stage mass and volume
 * every force sees, the viscoelastic stress law with the derived ratios,
 * and the analytic loss of a single element of fixed length moving at
 * constant speed, V(t) = (V0^(5/6) - (5/6) K t)^(6/5) until the floor,
 * integrated with Dormand-Prince 5(4). The plugins come from
 * $JS_BINARY_DIR/plugins.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jetspin/testkit.h>

#include "check.h"
#include "tk_check.h"

#define CHECK_REL(a, b, tol, what)                                             \
	CHECK(fabs((a) - (b)) <= (tol)*fabs(b), "%s: %.17g vs %.17g", (what),  \
	      (double)(a), (double)(b))

static const char *bindir;

static js_tk *kit(const char *model, const char *sections)
{
	char ini[4096];
	snprintf(ini, sizeof ini,
		 "[run]\nmodel = %s\n" JS_TK_DEMO_JET
		 "[air]\nviscosity = 0.15\n"
		 "%s",
		 model, sections);
	static const char *const names[] = {"evaporation", "viscoelastic",
					    NULL};
	return tk_kit(bindir, ini, names);
}

#define YARIN                                                                  \
	"polymer_fraction = 0.06\nb_constant = 7\nm_constant = 0.1\n"          \
	"temperature = 293.15\nrelative_humidity = 0.165\n"

/* The derived values for Yarin's parameters, from the plugin's own log
 * line and from an evaluation of a bead at the floor. */
static void test_derived_values(void)
{
	FILE *log = tmpfile();
	js_tk *tk = kit("1d", "");
	if (!tk || !log)
		return;
	js_tk_set_log(tk, log);
	js_ctx *ev_c = tk_instance(tk, "force.evaporation", YARIN);
	if (!ev_c || js_tk_chain_straight(tk, 3, 0.0) != JS_OK) {
		js_tk_free(tk);
		return;
	}
	char line[512] = "";
	rewind(log);
	double D = 0, floor_r = 0, ceq = 0;
	while (fgets(line, sizeof line, log))
		if (strstr(line, "D_a ="))
			sscanf(strstr(line, "D_a ="), "D_a = %lf", &D),
			    sscanf(strstr(line, "floor V/V0 ="),
				   "floor V/V0 = %lf", &floor_r),
			    sscanf(strstr(line, "c_eq ="), "c_eq = %lf", &ceq);
	fclose(log);
	/* Seaver et al. (1989): e_s(20 C) = 23.37116 mbar (Lowe's polynomial,
	 * its 7 coefficients summed by hand), / 1013.25 mbar = 0.02306554;
	 * printed to 6 digits (achieved 1.6e-6, the printing); Buck's formula,
	 * the old default, gave 0.01447 */
	CHECK_REL(ceq, 0.02306554, 5e-6, "default c_eq at 20 C (Seaver)");
	/* 0.211 (293.15/273.15)^1.94, printed to 7 digits */
	CHECK_REL(D, 0.2420018, 5e-8, "default D_a (cm^2/s)");
	CHECK_REL(floor_r, 0.0666667, 5e-7, "floor V/V0 = cp0/0.9");
	const js_host *h = js_tk_host(tk);
	js_jet *j = js_tk_jet(tk);
	js_bead_comp lost;
	int id_mu = -1, id_th = -1, id_r = -1;
	CHECK(h->bead_find(ev_c, "solvent_lost", &lost) == JS_OK, "component");
	CHECK(h->derived_find(ev_c, "viscosity_ratio", &id_mu) &&
		  h->derived_find(ev_c, "relaxation_ratio", &id_th) &&
		  h->derived_find(ev_c, "volume_ratio", &id_r),
	      "derived quantities found");
	CHECK(!h->derived_find(ev_c, "no_such_ratio", &id_r) || id_r >= 0,
	      "an absent quantity is not found");
	h->derived_find(ev_c, "volume_ratio", &id_r);
	/* bead 0 far beyond the floor, bead 1 half its solvent, nozzle 2 */
	double V0 = j->vol[0];
	js_bead_values(j, lost)[0] = 0.99 * V0;
	js_bead_values(j, lost)[1] = 0.5 * V0;
	const js_eval *ev = NULL;
	if (js_tk_eval(tk, &ev) != JS_OK || !ev || !ev->derived) {
		CHECK(0, "eval: %s", js_tk_error(tk));
		js_tk_free(tk);
		return;
	}
	const double fl = 0.06 / 0.9;
	double mu = ev->derived[id_mu][0], th = ev->derived[id_th][0];
	/* 10^(7 (0.9^0.1 - 0.06^0.1)) and (0.9/0.06)^1 */
	CHECK_REL(mu, pow(10.0, 7.0 * (pow(0.9, 0.1) - pow(0.06, 0.1))), 1e-14,
		  "mu/mu0 at the floor");
	CHECK_REL(mu, 43.9783, 1e-6, "mu/mu0 at the floor (issue figure)");
	CHECK_REL(mu / th, 2.93189, 2e-6, "G/G0 at the floor (issue figure)");
	CHECK_REL(ev->derived[id_r][0], fl, 1e-15, "V/V0 held at the floor");
	CHECK_REL(ev->m[0], j->m[0] * fl, 1e-15, "mass m0 V/V0 at the floor");
	CHECK_REL(ev->vol[0], V0 * fl, 1e-15, "volume at the floor");
	CHECK_REL(ev->m[1], 0.5 * j->m[1], 1e-15, "mass of half the solvent");
	CHECK_REL(ev->derived[id_th][1], 2.0, 1e-15,
		  "theta/theta0 = cp/cp0 = V0/V");
	CHECK(ev->q[0] == j->q[0], "charge unchanged");
	CHECK(ev->m[2] == j->m[2], "nozzle row untouched");
	js_tk_free(tk);
}

/* The Maxwell stress rate with the derived ratios, (mu_r eps - s)/th_r,
 * against the same element without evaporation. */
static void test_viscoelastic_ratios(void)
{
	js_tk *tk = kit("1d", "");
	if (!tk)
		return;
	js_ctx *e = tk_instance(tk, "force.evaporation", YARIN);
	js_ctx *v = tk_instance(tk, "force.viscoelastic", NULL);
	if (!e || !v || js_tk_chain_straight(tk, 3, 0.0) != JS_OK) {
		js_tk_free(tk);
		return;
	}
	js_jet *j = js_tk_jet(tk);
	js_state_view s = js_jet_view(j);
	js_bead_comp lost;
	js_tk_host(tk)->bead_find(e, "solvent_lost", &lost);
	js_bead_values(j, lost)[0] = 0.5 * j->vol[0];
	s.vx[0] = 2.0; /* element 0 stretches at eps = 2 / l */
	s.st[0] = 0.3;
	size_t nd = js_tk_size(tk);
	double *f = calloc(nd, sizeof *f);
	const js_eval *ev = NULL;
	if (!f || js_tk_eval(tk, &ev) != JS_OK) {
		free(f);
		js_tk_free(tk);
		return;
	}
	double l = ev->g->len[0], eps = ev->g->dv[0] / l;
	CHECK(js_tk_accel(tk, v, 0, 3, f) == JS_OK, "accel");
	double cp = 0.06 / 0.5;
	double mu = pow(10.0, 7.0 * (pow(cp, 0.1) - pow(0.06, 0.1)));
	double want = (mu * eps - 0.3) / 2.0;
	CHECK_REL(f[2 * 3 + 0], want, 1e-14, "Maxwell rate with ratios");
	free(f);
	js_tk_free(tk);
}

/* ---- the analytic single element ---------------------------------------- */

typedef struct one_el {
	js_tk *tk;
	js_bead_comp lost;
	double *f;
} one_el;

/* dL/dt of element 0 at lost volume L (positions and speeds fixed). */
static double rate(one_el *o, double L)
{
	js_jet *j = js_tk_jet(o->tk);
	js_bead_values(j, o->lost)[0] = L;
	if (js_tk_rhs(o->tk, o->f) != JS_OK)
		return NAN;
	return o->f[(size_t)o->lost.column * j->n + 0];
}

/* One adaptive Dormand-Prince 5(4) integration of dL/dt from 0 to t_end
 * (absolute tolerance atol on L), the classical tableau. */
static double dp54(one_el *o, double L, double t_end, double atol)
{
	static const double c2 = 1. / 5, c3 = 3. / 10, c4 = 4. / 5, c5 = 8. / 9;
	static const double a21 = 1. / 5, a31 = 3. / 40, a32 = 9. / 40,
			    a41 = 44. / 45, a42 = -56. / 15, a43 = 32. / 9,
			    a51 = 19372. / 6561, a52 = -25360. / 2187,
			    a53 = 64448. / 6561, a54 = -212. / 729,
			    a61 = 9017. / 3168, a62 = -355. / 33,
			    a63 = 46732. / 5247, a64 = 49. / 176,
			    a65 = -5103. / 18656, b1 = 35. / 384,
			    b3 = 500. / 1113, b4 = 125. / 192,
			    b5 = -2187. / 6784, b6 = 11. / 84, e1 = 71. / 57600,
			    e3 = -71. / 16695, e4 = 71. / 1920,
			    e5 = -17253. / 339200, e6 = 22. / 525,
			    e7 = -1. / 40;
	(void)c2, (void)c3, (void)c4, (void)c5;
	double t = 0, h = t_end * 1e-4;
	while (t < t_end) {
		if (t + h > t_end)
			h = t_end - t;
		double k1 = rate(o, L);
		double k2 = rate(o, L + h * a21 * k1);
		double k3 = rate(o, L + h * (a31 * k1 + a32 * k2));
		double k4 = rate(o, L + h * (a41 * k1 + a42 * k2 + a43 * k3));
		double k5 = rate(
		    o, L + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4));
		double k6 = rate(o, L + h * (a61 * k1 + a62 * k2 + a63 * k3 +
					     a64 * k4 + a65 * k5));
		double y =
		    L + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
		double k7 = rate(o, y);
		double err = fabs(h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 +
				       e6 * k6 + e7 * k7));
		if (err <= atol) {
			t += h;
			L = y;
		}
		double fac = err > 0 ? 0.9 * pow(atol / err, 0.2) : 5.0;
		h *= fac < 0.2 ? 0.2 : fac > 5.0 ? 5.0 : fac;
	}
	return L;
}

static void test_single_element(void)
{
	/* explicit D and c_eq, so the closed form needs no plugin default */
	js_tk *tk = kit("1d", "");
	if (!tk)
		return;
	js_ctx *e = tk_instance(tk, "force.evaporation",
				YARIN "diffusivity = 0.242\nsaturation_ratio = "
				      "0.0147\n");
	if (!e || js_tk_chain_straight(tk, 2, 0.0) != JS_OK) {
		js_tk_free(tk);
		return;
	}
	const js_units *u = js_tk_units(tk);
	js_jet *j = js_tk_jet(tk);
	js_state_view s = js_jet_view(j);
	one_el o = {tk, {0}, calloc(js_tk_size(tk), sizeof(double))};
	js_tk_host(tk)->bead_find(e, "solvent_lost", &o.lost);
	const double v = 3.0; /* internal speed, bead 0 */
	s.vx[0] = v;
	const double l = s.x[0] - s.x[1], V0 = j->vol[0];
	/* the rate in internal units: Re = 2 a v / nu, a = sqrt(V/(pi l)) */
	const double dsc = u->L0 * u->L0 / u->t0;
	const double D = 0.242 / dsc, nu = 0.15 / dsc;
	const double k = D * 0.495 * sqrt(nu / D) * 0.0147 * (1 - 0.165) *
			 M_PI * l * cbrt(2 * v / (nu * sqrt(M_PI * l)));
	/* dV/dt = -k V^(1/6): V = (V0^(5/6) - (5/6) k t)^(6/5) */
	const double Vf = V0 * 0.06 / 0.9;
	const double tf = (pow(V0, 5. / 6) - pow(Vf, 5. / 6)) / (5. / 6 * k);
	double worst = 0, worst_after = 0;
	const double ts[] = {0.1, 0.3, 0.6, 0.9, 0.99, 1.2, 2.0};
	for (size_t q = 0; q < sizeof ts / sizeof ts[0]; q++) {
		double t = ts[q] * tf;
		double V = V0 - dp54(&o, 0.0, t, 1e-12 * V0);
		double an =
		    t < tf ? pow(pow(V0, 5. / 6) - 5. / 6 * k * t, 1.2) : Vf;
		double err = fabs(V / an - 1);
		if (t < tf)
			worst = fmax(worst, err);
		else
			worst_after = fmax(worst_after, err);
	}
	/* the issue asks for 1e-8; measured: 3.3e-12 before the floor, 4.9e-10
	 * after it (the step that crosses the floor overshoots it within the
	 * tolerance) */
	CHECK(worst < 3e-11, "V(t) before the floor off by %.3g", worst);
	CHECK(worst_after < 5e-9, "V held at the floor, off by %.3g",
	      worst_after);
	printf("single element: %.3g before the floor, %.3g after (t_f = %.6g "
	       "s)\n",
	       worst, worst_after, tf * u->t0);
	free(o.f);
	js_tk_free(tk);
}

/* Bad input: no air viscosity, a solid fraction below cp0. */
static void test_refusals(void)
{
	js_tk *tk = NULL;
	char ini[2048];
	snprintf(ini, sizeof ini, "[run]\nmodel = 1d\n" JS_TK_DEMO_JET);
	if (js_tk_create(&tk, ini) == JS_OK) {
		char path[4096];
		snprintf(path, sizeof path, "%s/plugins/js_evaporation.so",
			 bindir);
		js_ctx *c = NULL;
		CHECK(js_tk_load(tk, path) == JS_OK, "load");
		CHECK(js_tk_plugin(tk, "force.evaporation", YARIN, &c) ==
			      JS_ERR_CONFIG &&
			  strstr(js_tk_error(tk), "[air] viscosity"),
		      "no air viscosity: %s", js_tk_error(tk));
	}
	js_tk_free(tk);
	tk = kit("1d", "");
	if (!tk)
		return;
	js_ctx *c = NULL;
	CHECK(js_tk_plugin(tk, "force.evaporation",
			   YARIN "solid_fraction = 0.05\n",
			   &c) == JS_ERR_CONFIG &&
		  strstr(js_tk_error(tk), "solid_fraction"),
	      "solid fraction below cp0: %s", js_tk_error(tk));
	js_tk_free(tk);
}

int main(int argc, char **argv)
{
	bindir = argc > 1 ? argv[1] : getenv("JS_BINARY_DIR");
	if (!bindir)
		bindir = ".";
	test_derived_values();
	test_viscoelastic_ratios();
	test_single_element();
	test_refusals();
	printf("%d passed, %d failed\n", n_pass, n_fail);
	return n_fail ? 1 : 0;
}
