/* platen - explicit strong order 1.5 scheme for additive noise on the
 * velocities (Kloeden and Platen, Numerical Solution of SDEs, eq. 11.2.19;
 * the manual's integration schemes chapter). Fixed step. The descriptor's
 * `order` is twice the strong order (3 = 1.5), as for every stochastic
 * scheme here.
 *
 * With a = f(t, Y), b = noise(Y), sq = sqrt(h), per velocity entry
 * dW = sq U1 and dZ = sq^3 (U1 + U2/sqrt 3)/2 (U1, U2 independent standard
 * normals, sde_common.h):
 *
 *   manual (default): one pair of supporting values
 *     Y+- = Y + h a +- b sq,  a+- = f(t + h, Y+-),
 *     Y_new = Y + b dW + (a+ - a-) dZ/(2 sq) + h/4 (a+ + 2a + a-)
 *   on every entry, a position using the dZ of its own velocity (x' = v,
 *   so this is exact) and a stress none (it has no Wiener process of its
 *   own; the h/4 term still carries its second-order noise drift).
 *   a+- are taken at t + h: the scheme for the system augmented with time
 *   as a state (t' = 1, no noise) does that, and it keeps a time-dependent
 *   drift (AC field, rotating nozzle) at deterministic order 2.
 *   Strong order 1.5 when each velocity's drift depends on the noise of
 *   that velocity only. With couplings between noisy entries (the stress
 *   law's velocity difference, the drag's mixing of x, y, z) the lumped
 *   difference a+ - a- gives every coupling the entry's own dZ, and the
 *   strong order of the stress, and then of x and v, falls to 1.
 *
 *   directional: the same three evaluations along a random direction,
 *     Y+- = Y + h a +- s,  s = sqrt 3 b dZ / h  (on velocity entries),
 *     Y_new = Y + b dW + h/(2 sqrt 3) (a+ - a-) + h/4 (a+ + 2a + a-).
 *   (a+ - a-) h/(2 sqrt 3) = J b dZ to third order for every entry and
 *   every coupling, and E[s s^T] = h b b^T on the diagonal and 0 off it, so
 *   the h/4 term gives the Ito drift term h^2/4 sum_j b_j^2 f_jj in mean
 *   (its random part is a mean-zero O(h^2) local error). Stage values
 *   shifted along b I_(1,0)/h are the idea of Roessler's SRA schemes for
 *   additive noise (SIAM J. Numer. Anal. 48 (2010) 922); this symmetric
 *   two-point form is ours, and tests/test_integrators.c measures it:
 *   strong order 1.5 with any coupling, errors 3-12 times below manual's
 *   at the same cost on the test problems.
 *
 *   original: as version 1.21 applies it (spec §6.4): a+- = f(t, Y+-)
 *   (supporting values not constrained), the formula on velocities only,
 *   positions by Heun with the new velocities, x* = x + h a_x,
 *   a'_x = f(t + h, x*, v_new, s*), x_new = x + h/2 (a_x + a'_x), and stress
 *   by Heun at x_new: s_new = s + h/2 (a_s + f_s(t + h, x_new, v_new, s*)).
 *   Five evaluations per step; strong order 1: x_new carries
 *   b (dZ - h dW/2), of variance b^2 h^3/12, every step.
 *
 * On a linear drift every variant of order 1.5 shows 2 (the order-2 terms
 * b^2 f_vv I_(j,j,0) vanish); the test uses that with an exact reference.
 * Nozzle motion, frozen and blocked beads live in f and apply through it.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <jetspin/jetspin.h>

#include "sde_common.h"

enum { SCHEME_MANUAL, SCHEME_DIRECTIONAL, SCHEME_ORIGINAL };

enum { V_A, V_B, V_YP, V_YM, V_AP, V_AM, V_COUNT };

typedef struct platen {
	sde_work w;
	int scheme;
} platen;

static const js_param_decl params[] = {
    {"scheme", JS_PT_CHOICE, "manual", JS_DIM_NONE, 0, 0.0, 0.0,
     "manual|directional|original",
     "manual: the manual's formula on every entry, supporting values at "
     "t + h (3 evaluations; strong order 1.5 while no two noisy entries "
     "are coupled, 1 for the stress and for coupled velocities); "
     "directional: supporting values along sqrt(3) b dZ/h (3 evaluations, "
     "strong order 1.5 with any coupling); original: version 1.21, "
     "positions and stress by Heun with the new velocities (5 "
     "evaluations, strong order 1)"},
};

static void destroy(void *self_)
{
	platen *self = self_;
	if (!self)
		return;
	sde_work_free(&self->w);
	free(self);
}

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **out)
{
	const js_value *sc = host->param(p, "scheme");
	if (!sc || !sc->str)
		return JS_ERR_PLUGIN;
	platen *self = calloc(1, sizeof *self);
	if (!self)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	int rc = sde_work_init(&self->w, host, ctx, V_COUNT);
	if (rc != JS_OK) {
		free(self);
		return rc;
	}
	if (strcmp(sc->str, "directional") == 0)
		self->scheme = SCHEME_DIRECTIONAL;
	else if (strcmp(sc->str, "original") == 0)
		self->scheme = SCHEME_ORIGINAL;
	else
		self->scheme = SCHEME_MANUAL;
	*out = self;
	return JS_OK;
}

/* Supporting values Y +- (Y + h a) +- dir on velocity entries. */
static void support(size_t size, const unsigned char *kinds, const double *y,
		    const double *a, const double *dir, double h, double *yp,
		    double *ym)
{
	for (size_t e = 0; e < size; e++) {
		double base = y[e] + h * a[e];
		double d = kinds[e] == JS_KIND_VELOCITY ? dir[e] : 0.0;
		yp[e] = base + d;
		ym[e] = base - d;
	}
}

static int step_manual(platen *self, js_system *sys, double t, double h,
		       size_t size, size_t n)
{
	sde_work *w = &self->w;
	const js_host *H = w->host;
	double *y = H->sys_state(sys);
	const unsigned char *kinds = H->sys_kinds(sys);
	double *a = w->v[V_A], *b = w->v[V_B], *yp = w->v[V_YP],
	       *ym = w->v[V_YM], *ap = w->v[V_AP], *am = w->v[V_AM];
	const double *g = w->g;
	const double sq = sqrt(h), r3 = 1.0 / sqrt(3.0);
	int directional = self->scheme == SCHEME_DIRECTIONAL;
	/* yp holds the direction first, the supporting value after */
	for (size_t e = 0; e < size; e++) {
		long k = sde_wiener(w, e, n, kinds[e]);
		double d = 0.0;
		if (kinds[e] == JS_KIND_VELOCITY && k >= 0)
			d = directional ? (0.5 * sq * b[e]) *
					      (sqrt(3.0) * g[k] + g[k + 1])
					: b[e] * sq;
		yp[e] = d;
	}
	support(size, kinds, y, a, yp, h, yp, ym);
	H->sys_constrain(sys, yp);
	H->sys_constrain(sys, ym);
	int rc = H->sys_rhs(sys, t + h, yp, ap);
	if (rc == JS_OK)
		rc = H->sys_rhs(sys, t + h, ym, am);
	if (rc != JS_OK)
		return rc;
	const double h4 = 0.25 * h, hd = h / (2.0 * sqrt(3.0));
	for (size_t e = 0; e < size; e++) {
		long k = sde_wiener(w, e, n, kinds[e]);
		double noise = 0.0, diff;
		if (kinds[e] == JS_KIND_VELOCITY && k >= 0)
			noise = b[e] * (sq * g[k]);
		if (directional)
			diff = hd * (ap[e] - am[e]);
		else /* dZ/(2 sq) = h (U1 + U2/sqrt 3)/4 */
			diff = k >= 0 ? (ap[e] - am[e]) *
					    (h4 * (g[k] + r3 * g[k + 1]))
				      : 0.0;
		y[e] += (noise + diff) + h4 * ((ap[e] + 2.0 * a[e]) + am[e]);
	}
	H->sys_constrain(sys, y);
	return JS_OK;
}

static int step_original(platen *self, js_system *sys, double t, double h,
			 size_t size, size_t n)
{
	sde_work *w = &self->w;
	const js_host *H = w->host;
	double *y = H->sys_state(sys);
	const unsigned char *kinds = H->sys_kinds(sys);
	double *a = w->v[V_A], *b = w->v[V_B], *yp = w->v[V_YP],
	       *ym = w->v[V_YM], *ap = w->v[V_AP], *am = w->v[V_AM];
	const double *g = w->g;
	const double sq = sqrt(h), r3 = 1.0 / sqrt(3.0), h4 = 0.25 * h,
		     h2 = 0.5 * h;
	for (size_t e = 0; e < size; e++)
		ym[e] = b[e] * sq;
	support(size, kinds, y, a, ym, h, yp, ym);
	int rc = H->sys_rhs(sys, t, yp, ap);
	if (rc == JS_OK)
		rc = H->sys_rhs(sys, t, ym, am);
	if (rc != JS_OK)
		return rc;
	/* yp <- x*, v_new, s* */
	for (size_t e = 0; e < size; e++) {
		long k = sde_wiener(w, e, n, kinds[e]);
		if (kinds[e] == JS_KIND_VELOCITY && k >= 0)
			yp[e] =
			    y[e] + b[e] * (sq * g[k]) +
			    (ap[e] - am[e]) * (h4 * (g[k] + r3 * g[k + 1])) +
			    h4 * ((ap[e] + 2.0 * a[e]) + am[e]);
		else
			yp[e] = y[e] + h * a[e];
	}
	H->sys_constrain(sys, yp);
	if ((rc = H->sys_rhs(sys, t + h, yp, ap)) != JS_OK)
		return rc;
	/* ym <- x_new, v_new, s* */
	for (size_t e = 0; e < size; e++)
		ym[e] = kinds[e] == JS_KIND_POSITION
			    ? y[e] + h2 * (a[e] + ap[e])
			    : yp[e];
	H->sys_constrain(sys, ym);
	if ((rc = H->sys_rhs(sys, t + h, ym, am)) != JS_OK)
		return rc;
	for (size_t e = 0; e < size; e++)
		y[e] = kinds[e] >= JS_KIND_STRESS ? y[e] + h2 * (a[e] + am[e])
						  : ym[e];
	H->sys_constrain(sys, y);
	return JS_OK;
}

static int step(void *self_, js_system *sys, double t, double h, double *h_done,
		double *h_next)
{
	platen *self = self_;
	sde_work *w = &self->w;
	const js_host *H = w->host;
	size_t size = H->sys_size(sys), n = H->sys_beads(sys);
	int rc = sde_work_fit(w, size, n);
	if (rc != JS_OK)
		return rc;
	double *y = H->sys_state(sys);
	if ((rc = H->sys_rhs(sys, t, y, w->v[V_A])) != JS_OK ||
	    (rc = H->sys_noise(sys, t, y, w->v[V_B])) != JS_OK)
		return rc;
	H->sys_normals(sys, 0, w->g, 2 * (size_t)w->dim);
	rc = self->scheme == SCHEME_ORIGINAL
		 ? step_original(self, sys, t, h, size, n)
		 : step_manual(self, sys, t, h, size, n);
	if (rc != JS_OK)
		return rc;
	*h_done = *h_next = h;
	return JS_OK;
}

/* The scheme is one-step: nothing cached survives a step. */
static void reset(void *self)
{
	(void)self;
}

static const js_integrator_ops ops = {
    .order = 3,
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
    .name = "platen",
    .version = "1.0",
    .summary = "Platen's explicit scheme for additive noise, fixed step, "
	       "strong order 1.5 (order 3 = twice the strong order)",
    .params = params,
    .nparams = JS_NPARAMS(params),
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
