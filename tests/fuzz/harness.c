/* tests/fuzz/harness.c - one input through the readers and the validation
 * of js_run_setup(), without files, processes or a simulation.
 *
 * The sequence follows core/run.c (js_run_setup) step by step (keep the two
 * in step when js_run_setup gains a check); the pieces
 * that are static there (the section kinds, bind_section, the time checks)
 * are repeated here in a few lines. What differs, on purpose:
 *  - the registry is loaded once per process and lent to every input;
 *  - run.load is not followed (an input must not dlopen arbitrary files);
 *  - run.output_dir is neither created nor probed;
 *  - outputs whose create() starts a process (plot: gnuplot) are validated
 *    against their table but not created;
 *  - the initial jet (and one right-hand side) is built only for small jets,
 *    so that `points = 1e9` tests the validation, not the allocator.
 */
#define _GNU_SOURCE
#include "harness.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "jetcore.h"
#include "legacy.h"
#include "run.h"
#include "sections.h"

#define JSF_MAX_BEADS 64

static js_registry g_reg;
static int g_ready;
static FILE *g_null;   /* legacy warnings go through the real code path */
static js_comm g_comm; /* one communicator (MPI is initialised once) */

int jsf_init(const char *plugin_dir)
{
	if (g_ready)
		return 0;
	char dir[PATH_MAX];
	if (!plugin_dir)
		plugin_dir = getenv("JETSPIN_FUZZ_PLUGINS");
	if (!plugin_dir) {
		if (js_exe_dir(dir, sizeof dir - 16) != 0) {
			fprintf(stderr, "jsf: cannot find the executable\n");
			return -1;
		}
		strcat(dir, "/plugins");
		plugin_dir = dir;
	}
	js_registry_init(&g_reg, &js_host_table);
	js_diag d;
	js_diag_clear(&d);
	if (js_registry_load_dir(&g_reg, plugin_dir, &d) != JS_OK) {
		fprintf(stderr, "jsf: %s\n", d.msg);
		return -1;
	}
	if (g_reg.nent == 0) {
		fprintf(stderr, "jsf: no plugin found in %s\n", plugin_dir);
		return -1;
	}
	for (size_t i = 0; i < g_reg.nmod; i++)
		if (g_reg.mod[i].failure)
			fprintf(stderr, "jsf: warning: %s\n",
				g_reg.mod[i].failure);
	g_null = fopen("/dev/null", "w");
	if (js_comm_init(&g_comm, NULL, NULL) != 0) {
		fprintf(stderr, "jsf: cannot start the communication layer\n");
		return -1;
	}
	g_ready = 1;
	return 0;
}

void jsf_fini(void)
{
	if (!g_ready)
		return;
	js_registry_free(&g_reg);
	if (g_null)
		fclose(g_null);
	g_null = NULL;
	js_comm_finalize(&g_comm);
	g_ready = 0;
}

size_t jsf_nplugins(void)
{
	return g_reg.nent;
}

/* ---- core/run.c, repeated: binding and creation (the section table is
 * core/sections.c's js_section_kind) ------------------------------------- */

static int bind_section(js_run *r, const char *sec, js_ctx **out)
{
	js_diag *d = r->d;
	const js_section_kind_t *sk = js_section_kind(sec);
	const js_cfg_section *cs = js_config_find_section(&r->cfg, sec);
	char where[512];
	snprintf(where, sizeof where, "%s:%d: [%s]", cs ? cs->file : "(config)",
		 cs ? cs->line : 0, sec);
	js_cfg_entry *pe = js_config_find(&r->cfg, sec, "plugin");
	const char *name;
	if (pe) {
		name = pe->value;
		snprintf(where, sizeof where, "%s:%d: %s.plugin", pe->file,
			 pe->line, sec);
	} else if (sk->mandatory_plugin) {
		return js_diag_set(d, JS_ERR_CONFIG,
				   "%s: missing mandatory value: plugin",
				   where);
	} else {
		name = sk->def ? sk->def : sec + strlen(sk->name);
	}
	const js_plugin *p =
	    js_registry_find(&r->reg, sk->kind, name, where, d);
	if (!p)
		return JS_ERR_CONFIG;
	js_ctx *c = calloc(1, sizeof *c);
	if (!c)
		return js_diag_set(d, JS_ERR_NOMEM, "out of memory");
	c->run = r;
	c->plugin = p;
	size_t len = strlen(sec) + 1;
	c->section = malloc(len);
	if (c->section)
		memcpy(c->section, sec, len);
	static const char *const skip[] = {"plugin", NULL};
	if (!c->section ||
	    js_params_build(&c->params, &r->cfg, sec, p->params, p->nparams,
			    skip, &r->units, d) != JS_OK) {
		free(c->section);
		free(c);
		return d->status ? d->status : JS_ERR_NOMEM;
	}
	*out = c;
	return JS_OK;
}

typedef int (*create_fn)(const js_host *, js_ctx *, const js_params *, void **);

static create_fn create_of(const js_plugin *p)
{
	switch (p->kind) {
	case JS_PLUGIN_FORCE: return ((const js_force_ops *)p->ops)->create;
	case JS_PLUGIN_INTEGRATOR:
		return ((const js_integrator_ops *)p->ops)->create;
	case JS_PLUGIN_NOZZLE: return ((const js_nozzle_ops *)p->ops)->create;
	case JS_PLUGIN_COLLECTOR:
		return ((const js_collector_ops *)p->ops)->create;
	case JS_PLUGIN_REMESHER:
		return ((const js_remesher_ops *)p->ops)->create;
	case JS_PLUGIN_OUTPUT: return ((const js_output_ops *)p->ops)->create;
	default: return NULL;
	}
}

static int create_ctx(js_run *r, js_ctx *c)
{
	create_fn fn = create_of(c->plugin);
	int rc =
	    fn ? fn(js_host_for_kind(c->plugin->kind), c, c->params, &c->self)
	       : JS_ERR;
	if (rc != JS_OK && r->d->status == JS_OK)
		js_diag_set(r->d, rc,
			    "[%s] %s: could not be created (status %d)",
			    c->section, c->plugin->name, rc);
	return rc == JS_OK ? JS_OK : r->d->status;
}

/* Outputs whose create() neither writes nor starts anything. */
static int output_safe(const js_plugin *p)
{
	static const char *const ok[] = {"log",	   "statdat",	 "xyz",
					 "frames", "checkpoint", "extxyz",
					 "vtk",	   "pdb"};
	for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++)
		if (strcmp(p->name, ok[i]) == 0)
			return 1;
	return 0;
}

static int setup_time(js_run *r)
{
	js_diag *d = r->d;
	const js_value *dt = js_params_get(r->run_p, "timestep");
	const js_value *te = js_params_get(r->run_p, "final_time");
	const js_value *pt = js_params_get(r->run_p, "print_time");
	if (dt->d > te->d)
		return js_diag_set(d, JS_ERR_CONFIG, "%s:%d: run.timestep",
				   dt->file, dt->line);
	if (te->d / dt->d > 1e15)
		return js_diag_set(d, JS_ERR_CONFIG, "%s:%d: run.final_time",
				   te->file, te->line);
	if (pt->set && pt->d > te->d)
		return js_diag_set(d, JS_ERR_CONFIG, "%s:%d: run.print_time",
				   pt->file, pt->line);
	double ptime = pt->set ? pt->d : fmin(1000.0 * dt->d, te->d);
	if (pt->set && pt->d < dt->d)
		return js_diag_set(d, JS_ERR_CONFIG, "%s:%d: run.print_time",
				   pt->file, pt->line);
	r->dt = dt->d / r->units.t0;
	r->t_end = te->d / r->units.t0;
	r->nsteps = (long long)ceil(te->d / dt->d * (1.0 - 1e-12));
	r->print_every = llround(ptime / dt->d);
	if (r->print_every < 1)
		r->print_every = 1;
	r->print_time = (double)r->print_every * r->dt;
	return JS_OK;
}

static int push_ctx(js_ctx ***list, size_t *n, js_ctx *c)
{
	js_ctx **l = realloc(*list, (*n + 1) * sizeof *l);
	if (!l)
		return JS_ERR_NOMEM;
	*list = l;
	l[(*n)++] = c;
	return JS_OK;
}

/* js_run_setup() minus files; the caller frees r with js_run_free(). */
static int setup(js_run *r)
{
	js_diag *d = r->d;
	if (js_params_build(&r->run_p, &r->cfg, "run", js_run_decl,
			    js_run_ndecl, NULL, NULL, d) != JS_OK ||
	    js_params_build(&r->jet_p, &r->cfg, "jet", js_jet_decl,
			    js_jet_ndecl, NULL, NULL, d) != JS_OK)
		return d->status;
	r->dim =
	    strcmp(js_params_get(r->run_p, "model")->str, "1d") == 0 ? 1 : 3;
	r->seed = (unsigned long)js_params_get(r->run_p, "seed")->i;
	r->check_ranks =
	    (unsigned long long)js_params_get(r->run_p, "check_ranks")->i;
	if (js_units_from_jet(r, d) != JS_OK)
		return d->status;
	js_params_rescale(r->run_p, &r->units);
	js_params_rescale(r->jet_p, &r->units);
	if (setup_time(r) != JS_OK || js_run_setup_air(r) != JS_OK ||
	    js_nozzle_array_setup(r) != JS_OK)
		return d->status;
	/* run.output_dir: a name only; nothing is created */
	const char *dir = js_params_get(r->run_p, "output_dir")->str;
	size_t dl = strlen(dir) + 1;
	r->output_dir = malloc(dl);
	if (!r->output_dir)
		return js_diag_set(d, JS_ERR_NOMEM, "out of memory");
	memcpy(r->output_dir, dir, dl);

	for (size_t s = 0; s < r->cfg.nsec; s++) {
		const char *name = r->cfg.sec[s].name;
		if (!strcmp(name, "run") || !strcmp(name, "jet") ||
		    !strcmp(name, "air") || !strcmp(name, "sweep") ||
		    !strcmp(name, "nozzle_array") || js_section_kind(name))
			continue;
		(void)js_edit_distance(name, "output.NAME");
		return js_diag_set(
		    d, JS_ERR_CONFIG, "%s:%d: [%s]: unknown section",
		    r->cfg.sec[s].file, r->cfg.sec[s].line, name);
	}
	int have_nozzle = 0;
	for (size_t s = 0; s < r->cfg.nsec; s++) {
		const char *name = r->cfg.sec[s].name;
		const js_section_kind_t *sk = js_section_kind(name);
		if (!sk)
			continue;
		js_ctx *c = NULL;
		if (bind_section(r, name, &c) != JS_OK)
			return d->status;
		int rc = JS_OK;
		switch (sk->kind) {
		case JS_PLUGIN_FORCE:
			rc = push_ctx(&r->forces, &r->nforces, c);
			break;
		/* a repeated singleton section cannot reach here (a section
		 * is declared once), but keep the old one freed if it did */
		case JS_PLUGIN_INTEGRATOR:
			if (r->integrator)
				abort();
			r->integrator = c;
			break;
		case JS_PLUGIN_NOZZLE:
			if (r->nozzle)
				abort();
			r->nozzle = c;
			have_nozzle = 1;
			break;
		case JS_PLUGIN_COLLECTOR:
			if (r->collector)
				abort();
			r->collector = c;
			break;
		case JS_PLUGIN_REMESHER:
			if (r->remesher)
				abort();
			r->remesher = c;
			break;
		case JS_PLUGIN_OUTPUT:
			rc = push_ctx(&r->outputs, &r->noutputs, c);
			break;
		default: break;
		}
		if (rc != JS_OK) {
			js_params_free(c->params);
			free(c->section);
			free(c);
			return js_diag_set(d, JS_ERR_NOMEM, "out of memory");
		}
	}
	if (!r->integrator)
		return js_diag_set(d, JS_ERR_CONFIG,
				   "missing mandatory section [integrator]");
	if (!have_nozzle && bind_section(r, "nozzle", &r->nozzle) != JS_OK)
		return d->status;
	/* as run.c: every per-bead component and derived quantity is known
	 * before the first create() */
	if (js_beads_collect(r, r->outputs, r->noutputs) != JS_OK)
		return d->status;

	for (size_t k = 0; k < r->nforces; k++) {
		if (create_ctx(r, r->forces[k]) != JS_OK)
			return d->status;
		const js_force_ops *fo = r->forces[k]->plugin->ops;
		r->needs |= fo->needs;
		if (fo->after_accel)
			r->after_accel = 1;
	}
	js_ctx *seq[] = {r->nozzle, r->collector, r->remesher, r->integrator};
	for (size_t k = 0; k < 4; k++)
		if (seq[k] && create_ctx(r, seq[k]) != JS_OK)
			return d->status;
	const js_integrator_ops *io = r->integrator->plugin->ops;
	for (size_t k = 0; k < r->nforces; k++) {
		const js_force_ops *fo = r->forces[k]->plugin->ops;
		if (fo->noise && !(io->flags & JS_INT_STOCHASTIC))
			return js_diag_set(d, JS_ERR_CONFIG,
					   "[%s]: random force, deterministic "
					   "integrator",
					   r->forces[k]->section);
	}
	if (r->n0 <= JSF_MAX_BEADS) {
		if (js_initial_jet(r, d) != JS_OK)
			return d->status;
		js_nozzle_array_place(r, &r->jet, r->nozzle->site);
		const js_nozzle_ops *no = r->nozzle->plugin->ops;
		if (no->init && no->init(r->nozzle->self, &r->jet) != JS_OK)
			return d->status ? d->status : JS_ERR;
		if (js_system_init(&r->sys, r) != JS_OK)
			return js_diag_set(d, JS_ERR_NOMEM, "out of memory");
		double *f = calloc(r->sys.size ? r->sys.size : 1, sizeof *f);
		if (!f)
			return js_diag_set(d, JS_ERR_NOMEM, "out of memory");
		int rc = js_system_rhs(&r->sys, 0.0, r->jet.state, f);
		free(f);
		if (rc != JS_OK)
			return d->status ? d->status : rc;
	}
	for (size_t k = 0; k < r->noutputs; k++) {
		const js_value *every =
		    js_params_get(r->outputs[k]->params, "every");
		if (every && every->set) {
			r->outputs[k]->every = every->d / r->units.t0;
			if (r->outputs[k]->every < r->dt * (1.0 - 1e-9))
				return js_diag_set(d, JS_ERR_CONFIG,
						   "%s:%d: %s.every",
						   every->file, every->line,
						   r->outputs[k]->section);
		}
	}
	for (size_t a = 0; a < r->noutputs; a++)
		for (size_t b = a + 1; b < r->noutputs; b++) {
			const js_value *fa =
			    js_params_get(r->outputs[a]->params, "file");
			const js_value *fb =
			    js_params_get(r->outputs[b]->params, "file");
			if (fa && fb && fa->set && fb->set && fa->str &&
			    fb->str && !strcmp(fa->str, fb->str))
				return js_diag_set(d, JS_ERR_CONFIG,
						   "%s.file: two outputs, one "
						   "file",
						   r->outputs[b]->section);
		}
	for (size_t k = 0; k < r->noutputs; k++)
		if (output_safe(r->outputs[k]->plugin) &&
		    create_ctx(r, r->outputs[k]) != JS_OK)
			return d->status;
	return JS_OK;
}

/* ---- one input --------------------------------------------------------------
 */

static int read_input(js_run *r, const uint8_t *data, size_t size, int format)
{
	js_diag *d = r->d;
	/* both readers on an in-memory stream: a file per input (a memfd
	 * written, truncated, stat'ed and opened by path) was a sixth of
	 * fuzz_legacy's time in system calls */
	static char empty[1];
	FILE *fp =
	    size ? fmemopen((void *)data, size, "r") : fmemopen(empty, 1, "r");
	if (!fp)
		abort();
	if (!size)
		(void)fgetc(fp); /* at the end: an empty file */
	int rc =
	    format == JSF_LEGACY
		? js_legacy_read_stream(&r->cfg, fp, "input.dat", g_null, d)
		: js_config_read_ini_stream(&r->cfg, fp, "fuzz.ini", d);
	fclose(fp);
	return rc;
}

int jsf_check(const uint8_t *data, size_t size, int format, char *msg, size_t n)
{
	if (!g_ready && jsf_init(NULL) != 0)
		abort();
	js_run *r = calloc(1, sizeof *r);
	if (!r)
		abort();
	js_diag d;
	js_diag_clear(&d);
	r->d = &d;
	r->comm = g_comm; /* lent, like the registry */
	js_config_init(&r->cfg);
	r->reg = g_reg; /* lent: not freed with the run */
	int rc = read_input(r, data, size, format);
	if (rc == JS_OK)
		rc = setup(r);
	if (rc == JS_OK && d.status != JS_OK)
		abort(); /* a message was set but success returned */
	if (rc != JS_OK && d.msg[0] == '\0')
		abort(); /* a failure without a message */
	memset(&r->reg, 0, sizeof r->reg);
	js_run_free(r);
	free(r);
	if (msg && n)
		snprintf(msg, n, "%s", d.msg);
	return rc;
}
