/* core/run.h - one simulation: its config, plugins, jet and bookkeeping.
 * Internal to the core; plugins see only what js_host hands them.
 */
#ifndef JS_CORE_RUN_H
#define JS_CORE_RUN_H

#include <stdio.h>

#include "beads.h"
#include "checkpoint.h"
#include "comm.h"
#include "config.h"
#include "tiles.h"
#include "geometry.h"
#include "observables.h"
#include "params.h"
#include "registry.h"

typedef struct js_run js_run;
typedef struct js_multi js_multi;

#define JS_PROFILE_EVERY 64

/* One plugin instance: a config section bound to a descriptor. */
struct js_ctx {
	js_run *run;
	char *section;
	const js_plugin *plugin;
	js_params *params;
	void *self;
	double every;	   /* outputs: period (internal time), 0 = print time */
	double next_write; /* outputs: next due time */
	int prints_too;	   /* outputs: at print times too (JS_PF_PRINTS_TOO) */
	double seconds;	   /* wall time measured in this instance */
	unsigned long long calls;
	js_tile_plan *tiles; /* host->tiles of this instance, or NULL */
	size_t site;	     /* nozzles: index into run->sites */
	/* forces are timed on a sample of their calls (system.c): ntimed of
	 * the calls are in `seconds`, nlate of them after the first
	 * JS_PROFILE_EVERY evaluations (in `late`); 0: every call is timed */
	unsigned long long ntimed, nlate;
	double late;
};

typedef struct js_group {
	char name[24];
	double value, reneker;
} js_group;

/* The integrator's view of the jet: the packed state plus what rhs needs. */
struct js_system {
	js_run *run;
	js_jet *jet;	      /* the chain it evaluates: the run's jet, or one
				 chain of several (multijet.c) */
	js_ctx *nozzle;	      /* that chain's nozzle */
	size_t size;	      /* ncomp * n */
	unsigned char *kinds; /* js_comp_kind per state entry */
	size_t kinds_cap;
	unsigned long long nrhs;
	double clock_cost; /* seconds per pair of clock reads */
	js_geom_ws geom;
	double *qc, *free_mask;
	double
	    *st_mask; /* free_mask, or 1 for stuck beads too (collector
			 flag JS_COLLECT_STUCK_STRESS): the stress rows kept */
	unsigned char *role;
	size_t work_cap;
	double *scratch;	  /* a stage copy for constraints, size cap */
	unsigned long long chain; /* js_eval.chain: resizes so far */
	/* stage mass and volume and the derived quantities, when some force
	 * derives (ABI 2.1): each cap long */
	double *d_mfac, *d_madd, *d_vfac, *d_m, *d_vol, *d_vals;
	double **d_ptr;
};

/* The progress line (progress.c): recent samples of the wall clock and
 * the jet time, for a rate measured where the run now is. */
#define JS_PROGRESS_RING 32
typedef struct js_progress {
	double wall[JS_PROGRESS_RING], t[JS_PROGRESS_RING];
	int head, count;
	int shown; /* the line is on the terminal now */
	double last;
} js_progress;

/* One event source (a chain's nozzle or its collector) for the event
 * prediction of adaptive steps (events.c): its distance g at the last
 * step's start t, usable when ok (no event of it and no remeshing since);
 * g0, g1 are scratch (the distance now and its rate). */
typedef struct js_ev_source {
	double t, g, g0, g1;
	int ok;
	/* the first step after an event of this source, in proposals, by
	 * whether the chain then holds a bead (0: not learnt yet) */
	double first[2];
} js_ev_source;

struct js_run {
	js_config cfg;
	js_registry reg;
	js_diag *d;
	js_comm comm;

	/* [run] */
	js_params *run_p, *jet_p;
	int dim;
	double dt, t_end, print_time; /* internal time */
	long long nsteps, print_every;
	unsigned long seed;
	unsigned long long check_ranks; /* steps between state hashes, 0: off */
	char *output_dir;
	int quiet;
	int dry; /* set up to validate only (--convert): no folder made */

	js_units units;
	js_groups grp;	     /* host->groups */
	js_air air;	     /* [air], host->air */
	size_t n0;	     /* initial number of beads including the nozzle */
	double v_s, sigma_s; /* nozzle velocity and stress (internal) */

	js_jet jet;
	js_system sys;
	js_multi *multi; /* several jets (multijet.c), NULL for one */

	js_ctx **forces;
	size_t nforces;
	js_ctx *integrator, *nozzle, *collector, *remesher;
	js_ctx **outputs;
	size_t noutputs;
	unsigned needs;
	int after_accel; /* some force has an after_accel op */
	double air_vx;
	js_params *air_p;      /* [air] */
	js_params *array_p;    /* [nozzle_array] (nozzles.c) */
	js_nozzle_site *sites; /* the nozzles' positions, nsites >= 1 */
	size_t nsites;
	int host_misuse; /* a plugin called a function not for its kind */

	js_obs obs;
	js_group groups[32];
	size_t ngroups;

	FILE *log;    /* the terminal log (stdout on rank 0, NULL elsewhere) */
	FILE *warn;   /* warnings: the log, or stderr with --quiet; NULL: log */
	int progress; /* a progress line on stderr */
	js_progress prog;
	const char *profile;	/* run.profile (profile.c) */
	char profile_set[1024]; /* the choices it set, one "  sec.key = v" a
				   line */
	js_stream *streams;
	size_t nstreams;
	void *restart; /* checkpoint contents awaiting js_checkpoint_apply */
	int restarted; /* the run continues a checkpoint */
	double h_next; /* the integrator's proposed step */
	const char *checkpoint_name; /* where a signal writes its checkpoint */
	int in_loop, checkpoint_due;
	double *y0; /* state at the start of an adaptive step */
	size_t y0_cap;
	double *y1; /* and at its end, when it crossed an event */
	size_t y1_cap;
	/* event prediction (events.c): per event source (chain k's nozzle
	 * 2k, its collector 2k + 1) the distance at the last step's start */
	js_ev_source *evs;
	size_t nevs;
	unsigned long long remeshes, remeshes_seen; /* remeshings */
	unsigned long long ev_stops, ev_aimed;	    /* event stops, predicted */
	long ev_fired;	   /* the source whose event the last step stopped at */
	double ev_worst;   /* the largest event distance at a stop, internal */
	double wall_start; /* wall clock at the program's start (main.c) */
	double job_limit;  /* run.job_time - run.close_time, s; 0: none */
	int time_up;	   /* the loop stopped for job_limit */
	double max_path_ratio; /* run-away guard, lp / h; 0: none */
	long long max_beads;   /* run-away guard, beads of a chain; 0: none */
	unsigned long long steps_rejected;
	double h_min, h_max;
	js_bead_slot *beads; /* the plugins' per-bead components */
	size_t nbeads;
	js_derived_slot *derived; /* quantities forces derive (ABI 2.1) */
	size_t nderived;
	/* MPI: the next step at which the ranks agree on a stop signal, and
	 * the previous poll (loop.c) */
	unsigned long long next_poll, last_poll_step;
	double last_poll_wall;
	char *jet_labels; /* per-jet print keys' labels (observables.c) */
};

/* Builds a run from a filled config (INI or legacy): loads plugins, checks
 * every section, computes the units and the initial jet. Nothing is written
 * before this succeeds. */
int js_run_setup(js_run *r, const char *argv0, js_diag *d);

/* [air] into r->air (host->air) and r->air_vx; needs the units. */
int js_run_setup_air(js_run *r);
/* [run] and [jet] validated; model, seed, check_ranks and units set (no
 * time grid: the plugin test kit needs none). */
int js_run_setup_model(js_run *r);

/* Loads the modules of cfg's run.load (relative paths as for a run), for
 * --describe and --list-plugins with --config. */
int js_run_load_modules(js_registry *reg, const js_config *cfg, js_diag *d);

/* The time loop: integrates to final_time, running events and outputs. */
int js_run_loop(js_run *r);
/* One adaptive step of at most h from t that stops at the next event of
 * the nozzle or the collector instead of jumping over it (events.c). */
int js_step_located(js_run *r, double t, double h, double room, double *h_done,
		    double *h_next);
/* Wall time of a plugin instance, the sampled calls extrapolated. */
double js_ctx_seconds(const js_ctx *c);

void js_run_free(js_run *r);

/* [jet] to scales and groups; the initial straight jet (units.c). */
int js_units_from_jet(js_run *r, js_diag *d);
int js_initial_jet(js_run *r, js_diag *d);

/* [nozzle_array] into r->sites (needs the units), and the initial jet of
 * a site moved to its position (nozzles.c). */
int js_nozzle_array_setup(js_run *r);
void js_nozzle_array_place(js_run *r, js_jet *j, size_t site);

/* Several jets (multijet.c). Chain 0 is r->jet; the integrator's state
 * (r->sys) is the chains' packed states one after the other in y. */
struct js_multi {
	size_t K;
	js_jet *jets;	/* K chains, jets[0] unused (it is r->jet) */
	js_system *sub; /* per chain: roles, charges, geometry */
	js_ctx **noz;	/* per chain nozzle, noz[0] = r->nozzle */
	size_t *off;	/* K + 1 offsets of the chains in y (values) */
	size_t *boff;	/* K + 1 offsets in beads */
	double *y;	/* the integrator's state */
	unsigned char *kinds;
	size_t ycap;
	/* the merged evaluation of the all-jets forces (N = boff[K]) */
	double *ms, *md, *mm, *mq, *mvol, *mqc, *mfree, *mg;
	unsigned char *mrole;
	size_t mcap;
	js_eval *ev; /* K per-chain evaluations of one rhs */
	js_geometry *g;
	js_jet all;	       /* every chain in one jet, for the outputs */
	int any_all;	       /* some force has JS_SCOPE_ALL_JETS */
	const js_jet **chainp; /* K chains, all.chains (ABI 2.3) */
	js_obs *jo;	       /* K per jet: print-key sums (observables.c) */
};

/* chain k of the run (0 .. js_run_nchains - 1) */
static inline js_jet *js_run_chain(js_run *r, size_t k)
{
	return k == 0 || !r->multi ? &r->jet : &r->multi->jets[k];
}
static inline size_t js_run_nchains(const js_run *r)
{
	return r->multi ? r->multi->K : 1;
}
int js_multi_setup(js_run *r);	 /* after the nozzle of chain 0 exists */
int js_multi_start(js_run *r);	 /* after js_system_init of r->sys */
int js_multi_resize(js_run *r);	 /* after a chain changed */
void js_multi_pack(js_run *r);	 /* chains -> y before a step */
void js_multi_unpack(js_run *r); /* y -> chains after a step */
int js_multi_rhs(js_system *top, double t, const double *y, double *f);
void js_multi_constrain(js_run *r, double *y);
const js_jet *js_multi_all(js_run *r); /* the merged jet, refreshed */
void js_multi_free(js_run *r);

/* Prints the units, groups and run header to r->log. */
void js_run_print_header(js_run *r);

extern const js_host js_host_table;
/* The table handed to the plugins of kind k: js_host_table with the
 * functions k may not call replaced by refusals (host.c). */
const js_host *js_host_for_kind(js_plugin_kind k);

/* System entry points used by the host table. */
int js_system_init(js_system *s, js_run *r);
void js_system_free(js_system *s);
int js_system_resize(js_system *s); /* after the chain changed */
int js_system_rhs(js_system *s, double t, const double *y, double *f);
int js_system_noise(js_system *s, double t, const double *y, double *b);
void js_system_constrain(js_system *s, double *y);
void js_system_normals(js_system *s, unsigned long long draw, double *out,
		       size_t per_entry);

double js_wall_seconds(void);
/* plausible.c: warnings for [jet] values in a likely wrong unit; the
 * run-away guard's limits (run.max_path_ratio, run.max_beads) and its check
 * after every step (JS_OK, or JS_ERR_RUNAWAY with the message set) */
void js_plausible_jet(js_run *r);
void js_plausible_setup(js_run *r);
int js_plausible_step(js_run *r);
/* The run stopped on the run-away guard (exit status 4); core-private, not
 * a plugin status. */
#define JS_ERR_RUNAWAY (-64)
/* profile.c: run.profile's choices, set where the user wrote none */
int js_profile_apply(js_run *r);
/* progress.c: the terminal's progress line */
void js_progress_start(js_run *r);
void js_progress_update(js_run *r, int force);
void js_progress_clear(js_run *r);
/* where warnings go: run->warn, else the log (NULL: nowhere) */
FILE *js_run_warn_stream(js_run *r);

/* For the plugin test kit (testkit/): make_eval of system.c, and the
 * set-up of one section of run.c (bind and validate, create, free, the
 * air velocity the forces agree on). */
int js_system_eval(js_system *s, double t, const double *y, js_eval *ev,
		   js_geometry *g);
int js_run_bind_section(js_run *r, const char *sec, js_ctx **out);
int js_run_create_ctx(js_run *r, js_ctx *c);
void js_run_free_ctx(js_ctx *c);

/* Set by SIGINT/SIGTERM: the loop writes a checkpoint and stops cleanly. */
extern volatile int js_stop_signal;

#endif
