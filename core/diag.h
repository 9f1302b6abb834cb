/* core/diag.h - one error path: a status and a message, set once.
 *
 * Library code fills a js_diag and returns its status; only main() prints it
 * and chooses the exit code (2 for bad input, 1 for a failed run).
 */
#ifndef JS_CORE_DIAG_H
#define JS_CORE_DIAG_H

#include <stdarg.h>

#include "jetspin/plugin.h"

typedef struct js_diag {
	int status; /* js_status; JS_OK when nothing went wrong */
	char msg[2048];
} js_diag;

static inline void js_diag_clear(js_diag *d)
{
	d->status = JS_OK;
	d->msg[0] = '\0';
}

/* Sets the message (the first error wins) and returns st. */
int js_diag_set(js_diag *d, int st, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
int js_diag_vset(js_diag *d, int st, const char *fmt, va_list ap);

/* Appends more text to an existing message (hints, lists). */
void js_diag_append(js_diag *d, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

#endif
