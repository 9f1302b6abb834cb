/* plugins/forces/surface_tension.c - surface tension of the bent jet (3-D).
 *
 * Manual eq. of motion, term A_i k_i/4 (sqrt(V_i/l_i) +
 * sqrt(V_{i-1}/l_{i-1}))^2 c_i: the force pi ((a_i + a_{i-1})/2)^2 alpha k_i
 * restoring the straight shape, with the radii written through the element
 * volumes (DyRen form, valid after remeshing). A = alpha mu^2 / (m0 G^2); the
 * Reneker form of the group (equal volumes) is alpha pi mu^2 a0^2 / (m0 G^2
 * L0^2).
 *
 * Applied to beads 1..n-2, which have an element on both sides. The leading
 * bead 0 has no downstream element and gets nothing; the original used a
 * removed (phantom) bead there once beads had been collected (spec §4.3,
 * §11 bug 8) - not reproduced. In 1-D the curvature is 0: no force.
 */
#include <math.h>
#include <stdlib.h>

#include <jetspin/plugin.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct st_self {
	const js_host *host;
	js_ctx *ctx;
	double A; /* alpha mu^2 / (m0 G^2) */
} st_self;

static const js_param_decl st_params[] = {
    {"tension", JS_PT_DOUBLE, NULL, JS_DIM_SURFACE_TENSION, JS_PF_MIN, 0.0, 0.0,
     NULL, "surface tension coefficient alpha of the jet liquid against air"},
};

static int st_create(const js_host *host, js_ctx *ctx, const js_params *p,
		     void **out)
{
	const js_units *u = host->units(ctx);
	const js_value *v = host->param(p, "tension");
	if (!v)
		return JS_ERR_PLUGIN; /* host->param already said why */
	st_self *self = calloc(1, sizeof *self);
	if (!self)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	self->host = host;
	self->ctx = ctx;
	const double alpha = v->d;
	/* liquids have 15 to 500 g s^-2 (dyn/cm); 0.021 is N/m, 21 g s^-2 */
	if (alpha > 0.0 && alpha < 1.0)
		host->warn(ctx,
			   "%s%s%.0d: tension = %g g s^-2 is not a plausible "
			   "value; if it is in N m^-1, write %g (g s^-2 = "
			   "dyn cm^-1, the CGS unit)",
			   v->file, v->line ? ":" : "", v->line, alpha,
			   alpha * 1000.0);
	/* evaluation order of spec Appendix A */
	self->A = (alpha * (u->mu * u->mu)) / (u->m0 * (u->G * u->G));
	const double ren =
	    (((alpha * M_PI) * (u->mu * u->mu)) * (u->a0 * u->a0)) /
	    ((u->m0 * (u->G * u->G)) * (u->L0 * u->L0));
	host->report_group(ctx, "A", self->A, ren);
	*out = self;
	return JS_OK;
}

static int st_accel(void *self_, const js_eval *ev, js_state_view *d, size_t lo,
		    size_t hi)
{
	const st_self *self = self_;
	const js_geometry *g = ev->g;
	const size_t n = ev->n;
	if (ev->dim != 3 || n < 3)
		return JS_OK;
	const double *vol = ev->vol, *len = g->len, *m = ev->m;
	const size_t b = lo > 1 ? lo : 1;
	const size_t e = hi < n - 1 ? hi : n - 1;
	for (size_t i = b; i < e; i++) {
		/* two square roots per term, squared as s*s (spec §4.3) */
		double s = sqrt(vol[i]) / sqrt(len[i]) +
			   sqrt(vol[i - 1]) / sqrt(len[i - 1]);
		double S = 0.25 * (s * s);
		double f = ((self->A / m[i]) * g->k[i]) * S;
		d->vx[i] += f * g->cx[i];
		d->vy[i] += f * g->cy[i];
		d->vz[i] += f * g->cz[i];
	}
	return JS_OK;
}

static void st_destroy(void *self)
{
	free(self);
}

static const js_force_ops st_ops = {
    .needs = JS_NEED_CURVATURE,
    .create = st_create,
    .accel = st_accel,
    .noise = NULL,
    .destroy = st_destroy,
};

static const js_plugin st_plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_FORCE,
    .name = "surface_tension",
    .version = "1.0",
    .summary = "surface tension A k S c pulling bent beads towards the "
	       "centre of curvature (3-D)",
    .params = st_params,
    .nparams = JS_NPARAMS(st_params),
    .ops = &st_ops,
};

JS_PLUGIN_MODULE(&st_plugin)
