/* bench/coulomb/bench_coulomb.c - speed of the Coulomb plugins.
 *
 * usage: bench_coulomb [--quick] [--pairs] [--v121] LABEL=BUILD_DIR [...]
 * (--pairs: table 1 only; --v121: table 1 with case 5's version-1.21
 * profile, softening = radius and pair_mass = downstream, on the same jet
 * with unequal radii and masses, and N = 690, case 5's steady state)
 *
 * Loads coulomb_direct and coulomb_tree from each BUILD_DIR/plugins through
 * the mock host of tests/coulomb_oracle.h (so it links only libdl and libm)
 * and prints:
 *   1. direct: pair interactions per second per core, N = 100 .. 3000
 *      (an interaction is an ordered pair i != j, N (N - 1) per evaluation,
 *      as the plain double loop counts them), and ns per distinct pair
 *      (each computed once, Newton's third law: twice ns/pair);
 *   2. time per force evaluation of direct and tree (tolerance 1e-4,
 *      1e-5 and 1e-6; the plot and table 3 show 1e-4 and 1e-6 only) on a
 *      whipping jet, N = 1e3 .. 1e5, with the tree's measured
 *      RMS relative error against the direct sum;
 *   3. the crossover N above which the tree is faster.
 * Times are thread CPU seconds (a loaded machine does not count), the best
 * of batches of evaluations; the direct sum at N = 1e5 is one evaluation,
 * measured in full (--quick skips N = 1e5). The tree's errors are against
 * coulomb_direct, which tests/test_coulomb.c holds to the plain sum within
 * 1e-13. Data files for gnuplot go to $BENCH_OUT (default .).
 */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <jetspin/plugin.h>

#include "coulomb_oracle.h"

static double cpu_seconds(void)
{
	struct timespec t;
	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
	return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static js_units units;
static int v121; /* --v121: softening = radius, pair_mass = downstream */

typedef struct build {
	const char *label, *dir;
} build;

/* the bench jet: case 3 after the straight section, a spiral cone */
static void whip_jet(ch_jet *j, size_t n)
{
	ch_jet_init(j, 3, n);
	double len = 2.0 * (double)n * units.Lstep;
	ch_jet_whip(j, len, 0.3 * len, 6.0);
	if (v121) /* refined beads: radii and masses vary along the jet */
		for (size_t i = 0; i < n; i++) {
			double u = (double)i / (double)(n > 1 ? n - 1 : 1);
			j->rad[i] = units.a0s * (0.05 + 0.95 * u);
			j->m[i] = 0.05 + 0.95 * u * u;
		}
	ch_jet_eval(j, &units, -1, v121);
}

static int load(ch_force *f, const build *b, const char *name, const char *tol)
{
	if (ch_load(f, b->dir, name, units, 3) != 0)
		return -1;
	if (v121 && !tol) {
		const char *e = getenv("V121_ONLY");
		if (!e || strcmp(e, "mass") != 0)
			ch_set(f, "softening", "radius");
		if (!e || strcmp(e, "soft") != 0)
			ch_set(f, "pair_mass", "downstream");
	}
	if (tol) {
		ch_set(f, "tolerance", tol);
		ch_set(f, "direct_below", "0"); /* the tree itself */
	}
	if (ch_create(f) != JS_OK) {
		ch_free(f);
		return -1;
	}
	return 0;
}

/* Time of one evaluation of rows [lo, hi): the best of batches of
 * evaluations, each batch long enough (>= 20 ms) that the clock's grain
 * and a stray interrupt do not matter, for about `budget` seconds in all
 * (a single evaluation when one takes longer than the budget). */
static double time_eval(ch_force *f, ch_jet *j, size_t lo, size_t hi,
			double budget)
{
	double t0 = cpu_seconds();
	ch_accel(f, j, lo, hi);
	double one = cpu_seconds() - t0;
	if (one >= budget)
		return one;
	long reps = one > 0.0 ? (long)(0.02 / one) + 1 : 1000;
	double best = INFINITY, spent = one;
	for (int b = 0; b < 3 || spent < budget; b++) {
		t0 = cpu_seconds();
		for (long r = 0; r < reps; r++)
			ch_accel(f, j, lo, hi);
		double t = cpu_seconds() - t0;
		spent += t;
		t /= (double)reps;
		best = t < best ? t : best;
		if (b > 100)
			break;
	}
	return best;
}

static void table_pairs(const build *b, int nb, FILE *dat)
{
	static const size_t ns[] = {100, 150, 300, 690, 1000, 3000};
	printf("\n1. coulomb_direct%s: pair interactions per second per core "
	       "(N (N-1) per evaluation)\n\n",
	       v121 ? " (softening = radius, pair_mass = downstream)" : "");
	printf("%8s", "N");
	for (int k = 0; k < nb; k++)
		printf("  %14s %9s %10s", b[k].label, "ns/pair", "ns/distinct");
	printf("\n");
	fprintf(dat, "# N");
	for (int k = 0; k < nb; k++)
		fprintf(dat, " %s_pairs_per_s", b[k].label);
	fprintf(dat, "\n");
	for (size_t s = 0; s < sizeof ns / sizeof *ns; s++) {
		size_t n = ns[s];
		ch_jet j;
		whip_jet(&j, n);
		printf("%8zu", n);
		fprintf(dat, "%zu", n);
		for (int k = 0; k < nb; k++) {
			ch_force f;
			if (load(&f, &b[k], "coulomb_direct", NULL) != 0) {
				printf("  %14s %9s %10s", "-", "-", "-");
				continue;
			}
			double t = time_eval(&f, &j, 0, n, 0.3);
			double pairs = (double)n * (double)(n - 1);
			/* a distinct pair {i, j} is two ordered ones */
			printf("  %14.3e %9.3f %10.3f", pairs / t,
			       1e9 * t / pairs, 2e9 * t / pairs);
			fprintf(dat, " %.6e", pairs / t);
			ch_free(&f);
		}
		printf("\n");
		fprintf(dat, "\n");
		ch_jet_free(&j);
	}
}

typedef struct point {
	double direct, tree4, tree6, err4, err6;
	double tree5, err5; /* issue 8's goal is stated at 1e-5 */
} point;

/* direct and tree at N on build b; errors against the direct sum */
static int measure(const build *b, size_t n, int with_err, double bdirect,
		   double btree, point *p)
{
	ch_jet j;
	whip_jet(&j, n);
	ch_force d, t4, t5, t6;
	if (load(&d, b, "coulomb_direct", NULL) != 0)
		return -1;
	if (load(&t4, b, "coulomb_tree", "1e-4") != 0) {
		ch_free(&d);
		return -1;
	}
	if (load(&t5, b, "coulomb_tree", "1e-5") != 0) {
		ch_free(&d);
		ch_free(&t4);
		return -1;
	}
	if (load(&t6, b, "coulomb_tree", "1e-6") != 0) {
		ch_free(&d);
		ch_free(&t4);
		ch_free(&t5);
		return -1;
	}
	p->direct = time_eval(&d, &j, 0, n, bdirect);
	double *rx = malloc(3 * n * sizeof(double));
	memcpy(rx, j.d.vx, n * sizeof(double));
	memcpy(rx + n, j.d.vy, n * sizeof(double));
	memcpy(rx + 2 * n, j.d.vz, n * sizeof(double));
	double mx;
	p->tree4 = time_eval(&t4, &j, 0, n, btree);
	p->err4 = p->err5 = p->err6 = NAN;
	if (with_err)
		coulomb_error(3, 0, n, j.d.vx, j.d.vy, j.d.vz, rx, rx + n,
			      rx + 2 * n, &p->err4, &mx);
	/* only table 2 shows 1e-5: the crossover scan need not pay for it */
	p->tree5 = NAN;
	if (with_err) {
		p->tree5 = time_eval(&t5, &j, 0, n, btree);
		coulomb_error(3, 0, n, j.d.vx, j.d.vy, j.d.vz, rx, rx + n,
			      rx + 2 * n, &p->err5, &mx);
	}
	p->tree6 = time_eval(&t6, &j, 0, n, btree);
	if (with_err)
		coulomb_error(3, 0, n, j.d.vx, j.d.vy, j.d.vz, rx, rx + n,
			      rx + 2 * n, &p->err6, &mx);
	free(rx);
	ch_free(&d);
	ch_free(&t4);
	ch_free(&t5);
	ch_free(&t6);
	ch_jet_free(&j);
	return 0;
}

static void table_times(const build *b, int nb, int quick, FILE *dat)
{
	static const size_t ns[] = {1000, 3000, 10000, 30000, 100000};
	size_t nn = sizeof ns / sizeof *ns;
	printf("\n2. time per force evaluation (s), whipping jet; tree at "
	       "tolerance 1e-4, 1e-5 and 1e-6,\n   its RMS relative error "
	       "||a_tree - a_direct|| / ||a_direct|| and its speed-up over "
	       "direct\n");
	fprintf(dat, "# N");
	for (int k = 0; k < nb; k++)
		fprintf(dat, " %s_direct %s_tree4 %s_tree6", b[k].label,
			b[k].label, b[k].label);
	fprintf(dat, "\n");
	point *pt = calloc(nn * (size_t)nb, sizeof *pt);
	for (int k = 0; k < nb; k++) {
		printf("\n   %s\n%8s %11s %11s %9s %8s %11s %9s %8s %11s %9s "
		       "%8s\n",
		       b[k].label, "N", "direct", "tree 1e-4", "rms", "x",
		       "tree 1e-5", "rms", "x", "tree 1e-6", "rms", "x");
		for (size_t s = 0; s < nn; s++) {
			size_t n = ns[s];
			point *p = &pt[s * (size_t)nb + (size_t)k];
			if (quick && n > 30000) {
				p->direct = NAN;
				continue;
			}
			/* direct at 1e5 is one evaluation of ~1e10 pairs:
			 * measured once, in full */
			if (measure(&b[k], n, 1, n >= 100000 ? 0.0 : 0.5, 0.5,
				    p) != 0)
				continue;
			printf("%8zu %11.4g %11.4g %9.2e %8.1f %11.4g %9.2e "
			       "%8.1f %11.4g %9.2e %8.1f\n",
			       n, p->direct, p->tree4, p->err4,
			       p->direct / p->tree4, p->tree5, p->err5,
			       p->direct / p->tree5, p->tree6, p->err6,
			       p->direct / p->tree6);
			fflush(stdout);
		}
	}
	for (size_t s = 0; s < nn; s++) {
		fprintf(dat, "%zu", ns[s]);
		for (int k = 0; k < nb; k++) {
			point *p = &pt[s * (size_t)nb + (size_t)k];
			fprintf(dat, " %.6e %.6e %.6e", p->direct, p->tree4,
				p->tree6);
		}
		fprintf(dat, "\n");
	}
	free(pt);
}

/* the smallest N of a grid from which the tree stays faster, interpolated
 * on log N between the grid points around the change */
static void table_crossover(const build *b, int nb, FILE *dat)
{
	static const size_t ns[] = {100, 150,  200,  300,  400,	 600,
				    800, 1000, 1500, 2000, 3000, 5000};
	size_t nn = sizeof ns / sizeof *ns;
	printf("\n3. crossover: tree time / direct time on the whipping jet "
	       "(the tree pays where < 1)\n\n%8s",
	       "N");
	for (int k = 0; k < nb; k++)
		printf("  %9s 1e-4 %9s 1e-6", b[k].label, b[k].label);
	printf("\n");
	double *ratio = calloc(nn * 2 * (size_t)nb, sizeof *ratio);
	for (size_t s = 0; s < nn; s++) {
		printf("%8zu", ns[s]);
		fprintf(dat, "%zu", ns[s]);
		for (int k = 0; k < nb; k++) {
			point p;
			double *r = &ratio[(s * (size_t)nb + (size_t)k) * 2];
			if (measure(&b[k], ns[s], 0, 0.2, 0.2, &p) != 0) {
				r[0] = r[1] = NAN;
				continue;
			}
			r[0] = p.tree4 / p.direct;
			r[1] = p.tree6 / p.direct;
			printf("  %14.3f %14.3f", r[0], r[1]);
			fprintf(dat, " %.4f %.4f", r[0], r[1]);
		}
		printf("\n");
		fprintf(dat, "\n");
	}
	printf("\n");
	for (int k = 0; k < nb; k++)
		for (int t = 0; t < 2; t++) {
			/* last grid point where the tree is slower */
			size_t last = nn;
			for (size_t s = 0; s < nn; s++)
				if (!(ratio[(s * (size_t)nb + (size_t)k) * 2 +
					    t] < 1.0))
					last = s;
			printf("   crossover %s, tolerance %s: ", b[k].label,
			       t ? "1e-6" : "1e-4");
			if (last == nn)
				printf("N < %zu (tree faster everywhere)\n",
				       ns[0]);
			else if (last == nn - 1)
				printf("N > %zu\n", ns[nn - 1]);
			else {
				double r0 =
				    ratio[(last * (size_t)nb + (size_t)k) * 2 +
					  t];
				double r1 = ratio[((last + 1) * (size_t)nb +
						   (size_t)k) *
						      2 +
						  t];
				double l0 = log((double)ns[last]);
				double l1 = log((double)ns[last + 1]);
				double u = (log(r0)) / (log(r0) - log(r1));
				printf("N ~ %.0f\n", exp(l0 + u * (l1 - l0)));
			}
		}
	free(ratio);
}

int main(int argc, char **argv)
{
	build b[4];
	int nb = 0, quick = 0, pairs_only = 0;
	for (int a = 1; a < argc; a++) {
		if (strcmp(argv[a], "--quick") == 0) {
			quick = 1;
			continue;
		}
		if (strcmp(argv[a], "--pairs") == 0) {
			pairs_only = 1;
			continue;
		}
		if (strcmp(argv[a], "--v121") == 0) {
			pairs_only = v121 = 1;
			continue;
		}
		char *eq = strchr(argv[a], '=');
		if (!eq || nb == 4) {
			fprintf(
			    stderr,
			    "usage: bench_coulomb [--quick] [--pairs] [--v121] "
			    "LABEL=BUILD_DIR ...\n");
			return 2;
		}
		*eq = '\0';
		b[nb].label = argv[a];
		b[nb].dir = eq + 1;
		nb++;
	}
	if (!nb) {
		fprintf(stderr,
			"usage: bench_coulomb [--quick] [--pairs] [--v121] "
			"LABEL=BUILD_DIR ...\n");
		return 2;
	}
	units = ch_case3_units();
	const char *out = getenv("BENCH_OUT") ? getenv("BENCH_OUT") : ".";
	char path[4096];
	snprintf(path, sizeof path, "%s/pairs.dat", out);
	FILE *f1 = fopen(path, "w");
	snprintf(path, sizeof path, "%s/times.dat", out);
	FILE *f2 = fopen(path, "w");
	snprintf(path, sizeof path, "%s/crossover.dat", out);
	FILE *f3 = fopen(path, "w");
	if (!f1 || !f2 || !f3) {
		fprintf(stderr, "cannot write in %s\n", out);
		return 1;
	}
	table_pairs(b, nb, f1);
	if (!pairs_only) {
		table_times(b, nb, quick, f2);
		table_crossover(b, nb, f3);
	}
	fclose(f1);
	fclose(f2);
	fclose(f3);
	return 0;
}
