/* core/diag.c - the single error record of an operation. */
#include "diag.h"

#include <stdio.h>
#include <string.h>

/* A value given on the command line has the origin "--set ARG" and line 0
 * (js_config_override_at); the messages print every origin as file:line,
 * and a line 0 of an argument means nothing: "--set a.b=1:0: " reads
 * "--set a.b=1: ". */
static void drop_line_of_argument(char *msg)
{
	char *at = strstr(msg, "--set ");
	char *zero = at ? strstr(at, ":0: ") : NULL;
	if (zero)
		memmove(zero, zero + 2, strlen(zero + 2) + 1);
}

int js_diag_vset(js_diag *d, int st, const char *fmt, va_list ap)
{
	if (!d)
		return st;
	if (d->status != JS_OK) /* keep the first, root-cause message */
		return d->status;
	d->status = st;
	vsnprintf(d->msg, sizeof d->msg, fmt, ap);
	drop_line_of_argument(d->msg);
	return st;
}

int js_diag_set(js_diag *d, int st, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	int rc = js_diag_vset(d, st, fmt, ap);
	va_end(ap);
	return rc;
}

void js_diag_append(js_diag *d, const char *fmt, ...)
{
	if (!d)
		return;
	size_t len = strlen(d->msg);
	if (len + 1 >= sizeof d->msg)
		return;
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(d->msg + len, sizeof d->msg - len, fmt, ap);
	va_end(ap);
}
