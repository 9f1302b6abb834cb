/* test_cross_wind.c - unit test of the cross_wind plugin without jetspin:
 * the module is dlopen()ed and driven through a mock js_host, as the core
 * would, on a hand-made chain. It checks the acceleration against the law
 * written in CGS (so the unit conversions are tested too), that only rows
 * [lo, hi) are written, that the nozzle row gets nothing, and that a 1-D run
 * is refused through host->error.
 *
 *   test_cross_wind path/to/cross_wind.so
 */
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include <jetspin/jetspin.h>

static int n_pass, n_fail;

static void check(int ok, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));
static void check(int ok, const char *fmt, ...)
{
	if (ok) {
		n_pass++;
		return;
	}
	n_fail++;
	va_list ap;
	va_start(ap, fmt);
	fprintf(stderr, "FAIL: ");
	vfprintf(stderr, fmt, ap);
	fputc('\n', stderr);
	va_end(ap);
}

/* ---- the mock host: only what a force's create() may call ---------------- */

/* The core's js_registry, js_ctx and js_params are opaque to plugins; a
 * test defines them as it likes. */
struct js_registry {
	const js_plugin *plugin;
};

struct js_ctx {
	js_units u;
	int dim;
	int nerrors;
	js_status last;
	char group[16];
	double group_value;
};

#define NKEYS 3
struct js_params {
	const js_param_decl *decl;
	size_t n;
	js_value v[NKEYS];
};

static int mock_register(js_registry *reg, const js_plugin *plugin)
{
	reg->plugin = plugin;
	return JS_OK;
}

static int mock_error(js_ctx *ctx, js_status st, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	fprintf(stderr, "(expected) plugin error: ");
	vfprintf(stderr, fmt, ap);
	fputc('\n', stderr);
	va_end(ap);
	ctx->nerrors++;
	ctx->last = st;
	return st;
}

static const js_value *mock_param(const js_params *p, const char *key)
{
	for (size_t i = 0; i < p->n; i++)
		if (strcmp(p->decl[i].key, key) == 0)
			return &p->v[i];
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

static void mock_group(js_ctx *ctx, const char *name, double value,
		       double reneker)
{
	(void)reneker;
	snprintf(ctx->group, sizeof ctx->group, "%s", name);
	ctx->group_value = value;
}

static const js_host host = {
	.abi_major = JS_ABI_MAJOR,
	.abi_minor = JS_ABI_MINOR,
	.register_plugin = mock_register,
	.error = mock_error,
	.param = mock_param,
	.units = mock_units,
	.dim = mock_dim,
	.report_group = mock_group,
};

/* A value as the core would validate it: CGS in d, internal in s. */
static void set(js_params *p, const js_units *u, const char *key, double d)
{
	for (size_t i = 0; i < p->n; i++)
		if (strcmp(p->decl[i].key, key) == 0) {
			p->v[i].set = 1;
			p->v[i].d = d;
			p->v[i].s = d / js_units_scale(u, p->decl[i].dim);
			return;
		}
	check(0, "no key %s", key);
}

int main(int argc, char **argv)
{
	const char *path = argc > 1 ? argv[1] : "./cross_wind.so";
	void *dl = dlopen(path, RTLD_NOW | RTLD_LOCAL);
	if (!dl) {
		fprintf(stderr, "dlopen %s: %s\n", path, dlerror());
		return 1;
	}
	js_plugin_init_fn init;
	*(void **)&init = dlsym(dl, JS_PLUGIN_INIT_SYMBOL);
	if (!init) {
		fprintf(stderr, "%s: no %s\n", path, JS_PLUGIN_INIT_SYMBOL);
		return 1;
	}
	js_registry reg = {NULL};
	check(init(&host, &reg) == JS_OK && reg.plugin, "init registers");
	const js_plugin *pl = reg.plugin;
	if (!pl)
		return 1;
	check(pl->kind == JS_PLUGIN_FORCE && strcmp(pl->name, "cross_wind") == 0,
	      "a force named cross_wind");
	check(pl->abi_major == JS_ABI_MAJOR && pl->abi_flags == JS_ABI_FLAGS,
	      "built for this ABI");
	const js_force_ops *ops = pl->ops;
	check(ops->needs & JS_NEED_RADIUS, "asks the core for the radius");
	check(pl->nparams == NKEYS, "%zu parameters", pl->nparams);

	/* scales of configs/demo.ini (see the run log's internal units) */
	js_ctx ctx = {.dim = 3};
	ctx.u.L0 = 0.03487728022;   /* cm */
	ctx.u.t0 = 4e-4;            /* s */
	ctx.u.m0 = 1.318296354e-06; /* g */
	js_params par = {.decl = pl->params, .n = NKEYS};
	const double U = 150.0, rho_a = 1.2e-3, cd = 1.3; /* CGS */
	set(&par, &ctx.u, "wind", U);
	set(&par, &ctx.u, "air_density", rho_a);
	set(&par, &ctx.u, "drag_coefficient", cd);

	void *self = NULL;
	check(ops->create(&host, &ctx, &par, &self) == JS_OK && self,
	      "create in 3-D");
	check(strcmp(ctx.group, "Kw") == 0, "reports the group Kw");

	/* a chain of 4 beads and the nozzle (row 4) */
	enum { N = 5 };
	double y[7 * N] = {0}, f[7 * N];
	js_state_view s = js_view_of(y, N, 3);
	double m[N] = {1.0, 0.8, 1.2, 1.0, 1.0};
	double len[N] = {0.5, 0.6, 0.55, 0.7, 1.0};
	double rad[N] = {0.14, 0.12, 0.13, 0.15, 0.1433};
	const double vy[N] = {0.3, -0.2, 2.5, 0.0, 0.0}; /* L0/t0 */
	for (int i = 0; i < N; i++)
		s.vy[i] = vy[i];
	js_geometry g = {.len = len, .radius = rad};
	js_eval ev = {.dim = 3, .n = N, .s = js_const_view(&s), .m = m, .g = &g, .u = &ctx.u};

	const double vscale = ctx.u.L0 / ctx.u.t0;
	const double ascale = ctx.u.L0 / (ctx.u.t0 * ctx.u.t0);
	const size_t ranges[][2] = {{0, N}, {1, 3}, {3, N}, {2, 2}};
	for (size_t r = 0; r < sizeof ranges / sizeof ranges[0]; r++) {
		size_t lo = ranges[r][0], hi = ranges[r][1];
		for (int i = 0; i < 7 * N; i++)
			f[i] = -7.0; /* sentinel */
		js_state_view d = js_view_of(f, N, 3);
		check(ops->accel(self, &ev, &d, lo, hi) == JS_OK, "accel");
		for (size_t i = 0; i < N; i++) {
			double want = 0.0;
			if (i >= lo && i < hi && i + 1 < N) {
				/* the law in CGS, then back to internal */
				double a = rad[i] * ctx.u.L0,
				       l = len[i] * ctx.u.L0;
				double w = U - vy[i] * vscale;
				double F = 0.5 * rho_a * cd * (2.0 * a * l) *
					   fabs(w) * w;
				want = F / (m[i] * ctx.u.m0) / ascale;
			}
			double got = d.vy[i] + 7.0;
			check(fabs(got - want) <= 1e-12 * fabs(want) + 1e-300,
			      "rows [%zu,%zu): bead %zu vy' %.17g, expected "
			      "%.17g", lo, hi, i, got, want);
		}
		int others = 1;
		for (int i = 0; i < 7 * N; i++)
			if ((i < 4 * N || i >= 5 * N) && f[i] != -7.0)
				others = 0;
		check(others, "only d->vy is written");
	}
	ops->destroy(self);

	js_ctx flat = ctx;
	flat.dim = 1;
	self = NULL;
	int rc = ops->create(&host, &flat, &par, &self);
	check(rc == JS_ERR_CONFIG && flat.nerrors == 1 &&
		      flat.last == JS_ERR_CONFIG,
	      "1-D refused with JS_ERR_CONFIG after host->error (rc %d)", rc);

	dlclose(dl);
	printf("%d passed, %d failed\n", n_pass, n_fail);
	return n_fail ? 1 : 0;
}
