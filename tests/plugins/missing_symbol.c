/* A plugin that calls a function no library defines: dlopen(RTLD_NOW) must
 * fail and the message must name the symbol. */
#include <jetspin/jetspin.h>

int js_symbol_that_does_not_exist(void);

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	*self = NULL;
	return js_symbol_that_does_not_exist();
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
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_FORCE,
    .name = "needs_missing",
    .version = "1.0",
    .summary = "references an undefined symbol",
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
