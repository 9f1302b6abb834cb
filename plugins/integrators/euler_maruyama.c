/* euler_maruyama - Euler-Maruyama, fixed step: y <- y + h f(t, y) + b dW
 * with dW = sqrt(h) U1 on each velocity entry (the same U1 as platen for the
 * same seed and step, sde_common.h). Strong order 1 for the additive noise
 * of jetspin's forces (0.5 for noise that depends on the state); the
 * descriptor's `order` is twice the strong order, as for platen. One
 * evaluation per step: the cheap reference against which platen's three
 * pay off.
 */
#include <math.h>
#include <stdlib.h>

#include <jetspin/jetspin.h>

#include "sde_common.h"

enum { V_A, V_B, V_COUNT };

static void destroy(void *self_)
{
	sde_work *w = self_;
	if (!w)
		return;
	sde_work_free(w);
	free(w);
}

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **out)
{
	sde_work *w = calloc(1, sizeof *w);
	if (!w)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	int rc = sde_work_init(w, host, ctx, V_COUNT);
	if (rc != JS_OK) {
		free(w);
		return rc;
	}
	*out = w;
	return JS_OK;
}

static int step(void *self, js_system *sys, double t, double h, double *h_done,
		double *h_next)
{
	sde_work *w = self;
	const js_host *H = w->host;
	size_t size = H->sys_size(sys), n = H->sys_beads(sys);
	int rc = sde_work_fit(w, size, n);
	if (rc != JS_OK)
		return rc;
	double *y = H->sys_state(sys), *a = w->v[V_A], *b = w->v[V_B];
	const unsigned char *kinds = H->sys_kinds(sys);
	if ((rc = H->sys_rhs(sys, t, y, a)) != JS_OK ||
	    (rc = H->sys_noise(sys, t, y, b)) != JS_OK)
		return rc;
	H->sys_normals(sys, 0, w->g, 2 * (size_t)w->dim);
	const double sq = sqrt(h);
	for (size_t e = 0; e < size; e++) {
		long k = sde_wiener(w, e, n, kinds[e]);
		double noise = kinds[e] == JS_KIND_VELOCITY && k >= 0
				   ? b[e] * (sq * w->g[k])
				   : 0.0;
		y[e] += h * a[e] + noise;
	}
	H->sys_constrain(sys, y);
	*h_done = *h_next = h;
	return JS_OK;
}

static void reset(void *self)
{
	(void)self;
}

static const js_integrator_ops ops = {
    .order = 2,
    .flags = JS_INT_STOCHASTIC,
    .create = create,
    .step = step,
    .reset = reset,
    .destroy = destroy,
};

static const js_plugin plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_INTEGRATOR,
    .name = "euler_maruyama",
    .version = "1.0",
    .summary = "Euler-Maruyama, fixed step, strong order 1 for additive "
	       "noise (order 2 = twice the strong order)",
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
