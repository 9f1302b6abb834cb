/* jetspin/jet.h - the bead chain as plugins see it.
 *
 * Indexing: bead 0 is the leading bead (nearest the collector), bead n-1 is
 * the nozzle. Indices grow towards the nozzle, so insertion happens at the
 * nozzle end and removal at index 0. "Element i" joins bead i to its upstream
 * neighbour (normally bead i+1); its stress, volume and length carry index i.
 * While a bead is blocked at the nozzle (inserted, not yet released) its index
 * is `blocked` = n-2 and element n-3 runs straight to the nozzle.
 *
 * State is stored as a structure of arrays in one packed vector
 * y[c*n + i] with components (1-D) x, vx, st or (3-D) x, y, z, vx, vy, vz, st
 * (the core's nbase components), followed by the per-bead components that
 * plugins declared (js_bead_decl in plugin.h), one column each. Like the
 * stress and the volume, a plugin's component of bead i belongs to element
 * i. All values are dimensionless (see units.h). Plugins read the arrays
 * directly and change the chain only through the js_host functions.
 */
#ifndef JETSPIN_JET_H
#define JETSPIN_JET_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define JS_NONE ((size_t)-1)

/* Component offsets in the packed state vector, in units of n. */
typedef enum js_comp {
	JS_C_X = 0,
	JS_C_Y,
	JS_C_Z,
	JS_C_VX,
	JS_C_VY,
	JS_C_VZ,
	JS_C_ST
} js_comp;

/* What a component measures: selects the tolerance of adaptive integrators
 * and the treatment of SDE schemes. JS_KIND_BEAD is a plugin's integrated
 * component (drift only, like the stress); JS_KIND_CARRIED a plugin's
 * component that is not integrated: its rate is always 0, so every scheme
 * leaves it unchanged bit for bit and error norms skip it. */
typedef enum js_comp_kind {
	JS_KIND_POSITION = 0,
	JS_KIND_VELOCITY,
	JS_KIND_STRESS,
	JS_KIND_BEAD,
	JS_KIND_CARRIED
} js_comp_kind;

/* A plugin's per-bead component: its column in every packed vector laid
 * out like the state (the stored state, a stage, a derivative). Found once
 * at set-up with host->bead_find or host->bead_info. */
typedef struct js_bead_comp {
	int column;
} js_bead_comp;

/* Pointers into one packed state vector (a stage or the stored state). In 1-D
 * y, z, vy, vz are NULL. x is the start of the vector, so a plugin's
 * component b is x + b.column * n (js_bead_rate). */
typedef struct js_state_view {
	size_t n;
	double *x, *y, *z;
	double *vx, *vy, *vz;
	double *st;
} js_state_view;

/* The same, read only: the stage state forces see. */
typedef struct js_cstate_view {
	size_t n;
	const double *x, *y, *z;
	const double *vx, *vy, *vz;
	const double *st;
} js_cstate_view;

typedef struct js_jet {
	size_t size;	/* sizeof(js_jet) of the core that filled it */
	int dim;	/* 1 or 3 */
	int ncomp;	/* nbase + the plugins' per-bead components */
	size_t n;	/* beads including the nozzle */
	size_t cap;	/* allocated beads */
	size_t blocked; /* index of the bead held at the nozzle, or JS_NONE */
	double *state;	/* packed state, ncomp*n values */
	double *m, *q, *vol;	  /* per-bead mass, charge, element volume */
	unsigned char *frozen;	  /* 1 once a bead reached the collector */
	double t;		  /* dimensionless time of `state` */
	unsigned long long nstep; /* steps taken */
	int nbase;		  /* the core's components, 3 or 7; columns
				     nbase..ncomp-1 are plugins' components */
	/* ABI 2.3: several jets ([nozzle_array], docs/model.md "Several
	 * jets"). A chain (what nozzles, collectors, remeshers and forces
	 * of scope JS_SCOPE_CHAIN get) has njets = 1, first = chains = NULL
	 * and `index` its jet in the array, 0-based (0 in a run of one
	 * jet). The jet outputs get in a run of K > 1 jets holds every
	 * chain, one after the other: njets = K, jet k's beads are rows
	 * first[k] .. first[k+1]-1 (first[K] = n), chains[k] is jet k's own
	 * chain (its blocked bead is chains[k]->blocked; this view's
	 * `blocked` is JS_NONE), index = 0. Read them with js_jet_count and
	 * js_jet_chain, which also serve a core older than 2.3. */
	size_t index;
	size_t njets;
	const size_t *first;
	const struct js_jet *const *chains;
} js_jet;

/* The number of jets a jet holds: K for the outputs' view of a run of K
 * jets, 1 otherwise. */
static inline size_t js_jet_count(const js_jet *j)
{
	return j->size > offsetof(js_jet, chains) && j->njets > 1 && j->chains
		   ? j->njets
		   : 1;
}

/* Jet k (0-based, < js_jet_count) of a jet: its own chain; j itself when
 * j holds one jet. Its beads are rows js_jet_first(j, k) .. of j. */
static inline const js_jet *js_jet_chain(const js_jet *j, size_t k)
{
	return js_jet_count(j) > 1 ? j->chains[k] : j;
}

static inline size_t js_jet_first(const js_jet *j, size_t k)
{
	return js_jet_count(j) > 1 ? j->first[k] : (k ? j->n : 0);
}

/* View of any packed vector laid out like the jet's state. */
static inline js_state_view js_view_of(double *y, size_t n, int dim)
{
	js_state_view v;
	v.n = n;
	if (dim == 1) {
		v.x = y;
		v.y = v.z = NULL;
		v.vx = y + n;
		v.vy = v.vz = NULL;
		v.st = y + 2 * n;
	} else {
		v.x = y;
		v.y = y + n;
		v.z = y + 2 * n;
		v.vx = y + 3 * n;
		v.vy = y + 4 * n;
		v.vz = y + 5 * n;
		v.st = y + 6 * n;
	}
	return v;
}

/* View of the stored state of a jet. */
static inline js_state_view js_jet_view(const js_jet *j)
{
	return js_view_of(j->state, j->n, j->dim);
}

static inline js_cstate_view js_const_view(const js_state_view *v)
{
	js_cstate_view c = {v->n, v->x, v->y, v->z, v->vx, v->vy, v->vz, v->st};
	return c;
}

/* Component b of the stored state: n values, one per bead (element). */
static inline double *js_bead_values(const js_jet *j, js_bead_comp b)
{
	return j->state + (size_t)b.column * j->n;
}

/* Component b of a derivative (a force's accel writes its rates here). */
static inline double *js_bead_rate(const js_state_view *d, js_bead_comp b)
{
	return d->x + (size_t)b.column * d->n;
}

/* Component b of a read-only stage. */
static inline const double *js_bead_stage(const js_cstate_view *s,
					  js_bead_comp b)
{
	return s->x + (size_t)b.column * s->n;
}

#ifdef __cplusplus
}
#endif
#endif
