/* pdb - the jet for VMD as the original writes it (spec §7.4): per frame a
 * frameNNNNNN.pdb with one ATOM line per bead and a frameNNNNNN.psf whose
 * bonds join consecutive beads, so that VMD draws the chain (load the psf,
 * then the pdb into it). NNNNNN is the frame's time over `every`, as for
 * the `frames` output, so that frameNNNNNN.xyz/.pdb/.psf of one instant
 * share a number; like the original, no frame is written at t = 0.
 * Atoms run from the leading bead to the nozzle; the blocked bead (not yet
 * part of the jet) is left out, so every bond is an element of the chain.
 * In a run of several jets ([nozzle_array]) the jets follow one another,
 * each its own chain (PDB chain ID A, B, ... and PSF segment J1, J2 ...,
 * in the order of [nozzle_array]), with no bond between two jets.
 *
 * Coordinates are cm times `rescale`, written f8.3 as the format has them:
 * the default 100 resolves 1e-5 cm (the sideways offsets near the nozzle
 * are 1e-3 cm) and holds +-99.99 cm; a longer jet gets 10, 1, .... The original
 * multiplies by L0 twice when a rescale f is given (f L0^2, in no unit) and by
 * L0 (cm) when none is; here the factor is f in every case, consistent with the
 * xyz outputs. A coordinate that does not fit the 8 columns stops the run with
 * the rescale to use, instead of shifting every column after it. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <jetspin/jetspin.h>

#include "beads.h"
#include "outfile.h"

/* the largest |coordinate| f8.3 holds */
#define JS_PDB_MAX 9999.9995

typedef struct pdb {
	const js_host *host;
	js_ctx *ctx;
	const js_units *u;
	char dir[JS_PATH_MAX];
	double rescale, every;
	js_beads beads;
} pdb;

static const js_param_decl params[] = {
    {"every", JS_PT_DOUBLE, NULL, JS_DIM_TIME, JS_PF_MIN | JS_PF_MIN_OPEN, 0, 0,
     NULL, "interval between frames; frame k is written at t = k every"},
    {"rescale", JS_PT_DOUBLE, "", JS_DIM_NONE, JS_PF_MIN | JS_PF_MIN_OPEN, 0, 0,
     NULL,
     "factor applied to the coordinates in cm, written with 3 decimals in "
     "8 columns; default the largest of 100, 10, 1, ... with which the "
     "collector distance fits (100: 1e-5 cm resolution up to 99.99 cm)"},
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
	d->every = host->param(p, "every")->s;
	const js_value *rs = host->param(p, "rescale");
	double h = d->u->H * d->u->L0; /* the collector bounds x */
	d->rescale = rs->set ? rs->d : 100.0;
	while (!rs->set && h * d->rescale >= JS_PDB_MAX)
		d->rescale /= 10.0;
	if (h * d->rescale >= JS_PDB_MAX)
		return host->error(ctx, JS_ERR_CONFIG,
				   "%s:%d: rescale: %g times the collector "
				   "distance %g cm does not fit the 8 columns "
				   "of a PDB coordinate (< %g); expected "
				   "rescale < %g",
				   rs->file, rs->line, d->rescale, h,
				   JS_PDB_MAX, JS_PDB_MAX / h);
	return js_out_path(host, ctx, d->dir, sizeof d->dir, "%s",
			   host->output_dir(ctx));
}

/* ATOM records in the columns of the PDB format (serial i5, name " C",
 * residue ALA numbered like the atom, chain A, or one chain ID per jet in
 * a run of several (chain_id), x y z 3f8.3, occupancy, B factor,
 * element "C" in columns 77-78, read by Open Babel and VMD alike), then
 * CONECT records for the chain's bonds (i, i+1), so that a reader draws
 * the N - 1 elements instead of guessing bonds from distances (none joins
 * two jets). */
static int fits(const pdb *d)
{
	for (size_t i = 0; i < d->beads.n; i++) {
		const js_bead *b = &d->beads.b[i];
		if (fabs(b->y * d->rescale) >= JS_PDB_MAX ||
		    fabs(b->z * d->rescale) >= JS_PDB_MAX)
			return 0;
	}
	return 1;
}

/* The chain ID of jet j: A for a run of one jet; with several A..Z, a..z,
 * 0..9 (then again from A: the format has one column for it). */
static char chain_id(size_t j)
{
	static const char ids[] =
	    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789";
	return ids[j % (sizeof ids - 1)];
}

/* Row i is bonded to row i+1: both of the same jet. */
static int bonded(const js_beads *s, size_t i)
{
	return s->b[i].jet == s->b[i + 1].jet;
}

static void write_pdb(const pdb *d, FILE *f)
{
	for (size_t i = 0; i < d->beads.n; i++) {
		const js_bead *b = &d->beads.b[i];
		fprintf(f,
			"ATOM  %5zu  C   ALA %c%4zu    %8.3f%8.3f%8.3f  1.00  "
			"0.00           C\n",
			i + 1, chain_id(b->jet), (i + 1) % 10000,
			b->x * d->rescale, b->y * d->rescale,
			b->z * d->rescale);
	}
	for (size_t i = 1; i < d->beads.n; i++)
		if (bonded(&d->beads, i - 1))
			fprintf(f, "CONECT%5zu%5zu\n", i, i + 1);
	fputs("END\n", f);
}

/* The header "PSF", the title block (!NTITLE and its one REMARKS line, as
 * the format and MDAnalysis need), !NATOM with one carbon per bead
 * (segment PROT, or J1, J2 ... per jet in a run of several; residue ALA
 * numbered like the atom), a blank line, !NBOND with the bonds (1,2) ...
 * (N-1,N) but none between two jets, 8 integers per line. */
static void write_psf(const pdb *d, FILE *f)
{
	const js_beads *s = &d->beads;
	size_t n = s->n;
	fprintf(f,
		"PSF\n\n       1 !NTITLE\n REMARKS jetspin jet, one bead "
		"per atom, coordinates in the pdb file\n\n%8zu !NATOM\n",
		n);
	for (size_t i = 1; i <= n; i++) {
		char seg[8] = "PROT";
		if (s->njets > 1)
			snprintf(seg, sizeof seg, "J%zu",
				 (s->b[i - 1].jet + 1) % 1000);
		fprintf(f,
			"%8zu %-4s %-4zu ALA  C    C      0.000000       "
			"12.0110           0\n",
			i, seg, i);
	}
	size_t nb = 0;
	for (size_t k = 0; k + 1 < n; k++)
		nb += bonded(s, k) ? 1 : 0;
	fprintf(f, "\n%8zu !NBOND: bonds\n", nb);
	size_t c = 0;
	for (size_t k = 0; k + 1 < n; k++) {
		if (!bonded(s, k))
			continue;
		fprintf(f, "%8zu%8zu", k + 1, k + 2);
		if (c % 4 == 3 || c + 1 == nb)
			fputc('\n', f);
		c++;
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
	if (!fits(d))
		return d->host->error(d->ctx, JS_ERR,
				      "t = %g s: a bead lies farther than "
				      "%g cm from the axis, beyond the 8 "
				      "columns of a PDB coordinate; lower "
				      "rescale (now %g)",
				      jet->t * d->u->t0,
				      JS_PDB_MAX / d->rescale, d->rescale);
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
