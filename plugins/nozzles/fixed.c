/* fixed - the nozzle bead at rest at the origin (it carries velocity v_s,
 * the speed of the fluid leaving the needle), with optional insertion. */
#include <stdlib.h>

#include <jetspin/jetspin.h>

#include "insertion.h"

typedef struct fixed {
	const js_host *host;
	js_ctx *ctx;
	js_insertion ins;
} fixed;

static const js_param_decl params[] = {JS_INSERTION_PARAMS};

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	fixed *f = calloc(1, sizeof *f);
	if (!f)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	f->host = host;
	f->ctx = ctx;
	js_insertion_init(&f->ins, host, ctx, p);
	*self = f;
	return JS_OK;
}

static void motion(void *self, const js_eval *ev, js_state_view *d)
{
	(void)self; /* at rest: the core already cleared the nozzle row */
	(void)ev;
	(void)d;
}

static void constrain(void *self, const js_jet *jet, js_state_view *y)
{
	js_insertion_constrain(&((fixed *)self)->ins, jet, y);
}

static double blocked_charge(void *self, const js_eval *ev)
{
	return js_insertion_fade(&((fixed *)self)->ins, ev);
}

static int after_step(void *self, js_jet *jet, int *changed)
{
	fixed *f = self;
	return js_insertion_after_step(&f->ins, f->host, f->ctx, jet, changed);
}

static double event(void *self, const js_jet *jet)
{
	return js_insertion_event(&((fixed *)self)->ins, jet);
}

static void destroy(void *self)
{
	free(self);
}

static const js_nozzle_ops ops = {
    .create = create,
    .motion = motion,
    .constrain = constrain,
    .blocked_charge = blocked_charge,
    .after_step = after_step,
    .destroy = destroy,
    .event = event,
};

static const js_plugin plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_NOZZLE,
    .name = "fixed",
    .version = "1.0",
    .summary = "nozzle at rest at the origin, optional bead insertion",
    .params = params,
    .nparams = JS_NPARAMS(params),
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
