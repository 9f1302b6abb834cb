/* bs32 - Bogacki-Shampine 3(2) pair, adaptive, FSAL: third-order solution,
 * second-order error estimate, three new evaluations per accepted step
 * (Bogacki and Shampine, Appl. Math. Lett. 2 (1989) 321). Good at loose
 * tolerances (rtol 1e-3..1e-6); the controller is in embedded.h. */
#include <jetspin/jetspin.h>

#include "embedded.h"

static const double c[4] = {0.0, 1.0 / 2.0, 3.0 / 4.0, 1.0};
static const double a[4 * 4] = {
	0.0,	   0.0,	      0.0,	 0.0,
	1.0 / 2.0, 0.0,	      0.0,	 0.0,
	0.0,	   3.0 / 4.0, 0.0,	 0.0,
	2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0, 0.0,
};
static const double b[4] = {2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0, 0.0};
/* b - b_hat with b_hat = 7/24, 1/4, 1/3, 1/8 */
static const double e[4] = {-5.0 / 72.0, 1.0 / 12.0, 1.0 / 9.0, -1.0 / 8.0};

static const erk_tableau tableau = {4, 3, c, a, b, e};

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	return erk_create(host, ctx, p, &tableau, self);
}

static const js_integrator_ops ops = {
	.order = 3,
	.flags = JS_INT_ADAPTIVE,
	.create = create,
	.step = erk_step,
	.reset = erk_reset,
	.destroy = erk_destroy,
	.save = erk_save,
	.load = erk_load,
};

static const js_plugin plugin = {
	.abi_major = JS_ABI_MAJOR,
	.abi_minor = JS_ABI_MINOR,
	.abi_flags = JS_ABI_FLAGS,
	.kind = JS_PLUGIN_INTEGRATOR,
	.name = "bs32",
	.version = "1.0",
	.summary = "Bogacki-Shampine 3(2), adaptive step, FSAL, order 3",
	.params = erk_params,
	.nparams = JS_NPARAMS(erk_params),
	.ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
