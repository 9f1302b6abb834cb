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

/* The statistics file path (csv or table with a header of key names and a
 * column t in s): for each of the nk keys, the mean over the rows with t in
 * [w0, w1] and its batch-means standard error (nb batches; NAN with fewer
 * rows), NAN for a key the file lacks; *nrows: the rows in the window.
 * Returns JS_OK or JS_ERR_CONFIG (unreadable file) with the message in d. */
int js_window_means(const char *path, const char *const *keys, size_t nk,
		    double w0, double w1, int nb, double *mean, double *se,
		    size_t *nrows, js_diag *d);

#endif
