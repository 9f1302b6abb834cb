/* he21 - Heun-Euler 2(1) pair, adaptive: Heun's second-order solution
 * y + h/2 (k1 + k2), k1 = f(t, y), k2 = f(t + h, y + h k1), with the
 * forward Euler step y + h k1 embedded as the first-order estimate, so the
 * error estimate is h/2 (k2 - k1) = O(h^2). Two evaluations per accepted
 * step and no FSAL: the first stage is f at the step's start, evaluated
 * anew every step, so an event (a bead inserted, released or frozen) costs
 * no evaluation beyond its step. For loose tolerances (rtol 1e-2..1e-4)
 * where the events are the steps; the controller is in embedded.h. */
#include <jetspin/jetspin.h>

#include "embedded.h"

static const double c[2] = {0.0, 1.0};
static const double a[2 * 2] = {0.0, 0.0, 1.0, 0.0};
static const double b[2] = {0.5, 0.5};
/* b - b_hat with b_hat = 1, 0 (forward Euler) */
static const double e[2] = {-0.5, 0.5};

/* Heun's continuous extension, of order 2: y0 + h ((theta - theta^2/2) k1
 * + theta^2/2 k2); theta = 1 gives the step's end with the same sums. */
static void dense(const erk *w, double theta, double *y)
{
	const double *y0 = erk_y0(w);
	const double *k1 = erk_stage(w, 0), *k2 = erk_stage(w, 1);
	const double h = erk_h(w), b2 = 0.5 * theta * theta, b1 = theta - b2;
	if (theta == 1.0) {
		memcpy(y, erk_y1(w), w->size * sizeof *y);
		return;
	}
	for (size_t i = 0; i < w->size; i++) {
		double acc = 0.0;
		acc += b1 * k1[i];
		acc += b2 * k2[i];
		y[i] = y0[i] + h * acc;
	}
}

static const erk_tableau tableau = {.stages = 2,
				    .q = 2,
				    .c = c,
				    .a = a,
				    .b = b,
				    .e = e,
				    .fsal = 0,
				    .dense = dense};

ERK_INTEGRATOR_OPS(tableau, 2);

static const js_plugin plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_INTEGRATOR,
    .name = "he21",
    .version = "1.0",
    .summary = "Heun-Euler 2(1), adaptive step, order 2, no FSAL",
    .params = erk_params,
    .nparams = JS_NPARAMS(erk_params),
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
