/* beads.h - the beads of one frame in CGS, shared by the trajectory writers
 * (extxyz, vtk, pdb, plot).
 *
 * A frame lists the beads from the leading one (index 0, collector side) to
 * the nozzle, without the blocked bead: it is held at the nozzle and is not
 * yet part of the jet (the same rule as xyzfmt.h), so consecutive rows are
 * joined by an element of the chain.
 *
 * The radius of row i is that of the element from bead i to its upstream
 * neighbour, a_i = sqrt(V_i / (pi l_i)), computed as core/geometry.c does so
 * that the pictures show the radius the forces see: the nozzle, and while a
 * bead is blocked also the element running from bead n-3 to the nozzle, get
 * the nozzle radius a0. */
#ifndef JS_OUTPUT_BEADS_H
#define JS_OUTPUT_BEADS_H

#include <math.h>
#include <stdlib.h>

#include <jetspin/jetspin.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef enum js_bead_kind {
	JS_BEAD_JET = 0,   /* a free bead of the jet */
	JS_BEAD_COLLECTED, /* frozen on the collector */
	JS_BEAD_NOZZLE	   /* the nozzle bead, n-1 */
} js_bead_kind;

typedef struct js_bead {
	double x, y, z;	   /* cm; y = z = 0 in 1-D */
	double vx, vy, vz; /* cm s^-1 */
	double radius;	   /* cm */
	double stress; /* g cm^-1 s^-2, of the element to the upstream bead */
	double charge; /* statC */
	double mass;   /* g */
	js_bead_kind kind;
	size_t row; /* index in the jet */
	size_t jet; /* its jet, 0-based (jet.h index) */
} js_bead;

/* Rows of one frame; the buffer is kept between frames. */
typedef struct js_beads {
	js_bead *b;
	size_t n, cap;
	size_t *jets; /* njets + 1 row offsets of the jets */
	size_t njets, jcap;
} js_beads;

/* Appends the beads of chain c (jet `index`, its rows starting at `first`
 * in the jet the output got) to s from row *k on. */
static inline void js_beads_fill_chain(js_beads *s, size_t *k, const js_jet *c,
				       size_t first, size_t index,
				       const js_units *u)
{
	const size_t n = c->n;
	js_state_view v = js_jet_view(c);
	const int d3 = c->dim == 3;
	const double lu = u->L0, vu = u->L0 / u->t0;
	/* rows 0..ne-1 are elements; up(i) = i+1 except that the last one
	 * runs to the nozzle (the skip over a blocked bead) */
	const size_t blk = c->blocked;
	size_t ne = n ? n - 1 : 0;
	if (blk != JS_NONE && blk < ne)
		ne = blk;
	/* elements with their own radius; past them a0 (geometry.c) */
	const size_t nr = ne < n - 1 && ne > 0 ? ne - 1 : ne;
	for (size_t i = 0; i < n; i++) {
		if (i == blk)
			continue;
		js_bead *b = &s->b[(*k)++];
		b->row = first + i;
		b->jet = index;
		b->x = v.x[i] * lu;
		b->y = d3 ? v.y[i] * lu : 0.0;
		b->z = d3 ? v.z[i] * lu : 0.0;
		b->vx = v.vx[i] * vu;
		b->vy = d3 ? v.vy[i] * vu : 0.0;
		b->vz = d3 ? v.vz[i] * vu : 0.0;
		b->stress = v.st[i] * u->G;
		b->charge = c->q[i] * u->q0;
		b->mass = c->m[i] * u->m0;
		b->radius = u->a0;
		if (i < nr) {
			size_t up = i + 1 < ne ? i + 1 : n - 1;
			double dx = v.x[i] - v.x[up];
			double dy = d3 ? v.y[i] - v.y[up] : 0.0;
			double dz = d3 ? v.z[i] - v.z[up] : 0.0;
			double l = sqrt((dx * dx + dy * dy) + dz * dz);
			/* coincident beads (the stability check stops such a
			 * run) would give an infinite radius, which no reader
			 * of the files accepts: keep a0 */
			if (l > 0.0)
				b->radius = sqrt(c->vol[i] / (M_PI * l)) * lu;
		}
		b->kind = i == n - 1			? JS_BEAD_NOZZLE
			  : (c->frozen && c->frozen[i]) ? JS_BEAD_COLLECTED
							: JS_BEAD_JET;
	}
}

/* Fills s with the beads of jet, jet after jet when it holds several
 * (jet.h, ABI 2.3: each without its blocked bead, rows of different jets
 * never joined); returns JS_OK or JS_ERR_NOMEM (s keeps its old buffer
 * then). s->jets[k] .. s->jets[k+1]-1 are the rows of jet k. */
static inline int js_beads_fill(js_beads *s, const js_jet *jet,
				const js_units *u)
{
	const size_t n = jet->n, K = js_jet_count(jet);
	if (n > s->cap) {
		size_t cap = s->cap ? s->cap : 64;
		while (cap < n)
			cap *= 2;
		js_bead *b = realloc(s->b, cap * sizeof *b);
		if (!b)
			return JS_ERR_NOMEM;
		s->b = b;
		s->cap = cap;
	}
	if (K + 1 > s->jcap) {
		size_t *p = realloc(s->jets, (K + 1) * sizeof *p);
		if (!p)
			return JS_ERR_NOMEM;
		s->jets = p;
		s->jcap = K + 1;
	}
	size_t k = 0;
	for (size_t j = 0; j < K; j++) {
		s->jets[j] = k;
		js_beads_fill_chain(s, &k, js_jet_chain(jet, j),
				    js_jet_first(jet, j), j, u);
	}
	s->jets[K] = k;
	s->njets = K;
	s->n = k;
	return JS_OK;
}

static inline void js_beads_free(js_beads *s)
{
	free(s->b);
	free(s->jets);
	s->b = NULL;
	s->jets = NULL;
	s->n = s->cap = s->njets = s->jcap = 0;
}

#endif
