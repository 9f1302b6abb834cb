/* core/beads.c - per-bead components declared by plugins. */
#include "beads.h"

#include <stdlib.h>
#include <string.h>

#include "run.h"

static int valid_name(const char *s)
{
	if (!s || !(*s >= 'a' && *s <= 'z'))
		return 0;
	for (; *s; s++)
		if (!((*s >= 'a' && *s <= 'z') || (*s >= '0' && *s <= '9') ||
		      *s == '_'))
			return 0;
	return 1;
}

static int add_slot(js_run *r, js_ctx *c, const js_bead_decl *dcl)
{
	const char *where = c->section;
	if (!valid_name(dcl->name))
		return js_diag_set(r->d, JS_ERR_PLUGIN,
				   "[%s] %s: per-bead component name '%s' is "
				   "not [a-z][a-z0-9_]*",
				   where, c->plugin->name,
				   dcl->name ? dcl->name : "(null)");
	if ((dcl->flags & JS_BEAD_INTEGRATED) &&
	    c->plugin->kind != JS_PLUGIN_FORCE)
		return js_diag_set(r->d, JS_ERR_PLUGIN,
				   "[%s] %s: only force plugins can declare an "
				   "integrated per-bead component ('%s'): its "
				   "rate comes from accel",
				   where, c->plugin->name, dcl->name);
	if ((dcl->flags & JS_BEAD_DISCRETE) &&
	    ((dcl->flags & (JS_BEAD_EXTENSIVE | JS_BEAD_INTEGRATED)) !=
	     JS_BEAD_EXTENSIVE))
		return js_diag_set(r->d, JS_ERR_PLUGIN,
				   "[%s] %s: a discrete per-bead component "
				   "('%s') must be extensive and carried "
				   "(JS_BEAD_EXTENSIVE, not "
				   "JS_BEAD_INTEGRATED): whole units move with "
				   "their bead",
				   where, c->plugin->name, dcl->name);
	int k = js_beads_lookup(r, dcl->name);
	if (k >= 0)
		return js_diag_set(r->d, JS_ERR_CONFIG,
				   "[%s] %s: per-bead component '%s' is "
				   "declared by [%s] too; a run holds one "
				   "instance of a plugin with components",
				   where, c->plugin->name, dcl->name,
				   r->beads[k].owner->section);
	if (js_obs_lookup(dcl->name) >= 0)
		return js_diag_set(r->d, JS_ERR_PLUGIN,
				   "[%s] %s: per-bead component '%s' has the "
				   "name of a core print key",
				   where, c->plugin->name, dcl->name);
	js_bead_slot *s = realloc(r->beads, (r->nbeads + 1) * sizeof *s);
	if (!s)
		return js_diag_set(r->d, JS_ERR_NOMEM, "out of memory");
	r->beads = s;
	s += r->nbeads;
	memset(s, 0, sizeof *s);
	s->decl = dcl;
	s->owner = c;
	s->column = (r->dim == 1 ? 3 : 7) + (int)r->nbeads;
	s->initial = dcl->initial;
	char ubuf[48];
	const char *unit = js_dim_text(dcl->dim, ubuf, sizeof ubuf);
	if (*unit) {
		snprintf(s->label, sizeof s->label, "%s(%s)", dcl->name, unit);
		snprintf(s->clabel, sizeof s->clabel, "%s_collected(%s)",
			 dcl->name, unit);
	} else {
		snprintf(s->label, sizeof s->label, "%s", dcl->name);
		snprintf(s->clabel, sizeof s->clabel, "%s_collected",
			 dcl->name);
	}
	r->nbeads++;
	return JS_OK;
}

int js_derived_lookup(const js_run *r, const char *name)
{
	for (size_t k = 0; k < r->nderived; k++)
		if (!strcmp(r->derived[k].decl->name, name))
			return (int)k;
	return -1;
}

static int add_derived(js_run *r, js_ctx *c, const js_derived_decl *dcl)
{
	const char *where = c->section;
	if (c->plugin->kind != JS_PLUGIN_FORCE)
		return js_diag_set(r->d, JS_ERR_PLUGIN,
				   "[%s] %s: only force plugins can declare "
				   "derived per-bead quantities: they come "
				   "from the derive op",
				   where, c->plugin->name);
	if (!valid_name(dcl->name))
		return js_diag_set(r->d, JS_ERR_PLUGIN,
				   "[%s] %s: derived quantity name '%s' is not "
				   "[a-z][a-z0-9_]*",
				   where, c->plugin->name,
				   dcl->name ? dcl->name : "(null)");
	int k = js_derived_lookup(r, dcl->name);
	if (k >= 0)
		return js_diag_set(r->d, JS_ERR_CONFIG,
				   "[%s] %s: derived quantity '%s' is derived "
				   "by [%s] too; one plugin may derive it",
				   where, c->plugin->name, dcl->name,
				   r->derived[k].owner->section);
	js_derived_slot *s = realloc(r->derived, (r->nderived + 1) * sizeof *s);
	if (!s)
		return js_diag_set(r->d, JS_ERR_NOMEM, "out of memory");
	r->derived = s;
	r->derived[r->nderived++] = (js_derived_slot){dcl, c};
	return JS_OK;
}

/* Plugins built for minor 0 have neither the derived list nor the ops. */
int js_ctx_has_derive(const js_ctx *c)
{
	return c->plugin->kind == JS_PLUGIN_FORCE &&
	       c->plugin->abi_minor >= 1 &&
	       ((const js_force_ops *)c->plugin->ops)->derive != NULL;
}

static int collect_ctx(js_run *r, js_ctx *c)
{
	if (!c)
		return JS_OK;
	for (size_t k = 0; k < c->plugin->nbeads; k++)
		if (add_slot(r, c, &c->plugin->beads[k]) != JS_OK)
			return r->d->status;
	if (c->plugin->abi_minor < 1)
		return JS_OK;
	for (size_t k = 0; k < c->plugin->nderived; k++)
		if (add_derived(r, c, &c->plugin->derived[k]) != JS_OK)
			return r->d->status;
	if (c->plugin->nderived && !js_ctx_has_derive(c))
		return js_diag_set(r->d, JS_ERR_PLUGIN,
				   "[%s] %s: declares derived quantities but "
				   "has no derive op",
				   c->section, c->plugin->name);
	return JS_OK;
}

int js_beads_collect(js_run *r, js_ctx *const *extra, size_t nextra)
{
	for (size_t k = 0; k < r->nforces; k++)
		if (collect_ctx(r, r->forces[k]) != JS_OK)
			return r->d->status;
	js_ctx *one[] = {r->nozzle, r->collector, r->remesher, r->integrator};
	for (size_t k = 0; k < sizeof one / sizeof one[0]; k++)
		if (collect_ctx(r, one[k]) != JS_OK)
			return r->d->status;
	for (size_t k = 0; k < nextra; k++)
		if (collect_ctx(r, extra[k]) != JS_OK)
			return r->d->status;
	return JS_OK;
}

int js_beads_add_instance(js_run *r, js_ctx *c)
{
	return collect_ctx(r, c);
}

void js_beads_drop_instance(js_run *r, const js_ctx *c)
{
	size_t k = 0, nbase = (size_t)(r->dim == 1 ? 3 : 7);
	for (size_t i = 0; i < r->nbeads; i++) {
		if (r->beads[i].owner == c)
			continue;
		r->beads[k] = r->beads[i];
		r->beads[k].column = (int)(nbase + k);
		k++;
	}
	r->nbeads = k;
	k = 0;
	for (size_t i = 0; i < r->nderived; i++)
		if (r->derived[i].owner != c)
			r->derived[k++] = r->derived[i];
	r->nderived = k;
}

void js_beads_free(js_run *r)
{
	free(r->beads);
	r->beads = NULL;
	r->nbeads = 0;
	free(r->derived);
	r->derived = NULL;
	r->nderived = 0;
}

int js_beads_lookup(const js_run *r, const char *name)
{
	for (size_t k = 0; k < r->nbeads; k++)
		if (!strcmp(r->beads[k].decl->name, name))
			return (int)k;
	return -1;
}

void js_beads_init_row(js_run *r, js_jet *j, size_t at)
{
	for (size_t k = 0; k < r->nbeads; k++)
		j->state[(size_t)r->beads[k].column * j->n + at] =
		    r->beads[k].initial;
}

int js_beads_lookup_collected(const js_run *r, const char *key)
{
	static const char tail[] = "_collected";
	size_t n = strlen(key), t = sizeof tail - 1;
	if (n <= t || strcmp(key + n - t, tail) != 0)
		return -1;
	for (size_t k = 0; k < r->nbeads; k++) {
		const js_bead_decl *d = r->beads[k].decl;
		if ((d->flags & JS_BEAD_EXTENSIVE) &&
		    strlen(d->name) == n - t && !strncmp(d->name, key, n - t))
			return (int)k;
	}
	return -1;
}

double js_beads_collected(const js_run *r, size_t k)
{
	return r->beads[k].removed *
	       js_units_scale(&r->units, r->beads[k].decl->dim);
}

double js_beads_observe(const js_run *r, size_t k)
{
	const js_jet *j = &r->jet;
	const js_bead_slot *s = &r->beads[k];
	const double *v = j->state + (size_t)s->column * j->n;
	size_t m = j->n > 0 ? j->n - 1 : 0;
	double sum = 0.0;
	for (size_t i = 0; i < m; i++)
		sum += v[i];
	if (!(s->decl->flags & JS_BEAD_EXTENSIVE))
		sum = m ? sum / (double)m : 0.0;
	return sum * js_units_scale(&r->units, s->decl->dim);
}
