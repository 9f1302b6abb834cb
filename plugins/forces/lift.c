/* plugins/forces/lift.c - lateral air drag (Yarin's lift), system 4.
 *
 * Manual: a_i = -Lambda k_i S_i u_i^2 c_i / m_i with
 * S_i = 1/4 (sqrt(V_i/l_i) + sqrt(V_{i-1}/l_{i-1}))^2 (= pi ((a_i+a_{i-1})/2)^2
 * in units of L0^2) and u_i the tangential speed relative to the air, for
 * beads 1..n-2 (an element on both sides; the original's phantom removed
 * bead at the leading bead is not reproduced).
 *
 * form = v120 (default; the manual and JETSPIN 1.20): Lambda = rho_a L0^2/m0.
 * form = v121 (JETSPIN 1.21): Lambda = rho_a L0^3/m0 and the term carries the
 * element length l_i, which makes it dimensionally right; v121 = v120 x l_i
 * in centimetres. The Reneker value rho_a pi a0^2/m0 is the same for both.
 *
 * The air is the [air] section's (host->air); its velocity enters through
 * the shared geometry (js_geometry.ut).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <jetspin/plugin.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct lift_self {
	const js_host *host;
	js_ctx *ctx;
	double lambda;
	int with_len; /* form v121 */
} lift_self;

static const js_param_decl lift_params[] = {
    {"form", JS_PT_CHOICE, "v120", JS_DIM_NONE, 0, 0.0, 0.0, "v120|v121",
     "v120: the manual's -Lambda k S u^2 c with Lambda = rho_a L0^2/m0 "
     "(JETSPIN 1.20); v121: Lambda = rho_a L0^3/m0 times the element "
     "length l_i (JETSPIN 1.21)"},
};

static int lift_create(const js_host *host, js_ctx *ctx, const js_params *p,
		       void **out)
{
	const js_units *u = host->units(ctx);
	const js_air *air = host->air(ctx);
	const js_value *form = host->param(p, "form");
	if (!form)
		return JS_ERR_PLUGIN;
	if (!air->has_density)
		return host->error(ctx, JS_ERR_CONFIG,
				   "the lift needs the air's density: give "
				   "[air] density (g cm^-3)");
	const double rho_a = air->density_cgs;
	int with_len;
	if (form->str && strcmp(form->str, "v121") == 0)
		with_len = 1;
	else if (form->str && strcmp(form->str, "v120") == 0)
		with_len = 0;
	else
		return host->error(ctx, JS_ERR_CONFIG,
				   "form must be v120 or v121, not \"%s\"",
				   form->str ? form->str : "");
	lift_self *self = calloc(1, sizeof *self);
	if (!self)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	self->host = host;
	self->ctx = ctx;
	self->with_len = with_len;
	/* evaluation order of spec Appendix A; L0^2 as L0*L0 (Fortran **2) */
	self->lambda = with_len ? (rho_a * pow(u->L0, 3.0)) / u->m0
				: (rho_a * (u->L0 * u->L0)) / u->m0;
	const double ren = ((rho_a * M_PI) * (u->a0 * u->a0)) / u->m0;
	host->report_group(ctx, "Lambda", self->lambda, ren);
	*out = self;
	return JS_OK;
}

/* One loop per form so the inner loop has no test; with_len is a constant
 * at each call and the compiler specialises the inlined copy. */
static inline void lift_rows(const lift_self *self, const js_eval *ev,
			     js_state_view *d, size_t b, size_t e, int with_len)
{
	const js_geometry *g = ev->g;
	const double *vol = ev->vol, *len = g->len;
	for (size_t i = b; i < e; i++) {
		double s = sqrt(vol[i]) / sqrt(len[i]) +
			   sqrt(vol[i - 1]) / sqrt(len[i - 1]);
		double S = 0.25 * (s * s);
		double uu = g->ut[i] * g->ut[i];
		/* f5 = (S k) u^2, v121: ((S l) k) u^2 (spec Appendix A) */
		double f5 = with_len ? ((S * len[i]) * g->k[i]) * uu
				     : (S * g->k[i]) * uu;
		double f = (self->lambda / ev->m[i]) * f5;
		d->vx[i] -= f * g->cx[i];
		d->vy[i] -= f * g->cy[i];
		d->vz[i] -= f * g->cz[i];
	}
}

static int lift_accel(void *self_, const js_eval *ev, js_state_view *d,
		      size_t lo, size_t hi)
{
	const lift_self *self = self_;
	const size_t n = ev->n;
	if (ev->dim != 3 || n < 3)
		return JS_OK; /* no curvature in 1-D */
	const size_t b = lo > 1 ? lo : 1;
	const size_t e = hi < n - 1 ? hi : n - 1;
	if (self->with_len)
		lift_rows(self, ev, d, b, e, 1);
	else
		lift_rows(self, ev, d, b, e, 0);
	return JS_OK;
}

static void lift_destroy(void *self)
{
	free(self);
}

static const js_force_ops lift_ops = {
    .needs = JS_NEED_CURVATURE | JS_NEED_AIR_VELOCITY,
    .create = lift_create,
    .accel = lift_accel,
    .noise = NULL,
    .destroy = lift_destroy,
};

static const js_plugin lift_plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_FORCE,
    .name = "lift",
    .version = "1.0",
    .summary = "lateral air drag -Lambda k S u^2 c on bent beads (Yarin)",
    .params = lift_params,
    .nparams = JS_NPARAMS(lift_params),
    .ops = &lift_ops,
};

JS_PLUGIN_MODULE(&lift_plugin)
