/* core/plausible.c - warnings for [jet] values that are legal but almost
 * surely in the wrong unit (SI instead of CGS; a nozzle radius in mm is
 * refused anyway, as longer than the bead spacing): the run
 * goes on (a user may mean it), the warning names the key, its line and the
 * CGS value the other unit would have given. The bounds are far outside
 * what an electrospinning jet can have, so a real case never sees one. */
#include <stdio.h>

#include "params.h"
#include "run.h"

typedef struct plausible {
	const char *key;
	double lo, hi; /* outside [lo, hi] the value is suspicious */
	double si;     /* the value times si is the CGS value it would be */
	const char *unit, *other;
} plausible;

static const plausible bounds[] = {
    /* mercury is 13.5 g cm^-3; 839 kg m^-3 is 0.839 g cm^-3 */
    {"density_mass", 0.0, 25.0, 1e-3, "g cm^-3", "kg m^-3"},
    /* 16 cm given as 0.16 m */
    {"collector_distance", 1.0, 1e300, 100.0, "cm", "m"},
};

void js_plausible_jet(js_run *r)
{
	FILE *out = js_run_warn_stream(r);
	for (size_t k = 0; out && k < sizeof bounds / sizeof *bounds; k++) {
		const plausible *b = &bounds[k];
		const js_value *v = js_params_get(r->jet_p, b->key);
		if (!v || !v->set || (v->d >= b->lo && v->d <= b->hi))
			continue;
		/* file:line, or the --set argument (line 0) */
		char where[640];
		if (v->line)
			snprintf(where, sizeof where, "%s:%d", v->file,
				 v->line);
		else
			snprintf(where, sizeof where, "%s", v->file);
		fprintf(out,
			"warning: %s: jet.%s = %g %s is not a plausible "
			"value; if it is in %s, write %g (the CGS value)\n",
			where, b->key, v->d, b->unit, b->other, v->d * b->si);
	}
}
