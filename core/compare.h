/* core/compare.h - `jetspin compare A B`: are two runs' steady-state means
 * the same within their statistical errors? */
#ifndef JS_CORE_COMPARE_H
#define JS_CORE_COMPARE_H

#include <stdio.h>

#include "diag.h"

/* Runs the command on its arguments (argv[0] is "compare"), printing the
 * table and the verdict line to out. Returns JS_OK and sets *differs (1
 * when some key differs at more than 3 standard errors), or JS_ERR_CONFIG
 * (bad arguments or files) with the message in d. */
int js_compare_main(int argc, char **argv, FILE *out, int *differs, js_diag *d);

#endif
