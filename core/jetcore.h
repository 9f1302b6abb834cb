/* core/jetcore.h - storage operations on js_jet (core only; plugins change
 * the chain through js_host, which also keeps the statistics). */
#ifndef JS_CORE_JETCORE_H
#define JS_CORE_JETCORE_H

#include "jetspin/plugin.h"

/* A jet of dimension dim with `extra` plugin components after the core's. */
int js_jet_alloc(js_jet *j, int dim, int extra, size_t cap);
void js_jet_free(js_jet *j);
int js_jet_reserve(js_jet *j, size_t cap);
int js_jet_set_count(js_jet *j, size_t n);

/* Inserts a zeroed bead at index `at` (rows at.. move up by one). */
int js_jet_insert(js_jet *j, size_t at);

/* Erases bead 0 (the leading bead). */
int js_jet_erase_first(js_jet *j);

/* Changes the bead count, keeping the first rows. */
int js_jet_resize_state(js_jet *j, size_t n);

#endif
