/* A plugin that reuses the name of a built-in one ("heun"). */
#include <jetspin/jetspin.h>

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	*self = NULL;
	return JS_OK;
}

static int step(void *self, js_system *sys, double t, double h, double *h_done,
		double *h_next)
{
	return JS_ERR;
}

static void reset(void *self)
{
}

static void destroy(void *self)
{
}

static const js_integrator_ops ops = {
    .order = 2,
    .flags = 0,
    .create = create,
    .step = step,
    .reset = reset,
    .destroy = destroy,
};

static const js_plugin plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_INTEGRATOR,
    .name = "heun",
    .version = "9.9",
    .summary = "an impostor",
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
