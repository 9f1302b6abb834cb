/* bs32 - Bogacki-Shampine 3(2) pair, adaptive, FSAL: third-order solution,
 * second-order error estimate, three new evaluations per accepted step
 * (Bogacki and Shampine, Appl. Math. Lett. 2 (1989) 321). Good at loose
 * tolerances (rtol 1e-3..1e-6); the controller is in embedded.h. */
#include <jetspin/jetspin.h>

#include "embedded.h"

static const double c[4] = {0.0, 1.0 / 2.0, 3.0 / 4.0, 1.0};
static const double a[4 * 4] = {
    0.0, 0.0,	    0.0, 0.0, 1.0 / 2.0, 0.0,	    0.0,       0.0,
    0.0, 3.0 / 4.0, 0.0, 0.0, 2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0, 0.0,
};
static const double b[4] = {2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0, 0.0};
/* b - b_hat with b_hat = 7/24, 1/4, 1/3, 1/8 */
static const double e[4] = {-5.0 / 72.0, 1.0 / 12.0, 1.0 / 9.0, -1.0 / 8.0};

/* The cubic Hermite through both ends of the step and their derivatives,
 * the stages 0 and 3 (FSAL): bs32's own continuous extension, of the
 * method's order 3 (Bogacki and Shampine). */
static void dense(const erk *w, double theta, double *y)
{
	const double *y0 = erk_y0(w), *y1 = erk_y1(w);
	const double *f0 = erk_stage(w, 0), *f1 = erk_stage(w, 3);
	const double h = erk_h(w), u = 1.0 - theta;
	const double h00 = (1.0 + 2.0 * theta) * u * u, h01 = 1.0 - h00;
	const double h10 = h * theta * u * u, h11 = -h * theta * theta * u;
	for (size_t i = 0; i < w->size; i++)
		y[i] = h00 * y0[i] + h01 * y1[i] + h10 * f0[i] + h11 * f1[i];
}

static const erk_tableau tableau = {.stages = 4,
				    .q = 3,
				    .c = c,
				    .a = a,
				    .b = b,
				    .e = e,
				    .fsal = 1,
				    .dense = dense};

ERK_INTEGRATOR_OPS(tableau, 3);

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
