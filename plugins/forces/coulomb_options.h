/* coulomb_options.h - the options coulomb_direct and coulomb_mts share: the
 * index window `cutoff`, `softening`, `nozzle_element` and `pair_mass`,
 * declared and read once, so that the two forces cannot drift apart in what
 * a key means.
 * Header-only (every .c file under plugins/ is a module of its own).
 */
#ifndef JS_PLUGINS_COULOMB_OPTIONS_H
#define JS_PLUGINS_COULOMB_OPTIONS_H

#include <math.h>

#include <jetspin/jetspin.h>

/* The four declarations, for the end of a plugin's parameter table.
 * PAIR_MASS_MORE finishes the pair_mass doc with what is particular to the
 * plugin (a string literal, starting with its own separator). */
#define COULOMB_OPTION_PARAMS(PAIR_MASS_MORE)                                  \
	{"cutoff",                                                             \
	 JS_PT_DOUBLE,                                                         \
	 "",                                                                   \
	 JS_DIM_LENGTH,                                                        \
	 JS_PF_MIN | JS_PF_MIN_OPEN,                                           \
	 0,                                                                    \
	 0,                                                                    \
	 NULL,                                                                 \
	 "length of the proximal jet sections that interact (measured at "     \
	 "the nozzle: a window of ceil(cutoff/l_step) beads each side); "      \
	 "default all beads"},                                                 \
	    {"softening",                                                      \
	     JS_PT_CHOICE,                                                     \
	     "none",                                                           \
	     JS_DIM_NONE,                                                      \
	     0,                                                                \
	     0,                                                                \
	     0,                                                                \
	     "none|radius",                                                    \
	     "none: 1/R^2 (manual, version 1.20); radius: 1/(R+a)^2 with the " \
	     "nozzle-side bead's radius (version 1.21)"},                      \
	    {"nozzle_element",                                                 \
	     JS_PT_CHOICE,                                                     \
	     "own",                                                            \
	     JS_DIM_NONE,                                                      \
	     0,                                                                \
	     0,                                                                \
	     0,                                                                \
	     "own|a0",                                                         \
	     "with softening = radius, the radius of the element joined to "   \
	     "the "                                                            \
	     "nozzle: own: sqrt(V/(pi l)), like every element; a0: the "       \
	     "nozzle's "                                                       \
	     "radius, as version 1.21 gives it while the nozzle inserts "      \
	     "beads "                                                          \
	     "(a held bead and the element before it have a0 either way)"},    \
	{                                                                      \
		"pair_mass", JS_PT_CHOICE, "own", JS_DIM_NONE, 0, 0, 0,        \
		    "own|downstream",                                          \
		    "own: each bead's Coulomb force divided by its own mass "  \
		    "(the "                                                    \
		    "manual); downstream: version 1.21 divides both forces "   \
		    "of a pair "                                               \
		    "by the mass of its collector-side bead" PAIR_MASS_MORE    \
	}

typedef struct coulomb_options {
	long window;	     /* index half-width, or -1 for all pairs */
	int soften;	     /* softening = radius */
	int a0_last;	     /* nozzle_element = a0 */
	int downstream_mass; /* pair_mass = downstream (version 1.21) */
} coulomb_options;

/* The options of a validated section (the keys are declared, so param()
 * cannot fail). */
static inline coulomb_options
coulomb_options_read(const js_host *host, const js_params *p, const js_units *u)
{
	coulomb_options o;
	const js_value *cut = host->param(p, "cutoff");
	/* a window wider than any jet can be is no window */
	double w = cut->set ? ceil(cut->d / u->lstep) : -1.0;
	o.window = w >= 0.0 && w < 1e15 ? (long)w : -1;
	o.soften = host->param(p, "softening")->str[0] == 'r';
	o.a0_last = host->param(p, "nozzle_element")->str[0] == 'a';
	o.downstream_mass = host->param(p, "pair_mass")->str[0] == 'd';
	return o;
}

/* The softening radii of an evaluation: the geometry's, or, with
 * nozzle_element = a0, a copy in buf (n doubles) whose row n-2 takes the
 * nozzle's a0 (row n-1). While its nozzle inserts beads, version 1.21
 * computes a_i = sqrt(V_i / (pi l_i)) only for i < n-2 (spec §3,
 * compute_crosssec; i < n-3 while a bead is held). The geometry gives a0 to
 * a held bead and to the element before it already: row n-2 is the one
 * left, the last free bead's element when no bead is held. */
static inline const double *coulomb_soft_radius(const coulomb_options *o,
						const js_eval *ev, double *buf)
{
	const double *rad = ev->g->radius;
	const size_t n = ev->n;
	if (!o->soften || !o->a0_last || n < 2)
		return rad;
	for (size_t i = 0; i < n; i++)
		buf[i] = rad[i];
	buf[n - 2] = rad[n - 1];
	return buf;
}

#endif
