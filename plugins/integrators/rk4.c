/* rk4 - the classical fourth-order Runge-Kutta scheme, fixed step.
 * (Versions 1.00 and 1.20 of the original used wrong stage offsets in 3-D;
 * this is the textbook scheme, as version 1.21.) */
#include <jetspin/jetspin.h>

#include "rk_fixed.h"

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	return rk_work_create(host, ctx, 4, self);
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
	double *y = H->sys_state(sys), *ys = w->ys;
	double *k1 = w->k[0], *k2 = w->k[1], *k3 = w->k[2], *k4 = w->k[3];
	const double h2 = 0.5 * h;
	if ((rc = H->sys_rhs(sys, t, y, k1)) != JS_OK)
		return rc;
	for (size_t i = 0; i < n; i++)
		ys[i] = y[i] + h2 * k1[i];
	H->sys_constrain(sys, ys);
	if ((rc = H->sys_rhs(sys, t + h2, ys, k2)) != JS_OK)
		return rc;
	for (size_t i = 0; i < n; i++)
		ys[i] = y[i] + h2 * k2[i];
	H->sys_constrain(sys, ys);
	if ((rc = H->sys_rhs(sys, t + h2, ys, k3)) != JS_OK)
		return rc;
	for (size_t i = 0; i < n; i++)
		ys[i] = y[i] + h * k3[i];
	H->sys_constrain(sys, ys);
	if ((rc = H->sys_rhs(sys, t + h, ys, k4)) != JS_OK)
		return rc;
	const double h6 = h / 6.0;
	for (size_t i = 0; i < n; i++)
		y[i] += h6 * ((k1[i] + 2.0 * (k2[i] + k3[i])) + k4[i]);
	H->sys_constrain(sys, y);
	*h_done = *h_next = h;
	return JS_OK;
}

static const js_integrator_ops ops = {
    .order = 4,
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
    .name = "rk4",
    .version = "1.0",
    .summary = "classical Runge-Kutta, fixed step, order 4",
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
