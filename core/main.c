/* core/main.c - the command line. The only place that decides exit codes:
 * 0 success, 1 a run that failed (instability, I/O), 2 bad input. */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "compare.h"
#include "legacy.h"
#include "reference.h"
#include "run.h"
#include "sweep.h"

static void usage(FILE *f)
{
	fprintf(f,
		"usage: jetspin --config case.ini [--set section.key=value]... "
		"[--quiet]\n"
		"       jetspin [--legacy] input.dat     run a JETSPIN input "
		"file\n"
		"       jetspin --legacy 1.20|1.21 input.dat  ... with that "
		"version's choices\n"
		"       jetspin --restart FILE [--set ...]  continue from a "
		"checkpoint\n"
		"       jetspin --convert input.dat      print it as INI\n"
		"       jetspin --list-plugins           list loadable "
		"plugins\n"
		"       jetspin --describe NAME          parameters of a "
		"plugin\n"
		"       jetspin --config-reference       every section and key "
		"(Markdown)\n"
		"       jetspin compare A B [--window T0 T1] [--batches N] "
		"[--keys \"k1 k2\"]\n"
		"                                        steady-state means of "
		"two runs (a,b,c: an ensemble; ensemble.csv[:POINT]: a\n"
		"                                        sweep's ensemble "
		"summary): differences, errors, z\n"
		"       jetspin --version\n");
}

static int exit_code(int st)
{
	switch (st) {
	case JS_OK: return 0;
	case JS_ERR_CONFIG:
	case JS_ERR_PLUGIN: return 2;
	case JS_ERR_INTERRUPTED: return 3;
	case JS_ERR_RUNAWAY: return 4;
	default: return 1;
	}
}

static void on_signal(int sig)
{
	js_stop_signal = sig;
}

/* "section.key=value", where the section may itself contain dots. With
 * --restart only the overrides of the restart rules are accepted. */
static int apply_set(js_config *cfg, const char *arg, int restart, js_diag *d)
{
	const char *eq = strchr(arg, '=');
	const char *dot = NULL;
	for (const char *p = arg; eq && p < eq; p++)
		if (*p == '.')
			dot = p;
	if (!eq || !dot || dot == arg || dot + 1 == eq)
		return js_diag_set(d, JS_ERR_CONFIG,
				   "--set %s: expected section.key=value", arg);
	char sec[256], key[256];
	snprintf(sec, sizeof sec, "%.*s", (int)(dot - arg), arg);
	snprintf(key, sizeof key, "%.*s", (int)(eq - dot - 1), dot + 1);
	if (restart && js_restart_check_set(cfg, sec, key, eq + 1, d) != JS_OK)
		return d->status;
	char origin[600];
	snprintf(origin, sizeof origin, "--set %s", arg);
	return js_config_override_at(cfg, sec, key, eq + 1, origin, d);
}

/* jetspin compare A B ...: exit 0 when no key differs, 1 when some key
 * differs at more than 3 standard errors, 2 for bad arguments or files. */
static int compare_command(int argc, char **argv, js_diag *d)
{
	int differs = 0;
	int rc = js_compare_main(argc, argv, stdout, &differs, d);
	if (rc != JS_OK)
		fprintf(stderr, "jetspin: error: %s\n", d->msg);
	return rc != JS_OK ? exit_code(rc) : differs;
}

int main(int argc, char **argv)
{
	js_run run;
	memset(&run, 0, sizeof run);
	run.wall_start = js_wall_seconds(); /* run.job_time counts from here */
	js_diag d;
	js_diag_clear(&d);
	int started = js_comm_init(&run.comm, &argc, &argv);
	if (started > 1) {
		fprintf(stderr,
			"jetspin: error: this jetspin was built without MPI, "
			"but an MPI launcher started %d copies of it: each "
			"would run the whole case and write the same files. "
			"Run one process, or rebuild with MPI (Open MPI "
			"installed, cmake -DJETSPIN_MPI=ON)\n",
			started);
		return 2;
	}
	if (started != 0) {
		fprintf(stderr, "jetspin: cannot start the MPI layer\n");
		return 1;
	}
	js_config_init(&run.cfg);
	if (argc > 1 && !strcmp(argv[1], "compare")) {
		int code = compare_command(argc - 1, argv + 1, &d);
		js_comm_finalize(&run.comm);
		return code;
	}
	const char *config = NULL, *legacy = NULL, *restart = NULL;
	const char *profile = NULL; /* --legacy 1.20|1.21 */
	int convert = 0, list = 0, reference = 0, rc = JS_OK;
	const char *describe = NULL;
	const char **sets = calloc((size_t)argc, sizeof *sets);
	size_t nsets = 0;
	for (int i = 1; i < argc && rc == JS_OK; i++) {
		const char *a = argv[i];
		int more = i + 1 < argc;
		if (!strcmp(a, "--config") && more)
			config = argv[++i];
		else if (!strcmp(a, "--legacy") && more &&
			 (!strcmp(argv[i + 1], "1.20") ||
			  !strcmp(argv[i + 1], "1.21")))
			profile = argv[++i];
		else if (!strcmp(a, "--legacy") && more)
			legacy = argv[++i];
		else if (!strcmp(a, "--restart") && more)
			restart = argv[++i];
		else if (!strcmp(a, "--convert") && more) {
			legacy = argv[++i];
			convert = 1;
		} else if (!strcmp(a, "--set") && more)
			sets[nsets++] = argv[++i];
		else if (!strcmp(a, "--quiet"))
			run.quiet = 1;
		else if (!strcmp(a, "--list-plugins"))
			list = 1;
		else if (!strcmp(a, "--describe") && more)
			describe = argv[++i];
		else if (!strcmp(a, "--config-reference"))
			reference = 1;
		else if (!strcmp(a, "--version")) {
			printf("jetspin %s (plugin ABI %d.%d, %s)\n",
			       JS_VERSION, JS_ABI_MAJOR, JS_ABI_MINOR,
			       JS_WITH_MPI ? "MPI" : "serial");
			goto done;
		} else if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
			usage(stdout);
			goto done;
		} else if (a[0] != '-' && !legacy && !config && !restart)
			legacy = a;
		else {
			js_diag_set(&d, JS_ERR_CONFIG,
				    "unknown or incomplete argument '%s'", a);
			rc = d.status;
		}
	}
	if (rc != JS_OK)
		goto done;
	if (list || describe || reference) {
		js_registry_init(&run.reg, &js_host_table);
		rc = js_registry_discover(&run.reg, argv[0], &d);
		/* --config case.ini --describe NAME: the modules its run.load
		 * (and --set run.load) names are loaded first */
		if (rc == JS_OK && config)
			rc = js_config_read_ini(&run.cfg, config, &d);
		for (size_t k = 0; rc == JS_OK && config && k < nsets; k++)
			rc = apply_set(&run.cfg, sets[k], 0, &d);
		if (rc == JS_OK && config)
			rc = js_run_load_modules(&run.reg, &run.cfg, &d);
		if (rc == JS_OK && run.comm.rank == 0)
			rc = list ? js_print_plugin_list(&run.reg, stdout)
			     : describe
				 ? js_print_describe(&run.reg, describe, stdout,
						     &d)
				 : js_print_config_reference(&run.reg, stdout);
		goto done;
	}
	if (!config && !legacy && !restart && !profile) {
		/* nothing to run: the usage is the whole message */
		if (run.comm.rank == 0)
			usage(stderr);
		free(sets);
		js_run_free(&run);
		js_comm_finalize(&run.comm);
		return 2;
	}
	FILE *warn = run.comm.rank == 0 ? stderr : NULL;
	if (profile && !legacy) {
		js_diag_set(&d, JS_ERR_CONFIG,
			    "--legacy %s: give the input file after it "
			    "(jetspin --legacy %s input.dat); an INI case "
			    "takes [run] profile = %s",
			    profile, profile, profile);
		rc = d.status;
		goto done;
	}
	/* first, so that the reader knows the version asked for (and the
	 * converted INI carries it) */
	if (profile) {
		char origin[64];
		snprintf(origin, sizeof origin, "--legacy %s", profile);
		rc = js_config_override_at(&run.cfg, "run", "profile", profile,
					   origin, &d);
	}
	if (rc == JS_OK)
		rc = restart  ? js_checkpoint_load(&run, restart, &d)
		     : config ? js_config_read_ini(&run.cfg, config, &d)
			      : js_legacy_read(&run.cfg, legacy, warn, &d);
	for (size_t k = 0; rc == JS_OK && k < nsets; k++)
		rc = apply_set(&run.cfg, sets[k], restart != NULL, &d);
	if (rc != JS_OK)
		goto done;
	if (convert) {
		/* only what the INI reader will take: the converted case goes
		 * through the run's own checks (plugins bound and created, no
		 * file or folder made) and is printed only if it passes */
		js_run probe;
		memset(&probe, 0, sizeof probe);
		probe.comm = run.comm;
		probe.warn = warn; /* the plausibility warnings too */
		js_config_init(&probe.cfg);
		rc = js_config_copy(&probe.cfg, &run.cfg, NULL, &d);
		probe.dry = 1;
		if (rc == JS_OK)
			rc = js_run_setup(&probe, argv[0], &d);
		js_run_free(&probe);
		if (rc == JS_OK && run.comm.rank == 0)
			rc = js_config_write_ini(&run.cfg, stdout);
		else if (rc != JS_OK)
			js_diag_append(&d,
				       " (--convert writes a case only when it "
				       "validates; nothing written)");
		goto done;
	}
	if (js_config_find_section(&run.cfg, "sweep") && !restart) {
		rc = js_sweep_run(&run.cfg, &run.comm, argv[0], &d);
		goto done;
	}
	/* --quiet: errors and warnings only, both on stderr */
	run.log = run.comm.rank == 0 && !run.quiet ? stdout : NULL;
	run.warn = run.comm.rank == 0 ? (run.quiet ? stderr : stdout) : NULL;
	run.progress = run.comm.rank == 0 && !run.quiet && isatty(2);
	struct sigaction sa;
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_signal;
	sigaction(SIGINT, &sa, NULL);
	sigaction(SIGTERM, &sa, NULL);
	rc = js_run_setup(&run, argv[0], &d);
	if (rc == JS_OK && restart)
		rc = js_checkpoint_apply(&run);
	/* a plugin may refuse on the root rank only (a file, a program
	 * check): then no rank may start the loop. A signal that reached
	 * one rank during the set-up (or after its last check) stops all of
	 * them here, not at the first step. Both calls are collective: every
	 * rank makes them, whatever its rc. */
	int stopped = js_comm_any(&run.comm, js_stop_signal != 0);
	int failed = js_comm_any(&run.comm, rc != JS_OK);
	if (rc == JS_OK && stopped)
		rc = js_diag_set(&d, JS_ERR_INTERRUPTED,
				 "stopped by a signal during the set-up, "
				 "before the first step: nothing was "
				 "computed, no checkpoint written");
	else if (rc == JS_OK && failed)
		rc = js_diag_set(&d, JS_ERR_CONFIG,
				 "set-up failed on another "
				 "rank");
	if (rc == JS_OK) {
		js_run_print_header(&run);
		rc = js_run_loop(&run);
	}
done:
	if (rc != JS_OK && run.comm.rank == 0) {
		fflush(stdout);
		fprintf(stderr, "jetspin: error: %s\n",
			d.msg[0] ? d.msg : "failed");
	}
	free(sets);
	js_run_free(&run);
	js_comm_finalize(&run.comm);
	return exit_code(rc != JS_OK && d.status != JS_OK ? d.status : rc);
}
