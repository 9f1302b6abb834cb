/* tests/test_units.c - units by CGS dimensions (JS_DIM_CGS) and the internal
 * value s of every dimension: the scale m0^g L0^cm t0^s q0^statC and the unit
 * text, agreement with the named dimensions that share its scale, the real
 * internal scales of the potential (q0/L0) and of the surface tension (G L0),
 * and the core's validation (js_params_build) naming a CGS unit in its
 * messages and giving s = d / scale. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "config.h"
#include "params.h"

static int rel_ok(double a, double b, double tol)
{
	return fabs(a - b) <= tol * fabs(b);
}

/* the units of the manual's case 3 (configs/demo.ini), as core/units.c */
static js_units case3(void)
{
	js_units u;
	memset(&u, 0, sizeof u);
	u.size = sizeof u;
	const double lstep = 0.02, a0 = 0.005, G = 50000.0, mu = 20.0;
	u.lstep = lstep;
	u.a0 = a0;
	u.rho = 0.839253525;
	u.rho_q = 44000.0;
	u.mu = mu;
	u.G = G;
	u.h = 16.0;
	u.V0 = (M_PI * (a0 * a0)) * lstep;
	u.m0 = u.rho * u.V0;
	u.q0 = u.rho_q * u.V0;
	u.L0 = sqrt((u.q0 * u.q0) / ((M_PI * (a0 * a0)) * G));
	u.t0 = mu / G;
	return u;
}

static void text_is(js_dim d, const char *want)
{
	char buf[96];
	js_dim_text(d, buf, sizeof buf);
	CHECK(strcmp(buf, want) == 0, "unit text '%s', want '%s'", buf, want);
}

static void test_powers(void)
{
	const js_dim gauss = JS_DIM_CGS(0, -2, 0, 1);
	CHECK(js_dim_is_cgs(gauss), "JS_DIM_CGS is a CGS dimension");
	CHECK(!js_dim_is_cgs(JS_DIM_RATE), "a named dimension is not");
	CHECK(js_dim_pow(gauss, 0) == 0 && js_dim_pow(gauss, 1) == -2 &&
		  js_dim_pow(gauss, 2) == 0 && js_dim_pow(gauss, 3) == 1,
	      "powers of the gauss");
	const js_dim ext = JS_DIM_CGS(-8, 7, -1, -3);
	CHECK(js_dim_pow(ext, 0) == -8 && js_dim_pow(ext, 1) == 7 &&
		  js_dim_pow(ext, 2) == -1 && js_dim_pow(ext, 3) == -3,
	      "powers at the ends of [-8, 7]");
}

static void test_text(void)
{
	text_is(JS_DIM_CGS(0, -2, 0, 1), "statC cm^-2 (g^1/2 cm^-1/2 s^-1)");
	text_is(JS_DIM_CGS(0, 0, -1, 0), "s^-1");
	text_is(JS_DIM_CGS(1, -1, -2, 0), "g cm^-1 s^-2");
	text_is(JS_DIM_CGS(0, 0, 0, 1), "statC (g^1/2 cm^3/2 s^-1)");
	text_is(JS_DIM_CGS(0, -1, 0, 1), "statC cm^-1 (g^1/2 cm^1/2 s^-1)");
	text_is(JS_DIM_CGS(0, 0, 0, 0), "");
	text_is(JS_DIM_VELOCITY, "cm s^-1");
	char tiny[8];
	js_dim_text(JS_DIM_CGS(0, -2, 0, 1), tiny, sizeof tiny);
	CHECK(strlen(tiny) < sizeof tiny, "a short buffer is cut, not overrun");
}

static void test_scales(void)
{
	js_units u = case3();
	/* a CGS unit with the powers of a named dimension has its scale */
	static const struct {
		js_dim named, cgs;
	} same[] = {
	    {JS_DIM_RATE, JS_DIM_CGS(0, 0, -1, 0)},
	    {JS_DIM_LENGTH, JS_DIM_CGS(0, 1, 0, 0)},
	    {JS_DIM_TIME, JS_DIM_CGS(0, 0, 1, 0)},
	    {JS_DIM_VELOCITY, JS_DIM_CGS(0, 1, -1, 0)},
	    {JS_DIM_ACCEL, JS_DIM_CGS(0, 1, -2, 0)},
	    {JS_DIM_MASS_DENSITY, JS_DIM_CGS(1, -3, 0, 0)},
	    {JS_DIM_CHARGE_DENSITY, JS_DIM_CGS(0, -3, 0, 1)},
	    {JS_DIM_KINEMATIC_VISCOSITY, JS_DIM_CGS(0, 2, -1, 0)},
	    {JS_DIM_POTENTIAL, JS_DIM_CGS(0, -1, 0, 1)},
	};
	for (size_t k = 0; k < sizeof same / sizeof same[0]; k++) {
		double a = js_units_scale(&u, same[k].named);
		double b = js_units_scale(&u, same[k].cgs);
		CHECK(rel_ok(a, b, 1e-15),
		      "dimension %d: named %.17g, CGS %.17g",
		      (int)same[k].named, a, b);
	}
	CHECK(js_units_scale(&u, JS_DIM_CGS(0, 0, 0, 0)) == 1.0,
	      "a pure number has scale 1");
	/* the gauss: q0 / L0^2 */
	double B = js_units_scale(&u, JS_DIM_CGS(0, -2, 0, 1));
	CHECK(rel_ok(B, u.q0 / (u.L0 * u.L0), 1e-15), "gauss scale %.17g", B);
	/* the potential and the surface tension have internal scales now */
	CHECK(js_units_scale(&u, JS_DIM_POTENTIAL) == u.q0 / u.L0,
	      "potential scale q0/L0");
	CHECK(js_units_scale(&u, JS_DIM_SURFACE_TENSION) == u.G * u.L0,
	      "surface tension scale G L0");
	CHECK(js_units_scale(&u, JS_DIM_NONE) == 1.0, "none: 1");
}

static const js_param_decl decl[] = {
    {"field", JS_PT_DOUBLE, NULL, JS_DIM_CGS(0, -2, 0, 1),
     JS_PF_MIN | JS_PF_MIN_OPEN, 0, 0, NULL, "magnetic field B"},
    {"rate", JS_PT_DOUBLE, "250", JS_DIM_CGS(0, 0, -1, 0), 0, 0, 0, NULL,
     "a rate"},
    {"named_rate", JS_PT_DOUBLE, "250", JS_DIM_RATE, 0, 0, 0, NULL,
     "the same rate, named"},
    {"potential", JS_PT_DOUBLE, "30", JS_DIM_POTENTIAL, 0, 0, 0, NULL, ""},
    {"tension", JS_PT_DOUBLE, "21.133", JS_DIM_SURFACE_TENSION, 0, 0, 0, NULL,
     ""},
};

static int build(js_params **p, const char *field, const js_units *u,
		 js_diag *d)
{
	js_config c;
	js_config_init(&c);
	int rc =
	    js_config_set(&c, "force.magnet", "field", field, "test.ini", 3, d);
	if (rc == JS_OK)
		rc = js_params_build(p, &c, "force.magnet", decl,
				     sizeof decl / sizeof decl[0], NULL, u, d);
	js_config_free(&c);
	return rc;
}

static void test_params(void)
{
	js_units u = case3();
	js_diag d;
	js_diag_clear(&d);
	js_params *p = NULL;
	CHECK(build(&p, "2.5", &u, &d) == JS_OK, "build: %s", d.msg);
	if (p) {
		const js_value *B = js_params_get(p, "field");
		CHECK(B->d == 2.5 && B->s == 2.5 / (u.q0 / (u.L0 * u.L0)),
		      "field s = d / (q0/L0^2): %.17g", B->s);
		const js_value *r1 = js_params_get(p, "rate");
		const js_value *r2 = js_params_get(p, "named_rate");
		CHECK(rel_ok(r1->s, r2->s, 1e-15) &&
			  rel_ok(r1->s, 250.0 * u.t0, 1e-15),
		      "a CGS rate is a named rate: %.17g %.17g", r1->s, r2->s);
		const js_value *V = js_params_get(p, "potential");
		CHECK(V->d == 30.0 && V->s == 30.0 / (u.q0 / u.L0),
		      "potential s is internal: %.17g", V->s);
		const js_value *a = js_params_get(p, "tension");
		CHECK(a->s == 21.133 / (u.G * u.L0), "tension s is internal");
		js_params_free(p);
	}
	p = NULL;
	js_diag_clear(&d);
	CHECK(build(&p, "-1", &u, &d) == JS_ERR_CONFIG,
	      "a field out of range is refused");
	CHECK(strstr(d.msg, "test.ini:3: force.magnet.field: -1 is out of "
			    "range; expected > 0 statC cm^-2 (g^1/2 cm^-1/2 "
			    "s^-1)") != NULL,
	      "the message names the unit: %s", d.msg);
	js_params_free(p);
	p = NULL;
	js_diag_clear(&d);
	CHECK(build(&p, "strong", &u, &d) == JS_ERR_CONFIG &&
		  strstr(d.msg, "expected a number in statC cm^-2") != NULL,
	      "a word is refused naming the unit: %s", d.msg);
	js_params_free(p);
}

int main(void)
{
	test_powers();
	test_text();
	test_scales();
	test_params();
	printf("%d passed, %d failed\n", n_pass, n_fail);
	return n_fail != 0;
}
