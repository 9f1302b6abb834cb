/* heun - Heun's method (explicit trapezoid), fixed step, order 2:
 * k1 = f(t, y), k2 = f(t + h, y + h k1), y <- y + h/2 (k1 + k2). */
#include <jetspin/jetspin.h>

#include "rk_fixed.h"

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	return rk_work_create(host, ctx, 2, self);
}

static int step(void *self, js_system *sys, double t, double h, double *h_done,
		double *h_next)
{
	rk_work *w = self;
	const js_host *H = w->host;
	size_t n = H->sys_size(sys);
	int rc = rk_work_fit(w, n);
	if (rc != JS_OK)
		return rc;
	double *y = H->sys_state(sys), *k1 = w->k[0], *k2 = w->k[1],
	       *ys = w->ys;
	if ((rc = H->sys_rhs(sys, t, y, k1)) != JS_OK)
		return rc;
	for (size_t i = 0; i < n; i++)
		ys[i] = y[i] + h * k1[i];
	H->sys_constrain(sys, ys);
	if ((rc = H->sys_rhs(sys, t + h, ys, k2)) != JS_OK)
		return rc;
	const double h2 = 0.5 * h;
	for (size_t i = 0; i < n; i++)
		y[i] += h2 * (k1[i] + k2[i]);
	H->sys_constrain(sys, y);
	*h_done = *h_next = h;
	return JS_OK;
}

static const js_integrator_ops ops = {
    .order = 2,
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
    .name = "heun",
    .version = "1.0",
    .summary = "Heun's method (explicit trapezoid), fixed step, order 2",
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
