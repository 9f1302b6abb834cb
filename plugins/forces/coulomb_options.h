/* coulomb_options.h - the options coulomb_direct and coulomb_mts share: the
 * index window `cutoff`, `softening` and `pair_mass`, declared and read
 * once, so that the two forces cannot drift apart in what a key means.
 * Header-only (every .c file under plugins/ is a module of its own).
 */
#ifndef JS_PLUGINS_COULOMB_OPTIONS_H
#define JS_PLUGINS_COULOMB_OPTIONS_H

#include <math.h>

#include <jetspin/jetspin.h>

/* The three declarations, for the end of a plugin's parameter table.
 * PAIR_MASS_MORE finishes the pair_mass doc with what is particular to the
 * plugin (a string literal, starting with its own separator). */
#define COULOMB_OPTION_PARAMS(PAIR_MASS_MORE)                                 \
	{"cutoff", JS_PT_DOUBLE, "", JS_DIM_LENGTH,                           \
	 JS_PF_MIN | JS_PF_MIN_OPEN, 0, 0, NULL,                              \
	 "length of the proximal jet sections that interact (measured at "    \
	 "the nozzle: a window of ceil(cutoff/l_step) beads each side); "     \
	 "default all beads"},                                                \
	{"softening", JS_PT_CHOICE, "none", JS_DIM_NONE, 0, 0, 0,             \
	 "none|radius",                                                       \
	 "none: 1/R^2 (manual, version 1.20); radius: 1/(R+a)^2 with the "    \
	 "nozzle-side bead's radius (version 1.21)"},                         \
	{"pair_mass", JS_PT_CHOICE, "own", JS_DIM_NONE, 0, 0, 0,              \
	 "own|downstream",                                                    \
	 "own: each bead's Coulomb force divided by its own mass (the "       \
	 "manual); downstream: version 1.21 divides both forces of a pair "   \
	 "by the mass of its collector-side bead" PAIR_MASS_MORE}

typedef struct coulomb_options {
	long window;         /* index half-width, or -1 for all pairs */
	int soften;          /* softening = radius */
	int downstream_mass; /* pair_mass = downstream (version 1.21) */
} coulomb_options;

/* The options of a validated section (the keys are declared, so param()
 * cannot fail). */
static inline coulomb_options coulomb_options_read(const js_host *host,
						   const js_params *p,
						   const js_units *u)
{
	coulomb_options o;
	const js_value *cut = host->param(p, "cutoff");
	/* a window wider than any jet can be is no window */
	double w = cut->set ? ceil(cut->d / u->lstep) : -1.0;
	o.window = w >= 0.0 && w < 1e15 ? (long)w : -1;
	o.soften = host->param(p, "softening")->str[0] == 'r';
	o.downstream_mass = host->param(p, "pair_mass")->str[0] == 'd';
	return o;
}

#endif
