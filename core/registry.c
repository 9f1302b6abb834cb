/* core/registry.c - dlopen, registration, lookup and ABI checks. */
#include "registry.h"

#include <dirent.h>
#include <dlfcn.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "params.h"

#ifndef JS_PLUGIN_RELDIR_INSTALL
#define JS_PLUGIN_RELDIR_INSTALL "../lib/jetspin/plugins"
#endif

static char *dup_str(const char *s)
{
	size_t n = strlen(s) + 1;
	char *p = malloc(n);
	if (p)
		memcpy(p, s, n);
	return p;
}

const char *js_kind_name(js_plugin_kind k)
{
	switch (k) {
	case JS_PLUGIN_FORCE: return "force";
	case JS_PLUGIN_INTEGRATOR: return "integrator";
	case JS_PLUGIN_REMESHER: return "remesher";
	case JS_PLUGIN_NOZZLE: return "nozzle";
	case JS_PLUGIN_COLLECTOR: return "collector";
	case JS_PLUGIN_OUTPUT: return "output";
	default: return "unknown";
	}
}

void js_registry_init(js_registry *r, const js_host *host)
{
	memset(r, 0, sizeof *r);
	r->host = host;
}

void js_registry_free(js_registry *r)
{
	for (size_t i = 0; i < r->nmod; i++) {
		/* Keep the code mapped under sanitizers so their reports can
		 * still name plugin frames; otherwise unload. */
		if (r->mod[i].handle && !getenv("JETSPIN_NO_DLCLOSE"))
			dlclose(r->mod[i].handle);
		free(r->mod[i].path);
		free(r->mod[i].failure);
	}
	free(r->mod);
	free(r->ent);
	memset(r, 0, sizeof *r);
}

static int ops_complete(const js_plugin *p)
{
	if (!p->ops)
		return 0;
	switch (p->kind) {
	case JS_PLUGIN_FORCE: {
		const js_force_ops *o = p->ops;
		return o->create && o->accel && o->destroy;
	}
	case JS_PLUGIN_INTEGRATOR: {
		const js_integrator_ops *o = p->ops;
		return o->create && o->step && o->reset && o->destroy;
	}
	case JS_PLUGIN_NOZZLE: {
		const js_nozzle_ops *o = p->ops;
		return o->create && o->motion && o->destroy;
	}
	case JS_PLUGIN_COLLECTOR: {
		const js_collector_ops *o = p->ops;
		return o->create && o->after_step && o->destroy;
	}
	case JS_PLUGIN_REMESHER: {
		const js_remesher_ops *o = p->ops;
		return o->create && o->before_step && o->destroy;
	}
	case JS_PLUGIN_OUTPUT: {
		const js_output_ops *o = p->ops;
		return o->create && o->write && o->destroy;
	}
	default: return 0;
	}
}

/* js_host.register_plugin: checks a descriptor before accepting it. */
int js_registry_add(js_registry *r, const js_plugin *p);
int js_registry_add(js_registry *r, const js_plugin *p)
{
	const char *mod = r->nmod ? r->mod[r->loading].path : "(built in)";
	if (!p || !p->name || !p->name[0])
		return js_diag_set(r->d, JS_ERR_PLUGIN,
				   "%s: registers a plugin without a name",
				   mod);
	if (p->abi_major < JS_ABI_MAJOR)
		return js_diag_set(
		    r->d, JS_ERR_PLUGIN,
		    "%s: plugin '%s' was built for plugin ABI "
		    "%u.%u, this jetspin has ABI %d.%d: rebuild "
		    "the module against this jetspin's headers "
		    "(ABI %d changed the host table, the units "
		    "and the ops tables; docs/writing-plugins.md, "
		    "\"From ABI 1\")",
		    mod, p->name, p->abi_major, p->abi_minor, JS_ABI_MAJOR,
		    JS_ABI_MINOR, JS_ABI_MAJOR);
	if (p->abi_major != JS_ABI_MAJOR || p->abi_minor > JS_ABI_MINOR)
		return js_diag_set(r->d, JS_ERR_PLUGIN,
				   "%s: plugin '%s' was built for plugin ABI "
				   "%u.%u, this jetspin has ABI %d.%d; rebuild "
				   "the plugin against this jetspin's headers",
				   mod, p->name, p->abi_major, p->abi_minor,
				   JS_ABI_MAJOR, JS_ABI_MINOR);
	if (p->abi_flags != JS_ABI_FLAGS)
		return js_diag_set(
		    r->d, JS_ERR_PLUGIN,
		    "%s: plugin '%s' was built with ABI flags "
		    "0x%x, this jetspin uses 0x%x (floating-point "
		    "precision differs); rebuild the plugin",
		    mod, p->name, p->abi_flags, JS_ABI_FLAGS);
	if (p->kind <= 0 || p->kind >= JS_PLUGIN_KIND_COUNT)
		return js_diag_set(r->d, JS_ERR_PLUGIN,
				   "%s: plugin '%s' has unknown kind %d", mod,
				   p->name, (int)p->kind);
	if (!ops_complete(p))
		return js_diag_set(r->d, JS_ERR_PLUGIN,
				   "%s: plugin '%s' (%s) lacks a mandatory "
				   "operation in its ops table",
				   mod, p->name, js_kind_name(p->kind));
	for (size_t i = 0; i < r->nent; i++)
		if (strcmp(r->ent[i].plugin->name, p->name) == 0)
			return js_diag_set(
			    r->d, JS_ERR_PLUGIN,
			    "%s: plugin name '%s' is already registered by "
			    "%s; two plugins cannot share a name",
			    mod, p->name, r->mod[r->ent[i].module].path);
	if (r->nent == r->capent) {
		size_t cap = r->capent ? 2 * r->capent : 32;
		js_entry *e = realloc(r->ent, cap * sizeof *e);
		if (!e)
			return js_diag_set(r->d, JS_ERR_NOMEM, "out of memory");
		r->ent = e;
		r->capent = cap;
	}
	r->ent[r->nent++] = (js_entry){p, r->loading};
	return JS_OK;
}

static int push_module(js_registry *r, const char *path)
{
	if (r->nmod == r->capmod) {
		size_t cap = r->capmod ? 2 * r->capmod : 32;
		js_module *m = realloc(r->mod, cap * sizeof *m);
		if (!m)
			return -1;
		r->mod = m;
		r->capmod = cap;
	}
	r->mod[r->nmod] = (js_module){.path = dup_str(path)};
	return (int)r->nmod++;
}

int js_registry_load_file(js_registry *r, const char *path, int strict,
			  js_diag *d)
{
	struct stat st;
	int have_id = stat(path, &st) == 0;
	for (size_t i = 0; i < r->nmod; i++)
		if (strcmp(r->mod[i].path, path) == 0 ||
		    (have_id && r->mod[i].have_id &&
		     r->mod[i].dev == st.st_dev && r->mod[i].ino == st.st_ino))
			return JS_OK; /* the same file twice: once is enough */
	int idx = push_module(r, path);
	if (idx < 0)
		return js_diag_set(d, JS_ERR_NOMEM, "out of memory");
	js_module *m = &r->mod[idx];
	m->have_id = have_id;
	m->dev = have_id ? st.st_dev : 0;
	m->ino = have_id ? st.st_ino : 0;
	js_diag local;
	js_diag_clear(&local);
	/* a name without a '/' is a file of the working folder, as documented;
	 * dlopen would search the library path for it instead */
	char here[4200];
	snprintf(here, sizeof here, "%s%s", strchr(path, '/') ? "" : "./",
		 path);
	void *h = dlopen(here, RTLD_NOW | RTLD_LOCAL);
	if (!h) {
		const char *why = dlerror();
		js_diag_set(&local, JS_ERR_PLUGIN, "%s: cannot load: %s", path,
			    why ? why : "unknown error");
	} else {
		m->handle = h;
		js_plugin_init_fn init;
		*(void **)&init = dlsym(h, JS_PLUGIN_INIT_SYMBOL);
		if (!init) {
			js_diag_set(&local, JS_ERR_PLUGIN,
				    "%s: not a jetspin plugin: no '%s' entry "
				    "point (define it with JS_PLUGIN_MODULE)",
				    path, JS_PLUGIN_INIT_SYMBOL);
		} else {
			size_t before = r->nent;
			r->loading = (size_t)idx;
			r->d = &local;
			int rc = init(r->host, r);
			r->d = NULL;
			if (rc != JS_OK && local.status == JS_OK)
				js_diag_set(&local, JS_ERR_PLUGIN,
					    "%s: plugin initialisation failed "
					    "(status %d)",
					    path, rc);
			if (local.status != JS_OK)
				r->nent = before; /* drop what it registered */
		}
	}
	if (local.status != JS_OK) {
		m->failure = dup_str(local.msg);
		if (strict)
			return js_diag_set(d, local.status, "%s", local.msg);
	}
	return JS_OK;
}

static int cmp_str(const void *a, const void *b)
{
	return strcmp(*(char *const *)a, *(char *const *)b);
}

int js_registry_load_dir(js_registry *r, const char *dir, js_diag *d)
{
	DIR *dp = opendir(dir);
	if (!dp)
		return JS_OK;
	char **names = NULL;
	size_t n = 0, cap = 0;
	struct dirent *de;
	while ((de = readdir(dp))) {
		size_t len = strlen(de->d_name);
		if (len < 4 || strcmp(de->d_name + len - 3, ".so") != 0)
			continue;
		if (n == cap) {
			cap = cap ? 2 * cap : 64;
			char **nn = realloc(names, cap * sizeof *nn);
			if (!nn)
				break;
			names = nn;
		}
		size_t pl = strlen(dir) + len + 2;
		names[n] = malloc(pl);
		if (!names[n])
			break;
		snprintf(names[n], pl, "%s/%s", dir, de->d_name);
		n++;
	}
	closedir(dp);
	/* Sorted so that which module wins a name clash does not depend on
	 * the order of directory entries. */
	if (n) /* an empty folder: names is NULL, which qsort may not get */
		qsort(names, n, sizeof *names, cmp_str);
	int rc = JS_OK;
	for (size_t i = 0; i < n; i++) {
		if (rc == JS_OK)
			rc = js_registry_load_file(r, names[i], 0, d);
		free(names[i]);
	}
	free(names);
	return rc;
}

int js_exe_dir(char *buf, size_t n)
{
	ssize_t len = readlink("/proc/self/exe", buf, n - 1);
	if (len <= 0)
		return -1;
	buf[len] = '\0';
	char *slash = strrchr(buf, '/');
	if (slash)
		*slash = '\0';
	return 0;
}

int js_registry_discover(js_registry *r, const char *argv0, js_diag *d)
{
	char dir[PATH_MAX], path[PATH_MAX + 64];
	if (js_exe_dir(dir, sizeof dir) == 0) {
		/* build tree: build/jetspin + build/plugins/ */
		snprintf(path, sizeof path, "%s/plugins", dir);
		if (js_registry_load_dir(r, path, d) != JS_OK)
			return d->status;
		snprintf(path, sizeof path, "%s/%s", dir,
			 JS_PLUGIN_RELDIR_INSTALL);
		if (js_registry_load_dir(r, path, d) != JS_OK)
			return d->status;
	}
	const char *env = getenv("JETSPIN_PLUGIN_PATH");
	if (env && *env) {
		char *copy = dup_str(env), *save = NULL;
		if (!copy)
			return js_diag_set(d, JS_ERR_NOMEM, "out of memory");
		for (char *tok = strtok_r(copy, ":", &save); tok;
		     tok = strtok_r(NULL, ":", &save)) {
			size_t len = strlen(tok);
			int rc = (len > 3 && strcmp(tok + len - 3, ".so") == 0)
				     ? js_registry_load_file(r, tok, 0, d)
				     : js_registry_load_dir(r, tok, d);
			if (rc != JS_OK) {
				free(copy);
				return rc;
			}
		}
		free(copy);
	}
	(void)argv0;
	return JS_OK;
}

const js_plugin *js_registry_find_any(const js_registry *r, const char *name)
{
	for (size_t i = 0; i < r->nent; i++)
		if (strcmp(r->ent[i].plugin->name, name) == 0)
			return r->ent[i].plugin;
	return NULL;
}

const js_plugin *js_registry_find(const js_registry *r, js_plugin_kind kind,
				  const char *name, const char *where,
				  js_diag *d)
{
	const js_plugin *any = js_registry_find_any(r, name);
	if (any && any->kind == kind)
		return any;
	if (any)
		js_diag_set(d, JS_ERR_CONFIG,
			    "%s: plugin '%s' is a %s plugin, not a %s plugin",
			    where, name, js_kind_name(any->kind),
			    js_kind_name(kind));
	else
		js_diag_set(d, JS_ERR_CONFIG, "%s: no %s plugin named '%s'",
			    where, js_kind_name(kind), name);
	size_t best = (size_t)-1;
	const char *near = NULL;
	js_diag_append(d, "; %s plugins:", js_kind_name(kind));
	for (size_t i = 0; i < r->nent; i++) {
		if (r->ent[i].plugin->kind != kind)
			continue;
		js_diag_append(d, " %s", r->ent[i].plugin->name);
		size_t dist = js_edit_distance(name, r->ent[i].plugin->name);
		if (dist < best) {
			best = dist;
			near = r->ent[i].plugin->name;
		}
	}
	if (near && best <= 4)
		js_diag_append(d, "; did you mean '%s'?", near);
	for (size_t i = 0; i < r->nmod; i++)
		if (r->mod[i].failure)
			js_diag_append(d, "\n  (not loaded: %s)",
				       r->mod[i].failure);
	return NULL;
}
