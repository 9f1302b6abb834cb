/* test_cross_wind.c - unit test of the cross_wind plugin with jetspin's
 * plugin test kit (jetspin/testkit.h): the module is loaded, its section
 * checked and an instance created by the core's own code, on a chain whose
 * geometry and units the core computes. It checks the acceleration against
 * the law written in CGS (so the unit conversions are tested too), that
 * only rows [lo, hi) of d->vy are written, that the nozzle row gets
 * nothing in the full right-hand side, that bad parameters and a 1-D run
 * are refused with the plugin's message.
 *
 *   test_cross_wind path/to/cross_wind.so
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jetspin/testkit.h>

#ifndef M_PI /* -std=c11 */
#define M_PI 3.14159265358979323846
#endif

static int n_pass, n_fail;

static void check(int ok, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static void check(int ok, const char *fmt, ...)
{
	if (ok) {
		n_pass++;
		return;
	}
	n_fail++;
	va_list ap;
	va_start(ap, fmt);
	fprintf(stderr, "FAIL: ");
	vfprintf(stderr, fmt, ap);
	fputc('\n', stderr);
	va_end(ap);
}

static const double U = 150.0, rho_a = 1.2e-3, cd = 1.3; /* CGS */

#define WIND_SECTION                                                           \
	"[force.wind]\n"                                                       \
	"plugin = cross_wind\n"                                                \
	"wind = 150\n"                                                         \
	"air_density = 1.2e-3\n"                                               \
	"drag_coefficient = 1.3\n"

/* A kit with the jet of configs/demo.ini and the module loaded. */
static js_tk *open_kit(const char *model, const char *so)
{
	char ini[1024];
	snprintf(ini, sizeof ini,
		 "[run]\nmodel = %s\n" JS_TK_DEMO_JET WIND_SECTION, model);
	js_tk *tk = NULL;
	if (js_tk_create(&tk, ini) != JS_OK || js_tk_load(tk, so) != JS_OK) {
		check(0, "kit (%s): %s", model, js_tk_error(tk));
		js_tk_free(tk);
		return NULL;
	}
	return tk;
}

/* 4 beads and the nozzle (row 4), uneven elements along x, volumes and
 * sideways velocities of its own (internal units). */
enum { N = 5 };
static const double xs[N] = {2.4, 1.9, 1.3, 0.75, 0.0};
static const double vol[N] = {0.030, 0.025, 0.028, 0.045, 0.05};
static const double mass[N] = {1.0, 0.8, 1.2, 1.0, 1.0};
static const double vy[N] = {0.3, -0.2, 2.5, 0.0, 0.0};

static void make_chain(js_tk *tk)
{
	check(js_tk_chain(tk, N) == JS_OK, "chain: %s", js_tk_error(tk));
	js_jet *j = js_tk_jet(tk);
	js_state_view s = js_jet_view(j);
	for (size_t i = 0; i < N; i++) {
		s.x[i] = xs[i];
		s.vy[i] = vy[i];
		j->vol[i] = vol[i];
		j->m[i] = mass[i];
	}
}

/* The law in CGS, back to internal units: element i joins bead i to i+1. */
static double expected(const js_units *u, size_t i)
{
	double l = (xs[i] - xs[i + 1]) * u->L0;
	double a = sqrt(vol[i] * u->L0 * u->L0 * u->L0 / (M_PI * l));
	double w = U - vy[i] * (u->L0 / u->t0);
	double F = 0.5 * rho_a * cd * (2.0 * a * l) * fabs(w) * w;
	return F / (mass[i] * u->m0) / (u->L0 / (u->t0 * u->t0));
}

static void test_law(js_tk *tk, js_ctx *wind)
{
	const js_units *u = js_tk_units(tk);
	const size_t ranges[][2] = {{0, N}, {1, 3}, {3, N}, {2, 2}};
	double f[7 * N];
	for (size_t r = 0; r < sizeof ranges / sizeof ranges[0]; r++) {
		size_t lo = ranges[r][0], hi = ranges[r][1];
		for (int i = 0; i < 7 * N; i++)
			f[i] = -7.0; /* sentinel */
		check(js_tk_accel(tk, wind, lo, hi, f) == JS_OK, "accel: %s",
		      js_tk_error(tk));
		js_state_view d = js_view_of(f, N, 3);
		for (size_t i = 0; i < N; i++) {
			double want = (i >= lo && i < hi && i + 1 < N)
					  ? expected(u, i)
					  : 0.0;
			double got = d.vy[i] + 7.0;
			check(fabs(got - want) <= 1e-12 * fabs(want) + 1e-300,
			      "rows [%zu,%zu): bead %zu vy' %.17g, expected "
			      "%.17g",
			      lo, hi, i, got, want);
		}
		int others = 1;
		for (int i = 0; i < 7 * N; i++)
			if ((i < 4 * N || i >= 5 * N) && f[i] != -7.0)
				others = 0;
		check(others, "only d->vy is written");
	}
	/* in the core's right-hand side the nozzle row gets no force and
	 * dx/dt = v */
	check(js_tk_size(tk) == 7 * N, "7 N state entries");
	check(js_tk_rhs(tk, f) == JS_OK, "rhs: %s", js_tk_error(tk));
	js_state_view d = js_view_of(f, N, 3);
	check(d.vy[N - 1] == 0.0 && d.y[2] == vy[2] &&
		  fabs(d.vy[0] - expected(u, 0)) <= 1e-12 * fabs(d.vy[0]),
	      "rhs: nozzle row %g, dy/dt %g, vy' %g", d.vy[N - 1], d.y[2],
	      d.vy[0]);
}

static void test_group(js_tk *tk)
{
	const js_units *u = js_tk_units(tk);
	double kw = NAN;
	check(js_tk_group(tk, "Kw", &kw, NULL) &&
		  fabs(kw / (cd * rho_a * pow(u->L0, 3.0) / u->m0) - 1.0) <
		      1e-12,
	      "group Kw = %g is C_D rho_a L0^3 / m0", kw);
}

static void test_refusals(js_tk *tk, const char *so)
{
	js_ctx *bad = NULL;
	int rc = js_tk_plugin(tk, "force.wind", "drag_coefficent = 2", &bad);
	check(rc == JS_ERR_CONFIG && !bad &&
		  strstr(js_tk_error(tk), "drag_coefficient"),
	      "a misspelt key is refused with a hint: %s", js_tk_error(tk));
	js_tk *flat = open_kit("1d", so);
	if (!flat)
		return;
	rc = js_tk_plugin(flat, "force.wind", NULL, &bad);
	check(rc == JS_ERR_CONFIG && !bad &&
		  strstr(js_tk_error(flat), "needs run.model = 3d"),
	      "1-D refused with JS_ERR_CONFIG and the plugin's message (rc "
	      "%d): %s",
	      rc, js_tk_error(flat));
	js_tk_free(flat);
}

int main(int argc, char **argv)
{
	const char *so = argc > 1 ? argv[1] : "./cross_wind.so";
	js_tk *tk = open_kit("3d", so);
	if (!tk)
		return 1;
	js_ctx *wind = NULL;
	if (js_tk_plugin(tk, "force.wind", NULL, &wind) != JS_OK) {
		fprintf(stderr, "FAIL: create: %s\n", js_tk_error(tk));
		js_tk_free(tk);
		return 1;
	}
	const js_plugin *pl = js_tk_descriptor(wind);
	check(pl->kind == JS_PLUGIN_FORCE &&
		  strcmp(pl->name, "cross_wind") == 0,
	      "a force named cross_wind");
	check(((const js_force_ops *)pl->ops)->needs & JS_NEED_RADIUS,
	      "asks the core for the radius");
	make_chain(tk);
	test_law(tk, wind);
	test_group(tk);
	test_refusals(tk, so);
	js_tk_free(tk);
	printf("%d passed, %d failed\n", n_pass, n_fail);
	return n_fail ? 1 : 0;
}
