/* dp54 - Dormand-Prince 5(4) pair, adaptive, FSAL: fifth-order solution,
 * fourth-order error estimate, six new evaluations per accepted step
 * (Dormand and Prince, J. Comput. Appl. Math. 6 (1980) 19; the coefficients
 * of Hairer, Norsett and Wanner, Solving ODEs I, table II.5.2). Good at
 * tight tolerances (rtol 1e-6..1e-10); the controller is in embedded.h. */
#include <jetspin/jetspin.h>

#include "embedded.h"

static const double c[7] = {0.0,       1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0,
			    8.0 / 9.0, 1.0,	  1.0};
static const double a[7 * 7] = {
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    1.0 / 5.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    3.0 / 40.0,
    9.0 / 40.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    44.0 / 45.0,
    -56.0 / 15.0,
    32.0 / 9.0,
    0.0,
    0.0,
    0.0,
    0.0,
    19372.0 / 6561.0,
    -25360.0 / 2187.0,
    64448.0 / 6561.0,
    -212.0 / 729.0,
    0.0,
    0.0,
    0.0,
    9017.0 / 3168.0,
    -355.0 / 33.0,
    46732.0 / 5247.0,
    49.0 / 176.0,
    -5103.0 / 18656.0,
    0.0,
    0.0,
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
};
static const double b[7] = {
    35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0,
    11.0 / 84.0,  0.0};
/* b - b_hat with b_hat = 5179/57600, 0, 7571/16695, 393/640,
 * -92097/339200, 187/2100, 1/40 */
static const double e[7] = {
    71.0 / 57600.0,	 0.0,	       -71.0 / 16695.0, 71.0 / 1920.0,
    -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0};

/* The continuous extension of order 4 of Hairer, Norsett and Wanner
 * (Solving ODEs I, II.6, their code dopri5's contd5):
 * y(theta) = y0 + theta (r1 + (1 - theta) (r2 + theta (r3 + (1 - theta) r4)))
 * with r1 = y1 - y0, r2 = h f0 - r1, r3 = r1 - h f1 - r2 and r4 = h sum d_i
 * k_i. Checked against steps of theta h (tests/test_integrators.c). */
static const double d[7] = {
    -12715105075.0 / 11282082432.0,  0.0,
    87487479700.0 / 32700410799.0,   -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0, -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
};

static void dense(const erk *w, double theta, double *y)
{
	const double *y0 = erk_y0(w), *y1 = erk_y1(w);
	const double *k[7];
	for (int i = 0; i < 7; i++)
		k[i] = erk_stage(w, i);
	const double h = erk_h(w), u = 1.0 - theta;
	for (size_t i = 0; i < w->size; i++) {
		double r1 = y1[i] - y0[i], r2 = h * k[0][i] - r1;
		double r3 = r1 - h * k[6][i] - r2;
		double r4 =
		    h * (d[0] * k[0][i] + d[2] * k[2][i] + d[3] * k[3][i] +
			 d[4] * k[4][i] + d[5] * k[5][i] + d[6] * k[6][i]);
		y[i] = y0[i] + theta * (r1 + u * (r2 + theta * (r3 + u * r4)));
	}
}

static const erk_tableau tableau = {.stages = 7,
				    .q = 5,
				    .c = c,
				    .a = a,
				    .b = b,
				    .e = e,
				    .fsal = 1,
				    .dense = dense};

ERK_INTEGRATOR_OPS(tableau, 5);

static const js_plugin plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_INTEGRATOR,
    .name = "dp54",
    .version = "1.0",
    .summary = "Dormand-Prince 5(4), adaptive step, FSAL, order 5",
    .params = erk_params,
    .nparams = JS_NPARAMS(erk_params),
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
