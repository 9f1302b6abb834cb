/* static_field - the applied field between nozzle and collector: a uniform
 * field s(t) V0/h along x, the manual's f_el = q V0/h x (s = 1), or one of
 * version 1.21's switched fields: a square wave (type 1: s = 1 while
 * sin(2 pi f t + phase) > 0, 1/2 at the switch, 0 otherwise) or a square
 * wave filtered by an RC circuit of time constant tau (type 2); or the
 * development line's orthogonal rotating field (type 3, 3-D only):
 * E = (V0/h, (Vy/h) cos(2 pi f t + phase), (Vz/h) sin(2 pi f t + phase)). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <jetspin/jetspin.h>

typedef struct field {
	double phi;	     /* Phi = q0 V0 mu^2 / (h L0 m0 G^2) */
	double phi_y, phi_z; /* the same of Vy and Vz (type 3) */
	int type;
	double freq;  /* internal */
	double tau;   /* internal */
	double phase; /* rad */
	double V;     /* the potential as given, statV (print key v) */
} field;

static const js_param_decl params[] = {
    {"potential", JS_PT_DOUBLE, "0", JS_DIM_POTENTIAL, 0, 0, 0, NULL,
     "potential V0 applied between the nozzle and the collector (the x "
     "component Vx of the potential vector)"},
    {"type", JS_PT_INT, "0", JS_DIM_NONE, JS_PF_MIN | JS_PF_MAX, 0, 3, NULL,
     "0: constant; 1: square wave; 2: RC-filtered square wave "
     "(version 1.21); 3: orthogonal rotating field (3-D only; "
     "development line)"},
    {"frequency", JS_PT_DOUBLE, "", JS_DIM_RATE, JS_PF_MIN | JS_PF_MIN_OPEN, 0,
     0, NULL, "frequency f of the waveform (Hz), types 1, 2 and 3"},
    {"rise_time", JS_PT_DOUBLE, "", JS_DIM_TIME, JS_PF_MIN | JS_PF_MIN_OPEN, 0,
     0, NULL, "RC time constant of the filtered wave, type 2"},
    {"phase", JS_PT_DOUBLE, "0", JS_DIM_NONE, 0, 0, 0, NULL,
     "phase of the waveform, rad: sin(2 pi f t + phase) switches types 1 "
     "and 2, cos and sin of 2 pi f t + phase turn the field of type 3"},
    {"potential_y", JS_PT_DOUBLE, "0", JS_DIM_POTENTIAL, 0, 0, 0, NULL,
     "y component Vy of the potential vector: E_y = (Vy/h) cos(2 pi f t + "
     "phase), type 3 only"},
    {"potential_z", JS_PT_DOUBLE, "0", JS_DIM_POTENTIAL, 0, 0, 0, NULL,
     "z component Vz of the potential vector: E_z = (Vz/h) sin(2 pi f t + "
     "phase), type 3 only"},
};

/* q0 V mu^2 / (h L0 m0 G^2), in the original's evaluation order, so that
 * the logs agree digit for digit */
static double scaled(const js_units *u, double V)
{
	return ((u->q0 * V) * (u->mu * u->mu)) /
	       (((u->h * u->L0) * u->m0) * (u->G * u->G));
}

/* The keys that only some types read: refused where they would be
 * ignored, so that a config never says more than the run does. */
static int check_type(const js_host *host, js_ctx *ctx, const js_params *p,
		      const field *f)
{
	const js_value *fr = host->param(p, "frequency");
	const js_value *rt = host->param(p, "rise_time");
	const js_value *vy = host->param(p, "potential_y");
	const js_value *vz = host->param(p, "potential_z");
	const js_value *ph = host->param(p, "phase");
	if (f->type >= 1 && !fr->set)
		return host->error(ctx, JS_ERR_CONFIG,
				   "type %d needs frequency (Hz)", f->type);
	if (f->type == 2 && !rt->set)
		return host->error(ctx, JS_ERR_CONFIG,
				   "type 2 needs rise_time (s)");
	if (f->type != 3 && (vy->d != 0.0 || vz->d != 0.0))
		return host->error(ctx, JS_ERR_CONFIG,
				   "%s:%d: potential_y and potential_z (statV) "
				   "act with type 3 only (type is %d); set "
				   "type = 3 or remove them",
				   vy->d != 0.0 ? vy->file : vz->file,
				   vy->d != 0.0 ? vy->line : vz->line, f->type);
	if (f->type == 0 && ph->d != 0.0)
		return host->error(ctx, JS_ERR_CONFIG,
				   "%s:%d: phase %g rad has no effect on the "
				   "constant field (type 0); remove it",
				   ph->file, ph->line, ph->d);
	if (f->type == 3 && host->dim(ctx) != 3)
		return host->error(ctx, JS_ERR_CONFIG,
				   "type 3 (rotating field in y and z) needs "
				   "the 3-D model (run.model = 3d)");
	return JS_OK;
}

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
	f->phi = scaled(u, V);
	host->report_group(ctx, "Phi", f->phi, NAN);
	f->type = (int)host->param(p, "type")->i;
	*self = f;
	int rc = check_type(host, ctx, p, f);
	if (rc != JS_OK)
		return rc;
	const js_value *fr = host->param(p, "frequency");
	const js_value *rt = host->param(p, "rise_time");
	f->freq = fr->set ? fr->s : 0.0;
	f->tau = rt->set ? rt->s : 0.0;
	f->phase = host->param(p, "phase")->d;
	f->phi_y = scaled(u, host->param(p, "potential_y")->d);
	f->phi_z = scaled(u, host->param(p, "potential_z")->d);
	return JS_OK;
}

/* s(t) of types 0..2 (type 3's x component is constant) */
static double shape(const field *f, double t)
{
	if (f->type == 0 || f->type == 3)
		return 1.0;
	double phase = 2.0 * M_PI * f->freq * t + f->phase, s = sin(phase);
	if (f->type == 1)
		return s > 0.0 ? 1.0 : s == 0.0 ? 0.5 : 0.0;
	/* time since the last switch, within the period (a negative phase
	 * counts from the switch before it) */
	double w = fmod(phase, 2.0 * M_PI);
	if (w < 0.0)
		w += 2.0 * M_PI;
	double psi = w / (2.0 * M_PI * f->freq);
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
	if (f->type != 3)
		return JS_OK;
	double wt = 2.0 * M_PI * f->freq * ev->t + f->phase;
	double ey = f->phi_y * cos(wt), ez = f->phi_z * sin(wt);
	for (size_t i = lo; i < hi; i++) {
		double k = ev->q[i] / ev->m[i];
		d->vy[i] += k * ey;
		d->vz[i] += k * ez;
	}
	return JS_OK;
}

static void destroy(void *self)
{
	free(self);
}

/* print key v: the applied potential V0 (its amplitude for types 1, 2; the
 * x component for type 3) */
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
    .version = "1.1",
    .summary = "applied electric field: uniform V0/h along x, switched "
	       "(types 1, 2) or rotating in y-z (type 3)",
    .params = params,
    .nparams = JS_NPARAMS(params),
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
