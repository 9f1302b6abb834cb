/* particles - particle-laden jets (mass impurities), as the original code's
 * development line has them (`variable mass`): every bead at arc-length
 * spacing d along the inserted jet carries a particle of radius r and
 * density rho_p, which takes the place of solution of density rho, so the
 * bead's density is (rho (V - V_p) + rho_p V_p) / V, V_p = 4/3 pi r^3: its
 * mass grows by (rho_p - rho) V_p.
 *
 * State: two carried extensive discrete per-bead components, `particles`
 * (the count) and `particle_mass` (the mass a bead's particles add), so
 * that insertion, removal (the core keeps NAME_collected), remeshing, MPI
 * and checkpoints carry them; and a
 * carried marker `particle_new`, 1 on every bead the core creates, which
 * update() clears after placing the particles, oldest bead first: the arc
 * length inserted since the last particle advances by l_step per new bead
 * and a bead gets a particle when it reaches d (the original's counter,
 * reset to 0 then; the first bead of the run carries none).
 * A particle stays with its material point: the components are
 * JS_BEAD_DISCRETE, so a remesher moves a bead's particles whole, count and
 * mass together, to the new bead whose element holds the old bead's
 * arc-length position (it neither fits nor spreads them), and every bead
 * keeps a whole number of particles and a whole multiple of one particle's
 * mass.
 * Coupling (derive): mass_add += particle_mass, a mass that no factor
 * scales (an evaporating jet does not evaporate its particles). The charge
 * is unchanged. The force adds no acceleration of its own.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <jetspin/jetspin.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct parts {
	const js_host *host;
	js_ctx *ctx;
	double spacing, lstep; /* internal lengths */
	double mp;	       /* added mass of one particle, internal */
	double since;	       /* inserted arc length since the last particle */
	double n_in, m_in; /* particles placed and their mass, since t = 0 */
	js_bead_comp count, mass, fresh;
	double m0;
} parts;

static const js_param_decl params[] = {
    {"spacing", JS_PT_DOUBLE, NULL, JS_DIM_LENGTH, JS_PF_MIN | JS_PF_MIN_OPEN,
     0, 0, NULL,
     "arc length of inserted jet between two particles (legacy `variable "
     "mass npdist`)"},
    {"radius", JS_PT_DOUBLE, NULL, JS_DIM_LENGTH, JS_PF_MIN | JS_PF_MIN_OPEN, 0,
     0, NULL, "particle radius r (legacy `variable mass npradius`)"},
    {"density", JS_PT_DOUBLE, NULL, JS_DIM_MASS_DENSITY,
     JS_PF_MIN | JS_PF_MIN_OPEN, 0, 0, NULL,
     "particle density rho_p (legacy `variable mass npmass`)"},
};

static const js_bead_decl beads[] = {
    {"particles", JS_DIM_NONE, JS_BEAD_EXTENSIVE | JS_BEAD_DISCRETE, 0.0,
     "number of particles the element carries"},
    {"particle_mass", JS_DIM_CGS(1, 0, 0, 0),
     JS_BEAD_EXTENSIVE | JS_BEAD_DISCRETE, 0.0,
     "mass the element's particles add, (rho_p - rho) V_p each"},
    {"particle_new", JS_DIM_NONE, 0, 1.0,
     "1 on a bead not yet seen by the particles plugin"},
};

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	const js_units *u = host->units(ctx);
	const double r = host->param(p, "radius")->d,
		     rho_p = host->param(p, "density")->d;
	const double vp = 4.0 / 3.0 * M_PI * r * r * r; /* cm^3 */
	const double V0 = u->V0;
	if (!(vp < V0))
		return host->error(ctx, JS_ERR_CONFIG,
				   "a particle of radius %g cm (%g cm^3) does "
				   "not fit in a bead of the undeformed jet "
				   "(%g cm^3)",
				   r, vp, V0);
	parts *s = calloc(1, sizeof *s);
	if (!s)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	s->host = host;
	s->ctx = ctx;
	s->spacing = host->param(p, "spacing")->s;
	s->lstep = u->Lstep;
	/* the particle replaces solution of the jet's density */
	s->m0 = u->m0;
	s->mp = (rho_p - u->rho) * vp / u->m0;
	if (host->bead_find(ctx, "particles", &s->count) != JS_OK ||
	    host->bead_find(ctx, "particle_mass", &s->mass) != JS_OK ||
	    host->bead_find(ctx, "particle_new", &s->fresh) != JS_OK) {
		free(s);
		return JS_ERR_PLUGIN;
	}
	*self = s;
	return JS_OK;
}

static int derive(void *self, const js_eval *ev, js_derive_out *out)
{
	const parts *s = self;
	const double *mp = js_bead_stage(&ev->s, s->mass);
	for (size_t i = 0; i < out->n; i++)
		out->mass_add[i] += mp[i];
	return JS_OK;
}

static int accel(void *self, const js_eval *ev, js_state_view *d, size_t lo,
		 size_t hi)
{
	(void)self, (void)ev, (void)d, (void)lo, (void)hi;
	return JS_OK; /* the particles act through the mass alone */
}

/* New beads (the marker set by the core) get a particle every `spacing`
 * of inserted arc length, from the nozzle end (the latest last). */
static int update(void *self, js_jet *jet)
{
	parts *s = self;
	double *fresh = js_bead_values(jet, s->fresh),
	       *cnt = js_bead_values(jet, s->count),
	       *mass = js_bead_values(jet, s->mass);
	for (size_t i = 0; i + 1 < jet->n; i++) {
		if (fresh[i] == 0.0)
			continue;
		fresh[i] = 0.0;
		s->since += s->lstep;
		if (s->since + 1e-9 * s->lstep < s->spacing)
			continue;
		s->since = 0.0;
		cnt[i] += 1.0;
		mass[i] += s->mp;
		s->n_in += 1.0;
		s->m_in += s->mp;
	}
	if (jet->n)
		fresh[jet->n - 1] = 0.0;
	return JS_OK;
}

static int observe(void *self, const char *key, double *value)
{
	const parts *s = self;
	if (!strcmp(key, "npi"))
		*value = s->n_in;
	else if (!strcmp(key, "mpi"))
		*value = s->m_in * s->m0;
	else
		return 0;
	return 1;
}

static int save(void *self, js_ckpt *ck)
{
	const parts *s = self;
	double v[3] = {s->since, s->n_in, s->m_in};
	return s->host->ckpt_write(ck, v, sizeof v);
}

static int load(void *self, js_ckpt *ck)
{
	parts *s = self;
	double v[3];
	int rc = s->host->ckpt_read(ck, v, sizeof v);
	if (rc == JS_OK) {
		s->since = v[0];
		s->n_in = v[1];
		s->m_in = v[2];
	}
	return rc;
}

static void destroy(void *self)
{
	free(self);
}

static const js_force_ops ops = {
    .needs = 0,
    .create = create,
    .accel = accel,
    .destroy = destroy,
    .observe = observe,
    .save = save,
    .load = load,
    .derive = derive,
    .update = update,
};

static const js_plugin plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_FORCE,
    .name = "particles",
    .version = "1.1",
    .summary = "particle-laden jets: a particle of radius r and density "
	       "rho_p every d of inserted jet",
    .params = params,
    .nparams = JS_NPARAMS(params),
    .ops = &ops,
    .beads = beads,
    .nbeads = sizeof beads / sizeof beads[0],
};

JS_PLUGIN_MODULE(&plugin)
