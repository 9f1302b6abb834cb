/* core/host.c - the js_host table: every core service a plugin may call. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "jetcore.h"
#include "run.h"

int js_registry_add(js_registry *r, const js_plugin *p);

static int h_register(js_registry *reg, const js_plugin *p)
{
	return js_registry_add(reg, p);
}

static int h_error(js_ctx *ctx, js_status st, const char *fmt, ...)
{
	char msg[1536];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	js_diag *d = ctx->run->d;
	return js_diag_set(d, st ? st : JS_ERR, "[%s] %s: %s", ctx->section,
			   ctx->plugin->name, msg);
}

static void h_vlog(js_ctx *ctx, const char *what, const char *fmt, va_list ap)
{
	FILE *out = ctx->run->log;
	if (!out)
		return;
	fprintf(out, "%s[%s] ", what, ctx->section);
	vfprintf(out, fmt, ap);
	fputc('\n', out);
	fflush(out);
}

static void h_warn(js_ctx *ctx, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	h_vlog(ctx, "warning: ", fmt, ap);
	va_end(ap);
}

static void h_info(js_ctx *ctx, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	h_vlog(ctx, "", fmt, ap);
	va_end(ap);
}

static const js_value *h_param(const js_params *p, const char *key)
{
	return js_params_get(p, key);
}

static const js_units *h_units(js_ctx *ctx)
{
	return &ctx->run->units;
}

static int h_dim(js_ctx *ctx)
{
	return ctx->run->dim;
}

static const char *h_output_dir(js_ctx *ctx)
{
	return ctx->run->output_dir;
}

static int h_is_root(js_ctx *ctx)
{
	return ctx->run->comm.rank == 0;
}

static FILE *h_log_stream(js_ctx *ctx)
{
	return ctx->run->log;
}

static unsigned long h_seed(js_ctx *ctx)
{
	return ctx->run->seed;
}

static void h_report_group(js_ctx *ctx, const char *name, double value,
			   double reneker)
{
	js_run *r = ctx->run;
	if (r->ngroups == sizeof r->groups / sizeof r->groups[0])
		return;
	js_group *g = &r->groups[r->ngroups++];
	snprintf(g->name, sizeof g->name, "%s", name);
	g->value = value;
	g->reneker = reneker;
}

static int h_open_output(js_ctx *ctx, const char *name, FILE **f,
			 int *resumed)
{
	return js_stream_open(ctx->run, name, f, resumed);
}

static int h_close_output(js_ctx *ctx, FILE *f)
{
	return js_stream_close(ctx->run, f);
}

static int h_write_checkpoint(js_ctx *ctx, const char *name)
{
	js_run *r = ctx->run;
	r->checkpoint_name = name;
	/* During the loop the file is written once every output of this
	 * instant has written and the interval sums are reset, so that a
	 * restart neither repeats nor loses a row. */
	if (r->in_loop) {
		r->checkpoint_due = 1;
		return JS_OK;
	}
	return js_checkpoint_write(r, name);
}

static int h_jet_insert(js_ctx *ctx, js_jet *jet, size_t at)
{
	js_run *r = ctx->run;
	if (js_jet_insert(jet, at) != JS_OK)
		return h_error(ctx, JS_ERR_NOMEM, "cannot insert a bead");
	/* A bead of the undeformed jet, counted as inserted current. */
	jet->m[at] = 1.0;
	jet->q[at] = 1.0;
	jet->vol[at] = r->units.V0s;
	r->obs.ins_m += 1.0;
	r->obs.ins_q += 1.0;
	return JS_OK;
}

static int h_jet_remove_leading(js_ctx *ctx, js_jet *jet)
{
	js_run *r = ctx->run;
	js_obs *o = &r->obs;
	if (jet->n < 3)
		return h_error(ctx, JS_ERR, "cannot remove the last free bead");
	js_state_view v = js_jet_view(jet);
	/* The removed bead's element joins it to bead 1. */
	double dx = v.x[0] - v.x[1], dvx = v.vx[0] - v.vx[1];
	double l2 = dx * dx, speed2 = v.vx[0] * v.vx[0], dv2 = dvx * dvx;
	if (jet->dim == 3) {
		double dy = v.y[0] - v.y[1], dz = v.z[0] - v.z[1];
		double dvy = v.vy[0] - v.vy[1], dvz = v.vz[0] - v.vz[1];
		l2 += dy * dy + dz * dz;
		speed2 += v.vy[0] * v.vy[0] + v.vz[0] * v.vz[0];
		dv2 += dvy * dvy + dvz * dvz;
	}
	double l = sqrt(l2);
	o->rem_q += jet->q[0];
	o->rem_m += jet->m[0];
	o->rem_v += jet->dim == 3 ? sqrt(speed2) : v.vx[0];
	o->rem_sv += sqrt(dv2) / l;
	o->rem_r += sqrt(jet->vol[0] / (M_PI * l));
	o->nrem++;
	o->removed_total++;
	return js_jet_erase_first(jet) == JS_OK
		       ? JS_OK
		       : h_error(ctx, JS_ERR, "cannot remove the leading bead");
}

static int h_jet_resize(js_ctx *ctx, js_jet *jet, size_t n)
{
	if (js_jet_resize_state(jet, n) != JS_OK)
		return h_error(ctx, JS_ERR_NOMEM, "cannot resize the jet");
	return JS_OK;
}

static void h_note_release(js_ctx *ctx, double vx, double vy, double vz)
{
	ctx->run->obs.rel_v = sqrt(vx * vx + vy * vy + vz * vz);
}

static void h_note_refinement(js_ctx *ctx)
{
	ctx->run->obs.nref++;
}

static void h_note_rejected(js_ctx *ctx)
{
	ctx->run->steps_rejected++;
}

static size_t h_sys_size(js_system *s)
{
	return s->size;
}

static double *h_sys_state(js_system *s)
{
	return s->run->jet.state;
}

static const unsigned char *h_sys_kinds(js_system *s)
{
	return s->kinds;
}

static int h_obs_find(js_ctx *ctx, const char *key, js_obs_key *k)
{
	int id = js_obs_lookup(key);
	if (id < 0)
		return h_error(ctx, JS_ERR_CONFIG, "unknown output key '%s'",
			       key);
	js_obs_request(&ctx->run->obs, id);
	k->id = id;
	return JS_OK;
}

static double h_obs_value(js_ctx *ctx, js_obs_key k)
{
	return js_obs_value(ctx->run, k.id);
}

static int h_obs_wanted(js_ctx *ctx, const char *key)
{
	int id = js_obs_lookup(key);
	return id >= 0 && ((ctx->run->obs.want >> id) & 1u);
}

static int h_gather_rows(js_ctx *ctx, double *a, size_t n)
{
	js_comm *c = &ctx->run->comm;
	if (c->size < 2)
		return JS_OK;
	return js_comm_gather_rows(c, &a, 1, n) == 0
		       ? JS_OK
		       : h_error(ctx, JS_ERR, "gathering rows failed");
}

static const char *h_obs_label(js_ctx *ctx, js_obs_key k)
{
	return (k.id >= 0 && k.id < JS_OBS_COUNT) ? js_obs_table[k.id].label
						  : "?";
}

static const js_tiles *h_tiles(js_ctx *ctx, size_t n, size_t window)
{
	const js_tiles *t =
	    js_tile_plan_get(&ctx->tiles, &ctx->run->comm, n, window);
	if (!t)
		h_error(ctx, JS_ERR_NOMEM, "out of memory (pair tiles of %zu "
					   "beads)",
			n);
	return t;
}

static int h_tiles_reduce(js_ctx *ctx, const js_tiles *t, const double *part,
			  size_t ncomp, double *sum)
{
	if (!ctx->tiles || t != js_tile_plan_get(&ctx->tiles, &ctx->run->comm,
						 t->n, t->window))
		return h_error(ctx, JS_ERR, "tiles_reduce: not the tiles of "
					    "this instance");
	if (js_tile_plan_reduce(ctx->tiles, &ctx->run->comm, part, ncomp,
				sum) != 0)
		return h_error(ctx, JS_ERR_NOMEM,
			       "exchange of the pair tiles' partials failed");
	return JS_OK;
}

static int h_ckpt_write(js_ckpt *ck, const void *data, size_t bytes)
{
	return js_ckpt_put(ck, data, bytes);
}

static int h_ckpt_read(js_ckpt *ck, void *data, size_t bytes)
{
	return js_ckpt_get(ck, data, bytes);
}

const js_host js_host_table = {
	.abi_major = JS_ABI_MAJOR,
	.abi_minor = JS_ABI_MINOR,
	.register_plugin = h_register,
	.error = h_error,
	.warn = h_warn,
	.info = h_info,
	.param = h_param,
	.units = h_units,
	.dim = h_dim,
	.output_dir = h_output_dir,
	.is_root = h_is_root,
	.seed = h_seed,
	.log_stream = h_log_stream,
	.report_group = h_report_group,
	.open_output = h_open_output,
	.close_output = h_close_output,
	.write_checkpoint = h_write_checkpoint,
	.jet_insert = h_jet_insert,
	.jet_remove_leading = h_jet_remove_leading,
	.jet_resize = h_jet_resize,
	.note_release = h_note_release,
	.note_refinement = h_note_refinement,
	.sys_size = h_sys_size,
	.sys_state = h_sys_state,
	.sys_kinds = h_sys_kinds,
	.sys_rhs = js_system_rhs,
	.sys_noise = js_system_noise,
	.sys_constrain = js_system_constrain,
	.sys_normals = js_system_normals,
	.note_rejected = h_note_rejected,
	.obs_find = h_obs_find,
	.obs_value = h_obs_value,
	.obs_label = h_obs_label,
	.obs_wanted = h_obs_wanted,
	.gather_rows = h_gather_rows,
	.tiles = h_tiles,
	.tiles_reduce = h_tiles_reduce,
	.ckpt_write = h_ckpt_write,
	.ckpt_read = h_ckpt_read,
};
