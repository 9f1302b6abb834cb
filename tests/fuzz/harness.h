/* tests/fuzz/harness.h - the code path shared by the libFuzzer targets
 * (fuzz_ini.c, fuzz_legacy.c, built with clang by scripts/fuzz.sh) and the
 * regression replay (replay.c, built with the project's compiler as a ctest).
 *
 * One input is read as an INI case file (js_config_read_ini_stream on an
 * in-memory stream) or as a JETSPIN input.dat (js_legacy_read_stream, the
 * same), then validated the way js_run_setup() does it, without touching the
 * file system: [run] and [jet] against core/sections.c's tables, the units,
 * every plugin section bound through the registry and checked against its
 * table, the plugins created and destroyed (outputs only where create() touches
 * neither files nor processes), and for small jets the initial jet and one
 * right-hand-side evaluation. Everything is freed before returning.
 */
#ifndef JS_FUZZ_HARNESS_H
#define JS_FUZZ_HARNESS_H

#include <stddef.h>
#include <stdint.h>

/* Loads the plugin modules of `plugin_dir` once (NULL: the folder named by
 * JETSPIN_FUZZ_PLUGINS, else "plugins" beside the executable). Returns 0,
 * or -1 with a message on stderr. */
int jsf_init(const char *plugin_dir);

/* Unloads the modules (optional: the registry is reachable until exit). */
void jsf_fini(void);

enum { JSF_INI = 0, JSF_LEGACY = 1 };

/* Reads and validates one input of the given format. Returns the js_status
 * of the first failure (JS_OK when the whole set-up passed); when msg is
 * not NULL it receives the message (at most n bytes). */
int jsf_check(const uint8_t *data, size_t size, int format, char *msg,
	      size_t n);

/* Number of plugins the registry holds (a replay asserts it is not 0). */
size_t jsf_nplugins(void);

#endif
