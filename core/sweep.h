/* core/sweep.h - parameter sweeps ([sweep] section): many cases of one
 * config in one job, dynamically shared between groups of MPI ranks. */
#ifndef JS_CORE_SWEEP_H
#define JS_CORE_SWEEP_H

#include "comm.h"
#include "config.h"
#include "diag.h"
#include "jetspin/plugin.h"

/* The keys of [sweep] but the swept section.key ones (for the config
 * reference). */
extern const js_param_decl js_sweep_decl[];
extern const size_t js_sweep_ndecl;

/* Runs every case of the sweep that cfg's [sweep] section describes; a
 * failing case is recorded, not returned. Errors are about the sweep
 * itself (a bad [sweep] section, an uncreatable folder). Collective over
 * world. */
int js_sweep_run(js_config *cfg, js_comm *world, const char *argv0, js_diag *d);

#endif
