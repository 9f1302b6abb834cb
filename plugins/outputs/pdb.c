/* pdb - the jet for VMD as the original writes it (spec §7.4): per frame a
 * frameNNNNNN.pdb with one ATOM line per bead and a frameNNNNNN.psf whose
 * bonds join consecutive beads, so that VMD draws the chain (load the psf,
 * then the pdb into it). NNNNNN is the frame's time over `every`, as for
 * the `frames` output, so that frameNNNNNN.xyz/.pdb/.psf of one instant
 * share a number; like the original, no frame is written at t = 0.
 * Atoms run from the leading bead to the nozzle; the blocked bead (not yet
 * part of the jet) is left out, so every bond is an element of the chain.
 *
 * Coordinates are cm times `rescale` (format f8.2: use rescale = 100 or
 * 1000 to resolve a thin jet). The original multiplies by L0 twice when a
 * rescale f is given (f L0^2, in no unit) and by L0 (cm) when none is; here
 * the factor is f in every case, consistent with the xyz outputs. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <jetspin/jetspin.h>

#include "beads.h"
#include "outfile.h"

typedef struct pdb {
	const js_host *host;
	js_ctx *ctx;
	const js_units *u;
	char dir[JS_PATH_MAX];
	double rescale, every;
	js_beads beads;
} pdb;

static const js_param_decl params[] = {
	{"every", JS_PT_DOUBLE, NULL, JS_DIM_TIME, JS_PF_MIN | JS_PF_MIN_OPEN,
	 0, 0, NULL, "interval between frames; frame k is written at t = k every"},
	{"rescale", JS_PT_DOUBLE, "1", JS_DIM_NONE, JS_PF_MIN | JS_PF_MIN_OPEN,
	 0, 0, NULL,
	 "factor applied to the coordinates in cm (written with 2 decimals)"},
};

static int create(const js_host *host, js_ctx *ctx, const js_params *p,
		  void **self)
{
	pdb *d = calloc(1, sizeof *d);
	if (!d)
		return host->error(ctx, JS_ERR_NOMEM, "out of memory");
	*self = d;
	d->host = host;
	d->ctx = ctx;
	d->u = host->units(ctx);
	d->rescale = host->param(p, "rescale")->d;
	d->every = host->param(p, "every")->s;
	return js_out_path(host, ctx, d->dir, sizeof d->dir, "%s",
			   host->output_dir(ctx));
}

/* ATOM, serial i5, name "C", ALA, residue number = serial i5, x y z 3f8.2;
 * no header, TER or END (as the original). */
static void write_pdb(const pdb *d, FILE *f)
{
	for (size_t i = 0; i < d->beads.n; i++) {
		const js_bead *b = &d->beads.b[i];
		fprintf(f, "ATOM  %5zu  C   ALA %5zu    %8.2f%8.2f%8.2f\n", i + 1,
			i + 1, b->x * d->rescale, b->y * d->rescale,
			b->z * d->rescale);
	}
}

/* The title block, !NATOM with one carbon per bead (segment PROT, residue
 * ALA numbered like the atom, left-adjusted in at least 3 characters),
 * a blank line, !NBOND with the bonds (1,2) ... (N-1,N), 8 integers per
 * line. */
static void write_psf(const pdb *d, FILE *f)
{
	size_t n = d->beads.n;
	fprintf(f, "PSF\n\n       1 !TITLE\n\n\n%8zu !NATOM\n", n);
	for (size_t i = 1; i <= n; i++)
		fprintf(f,
			"%8zu PROT %-3zu  ALA  C    C      0.000000        "
			"12.0110  %10d\n",
			i, i, 0);
	size_t nb = n ? n - 1 : 0;
	fprintf(f, "\n%8zu !NBOND\n", nb);
	for (size_t k = 0; k < nb; k++) {
		fprintf(f, "%8zu%8zu", k + 1, k + 2);
		if (k % 4 == 3 || k + 1 == nb)
			fputc('\n', f);
	}
}

static int write_one(pdb *d, const char *path, void (*fn)(const pdb *, FILE *))
{
	FILE *f = fopen(path, "w");
	if (!f)
		return d->host->error(d->ctx, JS_ERR_IO, "cannot open %s: %s",
				      path, strerror(errno));
	fn(d, f);
	int bad = fflush(f) != 0 || ferror(f);
	if (fclose(f) != 0 || bad)
		return d->host->error(d->ctx, JS_ERR_IO,
				      "cannot write %s (disk full?)", path);
	return JS_OK;
}

static int write_frame(void *self, const js_jet *jet)
{
	pdb *d = self;
	if (!d->host->is_root(d->ctx) || jet->nstep == 0)
		return JS_OK; /* the original writes no frame at t = 0 */
	if (js_beads_fill(&d->beads, jet, d->u) != JS_OK)
		return d->host->error(d->ctx, JS_ERR_NOMEM, "out of memory");
	long number = lround(jet->t / d->every);
	char path[JS_PATH_MAX];
	int rc = js_out_path(d->host, d->ctx, path, sizeof path,
			     "%s/frame%06ld.psf", d->dir, number);
	/* the psf first: VMD users load it, then the pdb into it */
	if (rc == JS_OK)
		rc = write_one(d, path, write_psf);
	if (rc == JS_OK)
		rc = js_out_path(d->host, d->ctx, path, sizeof path,
				 "%s/frame%06ld.pdb", d->dir, number);
	if (rc == JS_OK)
		rc = write_one(d, path, write_pdb);
	return rc;
}

static void destroy(void *self)
{
	pdb *d = self;
	if (!d)
		return;
	js_beads_free(&d->beads);
	free(d);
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
	.name = "pdb",
	.version = "1.0",
	.summary = "one PDB and one PSF file per frame for VMD "
		   "(frame%06d.pdb/.psf)",
	.params = params,
	.nparams = JS_NPARAMS(params),
	.ops = &ops,
};

JS_PLUGIN_MODULE(&plugin)
