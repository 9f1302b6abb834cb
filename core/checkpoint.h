/* core/checkpoint.h - restart files and the output streams they resume.
 *
 * A checkpoint holds the run's config text, the whole jet, the interval
 * sums of the observables, the loop's schedule and the sizes of the output
 * streams, with a format version and a checksum. Restarting truncates each
 * stream to its checkpointed size and appends, so that a run of T and a run
 * of T/2 + restart + T/2 write the same bytes.
 *
 * Format 2 adds one record per plugin instance that has a save op (keyed by
 * its config section, with the plugin's name and the record's length), the
 * js_eval.chain counter, and a checksum (FNV-1a 64) of each stream's first
 * `size` bytes: a restart refuses a stream that is missing, shorter or
 * changed, before it touches any file.
 */
#ifndef JS_CORE_CHECKPOINT_H
#define JS_CORE_CHECKPOINT_H

#include <stdio.h>

#include "config.h"
#include "diag.h"
#include "jetspin/plugin.h"

typedef struct js_run js_run;

#define JS_CKPT_VERSION 4u
/* the oldest format read: 3 (4 added the event prediction's history) */
#define JS_CKPT_OLDEST 3u

typedef struct js_stream {
	char *name; /* inside output_dir */
	FILE *f;
	long resume_size; /* -1: not resumed */
	/* format 2: FNV-1a 64 of the first `hashed` bytes of the file, kept
	 * up to date at each checkpoint (only the new bytes are read) */
	unsigned long long hash;
	long hashed;
} js_stream;

/* Writes a checkpoint to output_dir/name (temporary file, fsync, rename). */
int js_checkpoint_write(js_run *r, const char *name);

/* Reads a checkpoint's config text into r->cfg and keeps the rest for
 * js_checkpoint_apply(), called once the run is set up. */
int js_checkpoint_load(js_run *r, const char *path, js_diag *d);
int js_checkpoint_apply(js_run *r);

/* Plugin records (host ckpt_write/ckpt_read): append bytes to the record
 * being saved, read the next bytes of the record being loaded (an error
 * naming the instance past its end). */
int js_ckpt_put(js_ckpt *ck, const void *data, size_t n);
int js_ckpt_get(js_ckpt *ck, void *data, size_t n);

/* Restart rules: refuses (JS_ERR_CONFIG, message naming the key and why)
 * an override `--set section.key=value` given with --restart that would
 * redefine the units or the model of the checkpointed run (restart_rules.c).
 * cfg is the checkpoint's config. */
int js_restart_check_set(const js_config *cfg, const char *section,
			 const char *key, const char *value, js_diag *d);

/* Output streams (host open_output/close_output). */
int js_stream_open(js_run *r, const char *name, FILE **f, int *resumed);
int js_stream_close(js_run *r, FILE *f);
void js_streams_close_all(js_run *r);

#endif
