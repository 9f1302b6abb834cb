/* frames - one XYZ file per frame, frame%06d.xyz, numbered by the frame's
 * time over `every`, with as many atoms as the jet has beads. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jetspin/jetspin.h>

#include "xyzfmt.h"

typedef struct frames {
	const js_host *host;
	js_ctx *ctx;
	char dir[4096];
	double scale, t0, every;
} frames;

static const js_param_decl params[] = {
    {"every", JS_PT_DOUBLE, NULL, JS_DIM_TIME, JS_PF_MIN | JS_PF_MIN_OPEN, 0, 0,
     NULL, "interval between frames"},
    {"rescale", JS_PT_DOUBLE, "1", JS_DIM_NONE, JS_PF_MIN | JS_PF_MIN_OPEN, 0,
     0, NULL, "factor applied to the coordinates in cm"},
};

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	frames *f = calloc(1, sizeof *f);
	if (!f)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	f->host = host;
	f->ctx = ctx;
	f->scale = host->units(ctx)->L0 * host->param(p, "rescale")->d;
	f->t0 = host->units(ctx)->t0;
	f->every = host->param(p, "every")->s;
	snprintf(f->dir, sizeof f->dir, "%s", host->output_dir(ctx));
	*self = f;
	return JS_OK;
}

static int write_frame(void *self, const js_jet *jet)
{
	frames *f = self;
	if (!f->host->is_root(f->ctx) || jet->nstep == 0)
		return JS_OK;
	char path[4200];
	long number = lround(jet->t / f->every);
	snprintf(path, sizeof path, "%s/frame%06ld.xyz", f->dir, number);
	FILE *out = fopen(path, "w");
	if (!out)
		return f->host->error(f->ctx, JS_ERR_IO, "cannot open %s: %s",
				      path, strerror(errno));
	fprintf(out, "%10zu\nframe at time %20.10g %10llu\n", js_xyz_atoms(jet),
		jet->t * f->t0, jet->nstep);
	js_xyz_atoms_write(out, jet, f->scale, (size_t)-1);
	int bad = ferror(out);
	if (fclose(out) != 0 || bad)
		return f->host->error(f->ctx, JS_ERR_IO,
				      "cannot write %s (disk full?)", path);
	return JS_OK;
}

static void destroy(void *self)
{
	free(self);
}

static const js_output_ops ops = {
    .create = create,
    .write = write_frame,
    .destroy = destroy,
};

static const js_plugin plugin = {
    .abi_major = JS_ABI_MAJOR,
    .abi_minor = JS_ABI_MINOR,
    .abi_flags = JS_ABI_FLAGS,
    .kind = JS_PLUGIN_OUTPUT,
    .name = "frames",
    .version = "1.0",
    .summary = "one XYZ file per frame (frame%06d.xyz)",
    .params = params,
    .nparams = JS_NPARAMS(params),
    .ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
