/* tests/test_akima.c - the akima remesher (plugins/remeshers/akima.c).
 *
 * The plugin is loaded from $JS_BINARY_DIR/plugins/js_akima.so (or the
 * directory given as argv[1]) through a mock js_host whose jet_resize is the
 * core's js_jet_resize_state. Checks: a circle and a helix given by 8..64
 * points are reproduced with the error falling at a measured order; a
 * straight uniform jet is resampled without change of its fields; mass,
 * charge and volume hold to 1e-12 over 1000 remeshes of a moving jet with
 * frozen and blocked beads; discrete components (particles) move whole,
 * by less than one new element; kinked, hairpin and random jets give no NaN and
 * no new element shorter than min_fraction * spacing; 1-D; the timing keys.
 */
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "jetcore.h"
#include <jetspin/plugin.h>

#include "check.h"

/* ---- mock host ------------------------------------------------------------
 */

struct js_registry {
	const js_plugin *plugin;
	int count;
};

struct js_ctx {
	js_units u;
	int dim;
	int nerrors, nwarn, nref, nresize;
};

#define MAX_PARAMS 12
struct js_params {
	const js_param_decl *decl;
	size_t n;
	js_value v[MAX_PARAMS];
	const js_units *u;
};

static int mock_register(js_registry *reg, const js_plugin *plugin)
{
	reg->plugin = plugin;
	reg->count++;
	return JS_OK;
}

static int quiet_errors;

static int mock_error(js_ctx *ctx, js_status st, const char *fmt, ...)
{
	if (!quiet_errors) {
		va_list ap;
		va_start(ap, fmt);
		fprintf(stderr, "plugin error: ");
		vfprintf(stderr, fmt, ap);
		fputc('\n', stderr);
		va_end(ap);
	}
	ctx->nerrors++;
	return st;
}

static void mock_warn(js_ctx *ctx, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	fprintf(stderr, "plugin warning: ");
	vfprintf(stderr, fmt, ap);
	fputc('\n', stderr);
	va_end(ap);
	ctx->nwarn++;
}

static void mock_info(js_ctx *ctx, const char *fmt, ...)
{
	(void)ctx;
	(void)fmt;
}

static const js_value *mock_param(const js_params *p, const char *key)
{
	for (size_t i = 0; i < p->n; i++)
		if (strcmp(p->decl[i].key, key) == 0)
			return &p->v[i];
	fprintf(stderr, "plugin asked for undeclared key %s\n", key);
	return NULL;
}

static const js_units *mock_units(js_ctx *ctx)
{
	return &ctx->u;
}

static int mock_dim(js_ctx *ctx)
{
	return ctx->dim;
}

static int mock_resize(js_ctx *ctx, js_jet *jet, size_t n)
{
	ctx->nresize++;
	return js_jet_resize_state(jet, n) == JS_OK ? JS_OK : JS_ERR_NOMEM;
}

static void mock_note_refinement(js_ctx *ctx)
{
	ctx->nref++;
}

/* The plugins' per-bead components the mock run has (test_components):
 * columns after the core's 7, as js_jet_alloc lays them out. */
static size_t mock_ncomps;
static unsigned mock_comp_flags[2] = {JS_BEAD_EXTENSIVE, 0};

static size_t mock_bead_count(js_ctx *ctx)
{
	(void)ctx;
	return mock_ncomps;
}

static const char *const mock_load_names[2] = {"load", "field"};
static const char *const *mock_names = mock_load_names;

static void mock_bead_info(js_ctx *ctx, size_t k, js_bead_info *out)
{
	memset(out, 0, sizeof *out);
	out->name = mock_names[k];
	out->flags = mock_comp_flags[k];
	out->bead.column = 7 + (int)k;
	out->owner = "force.mock";
	(void)ctx;
}

static int mock_bead_find(js_ctx *ctx, const char *name, js_bead_comp *out)
{
	(void)ctx;
	for (size_t k = 0; k < mock_ncomps; k++)
		if (!strcmp(mock_names[k], name)) {
			out->column = 7 + (int)k;
			return JS_OK;
		}
	CHECK(0, "bead_find: no component %s", name);
	return JS_ERR_PLUGIN;
}

static const js_host mock_host = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .register_plugin = mock_register,
    .error = mock_error,
    .warn = mock_warn,
    .info = mock_info,
    .param = mock_param,
    .units = mock_units,
    .dim = mock_dim,
    .jet_resize = mock_resize,
    .note_refinement = mock_note_refinement,
    .bead_count = mock_bead_count,
    .bead_info = mock_bead_info,
    .bead_find = mock_bead_find,
};

/* ---- units: the material of examples 3/4/5 (spec §2.2) ------------------ */

static js_units case5_units(void)
{
	js_units u;
	memset(&u, 0, sizeof u);
	u.lstep = 0.02;
	u.a0 = 0.005;
	u.rho = 0.839253525;
	u.rho_q = 44000.0;
	u.mu = 20.0;
	u.G = 50000.0;
	u.h = 16.0;
	u.V0 = (M_PI * (u.a0 * u.a0)) * u.lstep;
	u.m0 = u.rho * u.V0;
	u.q0 = u.rho_q * u.V0;
	u.L0 = sqrt((u.q0 * u.q0) / ((M_PI * (u.a0 * u.a0)) * u.G));
	u.t0 = u.mu / u.G;
	u.H = u.h / u.L0;
	u.Lstep = u.lstep / u.L0;
	u.a0s = u.a0 / u.L0;
	u.V0s = u.V0 / pow(u.L0, 3.0);
	return u;
}

/* ---- the plugin ------------------------------------------------------------
 */

static const char *bindir;
static void *plugin_dl;
static const js_plugin *plugin;
static const js_remesher_ops *ops;

static int load_plugin(void)
{
	char path[4096];
	snprintf(path, sizeof path, "%s/plugins/js_akima.so", bindir);
	plugin_dl = dlopen(path, RTLD_NOW | RTLD_LOCAL);
	if (!plugin_dl) {
		CHECK(0, "dlopen %s: %s", path, dlerror());
		return -1;
	}
	js_plugin_init_fn init;
	*(void **)&init = dlsym(plugin_dl, JS_PLUGIN_INIT_SYMBOL);
	if (!init) {
		CHECK(0, "%s: no %s", path, JS_PLUGIN_INIT_SYMBOL);
		return -1;
	}
	js_registry reg = {NULL, 0};
	int rc = init(&mock_host, &reg);
	CHECK(rc == JS_OK && reg.count == 1 && reg.plugin,
	      "init rc %d, %d descriptors", rc, reg.count);
	if (!reg.plugin)
		return -1;
	plugin = reg.plugin;
	CHECK(plugin->kind == JS_PLUGIN_REMESHER &&
		  strcmp(plugin->name, "akima") == 0,
	      "descriptor kind %d name %s", plugin->kind, plugin->name);
	ops = plugin->ops;
	return 0;
}

/* One remesher instance with its parameters (CGS, as in a config file). */
typedef struct remesher {
	js_ctx ctx;
	js_params par;
	void *self;
} remesher;

static void param_set(js_params *p, const char *key, double d)
{
	for (size_t i = 0; i < p->n; i++)
		if (strcmp(p->decl[i].key, key) == 0) {
			p->v[i].set = 1;
			p->v[i].d = d;
			p->v[i].s = d / js_units_scale(p->u, p->decl[i].dim);
			p->v[i].file = "test";
			return;
		}
	CHECK(0, "param_set: no key %s", key);
}

static void param_str(js_params *p, const char *key, const char *str)
{
	for (size_t i = 0; i < p->n; i++)
		if (strcmp(p->decl[i].key, key) == 0) {
			p->v[i].set = 1;
			p->v[i].str = str;
			p->v[i].file = "test";
			return;
		}
	CHECK(0, "param_str: no key %s", key);
}

static void rm_init(remesher *r, int dim)
{
	memset(r, 0, sizeof *r);
	r->ctx.u = case5_units();
	r->ctx.dim = dim;
	js_params *p = &r->par;
	p->decl = plugin->params;
	p->n = plugin->nparams < MAX_PARAMS ? plugin->nparams : MAX_PARAMS;
	CHECK(plugin->nparams <= MAX_PARAMS, "too many parameters");
	p->u = &r->ctx.u;
	for (size_t i = 0; i < p->n; i++) {
		const js_param_decl *d = &p->decl[i];
		js_value *v = &p->v[i];
		v->file = "(default)";
		if (!d->def || !d->def[0])
			continue;
		v->set = 1;
		v->str = d->def;
		v->d = strtod(d->def, NULL);
		v->s = v->d / js_units_scale(&r->ctx.u, d->dim);
	}
}

static int rm_create(remesher *r)
{
	return ops->create(&mock_host, &r->ctx, &r->par, &r->self);
}

static void rm_free(remesher *r)
{
	if (r->self)
		ops->destroy(r->self);
	r->self = NULL;
}

/* l_step in cm and internal units */
#define LSTEP_CM 0.02
static double LS; /* internal l_step */

static int step(remesher *r, js_jet *j)
{
	int changed = 0;
	int rc = ops->before_step(r->self, j, &changed);
	CHECK(rc == JS_OK, "before_step rc %d", rc);
	return changed;
}

/* ---- jets ------------------------------------------------------------------
 */

static void jet_new(js_jet *j, int dim, size_t n)
{
	CHECK(js_jet_alloc(j, dim, 0, n) == JS_OK, "alloc");
	CHECK(js_jet_set_count(j, n) == JS_OK, "count");
	memset(j->state, 0, (size_t)j->ncomp * n * sizeof(double));
	const double V0s = case5_units().V0s;
	for (size_t i = 0; i < n; i++) {
		j->m[i] = 1.0;
		j->q[i] = 1.0;
		j->vol[i] = V0s;
		j->frozen[i] = 0;
	}
}

static double elem_len(const js_jet *j, size_t i, size_t u)
{
	js_state_view v = js_jet_view(j);
	double dx = v.x[i] - v.x[u];
	if (j->dim == 1)
		return fabs(dx);
	double dy = v.y[i] - v.y[u], dz = v.z[i] - v.z[u];
	return sqrt(dx * dx + dy * dy + dz * dz);
}

static size_t up_of(const js_jet *j, size_t i)
{
	if (j->blocked != JS_NONE && i + 1 == j->blocked)
		return j->n - 1;
	return i + 1;
}

/* number of elements: rows 0..ne-1 */
static size_t n_elem(const js_jet *j)
{
	return j->blocked != JS_NONE ? j->blocked : j->n - 1;
}

static void totals(const js_jet *j, double t[3])
{
	t[0] = t[1] = t[2] = 0.0;
	for (size_t i = 0; i < j->n; i++) {
		t[0] += j->m[i];
		t[1] += j->q[i];
		t[2] += j->vol[i];
	}
}

static int all_finite(const js_jet *j)
{
	for (size_t i = 0; i < (size_t)j->ncomp * j->n; i++)
		if (!isfinite(j->state[i]))
			return 0;
	for (size_t i = 0; i < j->n; i++)
		if (!isfinite(j->m[i]) || !isfinite(j->q[i]) ||
		    !isfinite(j->vol[i]) || !(j->vol[i] > 0.0))
			return 0;
	return 1;
}

/* Copy of a jet's state for before/after comparisons. */
typedef struct snap {
	size_t n;
	int dim;
	size_t blocked;
	double *pos; /* 3 per bead */
} snap;

static void snap_take(snap *s, const js_jet *j)
{
	js_state_view v = js_jet_view(j);
	s->n = j->n;
	s->dim = j->dim;
	s->blocked = j->blocked;
	s->pos = malloc(3 * j->n * sizeof(double));
	for (size_t i = 0; i < j->n; i++) {
		s->pos[3 * i] = v.x[i];
		s->pos[3 * i + 1] = j->dim == 3 ? v.y[i] : 0.0;
		s->pos[3 * i + 2] = j->dim == 3 ? v.z[i] : 0.0;
	}
}

static int same_pos(const snap *s, size_t k, const js_jet *j, size_t i)
{
	js_state_view v = js_jet_view(j);
	double y = j->dim == 3 ? v.y[i] : 0.0, z = j->dim == 3 ? v.z[i] : 0.0;
	return s->pos[3 * k] == v.x[i] && s->pos[3 * k + 1] == y &&
	       s->pos[3 * k + 2] == z;
}

/* Shortest element of the remeshed jet that is not an old element kept as
 * it was (both ends bitwise equal to two consecutive old beads). */
static double min_new_element(const snap *old, const js_jet *j)
{
	double lmin = INFINITY;
	size_t ne = n_elem(j);
	for (size_t i = 0; i < ne; i++) {
		size_t u = up_of(j, i);
		int kept = 0;
		for (size_t k = 0; k + 1 < old->n && !kept; k++) {
			size_t ku =
			    (old->blocked != JS_NONE && k + 1 == old->blocked)
				? old->n - 1
				: k + 1;
			kept =
			    same_pos(old, k, j, i) && same_pos(old, ku, j, u);
		}
		if (!kept) {
			double l = elem_len(j, i, u);
			lmin = l < lmin ? l : lmin;
		}
	}
	return lmin;
}

/* ---- curves
 * ------------------------------------------------------------------ */

/* Nearest-point distance from p to the helix (c t, R cos t, R sin t),
 * Newton from t0. */
static double helix_dist(const double p[3], double R, double c, double t0)
{
	double t = t0;
	for (int it = 0; it < 50; it++) {
		double r[3] = {c * t, R * cos(t), R * sin(t)};
		double d1[3] = {c, -R * sin(t), R * cos(t)};
		double d2[3] = {0.0, -R * cos(t), -R * sin(t)};
		double e[3] = {p[0] - r[0], p[1] - r[1], p[2] - r[2]};
		double g = e[0] * d1[0] + e[1] * d1[1] + e[2] * d1[2];
		double gp = -(d1[0] * d1[0] + d1[1] * d1[1] + d1[2] * d1[2]) +
			    (e[0] * d2[0] + e[1] * d2[1] + e[2] * d2[2]);
		double dt = -g / gp;
		t += dt;
		if (fabs(dt) < 1e-15)
			break;
	}
	double r[3] = {c * t, R * cos(t), R * sin(t)};
	return sqrt((p[0] - r[0]) * (p[0] - r[0]) +
		    (p[1] - r[1]) * (p[1] - r[1]) +
		    (p[2] - r[2]) * (p[2] - r[2]));
}

/* A curve sampled at N equally spaced parameters, resampled once; returns
 * the largest distance of a bead from the curve. kind 0: a circle of radius
 * R (N points over 7/8 of a turn), 1: a helix of radius R, pitch 2 pi c
 * (one turn). */
static double resample_curve(int kind, size_t N, double R, double c,
			     size_t *n_after)
{
	remesher r;
	rm_init(&r, 3);
	param_set(&r.par, "threshold", 2.0 * LSTEP_CM);
	CHECK(rm_create(&r) == JS_OK, "create");
	js_jet j;
	jet_new(&j, 3, N);
	js_state_view v = js_jet_view(&j);
	double span = kind == 0 ? 1.75 * M_PI : 2.0 * M_PI;
	for (size_t i = 0; i < N; i++) {
		double t = span * (double)i / (double)(N - 1);
		if (kind == 0) {
			v.x[i] = R * cos(t);
			v.y[i] = R * sin(t);
			v.z[i] = 0.0;
		} else {
			v.x[i] = c * t;
			v.y[i] = R * cos(t);
			v.z[i] = R * sin(t);
		}
		v.vx[i] = 1.0;
	}
	for (size_t i = 0; i + 1 < N; i++)
		CHECK(elem_len(&j, i, i + 1) > 2.0 * LS,
		      "curve %d N %zu: element %zu too short to trigger", kind,
		      N, i);
	int ch = step(&r, &j);
	CHECK(ch == 1 && r.ctx.nref == 1, "curve %d N %zu: no remesh", kind, N);
	CHECK(all_finite(&j), "curve %d N %zu: non-finite", kind, N);
	v = js_jet_view(&j);
	double err = 0.0;
	for (size_t i = 0; i < j.n; i++) {
		double d;
		if (kind == 0) {
			d = fabs(hypot(v.x[i], v.y[i]) - R);
			d = fmax(d, fabs(v.z[i]));
		} else {
			double p[3] = {v.x[i], v.y[i], v.z[i]};
			d = helix_dist(p, R, c, v.x[i] / c);
		}
		err = fmax(err, d);
	}
	/* spacing: new elements are at most l_step long */
	double lmax = 0.0;
	for (size_t i = 0; i + 1 < j.n; i++)
		lmax = fmax(lmax, elem_len(&j, i, i + 1));
	CHECK(lmax <= LS * (1.0 + 1e-3), "curve %d N %zu: element %g > l_step",
	      kind, N, lmax / LS);
	*n_after = j.n;
	js_jet_free(&j);
	rm_free(&r);
	return err;
}

static void test_curves(void)
{
	const double R = 40.0 * LS, c = 0.5 * R;
	const char *name[2] = {"circle", "helix"};
	for (int kind = 0; kind < 2; kind++) {
		double e[4];
		size_t nn[4];
		for (int k = 0; k < 4; k++)
			e[k] =
			    resample_curve(kind, (size_t)8 << k, R, c, &nn[k]);
		printf("%s (R = 40 l_step): max deviation / R for N = 8 16 32 "
		       "64: %.3e %.3e %.3e %.3e; orders",
		       name[kind], e[0] / R, e[1] / R, e[2] / R, e[3] / R);
		for (int k = 0; k < 3; k++) {
			double ord = log2(e[k] / e[k + 1]);
			printf(" %.2f", ord);
			CHECK(ord > 1.8, "%s: order %.2f between N = %d and %d",
			      name[kind], ord, 8 << k, 16 << k);
		}
		printf(" (%zu beads after)\n", nn[3]);
		CHECK(e[3] < 1e-4 * R, "%s: error %g at N = 64", name[kind],
		      e[3] / R);
	}
}

/* ---- straight uniform jet ---------------------------------------------------
 */

static void test_straight(void)
{
	const size_t N = 12;
	const double el = 3.3 * LS, st0 = 2.5, V = 3.3 * case5_units().V0s;
	remesher r;
	rm_init(&r, 3);
	param_set(&r.par, "threshold", 2.0 * LSTEP_CM);
	CHECK(rm_create(&r) == JS_OK, "create");
	js_jet j;
	jet_new(&j, 3, N);
	js_state_view v = js_jet_view(&j);
	for (size_t i = 0; i < N; i++) {
		v.x[i] = el * (double)(N - 1 - i); /* nozzle at 0 */
		v.vx[i] = 0.1 + 0.02 * v.x[i];
		v.vy[i] = 0.05;
		v.vz[i] = -0.01;
		v.st[i] = st0;
		j.vol[i] = V;
		j.m[i] = j.q[i] = 3.3;
	}
	double t0[3], t1[3];
	totals(&j, t0);
	double x0 = v.x[0], vx0 = v.vx[0];
	CHECK(step(&r, &j) == 1, "straight: no remesh");
	v = js_jet_view(&j);
	size_t want = 1 + (size_t)ceil((double)(N - 1) * 3.3 - 1e-9);
	CHECK(j.n == want, "straight: %zu beads, want %zu", j.n, want);
	CHECK(v.x[0] == x0 && v.vx[0] == vx0 && v.x[j.n - 1] == 0.0,
	      "straight: end beads moved");
	double L = el * (double)(N - 1), h = L / (double)(j.n - 1);
	double e_pos = 0.0, e_len = 0.0, e_st = 0.0, e_rad = 0.0, e_v = 0.0,
	       e_rho = 0.0;
	double rad0 = sqrt(V / (M_PI * el));
	for (size_t i = 0; i < j.n; i++) {
		e_pos = fmax(e_pos, fabs(v.y[i]) + fabs(v.z[i]));
		e_pos = fmax(e_pos, fabs(v.x[i] - (L - h * (double)i)) / L);
		e_v = fmax(e_v, fabs(v.vx[i] - (0.1 + 0.02 * v.x[i])));
		e_v = fmax(e_v, fabs(v.vy[i] - 0.05) + fabs(v.vz[i] + 0.01));
		if (i + 1 < j.n) {
			double l = elem_len(&j, i, i + 1);
			e_len = fmax(e_len, fabs(l - h) / h);
			e_st = fmax(e_st, fabs(v.st[i] - st0) / st0);
			e_rad = fmax(e_rad,
				     fabs(sqrt(j.vol[i] / (M_PI * l)) - rad0) /
					 rad0);
			e_rho = fmax(e_rho, fabs(j.m[i] / j.vol[i] - 3.3 / V) /
						(3.3 / V));
			e_rho = fmax(e_rho, fabs(j.q[i] / j.vol[i] - 3.3 / V) /
						(3.3 / V));
		}
	}
	printf("straight jet: %zu -> %zu beads; deviations: position %.1e, "
	       "length %.1e, stress %.1e, radius %.1e, velocity %.1e, "
	       "density %.1e\n",
	       N, j.n, e_pos, e_len, e_st, e_rad, e_v, e_rho);
	CHECK(e_pos < 1e-14, "straight: positions off by %g", e_pos);
	CHECK(e_len < 1e-12, "straight: lengths not uniform (%g)", e_len);
	CHECK(e_st < 1e-14, "straight: stress changed by %g", e_st);
	CHECK(e_rad < 1e-12, "straight: radius changed by %g", e_rad);
	CHECK(e_v < 1e-14, "straight: velocity changed by %g", e_v);
	CHECK(e_rho < 1e-12, "straight: densities changed by %g", e_rho);
	totals(&j, t1);
	for (int k = 0; k < 3; k++)
		CHECK(fabs(t1[k] - t0[k]) <= 1e-13 * fabs(t0[k]),
		      "straight: total %d %.17g -> %.17g", k, t0[k], t1[k]);
	/* a second pass finds nothing to do and changes no bit */
	size_t n1 = j.n;
	double *copy = malloc((size_t)j.ncomp * n1 * sizeof(double));
	memcpy(copy, j.state, (size_t)j.ncomp * n1 * sizeof(double));
	CHECK(step(&r, &j) == 0, "straight: remeshed twice");
	CHECK(j.n == n1 && memcmp(copy, j.state,
				  (size_t)j.ncomp * n1 * sizeof(double)) == 0,
	      "straight: state changed without a remesh");
	CHECK(r.ctx.nref == 1, "straight: nref %d", r.ctx.nref);
	free(copy);
	js_jet_free(&j);
	rm_free(&r);
}

/* The plugins' components through a remesh of a bent, non-uniform jet.
 * Given the values of the mass (extensive) and of the stress (intensive),
 * they must come out as the mass and the stress do, bit for bit: the
 * remesher treats them with the same fits and the same conservation. The
 * sum of the extensive one holds to rounding, and the nozzle row keeps its
 * values. */
static void test_components(void)
{
	const size_t N = 14;
	remesher r;
	rm_init(&r, 3);
	param_set(&r.par, "threshold", 2.0 * LSTEP_CM);
	CHECK(rm_create(&r) == JS_OK, "components: create");
	js_jet j;
	mock_ncomps = 2;
	CHECK(js_jet_alloc(&j, 3, 2, N) == JS_OK, "components: alloc");
	CHECK(js_jet_set_count(&j, N) == JS_OK, "components: count");
	memset(j.state, 0, (size_t)j.ncomp * N * sizeof(double));
	js_state_view v = js_jet_view(&j);
	const js_bead_comp load = {7}, field = {8};
	double *cl = js_bead_values(&j, load), *cf = js_bead_values(&j, field);
	const double V0s = case5_units().V0s, el = 3.1 * LS;
	for (size_t i = 0; i < N; i++) {
		double d = (double)i;
		v.x[i] = el * (double)(N - 1 - i); /* nozzle at 0 */
		v.y[i] = 0.3 * el * sin(0.7 * d);
		v.vx[i] = 0.1;
		j.vol[i] = V0s * (1.0 + 0.05 * d);
		j.frozen[i] = 0; /* the storage is not cleared */
		j.q[i] = 1.0;
		j.m[i] = cl[i] = 0.3 + 0.2 * sin(0.9 * d);
		v.st[i] = cf[i] = 2.0 + 3.0 * v.x[i] + cos(d);
	}
	double sum0 = 0.0, sum1 = 0.0;
	for (size_t i = 0; i + 1 < N; i++)
		sum0 += cl[i];
	const double last_l = cl[N - 1], last_f = cf[N - 1];
	CHECK(step(&r, &j) == 1, "components: no remesh");
	v = js_jet_view(&j);
	cl = js_bead_values(&j, load);
	cf = js_bead_values(&j, field);
	size_t differ = 0;
	for (size_t i = 0; i < j.n; i++) {
		sum1 += i + 1 < j.n ? cl[i] : 0.0;
		differ += cl[i] != j.m[i] || cf[i] != v.st[i];
	}
	double e_sum = fabs(sum1 - sum0) / sum0;
	printf("components: %zu -> %zu beads; rows unlike the mass and the "
	       "stress %zu; extensive sum drift %.1e\n",
	       N, j.n, differ, e_sum);
	CHECK(j.n > N, "components: the jet gained no bead");
	CHECK(differ == 0, "components: %zu rows differ from mass/stress",
	      differ);
	CHECK(e_sum < 1e-15, "components: extensive sum moved by %g", e_sum);
	CHECK(cl[j.n - 1] == last_l && cf[j.n - 1] == last_f,
	      "components: the nozzle row changed");
	mock_ncomps = 0;
	js_jet_free(&j);
	rm_free(&r);
}

/* One bead inserted at the nozzle end, as the core does it: the jet moves
 * downstream by l_step, the nozzle row moves one row on, the new bead
 * (marker 1, no tag) sits l_step from the nozzle. */
static void insert_bead(js_jet *j)
{
	const size_t n = j->n;
	CHECK(js_jet_resize_state(j, n + 1) == JS_OK, "anchors: resize");
	js_state_view v = js_jet_view(j);
	for (int c = 0; c < j->ncomp; c++) {
		double *col = j->state + (size_t)c * (n + 1);
		col[n] = col[n - 1];
	}
	j->m[n] = j->m[n - 1];
	j->q[n] = j->q[n - 1];
	j->vol[n] = j->vol[n - 1];
	j->frozen[n] = 0;
	for (size_t i = 0; i + 1 < n; i++)
		v.x[i] += LS;
	for (int c = 0; c < j->ncomp; c++)
		j->state[(size_t)c * (n + 1) + n - 1] = 0.0;
	v.x[n - 1] = LS;
	v.vx[n - 1] = 0.1;
	js_bead_values(j, (js_bead_comp){8})[n - 1] = 1.0;
	j->m[n - 1] = j->q[n - 1] = 1.0;
	j->vol[n - 1] = case5_units().V0s;
}

/* Anchors (the development line's `dynamic refinement anchor`): the
 * initial jet's interior beads one per anchor of arc length from the
 * nozzle, then one inserted bead per anchor of inserted jet (the first
 * inserted bead starts the count); a remesh keeps every tagged bead
 * bit for bit (position, velocity, tag) and gives each stretch between
 * two of them ceil(length / spacing) equal elements: on a straight jet
 * stretched to 2.5 l_step per element, the stretches of 1, 5, 10, 5 and 1
 * old elements get 3 + 13 + 25 + 13 + 3 = 57 new elements (without
 * anchors ceil(55) = 55). */
static void test_anchors(void)
{
	static const char *const names[2] = {"anchor", "anchor_new"};
	const unsigned flags0 = mock_comp_flags[0], flags1 = mock_comp_flags[1];
	mock_names = names;
	mock_comp_flags[0] = JS_BEAD_EXTENSIVE | JS_BEAD_DISCRETE;
	mock_comp_flags[1] = 0;
	mock_ncomps = 2;
	remesher r;
	rm_init(&r, 3);
	param_set(&r.par, "threshold", 2.0 * LSTEP_CM);
	param_set(&r.par, "anchor", 5.0 * LSTEP_CM);
	CHECK(rm_create(&r) == JS_OK, "anchors: create");
	const size_t N = 12;
	const js_bead_comp tagc = {7}, newc = {8};
	js_jet j;
	CHECK(js_jet_alloc(&j, 3, 2, N) == JS_OK, "anchors: alloc");
	CHECK(js_jet_set_count(&j, N) == JS_OK, "anchors: count");
	memset(j.state, 0, (size_t)j.ncomp * N * sizeof(double));
	js_state_view v = js_jet_view(&j);
	for (size_t i = 0; i < N; i++) {
		v.x[i] = LS * (double)(N - 1 - i); /* nozzle at 0 */
		v.vx[i] = 0.1;
		j.m[i] = j.q[i] = 1.0;
		j.vol[i] = case5_units().V0s;
		j.frozen[i] = 0;
		js_bead_values(&j, newc)[i] = 1.0;
	}
	/* t = 0: the initial jet, elements of l_step: tags 5 and 10 l_step
	 * from the nozzle, rows 6 and 1 */
	CHECK(step(&r, &j) == 0, "anchors: remeshed a jet without long "
				 "elements");
	for (int k = 0; k < 11; k++) {
		j.nstep++;
		insert_bead(&j);
		CHECK(step(&r, &j) == 0, "anchors: remesh at insertion %d", k);
	}
	/* inserted bead k (1..11) is row N - 2 + k: k = 6 and 11 tagged */
	const size_t want[4] = {1, 6, N + 4, N + 9};
	size_t ntag = 0, bad = 0;
	double *tag = js_bead_values(&j, tagc), *fr = js_bead_values(&j, newc);
	for (size_t i = 0; i < j.n; i++) {
		int t = tag[i] != 0.0;
		int w = 0;
		for (int k = 0; k < 4; k++)
			w |= i == want[k];
		ntag += (size_t)t;
		bad += (size_t)(t != w) + (fr[i] != 0.0);
	}
	printf("anchors: %zu beads, %zu tags (rows 1, 6, %zu, %zu wanted), "
	       "%zu wrong\n",
	       j.n, ntag, want[2], want[3], bad);
	CHECK(j.n == N + 11 && ntag == 4 && bad == 0,
	      "anchors: %zu tags, %zu rows wrong", ntag, bad);
	/* stretch to 2.5 l_step per element and remesh */
	v = js_jet_view(&j);
	double tx[4], tv[4];
	for (size_t i = 0; i < j.n; i++) {
		v.x[i] *= 2.5;
		v.vx[i] = 0.1 + 0.01 * (double)i;
	}
	for (int k = 0; k < 4; k++) {
		tx[k] = v.x[want[k]];
		tv[k] = v.vx[want[k]];
	}
	j.nstep++;
	CHECK(step(&r, &j) == 1, "anchors: no remesh of the stretched jet");
	v = js_jet_view(&j);
	tag = js_bead_values(&j, tagc);
	size_t kk = 0, same = 0, last = 0;
	double dev = 0.0;
	for (size_t i = 0; i < j.n; i++) {
		if (tag[i] == 0.0 && i + 1 < j.n)
			continue;
		if (tag[i] != 0.0 && kk < 4) {
			same += v.x[i] == tx[kk] && v.vx[i] == tv[kk];
			kk++;
		}
		/* the elements since the last kept bead: equal */
		double seg = v.x[last] - v.x[i], q = (double)(i - last);
		for (size_t e = last; e < i; e++)
			dev = fmax(dev, fabs((v.x[e] - v.x[e + 1]) - seg / q) /
					    (seg / q));
		last = i;
	}
	printf("anchors: remeshed to %zu elements (57 wanted), %zu of 4 "
	       "anchors kept bit for bit, element spread %.1e\n",
	       j.n - 1, same, dev);
	CHECK(j.n - 1 == 57, "anchors: %zu new elements", j.n - 1);
	CHECK(kk == 4 && same == 4, "anchors: %zu tags, %zu kept", kk, same);
	/* achieved 9.1e-15 (rounding of the fitted positions) */
	CHECK(dev < 5e-14, "anchors: unequal elements, spread %g", dev);
	js_jet_free(&j);
	rm_free(&r);
	mock_ncomps = 0;
	mock_names = mock_load_names;
	mock_comp_flags[0] = flags0;
	mock_comp_flags[1] = flags1;
}

/* JS_BEAD_BOUNDED: a drying jet's lost solvent, per element volume between
 * 0 and a floor that many elements sit at (a plateau the spline would
 * overshoot): every new density stays within the old range to rounding,
 * and the sum holds. */
static void test_bounded(void)
{
	const size_t N = 24;
	remesher r;
	rm_init(&r, 3);
	param_set(&r.par, "threshold", 2.0 * LSTEP_CM);
	CHECK(rm_create(&r) == JS_OK, "bounded: create");
	js_jet j;
	mock_ncomps = 1;
	mock_comp_flags[0] = JS_BEAD_EXTENSIVE | JS_BEAD_BOUNDED;
	CHECK(js_jet_alloc(&j, 3, 1, N) == JS_OK, "bounded: alloc");
	CHECK(js_jet_set_count(&j, N) == JS_OK, "bounded: count");
	memset(j.state, 0, (size_t)j.ncomp * N * sizeof(double));
	js_state_view v = js_jet_view(&j);
	double *cl = js_bead_values(&j, (js_bead_comp){7});
	const double V0s = case5_units().V0s, el = 3.1 * LS, top = 0.9;
	for (size_t i = 0; i < N; i++) {
		double d = (double)i;
		v.x[i] = el * (double)(N - 1 - i);
		v.y[i] = 0.3 * el * sin(0.7 * d);
		v.vx[i] = 0.1;
		j.vol[i] = V0s * (1.0 + 0.05 * d);
		j.frozen[i] = 0;
		j.q[i] = j.m[i] = 1.0;
		/* the leading half at the floor, then a steep fall to 0 */
		double dens = i < N / 2 ? top : top * exp(-2.0 * (d - N / 2));
		cl[i] = dens * j.vol[i];
	}
	double sum0 = 0.0, sum1 = 0.0, worst = 0.0;
	for (size_t i = 0; i + 1 < N; i++)
		sum0 += cl[i];
	CHECK(step(&r, &j) == 1, "bounded: no remesh");
	cl = js_bead_values(&j, (js_bead_comp){7});
	for (size_t i = 0; i + 1 < j.n; i++) {
		sum1 += cl[i];
		worst = fmax(worst, cl[i] / j.vol[i] / top - 1.0);
		worst = fmax(worst, -cl[i] / j.vol[i] / top);
	}
	double e_sum = fabs(sum1 - sum0) / sum0;
	printf("bounded: %zu -> %zu beads; largest excursion beyond the old "
	       "range %.1e (of the floor); sum drift %.1e\n",
	       N, j.n, worst, e_sum);
	CHECK(j.n > N, "bounded: the jet gained no bead");
	/* measured: 0 and 7.8e-16; without JS_BEAD_BOUNDED the same jet
	 * leaves the range by 9.9e-10 */
	CHECK(worst < 1e-15, "bounded: a density left the old range by %g",
	      worst);
	CHECK(e_sum < 1e-15, "bounded: the sum moved by %g", e_sum);
	mock_ncomps = 0;
	mock_comp_flags[0] = JS_BEAD_EXTENSIVE;
	js_jet_free(&j);
	rm_free(&r);
}

/* volume_loss = original: one remesh loses the volume (and the mass and
 * charge) of one kept bead when beads are frozen, of two when none is, as
 * the original's index shift does (spec section 8.2); none loses nothing */
static void test_volume_loss(void)
{
	const double V0s = case5_units().V0s;
	for (int frozen = 0; frozen < 2; frozen++)
		for (int lose = 0; lose < 2; lose++) {
			const size_t N = 16, NL = 9; /* rows 0..NL-1 long */
			remesher r;
			rm_init(&r, 3);
			param_set(&r.par, "threshold", 2.0 * LSTEP_CM);
			for (size_t i = 0; i < r.par.n; i++)
				if (strcmp(r.par.decl[i].key, "volume_loss") ==
				    0)
					r.par.v[i].str =
					    lose ? "original" : "none";
			CHECK(rm_create(&r) == JS_OK, "create");
			js_jet j;
			jet_new(&j, 3, N);
			js_state_view v = js_jet_view(&j);
			/* from the nozzle (x = 0) out: short elements of
			 * one bead's volume, then long ones of 3.3 */
			double x = 0.0;
			for (size_t k = 0; k < N; k++) {
				size_t i = N - 1 - k;
				v.x[i] = x;
				x += i <= NL ? 3.3 * LS : 0.5 * LS;
				if (i < NL) {
					j.vol[i] = 3.3 * V0s;
					j.m[i] = j.q[i] = 3.3;
				}
			}
			if (frozen)
				j.frozen[0] = 1;
			double t0[3], t1[3];
			totals(&j, t0);
			CHECK(step(&r, &j) == 1, "volume loss: no remesh");
			totals(&j, t1);
			double lost = lose ? (frozen ? 1.0 : 2.0) : 0.0;
			for (int k = 0; k < 3; k++) {
				/* volume in V0s; mass and charge in beads */
				double unit = k == 2 ? V0s : 1.0;
				double d = (t0[k] - t1[k]) / unit;
				CHECK(
				    fabs(d - lost) <= 1e-12 * t0[k] / unit,
				    "volume_loss %s, frozen %d: total %d lost "
				    "%.15g beads, want %g",
				    lose ? "original" : "none", frozen, k, d,
				    lost);
			}
			double rho = 0.0;
			for (size_t i = 0; i < j.n; i++)
				rho = fmax(rho,
					   fabs(j.m[i] / j.vol[i] * V0s - 1.0));
			CHECK(rho <= 1e-12, "volume loss: density off by %g",
			      rho);
			printf("volume_loss = %s, %s frozen bead: %zu -> %zu "
			       "beads, %.15g bead volumes lost\n",
			       lose ? "original" : "none", frozen ? "a" : "no",
			       N, j.n, (t0[2] - t1[2]) / V0s);
			js_jet_free(&j);
			rm_free(&r);
		}
}

/* ---- conservation over 1000 remeshes of a moving jet --------------------- */

/* Deterministic uniform numbers in [0, 1). */
static unsigned long long rng_state = 88172645463325252ULL;
static double urand(void)
{
	rng_state ^= rng_state << 13;
	rng_state ^= rng_state >> 7;
	rng_state ^= rng_state << 17;
	return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

/* Erases row r (a collector taking the first free bead). */
static void erase_row(js_jet *j, size_t r)
{
	size_t n = j->n, n1 = n - 1;
	for (int c = 0; c < j->ncomp; c++) {
		double *src = j->state + (size_t)c * n;
		double *dst = j->state + (size_t)c * n1;
		memmove(dst, src, r * sizeof(double));
		memmove(dst + r, src + r + 1, (n - r - 1) * sizeof(double));
	}
	memmove(j->m + r, j->m + r + 1, (n - r - 1) * sizeof(double));
	memmove(j->q + r, j->q + r + 1, (n - r - 1) * sizeof(double));
	memmove(j->vol + r, j->vol + r + 1, (n - r - 1) * sizeof(double));
	memmove(j->frozen + r, j->frozen + r + 1, n - r - 1);
	if (j->blocked != JS_NONE && j->blocked > r)
		j->blocked--;
	j->n = n1;
}

/* The bent centre line of the moving jet at parameter d from the nozzle. */
static void centre(double d, double ph, double p[3])
{
	const double D = 30.0 * LS, B = 3.0 * LS;
	p[0] = d;
	p[1] = B * sin(M_PI * d / D) * sin(ph);
	p[2] = B * (1.0 - cos(M_PI * d / D)) * cos(ph);
}

/* acc += x, compensated: the collected and inserted totals must not
 * drift either */
static void kahan_add(double *acc, double *comp, double x)
{
	double y = x - *comp, t = *acc + y;
	*comp = (t - *acc) - y;
	*acc = t;
}

/* Puts bead b at l_step from the nozzle towards bead `to`. */
static void place_blocked(js_jet *j, size_t b, size_t to)
{
	js_state_view v = js_jet_view(j);
	size_t nz = j->n - 1;
	double g = LS / elem_len(j, to, nz);
	v.x[b] = v.x[nz] + g * (v.x[to] - v.x[nz]);
	v.y[b] = v.y[nz] + g * (v.y[to] - v.y[nz]);
	v.z[b] = v.z[nz] + g * (v.z[to] - v.z[nz]);
}

/* The plugins' components of rows the collector took in move_jet (a jet
 * with components: test_discrete), summed since the reset. */
static double comp_removed[2];

/* One step of a flowing, stretching jet: the free beads 3..n-3 move out
 * along a bent centre line (its bend turning with the step) by half an
 * l_step, each element stretched by 1 + 3 beta (d/L)^2, most at the tip;
 * free beads beyond Lmax from the nozzle are taken away (a collector) and
 * a bead is let in at the nozzle as insertion.h does (release the blocked
 * bead when the last free one is 2 l_step out, block a new one). */
static void move_jet(js_jet *j, int it, double io[2][3], double ioc[2][3])
{
	const double beta = 0.3, Lmax = 40.0 * LS, ph = 0.3 * it;
	size_t n = j->n, nz = n - 1;
	size_t last = n - 3; /* last free bead; n-2 is blocked */
	double *d = malloc(n * sizeof *d);
	/* arc from the nozzle, through the skip element */
	double s = elem_len(j, last, nz);
	d[last] = s;
	for (size_t i = last; i-- > 3;) {
		s += elem_len(j, i, i + 1);
		d[i] = s;
	}
	js_state_view v = js_jet_view(j);
	for (size_t i = 3; i <= last; i++) {
		double x = d[i] / s;
		double dp = 0.5 * LS + d[i] * (1.0 + beta * x * x);
		double p[3];
		centre(dp, ph, p);
		v.x[i] = p[0];
		v.y[i] = p[1];
		v.z[i] = p[2];
		v.vx[i] = 1.0 + dp / s;
		v.vy[i] = 0.1 * cos(3.0 * dp / s + ph);
		v.vz[i] = 0.05 * dp / s;
		v.st[i] = 3.0 + sin(5.0 * dp / s);
	}
	free(d);
	/* the collector: keep the free jet within Lmax of the nozzle */
	while (j->n > 8) {
		js_state_view w = js_jet_view(j);
		double r2 = w.x[3] * w.x[3] + w.y[3] * w.y[3] + w.z[3] * w.z[3];
		if (r2 <= Lmax * Lmax)
			break;
		kahan_add(&io[0][0], &ioc[0][0], j->m[3]);
		kahan_add(&io[0][1], &ioc[0][1], j->q[3]);
		kahan_add(&io[0][2], &ioc[0][2], j->vol[3]);
		for (int c = 7; c < j->ncomp && c < 9; c++)
			comp_removed[c - 7] += j->state[(size_t)c * j->n + 3];
		erase_row(j, 3);
	}
	/* the nozzle */
	n = j->n;
	if (elem_len(j, n - 3, n - 1) >= 2.0 * LS) {
		size_t b = n - 2;
		place_blocked(j, b, n - 3);
		v = js_jet_view(j);
		v.st[b] = 0.0;
		v.vx[b] = 1.0;
		v.vy[b] = v.vz[b] = 0.0;
		CHECK(js_jet_insert(j, n - 1) == JS_OK, "insert");
		n = j->n;
		j->m[n - 2] = 1.0;
		j->q[n - 2] = 1.0;
		j->vol[n - 2] = case5_units().V0s;
		kahan_add(&io[1][0], &ioc[1][0], 1.0);
		kahan_add(&io[1][1], &ioc[1][1], 1.0);
		kahan_add(&io[1][2], &ioc[1][2], case5_units().V0s);
		j->blocked = n - 2;
	}
	place_blocked(j, n - 2, n - 3);
}

static void test_conservation(void)
{
	remesher r;
	rm_init(&r, 3);
	param_set(&r.par, "threshold", 1.5 * LSTEP_CM);
	CHECK(rm_create(&r) == JS_OK, "create");
	const size_t N = 40;
	js_jet j;
	jet_new(&j, 3, N);
	js_state_view v = js_jet_view(&j);
	const double V0s = case5_units().V0s;
	for (size_t i = 0; i < N; i++) {
		double p[3];
		centre(LS * (double)(N - 1 - i), 0.0, p);
		v.x[i] = p[0];
		v.y[i] = p[1];
		v.z[i] = p[2];
		/* unequal volumes, masses and charges */
		j.vol[i] = V0s * (1.0 + 0.3 * sin((double)i));
		j.m[i] = j.vol[i] / V0s * (1.0 + 0.1 * cos((double)i));
		j.q[i] = j.vol[i] / V0s * (1.0 - 0.2 * sin(2.0 * i));
	}
	/* three frozen beads out at the collector */
	for (size_t i = 0; i < 3; i++) {
		v.x[i] = 60.0 * LS - (double)i * LS;
		v.y[i] = v.z[i] = 0.0;
		j.frozen[i] = 1;
	}
	j.blocked = N - 2;
	/* the frozen and nozzle rows, to see they stay as they are */
	double keep[3][10], nozzle[10];
	for (size_t i = 0; i < 3; i++) {
		for (int c = 0; c < 7; c++)
			keep[i][c] = j.state[(size_t)c * N + i];
		keep[i][7] = j.m[i];
		keep[i][8] = j.q[i];
		keep[i][9] = j.vol[i];
	}
	for (int c = 0; c < 7; c++)
		nozzle[c] = j.state[(size_t)c * N + N - 1];
	nozzle[7] = j.m[N - 1];
	nozzle[8] = j.q[N - 1];
	nozzle[9] = j.vol[N - 1];
	/* the blocked bead as the nozzle inserts them */
	j.m[N - 2] = j.q[N - 2] = 1.0;
	j.vol[N - 2] = V0s;
	place_blocked(&j, N - 2, N - 3);
	double blk[3] = {j.m[N - 2], j.q[N - 2], j.vol[N - 2]};

	/* collected [0] and inserted [1] totals */
	double t0[3], io[2][3] = {{0, 0, 0}, {0, 0, 0}},
		      ioc[2][3] = {{0, 0, 0}, {0, 0, 0}};
	totals(&j, t0);
	double err[3] = {0, 0, 0}, err1 = 0.0;
	int remeshes = 0, steps = 0, bad_rows = 0, bad_blocked = 0, bad = 0;
	size_t nmin = (size_t)-1, nmax = 0;
	for (int it = 0; remeshes < 1000 && it < 5000; it++) {
		move_jet(&j, it, io, ioc);
		steps++;
		double tb[3], ta[3];
		totals(&j, tb);
		remeshes += step(&r, &j);
		totals(&j, ta);
		for (int k = 0; k < 3; k++)
			err1 = fmax(err1, fabs(ta[k] - tb[k]) / fabs(tb[k]));
		size_t n = j.n;
		nmin = n < nmin ? n : nmin;
		nmax = n > nmax ? n : nmax;
		double t1[3];
		totals(&j, t1);
		for (int k = 0; k < 3; k++)
			err[k] = fmax(err[k], fabs((t1[k] + io[0][k]) -
						   (t0[k] + io[1][k])) /
						  fabs(t0[k] + io[1][k]));
		for (size_t i = 0; i < 3; i++) {
			for (int c = 0; c < 7; c++)
				bad_rows +=
				    keep[i][c] != j.state[(size_t)c * n + i];
			bad_rows += keep[i][7] != j.m[i] ||
				    keep[i][8] != j.q[i] ||
				    keep[i][9] != j.vol[i] || !j.frozen[i];
		}
		for (int c = 0; c < 7; c++)
			bad_rows += nozzle[c] != j.state[(size_t)c * n + n - 1];
		bad_rows += nozzle[7] != j.m[n - 1] ||
			    nozzle[8] != j.q[n - 1] ||
			    nozzle[9] != j.vol[n - 1];
		bad_blocked += j.blocked != n - 2 || blk[0] != j.m[n - 2] ||
			       blk[1] != j.q[n - 2] || blk[2] != j.vol[n - 2];
		bad += !all_finite(&j);
		for (size_t i = 3; i + 1 < n; i++)
			bad += j.frozen[i] != 0;
	}
	printf("moving jet: %d remeshes in %d steps, %zu..%zu beads, %.0f "
	       "beads inserted, %.0f bead masses collected; largest relative "
	       "drift of the totals (jet + collected - inserted): mass %.1e, "
	       "charge %.1e, volume %.1e; largest change in one remesh %.1e\n",
	       remeshes, steps, nmin, nmax, io[1][0], io[0][0], err[0], err[1],
	       err[2], err1);
	CHECK(err1 <= 1e-14, "moving jet: one remesh changed a total by %g",
	      err1);
	CHECK(remeshes == 1000, "moving jet: only %d remeshes", remeshes);
	CHECK(r.ctx.nref == remeshes, "nref %d for %d remeshes", r.ctx.nref,
	      remeshes);
	for (int k = 0; k < 3; k++)
		CHECK(err[k] <= 1e-12, "moving jet: total %d drifted by %g", k,
		      err[k]);
	CHECK(bad_rows == 0, "moving jet: frozen or nozzle rows changed (%d)",
	      bad_rows);
	CHECK(bad_blocked == 0, "moving jet: blocked bead lost (%d)",
	      bad_blocked);
	CHECK(bad == 0, "moving jet: non-finite values or frozen new beads");
	CHECK(nmax < 200, "moving jet: the bead count ran away (%zu)", nmax);
	js_jet_free(&j);
	rm_free(&r);
}

/* JS_BEAD_DISCRETE: particles (a count and their added mass, as the
 * particles force declares them) on the moving jet of test_conservation,
 * one on every second inserted bead and a few on the initial jet, through
 * 500 remeshes with frozen beads, insertion and removal. Every remesh:
 * each bead keeps a whole number of particles and a mass that is that
 * number of particle masses (to rounding), the particles keep their order,
 * and each one's arc length from bead 0 moves by at most the length of the
 * new element it sits on; the rows outside the stretch (frozen, blocked,
 * nozzle) keep their values bit for bit; the count in the jet + removed =
 * placed exactly, the mass to 1e-12. With plain JS_BEAD_EXTENSIVE the same
 * jet smears the particles over the new elements (counted, to show the
 * checks can fail). */
typedef struct disc_stats {
	int remeshes;
	size_t placed, moved, nonint, badmass, order, bad_rows;
	double worst_ds;  /* largest |ds| / new element length */
	double mass_bal;  /* jet + removed - placed, relative */
	double count_bal; /* the same for the count, absolute */
	double drift;	  /* largest change of the chain's length, l_step */
} disc_stats;

/* Arc length from bead 0 of chain positions 0..ne-1 into s. */
static void chain_arc(const js_jet *j, double *s)
{
	size_t ne = n_elem(j);
	s[0] = 0.0;
	for (size_t i = 1; i < ne; i++)
		s[i] = s[i - 1] + elem_len(j, i - 1, i);
}

static void run_discrete(unsigned flags, int nrem, disc_stats *st)
{
	memset(st, 0, sizeof *st);
	remesher r;
	rm_init(&r, 3);
	param_set(&r.par, "threshold", 1.5 * LSTEP_CM);
	CHECK(rm_create(&r) == JS_OK, "discrete: create");
	mock_ncomps = 2;
	mock_comp_flags[0] = mock_comp_flags[1] = flags;
	const size_t N = 40;
	const double mp = 0.0371; /* one particle's mass, internal */
	js_jet j;
	CHECK(js_jet_alloc(&j, 3, 2, N) == JS_OK, "discrete: alloc");
	CHECK(js_jet_set_count(&j, N) == JS_OK, "discrete: count");
	memset(j.state, 0, (size_t)j.ncomp * N * sizeof(double));
	js_state_view v = js_jet_view(&j);
	const double V0s = case5_units().V0s;
	double *cnt = js_bead_values(&j, (js_bead_comp){7}),
	       *pm = js_bead_values(&j, (js_bead_comp){8});
	for (size_t i = 0; i < N; i++) {
		double p[3];
		centre(LS * (double)(N - 1 - i), 0.0, p);
		v.x[i] = p[0];
		v.y[i] = p[1];
		v.z[i] = p[2];
		j.vol[i] = V0s * (1.0 + 0.3 * sin((double)i));
		j.m[i] = j.vol[i] / V0s;
		j.q[i] = 1.0;
		j.frozen[i] = 0;
		/* 1 on every third free bead, 2 on some, and the frozen and
		 * nozzle rows carry theirs too */
		double c = i % 3 == 0 ? (i % 9 == 0 ? 2.0 : 1.0) : 0.0;
		for (int k = 0; k < (int)c; k++) {
			cnt[i] += 1.0;
			pm[i] += mp;
		}
		st->placed += (size_t)c;
	}
	double placed_m = 0.0;
	for (size_t i = 0; i < N; i++)
		placed_m += pm[i];
	for (size_t i = 0; i < 3; i++) {
		v.x[i] = 60.0 * LS - (double)i * LS;
		v.y[i] = v.z[i] = 0.0;
		j.frozen[i] = 1;
	}
	j.blocked = N - 2;
	j.m[N - 2] = j.q[N - 2] = 1.0;
	j.vol[N - 2] = V0s;
	place_blocked(&j, N - 2, N - 3);
	double io[2][3] = {{0, 0, 0}, {0, 0, 0}},
	       ioc[2][3] = {{0, 0, 0}, {0, 0, 0}};
	comp_removed[0] = comp_removed[1] = 0.0;
	enum { CAP = 1024 };
	double *s0 = malloc(CAP * sizeof *s0), *s1 = malloc(CAP * sizeof *s1);
	int inserted = 0;
	for (int it = 0; st->remeshes < nrem && it < 5 * nrem; it++) {
		double before = io[1][0];
		move_jet(&j, it, io, ioc);
		if (io[1][0] > before && ++inserted % 2 == 0) {
			/* the new blocked bead gets a particle */
			js_bead_values(&j, (js_bead_comp){7})[j.n - 2] += 1.0;
			js_bead_values(&j, (js_bead_comp){8})[j.n - 2] += mp;
			placed_m += mp;
			st->placed++;
		}
		size_t n = j.n, ne = n_elem(&j);
		if (n >= CAP) {
			CHECK(0, "discrete: the jet grew to %zu beads", n);
			break;
		}
		/* the particles' arc lengths before, in chain order */
		cnt = js_bead_values(&j, (js_bead_comp){7});
		chain_arc(&j, s0);
		size_t np0 = 0;
		double *pos0 = malloc((size_t)(st->placed + 1) * sizeof *pos0);
		for (size_t i = 0; i < ne; i++)
			for (double c = cnt[i]; c >= 0.5; c -= 1.0)
				pos0[np0++] = s0[i];
		/* the rows a remesh may not touch: frozen, blocked, nozzle */
		double fixed[2][5];
		for (int c = 0; c < 2; c++) {
			const double *x =
			    js_bead_values(&j, (js_bead_comp){7 + c});
			fixed[c][0] = x[0], fixed[c][1] = x[1],
			fixed[c][2] = x[2];
			fixed[c][3] = x[n - 2], fixed[c][4] = x[n - 1];
		}
		const double len0 = s0[ne - 1];
		int ch = step(&r, &j);
		st->remeshes += ch;
		n = j.n;
		ne = n_elem(&j);
		if (n >= CAP) {
			CHECK(0, "discrete: the jet grew to %zu beads", n);
			break;
		}
		cnt = js_bead_values(&j, (js_bead_comp){7});
		pm = js_bead_values(&j, (js_bead_comp){8});
		for (int c = 0; c < 2; c++) {
			const double *x =
			    js_bead_values(&j, (js_bead_comp){7 + c});
			st->bad_rows +=
			    fixed[c][0] != x[0] || fixed[c][1] != x[1] ||
			    fixed[c][2] != x[2] || fixed[c][3] != x[n - 2] ||
			    fixed[c][4] != x[n - 1];
		}
		for (size_t i = 0; i < n; i++) {
			st->nonint += cnt[i] != floor(cnt[i]) || cnt[i] < 0.0;
			st->badmass += cnt[i] == 0.0
					   ? pm[i] != 0.0
					   : fabs(pm[i] - cnt[i] * mp) >
						 1e-14 * cnt[i] * mp;
		}
		chain_arc(&j, s1);
		st->drift = fmax(st->drift, fabs(s1[ne - 1] - len0) / LS);
		size_t np1 = 0;
		for (size_t i = 0; i < ne; i++)
			for (double c = cnt[i]; c >= 0.5; c -= 1.0) {
				if (np1 < np0 && ch) {
					double l =
					    elem_len(&j, i, up_of(&j, i));
					double d = fabs(s1[i] - pos0[np1]) / l;
					st->worst_ds = fmax(st->worst_ds, d);
					st->moved += s1[i] != pos0[np1];
				}
				np1++;
			}
		st->order += ch && np1 != np0;
		free(pos0);
		/* the balances: in the jet (every row) + removed = placed */
		double cj = 0.0, mj = 0.0;
		for (size_t i = 0; i < n; i++) {
			cj += cnt[i];
			mj += pm[i];
		}
		st->count_bal = fmax(st->count_bal, fabs(cj + comp_removed[0] -
							 (double)st->placed));
		st->mass_bal =
		    fmax(st->mass_bal,
			 fabs(mj + comp_removed[1] - placed_m) / placed_m);
	}
	free(s0);
	free(s1);
	mock_ncomps = 0;
	mock_comp_flags[0] = JS_BEAD_EXTENSIVE;
	mock_comp_flags[1] = 0;
	js_jet_free(&j);
	rm_free(&r);
}

static void test_discrete(void)
{
	disc_stats d, e;
	run_discrete(JS_BEAD_EXTENSIVE | JS_BEAD_DISCRETE, 500, &d);
	printf("discrete: %d remeshes, %zu particles placed (%.0f removed), "
	       "%zu moved; beads with a fractional count %zu, with a mass not "
	       "the count's %zu; largest arc-length shift %.3f new element "
	       "lengths (the chain's length changed by at most %.1e l_step "
	       "in a remesh); balances: count %.1e, mass %.1e; rows outside "
	       "the stretch changed %zu\n",
	       d.remeshes, d.placed, comp_removed[0], d.moved, d.nonint,
	       d.badmass, d.worst_ds, d.drift, d.count_bal, d.mass_bal,
	       d.bad_rows);
	CHECK(d.remeshes == 500, "discrete: only %d remeshes", d.remeshes);
	CHECK(comp_removed[0] > 10.0 && d.placed > 100,
	      "discrete: too few particles placed (%zu) or removed (%g)",
	      d.placed, comp_removed[0]);
	CHECK(d.moved > 0, "discrete: no particle changed its bead");
	CHECK(d.nonint == 0, "discrete: %zu fractional counts", d.nonint);
	CHECK(d.badmass == 0, "discrete: %zu masses not whole particles",
	      d.badmass);
	CHECK(d.order == 0, "discrete: particles lost or gained (%zu)",
	      d.order);
	/* measured 0.997: the remesher's bound is 1 in the old polygon's arc
	 * length; the slack is for the new polygon's (its beads lie on the
	 * fitted curve: the chain's length changes by up to 1.5e-3 l_step in
	 * a remesh here, new elements are 0.25..1 l_step) */
	CHECK(d.worst_ds <= 1.0 + 1e-2,
	      "discrete: a particle moved %.3f elements", d.worst_ds);
	CHECK(d.count_bal == 0.0, "discrete: count balance %g", d.count_bal);
	CHECK(d.mass_bal <= 1e-12, "discrete: mass balance %g", d.mass_bal);
	CHECK(d.bad_rows == 0, "discrete: %zu fixed rows changed", d.bad_rows);
	/* the same jet, the components plain extensive */
	run_discrete(JS_BEAD_EXTENSIVE, 100, &e);
	printf("discrete: the same jet with JS_BEAD_EXTENSIVE alone: %zu "
	       "fractional counts in %d remeshes\n",
	       e.nonint, e.remeshes);
	CHECK(e.nonint > 0, "discrete: plain extensive kept whole counts");
}

/* ---- kinks, hairpins, random jets -------------------------------------------
 */

/* Remeshes the jet once; checks finiteness, conservation and the shortest
 * new element; returns that length in units of l_step. */
static double remesh_checked(remesher *r, js_jet *j, const char *what,
			     int want_change)
{
	snap old;
	snap_take(&old, j);
	double t0[3], t1[3];
	totals(j, t0);
	int ch = step(r, j);
	if (want_change)
		CHECK(ch == 1, "%s: no remesh", what);
	CHECK(all_finite(j), "%s: non-finite value", what);
	totals(j, t1);
	for (int k = 0; k < 3; k++)
		CHECK(fabs(t1[k] - t0[k]) <= 1e-13 * fabs(t0[k]),
		      "%s: total %d %.17g -> %.17g", what, k, t0[k], t1[k]);
	double lmin = ch ? min_new_element(&old, j) / LS : INFINITY;
	free(old.pos);
	return lmin;
}

/* Two straight legs of `m` elements of length el joined at a knot with a
 * turn of `deg` degrees; the nozzle ends the second leg. */
static void kinked_jet(js_jet *j, size_t m, double el, double deg)
{
	size_t n = 2 * m + 1;
	jet_new(j, 3, n);
	js_state_view v = js_jet_view(j);
	double th = deg * M_PI / 180.0;
	double dir2[3] = {cos(th), sin(th) * 0.8, sin(th) * 0.6};
	for (size_t i = 0; i <= m; i++) {
		v.x[i] = el * (double)i;
		v.y[i] = v.z[i] = 0.0;
	}
	for (size_t i = m + 1; i < n; i++) {
		double s = el * (double)(i - m);
		v.x[i] = v.x[m] + s * dir2[0];
		v.y[i] = s * dir2[1];
		v.z[i] = s * dir2[2];
	}
	for (size_t i = 0; i < n; i++) {
		v.vx[i] = 1.0 + 0.01 * (double)i;
		v.st[i] = 1.0;
	}
}

static void test_kinks(void)
{
	const double minf = 0.25;
	const double degs[] = {10,  30,	 60,  89,  90,	  91,	  120,
			       150, 170, 175, 179, 179.9, 179.999};
	double worst = INFINITY;
	for (size_t k = 0; k < sizeof degs / sizeof degs[0]; k++) {
		for (int corner = 0; corner < 2; corner++) {
			remesher r;
			rm_init(&r, 3);
			param_set(&r.par, "threshold", 2.0 * LSTEP_CM);
			/* corner 180 never breaks the spline: the merge has
			 * to keep elements long on its own */
			if (corner)
				param_set(&r.par, "corner", 180.0);
			CHECK(rm_create(&r) == JS_OK, "create");
			js_jet j;
			kinked_jet(&j, 5, 3.7 * LS, degs[k]);
			char what[64];
			snprintf(what, sizeof what, "kink %g deg corner %s",
				 degs[k], corner ? "180" : "90");
			double l = remesh_checked(&r, &j, what, 1);
			CHECK(l >= minf, "%s: new element of %.3g l_step", what,
			      l);
			worst = fmin(worst, l);
			js_jet_free(&j);
			rm_free(&r);
		}
	}
	printf("kinked jets (10..179.999 deg): shortest new element %.3f "
	       "l_step\n",
	       worst);

	/* hairpins: out along +x, back along -x a hair apart in y, the turn
	 * at one knot, or over two knots with a tiny element between */
	worst = INFINITY;
	for (int variant = 0; variant < 4; variant++) {
		remesher r;
		rm_init(&r, 3);
		param_set(&r.par, "threshold", 2.0 * LSTEP_CM);
		if (variant >= 2)
			param_set(&r.par, "corner", 180.0);
		CHECK(rm_create(&r) == JS_OK, "create");
		const size_t m = 6;
		const double el = 4.0 * LS, gap = 1e-3 * LS;
		int two = variant % 2;
		size_t n = 2 * m + 1 + (size_t)two;
		js_jet j;
		jet_new(&j, 3, n);
		js_state_view v = js_jet_view(&j);
		for (size_t i = 0; i <= m; i++)
			v.x[i] = el * (double)i;
		size_t i0 = m + 1;
		if (two) {
			v.x[i0] = v.x[m];
			v.y[i0] = gap;
			i0++;
		}
		for (size_t i = i0; i < n; i++) {
			v.x[i] = v.x[m] - el * (double)(i - i0 + 1);
			v.y[i] = gap;
		}
		for (size_t i = 0; i < n; i++)
			v.vx[i] = 1.0;
		char what[64];
		snprintf(what, sizeof what, "hairpin %s, corner %s",
			 two ? "over two knots" : "at a knot",
			 variant >= 2 ? "180" : "90");
		double l = remesh_checked(&r, &j, what, 1);
		CHECK(l >= minf, "%s: new element of %.3g l_step", what, l);
		worst = fmin(worst, l);
		js_jet_free(&j);
		rm_free(&r);
	}
	printf("hairpin jets: shortest new element %.3f l_step\n", worst);

	/* random walks with random turns, element lengths, frozen beads and a
	 * blocked bead; several remeshes each, with jiggling in between */
	worst = INFINITY;
	int n_re = 0;
	for (int trial = 0; trial < 400; trial++) {
		remesher r;
		rm_init(&r, 3);
		param_set(&r.par, "threshold",
			  (1.5 + 3.0 * urand()) * LSTEP_CM);
		if (trial % 3 == 1)
			param_set(&r.par, "corner", 180.0 * urand());
		CHECK(rm_create(&r) == JS_OK, "create");
		size_t n = 4 + (size_t)(40.0 * urand());
		js_jet j;
		jet_new(&j, 3, n);
		js_state_view v = js_jet_view(&j);
		double d[3] = {-1.0, 0.0, 0.0};
		for (size_t i = n - 1; i-- > 0;) {
			double l = LS * (0.2 + 6.0 * urand());
			/* turn by up to 180 degrees */
			double ct = 1.0 - 2.0 * urand() * urand(),
			       ph = 2.0 * M_PI * urand();
			double st = sqrt(fmax(0.0, 1.0 - ct * ct));
			double e1[3], e2[3];
			/* any two unit vectors normal to d */
			double a[3] = {fabs(d[0]) < 0.9 ? 1.0 : 0.0,
				       fabs(d[0]) < 0.9 ? 0.0 : 1.0, 0.0};
			double dot = a[0] * d[0] + a[1] * d[1] + a[2] * d[2];
			for (int c = 0; c < 3; c++)
				e1[c] = a[c] - dot * d[c];
			double ne1 =
			    sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
			for (int c = 0; c < 3; c++)
				e1[c] /= ne1;
			e2[0] = d[1] * e1[2] - d[2] * e1[1];
			e2[1] = d[2] * e1[0] - d[0] * e1[2];
			e2[2] = d[0] * e1[1] - d[1] * e1[0];
			for (int c = 0; c < 3; c++)
				d[c] = ct * d[c] +
				       st * (cos(ph) * e1[c] + sin(ph) * e2[c]);
			v.x[i] = v.x[i + 1] - l * d[0];
			v.y[i] = v.y[i + 1] - l * d[1];
			v.z[i] = v.z[i + 1] - l * d[2];
			v.vx[i] = urand();
			v.vy[i] = urand();
			v.vz[i] = urand();
			v.st[i] = 10.0 * urand() - 2.0;
			j.vol[i] *= 0.2 + urand();
			j.m[i] = j.vol[i] / case5_units().V0s;
			j.q[i] = j.m[i] * (0.5 + urand());
		}
		size_t nf =
		    trial % 4 == 0 ? (size_t)(urand() * (double)(n / 3)) : 0;
		for (size_t i = 0; i < nf; i++)
			j.frozen[i] = 1;
		if (trial % 2 && n > nf + 4) {
			j.blocked = n - 2;
			double dd = elem_len(&j, n - 3, n - 1), g = LS / dd;
			for (int c = 0; c < 3; c++) {
				double *p = j.state + (size_t)c * n;
				p[n - 2] = p[n - 1] + g * (p[n - 3] - p[n - 1]);
			}
		}
		for (int pass = 0; pass < 3; pass++) {
			char what[64];
			snprintf(what, sizeof what, "random jet %d pass %d",
				 trial, pass);
			double l = remesh_checked(&r, &j, what, 0);
			if (isfinite(l)) {
				n_re++;
				CHECK(l >= minf,
				      "%s: new element of %.3g l_step", what,
				      l);
				worst = fmin(worst, l);
			}
			/* jiggle the free beads */
			v = js_jet_view(&j);
			size_t ne = n_elem(&j);
			for (size_t i = 0; i < ne; i++) {
				if (j.frozen[i])
					continue;
				v.x[i] += LS * (urand() - 0.5);
				v.y[i] += LS * (urand() - 0.5);
				v.z[i] += LS * (urand() - 0.5);
			}
		}
		CHECK(r.ctx.nerrors == 0, "random jet %d: errors", trial);
		js_jet_free(&j);
		rm_free(&r);
	}
	printf("random jets: %d remeshes, shortest new element %.3f l_step\n",
	       n_re, worst);
}

/* ---- 1-D
 * ---------------------------------------------------------------------- */

static void test_1d(void)
{
	remesher r;
	rm_init(&r, 1);
	param_set(&r.par, "threshold", 2.0 * LSTEP_CM);
	CHECK(rm_create(&r) == JS_OK, "create");
	const size_t N = 9;
	js_jet j;
	jet_new(&j, 1, N);
	js_state_view v = js_jet_view(&j);
	/* lengths growing towards the tip, like a stretched 1-D jet */
	double x = 0.0;
	v.x[N - 1] = 0.0;
	for (size_t i = N - 1; i-- > 0;) {
		x += LS * (1.0 + 0.8 * (double)(N - 1 - i));
		v.x[i] = x;
		v.vx[i] = sqrt(x);
		v.st[i] = 100.0 / (1.0 + x);
	}
	j.frozen[0] = 1;
	double old_x7 = v.x[7];
	double l = remesh_checked(&r, &j, "1-D jet", 1);
	CHECK(l >= 0.25, "1-D: new element of %.3g l_step", l);
	v = js_jet_view(&j);
	int mono = 1;
	double lmax = 0.0, lfree = 0.0;
	/* element 7 (1.8 l_step, into the nozzle) is below the threshold:
	 * old bead 7 is the upstream end of the new mesh and stays */
	size_t b6 = j.n - 2;
	CHECK(v.x[b6] == old_x7, "1-D: the kept bead moved");
	for (size_t i = 0; i + 1 < j.n; i++) {
		mono &= v.x[i] > v.x[i + 1];
		if (i >= 1)
			lfree = fmax(lfree, v.x[i] - v.x[i + 1]);
		if (i >= 1 && i < b6)
			lmax = fmax(lmax, v.x[i] - v.x[i + 1]);
	}
	CHECK(mono, "1-D: beads out of order");
	CHECK(lmax <= LS * (1.0 + 1e-12), "1-D: new element %g l_step",
	      lmax / LS);
	CHECK(lfree <= 2.0 * LS, "1-D: element %g l_step above the threshold",
	      lfree / LS);
	printf("1-D jet: %zu -> %zu beads, longest new element %.3f l_step\n",
	       N, j.n, lmax / LS);
	js_jet_free(&j);
	rm_free(&r);
}

/* ---- parameters and timing ------------------------------------------------
 */

static void test_params(void)
{
	remesher r;
	rm_init(&r, 3);
	param_set(&r.par, "threshold", 0.1);
	param_set(&r.par, "spacing", 0.2);
	quiet_errors = 1;
	CHECK(rm_create(&r) == JS_ERR_CONFIG && r.ctx.nerrors == 1,
	      "spacing > threshold accepted");
	quiet_errors = 0;
	rm_free(&r);

	/* start and every: remeshes only from `start`, then at most once per
	 * `every` */
	rm_init(&r, 3);
	param_set(&r.par, "threshold", 2.0 * LSTEP_CM);
	param_set(&r.par, "start", 1e-3);
	param_set(&r.par, "every", 1e-3);
	CHECK(rm_create(&r) == JS_OK, "create");
	const double t0 = case5_units().t0;
	js_jet j;
	int got[6];
	const double times[6] = {0.0, 0.9999e-3, 1e-3, 1.5e-3, 1.9999e-3, 2e-3};
	jet_new(&j, 3, 2);
	for (int k = 0; k < 6; k++) {
		/* a fresh two-bead jet, its element 5 l_step long */
		CHECK(js_jet_resize_state(&j, 2) == JS_OK, "resize");
		js_state_view v = js_jet_view(&j);
		v.x[0] = 5.0 * LS;
		v.x[1] = 0.0;
		j.vol[0] = j.vol[1] = case5_units().V0s;
		j.m[0] = j.m[1] = j.q[0] = j.q[1] = 1.0;
		j.t = times[k] / t0;
		got[k] = step(&r, &j);
	}
	CHECK(!got[0] && !got[1] && got[2] && !got[3] && !got[4] && got[5],
	      "start/every: remeshes %d %d %d %d %d %d", got[0], got[1], got[2],
	      got[3], got[4], got[5]);
	CHECK(r.ctx.nref == 2, "start/every: nref %d", r.ctx.nref);
	js_jet_free(&j);
	rm_free(&r);

	/* refine only: a long element among short ones is left alone when
	 * resampling the stretch would not add elements */
	for (int k = 0; k < 4; k++) {
		const size_t nshort[4] = {10, 10, 3, 5};
		const double sp[4] = {2.0, 1.0, 2.0, 1.0}; /* spacing, l_step */
		rm_init(&r, 3);
		param_set(&r.par, "threshold", 2.0 * LSTEP_CM);
		param_set(&r.par, "spacing", sp[k] * LSTEP_CM);
		CHECK(rm_create(&r) == JS_OK, "create");
		size_t n = nshort[k] + 2;
		jet_new(&j, 3, n);
		js_state_view v = js_jet_view(&j);
		/* bead 0 - short elements - long element - nozzle: the whole
		 * jet is the stretch */
		v.x[n - 1] = 0.0;
		for (size_t i = n - 1; i-- > 0;)
			v.x[i] = v.x[i + 1] + (i == n - 2 ? 2.1 : 0.6) * LS;
		int ch = step(&r, &j);
		/* stretch 2.1 + 0.6 m: 10 short at spacing 2 -> 5 < 11, at 1
		 * -> 9 < 11; 3 short at spacing 2 -> 2 < 4; 5 short at spacing
		 * 1 -> 6 = 6 (no gain): all skipped; the same long element
		 * alone (a stretch of one element) is refined */
		CHECK(ch == 0 && j.n == n, "coarsening remesh %d done", k);
		CHECK(js_jet_resize_state(&j, 2) == JS_OK, "resize");
		v = js_jet_view(&j);
		v.x[0] = 2.1 * LS;
		v.x[1] = 0.0;
		ch = step(&r, &j);
		CHECK(ch == 1 && j.n == (sp[k] == 1.0 ? 4u : 3u),
		      "refining remesh %d: changed %d, n %zu", k, ch, j.n);
		js_jet_free(&j);
		rm_free(&r);
	}
}

/* A fresh straight jet along x: n beads, elements of length len_cm (cm)
 * from the nozzle at x = 0, bead 0 furthest. */
static void straight_jet(js_jet *j, size_t n, double len_cm)
{
	CHECK(js_jet_resize_state(j, n) == JS_OK, "resize");
	memset(j->state, 0, (size_t)j->ncomp * n * sizeof(double));
	js_state_view v = js_jet_view(j);
	const double V0s = case5_units().V0s, L0 = case5_units().L0;
	for (size_t i = 0; i < n; i++) {
		v.x[i] = (double)(n - 1 - i) * len_cm / L0;
		j->vol[i] = V0s;
		j->m[i] = j->q[i] = 1.0;
		j->frozen[i] = 0;
	}
	j->blocked = JS_NONE;
}

/* The schedule with steps that do not divide `every` (an adaptive run):
 * a jet due for a remesh at every test, stepped at h = 0.37 every from
 * t = 0. The remeshes must stay on the grid t_1 + k every, each at most
 * one step after its due time; counting `every` from the remesh itself
 * (before this fix) put each one off by the overshoot of the step that
 * ran past the due time, 0.26 every on average here, so that after 40
 * remeshes they were 10.7 every late. Then a test that finds nothing
 * to do makes the wait count from the remesh that follows. */
static void test_schedule(void)
{
	remesher r;
	rm_init(&r, 3);
	param_set(&r.par, "threshold", 0.4);
	param_set(&r.par, "spacing", 0.4);
	param_set(&r.par, "every", 1e-3);
	CHECK(rm_create(&r) == JS_OK, "create");
	const double t0 = case5_units().t0, every = 1e-3, h = 0.37e-3;
	js_jet j;
	jet_new(&j, 3, 2);
	double t_first = -1.0, lag_max = 0.0, lag_min = 0.0;
	int count = 0, k = 0;
	for (; k < 110; k++) {
		const double t = k * h;
		straight_jet(&j, 2, 1.0); /* one element of 1 cm: due */
		j.t = t / t0;
		if (!step(&r, &j))
			continue;
		if (t_first < 0.0)
			t_first = t;
		/* lag behind the grid t_first + count every */
		double lag = t - (t_first + count * every);
		lag_max = fmax(lag_max, lag);
		lag_min = fmin(lag_min, lag);
		count++;
	}
	/* measured: 41 remeshes (0 to 40 ms), lags 0 .. 0.36 ms (< h = 0.37
	 * ms); counting from the remesh (before the fix) gave 37, the last
	 * 3.96 ms behind the grid */
	CHECK(count == 41 && lag_max < h && lag_min > -1e-15,
	      "schedule: %d remeshes, lag %g .. %g s behind the grid (step %g "
	      "s)",
	      count, lag_min, lag_max, h);
	/* a due test that finds the jet fine (elements of 0.3 cm, below the
	 * threshold, for 5 steps from the due time): the wait then counts
	 * from the remesh that follows */
	const double due = t_first + count * every;
	int quiet = 0;
	double t_late = -1.0;
	for (; k < 200 && t_late < 0.0; k++) {
		const double t = k * h;
		int fine = t >= due && quiet < 5;
		quiet += fine;
		straight_jet(&j, 2, fine ? 0.3 : 1.0);
		j.t = t / t0;
		if (step(&r, &j))
			t_late = t;
	}
	CHECK(quiet == 5 && t_late > due + 4.0 * h,
	      "schedule: late remesh at %g s (due %g s)", t_late, due);
	double t_next = -1.0;
	for (; k < 300 && t_next < 0.0; k++) {
		straight_jet(&j, 2, 1.0);
		j.t = k * h / t0;
		if (step(&r, &j))
			t_next = k * h;
	}
	/* the first step at or after t_late + every */
	CHECK(t_next >= t_late + every - 1e-15 && t_next < t_late + every + h,
	      "schedule: after the late remesh at %g s the next at %g s",
	      t_late, t_next);
	js_jet_free(&j);
	rm_free(&r);
}

/* guard = original (spec section 8.1): the whole jet's estimate decides.
 * (a) A long element at the collector end of a jet of short ones: its
 * stretch gains (guard = stretch remeshes it) but the jet resampled at
 * the spacing would have far fewer beads (original: no remesh, no nref).
 * (b) A straight jet of 0.5 cm elements, 10 beads: nint(8 * 0.5 / 0.4) +
 * 2 = 12 > N + 1 = 11, remeshed under both; with 0.45 cm elements nint(9)
 * + 2 = 11, not > 11: only guard = stretch remeshes. (c) Decided but no
 * gain: beads 0..5 frozen 1 cm apart on the plane, then 20 free elements
 * of 0.03 cm and one of 0.45 cm next to the nozzle: the jet's estimate
 * (10.6 cm) passes, the stretch (1.02 cm, 21 elements -> 3) does not: the
 * jet is left alone but nref counts and the wait restarts, as the
 * original's abort after its decision. */
static void test_guard(void)
{
	for (int g = 0; g < 2; g++) {
		remesher r;
		rm_init(&r, 3);
		param_set(&r.par, "threshold", 0.4);
		param_set(&r.par, "spacing", 0.4);
		param_set(&r.par, "every", 1e-3);
		if (g)
			param_str(&r.par, "guard", "original");
		CHECK(rm_create(&r) == JS_OK, "create");
		const double L0 = case5_units().L0, t0 = case5_units().t0;
		js_jet j;
		jet_new(&j, 3, 2);
		/* (a) */
		straight_jet(&j, 23, 0.03);
		js_state_view v = js_jet_view(&j);
		v.x[0] = v.x[1] + 0.5 / L0;
		int ch = step(&r, &j);
		CHECK(ch == !g && r.ctx.nref == !g,
		      "guard %d (a): changed %d, nref %d", g, ch, r.ctx.nref);
		/* (b) */
		for (int e = 0; e < 2; e++) {
			rm_free(&r);
			r.ctx.nref = 0;
			CHECK(rm_create(&r) == JS_OK, "create");
			straight_jet(&j, 10, e ? 0.45 : 0.5);
			ch = step(&r, &j);
			int want = !g || !e;
			CHECK(ch == want && r.ctx.nref == want,
			      "guard %d (b%d): changed %d, nref %d", g, e, ch,
			      r.ctx.nref);
		}
		/* (c) */
		rm_free(&r);
		r.ctx.nref = 0;
		CHECK(rm_create(&r) == JS_OK, "create");
		const size_t nf = 6, ns = 20, n = nf + ns + 2;
		straight_jet(&j, n, 0.03);
		v = js_jet_view(&j);
		/* nozzle at 0, bead n-2 0.45 cm from it, then 0.03 cm apart
		 * down to bead nf, then the frozen beads 2.1 cm apart */
		for (size_t i = n - 1; i-- > 0;) {
			double d = i == n - 2 ? 0.45 : i < nf ? 2.1 : 0.03;
			v.x[i] = v.x[i + 1] + d / L0;
			j.frozen[i] = i < nf;
		}
		/* L - d_n = 6 * 2.1 + 20 * 0.03 = 13.2 cm: nint(33) + 2 = 35 >
		 * N + 1 = 29; the stretch, elements 6..26, 1.05 cm: 3 < 21 */
		j.t = 0.0;
		ch = step(&r, &j);
		CHECK(ch == 0 && j.n == n && r.ctx.nref == g,
		      "guard %d (c): changed %d, n %zu, nref %d", g, ch, j.n,
		      r.ctx.nref);
		/* the wait restarted only where it counted */
		j.t = 0.5e-3 / t0;
		CHECK(step(&r, &j) == 0 && r.ctx.nref == g,
		      "guard %d (c): a test inside the wait", g);
		js_jet_free(&j);
		rm_free(&r);
	}
}

int main(int argc, char **argv)
{
	bindir = argc > 1 ? argv[1] : getenv("JS_BINARY_DIR");
	if (!bindir)
		bindir = ".";
	LS = case5_units().Lstep;
	if (load_plugin() == 0) {
		test_curves();
		test_straight();
		test_components();
		test_anchors();
		test_bounded();
		test_conservation();
		test_discrete();
		test_volume_loss();
		test_kinks();
		test_1d();
		test_params();
		test_schedule();
		test_guard();
	}
	if (plugin_dl)
		dlclose(plugin_dl);
	printf("%d passed, %d failed\n", n_pass, n_fail);
	return n_fail ? 1 : 0;
}
