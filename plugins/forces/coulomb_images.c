/* coulomb_images - the force on the jet of its image charges in the
 * grounded collector plane x = h (method of images, plane_images.h). An
 * extra force section next to any Coulomb plugin (coulomb_direct,
 * coulomb_tree, coulomb_mts: they sum the jet's own charges, this one the
 * images, so the two add up to the Coulomb force above a grounded plane).
 * Neglected: the charge the jet induces on the needle and on any other
 * electrode (only an infinite grounded plane has this exact image). */
#include <math.h>
#include <stdlib.h>

#include <jetspin/jetspin.h>

#include "plane_images.h"

typedef struct images {
	double Q;     /* Coulomb group */
	double H;     /* collector, internal */
	double d2min; /* squared floor of a bead-image distance, internal */
} images;

static const js_param_decl params[] = {
    {"min_distance", JS_PT_DOUBLE, "", JS_DIM_LENGTH,
     JS_PF_MIN | JS_PF_MIN_OPEN, 0, 0, NULL,
     "floor of the distance from a bead to an image (a bead on the "
     "plane meets its own); default the nozzle radius"},
};

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	images *m = calloc(1, sizeof *m);
	if (!m)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	const js_units *u = host->units(ctx);
	const js_value *md = host->param(p, "min_distance");
	double d = md->set ? md->s : u->a0s;
	m->Q = host->groups(ctx)->Q;
	m->H = u->H;
	m->d2min = d * d;
	*self = m;
	return JS_OK;
}

/* Every image acts on rows [lo, hi); frozen beads have qc = 0, so only
 * the jet in flight and the nozzle have images. */
static int accel(void *self, const js_eval *ev, js_state_view *d, size_t lo,
		 size_t hi)
{
	const images *m = self;
	const js_cstate_view *s = &ev->s;
	int three = ev->dim == 3;
	for (size_t i = lo; i < hi; i++) {
		double ex, ey, ez;
		plane_images_field(ev->n, s->x, three ? s->y : NULL,
				   three ? s->z : NULL, ev->qc, m->H, s->x[i],
				   three ? s->y[i] : 0.0, three ? s->z[i] : 0.0,
				   m->d2min, &ex, &ey, &ez);
		double a = m->Q * ev->q[i] / ev->m[i];
		d->vx[i] += a * ex;
		if (three) {
			d->vy[i] += a * ey;
			d->vz[i] += a * ez;
		}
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
    .destroy = destroy,
    /* ABI 2.2: the sum runs over every bead of every jet */
    .scope = JS_SCOPE_ALL_JETS,
};

static const js_plugin plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_FORCE,
    .name = "coulomb_images",
    .version = "1.0",
    .summary = "Coulomb force of the jet's image charges in the grounded "
	       "collector plane",
    .params = params,
    .nparams = JS_NPARAMS(params),
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
