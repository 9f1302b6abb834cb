/* jetspin/testkit.h - the plugin test kit: a real run context for a
 * plugin's unit test, without a mock host.
 *
 * The kit is a library (libjetspin_testkit, CMake target jetspin::testkit,
 * pkg-config jetspin-testkit) that carries jetspin's own core: the units are
 * computed from [jet] by the core's code, plugins are loaded and checked by
 * the core's registry, their sections validated against their declared
 * tables by the core's parameter code, instances get the core's js_host
 * table, and js_eval (roles, masks, Coulomb charges qc, geometry) is built by
 * the same function the core's right-hand side uses. A test therefore sees
 * exactly what a plugin sees in a run, and follows the core when it changes.
 *
 *   js_tk *tk;
 *   if (js_tk_create(&tk, "[run]\nmodel = 3d\n" JS_TK_DEMO_JET
 *                         "[force.wind]\nplugin = cross_wind\nwind = 150\n")
 *       || js_tk_load(tk, "./cross_wind.so")
 *       || js_tk_plugin(tk, "force.wind", NULL, &wind)
 *       || js_tk_chain_straight(tk, 5, 0.0))
 *           fail(js_tk_error(tk));
 *   js_tk_accel(tk, wind, 0, 5, f);   // f: js_tk_size(tk) doubles
 *   js_tk_free(tk);
 *
 * Conventions of every function below:
 * - Units: everything handed in or out is dimensionless (jetspin/units.h)
 *   unless a name says _cgs; config text is CGS, as in a config file.
 * - Errors: functions returning int give JS_OK or a negative js_status and
 *   then js_tk_error() says why (the core's message, or the plugin's own
 *   host->error() message). Each such call clears the previous message.
 *   Nothing here exits or aborts.
 * - Ownership: the kit owns everything it returns (js_eval, js_jet,
 *   instances, strings); pointers stay valid until the next call that
 *   changes the chain (js_tk_chain*, js_tk_chain_changed) or, for
 *   instances, until js_tk_drop() or js_tk_free(). Arrays passed in are
 *   the caller's and are not kept.
 * - One kit is one serial run (rank 0 of 1); it is not thread safe, and
 *   separate kits are independent.
 */
#ifndef JETSPIN_TESTKIT_H
#define JETSPIN_TESTKIT_H

#include <stdio.h>

#include "jetspin/jetspin.h"

#ifdef __cplusplus
extern "C" {
#endif

#if defined(__GNUC__)
#define JS_TK_API __attribute__((visibility("default")))
#else
#define JS_TK_API
#endif

typedef struct js_tk js_tk;

/* [jet] of configs/demo.ini (a PVP jet: a0 = 50 um, 9 kV over 16 cm),
 * for tests that need some jet rather than a particular one. */
#define JS_TK_DEMO_JET                                                         \
	"[jet]\n"                                                              \
	"initial_length = 0.02\n"                                              \
	"points = 1\n"                                                         \
	"nozzle_radius = 0.005\n"                                              \
	"nozzle_velocity = 0.282942121\n"                                      \
	"density_mass = 0.839253525\n"                                         \
	"density_charge = 44000\n"                                             \
	"viscosity = 20\n"                                                     \
	"elastic_modulus = 50000\n"                                            \
	"collector_distance = 16\n"

/* ---- the run context ----------------------------------------------------- */

/* Makes a kit from INI text, as a config file would be written: [jet] is
 * mandatory (every key jetspin --describe jet lists as mandatory), [run] is
 * optional (model defaults to 3d; final_time and timestep, unused by the
 * kit, default to 1 s); any other section is kept for js_tk_plugin().
 * Computes the units from [jet] with the core's code. The chain is empty
 * until a js_tk_chain* call. On failure *out is still a kit (or NULL when
 * out of memory) whose js_tk_error() says why; free it with js_tk_free(). */
JS_TK_API int js_tk_create(js_tk **out, const char *ini);

/* Frees the kit, its instances (destroy ops), its modules and its chain.
 * NULL is allowed. */
JS_TK_API void js_tk_free(js_tk *tk);

/* Why the last call failed ("" after a success). Owned by the kit. */
JS_TK_API const char *js_tk_error(const js_tk *tk);

/* The units of the run (CGS inputs, scales, groups), owned by the kit. */
JS_TK_API const js_units *js_tk_units(const js_tk *tk);

/* 1 or 3: run.model of the text. */
JS_TK_API int js_tk_dim(const js_tk *tk);

/* Where plugins' host->info and host->warn lines go; NULL (the default)
 * drops them. The stream stays the caller's. */
JS_TK_API void js_tk_set_log(js_tk *tk, FILE *log);

/* The host table the kit's instances get (the core's own), for a test that
 * calls an op of its own accord. */
JS_TK_API const js_host *js_tk_host(const js_tk *tk);

/* The dimensionless group NAME a plugin reported with host->report_group
 * (the last one of that name): returns 1 and sets *value (and *reneker
 * when not NULL; NaN if it has no Reneker form), or 0 if none was. */
JS_TK_API int js_tk_group(const js_tk *tk, const char *name, double *value,
			  double *reneker);

/* ---- plugins ---------------------------------------------------------------
 */

/* Loads a plugin module (a .so path, given to dlopen as written) and
 * registers its descriptors. The core's checks apply: ABI, ops table,
 * names used twice. The same path twice loads once. */
JS_TK_API int js_tk_load(js_tk *tk, const char *path);

/* Registers a descriptor compiled into the test itself. The descriptor must
 * outlive the kit. */
JS_TK_API int js_tk_add(js_tk *tk, const js_plugin *plugin);

/* Creates an instance from config section SECTION ("force.wind",
 * "field", "nozzle", ...): the plugin is the one the section's `plugin =`
 * key names or, as in a run, the section's default. PARAMS (NULL for none)
 * are more lines of that section, "key = value" separated by newlines;
 * they replace values of the same key given to js_tk_create() and stay in
 * the kit's config for later instances of the section. The section is
 * validated against the plugin's declared table (unknown keys, types,
 * ranges, mandatory keys) and create() is called with the core's host. A
 * force joins the forces js_tk_rhs() sums and adds its JS_NEED_* to the
 * geometry; a nozzle becomes the run's nozzle (its motion and blocked
 * charge enter js_tk_rhs and js_tk_eval); other kinds are only created.
 * At most one nozzle, collector, remesher and integrator at a time.
 * *inst is owned by the kit. */
JS_TK_API int js_tk_plugin(js_tk *tk, const char *section, const char *params,
			   js_ctx **inst);

/* Destroys an instance and removes it from the run. */
JS_TK_API void js_tk_drop(js_tk *tk, js_ctx *inst);

/* The instance's state (create()'s *self) and descriptor. */
JS_TK_API void *js_tk_self(const js_ctx *inst);
JS_TK_API const js_plugin *js_tk_descriptor(const js_ctx *inst);

/* ---- the chain
 * --------------------------------------------------------------- */

/* n beads (n >= 2; bead n-1 is the nozzle) of the undeformed jet, all at
 * rest at x = y = z = 0 with zero stress: m = q = 1, vol = V0/L0^3, none
 * frozen, none blocked, t = 0. Set positions and the rest through
 * js_tk_jet(). */
JS_TK_API int js_tk_chain(js_tk *tk, size_t n);

/* n beads from given values: STATE is a packed state of n beads (ncomp * n
 * doubles laid out as jet.h says: x, vx, st in 1-D; x, y, z, vx, vy, vz, st
 * in 3-D), VOL the n element volumes; NULL for either keeps the defaults of
 * js_tk_chain(). Both are copied. */
JS_TK_API int js_tk_chain_state(js_tk *tk, size_t n, const double *state,
				const double *vol);

/* The initial jet of a run with this [jet] (the core's own: the nozzle at
 * x = 0, beads every l_step along +x, nozzle velocity and stress). */
JS_TK_API int js_tk_chain_initial(js_tk *tk);

/* n beads on the x axis, the nozzle at 0, bead i at (n-1-i) * spacing
 * (internal length; spacing <= 0: l_step/L0), at rest, zero stress. */
JS_TK_API int js_tk_chain_straight(js_tk *tk, size_t n, double spacing);

/* 3-D only: n beads on a helix about the x axis, bead i at
 * (pitch s, radius cos s, radius sin s) with s = step (n-1-i), at rest.
 * pitch is the advance along x per radian. */
JS_TK_API int js_tk_chain_helix(js_tk *tk, size_t n, double radius,
				double pitch, double step);

/* The chain itself: write positions, velocities, stresses (the packed
 * state, js_jet_view()), masses, charges, volumes, frozen flags, the
 * blocked index and the time t (the stage time of evaluations). NULL
 * before the first js_tk_chain* call. */
JS_TK_API js_jet *js_tk_jet(js_tk *tk);

/* Call after changing n, frozen or blocked through js_tk_jet(): roles and
 * masks are recomputed and js_eval.chain moves on, as after an event of a
 * run. Changes of the state alone need no call. */
JS_TK_API int js_tk_chain_changed(js_tk *tk);

/* Holds bead n-2 at the nozzle (the blocked bead of an insertion). */
JS_TK_API int js_tk_block(js_tk *tk);

/* ---- evaluations
 * --------------------------------------------------------------- */

/* Geometry a test wants beyond what the created forces declared
 * (JS_NEED_*), e.g. curvature without a surface-tension force. */
JS_TK_API void js_tk_needs(js_tk *tk, unsigned needs);

/* The js_eval of the chain's current state at its time jet->t, built by the
 * core (roles, free mask, qc, geometry for the needs). *ev stays valid
 * until the next evaluation or chain change. */
JS_TK_API int js_tk_eval(js_tk *tk, const js_eval **ev);

/* Number of doubles of a derivative: ncomp * n. */
JS_TK_API size_t js_tk_size(const js_tk *tk);

/* Calls INST's accel for rows [lo, hi) on a fresh js_tk_eval(). It ADDS to
 * f (js_tk_size() doubles, packed like the state, not cleared: fill it
 * with a sentinel to see what is written). Returns the op's status. */
JS_TK_API int js_tk_accel(js_tk *tk, js_ctx *inst, size_t lo, size_t hi,
			  double *f);

/* Calls INST's noise op for rows [lo, hi): writes amplitudes into b (n
 * doubles, not cleared). JS_ERR_PLUGIN if INST has no noise op. */
JS_TK_API int js_tk_noise(js_tk *tk, js_ctx *inst, size_t lo, size_t hi,
			  double *b);

/* The whole derivative as the core's right-hand side computes it: dx/dt =
 * v, every created force, frozen/blocked/nozzle rows cleared, the nozzle's
 * motion, after_accel ops. f: js_tk_size() doubles, overwritten. */
JS_TK_API int js_tk_rhs(js_tk *tk, double *f);

/* The core's noise amplitudes of every stochastic force (summed in
 * variance), per state entry: js_tk_size() doubles, overwritten. */
JS_TK_API int js_tk_noise_rhs(js_tk *tk, double *b);

#ifdef __cplusplus
}
#endif
#endif
