/* plane_images.h - the image charges of the jet in the grounded collector
 * plane x = H: a charge qc_j at (x_j, y_j, z_j) has its image -qc_j at
 * (2 H - x_j, y_j, z_j), so that jet and images together hold the plane at
 * potential 0. Header-only and free of any plugin's state, so that any
 * Coulomb sum (coulomb_images, or a kernel that folds the images into its
 * own pair loop) gets the same mirror. Internal units.
 */
#ifndef JS_PLUGINS_PLANE_IMAGES_H
#define JS_PLUGINS_PLANE_IMAGES_H

#include <math.h>
#include <stddef.h>

/* Field sum_j (-qc_j) (r - r_j*) / |r - r_j*|^3 of all n images at
 * (x, y, z) (y = z = 0 and ys, zs NULL in 1-D: ys == NULL selects it).
 * Squared distances are floored at d2min (a bead on the plane meets its
 * own image there). */
static inline void plane_images_field(size_t n, const double *xs,
				      const double *ys, const double *zs,
				      const double *qc, double H, double x,
				      double y, double z, double d2min,
				      double *ex, double *ey, double *ez)
{
	double sx = 0.0, sy = 0.0, sz = 0.0;
	if (!ys) {
		for (size_t j = 0; j < n; j++) {
			double dx = x - (2.0 * H - xs[j]);
			double d2 = fmax(dx * dx, d2min);
			sx -= qc[j] * dx / (d2 * sqrt(d2));
		}
	} else {
		for (size_t j = 0; j < n; j++) {
			double dx = x - (2.0 * H - xs[j]), dy = y - ys[j];
			double dz = z - zs[j];
			double d2 = fmax(dx * dx + dy * dy + dz * dz, d2min);
			double w = qc[j] / (d2 * sqrt(d2));
			sx -= w * dx;
			sy -= w * dy;
			sz -= w * dz;
		}
	}
	*ex = sx;
	*ey = sy;
	*ez = sz;
}

#endif
