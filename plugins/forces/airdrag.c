/* plugins/forces/airdrag.c - longitudinal air drag (Ziabicki), system 4.
 *
 * a_i = -(Gamma/m_i) l_i^0.905 |u_i|^1.19 sign(u_i) t_i for every bead with
 * an element (rows 0..n-2), u_i = (v_i - U x).t_i its speed along its own
 * tangent relative to the air. Gamma = T_f t0 L0^0.905 (L0/t0)^0.19 / m0
 * with T_f = 0.65 pi rho_a (2/nu_a)^-0.81 lstep^0.095 a0^0.19 (the drag
 * coefficient of the undeformed bead volume V0, spec §2.2).
 *
 * Differences from the original (spec §11 bug 4): it applied |u|^1.19 along
 * -t_i whatever the sign of u, so a bead moving towards the nozzle was
 * accelerated; here the drag opposes u (identical while u > 0, the normal
 * case). The manual's t_{i-1} is the same vector as our t_i (element i joins
 * bead i to its upstream neighbour).
 *
 * The air (density, viscosity, velocity) is the [air] section's (host->air);
 * its velocity enters through the shared geometry (js_geometry.ut).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <jetspin/plugin.h>

#include "ziabicki.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct drag_self {
	const js_host *host;
	js_ctx *ctx;
	double gamma;
	int opposed; /* direction = opposed (not original) */
} drag_self;

static const js_param_decl drag_params[] = {
    {"direction", JS_PT_CHOICE, "opposed", JS_DIM_NONE, 0, 0.0, 0.0,
     "opposed|original",
     "opposed: the drag opposes the relative tangential speed u; original: "
     "|u|^1.19 along -t whatever the sign of u, as versions 1.20 and 1.21 "
     "(spec section 11, bug 4; for reproducing their logs)"},
};

static int drag_create(const js_host *host, js_ctx *ctx, const js_params *p,
		       void **out)
{
	const js_units *u = host->units(ctx);
	const js_air *air = host->air(ctx);
	const js_value *dir = host->param(p, "direction");
	if (!dir)
		return JS_ERR_PLUGIN;
	if (!air->has_density || !air->has_viscosity)
		return host->error(ctx, JS_ERR_CONFIG,
				   "the air drag needs the air's density and "
				   "kinematic viscosity: give [air] density "
				   "(g cm^-3) and viscosity (cm^2 s^-1)");
	drag_self *self = calloc(1, sizeof *self);
	if (!self)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	self->host = host;
	self->ctx = ctx;
	self->opposed = strcmp(dir->str, "opposed") == 0;
	/* Gamma in the original's evaluation order (spec Appendix A) */
	const double tf =
	    js_ziabicki_tf(u, air->density_cgs, air->viscosity_cgs);
	self->gamma =
	    (((tf * u->t0) * pow(u->L0, 0.905)) * pow(u->L0 / u->t0, 0.19)) /
	    u->m0;
	host->report_group(ctx, "Gamma", self->gamma, NAN);
	*out = self;
	return JS_OK;
}

static int drag_accel(void *self_, const js_eval *ev, js_state_view *d,
		      size_t lo, size_t hi)
{
	const drag_self *self = self_;
	const js_geometry *g = ev->g;
	const size_t n = ev->n;
	if (n == 0)
		return JS_OK;
	/* rows 0..n-2; the blocked row has t = 0 and ut = 0: no test */
	const size_t e = hi < n - 1 ? hi : n - 1;
	if (ev->dim == 3) {
		for (size_t i = lo; i < e; i++) {
			double ui = g->ut[i];
			/* the sign of u, or + (original) */
			double sgn = self->opposed ? ui : 1.0;
			/* f4 = (Gamma/m |l|^0.905) |u|^1.19, signed by u */
			double f4 = ((self->gamma / ev->m[i]) *
				     pow(fabs(g->len[i]), 0.905)) *
				    copysign(pow(fabs(ui), 1.19), sgn);
			d->vx[i] -= f4 * g->tx[i];
			d->vy[i] -= f4 * g->ty[i];
			d->vz[i] -= f4 * g->tz[i];
		}
	} else {
		for (size_t i = lo; i < e; i++) {
			double ui = g->ut[i];
			double sgn = self->opposed ? ui : 1.0;
			double f4 = ((self->gamma / ev->m[i]) *
				     pow(fabs(g->len[i]), 0.905)) *
				    copysign(pow(fabs(ui), 1.19), sgn);
			d->vx[i] -= f4 * g->tx[i];
		}
	}
	return JS_OK;
}

static void drag_destroy(void *self)
{
	free(self);
}

static const js_force_ops drag_ops = {
    .needs = JS_NEED_AIR_VELOCITY,
    .create = drag_create,
    .accel = drag_accel,
    .noise = NULL,
    .destroy = drag_destroy,
};

static const js_plugin drag_plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_FORCE,
    .name = "airdrag",
    .version = "1.0",
    .summary = "longitudinal air drag -Gamma l^0.905 |u|^1.19 along the "
	       "tangent",
    .params = drag_params,
    .nparams = JS_NPARAMS(drag_params),
    .ops = &drag_ops,
};

JS_PLUGIN_MODULE(&drag_plugin)
