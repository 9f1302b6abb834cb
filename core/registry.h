/* core/registry.h - plugin modules and the descriptors they register.
 *
 * The registry belongs to one run. Modules are found in order: the built-in
 * folder next to the executable, every folder of JETSPIN_PLUGIN_PATH
 * (':'-separated), then explicit `load =` files. A module that fails to load
 * is remembered with its reason; it becomes an error only when the config
 * asks for a plugin that is missing.
 */
#ifndef JS_CORE_REGISTRY_H
#define JS_CORE_REGISTRY_H

#include <sys/types.h>

#include "diag.h"
#include "jetspin/plugin.h"

typedef struct js_module {
	char *path;
	void *handle;
	char *failure; /* why it did not load, or NULL */
	int have_id;   /* dev and ino identify the file */
	dev_t dev;
	ino_t ino;
} js_module;

typedef struct js_entry {
	const js_plugin *plugin;
	size_t module; /* index into modules */
} js_entry;

struct js_registry {
	js_module *mod;
	size_t nmod, capmod;
	js_entry *ent;
	size_t nent, capent;
	size_t loading; /* module being initialised */
	js_diag *d;	/* where register_plugin reports */
	const js_host *host;
};

void js_registry_init(js_registry *r, const js_host *host);
void js_registry_free(js_registry *r);

/* Loads one module file; a failure is recorded, and returned if `strict`.
 * A file already loaded (the same path, or the same file by device and
 * inode: a symbolic link, another spelling of the path, a module found on
 * JETSPIN_PLUGIN_PATH and named again by `load =`) is not loaded again. */
int js_registry_load_file(js_registry *r, const char *path, int strict,
			  js_diag *d);

/* Loads every *.so in a folder (a missing folder is not an error). */
int js_registry_load_dir(js_registry *r, const char *dir, js_diag *d);

/* Built-in folder, then JETSPIN_PLUGIN_PATH. */
int js_registry_discover(js_registry *r, const char *argv0, js_diag *d);

/* Finds a plugin by kind and name. On failure sets a message listing the
 * plugins of that kind, the nearest name, and modules that failed to load. */
const js_plugin *js_registry_find(const js_registry *r, js_plugin_kind kind,
				  const char *name, const char *where,
				  js_diag *d);

/* Finds by name alone (any kind), for --describe. */
const js_plugin *js_registry_find_any(const js_registry *r, const char *name);

const char *js_kind_name(js_plugin_kind k);

/* The folder of the running executable (for the built-in plugin folder). */
int js_exe_dir(char *buf, size_t n);

#endif
