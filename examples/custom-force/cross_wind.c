/* cross_wind.c - an out-of-tree force plugin: a uniform cross-wind.
 *
 * Air streams along +y (across the nozzle-to-collector axis x) at a uniform
 * speed U. Each bead i is the lumped mass of element i (bead i to its
 * upstream neighbour), a cylinder of radius a_i and length l_i whose
 * projected area across the wind is S_i = 2 a_i l_i. The wind pushes it
 * with the form drag of a body in cross-flow,
 *
 *     F_i = 1/2 rho_a C_D S_i |w_i| w_i  along y,   w_i = U - v_y,i,
 *
 * proportional to the cross-section and to the dynamic pressure of the
 * transverse velocity of the air relative to the bead (a bead moving with
 * the wind feels nothing). Units (CGS): rho_a in g cm^-3, U and v in
 * cm s^-1, a, l in cm, so F is in dyn = g cm s^-2. The element's
 * orientation is not taken into account (S_i is the area of an element
 * lying across the wind, the straight section of a jet along x), nor is the
 * axial air drag (the built-in `airdrag` force).
 *
 * Inside jetspin every value is dimensionless (jetspin/units.h): lengths in
 * L0, velocities in L0/t0, masses in m0. The acceleration of bead i,
 * F_i / m_i, in internal units is
 *
 *     dv_y,i/dt = K a_i l_i |w_i| w_i / m_i,   K = C_D rho_a L0^3 / m0,
 *
 * and rho_a L0^3 / m0 is exactly the internal value (js_value.s) of a
 * parameter declared with JS_DIM_MASS_DENSITY, so K = C_D rho_a.s.
 *
 * For a jet of the undeformed radius a0 (a l / m = 1 / (pi rho a0), rho the
 * jet's density) every bead starts with the same acceleration
 * c U^2, c = rho_a C_D / (pi rho a0), and a free bead starting at rest
 * drifts by y(T) = U T - ln(1 + c U T) / c (the closed form of
 * dv/dt = c (U - v)^2), ~ c U^2 T^2 / 2 for short times: what the test
 * tests/e2e/check_install.py checks.
 */
#include <math.h>
#include <stdlib.h>

#include <jetspin/jetspin.h>

typedef struct cross_wind {
	double U; /* wind speed along +y, internal */
	double K; /* C_D rho_a L0^3 / m0 */
} cross_wind;

static const js_param_decl params[] = {
    {"wind", JS_PT_DOUBLE, NULL, JS_DIM_VELOCITY, 0, 0.0, 0.0, NULL,
     "speed U of the air stream along +y (negative: along -y)"},
    {"air_density", JS_PT_DOUBLE, "0.0012", JS_DIM_MASS_DENSITY, JS_PF_MIN, 0.0,
     0.0, NULL, "mass density rho_a of the air"},
    {"drag_coefficient", JS_PT_DOUBLE, "1", JS_DIM_NONE, JS_PF_MIN, 0.0, 0.0,
     NULL,
     "drag coefficient C_D of an element in cross-flow, on its projected "
     "area 2 a l"},
};

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	/* In 1-D there is no y: refuse the run with a message, exit status 2.
	 */
	if (host->dim(ctx) != 3)
		return host->error(ctx, JS_ERR_CONFIG,
				   "the wind blows along y: this force "
				   "needs run.model = 3d");
	const js_value *wind = host->param(p, "wind");
	const js_value *rho = host->param(p, "air_density");
	const js_value *cd = host->param(p, "drag_coefficient");
	if (!wind || !rho || !cd)
		return JS_ERR_PLUGIN; /* host->param has described it */
	cross_wind *w = malloc(sizeof *w);
	if (!w)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	w->U = wind->s;
	w->K = cd->d * rho->s;
	/* printed with the other dimensionless groups in the run log */
	host->report_group(ctx, "Kw", w->K, NAN);
	*self = w;
	return JS_OK;
}

static int accel(void *self, const js_eval *ev, js_state_view *d, size_t lo,
		 size_t hi)
{
	const cross_wind *w = self;
	const js_geometry *g = ev->g;
	if (ev->n == 0)
		return JS_OK;
	/* Rows [lo, hi) only, and only beads that have an element (the nozzle,
	 * row n-1, has none). Frozen, blocked and nozzle rows are cleared by
	 * the core afterwards, so no test of ev->role is needed. */
	const size_t e = hi < ev->n - 1 ? hi : ev->n - 1;
	for (size_t i = lo; i < e; i++) {
		double rel = w->U - ev->s.vy[i];
		d->vy[i] += w->K * g->radius[i] * g->len[i] * fabs(rel) * rel /
			    ev->m[i];
	}
	return JS_OK;
}

static void destroy(void *self)
{
	free(self);
}

/* Designated initialisers: public structs only grow at the end, so this
 * file builds unchanged against later headers of the same ABI major. */
static const js_force_ops ops = {
    .needs = JS_NEED_RADIUS, /* the core computes g->radius for us */
    .create = create,
    .accel = accel,
    .destroy = destroy,
};

static const js_plugin plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_FORCE,
    .name = "cross_wind",
    .version = "1.0",
    .summary = "uniform cross-wind along y: drag 1/2 rho_a C_D (2 a l) "
	       "|U - vy| (U - vy) on each bead",
    .params = params,
    .nparams = JS_NPARAMS(params),
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
