/* A plugin that claims another ABI major version: the loader must refuse
 * it and name both versions. */
#include <stdlib.h>

#include <jetspin/jetspin.h>

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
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
    .needs = 0,
    .create = create,
    .accel = accel,
    .destroy = destroy,
};

static const js_plugin plugin = {
    .abi_major = 99,
    .abi_minor = 0,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_FORCE,
    .name = "future_force",
    .version = "1.0",
    .summary = "built for ABI 99",
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
