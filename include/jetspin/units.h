/* jetspin/units.h - characteristic scales and physical dimensions.
 *
 * Inside jetspin every quantity is dimensionless, scaled as in the JETSPIN
 * manual (Reneker scaling): length L0, time t0 = mu/G, stress G, mass m0 and
 * charge q0 of one bead of the undeformed jet. At the edges (config, logs,
 * output files) quantities are CGS. The core fills one js_units per run before
 * any plugin is created; plugins read it and never change it.
 */
#ifndef JETSPIN_UNITS_H
#define JETSPIN_UNITS_H

#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Physical dimension of a declared parameter: drives the CGS <-> internal
 * conversion and the unit text in messages and docs. */
typedef enum js_dim {
	JS_DIM_NONE = 0,	    /* pure number */
	JS_DIM_LENGTH,		    /* cm */
	JS_DIM_TIME,		    /* s */
	JS_DIM_VELOCITY,	    /* cm s^-1 */
	JS_DIM_STRESS,		    /* g cm^-1 s^-2 */
	JS_DIM_RATE,		    /* s^-1 (angular frequency, rad s^-1) */
	JS_DIM_MASS_DENSITY,	    /* g cm^-3 */
	JS_DIM_CHARGE_DENSITY,	    /* statC cm^-3 */
	JS_DIM_POTENTIAL,	    /* statV */
	JS_DIM_VISCOSITY,	    /* g cm^-1 s^-1 */
	JS_DIM_SURFACE_TENSION,	    /* g s^-2 */
	JS_DIM_KINEMATIC_VISCOSITY, /* cm^2 s^-1 */
	JS_DIM_ACCEL,		    /* cm s^-2 */
	JS_DIM_COUNT,		    /* the named dimensions end here */
	JS_DIM_CUSTOM = 0x10000	    /* flag of a JS_DIM_CGS value */
} js_dim;

/* Any unit by its CGS dimensions: g^g cm^cm s^s statC^q, each power an
 * integer in [-8, 7]. The statC is kept as a unit of its own so that the
 * powers stay integers (in CGS-Gaussian units statC = g^1/2 cm^3/2 s^-1):
 * a magnetic field in gauss (statC cm^-2) is JS_DIM_CGS(0, -2, 0, 1). Its
 * internal scale is m0^g L0^cm t0^s q0^q; messages and docs give the unit
 * in both forms, "statC cm^-2 (g^1/2 cm^-1/2 s^-1)". Note that the named
 * stress, viscosity and surface tension are scaled by G, mu and G L0, not
 * by m0 L0^-1 t0^-2 and its kin (the manual's scaling has G and mu as
 * scales of their own): for those use the names. */
#define JS_DIM_CGS(g, cm, s, q)                                                \
	((js_dim)(JS_DIM_CUSTOM | ((unsigned)(g)&15u) |                        \
		  (((unsigned)(cm)&15u) << 4) | (((unsigned)(s)&15u) << 8) |   \
		  (((unsigned)(q)&15u) << 12)))

/* Power k (0 g, 1 cm, 2 s, 3 statC) of a JS_DIM_CGS dimension. */
static inline int js_dim_pow(js_dim d, int k)
{
	int v = (int)(((unsigned)d >> (4 * k)) & 15u);
	return (v ^ 8) - 8;
}

static inline int js_dim_is_cgs(js_dim d)
{
	return ((unsigned)d & ~0xffffu) == (unsigned)JS_DIM_CUSTOM;
}

static inline double js_ipow_(double x, int k)
{
	double r = 1.0, b = k < 0 ? 1.0 / x : x;
	for (int n = k < 0 ? -k : k; n > 0; n--)
		r *= b;
	return r;
}

/* Scales of one run, all derived from the [jet] section (CGS). Units only:
 * the dimensionless groups and the inflow state are in js_groups
 * (host->groups, plugin.h). `size` is sizeof(js_units) of the core that
 * filled it; fields are only ever added at the end. */
typedef struct js_units {
	size_t size;
	/* inputs, CGS */
	double lstep; /* bead spacing of the undeformed jet, cm */
	double a0;    /* nozzle radius, cm */
	double rho;   /* mass density, g cm^-3 */
	double rho_q; /* charge density, statC cm^-3 */
	double mu;    /* viscosity, g cm^-1 s^-1 */
	double G;     /* elastic modulus, g cm^-1 s^-2 */
	double h;     /* collector distance, cm */
	/* characteristic scales */
	double V0; /* bead volume pi a0^2 lstep, cm^3 */
	double m0; /* bead mass rho V0, g */
	double q0; /* bead charge rho_q V0, statC */
	double L0; /* sqrt(q0^2 / (pi a0^2 G)), cm */
	double t0; /* mu / G, s */
	/* the inputs' lengths and volume in internal units */
	double H;     /* h / L0 */
	double Lstep; /* lstep / L0 */
	double a0s;   /* a0 / L0 */
	double V0s;   /* V0 / L0^3 */
} js_units;

/* CGS value of one internal unit of dimension d: multiply an internal value
 * by it to get CGS, divide a CGS value by it to get the internal value.
 * Stress and viscosity are scaled by G and mu (as in the manual), the
 * surface tension by G L0 (a stress times a length) and the potential by
 * q0/L0 (the potential of one bead charge at one length unit); the others
 * (and a JS_DIM_CGS unit) by powers of L0, t0, m0 and q0. JS_DIM_NONE
 * returns 1. */
static inline double js_units_scale(const js_units *u, js_dim d)
{
	switch (d) {
	case JS_DIM_LENGTH: return u->L0;
	case JS_DIM_TIME: return u->t0;
	case JS_DIM_VELOCITY: return u->L0 / u->t0;
	case JS_DIM_STRESS: return u->G;
	case JS_DIM_RATE: return 1.0 / u->t0;
	case JS_DIM_MASS_DENSITY: return u->m0 / (u->L0 * u->L0 * u->L0);
	case JS_DIM_CHARGE_DENSITY: return u->q0 / (u->L0 * u->L0 * u->L0);
	case JS_DIM_VISCOSITY: return u->mu;
	case JS_DIM_ACCEL: return u->L0 / (u->t0 * u->t0);
	case JS_DIM_KINEMATIC_VISCOSITY: return u->L0 * u->L0 / u->t0;
	case JS_DIM_POTENTIAL: return u->q0 / u->L0;
	case JS_DIM_SURFACE_TENSION: return u->G * u->L0;
	default: break;
	}
	if (!js_dim_is_cgs(d))
		return 1.0;
	return js_ipow_(u->m0, js_dim_pow(d, 0)) *
	       js_ipow_(u->L0, js_dim_pow(d, 1)) *
	       js_ipow_(u->t0, js_dim_pow(d, 2)) *
	       js_ipow_(u->q0, js_dim_pow(d, 3));
}

/* Unit text of a named dimension d, for headers and messages ("cm s^-1");
 * "" for a pure number and for a JS_DIM_CGS unit (js_dim_text). */
static inline const char *js_dim_unit(js_dim d)
{
	static const char *const text[JS_DIM_COUNT] = {
	    "",	      "cm",	   "s",		  "cm s^-1", "g cm^-1 s^-2",
	    "s^-1",   "g cm^-3",   "statC cm^-3", "statV",   "g cm^-1 s^-1",
	    "g s^-2", "cm^2 s^-1", "cm s^-2"};
	return (d >= 0 && d < JS_DIM_COUNT) ? text[d] : "";
}

/* Factors of twice the powers of statC, g, cm, s ("cm^-1/2 s^-1"), zero
 * powers left out, written to buf[0..n) from `at`; returns the new length
 * (as snprintf: it may exceed n). */
static inline size_t js_unit_factors_(char *buf, size_t n, size_t at,
				      const int twice[4])
{
	static const char *const sym[4] = {"statC", "g", "cm", "s"};
	for (int k = 0; k < 4; k++) {
		int t = twice[k], len;
		char *b = at < n ? buf + at : NULL;
		size_t room = at < n ? n - at : 0;
		const char *sp =
		    at && (at > n || buf[at - 1] != '(') ? " " : "";
		if (t == 0)
			continue;
		if (t == 2)
			len = snprintf(b, room, "%s%s", sp, sym[k]);
		else if (t % 2 == 0)
			len = snprintf(b, room, "%s%s^%d", sp, sym[k], t / 2);
		else
			len = snprintf(b, room, "%s%s^%d/2", sp, sym[k], t);
		at += len > 0 ? (size_t)len : 0;
	}
	return at;
}

/* Unit text of any dimension into buf: the name's text, or for a
 * JS_DIM_CGS unit its powers, with the same in g, cm, s when it has a
 * statC: "statC cm^-2 (g^1/2 cm^-1/2 s^-1)". "" for a pure number.
 * Returns buf. */
static inline const char *js_dim_text(js_dim d, char *buf, size_t n)
{
	if (!n)
		return buf;
	buf[0] = '\0';
	if (!js_dim_is_cgs(d)) {
		snprintf(buf, n, "%s", js_dim_unit(d));
		return buf;
	}
	const int g = js_dim_pow(d, 0), cm = js_dim_pow(d, 1);
	const int s = js_dim_pow(d, 2), q = js_dim_pow(d, 3);
	const int given[4] = {2 * q, 2 * g, 2 * cm, 2 * s};
	size_t at = js_unit_factors_(buf, n, 0, given);
	if (q == 0 || at + 2 >= n)
		return buf;
	/* statC = g^1/2 cm^3/2 s^-1 */
	const int base[4] = {0, 2 * g + q, 2 * cm + 3 * q, 2 * s - 2 * q};
	snprintf(buf + at, n - at, " (");
	at = js_unit_factors_(buf, n, at + 2, base);
	if (at + 1 < n)
		snprintf(buf + at, n - at, ")");
	return buf;
}

#ifdef __cplusplus
}
#endif
#endif
