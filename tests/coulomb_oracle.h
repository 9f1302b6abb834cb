/* tests/coulomb_oracle.h - the plain Coulomb sum of coulomb_direct, for the
 * tests and benches only: the straightforward double loop, no tricks.
 *
 * a_i = (Q q_i / m_i) sum_{j != i, |i - j| <= window} qc_j (r_i - r_j)
 *       / (R (R + a)^2),
 * a = rad[max(i, j)] with softening (the nozzle-side bead), 0 without;
 * in 1-D the direction (r_i - r_j)/R is sign(x_i - x_j). Coincident beads
 * (R = 0) exert nothing. Rows [lo, hi) are written (=, not +=).
 */
#ifndef JS_TESTS_COULOMB_ORACLE_H
#define JS_TESTS_COULOMB_ORACLE_H

#include <math.h>
#include <stddef.h>

typedef struct coulomb_input {
	int dim; /* 1 or 3 */
	size_t n;
	const double *x, *y, *z; /* y, z unused in 1-D */
	const double *qc;	 /* source charge */
	const double *q, *m;	 /* charge and mass of the bead acted on */
	const double *rad;	 /* radius, with softening */
	double Q;		 /* Coulomb group */
	long window;		 /* index half-width, -1: all pairs */
	int soften;
	int downstream_mass; /* pair (i < j) divided by m_i (version 1.21) */
} coulomb_input;

static inline void coulomb_oracle(const coulomb_input *in, size_t lo, size_t hi,
				  double *ax, double *ay, double *az)
{
	for (size_t i = lo; i < hi; i++) {
		double sx = 0.0, sy = 0.0, sz = 0.0;
		for (size_t j = 0; j < in->n; j++) {
			if (j == i)
				continue;
			if (in->window >= 0 &&
			    (j > i ? j - i : i - j) > (size_t)in->window)
				continue;
			double dx = in->x[i] - in->x[j];
			double dy = in->dim == 3 ? in->y[i] - in->y[j] : 0.0;
			double dz = in->dim == 3 ? in->z[i] - in->z[j] : 0.0;
			double r = sqrt(dx * dx + dy * dy + dz * dz);
			if (r == 0.0)
				continue;
			double a = in->soften ? in->rad[j > i ? j : i] : 0.0;
			double g = in->qc[j] / ((r + a) * (r + a));
			if (in->downstream_mass)
				g *= in->m[i] / in->m[j < i ? j : i];
			sx += g * dx / r;
			sy += g * dy / r;
			sz += g * dz / r;
		}
		double k = in->Q * in->q[i] / in->m[i];
		ax[i] = k * sx;
		if (in->dim == 3) {
			ay[i] = k * sy;
			az[i] = k * sz;
		}
	}
}

/* The size of the terms of each row: s_i = |Q q_i / m_i| sum_j |qc_j| /
 * (R + a)^2 over the pairs the oracle sums. Rounding in any order of
 * summation is a few eps s_i, however much the terms cancel in a_i. */
static inline void coulomb_oracle_scale(const coulomb_input *in, size_t lo,
					size_t hi, double *s)
{
	for (size_t i = lo; i < hi; i++) {
		double sum = 0.0;
		for (size_t j = 0; j < in->n; j++) {
			if (j == i)
				continue;
			if (in->window >= 0 &&
			    (j > i ? j - i : i - j) > (size_t)in->window)
				continue;
			double dx = in->x[i] - in->x[j];
			double dy = in->dim == 3 ? in->y[i] - in->y[j] : 0.0;
			double dz = in->dim == 3 ? in->z[i] - in->z[j] : 0.0;
			double r = sqrt(dx * dx + dy * dy + dz * dz);
			if (r == 0.0)
				continue;
			double a = in->soften ? in->rad[j > i ? j : i] : 0.0;
			double g = fabs(in->qc[j]) / ((r + a) * (r + a));
			if (in->downstream_mass)
				g *= in->m[i] / in->m[j < i ? j : i];
			sum += g;
		}
		s[i] = fabs(in->Q * in->q[i] / in->m[i]) * sum;
	}
}

/* Error of a against the oracle's b over rows [lo, hi): rms is
 * ||a - b|| / ||b|| (2-norms over all components of all rows); max is
 * max_i |a_i - b_i| / |b_i|, or, given the scales s of
 * coulomb_oracle_scale, max_i |a_i - b_i| / s_i (where terms cancel,
 * |b_i| << s_i and the plain ratio measures the cancellation, not the
 * sum). Beads with a zero denominator count absolutely. */
static inline void coulomb_error_scaled(int dim, size_t lo, size_t hi,
					const double *ax, const double *ay,
					const double *az, const double *bx,
					const double *by, const double *bz,
					const double *scale, double *rms,
					double *max)
{
	double num = 0.0, den = 0.0, mx = 0.0;
	for (size_t i = lo; i < hi; i++) {
		double ex = ax[i] - bx[i];
		double ey = dim == 3 ? ay[i] - by[i] : 0.0;
		double ez = dim == 3 ? az[i] - bz[i] : 0.0;
		double e2 = ex * ex + ey * ey + ez * ez;
		double b2 = bx[i] * bx[i] +
			    (dim == 3 ? by[i] * by[i] + bz[i] * bz[i] : 0.0);
		num += e2;
		den += b2;
		double s2 = scale ? scale[i] * scale[i] : b2;
		double r = s2 > 0.0 ? sqrt(e2 / s2) : sqrt(e2);
		mx = r > mx ? r : mx;
	}
	*rms = den > 0.0 ? sqrt(num / den) : sqrt(num);
	*max = mx;
}

static inline void coulomb_error(int dim, size_t lo, size_t hi,
				 const double *ax, const double *ay,
				 const double *az, const double *bx,
				 const double *by, const double *bz,
				 double *rms, double *max)
{
	coulomb_error_scaled(dim, lo, hi, ax, ay, az, bx, by, bz, NULL, rms,
			     max);
}

/* ---- a harness: plugins loaded through a mock js_host ------------------- *
 * For programs that do not link the core (bench/coulomb) as well as for the
 * unit test. Include <jetspin/plugin.h> first. */
#ifdef JETSPIN_PLUGIN_H

#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

struct js_registry {
	const js_plugin *plugin;
	int count;
};

struct js_ctx {
	js_units u;
	js_groups gr;
	int dim;
	int nerrors;
	int quiet;	/* do not print plugin errors (expected ones) */
	char msg[512];	/* the last error */
	char info[512]; /* the last info line (not printed) */
};

#define CH_MAX_PARAMS 16
struct js_params {
	const js_param_decl *decl;
	size_t n;
	js_value v[CH_MAX_PARAMS];
	const js_units *u;
};

static int ch_register(js_registry *reg, const js_plugin *plugin)
{
	reg->plugin = plugin;
	reg->count++;
	return JS_OK;
}

static int ch_error(js_ctx *ctx, js_status st, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static int ch_error(js_ctx *ctx, js_status st, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(ctx->msg, sizeof ctx->msg, fmt, ap);
	va_end(ap);
	if (!ctx->quiet)
		fprintf(stderr, "plugin error: %s\n", ctx->msg);
	ctx->nerrors++;
	return st;
}

static void ch_msg(js_ctx *ctx, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static void ch_msg(js_ctx *ctx, const char *fmt, ...)
{
	(void)ctx;
	va_list ap;
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	fputc('\n', stderr);
	va_end(ap);
}

/* info lines (a plugin's choices) are kept for the caller to check */
static void ch_info(js_ctx *ctx, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static void ch_info(js_ctx *ctx, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(ctx->info, sizeof ctx->info, fmt, ap);
	va_end(ap);
}

static const js_value *ch_param(const js_params *p, const char *key)
{
	for (size_t i = 0; i < p->n; i++)
		if (strcmp(p->decl[i].key, key) == 0)
			return &p->v[i];
	fprintf(stderr, "plugin asked for undeclared key %s\n", key);
	return NULL;
}

static const js_units *ch_units(js_ctx *ctx)
{
	return &ctx->u;
}

/* The groups of the units, as the core's units.c. */
static inline js_groups ch_groups_of(const js_units *u)
{
	js_groups g;
	memset(&g, 0, sizeof g);
	g.size = sizeof g;
	double s = u->q0 * u->mu;
	g.Q = (s * s) / ((pow(u->L0, 3.0) * u->m0) * (u->G * u->G));
	g.Fve = (u->L0 * (u->mu * u->mu)) / (u->m0 * u->G);
	return g;
}

static const js_groups *ch_groups(js_ctx *ctx)
{
	ctx->gr = ch_groups_of(&ctx->u);
	return &ctx->gr;
}

static int ch_dim(js_ctx *ctx)
{
	return ctx->dim;
}

static void ch_group(js_ctx *ctx, const char *name, double value,
		     double reneker)
{
	(void)ctx;
	(void)name;
	(void)value;
	(void)reneker;
}

static const js_host ch_host = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .register_plugin = ch_register,
    .error = ch_error,
    .warn = ch_msg,
    .info = ch_info,
    .param = ch_param,
    .units = ch_units,
    .dim = ch_dim,
    .report_group = ch_group,
    .groups = ch_groups,
};

/* The groups of a run from its [jet] values (CGS), as the core's units.c. */
static inline js_units ch_units_of(double lstep, double a0, double rho,
				   double rho_q, double mu, double G, double h)
{
	js_units u;
	memset(&u, 0, sizeof u);
	u.lstep = lstep;
	u.a0 = a0;
	u.rho = rho;
	u.rho_q = rho_q;
	u.mu = mu;
	u.G = G;
	u.h = h;
	u.V0 = (M_PI * (a0 * a0)) * lstep;
	u.m0 = rho * u.V0;
	u.q0 = rho_q * u.V0;
	u.L0 = sqrt((u.q0 * u.q0) / ((M_PI * (a0 * a0)) * G));
	u.t0 = mu / G;
	u.H = h / u.L0;
	u.Lstep = lstep / u.L0;
	u.a0s = a0 / u.L0;
	u.V0s = u.V0 / pow(u.L0, 3.0);
	return u;
}

/* the material and rig of the manual's case 3 (configs/demo.ini) */
static inline js_units ch_case3_units(void)
{
	return ch_units_of(0.02, 0.005, 0.839253525, 44000.0, 20.0, 50000.0,
			   16.0);
}

typedef struct ch_force {
	void *dl;
	const js_plugin *pl;
	const js_force_ops *ops;
	js_ctx ctx;
	js_params par;
	void *self;
} ch_force;

/* Loads bindir/plugins/js_<name>.so and fills its parameters with their
 * defaults; ch_set then changes them and ch_create makes the instance. */
static inline int ch_load(ch_force *f, const char *bindir, const char *name,
			  js_units u, int dim)
{
	memset(f, 0, sizeof *f);
	char path[4096];
	snprintf(path, sizeof path, "%s/plugins/js_%s.so", bindir, name);
	f->dl = dlopen(path, RTLD_NOW | RTLD_LOCAL);
	if (!f->dl) {
		fprintf(stderr, "dlopen %s: %s\n", path, dlerror());
		return -1;
	}
	js_plugin_init_fn init;
	*(void **)&init = dlsym(f->dl, JS_PLUGIN_INIT_SYMBOL);
	js_registry reg = {NULL, 0};
	if (!init || init(&ch_host, &reg) != JS_OK || reg.count != 1) {
		fprintf(stderr, "%s: no plugin registered\n", path);
		return -1;
	}
	f->pl = reg.plugin;
	f->ops = f->pl->ops;
	f->ctx.u = u;
	f->ctx.dim = dim;
	js_params *p = &f->par;
	p->decl = f->pl->params;
	p->n = f->pl->nparams < CH_MAX_PARAMS ? f->pl->nparams : CH_MAX_PARAMS;
	p->u = &f->ctx.u;
	for (size_t i = 0; i < p->n; i++) {
		const js_param_decl *d = &p->decl[i];
		js_value *v = &p->v[i];
		v->file = "(default)";
		if (!d->def || !d->def[0])
			continue;
		v->set = 1;
		v->str = d->def;
		v->d = strtod(d->def, NULL);
		v->s = v->d / js_units_scale(&f->ctx.u, d->dim);
		v->i = strtol(d->def, NULL, 10);
	}
	return 0;
}

/* Sets a parameter as written in a config file (CGS). */
static inline int ch_set(ch_force *f, const char *key, const char *text)
{
	js_params *p = &f->par;
	for (size_t i = 0; i < p->n; i++)
		if (strcmp(p->decl[i].key, key) == 0) {
			js_value *v = &p->v[i];
			v->set = 1;
			v->str = text;
			v->d = strtod(text, NULL);
			v->s = v->d / js_units_scale(p->u, p->decl[i].dim);
			v->i = strtol(text, NULL, 10);
			v->file = "test";
			return 0;
		}
	fprintf(stderr, "%s has no key %s\n", f->pl->name, key);
	return -1;
}

static inline int ch_create(ch_force *f)
{
	return f->ops->create(&ch_host, &f->ctx, &f->par, &f->self);
}

static inline void ch_free(ch_force *f)
{
	if (f->self && f->ops && f->ops->destroy)
		f->ops->destroy(f->self);
	f->self = NULL;
	if (f->dl)
		dlclose(f->dl);
	f->dl = NULL;
}

/* A jet as forces see it: packed state, per-bead arrays, the output. */
typedef struct ch_jet {
	int dim;
	size_t n;
	double *y, *f; /* state and derivative, packed */
	js_state_view s, d;
	double *m, *q, *qc, *vol, *rad, *fr;
	unsigned char *role;
	js_geometry g;
	js_eval ev;
	coulomb_input in; /* the same jet for the oracle */
} ch_jet;

static inline int ch_jet_init(ch_jet *j, int dim, size_t n)
{
	memset(j, 0, sizeof *j);
	j->dim = dim;
	j->n = n;
	size_t nc = dim == 1 ? 3 : 7;
	j->y = calloc(nc * n + 1, sizeof(double));
	j->f = calloc(nc * n + 1, sizeof(double));
	j->m = calloc(n + 1, sizeof(double));
	j->q = calloc(n + 1, sizeof(double));
	j->qc = calloc(n + 1, sizeof(double));
	j->vol = calloc(n + 1, sizeof(double));
	j->rad = calloc(n + 1, sizeof(double));
	j->fr = calloc(n + 1, sizeof(double));
	j->role = calloc(n + 1, 1);
	if (!j->y || !j->f || !j->m || !j->q || !j->qc || !j->vol || !j->rad ||
	    !j->fr || !j->role)
		return -1;
	j->s = js_view_of(j->y, n, dim);
	j->d = js_view_of(j->f, n, dim);
	for (size_t i = 0; i < n; i++) {
		j->m[i] = 1.0;
		j->q[i] = 1.0;
		j->qc[i] = 1.0;
		j->vol[i] = 1.0;
		j->fr[i] = 1.0;
	}
	return 0;
}

static inline void ch_jet_free(ch_jet *j)
{
	free(j->y);
	free(j->f);
	free(j->m);
	free(j->q);
	free(j->qc);
	free(j->vol);
	free(j->rad);
	free(j->fr);
	free(j->role);
	memset(j, 0, sizeof *j);
}

/* Fills the eval (and the oracle's input) from the arrays. */
static inline void ch_jet_eval(ch_jet *j, const js_units *u, long window,
			       int soften)
{
	j->g.radius = j->rad;
	j->ev.t = 0.0;
	j->ev.dim = j->dim;
	j->ev.n = j->n;
	j->ev.s = js_const_view(&j->s);
	j->ev.m = j->m;
	j->ev.q = j->q;
	j->ev.vol = j->vol;
	j->ev.qc = j->qc;
	j->ev.role = j->role;
	j->ev.free = j->fr;
	j->ev.g = &j->g;
	j->ev.u = u;
	j->ev.blocked = JS_NONE;
	coulomb_input in = {j->dim, j->n,   j->s.x, j->s.y, j->s.z,
			    j->qc,  j->q,   j->m,   j->rad, ch_groups_of(u).Q,
			    window, soften, 0};
	j->in = in;
}

/* Zeroes the acceleration rows and calls the force on rows [lo, hi). */
static inline int ch_accel(ch_force *f, ch_jet *j, size_t lo, size_t hi)
{
	size_t nc = j->dim == 1 ? 3 : 7;
	memset(j->f, 0, nc * j->n * sizeof(double));
	return f->ops->accel(f->self, &j->ev, &j->d, lo, hi);
}

/* ---- jets ------------------------------------------------------------------
 */

/* a small reproducible generator (xorshift64*), uniform in [0, 1) */
static inline double ch_rand(unsigned long long *s)
{
	*s ^= *s >> 12;
	*s ^= *s << 25;
	*s ^= *s >> 27;
	return (double)((*s * 2685821657736338717ULL) >> 11) * 0x1.0p-53;
}

/* A random walk of steps of length l (0.5 .. 1.5 times) in 3-D, or along
 * x with random signs and lengths in 1-D; charges and masses 0.8 .. 1.2. */
static inline void ch_jet_random(ch_jet *j, double l, unsigned long long seed)
{
	unsigned long long s = seed * 0x9E3779B97F4A7C15ULL + 1;
	double p[3] = {0.0, 0.0, 0.0};
	for (size_t i = 0; i < j->n; i++) {
		double len = l * (0.5 + ch_rand(&s));
		if (j->dim == 3) {
			double cz = 2.0 * ch_rand(&s) - 1.0;
			double ph = 2.0 * M_PI * ch_rand(&s);
			double sz = sqrt(1.0 - cz * cz);
			p[0] += len * sz * cos(ph);
			p[1] += len * sz * sin(ph);
			p[2] += len * cz;
			j->s.y[i] = p[1];
			j->s.z[i] = p[2];
		} else {
			p[0] += len * (ch_rand(&s) < 0.8 ? 1.0 : -1.0);
		}
		j->s.x[i] = p[0];
		j->q[i] = 0.8 + 0.4 * ch_rand(&s);
		j->qc[i] = j->q[i];
		j->m[i] = 0.8 + 0.4 * ch_rand(&s);
		j->rad[i] = 0.1 * l * (0.5 + ch_rand(&s));
	}
}

/* Bead i of n at parameter u in [0, 1] from the tip (bead 0) to the nozzle
 * (bead n-1, at the origin): a jet along +x of length len whose beads
 * spread out towards the tip, as a stretched jet's do. */
static inline double ch_param_u(size_t i, size_t n)
{
	double u = n > 1 ? 1.0 - (double)i / (double)(n - 1) : 0.0;
	return u * (0.5 + 0.5 * u);
}

/* straight jet, with a slight wobble so that no symmetry helps the tree */
static inline void ch_jet_straight(ch_jet *j, double len)
{
	for (size_t i = 0; i < j->n; i++) {
		double u = ch_param_u(i, j->n);
		j->s.x[i] = len * u;
		j->s.y[i] = 1e-3 * len * sin(37.0 * u);
		j->s.z[i] = 1e-3 * len * cos(23.0 * u);
	}
}

/* helix about x: radius rad, `turns` turns over the length */
static inline void ch_jet_helix(ch_jet *j, double len, double rad, double turns)
{
	for (size_t i = 0; i < j->n; i++) {
		double u =
		    (double)(j->n - 1 - i) / (double)(j->n > 1 ? j->n - 1 : 1);
		double ph = 2.0 * M_PI * turns * u;
		j->s.x[i] = len * u;
		j->s.y[i] = rad * cos(ph);
		j->s.z[i] = rad * sin(ph);
	}
}

/* whipping jet (case 3 after the straight section): a spiral cone, the
 * coil radius growing with x up to rmax, `turns` turns; the straight
 * section near the nozzle takes the first fifth of the length */
static inline void ch_jet_whip(ch_jet *j, double len, double rmax, double turns)
{
	for (size_t i = 0; i < j->n; i++) {
		double u =
		    (double)(j->n - 1 - i) / (double)(j->n > 1 ? j->n - 1 : 1);
		double w = u < 0.2 ? 0.0 : (u - 0.2) / 0.8;
		double r = rmax * w * w;
		double ph = 2.0 * M_PI * turns * w * (0.5 + 0.5 * w);
		j->s.x[i] = len * (0.2 * u + 0.8 * u * u);
		j->s.y[i] = r * cos(ph);
		j->s.z[i] = r * sin(ph);
	}
}

#endif /* JETSPIN_PLUGIN_H */
#endif
