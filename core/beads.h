/* core/beads.h - the per-bead components plugins declare (js_bead_decl):
 * which exist in a run, their columns in the state, their initial values,
 * and the print keys they give. Internal to the core.
 */
#ifndef JS_CORE_BEADS_H
#define JS_CORE_BEADS_H

#include <stddef.h>

#include "jetspin/plugin.h"

typedef struct js_run js_run;

typedef struct js_bead_slot {
	const js_bead_decl *decl;
	js_ctx *owner;
	int column;	 /* nbase + index */
	double initial;	 /* internal units */
	char label[64];	 /* column header: "name (unit)" */
	char clabel[80]; /* the same of NAME_collected */
	double removed; /* extensive: sum removed at the collector (internal) */
} js_bead_slot;

/* ABI 2.1: a per-bead quantity a force derives at each evaluation
 * (js_derived_decl); its index in r->derived is its js_eval.derived id. */
typedef struct js_derived_slot {
	const js_derived_decl *decl;
	js_ctx *owner;
} js_derived_slot;

/* 1 if the instance is a force with a derive op (built for minor >= 1). */
int js_ctx_has_derive(const js_ctx *c);

/* Index of the derived quantity `name`, or -1. */
int js_derived_lookup(const js_run *r, const char *name);

/* Collects the components of the run's bound instances (before any
 * create): checks names, uniqueness and kinds. Errors: JS_ERR_CONFIG. */
int js_beads_collect(js_run *r, js_ctx *const *extra, size_t nextra);
void js_beads_free(js_run *r);

/* The same for one more instance (the plugin test kit), and its removal:
 * the columns of later components move down one place each. Both leave
 * the jet as it is: its columns must be laid out again (a new chain). */
int js_beads_add_instance(js_run *r, js_ctx *c);
void js_beads_drop_instance(js_run *r, const js_ctx *c);

/* Index of the component named `name`, or -1. */
int js_beads_lookup(const js_run *r, const char *name);

/* Sets the plugins' components of bead `at` to their initial values. */
void js_beads_init_row(js_run *r, js_jet *j, size_t at);

/* The print key of component k: the sum over the jet's beads (extensive)
 * or their mean (intensive), nozzle excluded, CGS. */
double js_beads_observe(const js_run *r, size_t k);

/* The print key NAME_collected of an extensive component: its index, or
 * -1; and its value, the sum removed at the collector since t = 0, CGS. */
int js_beads_lookup_collected(const js_run *r, const char *key);
double js_beads_collected(const js_run *r, size_t k);

#endif
