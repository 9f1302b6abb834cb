/* coulomb_mts - the Coulomb repulsion of coulomb_direct (manual form, the
 * index window `cutoff`, softening none|radius) with version 1.21's
 * multiple-time-step split (spec section 6.6, "multiple step yes"):
 *
 * - inner pairs: those within `primary_cutoff` (3-D |r_i - r_j|, 1-D
 *   |x_i - x_j|) when the neighbour list was last built; summed exactly at
 *   every evaluation, from a CSR list grown as needed (the original's 50
 *   neighbours per bead, and its abort when exceeded, are gone);
 * - outer pairs: all other pairs of the window. Their field on bead i is
 *   modelled linear in time, E_out(t) = E_mid + D (t - t_mid), from two
 *   exact evaluations: at the build (t_a) and at the first stage of the
 *   next step (t_b).
 *
 * The list is rebuilt (an exact evaluation) every `every` steps counted from
 * the last build (every > 2, as in the original: the build step and the
 * next step's first stage are exact, later evaluations use the model);
 * whenever the chain changed outside the integrator (js_eval.chain: an
 * insertion, release, freezing, removal or remesh, which may renumber beads
 * or change charges and roles; the bead count or this rank's rows changing
 * triggers it too); and, with `max_displacement`, when at least two beads
 * moved more than max_displacement/2 since the build (tested at every
 * evaluation, on all beads, so every rank decides alike).
 *
 * Deliberate differences from version 1.21, each a bug there:
 * 1. The exact outer field at t_b is summed over the pairs not in the list.
 *    In 1-D the original's "exact total" applied the primary-cutoff skip,
 *    so its F_b was 0 and D = -F_a/h extrapolated the outer field to zero
 *    and beyond.
 * 2. No stale forces: the original's error estimate replaced the first
 *    stage of the step before a rebuild and, when it could not run (erms not
 *    asked for, or the chain had changed), returned without computing
 *    anything, so the accelerations of the previous stage were reused. Here
 *    every evaluation computes its force, and the erms sample is a side
 *    measurement that does not change the trajectory.
 * 3. No index mapping off by one: the original indexed its lists by the
 *    rank's local bead counter and deferred the rebuild after an insertion,
 *    so the lists pointed at the wrong beads at the nozzle end until then.
 *    Here any change of the chain rebuilds at the next evaluation.
 * 4. The model is evaluated at the stage time, not at the step start: with
 *    a constant outer force per step a Runge-Kutta scheme integrates the
 *    outer part with first-order error whatever its order, while a smooth
 *    function of the stage time keeps the scheme's stage consistency (the
 *    original's step-start time also made D useless within the step).
 * 5. The schedule counts from the last build, not nstep mod every, so a
 *    forced rebuild does not leave a short cycle behind it.
 *
 * Checkpoints (save/load) keep the build (positions, schedule, the model
 * of every row, gathered from the ranks) and the interval statistics; the
 * lists are rebuilt from the build's positions, so a restarted run is
 * bitwise the run that was not stopped, on any number of ranks.
 *
 * MPI contract (as coulomb_direct): rows [lo, hi) only, each row summed in
 * one fixed order (ascending j, inner and outer apart) from replicated data,
 * so a row's bits do not depend on lo and hi and a run is the same on any
 * number of ranks. The model of row i is kept by the rank owning it.
 *
 * Observables: nms = steps per rebuild over the print interval (0 when no
 * rebuild happened in it: steps per rebuild is at least 1 whenever it is
 * defined, so 0 reads as "none", and no NaN reaches a column); erms (dyne)
 * = mean over samples and free beads of |q_i (E_model - E_exact_outer)|
 * q0^2/L0^2, one sample at the first stage of the last model step before
 * each scheduled rebuild (where the linear model is oldest), computed only
 * when an output prints erms; 0 when no sample fell in the interval.
 *
 * The sums are scalar code in a form the compiler vectorises (the pair
 * terms into a row buffer, then the sums in ascending j), so this file does
 * not depend on coulomb_direct's SIMD header.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <jetspin/jetspin.h>

#include "coulomb_options.h"

/* R^2 floor: keeps coincident beads finite without a branch (their term is
 * f * 0 = 0); exact no-op for R > 1e-42, as in coulomb_direct. */
#define R2_FLOOR 1e-100

enum { PH_NONE = 0, PH_PENDING, PH_READY };

typedef struct mts {
	const js_host *host;
	js_ctx *ctx;
	double Q, q0, L0;
	long window; /* index half-width, or -1 for all pairs */
	int soften;
	coulomb_options opt;
	/* this evaluation's softening radii: the geometry's or radbuf */
	const double *rad;
	double *radbuf;
	int dmass;    /* pair_mass = downstream */
	double *qm;   /* qc / m of every bead, with dmass */
	double rcut2; /* primary cutoff squared (internal length) */
	long every;
	double disp2;  /* (max_displacement / 2)^2, or -1: no test */
	int want_erms; /* -1: not asked yet */

	/* the build */
	int phase;
	size_t n, lo, hi;
	unsigned long long chain, step;
	double ta, tmid;
	double *bx, *by, *bz; /* positions at the build, n */
	size_t bcap;
	size_t *ptr, *nb; /* CSR of rows [lo, hi): nb[ptr[i-lo] ..) */
	size_t rcap, nbcap;
	double *e[3][3]; /* per row: [F_a | E_mid, D | scratch][x, y, z] */

	/* one row's pair terms and squared distances, n */
	double *wx, *wy, *wz, *w2, *err;
	size_t wcap;

	/* statistics of the print interval */
	int seen;
	unsigned long long last_step, steps, rebuilds, sample_step;
	double err_sum;
	unsigned long long err_n;

	/* restored from a checkpoint (load): the model of every row, taken
	 * into this rank's rows, and the lists rebuilt from the build's
	 * positions, at the first evaluation */
	int restored;
	double *fe[2][3]; /* e[0], e[1] of all c->n rows */
} mts;

static const js_param_decl params[] = {
    {"primary_cutoff", JS_PT_DOUBLE, NULL, JS_DIM_LENGTH, JS_PF_MIN, 0, 0, NULL,
     "radius of the inner shell: pairs closer than this at the last "
     "neighbour-list build are summed exactly at every evaluation, the "
     "others follow a linear-in-time model (version 1.21's 'primary "
     "cutoff')"},
    {"every", JS_PT_INT, NULL, JS_DIM_NONE, JS_PF_MIN | JS_PF_MIN_OPEN, 2, 0,
     NULL,
     "steps between neighbour-list builds, > 2: the build step and the next "
     "step's first stage are exact ('multiple step every')"},
    {"max_displacement", JS_PT_DOUBLE, "", JS_DIM_LENGTH,
     JS_PF_MIN | JS_PF_MIN_OPEN, 0, 0, NULL,
     "rebuild also when at least two beads moved more than half this "
     "distance since the build ('maximum displacement'); default no test"},
    COULOMB_OPTION_PARAMS(" (as coulomb_direct)"),
};

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	mts *c = calloc(1, sizeof *c);
	if (!c)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	c->host = host;
	c->ctx = ctx;
	const js_units *u = host->units(ctx);
	c->Q = host->groups(ctx)->Q;
	c->q0 = u->q0;
	c->L0 = u->L0;
	coulomb_options o = coulomb_options_read(host, p, u);
	c->window = o.window;
	c->soften = o.soften;
	c->opt = o;
	c->dmass = o.downstream_mass;
	double pc = host->param(p, "primary_cutoff")->s;
	c->rcut2 = pc * pc;
	c->every = host->param(p, "every")->i;
	const js_value *md = host->param(p, "max_displacement");
	c->disp2 = md->set ? 0.25 * md->s * md->s : -1.0;
	c->want_erms = -1;
	*self = c;
	return JS_OK;
}

static void destroy(void *self)
{
	mts *c = self;
	if (!c)
		return;
	free(c->bx);
	free(c->by);
	free(c->bz);
	free(c->ptr);
	free(c->nb);
	for (int a = 0; a < 3; a++)
		for (int k = 0; k < 3; k++)
			free(c->e[a][k]);
	free(c->wx);
	free(c->wy);
	free(c->wz);
	free(c->w2);
	free(c->err);
	free(c->qm);
	free(c->radbuf);
	for (int a = 0; a < 2; a++)
		for (int k = 0; k < 3; k++)
			free(c->fe[a][k]);
	free(c);
}

static int grow(double **p, size_t n)
{
	double *q = realloc(*p, (n ? n : 1) * sizeof *q);
	if (!q)
		return -1;
	*p = q;
	return 0;
}

/* Room for n beads and r rows; grows only. */
static int reserve(mts *c, size_t n, size_t r)
{
	if (n > c->bcap) {
		size_t cap = n + n / 2;
		if (grow(&c->bx, cap) || grow(&c->by, cap) ||
		    grow(&c->bz, cap) || grow(&c->wx, cap) ||
		    grow(&c->wy, cap) || grow(&c->wz, cap) ||
		    grow(&c->w2, cap) || grow(&c->err, cap) ||
		    grow(&c->qm, cap) || grow(&c->radbuf, cap))
			return -1;
		c->bcap = c->wcap = cap;
	}
	if (r + 1 > c->rcap) {
		size_t cap = r + 1 + r / 2;
		size_t *q = realloc(c->ptr, cap * sizeof *q);
		if (!q)
			return -1;
		c->ptr = q;
		for (int a = 0; a < 3; a++)
			for (int k = 0; k < 3; k++)
				if (grow(&c->e[a][k], cap))
					return -1;
		c->rcap = cap;
	}
	return 0;
}

/* the window of row i: [*ja, *jb) */
static void window_of(const mts *c, size_t n, size_t i, size_t *ja, size_t *jb)
{
	size_t w = c->window >= 0 ? (size_t)c->window : n;
	*ja = i > w ? i - w : 0;
	*jb = w < n - i ? i + w + 1 : n;
}

/* The field terms qc_j (r_i - r_j) / (R (R + a)^2) of every j of [ja, jb)
 * on bead i into c->w*, and R^2 (floored) into c->w2. Element by element,
 * so the compiler may vectorise it without changing a bit (IEEE sqrt and
 * division are correctly rounded); the term of j = i is 0. */
static void row_terms(mts *c, const js_eval *ev, size_t i, size_t ja, size_t jb)
{
	const double *x = ev->s.x, *qc = ev->qc;
	const int dim3 = ev->dim != 1;
	const double *y = dim3 ? ev->s.y : x, *z = dim3 ? ev->s.z : x;
	const double *rad = c->rad;
	const double xi = x[i], yi = dim3 ? y[i] : 0.0, zi = dim3 ? z[i] : 0.0;
	const double g3 = dim3 ? 1.0 : 0.0;
	/* pair_mass = downstream: the term of j < i is divided by m_j, not
	 * by the m_i the row is scaled with (exactly qc_j without it) */
	const double *qs = c->dmass ? c->qm : qc;
	const double sm = c->dmass ? ev->m[i] : 1.0;
	double *restrict wx = c->wx, *restrict wy = c->wy;
	double *restrict wz = c->wz, *restrict w2 = c->w2;
	if (c->soften) {
		const double ai = rad[i];
		for (size_t j = ja; j < jb; j++) {
			double dx = xi - x[j];
			double dy = g3 * (yi - y[j]), dz = g3 * (zi - z[j]);
			double r2 = dx * dx + dy * dy + dz * dz + R2_FLOOR;
			double r = sqrt(r2);
			/* the pair's a: the nozzle-side (higher-index) bead */
			double s = r + (j > i ? rad[j] : ai);
			double q = j < i ? qs[j] * sm : qc[j];
			double f = q / (s * s * r);
			wx[j] = f * dx;
			wy[j] = f * dy;
			wz[j] = f * dz;
			w2[j] = r2;
		}
	} else {
		for (size_t j = ja; j < jb; j++) {
			double dx = xi - x[j];
			double dy = g3 * (yi - y[j]), dz = g3 * (zi - z[j]);
			double r2 = dx * dx + dy * dy + dz * dz + R2_FLOOR;
			double q = j < i ? qs[j] * sm : qc[j];
			double f = q / (r2 * sqrt(r2));
			wx[j] = f * dx;
			wy[j] = f * dy;
			wz[j] = f * dz;
			w2[j] = r2;
		}
	}
}

/* Sums the terms of row i in ascending j: those of the listed j
 * (nb[ka..kb), ascending) into in, the others into out. */
static void row_split(const mts *c, size_t i, size_t ja, size_t jb,
		      const size_t *nb, size_t ka, size_t kb, double in[3],
		      double out[3])
{
	double ix = 0.0, iy = 0.0, iz = 0.0;
	double ox = 0.0, oy = 0.0, oz = 0.0;
	size_t k = ka;
	for (size_t j = ja; j < jb; j++) {
		if (j == i)
			continue;
		if (k < kb && nb[k] == j) {
			ix += c->wx[j];
			iy += c->wy[j];
			iz += c->wz[j];
			k++;
		} else {
			ox += c->wx[j];
			oy += c->wy[j];
			oz += c->wz[j];
		}
	}
	in[0] = ix, in[1] = iy, in[2] = iz;
	out[0] = ox, out[1] = oy, out[2] = oz;
}

/* The inner field of row i through its list, at the current positions, in
 * ascending j (the same terms and order as row_split's inner sum). */
static void row_inner(const mts *c, const js_eval *ev, size_t i, double in[3])
{
	const double *x = ev->s.x, *qc = ev->qc;
	const int dim3 = ev->dim != 1;
	const double *rad = c->rad;
	const double *qs = c->dmass ? c->qm : qc;
	const double sm = c->dmass ? ev->m[i] : 1.0;
	double ix = 0.0, iy = 0.0, iz = 0.0;
	for (size_t k = c->ptr[i - c->lo]; k < c->ptr[i - c->lo + 1]; k++) {
		size_t j = c->nb[k];
		double q = j < i ? qs[j] * sm : qc[j];
		double dx = x[i] - x[j];
		double dy = dim3 ? ev->s.y[i] - ev->s.y[j] : 0.0;
		double dz = dim3 ? ev->s.z[i] - ev->s.z[j] : 0.0;
		double r2 = dx * dx + dy * dy + dz * dz + R2_FLOOR;
		double f;
		if (c->soften) {
			double r = sqrt(r2);
			double s = r + (j > i ? rad[j] : rad[i]);
			f = q / (s * s * r);
		} else {
			f = q / (r2 * sqrt(r2));
		}
		ix += f * dx;
		iy += f * dy;
		iz += f * dz;
	}
	in[0] = ix, in[1] = iy, in[2] = iz;
}

/* Builds the list of rows [lo, hi) from the current positions and adds
 * the exact accelerations; the exact outer field goes to F_a. */
static int build(mts *c, const js_eval *ev, js_state_view *d, size_t lo,
		 size_t hi)
{
	const size_t n = ev->n;
	const int dim3 = ev->dim != 1;
	size_t nnb = 0;
	c->ptr[0] = 0;
	for (size_t i = lo; i < hi; i++) {
		size_t ja, jb;
		window_of(c, n, i, &ja, &jb);
		row_terms(c, ev, i, ja, jb);
		/* the list of row i: at most jb - ja - 1 new entries */
		if (nnb + (jb - ja) > c->nbcap) {
			size_t cap = 2 * (nnb + (jb - ja)) + 16;
			size_t *q = realloc(c->nb, cap * sizeof *q);
			if (!q)
				return c->host->error(c->ctx, JS_ERR_NOMEM,
						      "out of memory");
			c->nb = q;
			c->nbcap = cap;
		}
		size_t ka = nnb;
		for (size_t j = ja; j < jb; j++)
			if (j != i && c->w2[j] - R2_FLOOR <= c->rcut2)
				c->nb[nnb++] = j;
		c->ptr[i - lo + 1] = nnb;
		double in[3], out[3];
		row_split(c, i, ja, jb, c->nb, ka, nnb, in, out);
		for (int k = 0; k < 3; k++)
			c->e[0][k][i - lo] = out[k];
		double kq = c->Q * ev->q[i] / ev->m[i];
		d->vx[i] += kq * (in[0] + out[0]);
		if (dim3) {
			d->vy[i] += kq * (in[1] + out[1]);
			d->vz[i] += kq * (in[2] + out[2]);
		}
	}
	memcpy(c->bx, ev->s.x, n * sizeof(double));
	if (dim3) {
		memcpy(c->by, ev->s.y, n * sizeof(double));
		memcpy(c->bz, ev->s.z, n * sizeof(double));
	}
	return JS_OK;
}

/* Exact accelerations through the list; the outer field of each row goes
 * to e[2] (scratch). add = 0 only measures. */
static void exact(mts *c, const js_eval *ev, js_state_view *d, size_t lo,
		  size_t hi, int add)
{
	const int dim3 = ev->dim != 1;
	for (size_t i = lo; i < hi; i++) {
		size_t ja, jb;
		window_of(c, ev->n, i, &ja, &jb);
		row_terms(c, ev, i, ja, jb);
		double in[3], out[3];
		row_split(c, i, ja, jb, c->nb, c->ptr[i - lo],
			  c->ptr[i - lo + 1], in, out);
		for (int k = 0; k < 3; k++)
			c->e[2][k][i - lo] = out[k];
		if (!add)
			continue;
		double kq = c->Q * ev->q[i] / ev->m[i];
		d->vx[i] += kq * (in[0] + out[0]);
		if (dim3) {
			d->vy[i] += kq * (in[1] + out[1]);
			d->vz[i] += kq * (in[2] + out[2]);
		}
	}
}

/* At least two beads moved more than max_displacement/2 since the build
 * (all beads: the decision must be the same on every rank). */
static int displaced(const mts *c, const js_eval *ev)
{
	if (c->disp2 < 0.0)
		return 0;
	const int dim3 = ev->dim != 1;
	int moved = 0;
	for (size_t i = 0; i < ev->n; i++) {
		double dx = ev->s.x[i] - c->bx[i], s = dx * dx;
		if (dim3) {
			double dy = ev->s.y[i] - c->by[i];
			double dz = ev->s.z[i] - c->bz[i];
			s += dy * dy + dz * dz;
		}
		if (s > c->disp2 && ++moved >= 2)
			return 1;
	}
	return 0;
}

/* erms sample: the model against the exact outer field of every free bead,
 * rows gathered so that every rank holds the same sum. */
static int sample_error(mts *c, const js_eval *ev, size_t lo, size_t hi)
{
	const double tm = ev->t - c->tmid;
	exact(c, ev, NULL, lo, hi, 0);
	const double f0 = c->q0 * c->q0 / (c->L0 * c->L0);
	for (size_t i = lo; i < hi; i++) {
		double s = 0.0;
		for (int k = 0; k < (ev->dim != 1 ? 3 : 1); k++) {
			double m = c->e[0][k][i - lo] + c->e[1][k][i - lo] * tm;
			double e = m - c->e[2][k][i - lo];
			s += e * e;
		}
		c->err[i] = fabs(ev->q[i]) * sqrt(s) * f0;
	}
	if (c->host->gather_rows) {
		int rc = c->host->gather_rows(c->ctx, c->err, ev->n);
		if (rc != JS_OK)
			return rc;
	}
	/* ascending i over all beads: the same bits on every rank */
	for (size_t i = 0; i < ev->n; i++)
		if (ev->free[i] != 0.0) {
			c->err_sum += c->err[i];
			c->err_n++;
		}
	return JS_OK;
}

static void drop_restored(mts *c)
{
	for (int a = 0; a < 2; a++)
		for (int k = 0; k < 3; k++) {
			free(c->fe[a][k]);
			c->fe[a][k] = NULL;
		}
	c->restored = 0;
}

/* After a restart: the lists of rows [lo, hi) from the build's positions
 * (row_terms on them gives the squared distances of the build bit for bit)
 * and the model of these rows from the checkpoint's full arrays. */
static int relist(mts *c, const js_eval *ev, size_t lo, size_t hi)
{
	if (c->phase == PH_NONE || ev->n != c->n) {
		drop_restored(c); /* a rebuild comes first anyway */
		return 0;
	}
	js_eval eb = *ev;
	eb.s.x = c->bx;
	eb.s.y = c->by;
	eb.s.z = c->bz;
	size_t nnb = 0;
	c->ptr[0] = 0;
	for (size_t i = lo; i < hi; i++) {
		size_t ja, jb;
		window_of(c, c->n, i, &ja, &jb);
		row_terms(c, &eb, i, ja, jb);
		if (nnb + (jb - ja) > c->nbcap) {
			size_t cap = 2 * (nnb + (jb - ja)) + 16;
			size_t *q = realloc(c->nb, cap * sizeof *q);
			if (!q)
				return -1;
			c->nb = q;
			c->nbcap = cap;
		}
		for (size_t j = ja; j < jb; j++)
			if (j != i && c->w2[j] - R2_FLOOR <= c->rcut2)
				c->nb[nnb++] = j;
		c->ptr[i - lo + 1] = nnb;
		for (int a = 0; a < 2; a++)
			for (int k = 0; k < 3; k++)
				c->e[a][k][i - lo] = c->fe[a][k][i];
	}
	c->lo = lo;
	c->hi = hi;
	drop_restored(c);
	return 0;
}

static int accel(void *self, const js_eval *ev, js_state_view *d, size_t lo,
		 size_t hi)
{
	mts *c = self;
	const size_t n = ev->n;
	/* no early return for an empty row range: every rank must take the
	 * same decisions (and the erms gather) at every evaluation */
	if (hi > n)
		hi = n;
	if (lo > hi)
		lo = hi;
	if (reserve(c, n, hi - lo) != 0)
		return c->host->error(c->ctx, JS_ERR_NOMEM, "out of memory");
	if (c->dmass)
		for (size_t j = 0; j < n; j++)
			c->qm[j] = ev->qc[j] / ev->m[j];
	c->rad = coulomb_soft_radius(&c->opt, ev, c->radbuf);
	if (c->want_erms < 0)
		c->want_erms =
		    c->host->obs_wanted && c->host->obs_wanted(c->ctx, "erms");
	if (!c->seen || ev->nstep != c->last_step) {
		c->steps++;
		c->last_step = ev->nstep;
		c->seen = 1;
	}
	const int dim3 = ev->dim != 1;
	if (c->restored && relist(c, ev, lo, hi) != 0)
		return c->host->error(c->ctx, JS_ERR_NOMEM, "out of memory");
	int rebuild = c->phase == PH_NONE || ev->chain != c->chain ||
		      n != c->n || lo != c->lo || hi != c->hi ||
		      ev->nstep >= c->step + (unsigned long long)c->every ||
		      displaced(c, ev);
	if (rebuild) {
		int rc = build(c, ev, d, lo, hi);
		if (rc != JS_OK) {
			c->phase = PH_NONE;
			return rc;
		}
		c->phase = PH_PENDING;
		c->n = n;
		c->lo = lo;
		c->hi = hi;
		c->chain = ev->chain;
		c->step = ev->nstep;
		c->ta = ev->t;
		c->rebuilds++;
		return JS_OK;
	}
	if (c->phase == PH_PENDING) {
		/* every stage of the build step is exact; the first stage of a
		 * later step gives the second point of the model */
		exact(c, ev, d, lo, hi, 1);
		if (ev->nstep > c->step && ev->t != c->ta) {
			double h = ev->t - c->ta;
			for (int k = 0; k < 3; k++)
				for (size_t r = 0; r < hi - lo; r++) {
					double fa = c->e[0][k][r];
					double fb = c->e[2][k][r];
					c->e[1][k][r] = (fb - fa) / h;
					c->e[0][k][r] = 0.5 * (fa + fb);
				}
			c->tmid = 0.5 * (c->ta + ev->t);
			c->phase = PH_READY;
		}
		return JS_OK;
	}
	/* the model: e[0] = E_mid, e[1] = D */
	const double tm = ev->t - c->tmid;
	for (size_t i = lo; i < hi; i++) {
		double in[3];
		row_inner(c, ev, i, in);
		double kq = c->Q * ev->q[i] / ev->m[i];
		size_t r = i - lo;
		d->vx[i] += kq * (in[0] + (c->e[0][0][r] + c->e[1][0][r] * tm));
		if (dim3) {
			d->vy[i] +=
			    kq * (in[1] + (c->e[0][1][r] + c->e[1][1][r] * tm));
			d->vz[i] +=
			    kq * (in[2] + (c->e[0][2][r] + c->e[1][2][r] * tm));
		}
	}
	if (c->want_erms &&
	    ev->nstep + 1 == c->step + (unsigned long long)c->every &&
	    c->sample_step != ev->nstep + 1) {
		/* once per cycle (sample_step stores step + 1 so that 0 means
		 * none): where the model is oldest */
		c->sample_step = ev->nstep + 1;
		return sample_error(c, ev, lo, hi);
	}
	return JS_OK;
}

static int observe(void *self, const char *key, double *value)
{
	const mts *c = self;
	if (strcmp(key, "nms") == 0) {
		*value =
		    c->rebuilds ? (double)c->steps / (double)c->rebuilds : 0.0;
		return 1;
	}
	if (strcmp(key, "erms") == 0) {
		*value = c->err_n ? c->err_sum / (double)c->err_n : 0.0;
		return 1;
	}
	return 0;
}

static void interval_end(void *self)
{
	mts *c = self;
	c->steps = c->rebuilds = c->err_n = 0;
	c->err_sum = 0.0;
}

/* The scalars of the state, in the record's order. */
typedef struct mts_head {
	int64_t phase, seen, want_erms;
	uint64_t n, chain, step, last_step, steps, rebuilds, sample_step, err_n;
	double ta, tmid, err_sum;
} mts_head;

static void head_io(mts *c, mts_head *h, int save)
{
#define IO(F, T)                                                               \
	do {                                                                   \
		if (save)                                                      \
			h->F = (T)c->F;                                        \
		else                                                           \
			c->F = (__typeof__(c->F))h->F;                         \
	} while (0)
	IO(phase, int64_t);
	IO(seen, int64_t);
	IO(want_erms, int64_t);
	IO(n, uint64_t);
	IO(chain, uint64_t);
	IO(step, uint64_t);
	IO(last_step, uint64_t);
	IO(steps, uint64_t);
	IO(rebuilds, uint64_t);
	IO(sample_step, uint64_t);
	IO(err_n, uint64_t);
	IO(ta, double);
	IO(tmid, double);
	IO(err_sum, double);
#undef IO
}

/* The build's positions (3 x n) and the model of every row (e[0] and
 * e[1], 3 x n each, gathered from the ranks: collective, every rank takes
 * the same branch since the phase is replicated). */
static int save(void *self, js_ckpt *ck)
{
	mts *c = self;
	const js_host *H = c->host;
	mts_head h;
	memset(&h, 0, sizeof h);
	head_io(c, &h, 1);
	int rc = H->ckpt_write(ck, &h, sizeof h);
	if (rc != JS_OK || c->phase == PH_NONE)
		return rc;
	const size_t n = c->n;
	const int dim3 = H->dim(c->ctx) != 1;
	double *full = calloc(n ? n : 1, sizeof *full);
	if (!full)
		return H->error(c->ctx, JS_ERR_NOMEM, "out of memory");
	const double *pos[3] = {c->bx, dim3 ? c->by : NULL,
				dim3 ? c->bz : NULL};
	for (int k = 0; k < 3 && rc == JS_OK; k++) {
		if (pos[k])
			memcpy(full, pos[k], n * sizeof *full);
		else
			memset(full, 0, n * sizeof *full);
		rc = H->ckpt_write(ck, full, n * sizeof *full);
	}
	for (int a = 0; a < 2 && rc == JS_OK; a++)
		for (int k = 0; k < 3 && rc == JS_OK; k++) {
			memset(full, 0, n * sizeof *full);
			if (c->restored) /* no evaluation since the load */
				memcpy(full, c->fe[a][k], n * sizeof *full);
			else if (a == 0 || c->phase == PH_READY)
				memcpy(full + c->lo, c->e[a][k],
				       (c->hi - c->lo) * sizeof *full);
			if (!c->restored && H->gather_rows)
				rc = H->gather_rows(c->ctx, full, n);
			if (rc == JS_OK)
				rc = H->ckpt_write(ck, full, n * sizeof *full);
		}
	free(full);
	return rc;
}

static int load(void *self, js_ckpt *ck)
{
	mts *c = self;
	const js_host *H = c->host;
	mts_head h;
	int rc = H->ckpt_read(ck, &h, sizeof h);
	if (rc != JS_OK)
		return rc;
	if (h.phase < PH_NONE || h.phase > PH_READY || h.n > ((size_t)1 << 30))
		return H->error(c->ctx, JS_ERR_CONFIG,
				"checkpoint: phase %lld of %llu beads is not "
				"a state this force saves",
				(long long)h.phase, (unsigned long long)h.n);
	head_io(c, &h, 0);
	drop_restored(c);
	if (c->phase == PH_NONE)
		return JS_OK;
	const size_t n = c->n;
	if (reserve(c, n, 0) != 0)
		return H->error(c->ctx, JS_ERR_NOMEM, "out of memory");
	double *pos[3] = {c->bx, c->by, c->bz};
	for (int k = 0; k < 3 && rc == JS_OK; k++)
		rc = H->ckpt_read(ck, pos[k], n * sizeof(double));
	for (int a = 0; a < 2 && rc == JS_OK; a++)
		for (int k = 0; k < 3 && rc == JS_OK; k++) {
			c->fe[a][k] = malloc((n ? n : 1) * sizeof(double));
			rc = c->fe[a][k] ? H->ckpt_read(ck, c->fe[a][k],
							n * sizeof(double))
					 : H->error(c->ctx, JS_ERR_NOMEM,
						    "out of memory");
		}
	/* this rank's rows are known at the first evaluation */
	c->lo = c->hi = (size_t)-1;
	c->restored = rc == JS_OK;
	return rc;
}

/* designated: the struct grows at its end (plugin.h) */
static const js_force_ops ops = {
    .needs = JS_NEED_RADIUS,
    .create = create,
    .accel = accel,
    .destroy = destroy,
    .observe = observe,
    .interval_end = interval_end,
    .save = save,
    .load = load,
    /* ABI 2.2: the sum runs over every bead of every jet */
    .scope = JS_SCOPE_ALL_JETS,
};

static const js_plugin plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_FORCE,
    .name = "coulomb_mts",
    .version = "1.0",
    .summary = "Coulomb repulsion with a multiple-time-step split: exact "
	       "inner shell, outer field linear in time between "
	       "neighbour-list builds",
    .params = params,
    .nparams = JS_NPARAMS(params),
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
