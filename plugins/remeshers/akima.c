/* plugins/remeshers/akima.c - dynamic refinement (the manual's DyRen model):
 * when an element of the free jet grows longer than `threshold`, the jet is
 * re-parametrised by its arc length and resampled uniformly at `spacing`
 * (default l_step, as the manual says; the original used the threshold),
 * interpolating positions, velocities, stress and radius with Akima splines.
 *
 * Which Akima. GSL's gsl_interp_akima is Akima's 1970 method (J. ACM 17,
 * 589): the slope at a knot is the average of the two neighbouring chord
 * slopes m_{i-1}, m_i weighted by |m_{i+1} - m_i| and |m_{i-1} - m_{i-2}|;
 * at the ends it extrapolates two chord slopes linearly (m_{-1} = 2 m_0 -
 * m_1, m_{-2} = 3 m_0 - 2 m_1, likewise at the far end), which is the
 * original's end-point rule too (spec §8.2). Where both weights vanish GSL
 * makes the interval linear, so a kink between two straight legs stays a
 * kink (the original averaged the two slopes and rounded it off). The 1991
 * method the manual also cites (ACM TOMS 17, 341) is a different scheme:
 * the slope at a knot is a weighted mean of the slopes of four cubics, each
 * through the knot and three of its six neighbours, weighted by the inverse
 * of a "volatility" (deviation from a least-squares line) times a distance
 * measure; it reproduces any cubic exactly ("the accuracy of a third-degree
 * polynomial"), while 1970 reproduces a parabola only on equally spaced
 * knots and in general only straight lines. Both are local (a knot moves
 * the curve over a few intervals) and symmetric, so the direction of the
 * arc length (here from the collector end, the manual's from the nozzle)
 * does not matter. The original implemented 1970 (spec §8.2), not 1991.
 *
 * What is resampled. Bead 0 is at the collector end, n-1 the nozzle. Kept
 * as they are: every bead up to the last frozen one (with its element), the
 * nozzle, a blocked bead and the element running from the last free bead to
 * the nozzle while a bead is blocked (the insertion owns that geometry).
 * The resampled stretch runs from bead a (first bead after the frozen ones,
 * or bead 0) to bead b, the upstream end of the last over-long element;
 * a and b keep their positions and velocities, everything between is
 * replaced. Beads where the polygon turns by more than `corner` degrees are
 * kept too and break the spline (a kink stays a kink: interpolating
 * across it would draw a loop and put beads a hair apart either side of a
 * hairpin). Anchor beads (`anchor`, the original's development line and
 * version 1.21) are kept too: material points tagged as the jet leaves the
 * nozzle, one inserted bead per `anchor` of inserted jet (a counter that
 * advances by l_step per inserted bead, tags the bead when it reaches
 * `anchor` and restarts from 0; the first inserted bead of the run is not
 * tagged), and the interior beads of the initial jet at `anchor` of arc
 * length from the nozzle. The tag is a per-bead component (`anchor`,
 * discrete: it rides on its bead through insertion, removal, remeshing and
 * checkpoints); a remesh keeps every tagged bead where it is, with its
 * velocity, and gives each stretch between two of them
 * ceil(length / spacing) new elements of equal arc length, as the original
 * gave each anchored segment ceil(length / threshold) points.
 *
 * The splines are functions of the old polygon's arc length (the manual's
 * lambda, knots at the beads); the new beads go at equal arc length along
 * the fitted curve itself, which is longer than its chords, so no new
 * element exceeds the spacing. A piece of fewer than 5 knots (GSL's
 * minimum for Akima) is interpolated linearly.
 *
 * Element quantities (stress, radius a = sqrt(V/(pi l)), mass and charge
 * per volume) are interpolated at element midpoints; the new volumes are
 * pi a^2 l and are then scaled so that the stretch keeps its volume, mass
 * and charge exactly (the last rounding residual is put on the largest
 * element). Plugins' components follow the same paths (intensive like
 * the stress, extensive like the mass, JS_BEAD_BOUNDED within the old
 * densities), except discrete ones (JS_BEAD_DISCRETE, whole particles):
 * each old bead's value goes unchanged to the new bead whose element holds
 * the old bead's arc-length position. The original shifted the kept
 * volumes by one or two indices and lost that many beads' worth per
 * refinement (spec §8.2, §11.11): not reproduced. Its decision guard (refine
 * only when the estimated bead count grows) is kept in this form: a remesh must
 * give the stretch more elements than it had (estimated from the polygon before
 * any fitting, so the test costs O(n)). That matters with spacing = threshold,
 * the original's choice, where resampling would otherwise merge short elements
 * into long ones or just shuffle beads; with the default spacing it only
 * leaves alone a long element among many much shorter than l_step. With
 * guard = original the decision is the original's own, the whole jet's
 * estimate (jet_gains); a remesh so decided that would not gain is left
 * undone but counted, as the original's abort. The schedule (`every`)
 * counts from the due time when the first test after it remeshed, as the
 * original's step counter with fixed steps (ak_before_step).
 *
 * GSL reports misuse (x not increasing, x out of range) through its error
 * handler, which aborts by default; this file never calls it that way:
 * knots closer than a tiny fraction of the spacing are merged, fits have
 * the minimum size of their type, and evaluations are clamped to the knots.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_interp.h>

#include <jetspin/jetspin.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define AK_NEW ((size_t)-1)

typedef struct ak_self {
	const js_host *host;
	js_ctx *ctx;
	double threshold, spacing, every, start, anchor; /* internal units */
	double lstep;					 /* l_step, internal */
	js_bead_comp tag;   /* `anchor`: 1 on an anchor bead */
	js_bead_comp fresh; /* `anchor_new`: 1 on a bead not yet seen */
	double since;	    /* inserted length since the last tag; -1 before
			       the first inserted bead */
	int seen;	    /* the initial jet has been tagged */
	double corner_cos;  /* cosine of the corner angle */
	double min_frac;    /* shortest new element, in units of spacing */
	int lose_volume;    /* volume_loss = original */
	int guard_jet;	    /* guard = original: the whole jet's estimate */
	double next_due;    /* earliest time of the next test */
	int late;	    /* a test since next_due found nothing to do */
	double t0;	    /* time unit, s, for messages */
	unsigned long long retry; /* no test before this step (after a skip) */
	int warned;
} ak_self;

static const js_param_decl ak_params[] = {
    {"threshold", JS_PT_DOUBLE, NULL, JS_DIM_LENGTH, JS_PF_MIN | JS_PF_MIN_OPEN,
     0.0, 0.0, NULL,
     "remesh when an element of the free jet is longer than this"},
    {"every", JS_PT_DOUBLE, "0", JS_DIM_TIME, JS_PF_MIN, 0.0, 0.0, NULL,
     "time between two remeshes; 0 tests at every step (an O(n) scan). "
     "After a remesh the test waits this long, then runs at every step "
     "until the next remesh, as the original's counter did (1.20 "
     "defaulted to 100 time steps, 1.21 made it mandatory). The wait "
     "counts from the remesh's due time when the first test at or after "
     "it remeshed (so adaptive steps do not put later remeshes off), else "
     "from the remesh"},
    {"start", JS_PT_DOUBLE, "0", JS_DIM_TIME, JS_PF_MIN, 0.0, 0.0, NULL,
     "no remeshing before this time"},
    {"spacing", JS_PT_DOUBLE, "", JS_DIM_LENGTH, JS_PF_MIN | JS_PF_MIN_OPEN,
     0.0, 0.0, NULL,
     "element length of the new mesh, at most the threshold; default "
     "l_step (the manual); the original spaced at the threshold"},
    {"anchor", JS_PT_DOUBLE, "", JS_DIM_LENGTH, JS_PF_MIN | JS_PF_MIN_OPEN, 0.0,
     0.0, NULL,
     "tag one inserted bead per this much inserted jet (and the initial "
     "jet's interior beads this far apart); tagged beads are material "
     "anchors that every remesh keeps in place and splits the stretch at "
     "(the original's `dynamic refinement anchor`; its default was 5 "
     "l_step; default here: none). Shorter than l_step: 5 l_step, as the "
     "original"},
    {"corner", JS_PT_DOUBLE, "90", JS_DIM_NONE, JS_PF_MIN | JS_PF_MAX, 0.0,
     180.0, NULL,
     "turning angle (degrees) above which a bead is kept and the spline "
     "broken there"},
    {"min_fraction", JS_PT_DOUBLE, "0.25", JS_DIM_NONE,
     JS_PF_MIN | JS_PF_MIN_OPEN | JS_PF_MAX | JS_PF_MAX_OPEN, 0.0, 1.0, NULL,
     "new elements shorter than this fraction of the spacing are merged "
     "with a neighbour"},
    {"volume_loss", JS_PT_CHOICE, "none", JS_DIM_NONE, 0, 0.0, 0.0,
     "none|original",
     "none: the jet keeps its volume, mass and charge (the manual); "
     "original: as the original code (spec section 8.2), the kept "
     "nozzle-side volumes move one bead towards the nozzle (two while no "
     "bead is frozen) and the last ones are dropped, so each remesh loses "
     "about one inserted bead of volume, mass and charge"},
    {"guard", JS_PT_CHOICE, "stretch", JS_DIM_NONE, 0, 0.0, 0.0,
     "stretch|original",
     "when a due remesh is done. stretch: when resampling the stretch "
     "would give it more elements; original: as the original code (spec "
     "section 8.1), when the whole jet resampled at the spacing would have "
     "more beads, nint((L - d_n) / spacing) + 2 (+ 1 with a bead blocked) "
     "> N + 1 (L the path length, d_n its element into the nozzle, N the "
     "beads with the nozzle); such a remesh counts toward nref and restarts "
     "`every` even when the stretch then gains nothing and is left alone"},
};

static const js_bead_decl ak_beads[] = {
    {"anchor", JS_DIM_NONE, JS_BEAD_EXTENSIVE | JS_BEAD_DISCRETE, 0.0,
     "1 on an anchor bead of the dynamic refinement (remesh.anchor)"},
    {"anchor_new", JS_DIM_NONE, 0, 1.0,
     "1 on a bead the remesher has not yet seen (for the anchor tags)"},
};

static int ak_create(const js_host *host, js_ctx *ctx, const js_params *p,
		     void **out)
{
	const js_units *u = host->units(ctx);
	const js_value *thr = host->param(p, "threshold"),
		       *every = host->param(p, "every"),
		       *start = host->param(p, "start"),
		       *spacing = host->param(p, "spacing"),
		       *anchor = host->param(p, "anchor"),
		       *corner = host->param(p, "corner"),
		       *minf = host->param(p, "min_fraction"),
		       *loss = host->param(p, "volume_loss"),
		       *guard = host->param(p, "guard");
	if (!thr || !every || !start || !spacing || !anchor || !corner ||
	    !minf || !loss || !guard)
		return JS_ERR_PLUGIN; /* host->param said why */
	double sp = spacing->set ? spacing->s : u->Lstep;
	if (!(sp > 0.0) || sp > thr->s)
		return host->error(
		    ctx, JS_ERR_CONFIG,
		    "spacing %g cm is longer than threshold %g cm: every "
		    "remesh would leave elements to remesh again",
		    sp * u->L0, thr->d);
	ak_self *s = calloc(1, sizeof *s);
	if (!s)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	s->host = host;
	s->ctx = ctx;
	s->threshold = thr->s;
	s->spacing = sp;
	s->every = every->s;
	s->start = start->s;
	s->anchor = anchor->set ? anchor->s : 0.0;
	s->lstep = u->Lstep;
	s->since = -1.0;
	if (s->anchor > 0.0 && s->anchor < u->Lstep) {
		host->warn(ctx,
			   "anchor %g cm is shorter than l_step %g cm: set to "
			   "5 l_step = %g cm, as the original does",
			   anchor->d, u->lstep, 5.0 * u->lstep);
		s->anchor = 5.0 * u->Lstep;
	}
	if (s->anchor > 0.0 &&
	    (host->bead_find(ctx, "anchor", &s->tag) != JS_OK ||
	     host->bead_find(ctx, "anchor_new", &s->fresh) != JS_OK)) {
		free(s);
		return JS_ERR_PLUGIN; /* bead_find said why */
	}
	s->corner_cos = cos(corner->d * (M_PI / 180.0));
	s->min_frac = minf->d;
	s->lose_volume = loss->str[0] == 'o';
	s->guard_jet = guard->str[0] == 'o';
	s->next_due = s->start;
	s->t0 = u->t0;
	*out = s;
	return JS_OK;
}

static void ak_destroy(void *self)
{
	free(self);
}

/* The original's volume bookkeeping (spec section 8.2), reproduced on
 * request only: it rescales the new elements together with the first kept
 * one to the volume of the replaced ones alone, then assigns the kept
 * volumes from one bead further on (two while nothing is frozen), so the
 * volume of the last one or two nozzle-side beads is lost at every remesh;
 * masses and charges follow the volumes at the jet's densities. Rows
 * a..r0-1 are the new elements, r0 the first kept one, nn the new bead
 * count. */
static void lose_volume_as_original(js_jet *jet, size_t a, size_t r0, size_t nn,
				    double Vreplaced)
{
	const size_t shift = a > 0 ? 1 : 2;
	if (r0 + shift >= nn)
		return;
	/* the densities, which the original applies to every bead */
	const double rho = jet->m[a] / jet->vol[a],
		     rhoq = jet->q[a] / jet->vol[a];
	/* kept volumes move `shift` beads towards the nozzle; the last
	 * `shift` fall off the end */
	const double *vol = jet->vol;
	double group = 0.0;
	for (size_t r = a; r < r0 + shift; r++)
		group += vol[r];
	for (size_t r = nn - 1; r >= r0 + shift; r--)
		jet->vol[r] = jet->vol[r - shift];
	/* the new elements and the first `shift` kept ones share the volume
	 * of the replaced elements alone */
	const double f = Vreplaced / group;
	for (size_t r = a; r < r0 + shift; r++)
		jet->vol[r] *= f;
	for (size_t r = a; r < nn; r++) {
		jet->m[r] = rho * jet->vol[r];
		jet->q[r] = rhoq * jet->vol[r];
	}
}

/* ---- small numerics ------------------------------------------------------ */

/* Neumaier's compensated sum: the totals must hold to a few ulps after
 * thousands of remeshes. */
static double sum_c(const double *x, size_t n)
{
	double s = 0.0, c = 0.0;
	for (size_t i = 0; i < n; i++) {
		double t = s + x[i];
		if (fabs(s) >= fabs(x[i]))
			c += (s - t) + x[i];
		else
			c += (x[i] - t) + s;
		s = t;
	}
	return s + c;
}

/* Scales w[0..n) so that it sums to `total`, then puts the rounding residual
 * on the largest entry. `basis` (same length) replaces w when w cannot be
 * scaled (zero, non-finite or of the wrong sign). */
static void conserve(double *w, const double *basis, size_t n, double total)
{
	double s = sum_c(w, n);
	if (!(isfinite(s) && s != 0.0 && (s > 0.0) == (total > 0.0))) {
		memcpy(w, basis, n * sizeof *w);
		s = sum_c(w, n);
	}
	if (total == 0.0 || !(isfinite(s) && s != 0.0)) {
		for (size_t i = 0; i < n; i++)
			w[i] = total == 0.0 ? 0.0 : total / (double)n;
		s = sum_c(w, n);
	} else {
		double f = total / s;
		for (size_t i = 0; i < n; i++)
			w[i] *= f;
	}
	size_t big = 0;
	for (size_t i = 1; i < n; i++)
		if (fabs(w[i]) > fabs(w[big]))
			big = i;
	for (int pass = 0; pass < 2 && n > 0; pass++)
		w[big] += total - sum_c(w, n);
}

static double clamp(double y, double lo, double hi)
{
	return y < lo ? lo : y > hi ? hi : y;
}

/* Extensive plugin components: w_j = d_j V_j with every density d_j in
 * [dlo, dhi] (the range of the old densities), their sum made `total` by
 * moving each d_j towards the bound the residual points to, in proportion
 * to its room, so that no density leaves the old range (a drying jet's
 * solvent loss stays within its floor) beyond rounding. When the room
 * cannot take the residual (the new volumes differ), the plain scaling. */
static void conserve_bounded(double *w, const double *vol, size_t n,
			     double total, double dlo, double dhi)
{
	double res = total - sum_c(w, n), room = 0.0;
	const double bound = res > 0.0 ? dhi : dlo;
	for (size_t j = 0; j < n; j++)
		room += bound * vol[j] - w[j];
	if (!(res != 0.0 && isfinite(room) && fabs(room) >= fabs(res) &&
	      room != 0.0)) {
		if (res != 0.0)
			conserve(w, vol, n, total);
		return;
	}
	const double f = res / room;
	size_t big = 0;
	double best = -1.0;
	for (size_t j = 0; j < n; j++) {
		double r = bound * vol[j] - w[j];
		w[j] += f * r;
		if (fabs(r) > best) {
			best = fabs(r);
			big = j;
		}
	}
	for (int pass = 0; pass < 2; pass++)
		w[big] += total - sum_c(w, n);
}

/* One interpolant through (x[i], y[i]): Akima from 5 knots (its minimum),
 * linear below that, a constant for one knot. x strictly increasing. */
typedef struct ak_fit {
	gsl_interp *g;
	const double *x, *y;
	size_t n;
	double ymin, ymax;
} ak_fit;

static int fit_init(ak_fit *f, const double *x, const double *y, size_t n)
{
	memset(f, 0, sizeof *f);
	f->x = x;
	f->y = y;
	f->n = n;
	if (n == 0)
		return JS_ERR;
	f->ymin = f->ymax = y[0];
	for (size_t i = 1; i < n; i++) {
		f->ymin = fmin(f->ymin, y[i]);
		f->ymax = fmax(f->ymax, y[i]);
	}
	if (n < 2)
		return JS_OK;
	const gsl_interp_type *t =
	    n >= gsl_interp_type_min_size(gsl_interp_akima) ? gsl_interp_akima
							    : gsl_interp_linear;
	f->g = gsl_interp_alloc(t, n);
	if (!f->g)
		return JS_ERR_NOMEM;
	if (gsl_interp_init(f->g, x, y, n) != 0) {
		gsl_interp_free(f->g);
		f->g = NULL;
		return JS_ERR;
	}
	return JS_OK;
}

static void fit_free(ak_fit *f)
{
	if (f->g)
		gsl_interp_free(f->g);
	f->g = NULL;
}

/* Inside the knots: the spline (clamped to them). */
static double fit_eval(const ak_fit *f, double s)
{
	if (!f->g)
		return f->y[0];
	double lo = f->x[0], hi = f->x[f->n - 1];
	s = s < lo ? lo : s > hi ? hi : s;
	return gsl_interp_eval(f->g, f->x, f->y, s, NULL);
}

/* Element quantities live at element midpoints, so the first and last half
 * element of the stretch lie outside the knots: extend with the end slope,
 * bounded by the range of the data (no new extremes from extrapolation). */
static double fit_eval_ext(const ak_fit *f, double s)
{
	if (!f->g)
		return f->y[0];
	double lo = f->x[0], hi = f->x[f->n - 1];
	if (s >= lo && s <= hi)
		return gsl_interp_eval(f->g, f->x, f->y, s, NULL);
	double e = s < lo ? lo : hi;
	double y = gsl_interp_eval(f->g, f->x, f->y, e, NULL) +
		   gsl_interp_eval_deriv(f->g, f->x, f->y, e, NULL) * (s - e);
	if (!isfinite(y))
		y = gsl_interp_eval(f->g, f->x, f->y, e, NULL);
	return y < f->ymin ? f->ymin : y > f->ymax ? f->ymax : y;
}

/* ---- the remesh ------------------------------------------------------------
 */

/* Work arrays of one remesh, all freed by work_free. */
typedef struct ak_work {
	int dim, npos;	 /* 1 or 3, and the position components */
	size_t n, ne;	 /* beads; elements of the chain */
	int blocked;	 /* a bead is blocked at the nozzle */
	size_t a, b, ib; /* the stretch: elements a..b-1; ib = b - a */
	js_state_view v; /* the jet's state before the remesh */
	double *src[6];	 /* its bead components */
	double eps;	 /* arc lengths closer than this coincide */
	size_t me;	 /* element data of the window */
	double vold;	 /* volume of the replaced elements */
	int ncp;	 /* bead components: x[,y,z], vx[,vy,vz] */
	size_t K;	 /* knots of the fit window */
	size_t *row;	 /* jet row of each knot */
	double *S;	 /* arc length of each knot from bead a */
	double *kc[6];	 /* knot components */
	unsigned char *corner, *fixed;
	size_t P, pcap;	    /* points of the new stretch, a and b included */
	double *ps;	    /* arc-length coordinate of each point */
	size_t *pold;	    /* knot index of a kept old bead, or AK_NEW */
	double *pc[6];	    /* point components */
	double *fx, *fy[6]; /* deduplicated knots of one piece */
	double *ts, *tl;    /* arc-length table of one segment */
	size_t tcap;
	double *ex, *ey[4]; /* element data: midpoint, st, radius, m/V, q/V */
	size_t *erow;	    /* jet row of each element datum */
	double *est, *evol, *em, *eq, *elen; /* new elements */
	size_t ncomps; /* the plugins' per-bead components */
	js_bead_info *comps;
	double *ecomp; /* their values on the new elements, E each */
} ak_work;

static void work_free(ak_work *w)
{
	free(w->row);
	free(w->S);
	free(w->corner);
	free(w->fixed);
	free(w->ps);
	free(w->pold);
	free(w->fx);
	free(w->ex);
	free(w->ts);
	free(w->tl);
	for (int c = 0; c < 6; c++) {
		free(w->kc[c]);
		free(w->pc[c]);
		free(w->fy[c]);
	}
	for (int c = 0; c < 4; c++)
		free(w->ey[c]);
	free(w->erow);
	free(w->comps);
	free(w->ecomp);
	free(w->est);
	free(w->evol);
	free(w->em);
	free(w->eq);
	free(w->elen);
}

/* The jet row of chain position k: k up to ne-1, then the nozzle. */
static size_t ak_row(const ak_work *w, size_t k)
{
	return k < w->ne ? k : w->n - 1;
}

static double pt_dist(const ak_work *w, size_t i, size_t j, int dim)
{
	double dx = w->pc[0][i] - w->pc[0][j];
	if (dim == 1)
		return fabs(dx);
	double dy = w->pc[1][i] - w->pc[1][j], dz = w->pc[2][i] - w->pc[2][j];
	return sqrt((dx * dx + dy * dy) + dz * dz);
}

static size_t seg_points(double len, double spacing)
{
	/* the tolerance keeps an exact multiple of the spacing from getting an
	 * extra point through rounding */
	double p = ceil(len / spacing - 1e-9);
	return p < 1.0 ? 1 : (size_t)p;
}

/* Appends a point: a kept old bead (knot `old`, values from the knots) or a
 * new one (old = AK_NEW, values val[0..ncp)). */
static int pts_push(ak_work *w, double s, size_t old, const double *val)
{
	if (w->P == w->pcap) {
		size_t cap = w->pcap ? 2 * w->pcap : 64;
		double *ps = realloc(w->ps, cap * sizeof *ps);
		if (!ps)
			return JS_ERR_NOMEM;
		w->ps = ps;
		size_t *po = realloc(w->pold, cap * sizeof *po);
		if (!po)
			return JS_ERR_NOMEM;
		w->pold = po;
		for (int c = 0; c < w->ncp; c++) {
			double *pc = realloc(w->pc[c], cap * sizeof *pc);
			if (!pc)
				return JS_ERR_NOMEM;
			w->pc[c] = pc;
		}
		w->pcap = cap;
	}
	w->ps[w->P] = s;
	w->pold[w->P] = old;
	for (int c = 0; c < w->ncp; c++)
		w->pc[c][w->P] = old != AK_NEW ? w->kc[c][old] : val[c];
	w->P++;
	return JS_OK;
}

/* Segment [i, j] between two kept beads: its interior points at equal arc
 * length along the fitted curve, then bead j. Equal steps of the old
 * polygon's arc length would give elements longer than the spacing where
 * the curve is longer than its chords (by 30% on a circle of 8 points);
 * an arc-length table of the spline fixes that. */
static int place_segment(ak_work *w, const ak_fit *fit, size_t i, size_t j,
			 double spacing, int dim)
{
	const int npos = dim == 1 ? 1 : 3;
	const double s0 = w->S[i], len = w->S[j] - s0;
	size_t q0 = seg_points(len, spacing);
	if (q0 > 1) {
		size_t M = 8 * q0 + 4 * (j - i);
		if (M + 1 > w->tcap) {
			double *ts = realloc(w->ts, (M + 1) * sizeof *ts);
			if (!ts)
				return JS_ERR_NOMEM;
			w->ts = ts;
			double *tl = realloc(w->tl, (M + 1) * sizeof *tl);
			if (!tl)
				return JS_ERR_NOMEM;
			w->tl = tl;
			w->tcap = M + 1;
		}
		double prev[3] = {0, 0, 0}, cur[3] = {0, 0, 0};
		for (int c = 0; c < npos; c++)
			prev[c] = w->kc[c][i];
		w->ts[0] = s0;
		w->tl[0] = 0.0;
		for (size_t m = 1; m <= M; m++) {
			double t = m == M ? w->S[j]
					  : s0 + len * ((double)m / (double)M);
			double d2 = 0.0;
			for (int c = 0; c < npos; c++) {
				cur[c] =
				    m == M ? w->kc[c][j] : fit_eval(&fit[c], t);
				double d = cur[c] - prev[c];
				d2 += d * d;
				prev[c] = cur[c];
			}
			w->ts[m] = t;
			w->tl[m] = w->tl[m - 1] + sqrt(d2);
		}
		const double arc = w->tl[M];
		size_t q = seg_points(arc, spacing);
		size_t m = 0;
		for (size_t k = 1; k < q; k++) {
			double target = arc * ((double)k / (double)q);
			while (m + 1 < M && w->tl[m + 1] < target)
				m++;
			double dl = w->tl[m + 1] - w->tl[m];
			double f = dl > 0.0 ? (target - w->tl[m]) / dl : 0.0;
			f = f < 0.0 ? 0.0 : f > 1.0 ? 1.0 : f;
			double t = w->ts[m] + f * (w->ts[m + 1] - w->ts[m]);
			double val[6];
			for (int c = 0; c < w->ncp; c++)
				val[c] = fit_eval(&fit[c], t);
			if (pts_push(w, t, AK_NEW, val) != JS_OK)
				return JS_ERR_NOMEM;
		}
	}
	return pts_push(w, w->S[j], j, NULL);
}

/* Removes point j of the new stretch. */
static void drop_point(ak_work *w, size_t j)
{
	size_t tail = w->P - j - 1;
	memmove(w->ps + j, w->ps + j + 1, tail * sizeof(double));
	memmove(w->pold + j, w->pold + j + 1, tail * sizeof(size_t));
	for (int c = 0; c < w->ncp; c++)
		memmove(w->pc[c] + j, w->pc[c] + j + 1, tail * sizeof(double));
	w->P--;
}

/* Merges new elements shorter than `lim` into a neighbour, dropping the
 * end point whose removal leaves the longer element. Elements between two
 * consecutive old beads are old elements and are left alone. Returns 0 if
 * some short element has two kept ends (the remesh is abandoned). */
static int merge_short(ak_work *w, double lim, int dim)
{
	for (;;) {
		size_t jmin = AK_NEW;
		double lmin = lim;
		for (size_t j = 0; j + 1 < w->P; j++) {
			if (w->pold[j] != AK_NEW &&
			    w->pold[j + 1] == w->pold[j] + 1)
				continue;
			double l = pt_dist(w, j, j + 1, dim);
			if (l < lmin) {
				lmin = l;
				jmin = j;
			}
		}
		if (jmin == AK_NEW)
			return 1;
		double cl = -1.0, cr = -1.0;
		if (w->pold[jmin] == AK_NEW && jmin > 0)
			cl = pt_dist(w, jmin - 1, jmin + 1, dim);
		if (w->pold[jmin + 1] == AK_NEW && jmin + 2 < w->P)
			cr = pt_dist(w, jmin, jmin + 2, dim);
		if (cl < 0.0 && cr < 0.0)
			return 0;
		drop_point(w, cl >= cr ? jmin : jmin + 1);
	}
}

#define ALLOC(p, n) (((p) = calloc((n) ? (n) : 1, sizeof *(p))) == NULL)

/* Discrete components (JS_BEAD_DISCRETE): whole units on material points.
 * The value of replaced row ro + i (old bead a + i, at arc length S[i] of
 * the old polygon, the coordinate the new points ps are placed in) goes
 * whole to the new element j whose arc-length interval [ps[j], ps[j+1])
 * holds S[i]; values meeting in one new element add up. Nothing is
 * fitted or scaled, so a bead's value stays a sum of old values and the
 * stretch's sum holds to rounding. ps[0] = S[0] = 0 and ps[E] = S[nr]
 * (beads a and b are kept), both nondecreasing: one forward walk. */
static void move_discrete(const ak_work *w, const double *old, size_t nr,
			  double *out, size_t E)
{
	memset(out, 0, E * sizeof *out);
	size_t j = 0;
	for (size_t i = 0; i < nr; i++) {
		while (j + 1 < E && w->ps[j + 1] <= w->S[i])
			j++;
		out[j] += old[i];
	}
}

/* The plugins' components of the new elements E, from the element data
 * of the window (rows erow, midpoints ex): intensive ones fitted like the
 * stress, extensive ones like the mass (per volume, times the new volumes,
 * their sum over the replaced rows ro..ro+nr-1 conserved), discrete ones
 * moved whole (move_discrete). */
static int remesh_components(const ak_self *s, const js_jet *jet, ak_work *w,
			     size_t me, size_t E, size_t ro, size_t nr)
{
	const js_host *host = s->host;
	w->ncomps = host->bead_count(s->ctx);
	if (!w->ncomps)
		return JS_OK;
	const size_t nv = w->ncomps * E;
	if (ALLOC(w->comps, w->ncomps) || ALLOC(w->ecomp, nv))
		return JS_ERR_NOMEM;
	double *ky = w->fx; /* free now: K entries, me <= K */
	for (size_t c = 0; c < w->ncomps; c++) {
		host->bead_info(s->ctx, c, &w->comps[c]);
		const double *val = js_bead_values(jet, w->comps[c].bead);
		const int ext = (w->comps[c].flags & JS_BEAD_EXTENSIVE) != 0;
		const int bounded =
		    ext && (w->comps[c].flags & JS_BEAD_BOUNDED) != 0;
		if (ext && (w->comps[c].flags & JS_BEAD_DISCRETE)) {
			move_discrete(w, val + ro, nr, w->ecomp + c * E, E);
			continue;
		}
		for (size_t m = 0; m < me; m++) {
			size_t r = w->erow[m];
			ky[m] = ext ? val[r] / jet->vol[r] : val[r];
		}
		ak_fit f;
		memset(&f, 0, sizeof f);
		int rc = fit_init(&f, w->ex, ky, me);
		if (rc != JS_OK)
			return rc;
		double *out = w->ecomp + c * E;
		for (size_t j = 0; j < E; j++) {
			out[j] =
			    fit_eval_ext(&f, 0.5 * (w->ps[j] + w->ps[j + 1]));
			if (bounded)
				out[j] = clamp(out[j], f.ymin, f.ymax);
			if (ext)
				out[j] *= w->evol[j];
		}
		if (bounded)
			conserve_bounded(out, w->evol, E, sum_c(val + ro, nr),
					 f.ymin, f.ymax);
		else if (ext)
			conserve(out, w->evol, E, sum_c(val + ro, nr));
		fit_free(&f);
		for (size_t j = 0; j < E; j++)
			if (!isfinite(out[j]))
				return JS_ERR;
	}
	return JS_OK;
}

/* Outcomes of the steps of a remesh besides JS_OK and the errors. */
enum {
	AK_SKIP = 1,	/* nothing to remesh */
	AK_ABANDON = 2, /* the new mesh would be bad: keep the old one */
	AK_NOGAIN = 3	/* guard = original: decided, but the stretch would
			   gain nothing (the original's abort) */
};

/* The stretch to remesh: elements a..b-1, from the first bead after the
 * frozen ones to the last element longer than the threshold. */
static int find_stretch(const ak_self *s, const js_jet *jet, ak_work *w)
{
	const size_t n = jet->n;
	w->dim = jet->dim;
	w->n = n;
	w->blocked = jet->blocked != JS_NONE && jet->blocked < n - 1;
	/* Chain positions 0..ne-1 are rows 0..ne-1; position ne is the nozzle
	 * (a blocked bead sits off the chain, between ne-1 and the nozzle). */
	w->ne = w->blocked ? jet->blocked : n - 1;
	if (n < 2 || w->ne < 1)
		return AK_SKIP;
	w->v = js_jet_view(jet);
	double *src[6] = {w->v.x, w->v.y, w->v.z, w->v.vx, w->v.vy, w->v.vz};
	if (w->dim == 1) {
		src[1] = w->v.vx;
		src[2] = src[3] = src[4] = src[5] = NULL;
	}
	memcpy(w->src, src, sizeof src);
	w->ncp = w->dim == 1 ? 2 : 6;
	w->npos = w->dim == 1 ? 1 : 3;
	size_t a = 0;
	for (size_t k = 0; k < w->ne; k++)
		if (jet->frozen[k])
			a = k + 1;
	/* elements [a, iend) may trigger; the one into the nozzle not while a
	 * bead is blocked on it */
	const size_t iend = w->blocked ? w->ne - 1 : w->ne;
	if (a >= iend)
		return AK_SKIP;
	const double thr2 = s->threshold * s->threshold;
	size_t last = AK_NEW;
	for (size_t k = a; k < iend; k++) {
		size_t r = k, u = ak_row(w, k + 1);
		double l2 = 0.0;
		for (int c = 0; c < w->npos; c++) {
			double d = w->src[c][r] - w->src[c][u];
			l2 += d * d;
		}
		if (l2 > thr2)
			last = k;
	}
	if (last == AK_NEW)
		return AK_SKIP;
	w->a = a;
	w->b = last + 1; /* chain position of the upstream end */
	return JS_OK;
}

/* Distance between jet rows r and u. */
static double row_dist(const ak_work *w, size_t r, size_t u)
{
	double l2 = 0.0;
	for (int c = 0; c < w->npos; c++) {
		double d = w->src[c][r] - w->src[c][u];
		l2 += d * d;
	}
	return sqrt(l2);
}

/* guard = original (spec section 8.1): whether the whole jet resampled at
 * the spacing would have more beads than it has, nint((L - d_n) / spacing)
 * + 2 (+ 1 with a bead blocked) > N + 1, N the rows with the nozzle. L -
 * d_n, the path length less the nozzle-side distance, is the path from
 * bead 0 to the last chain bead, and with a bead blocked also the detour
 * from that bead through the blocked one to the nozzle less their straight
 * distance. The original's extra rules (no test before `every` after the
 * start, none with fewer than 10 beads while inserting) are not these. */
static int jet_gains(const ak_self *s, const ak_work *w)
{
	double len = 0.0;
	for (size_t k = 0; k + 1 < w->ne; k++)
		len += row_dist(w, k, k + 1);
	if (w->blocked) {
		const size_t last = w->ne - 1, bl = w->ne, noz = w->n - 1;
		len += row_dist(w, last, bl) + row_dist(w, bl, noz) -
		       row_dist(w, last, noz);
	}
	double est = round(len / s->spacing) + (w->blocked ? 3.0 : 2.0);
	return est > (double)w->n + 1.0;
}

/* The knots of the fit window a..w1 and their arc lengths S from bead a;
 * two more knots upstream so that the last intervals see real neighbours
 * (none downstream: those are frozen, with stale velocities). */
static int load_knots(ak_work *w)
{
	const size_t w1 = w->b + 2 < w->ne ? w->b + 2 : w->ne;
	const size_t K = w1 - w->a + 1;
	w->K = K;
	w->ib = w->b - w->a;
	if (ALLOC(w->row, K) || ALLOC(w->S, K) || ALLOC(w->corner, K) ||
	    ALLOC(w->fixed, K) || ALLOC(w->fx, K) || ALLOC(w->ex, K) ||
	    ALLOC(w->erow, K))
		return JS_ERR_NOMEM;
	for (int c = 0; c < w->ncp; c++)
		if (ALLOC(w->kc[c], K) || ALLOC(w->fy[c], K))
			return JS_ERR_NOMEM;
	for (int c = 0; c < 4; c++)
		if (ALLOC(w->ey[c], K))
			return JS_ERR_NOMEM;
	for (size_t i = 0; i < K; i++) {
		w->row[i] = ak_row(w, w->a + i);
		for (int c = 0; c < w->ncp; c++)
			w->kc[c][i] = w->src[c][w->row[i]];
		double l2 = 0.0;
		if (i > 0)
			for (int c = 0; c < w->npos; c++) {
				double d = w->kc[c][i] - w->kc[c][i - 1];
				l2 += d * d;
			}
		w->S[i] = i > 0 ? w->S[i - 1] + sqrt(l2) : 0.0;
	}
	return JS_OK;
}

/* Kept beads: the ends, the corners (turning angle above the limit) and
 * the anchor beads. */
static void mark_fixed(const ak_self *s, const js_jet *jet, ak_work *w)
{
	const size_t K = w->K, ib = w->ib;
	for (size_t i = 1; i + 1 < K; i++) {
		double d1 = w->S[i] - w->S[i - 1], d2 = w->S[i + 1] - w->S[i];
		if (!(d1 > w->eps && d2 > w->eps))
			continue;
		double dot = 0.0;
		for (int c = 0; c < w->npos; c++)
			dot += (w->kc[c][i] - w->kc[c][i - 1]) *
			       (w->kc[c][i + 1] - w->kc[c][i]);
		w->corner[i] = dot / (d1 * d2) < s->corner_cos;
	}
	w->fixed[0] = w->fixed[ib] = 1;
	const double *tag =
	    s->anchor > 0.0 ? js_bead_values(jet, s->tag) : NULL;
	for (size_t i = 1; i < ib; i++)
		w->fixed[i] = w->corner[i] || (tag && tag[w->row[i]] != 0.0);
}

/* Refine only: whether the stretch would gain elements. */
static int gains_elements(const ak_self *s, const ak_work *w)
{
	size_t est = 0;
	for (size_t i = 0; i < w->ib;) {
		size_t j = i + 1;
		while (!w->fixed[j])
			j++;
		est += seg_points(w->S[j] - w->S[i], s->spacing);
		i = j;
	}
	return est > w->ib;
}

/* The knots of the piece p0..p1 into fx, fy (m of them): coincident ones
 * merged, since GSL needs x strictly increasing, kept beads preferred. */
static size_t piece_knots(ak_work *w, size_t p0, size_t p1)
{
	size_t m = 0;
	for (size_t i = p0; i <= p1; i++) {
		int fx = i <= w->ib && w->fixed[i];
		if (m > 0 && w->S[i] - w->fx[m - 1] <= w->eps) {
			if (!fx)
				continue;
			m--; /* a kept bead replaces the knot before */
		}
		w->fx[m] = w->S[i];
		for (int c = 0; c < w->ncp; c++)
			w->fy[c][m] = w->kc[c][i];
		m++;
	}
	return m;
}

/* One piece of the bead fit (between corners or the window's ends): its
 * segments between kept beads get their new points. */
static int place_piece(const ak_self *s, ak_work *w, size_t p0, size_t p1)
{
	size_t m = piece_knots(w, p0, p1);
	ak_fit fit[6];
	memset(fit, 0, sizeof fit);
	int rc = JS_OK;
	for (int c = 0; c < w->ncp && rc == JS_OK; c++)
		rc = fit_init(&fit[c], w->fx, w->fy[c], m);
	for (size_t i = p0; i < w->ib && i < p1 && rc == JS_OK;) {
		size_t j = i + 1;
		while (!w->fixed[j])
			j++;
		rc = place_segment(w, fit, i, j, s->spacing, w->dim);
		i = j;
	}
	for (int c = 0; c < w->ncp; c++)
		fit_free(&fit[c]);
	return rc == JS_OK || rc == JS_ERR_NOMEM ? rc : AK_ABANDON;
}

/* The new points: bead a, then for each segment between kept beads its
 * interior points and its upstream end; short elements merged. */
static int place_points(const ak_self *s, ak_work *w)
{
	if (pts_push(w, 0.0, 0, NULL) != JS_OK)
		return JS_ERR_NOMEM;
	for (size_t p0 = 0; p0 < w->ib;) {
		size_t p1 = p0 + 1;
		while (p1 < w->K - 1 && !w->corner[p1])
			p1++;
		int rc = place_piece(s, w, p0, p1);
		if (rc != JS_OK)
			return rc;
		p0 = p1;
	}
	for (size_t j = 0; j < w->P; j++)
		for (int c = 0; c < w->ncp; c++)
			if (!isfinite(w->pc[c][j]))
				return AK_ABANDON;
	if (!merge_short(w, s->min_frac * s->spacing, w->dim))
		return AK_ABANDON;
	return JS_OK;
}

/* Element data of the window at the old elements' midpoints: stress,
 * radius, mass and charge per volume (me of them). */
static void element_data(const ak_self *s, const js_jet *jet, ak_work *w)
{
	size_t me = 0;
	for (size_t i = 0; i + 1 < w->K; i++) {
		double l = w->S[i + 1] - w->S[i];
		size_t r = w->row[i];
		double V = jet->vol[r];
		if (!(l > 1e-6 * s->spacing) || !(V > 0.0))
			continue;
		w->ex[me] = 0.5 * (w->S[i] + w->S[i + 1]);
		w->erow[me] = r;
		w->ey[0][me] = w->v.st[r];
		w->ey[1][me] = sqrt(V / (M_PI * l));
		w->ey[2][me] = jet->m[r] / V;
		w->ey[3][me] = jet->q[r] / V;
		me++;
	}
	w->me = me;
}

/* Stress, volume, mass and charge of the E = P - 1 new elements, fitted
 * at their midpoints; the volume from the fitted radius. */
static int new_elements(ak_work *w)
{
	const size_t E = w->P - 1;
	if (ALLOC(w->est, E) || ALLOC(w->evol, E) || ALLOC(w->em, E) ||
	    ALLOC(w->eq, E) || ALLOC(w->elen, E))
		return JS_ERR_NOMEM;
	ak_fit ef[4];
	memset(ef, 0, sizeof ef);
	int rc = JS_OK;
	for (int c = 0; c < 4 && rc == JS_OK; c++)
		rc = w->me ? fit_init(&ef[c], w->ex, w->ey[c], w->me) : JS_ERR;
	for (size_t j = 0; j < E && rc == JS_OK; j++) {
		double mid = 0.5 * (w->ps[j] + w->ps[j + 1]);
		double l = pt_dist(w, j, j + 1, w->dim);
		double rad = fabs(fit_eval_ext(&ef[1], mid));
		w->elen[j] = l;
		w->est[j] = fit_eval_ext(&ef[0], mid);
		w->evol[j] = (M_PI * (rad * rad)) * l;
		w->em[j] = fit_eval_ext(&ef[2], mid);
		w->eq[j] = fit_eval_ext(&ef[3], mid);
	}
	for (int c = 0; c < 4; c++)
		fit_free(&ef[c]);
	return rc == JS_OK || rc == JS_ERR_NOMEM ? rc : AK_ABANDON;
}

/* The totals of the replaced elements a..b-1 hold on the new ones:
 * volume, mass, charge and the plugins' extensive components. */
static int conserve_totals(const ak_self *s, const js_jet *jet, ak_work *w)
{
	const size_t E = w->P - 1, ro = ak_row(w, w->a), nr = w->b - w->a;
	double Vold = sum_c(jet->vol + ro, nr), Mold = sum_c(jet->m + ro, nr),
	       Qold = sum_c(jet->q + ro, nr);
	w->vold = Vold;
	conserve(w->evol, w->elen, E, Vold);
	for (size_t j = 0; j < E; j++) {
		w->em[j] *= w->evol[j];
		w->eq[j] *= w->evol[j];
	}
	conserve(w->em, w->evol, E, Mold);
	conserve(w->eq, w->evol, E, Qold);
	int rc = remesh_components(s, jet, w, w->me, E, ro, nr);
	if (rc != JS_OK)
		return rc == JS_ERR_NOMEM ? rc : AK_ABANDON;
	for (size_t j = 0; j < E; j++)
		if (!isfinite(w->est[j]) || !isfinite(w->evol[j]) ||
		    !isfinite(w->em[j]) || !isfinite(w->eq[j]))
			return AK_ABANDON;
	return JS_OK;
}

/* Rows r..r+tail-1 of every column and of m, q, vol into save (ncomp + 3
 * blocks of tail), or back from it with `back`. */
static void tail_copy(js_jet *jet, double *save, size_t tail, size_t r,
		      size_t n, int back)
{
	const size_t nc = (size_t)jet->ncomp;
	double *cols[3] = {jet->m, jet->q, jet->vol};
	for (size_t c = 0; c < nc + 3; c++) {
		double *row =
		    c < nc ? jet->state + c * n + r : cols[c - nc] + r;
		double *keep = save + c * tail;
		if (back)
			memcpy(row, keep, tail * sizeof *save);
		else
			memcpy(keep, row, tail * sizeof *save);
	}
}

/* The new chain: rows 0..a as they were (bead a gets its new element), the
 * new beads, then the old rows b..n-1 shifted. */
static int write_chain(ak_self *s, js_jet *jet, ak_work *w)
{
	const size_t n = w->n, a = w->a, P = w->P, E = P - 1;
	const size_t tail = n - w->b, nn = n - (w->b - a - 1) + (P - 2);
	double *save =
	    malloc(((size_t)jet->ncomp + 3) * (tail ? tail : 1) * sizeof *save);
	unsigned char *sfr = malloc(tail ? tail : 1);
	int rc = save && sfr
		     ? JS_OK
		     : s->host->error(s->ctx, JS_ERR_NOMEM, "out of memory");
	if (rc == JS_OK) {
		tail_copy(jet, save, tail, w->b, n, 0);
		memcpy(sfr, jet->frozen + w->b, tail);
		rc = s->host->jet_resize(s->ctx, jet, nn);
	}
	if (rc == JS_OK) {
		js_state_view v = js_jet_view(jet);
		double *dst[6] = {v.x, v.y, v.z, v.vx, v.vy, v.vz};
		if (w->dim == 1)
			dst[1] = v.vx;
		for (size_t j = 0; j < E; j++) {
			size_t r = a + j;
			if (j > 0) {
				for (int c = 0; c < w->ncp; c++)
					dst[c][r] = w->pc[c][j];
				jet->frozen[r] = 0;
			}
			v.st[r] = w->est[j];
			jet->vol[r] = w->evol[j];
			jet->m[r] = w->em[j];
			jet->q[r] = w->eq[j];
			for (size_t c = 0; c < w->ncomps; c++)
				js_bead_values(jet, w->comps[c].bead)[r] =
				    w->ecomp[c * E + j];
		}
		const size_t r0 = a + E;
		tail_copy(jet, save, tail, r0, nn, 1);
		memcpy(jet->frozen + r0, sfr, tail);
		if (s->lose_volume)
			lose_volume_as_original(jet, a, r0, nn, w->vold);
		if (w->blocked)
			jet->blocked = jet->blocked + nn - n;
	}
	free(save);
	free(sfr);
	return rc;
}

/* One due remesh: *changed = 1 if the jet was remeshed, *decided = 1 if
 * it was or the guard = original decided one (a remesh in the schedule). */
static int ak_remesh(ak_self *s, js_jet *jet, int *changed, int *decided)
{
	ak_work w;
	memset(&w, 0, sizeof w);
	int rc = find_stretch(s, jet, &w);
	if (rc == JS_OK && s->guard_jet && !jet_gains(s, &w))
		rc = AK_SKIP;
	if (rc == JS_OK)
		rc = load_knots(&w);
	w.eps = 1e-10 * s->spacing;
	if (rc == JS_OK) {
		mark_fixed(s, jet, &w);
		rc = gains_elements(s, &w) ? JS_OK
		     : s->guard_jet	   ? AK_NOGAIN
					   : AK_SKIP;
	}
	if (rc == JS_OK)
		rc = place_points(s, &w);
	if (rc == JS_OK) {
		element_data(s, jet, &w);
		rc = new_elements(&w);
	}
	if (rc == JS_OK)
		rc = conserve_totals(s, jet, &w);
	if (rc == JS_OK) {
		rc = write_chain(s, jet, &w); /* reports its own errors */
		work_free(&w);
		*changed = *decided = rc == JS_OK;
		return rc;
	}
	work_free(&w);
	if (rc == AK_NOGAIN) {
		*decided = 1;
		return JS_OK;
	}
	if (rc == AK_ABANDON) {
		if (!s->warned)
			s->host->warn(
			    s->ctx,
			    "remesh at t = %g s skipped: the new mesh "
			    "would have an element shorter than %g "
			    "spacing or a non-finite value; retried "
			    "after 100 steps (warned once)",
			    jet->t * s->t0, s->min_frac);
		s->warned = 1;
		/* the same jet would fail again at the next step: give it
		 * time */
		s->retry = jet->nstep + 100;
	}
	if (rc == JS_ERR_NOMEM)
		return s->host->error(s->ctx, JS_ERR_NOMEM, "out of memory");
	return rc == AK_SKIP || rc == AK_ABANDON ? JS_OK : rc;
}

/* The anchor tags of the beads not yet seen (marker `anchor_new`, which
 * the core gives every new bead): at the first call the initial jet's
 * interior beads, one per `anchor` of arc length from the nozzle; later
 * each inserted bead, oldest first, advances the inserted length by l_step
 * and is tagged when it reaches `anchor` (the first inserted bead starts
 * the count at 0). The relative slack keeps n l_step from missing
 * n l_step through rounding. */
static void tag_anchors(ak_self *s, js_jet *jet)
{
	const size_t n = jet->n;
	if (n == 0)
		return;
	double *tag = js_bead_values(jet, s->tag),
	       *fresh = js_bead_values(jet, s->fresh);
	const double reach = s->anchor * (1.0 - 1e-9);
	if (!s->seen) {
		js_state_view v = js_jet_view(jet);
		double arc = 0.0;
		for (size_t i = n - 1; i-- > 0;) {
			double d2 =
			    (v.x[i] - v.x[i + 1]) * (v.x[i] - v.x[i + 1]);
			if (jet->dim == 3)
				d2 += (v.y[i] - v.y[i + 1]) *
					  (v.y[i] - v.y[i + 1]) +
				      (v.z[i] - v.z[i + 1]) *
					  (v.z[i] - v.z[i + 1]);
			arc += sqrt(d2);
			fresh[i] = 0.0;
			if (i > 0 && arc >= reach) {
				tag[i] = 1.0;
				arc = 0.0;
			}
		}
		fresh[n - 1] = 0.0;
		s->seen = 1;
		return;
	}
	for (size_t i = 0; i + 1 < n; i++) {
		if (fresh[i] == 0.0)
			continue;
		fresh[i] = 0.0;
		if (s->since < 0.0) {
			s->since = 0.0;
			continue;
		}
		s->since += s->lstep;
		if (s->since >= reach) {
			tag[i] = 1.0;
			s->since = 0.0;
		}
	}
	fresh[n - 1] = 0.0;
}

static int ak_before_step(void *self, js_jet *jet, int *changed)
{
	ak_self *s = self;
	double t = jet->t;
	if (s->anchor > 0.0)
		tag_anchors(s, jet);
	/* times are multiples of dt: a relative slack absorbs their rounding */
	if (t < s->next_due - 1e-12 * fmax(fabs(t), fabs(s->next_due)) ||
	    jet->nstep < s->retry)
		return JS_OK;
	int done = 0, decided = 0;
	int rc = ak_remesh(s, jet, &done, &decided);
	if (rc != JS_OK)
		return rc;
	if (!decided) {
		s->late = 1; /* the tests go on at every step */
		return JS_OK;
	}
	if (done)
		*changed = 1;
	/* The next test `every` after this remesh's due time when the first
	 * test at or after it remeshed, else after this time: the original
	 * (fixed steps) tests exactly `every` after a remesh, and counting
	 * from here after an adaptive step that ran past the due time would
	 * put off every later remesh by that step's overshoot, drifting the
	 * remeshes against the print times until one falls on a print time
	 * and stays there (bench/case5/results.txt, 2026-12-21 c5b8). */
	double base = s->late || t >= s->next_due + s->every ? t : s->next_due;
	s->next_due = base + s->every;
	s->late = 0;
	s->host->note_refinement(s->ctx);
	return JS_OK;
}

/* The schedule, so that a restart remeshes when the run that was not
 * stopped does: the earliest time of the next test, the step before which
 * a skipped remesh is not retried, and whether the warning was given (bit
 * 0) and a test since the due time found nothing to do (bit 1). */
static int ak_save(void *self, js_ckpt *ck)
{
	const ak_self *s = self;
	int32_t warned = s->warned | s->late << 1; /* bit 1: late */
	int rc = s->host->ckpt_write(ck, &s->next_due, sizeof s->next_due);
	if (rc == JS_OK)
		rc = s->host->ckpt_write(ck, &s->retry, sizeof s->retry);
	if (rc == JS_OK)
		rc = s->host->ckpt_write(ck, &warned, sizeof warned);
	if (rc == JS_OK && s->anchor > 0.0) {
		/* the tag counter, with anchors only */
		double a[2] = {s->since, (double)s->seen};
		rc = s->host->ckpt_write(ck, a, sizeof a);
	}
	return rc;
}

static int ak_load(void *self, js_ckpt *ck)
{
	ak_self *s = self;
	int32_t warned = 0;
	int rc = s->host->ckpt_read(ck, &s->next_due, sizeof s->next_due);
	if (rc == JS_OK)
		rc = s->host->ckpt_read(ck, &s->retry, sizeof s->retry);
	if (rc == JS_OK)
		rc = s->host->ckpt_read(ck, &warned, sizeof warned);
	s->warned = (warned & 1) != 0;
	s->late = (warned & 2) != 0;
	if (rc == JS_OK && s->anchor > 0.0) {
		double a[2];
		rc = s->host->ckpt_read(ck, a, sizeof a);
		s->since = a[0];
		s->seen = a[1] != 0.0;
	}
	return rc;
}

static const js_remesher_ops ak_ops = {
    .create = ak_create,
    .before_step = ak_before_step,
    .destroy = ak_destroy,
    .save = ak_save,
    .load = ak_load,
};

static const js_plugin ak_plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_REMESHER,
    .name = "akima",
    .version = "1.1",
    .summary = "dynamic refinement: resample the stretched jet uniformly "
	       "with Akima splines in arc length, conserving mass, charge "
	       "and volume",
    .params = ak_params,
    .nparams = JS_NPARAMS(ak_params),
    .ops = &ak_ops,
    .beads = ak_beads,
    .nbeads = sizeof ak_beads / sizeof ak_beads[0],
};

JS_PLUGIN_MODULE(&ak_plugin)
