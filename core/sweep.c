/* core/sweep.c - parameter sweeps: many cases of one config in one job.
 *
 * [sweep] lists the swept keys as `section.key = values` (a list, or
 * `lin A B N` / `log A B N`) next to its own settings. Cases are the full
 * grid or a one-at-a-time scan around the base config, times the seeds. The
 * MPI world is split into groups of ranks_per_case ranks; each group takes
 * the next case from a shared counter as soon as it is free, so short and
 * long cases balance. Every case runs in its own folder with its resolved
 * config beside its outputs; a case that fails is recorded with its message
 * and the sweep goes on; a finished case (its result.csv exists) is not run
 * again, so a sweep can be resumed.
 */
#include "sweep.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "params.h"
#include "run.h"

static const js_param_decl sweep_decl[] = {
	{"mode", JS_PT_CHOICE, "grid", JS_DIM_NONE, 0, 0, 0, "grid|oaat",
	 "grid: every combination; oaat: one parameter at a time around the "
	 "base config's values"},
	{"seeds", JS_PT_LIST, "", JS_DIM_NONE, 0, 0, 0, NULL,
	 "run.seed values: every case runs once per seed"},
	{"ranks_per_case", JS_PT_INT, "1", JS_DIM_NONE, JS_PF_MIN, 1, 0, NULL,
	 "MPI ranks that run one case together"},
	{"keys", JS_PT_LIST, NULL, JS_DIM_NONE, 0, 0, 0, NULL,
	 "print keys whose steady-state means go into the summary"},
	{"window", JS_PT_LIST, NULL, JS_DIM_NONE, 0, 0, 0, NULL,
	 "start and end (s) of the averaging window"},
	{"output_dir", JS_PT_STRING, "sweep", JS_DIM_NONE, 0, 0, 0, NULL,
	 "folder of the sweep: case_NNNN/ folders, summary.csv, plots"},
	{"plot", JS_PT_BOOL, "yes", JS_DIM_NONE, 0, 0, 0, NULL,
	 "draw each key against each swept parameter with gnuplot"},
};
#define NDECL (sizeof sweep_decl / sizeof sweep_decl[0])

typedef struct swept {
	char *key;      /* section.key */
	char **values;  /* as text */
	size_t nvalues;
	int base;       /* oaat: index of the base value, or -1 */
} swept;

typedef struct sweep {
	js_config *cfg;
	js_params *p;
	swept *par;
	size_t npar;
	size_t ncases, nseeds;
	int *choice;   /* ncases x npar value indices, -1: base config value */
	const js_value *keys, *seeds;
	double w0, w1;
	const char *dir;
} sweep;

static char *dup_str(const char *s)
{
	size_t n = strlen(s) + 1;
	char *p = malloc(n);
	if (p)
		memcpy(p, s, n);
	return p;
}

static void free_sweep(sweep *s)
{
	for (size_t i = 0; i < s->npar; i++) {
		for (size_t k = 0; k < s->par[i].nvalues; k++)
			free(s->par[i].values[k]);
		free(s->par[i].values);
		free(s->par[i].key);
	}
	free(s->par);
	free(s->choice);
	js_params_free(s->p);
}

/* "lin A B N", "log A B N" or a plain list of values. */
static int parse_values(swept *w, const js_cfg_entry *e, js_diag *d)
{
	char kind[8];
	double a, b;
	int n, used = 0;
	if (sscanf(e->value, "%7s %lf %lf %d %n", kind, &a, &b, &n, &used) >= 4 &&
	    (!strcmp(kind, "lin") || !strcmp(kind, "log"))) {
		if (e->value[used] != '\0' || n < 2 || n > 100000 ||
		    (!strcmp(kind, "log") && (a <= 0 || b <= 0)))
			return js_diag_set(d, JS_ERR_CONFIG,
					   "%s:%d: sweep.%s: expected '%s A B N' "
					   "with N >= 2%s",
					   e->file, e->line, e->key, kind,
					   kind[1] == 'o' ? " and A, B > 0" : "");
		w->values = calloc((size_t)n, sizeof *w->values);
		if (!w->values)
			return js_diag_set(d, JS_ERR_NOMEM, "out of memory");
		for (int k = 0; k < n; k++) {
			double f = (double)k / (n - 1), v;
			v = kind[1] == 'i' ? a + (b - a) * f
					   : exp(log(a) + (log(b) - log(a)) * f);
			char txt[64];
			snprintf(txt, sizeof txt, "%.12g", v);
			w->values[k] = dup_str(txt);
		}
		w->nvalues = (size_t)n;
		return JS_OK;
	}
	const char *p = e->value;
	while (*p) {
		while (*p == ' ' || *p == '\t' || *p == ',')
			p++;
		if (!*p)
			break;
		const char *q = p;
		while (*q && *q != ' ' && *q != '\t' && *q != ',')
			q++;
		char **nv = realloc(w->values, (w->nvalues + 1) * sizeof *nv);
		if (!nv)
			return js_diag_set(d, JS_ERR_NOMEM, "out of memory");
		w->values = nv;
		w->values[w->nvalues] = malloc((size_t)(q - p) + 1);
		if (!w->values[w->nvalues])
			return js_diag_set(d, JS_ERR_NOMEM, "out of memory");
		memcpy(w->values[w->nvalues], p, (size_t)(q - p));
		w->values[w->nvalues++][q - p] = '\0';
		p = q;
	}
	if (!w->nvalues)
		return js_diag_set(d, JS_ERR_CONFIG,
				   "%s:%d: sweep.%s: no values", e->file,
				   e->line, e->key);
	return JS_OK;
}

static int build(sweep *s, js_config *cfg, js_diag *d)
{
	memset(s, 0, sizeof *s);
	s->cfg = cfg;
	static const char *const none[] = {NULL};
	/* swept keys are the dotted ones; js_params_build must skip them */
	const char **skip = calloc(cfg->n + 1, sizeof *skip);
	if (!skip)
		return js_diag_set(d, JS_ERR_NOMEM, "out of memory");
	size_t ns = 0;
	for (size_t i = 0; i < cfg->n; i++)
		if (!strcmp(cfg->e[i].section, "sweep") &&
		    strchr(cfg->e[i].key, '.'))
			skip[ns++] = cfg->e[i].key;
	int rc = js_params_build(&s->p, cfg, "sweep", sweep_decl, NDECL,
				 ns ? skip : none, NULL, d);
	free(skip);
	if (rc != JS_OK)
		return rc;
	s->keys = js_params_get(s->p, "keys");
	s->seeds = js_params_get(s->p, "seeds");
	s->dir = js_params_get(s->p, "output_dir")->str;
	const js_value *w = js_params_get(s->p, "window");
	if (w->nitems != 2 || !js_parse_double(w->items[0], &s->w0) ||
	    !js_parse_double(w->items[1], &s->w1) || !(s->w1 > s->w0))
		return js_diag_set(d, JS_ERR_CONFIG,
				   "%s:%d: sweep.window: expected two times in "
				   "s, start < end",
				   w->file, w->line);
	for (size_t i = 0; i < s->seeds->nitems; i++) {
		long dummy;
		char *end;
		dummy = strtol(s->seeds->items[i], &end, 10);
		if (*end || dummy < 0)
			return js_diag_set(d, JS_ERR_CONFIG,
					   "%s:%d: sweep.seeds: '%s' is not a "
					   "seed (an integer >= 0)",
					   s->seeds->file, s->seeds->line,
					   s->seeds->items[i]);
	}
	for (size_t i = 0; i < cfg->n; i++) {
		const js_cfg_entry *e = &cfg->e[i];
		if (strcmp(e->section, "sweep") || !strchr(e->key, '.'))
			continue;
		swept *np = realloc(s->par, (s->npar + 1) * sizeof *np);
		if (!np)
			return js_diag_set(d, JS_ERR_NOMEM, "out of memory");
		s->par = np;
		swept *p = &s->par[s->npar++];
		memset(p, 0, sizeof *p);
		p->key = dup_str(e->key);
		if (!p->key || parse_values(p, e, d) != JS_OK)
			return d->status ? d->status : JS_ERR_NOMEM;
		const char *dot = strrchr(e->key, '.');
		char sec[256];
		snprintf(sec, sizeof sec, "%.*s", (int)(dot - e->key), e->key);
		if (!strcmp(sec, "sweep") || !js_config_find_section(cfg, sec))
			return js_diag_set(d, JS_ERR_CONFIG,
					   "%s:%d: sweep.%s: the config has no "
					   "section [%s] to sweep",
					   e->file, e->line, e->key, sec);
	}
	/* no swept parameter but seeds: one setting, an ensemble of
	 * realizations */
	if (!s->npar && s->seeds->nitems < 2)
		return js_diag_set(d, JS_ERR_CONFIG,
				   "[sweep]: no swept parameter; write "
				   "section.key = values (e.g. field.potential "
				   "= 20 25 30), or seeds = two or more seeds "
				   "for an ensemble of one setting");
	int oaat = !strcmp(js_params_get(s->p, "mode")->str, "oaat");
	size_t n = 1; /* oaat: the base case, then one case per value */
	for (size_t i = 0; i < s->npar; i++)
		n = oaat ? n + s->par[i].nvalues : n * s->par[i].nvalues;
	s->ncases = n;
	s->nseeds = s->seeds->nitems ? s->seeds->nitems : 1;
	s->choice = malloc((n * s->npar + 1) * sizeof *s->choice);
	if (!s->choice)
		return js_diag_set(d, JS_ERR_NOMEM, "out of memory");
	for (size_t c = 0; c < n; c++) {
		int *ch = s->choice + c * s->npar;
		if (oaat) {
			/* case 0 is the base config; then each value of each
			 * parameter with the others at their base values */
			size_t k = c ? c - 1 : 0;
			for (size_t i = 0; i < s->npar; i++)
				ch[i] = -1;
			for (size_t i = 0; c && i < s->npar; i++) {
				if (k < s->par[i].nvalues) {
					ch[i] = (int)k;
					break;
				}
				k -= s->par[i].nvalues;
			}
		} else {
			size_t r = c;
			for (size_t i = s->npar; i-- > 0;) {
				ch[i] = (int)(r % s->par[i].nvalues);
				r /= s->par[i].nvalues;
			}
		}
	}
	return JS_OK;
}

static const char *base_value(const sweep *s, size_t i)
{
	const char *dot = strrchr(s->par[i].key, '.');
	char sec[256];
	snprintf(sec, sizeof sec, "%.*s", (int)(dot - s->par[i].key),
		 s->par[i].key);
	const js_cfg_entry *e = js_config_find(s->cfg, sec, dot + 1);
	return e ? e->value : "(default)";
}

static const char *value_of(const sweep *s, size_t c, size_t i)
{
	int k = s->choice[c * s->npar + i];
	return k < 0 ? base_value(s, i) : s->par[i].values[k];
}

static int mkdir_one(const char *path)
{
	return mkdir(path, 0777) == 0 || errno == EEXIST ? 0 : -1;
}

/* Mean and standard error over the print rows inside the window. */
static void window_stats(const char *csv, const sweep *s, double *mean,
			 double *se, int *nrows)
{
	size_t nk = s->keys->nitems;
	double *sum = calloc(nk, sizeof *sum), *sq = calloc(nk, sizeof *sq);
	int n = 0;
	FILE *f = fopen(csv, "r");
	char line[8192];
	if (f && sum && sq && fgets(line, sizeof line, f)) { /* header */
		while (fgets(line, sizeof line, f)) {
			char *p = line, *end;
			strtod(p, &end); /* step */
			p = end + (*end == ',');
			double t = strtod(p, &end);
			p = end + (*end == ',');
			if (t < s->w0 - 1e-12 || t > s->w1 + 1e-12)
				continue;
			for (size_t k = 0; k < nk; k++) {
				double v = strtod(p, &end);
				p = end + (*end == ',');
				sum[k] += v;
				sq[k] += v * v;
			}
			n++;
		}
	}
	if (f)
		fclose(f);
	for (size_t k = 0; k < nk; k++) {
		mean[k] = n ? sum[k] / n : NAN;
		double var = n > 1 ? (sq[k] - n * mean[k] * mean[k]) / (n - 1) : NAN;
		se[k] = n > 1 ? sqrt(fmax(var, 0.0) / n) : NAN;
	}
	*nrows = n;
	free(sum);
	free(sq);
}

static void csv_text(FILE *f, const char *msg)
{
	fputc('"', f);
	for (const char *p = msg; *p; p++) {
		if (*p == '"')
			fputc('"', f);
		fputc(*p == '\n' ? ' ' : *p, f);
	}
	fputc('"', f);
}

static void header(FILE *f, const sweep *s)
{
	fprintf(f, "case,seed,status");
	for (size_t i = 0; i < s->npar; i++)
		fprintf(f, ",%s", s->par[i].key);
	for (size_t k = 0; k < s->keys->nitems; k++)
		fprintf(f, ",%s_mean,%s_se", s->keys->items[k],
			s->keys->items[k]);
	fprintf(f, ",samples,wall_s,message\n");
}

/* Runs case c with seed index si on comm; writes case/result.csv. */
static void run_case(const sweep *s, size_t c, size_t si, js_comm *comm,
		     const char *argv0)
{
	char dir[4096], path[4200];
	snprintf(dir, sizeof dir, "%s/case_%04zu", s->dir, c * s->nseeds + si);
	snprintf(path, sizeof path, "%s/result.csv", dir);
	int root = comm->rank == 0;
	js_run run;
	memset(&run, 0, sizeof run);
	js_diag d;
	js_diag_clear(&d);
	run.comm = *comm;
	js_config_init(&run.cfg);
	int rc = js_config_copy(&run.cfg, s->cfg, "sweep", &d);
	char sample_keys[2048] = "t";
	for (size_t k = 0; k < s->keys->nitems; k++) {
		strncat(sample_keys, " ", sizeof sample_keys - strlen(sample_keys) - 1);
		strncat(sample_keys, s->keys->items[k],
			sizeof sample_keys - strlen(sample_keys) - 1);
	}
	for (size_t i = 0; rc == JS_OK && i < s->npar; i++) {
		const char *dot = strrchr(s->par[i].key, '.');
		char sec[256];
		snprintf(sec, sizeof sec, "%.*s", (int)(dot - s->par[i].key),
			 s->par[i].key);
		if (s->choice[c * s->npar + i] >= 0)
			rc = js_config_override(&run.cfg, sec, dot + 1,
						value_of(s, c, i), &d);
	}
	if (rc == JS_OK && s->seeds->nitems)
		rc = js_config_override(&run.cfg, "run", "seed",
					s->seeds->items[si], &d);
	if (rc == JS_OK)
		rc = js_config_override(&run.cfg, "run", "output_dir", dir, &d);
	/* the sampler of the summary: every print row of the chosen keys */
	if (rc == JS_OK)
		rc = js_config_override(&run.cfg, "output.sweep_samples",
					"plugin", "statdat", &d);
	if (rc == JS_OK)
		rc = js_config_override(&run.cfg, "output.sweep_samples",
					"keys", sample_keys, &d);
	if (rc == JS_OK)
		rc = js_config_override(&run.cfg, "output.sweep_samples",
					"file", "sweep_samples.csv", &d);
	if (rc == JS_OK)
		rc = js_config_override(&run.cfg, "output.sweep_samples",
					"format", "csv", &d);
	FILE *log = NULL;
	if (root && mkdir_one(dir) == 0) {
		snprintf(path, sizeof path, "%s/case.ini", dir);
		FILE *f = fopen(path, "w");
		if (f) {
			js_config_write_ini(&run.cfg, f);
			fclose(f);
		}
		snprintf(path, sizeof path, "%s/log.txt", dir);
		log = fopen(path, "w");
	}
	run.log = log;
	double w0 = js_wall_seconds();
	if (rc == JS_OK)
		rc = js_run_setup(&run, argv0, &d);
	if (rc == JS_OK) {
		js_run_print_header(&run);
		rc = js_run_loop(&run);
	}
	double wall = js_wall_seconds() - w0;
	if (log && rc != JS_OK)
		fprintf(log, "error: %s\n", d.msg);
	run.comm = (js_comm){0};
	js_run_free(&run);
	if (log)
		fclose(log);
	if (!root)
		return;
	size_t nk = s->keys->nitems;
	double *mean = calloc(nk + 1, sizeof *mean);
	double *se = calloc(nk + 1, sizeof *se);
	int nrows = 0;
	snprintf(path, sizeof path, "%s/sweep_samples.csv", dir);
	if (rc == JS_OK && mean && se)
		window_stats(path, s, mean, se, &nrows);
	snprintf(path, sizeof path, "%s/result.csv", dir);
	char tmp[4300];
	snprintf(tmp, sizeof tmp, "%s.tmp", path);
	FILE *f = fopen(tmp, "w");
	if (f) {
		fprintf(f, "%zu,%s,%s", c * s->nseeds + si,
			s->seeds->nitems ? s->seeds->items[si] : "-",
			rc == JS_OK ? "ok" : "failed");
		for (size_t i = 0; i < s->npar; i++)
			fprintf(f, ",%s", value_of(s, c, i));
		for (size_t k = 0; k < nk; k++)
			fprintf(f, ",%.10g,%.4g", rc == JS_OK ? mean[k] : NAN,
				rc == JS_OK ? se[k] : NAN);
		fprintf(f, ",%d,%.3f,", nrows, wall);
		csv_text(f, rc == JS_OK ? "" : d.msg);
		fputc('\n', f);
		fclose(f);
		rename(tmp, path); /* a case counts as finished once whole */
	}
	free(mean);
	free(se);
}

static void write_summary(const sweep *s, FILE *out_log)
{
	char path[4200];
	snprintf(path, sizeof path, "%s/summary.csv", s->dir);
	FILE *f = fopen(path, "w");
	if (!f)
		return;
	header(f, s);
	size_t total = s->ncases * s->nseeds, failed = 0;
	for (size_t c = 0; c < total; c++) {
		char rp[4200], line[16384];
		snprintf(rp, sizeof rp, "%s/case_%04zu/result.csv", s->dir, c);
		FILE *r = fopen(rp, "r");
		if (r && fgets(line, sizeof line, r)) {
			fputs(line, f);
			failed += strstr(line, ",failed,") != NULL;
		}
		if (r)
			fclose(r);
	}
	fclose(f);
	if (out_log)
		fprintf(out_log, "sweep: %zu cases, %zu failed; summary in %s\n",
			total, failed, path);
}

/* The numeric fields of a case's result.csv: its status and, per key, the
 * window mean and that run's own error. Returns 1 for a finished case. */
static int read_result(const sweep *s, size_t idx, double *mean, double *se)
{
	char rp[4200], line[16384];
	snprintf(rp, sizeof rp, "%s/case_%04zu/result.csv", s->dir, idx);
	FILE *r = fopen(rp, "r");
	int ok = r && fgets(line, sizeof line, r) && strstr(line, ",ok,");
	if (r)
		fclose(r);
	if (!ok)
		return 0;
	char *p = line;
	for (size_t f = 0; f < 3 + s->npar && p; f++) {
		p = strchr(p, ',');
		p = p ? p + 1 : NULL;
	}
	for (size_t k = 0; k < s->keys->nitems && p; k++) {
		char *end;
		mean[k] = strtod(p, &end);
		p = *end == ',' ? end + 1 : NULL;
		se[k] = p ? strtod(p, &end) : NAN;
		p = p && *end == ',' ? end + 1 : NULL;
	}
	return p != NULL;
}

/* With two seeds or more, every parameter point is an ensemble of
 * realizations: ensemble.csv gives, per point and key, the mean over the
 * finished realizations, its standard error across them (sd/sqrt(K)) and,
 * for comparison, the mean of the runs' own errors (from one run's rows). */
static void write_ensemble(const sweep *s, FILE *out_log)
{
	size_t nk = s->keys->nitems;
	if (s->nseeds < 2)
		return;
	char path[4200];
	snprintf(path, sizeof path, "%s/ensemble.csv", s->dir);
	FILE *f = fopen(path, "w");
	double *m = calloc(2 * nk * s->nseeds + 1, sizeof *m);
	if (!f || !m) {
		if (f)
			fclose(f);
		free(m);
		return;
	}
	fprintf(f, "point");
	for (size_t i = 0; i < s->npar; i++)
		fprintf(f, ",%s", s->par[i].key);
	fprintf(f, ",realizations");
	for (size_t k = 0; k < nk; k++)
		fprintf(f, ",%s_mean,%s_se,%s_run_se", s->keys->items[k],
			s->keys->items[k], s->keys->items[k]);
	fputc('\n', f);
	for (size_t c = 0; c < s->ncases; c++) {
		size_t K = 0;
		for (size_t si = 0; si < s->nseeds; si++)
			K += (size_t)read_result(s, c * s->nseeds + si,
						 m + 2 * nk * K,
						 m + 2 * nk * K + nk);
		fprintf(f, "%zu", c);
		for (size_t i = 0; i < s->npar; i++)
			fprintf(f, ",%s", value_of(s, c, i));
		fprintf(f, ",%zu", K);
		for (size_t k = 0; k < nk; k++) {
			double sum = 0.0, ss = 0.0, run_se = 0.0;
			for (size_t j = 0; j < K; j++) {
				sum += m[2 * nk * j + k];
				run_se += m[2 * nk * j + nk + k];
			}
			double mean = K ? sum / (double)K : NAN;
			for (size_t j = 0; j < K; j++) /* two passes */
				ss += (m[2 * nk * j + k] - mean) *
				      (m[2 * nk * j + k] - mean);
			size_t same = 1; /* equal values: exactly 0 */
			for (size_t j = 1; j < K; j++)
				same += m[2 * nk * j + k] == m[k];
			if (same == K)
				ss = 0.0;
			double var = K > 1 ? ss / (double)(K - 1) : NAN;
			fprintf(f, ",%.10g,%.4g,%.4g", mean,
				K > 1 ? sqrt(var / (double)K) : NAN,
				K ? run_se / (double)K : NAN);
		}
		fputc('\n', f);
	}
	fclose(f);
	free(m);
	if (out_log)
		fprintf(out_log, "sweep: %zu points of %zu realizations; "
				 "ensemble means and errors in %s\n",
			s->ncases, s->nseeds, path);
}

/* One PNG per key and swept parameter: mean +- standard error. */
static void plots(const sweep *s)
{
	char path[4200];
	snprintf(path, sizeof path, "%s/plot.gp", s->dir);
	FILE *g = fopen(path, "w");
	if (!g)
		return;
	fprintf(g, "set datafile separator ','\nset terminal pngcairo size "
		   "800,600 noenhanced\nset grid\nset key off\n");
	size_t col0 = 4 + s->npar; /* first _mean column, 1-based */
	for (size_t i = 0; i < s->npar; i++)
		for (size_t k = 0; k < s->keys->nitems; k++) {
			int id = js_obs_lookup(s->keys->items[k]);
			fprintf(g,
				"set output '%s/%s_vs_%s.png'\nset xlabel "
				"'%s (CGS)'\nset ylabel '%s'\nset title '%s "
				"against %s (mean and standard error over "
				"%g..%g s)'\n",
				s->dir, s->keys->items[k], s->par[i].key,
				s->par[i].key,
				id >= 0 ? js_obs_table[id].label
					: s->keys->items[k],
				s->keys->items[k], s->par[i].key, s->w0, s->w1);
			fprintf(g,
				"plot '%s/summary.csv' every ::1 using %zu:%zu:%zu "
				"with yerrorbars pt 7 ps 1.2 lw 2\n",
				s->dir, 4 + i, col0 + 2 * k, col0 + 2 * k + 1);
		}
	fclose(g);
	char cmd[4400];
	snprintf(cmd, sizeof cmd, "gnuplot '%s' 2>/dev/null", path);
	if (system(cmd) != 0)
		fprintf(stderr, "sweep: gnuplot failed; no plots drawn\n");
}

int js_sweep_run(js_config *cfg, js_comm *world, const char *argv0,
		 js_diag *d)
{
	sweep s;
	int rc = build(&s, cfg, d);
	if (rc != JS_OK) {
		free_sweep(&s);
		return rc;
	}
	long per = js_params_get(s.p, "ranks_per_case")->i;
	if (world->size % per != 0) {
		free_sweep(&s);
		return js_diag_set(d, JS_ERR_CONFIG,
				   "sweep.ranks_per_case = %ld does not divide "
				   "the %d ranks of the job",
				   per, world->size);
	}
	if (world->rank == 0 && mkdir_one(s.dir) != 0) {
		free_sweep(&s);
		return js_diag_set(d, JS_ERR_CONFIG,
				   "sweep.output_dir: cannot create '%s': %s",
				   s.dir, strerror(errno));
	}
	js_comm_barrier(world);
	js_comm group;
	if (js_comm_split(world, world->rank / (int)per, &group) != 0) {
		free_sweep(&s);
		return js_diag_set(d, JS_ERR, "sweep: cannot split the ranks");
	}
	js_counter *next = js_counter_create(world);
	long total = (long)(s.ncases * s.nseeds);
	for (;;) {
		long idx = 0;
		if (group.rank == 0)
			idx = js_counter_next(next);
		js_comm_bcast(&group, &idx, sizeof idx);
		if (idx >= total)
			break;
		char rp[4200];
		snprintf(rp, sizeof rp, "%s/case_%04ld/result.csv", s.dir, idx);
		FILE *f = fopen(rp, "r");
		if (f) { /* finished in an earlier run of the sweep */
			fclose(f);
			continue;
		}
		run_case(&s, (size_t)idx / s.nseeds, (size_t)idx % s.nseeds,
			 &group, argv0);
		if (world->rank == 0 || group.rank == 0)
			fprintf(stdout, "sweep: case %ld of %ld done\n", idx + 1,
				total);
	}
	js_comm_barrier(world);
	js_counter_free(next);
	js_comm_free(&group);
	if (world->rank == 0) {
		write_summary(&s, stdout);
		write_ensemble(&s, stdout);
		if (js_params_get(s.p, "plot")->b)
			plots(&s);
	}
	free_sweep(&s);
	return JS_OK;
}
