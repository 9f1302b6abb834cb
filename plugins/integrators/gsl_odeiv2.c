/* gsl_odeiv2 - the GSL ODE steppers (gsl_odeiv2) behind jetspin's
 * integrator interface, adaptive: gsl_odeiv2_evolve_apply with the standard
 * control (|err_i| <= atol + rtol |y_i|, max norm), one accepted GSL step per
 * step() call, rejected tries retried inside GSL.
 *
 * Implicit steppers (rk1imp, rk2imp, rk4imp, bsimp, msbdf) need the
 * Jacobian: it is built by forward differences over the rhs, one column per
 * state entry, so one Jacobian costs size + 2 rhs evaluations and size^2
 * doubles (size = 7 beads in 3-D): fine for a jet of tens of beads, not for
 * thousands. The explicit steppers never ask for it.
 *
 * GSL cannot apply the nozzle's constraint to its stages, so the
 * right-hand side is evaluated on a constrained copy of each stage state
 * (as bs32 and dp54 constrain theirs: the held bead, placed l_step from the
 * nozzle towards the bead ahead, moves with that bead within the step), and
 * each accepted state is constrained too; a multistep stepper (msadams,
 * msbdf) restarts when that moved the state. Evaluated on GSL's
 * unconstrained stages instead, the other beads felt a held bead that drifted
 * through the step, and the error stopped falling with the tolerance (case
 * 3, rk8pd: yz 6e-3 at rtol 1e-9). GSL objects follow the jet: they are
 * re-allocated when the state size changes and reset by reset(). GSL's error
 * handler (which aborts by default) is switched off around each GSL call
 * and restored afterwards.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <jetspin/jetspin.h>

typedef struct method {
	const char *name;
	const gsl_odeiv2_step_type *const *type;
} method;

static const method methods[] = {
    {"rkf45", &gsl_odeiv2_step_rkf45},	 {"rkck", &gsl_odeiv2_step_rkck},
    {"rk8pd", &gsl_odeiv2_step_rk8pd},	 {"rk2", &gsl_odeiv2_step_rk2},
    {"rk4", &gsl_odeiv2_step_rk4},	 {"rk1imp", &gsl_odeiv2_step_rk1imp},
    {"rk2imp", &gsl_odeiv2_step_rk2imp}, {"rk4imp", &gsl_odeiv2_step_rk4imp},
    {"bsimp", &gsl_odeiv2_step_bsimp},	 {"msadams", &gsl_odeiv2_step_msadams},
    {"msbdf", &gsl_odeiv2_step_msbdf},
};

typedef struct gsl_int {
	const js_host *host;
	js_ctx *ctx;
	const gsl_odeiv2_step_type *type;
	const char *name;
	double rtol, atol, h_min, h_max, t0;
	js_system *sys; /* of the current step, for the callbacks */
	int rc;		/* first jetspin error seen inside a callback */
	size_t size;
	gsl_odeiv2_system gsys;
	gsl_odeiv2_driver *drv;
	int fresh;	 /* drv reset since its last step */
	double *yw;	 /* GSL's copy of the state: the jet's stays untouched
			    until a step succeeds */
	double *yc;	 /* the constrained copy of a stage state */
	double *f0, *yj; /* Jacobian work */
	double h_prop;
	unsigned long long naccept, nreject, njac;
} gsl_int;

static const js_param_decl params[] = {
    {"method", JS_PT_CHOICE, "rkf45", JS_DIM_NONE, 0, 0.0, 0.0,
     "rkf45|rkck|rk8pd|rk2|rk4|rk1imp|rk2imp|rk4imp|bsimp|msadams|msbdf",
     "GSL stepper; rk1imp, rk2imp, rk4imp, bsimp and msbdf use a Jacobian "
     "by finite differences (size + 2 rhs evaluations each: small jets "
     "only)"},
    {"rtol", JS_PT_DOUBLE, "1e-6", JS_DIM_NONE, JS_PF_MIN, 0.0, 0.0, NULL,
     "relative tolerance (GSL eps_rel)"},
    {"atol", JS_PT_DOUBLE, "1e-9", JS_DIM_NONE, JS_PF_MIN, 0.0, 0.0, NULL,
     "absolute tolerance in internal units (GSL eps_abs)"},
    {"h_min", JS_PT_DOUBLE, "", JS_DIM_TIME, JS_PF_MIN, 0.0, 0.0, NULL,
     "smallest step: a proposal below it stops the run (default: none)"},
    {"h_max", JS_PT_DOUBLE, "", JS_DIM_TIME, JS_PF_MIN | JS_PF_MIN_OPEN, 0.0,
     0.0, NULL, "largest step (default: none)"},
};

static int func(double t, const double y[], double dydt[], void *params_)
{
	gsl_int *g = params_;
	memcpy(g->yc, y, g->size * sizeof *y);
	g->host->sys_constrain(g->sys, g->yc);
	int rc = g->host->sys_rhs(g->sys, t, g->yc, dydt);
	if (rc != JS_OK) {
		if (g->rc == JS_OK)
			g->rc = rc;
		return GSL_EBADFUNC;
	}
	return GSL_SUCCESS;
}

/* Forward differences, column j from a step in y_j scaled to its size. */
static int jac(double t, const double y[], double *dfdy, double dfdt[],
	       void *params_)
{
	gsl_int *g = params_;
	size_t n = g->size;
	const double r = sqrt(DBL_EPSILON);
	g->njac++;
	if (func(t, y, g->f0, g) != GSL_SUCCESS)
		return GSL_EBADFUNC;
	memcpy(g->yj, y, n * sizeof *y);
	for (size_t j = 0; j < n; j++) {
		double d = r * fmax(fabs(y[j]), 1.0);
		double yd = y[j] + d;
		d = yd - y[j]; /* the step actually representable */
		g->yj[j] = yd;
		/* dfdt is free until the end: use it for the column */
		if (func(t, g->yj, dfdt, g) != GSL_SUCCESS)
			return GSL_EBADFUNC;
		for (size_t i = 0; i < n; i++)
			dfdy[i * n + j] = (dfdt[i] - g->f0[i]) / d;
		g->yj[j] = y[j];
	}
	double dt = r * fmax(fabs(t), 1.0);
	if (func(t + dt, y, dfdt, g) != GSL_SUCCESS)
		return GSL_EBADFUNC;
	for (size_t i = 0; i < n; i++)
		dfdt[i] = (dfdt[i] - g->f0[i]) / dt;
	return GSL_SUCCESS;
}

static void free_gsl(gsl_int *g)
{
	if (g->drv)
		gsl_odeiv2_driver_free(g->drv);
	g->drv = NULL;
	free(g->yw);
	free(g->f0);
	free(g->yj);
	free(g->yc);
	g->yw = g->f0 = g->yj = g->yc = NULL;
	g->size = 0;
}

static void destroy(void *self)
{
	gsl_int *g = self;
	if (!g)
		return;
	free_gsl(g);
	free(g);
}

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **out)
{
	const js_value *m = host->param(p, "method");
	const js_value *rt = host->param(p, "rtol");
	const js_value *at = host->param(p, "atol");
	const js_value *hmin = host->param(p, "h_min");
	const js_value *hmax = host->param(p, "h_max");
	if (!m || !m->str || !rt || !at || !hmin || !hmax)
		return JS_ERR_PLUGIN;
	const method *mt = NULL;
	for (size_t i = 0; i < sizeof methods / sizeof methods[0]; i++)
		if (strcmp(methods[i].name, m->str) == 0)
			mt = &methods[i];
	if (!mt)
		return host->error(ctx, JS_ERR_CONFIG, "unknown method '%s'",
				   m->str);
	if (!(rt->s > 0.0) && !(at->s > 0.0))
		return host->error(ctx, JS_ERR_CONFIG,
				   "rtol and atol are both 0; expected at "
				   "least one > 0");
	gsl_int *g = calloc(1, sizeof *g);
	if (!g)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	g->host = host;
	g->ctx = ctx;
	g->type = *mt->type;
	g->name = mt->name;
	g->rtol = rt->s;
	g->atol = at->s;
	g->h_min = hmin->set ? hmin->s : 0.0;
	g->h_max = hmax->set ? hmax->s : 0.0;
	g->t0 = host->units(ctx)->t0;
	*out = g;
	return JS_OK;
}

/* GSL objects for a state of `size` entries, first step h. */
static int alloc_gsl(gsl_int *g, size_t size, double h)
{
	free_gsl(g);
	g->yw = malloc(size * sizeof *g->yw);
	g->f0 = malloc(size * sizeof *g->f0);
	g->yj = malloc(size * sizeof *g->yj);
	g->yc = malloc(size * sizeof *g->yc);
	if (!g->yw || !g->f0 || !g->yj || !g->yc) {
		free_gsl(g);
		return g->host->error(g->ctx, JS_ERR_NOMEM, "out of memory");
	}
	g->gsys.function = func;
	g->gsys.jacobian = jac;
	g->gsys.dimension = size;
	g->gsys.params = g;
	gsl_error_handler_t *old = gsl_set_error_handler_off();
	g->drv = gsl_odeiv2_driver_alloc_standard_new(
	    &g->gsys, g->type, h, g->atol, g->rtol, 1.0, 0.0);
	gsl_set_error_handler(old);
	if (!g->drv) {
		free_gsl(g);
		return g->host->error(g->ctx, JS_ERR_NOMEM,
				      "cannot allocate the GSL %s stepper for "
				      "%zu equations",
				      g->name, size);
	}
	g->size = size;
	g->fresh = 1;
	return JS_OK;
}

static void restart(gsl_int *g)
{
	if (g->drv && !g->fresh) {
		gsl_error_handler_t *old = gsl_set_error_handler_off();
		gsl_odeiv2_driver_reset(g->drv);
		gsl_set_error_handler(old);
	}
	g->fresh = 1;
}

static int step(void *self, js_system *sys, double t, double h_lim,
		double *h_done, double *h_next)
{
	gsl_int *g = self;
	const js_host *H = g->host;
	size_t size = H->sys_size(sys);
	double *y = H->sys_state(sys);
	double h = g->h_prop > 0.0 ? g->h_prop : h_lim;
	if (g->h_max > 0.0)
		h = fmin(h, g->h_max);
	int rc;
	if (!(t + h_lim > t)) {
		/* shorter than the resolution of t: GSL would refuse it */
		*h_done = h_lim;
		*h_next = h;
		return JS_OK;
	}
	if (!g->drv || size != g->size) {
		if ((rc = alloc_gsl(g, size, h)) != JS_OK)
			return rc;
	} else if (memcmp(y, g->yw, size * sizeof *y) != 0) {
		/* the state is not the one GSL left: its history is stale */
		restart(g);
	}
	memcpy(g->yw, y, size * sizeof *y);
	g->sys = sys;
	g->rc = JS_OK;
	double tl = t, t1 = t + h_lim;
	gsl_odeiv2_evolve *ev = g->drv->e;
	unsigned long fails = ev->failed_steps;
	gsl_error_handler_t *old = gsl_set_error_handler_off();
	int st = gsl_odeiv2_evolve_apply(ev, g->drv->c, g->drv->s, &g->gsys,
					 &tl, t1, &h, g->yw);
	gsl_set_error_handler(old);
	g->fresh = 0;
	g->nreject += ev->failed_steps - fails;
	if (st != GSL_SUCCESS || !(tl > t)) {
		/* the jet's state is untouched; GSL's copy is not */
		memcpy(g->yw, y, size * sizeof *y);
		restart(g);
		if (g->rc != JS_OK)
			return g->rc;
		return H->error(g->ctx, JS_ERR_UNSTABLE,
				"GSL %s failed at t = %g s (step %g s): %s; "
				"loosen rtol/atol or choose another method",
				g->name, t * g->t0, h * g->t0,
				gsl_strerror(st));
	}
	/* A step GSL shrank below h_min (not one cut short to end at t1)
	 * stops the run before it changes the state. */
	if (g->h_min > 0.0 && tl < t1 && tl - t < g->h_min) {
		memcpy(g->yw, y, size * sizeof *y);
		restart(g);
		return H->error(g->ctx, JS_ERR_UNSTABLE,
				"step size %g s below h_min (%g s) at t = %g "
				"s; loosen rtol/atol, lower h_min or look for "
				"a singularity of the model there",
				(tl - t) * g->t0, g->h_min * g->t0, t * g->t0);
	}
	if (g->h_max > 0.0)
		h = fmin(h, g->h_max);
	memcpy(y, g->yw, size * sizeof *y);
	H->sys_constrain(sys, y);
	if (memcmp(y, g->yw, size * sizeof *y) != 0) {
		memcpy(g->yw, y, size * sizeof *y);
		restart(g);
	}
	g->naccept++;
	*h_done = tl - t;
	*h_next = h;
	g->h_prop = h;
	return JS_OK;
}

static void reset(void *self)
{
	restart(self);
}

/* The proposed step and the counts. GSL's own history is not saved: the
 * driver is reset at a restart, exact for the one-step methods (rk*), not
 * for the multistep ones (msadams, msbdf), which restart their history. */
static int save(void *self, js_ckpt *ck)
{
	const gsl_int *g = self;
	unsigned long long u[2] = {g->naccept, g->nreject};
	int rc = g->host->ckpt_write(ck, &g->h_prop, sizeof g->h_prop);
	return rc == JS_OK ? g->host->ckpt_write(ck, u, sizeof u) : rc;
}

static int load(void *self, js_ckpt *ck)
{
	gsl_int *g = self;
	unsigned long long u[2];
	int rc = g->host->ckpt_read(ck, &g->h_prop, sizeof g->h_prop);
	if (rc == JS_OK)
		rc = g->host->ckpt_read(ck, u, sizeof u);
	g->naccept = u[0];
	g->nreject = u[1];
	return rc;
}

/* order 0: it is the chosen method's (1 for rk1imp .. 8 for rk8pd) */
static const js_integrator_ops ops = {
    .order = 0,
    .flags = JS_INT_ADAPTIVE,
    .create = create,
    .step = step,
    .reset = reset,
    .destroy = destroy,
    .save = save,
    .load = load,
};

static const js_plugin plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_INTEGRATOR,
    .name = "gsl_odeiv2",
    .version = "1.0",
    .summary = "GSL ODE steppers (rkf45, rk8pd, msbdf, ...), adaptive step",
    .params = params,
    .nparams = JS_NPARAMS(params),
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
