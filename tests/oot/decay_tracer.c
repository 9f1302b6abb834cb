/* decay_tracer - a test plugin built outside the source tree that owns
 * per-bead state: an extensive tracer decaying as dc/dt = -k c, the
 * element's age (da/dt = 1, intensive) and a carried, intensive tag. So
 * c = c0 exp(-k a) on every bead whatever its history (insertion,
 * release, freezing: the core stops both rates together), and a remesh
 * conserves the sum of c. It adds no force. */
#include <math.h>
#include <stdlib.h>

#include <jetspin/jetspin.h>

typedef struct tracer {
	double k; /* internal rate */
	js_bead_comp c, age;
} tracer;

static const js_param_decl params[] = {
    {"rate", JS_PT_DOUBLE, NULL, JS_DIM_RATE, JS_PF_MIN, 0, 0, NULL,
     "decay rate k of the tracer"},
    {"initial", JS_PT_DOUBLE, "1", JS_DIM_NONE, 0, 0, 0, NULL,
     "tracer c0 of every new bead"},
    {"tag", JS_PT_DOUBLE, "1", JS_DIM_NONE, 0, 0, 0, NULL,
     "carried value of every new bead"},
};

static const js_bead_decl beads[] = {
    {.name = "tracer",
     .dim = JS_DIM_NONE,
     .flags = JS_BEAD_INTEGRATED | JS_BEAD_EXTENSIVE,
     .initial = 1.0,
     .doc = "decaying tracer"},
    {.name = "age",
     .dim = JS_DIM_TIME,
     .flags = JS_BEAD_INTEGRATED,
     .initial = 0.0,
     .doc = "time since the bead was made"},
    {.name = "tag",
     .dim = JS_DIM_NONE,
     .flags = 0,
     .initial = 1.0,
     .doc = "a carried constant"},
};

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	tracer *t = calloc(1, sizeof *t);
	if (!t)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	*self = t;
	t->k = host->param(p, "rate")->s;
	js_bead_comp tag;
	int rc = host->bead_find(ctx, "tracer", &t->c);
	if (rc == JS_OK)
		rc = host->bead_find(ctx, "age", &t->age);
	if (rc == JS_OK)
		rc = host->bead_find(ctx, "tag", &tag);
	if (rc == JS_OK)
		rc = host->bead_set_initial(ctx, t->c,
					    host->param(p, "initial")->s);
	if (rc == JS_OK)
		rc = host->bead_set_initial(ctx, tag, host->param(p, "tag")->s);
	return rc;
}

static int accel(void *self, const js_eval *ev, js_state_view *d, size_t lo,
		 size_t hi)
{
	const tracer *t = self;
	const double *c = js_bead_stage(&ev->s, t->c);
	double *dc = js_bead_rate(d, t->c), *da = js_bead_rate(d, t->age);
	for (size_t i = lo; i < hi; i++) {
		dc[i] = -t->k * c[i];
		da[i] = 1.0;
	}
	return JS_OK;
}

static void destroy(void *self)
{
	free(self);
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
    .name = "decay_tracer",
    .version = "1.0",
    .summary = "per-bead tracer dc/dt = -k c, age and tag (test plugin)",
    .params = params,
    .nparams = JS_NPARAMS(params),
    .ops = &ops,
    .beads = beads,
    .nbeads = sizeof beads / sizeof beads[0],
};

JS_PLUGIN_MODULE(&plugin)
