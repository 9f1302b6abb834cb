/* core/tiles.h - the pair tiles of host->tiles and host->tiles_reduce
 * (jetspin/comm.h): which rank computes which tile, and the exchange and
 * ordered sum of their partials.
 */
#ifndef JS_CORE_TILES_H
#define JS_CORE_TILES_H

#include <stddef.h>

#include "comm.h"
#include "jetspin/comm.h"

typedef struct js_tile_plan js_tile_plan;

/* The plan of *pp for n beads and the window, (re)built when they
 * changed; NULL when out of memory. */
const js_tiles *js_tile_plan_get(js_tile_plan **pp, const js_comm *c, size_t n,
				 size_t window);

/* Sends the partials of this rank's tiles to the owners of their rows and
 * writes the sums of this rank's rows (collective). 0 or -1. */
int js_tile_plan_reduce(js_tile_plan *p, js_comm *c, const double *part,
			size_t ncomp, double *sum);

void js_tile_plan_free(js_tile_plan *p);

#endif
