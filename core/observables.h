/* core/observables.h - the print keys of the manual's output table.
 *
 * Instantaneous keys (x, st, n, ...) are computed when asked. Interval keys
 * (curn, curc, vn, vc, svc, mfn, mfc, rc, rrr, lp, rlp, mxst, mxsx) are
 * accumulated every step since the previous print time and reset after
 * each print. Only what some output asked for is accumulated.
 */
#ifndef JS_CORE_OBSERVABLES_H
#define JS_CORE_OBSERVABLES_H

#include <stddef.h>

typedef struct js_run js_run_t;

typedef enum js_obs_id {
	JS_OBS_T,
	JS_OBS_TS,
	JS_OBS_X,
	JS_OBS_Y,
	JS_OBS_Z,
	JS_OBS_XS,
	JS_OBS_YS,
	JS_OBS_ZS,
	JS_OBS_ST,
	JS_OBS_STS,
	JS_OBS_VX,
	JS_OBS_VY,
	JS_OBS_VZ,
	JS_OBS_VXS,
	JS_OBS_VYS,
	JS_OBS_VZS,
	JS_OBS_YZ,
	JS_OBS_YZS,
	JS_OBS_MASS,
	JS_OBS_Q,
	JS_OBS_CPU,
	JS_OBS_CPUR,
	JS_OBS_CPUE,
	JS_OBS_N,
	JS_OBS_F,
	JS_OBS_L,
	JS_OBS_CURN,
	JS_OBS_CURC,
	JS_OBS_VN,
	JS_OBS_VC,
	JS_OBS_SVC,
	JS_OBS_MFN,
	JS_OBS_MFC,
	JS_OBS_RC,
	JS_OBS_RRR,
	JS_OBS_LP,
	JS_OBS_RLP,
	JS_OBS_NREF,
	JS_OBS_ANGL,
	JS_OBS_MXST,
	JS_OBS_MXSX,
	JS_OBS_NMS,
	JS_OBS_ERMS,
	JS_OBS_V,
	JS_OBS_CPC,
	JS_OBS_DRC,
	JS_OBS_EVF,
	JS_OBS_MUT,
	JS_OBS_MJET,
	JS_OBS_MCOL,
	JS_OBS_MINS,
	JS_OBS_NPI,
	JS_OBS_MPI,
	JS_OBS_NLAND,
	JS_OBS_MATS,
	JS_OBS_MATSE,
	JS_OBS_MATR,
	JS_OBS_NMISS,
	JS_OBS_COUNT
} js_obs_id;

typedef struct js_obs_info {
	const char *key;
	const char *label;  /* column header with unit */
	const char *legend; /* one line for the log */
	int interval;	    /* averaged or summed over the print interval */
} js_obs_info;

extern const js_obs_info js_obs_table[JS_OBS_COUNT];

typedef struct js_obs {
	unsigned long long want; /* bit per js_obs_id requested by outputs */
	/* interval sums, reset at every print */
	double ins_q, ins_m;			  /* inserted charge and mass */
	double rem_q, rem_m;			  /* removed charge and mass */
	double rem_v, rem_sv, rem_r;		  /* sums over removed beads */
	unsigned long long nrem, nsteps;	  /* removed beads, steps */
	double sum_vn, sum_lp, sum_w, mxst, mxsx; /* weighted step means */
	double t_last_print;			  /* internal time */
	/* running values */
	double rel_v;		    /* |v| of the last released bead */
	double rel_v_prev, lp_prev; /* at the end of the previous step */
	double lp_end; /* this step's end, before its events (adaptive) */
	unsigned long long removed_total; /* beads removed since t = 0 */
	double mass_in, mass_out; /* since t = 0: initial jet + inserted,
				     removed at the collector (internal) */
	unsigned long long nref;
	double wall_start, wall_last, cpu_last;
	unsigned long long nprints;
} js_obs;

/* Key id by exact name, or -1. */
int js_obs_lookup(const char *key);

void js_obs_request(js_obs *o, int id);

/* Per step, after the events: adds the step's contribution to the sums.
 * The per-step means (vn, lp) weigh each step by w: 1 for fixed steps (the
 * original's mean over steps), the step length for adaptive ones (a mean
 * over time). */
void js_obs_accumulate(js_run_t *r, double w);

/* Adaptive steps, after the step and before its events (insertion,
 * release, collection): the step's end as the jet reached it, so that the
 * time means (lp) and the interval's largest stress cover what happened
 * in the step rather than the state the events left. */
void js_obs_step_end(js_run_t *r);

/* Value of key id now, in the key's unit (CGS or scaled). In a run of
 * several jets the keys that have a value per jet combine the jets
 * (docs/output.md "Several jets"). */
double js_obs_value(js_run_t *r, int id);

/* ABI 2.3, print keys KEY.J: whether key id has a value per jet, and its
 * value for jet k (0-based; k = 0 in a run of one jet gives the key). */
int js_obs_per_jet(int id);
double js_obs_value_jet(js_run_t *r, int id, size_t k);
/* The sums of jet k in a run of several jets, NULL with one. */
js_obs *js_obs_of_jet(js_run_t *r, size_t k);

/* At t = 0: the left ends of the first step's time means. */
void js_obs_start(js_run_t *r);

/* Called after every output wrote at a print time. */
void js_obs_reset_interval(js_run_t *r);

/* Path length of a jet's chain of beads (internal length): the sum of its
 * element lengths, nozzle element included. */
struct js_jet;
double js_obs_path_length(const struct js_jet *j);

#endif
