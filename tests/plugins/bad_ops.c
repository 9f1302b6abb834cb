/* A force whose ops table lacks its accel operation. */
#include <jetspin/jetspin.h>

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	*self = NULL;
	return JS_OK;
}

static void destroy(void *self)
{
}

static const js_force_ops ops = {
    .needs = 0,
    .create = create,
    .destroy = destroy,
};

static const js_plugin plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_FORCE,
    .name = "no_accel",
    .version = "1.0",
    .summary = "lacks accel",
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
