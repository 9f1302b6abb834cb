/* insertion.h - bead insertion at the nozzle, shared by the nozzle plugins.
 *
 * The original's rule (spec 5.2), the default: when the last free bead is
 * 1.5 l_step from the nozzle a new bead is inserted, held ("blocked") on the
 * segment nozzle -> last free bead at l_step from the nozzle with its charge
 * faded in by a cosine ramp, and released when the last free bead reaches
 * 2 l_step, with the manual's dragging velocity v_s + (v_last - v_s)/2.
 * The manual's simpler rule (`insertion = manual`): at 2 l_step a new bead
 * is placed at l_step on that segment and released at once.
 */
#ifndef JS_NOZZLE_INSERTION_H
#define JS_NOZZLE_INSERTION_H

#include <math.h>

#include <jetspin/jetspin.h>

typedef struct js_insertion {
	int enabled, manual, drag;
	double lstep; /* internal */
	double vs, sts;
} js_insertion;

#define JS_INSERTION_PARAMS                                                    \
	{"insert",                                                             \
	 JS_PT_BOOL,                                                           \
	 "no",                                                                 \
	 JS_DIM_NONE,                                                          \
	 0,                                                                    \
	 0,                                                                    \
	 0,                                                                    \
	 NULL,                                                                 \
	 "inject new beads at the nozzle as the jet leaves it"},               \
	    {"insertion",                                                      \
	     JS_PT_CHOICE,                                                     \
	     "original",                                                       \
	     JS_DIM_NONE,                                                      \
	     0,                                                                \
	     0,                                                                \
	     0,                                                                \
	     "original|manual",                                                \
	     "original: hold a new bead from 1.5 l_step with its charge "      \
	     "faded "                                                          \
	     "in, release at 2 l_step; manual: insert and release at 2 "       \
	     "l_step"},                                                        \
	{                                                                      \
		"drag_velocity", JS_PT_BOOL, "yes", JS_DIM_NONE, 0, 0, 0,      \
		    NULL,                                                      \
		    "release with the dragging velocity v_s + (v_last - "      \
		    "v_s)/2 "                                                  \
		    "(manual, version 1.20); no: with v_s (version 1.21 "      \
		    "default)"                                                 \
	}

static inline void js_insertion_init(js_insertion *in, const js_host *host,
				     js_ctx *ctx, const js_params *p)
{
	const js_units *u = host->units(ctx);
	in->enabled = host->param(p, "insert")->b;
	in->manual = host->param(p, "insertion")->str[0] == 'm';
	in->drag = host->param(p, "drag_velocity")->b;
	in->lstep = u->Lstep;
	in->vs = host->groups(ctx)->vs;
	in->sts = host->groups(ctx)->sts;
}

/* Distance from bead i to the nozzle (last row) in state view v. */
static inline double js_ins_dist(const js_cstate_view *v, size_t i, int dim)
{
	size_t z = v->n - 1;
	double dx = v->x[i] - v->x[z];
	if (dim == 1)
		return fabs(dx);
	double dy = v->y[i] - v->y[z], dz = v->z[i] - v->z[z];
	return sqrt(dx * dx + dy * dy + dz * dz);
}

/* Puts bead b at l_step from the nozzle towards bead `towards`. */
static inline void js_ins_place(js_state_view *v, size_t b, size_t towards,
				double lstep, int dim)
{
	size_t z = v->n - 1;
	js_cstate_view cv = js_const_view(v);
	double d = js_ins_dist(&cv, towards, dim);
	double f = d > 0.0 ? lstep / d : 0.0;
	v->x[b] = v->x[z] + f * (v->x[towards] - v->x[z]);
	if (dim == 3) {
		v->y[b] = v->y[z] + f * (v->y[towards] - v->y[z]);
		v->z[b] = v->z[z] + f * (v->z[towards] - v->z[z]);
	}
}

static inline void js_ins_release(js_insertion *in, const js_host *host,
				  js_ctx *ctx, js_jet *jet, size_t b)
{
	js_state_view v = js_jet_view(jet);
	size_t last = b - 1; /* the free bead ahead of it */
	int dim = jet->dim;
	js_ins_place(&v, b, last, in->lstep, dim);
	v.st[b] = in->manual ? in->sts : 0.0;
	double vx = in->vs, vy = 0.0, vz = 0.0;
	if (in->drag) {
		vx = (v.vx[last] - in->vs) / 2.0 + in->vs;
		if (dim == 3) {
			vy = v.vy[last] / 2.0;
			vz = v.vz[last] / 2.0;
		}
	}
	v.vx[b] = vx;
	if (dim == 3) {
		v.vy[b] = vy;
		v.vz[b] = vz;
	}
	jet->blocked = JS_NONE;
	host->note_release(ctx, vx, vy, vz);
}

/* After a step: release the held bead or insert a new one. */
static inline int js_insertion_after_step(js_insertion *in, const js_host *host,
					  js_ctx *ctx, js_jet *jet,
					  int *changed)
{
	if (!in->enabled)
		return JS_OK;
	int dim = jet->dim;
	js_state_view v = js_jet_view(jet);
	if (jet->blocked != JS_NONE) {
		size_t b = jet->blocked;
		js_cstate_view cv = js_const_view(&v);
		if (js_ins_dist(&cv, b - 1, dim) >= 2.0 * in->lstep) {
			js_ins_release(in, host, ctx, jet, b);
			*changed = 1;
		}
		return JS_OK;
	}
	size_t last = jet->n - 2;
	double trigger = in->manual ? 2.0 : 1.5;
	js_cstate_view cv = js_const_view(&v);
	if (js_ins_dist(&cv, last, dim) < trigger * in->lstep)
		return JS_OK;
	int rc = host->jet_insert(ctx, jet, jet->n - 1);
	if (rc != JS_OK)
		return rc;
	size_t b = jet->n - 2;
	v = js_jet_view(jet);
	js_ins_place(&v, b, b - 1, in->lstep, dim);
	v.st[b] = in->sts;
	v.vx[b] = in->vs;
	*changed = 1;
	if (in->manual) {
		js_ins_release(in, host, ctx, jet, b);
		return JS_OK;
	}
	jet->blocked = b;
	return JS_OK;
}

/* Distance to the next insertion or release: d - 1.5 l_step (2 l_step for
 * a release, or for the manual rule); -1 when insertion is off. */
static inline double js_insertion_event(const js_insertion *in,
					const js_jet *jet)
{
	if (!in->enabled || jet->n < 2)
		return -1.0;
	js_state_view sv = js_jet_view(jet);
	js_cstate_view v = js_const_view(&sv);
	if (jet->blocked != JS_NONE)
		return js_ins_dist(&v, jet->blocked - 1, jet->dim) -
		       2.0 * in->lstep;
	double trigger = in->manual ? 2.0 : 1.5;
	return js_ins_dist(&v, jet->n - 2, jet->dim) - trigger * in->lstep;
}

/* Stage states: the held bead stays on the nozzle -> last bead segment. */
static inline void js_insertion_constrain(const js_insertion *in,
					  const js_jet *jet, js_state_view *y)
{
	if (jet->blocked == JS_NONE)
		return;
	js_ins_place(y, jet->blocked, jet->blocked - 1, in->lstep, jet->dim);
}

/* Charge fade of the held bead: 0 below 1.5 l_step, a half cosine up to
 * 2 l_step, 1 beyond. */
static inline double js_insertion_fade(const js_insertion *in,
				       const js_eval *ev)
{
	double d = js_ins_dist(&ev->s, ev->blocked - 1, ev->dim);
	double a = 1.5 * in->lstep, b = 2.0 * in->lstep;
	if (d < a)
		return 0.0;
	if (d >= b)
		return 1.0;
	return -0.5 * cos(((d - a) * M_PI) / (b - a)) + 0.5;
}

#endif
