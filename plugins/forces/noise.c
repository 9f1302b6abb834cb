/* plugins/forces/noise.c - random air force of the stochastic model.
 *
 * Each velocity component of a free bead gets sqrt(2 Theta/m_i) dW, with
 * Theta = amplitude (T_f/m0) t0^3/L0^2 and T_f the Ziabicki drag coefficient
 * of the undeformed bead, 0.65 pi rho_a (2/nu_a)^-0.81 lstep^0.095 a0^0.19
 * (spec §2.2-2.4; the manual's D_v = amplitude T_f/m0). The amplitude is 0 for
 * frozen, blocked and nozzle beads, as in the original. Only integrators
 * with JS_INT_STOCHASTIC use it; there is no deterministic acceleration.
 * The air (density, viscosity) is the [air] section's (host->air).
 */
#include <math.h>
#include <stdlib.h>

#include <jetspin/plugin.h>

#include "ziabicki.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct noise_self {
	const js_host *host;
	js_ctx *ctx;
	double theta;
} noise_self;

static const js_param_decl noise_params[] = {
    {"amplitude", JS_PT_DOUBLE, NULL, JS_DIM_NONE, JS_PF_MIN, 0.0, 0.0, NULL,
     "factor on the velocity diffusion coefficient D_v = amplitude T_f/m0 "
     "(0 switches the noise off)"},
};

static int noise_create(const js_host *host, js_ctx *ctx, const js_params *p,
			void **out)
{
	const js_units *u = host->units(ctx);
	const js_air *air = host->air(ctx);
	const js_value *amp = host->param(p, "amplitude");
	if (!amp)
		return JS_ERR_PLUGIN;
	if (!air->has_density || !air->has_viscosity)
		return host->error(ctx, JS_ERR_CONFIG,
				   "the random air force needs the air's "
				   "density and kinematic viscosity: give "
				   "[air] density (g cm^-3) and viscosity "
				   "(cm^2 s^-1)");
	if (!(amp->d >= 0.0))
		return host->error(ctx, JS_ERR_CONFIG,
				   "amplitude must be >= 0");
	noise_self *self = calloc(1, sizeof *self);
	if (!self)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	self->host = host;
	self->ctx = ctx;
	/* Theta in the original's evaluation order (spec Appendix A) */
	const double tf =
	    js_ziabicki_tf(u, air->density_cgs, air->viscosity_cgs);
	const double theta_cgs = (amp->d * tf) / u->m0;
	self->theta = (theta_cgs * pow(u->t0, 3.0)) / (u->L0 * u->L0);
	host->report_group(ctx, "Theta", self->theta, NAN);
	*out = self;
	return JS_OK;
}

static int noise_accel(void *self, const js_eval *ev, js_state_view *d,
		       size_t lo, size_t hi)
{
	return JS_OK; /* the noise has no drift */
}

static int noise_amplitude(void *self_, const js_eval *ev, double *b, size_t lo,
			   size_t hi)
{
	const noise_self *self = self_;
	const double two_theta = 2.0 * self->theta;
	/* b = sqrt(2 Theta/m) (spec §4.5); a select, not a product with
	 * free[i], so a zero mass outside the free beads cannot give NaN */
	for (size_t i = lo; i < hi; i++)
		b[i] = ev->free[i] > 0.0 ? sqrt(two_theta / ev->m[i]) : 0.0;
	return JS_OK;
}

static void noise_destroy(void *self)
{
	free(self);
}

static const js_force_ops noise_ops = {
    .needs = 0,
    .create = noise_create,
    .accel = noise_accel,
    .noise = noise_amplitude,
    .destroy = noise_destroy,
};

static const js_plugin noise_plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_FORCE,
    .name = "noise",
    .version = "1.0",
    .summary = "random air force: white noise sqrt(2 Theta/m) on each "
	       "velocity component",
    .params = noise_params,
    .nparams = JS_NPARAMS(noise_params),
    .ops = &noise_ops,
};

JS_PLUGIN_MODULE(&noise_plugin)
