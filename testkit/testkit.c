/* testkit/testkit.c - the plugin test kit (jetspin/testkit.h): one run of
 * the core, set up section by section instead of by js_run_setup, so that a
 * plugin's unit test gets the core's units, registry, parameter checks, host
 * table and evaluations without the time loop, the outputs or a full
 * config.
 */
#define _POSIX_C_SOURCE 200809L

#include "jetspin/testkit.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "jetcore.h"
#include "run.h"
#include "sections.h"

/* registry.c; host.c declares it the same way */
int js_registry_add(js_registry *r, const js_plugin *p);

struct js_tk {
	js_run run;
	js_diag diag;
	js_eval ev;
	js_geometry g;
	unsigned extra_needs; /* js_tk_needs */
	int have_sys;	      /* run.sys initialised */
};

static const char *const kit_file = "(testkit)";

static int set_error(js_tk *tk, int st, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static int set_error(js_tk *tk, int st, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	int rc = js_diag_vset(&tk->diag, st, fmt, ap);
	va_end(ap);
	return rc;
}

static int fail_status(js_tk *tk)
{
	return tk->diag.status ? tk->diag.status : JS_ERR;
}

/* INI text into cfg, through the core's reader (so comments, line limits
 * and duplicate keys behave as in a file). */
static int read_text(js_config *cfg, const char *text, js_diag *d)
{
	size_t len = text ? strlen(text) : 0;
	if (len == 0)
		return JS_OK;
	FILE *fp = fmemopen((void *)text, len, "r");
	if (!fp)
		return js_diag_set(d, JS_ERR_NOMEM, "cannot read the INI text");
	int rc = js_config_read_ini_stream(cfg, fp, kit_file, d);
	fclose(fp);
	return rc;
}

/* [run] keys the core requires but the kit never uses. */
static int run_defaults(js_config *cfg, js_diag *d)
{
	static const char *const def[][2] = {
	    {"model", "3d"}, {"final_time", "1"}, {"timestep", "1"}};
	for (size_t k = 0; k < sizeof def / sizeof def[0]; k++)
		if (!js_config_find(cfg, "run", def[k][0]) &&
		    js_config_set(cfg, "run", def[k][0], def[k][1], kit_file, 0,
				  d) != JS_OK)
			return d->status;
	return JS_OK;
}

/* The first steps of js_run_setup: [run] and [jet] checked, the units. */
static int setup_core(js_tk *tk, const char *ini)
{
	js_run *r = &tk->run;
	js_diag *d = r->d;
	if (read_text(&r->cfg, ini, d) != JS_OK ||
	    run_defaults(&r->cfg, d) != JS_OK)
		return d->status;
	if (!js_config_find_section(&r->cfg, "jet"))
		return js_diag_set(d, JS_ERR_CONFIG,
				   "%s: no [jet] section; give one (e.g. "
				   "JS_TK_DEMO_JET)",
				   kit_file);
	if (js_run_setup_model(r) != JS_OK || js_run_setup_air(r) != JS_OK ||
	    js_nozzle_array_setup(r) != JS_OK)
		return d->status;
	const char *dir = js_params_get(r->run_p, "output_dir")->str;
	r->output_dir = strdup(dir ? dir : ".");
	if (!r->output_dir)
		return js_diag_set(d, JS_ERR_NOMEM, "out of memory");
	return JS_OK;
}

int js_tk_create(js_tk **out, const char *ini)
{
	js_tk *tk = calloc(1, sizeof *tk);
	*out = tk;
	if (!tk)
		return JS_ERR_NOMEM;
	js_run *r = &tk->run;
	r->d = &tk->diag;
	js_diag_clear(r->d);
	js_config_init(&r->cfg);
	js_registry_init(&r->reg, &js_host_table);
	/* one serial rank: no MPI call is ever made with size 1 */
	r->comm.rank = 0;
	r->comm.size = 1;
	return setup_core(tk, ini);
}

void js_tk_free(js_tk *tk)
{
	if (!tk)
		return;
	js_run_free(&tk->run);
	free(tk);
}

const char *js_tk_error(const js_tk *tk)
{
	return tk ? tk->diag.msg : "out of memory (no kit)";
}

const js_units *js_tk_units(const js_tk *tk)
{
	return &tk->run.units;
}

int js_tk_dim(const js_tk *tk)
{
	return tk->run.dim;
}

void js_tk_set_log(js_tk *tk, FILE *log)
{
	tk->run.log = log;
}

const js_host *js_tk_host(const js_tk *tk)
{
	(void)tk;
	return &js_host_table;
}

int js_tk_group(const js_tk *tk, const char *name, double *value,
		double *reneker)
{
	const js_run *r = &tk->run;
	for (size_t k = r->ngroups; k-- > 0;)
		if (strcmp(r->groups[k].name, name) == 0) {
			*value = r->groups[k].value;
			if (reneker)
				*reneker = r->groups[k].reneker;
			return 1;
		}
	return 0;
}

/* ---- plugins ---------------------------------------------------------------
 */

int js_tk_load(js_tk *tk, const char *path)
{
	js_diag_clear(&tk->diag);
	return js_registry_load_file(&tk->run.reg, path, 1, &tk->diag);
}

int js_tk_add(js_tk *tk, const js_plugin *plugin)
{
	js_diag_clear(&tk->diag);
	js_registry *reg = &tk->run.reg;
	/* checked here: the registry's own message names the module of the
	 * first one, and a descriptor of the test has no module */
	for (size_t i = 0; plugin && plugin->name && i < reg->nent; i++)
		if (strcmp(reg->ent[i].plugin->name, plugin->name) == 0)
			return set_error(tk, JS_ERR_PLUGIN,
					 "plugin name '%s' is already "
					 "registered; two plugins cannot share "
					 "a name",
					 plugin->name);
	reg->d = &tk->diag;
	int rc = js_registry_add(reg, plugin);
	reg->d = NULL;
	return rc;
}

/* The section's lines of PARAMS over those of the config. */
static int apply_params(js_tk *tk, const char *section, const char *params)
{
	if (!params || !params[0])
		return JS_OK;
	js_diag *d = &tk->diag;
	size_t len = strlen(section) + strlen(params) + 4;
	char *text = malloc(len);
	if (!text)
		return js_diag_set(d, JS_ERR_NOMEM, "out of memory");
	snprintf(text, len, "[%s]\n%s", section, params);
	js_config tmp;
	js_config_init(&tmp);
	int rc = read_text(&tmp, text, d);
	for (size_t i = 0; rc == JS_OK && i < tmp.n; i++)
		rc = js_config_override(&tk->run.cfg, section, tmp.e[i].key,
					tmp.e[i].value, d);
	js_config_free(&tmp);
	free(text);
	return rc;
}

static void refresh_needs(js_tk *tk)
{
	js_run *r = &tk->run;
	r->needs = tk->extra_needs;
	r->after_accel = 0;
	for (size_t k = 0; k < r->nforces; k++) {
		const js_force_ops *o = r->forces[k]->plugin->ops;
		r->needs |= o->needs;
		if (o->after_accel)
			r->after_accel = 1;
	}
}

static int push(js_ctx ***list, size_t *n, js_ctx *c)
{
	js_ctx **l = realloc(*list, (*n + 1) * sizeof *l);
	if (!l)
		return JS_ERR_NOMEM;
	*list = l;
	l[(*n)++] = c;
	return JS_OK;
}

static int pull(js_ctx **list, size_t *n, const js_ctx *c)
{
	for (size_t k = 0; k < *n; k++)
		if (list[k] == c) {
			memmove(list + k, list + k + 1,
				(*n - k - 1) * sizeof *list);
			(*n)--;
			return 1;
		}
	return 0;
}

/* The run's one instance of a kind, or NULL for the kinds with lists. */
static js_ctx **slot(js_run *r, js_plugin_kind kind)
{
	switch (kind) {
	case JS_PLUGIN_INTEGRATOR: return &r->integrator;
	case JS_PLUGIN_NOZZLE: return &r->nozzle;
	case JS_PLUGIN_COLLECTOR: return &r->collector;
	case JS_PLUGIN_REMESHER: return &r->remesher;
	default: return NULL;
	}
}

static int attach(js_tk *tk, js_ctx *c)
{
	js_run *r = &tk->run;
	js_plugin_kind kind = c->plugin->kind;
	if (kind == JS_PLUGIN_FORCE)
		return push(&r->forces, &r->nforces, c);
	if (kind == JS_PLUGIN_OUTPUT)
		return push(&r->outputs, &r->noutputs, c);
	js_ctx **s = slot(r, kind);
	if (*s)
		return set_error(tk, JS_ERR_CONFIG,
				 "[%s]: the kit already has a %s ([%s]); "
				 "js_tk_drop() it first",
				 c->section, js_kind_name(kind), (*s)->section);
	*s = c;
	return JS_OK;
}

static void detach(js_tk *tk, const js_ctx *c)
{
	js_run *r = &tk->run;
	if (pull(r->forces, &r->nforces, c) ||
	    pull(r->outputs, &r->noutputs, c))
		return;
	js_ctx **s = slot(r, c->plugin->kind);
	if (s && *s == c)
		*s = NULL;
}

int js_tk_plugin(js_tk *tk, const char *section, const char *params,
		 js_ctx **inst)
{
	js_diag_clear(&tk->diag);
	js_run *r = &tk->run;
	*inst = NULL;
	if (!js_section_kind(section))
		return set_error(tk, JS_ERR_CONFIG,
				 "[%s]: not a plugin section; expected "
				 "[field], [force.NAME], [integrator], "
				 "[nozzle], [collector], [remesh] or "
				 "[output.NAME]",
				 section);
	js_ctx *c = NULL;
	if (apply_params(tk, section, params) != JS_OK ||
	    js_run_bind_section(r, section, &c) != JS_OK)
		return fail_status(tk);
	if (c->plugin->nbeads && r->jet.state) {
		int rc = set_error(tk, JS_ERR,
				   "[%s]: %s declares per-bead "
				   "components: create it before the chain",
				   section, c->plugin->name);
		js_run_free_ctx(c);
		return rc;
	}
	/* its components are known to every create(), as in a run */
	if (js_beads_add_instance(r, c) != JS_OK) {
		js_beads_drop_instance(r, c);
		js_run_free_ctx(c);
		return fail_status(tk);
	}
	if (js_run_create_ctx(r, c) != JS_OK) {
		js_beads_drop_instance(r, c);
		js_run_free_ctx(c);
		return fail_status(tk);
	}
	if (attach(tk, c) != JS_OK) {
		js_beads_drop_instance(r, c);
		js_run_free_ctx(c);
		return tk->diag.status ? tk->diag.status : JS_ERR_NOMEM;
	}
	refresh_needs(tk);
	*inst = c;
	return JS_OK;
}

void js_tk_drop(js_tk *tk, js_ctx *inst)
{
	if (!inst)
		return;
	detach(tk, inst);
	if (inst->plugin->nbeads) {
		/* the chain's columns are no longer the run's */
		js_beads_drop_instance(&tk->run, inst);
		js_jet_free(&tk->run.jet);
	}
	js_run_free_ctx(inst);
	refresh_needs(tk);
}

void *js_tk_self(const js_ctx *inst)
{
	return inst->self;
}

const js_plugin *js_tk_descriptor(const js_ctx *inst)
{
	return inst->plugin;
}

/* ---- the chain
 * --------------------------------------------------------------- */

static int no_chain(js_tk *tk, const char *what)
{
	return set_error(tk, JS_ERR,
			 "%s: the kit has no chain yet; make one "
			 "with js_tk_chain*()",
			 what);
}

static int resize_system(js_tk *tk)
{
	js_run *r = &tk->run;
	int rc;
	if (!tk->have_sys) {
		rc = js_system_init(&r->sys, r);
		tk->have_sys = rc == JS_OK;
	} else {
		rc = js_system_resize(&r->sys);
	}
	return rc == JS_OK ? JS_OK
			   : set_error(tk, JS_ERR_NOMEM,
				       "out of memory "
				       "(%zu beads)",
				       r->jet.n);
}

int js_tk_chain_changed(js_tk *tk)
{
	js_diag_clear(&tk->diag);
	if (!tk->run.jet.state)
		return no_chain(tk, "js_tk_chain_changed");
	return resize_system(tk);
}

int js_tk_chain(js_tk *tk, size_t n)
{
	js_diag_clear(&tk->diag);
	js_run *r = &tk->run;
	if (n < 2)
		return set_error(tk, JS_ERR_CONFIG,
				 "js_tk_chain: %zu beads; expected at least 2 "
				 "(a bead and the nozzle)",
				 n);
	/* The core's initial jet of n beads gives the storage and every row
	 * as a run sets it up (whatever columns the core keeps); then the
	 * core's own columns are cleared. */
	size_t n0 = r->n0;
	r->n0 = n;
	js_jet_free(&r->jet);
	int rc = js_initial_jet(r, r->d);
	r->n0 = n0;
	if (rc != JS_OK)
		return fail_status(tk);
	js_jet *j = &r->jet;
	size_t ncore = (size_t)(j->dim == 1 ? 3 : 7);
	memset(j->state, 0, ncore * n * sizeof *j->state);
	return resize_system(tk);
}

int js_tk_chain_state(js_tk *tk, size_t n, const double *state,
		      const double *vol)
{
	if (js_tk_chain(tk, n) != JS_OK)
		return tk->diag.status;
	js_jet *j = &tk->run.jet;
	if (state)
		memcpy(j->state, state, js_tk_size(tk) * sizeof *state);
	if (vol)
		memcpy(j->vol, vol, n * sizeof *vol);
	return JS_OK;
}

int js_tk_chain_initial(js_tk *tk)
{
	js_diag_clear(&tk->diag);
	js_run *r = &tk->run;
	js_jet_free(&r->jet);
	if (js_initial_jet(r, r->d) != JS_OK)
		return fail_status(tk);
	return resize_system(tk);
}

int js_tk_chain_straight(js_tk *tk, size_t n, double spacing)
{
	if (js_tk_chain(tk, n) != JS_OK)
		return tk->diag.status;
	js_jet *j = &tk->run.jet;
	double h = spacing > 0.0 ? spacing : tk->run.units.Lstep;
	js_state_view v = js_jet_view(j);
	for (size_t i = 0; i < n; i++)
		v.x[i] = (double)(n - 1 - i) * h;
	return JS_OK;
}

int js_tk_chain_helix(js_tk *tk, size_t n, double radius, double pitch,
		      double step)
{
	js_diag_clear(&tk->diag);
	if (tk->run.dim != 3)
		return set_error(tk, JS_ERR_CONFIG,
				 "js_tk_chain_helix: a helix needs run.model "
				 "= 3d");
	if (js_tk_chain(tk, n) != JS_OK)
		return tk->diag.status;
	js_state_view v = js_jet_view(&tk->run.jet);
	for (size_t i = 0; i < n; i++) {
		double s = step * (double)(n - 1 - i);
		v.x[i] = pitch * s;
		v.y[i] = radius * cos(s);
		v.z[i] = radius * sin(s);
	}
	return JS_OK;
}

js_jet *js_tk_jet(js_tk *tk)
{
	return tk->run.jet.state ? &tk->run.jet : NULL;
}

int js_tk_block(js_tk *tk)
{
	js_diag_clear(&tk->diag);
	js_jet *j = &tk->run.jet;
	if (!j->state)
		return no_chain(tk, "js_tk_block");
	if (j->n < 3)
		return set_error(tk, JS_ERR_CONFIG,
				 "js_tk_block: %zu beads; a blocked bead needs "
				 "at least 3 (a free bead, it, the nozzle)",
				 j->n);
	j->blocked = j->n - 2;
	return resize_system(tk);
}

/* ---- evaluations
 * --------------------------------------------------------------- */

void js_tk_needs(js_tk *tk, unsigned needs)
{
	tk->extra_needs |= needs;
	refresh_needs(tk);
}

size_t js_tk_size(const js_tk *tk)
{
	return (size_t)tk->run.jet.ncomp * tk->run.jet.n;
}

/* The roles a run would have set for the chain as it is now: a test that
 * changed n, frozen or blocked and forgot js_tk_chain_changed() gets them
 * anyway. */
static int roles_stale(const js_tk *tk)
{
	const js_run *r = &tk->run;
	const js_jet *j = &r->jet;
	if (r->sys.size != (size_t)j->ncomp * j->n)
		return 1;
	for (size_t i = 0; i < j->n; i++) {
		unsigned char role = (j->frozen[i] ? JS_ROLE_FROZEN : 0) |
				     (i == j->blocked ? JS_ROLE_BLOCKED : 0) |
				     (i + 1 == j->n ? JS_ROLE_NOZZLE : 0);
		if (r->sys.role[i] != role)
			return 1;
	}
	return 0;
}

int js_tk_eval(js_tk *tk, const js_eval **ev)
{
	js_diag_clear(&tk->diag);
	js_run *r = &tk->run;
	*ev = NULL;
	if (!r->jet.state || !tk->have_sys)
		return no_chain(tk, "js_tk_eval");
	if (roles_stale(tk) && resize_system(tk) != JS_OK)
		return tk->diag.status;
	refresh_needs(tk);
	int rc =
	    js_system_eval(&r->sys, r->jet.t, r->jet.state, &tk->ev, &tk->g);
	if (rc != JS_OK)
		return rc;
	*ev = &tk->ev;
	return JS_OK;
}

/* A failed op that gave no message still gets one. */
static int op_status(js_tk *tk, const js_ctx *c, const char *op, int rc)
{
	if (rc != JS_OK && tk->diag.status == JS_OK)
		set_error(tk, rc,
			  "[%s] %s: %s failed (status %d) without a "
			  "message",
			  c->section, c->plugin->name, op, rc);
	return rc;
}

static int force_call_ok(js_tk *tk, const js_ctx *c, size_t lo, size_t hi,
			 const char *op)
{
	if (!c || c->plugin->kind != JS_PLUGIN_FORCE)
		return set_error(tk, JS_ERR, "js_tk_%s: not a force instance",
				 op);
	if (lo > hi || hi > tk->run.jet.n)
		return set_error(tk, JS_ERR,
				 "js_tk_%s: rows [%zu, %zu) of %zu beads", op,
				 lo, hi, tk->run.jet.n);
	return JS_OK;
}

int js_tk_accel(js_tk *tk, js_ctx *inst, size_t lo, size_t hi, double *f)
{
	const js_eval *ev;
	if (js_tk_eval(tk, &ev) != JS_OK ||
	    force_call_ok(tk, inst, lo, hi, "accel") != JS_OK)
		return tk->diag.status;
	const js_force_ops *o = inst->plugin->ops;
	js_state_view d = js_view_of(f, ev->n, ev->dim);
	return op_status(tk, inst, "accel",
			 o->accel(inst->self, ev, &d, lo, hi));
}

int js_tk_noise(js_tk *tk, js_ctx *inst, size_t lo, size_t hi, double *b)
{
	const js_eval *ev;
	if (js_tk_eval(tk, &ev) != JS_OK ||
	    force_call_ok(tk, inst, lo, hi, "noise") != JS_OK)
		return tk->diag.status;
	const js_force_ops *o = inst->plugin->ops;
	if (!o->noise)
		return set_error(tk, JS_ERR_PLUGIN, "[%s] %s: has no noise op",
				 inst->section, inst->plugin->name);
	return op_status(tk, inst, "noise",
			 o->noise(inst->self, ev, b, lo, hi));
}

int js_tk_rhs(js_tk *tk, double *f)
{
	const js_eval *ev;
	if (js_tk_eval(tk, &ev) != JS_OK)
		return tk->diag.status;
	js_run *r = &tk->run;
	int rc = js_system_rhs(&r->sys, r->jet.t, r->jet.state, f);
	if (rc != JS_OK && tk->diag.status == JS_OK)
		set_error(tk, rc, "the right-hand side failed (status %d)", rc);
	return rc;
}

int js_tk_noise_rhs(js_tk *tk, double *b)
{
	const js_eval *ev;
	if (js_tk_eval(tk, &ev) != JS_OK)
		return tk->diag.status;
	js_run *r = &tk->run;
	int rc = js_system_noise(&r->sys, r->jet.t, r->jet.state, b);
	if (rc != JS_OK && tk->diag.status == JS_OK)
		set_error(tk, rc, "the noise amplitudes failed (status %d)",
			  rc);
	return rc;
}
