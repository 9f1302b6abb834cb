/* A plugin built for ABI 1.1, the ABI before plugin-owned bead state: its
 * descriptor is laid out as ABI 2's (the fields the loader reads first are
 * the same), and the loader must refuse it with what to rebuild. */
#include <jetspin/jetspin.h>

static const js_plugin plugin = {
    .abi_major = 1,
    .abi_minor = 1,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_FORCE,
    .name = "old_force",
    .version = "1.0",
    .summary = "built for ABI 1.1",
};

JS_PLUGIN_MODULE(&plugin)
