/* tests/test_forces3d.c - shared geometry (core/geometry.c) and the force
 * plugins surface_tension, gravity, airdrag, lift, noise.
 *
 * The plugins are loaded from $JS_BINARY_DIR/plugins/js_<name>.so (or the
 * directory given as argv[1]) through a mock js_host defined here, so the
 * test needs nothing of the core but the geometry. Checks: geometry against
 * closed forms (circle, helix, nearly collinear, straight, coincident,
 * blocked bead, 1-D), each force against its analytic value, the groups of
 * the reference cases 3/4 (spec §13, delta §R.2), and that no force writes
 * outside its rows [lo, hi).
 */
#include <dlfcn.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "geometry.h"
#include <jetspin/plugin.h>

#include "check.h"

/* |a - b| <= tol max(|b|, floor): relative, absolute near 0 */
static int near(double a, double b, double tol, double floor_)
{
	double s = fabs(b) > floor_ ? fabs(b) : floor_;
	return fabs(a - b) <= tol * s;
}
#define CHECK_REL(a, b, tol, what)                                             \
	CHECK(near((a), (b), (tol), 1e-300), "%s: %.17g vs %.17g", (what),     \
	      (double)(a), (double)(b))
#define CHECK_ABS(a, b, tol, what)                                             \
	CHECK(fabs((a) - (b)) <= (tol), "%s: %.17g vs %.17g", (what),          \
	      (double)(a), (double)(b))

/* ---- mock host ------------------------------------------------------------
 */

struct js_registry {
	const js_plugin *plugin;
	int count;
};

#define MAX_GROUPS 8
struct js_ctx {
	js_units u;
	js_groups gr;
	js_air air;
	int dim;
	int ngroups;
	char gname[MAX_GROUPS][16];
	double gval[MAX_GROUPS], gren[MAX_GROUPS];
	int nerrors;
};

#define MAX_PARAMS 8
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

static int mock_error(js_ctx *ctx, js_status st, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	fprintf(stderr, "plugin error: ");
	vfprintf(stderr, fmt, ap);
	fputc('\n', stderr);
	va_end(ap);
	ctx->nerrors++;
	return st;
}

static void mock_msg(js_ctx *ctx, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	fputc('\n', stderr);
	va_end(ap);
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

static js_groups groups_of(const js_units *u)
{
	js_groups g;
	memset(&g, 0, sizeof g);
	g.size = sizeof g;
	double s = u->q0 * u->mu;
	g.Q = (s * s) / ((pow(u->L0, 3.0) * u->m0) * (u->G * u->G));
	g.Fve = (u->L0 * (u->mu * u->mu)) / (u->m0 * u->G);
	return g;
}

static const js_groups *mock_groups(js_ctx *ctx)
{
	ctx->gr = groups_of(&ctx->u);
	return &ctx->gr;
}

static const js_air *mock_air(js_ctx *ctx)
{
	return &ctx->air;
}

/* the air of cases 3/4 */
static js_air case4_air(const js_units *u)
{
	js_air a;
	memset(&a, 0, sizeof a);
	a.size = sizeof a;
	a.has_density = a.has_viscosity = 1;
	a.density_cgs = 0.00121;
	a.viscosity_cgs = 0.1511;
	a.density = a.density_cgs / js_units_scale(u, JS_DIM_MASS_DENSITY);
	a.viscosity =
	    a.viscosity_cgs / js_units_scale(u, JS_DIM_KINEMATIC_VISCOSITY);
	return a;
}

static int mock_dim(js_ctx *ctx)
{
	return ctx->dim;
}

static void mock_group(js_ctx *ctx, const char *name, double value,
		       double reneker)
{
	if (ctx->ngroups >= MAX_GROUPS)
		return;
	snprintf(ctx->gname[ctx->ngroups], sizeof ctx->gname[0], "%s", name);
	ctx->gval[ctx->ngroups] = value;
	ctx->gren[ctx->ngroups] = reneker;
	ctx->ngroups++;
}

static const js_host mock_host = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .register_plugin = mock_register,
    .error = mock_error,
    .warn = mock_msg,
    .info = mock_msg,
    .param = mock_param,
    .units = mock_units,
    .dim = mock_dim,
    .report_group = mock_group,
    .groups = mock_groups,
    .air = mock_air,
};

/* Defaults from the declaration table, as the core's validation would. */
static void params_init(js_params *p, const js_plugin *pl, const js_units *u)
{
	memset(p, 0, sizeof *p);
	p->decl = pl->params;
	p->n = pl->nparams < MAX_PARAMS ? pl->nparams : MAX_PARAMS;
	p->u = u;
	for (size_t i = 0; i < p->n; i++) {
		const js_param_decl *d = &p->decl[i];
		js_value *v = &p->v[i];
		v->file = "(default)";
		if (!d->def || !d->def[0])
			continue;
		v->set = 1;
		v->str = d->def;
		if (d->type == JS_PT_DOUBLE) {
			v->d = strtod(d->def, NULL);
			v->s = v->d / js_units_scale(u, d->dim);
		}
	}
}

static void param_set(js_params *p, const char *key, double d)
{
	for (size_t i = 0; i < p->n; i++)
		if (strcmp(p->decl[i].key, key) == 0) {
			p->v[i].set = 1;
			p->v[i].d = d;
			p->v[i].i = (long)d;
			p->v[i].b = d != 0.0;
			p->v[i].s = d / js_units_scale(p->u, p->decl[i].dim);
			p->v[i].file = "test";
			return;
		}
	CHECK(0, "param_set: no key %s", key);
}

static void param_set_str(js_params *p, const char *key, const char *s)
{
	for (size_t i = 0; i < p->n; i++)
		if (strcmp(p->decl[i].key, key) == 0) {
			p->v[i].set = 1;
			p->v[i].str = s;
			p->v[i].file = "test";
			return;
		}
	CHECK(0, "param_set_str: no key %s", key);
}

/* ---- units: spec §2.2 and Appendix A --------------------------------------
 */

static js_units make_units(double lstep, double a0, double rho, double rho_q,
			   double mu, double G, double h)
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

/* the material and rig of examples 3/4/5 */
static js_units case3_units(void)
{
	return make_units(0.02, 0.005, 0.839253525, 44000.0, 20.0, 50000.0,
			  16.0);
}

/* ---- plugins ------------------------------------------------------------- */

static const char *bindir;

typedef struct force {
	void *dl;
	const js_plugin *pl;
	const js_force_ops *ops;
	js_ctx ctx;
	js_params par;
	void *self;
} force;

static const js_plugin *load_plugin(const char *name, void **dl)
{
	char path[4096];
	snprintf(path, sizeof path, "%s/plugins/js_%s.so", bindir, name);
	*dl = dlopen(path, RTLD_NOW | RTLD_LOCAL);
	if (!*dl) {
		CHECK(0, "dlopen %s: %s", path, dlerror());
		return NULL;
	}
	js_plugin_init_fn init;
	*(void **)&init = dlsym(*dl, JS_PLUGIN_INIT_SYMBOL);
	if (!init) {
		CHECK(0, "%s: no %s", path, JS_PLUGIN_INIT_SYMBOL);
		return NULL;
	}
	js_registry reg = {NULL, 0};
	int rc = init(&mock_host, &reg);
	CHECK(rc == JS_OK && reg.count == 1 && reg.plugin,
	      "%s: init rc %d, %d descriptors", name, rc, reg.count);
	return reg.plugin;
}

/* Loads `name` and fills its parameters with defaults; force_create then
 * makes the instance after the test set its values. */
static int force_load(force *f, const char *name, js_units u)
{
	memset(f, 0, sizeof *f);
	f->pl = load_plugin(name, &f->dl);
	if (!f->pl)
		return -1;
	f->ops = f->pl->ops;
	f->ctx.u = u;
	f->ctx.air = case4_air(&u);
	f->ctx.dim = 3;
	params_init(&f->par, f->pl, &f->ctx.u);
	return 0;
}

static int force_create(force *f)
{
	for (size_t i = 0; i < f->par.n; i++)
		CHECK(f->par.v[i].set || f->par.decl[i].def,
		      "%s: mandatory %s not set by the test", f->pl->name,
		      f->par.decl[i].key);
	int rc = f->ops->create(&mock_host, &f->ctx, &f->par, &f->self);
	CHECK(rc == JS_OK && f->self, "%s: create rc %d", f->pl->name, rc);
	return rc == JS_OK ? 0 : -1;
}

static void force_free(force *f)
{
	if (f->self && f->ops && f->ops->destroy)
		f->ops->destroy(f->self);
	f->self = NULL;
	if (f->dl)
		dlclose(f->dl);
	f->dl = NULL;
}

static double group(const force *f, const char *name, double *ren)
{
	for (int i = 0; i < f->ctx.ngroups; i++)
		if (strcmp(f->ctx.gname[i], name) == 0) {
			if (ren)
				*ren = f->ctx.gren[i];
			return f->ctx.gval[i];
		}
	CHECK(0, "%s: group %s not reported", f->pl->name, name);
	return NAN;
}

/* ---- chains ------------------------------------------------------------- */

typedef struct chain {
	int dim;
	size_t n;
	double *y; /* packed state */
	js_state_view s;
	double *m, *q, *vol, *free;
	unsigned char *role;
	size_t blocked;
	js_geom_ws ws;
	js_geom_in in;
	js_geometry g;
	js_eval ev;
	js_units u;
	double lmin;
} chain;

static void chain_init(chain *c, int dim, size_t n)
{
	memset(c, 0, sizeof *c);
	c->dim = dim;
	c->n = n;
	int nc = dim == 1 ? 3 : 7;
	c->y = calloc((size_t)nc * n, sizeof(double));
	c->s = js_view_of(c->y, n, dim);
	c->m = calloc(n, sizeof(double));
	c->q = calloc(n, sizeof(double));
	c->vol = calloc(n, sizeof(double));
	c->free = calloc(n, sizeof(double));
	c->role = calloc(n, 1);
	for (size_t i = 0; i < n; i++) {
		c->m[i] = 1.0;
		c->q[i] = 1.0;
		c->vol[i] = 0.05;
		c->free[i] = i + 1 < n ? 1.0 : 0.0;
		c->role[i] = i + 1 < n ? JS_ROLE_FREE : JS_ROLE_NOZZLE;
	}
	c->blocked = JS_NONE;
	c->u = case3_units();
}

static void chain_block(chain *c)
{
	c->blocked = c->n - 2;
	c->free[c->blocked] = 0.0;
	c->role[c->blocked] = JS_ROLE_BLOCKED;
}

static void chain_free(chain *c)
{
	js_geom_free(&c->ws);
	free(c->y);
	free(c->m);
	free(c->q);
	free(c->vol);
	free(c->free);
	free(c->role);
}

static void set_pos(chain *c, size_t i, double x, double y, double z)
{
	c->s.x[i] = x;
	if (c->dim == 3) {
		c->s.y[i] = y;
		c->s.z[i] = z;
	}
}

static void set_vel(chain *c, size_t i, double x, double y, double z)
{
	c->s.vx[i] = x;
	if (c->dim == 3) {
		c->s.vy[i] = y;
		c->s.vz[i] = z;
	}
}

static void chain_geom(chain *c, unsigned needs, double air_vx)
{
	c->in.dim = c->dim;
	c->in.n = c->n;
	c->in.blocked = c->blocked;
	c->in.vol = c->vol;
	c->in.a0 = c->u.a0s;
	c->in.air_vx = air_vx;
	c->in.needs = needs;
	CHECK(js_geom_reserve(&c->ws, c->n) == JS_OK, "reserve");
	c->ev.s = js_const_view(&c->s);
	c->lmin = js_geom_compute(&c->ws, &c->in, &c->ev.s, &c->g);
	c->ev.t = 0.0;
	c->ev.dim = c->dim;
	c->ev.n = c->n;
	c->ev.m = c->m;
	c->ev.q = c->q;
	c->ev.vol = c->vol;
	c->ev.qc = c->q;
	c->ev.role = c->role;
	c->ev.free = c->free;
	c->ev.g = &c->g;
	c->ev.u = &c->u;
	c->ev.blocked = c->blocked;
}

static int all_finite(const double *a, size_t n)
{
	for (size_t i = 0; i < n; i++)
		if (!isfinite(a[i]))
			return 0;
	return 1;
}

static int no_nan(const double *a, size_t n)
{
	for (size_t i = 0; i < n; i++)
		if (isnan(a[i]))
			return 0;
	return 1;
}

static void check_geom_finite(const chain *c, const char *what)
{
	const js_geometry *g = &c->g;
	size_t n = c->n;
	CHECK(all_finite(g->len, n) && all_finite(g->tx, n) &&
		  all_finite(g->ty, n) && all_finite(g->tz, n) &&
		  all_finite(g->dv, n),
	      "%s: len/t/dv not finite", what);
	if (c->in.needs & JS_NEED_CURVATURE)
		CHECK(all_finite(g->k, n) && all_finite(g->cx, n) &&
			  all_finite(g->cy, n) && all_finite(g->cz, n),
		      "%s: curvature not finite", what);
	if (c->in.needs & JS_NEED_AIR_VELOCITY)
		CHECK(all_finite(g->ut, n), "%s: ut not finite", what);
	if (c->in.needs & JS_NEED_RADIUS)
		CHECK(no_nan(g->radius, n), "%s: radius NaN", what);
}

/* Circle of radius r about (1.5, -2, 0.3) in a tilted plane, bead j at
 * angle phi0 + j dphi; c_j (towards the centre) returned in cen. */
static const double circ_ea[3] = {2.0 / 3.0, -1.0 / 3.0, 2.0 / 3.0};
static double circ_eb[3];
static const double circ_c[3] = {1.5, -2.0, 0.3};

static void circle_chain(chain *c, size_t n, double r, double dphi)
{
	circ_eb[0] = 1.0 / sqrt(5.0);
	circ_eb[1] = 2.0 / sqrt(5.0);
	circ_eb[2] = 0.0;
	chain_init(c, 3, n);
	for (size_t j = 0; j < n; j++) {
		double ph = 0.3 + dphi * (double)j;
		double p[3];
		for (int d = 0; d < 3; d++)
			p[d] = circ_c[d] + r * (cos(ph) * circ_ea[d] +
						sin(ph) * circ_eb[d]);
		set_pos(c, j, p[0], p[1], p[2]);
	}
}

static void circle_normal(size_t j, double dphi, double out[3])
{
	double ph = 0.3 + dphi * (double)j;
	for (int d = 0; d < 3; d++)
		out[d] = -(cos(ph) * circ_ea[d] + sin(ph) * circ_eb[d]);
}

/* ---- geometry tests -------------------------------------------------------
 */

static double dot3(const double *a, const double *b)
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void test_circle(void)
{
	const double r = 0.7, dphi = 2.0 * M_PI / 100.0;
	const size_t n = 40;
	chain c;
	circle_chain(&c, n, r, dphi);
	chain_geom(&c, JS_NEED_CURVATURE, 0.0);
	check_geom_finite(&c, "circle");
	for (size_t i = 1; i + 1 < n; i++) {
		double nrm[3];
		circle_normal(i, dphi, nrm);
		CHECK_REL(c.g.k[i], 1.0 / r, 1e-12, "circle k");
		CHECK_ABS(c.g.cx[i], nrm[0], 1e-12, "circle cx");
		CHECK_ABS(c.g.cy[i], nrm[1], 1e-12, "circle cy");
		CHECK_ABS(c.g.cz[i], nrm[2], 1e-12, "circle cz");
	}
	CHECK(c.g.k[0] == 0.0 && c.g.k[n - 1] == 0.0 && c.g.cx[0] == 0.0 &&
		  c.g.cz[n - 1] == 0.0,
	      "circle: end rows must have k = 0");
	/* chord lengths 2 r sin(dphi/2), tangent from up to bead */
	double chord = 2.0 * r * sin(dphi / 2.0);
	for (size_t i = 0; i + 1 < n; i++) {
		CHECK_REL(c.g.len[i], chord, 1e-13, "circle chord");
		double t[3] = {c.s.x[i] - c.s.x[i + 1], c.s.y[i] - c.s.y[i + 1],
			       c.s.z[i] - c.s.z[i + 1]};
		CHECK_ABS(c.g.tx[i], t[0] / chord, 1e-13, "circle tx");
		CHECK_ABS(c.g.ty[i], t[1] / chord, 1e-13, "circle ty");
		CHECK_ABS(c.g.tz[i], t[2] / chord, 1e-13, "circle tz");
	}
	CHECK(c.g.len[n - 1] == 1.0 && c.g.tx[n - 1] == 0.0 &&
		  c.g.ty[n - 1] == 0.0 && c.g.tz[n - 1] == 0.0 &&
		  c.g.dv[n - 1] == 0.0,
	      "nozzle row must be the sentinel");
	CHECK_REL(c.lmin, chord, 1e-13, "circle smallest length");
	chain_free(&c);
}

static void test_helix(void)
{
	const double a = 1.0, b = 0.3, h = 0.2;
	const size_t n = 30;
	chain c;
	chain_init(&c, 3, n);
	for (size_t j = 0; j < n; j++) {
		double s = h * (double)j;
		set_pos(&c, j, 5.0 + b * s, a * cos(s), a * sin(s));
	}
	chain_geom(&c, JS_NEED_CURVATURE, 0.0);
	check_geom_finite(&c, "helix");
	/* circumcircle of three equally spaced helix points: isosceles with
	 * legs l^2 = 2a^2(1-cos h) + b^2 h^2 and height a(1-cos h) towards
	 * the axis, so R = l^2 / (2 a (1-cos h)) */
	double omc = 2.0 * sin(h / 2.0) * sin(h / 2.0);
	double k = 2.0 * a * omc / (2.0 * a * a * omc + b * b * h * h);
	for (size_t i = 1; i + 1 < n; i++) {
		double s = h * (double)i;
		CHECK_REL(c.g.k[i], k, 1e-12, "helix k");
		CHECK_ABS(c.g.cx[i], 0.0, 1e-12, "helix cx");
		CHECK_ABS(c.g.cy[i], -cos(s), 1e-12, "helix cy");
		CHECK_ABS(c.g.cz[i], -sin(s), 1e-12, "helix cz");
	}
	chain_free(&c);
}

static void test_straight(void)
{
	/* along x like the initial jet, along a skew direction with uneven
	 * spacing, and along a skew direction far from the origin */
	for (int kind = 0; kind < 3; kind++) {
		const size_t n = 12;
		chain c;
		chain_init(&c, 3, n);
		double dir[3] = {0.3, -0.4, 0.5};
		double off[3] = {kind == 2 ? 1e3 : 0.0, 0.25, -0.125};
		for (size_t j = 0; j < n; j++) {
			double sj = kind == 1 ? 0.1 * (double)(j * j) + 0.01 * j
					      : 0.573 * (double)(n - 1 - j);
			if (kind == 0)
				set_pos(&c, j, 0.02 * 12 - 0.02 * (double)j,
					0.0, 0.0);
			else
				set_pos(&c, j, off[0] + sj * dir[0],
					off[1] + sj * dir[1],
					off[2] + sj * dir[2]);
			set_vel(&c, j, 1.0, 0.0, 0.0);
		}
		chain_geom(&c,
			   JS_NEED_CURVATURE | JS_NEED_RADIUS |
			       JS_NEED_AIR_VELOCITY,
			   0.5);
		check_geom_finite(&c, "straight");
		int zero = 1;
		for (size_t i = 0; i < n; i++)
			zero &= c.g.k[i] == 0.0 && c.g.cx[i] == 0.0 &&
				c.g.cy[i] == 0.0 && c.g.cz[i] == 0.0;
		if (kind < 2)
			CHECK(zero, "straight chain %d: k and c must be 0",
			      kind);
		else /* far from the origin the stored points are off the
		      * line by ~eps |r|: a tiny k is the right answer */
			for (size_t i = 0; i < n; i++)
				CHECK(c.g.k[i] < 1e-9,
				      "far straight chain: k %g", c.g.k[i]);
		chain_free(&c);
	}
}

static void test_nearly_collinear(void)
{
	const double deltas[] = {1e-3, 1e-6, 1e-9, 1e-12, 1e-15, 1e-17};
	for (size_t t = 0; t < sizeof deltas / sizeof deltas[0]; t++) {
		double dl = deltas[t];
		chain c;
		chain_init(&c, 3, 3);
		set_pos(&c, 0, 2.0, 0.0, 0.0);
		set_pos(&c, 1, 1.0, dl, 0.0);
		set_pos(&c, 2, 0.0, 0.0, 0.0);
		chain_geom(&c, JS_NEED_CURVATURE, 0.0);
		check_geom_finite(&c, "nearly collinear");
		double k = 2.0 * dl / (1.0 + dl * dl);
		CHECK(c.g.k[1] >= 0.0 && c.g.k[1] <= 1.01 * k + 1e-14,
		      "nearly collinear %g: k %g must be small (%g)", dl,
		      c.g.k[1], k);
		if (dl >= 1e-9) {
			/* resolved: the Gram-Schmidt residue has relative
			 * error ~ eps/delta */
			CHECK_REL(c.g.k[1], k, 1e-6, "nearly collinear k");
			CHECK_ABS(c.g.cy[1], -1.0, 1e-12, "nearly collinear c");
		}
		chain_free(&c);
	}
	/* the same in a generic orientation: relative error ~ eps/phi */
	const double rot[3][3] = {
	    {0.36, 0.48, -0.8}, {-0.8, 0.6, 0.0}, {0.48, 0.64, 0.6}};
	const double base[3][3] = {
	    {2.0, 0.0, 0.0}, {1.0, 1e-6, 0.0}, {0.0, 0.0, 0.0}};
	chain c;
	chain_init(&c, 3, 3);
	for (size_t j = 0; j < 3; j++) {
		double p[3];
		for (int d = 0; d < 3; d++)
			p[d] = 0.25 + dot3(rot[d], base[j]);
		set_pos(&c, j, p[0], p[1], p[2]);
	}
	chain_geom(&c, JS_NEED_CURVATURE, 0.0);
	double k = 2.0 * 1e-6 / (1.0 + 1e-12);
	CHECK_REL(c.g.k[1], k, 1e-8, "rotated nearly collinear k");
	CHECK_ABS(c.g.cx[1], -rot[0][1], 1e-8, "rotated nearly collinear cx");
	CHECK_ABS(c.g.cy[1], -rot[1][1], 1e-8, "rotated nearly collinear cy");
	CHECK_ABS(c.g.cz[1], -rot[2][1], 1e-8, "rotated nearly collinear cz");
	chain_free(&c);
}

static void test_coincident(void)
{
	/* beads 2 and 3 coincide, and 5, 6, 7 too */
	const size_t n = 10;
	chain c;
	chain_init(&c, 3, n);
	const double px[10] = {9, 8, 7, 7, 6, 5, 5, 5, 4, 0};
	for (size_t j = 0; j < n; j++) {
		set_pos(&c, j, px[j], 0.1 * (double)(j % 3), 0.0);
		set_vel(&c, j, 1.0 + (double)j, 0.5, -0.25);
	}
	set_pos(&c, 3, 7, 0.1 * 2.0, 0.0); /* = bead 2 */
	set_pos(&c, 6, 5, 0.1 * 2.0, 0.0); /* = bead 5 */
	set_pos(&c, 7, 5, 0.1 * 2.0, 0.0);
	chain_geom(&c,
		   JS_NEED_CURVATURE | JS_NEED_RADIUS | JS_NEED_AIR_VELOCITY,
		   0.25);
	check_geom_finite(&c, "coincident");
	CHECK(c.g.len[2] == 0.0 && c.g.tx[2] == 0.0 && c.g.ty[2] == 0.0 &&
		  c.g.tz[2] == 0.0 && c.g.dv[2] == 0.0 && c.g.ut[2] == 0.0,
	      "coincident element: len 0, t 0, dv 0");
	CHECK(c.g.len[5] == 0.0 && c.g.len[6] == 0.0, "coincident triple");
	CHECK(c.g.k[3] == 0.0 && c.g.k[6] == 0.0 && c.g.cx[6] == 0.0,
	      "coincident: straight curvature");
	CHECK(c.lmin == 0.0, "coincident: smallest length %g", c.lmin);
	chain_free(&c);
}

/* nozzle (0,0,0), then (0,3,4), (2,3,4), (3,5,6): lengths 5, 2, 3 */
static void known_chain(chain *c, int blocked)
{
	chain_init(c, 3, blocked ? 5 : 4);
	size_t o = blocked ? 1 : 0;
	set_pos(c, 0, 3, 5, 6);
	set_pos(c, 1, 2, 3, 4);
	set_pos(c, 2, 0, 3, 4);
	set_pos(c, 3 + o, 0, 0, 0);
	set_vel(c, 0, 1.0, 2.0, 3.0);
	set_vel(c, 1, -1.0, 0.5, 2.0);
	set_vel(c, 2, 0.0, 1.0, 1.0);
	set_vel(c, 3 + o, 0.25, 0.0, 0.0);
	if (blocked) {
		/* bead 3 held near the nozzle, off the line of element 2 */
		set_pos(c, 3, 0.1, 0.2, 0.7);
		set_vel(c, 3, 7.0, 7.0, 7.0);
		chain_block(c);
	}
	c->vol[0] = 0.3;
	c->vol[1] = 0.2;
	c->vol[2] = 0.1;
}

static void test_known(void)
{
	for (int blocked = 0; blocked < 2; blocked++) {
		chain c;
		known_chain(&c, blocked);
		const double air = 0.75;
		chain_geom(&c,
			   JS_NEED_CURVATURE | JS_NEED_RADIUS |
			       JS_NEED_AIR_VELOCITY,
			   air);
		check_geom_finite(&c, "known chain");
		const double L[3] = {3.0, 2.0, 5.0};
		const double T[3][3] = {{1.0 / 3, 2.0 / 3, 2.0 / 3},
					{1.0, 0.0, 0.0},
					{0.0, 0.6, 0.8}};
		const size_t noz = c.n - 1;
		for (size_t i = 0; i < 3; i++) {
			size_t up = i < 2 ? i + 1 : noz; /* skip rule */
			CHECK_REL(c.g.len[i], L[i], 1e-15, "known length");
			CHECK_ABS(c.g.tx[i], T[i][0], 1e-15, "known tx");
			CHECK_ABS(c.g.ty[i], T[i][1], 1e-15, "known ty");
			CHECK_ABS(c.g.tz[i], T[i][2], 1e-15, "known tz");
			double w[3] = {c.s.vx[i] - c.s.vx[up],
				       c.s.vy[i] - c.s.vy[up],
				       c.s.vz[i] - c.s.vz[up]};
			CHECK_ABS(c.g.dv[i], dot3(w, T[i]), 1e-14, "known dv");
			double ua[3] = {c.s.vx[i] - air, c.s.vy[i], c.s.vz[i]};
			CHECK_ABS(c.g.ut[i], dot3(ua, T[i]), 1e-14, "known ut");
		}
		CHECK(c.lmin == 2.0, "known: smallest length %g", c.lmin);
		/* radius: elements, then a0 (blocked: from bead n-3 on) */
		size_t nr = blocked ? 2 : 3;
		for (size_t i = 0; i < c.n; i++) {
			double want =
			    i < nr ? sqrt(c.vol[i] / (M_PI * L[i])) : c.u.a0s;
			CHECK_REL(c.g.radius[i], want, 1e-15, "radius");
		}
		if (blocked) {
			size_t b = c.blocked;
			CHECK(c.g.len[b] == 1.0 && c.g.tx[b] == 0.0 &&
				  c.g.ty[b] == 0.0 && c.g.tz[b] == 0.0 &&
				  c.g.dv[b] == 0.0 && c.g.ut[b] == 0.0,
			      "blocked row must be the sentinel");
		}
		/* curvature at bead 2 through beads 1, 2, 3 (the actual next
		 * index: the blocked bead when there is one) by the
		 * cross-product formula R = |a||b||a-b| / (2|a x b|) */
		for (size_t i = 1; i + 1 < c.n; i++) {
			double p1[3] = {c.s.x[i - 1], c.s.y[i - 1],
					c.s.z[i - 1]};
			double p2[3] = {c.s.x[i], c.s.y[i], c.s.z[i]};
			double p3[3] = {c.s.x[i + 1], c.s.y[i + 1],
					c.s.z[i + 1]};
			double a[3], bb[3], x[3];
			for (int d = 0; d < 3; d++) {
				a[d] = p1[d] - p2[d];
				bb[d] = p3[d] - p2[d];
			}
			x[0] = a[1] * bb[2] - a[2] * bb[1];
			x[1] = a[2] * bb[0] - a[0] * bb[2];
			x[2] = a[0] * bb[1] - a[1] * bb[0];
			double amb[3] = {a[0] - bb[0], a[1] - bb[1],
					 a[2] - bb[2]};
			double k = 2.0 * sqrt(dot3(x, x)) /
				   (sqrt(dot3(a, a)) * sqrt(dot3(bb, bb)) *
				    sqrt(dot3(amb, amb)));
			CHECK_REL(c.g.k[i], k, 1e-13, "known curvature");
			/* the centre lies at p2 + c/k, equidistant from all */
			double ce[3] = {p2[0] + c.g.cx[i] / c.g.k[i],
					p2[1] + c.g.cy[i] / c.g.k[i],
					p2[2] + c.g.cz[i] / c.g.k[i]};
			double d1[3], d3[3];
			for (int d = 0; d < 3; d++) {
				d1[d] = ce[d] - p1[d];
				d3[d] = ce[d] - p3[d];
			}
			CHECK_REL(sqrt(dot3(d1, d1)), 1.0 / k, 1e-12,
				  "centre equidistant p1");
			CHECK_REL(sqrt(dot3(d3, d3)), 1.0 / k, 1e-12,
				  "centre equidistant p3");
		}
		chain_free(&c);
	}
}

static void test_1d(void)
{
	chain c;
	chain_init(&c, 1, 6);
	/* x0 > x1 normal, bead 1 overtaken by bead 2, beads 3 and 4 coincide */
	const double x[6] = {3.0, 1.0, 2.0, 0.5, 0.5, 0.0};
	const double v[6] = {4.0, 3.0, 2.5, 1.0, 2.0, 0.5};
	for (size_t i = 0; i < 6; i++) {
		set_pos(&c, i, x[i], 0, 0);
		set_vel(&c, i, v[i], 0, 0);
	}
	chain_geom(
	    &c, JS_NEED_CURVATURE | JS_NEED_RADIUS | JS_NEED_AIR_VELOCITY, 0.5);
	check_geom_finite(&c, "1-D");
	const double len[5] = {2.0, 1.0, 1.5, 0.0, 0.5};
	const double t[5] = {1.0, -1.0, 1.0, 0.0, 1.0};
	for (size_t i = 0; i < 5; i++) {
		CHECK(c.g.len[i] == len[i] && c.g.tx[i] == t[i],
		      "1-D element %zu: len %g t %g", i, c.g.len[i], c.g.tx[i]);
		CHECK(c.g.dv[i] == (v[i] - v[i + 1]) * t[i], "1-D dv %zu", i);
		CHECK(c.g.ut[i] == (v[i] - 0.5) * t[i], "1-D ut %zu", i);
		/* len * t is the original's signed length */
		CHECK(c.g.len[i] * c.g.tx[i] == x[i] - x[i + 1] ||
			  c.g.len[i] == 0.0,
		      "1-D signed length %zu", i);
	}
	CHECK(c.g.len[5] == 1.0 && c.g.tx[5] == 0.0 && c.g.dv[5] == 0.0,
	      "1-D nozzle sentinel");
	CHECK(c.lmin == -1.0, "1-D smallest (signed) length %g", c.lmin);
	CHECK(c.g.ty == c.ws.zero && c.g.tz == c.ws.zero &&
		  c.g.cy == c.ws.zero && c.g.cz == c.ws.zero,
	      "1-D: ty, tz, cy, cz point at the zeros");
	int zero = 1;
	for (size_t i = 0; i < 6; i++)
		zero &= c.g.k[i] == 0.0 && c.g.cx[i] == 0.0 && c.g.ty[i] == 0.0;
	CHECK(zero, "1-D curvature is 0");
	chain_free(&c);
}

static void test_small_chains(void)
{
	/* nozzle only; bead + nozzle; blocked bead + nozzle */
	for (int t = 0; t < 3; t++) {
		chain c;
		chain_init(&c, 3, t == 0 ? 1 : 2);
		set_pos(&c, 0, 1.0, 0.0, 0.0);
		if (t == 2)
			chain_block(&c);
		chain_geom(&c,
			   JS_NEED_CURVATURE | JS_NEED_RADIUS |
			       JS_NEED_AIR_VELOCITY,
			   0.0);
		check_geom_finite(&c, "small chain");
		if (t == 1)
			CHECK(c.g.len[0] == 1.0 && c.g.tx[0] == 1.0 &&
				  c.lmin == 1.0,
			      "one element");
		else
			CHECK(isinf(c.lmin) && c.g.len[0] == 1.0,
			      "no element: smallest length +inf");
		chain_free(&c);
	}
}

/* ---- forces -------------------------------------------------------------- */

/* d: packed derivative array, one state layout (zeros) */
typedef struct deriv {
	double *y;
	js_state_view v;
	size_t len;
} deriv;

static void deriv_init(deriv *d, const chain *c, double fill)
{
	size_t nc = c->dim == 1 ? 3 : 7;
	d->len = nc * c->n;
	d->y = malloc(d->len * sizeof(double));
	for (size_t i = 0; i < d->len; i++)
		d->y[i] = fill == 0.0 ? 0.0 : fill * (double)(i % 13 + 1);
	d->v = js_view_of(d->y, c->n, c->dim);
}

static void accel(force *f, chain *c, deriv *d, size_t lo, size_t hi)
{
	int rc = f->ops->accel(f->self, &c->ev, &d->v, lo, hi);
	CHECK(rc == JS_OK, "%s accel rc %d", f->pl->name, rc);
}

static void test_groups(void)
{
	js_units u = case3_units();
	CHECK_REL(u.L0, 0.03487728022, 1e-9, "L0 of case 3");
	CHECK_REL(u.t0, 4e-4, 1e-15, "t0 of case 3");
	CHECK_REL(u.Lstep, 0.5734392096, 1e-9, "Lstep of case 3");
	CHECK_REL(groups_of(&u).Q, 13.66545847, 1e-9, "Q of case 3");
	CHECK_REL(groups_of(&u).Fve, 211.6506208, 1e-9, "Fve of case 3");

	force f;
	double ren;
	if (force_load(&f, "surface_tension", u) == 0) {
		param_set(&f.par, "tension", 21.133);
		if (force_create(&f) == 0) {
			CHECK_REL(group(&f, "A", &ren), 2.564886104, 1e-9, "A");
			CHECK_REL(ren, 0.1656047329, 1e-9, "A Reneker");
		}
		force_free(&f);
	}
	if (force_load(&f, "gravity", u) == 0) {
		if (force_create(&f) == 0) {
			CHECK_REL(group(&f, "Fg", &ren), 0.004498814099, 1e-9,
				  "Fg");
			CHECK(isnan(ren), "Fg has no Reneker form");
		}
		force_free(&f);
	}
	if (force_load(&f, "airdrag", u) == 0) {
		if (force_create(&f) == 0)
			CHECK_REL(group(&f, "Gamma", NULL), 0.002614329782,
				  1e-9, "Gamma");
		force_free(&f);
	}
	if (force_load(&f, "lift", u) == 0) {
		if (force_create(&f) == 0) {
			CHECK_REL(group(&f, "Lambda", &ren), 1.116496949, 1e-9,
				  "Lambda v120");
			CHECK_REL(ren, 0.07208787118, 1e-9, "Lambda Reneker");
		}
		force_free(&f);
	}
	if (force_load(&f, "lift", u) == 0) {
		param_set_str(&f.par, "form", "v121");
		if (force_create(&f) == 0) {
			/* delta §13: HEAD prints 0.03894037695 */
			CHECK_REL(group(&f, "Lambda", &ren), 0.03894037695,
				  1e-9, "Lambda v121");
			CHECK_REL(ren, 0.07208787118, 1e-9, "Lambda Reneker");
		}
		force_free(&f);
	}
	if (force_load(&f, "noise", u) == 0) {
		param_set(&f.par, "amplitude", 1.0);
		if (force_create(&f) == 0)
			CHECK_REL(group(&f, "Theta", NULL), 3.066919461e-06,
				  1e-9, "Theta");
		force_free(&f);
	}
}

static void test_descriptors(void)
{
	static const struct {
		const char *name;
		unsigned needs;
		int has_noise;
	} want[] = {
	    {"surface_tension", JS_NEED_CURVATURE, 0},
	    {"gravity", 0, 0},
	    {"airdrag", JS_NEED_AIR_VELOCITY, 0},
	    {"lift", JS_NEED_CURVATURE | JS_NEED_AIR_VELOCITY, 0},
	    {"noise", 0, 1},
	};
	for (size_t w = 0; w < sizeof want / sizeof want[0]; w++) {
		void *dl;
		const js_plugin *pl = load_plugin(want[w].name, &dl);
		if (!pl)
			continue;
		const js_force_ops *ops = pl->ops;
		CHECK(pl->abi_major == JS_ABI_MAJOR &&
			  pl->abi_minor == JS_ABI_MINOR &&
			  pl->abi_flags == JS_ABI_FLAGS,
		      "%s: ABI", want[w].name);
		CHECK(pl->kind == JS_PLUGIN_FORCE, "%s: kind", want[w].name);
		CHECK(strcmp(pl->name, want[w].name) == 0, "%s: name %s",
		      want[w].name, pl->name);
		CHECK(strcmp(pl->version, "1.0") == 0, "%s: version",
		      want[w].name);
		CHECK(pl->summary && pl->summary[0], "%s: summary",
		      want[w].name);
		CHECK(ops && ops->create && ops->accel && ops->destroy,
		      "%s: ops", want[w].name);
		CHECK(ops && ops->needs == want[w].needs, "%s: needs",
		      want[w].name);
		CHECK(ops && !!ops->noise == want[w].has_noise, "%s: noise op",
		      want[w].name);
		for (size_t i = 0; i < pl->nparams; i++) {
			const js_param_decl *d = &pl->params[i];
			CHECK(d->key && d->doc && strlen(d->doc) > 10,
			      "%s: param %zu doc", want[w].name, i);
			CHECK(d->type != JS_PT_CHOICE || d->choices,
			      "%s: choices of %s", want[w].name, d->key);
		}
		dlclose(dl);
	}
}

static void test_surface_tension(void)
{
	force f;
	if (force_load(&f, "surface_tension", case3_units()) != 0)
		return;
	param_set(&f.par, "tension", 21.133);
	if (force_create(&f) != 0) {
		force_free(&f);
		return;
	}
	double A = group(&f, "A", NULL);
	const double r = 0.7, dphi = 2.0 * M_PI / 100.0;
	const size_t n = 20;
	chain c;
	circle_chain(&c, n, r, dphi);
	for (size_t i = 0; i < n; i++) {
		c.m[i] = 1.0 + 0.1 * (double)i;
		c.vol[i] = 0.05;
	}
	chain_geom(&c, f.ops->needs, 0.0);
	deriv d;
	deriv_init(&d, &c, 0.0);
	accel(&f, &c, &d, 0, n);
	/* equal volumes and chords: S = V/l, a = (A/m) S/R towards the centre
	 */
	double chord = 2.0 * r * sin(dphi / 2.0);
	for (size_t i = 1; i + 1 < n; i++) {
		double mag = (A / c.m[i]) * (0.05 / chord) / r, nrm[3];
		circle_normal(i, dphi, nrm);
		/* components to 1e-12 of the magnitude */
		CHECK_ABS(d.v.vx[i], mag * nrm[0], 1e-12 * mag, "st x");
		CHECK_ABS(d.v.vy[i], mag * nrm[1], 1e-12 * mag, "st y");
		CHECK_ABS(d.v.vz[i], mag * nrm[2], 1e-12 * mag, "st z");
	}
	CHECK(d.v.vx[0] == 0.0 && d.v.vy[0] == 0.0 && d.v.vz[0] == 0.0,
	      "st: no force on the leading bead");
	CHECK(d.v.vx[n - 1] == 0.0, "st: no force on the nozzle");
	free(d.y);

	/* unequal volumes: S_i = pi ((a_i + a_{i-1})/2)^2 / pi with a^2 = V/l
	 */
	for (size_t i = 0; i < n; i++)
		c.vol[i] = 0.02 + 0.003 * (double)i;
	chain_geom(&c, f.ops->needs, 0.0);
	deriv_init(&d, &c, 0.0);
	accel(&f, &c, &d, 0, n);
	for (size_t i = 1; i + 1 < n; i++) {
		double ai = sqrt(c.vol[i] / chord);
		double am = sqrt(c.vol[i - 1] / chord);
		double S = (ai + am) * (ai + am) / 4.0, nrm[3];
		circle_normal(i, dphi, nrm);
		double mag = A * S / (c.m[i] * r);
		CHECK_ABS(d.v.vx[i], mag * nrm[0], 1e-12 * mag, "st uneven x");
		CHECK_ABS(d.v.vy[i], mag * nrm[1], 1e-12 * mag, "st uneven y");
		CHECK_ABS(d.v.vz[i], mag * nrm[2], 1e-12 * mag, "st uneven z");
	}
	free(d.y);
	chain_free(&c);

	/* straight: no force at all; 1-D: nothing */
	chain_init(&c, 3, 8);
	for (size_t i = 0; i < 8; i++)
		set_pos(&c, i, 0.1 * (double)(8 - i), 0, 0);
	chain_geom(&c, f.ops->needs, 0.0);
	deriv_init(&d, &c, 0.0);
	accel(&f, &c, &d, 0, 8);
	int zero = 1;
	for (size_t i = 0; i < d.len; i++)
		zero &= d.y[i] == 0.0;
	CHECK(zero, "st: straight jet feels nothing");
	free(d.y);
	chain_free(&c);
	chain_init(&c, 1, 5);
	for (size_t i = 0; i < 5; i++)
		set_pos(&c, i, 0.1 * (double)(5 - i), 0, 0);
	chain_geom(&c, f.ops->needs, 0.0);
	deriv_init(&d, &c, 0.0);
	accel(&f, &c, &d, 0, 5);
	zero = 1;
	for (size_t i = 0; i < d.len; i++)
		zero &= d.y[i] == 0.0;
	CHECK(zero, "st: nothing in 1-D");
	free(d.y);
	chain_free(&c);
	force_free(&f);
}

static void test_gravity(void)
{
	force f;
	if (force_load(&f, "gravity", case3_units()) != 0)
		return;
	param_set(&f.par, "g", 500.0);
	if (force_create(&f) != 0) {
		force_free(&f);
		return;
	}
	js_units u = case3_units();
	double fg = 500.0 * u.t0 * u.t0 / u.L0;
	CHECK_REL(group(&f, "Fg", NULL), fg, 1e-15, "Fg(g=500)");
	for (int dim = 1; dim <= 3; dim += 2) {
		chain c;
		chain_init(&c, dim, 6);
		chain_geom(&c, f.ops->needs, 0.0);
		deriv d;
		deriv_init(&d, &c, 0.0);
		accel(&f, &c, &d, 0, 6);
		int ok = 1;
		for (size_t i = 0; i < 6; i++) {
			ok &= d.v.vx[i] == group(&f, "Fg", NULL);
			if (dim == 3)
				ok &= d.v.vy[i] == 0.0 && d.v.vz[i] == 0.0;
		}
		CHECK(ok, "gravity: Fg along x only, %d-D", dim);
		free(d.y);
		chain_free(&c);
	}
	force_free(&f);
}

/* helix with velocities; scale multiplies them */
static void moving_helix(chain *c, size_t n, double scale, int blocked)
{
	chain_init(c, 3, n);
	for (size_t j = 0; j < n; j++) {
		double s = 0.25 * (double)j;
		set_pos(c, j, 0.2 * (double)(n - j), 0.4 * cos(s),
			0.4 * sin(s));
		set_vel(c, j, scale * (3.0 + 0.1 * (double)j),
			scale * (0.5 - 0.2 * sin(s)), scale * 0.3 * cos(s));
		c->m[j] = 1.0 + 0.05 * (double)j;
		c->vol[j] = 0.04 + 0.002 * (double)j;
	}
	if (blocked)
		chain_block(c);
}

static void test_airdrag(void)
{
	force f;
	if (force_load(&f, "airdrag", case3_units()) != 0)
		return;
	if (force_create(&f) != 0) {
		force_free(&f);
		return;
	}
	const double G = group(&f, "Gamma", NULL);
	const size_t n = 12;
	for (int blocked = 0; blocked < 2; blocked++) {
		chain c1, c2, c3;
		deriv d1, d2, d3;
		moving_helix(&c1, n, 1.0, blocked);
		moving_helix(&c2, n, 2.0, blocked);
		moving_helix(&c3, n, -1.0, blocked);
		chain_geom(&c1, f.ops->needs, 0.0);
		chain_geom(&c2, f.ops->needs, 0.0);
		chain_geom(&c3, f.ops->needs, 0.0);
		deriv_init(&d1, &c1, 0.0);
		deriv_init(&d2, &c2, 0.0);
		deriv_init(&d3, &c3, 0.0);
		accel(&f, &c1, &d1, 0, n);
		accel(&f, &c2, &d2, 0, n);
		accel(&f, &c3, &d3, 0, n);
		size_t ne = blocked ? n - 2 : n - 1;
		for (size_t i = 0; i < ne; i++) {
			const js_geometry *g = &c1.g;
			double u = g->ut[i];
			CHECK(u > 0.0, "drag test wants u > 0 (%g)", u);
			double mag = G / c1.m[i] * pow(g->len[i], 0.905) *
				     pow(fabs(u), 1.19);
			CHECK_REL(d1.v.vx[i], -mag * g->tx[i], 1e-13, "drag x");
			CHECK_REL(d1.v.vy[i], -mag * g->ty[i], 1e-13, "drag y");
			CHECK_REL(d1.v.vz[i], -mag * g->tz[i], 1e-13, "drag z");
			/* u doubled: 2^1.19 */
			double r = pow(2.0, 1.19);
			CHECK_REL(d2.v.vx[i], r * d1.v.vx[i], 1e-13,
				  "drag 2^1.19 x");
			CHECK_REL(d2.v.vz[i], r * d1.v.vz[i], 1e-13,
				  "drag 2^1.19 z");
			/* u reversed: the drag opposes it (original: not) */
			CHECK(d3.v.vx[i] == -d1.v.vx[i] &&
				  d3.v.vy[i] == -d1.v.vy[i],
			      "drag opposes negative u (row %zu)", i);
		}
		for (size_t i = ne; i < n; i++)
			CHECK(d1.v.vx[i] == 0.0 && d1.v.vy[i] == 0.0,
			      "drag: no force on blocked/nozzle row %zu", i);
		free(d1.y);
		free(d2.y);
		free(d3.y);
		chain_free(&c1);
		chain_free(&c2);
		chain_free(&c3);
	}
	/* a straight x jet moving with the air feels no drag */
	chain c;
	chain_init(&c, 3, 5);
	for (size_t i = 0; i < 5; i++) {
		set_pos(&c, i, 0.3 * (double)(5 - i), 0, 0);
		set_vel(&c, i, 2.0, 0, 0);
	}
	chain_geom(&c, f.ops->needs, 2.0);
	deriv d;
	deriv_init(&d, &c, 0.0);
	accel(&f, &c, &d, 0, 5);
	int zero = 1;
	for (size_t i = 0; i < d.len; i++)
		zero &= d.y[i] == 0.0;
	CHECK(zero, "drag: no drag moving with the air");
	free(d.y);
	chain_free(&c);
	force_free(&f);
}

static void test_lift(void)
{
	for (int form = 0; form < 2; form++) {
		force f;
		if (force_load(&f, "lift", case3_units()) != 0)
			return;
		if (form)
			param_set_str(&f.par, "form", "v121");
		if (force_create(&f) != 0) {
			force_free(&f);
			return;
		}
		const double lam = group(&f, "Lambda", NULL);
		const double r = 0.9, dphi = 2.0 * M_PI / 60.0;
		const size_t n = 15;
		const double chord = 2.0 * r * sin(dphi / 2.0);
		deriv d[2];
		chain c[2];
		for (int w = 0; w < 2; w++) {
			circle_chain(&c[w], n, r, dphi);
			for (size_t i = 0; i < n; i++)
				c[w].m[i] = 2.0 - 0.05 * (double)i;
			/* geometry once for the tangents, then v = W t */
			chain_geom(&c[w], f.ops->needs, 0.0);
			double W = w ? 3.0 : 1.5;
			for (size_t i = 0; i + 1 < n; i++)
				set_vel(&c[w], i, W * c[w].g.tx[i],
					W * c[w].g.ty[i], W * c[w].g.tz[i]);
			chain_geom(&c[w], f.ops->needs, 0.0);
			deriv_init(&d[w], &c[w], 0.0);
			accel(&f, &c[w], &d[w], 0, n);
		}
		for (size_t i = 1; i + 1 < n; i++) {
			double nrm[3];
			circle_normal(i, dphi, nrm);
			double S = 0.05 / chord, W = 1.5;
			double mag = lam / c[0].m[i] * S * W * W / r;
			if (form)
				mag *= chord;
			/* away from the centre of curvature */
			CHECK_ABS(d[0].v.vx[i], -mag * nrm[0], 1e-12 * mag,
				  "lift x");
			CHECK_ABS(d[0].v.vy[i], -mag * nrm[1], 1e-12 * mag,
				  "lift y");
			CHECK_ABS(d[0].v.vz[i], -mag * nrm[2], 1e-12 * mag,
				  "lift z");
			CHECK_REL(d[1].v.vx[i], 4.0 * d[0].v.vx[i], 1e-12,
				  "lift ~ u^2");
		}
		CHECK(d[0].v.vx[0] == 0.0 && d[0].v.vy[n - 1] == 0.0,
		      "lift: nothing on the leading bead and the nozzle");
		for (int w = 0; w < 2; w++) {
			free(d[w].y);
			chain_free(&c[w]);
		}
		force_free(&f);
	}
}

static void test_noise(void)
{
	force f;
	if (force_load(&f, "noise", case3_units()) != 0)
		return;
	param_set(&f.par, "amplitude", 2.5);
	if (force_create(&f) != 0) {
		force_free(&f);
		return;
	}
	double th = group(&f, "Theta", NULL);
	CHECK_REL(th, 2.5 * 3.066919461e-06, 1e-9, "Theta(amplitude 2.5)");
	chain c;
	moving_helix(&c, 8, 1.0, 1);
	c.free[0] = 0.0; /* frozen */
	c.role[0] = JS_ROLE_FROZEN;
	chain_geom(&c, f.ops->needs, 0.0);
	double b[8];
	for (size_t i = 0; i < 8; i++)
		b[i] = -1.0;
	CHECK(f.ops->noise(f.self, &c.ev, b, 0, 8) == JS_OK, "noise rc");
	for (size_t i = 0; i < 8; i++) {
		double want = c.free[i] > 0.0 ? sqrt(2.0 * th / c.m[i]) : 0.0;
		CHECK_REL(b[i], want, 1e-15, "noise b");
	}
	deriv d;
	deriv_init(&d, &c, 0.0);
	accel(&f, &c, &d, 0, 8);
	int zero = 1;
	for (size_t i = 0; i < d.len; i++)
		zero &= d.y[i] == 0.0;
	CHECK(zero, "noise: no drift");
	free(d.y);
	chain_free(&c);
	force_free(&f);
}

/* the mandatory values of cases 3/4 */
static double case4_value(const char *key)
{
	if (strcmp(key, "tension") == 0)
		return 21.133;
	if (strcmp(key, "amplitude") == 0)
		return 1.0;
	CHECK(0, "case4_value: no value for %s", key);
	return 0.0;
}

/* Rows: the sum of [0,h) and [h,n) equals [0,n) bit for bit, and [lo,hi)
 * leaves every other row and every non-velocity component untouched. */
static void test_rows(void)
{
	const char *names[] = {"surface_tension", "gravity", "airdrag", "lift",
			       "noise"};
	const size_t n = 14;
	for (size_t w = 0; w < sizeof names / sizeof names[0]; w++) {
		force f;
		if (force_load(&f, names[w], case3_units()) != 0)
			continue;
		for (size_t i = 0; i < f.par.n; i++)
			if (!f.par.v[i].set)
				param_set(&f.par, f.par.decl[i].key,
					  case4_value(f.par.decl[i].key));
		if (force_create(&f) != 0) {
			force_free(&f);
			continue;
		}
		for (int blocked = 0; blocked < 2; blocked++) {
			chain c;
			moving_helix(&c, n, 1.0, blocked);
			chain_geom(&c, f.ops->needs, 0.1);
			deriv full, part;
			deriv_init(&full, &c, 0.5);
			accel(&f, &c, &full, 0, n);
			const size_t cuts[] = {0, 1, 2, 7, n - 2, n - 1, n};
			for (size_t k = 0; k < sizeof cuts / sizeof cuts[0];
			     k++) {
				size_t h = cuts[k];
				deriv_init(&part, &c, 0.5);
				accel(&f, &c, &part, 0, h);
				accel(&f, &c, &part, h, n);
				CHECK(memcmp(part.y, full.y,
					     part.len * sizeof(double)) == 0,
				      "%s: [0,%zu)+[%zu,n) != [0,n)", names[w],
				      h, h);
				free(part.y);
			}
			/* one window: nothing outside it changes */
			deriv_init(&part, &c, 0.5);
			deriv ref;
			deriv_init(&ref, &c, 0.5);
			size_t lo = 3, hi = 9;
			accel(&f, &c, &part, lo, hi);
			int ok = 1;
			for (size_t i = 0; i < part.len; i++) {
				size_t row = i % n, comp = i / n;
				int vel = comp >= 3 && comp <= 5;
				if (!(vel && row >= lo && row < hi))
					ok &= part.y[i] == ref.y[i];
			}
			CHECK(ok, "%s writes outside [%zu,%zu)", names[w], lo,
			      hi);
			if (f.ops->noise) {
				double b[14], bf[14];
				for (size_t i = 0; i < n; i++)
					b[i] = bf[i] = 42.0;
				f.ops->noise(f.self, &c.ev, bf, 0, n);
				f.ops->noise(f.self, &c.ev, b, lo, hi);
				int okb = 1;
				for (size_t i = 0; i < n; i++)
					okb &= (i >= lo && i < hi)
						   ? b[i] == bf[i]
						   : b[i] == 42.0;
				CHECK(okb, "%s: noise rows", names[w]);
			}
			free(part.y);
			free(ref.y);
			free(full.y);
			chain_free(&c);
		}
		force_free(&f);
	}
}

/* ---- static_field and viscoelastic -------------------------------------- */

static void test_static_field(void)
{
	force f;
	if (force_load(&f, "static_field", case3_units()) != 0)
		return;
	param_set(&f.par, "potential", 30.02076857);
	if (force_create(&f) != 0) {
		force_free(&f);
		return;
	}
	/* case 3's log: Phi = 0.4512723227 */
	CHECK_REL(group(&f, "Phi", NULL), 0.4512723227, 1e-9, "Phi case 3");
	chain c;
	chain_init(&c, 3, 5);
	c.q[2] = 0.5;
	c.m[2] = 2.0;
	chain_geom(&c, f.ops->needs, 0.0);
	deriv d;
	deriv_init(&d, &c, 0.0);
	accel(&f, &c, &d, 0, 5);
	double phi = group(&f, "Phi", NULL);
	int ok = 1;
	for (size_t i = 0; i < 5; i++)
		ok &= d.v.vx[i] == (c.q[i] / c.m[i]) * phi &&
		      d.v.vy[i] == 0.0 && d.v.vz[i] == 0.0;
	CHECK(ok, "static_field: (q/m) Phi along x");
	free(d.y);
	chain_free(&c);
	force_free(&f);

	/* square wave: on in the first half period, off in the second */
	if (force_load(&f, "static_field", case3_units()) != 0)
		return;
	param_set(&f.par, "potential", 30.0);
	param_set(&f.par, "type", 1);
	param_set(&f.par, "frequency", 100.0); /* Hz */
	if (force_create(&f) != 0) {
		force_free(&f);
		return;
	}
	chain_init(&c, 1, 3);
	chain_geom(&c, 0, 0.0);
	double period = 1.0 / (100.0 * case3_units().t0);
	double on = 0.0, off = 0.0;
	for (int k = 0; k < 2; k++) {
		c.ev.t = (k == 0 ? 0.25 : 0.75) * period;
		deriv_init(&d, &c, 0.0);
		accel(&f, &c, &d, 0, 3);
		*(k == 0 ? &on : &off) = d.v.vx[0];
		free(d.y);
	}
	CHECK(on > 0.0 && off == 0.0, "square wave: on %g, off %g", on, off);
	chain_free(&c);
	force_free(&f);
}

/* A straight chain along x with known stresses: the force on each bead is
 * the difference of the tensions of its two elements, the stress rate the
 * strain rate minus the stress (Maxwell). */
static void test_viscoelastic(void)
{
	force f;
	if (force_load(&f, "viscoelastic", case3_units()) != 0)
		return;
	if (force_create(&f) != 0) {
		force_free(&f);
		return;
	}
	js_units u = case3_units();
	const size_t n = 5;
	chain c;
	chain_init(&c, 3, n);
	const double x[5] = {4.0, 2.5, 1.5, 0.7, 0.0};
	const double vx[5] = {3.0, 2.0, 1.2, 0.4, 0.1};
	for (size_t i = 0; i < n; i++) {
		set_pos(&c, i, x[i], 0.0, 0.0);
		set_vel(&c, i, vx[i], 0.0, 0.0);
		c.s.st[i] = 0.1 * (double)(i + 1);
		c.vol[i] = 0.01 * (double)(i + 2);
	}
	chain_geom(&c, f.ops->needs, 0.0);
	deriv d;
	deriv_init(&d, &c, 0.0);
	accel(&f, &c, &d, 0, n);
	int ok = 1;
	for (size_t i = 0; i + 1 < n; i++) {
		double l_up = x[i] - x[i + 1];
		double t_up = groups_of(&u).Fve * c.vol[i] * c.s.st[i] / l_up;
		double t_dn = i ? groups_of(&u).Fve * c.vol[i - 1] *
				      c.s.st[i - 1] / (x[i - 1] - x[i])
				: 0.0;
		double want = (-t_up + t_dn) / c.m[i];
		ok &= near(d.v.vx[i], want, 1e-13, 0.0);
		double rate = (vx[i] - vx[i + 1]) / l_up - c.s.st[i];
		ok &= near(d.v.st[i], rate, 1e-14, 0.0);
		ok &= d.v.vy[i] == 0.0 && d.v.vz[i] == 0.0;
	}
	CHECK(ok,
	      "viscoelastic: tensions and Maxwell rates on a straight chain");
	/* momentum: internal forces cancel (equal masses, nozzle included) */
	double sum = 0.0;
	for (size_t i = 0; i + 1 < n; i++)
		sum += d.v.vx[i] * c.m[i];
	double t_last = groups_of(&u).Fve * c.vol[n - 2] * c.s.st[n - 2] /
			(x[n - 2] - x[n - 1]);
	CHECK(near(sum, -t_last, 1e-12, 1e-12),
	      "viscoelastic: the forces telescope to the pull of the nozzle");
	free(d.y);
	chain_free(&c);
	force_free(&f);

	/* Herschel-Bulkley with n = 0.5 stays finite in compression */
	if (force_load(&f, "viscoelastic", case3_units()) != 0)
		return;
	param_set_str(&f.par, "rheology", "herschel_bulkley");
	param_set(&f.par, "hb_index", 0.5);
	param_set(&f.par, "hb_consistency", 2.0);
	if (force_create(&f) != 0) {
		force_free(&f);
		return;
	}
	chain_init(&c, 1, 3);
	set_pos(&c, 0, 2.0, 0, 0);
	set_pos(&c, 1, 1.0, 0, 0);
	set_pos(&c, 2, 0.0, 0, 0);
	set_vel(&c, 0, -1.0, 0, 0); /* element 0 shortens */
	chain_geom(&c, f.ops->needs, 0.0);
	deriv_init(&d, &c, 0.0);
	accel(&f, &c, &d, 0, 3);
	double K = 2.0 / pow(u.t0, -0.5);
	CHECK(isfinite(d.v.st[0]) && near(d.v.st[0], -K * 1.0, 1e-13, 0.0),
	      "Herschel-Bulkley in compression: %g, want %g", d.v.st[0], -K);
	free(d.y);
	chain_free(&c);
	force_free(&f);

	/* Kelvin-Voigt: d sigma/dt = eps + da/l - eps^2 from the accelerations
	 */
	if (force_load(&f, "viscoelastic", case3_units()) != 0)
		return;
	param_set_str(&f.par, "rheology", "kelvin_voigt");
	if (force_create(&f) != 0) {
		force_free(&f);
		return;
	}
	chain_init(&c, 1, 3);
	set_pos(&c, 0, 2.0, 0, 0);
	set_pos(&c, 1, 1.0, 0, 0);
	set_pos(&c, 2, 0.0, 0, 0);
	set_vel(&c, 0, 0.5, 0, 0);
	set_vel(&c, 1, 0.2, 0, 0);
	chain_geom(&c, f.ops->needs, 0.0);
	deriv_init(&d, &c, 0.0);
	accel(&f, &c, &d, 0, 3);
	CHECK(d.v.st[0] == 0.0,
	      "Kelvin-Voigt: no rate before the accelerations");
	d.v.vx[0] = 3.0; /* total accelerations */
	d.v.vx[1] = 1.0;
	d.v.vx[2] = 0.0;
	CHECK(f.ops->after_accel &&
		  f.ops->after_accel(f.self, &c.ev, &d.v, 0, 3) == JS_OK,
	      "Kelvin-Voigt: after_accel");
	double eps = 0.3 / 1.0, want = eps + 2.0 / 1.0 - eps * eps;
	CHECK(near(d.v.st[0], want, 1e-14, 0.0),
	      "Kelvin-Voigt rate %g, want %g", d.v.st[0], want);
	free(d.y);
	chain_free(&c);
	force_free(&f);
}

int main(int argc, char **argv)
{
	bindir = argc > 1 ? argv[1] : getenv("JS_BINARY_DIR");
	if (!bindir) {
		fprintf(stderr,
			"set JS_BINARY_DIR (or give the build directory)\n");
		return 2;
	}
	test_circle();
	test_helix();
	test_straight();
	test_nearly_collinear();
	test_coincident();
	test_known();
	test_1d();
	test_small_chains();
	test_descriptors();
	test_groups();
	test_surface_tension();
	test_gravity();
	test_static_field();
	test_viscoelastic();
	test_airdrag();
	test_lift();
	test_noise();
	test_rows();
	printf("%d passed, %d failed\n", n_pass, n_fail);
	return n_fail ? 1 : 0;
}
