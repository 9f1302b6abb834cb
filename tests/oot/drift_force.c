/* drift_force - a test plugin built outside the source tree: a constant
 * acceleration along x, `accel` in cm s^-2, applied to every free bead. */
#include <stdlib.h>

#include <jetspin/jetspin.h>

typedef struct drift {
	double a;
} drift;

static const js_param_decl params[] = {
    {"accel", JS_PT_DOUBLE, NULL, JS_DIM_ACCEL, 0, 0, 0, NULL,
     "constant acceleration along x"},
};

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	drift *d = malloc(sizeof *d);
	if (!d)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	d->a = host->param(p, "accel")->s;
	*self = d;
	return JS_OK;
}

static int accel(void *self, const js_eval *ev, js_state_view *d, size_t lo,
		 size_t hi)
{
	const drift *dr = self;
	(void)ev; /* a uniform force needs no geometry */
	for (size_t i = lo; i < hi; i++)
		d->vx[i] += dr->a;
	return JS_OK;
}

static void destroy(void *self)
{
	free(self);
}

/* Designated initialisers: public structs only grow at the end, so a
 * plugin written this way builds unchanged against later headers. */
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
    .name = "drift_force",
    .version = "1.0",
    .summary = "constant acceleration along x (out-of-tree test plugin)",
    .params = params,
    .nparams = JS_NPARAMS(params),
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
