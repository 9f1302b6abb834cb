/* bench/bem/needle.c - the tip field of a needle (bem_geom.h: a rod of
 * radius R with a hemispherical cap, length L, tip at distance d from the
 * grounded collector, V = 1 statV) alone and on a plate of radius 6 (d +
 * L) at its potential, against the hyperboloid estimate E = 2 V / (R
 * ln(4 d / R)) and, on the plate, against the "hemisphere on a post" fits
 * beta = E (d + L) / V = 1.0782 (L/R + 4.7)^0.9152 (CPO2D numerics,
 * electronoptics.com example xmpl2d30) and 1.2 (L/R + 2.15)^0.9 (Edgcombe
 * and Valdre, Solid-State Electron. 45 (2001) 857). Lengths cm, fields
 * statV cm^-1.
 *   needle R L d PLATE [TIP_PANELS GROWTH MAX_PANEL]  (PLATE 0: none,
 *   -1: 6 (d + L)); prints one row:
 *   R L d plate panels E_tip E/estimate beta beta/CPO beta/EV charge */
#include <stdio.h>
#include <stdlib.h>

#include "../../plugins/forces/bem_geom.h"

int main(int argc, char **argv)
{
	if (argc < 5) {
		fprintf(stderr,
			"usage: needle R L d PLATE [TIP GROWTH HMAX]\n");
		return 2;
	}
	gsl_set_error_handler_off();
	double R = atof(argv[1]), L = atof(argv[2]), d = atof(argv[3]);
	double plate = atof(argv[4]);
	if (plate < 0.0)
		plate = 6.0 * (d + L);
	bem_needle nd = {R,
			 L,
			 1,
			 argc > 5 ? (size_t)atol(argv[5]) : 24,
			 argc > 6 ? atof(argv[6]) : 1.15,
			 argc > 7 ? atof(argv[7]) : 0.5,
			 plate,
			 1.0};
	bem_problem b = {0};
	b.plane = 1;
	b.h = d;
	int st = bem_add_needle(&b, &nd) ? -1 : bem_solve(&b);
	if (st) {
		fprintf(stderr, "needle: solve failed (%d)\n", st);
		bem_free(&b);
		return 1;
	}
	double E = 4.0 * M_PI * b.sigma[0];
	double est = 2.0 / (R * log(4.0 * d / R)), a = L / R;
	double beta = E * (d + L), cpo = 1.0782 * pow(a + 4.7, 0.9152),
	       ev = 1.2 * pow(a + 2.15, 0.9);
	printf("%g %g %g %g %zu %.6g %.5f %.5g %.5f %.5f %.6g\n", R, L, d,
	       plate, b.n, E, E / est, beta, beta / cpo, beta / ev,
	       bem_charge(&b, 0, b.n));
	bem_free(&b);
	return 0;
}
