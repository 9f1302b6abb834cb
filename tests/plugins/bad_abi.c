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

static const js_force_ops ops = {0, create, accel, NULL, destroy};

static const js_plugin plugin = {
	99, 0, JS_ABI_FLAGS, JS_PLUGIN_FORCE, "future_force",
	"1.0", "built for ABI 99", NULL, 0, &ops,
};

JS_PLUGIN_MODULE(&plugin)
