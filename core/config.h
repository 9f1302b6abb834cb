/* core/config.h - the config tree: sections of key = value with origins.
 *
 * Both front ends fill the same tree: the INI reader (config.c) and the
 * legacy input.dat adapter (legacy.c). Validation against the declared
 * parameter tables happens later (params.c), so every message can name the
 * file and line a value came from.
 */
#ifndef JS_CORE_CONFIG_H
#define JS_CORE_CONFIG_H

#include <stdio.h>

#include "diag.h"

typedef struct js_cfg_entry {
	char *section;
	char *key;
	char *value;
	const char *file; /* owned by the config (files[]) */
	int line;
	int used; /* claimed by a section's validation */
} js_cfg_entry;

typedef struct js_cfg_section {
	char *name;
	const char *file;
	int line;
} js_cfg_section;

typedef struct js_config {
	js_cfg_entry *e;
	size_t n, cap;
	js_cfg_section *sec;
	size_t nsec, capsec;
	char **files;
	size_t nfiles;
} js_config;

void js_config_init(js_config *c);
void js_config_free(js_config *c);

/* Records a file name and returns the stable copy used in entries. */
const char *js_config_file(js_config *c, const char *path);

/* Declares a section (once: a second declaration is an error). */
int js_config_add_section(js_config *c, const char *name, const char *file,
			  int line, js_diag *d);

/* Adds section.key = value. A key given twice in a section is an error that
 * names both lines. The section is declared implicitly if needed. */
int js_config_set(js_config *c, const char *section, const char *key,
		  const char *value, const char *file, int line, js_diag *d);

/* Replaces or adds a value (command-line overrides, sweeps). */
/* The same, naming where the value came from (messages print the origin
 * instead of file:line; "--set ARG" for the command line, see diag.c) */
int js_config_override_at(js_config *c, const char *section, const char *key,
			  const char *value, const char *origin, js_diag *d);
int js_config_override(js_config *c, const char *section, const char *key,
		       const char *value, js_diag *d);

js_cfg_entry *js_config_find(const js_config *c, const char *section,
			     const char *key);
const js_cfg_section *js_config_find_section(const js_config *c,
					     const char *name);

/* Deep copy of src into an empty dst, keeping every origin, leaving out
 * the section `skip` (NULL: none). */
int js_config_copy(js_config *dst, const js_config *src, const char *skip,
		   js_diag *d);

/* Reads an INI file with inih (inline comments with ';', '#' lines). */
int js_config_read_ini(js_config *c, const char *path, js_diag *d);

/* The same from an open stream; `name` is used in messages. */
int js_config_read_ini_stream(js_config *c, FILE *fp, const char *name,
			      js_diag *d);

/* Writes the tree as INI, sections in first-seen order. */
int js_config_write_ini(const js_config *c, FILE *out);

#endif
