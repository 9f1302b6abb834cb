/* static_field - the applied field between nozzle and collector: a uniform
 * field s(t) V0/h along x, the manual's f_el = q V0/h x (s = 1), or one of
 * version 1.21's switched fields: a square wave (type 1: s = 1 while
 * sin(2 pi f t) > 0, 1/2 at the switch, 0 otherwise) or a square wave
 * filtered by an RC circuit of time constant tau (type 2). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <jetspin/jetspin.h>

typedef struct field {
	double phi;  /* Phi = q0 V0 mu^2 / (h L0 m0 G^2) */
	int type;
	double freq; /* internal */
	double tau;  /* internal */
	double V;    /* the potential as given, statV (print key v) */
} field;

static const js_param_decl params[] = {
	{"potential", JS_PT_DOUBLE, "0", JS_DIM_POTENTIAL, 0, 0, 0, NULL,
	 "potential V0 applied between the nozzle and the collector"},
	{"type", JS_PT_INT, "0", JS_DIM_NONE, JS_PF_MIN | JS_PF_MAX, 0, 2, NULL,
	 "0: constant; 1: square wave; 2: RC-filtered square wave "
	 "(version 1.21)"},
	{"frequency", JS_PT_DOUBLE, "", JS_DIM_RATE, JS_PF_MIN | JS_PF_MIN_OPEN,
	 0, 0, NULL, "frequency f of the square wave (Hz), types 1 and 2"},
	{"rise_time", JS_PT_DOUBLE, "", JS_DIM_TIME, JS_PF_MIN | JS_PF_MIN_OPEN,
	 0, 0, NULL, "RC time constant of the filtered wave, type 2"},
};

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	field *f = calloc(1, sizeof *f);
	if (!f)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	const js_units *u = host->units(ctx);
	const js_value *pv = host->param(p, "potential");
	double V = pv->d;
	f->V = V;
	/* 1000 statV is 300 kV, beyond any electrospinning set-up: a value in
	 * volts, most likely (9 kV is 30.02 statV) */
	if (fabs(V) > 1000.0)
		host->warn(ctx,
			   "%s%s%.0d: potential = %g statV is %g kV, not a "
			   "plausible value; if it is in volts, write %.10g "
			   "(statV, the CGS unit: 1 statV = 299.792458 V)",
			   pv->file, pv->line ? ":" : "", pv->line, V,
			   V * 0.299792458, V / 299.792458);
	/* evaluation order of the original, so the logs agree digit for digit */
	f->phi = ((u->q0 * V) * (u->mu * u->mu)) /
		 (((u->h * u->L0) * u->m0) * (u->G * u->G));
	host->report_group(ctx, "Phi", f->phi, NAN);
	f->type = (int)host->param(p, "type")->i;
	const js_value *fr = host->param(p, "frequency");
	const js_value *rt = host->param(p, "rise_time");
	*self = f;
	if (f->type >= 1 && !fr->set)
		return host->error(ctx, JS_ERR_CONFIG,
				   "type %d needs frequency (Hz)", f->type);
	if (f->type == 2 && !rt->set)
		return host->error(ctx, JS_ERR_CONFIG,
				   "type 2 needs rise_time (s)");
	f->freq = fr->set ? fr->s : 0.0;
	f->tau = rt->set ? rt->s : 0.0;
	return JS_OK;
}

static double shape(const field *f, double t)
{
	if (f->type == 0)
		return 1.0;
	double phase = 2.0 * M_PI * f->freq * t, s = sin(phase);
	if (f->type == 1)
		return s > 0.0 ? 1.0 : s == 0.0 ? 0.5 : 0.0;
	/* time since the last switch, within the period */
	double psi = fmod(phase, 2.0 * M_PI) / (2.0 * M_PI * f->freq);
	double half = 0.5 / f->freq;
	if (s > 0.0)
		return 1.0 - exp(-psi / f->tau);
	if (s == 0.0)
		return 0.0;
	return exp(-(psi - half) / f->tau);
}

static int accel(void *self, const js_eval *ev, js_state_view *d, size_t lo,
		 size_t hi)
{
	const field *f = self;
	double phi = shape(f, ev->t) * f->phi;
	for (size_t i = lo; i < hi; i++)
		d->vx[i] += (ev->q[i] / ev->m[i]) * phi;
	return JS_OK;
}

static void destroy(void *self)
{
	free(self);
}

/* print key v: the applied potential V0 (its amplitude for types 1, 2) */
static int observe(void *self, const char *key, double *value)
{
	const field *f = self;
	if (strcmp(key, "v") != 0)
		return 0;
	*value = f->V;
	return 1;
}

static const js_force_ops ops = {
	.needs = 0,
	.create = create,
	.accel = accel,
	.noise = NULL,
	.destroy = destroy,
	.observe = observe,
};

static const js_plugin plugin = {
	.abi_major = JS_ABI_MAJOR,
	.abi_minor = JS_ABI_MINOR,
	.abi_flags = JS_ABI_FLAGS,
	.kind = JS_PLUGIN_FORCE,
	.name = "static_field",
	.version = "1.0",
	.summary = "uniform static electric field V0/h along x",
	.params = params,
	.nparams = JS_NPARAMS(params),
	.ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
