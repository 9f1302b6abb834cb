/* jetspin/comm.h - the replicated-data contract between the core and the
 * plugins.
 *
 * Every MPI rank holds the whole jet. A force plugin computes the full
 * acceleration (and stress rate) of the rows [lo, hi) it is given, reading
 * any row; the core gathers the rows so that every rank ends each
 * evaluation with the same bits. Plugins never call MPI: the result of a row
 * must depend only on the state, never on lo and hi, so that a run is
 * bitwise the same on 1, 2 or 3 ranks. Only the root rank writes files
 * (host->is_root). Random numbers come from host->sys_normals, keyed by
 * global bead index, never by rank.
 *
 * Pair sums (the direct Coulomb sum) are cut into tiles that do not
 * depend on the number of ranks: the beads fall into blocks of
 * js_tile_size(n) beads (the last one shorter), and tile (I, J), I <= J,
 * holds the pairs of a bead of block I with a bead of block J. A tile is
 * computed by one rank, wherever it runs with the same code, into partial
 * sums of its rows of block I (over block J) and of block J (over I); row i
 * of block I is the sum, from +0 and in ascending K, of its partials
 * P(I <- K) over every tile in the window. host->tiles tells a rank which
 * tiles it computes and host->tiles_reduce brings the partials to the rank
 * that owns their rows and adds them in that order, so the result is
 * bitwise the same on any number of ranks while each pair is computed once.
 *
 * js_rows() is the split the core uses: whole blocks, the blocks split as
 * evenly as the block count allows (the first ranks one block more), so
 * that the rows of a block belong to one rank.
 */
#ifndef JETSPIN_COMM_H
#define JETSPIN_COMM_H

#include <stddef.h>

/* Block size: about n / JS_TILE_BLOCKS beads, a multiple of
 * JS_TILE_ALIGN (the lanes of the pair kernels, so a tile's rows start on
 * a whole vector) and at least JS_TILE_MIN (shorter blocks cost more per
 * pair than they win in balance); see bench/scaling/results.txt. */
#define JS_TILE_BLOCKS 24
#define JS_TILE_ALIGN  8
#define JS_TILE_MIN    128

static inline size_t js_tile_size(size_t n)
{
	size_t s = (n + JS_TILE_BLOCKS - 1) / JS_TILE_BLOCKS;
	s = (s + JS_TILE_ALIGN - 1) / JS_TILE_ALIGN * JS_TILE_ALIGN;
	return s > JS_TILE_MIN ? s : JS_TILE_MIN;
}

static inline size_t js_tile_blocks(size_t n)
{
	size_t s = js_tile_size(n);
	return (n + s - 1) / s;
}

/* the blocks [b0, b1) of a rank */
static inline void js_rank_blocks(size_t nb, int size, int rank, size_t *b0,
				  size_t *b1)
{
	size_t q = nb / (size_t)size, rem = nb % (size_t)size, r = (size_t)rank;
	*b0 = r * q + (r < rem ? r : rem);
	*b1 = *b0 + q + (r < rem ? 1 : 0);
}

static inline void js_rows(size_t n, int size, int rank, size_t *lo, size_t *hi)
{
	size_t s = js_tile_size(n), b0, b1;
	js_rank_blocks(js_tile_blocks(n), size, rank, &b0, &b1);
	*lo = b0 * s < n ? b0 * s : n;
	*hi = b1 * s < n ? b1 * s : n;
}

/* One tile a rank computes: rows of block I against block J. Its partials
 * go in a buffer of len doubles per component (js_tiles.len), those of
 * block I's rows from offset row, those of block J's rows from offset col
 * (I < J only); offsets are multiples of JS_TILE_ALIGN and the buffer has
 * JS_TILE_ALIGN doubles to spare past len, so whole vectors fit. */
typedef struct js_tile {
	size_t I, J;
	size_t row, col;
} js_tile;

typedef struct js_tiles {
	size_t n, window;      /* beads; pairs with |i - j| <= window */
	size_t bsize, nblocks; /* js_tile_size(n), js_tile_blocks(n) */
	size_t lo, hi;	       /* this rank's rows (whole blocks) */
	size_t ntiles;	       /* the tiles this rank computes */
	const js_tile *tile;
	size_t len; /* doubles per component of the partials */
} js_tiles;

/* whether tile (I, J), I <= J, holds a pair within the window */
static inline int js_tile_in_window(size_t bsize, size_t I, size_t J,
				    size_t window)
{
	/* the closest pair: the last bead of I and the first of J */
	return J == I || J * bsize - ((I + 1) * bsize - 1) <= window;
}

#endif
