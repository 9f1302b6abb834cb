/* slow_setup - a test force whose create() takes `seconds` of wall time
 * (a stand-in for a long set-up: a large tree, a table) after writing the
 * file `marker`, so that a test can send a signal while the set-up runs
 * (tests/e2e/check_signals.py). It adds no force. The wait is a loop on
 * the clock, not one sleep, so that a signal does not cut it short: like
 * a computation, it finishes whatever arrives. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <time.h>

#include <jetspin/jetspin.h>

static const js_param_decl params[] = {
    {"seconds", JS_PT_DOUBLE, "1", JS_DIM_NONE, JS_PF_MIN | JS_PF_MAX, 0, 60,
     NULL, "wall time create() takes"},
    {"marker", JS_PT_STRING, NULL, JS_DIM_NONE, 0, 0, 0, NULL,
     "file written when create() starts"},
};

static double now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	const char *marker = host->param(p, "marker")->str;
	FILE *f = fopen(marker, "w");
	if (!f || fclose(f) != 0)
		return host->error(ctx, JS_ERR_IO, "cannot write %s", marker);
	double end = now() + host->param(p, "seconds")->d;
	while (now() < end) {
		struct timespec ts = {0, 10000000};
		nanosleep(&ts, NULL);
	}
	*self = NULL;
	return JS_OK;
}

static int accel(void *self, const js_eval *ev, js_state_view *d, size_t lo,
		 size_t hi)
{
	(void)self, (void)ev, (void)d, (void)lo, (void)hi;
	return JS_OK;
}

static void destroy(void *self)
{
	(void)self;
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
    .name = "slow_setup",
    .version = "1.0",
    .summary = "a create() that takes a while (signal test plugin)",
    .params = params,
    .nparams = JS_NPARAMS(params),
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
