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
 * keeps W partial sums ("lanes", W the SIMD width of the build): lane l
 * adds, in ascending j, the terms of the beads j = l (mod W) of its window;
 * at the end the lanes are added in lane order. Any computation that feeds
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
 * sqrt and division are the cost; the SIMD lanes use the packed
 * instructions (SSE2 in the x86-64 baseline, AVX, AVX-512 with
 * -march=native) through intrinsics, because the compiler will not
 * vectorise libm's sqrt while -fmath-errno is in force.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <jetspin/jetspin.h>

#include "simd.h"

static inline __attribute__((always_inline)) void vstore(double *p, vd v)
{
	memcpy(p, &v, sizeof v);
}

static inline __attribute__((always_inline)) vd vsplat(double x)
{
	return (vd){0} + x;
}

/* m ? a : b, lane by lane (m all ones or all zeros) */
static inline __attribute__((always_inline)) vd vsel(vl m, vd a, vd b)
{
	return (vd)(((vl)a & m) | ((vl)b & ~m));
}

typedef struct coulomb {
	double Q;
	long window; /* index half-width, or -1 for all pairs */
	int soften;
	int downstream_mass; /* pair_mass = downstream (version 1.21) */
	/* workspace, W-aligned and padded: positions, charges, radii; lane
	 * buffers LX[l * cap + j] of the terms handed to row j */
	size_t cap;
	double *x, *y, *z, *qc, *rad, *mass;
	double *lx, *ly, *lz;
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
     "equal and not after dynamic refinement (reproduces the case-5 log)"},
};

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
	*self = c;
	return JS_OK;
}

static void free_ws(coulomb *c)
{
	double **b[] = {&c->x,	 &c->y,	 &c->z,	 &c->qc,  &c->rad,
			&c->mass, &c->lx, &c->ly, &c->lz};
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
	c->mass = alloc_aligned(cap);
	c->lx = alloc_aligned(W * cap);
	c->ly = alloc_aligned(W * cap);
	c->lz = alloc_aligned(W * cap);
	if (!c->x || !c->y || !c->z || !c->qc || !c->rad || !c->mass ||
	    !c->lx || !c->ly || !c->lz) {
		free_ws(c);
		return -1;
	}
	c->cap = cap;
	return 0;
}

/* What a kernel call does with a pair's term: add it to row i's lanes
 * (ROW), hand it to row j (HAND), or both. */
enum { ROW = 1, HAND = 2 };

/* Row i against the beads j in [ja, jb), all j > i. The lanes of row i
 * come in and go out in ax, ay, az; handed terms go to lane i % W of the
 * buffers. Constant flags specialise the inlined copies. */
static inline __attribute__((always_inline)) void
pass(const coulomb *c, size_t i, size_t ja, size_t jb, int dim3, int soften,
     int dmass, int what, vd *ax, vd *ay, vd *az)
{
	if (ja >= jb)
		return;
	const double *x = c->x, *y = c->y, *z = c->z, *qc = c->qc;
	const double *rad = c->rad;
	double *hx = c->lx + (i % W) * c->cap;
	double *hy = c->ly + (i % W) * c->cap;
	double *hz = c->lz + (i % W) * c->cap;
	/* pair_mass = downstream: row j (> i) will scale its sum by
	 * q_j / m_j, so the term handed to it carries m_j / m_i */
	const vd xi = vsplat(x[i]),
		 qi = vsplat(dmass ? qc[i] / c->mass[i] : qc[i]);
	const vd yi = vsplat(dim3 ? y[i] : 0.0), zi = vsplat(dim3 ? z[i] : 0.0);
	const vd floor2 = vsplat(R2_FLOOR), one = vsplat(1.0);
	const vd nzero = vsplat(-0.0), pzero = vsplat(0.0);
	vd sx = *ax, sy = *ay, sz = *az;

	size_t b0 = ja / W * W;		  /* block of ja */
	size_t jh = (ja + W - 1) / W * W; /* first whole block */
	size_t jt = jb / W * W;		  /* end of the whole blocks */
	vl lane;
	for (int l = 0; l < W; l++)
		lane[l] = l;
	const vl none = (vl){0};

	/* the pair kernel on block j; m selects the lanes that count */
#define PAIR_BLOCK(j, MASKED, m)                                               \
	do {                                                                   \
		vd dx = xi - vload(x + (j));                                   \
		vd d2 = dx * dx;                                               \
		vd dy = pzero, dz = pzero;                                     \
		if (dim3) {                                                    \
			dy = yi - vload(y + (j));                              \
			dz = zi - vload(z + (j));                              \
			d2 = d2 + dy * dy + dz * dz;                           \
		}                                                              \
		d2 = d2 + floor2;                                              \
		vd f;                                                          \
		if (soften) {                                                  \
			/* a of the pair = rad[max(i, j)] = rad[j] */          \
			vd d = vsqrt(d2);                                      \
			vd s = d + vload(rad + (j));                           \
			f = one / (s * s * d);                                 \
		} else {                                                       \
			f = one / (d2 * vsqrt(d2));                            \
		}                                                              \
		if (what & ROW) {                                              \
			vd w = vload(qc + (j)) * f;                            \
			vd tx = w * dx, ty = w * dy, tz = w * dz;              \
			if (MASKED) {                                          \
				tx = vsel(m, tx, nzero);                       \
				ty = vsel(m, ty, nzero);                       \
				tz = vsel(m, tz, nzero);                       \
			}                                                      \
			sx += tx;                                              \
			if (dim3) {                                            \
				sy += ty;                                      \
				sz += tz;                                      \
			}                                                      \
		}                                                              \
		if (what & HAND) {                                             \
			vd v = qi * f;                                         \
			if (dmass)                                             \
				v = v * vload(c->mass + (j));                  \
			vd tx = v * dx, ty = v * dy, tz = v * dz;              \
			if (MASKED) {                                          \
				tx = vsel(m, tx, pzero);                       \
				ty = vsel(m, ty, pzero);                       \
				tz = vsel(m, tz, pzero);                       \
			}                                                      \
			vstore(hx + (j), vload(hx + (j)) - tx);                \
			if (dim3) {                                            \
				vstore(hy + (j), vload(hy + (j)) - ty);        \
				vstore(hz + (j), vload(hz + (j)) - tz);        \
			}                                                      \
		}                                                              \
	} while (0)

	/* the blocks in ascending j: a masked head if ja is not aligned, the
	 * whole blocks, a masked tail if jb is not; a range inside one block
	 * is one masked block */
#define EDGE_BLOCK(j)                                                          \
	do {                                                                   \
		vl jv_ = lane + (int64_t)(j);                                  \
		vl m_ = (jv_ >= (int64_t)ja) & (jv_ < (int64_t)jb);            \
		PAIR_BLOCK(j, 1, m_);                                          \
	} while (0)
	if (jh > jt) {
		EDGE_BLOCK(b0);
	} else {
		if (b0 < ja)
			EDGE_BLOCK(b0);
		for (size_t j = jh; j < jt; j += W)
			PAIR_BLOCK(j, 0, none);
		if (jt < jb)
			EDGE_BLOCK(jt);
	}
#undef EDGE_BLOCK
#undef PAIR_BLOCK
	*ax = sx;
	*ay = sy;
	*az = sz;
}

static inline __attribute__((always_inline)) void
sweep(const coulomb *c, const js_eval *ev, js_state_view *d, size_t lo,
      size_t hi, int dim3, int soften, int dmass)
{
	const size_t n = ev->n;
	const size_t cap = c->cap;
	const size_t w = c->window >= 0 ? (size_t)c->window : n;
	/* the end of the window of row i, exclusive */
#define JEND(i) ((i) + 1 + (w < n - (i) ? w : n - (i)-1))
	size_t hi_up = (hi + W - 1) / W * W;
	vd zero = vsplat(0.0);

	/* phase A: pairs (i, j) with i < lo <= j, handed to rows j */
	for (size_t i = lo > w ? lo - w : 0; i < lo; i++) {
		size_t jb = JEND(i) < hi ? JEND(i) : hi;
		vd ax = zero, ay = zero, az = zero;
		pass(c, i, lo, jb, dim3, soften, dmass, HAND, &ax, &ay, &az);
	}
	/* the rows, in ascending order */
	for (size_t i = lo; i < hi; i++) {
		vd ax, ay, az;
		for (int l = 0; l < W; l++) {
			ax[l] = c->lx[(size_t)l * cap + i];
			ay[l] = dim3 ? c->ly[(size_t)l * cap + i] : 0.0;
			az[l] = dim3 ? c->lz[(size_t)l * cap + i] : 0.0;
		}
		size_t je = JEND(i);
		size_t jm = je < hi_up ? je : hi_up;
		pass(c, i, i + 1, jm, dim3, soften, dmass, ROW | HAND, &ax, &ay, &az);
		pass(c, i, jm, je, dim3, soften, dmass, ROW, &ax, &ay, &az);
		double sx = 0.0, sy = 0.0, sz = 0.0;
		for (int l = 0; l < W; l++) {
			sx += ax[l];
			sy += ay[l];
			sz += az[l];
		}
		double k = c->Q * ev->q[i] / ev->m[i];
		d->vx[i] += k * sx;
		if (dim3) {
			d->vy[i] += k * sy;
			d->vz[i] += k * sz;
		}
	}
#undef JEND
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
	if (c->downstream_mass)
		memcpy(c->mass, ev->m, n * sizeof(double));
	for (size_t j = n; j < np; j++) {
		c->x[j] = c->y[j] = c->z[j] = 1e10;
		c->qc[j] = 0.0;
		c->rad[j] = 0.0;
		c->mass[j] = 1.0;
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
	/* each combination of the flags is its own specialised copy */
#define SWEEP(D3, SOFT, DM) sweep(c, ev, d, lo, hi, D3, SOFT, DM)
#define SWEEP_M(D3, SOFT)                                                      \
	do {                                                                   \
		if (c->downstream_mass)                                        \
			SWEEP(D3, SOFT, 1);                                    \
		else                                                           \
			SWEEP(D3, SOFT, 0);                                    \
	} while (0)
	if (dim3 && c->soften)
		SWEEP_M(1, 1);
	else if (dim3)
		SWEEP_M(1, 0);
	else if (c->soften)
		SWEEP_M(0, 1);
	else
		SWEEP_M(0, 0);
#undef SWEEP_M
#undef SWEEP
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
