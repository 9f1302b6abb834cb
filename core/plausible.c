/* core/plausible.c - warnings for [jet] values that are legal but almost
 * surely in the wrong unit (SI instead of CGS; a nozzle radius in mm is
 * refused anyway, as longer than the bead spacing): the run
 * goes on (a user may mean it), the warning names the key, its line and the
 * CGS value the other unit would have given. The bounds are far outside
 * what an electrospinning jet can have, so a real case never sees one.
 *
 * And the run-away guard: a run whose jet goes unphysical in a way that is
 * not a numerical instability (a jet coiling on itself, its path length
 * and bead count growing without bound) stops cleanly after the step that
 * crossed run.max_path_ratio or run.max_beads, with a checkpoint to go on
 * from, its outputs closed and exit status 4. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "checkpoint.h"
#include "observables.h"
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

/* The run-away guard: limits from [run], checked after every step. */
void js_plausible_setup(js_run *r)
{
	r->max_path_ratio = js_params_get(r->run_p, "max_path_ratio")->d;
	r->max_beads = js_params_get(r->run_p, "max_beads")->i;
}

/* The tip's plugin components that are physical quantities (the
 * polymer_fraction of evaporation, ...; not the remesher's tags) as
 * ", name = value unit" in CGS into buf. */
static void tip_components(const js_run *r, const js_jet *j, size_t tip,
			   char *buf, size_t size)
{
	size_t used = 0;
	buf[0] = '\0';
	for (size_t k = 0; k < r->nbeads && used + 1 < size; k++) {
		const js_bead_decl *d = r->beads[k].decl;
		if (d->flags & JS_BEAD_DISCRETE || strstr(d->name, "anchor"))
			continue;
		size_t c = (size_t)j->nbase + k;
		double val =
		    j->state[c * j->n] * js_units_scale(&r->units, d->dim);
		char unit[64];
		js_dim_text(d->dim, unit, sizeof unit);
		int w = snprintf(buf + used, size - used, ", %s = %g%s%s",
				 d->name, val, *unit ? " " : "", unit);
		if (w < 0)
			break;
		used += (size_t)w;
	}
}

/* Where the run stops: the checkpoint to go on from, then the message. */
static int stop_runaway(js_run *r, const js_jet *j, const char *what,
			const char *why, const char *key, double limit_suggest)
{
	const char *name =
	    r->checkpoint_name ? r->checkpoint_name : "checkpoint.jsck";
	int rc = js_checkpoint_write(r, name);
	if (rc != JS_OK)
		return rc;
	js_state_view v = js_jet_view(j);
	double L0 = r->units.L0;
	size_t tip = 0; /* the leading free bead */
	while (tip + 2 < j->n && j->frozen && j->frozen[tip])
		tip++;
	double yz = j->dim == 3 ? hypot(v.y[tip], v.z[tip]) * L0 : 0.0;
	char comps[512];
	tip_components(r, j, tip, comps, sizeof comps);
	return js_diag_set(
	    r->d, JS_ERR_RUNAWAY,
	    "run-away guard: stopped at t = %.10g s (step %llu): %s; its "
	    "tip, the leading free bead (bead %zu of the %zu in flight, "
	    "counted from the collector end), is at x = %g cm, %g "
	    "cm off the axis%s. %s, and the bead model (no contact between "
	    "crossing segments) lets the coils pass through each other: "
	    "the state is no longer a physical jet (docs/model.md, Run-away "
	    "guard). The outputs are complete up to this time; checkpoint "
	    "written to %s/%s. To go on anyway: jetspin --restart %s/%s "
	    "--set run.%s=%g; to change the case: less charge "
	    "(jet.density_charge) or field, a stiffer jet "
	    "(jet.elastic_modulus), a weaker air flow against the jet "
	    "(air.velocity: a drying jet runs away in it, docs/model.md)",
	    r->jet.t * r->units.t0, r->jet.nstep, what, tip + 1, j->n - 1,
	    v.x[tip] * L0, yz, comps, why, r->output_dir, name, r->output_dir,
	    name, key, limit_suggest);
}

/* The gap a jet's path is measured against: its reach, the largest
 * straight distance from its nozzle to one of its beads, and at least the
 * nozzle-collector distance h. A jet pushed sideways (by its neighbours,
 * or a tilted field) lands far off its needle's axis, and its whipping
 * path is longer by as much without coiling any more; a jet on the axis
 * reaches sqrt(h^2 + r^2), r its cone's radius at the collector (case 3:
 * about 16.4 cm against h = 16). A coiling jet piles its path within its
 * reach. Dimensionless. */
static double jet_reach(const js_jet *j, double h)
{
	js_state_view v = js_jet_view(j);
	size_t e = j->n - 1;
	double reach2 = 0.0;
	for (size_t i = 0; i < e; i++) {
		double dx = v.x[i] - v.x[e], ds = dx * dx;
		if (j->dim == 3) {
			double dy = v.y[i] - v.y[e];
			double dz = v.z[i] - v.z[e];
			ds += dy * dy + dz * dz;
		}
		if (ds > reach2)
			reach2 = ds;
	}
	double reach = sqrt(reach2);
	return reach > h ? reach : h;
}

static int check_beads(js_run *r, const js_jet *j, const char *jet)
{
	if (r->max_beads <= 0 || (long long)j->n <= r->max_beads)
		return JS_OK;
	char what[512];
	snprintf(what, sizeof what,
		 "%s has %zu beads (nozzle included), above run.max_beads = "
		 "%lld",
		 jet, j->n, r->max_beads);
	return stop_runaway(r, j, what,
			    "A jet that needs this many beads is stretched "
			    "and coiled far beyond its gap (the remesher "
			    "splits every stretched element)",
			    "max_beads", 2.0 * (double)r->max_beads);
}

/* The ratio with as many digits as it takes to show it above the limit
 * (a ratio of 12.0003 against a limit of 12 must not read "12"). */
static void ratio_text(double ratio, double limit, char *buf, size_t size)
{
	int digits = 4;
	snprintf(buf, size, "%.*g", digits, ratio);
	while (digits < 17 && !(strtod(buf, NULL) > limit))
		snprintf(buf, size, "%.*g", ++digits, ratio);
}

static int check_path(js_run *r, const js_jet *j, const char *jet)
{
	double lp = js_obs_path_length(j), H = r->units.H;
	double gap = jet_reach(j, H), L0 = r->units.L0;
	if (!(lp > r->max_path_ratio * gap))
		return JS_OK;
	char what[512], ratio[32];
	ratio_text(lp / gap, r->max_path_ratio, ratio, sizeof ratio);
	if (gap > H)
		snprintf(what, sizeof what,
			 "%s in flight is %.6g cm long, %s times the reach "
			 "%g cm of the jet (the largest distance of a bead "
			 "from its nozzle, at least the nozzle-collector "
			 "distance %g cm), above run.max_path_ratio = %g",
			 jet, lp * L0, ratio, gap * L0, H * L0,
			 r->max_path_ratio);
	else
		snprintf(what, sizeof what,
			 "%s in flight is %.6g cm long, %s times the "
			 "nozzle-collector distance %g cm, above "
			 "run.max_path_ratio = %g",
			 jet, lp * L0, ratio, H * L0, r->max_path_ratio);
	return stop_runaway(r, j, what,
			    "A jet in flight this long is coiling on itself",
			    "max_path_ratio", 2.0 * r->max_path_ratio);
}

int js_plausible_step(js_run *r)
{
	if (r->max_path_ratio <= 0.0 && r->max_beads <= 0)
		return JS_OK;
	/* the path length every 16 steps (a pass over the beads with a
	 * square root each; a coiling jet grows by a few per cent a thousand
	 * steps), and on the last */
	int path_due = r->max_path_ratio > 0.0 &&
		       (r->jet.nstep % 16u == 0 || r->jet.t >= r->t_end);
	size_t K = js_run_nchains(r);
	for (size_t k = 0; k < K; k++) {
		const js_jet *j = js_run_chain(r, k);
		char jet[32] = "the jet";
		if (j->n < 2)
			continue;
		if (K > 1) /* 1..K, as the print keys */
			snprintf(jet, sizeof jet, "jet %zu", k + 1);
		int rc = check_beads(r, j, jet);
		if (rc == JS_OK && path_due)
			rc = check_path(r, j, jet);
		if (rc != JS_OK)
			return rc;
	}
	return JS_OK;
}
