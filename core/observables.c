/* core/observables.c - values of the print keys. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "run.h"

#define I 1 /* interval key */

const js_obs_info js_obs_table[JS_OBS_COUNT] = {
    [JS_OBS_T] = {"t", "t (s)", "time", 0},
    [JS_OBS_TS] = {"ts", "ts", "scaled time", 0},
    [JS_OBS_X] = {"x", "x (cm)", "x of the leading bead", 0},
    [JS_OBS_Y] = {"y", "y (cm)", "y of the leading bead", 0},
    [JS_OBS_Z] = {"z", "z (cm)", "z of the leading bead", 0},
    [JS_OBS_XS] = {"xs", "xs", "scaled x of the leading bead", 0},
    [JS_OBS_YS] = {"ys", "ys", "scaled y of the leading bead", 0},
    [JS_OBS_ZS] = {"zs", "zs", "scaled z of the leading bead", 0},
    [JS_OBS_ST] = {"st", "st (g cm^-1 s^-2)", "stress of the leading element",
		   0},
    [JS_OBS_STS] = {"sts", "sts", "scaled stress of the leading element", 0},
    [JS_OBS_VX] = {"vx", "vx (cm s^-1)", "vx of the leading bead", 0},
    [JS_OBS_VY] = {"vy", "vy (cm s^-1)", "vy of the leading bead", 0},
    [JS_OBS_VZ] = {"vz", "vz (cm s^-1)", "vz of the leading bead", 0},
    [JS_OBS_VXS] = {"vxs", "vxs", "scaled vx of the leading bead", 0},
    [JS_OBS_VYS] = {"vys", "vys", "scaled vy of the leading bead", 0},
    [JS_OBS_VZS] = {"vzs", "vzs", "scaled vz of the leading bead", 0},
    [JS_OBS_YZ] = {"yz", "yz (cm)",
		   "distance of the leading bead from the x axis", 0},
    [JS_OBS_YZS] = {"yzs", "yzs", "scaled distance from the x axis", 0},
    [JS_OBS_MASS] = {"mass", "mass (g)", "mass of the last inserted bead", 0},
    [JS_OBS_Q] = {"q", "q (statC)", "charge of the last inserted bead", 0},
    [JS_OBS_CPU] = {"cpu", "cpu (s)", "wall time of the last print interval",
		    0},
    [JS_OBS_CPUR] = {"cpur", "cpur (s)", "estimated wall time to the end", 0},
    [JS_OBS_CPUE] = {"cpue", "cpue (s)", "elapsed wall time", 0},
    /* as the original counts; the frame files leave the held bead out */
    [JS_OBS_N] = {"n", "n",
		  "number of beads (nozzle excluded; includes a bead held at "
		  "the nozzle, which frame files leave out)",
		  0},
    [JS_OBS_F] = {"f", "f", "global index of the leading bead", 0},
    [JS_OBS_L] = {"l", "l", "global index of the nozzle bead", 0},
    [JS_OBS_CURN] = {"curn", "curn (statC s^-1)", "current at the nozzle", I},
    [JS_OBS_CURC] = {"curc", "curc (statC s^-1)", "current at the collector",
		     I},
    [JS_OBS_VN] = {"vn", "vn (cm s^-1)",
		   "speed of the jet released at the nozzle", I},
    [JS_OBS_VC] = {"vc", "vc (cm s^-1)", "speed of the jet at the collector",
		   I},
    [JS_OBS_SVC] = {"svc", "svc (s^-1)", "strain velocity at the collector", I},
    [JS_OBS_MFN] = {"mfn", "mfn (g s^-1)", "mass flux at the nozzle", I},
    [JS_OBS_MFC] = {"mfc", "mfc (g s^-1)", "mass flux at the collector", I},
    [JS_OBS_RC] = {"rc", "rc (cm)", "radius of the jet at the collector", I},
    [JS_OBS_RRR] = {"rrr", "rrr", "radius reduction ratio rc/a0", I},
    [JS_OBS_LP] = {"lp", "lp (cm)", "path length of the jet", I},
    [JS_OBS_RLP] = {"rlp", "rlp", "path length over collector distance", I},
    [JS_OBS_NREF] = {"nref", "nref", "number of refinements", 0},
    [JS_OBS_ANGL] = {"angl", "angl (deg)", "opening angle of the leading bead",
		     0},
    [JS_OBS_MXST] = {"mxst", "mxst (g cm^-1 s^-2)",
		     "largest stress in the interval", I},
    [JS_OBS_MXSX] = {"mxsx", "mxsx (cm)", "x where the largest stress was seen",
		     I},
    [JS_OBS_NMS] = {"nms", "nms", "steps per far-field Coulomb update", 0},
    [JS_OBS_ERMS] = {"erms", "erms (dyne)",
		     "error of the far-field Coulomb model", 0},
    [JS_OBS_V] = {"v", "v (statV)", "applied potential", 0},
    [JS_OBS_CPC] =
	{"cpc", "cpc",
	 "mean polymer fraction of the beads on the collector (evaporation)",
	 0},
    [JS_OBS_DRC] =
	{"drc", "drc (cm)",
	 "mean dry radius of the beads on the collector (evaporation)", 0},
    [JS_OBS_EVF] =
	{"evf", "evf",
	 "evaporated fraction of the solvent in the jet (evaporation)", 0},
    [JS_OBS_MJET] = {"mjet", "mjet (g)",
		     "mass of the beads in the jet (nozzle excluded, as "
		     "inserted: no evaporation)",
		     0},
    [JS_OBS_MCOL] = {"mcol", "mcol (g)",
		     "mass removed at the collector since t = 0", 0},
    [JS_OBS_MINS] =
	{"mins", "mins (g)",
	 "mass of the initial jet and of every inserted bead since t = 0", 0},
    [JS_OBS_NPI] = {"npi", "npi",
		    "particles placed in the jet since t = 0 (particles)", 0},
    [JS_OBS_MPI] = {"mpi", "mpi (g)",
		    "mass the placed particles added since t = 0 (particles)",
		    0},
    [JS_OBS_MUT] =
	{"mut", "mut",
	 "viscosity ratio mu/mu0 of the leading free bead (evaporation)", 0},
    [JS_OBS_NLAND] = {"nland", "nland",
		      "beads landed on the collector since t = 0", 0},
    [JS_OBS_MATS] = {"mats", "mats",
		     "alignment S = <cos 2 theta> of the landed segments", 0},
    [JS_OBS_MATSE] = {"matse", "matse", "standard error of mats (batch means)",
		      0},
    [JS_OBS_MATR] = {"matr", "matr (cm)", "mean radius of the landed beads", 0},
    [JS_OBS_NMISS] = {"nmiss", "nmiss",
		      "beads that missed the collector (drum: went past it)",
		      0},
};

int js_obs_lookup(const char *key)
{
	for (int i = 0; i < JS_OBS_COUNT; i++)
		if (strcmp(js_obs_table[i].key, key) == 0)
			return i;
	return -1;
}

void js_obs_request(js_obs *o, int id)
{
	o->want |= 1ull << id;
}

static int wants(const js_obs *o, int id)
{
	return (o->want >> id) & 1u;
}

double js_obs_path_length(const js_jet *j)
{
	js_state_view v = js_jet_view(j);
	double L = 0.0;
	for (size_t i = 0; i + 1 < j->n; i++) {
		double dx = v.x[i] - v.x[i + 1], s = dx * dx;
		if (j->dim == 3) {
			double dy = v.y[i] - v.y[i + 1];
			double dz = v.z[i] - v.z[i + 1];
			s += dy * dy + dz * dz;
		}
		L += sqrt(s);
	}
	return L;
}

static void sample_stress(js_obs *o, const js_jet *j)
{
	js_state_view v = js_jet_view(j);
	for (size_t i = 0; i + 1 < j->n; i++)
		if (v.st[i] > o->mxst) {
			o->mxst = v.st[i];
			o->mxsx = v.x[i];
		}
}

static int wants_lp(const js_obs *o)
{
	return wants(o, JS_OBS_LP) || wants(o, JS_OBS_RLP);
}

static int wants_mxst(const js_obs *o)
{
	return wants(o, JS_OBS_MXST) || wants(o, JS_OBS_MXSX);
}

/* Per-jet sums of a run of several jets (ABI 2.3 keys KEY.J): jet k's
 * js_obs, NULL with one jet. */
static js_obs *jet_obs(js_run *r, size_t k)
{
	return r->multi && r->multi->jo ? &r->multi->jo[k] : NULL;
}

static void step_end_one(js_obs *o, const js_obs *want, const js_jet *j)
{
	o->lp_end = wants_lp(want) ? js_obs_path_length(j) : 0.0;
	if (wants_mxst(want))
		sample_stress(o, j);
}

void js_obs_step_end(js_run *r)
{
	step_end_one(&r->obs, &r->obs, &r->jet);
	for (size_t k = 0; jet_obs(r, k) && k < r->multi->K; k++)
		step_end_one(jet_obs(r, k), &r->obs, js_run_chain(r, k));
}

static void accumulate_one(js_obs *o, const js_obs *want, const js_jet *j,
			   double w)
{
	o->nsteps++;
	o->sum_w += w;
	double lp = wants_lp(want) ? js_obs_path_length(j) : 0.0;
	if (w == 1.0) {
		/* fixed steps: the original's mean over steps */
		o->sum_vn += o->rel_v;
		o->sum_lp += lp;
	} else {
		/* a mean over time of what the step saw: the release speed
		 * holds from the step's start (releases happen at step ends),
		 * the path length is smooth between the state after the last
		 * step's events and this step's end before its own
		 * (trapezoid; js_obs_step_end) */
		o->sum_vn += w * o->rel_v_prev;
		o->sum_lp += w * 0.5 * (o->lp_prev + o->lp_end);
	}
	o->rel_v_prev = o->rel_v;
	o->lp_prev = lp;
	if (wants_mxst(want))
		sample_stress(o, j);
}

void js_obs_accumulate(js_run *r, double w)
{
	accumulate_one(&r->obs, &r->obs, &r->jet, w);
	for (size_t k = 0; jet_obs(r, k) && k < r->multi->K; k++)
		accumulate_one(jet_obs(r, k), &r->obs, js_run_chain(r, k), w);
}

/* Sum of the core's bead masses, nozzle excluded. */
static double jet_mass(const js_jet *j)
{
	double s = 0.0;
	for (size_t i = 0; i + 1 < j->n; i++)
		s += j->m[i];
	return s;
}

void js_obs_start(js_run *r)
{
	js_obs *o = &r->obs;
	o->rel_v_prev = o->rel_v;
	o->lp_prev = wants_lp(o) ? js_obs_path_length(&r->jet) : 0.0;
	for (size_t k = 0; jet_obs(r, k) && k < r->multi->K; k++) {
		js_obs *jo = jet_obs(r, k);
		const js_jet *j = js_run_chain(r, k);
		jo->rel_v_prev = jo->rel_v;
		jo->lp_prev = wants_lp(o) ? js_obs_path_length(j) : 0.0;
		jo->mass_in = jet_mass(j);
	}
}

/* A key some force computes (nms, erms of coulomb_mts, v of static_field):
 * the first force that provides it, 0 when none does (the key then means
 * nothing in this run, as in the original without multiple step). */
static double force_value(js_run *r, const char *key)
{
	for (size_t k = 0; k < r->nforces; k++) {
		const js_force_ops *o =
		    (const js_force_ops *)r->forces[k]->plugin->ops;
		double v;
		if (o && o->observe && o->observe(r->forces[k]->self, key, &v))
			return v;
	}
	return 0.0;
}

/* A key of the collector's deposition record (nland, nmiss, mats, matse,
 * matr): 0 when the collector keeps none (ABI 2.1 collectors only). */
static double collector_value(js_run *r, const char *key)
{
	const js_ctx *c = r->collector;
	if (!c || c->plugin->abi_minor < 1)
		return 0.0;
	const js_collector_ops *o = c->plugin->ops;
	double v;
	return o->observe && o->observe(c->self, key, &v) ? v : 0.0;
}

/* The interval sums restart at internal time t. */
static void reset_sums(js_obs *o, double t)
{
	o->ins_q = o->ins_m = o->rem_q = o->rem_m = 0.0;
	o->rem_v = o->rem_sv = o->rem_r = 0.0;
	o->nrem = o->nsteps = 0;
	o->sum_vn = o->sum_lp = o->sum_w = o->mxst = o->mxsx = 0.0;
	o->t_last_print = t;
}

void js_obs_reset_interval(js_run *r)
{
	js_obs *o = &r->obs;
	for (size_t k = 0; k < r->nforces; k++) {
		const js_force_ops *fo =
		    (const js_force_ops *)r->forces[k]->plugin->ops;
		if (fo && fo->interval_end)
			fo->interval_end(r->forces[k]->self);
	}
	reset_sums(o, r->jet.t);
	for (size_t k = 0; jet_obs(r, k) && k < r->multi->K; k++)
		reset_sums(jet_obs(r, k), r->jet.t);
	double now = js_wall_seconds();
	o->cpu_last = now - o->wall_last;
	o->wall_last = now;
	o->nprints++;
}

/* Beads of jet k on the collector's record (ABI 2.3 rows' jets). */
static size_t landed(js_run *r, size_t k)
{
	const js_ctx *c = r->collector;
	if (!c || c->plugin->abi_minor < 1)
		return 0;
	const js_collector_ops *op = c->plugin->ops;
	const js_landing_log *g = op->landings ? op->landings(c->self) : NULL;
	if (!g || g->size <= offsetof(js_landing_log, jet) || !g->jet)
		return 0;
	size_t n = 0;
	for (size_t i = 0; i < g->n; i++)
		n += g->jet[i] == k;
	return n;
}

/* Key id of chain j (jet `site`) with its sums o: what js_obs_value gives
 * in a run of one jet, and KEY.J of jet J = site + 1. yz, yzs and angl
 * are measured from the axis of the jet's needle. */
static double value_of(js_run *r, const js_jet *j, const js_obs *o, size_t site,
		       int id)
{
	const js_units *u = &r->units;
	js_state_view v = js_jet_view(j);
	const js_nozzle_site *ns = r->sites ? &r->sites[site] : NULL;
	const double ay = ns ? ns->y : 0.0, az = ns ? ns->z : 0.0;
	const double L0 = u->L0, t0 = u->t0, vel = L0 / t0;
	/* the interval since the previous print, in seconds */
	double span = (j->t - o->t_last_print) * t0;
	double steps = o->sum_w > 0.0 ? o->sum_w : 1.0;
	double nrem = o->nrem ? (double)o->nrem : 1.0;
	double y0 = j->dim == 3 ? v.y[0] : 0.0, z0 = j->dim == 3 ? v.z[0] : 0.0;
	double vy0 = j->dim == 3 ? v.vy[0] : 0.0;
	double vz0 = j->dim == 3 ? v.vz[0] : 0.0;
	double ry = y0 - ay, rz = z0 - az, rho = sqrt(ry * ry + rz * rz);
	size_t last = j->n >= 2 ? j->n - 2 : 0;
	switch ((js_obs_id)id) {
	case JS_OBS_T: return j->t * t0;
	case JS_OBS_TS: return j->t;
	case JS_OBS_X: return v.x[0] * L0;
	case JS_OBS_Y: return y0 * L0;
	case JS_OBS_Z: return z0 * L0;
	case JS_OBS_XS: return v.x[0];
	case JS_OBS_YS: return y0;
	case JS_OBS_ZS: return z0;
	case JS_OBS_ST: return v.st[0] * u->G;
	case JS_OBS_STS: return v.st[0];
	case JS_OBS_VX: return v.vx[0] * vel;
	case JS_OBS_VY: return vy0 * vel;
	case JS_OBS_VZ: return vz0 * vel;
	case JS_OBS_VXS: return v.vx[0];
	case JS_OBS_VYS: return vy0;
	case JS_OBS_VZS: return vz0;
	case JS_OBS_YZ: return rho * L0;
	case JS_OBS_YZS: return rho;
	case JS_OBS_MASS: return j->m[last] * u->m0;
	case JS_OBS_Q: return j->q[last] * u->q0;
	case JS_OBS_CPU:
		return o->nprints ? js_wall_seconds() - o->wall_last : 0.0;
	case JS_OBS_CPUR: {
		double done = j->t / r->t_end;
		double el = js_wall_seconds() - o->wall_start;
		return done > 0.0 ? el * (1.0 - done) / done : 0.0;
	}
	case JS_OBS_CPUE: return js_wall_seconds() - o->wall_start;
	case JS_OBS_N: return (double)(j->n - 1);
	case JS_OBS_F: return (double)o->removed_total;
	case JS_OBS_L: return (double)(o->removed_total + j->n - 1);
	case JS_OBS_CURN: return span > 0 ? o->ins_q * u->q0 / span : 0.0;
	case JS_OBS_CURC: return span > 0 ? o->rem_q * u->q0 / span : 0.0;
	case JS_OBS_MFN: return span > 0 ? o->ins_m * u->m0 / span : 0.0;
	case JS_OBS_MFC: return span > 0 ? o->rem_m * u->m0 / span : 0.0;
	case JS_OBS_VN: return o->sum_vn / steps * vel;
	case JS_OBS_VC: return o->rem_v / nrem * vel;
	case JS_OBS_SVC: return o->rem_sv / nrem / t0;
	case JS_OBS_RC: return o->rem_r / nrem * L0;
	case JS_OBS_RRR: return o->rem_r / nrem / u->a0s;
	case JS_OBS_LP: return o->sum_lp / steps * L0;
	case JS_OBS_RLP: return o->sum_lp / steps / u->H;
	case JS_OBS_NREF: return (double)o->nref;
	case JS_OBS_ANGL:
		return v.x[0] != 0.0
			   ? 2.0 * atan(rho / fabs(v.x[0])) * 180.0 / M_PI
			   : 0.0;
	case JS_OBS_MXST: return o->mxst * u->G;
	case JS_OBS_MXSX: return o->mxsx * L0;
	case JS_OBS_NMS: return force_value(r, "nms");
	case JS_OBS_ERMS: return force_value(r, "erms");
	case JS_OBS_V: return force_value(r, "v");
	case JS_OBS_CPC: return force_value(r, "cpc");
	case JS_OBS_DRC: return force_value(r, "drc");
	case JS_OBS_EVF: return force_value(r, "evf");
	case JS_OBS_MUT: return force_value(r, "mut");
	case JS_OBS_NPI: return force_value(r, "npi");
	case JS_OBS_MPI: return force_value(r, "mpi");
	case JS_OBS_MJET: return jet_mass(j) * u->m0;
	case JS_OBS_MCOL: return o->mass_out * u->m0;
	case JS_OBS_MINS: return o->mass_in * u->m0;
	case JS_OBS_NLAND:
		return r->multi ? (double)landed(r, site)
				: collector_value(r, "nland");
	case JS_OBS_MATS: return collector_value(r, "mats");
	case JS_OBS_MATSE: return collector_value(r, "matse");
	case JS_OBS_MATR: return collector_value(r, "matr");
	case JS_OBS_NMISS: return collector_value(r, "nmiss");
	case JS_OBS_COUNT: break;
	}
	return NAN;
}

/* ABI 2.3: the keys with a value per jet (KEY.J), and how the plain key
 * combines the jets in a run of several: of the leading jet (the tip
 * farthest along x), summed, a mean over the jets, pooled over the beads
 * every jet removed, or the largest. */
enum { PJ_NONE = 0, PJ_TIP, PJ_SUM, PJ_MEAN, PJ_POOL, PJ_MAX, PJ_FIRST };

static int per_jet(int id)
{
	switch ((js_obs_id)id) {
	case JS_OBS_X:
	case JS_OBS_Y:
	case JS_OBS_Z:
	case JS_OBS_XS:
	case JS_OBS_YS:
	case JS_OBS_ZS:
	case JS_OBS_ST:
	case JS_OBS_STS:
	case JS_OBS_VX:
	case JS_OBS_VY:
	case JS_OBS_VZ:
	case JS_OBS_VXS:
	case JS_OBS_VYS:
	case JS_OBS_VZS:
	case JS_OBS_YZ:
	case JS_OBS_YZS:
	case JS_OBS_ANGL: return PJ_TIP;
	case JS_OBS_N:
	case JS_OBS_F:
	case JS_OBS_L:
	case JS_OBS_CURN:
	case JS_OBS_CURC:
	case JS_OBS_MFN:
	case JS_OBS_MFC:
	case JS_OBS_MJET:
	case JS_OBS_MCOL:
	case JS_OBS_MINS:
	case JS_OBS_NLAND: return PJ_SUM;
	case JS_OBS_VN:
	case JS_OBS_LP:
	case JS_OBS_RLP: return PJ_MEAN;
	case JS_OBS_VC:
	case JS_OBS_SVC:
	case JS_OBS_RC:
	case JS_OBS_RRR: return PJ_POOL;
	case JS_OBS_MXST:
	case JS_OBS_MXSX: return PJ_MAX;
	case JS_OBS_MASS:
	case JS_OBS_Q: return PJ_FIRST;
	default: return PJ_NONE;
	}
}

int js_obs_per_jet(int id)
{
	return id >= 0 && id < JS_OBS_COUNT && per_jet(id) != PJ_NONE;
}

double js_obs_value_jet(js_run *r, int id, size_t k)
{
	if (!r->multi)
		return value_of(r, &r->jet, &r->obs, 0, id);
	return value_of(r, js_run_chain(r, k), jet_obs(r, k), k, id);
}

/* The jet whose leading bead is farthest along x (the first on a tie). */
static size_t leading_jet(js_run *r)
{
	size_t best = 0;
	for (size_t k = 1; k < r->multi->K; k++)
		if (js_run_chain(r, k)->state[0] >
		    js_run_chain(r, best)->state[0])
			best = k;
	return best;
}

double js_obs_value(js_run *r, int id)
{
	int how =
	    r->multi && id >= 0 && id < JS_OBS_COUNT ? per_jet(id) : PJ_NONE;
	if (id == JS_OBS_NLAND) /* the collector's count: every jet's */
		return collector_value(r, "nland");
	if (how == PJ_NONE || how == PJ_FIRST)
		return value_of(r, &r->jet, &r->obs, 0, id);
	size_t K = r->multi->K;
	if (how == PJ_TIP)
		return js_obs_value_jet(r, id, leading_jet(r));
	if (how == PJ_POOL) /* the host pooled the removals in r->obs */
		return value_of(r, &r->jet, &r->obs, 0, id);
	if (how == PJ_MAX) {
		size_t best = 0;
		for (size_t k = 1; k < K; k++)
			if (jet_obs(r, k)->mxst > jet_obs(r, best)->mxst)
				best = k;
		return js_obs_value_jet(r, id, best);
	}
	double sum = 0.0;
	for (size_t k = 0; k < K; k++)
		sum += js_obs_value_jet(r, id, k);
	return how == PJ_MEAN ? sum / (double)K : sum;
}

/* What KEY.J (J = k + 1) records, from the host's chain events. */
js_obs *js_obs_of_jet(js_run *r, size_t k)
{
	return jet_obs(r, k);
}
