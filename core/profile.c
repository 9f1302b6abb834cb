/* core/profile.c - run.profile: the choices in which the original's
 * versions differ from the manual's model, set together. `manual` (the
 * default) sets nothing: every plugin keeps its own default, the manual's.
 * `1.20` and `1.21` set, in the sections whose plugin takes the key, each
 * choice the user did not write (what a user wrote always wins); the run
 * log names the profile and lists what it set. The table is the core's
 * knowledge of the original versions (../spec, docs/legacy-directives.md),
 * not a plugin reading another's settings. */
#include <stdio.h>
#include <string.h>

#include "run.h"
#include "sections.h"

/* conditions of a choice */
enum { WITH_AIRDRAG = 1, WITH_INSERTION = 2 };

typedef struct profile_choice {
	const char *plugins; /* space-separated plugin names */
	const char *key;
	const char *v120, *v121; /* NULL: the version leaves it alone */
	int when; /* WITH_AIRDRAG: only in a run with the airdrag plugin;
		     WITH_INSERTION: only where the nozzle inserts beads */
} profile_choice;

static const profile_choice choices[] = {
    /* released beads: the dragging velocity (1.20) or v_s (1.21) */
    {"fixed rotating", "drag_velocity", "yes", "no", 0},
    /* the transverse nozzle velocity integrated from (v_s, 0, 0) */
    {"rotating", "velocity", "original", "original", 0},
    /* Coulomb 1/r^2 (1.20) or 1/(r + a_j)^2 (1.21), both dividing the
     * pair's forces by the mass of its collector-side bead */
    {"coulomb_direct coulomb_mts", "softening", "none", "radius", 0},
    /* 1.21 gives the element joined to an inserting nozzle its radius */
    {"coulomb_direct coulomb_mts", "nozzle_element", NULL, "a0",
     WITH_INSERTION},
    {"coulomb_direct coulomb_mts", "pair_mass", "downstream", "downstream", 0},
    /* system 4: signed stress (1.20) or tension only (1.21) */
    {"viscoelastic", "tension_only", "no", "yes", WITH_AIRDRAG},
    /* 1.21's Kelvin-Voigt law without -eps^2 (1.20 has none) */
    {"viscoelastic", "kv_form", NULL, "original", 0},
    {"lift", "form", "v120", "v121", 0},
    /* both: a remesh decided by the whole jet's bead estimate (spec 8.1) */
    {"akima", "guard", "original", "original", 0},
    /* both: |u|^1.19 along -t whatever the sign of u */
    {"airdrag", "direction", "original", "original", 0},
};

static int has_word(const char *list, const char *w)
{
	size_t n = strlen(w);
	for (const char *p = list; (p = strstr(p, w)); p += n)
		if ((p == list || p[-1] == ' ') && (p[n] == ' ' || !p[n]))
			return 1;
	return 0;
}

/* The plugin a section binds to, as bind_section (run.c) finds it. */
static const char *plugin_of(const js_config *c, const char *section)
{
	const js_cfg_entry *e = js_config_find(c, section, "plugin");
	if (e)
		return e->value;
	const js_section_kind_t *sk = js_section_kind(section);
	if (!sk || sk->mandatory_plugin)
		return NULL;
	return sk->def ? sk->def : section + strlen(sk->name);
}

/* Does the run's nozzle insert beads ([nozzle] insert = yes)? */
static int inserts(const js_config *c)
{
	const js_cfg_entry *e = js_config_find(c, "nozzle", "insert");
	int yes = 0;
	return e && js_parse_bool(e->value, &yes) && yes;
}

static int uses_plugin(const js_config *c, const char *name)
{
	for (size_t s = 0; s < c->nsec; s++) {
		const char *p = plugin_of(c, c->sec[s].name);
		if (p && !strcmp(p, name))
			return 1;
	}
	return 0;
}

/* One choice in one section: set it unless the user wrote the key. */
static int apply_one(js_run *r, const char *sec, const char *plugin,
		     const profile_choice *ch, const char *value,
		     const char *origin)
{
	/* a restarted run carries the choices in its checkpointed config:
	 * listed again, not set again */
	const js_cfg_entry *e = js_config_find(&r->cfg, sec, ch->key);
	if (e && strcmp(e->file, origin) != 0)
		return JS_OK;
	if (!e && js_config_set(&r->cfg, sec, ch->key, value, origin, 0,
				r->d) != JS_OK)
		return r->d->status;
	size_t len = strlen(r->profile_set);
	snprintf(r->profile_set + len, sizeof r->profile_set - len,
		 "  %s.%s = %s (%s)\n", sec, ch->key, value, plugin);
	return JS_OK;
}

int js_profile_apply(js_run *r)
{
	const char *name = js_params_get(r->run_p, "profile")->str;
	r->profile = name;
	r->profile_set[0] = '\0';
	if (!strcmp(name, "manual"))
		return JS_OK;
	int v121 = !strcmp(name, "1.21");
	char origin[64];
	snprintf(origin, sizeof origin, "(profile %s)", name);
	const char *file = js_config_file(&r->cfg, origin);
	if (!file)
		return js_diag_set(r->d, JS_ERR_NOMEM, "out of memory");
	int airdrag = uses_plugin(&r->cfg, "airdrag");
	int insertion = inserts(&r->cfg);
	size_t nsec = r->cfg.nsec; /* sections do not change below */
	for (size_t s = 0; s < nsec; s++) {
		const char *sec = r->cfg.sec[s].name;
		const char *plugin = plugin_of(&r->cfg, sec);
		for (size_t k = 0;
		     plugin && k < sizeof choices / sizeof *choices; k++) {
			const profile_choice *ch = &choices[k];
			const char *v = v121 ? ch->v121 : ch->v120;
			if (!v || !has_word(ch->plugins, plugin) ||
			    ((ch->when & WITH_AIRDRAG) && !airdrag) ||
			    ((ch->when & WITH_INSERTION) && !insertion))
				continue;
			if (apply_one(r, sec, plugin, ch, v, file) != JS_OK)
				return r->d->status;
		}
	}
	return JS_OK;
}
