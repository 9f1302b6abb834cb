/* bench/bem/cost.c - what the needle's field costs in one evaluation of
 * the right-hand side: the forces of configs/needle-plate.ini (bem_field
 * with its table, coulomb_direct, viscoelastic, surface_tension, gravity)
 * on a whipping-like helix of N beads (default 150), through the plugin
 * test kit. Prints the time of one whole evaluation (js_tk_rhs, the
 * geometry included) and of bem_field's accel alone, best of 21 rounds
 * interleaved, and their ratio: in CPU time of the thread
 * (CLOCK_THREAD_CPUTIME_ID), which a shared machine's other processes do
 * not inflate, and in wall time, which they do (under a load of 13 on 2
 * cores the wall times were 3-20 times the CPU times).
 *
 *   cost PLUGIN_DIR [N] [METHOD]      METHOD = table (default) or panels */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <jetspin/testkit.h>

static double now(clockid_t c)
{
	struct timespec t;
	clock_gettime(c, &t);
	return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
	if (argc < 2) {
		fprintf(stderr, "usage: cost PLUGIN_DIR [N] [METHOD]\n");
		return 2;
	}
	size_t n = argc > 2 ? (size_t)atol(argv[2]) : 150;
	const char *method = argc > 3 ? argv[3] : "table";
	const char *mods[] = {"bem_field", "coulomb_direct", "viscoelastic",
			      "surface_tension", "gravity"};
	js_tk *tk = NULL;
	int rc = js_tk_create(&tk, "[run]\nmodel = 3d\n" JS_TK_DEMO_JET);
	for (size_t k = 0; k < 5 && !rc; k++) {
		char path[4096];
		snprintf(path, sizeof path, "%s/js_%s.so", argv[1], mods[k]);
		rc = js_tk_load(tk, path);
	}
	char field[512];
	snprintf(field, sizeof field,
		 "plugin = bem_field\npotential = 30.02076857\n"
		 "plate_radius = 114\nmethod = %s\n",
		 method);
	js_ctx *f = NULL, *c;
	if (!rc)
		rc = js_tk_plugin(tk, "field", field, &f) ||
		     js_tk_plugin(tk, "force.coulomb",
				  "plugin = coulomb_direct", &c) ||
		     js_tk_plugin(tk, "force.viscoelastic", "yield_stress = 0",
				  &c) ||
		     js_tk_plugin(tk, "force.surface_tension",
				  "tension = 21.133", &c) ||
		     js_tk_plugin(tk, "force.gravity", NULL, &c);
	/* a helix about the axis: radius 1 cm, pitch 2 cm, beads 0.1 cm
	 * apart (internal lengths) */
	const js_units *u = js_tk_units(tk);
	const js_eval *ev = NULL;
	if (!rc)
		rc = js_tk_chain_helix(tk, n, 1.0 / u->L0, 2.0 / u->L0,
				       0.1 / u->L0);
	if (rc || js_tk_eval(tk, &ev)) {
		fprintf(stderr, "cost: %s\n", js_tk_error(tk));
		js_tk_free(tk);
		return 1;
	}
	size_t m = js_tk_size(tk);
	double *d = calloc(m, sizeof *d),
	       best[2][2] = {{1e30, 1e30}, {1e30, 1e30}};
	int reps = 100;
	/* the field's op itself on one evaluation's js_eval */
	const js_force_ops *ops = js_tk_descriptor(f)->ops;
	js_state_view dv = js_view_of(d, n, 3);
	const clockid_t clk[2] = {CLOCK_THREAD_CPUTIME_ID, CLOCK_MONOTONIC};
	for (int round = 0; round < 21 && d; round++) {
		double t0[2], t1[2], t2[2];
		for (int c = 0; c < 2; c++)
			t0[c] = now(clk[c]);
		for (int k = 0; k < reps; k++)
			js_tk_rhs(tk, d);
		for (int c = 0; c < 2; c++)
			t1[c] = now(clk[c]);
		for (int k = 0; k < reps; k++)
			ops->accel(js_tk_self(f), ev, &dv, 0, n - 1);
		for (int c = 0; c < 2; c++) {
			t2[c] = now(clk[c]);
			double r = (t1[c] - t0[c]) / reps,
			       a = (t2[c] - t1[c]) / reps;
			best[c][0] = r < best[c][0] ? r : best[c][0];
			best[c][1] = a < best[c][1] ? a : best[c][1];
		}
	}
	for (int c = 0; c < 2; c++)
		printf("N = %zu, method %s, %s time: one evaluation %.3g us, "
		       "bem_field %.3g us (%.1f%% of it)\n",
		       n, method, c ? "wall" : "CPU", 1e6 * best[c][0],
		       1e6 * best[c][1], 100.0 * best[c][1] / best[c][0]);
	free(d);
	js_tk_free(tk);
	return 0;
}
