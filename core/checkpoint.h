/* core/checkpoint.h - restart files and the output streams they resume.
 *
 * A checkpoint holds the run's config text, the whole jet, the interval
 * sums of the observables, the loop's schedule and the sizes of the output
 * streams, with a format version and a checksum. Restarting truncates each
 * stream to its checkpointed size and appends, so that a run of T and a run
 * of T/2 + restart + T/2 write the same bytes.
 */
#ifndef JS_CORE_CHECKPOINT_H
#define JS_CORE_CHECKPOINT_H

#include <stdio.h>

#include "diag.h"

typedef struct js_run js_run;

#define JS_CKPT_VERSION 2u

typedef struct js_stream {
	char *name; /* inside output_dir */
	FILE *f;
	long resume_size; /* -1: not resumed */
} js_stream;

/* Writes a checkpoint to output_dir/name (temporary file, fsync, rename). */
int js_checkpoint_write(js_run *r, const char *name);

/* Reads a checkpoint's config text into r->cfg and keeps the rest for
 * js_checkpoint_apply(), called once the run is set up. */
int js_checkpoint_load(js_run *r, const char *path, js_diag *d);
int js_checkpoint_apply(js_run *r);

/* Output streams (host open_output/close_output). */
int js_stream_open(js_run *r, const char *name, FILE **f, int *resumed);
int js_stream_close(js_run *r, FILE *f);
void js_streams_close_all(js_run *r);

#endif
