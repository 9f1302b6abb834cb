/* core/run.c - from a config tree to a ready run: sections checked against
 * their declared tables, plugins created in a fixed order, units and the
 * initial jet computed. Outputs are created last, so a config error leaves
 * no file behind.
 */
#include "run.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "jetcore.h"
#include "sections.h"

static char *dup_str(const char *s)
{
	size_t n = strlen(s) + 1;
	char *p = malloc(n);
	if (p)
		memcpy(p, s, n);
	return p;
}

static int mkdir_p(const char *path)
{
	char buf[4096];
	snprintf(buf, sizeof buf, "%s", path);
	for (char *p = buf + 1; *p; p++) {
		if (*p != '/')
			continue;
		*p = '\0';
		if (mkdir(buf, 0777) != 0 && errno != EEXIST)
			return -1;
		*p = '/';
	}
	if (mkdir(buf, 0777) != 0 && errno != EEXIST)
		return -1;
	return 0;
}

/* Binds one section to a plugin and validates its keys (no create yet). */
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
				   "%s: missing mandatory value: plugin = "
				   "<name of a %s plugin>",
				   where, js_kind_name(sk->kind));
	} else {
		name = sk->def ? sk->def : sec + strlen(sk->name);
	}
	const js_plugin *p = js_registry_find(&r->reg, sk->kind, name, where, d);
	if (!p)
		return JS_ERR_CONFIG;
	js_ctx *c = calloc(1, sizeof *c);
	if (!c)
		return js_diag_set(d, JS_ERR_NOMEM, "out of memory");
	c->run = r;
	c->plugin = p;
	c->section = dup_str(sec);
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

static void free_ctx(js_ctx *c)
{
	if (!c)
		return;
	if (c->self) {
		switch (c->plugin->kind) {
		case JS_PLUGIN_FORCE:
			((const js_force_ops *)c->plugin->ops)->destroy(c->self);
			break;
		case JS_PLUGIN_INTEGRATOR:
			((const js_integrator_ops *)c->plugin->ops)
				->destroy(c->self);
			break;
		case JS_PLUGIN_NOZZLE:
			((const js_nozzle_ops *)c->plugin->ops)->destroy(c->self);
			break;
		case JS_PLUGIN_COLLECTOR:
			((const js_collector_ops *)c->plugin->ops)
				->destroy(c->self);
			break;
		case JS_PLUGIN_REMESHER:
			((const js_remesher_ops *)c->plugin->ops)
				->destroy(c->self);
			break;
		case JS_PLUGIN_OUTPUT:
			((const js_output_ops *)c->plugin->ops)->destroy(c->self);
			break;
		default: break;
		}
	}
	js_params_free(c->params);
	js_tile_plan_free(c->tiles);
	free(c->section);
	free(c);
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

/* Runs a plugin's create(); a failure without a message gets one. */
static int create_ctx(js_run *r, js_ctx *c)
{
	typedef int (*create_fn)(const js_host *, js_ctx *, const js_params *,
				 void **);
	create_fn fn = NULL;
	switch (c->plugin->kind) {
	case JS_PLUGIN_FORCE:
		fn = ((const js_force_ops *)c->plugin->ops)->create;
		break;
	case JS_PLUGIN_INTEGRATOR:
		fn = ((const js_integrator_ops *)c->plugin->ops)->create;
		break;
	case JS_PLUGIN_NOZZLE:
		fn = ((const js_nozzle_ops *)c->plugin->ops)->create;
		break;
	case JS_PLUGIN_COLLECTOR:
		fn = ((const js_collector_ops *)c->plugin->ops)->create;
		break;
	case JS_PLUGIN_REMESHER:
		fn = ((const js_remesher_ops *)c->plugin->ops)->create;
		break;
	case JS_PLUGIN_OUTPUT:
		fn = ((const js_output_ops *)c->plugin->ops)->create;
		break;
	default: break;
	}
	int rc = fn ? fn(&js_host_table, c, c->params, &c->self) : JS_ERR;
	if (rc != JS_OK && r->d->status == JS_OK)
		js_diag_set(r->d, rc, "[%s] %s: could not be created (status %d)",
			    c->section, c->plugin->name, rc);
	return rc == JS_OK ? JS_OK : r->d->status;
}

static int setup_time(js_run *r)
{
	js_diag *d = r->d;
	const js_value *dt = js_params_get(r->run_p, "timestep");
	const js_value *te = js_params_get(r->run_p, "final_time");
	const js_value *pt = js_params_get(r->run_p, "print_time");
	double t0 = r->units.t0;
	if (dt->d > te->d)
		return js_diag_set(d, JS_ERR_CONFIG,
				   "%s:%d: run.timestep: %g s is longer than "
				   "final_time %g s; expected timestep <= "
				   "final_time",
				   dt->file, dt->line, dt->d, te->d);
	if (te->d / dt->d > 1e15)
		return js_diag_set(d, JS_ERR_CONFIG,
				   "%s:%d: run.final_time: %g s is more than 1e15 "
				   "steps of %g s; expected a shorter run, a longer "
				   "timestep or an adaptive integrator",
				   te->file, te->line, te->d, dt->d);
	if (pt->set && pt->d > te->d)
		return js_diag_set(d, JS_ERR_CONFIG,
				   "%s:%d: run.print_time: %g s is longer than "
				   "final_time %g s; expected print_time <= "
				   "final_time",
				   pt->file, pt->line, pt->d, te->d);
	double ptime = pt->set ? pt->d : fmin(1000.0 * dt->d, te->d);
	if (pt->set && pt->d < dt->d)
		return js_diag_set(d, JS_ERR_CONFIG,
				   "%s:%d: run.print_time: %g s is shorter than "
				   "the timestep %g s; expected print_time >= "
				   "timestep",
				   pt->file, pt->line, pt->d, dt->d);
	r->dt = dt->d / t0;
	r->t_end = te->d / t0;
	/* whole steps, the last one shortened to end exactly at final_time
	 * when final_time is not a multiple of the step */
	r->nsteps = (long long)ceil(te->d / dt->d * (1.0 - 1e-12));
	r->print_every = llround(ptime / dt->d);
	if (r->print_every < 1)
		r->print_every = 1;
	/* Print times are whole numbers of steps, so that every row is
	 * taken at the same kind of instant in every run. */
	r->print_time = (double)r->print_every * r->dt;
	if (fabs(ptime / dt->d - (double)r->print_every) >
	    1e-6 * (double)r->print_every && r->log)
		fprintf(r->log,
			"warning: run.print_time %g s is not a whole number "
			"of time steps; printing every %lld steps (%g s)\n",
			ptime, r->print_every,
			(double)r->print_every * dt->d);
	return JS_OK;
}

static int setup_output_dir(js_run *r)
{
	const char *dir = js_params_get(r->run_p, "output_dir")->str;
	r->output_dir = dup_str(dir);
	if (!r->output_dir)
		return js_diag_set(r->d, JS_ERR_NOMEM, "out of memory");
	if (r->comm.rank != 0)
		return JS_OK;
	const js_value *v = js_params_get(r->run_p, "output_dir");
	if (mkdir_p(dir) != 0)
		return js_diag_set(r->d, JS_ERR_CONFIG,
				   "%s:%d: run.output_dir: cannot create '%s': "
				   "%s",
				   v->file, v->line, dir, strerror(errno));
	char probe[4200];
	snprintf(probe, sizeof probe, "%s/.jetspin-write-test", dir);
	FILE *f = fopen(probe, "w");
	if (!f)
		return js_diag_set(r->d, JS_ERR_CONFIG,
				   "%s:%d: run.output_dir: '%s' is not "
				   "writable: %s",
				   v->file, v->line, dir, strerror(errno));
	fclose(f);
	remove(probe);
	return JS_OK;
}

/* The air velocity along x enters the shared geometry (tangential speed
 * against the air), so the forces that declare it must agree. */
static int setup_air(js_run *r)
{
	int have = 0;
	for (size_t k = 0; k < r->nforces; k++) {
		const js_value *v =
			js_params_get(r->forces[k]->params, "air_velocity");
		if (!v || !v->set || v->line == 0)
			continue; /* defaults defer to a value someone gave */
		double s = v->d / js_units_scale(&r->units, JS_DIM_VELOCITY);
		if (have && s != r->air_vx)
			return js_diag_set(r->d, JS_ERR_CONFIG,
					   "%s:%d: %s.air_velocity: differs "
					   "from another force's air_velocity; "
					   "the air has one velocity",
					   v->file, v->line,
					   r->forces[k]->section);
		r->air_vx = s;
		have = 1;
	}
	return JS_OK;
}

/* A SIGINT or SIGTERM during the set-up (main installs the handler) stops
 * it at the next phase instead of at the first step: nothing has been
 * computed, so there is no checkpoint to write, and the stop comes before
 * the output folder is made. Exit status 3, as for a stopped run. */
static int interrupted(js_run *r)
{
	if (!js_stop_signal)
		return 0;
	js_diag_set(r->d, JS_ERR_INTERRUPTED,
		    "stopped by signal %d during the set-up, before the first "
		    "step: nothing was computed, no checkpoint written",
		    (int)js_stop_signal);
	return 1;
}

int js_run_setup(js_run *r, const char *argv0, js_diag *d)
{
	r->d = d;
	js_registry_init(&r->reg, &js_host_table);
	if (js_params_build(&r->run_p, &r->cfg, "run", js_run_decl,
			    js_run_ndecl, NULL, NULL, d) != JS_OK ||
	    js_params_build(&r->jet_p, &r->cfg, "jet", js_jet_decl,
			    js_jet_ndecl, NULL, NULL, d) != JS_OK)
		return d->status;
	r->dim = strcmp(js_params_get(r->run_p, "model")->str, "1d") == 0 ? 1
									   : 3;
	r->seed = (unsigned long)js_params_get(r->run_p, "seed")->i;
	r->check_ranks =
		(unsigned long long)js_params_get(r->run_p, "check_ranks")->i;
	if (js_units_from_jet(r, d) != JS_OK)
		return d->status;
	js_params_rescale(r->run_p, &r->units);
	js_params_rescale(r->jet_p, &r->units);
	if (setup_time(r) != JS_OK)
		return d->status;

	if (interrupted(r) || js_registry_discover(&r->reg, argv0, d) != JS_OK)
		return d->status;
	const js_value *load = js_params_get(r->run_p, "load");
	for (size_t i = 0; load->set && i < load->nitems; i++) {
		/* a relative path is relative to the config file that gave it */
		char path[4096];
		const char *item = load->items[i], *slash = strrchr(load->file, '/');
		if (item[0] != '/' && load->line > 0 && slash)
			snprintf(path, sizeof path, "%.*s/%s",
				 (int)(slash - load->file), load->file, item);
		else
			snprintf(path, sizeof path, "%s", item);
		if (js_registry_load_file(&r->reg, path, 1, d) != JS_OK) {
			/* say which config line asked for the module */
			char why[sizeof d->msg];
			snprintf(why, sizeof why, "%s", d->msg);
			js_diag_clear(d);
			return js_diag_set(d, JS_ERR_CONFIG, "%s:%d: run.load: %s",
					   load->file, load->line, why);
		}
	}

	/* Every section must belong to someone. */
	for (size_t s = 0; s < r->cfg.nsec; s++) {
		const char *name = r->cfg.sec[s].name;
		if (!strcmp(name, "run") || !strcmp(name, "jet") ||
		    !strcmp(name, "sweep") || js_section_kind(name))
			continue;
		static const char *const known[] = {
			"run",	     "jet",	  "field",   "force.NAME",
			"integrator", "nozzle",	  "collector", "remesh",
			"output.NAME"};
		size_t best = (size_t)-1, bi = 0;
		for (size_t k = 0; k < sizeof known / sizeof known[0]; k++) {
			size_t dist = js_edit_distance(name, known[k]);
			if (dist < best) {
				best = dist;
				bi = k;
			}
		}
		js_diag_set(d, JS_ERR_CONFIG,
			    "%s:%d: [%s]: unknown section; expected [run], "
			    "[jet], [field], [force.NAME], [integrator], "
			    "[nozzle], [collector], [remesh] or [output.NAME]",
			    r->cfg.sec[s].file, r->cfg.sec[s].line, name);
		if (best <= 3)
			js_diag_append(d, "; did you mean [%s]?", known[bi]);
		return d->status;
	}

	/* Bind and validate every section before creating anything. */
	js_ctx **outs = NULL;
	size_t nouts = 0;
	int have_nozzle = 0;
	for (size_t s = 0; s < r->cfg.nsec; s++) {
		const char *name = r->cfg.sec[s].name;
		const js_section_kind_t *sk = js_section_kind(name);
		if (!sk)
			continue;
		js_ctx *c = NULL;
		if (bind_section(r, name, &c) != JS_OK)
			goto fail;
		int rc = JS_OK;
		switch (sk->kind) {
		case JS_PLUGIN_FORCE:
			rc = push_ctx(&r->forces, &r->nforces, c);
			break;
		case JS_PLUGIN_INTEGRATOR: r->integrator = c; break;
		case JS_PLUGIN_NOZZLE:
			r->nozzle = c;
			have_nozzle = 1;
			break;
		case JS_PLUGIN_COLLECTOR: r->collector = c; break;
		case JS_PLUGIN_REMESHER: r->remesher = c; break;
		case JS_PLUGIN_OUTPUT: rc = push_ctx(&outs, &nouts, c); break;
		default: break;
		}
		if (rc != JS_OK) {
			free_ctx(c);
			js_diag_set(d, JS_ERR_NOMEM, "out of memory");
			goto fail;
		}
	}
	if (!r->integrator) {
		js_diag_set(d, JS_ERR_CONFIG,
			    "%s: missing mandatory section [integrator] with "
			    "plugin = euler, heun, rk4, ...",
			    r->cfg.nfiles ? r->cfg.files[0] : "(config)");
		goto fail;
	}
	if (!have_nozzle) {
		if (bind_section(r, "nozzle", &r->nozzle) != JS_OK)
			goto fail;
	}
	if (setup_air(r) != JS_OK)
		goto fail;

	/* Create in dependency order: forces, nozzle, collector, remesher,
	 * integrator; then the jet; outputs last. */
	if (interrupted(r))
		goto fail;
	for (size_t k = 0; k < r->nforces; k++) {
		if (create_ctx(r, r->forces[k]) != JS_OK || interrupted(r))
			goto fail;
		const js_force_ops *fo = r->forces[k]->plugin->ops;
		r->needs |= fo->needs;
		if (fo->after_accel)
			r->after_accel = 1;
	}
	js_ctx *seq[] = {r->nozzle, r->collector, r->remesher, r->integrator};
	for (size_t k = 0; k < 4; k++)
		if ((seq[k] && create_ctx(r, seq[k]) != JS_OK) || interrupted(r))
			goto fail;
	const js_integrator_ops *io = r->integrator->plugin->ops;
	for (size_t k = 0; k < r->nforces; k++) {
		const js_force_ops *fo = r->forces[k]->plugin->ops;
		if (fo->noise && !(io->flags & JS_INT_STOCHASTIC)) {
			js_diag_set(d, JS_ERR_CONFIG,
				    "[%s]: %s adds a random force, but "
				    "integrator '%s' is deterministic; choose "
				    "a stochastic integrator (platen, "
				    "euler_maruyama)",
				    r->forces[k]->section,
				    r->forces[k]->plugin->name,
				    r->integrator->plugin->name);
			goto fail;
		}
	}
	if (js_initial_jet(r, d) != JS_OK || interrupted(r))
		goto fail;
	const js_nozzle_ops *no = r->nozzle->plugin->ops;
	if (no->init && no->init(r->nozzle->self, &r->jet) != JS_OK)
		goto fail;
	if (js_system_init(&r->sys, r) != JS_OK) {
		js_diag_set(d, JS_ERR_NOMEM, "out of memory");
		goto fail;
	}
	for (size_t k = 0; k < nouts; k++) {
		const js_value *every = js_params_get(outs[k]->params, "every");
		if (every && every->set) {
			outs[k]->every = every->d / r->units.t0;
			if (outs[k]->every < r->dt * (1.0 - 1e-9)) {
				js_diag_set(d, JS_ERR_CONFIG,
					    "%s:%d: %s.every: %g s is shorter "
					    "than the timestep; expected a "
					    "period >= run.timestep",
					    every->file, every->line,
					    outs[k]->section, every->d);
				goto fail;
			}
		}
	}
	/* two outputs writing one file would interleave their rows */
	for (size_t a = 0; a < nouts; a++)
		for (size_t b = a + 1; b < nouts; b++) {
			const js_value *fa = js_params_get(outs[a]->params, "file");
			const js_value *fb = js_params_get(outs[b]->params, "file");
			if (fa && fb && fa->set && fb->set && fa->str && fb->str &&
			    !strcmp(fa->str, fb->str)) {
				/* point at a line the user wrote */
				const js_value *v = fb->line ? fb : fa;
				const js_ctx *o = fb->line ? outs[b] : outs[a];
				const js_cfg_section *cs =
					js_config_find_section(&r->cfg, o->section);
				js_diag_set(d, JS_ERR_CONFIG,
					    "%s:%d: %s.file: '%s' is also the "
					    "file of [%s]; give each output its "
					    "own file",
					    v->line ? v->file : cs ? cs->file : "(config)",
					    v->line ? v->line : cs ? cs->line : 0,
					    o->section, v->str,
					    o == outs[b] ? outs[a]->section
							 : outs[b]->section);
				goto fail;
			}
		}
	if (interrupted(r) || setup_output_dir(r) != JS_OK)
		goto fail;
	r->outputs = outs;
	r->noutputs = nouts;
	outs = NULL;
	for (size_t k = 0; k < r->noutputs; k++)
		if (create_ctx(r, r->outputs[k]) != JS_OK || interrupted(r))
			return d->status;
	return JS_OK;
fail:
	for (size_t k = 0; k < nouts; k++)
		free_ctx(outs[k]);
	free(outs);
	return d->status ? d->status : JS_ERR;
}

void js_run_free(js_run *r)
{
	for (size_t k = 0; k < r->noutputs; k++)
		free_ctx(r->outputs[k]);
	free(r->outputs);
	for (size_t k = 0; k < r->nforces; k++)
		free_ctx(r->forces[k]);
	free(r->forces);
	free_ctx(r->integrator);
	free_ctx(r->nozzle);
	free_ctx(r->collector);
	free_ctx(r->remesher);
	js_streams_close_all(r);
	free(r->y0);
	js_system_free(&r->sys);
	js_jet_free(&r->jet);
	js_params_free(r->run_p);
	js_params_free(r->jet_p);
	free(r->output_dir);
	js_registry_free(&r->reg);
	js_config_free(&r->cfg);
}

/* The steps of the set-up the plugin test kit (testkit/) repeats for one
 * section, so that its instances are bound, checked and created exactly as
 * in a run. */
int js_run_bind_section(js_run *r, const char *sec, js_ctx **out)
{
	return bind_section(r, sec, out);
}

int js_run_create_ctx(js_run *r, js_ctx *c)
{
	return create_ctx(r, c);
}

void js_run_free_ctx(js_ctx *c)
{
	free_ctx(c);
}

int js_run_setup_air(js_run *r)
{
	return setup_air(r);
}
