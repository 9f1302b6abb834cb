/* core/events.c - adaptive steps that stop at the events of the nozzle and
 * the collector (insertion, release, freezing, collection) instead of
 * jumping over them.
 *
 * A step that crosses an event is not redone blindly: the event time is
 * found on the step's interpolant, which costs no right-hand side, and one
 * step from the step's start is taken to it. The interpolant is the cubic
 * Hermite of each position through both ends of the step with the
 * velocities the state holds there (the positions' derivatives), every
 * other component linear; the events depend on positions only. When that
 * step misses the window [0, tol] of the event distance (the interpolant
 * and the step differ by the integrator's local error), regula falsi on
 * real steps finishes from the bracket the steps found. Every stop aims at
 * the middle of the window, so the events due within tol of each other
 * (insertion with release, several beads reaching the collector) are
 * handled at the same stop.
 *
 * Before the step, the time to each source's next event (each chain's
 * nozzle and collector) is predicted, and the step is shaped so that it
 * ends just past the earliest one instead of being cut by it: the part of
 * a step beyond its event is work thrown away, and an interval between
 * events of 2.3 proposed steps costs 3 steps where 2 slightly longer ones
 * (with JS_INT_STRETCH) or 3 even ones would do. The prediction: the
 * source's distance g, its rate g' (g along the state's own velocities;
 * the events depend on positions only) and, where the source had no event
 * and the chain no remeshing since the last step's start, the curvature
 * that g there implies; the first root of that quadratic. When it is due
 * within JS_INT_STRETCH_MAX proposals, one step aims 1 % past it; within
 * twice that, the step takes half the way. Else the step is the
 * proposal. The event itself is still found on the step's dense output
 * as above, so a prediction that errs costs only the step's waste.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "run.h"

/* One event source of chain j: its nozzle (s = 0) or the collector
 * (s = 1); -inf when it has no events. */
static double source_distance(js_run *r, js_ctx *nz, const js_jet *j, int s)
{
	if (s == 0 && nz) {
		const js_nozzle_ops *o = nz->plugin->ops;
		if (o->event)
			return o->event(nz->self, j);
	}
	if (s == 1 && r->collector) {
		const js_collector_ops *o = r->collector->plugin->ops;
		if (o->event)
			return o->event(r->collector->self, j);
	}
	return -INFINITY;
}

/* The signed distance to the nearest event of the nozzle or the collector
 * (>= 0 once one is due); -inf when neither has events. */
static double chain_event_distance(js_run *r, js_ctx *nz, const js_jet *j)
{
	return fmax(source_distance(r, nz, j, 0), source_distance(r, nz, j, 1));
}

/* Several jets: the nearest event of any chain, each chain's nozzle and
 * the collector on that chain, the chains' states taken from the
 * integrator's packed state (multijet.c). */
static double event_distance(js_run *r)
{
	if (!r->multi)
		return chain_event_distance(r, r->nozzle, &r->jet);
	js_multi *M = r->multi;
	js_multi_unpack(r);
	double g = -INFINITY;
	for (size_t k = 0; k < M->K; k++)
		g = fmax(
		    g, chain_event_distance(r, M->noz[k], js_run_chain(r, k)));
	return g;
}

/* The state the integrator advances: the jet's, or the chains' packed. */
static double *ystate(js_run *r)
{
	return r->multi ? r->multi->y : r->jet.state;
}

static size_t ysize(const js_run *r)
{
	return r->multi ? r->multi->off[r->multi->K]
			: (size_t)r->jet.ncomp * r->jet.n;
}

static int fit(js_run *r, double **p, size_t *cap, size_t size)
{
	if (size <= *cap)
		return JS_OK;
	double *q = realloc(*p, size * sizeof *q);
	if (!q)
		return js_diag_set(r->d, JS_ERR_NOMEM, "out of memory");
	*p = q;
	*cap = size;
	return JS_OK;
}

static void interpolate_chain(size_t n, size_t nc, size_t dim, const double *y0,
			      const double *y1, double *y, double theta,
			      double h)
{
	const double u = 1.0 - theta;
	const double h00 = (1.0 + 2.0 * theta) * u * u, h01 = 1.0 - h00;
	const double h10 = h * theta * u * u, h11 = -h * theta * theta * u;
	for (size_t c = 0; c < dim; c++) {
		const double *p0 = y0 + c * n, *p1 = y1 + c * n;
		const double *v0 = y0 + (dim + c) * n, *v1 = y1 + (dim + c) * n;
		double *p = y + c * n;
		for (size_t i = 0; i < n; i++)
			p[i] = h00 * p0[i] + h01 * p1[i] + h10 * v0[i] +
			       h11 * v1[i];
	}
	for (size_t k = dim * n; k < nc * n; k++)
		y[k] = u * y0[k] + theta * y1[k];
}

/* The jet's state at t + theta h on the step y0 -> y1 of length h (each
 * chain on its own with several jets). */
static void interpolate(js_run *r, double theta, double h)
{
	const js_jet *j = &r->jet;
	const size_t nc = (size_t)j->ncomp, dim = (size_t)j->dim;
	if (!r->multi) {
		interpolate_chain(j->n, nc, dim, r->y0, r->y1, j->state, theta,
				  h);
		return;
	}
	const js_multi *M = r->multi;
	for (size_t k = 0; k < M->K; k++)
		interpolate_chain(M->sub[k].jet->n, nc, dim, r->y0 + M->off[k],
				  r->y1 + M->off[k], M->y + M->off[k], theta,
				  h);
}

/* Illinois regula falsi for g(x) = target on [a, b], g(a) < target <
 * g(b); eval(x) returns g(x) - target. */
typedef struct bracket {
	double a, ga, b, gb; /* ga < 0 < gb, relative to the target */
	int side;
} bracket;

static double bracket_next(const bracket *k)
{
	return k->a + (k->b - k->a) * (-k->ga) / (k->gb - k->ga);
}

static void bracket_update(bracket *k, double x, double g)
{
	if (g < 0.0) {
		k->a = x;
		k->ga = g;
		if (k->side == -1)
			k->gb *= 0.5; /* Illinois: no stagnation */
		k->side = -1;
	} else {
		k->b = x;
		k->gb = g;
		if (k->side == 1)
			k->ga *= 0.5;
		k->side = 1;
	}
}

/* The integrator's dense output, where it has one (ABI 2.1) */
static int (*dense_of(const js_run *r))(void *, double, double *)
{
	const js_plugin *p = r->integrator->plugin;
	if (p->abi_minor < 1)
		return NULL; /* its ops table ends before dense */
	return ((const js_integrator_ops *)p->ops)->dense;
}

/* The integrator's step_to, where it has one (ABI 2.4) */
static int (*step_to_of(const js_run *r))(void *, js_system *, double, double,
					  double *, double *)
{
	const js_plugin *p = r->integrator->plugin;
	if (p->abi_minor < 4)
		return NULL;
	return ((const js_integrator_ops *)p->ops)->step_to;
}

/* The jet at t + theta h: the integrator's dense output, or (dense NULL)
 * the core's interpolant of y0 -> y1. */
static int state_at(js_run *r, int (*dense)(void *, double, double *),
		    double theta, double h)
{
	if (dense)
		return dense(r->integrator->self, theta, ystate(r));
	interpolate(r, theta, h);
	return JS_OK;
}

/* The fraction *theta of the step h at which the interpolant's event
 * distance is `target`, given its ends g0 < target < g1; no right-hand
 * side. Leaves the jet at *theta, with event distance *g there. */
static int locate_on_interpolant(js_run *r,
				 int (*dense)(void *, double, double *),
				 double h, double g0, double g1, double target,
				 double tol, double *theta, double *g)
{
	bracket k = {0.0, g0 - target, 1.0, g1 - target, 0};
	double x = bracket_next(&k);
	for (int iter = 0; iter < 60; iter++) {
		int rc = state_at(r, dense, x, h);
		if (rc != JS_OK)
			return rc;
		*theta = x;
		*g = event_distance(r);
		double e = *g - target;
		if (fabs(e) <= 0.25 * tol || k.b - k.a <= 1e-15)
			break;
		bracket_update(&k, x, e);
		x = bracket_next(&k);
	}
	return JS_OK;
}

/* The step y0 -> y1 of h_done retaken from its start, shorter, until it
 * ends within [0, tol] of the event: first to where the interpolant puts
 * the event (theta), then by regula falsi on the steps taken. */
static int retake(js_run *r, double t, double theta, double g0, double g1,
		  double tol, double *h_done)
{
	const js_integrator_ops *io = r->integrator->plugin->ops;
	void *integ = r->integrator->self;
	const size_t size = ysize(r);
	double *y = ystate(r);
	const double target = 0.5 * tol;
	bracket k = {0.0, g0 - target, *h_done, g1 - target, 0};
	double hm = theta * *h_done;
	for (int iter = 0; iter < 40; iter++) {
		memcpy(y, r->y0, size * sizeof *r->y0);
		io->reset(integ);
		double hd = hm, hn;
		int rc = io->step(integ, &r->sys, t, hm, &hd, &hn);
		if (rc != JS_OK)
			return rc;
		double g = event_distance(r);
		*h_done = hd;
		if (g >= 0.0 && g <= tol)
			break;
		bracket_update(&k, hd, g - target);
		if (k.b - k.a <= 1e-13 * fmax(t, k.b))
			break;
		hm = bracket_next(&k);
	}
	return JS_OK;
}

static int finish_located(js_run *r, double t, double g0, double *h_done,
			  double *h_next);

/* ---- event prediction ---------------------------------------------- */

#define EV_AIM 1.01 /* a predicted stop aims this far past its event */

static int sources_fit(js_run *r)
{
	size_t n = 2 * js_run_nchains(r);
	if (n == r->nevs)
		return JS_OK;
	js_ev_source *p = realloc(r->evs, n * sizeof *p);
	if (!p)
		return js_diag_set(r->d, JS_ERR_NOMEM, "out of memory");
	memset(p, 0, n * sizeof *p);
	r->evs = p;
	r->nevs = n;
	return JS_OK;
}

/* Each source's distance in the state the integrator holds, into g0 (g1
 * when rate is set: (distance - g0) / eps). */
static void sources_now(js_run *r, int rate, double eps)
{
	if (r->multi)
		js_multi_unpack(r);
	for (size_t k = 0; 2 * k < r->nevs; k++) {
		js_ctx *nz = r->multi ? r->multi->noz[k] : r->nozzle;
		const js_jet *j = js_run_chain(r, k);
		for (int s = 0; s < 2; s++) {
			js_ev_source *e = &r->evs[2 * k + (size_t)s];
			double g = source_distance(r, nz, j, s);
			if (rate)
				e->g1 = (g - e->g0) / eps;
			else
				e->g0 = g;
		}
	}
}

/* The positions moved by eps along the velocities, each chain in its
 * block of the state (x, y, z then vx, vy, vz: the velocities follow the
 * positions' dim blocks). */
static void drift(js_run *r, double eps)
{
	double *y = ystate(r);
	for (size_t k = 0; k < js_run_nchains(r); k++) {
		const js_jet *j = js_run_chain(r, k);
		size_t np = (size_t)j->dim * j->n;
		double *b = y + (r->multi ? r->multi->off[k] : 0);
		for (size_t e = 0; e < np; e++)
			b[e] += eps * b[e + np];
	}
}

/* The first tau > 0 with g0 + g1 tau + c tau^2 = 0, g0 < 0; +inf when
 * there is none. */
static double first_root(double g0, double g1, double c)
{
	if (c == 0.0)
		return g1 > 0.0 ? -g0 / g1 : INFINITY;
	double disc = g1 * g1 - 4.0 * c * g0;
	if (!(disc >= 0.0))
		return INFINITY;
	double den = g1 + sqrt(disc);
	return den > 0.0 ? -2.0 * g0 / den : INFINITY;
}

/* The predicted time to the earliest event from t (internal units; +inf
 * when none is in sight), from the state (in r->y0 as well) and the
 * sources' distances at the last step's start; records this start's. */
static double predict(js_run *r, double t, double H)
{
	if (sources_fit(r) != JS_OK)
		return INFINITY;
	if (r->remeshes != r->remeshes_seen) {
		for (size_t i = 0; i < r->nevs; i++)
			r->evs[i].ok = 0;
		r->remeshes_seen = r->remeshes;
	}
	const double eps = 1e-3 * H;
	sources_now(r, 0, 0.0);
	drift(r, eps);
	sources_now(r, 1, eps);
	memcpy(ystate(r), r->y0, ysize(r) * sizeof *r->y0);
	if (r->multi)
		js_multi_unpack(r);
	double tau = INFINITY;
	for (size_t i = 0; i < r->nevs; i++) {
		js_ev_source *e = &r->evs[i];
		if (!(e->g0 < 0.0) || !isfinite(e->g0) || !isfinite(e->g1)) {
			e->ok = 0;
			continue;
		}
		double c = 0.0;
		if (e->ok && t > e->t) {
			double hp = t - e->t;
			c = (e->g - e->g0 + e->g1 * hp) / (hp * hp);
		}
		tau = fmin(tau, first_root(e->g0, e->g1, c));
		e->t = t;
		e->g = e->g0;
		e->ok = 1;
	}
	return tau;
}

/* The step to try from the proposal H, at most room: just past an event
 * due within S proposals (S > 1: a JS_INT_STRETCH integrator), half the
 * way to one within twice that, else H. *aimed is set when the step aims
 * at the event. */
static double shaped_step(double tau, double H, double room, double S,
			  int *aimed)
{
	double aim = EV_AIM * tau, h = H;
	*aimed = 0;
	if (aim <= S * H) {
		h = aim;
		*aimed = 1;
	} else if (aim <= 2.0 * S * H)
		h = 0.5 * tau;
	if (h > room) {
		h = room;
		*aimed = 0;
	}
	return h;
}

/* After the step: a source whose event is due lost its history. */
static void sources_after(js_run *r)
{
	sources_now(r, 0, 0.0);
	for (size_t i = 0; i < r->nevs; i++)
		if (!(r->evs[i].g0 < 0.0))
			r->evs[i].ok = 0;
}

/* The step to try from t, with the proposal H and at most room to the
 * next target: shaped by the predicted event (shaped_step), and the first
 * step after an event no larger than the one after the last event of the
 * same source and kind turned out (*learn: that ratio, 0 until known;
 * JS_INT_STRETCH integrators only). *own: the step is the host's choice
 * (step_to). */
static double plan_step(js_run *r, double t, double H, double room, int stretch,
			int *aimed, int *own, double **learn, double *h_plan)
{
	double h = shaped_step(predict(r, t, H), H, room,
			       stretch ? JS_INT_STRETCH_MAX : 1.0, aimed);
	*own = h > H;
	*learn = NULL;
	*h_plan = H;
	if (!stretch || r->ev_fired < 0 || (size_t)r->ev_fired >= r->nevs)
		return h;
	const js_jet *j = js_run_chain(r, (size_t)r->ev_fired / 2);
	*learn = &r->evs[r->ev_fired].first[j->blocked != JS_NONE];
	if (**learn > 0.0 && **learn < 1.0 && **learn * H < h) {
		*h_plan = **learn * H;
		h = *h_plan;
		*own = 1;
		*aimed = 0;
	}
	return h;
}

/* One adaptive step that does not jump over an event: when the event
 * distance changes sign within the step, the event is found on the
 * step's interpolant to within tol (a millionth of l_step). With the
 * integrator's dense output, the state there is the step's end (then
 * reset(): the integrator's stages are those of the longer step);
 * otherwise the step is retaken to it (retake). The integrator is reset
 * before each retaken step (the state went back outside it); bs32 and
 * dp54 still recognise the start and keep f(t, y0) (embedded.h). The
 * step is planned before (plan_step); room is the most the loop allows
 * (to the next print or output time), h the proposal within it. */
int js_step_located(js_run *r, double t, double h, double room, double *h_done,
		    double *h_next)
{
	const js_integrator_ops *io = r->integrator->plugin->ops;
	void *integ = r->integrator->self;
	size_t size = ysize(r);
	double *y = ystate(r);
	double g0 = event_distance(r);
	int locate = g0 < 0.0 && isfinite(g0), aimed = 0, own = 0;
	int rc = locate ? fit(r, &r->y0, &r->y0_cap, size) : JS_OK;
	if (rc != JS_OK)
		return rc;
	int (*step_to)(void *, js_system *, double, double, double *,
		       double *) = step_to_of(r);
	const double H = *h_next;
	double *learn = NULL, h_plan = H;
	if (locate) {
		memcpy(r->y0, y, size * sizeof *r->y0);
		h = plan_step(r, t, H, room, step_to != NULL, &aimed, &own,
			      &learn, &h_plan);
	} else
		for (size_t i = 0; i < r->nevs; i++)
			r->evs[i].ok = 0;
	r->ev_fired = -1;
	unsigned long long rej0 = r->steps_rejected;
	if (own)
		rc = step_to(integ, &r->sys, t, h, h_done, h_next);
	else
		rc = io->step(integ, &r->sys, t, h, h_done, h_next);
	if (rc != JS_OK || !locate)
		return rc;
	/* what the controller makes of that step (not of one the plan cut
	 * short, unless it was rejected too) */
	if (learn && (h >= h_plan || r->steps_rejected > rej0))
		*learn = fmin(1.0, *h_next / H);
	rc = finish_located(r, t, g0, h_done, h_next);
	if (rc != JS_OK)
		return rc;
	sources_after(r);
	for (size_t i = 0; i < r->nevs && r->ev_fired < 0; i++)
		if (!(r->evs[i].g0 < 0.0)) {
			r->ev_fired = (long)i;
			r->ev_stops++;
			r->ev_aimed += (unsigned long long)aimed;
		}
	for (size_t i = 0; i < r->nevs; i++)
		if (r->evs[i].g0 > r->ev_worst)
			r->ev_worst = r->evs[i].g0;
	return JS_OK;
}

/* The step just taken from y0 (g0 < 0) found the event, if it crossed
 * one. */
static int finish_located(js_run *r, double t, double g0, double *h_done,
			  double *h_next)
{
	const js_integrator_ops *io = r->integrator->plugin->ops;
	void *integ = r->integrator->self;
	size_t size = ysize(r);
	double *y = ystate(r);
	int rc;
	double g1 = event_distance(r), tol = 1e-6 * r->units.Lstep;
	if (g1 <= tol)
		return JS_OK; /* no event inside, or met closely enough */
	if ((rc = fit(r, &r->y1, &r->y1_cap, size)) != JS_OK)
		return rc;
	memcpy(r->y1, y, size * sizeof *r->y1);
	int (*dense)(void *, double, double *) = dense_of(r);
	double theta = 0.5, g = g1;
	if (dense &&
	    locate_on_interpolant(r, dense, *h_done, g0, g1, 0.5 * tol, tol,
				  &theta, &g) == JS_OK &&
	    g >= 0.0 && g <= tol) {
		/* the held bead stays where the nozzle holds it, as in every
		 * stage state */
		js_system_constrain(&r->sys, y);
		*h_done *= theta;
		io->reset(integ);
		return JS_OK;
	}
	rc = locate_on_interpolant(r, NULL, *h_done, g0, g1, 0.5 * tol, tol,
				   &theta, &g);
	const double proposal = *h_next;
	if (rc == JS_OK)
		rc = retake(r, t, theta, g0, g1, tol, h_done);
	*h_next = proposal;
	return rc;
}
