/* rotating - the manual's perturbed nozzle: the nozzle bead circles the x
 * axis, y = A cos(omega t + phi), z = A sin(omega t + phi), modelling a fast
 * mechanical oscillation of the spinneret; insertion as `fixed`.
 *
 * The nozzle's transverse velocity is the kinematic one, omega x r. The
 * original integrates it separately from (v_s, 0, 0), which leaves it off by
 * the constant initial kinematic velocity (`velocity = original`).
 * The initial phase is drawn, as in the original, from gfortran's
 * random_number seeded with run.seed, so that trajectories can be compared
 * bead by bead; `phase` sets it instead. `phase_shift` is added to either
 * (0 adds nothing: the same bits).
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <jetspin/jetspin.h>

#include "insertion.h"

typedef struct rotating {
	const js_host *host;
	js_ctx *ctx;
	js_insertion ins;
	double Ks, A, phase;
	double sy, sz; /* -1 for the mirrored component of an image nozzle */
	double yc, zc; /* the needle's centre (host->nozzle_site) */
	int original_velocity;
} rotating;

static const js_param_decl params[] = {
    JS_INSERTION_PARAMS,
    {"frequency", JS_PT_DOUBLE, NULL, JS_DIM_RATE, JS_PF_MIN, 0, 0, NULL,
     "angular frequency omega of the rotation (rad s^-1)"},
    {"amplitude", JS_PT_DOUBLE, NULL, JS_DIM_LENGTH, JS_PF_MIN, 0, 0, NULL,
     "radius A of the circle described by the nozzle"},
    {"phase", JS_PT_DOUBLE, "", JS_DIM_NONE, 0, 0, 0, NULL,
     "initial phase (rad); default: drawn from run.seed as the original "
     "does"},
    {"phase_shift", JS_PT_DOUBLE, "0", JS_DIM_NONE, 0, 0, 0, NULL,
     "added to the initial phase, set or drawn (rad): the realizations of "
     "an ensemble ([sweep] vary = phase)"},
    {"velocity", JS_PT_CHOICE, "kinematic", JS_DIM_NONE, 0, 0, 0,
     "kinematic|original",
     "transverse velocity of the nozzle bead: omega x r, or the "
     "original's separately integrated one"},
};

/* gfortran's random_number (xoshiro256**, libgfortran >= 9), seeded the way
 * the original seeds it: put = seed + 37 (i - 1), i = 1..8, packed in
 * reverse order and xored with libgfortran's keys. */
static uint64_t rotl(uint64_t x, int k)
{
	return (x << k) | (x >> (64 - k));
}

static double gfortran_first_uniform(long seed)
{
	static const uint64_t key[4] = {
	    0xbd0c5b6e50c2df49ull, 0xd46061cd46e1df38ull, 0xbb4f4d4ed6103544ull,
	    0x114a583d0756ad39ull};
	uint32_t put[8];
	for (int i = 0; i < 8; i++)
		put[i] = (uint32_t)(seed + 37 * i);
	uint64_t s[4];
	for (int w = 0; w < 4; w++) {
		uint64_t lo = put[7 - 2 * w], hi = put[6 - 2 * w];
		s[w] = (lo | (hi << 32)) ^ key[w];
	}
	uint64_t r = rotl(s[1] * 5, 7) * 9;
	return (double)(r >> 11) * 0x1.0p-53;
}

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	rotating *ro = calloc(1, sizeof *ro);
	if (!ro)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	ro->host = host;
	ro->ctx = ctx;
	js_insertion_init(&ro->ins, host, ctx, p);
	if (host->dim(ctx) != 3) {
		free(ro);
		return host->error(ctx, JS_ERR_CONFIG,
				   "a rotating nozzle needs run.model = 3d");
	}
	const js_value *ph = host->param(p, "phase");
	ro->Ks = host->param(p, "frequency")->s;
	ro->A = host->param(p, "amplitude")->s;
	ro->phase = ph->set ? ph->d
			    : 2.0 * M_PI *
				  gfortran_first_uniform((long)host->seed(ctx));
	/* ABI 2.2: the needle of a nozzle array, its own phase if given */
	const js_nozzle_site *site = host->nozzle_site(ctx);
	ro->yc = site->y;
	ro->zc = site->z;
	if (site->has_phase)
		ro->phase = site->phase;
	double shift = host->param(p, "phase_shift")->d;
	if (shift != 0.0) /* not even -0 + 0 */
		ro->phase += shift;
	ro->original_velocity =
	    strcmp(host->param(p, "velocity")->str, "original") == 0;
	host->report_group(ctx, "Ks", ro->Ks, NAN);
	/* an image nozzle ([nozzle_array] mirror): the other's displacement
	 * with one component negated, turning the other way (-Ks) */
	ro->sy = ro->sz = 1.0;
	if (site->size >= offsetof(js_nozzle_site, image_of) + sizeof(size_t) &&
	    site->image) {
		if (site->image == 1)
			ro->sy = -1.0;
		else
			ro->sz = -1.0;
		ro->Ks = -ro->Ks;
	}
	*self = ro;
	return JS_OK;
}

static int init(void *self, js_jet *jet)
{
	rotating *ro = self;
	js_state_view v = js_jet_view(jet);
	size_t z = jet->n - 1;
	/* -1.0 * u is -u exactly, and -yc + -u is -(yc + u) */
	v.y[z] = ro->yc + ro->sy * (ro->A * cos(ro->phase));
	v.z[z] = ro->zc + ro->sz * (ro->A * sin(ro->phase));
	if (!ro->original_velocity) {
		v.vy[z] = -ro->Ks * (v.z[z] - ro->zc);
		v.vz[z] = ro->Ks * (v.y[z] - ro->yc);
	}
	return JS_OK;
}

static void motion(void *self, const js_eval *ev, js_state_view *d)
{
	const rotating *ro = self;
	size_t z = ev->n - 1;
	/* about the needle's centre; x - 0.0 is x, so a nozzle on the axis
	 * moves bit for bit as before */
	double y = ev->s.y[z] - ro->yc, zz = ev->s.z[z] - ro->zc;
	d->y[z] = -ro->Ks * zz;
	d->z[z] = ro->Ks * y;
	d->vy[z] = -ro->Ks * ro->Ks * y;
	d->vz[z] = -ro->Ks * ro->Ks * zz;
}

static void constrain(void *self, const js_jet *jet, js_state_view *y)
{
	js_insertion_constrain(&((rotating *)self)->ins, jet, y);
}

static double blocked_charge(void *self, const js_eval *ev)
{
	return js_insertion_fade(&((rotating *)self)->ins, ev);
}

static int after_step(void *self, js_jet *jet, int *changed)
{
	rotating *ro = self;
	return js_insertion_after_step(&ro->ins, ro->host, ro->ctx, jet,
				       changed);
}

static double event(void *self, const js_jet *jet)
{
	return js_insertion_event(&((rotating *)self)->ins, jet);
}

static void destroy(void *self)
{
	free(self);
}

static const js_nozzle_ops ops = {
    .create = create,
    .init = init,
    .motion = motion,
    .constrain = constrain,
    .blocked_charge = blocked_charge,
    .after_step = after_step,
    .destroy = destroy,
    .event = event,
};

static const js_plugin plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_NOZZLE,
    .name = "rotating",
    .version = "1.0",
    .summary = "nozzle circling the x axis (perturbation), optional bead "
	       "insertion",
    .params = params,
    .nparams = JS_NPARAMS(params),
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
