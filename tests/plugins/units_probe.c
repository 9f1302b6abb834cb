/* A force that declares units by their CGS dimensions (JS_DIM_CGS): a
 * magnetic field in gauss and a rate, and reports the internal values the
 * core gave it (host->info), so that a test can check the unit text of
 * --describe and of the messages, and s = d / scale against the run's L0,
 * t0 and q0. It adds no acceleration. */
#include <jetspin/jetspin.h>

static const js_param_decl params[] = {
    {"field", JS_PT_DOUBLE, NULL, JS_DIM_CGS(0, -2, 0, 1),
     JS_PF_MIN | JS_PF_MIN_OPEN, 0, 0, NULL, "magnetic field B (gauss)"},
    {"rate", JS_PT_DOUBLE, "250", JS_DIM_CGS(0, 0, -1, 0), 0, 0, 0, NULL,
     "a rate, declared by its dimensions"},
};

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	const js_value *B = host->param(p, "field");
	const js_value *r = host->param(p, "rate");
	if (!B || !r)
		return JS_ERR_PLUGIN;
	host->info(ctx, "field %.17g internal, rate %.17g internal", B->s,
		   r->s);
	*self = NULL;
	return JS_OK;
}

static int accel(void *self, const js_eval *ev, js_state_view *d, size_t lo,
		 size_t hi)
{
	return JS_OK;
}

static void destroy(void *self)
{
}

static const js_force_ops ops = {
    .create = create,
    .accel = accel,
    .destroy = destroy,
};

static const js_plugin plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_FORCE,
    .name = "units_probe",
    .version = "1.0",
    .summary = "declares a field in gauss and a rate by their CGS "
	       "dimensions",
    .params = params,
    .nparams = JS_NPARAMS(params),
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
