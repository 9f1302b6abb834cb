/* tests/test_coulomb_mts.c - the multiple-time-step Coulomb plugin
 * coulomb_mts against the plain sum of tests/coulomb_oracle.h, through the
 * mock host (no core): the test drives js_eval.t, .nstep and .chain the way
 * an RK4 run does (stages t, t + h/2, t + h/2, t + h per step).
 *
 * Checks:
 * - primary cutoff larger than the jet (every pair inner), and a max
 *   displacement so small that every evaluation rebuilds: equal to the
 *   direct sum to rounding (1e-13 of the terms' size), 1-D and 3-D, with
 *   window and softening, on moving jets;
 * - a rigidly rotating helix: per bead and evaluation, the model error is
 *   within the interpolation bound of a linear model through t_a and t_b,
 *   |E(t) - p(t)| <= max|E''|/2 |(t - t_a)(t - t_b)| per component, with
 *   |E''| = w^2 |E_perp| <= w^2 |E_out| for the rotating outer field (the
 *   x component is constant); sqrt(2) for the two rotating components;
 * - a rotating and stretching helix (3-D) and a stretching 1-D jet: the RMS
 *   error falls as `every` decreases, faster than linearly (the model is
 *   second-order accurate), and stays below the bound above with the
 *   motion's fastest rate (rotation plus stretching) for w;
 * - rows computed by several instances on pieces (MPI ranks) are bitwise
 *   those computed by one instance, and no row outside [lo, hi) is written;
 * - a change of js_eval.chain (and of n) makes the next evaluation exact;
 * - nms and erms through observe() and interval_end().
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jetspin/plugin.h>

#include "coulomb_oracle.h"

#include "check.h"

static const char *bindir;
static js_units units;
static int downstream; /* make_mts: pair_mass = downstream */

/* coulomb_mts with the cutoffs in internal lengths (maxd < 0: none) */
static int make_mts(ch_force *f, int dim, double pcut, long every, double maxd,
		    long window, int soften)
{
	if (ch_load(f, bindir, "coulomb_mts", units, dim) != 0) {
		CHECK(0, "load coulomb_mts");
		return -1;
	}
	static char s_pc[8][64], s_ev[8][32], s_md[8][64], s_w[8][64];
	static int slot;
	slot = (slot + 1) % 8;
	snprintf(s_pc[slot], 64, "%.17g", pcut * units.L0);
	snprintf(s_ev[slot], 32, "%ld", every);
	ch_set(f, "primary_cutoff", s_pc[slot]);
	ch_set(f, "every", s_ev[slot]);
	if (maxd >= 0.0) {
		snprintf(s_md[slot], 64, "%.17g", maxd * units.L0);
		ch_set(f, "max_displacement", s_md[slot]);
	}
	if (window >= 0) {
		snprintf(s_w[slot], 64, "%.17g",
			 ((double)window - 0.5) * units.lstep);
		ch_set(f, "cutoff", s_w[slot]);
	}
	if (soften)
		ch_set(f, "softening", "radius");
	if (downstream)
		ch_set(f, "pair_mass", "downstream");
	int rc = ch_create(f);
	CHECK(rc == JS_OK, "coulomb_mts create rc %d", rc);
	return rc == JS_OK ? 0 : -1;
}

/* ---- prescribed motions ------------------------------------------------- */

typedef struct motion {
	double dx;   /* spacing along x */
	double R, k; /* helix radius, phase per bead */
	double w;    /* angular velocity about x */
	double s;    /* stretch rate along x */
	double wig;  /* 1-D: amplitude of a per-bead oscillation */
} motion;

static void place(ch_jet *j, const motion *m, double t)
{
	for (size_t i = 0; i < j->n; i++) {
		double x = (double)i * m->dx * (1.0 + m->s * t);
		if (j->dim == 3) {
			double ph = m->k * (double)i + m->w * t;
			j->s.y[i] = m->R * cos(ph);
			j->s.z[i] = m->R * sin(ph);
		} else {
			x += m->wig * sin(m->w * t + 0.7 * (double)i);
		}
		j->s.x[i] = x;
	}
}

static void oracle_rows(const ch_jet *j, double *bx, double *by, double *bz)
{
	coulomb_oracle(&j->in, 0, j->n, bx, by, bz);
}

/* accelerations of rows [0, n) into ax.. */
static void acc_of(const ch_jet *j, double *ax, double *ay, double *az)
{
	size_t n = j->n;
	memcpy(ax, j->d.vx, n * sizeof *ax);
	if (j->dim == 3) {
		memcpy(ay, j->d.vy, n * sizeof *ay);
		memcpy(az, j->d.vz, n * sizeof *az);
	}
}

static const double stage_c[4] = {0.0, 0.5, 0.5, 1.0};

/* Runs nsteps RK4-like steps of h; every evaluation against the oracle:
 * worst max error relative to the terms' size, and the RMS error
 * ||a - a_exact|| / ||a_exact|| over all evaluations. */
static void run_motion(ch_force *f, ch_jet *j, const motion *m, double h,
		       int nsteps, double *worst, double *rms)
{
	size_t n = j->n;
	double *b = calloc(3 * n, sizeof *b), *a = calloc(3 * n, sizeof *a);
	double *sc = calloc(n, sizeof *sc);
	double num = 0.0, den = 0.0, mx = 0.0;
	for (int k = 0; k < nsteps; k++)
		for (int st = 0; st < 4; st++) {
			double t = h * ((double)k + stage_c[st]);
			place(j, m, t);
			j->ev.t = t;
			j->ev.nstep = (unsigned long long)k;
			ch_accel(f, j, 0, n);
			acc_of(j, a, a + n, a + 2 * n);
			oracle_rows(j, b, b + n, b + 2 * n);
			coulomb_oracle_scale(&j->in, 0, n, sc);
			double r1, m1;
			coulomb_error_scaled(j->dim, 0, n, a, a + n, a + 2 * n,
					     b, b + n, b + 2 * n, sc, &r1, &m1);
			mx = m1 > mx ? m1 : mx;
			for (size_t i = 0; i < n; i++)
				for (int c = 0; c < (j->dim == 3 ? 3 : 1);
				     c++) {
					double e = a[c * n + i] - b[c * n + i];
					num += e * e;
					den += b[c * n + i] * b[c * n + i];
				}
		}
	*worst = mx;
	*rms = sqrt(num / den);
	free(a);
	free(b);
	free(sc);
}

static int jet_for(ch_jet *j, int dim, size_t n, long window, int soften)
{
	if (ch_jet_init(j, dim, n) != 0)
		return -1;
	for (size_t i = 0; i < n; i++) {
		j->q[i] = 0.9 + 0.2 * (double)(i % 5) / 4.0;
		j->m[i] = 1.0 + 0.1 * (double)(i % 3);
		j->rad[i] = 0.05 + 0.01 * (double)(i % 7);
	}
	for (size_t i = 4; i < n; i += 11)
		j->qc[i] = 0.0; /* frozen beads exert nothing */
	ch_jet_eval(j, &units, window, soften);
	j->ev.chain = 1;
	return 0;
}

/* ---- equal to the direct sum where the split is trivial ------------------ */

static void test_exact_limits(void)
{
	const motion m3 = {0.5, 1.0, 0.4, 2.0, 1.0, 0.0};
	const motion m1 = {0.5, 0.0, 0.0, 3.0, 1.0, 0.1};
	double worst = 0.0;
	for (int dim = 1; dim <= 3; dim += 2)
		for (int soft = 0; soft < 2; soft++)
			for (int wi = 0; wi < 2; wi++)
				for (int mode = 0; mode < 4; mode++) {
					long w = wi ? 9 : -1;
					ch_jet j;
					if (jet_for(&j, dim, 120, w, soft))
						continue;
					/* modes 2, 3: as 0, 1 with
					 * pair_mass = downstream (unequal
					 * masses) */
					downstream = mode >= 2;
					j.in.downstream_mass = downstream;
					ch_force f;
					/* mode 0: every pair inner; mode 1:
					 * a small inner shell but every
					 * evaluation rebuilds */
					int rc =
					    mode % 2 == 0
						? make_mts(&f, dim, 1e6, 3,
							   -1.0, w, soft)
						: make_mts(&f, dim, 1.2, 50,
							   1e-12, w, soft);
					if (rc) {
						ch_jet_free(&j);
						continue;
					}
					double mx, rms;
					run_motion(&f, &j, dim == 3 ? &m3 : &m1,
						   0.01, 12, &mx, &rms);
					CHECK(mx <= 1e-13,
					      "%dD soft %d window %ld mode %d: "
					      "max error %.3g of the terms",
					      dim, soft, w, mode, mx);
					worst = mx > worst ? mx : worst;
					ch_free(&f);
					ch_jet_free(&j);
				}
	downstream = 0;
	printf("trivial split vs the direct sum: worst %.3g of the terms' "
	       "size\n",
	       worst);
}

/* ---- the interpolation bound on a rigidly rotating helix ----------------- */

static void test_rigid_bound(void)
{
	const size_t n = 160;
	const motion m = {0.4, 1.5, 0.35, 3.0, 0.0, 0.0};
	const double h = 0.01, pc = 2.3;
	static const long everies[] = {3, 6, 20};
	for (size_t ei = 0; ei < 3; ei++) {
		long e = everies[ei];
		ch_jet j;
		if (jet_for(&j, 3, n, -1, 0))
			return;
		ch_force f;
		if (make_mts(&f, 3, pc, e, -1.0, -1, 0)) {
			ch_jet_free(&j);
			return;
		}
		double *a = calloc(3 * n, sizeof *a), *b = calloc(3 * n, 8);
		double *eo = calloc(n, sizeof *eo), *sc = calloc(n, 8);
		/* |E_out| of each bead: distances do not change */
		place(&j, &m, 0.0);
		for (size_t i = 0; i < n; i++) {
			double s[3] = {0, 0, 0};
			for (size_t q = 0; q < n; q++) {
				double d[3] = {j.s.x[i] - j.s.x[q],
					       j.s.y[i] - j.s.y[q],
					       j.s.z[i] - j.s.z[q]};
				double r = sqrt(d[0] * d[0] + d[1] * d[1] +
						d[2] * d[2]);
				if (q == i || r <= pc)
					continue;
				for (int c = 0; c < 3; c++)
					s[c] += j.qc[q] * d[c] / (r * r * r);
			}
			eo[i] = fabs(ch_groups_of(&units).Q * j.q[i] / j.m[i]) *
				sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
		}
		int ok = 1;
		double ratio = 0.0; /* largest error / bound seen */
		for (int k = 0; k < 3 * (int)e + 2; k++)
			for (int st = 0; st < 4; st++) {
				double t = h * ((double)k + stage_c[st]);
				place(&j, &m, t);
				j.ev.t = t;
				j.ev.nstep = (unsigned long long)k;
				ch_accel(&f, &j, 0, n);
				acc_of(&j, a, a + n, a + 2 * n);
				oracle_rows(&j, b, b + n, b + 2 * n);
				coulomb_oracle_scale(&j.in, 0, n, sc);
				double ta = h * (double)(k / e * e);
				double tb = ta + h;
				double psi = fabs((t - ta) * (t - tb));
				for (size_t i = 0; i < n; i++) {
					double e2 = 0.0;
					for (int c = 0; c < 3; c++) {
						double d =
						    a[c * n + i] - b[c * n + i];
						e2 += d * d;
					}
					double bound = M_SQRT2 / 2.0 * m.w *
							   m.w * psi * eo[i] +
						       1e-12 * sc[i];
					double err = sqrt(e2);
					if (err > bound)
						ok = 0;
					double r0 = err / bound;
					ratio = r0 > ratio ? r0 : ratio;
				}
			}
		CHECK(ok,
		      "rigid helix every %ld: an error above the "
		      "interpolation bound (worst ratio %.3g)",
		      e, ratio);
		printf("rigid helix, every %ld: worst error / bound %.3g\n", e,
		       ratio);
		free(a);
		free(b);
		free(eo);
		free(sc);
		ch_free(&f);
		ch_jet_free(&j);
	}
}

/* ---- accuracy against every on moving jets ------------------------------- */

static void test_every(void)
{
	static const long everies[] = {3, 5, 10, 20};
	const motion m3 = {0.4, 1.5, 0.35, 3.0, 2.0, 0.0};
	const motion m1 = {0.5, 0.0, 0.0, 3.0, 2.0, 0.05};
	for (int dim = 1; dim <= 3; dim += 2) {
		double err[4];
		for (int ei = 0; ei < 4; ei++) {
			ch_jet j;
			err[ei] = NAN;
			if (jet_for(&j, dim, 200, -1, 1))
				return;
			ch_force f;
			if (make_mts(&f, dim, 2.3, everies[ei], -1.0, -1, 1)) {
				ch_jet_free(&j);
				return;
			}
			double mx;
			run_motion(&f, &j, dim == 3 ? &m3 : &m1, 0.01, 60, &mx,
				   &err[ei]);
			ch_free(&f);
			ch_jet_free(&j);
		}
		printf("%dD moving jet, rms error vs every 3 5 10 20: %.3g "
		       "%.3g %.3g %.3g\n",
		       dim, err[0], err[1], err[2], err[3]);
		CHECK(err[0] < err[1] && err[1] < err[2] && err[2] < err[3],
		      "%dD: the error does not fall as every decreases", dim);
		/* second order: (t - t_a)(t - t_b) grows ~ every^2, so halving
		 * every cuts the error by ~4; demand more than 2 */
		CHECK(err[3] > 2.0 * err[2] && err[2] > 2.0 * err[1],
		      "%dD: error falls slower than linearly with every", dim);
		/* the rigid-helix bound with the motion's fastest rate
		 * W = w + s (rotation plus stretching) for |E''| <= W^2 |E|:
		 * at most W^2 h^2 e (e - 1) / 2 of the field */
		const motion *mm = dim == 3 ? &m3 : &m1;
		double W = mm->w + mm->s, h = 0.01;
		for (int ei = 0; ei < 4; ei++) {
			double e = (double)everies[ei];
			double bound = 0.5 * W * W * h * h * e * (e - 1.0);
			CHECK(err[ei] < bound,
			      "%dD: rms error %.3g at every %ld above %.3g",
			      dim, err[ei], everies[ei], bound);
		}
	}
}

/* ---- rows in pieces (MPI ranks) are bitwise the rows at once --------------
 */

static void test_rows(void)
{
	const size_t n = 150;
	const motion m = {0.4, 1.5, 0.35, 3.0, 2.0, 0.0};
	static const size_t cuts[][2] = {{40, 100}, {1, 149}, {75, 75}};
	for (size_t ci = 0; ci < 3; ci++) {
		ch_jet j;
		if (jet_for(&j, 3, n, 20, 1))
			return;
		ch_force one, part[3];
		int bad = make_mts(&one, 3, 2.0, 5, 0.3, 20, 1);
		for (int p = 0; p < 3; p++)
			bad |= make_mts(&part[p], 3, 2.0, 5, 0.3, 20, 1);
		if (bad)
			return;
		size_t bnd[4] = {0, cuts[ci][0], cuts[ci][1], n};
		double *a = calloc(3 * n, sizeof *a), *b = calloc(3 * n, 8);
		int same = 1, outside = 0;
		for (int k = 0; k < 25; k++)
			for (int st = 0; st < 4; st++) {
				double t = 0.02 * ((double)k + stage_c[st]);
				place(&j, &m, t);
				j.ev.t = t;
				j.ev.nstep = (unsigned long long)k;
				ch_accel(&one, &j, 0, n);
				acc_of(&j, a, a + n, a + 2 * n);
				for (int p = 0; p < 3; p++) {
					size_t lo = bnd[p], hi = bnd[p + 1];
					ch_accel(&part[p], &j, lo, hi);
					for (size_t i = 0; i < n; i++) {
						double v[3] = {j.d.vx[i],
							       j.d.vy[i],
							       j.d.vz[i]};
						for (int c = 0; c < 3; c++) {
							if (i >= lo && i < hi)
								b[c * n + i] =
								    v[c];
							else if (v[c] != 0.0)
								outside = 1;
						}
					}
				}
				same &= memcmp(a, b, 3 * n * sizeof *a) == 0;
			}
		CHECK(same, "split %zu|%zu: rows in pieces differ", cuts[ci][0],
		      cuts[ci][1]);
		CHECK(!outside, "split %zu|%zu: wrote outside its rows",
		      cuts[ci][0], cuts[ci][1]);
		free(a);
		free(b);
		ch_free(&one);
		for (int p = 0; p < 3; p++)
			ch_free(&part[p]);
		ch_jet_free(&j);
	}
}

/* ---- a chain change rebuilds; the statistics ----------------------------- */

static void test_chain_and_stats(void)
{
	const size_t n = 100;
	const motion m = {0.4, 1.5, 0.35, 3.0, 2.0, 0.0};
	ch_jet j;
	if (jet_for(&j, 3, n, -1, 0))
		return;
	ch_force f;
	if (make_mts(&f, 3, 2.0, 10, -1.0, -1, 0)) {
		ch_jet_free(&j);
		return;
	}
	double *a = calloc(3 * n, sizeof *a), *b = calloc(3 * n, 8);
	double *sc = calloc(n, 8);
	double before = 0.0, after = 0.0, r1;
	for (int k = 0; k < 8; k++)
		for (int st = 0; st < 4; st++) {
			double t = 0.05 * ((double)k + stage_c[st]);
			place(&j, &m, t);
			j.ev.t = t;
			j.ev.nstep = (unsigned long long)k;
			if (k == 6 && st == 2)
				j.ev.chain++; /* e.g. a bead froze */
			ch_accel(&f, &j, 0, n);
			acc_of(&j, a, a + n, a + 2 * n);
			oracle_rows(&j, b, b + n, b + 2 * n);
			coulomb_oracle_scale(&j.in, 0, n, sc);
			double mx;
			coulomb_error_scaled(3, 0, n, a, a + n, a + 2 * n, b,
					     b + n, b + 2 * n, sc, &r1, &mx);
			if (k == 6 && st == 1)
				before = mx;
			if (k == 6 && st == 2)
				after = mx;
		}
	CHECK(before > 1e-10 && after <= 1e-13,
	      "chain change: error %.3g before, %.3g at the change (should be "
	      "exact)",
	      before, after);
	/* 8 steps, builds at steps 0 and 6 (the chain change) */
	double nms = -1.0, erms = -1.0;
	int has = f.ops->observe(f.self, "nms", &nms);
	f.ops->observe(f.self, "erms", &erms);
	CHECK(has && nms == 4.0, "nms %g after 8 steps and 2 builds", nms);
	CHECK(erms == 0.0, "erms %g without obs_wanted", erms);
	f.ops->interval_end(f.self);
	f.ops->observe(f.self, "nms", &nms);
	CHECK(nms == 0.0, "nms %g in an interval without a build", nms);
	CHECK(!f.ops->observe(f.self, "x", &nms), "observe claims key x");
	/* a bead count change rebuilds too */
	ch_jet j2;
	if (jet_for(&j2, 3, n - 1, -1, 0) == 0) {
		j2.ev.chain = j.ev.chain; /* a core would bump it; test n */
		place(&j2, &m, 0.5);
		j2.ev.t = 0.5;
		j2.ev.nstep = 9;
		ch_accel(&f, &j2, 0, n - 1);
		acc_of(&j2, a, a + n, a + 2 * n);
		oracle_rows(&j2, b, b + n, b + 2 * n);
		coulomb_oracle_scale(&j2.in, 0, n - 1, sc);
		double mx;
		coulomb_error_scaled(3, 0, n - 1, a, a + n, a + 2 * n, b, b + n,
				     b + 2 * n, sc, &r1, &mx);
		CHECK(mx <= 1e-13, "bead count change: error %.3g", mx);
		ch_jet_free(&j2);
	}
	free(a);
	free(b);
	free(sc);
	ch_free(&f);
	ch_jet_free(&j);
}

/* ---- bad parameters -------------------------------------------------------
 */

static void test_refused(void)
{
	ch_force f;
	if (ch_load(&f, bindir, "coulomb_mts", units, 3) != 0)
		return;
	/* the core validates ranges; the declaration must say them */
	const js_param_decl *d = f.pl->params;
	int every_ok = 0, pc_ok = 0;
	for (size_t i = 0; i < f.pl->nparams; i++) {
		if (strcmp(d[i].key, "every") == 0)
			every_ok = d[i].type == JS_PT_INT && !d[i].def &&
				   (d[i].flags & JS_PF_MIN) &&
				   (d[i].flags & JS_PF_MIN_OPEN) &&
				   d[i].min == 2.0;
		if (strcmp(d[i].key, "primary_cutoff") == 0)
			pc_ok = !d[i].def && (d[i].flags & JS_PF_MIN) &&
				d[i].min == 0.0;
	}
	CHECK(every_ok, "every must be a mandatory integer > 2");
	CHECK(pc_ok, "primary_cutoff must be mandatory and >= 0");
	ch_free(&f);
}

int main(int argc, char **argv)
{
	bindir = argc > 1 ? argv[1] : getenv("JS_BINARY_DIR");
	if (!bindir)
		bindir = ".";
	units = ch_case3_units();
	test_exact_limits();
	test_rigid_bound();
	test_every();
	test_rows();
	test_chain_and_stats();
	test_refused();
	printf("%d passed, %d failed\n", n_pass, n_fail);
	return n_fail ? 1 : 0;
}
