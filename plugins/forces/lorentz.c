/* lorentz - a uniform magnetic field B acting on the moving charged beads
 * (the development line's Lorentz force, Gaussian units):
 *
 *   a_i = q_i (v_i x B) / (m_i c),  c = 2.99792458e10 cm s^-1.
 *
 * Internally a_i = (q_i/m_i) (v_i x b) with b = q0 t0 B / (m0 c) (the bead
 * charge and mass units q0, m0 and the time unit t0 of units.h): a
 * dimensionless cyclotron frequency per unit charge-to-mass ratio. The
 * force is perpendicular to v_i and does no work. 3-D only: in the 1-D
 * model (velocity along x) it has no x component. */
#include <math.h>
#include <stdlib.h>

#include <jetspin/plugin.h>

#define C_LIGHT 2.99792458e10		/* cm s^-1, exact */
#define GAUSS	JS_DIM_CGS(0, -2, 0, 1) /* statC cm^-2 */

typedef struct lorentz {
	double bx, by, bz; /* q0 t0 B / (m0 c) */
} lorentz;

static const js_param_decl params[] = {
    {"bx", JS_PT_DOUBLE, "0", GAUSS, 0, 0, 0, NULL,
     "x component of the uniform magnetic field B (gauss)"},
    {"by", JS_PT_DOUBLE, "0", GAUSS, 0, 0, 0, NULL,
     "y component of the uniform magnetic field B (gauss)"},
    {"bz", JS_PT_DOUBLE, "0", GAUSS, 0, 0, 0, NULL,
     "z component of the uniform magnetic field B (gauss)"},
};

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	if (host->dim(ctx) != 3)
		return host->error(ctx, JS_ERR_CONFIG,
				   "the Lorentz force needs the 3-D model "
				   "(run.model = 3d): in the 1-D model the "
				   "velocity is along x and q v x B has no x "
				   "component");
	lorentz *l = calloc(1, sizeof *l);
	if (!l)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	*self = l;
	const js_units *u = host->units(ctx);
	double k = (u->q0 * u->t0) / (u->m0 * C_LIGHT);
	l->bx = k * host->param(p, "bx")->d;
	l->by = k * host->param(p, "by")->d;
	l->bz = k * host->param(p, "bz")->d;
	/* omega t0 of a bead of the undeformed jet (q = m = 1) */
	host->report_group(ctx, "Omega_B",
			   sqrt(l->bx * l->bx + l->by * l->by + l->bz * l->bz),
			   NAN);
	return JS_OK;
}

static int accel(void *self, const js_eval *ev, js_state_view *d, size_t lo,
		 size_t hi)
{
	const lorentz *l = self;
	const double *vx = ev->s.vx, *vy = ev->s.vy, *vz = ev->s.vz;
	for (size_t i = lo; i < hi; i++) {
		double k = ev->q[i] / ev->m[i];
		d->vx[i] += k * (vy[i] * l->bz - vz[i] * l->by);
		d->vy[i] += k * (vz[i] * l->bx - vx[i] * l->bz);
		d->vz[i] += k * (vx[i] * l->by - vy[i] * l->bx);
	}
	return JS_OK;
}

static void destroy(void *self)
{
	free(self);
}

static const js_force_ops ops = {
    .needs = 0,
    .create = create,
    .accel = accel,
    .noise = NULL,
    .destroy = destroy,
};

static const js_plugin plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_FORCE,
    .name = "lorentz",
    .version = "1.0",
    .summary = "Lorentz force q v x B / c of a uniform magnetic field "
	       "(gauss)",
    .params = params,
    .nparams = JS_NPARAMS(params),
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
