/* core/tiles.c - the pair tiles shared out between ranks (jetspin/comm.h).
 *
 * Every rank builds the same plan from n, the window and the number of
 * ranks: the tiles in the window in (I, J) order, each given to one rank.
 * A tile whose blocks belong to one rank goes to that rank; a tile across
 * two ranks goes to the less loaded of the two (so its partials cross to
 * the other one only: one message per rank pair and evaluation), the load
 * counted in pairs (a diagonal tile has half the pairs of a full one, and
 * the window cuts tiles). Who computes a tile changes no bit of it, and
 * each row adds its partials from +0 in ascending K whatever the split:
 * the sums are those of one rank.
 */
#include "tiles.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define NONE SIZE_MAX
/* in src: an offset into the receive buffer rather than the partials */
#define FROM_RECV ((size_t)1 << (sizeof(size_t) * 8 - 1))

struct js_tile_plan {
	js_tiles pub;
	int size, rank;
	size_t b0, b1; /* this rank's blocks */
	js_tile *mine; /* pub.tile */
	size_t *src;   /* (I - b0) * nblocks + K: where P(I <- K) is */
	/* the partials this rank sends: offset in part, length, and place
	 * in the send buffer (in doubles per component) */
	size_t *s_off, *s_len, *s_pos;
	size_t nsend;
	/* per rank, in doubles per component, and in doubles for MPI */
	size_t *scount, *sdispl, *rcount, *rdispl;
	int *mscount, *msdispl, *mrcount, *mrdispl;
	size_t send_pc, recv_pc; /* buffer sizes, doubles per component */
	double *sendbuf, *recvbuf;
	size_t sendcap, recvcap;
};

void js_tile_plan_free(js_tile_plan *p)
{
	if (!p)
		return;
	free(p->mine);
	free(p->src);
	free(p->s_off);
	free(p->s_len);
	free(p->s_pos);
	free(p->scount);
	free(p->sdispl);
	free(p->rcount);
	free(p->rdispl);
	free(p->mscount);
	free(p->msdispl);
	free(p->mrcount);
	free(p->mrdispl);
	free(p->sendbuf);
	free(p->recvbuf);
	free(p);
}

static size_t block_len(size_t n, size_t bs, size_t k)
{
	return (k + 1) * bs < n ? bs : n - k * bs;
}

/* pairs i < j, i in block I, j in block J, j - i <= w */
static double tile_cost(size_t n, size_t bs, size_t I, size_t J, size_t w)
{
	size_t i0 = I * bs, i1 = i0 + block_len(n, bs, I);
	size_t j0 = J * bs, j1 = j0 + block_len(n, bs, J);
	double pairs = 0.0;
	for (size_t i = i0; i < i1; i++) {
		size_t ja = I == J ? i + 1 : j0;
		size_t jb = i + w + 1 < j1 ? i + w + 1 : j1;
		pairs += jb > ja ? (double)(jb - ja) : 0.0;
	}
	return pairs;
}

/* Who does what, the same on every rank: the owner of each block, the
 * tiles of the window in (I, J) order and the rank computing each. */
typedef struct tile_layout {
	size_t n, w, bs, nb, nt;
	int *owner;	 /* per block */
	size_t *ti, *tj; /* per tile: its blocks */
	int *tile_rank;	 /* per tile */
	double *load;	 /* per rank: pairs so far */
} tile_layout;

static void layout_free(tile_layout *L)
{
	free(L->owner);
	free(L->tile_rank);
	free(L->ti);
	free(L->tj);
	free(L->load);
}

static int layout_alloc(tile_layout *L, int size, size_t n, size_t w)
{
	memset(L, 0, sizeof *L);
	L->n = n;
	L->w = w;
	L->bs = js_tile_size(n);
	L->nb = js_tile_blocks(n);
	size_t nall = L->nb * (L->nb + 1) / 2;
	L->owner = malloc(L->nb * sizeof *L->owner);
	L->tile_rank = malloc(nall * sizeof *L->tile_rank);
	L->ti = malloc(nall * sizeof *L->ti);
	L->tj = malloc(nall * sizeof *L->tj);
	L->load = calloc((size_t)size, sizeof *L->load);
	return L->owner && L->tile_rank && L->ti && L->tj && L->load ? 0 : -1;
}

static void list_tiles(tile_layout *L, int size)
{
	for (int r = 0; r < size; r++) {
		size_t a, b;
		js_rank_blocks(L->nb, size, r, &a, &b);
		for (size_t k = a; k < b; k++)
			L->owner[k] = r;
	}
	L->nt = 0;
	for (size_t I = 0; I < L->nb; I++)
		for (size_t J = I; J < L->nb; J++)
			if (js_tile_in_window(L->bs, I, J, L->w)) {
				L->ti[L->nt] = I;
				L->tj[L->nt] = J;
				L->nt++;
			}
}

/* a rank's own tiles first, then the tiles across two ranks to the less
 * loaded of them, in (I, J) order */
static void assign_tiles(tile_layout *L)
{
	const size_t *ti = L->ti, *tj = L->tj;
	for (size_t t = 0; t < L->nt; t++) {
		L->tile_rank[t] = -1;
		if (L->owner[ti[t]] == L->owner[tj[t]]) {
			L->tile_rank[t] = L->owner[ti[t]];
			L->load[L->tile_rank[t]] +=
			    tile_cost(L->n, L->bs, ti[t], tj[t], L->w);
		}
	}
	for (size_t t = 0; t < L->nt; t++) {
		if (L->tile_rank[t] >= 0)
			continue;
		int a = L->owner[ti[t]], b = L->owner[tj[t]];
		L->tile_rank[t] = L->load[a] <= L->load[b] ? a : b;
		L->load[L->tile_rank[t]] +=
		    tile_cost(L->n, L->bs, ti[t], tj[t], L->w);
	}
}

/* Room for this rank's tiles, its row blocks' sources and the partials
 * it sends. */
static int alloc_mine(js_tile_plan *p, const tile_layout *L)
{
	const int me = p->rank;
	size_t nmine = 0, nsend = 0;
	for (size_t t = 0; t < L->nt; t++) {
		if (L->tile_rank[t] != me)
			continue;
		nmine++;
		nsend += L->owner[L->ti[t]] != me;
		nsend += L->ti[t] != L->tj[t] && L->owner[L->tj[t]] != me;
	}
	size_t nsrc = (p->b1 - p->b0) * L->nb;
	free(p->mine);
	free(p->src);
	free(p->s_off);
	free(p->s_len);
	free(p->s_pos);
	p->mine = malloc((nmine + 1) * sizeof *p->mine);
	p->src = malloc((nsrc + 1) * sizeof *p->src);
	p->s_off = malloc((nsend + 1) * sizeof *p->s_off);
	p->s_len = malloc((nsend + 1) * sizeof *p->s_len);
	p->s_pos = malloc((nsend + 1) * sizeof *p->s_pos);
	if (!p->mine || !p->src || !p->s_off || !p->s_len || !p->s_pos)
		return -1;
	for (size_t k = 0; k < nsrc; k++)
		p->src[k] = NONE;
	return 0;
}

/* the messages' sizes: every partial whose rows another rank owns */
static void count_messages(js_tile_plan *p, const tile_layout *L)
{
	const int size = p->size, me = p->rank;
	memset(p->scount, 0, (size_t)size * sizeof *p->scount);
	memset(p->rcount, 0, (size_t)size * sizeof *p->rcount);
	for (size_t t = 0; t < L->nt; t++) {
		size_t dst[2] = {L->ti[t], L->tj[t]};
		for (int e = 0; e < (L->ti[t] != L->tj[t] ? 2 : 1); e++) {
			int o = L->owner[dst[e]], r = L->tile_rank[t];
			size_t l = block_len(L->n, L->bs, dst[e]);
			if (r == me && o != me)
				p->scount[o] += l;
			else if (r != me && o == me)
				p->rcount[r] += l;
		}
	}
	size_t sp = 0, rp = 0;
	for (int r = 0; r < size; r++) {
		p->sdispl[r] = sp;
		p->rdispl[r] = rp;
		sp += p->scount[r];
		rp += p->rcount[r];
	}
	p->send_pc = sp;
	p->recv_pc = rp;
}

static size_t aligned_len(const tile_layout *L, size_t K)
{
	return (block_len(L->n, L->bs, K) + JS_TILE_ALIGN - 1) / JS_TILE_ALIGN *
	       JS_TILE_ALIGN;
}

/* The partials in (I, J) order, rows of I before rows of J: sender and
 * receiver walk the same list. Fills this rank's tiles, the sources of
 * its rows and what it sends; returns the length of its partials. The
 * counts are reused as cursors and end where they were. */
static size_t place_partials(js_tile_plan *p, const tile_layout *L)
{
	const int me = p->rank;
	const size_t nb = L->nb, b0 = p->b0;
	size_t *scur = p->scount, *rcur = p->rcount;
	for (int r = 0; r < p->size; r++)
		scur[r] = rcur[r] = 0;
	size_t off = 0, km = 0, ks = 0;
	for (size_t t = 0; t < L->nt; t++) {
		size_t I = L->ti[t], J = L->tj[t];
		int r = L->tile_rank[t];
		js_tile tl = {I, J, 0, 0};
		if (r == me) {
			tl.row = off;
			off += aligned_len(L, I);
			if (I != J) {
				tl.col = off;
				off += aligned_len(L, J);
			}
			p->mine[km++] = tl;
		}
		/* e = 0: P(I <- J) at row; e = 1: P(J <- I) at col */
		for (int e = 0; e < (I != J ? 2 : 1); e++) {
			size_t D = e ? J : I, K = e ? I : J;
			size_t at = e ? tl.col : tl.row;
			int o = L->owner[D];
			size_t l = block_len(L->n, L->bs, D);
			if (r == me && o == me) {
				p->src[(D - b0) * nb + K] = at;
			} else if (r == me) {
				p->s_off[ks] = at;
				p->s_len[ks] = l;
				p->s_pos[ks] = p->sdispl[o] + scur[o];
				scur[o] += l;
				ks++;
			} else if (o == me) {
				p->src[(D - b0) * nb + K] =
				    FROM_RECV | (p->rdispl[r] + rcur[r]);
				rcur[r] += l;
			}
		}
	}
	p->nsend = ks;
	p->pub.ntiles = km;
	return off;
}

static int build(js_tile_plan *p, size_t n, size_t w)
{
	tile_layout L;
	int ok = layout_alloc(&L, p->size, n, w) == 0;
	if (ok) {
		list_tiles(&L, p->size);
		assign_tiles(&L);
	}
	js_rank_blocks(L.nb, p->size, p->rank, &p->b0, &p->b1);
	ok = ok && alloc_mine(p, &L) == 0;
	if (ok) {
		count_messages(p, &L);
		p->pub.len = place_partials(p, &L);
		p->pub.n = n;
		p->pub.window = w;
		p->pub.bsize = L.bs;
		p->pub.nblocks = L.nb;
		js_rows(n, p->size, p->rank, &p->pub.lo, &p->pub.hi);
		p->pub.tile = p->mine;
	}
	layout_free(&L);
	return ok ? 0 : -1;
}

const js_tiles *js_tile_plan_get(js_tile_plan **pp, const js_comm *c, size_t n,
				 size_t window)
{
	js_tile_plan *p = *pp;
	if (p && p->pub.tile && p->pub.n == n && p->pub.window == window)
		return &p->pub;
	if (!p) {
		p = calloc(1, sizeof *p);
		if (!p)
			return NULL;
		*pp = p;
		p->size = c->size;
		p->rank = c->rank;
		size_t sz = (size_t)c->size;
		p->scount = calloc(sz, sizeof(size_t));
		p->sdispl = calloc(sz, sizeof(size_t));
		p->rcount = calloc(sz, sizeof(size_t));
		p->rdispl = calloc(sz, sizeof(size_t));
		p->mscount = calloc(sz, sizeof(int));
		p->msdispl = calloc(sz, sizeof(int));
		p->mrcount = calloc(sz, sizeof(int));
		p->mrdispl = calloc(sz, sizeof(int));
		if (!p->scount || !p->sdispl || !p->rcount || !p->rdispl ||
		    !p->mscount || !p->msdispl || !p->mrcount || !p->mrdispl)
			return NULL;
	}
	p->pub.tile = NULL;
	if (build(p, n, window) != 0) {
		p->pub.tile = NULL;
		return NULL;
	}
	return &p->pub;
}

static int grow(double **buf, size_t *cap, size_t need)
{
	if (need <= *cap)
		return 0;
	double *b = realloc(*buf, need * sizeof *b);
	if (!b)
		return -1;
	*buf = b;
	*cap = need;
	return 0;
}

int js_tile_plan_reduce(js_tile_plan *p, js_comm *c, const double *part,
			size_t ncomp, double *sum)
{
	const js_tiles *t = &p->pub;
	const size_t len = t->len, nb = t->nblocks, bs = t->bsize;
	if (c->size > 1) {
		if (grow(&p->sendbuf, &p->sendcap, ncomp * p->send_pc + 1) ||
		    grow(&p->recvbuf, &p->recvcap, ncomp * p->recv_pc + 1))
			return -1;
		/* a partial goes as its ncomp components one after another */
		for (size_t s = 0; s < p->nsend; s++) {
			double *to = p->sendbuf + ncomp * p->s_pos[s];
			for (size_t m = 0; m < ncomp; m++)
				memcpy(to + m * p->s_len[s],
				       part + m * len + p->s_off[s],
				       p->s_len[s] * sizeof(double));
		}
		for (int r = 0; r < c->size; r++) {
			p->mscount[r] = (int)(ncomp * p->scount[r]);
			p->msdispl[r] = (int)(ncomp * p->sdispl[r]);
			p->mrcount[r] = (int)(ncomp * p->rcount[r]);
			p->mrdispl[r] = (int)(ncomp * p->rdispl[r]);
		}
		if (js_comm_alltoallv(c, p->sendbuf, p->mscount, p->msdispl,
				      p->recvbuf, p->mrcount, p->mrdispl) != 0)
			return -1;
	}
	/* row i: its partials from +0 in ascending K (coulomb_direct's own
	 * fallback adds them the same way) */
	const size_t nr = t->hi - t->lo;
	memset(sum, 0, ncomp * nr * sizeof *sum);
	for (size_t I = p->b0; I < p->b1; I++) {
		size_t r0 = I * bs, l = block_len(t->n, bs, I);
		for (size_t K = 0; K < nb; K++) {
			size_t v = p->src[(I - p->b0) * nb + K];
			if (v == NONE)
				continue;
			for (size_t m = 0; m < ncomp; m++) {
				const double *pp =
				    v & FROM_RECV
					? p->recvbuf +
					      ncomp * (v & ~FROM_RECV) + m * l
					: part + m * len + v;
				double *sm = sum + m * nr + (r0 - t->lo);
				for (size_t i = 0; i < l; i++)
					sm[i] += pp[i];
			}
		}
	}
	return 0;
}
