/* coulomb_tree - the Coulomb repulsion of coulomb_direct (3-D, all pairs, no
 * softening) by a Barnes-Hut octree with multipole expansions:
 * a_i = (Q q_i / m_i) sum_j qc_j (r_i - r_j) / R_ij^3, approximated.
 *
 * Every rank builds the same tree from all beads at every evaluation and
 * evaluates its rows [lo, hi) only. The tree, the interaction lists and the
 * order of every sum depend on the beads alone, so a row's result does not
 * depend on which rows a rank owns.
 *
 * Tree: an octree over all beads, leaves of at most `leaf_size` beads; a
 * node holds raw moments (charge, dipole, second and third moments) about
 * its centre of |charge|, shifted up from its children, and the radius b
 * of a sphere about that centre holding all its beads. Frozen beads carry
 * qc = 0 and exert nothing; nodes with no charge are skipped.
 *
 * Walk: Barnes' grouping. For each leaf, one walk from the root decides for
 * all its beads: a node is taken as a multipole when b < theta (d - g),
 * d the distance from the node's centre to the leaf's centre and g the
 * leaf's radius (so b/R < theta for every bead of the leaf); otherwise its
 * children are visited, and a leaf that fails (or a node of a few beads) is
 * summed bead by bead. The multipole field is exact to order `order` (2:
 * quadrupole, 3: octupole), with an error ~ (b/R)^(order+1) per node
 * (octupoles gain little on a jet: see theta_of).
 * `tolerance` is the target RMS relative force error, ||a - a_direct|| /
 * ||a_direct|| over the beads, and sets theta from a calibration on
 * straight, helical and whipping jets (see tests/test_coulomb.c); `theta`,
 * if given, overrides it.
 *
 * The lists of a leaf are copied into SIMD-aligned arrays and every bead of
 * the leaf sums them with packed arithmetic (W = 8 lanes over list entries,
 * added in lane order at the end). That kernel (coulomb_tree_kernel.h) is
 * compiled for SSE2 (the x86-64 baseline), AVX2 and AVX-512, and create
 * picks the fastest the CPU supports, as coulomb_direct does, so the
 * portable build runs the tree at the machine's speed; JETSPIN_SIMD =
 * sse2|avx2|avx512 forces one (the tests run each) and the run log names
 * it. Every variant keeps the eight lanes, so all give the same bits; the
 * build and walk are compiled once, and depend on the beads alone.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <jetspin/jetspin.h>

#include "simd.h"

/* eight lanes in every variant (simd.h): the same order, the same bits;
 * the lists are padded to whole blocks of W */
#define W 8

/* ---- the tree -------------------------------------------------------------
 */

/* raw moments about the node centre c, s = r_j - c:
 * m = sum q, d_a = sum q s_a, s_ab = sum q s_a s_b (xx yy zz xy xz yz),
 * t_abc = sum q s_a s_b s_c (xxx yyy zzz xxy xxz xyy yyz xzz yzz xyz) */
enum { S_XX, S_YY, S_ZZ, S_XY, S_XZ, S_YZ };
enum { T_XXX, T_YYY, T_ZZZ, T_XXY, T_XXZ, T_XYY, T_YYZ, T_XZZ, T_YZZ, T_XYZ };

typedef struct tnode {
	double c[3]; /* expansion centre: centre of |charge| */
	double b;    /* all beads lie within b of c */
	double absq; /* sum |q|: 0 means the node exerts nothing */
	double m, d[3], s[6], t[10];
	double cube[3], half;  /* the octree cell */
	uint32_t first, count; /* beads [first, first + count) in tree order */
	int32_t child;	       /* first child (children are consecutive) */
	int32_t nchild;	       /* 0 for a leaf */
} tnode;

/* number of list fields of a multipole entry (struct of arrays) */
enum {
	F_CX,
	F_CY,
	F_CZ,
	F_M,
	F_DX,
	F_DY,
	F_DZ,
	F_QXX,
	F_QYY,
	F_QZZ,
	F_QXY,
	F_QXZ,
	F_QYZ, /* Q = 3 S - tr(S) I */
	F_TXXX,
	F_TYYY,
	F_TZZZ,
	F_TXXY,
	F_TXXZ,
	F_TXYY,
	F_TYYZ,
	F_TXZZ,
	F_TYZZ,
	F_TXYZ,
	F_VX,
	F_VY,
	F_VZ, /* V_a = t_abb */
	F_COUNT
};

typedef struct tree {
	double Q;
	double tol, theta; /* theta > 0: given, else from tol and n */
	double th;	   /* theta of this evaluation */
	int order;
	unsigned leaf;
	size_t direct_below;
	/* beads in tree order */
	size_t ncap;
	double *px, *py, *pz, *pq;
	uint32_t *perm, *tmp;
	/* nodes */
	tnode *node;
	size_t nnode, nodecap;
	/* interaction lists of one leaf: multipoles (F_COUNT arrays) and
	 * beads (x, y, z, q), padded to whole vectors */
	size_t mcap, bcap;
	double *ml; /* F_COUNT * mcap */
	double *bl; /* 4 * bcap */
	int32_t *stack;
	size_t stackcap;
	int simd; /* the instruction set chosen at create (kernels[]) */
} tree;

static const js_param_decl params[] = {
    {"tolerance", JS_PT_DOUBLE, "1e-6", JS_DIM_NONE,
     JS_PF_MIN | JS_PF_MIN_OPEN | JS_PF_MAX, 0, 0.1, NULL,
     "target RMS relative error of the forces, ||a - a_direct|| / "
     "||a_direct|| over the beads; sets the opening angle theta"},
    {"theta", JS_PT_DOUBLE, "", JS_DIM_NONE,
     JS_PF_MIN | JS_PF_MIN_OPEN | JS_PF_MAX | JS_PF_MAX_OPEN, 0, 1, NULL,
     "opening angle: a node of radius b is a multipole for beads farther "
     "than b/theta; overrides tolerance"},
    {"order", JS_PT_INT, "2", JS_DIM_NONE, JS_PF_MIN | JS_PF_MAX, 2, 3, NULL,
     "multipole order: 2 quadrupole, 3 octupole"},
    {"leaf_size", JS_PT_INT, "32", JS_DIM_NONE, JS_PF_MIN | JS_PF_MAX, 1, 256,
     NULL, "most beads in a leaf of the tree"},
    {"direct_below", JS_PT_INT, "1000", JS_DIM_NONE, JS_PF_MIN, 0, 0, NULL,
     "jets of fewer beads are summed directly (exactly): the tree does not "
     "pay below about a thousand beads (bench/coulomb)"},
    {"softening", JS_PT_CHOICE, "none", JS_DIM_NONE, 0, 0, 0, "none|radius",
     "only none: the softened law of version 1.21 needs coulomb_direct"},
};

/* The theta giving an RMS relative error below tol for n beads. Measured on
 * straight, helical and whipping jets of 1e3 .. 1e5 beads (quadrupoles,
 * leaves of 32; tests/test_coulomb.c, bench/coulomb): the error goes as
 * theta^5 (about a cell's centre of charge a piece of jet has almost no
 * third moment), and grows as n^0.45; the straight jet is the worst, with
 * 1.2e-6 at theta = 0.1 and n = 1e3. Half of that tolerance is aimed at. */
static double theta_of(double tol, size_t n)
{
	double grow = n > 1000 ? pow((double)n / 1000.0, 0.45) : 1.0;
	double th = 0.1 * pow(tol / (2.0 * 1.2e-6 * grow), 0.2);
	return th < 0.02 ? 0.02 : th > 0.5 ? 0.5 : th;
}

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	if (host->dim(ctx) != 3)
		return host->error(ctx, JS_ERR_CONFIG,
				   "coulomb_tree works in 3-D only; use "
				   "plugin = coulomb_direct for model = 1d");
	if (host->param(p, "softening")->str[0] == 'r')
		return host->error(ctx, JS_ERR_CONFIG,
				   "softening = radius is not available in "
				   "coulomb_tree; use plugin = coulomb_direct");
	tree *t = calloc(1, sizeof *t);
	if (!t)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	t->Q = host->groups(ctx)->Q;
	t->order = (int)host->param(p, "order")->i;
	const js_value *th = host->param(p, "theta");
	t->theta = th->set ? th->d : 0.0;
	t->tol = host->param(p, "tolerance")->d;
	t->leaf = (unsigned)host->param(p, "leaf_size")->i;
	t->direct_below = (size_t)host->param(p, "direct_below")->i;
	int rc = js_simd_choose(host, ctx, "tree kernel", "", &t->simd);
	if (rc != JS_OK) {
		free(t);
		return rc;
	}
	*self = t;
	return JS_OK;
}

static void destroy(void *self)
{
	tree *t = self;
	if (!t)
		return;
	free(t->px);
	free(t->py);
	free(t->pz);
	free(t->pq);
	free(t->perm);
	free(t->tmp);
	free(t->node);
	free(t->ml);
	free(t->bl);
	free(t->stack);
	free(t);
}

static double *alloc_aligned(size_t count)
{
	size_t bytes = (count * sizeof(double) + 63) & ~(size_t)63;
	return aligned_alloc(64, bytes ? bytes : 64);
}

static int reserve_beads(tree *t, size_t n)
{
	if (n <= t->ncap)
		return 0;
	size_t cap = n + n / 2 + W;
	free(t->px);
	free(t->py);
	free(t->pz);
	free(t->pq);
	free(t->perm);
	free(t->tmp);
	t->px = alloc_aligned(cap);
	t->py = alloc_aligned(cap);
	t->pz = alloc_aligned(cap);
	t->pq = alloc_aligned(cap);
	t->perm = malloc(cap * sizeof *t->perm);
	t->tmp = malloc(cap * sizeof *t->tmp);
	t->ncap =
	    (t->px && t->py && t->pz && t->pq && t->perm && t->tmp) ? cap : 0;
	return t->ncap ? 0 : -1;
}

static int32_t new_nodes(tree *t, size_t k)
{
	if (t->nnode + k > t->nodecap) {
		size_t cap = (t->nnode + k) * 2 + 64;
		tnode *nn = realloc(t->node, cap * sizeof *nn);
		if (!nn)
			return -1;
		t->node = nn;
		t->nodecap = cap;
	}
	int32_t id = (int32_t)t->nnode;
	memset(t->node + id, 0, k * sizeof *t->node);
	t->nnode += k;
	return id;
}

static unsigned octant(const double *cube, double x, double y, double z)
{
	return (unsigned)(x >= cube[0]) | (unsigned)(y >= cube[1]) << 1 |
	       (unsigned)(z >= cube[2]) << 2;
}

/* Splits node id (beads already in place) into its octants, recursively.
 * A cell whose beads all fall in one octant shrinks to it without making a
 * node, so chains of one-child nodes never arise. */
static int build(tree *t, int32_t id, const double *x, const double *y,
		 const double *z, int depth)
{
	tnode *nd = &t->node[id];
	uint32_t first = nd->first, count = nd->count;
	double cube[3] = {nd->cube[0], nd->cube[1], nd->cube[2]};
	double half = nd->half;
	unsigned cnt[8];
	for (;;) {
		if (count <= t->leaf || depth >= 60)
			return 0; /* a leaf (depth: coincident beads) */
		memset(cnt, 0, sizeof cnt);
		for (uint32_t k = first; k < first + count; k++) {
			uint32_t j = t->perm[k];
			cnt[octant(cube, x[j], y[j], z[j])]++;
		}
		unsigned nonempty = 0, only = 0;
		for (unsigned o = 0; o < 8; o++)
			if (cnt[o]) {
				nonempty++;
				only = o;
			}
		if (nonempty > 1)
			break;
		half *= 0.5;
		for (int a = 0; a < 3; a++)
			cube[a] += (only >> a & 1u) ? half : -half;
		depth++;
	}
	nd->cube[0] = cube[0];
	nd->cube[1] = cube[1];
	nd->cube[2] = cube[2];
	nd->half = half;
	/* counting sort of the range by octant */
	unsigned start[8], pos[8], nonempty = 0;
	unsigned acc = 0;
	for (unsigned o = 0; o < 8; o++) {
		start[o] = pos[o] = acc;
		acc += cnt[o];
		nonempty += cnt[o] != 0;
	}
	for (uint32_t k = first; k < first + count; k++) {
		uint32_t j = t->perm[k];
		t->tmp[pos[octant(cube, x[j], y[j], z[j])]++] = j;
	}
	memcpy(t->perm + first, t->tmp, count * sizeof *t->perm);
	int32_t c0 = new_nodes(t, nonempty);
	if (c0 < 0)
		return -1;
	nd = &t->node[id]; /* the array may have moved */
	nd->child = c0;
	nd->nchild = (int32_t)nonempty;
	int32_t c = c0;
	for (unsigned o = 0; o < 8; o++) {
		if (!cnt[o])
			continue;
		tnode *ch = &t->node[c];
		ch->first = first + start[o];
		ch->count = cnt[o];
		ch->half = 0.5 * half;
		for (int a = 0; a < 3; a++)
			ch->cube[a] =
			    cube[a] + ((o >> a & 1u) ? ch->half : -ch->half);
		c++;
	}
	for (int32_t k = c0; k < c0 + (int32_t)nonempty; k++)
		if (build(t, k, x, y, z, depth + 1) != 0)
			return -1;
	return 0;
}

/* Adds the moments of child ch, shifted from its centre to c, to nd. */
static void shift_add(tnode *nd, const tnode *ch)
{
	double e[3] = {ch->c[0] - nd->c[0], ch->c[1] - nd->c[1],
		       ch->c[2] - nd->c[2]};
	const double m = ch->m, *d = ch->d, *s = ch->s, *t = ch->t;
	/* second moments s_ab + d_a e_b + e_a d_b + m e_a e_b */
	static const int sa[6] = {0, 1, 2, 0, 0, 1}, sb[6] = {0, 1, 2, 1, 2, 2};
	/* third moments: index triples of T_* */
	static const int ta[10] = {0, 1, 2, 0, 0, 0, 1, 0, 1, 0};
	static const int tb[10] = {0, 1, 2, 0, 0, 1, 1, 2, 2, 1};
	static const int tc[10] = {0, 1, 2, 1, 2, 1, 2, 2, 2, 2};
	double S[3][3];
	for (int k = 0; k < 6; k++)
		S[sa[k]][sb[k]] = S[sb[k]][sa[k]] = s[k];
	nd->m += m;
	for (int a = 0; a < 3; a++)
		nd->d[a] += d[a] + m * e[a];
	for (int k = 0; k < 6; k++) {
		int a = sa[k], b = sb[k];
		nd->s[k] += s[k] + d[a] * e[b] + e[a] * d[b] + m * e[a] * e[b];
	}
	for (int k = 0; k < 10; k++) {
		int a = ta[k], b = tb[k], c = tc[k];
		nd->t[k] += t[k] +
			    (S[a][b] * e[c] + S[a][c] * e[b] + S[b][c] * e[a]) +
			    (d[a] * e[b] * e[c] + d[b] * e[a] * e[c] +
			     d[c] * e[a] * e[b]) +
			    m * e[a] * e[b] * e[c];
	}
}

static double dist3(const double *a, double x, double y, double z)
{
	double dx = x - a[0], dy = y - a[1], dz = z - a[2];
	return sqrt(dx * dx + dy * dy + dz * dz);
}

/* Moments, centres and radii, children before parents (ids grow down the
 * tree). */
static void moments(tree *t)
{
	for (size_t id = t->nnode; id-- > 0;) {
		tnode *nd = &t->node[id];
		nd->m = 0.0;
		memset(nd->d, 0, sizeof nd->d);
		memset(nd->s, 0, sizeof nd->s);
		memset(nd->t, 0, sizeof nd->t);
		/* centre of |charge|, the cell centre for a neutral node */
		double aq = 0.0, cx = 0.0, cy = 0.0, cz = 0.0;
		if (nd->nchild == 0) {
			for (uint32_t k = nd->first; k < nd->first + nd->count;
			     k++) {
				double a = fabs(t->pq[k]);
				aq += a;
				cx += a * t->px[k];
				cy += a * t->py[k];
				cz += a * t->pz[k];
			}
		} else {
			for (int32_t c = nd->child; c < nd->child + nd->nchild;
			     c++) {
				const tnode *ch = &t->node[c];
				aq += ch->absq;
				cx += ch->absq * ch->c[0];
				cy += ch->absq * ch->c[1];
				cz += ch->absq * ch->c[2];
			}
		}
		nd->absq = aq;
		if (aq > 0.0) {
			nd->c[0] = cx / aq;
			nd->c[1] = cy / aq;
			nd->c[2] = cz / aq;
		} else {
			memcpy(nd->c, nd->cube, sizeof nd->c);
		}
		/* the farthest cell corner bounds b in any case */
		double bc = sqrt(3.0) * nd->half +
			    dist3(nd->c, nd->cube[0], nd->cube[1], nd->cube[2]);
		if (nd->nchild == 0) {
			double b = 0.0;
			for (uint32_t k = nd->first; k < nd->first + nd->count;
			     k++) {
				double sx = t->px[k] - nd->c[0];
				double sy = t->py[k] - nd->c[1];
				double sz = t->pz[k] - nd->c[2];
				double q = t->pq[k];
				double r = sqrt(sx * sx + sy * sy + sz * sz);
				b = r > b ? r : b;
				nd->m += q;
				nd->d[0] += q * sx;
				nd->d[1] += q * sy;
				nd->d[2] += q * sz;
				nd->s[S_XX] += q * sx * sx;
				nd->s[S_YY] += q * sy * sy;
				nd->s[S_ZZ] += q * sz * sz;
				nd->s[S_XY] += q * sx * sy;
				nd->s[S_XZ] += q * sx * sz;
				nd->s[S_YZ] += q * sy * sz;
				nd->t[T_XXX] += q * sx * sx * sx;
				nd->t[T_YYY] += q * sy * sy * sy;
				nd->t[T_ZZZ] += q * sz * sz * sz;
				nd->t[T_XXY] += q * sx * sx * sy;
				nd->t[T_XXZ] += q * sx * sx * sz;
				nd->t[T_XYY] += q * sx * sy * sy;
				nd->t[T_YYZ] += q * sy * sy * sz;
				nd->t[T_XZZ] += q * sx * sz * sz;
				nd->t[T_YZZ] += q * sy * sz * sz;
				nd->t[T_XYZ] += q * sx * sy * sz;
			}
			nd->b = b;
		} else {
			double b = 0.0;
			for (int32_t c = nd->child; c < nd->child + nd->nchild;
			     c++) {
				const tnode *ch = &t->node[c];
				shift_add(nd, ch);
				double r =
				    dist3(nd->c, ch->c[0], ch->c[1], ch->c[2]) +
				    ch->b;
				b = r > b ? r : b;
			}
			nd->b = b < bc ? b : bc;
		}
	}
}

static int reserve_lists(tree *t, size_t nm, size_t nb)
{
	nm = (nm + W - 1) / W * W;
	nb = (nb + W - 1) / W * W;
	if (nm > t->mcap) {
		size_t cap = nm * 2;
		double *ml = alloc_aligned(F_COUNT * cap);
		if (!ml)
			return -1;
		/* keep what is listed: copy field by field */
		if (t->ml)
			for (int f = 0; f < F_COUNT; f++)
				memcpy(ml + f * cap, t->ml + f * t->mcap,
				       t->mcap * sizeof *ml);
		free(t->ml);
		t->ml = ml;
		t->mcap = cap;
	}
	if (nb > t->bcap) {
		size_t cap = nb * 2;
		double *bl = alloc_aligned(4 * cap);
		if (!bl)
			return -1;
		if (t->bl)
			for (int f = 0; f < 4; f++)
				memcpy(bl + f * cap, t->bl + f * t->bcap,
				       t->bcap * sizeof *bl);
		free(t->bl);
		t->bl = bl;
		t->bcap = cap;
	}
	return 0;
}

static void list_node(tree *t, size_t k, const tnode *nd)
{
	double *f = t->ml;
	size_t c = t->mcap;
	const double *s = nd->s, *tt = nd->t;
	double tr = s[S_XX] + s[S_YY] + s[S_ZZ];
	f[F_CX * c + k] = nd->c[0];
	f[F_CY * c + k] = nd->c[1];
	f[F_CZ * c + k] = nd->c[2];
	f[F_M * c + k] = nd->m;
	f[F_DX * c + k] = nd->d[0];
	f[F_DY * c + k] = nd->d[1];
	f[F_DZ * c + k] = nd->d[2];
	f[F_QXX * c + k] = 3.0 * s[S_XX] - tr;
	f[F_QYY * c + k] = 3.0 * s[S_YY] - tr;
	f[F_QZZ * c + k] = 3.0 * s[S_ZZ] - tr;
	f[F_QXY * c + k] = 3.0 * s[S_XY];
	f[F_QXZ * c + k] = 3.0 * s[S_XZ];
	f[F_QYZ * c + k] = 3.0 * s[S_YZ];
	f[F_TXXX * c + k] = tt[T_XXX];
	f[F_TYYY * c + k] = tt[T_YYY];
	f[F_TZZZ * c + k] = tt[T_ZZZ];
	f[F_TXXY * c + k] = tt[T_XXY];
	f[F_TXXZ * c + k] = tt[T_XXZ];
	f[F_TXYY * c + k] = tt[T_XYY];
	f[F_TYYZ * c + k] = tt[T_YYZ];
	f[F_TXZZ * c + k] = tt[T_XZZ];
	f[F_TYZZ * c + k] = tt[T_YZZ];
	f[F_TXYZ * c + k] = tt[T_XYZ];
	f[F_VX * c + k] = tt[T_XXX] + tt[T_XYY] + tt[T_XZZ];
	f[F_VY * c + k] = tt[T_XXY] + tt[T_YYY] + tt[T_YZZ];
	f[F_VZ * c + k] = tt[T_XXZ] + tt[T_YYZ] + tt[T_ZZZ];
}

/* A neutral padding entry: no charge, far away, so its lanes add zeros. */
static void list_pad(tree *t, size_t nm, size_t nb)
{
	for (size_t k = nm; k < (nm + W - 1) / W * W; k++) {
		for (int f = 0; f < F_COUNT; f++)
			t->ml[f * t->mcap + k] = 0.0;
		t->ml[F_CX * t->mcap + k] = 1e10;
	}
	for (size_t k = nb; k < (nb + W - 1) / W * W; k++) {
		t->bl[k] = 1e10;
		t->bl[t->bcap + k] = 0.0;
		t->bl[2 * t->bcap + k] = 0.0;
		t->bl[3 * t->bcap + k] = 0.0;
	}
}

/* the kernel once per instruction set */
#define JS_SIMD_KERNEL "coulomb_tree_kernel.h"
#include "simd_variants.h"

/* the kernels of each variant, by js_simd_choose's index */
static const struct kernel {
	void (*leaf)(const tree *t, const tnode *lf, const js_eval *ev,
		     js_state_view *d, size_t lo, size_t hi, size_t nm,
		     size_t nb);
	void (*direct)(const tree *t, const js_eval *ev, js_state_view *d,
		       size_t lo, size_t hi);
} kernels[JS_SIMD_NVARIANTS] = {
#if JS_SIMD_DISPATCH
    [JS_SIMD_AVX512] = {leaf_avx512, direct_avx512},
    [JS_SIMD_AVX2] = {leaf_avx2, direct_avx2},
#endif
    [JS_SIMD_SSE2] = {leaf_sse2, direct_sse2},
};

/* Walks the tree for leaf `lf` and sums the field on its beads in [lo, hi). */
static int eval_leaf(tree *t, const tnode *lf, const js_eval *ev,
		     js_state_view *d, size_t lo, size_t hi)
{
	/* the group: the leaf's beads, centre of their box and radius */
	double bmin[3] = {INFINITY, INFINITY, INFINITY};
	double bmax[3] = {-INFINITY, -INFINITY, -INFINITY};
	int any = 0;
	for (uint32_t k = lf->first; k < lf->first + lf->count; k++) {
		double p[3] = {t->px[k], t->py[k], t->pz[k]};
		for (int a = 0; a < 3; a++) {
			bmin[a] = p[a] < bmin[a] ? p[a] : bmin[a];
			bmax[a] = p[a] > bmax[a] ? p[a] : bmax[a];
		}
		any |= t->perm[k] >= lo && t->perm[k] < hi;
	}
	if (!any)
		return 0;
	double gc[3], gr = 0.0;
	for (int a = 0; a < 3; a++)
		gc[a] = 0.5 * (bmin[a] + bmax[a]);
	for (uint32_t k = lf->first; k < lf->first + lf->count; k++) {
		double r = dist3(gc, t->px[k], t->py[k], t->pz[k]);
		gr = r > gr ? r : gr;
	}
	/* the walk: depth first, children in octant order, so the lists
	 * and hence the sums depend on the tree alone */
	size_t nm = 0, nb = 0, sp = 0;
	const double theta = t->th;
	/* a node of few beads costs less bead by bead than as a multipole */
	const uint32_t few = t->order >= 3 ? 6 : 4;
	t->stack[sp++] = 0;
	while (sp > 0) {
		const tnode *nd = &t->node[t->stack[--sp]];
		if (nd->absq == 0.0)
			continue;
		double dd = dist3(gc, nd->c[0], nd->c[1], nd->c[2]) - gr;
		int far = dd > 0.0 && nd->b < theta * dd;
		if (far && nd->count > few) {
			if (reserve_lists(t, nm + 1, nb) != 0)
				return -1;
			list_node(t, nm++, nd);
		} else if (nd->nchild == 0 || far) {
			if (reserve_lists(t, nm, nb + nd->count) != 0)
				return -1;
			memcpy(t->bl + nb, t->px + nd->first,
			       nd->count * sizeof(double));
			memcpy(t->bl + t->bcap + nb, t->py + nd->first,
			       nd->count * sizeof(double));
			memcpy(t->bl + 2 * t->bcap + nb, t->pz + nd->first,
			       nd->count * sizeof(double));
			memcpy(t->bl + 3 * t->bcap + nb, t->pq + nd->first,
			       nd->count * sizeof(double));
			nb += nd->count;
		} else {
			/* push in reverse so the first child is walked first */
			for (int32_t c = nd->child + nd->nchild;
			     c-- > nd->child;)
				t->stack[sp++] = c;
		}
	}
	if (reserve_lists(t, nm + W, nb + W) != 0)
		return -1;
	list_pad(t, nm, nb);
	size_t nmp = (nm + W - 1) / W * W, nbp = (nb + W - 1) / W * W;
	kernels[t->simd].leaf(t, lf, ev, d, lo, hi, nmp, nbp);
	return 0;
}

static int accel(void *self, const js_eval *ev, js_state_view *d, size_t lo,
		 size_t hi)
{
	tree *t = self;
	const size_t n = ev->n;
	if (hi > n)
		hi = n;
	if (lo >= hi)
		return JS_OK;
	if (reserve_beads(t, n) != 0)
		return JS_ERR_NOMEM;
	const double *x = ev->s.x, *y = ev->s.y, *z = ev->s.z;
	if (n < t->direct_below) {
		size_t np = (n + W - 1) / W * W;
		memcpy(t->px, x, n * sizeof(double));
		memcpy(t->py, y, n * sizeof(double));
		memcpy(t->pz, z, n * sizeof(double));
		memcpy(t->pq, ev->qc, n * sizeof(double));
		for (size_t j = n; j < np; j++) {
			t->px[j] = 1e10;
			t->py[j] = t->pz[j] = t->pq[j] = 0.0;
		}
		kernels[t->simd].direct(t, ev, d, lo, hi);
		return JS_OK;
	}
	/* the root cell: the bounding cube of all beads */
	double bmin[3] = {x[0], y[0], z[0]}, bmax[3] = {x[0], y[0], z[0]};
	for (size_t j = 0; j < n; j++) {
		double p[3] = {x[j], y[j], z[j]};
		for (int a = 0; a < 3; a++) {
			bmin[a] = p[a] < bmin[a] ? p[a] : bmin[a];
			bmax[a] = p[a] > bmax[a] ? p[a] : bmax[a];
		}
		t->perm[j] = (uint32_t)j;
	}
	double half = 0.0;
	for (int a = 0; a < 3; a++) {
		double h = 0.5 * (bmax[a] - bmin[a]);
		half = h > half ? h : half;
	}
	half = half * (1.0 + 1e-12) + 1e-300;
	t->nnode = 0;
	if (new_nodes(t, 1) < 0)
		return JS_ERR_NOMEM;
	tnode *root = &t->node[0];
	root->first = 0;
	root->count = (uint32_t)n;
	for (int a = 0; a < 3; a++)
		root->cube[a] = 0.5 * (bmin[a] + bmax[a]);
	root->half = half;
	if (build(t, 0, x, y, z, 0) != 0)
		return JS_ERR_NOMEM;
	for (size_t k = 0; k < n; k++) {
		uint32_t j = t->perm[k];
		t->px[k] = x[j];
		t->py[k] = y[j];
		t->pz[k] = z[j];
		t->pq[k] = ev->qc[j];
	}
	moments(t);
	t->th = t->theta > 0.0 ? t->theta : theta_of(t->tol, n);
	/* the walk's stack holds at most 7 siblings per level */
	size_t need = 8 * 64 + 8;
	if (t->stackcap < need) {
		int32_t *s = realloc(t->stack, need * sizeof *s);
		if (!s)
			return JS_ERR_NOMEM;
		t->stack = s;
		t->stackcap = need;
	}
	for (size_t id = 0; id < t->nnode; id++) {
		const tnode *nd = &t->node[id];
		if (nd->nchild == 0 && eval_leaf(t, nd, ev, d, lo, hi) != 0)
			return JS_ERR_NOMEM;
	}
	return JS_OK;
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
    .name = "coulomb_tree",
    .version = "1.0",
    .summary = "Coulomb repulsion between all bead pairs, Barnes-Hut "
	       "octree with multipole expansions (3-D)",
    .params = params,
    .nparams = JS_NPARAMS(params),
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
