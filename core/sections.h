/* core/sections.h - declared tables of the core sections [run], [jet], [air].
 */
#ifndef JS_CORE_SECTIONS_H
#define JS_CORE_SECTIONS_H

#include "jetspin/plugin.h"

extern const js_param_decl js_run_decl[];
extern const size_t js_run_ndecl;
extern const js_param_decl js_jet_decl[];
extern const size_t js_jet_ndecl;
extern const js_param_decl js_air_decl[];
extern const size_t js_air_ndecl;
extern const js_param_decl js_nozzle_array_decl[]; /* nozzles.c */
extern const size_t js_nozzle_array_ndecl;

/* The sections that bind a plugin: an exact name, or a prefix ending in
 * '.' (force.NAME, output.NAME); def is the default plugin (NULL: the part
 * after the prefix). */
typedef struct js_section_kind_t {
	const char *name;
	js_plugin_kind kind;
	const char *def;
	int mandatory_plugin;
} js_section_kind_t;

/* The entry for a section name, or NULL for [run], [jet] and unknown
 * sections. */
const js_section_kind_t *js_section_kind(const char *sec);

#endif
