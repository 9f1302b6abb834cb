/* plugins/forces/gravity.c - gravity along +x (nozzle towards collector).
 *
 * Fg = g t0^2 / L0 (= g mu^2 / (L0 G^2), manual table) added to the x
 * acceleration of every bead, 1-D and 3-D.
 */
#include <math.h>
#include <stdlib.h>

#include <jetspin/plugin.h>

typedef struct grav_self {
	const js_host *host;
	js_ctx *ctx;
	double fg;
} grav_self;

static const js_param_decl grav_params[] = {
    {"g", JS_PT_DOUBLE, "980.665", JS_DIM_ACCEL, 0, 0.0, 0.0, NULL,
     "gravitational acceleration along +x, the nozzle-to-collector axis "
     "(negative: the collector is above the nozzle)"},
};

static int grav_create(const js_host *host, js_ctx *ctx, const js_params *p,
		       void **out)
{
	const js_units *u = host->units(ctx);
	const js_value *v = host->param(p, "g");
	if (!v)
		return JS_ERR_PLUGIN;
	grav_self *self = calloc(1, sizeof *self);
	if (!self)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	self->host = host;
	self->ctx = ctx;
	/* (g (t0 t0)) / L0 as the original (spec Appendix A) */
	self->fg = (v->d * (u->t0 * u->t0)) / u->L0;
	host->report_group(ctx, "Fg", self->fg, NAN);
	*out = self;
	return JS_OK;
}

static int grav_accel(void *self_, const js_eval *ev, js_state_view *d,
		      size_t lo, size_t hi)
{
	const grav_self *self = self_;
	for (size_t i = lo; i < hi; i++)
		d->vx[i] += self->fg;
	return JS_OK;
}

static void grav_destroy(void *self)
{
	free(self);
}

static const js_force_ops grav_ops = {
    .needs = 0,
    .create = grav_create,
    .accel = grav_accel,
    .noise = NULL,
    .destroy = grav_destroy,
};

static const js_plugin grav_plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_FORCE,
    .name = "gravity",
    .version = "1.0",
    .summary = "gravity Fg = g t0^2/L0 along the x axis",
    .params = grav_params,
    .nparams = JS_NPARAMS(grav_params),
    .ops = &grav_ops,
};

JS_PLUGIN_MODULE(&grav_plugin)
