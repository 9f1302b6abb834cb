/* core/legacy.h - reads the original JETSPIN input.dat into the config tree.
 *
 * The legacy file is translated into the same sections an INI case file
 * would give (docs/config.md), each value carrying its input.dat line, so
 * the validation that follows points at the line the user wrote. The
 * mapping of every directive, and the original parser's traps that are
 * deliberately not reproduced, are in docs/legacy-directives.md.
 */
#ifndef JS_CORE_LEGACY_H
#define JS_CORE_LEGACY_H

#include <stdio.h>

#include "config.h"
#include "diag.h"

/* Reads a JETSPIN input.dat (path) into cfg (the INI schema). Directives
 * the original accepts but jetspin does not implement produce a warning line
 * on `warn` (NULL: silent), e.g. "input.dat:17: warning: 'print binary'
 * (developer binary dumps) is not implemented; ignored". Errors:
 * js_diag_set(d, JS_ERR_CONFIG, "file:line: ...") and return JS_ERR_CONFIG
 * (JS_ERR_NOMEM when memory runs out). */
int js_legacy_read(js_config *cfg, const char *path, FILE *warn, js_diag *d);

/* The same from an open stream; name is the file named in the messages
 * (the fuzz harness reads from memory: no file, no system call). */
int js_legacy_read_stream(js_config *cfg, FILE *fp, const char *name,
			  FILE *warn, js_diag *d);

#endif
