/* core/checkpoint.c - restart files: write (atomic), read (checked), apply;
 * and the output streams whose sizes a checkpoint records. */
#include "checkpoint.h"

#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "jetcore.h"
#include "run.h"

static const char magic[8] = {'J', 'S', 'C', 'K', 'P', 'T', '\r', '\n'};

static uint64_t fnv1a(const unsigned char *p, size_t n)
{
	uint64_t h = 1469598103934665603ull;
	for (size_t i = 0; i < n; i++)
		h = (h ^ p[i]) * 1099511628211ull;
	return h;
}

/* ---- a growing byte buffer ---------------------------------------------- */

typedef struct buf {
	unsigned char *p;
	size_t n, cap, pos; /* pos: read cursor */
	int bad;
} buf;

static void put(buf *b, const void *data, size_t n)
{
	if (b->bad)
		return;
	if (b->n + n > b->cap) {
		size_t cap = b->cap ? 2 * b->cap : 4096;
		while (cap < b->n + n)
			cap *= 2;
		unsigned char *p = realloc(b->p, cap);
		if (!p) {
			b->bad = 1;
			return;
		}
		b->p = p;
		b->cap = cap;
	}
	memcpy(b->p + b->n, data, n);
	b->n += n;
}

static void put_u64(buf *b, uint64_t v)
{
	put(b, &v, sizeof v);
}

static void put_f64(buf *b, double v)
{
	put(b, &v, sizeof v);
}

static void put_str(buf *b, const char *s)
{
	put_u64(b, strlen(s));
	put(b, s, strlen(s));
}

static int get(buf *b, void *out, size_t n)
{
	if (b->bad || b->pos + n > b->n) {
		b->bad = 1;
		memset(out, 0, n);
		return 0;
	}
	memcpy(out, b->p + b->pos, n);
	b->pos += n;
	return 1;
}

static uint64_t get_u64(buf *b)
{
	uint64_t v;
	get(b, &v, sizeof v);
	return v;
}

static double get_f64(buf *b)
{
	double v;
	get(b, &v, sizeof v);
	return v;
}

/* Returns a malloc'ed string, or NULL on a short or absurd record. */
static char *get_str(buf *b)
{
	uint64_t n = get_u64(b);
	if (b->bad || n > b->n - b->pos) {
		b->bad = 1;
		return NULL;
	}
	char *s = malloc(n + 1);
	if (!s) {
		b->bad = 1;
		return NULL;
	}
	get(b, s, n);
	s[n] = '\0';
	return s;
}

/* The interval sums and counters that a continued run must not lose. */
static void obs_io(buf *b, js_obs *o, int write)
{
	double *d[] = {&o->ins_q, &o->ins_m, &o->rem_q, &o->rem_m, &o->rem_v,
		       &o->rem_sv, &o->rem_r, &o->sum_vn, &o->sum_lp, &o->sum_w, &o->mxst,
		       &o->mxsx, &o->t_last_print, &o->rel_v, &o->rel_v_prev,
		       &o->lp_prev};
	unsigned long long *u[] = {&o->nrem, &o->nsteps, &o->removed_total,
				   &o->nref, &o->nprints};
	for (size_t k = 0; k < sizeof d / sizeof d[0]; k++) {
		if (write)
			put_f64(b, *d[k]);
		else
			*d[k] = get_f64(b);
	}
	for (size_t k = 0; k < sizeof u / sizeof u[0]; k++) {
		if (write)
			put_u64(b, *u[k]);
		else
			*u[k] = get_u64(b);
	}
}

int js_checkpoint_write(js_run *r, const char *name)
{
	if (r->comm.rank != 0)
		return JS_OK;
	js_jet *j = &r->jet;
	buf b = {0};
	put(&b, magic, sizeof magic);
	put_u64(&b, JS_CKPT_VERSION);
	put_u64(&b, ((uint64_t)JS_ABI_MAJOR << 32) | JS_ABI_FLAGS);
	char *text = NULL;
	size_t tlen = 0;
	FILE *mem = open_memstream(&text, &tlen);
	if (!mem || js_config_write_ini(&r->cfg, mem) != JS_OK) {
		if (mem)
			fclose(mem);
		free(text);
		free(b.p);
		return js_diag_set(r->d, JS_ERR_NOMEM,
				   "checkpoint: out of memory");
	}
	fclose(mem);
	put_str(&b, text);
	free(text);
	put_u64(&b, (uint64_t)j->dim);
	put_u64(&b, j->n);
	put_u64(&b, j->blocked == JS_NONE ? UINT64_MAX : j->blocked);
	put_f64(&b, j->t);
	put_u64(&b, j->nstep);
	put_u64(&b, r->nbeads);
	for (size_t k = 0; k < r->nbeads; k++)
		put_str(&b, r->beads[k].decl->name);
	put(&b, j->state, (size_t)j->ncomp * j->n * sizeof(double));
	put(&b, j->m, j->n * sizeof(double));
	put(&b, j->q, j->n * sizeof(double));
	put(&b, j->vol, j->n * sizeof(double));
	put(&b, j->frozen, j->n);
	obs_io(&b, &r->obs, 1);
	put_f64(&b, r->h_next);
	put_u64(&b, r->steps_rejected);
	put_u64(&b, r->sys.nrhs);
	put_u64(&b, r->noutputs);
	for (size_t k = 0; k < r->noutputs; k++) {
		put_str(&b, r->outputs[k]->section);
		put_f64(&b, r->outputs[k]->next_write);
	}
	put_u64(&b, r->nstreams);
	for (size_t k = 0; k < r->nstreams; k++) {
		js_stream *s = &r->streams[k];
		long size = 0;
		if (s->f) {
			fflush(s->f);
			size = ftell(s->f);
		} else {
			size = s->resume_size;
		}
		put_str(&b, s->name);
		put_u64(&b, (uint64_t)(size < 0 ? 0 : size));
	}
	uint64_t sum = fnv1a(b.p, b.n);
	put_u64(&b, sum);
	if (b.bad) {
		free(b.p);
		return js_diag_set(r->d, JS_ERR_NOMEM,
				   "checkpoint: out of memory");
	}
	char path[4200], tmp[4300];
	snprintf(path, sizeof path, "%s/%s", r->output_dir, name);
	snprintf(tmp, sizeof tmp, "%s.tmp", path);
	int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC, 0644);
	int rc = JS_OK;
	if (fd < 0) {
		rc = js_diag_set(r->d, JS_ERR_IO, "checkpoint: cannot create %s: %s",
				 tmp, strerror(errno));
	} else {
		size_t off = 0;
		while (off < b.n) {
			ssize_t w = write(fd, b.p + off, b.n - off);
			if (w < 0 && errno == EINTR)
				continue;
			if (w <= 0)
				break;
			off += (size_t)w;
		}
		/* the rename makes the new file visible only once it is whole */
		if (off != b.n || fsync(fd) != 0)
			rc = js_diag_set(r->d, JS_ERR_IO,
					 "checkpoint: cannot write %s (disk "
					 "full?): %s",
					 tmp, strerror(errno));
		close(fd);
		if (rc == JS_OK && rename(tmp, path) != 0)
			rc = js_diag_set(r->d, JS_ERR_IO,
					 "checkpoint: cannot rename %s: %s", tmp,
					 strerror(errno));
		if (rc != JS_OK)
			unlink(tmp);
	}
	free(b.p);
	return rc;
}

int js_checkpoint_load(js_run *r, const char *path, js_diag *d)
{
	FILE *f = fopen(path, "rb");
	if (!f)
		return js_diag_set(d, JS_ERR_CONFIG, "%s: cannot open: %s", path,
				   strerror(errno));
	buf *b = calloc(1, sizeof *b);
	if (!b) {
		fclose(f);
		return js_diag_set(d, JS_ERR_NOMEM, "out of memory");
	}
	unsigned char chunk[65536];
	size_t got;
	while ((got = fread(chunk, 1, sizeof chunk, f)) > 0)
		put(b, chunk, got);
	fclose(f);
	char head[8];
	if (b->bad || b->n < sizeof magic + 24 || !get(b, head, sizeof head) ||
	    memcmp(head, magic, sizeof magic) != 0) {
		free(b->p);
		free(b);
		return js_diag_set(d, JS_ERR_CONFIG,
				   "%s: not a jetspin checkpoint", path);
	}
	uint64_t stored;
	memcpy(&stored, b->p + b->n - 8, 8);
	if (fnv1a(b->p, b->n - 8) != stored) {
		free(b->p);
		free(b);
		return js_diag_set(d, JS_ERR_CONFIG,
				   "%s: checksum mismatch: the checkpoint is "
				   "damaged or truncated",
				   path);
	}
	b->n -= 8;
	uint64_t version = get_u64(b), abi = get_u64(b);
	if (version != JS_CKPT_VERSION ||
	    abi != (((uint64_t)JS_ABI_MAJOR << 32) | JS_ABI_FLAGS)) {
		free(b->p);
		free(b);
		return js_diag_set(d, JS_ERR_CONFIG,
				   "%s: checkpoint format %llu (ABI %llu) is "
				   "not this jetspin's format %u (ABI %d)",
				   path, (unsigned long long)version,
				   (unsigned long long)(abi >> 32),
				   JS_CKPT_VERSION, JS_ABI_MAJOR);
	}
	char *text = get_str(b);
	if (!text) {
		free(b->p);
		free(b);
		return js_diag_set(d, JS_ERR_CONFIG, "%s: truncated checkpoint",
				   path);
	}
	FILE *mem = fmemopen(text, strlen(text), "r");
	char name[4200];
	snprintf(name, sizeof name, "%s (config)", path);
	int rc = mem ? js_config_read_ini_stream(&r->cfg, mem, name, d)
		     : js_diag_set(d, JS_ERR_NOMEM, "out of memory");
	if (mem)
		fclose(mem);
	free(text);
	if (rc != JS_OK) {
		free(b->p);
		free(b);
		return rc;
	}
	r->restart = b;
	return JS_OK;
}

static void add_resume(js_run *r, const char *name, long size);

/* The state's columns are those of the plugins' components when the
 * checkpoint was written: the same names in the same order. */
static int check_components(js_run *r, buf *b)
{
	uint64_t nb = get_u64(b);
	if (b->bad || nb != r->nbeads)
		return js_diag_set(r->d, JS_ERR_CONFIG,
				   "checkpoint: it holds %llu per-bead "
				   "components of plugins, this run declares "
				   "%zu; were the plugins rebuilt?",
				   (unsigned long long)nb, r->nbeads);
	for (size_t k = 0; k < r->nbeads; k++) {
		char *name = get_str(b);
		int same = name && !strcmp(name, r->beads[k].decl->name);
		int rc = same ? JS_OK
			      : js_diag_set(r->d, JS_ERR_CONFIG,
					    "checkpoint: per-bead component %zu "
					    "is '%s' there and '%s' in this run",
					    k, name ? name : "?",
					    r->beads[k].decl->name);
		free(name);
		if (rc != JS_OK)
			return rc;
	}
	return JS_OK;
}

int js_checkpoint_apply(js_run *r)
{
	buf *b = r->restart;
	js_jet *j = &r->jet;
	int dim = (int)get_u64(b);
	size_t n = get_u64(b);
	uint64_t blocked = get_u64(b);
	if (b->bad || dim != j->dim || n < 2 || n > (1u << 30))
		return js_diag_set(r->d, JS_ERR_CONFIG,
				   "checkpoint: its jet (%d-D, %zu beads) does "
				   "not fit this run (%d-D)",
				   dim, n, j->dim);
	if (js_jet_set_count(j, n) != JS_OK)
		return js_diag_set(r->d, JS_ERR_NOMEM, "out of memory");
	j->blocked = blocked == UINT64_MAX ? JS_NONE : (size_t)blocked;
	j->t = get_f64(b);
	j->nstep = get_u64(b);
	if (check_components(r, b) != JS_OK)
		return r->d->status;
	get(b, j->state, (size_t)j->ncomp * n * sizeof(double));
	get(b, j->m, n * sizeof(double));
	get(b, j->q, n * sizeof(double));
	get(b, j->vol, n * sizeof(double));
	get(b, j->frozen, n);
	obs_io(b, &r->obs, 0);
	r->h_next = get_f64(b);
	r->steps_rejected = get_u64(b);
	r->sys.nrhs = get_u64(b);
	uint64_t nout = get_u64(b);
	for (uint64_t k = 0; k < nout && !b->bad; k++) {
		char *sec = get_str(b);
		double next = get_f64(b);
		for (size_t o = 0; sec && o < r->noutputs; o++)
			if (strcmp(r->outputs[o]->section, sec) == 0)
				r->outputs[o]->next_write = next;
		free(sec);
	}
	uint64_t nstream = get_u64(b);
	for (uint64_t k = 0; k < nstream && !b->bad; k++) {
		char *name = get_str(b);
		long size = (long)get_u64(b);
		if (name)
			add_resume(r, name, size);
		free(name);
	}
	if (b->bad || (j->blocked != JS_NONE && j->blocked + 2 != n))
		return js_diag_set(r->d, JS_ERR_CONFIG,
				   "checkpoint: truncated or inconsistent");
	r->restarted = 1;
	return js_system_resize(&r->sys) == JS_OK
		       ? JS_OK
		       : js_diag_set(r->d, JS_ERR_NOMEM, "out of memory");
}

/* ---- streams ---------------------------------------------------------------- */

static js_stream *find_stream(js_run *r, const char *name)
{
	for (size_t k = 0; k < r->nstreams; k++)
		if (strcmp(r->streams[k].name, name) == 0)
			return &r->streams[k];
	return NULL;
}

static js_stream *push_stream(js_run *r, const char *name)
{
	js_stream *s = realloc(r->streams, (r->nstreams + 1) * sizeof *s);
	if (!s)
		return NULL;
	r->streams = s;
	s = &r->streams[r->nstreams];
	s->name = malloc(strlen(name) + 1);
	if (!s->name)
		return NULL;
	strcpy(s->name, name);
	s->f = NULL;
	s->resume_size = -1;
	r->nstreams++;
	return s;
}

static void add_resume(js_run *r, const char *name, long size)
{
	js_stream *s = find_stream(r, name);
	if (!s)
		s = push_stream(r, name);
	if (s)
		s->resume_size = size;
}

int js_stream_open(js_run *r, const char *name, FILE **out, int *resumed)
{
	*out = NULL;
	if (resumed)
		*resumed = 0;
	js_stream *s = find_stream(r, name);
	if (s && s->f)
		return js_diag_set(r->d, JS_ERR_CONFIG,
				   "output file %s is written by two outputs; "
				   "give one of them another file name",
				   name);
	if (!s && !(s = push_stream(r, name)))
		return js_diag_set(r->d, JS_ERR_NOMEM, "out of memory");
	char path[4200];
	snprintf(path, sizeof path, "%s/%s", r->output_dir, name);
	/* a file name may name folders inside output_dir: make them */
	for (char *p = path + strlen(r->output_dir) + 1; *p; p++) {
		if (*p != '/')
			continue;
		*p = '\0';
		int bad = mkdir(path, 0777) != 0 && errno != EEXIST;
		*p = '/';
		if (bad)
			return js_diag_set(r->d, JS_ERR_IO,
					   "cannot create the folder of %s: %s",
					   path, strerror(errno));
	}
	if (s->resume_size >= 0) {
		/* drop whatever was written after the checkpoint */
		if (truncate(path, s->resume_size) != 0 ||
		    !(s->f = fopen(path, "a")) || fseek(s->f, 0, SEEK_END) != 0)
			return js_diag_set(r->d, JS_ERR_IO,
					   "restart: cannot resume %s: %s", path,
					   strerror(errno));
		if (resumed)
			*resumed = 1;
	} else if (!(s->f = fopen(path, "w"))) {
		return js_diag_set(r->d, JS_ERR_IO, "cannot open %s: %s", path,
				   strerror(errno));
	}
	*out = s->f;
	return JS_OK;
}

int js_stream_close(js_run *r, FILE *f)
{
	for (size_t k = 0; k < r->nstreams; k++) {
		js_stream *s = &r->streams[k];
		if (s->f != f || !f)
			continue;
		long size = ftell(f);
		int bad = ferror(f);
		s->f = NULL;
		s->resume_size = size; /* a later checkpoint keeps it whole */
		if (fclose(f) != 0 || bad)
			return js_diag_set(r->d, JS_ERR_IO,
					   "closing %s/%s failed (disk full?)",
					   r->output_dir, s->name);
		return JS_OK;
	}
	return js_diag_set(r->d, JS_ERR, "close_output: not an output stream");
}

void js_streams_close_all(js_run *r)
{
	for (size_t k = 0; k < r->nstreams; k++) {
		if (r->streams[k].f)
			fclose(r->streams[k].f);
		free(r->streams[k].name);
	}
	free(r->streams);
	r->streams = NULL;
	r->nstreams = 0;
	if (r->restart) {
		buf *b = r->restart;
		free(b->p);
		free(b);
		r->restart = NULL;
	}
}
