/* xyzfmt.h - one frame of the jet in XYZ format, shared by `xyz` (the
 * original's traj.xyz) and `frames` (one file per frame). Coordinates are
 * cm times `rescale`; the blocked bead (not yet part of the jet) is left
 * out; the nozzle is written where it is. In a run of several jets the
 * jets follow one another, each from its leading bead to its nozzle. */
#ifndef JS_OUTPUT_XYZFMT_H
#define JS_OUTPUT_XYZFMT_H

#include <stdio.h>

#include <jetspin/jetspin.h>

/* Number of atoms a frame of jet has (every jet's blocked bead left out
 * when it holds several, jet.h ABI 2.3). */
static inline size_t js_xyz_atoms(const js_jet *jet)
{
	size_t n = 0;
	for (size_t k = 0; k < js_jet_count(jet); k++) {
		const js_jet *c = js_jet_chain(jet, k);
		n += c->n - (c->blocked != JS_NONE ? 1 : 0);
	}
	return n;
}

/* Writes the atom lines, at most `max` of them, jet after jet; returns
 * how many. */
static inline size_t js_xyz_atoms_write(FILE *f, const js_jet *jet,
					double scale, size_t max)
{
	size_t written = 0;
	for (size_t k = 0; k < js_jet_count(jet); k++) {
		const js_jet *c = js_jet_chain(jet, k);
		js_state_view v = js_jet_view(c);
		for (size_t i = 0; i < c->n && written < max; i++) {
			if (i == c->blocked)
				continue;
			double y = c->dim == 3 ? v.y[i] : 0.0;
			double z = c->dim == 3 ? v.z[i] : 0.0;
			fprintf(f, "C       %10.5f%10.5f%10.5f\n",
				v.x[i] * scale, y * scale, z * scale);
			written++;
		}
	}
	return written;
}

#endif
