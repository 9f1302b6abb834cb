/* coulomb_direct - the Coulomb repulsion of all bead pairs, summed directly:
 * a_i = (Q q_i / m_i) sum_j qc_j (r_i - r_j) / R_ij^3 (manual form), over
 * every bead j, or over the index window |i - j| <= ceil(cutoff/l_step) of
 * the manual's `cutoff` (a length measured at the nozzle, so the window
 * grows in length as the jet stretches).
 *
 * Frozen beads carry qc = 0; the blocked bead's qc is faded by the nozzle.
 * softening = radius is version 1.21's 1/(R + a)^2, with a the radius of
 * the nozzle-side (higher-index) bead of the pair. In 1-D the direction is
 * sign(x_i - x_j), and coincident beads (R = 0) pull on nothing in 1-D and
 * 3-D alike. pair_mass = downstream is version 1.21's division of both
 * forces of a pair (i < j) by m_i, the collector-side bead's mass (spec
 * §5.1, "mass bug"): the same as the manual's own masses while all beads
 * are equal, and the cause of most of the difference between the manual's
 * model and the case-5 log once dynamic refinement makes them unequal.
 *
 * How the sum is organised, and why:
 *
 * The order of every row's sum is fixed whatever rows [lo, hi) this rank
 * owns, so any number of MPI ranks gives bitwise the same result. Row i
 * keeps W = 8 partial sums ("lanes"): lane l adds, in ascending j, the
 * terms of the beads j = l (mod W) of its window; at the end the lanes are
 * added in lane order. Any computation that feeds
 * each lane its terms in that order gives the same bits, and that freedom is
 * used to halve the work: the factor f = 1/R^3 of a pair is symmetric, and
 * the term of j in row i and of i in row j are qc_j f (r_i - r_j) and
 * -(qc_i f (r_i - r_j)) exactly (IEEE subtraction is antisymmetric). So the
 * rows are processed in ascending i; row i sums j > i with SIMD over j from
 * its own lanes, and hands each pair's term to row j (j in its rows), which
 * thereby gets the terms of i < j in ascending i, before its own pass. The
 * pending terms live in lane-major buffers LX[l][j], where a block of W
 * consecutive j is one vector. On a rank whose rows start at lo > 0, the
 * pairs of rows j >= lo with beads i < lo are handed over first, by the same
 * kernel without its row half (phase A); pairs with j >= hi take no
 * hand-over. A term handed to a row this rank does not own is simply never
 * read, which spares masks.
 *
 * Edge blocks (the first block of a row and the window's end) are masked
 * with selects: a masked lane adds -0.0 to a row (the identity of IEEE
 * addition, even for a +0.0 or -0.0 sum) and subtracts +0.0 from a buffer.
 * Coincident beads are kept finite without a branch by adding 1e-100 to R^2
 * (exact no-op for R > 1e-42): their term is f * 0 = 0.
 *
 * sqrt and division are the cost. The kernel (coulomb_direct_kernel.h) is
 * compiled for SSE2 (the x86-64 baseline), AVX2 and AVX-512, and create
 * picks the fastest the CPU supports, so the portable build runs at the
 * machine's speed; JETSPIN_SIMD=sse2|avx2|avx512 forces one (the tests run
 * each). Every variant keeps eight lanes, so they all give the same bits;
 * the run log names the variant. sqrt goes through intrinsics because the
 * compiler will not vectorise libm's sqrt while -fmath-errno is in force.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <jetspin/jetspin.h>

#define JS_SIMD_EIGHT
#include "simd.h"

/* eight lanes in every variant (simd.h): the same order, the same bits */
#define W 8

typedef struct coulomb {
	double Q;
	long window; /* index half-width, or -1 for all pairs */
	int soften;
	int downstream_mass; /* pair_mass = downstream (version 1.21) */
	/* workspace, W-aligned and padded: positions, charges, radii; lane
	 * buffers LX[l * cap + j] of the terms handed to row j */
	size_t cap;
	double *x, *y, *z, *qc, *rad;
	double *lx, *ly, *lz;
	/* the sweep of the instruction set chosen at create */
	void (*sweep)(const struct coulomb *c, const js_eval *ev,
		      js_state_view *d, size_t lo, size_t hi, int dim3,
		      int soften);
} coulomb;

static const js_param_decl params[] = {
    {"cutoff", JS_PT_DOUBLE, "", JS_DIM_LENGTH, JS_PF_MIN | JS_PF_MIN_OPEN, 0,
     0, NULL,
     "length of the proximal jet sections that interact (measured at the "
     "nozzle: a window of ceil(cutoff/l_step) beads each side); default "
     "all beads"},
    {"softening", JS_PT_CHOICE, "none", JS_DIM_NONE, 0, 0, 0, "none|radius",
     "none: 1/R^2 (manual, version 1.20); radius: 1/(R+a)^2 with the "
     "nozzle-side bead's radius (version 1.21)"},
    {"pair_mass", JS_PT_CHOICE, "own", JS_DIM_NONE, 0, 0, 0, "own|downstream",
     "own: each bead's Coulomb force divided by its own mass (the manual); "
     "downstream: version 1.21 divides both forces of a pair by the mass of "
     "its collector-side bead, which is the same while all masses are "
     "equal and not after dynamic refinement (reproduces the case-5 log; "
     "a plain loop, about four times slower than the vector kernel)"},
};

static void free_ws(coulomb *c)
{
	double **b[] = {&c->x,	 &c->y,	 &c->z,	 &c->qc,
			&c->rad, &c->lx, &c->ly, &c->lz};
	for (size_t k = 0; k < sizeof b / sizeof b[0]; k++) {
		free(*b[k]);
		*b[k] = NULL;
	}
	c->cap = 0;
}

static double *alloc_aligned(size_t count)
{
	size_t bytes = count * sizeof(double);
	bytes = (bytes + 63) & ~(size_t)63;
	return aligned_alloc(64, bytes);
}

/* Room for n beads plus a padding block; grows only. */
static int reserve(coulomb *c, size_t n)
{
	size_t need = (n + W - 1) / W * W + W;
	if (need <= c->cap)
		return 0;
	free_ws(c);
	size_t cap = need + need / 2;
	cap = (cap + W - 1) / W * W;
	c->x = alloc_aligned(cap);
	c->y = alloc_aligned(cap);
	c->z = alloc_aligned(cap);
	c->qc = alloc_aligned(cap);
	c->rad = alloc_aligned(cap);
	c->lx = alloc_aligned(W * cap);
	c->ly = alloc_aligned(W * cap);
	c->lz = alloc_aligned(W * cap);
	if (!c->x || !c->y || !c->z || !c->qc || !c->rad || !c->lx || !c->ly ||
	    !c->lz) {
		free_ws(c);
		return -1;
	}
	c->cap = cap;
	return 0;
}

/* What a kernel call does with a pair's term: add it to row i's lanes
 * (ROW), hand it to row j (HAND), or both. */
enum { ROW = 1, HAND = 2 };

/* The kernel once per instruction set. The portable variant is the
 * x86-64 baseline (SSE2), or plain C elsewhere. */
#define KNAME(x) x##_sse2
#define KW	 2
#define KSQRT	 vsqrt_sse2
#include "coulomb_direct_kernel.h"
#undef KNAME
#undef KW
#undef KSQRT

#if JS_SIMD_DISPATCH
#pragma GCC push_options
#pragma GCC target("avx2")
#define KNAME(x) x##_avx2
#define KW	 4
#define KSQRT	 vsqrt_avx2
#include "coulomb_direct_kernel.h"
#undef KNAME
#undef KW
#undef KSQRT
#pragma GCC pop_options

#pragma GCC push_options
#pragma GCC target("avx512f")
#define KNAME(x) x##_avx512
#define KW	 8
#define KSQRT	 vsqrt_avx512
#include "coulomb_direct_kernel.h"
#undef KNAME
#undef KW
#undef KSQRT
#pragma GCC pop_options
#endif

typedef void (*sweep_fn)(const coulomb *c, const js_eval *ev, js_state_view *d,
			 size_t lo, size_t hi, int dim3, int soften);

/* The variants, fastest first: create takes the first the CPU (and the
 * operating system, which must save the wider registers) supports, or
 * the one named by JETSPIN_SIMD. AVX-512 before AVX2: on this project's
 * machines (AMD Zen 5) it is the faster (bench/fixed1000/results.txt). */
static const struct variant {
	const char *name;
	sweep_fn sweep;
} variants[] = {
#if JS_SIMD_DISPATCH
    {"avx512", sweep_rows_avx512},
    {"avx2", sweep_rows_avx2},
#endif
    {"sse2", sweep_rows_sse2},
};

static int supported(const struct variant *v)
{
#if JS_SIMD_DISPATCH
	__builtin_cpu_init();
	if (strcmp(v->name, "avx512") == 0)
		return __builtin_cpu_supports("avx512f");
	if (strcmp(v->name, "avx2") == 0)
		return __builtin_cpu_supports("avx2");
#endif
	return 1;
}

/* The variant to run: JETSPIN_SIMD = avx512, avx2 or sse2 forces one (the
 * tests run each the CPU supports), unset or "auto" takes the fastest. */
static int choose(const js_host *host, js_ctx *ctx, coulomb *c)
{
	const char *want = getenv("JETSPIN_SIMD");
	int any = !want || !want[0] || strcmp(want, "auto") == 0;
	size_t nv = sizeof variants / sizeof variants[0];
	for (size_t k = 0; k < nv; k++) {
		const struct variant *v = &variants[k];
		if (!any && strcmp(want, v->name) != 0)
			continue;
		if (!supported(v)) {
			if (any)
				continue;
			return host->error(ctx, JS_ERR_CONFIG,
					   "JETSPIN_SIMD=%s: this CPU does not "
					   "support %s",
					   want, v->name);
		}
		c->sweep = v->sweep;
		host->info(ctx, "pair kernel: %s, 8 lanes%s", v->name,
			   any ? "" : " (JETSPIN_SIMD)");
		return JS_OK;
	}
	return host->error(ctx, JS_ERR_CONFIG,
			   "JETSPIN_SIMD=%s: expected auto, "
#if JS_SIMD_DISPATCH
			   "avx512, avx2 or "
#endif
			   "sse2",
			   want);
}
static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	coulomb *c = calloc(1, sizeof *c);
	if (!c)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	const js_units *u = host->units(ctx);
	c->Q = u->Q;
	const js_value *cut = host->param(p, "cutoff");
	/* a window wider than any jet can be is no window */
	double w = cut->set ? ceil(cut->d / u->lstep) : -1.0;
	c->window = w >= 0.0 && w < 1e15 ? (long)w : -1;
	c->soften = host->param(p, "softening")->str[0] == 'r';
	c->downstream_mass = host->param(p, "pair_mass")->str[0] == 'd';
	int rc = choose(host, ctx, c);
	if (rc != JS_OK) {
		free(c);
		return rc;
	}
	*self = c;
	return JS_OK;
}

/* pair_mass = downstream: version 1.21's rule, for reproducing its logs
 * only, so a plain loop over whole rows rather than a variant of every
 * vector kernel. The term of j on row i is divided by m_min(i, j); each row
 * is summed in ascending j, so the result does not depend on [lo, hi). */
static void accel_downstream(const coulomb *c, const js_eval *ev,
			     js_state_view *d, size_t lo, size_t hi)
{
	const size_t n = ev->n;
	const int dim3 = ev->dim != 1;
	const double *x = ev->s.x, *y = ev->s.y, *z = ev->s.z, *qc = ev->qc;
	const double *m = ev->m, *rad = ev->g->radius;
	const size_t w = c->window >= 0 ? (size_t)c->window : n;
	for (size_t i = lo; i < hi; i++) {
		size_t ja = i > w ? i - w : 0;
		size_t jb = w < n - i ? i + w + 1 : n;
		double sx = 0.0, sy = 0.0, sz = 0.0;
		for (size_t j = ja; j < jb; j++) {
			if (j == i)
				continue;
			double dx = x[i] - x[j];
			double dy = dim3 ? y[i] - y[j] : 0.0;
			double dz = dim3 ? z[i] - z[j] : 0.0;
			double d2 = dx * dx + dy * dy + dz * dz + R2_FLOOR;
			double f;
			if (c->soften) {
				double r = sqrt(d2);
				double sr = r + rad[j > i ? j : i];
				f = 1.0 / (sr * sr * r);
			} else {
				f = 1.0 / (d2 * sqrt(d2));
			}
			double wq = qc[j] * f / m[j < i ? j : i];
			sx += wq * dx;
			sy += wq * dy;
			sz += wq * dz;
		}
		double k = c->Q * ev->q[i];
		d->vx[i] += k * sx;
		if (dim3) {
			d->vy[i] += k * sy;
			d->vz[i] += k * sz;
		}
	}
}

static int accel(void *self, const js_eval *ev, js_state_view *d, size_t lo,
		 size_t hi)
{
	coulomb *c = self;
	const size_t n = ev->n;
	if (hi > n)
		hi = n;
	if (lo >= hi)
		return JS_OK;
	if (c->downstream_mass) {
		accel_downstream(c, ev, d, lo, hi);
		return JS_OK;
	}
	if (reserve(c, n) != 0)
		return JS_ERR_NOMEM;
	const int dim3 = ev->dim != 1;
	/* aligned copies, padded to whole blocks with far, neutral beads
	 * (finite, so masked lanes stay finite) */
	size_t np = (n + W - 1) / W * W + W;
	memcpy(c->x, ev->s.x, n * sizeof(double));
	memcpy(c->qc, ev->qc, n * sizeof(double));
	if (dim3) {
		memcpy(c->y, ev->s.y, n * sizeof(double));
		memcpy(c->z, ev->s.z, n * sizeof(double));
	}
	if (c->soften)
		memcpy(c->rad, ev->g->radius, n * sizeof(double));
	for (size_t j = n; j < np; j++) {
		c->x[j] = c->y[j] = c->z[j] = 1e10;
		c->qc[j] = 0.0;
		c->rad[j] = 0.0;
	}
	/* the handed-over terms start at +0 in every lane of the rows this
	 * pass touches: rows from the block of lo on */
	size_t r0 = lo / W * W;
	for (int l = 0; l < W; l++) {
		memset(c->lx + (size_t)l * c->cap + r0, 0,
		       (np - r0) * sizeof(double));
		if (dim3) {
			memset(c->ly + (size_t)l * c->cap + r0, 0,
			       (np - r0) * sizeof(double));
			memset(c->lz + (size_t)l * c->cap + r0, 0,
			       (np - r0) * sizeof(double));
		}
	}
	c->sweep(c, ev, d, lo, hi, dim3, c->soften);
	return JS_OK;
}

static void destroy(void *self)
{
	coulomb *c = self;
	if (c)
		free_ws(c);
	free(c);
}

/* designated: the struct grows at its end (plugin.h) */
static const js_force_ops ops = {
    .needs = JS_NEED_RADIUS,
    .create = create,
    .accel = accel,
    .destroy = destroy,
};

static const js_plugin plugin = {
    JS_PLUGIN_HEADER,
    JS_PLUGIN_FORCE,
    "coulomb_direct",
    "1.1",
    "Coulomb repulsion between all bead pairs, direct O(N^2) sum",
    params,
    JS_NPARAMS(params),
    &ops,
};

JS_PLUGIN_MODULE(&plugin)
