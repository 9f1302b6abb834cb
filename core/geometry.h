/* core/geometry.h - shared geometry of one evaluation (lengths, tangents,
 * radii, curvature), computed once per rhs call from the stage state and
 * handed to every force through js_eval.g.
 *
 * Only what the active forces declared (JS_NEED_*) is computed: a run
 * without surface tension or lift computes no curvature.
 */
#ifndef JS_CORE_GEOMETRY_H
#define JS_CORE_GEOMETRY_H

#include "jetspin/plugin.h"

typedef struct js_geom_ws {
	size_t cap;
	double *len, *tx, *ty, *tz, *dv, *radius, *k, *cx, *cy, *cz, *ut;
	double *zero; /* cap zeros: ty/tz/cy/cz in 1-D */
} js_geom_ws;

int js_geom_reserve(js_geom_ws *w, size_t n);
void js_geom_free(js_geom_ws *w);

/* Inputs that do not change within a step. */
typedef struct js_geom_in {
	int dim;
	size_t n;
	size_t blocked;	   /* JS_NONE or n-2 */
	const double *vol; /* element volumes */
	double a0;	   /* dimensionless nozzle radius */
	double air_vx;	   /* dimensionless air velocity along x (for ut) */
	unsigned needs;	   /* JS_NEED_* */
} js_geom_in;

/* Fills g from the stage state s. Element rules (jet.h): element i joins
 * bead i to up(i) = i+1, or to the nozzle n-1 when bead i+1 is blocked.
 * Non-elements (nozzle, blocked bead) get len 1, zero tangent and dv 0.
 * Coincident beads give len 0 and a zero tangent, never NaN; the core's
 * stability check reports them. Curvature uses beads i-1, i, i+1 for
 * 1 <= i <= n-2 and is 0 (straight) where the three points are collinear
 * or coincide. Returns the smallest element length seen. */
double js_geom_compute(js_geom_ws *w, const js_geom_in *in,
		       const js_cstate_view *s, js_geometry *g);

#endif
