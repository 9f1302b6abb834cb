/* euler - explicit Euler, first order: y <- y + h f(t, y). */
#include <jetspin/jetspin.h>

#include "rk_fixed.h"

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	return rk_work_create(host, ctx, 1, self);
}

static int step(void *self, js_system *sys, double t, double h, double *h_done,
		double *h_next)
{
	rk_work *w = self;
	const js_host *H = w->host;
	size_t n = H->sys_size(sys);
	int rc = rk_work_fit(w, n);
	double *y = H->sys_state(sys), *k1 = w->k[0];
	if (rc != JS_OK || (rc = H->sys_rhs(sys, t, y, k1)) != JS_OK)
		return rc;
	for (size_t i = 0; i < n; i++)
		y[i] += h * k1[i];
	H->sys_constrain(sys, y);
	*h_done = *h_next = h;
	return JS_OK;
}

static const js_integrator_ops ops = {
    .order = 1,
    .flags = 0,
    .create = create,
    .step = step,
    .reset = rk_work_reset,
    .destroy = rk_work_destroy,
};

static const js_plugin plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_INTEGRATOR,
    .name = "euler",
    .version = "1.0",
    .summary = "explicit Euler, fixed step, order 1",
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
