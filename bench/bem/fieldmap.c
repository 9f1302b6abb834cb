/* bench/bem/fieldmap.c - the applied field of a case on the plane y = 0
 * through the axis, evaluated by the case's own [field] plugin through the
 * plugin test kit (so the map is the field the beads feel):
 *
 *   fieldmap CONFIG PLUGIN_DIR OUT.csv [NR NX RMAX]
 *
 * writes OUT.csv: x_cm, r_cm (signed: the y of the plane), E_statV_cm
 * (|E|), Ex_statV_cm, Ey_statV_cm, phi_statV, a grid of NX rows in x from
 * the nozzle (x = 0) to the collector (x = h), NR points each in r from
 * -RMAX to RMAX cm (default 301 x 321, 8 cm; NX <= 1024), rows separated by a
 * blank line (gnuplot's grid format). phi is the integral of E_x from the
 * grounded collector (phi = 0) up each line x -> h, by the trapezoid rule
 * on a fine mapped grid. It prints the potential so found at the nozzle,
 * a check of the field: it must be the needle's potential V0. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jetspin/testkit.h>

/* The text of sections [run], [jet] (for the kit) and the body of
 * [field] (for the plugin) of a config file. */
static int read_config(const char *path, char *kit, size_t nk, char *field,
		       size_t nf)
{
	FILE *f = fopen(path, "r");
	if (!f)
		return -1;
	char line[1024];
	int where = 0; /* 1: kit section, 2: [field], 0: other */
	size_t ak = 0, af = 0;
	kit[0] = field[0] = '\0';
	while (fgets(line, sizeof line, f)) {
		if (line[0] == '[') {
			where = !strncmp(line, "[jet]", 5)     ? 1
				: !strncmp(line, "[field]", 7) ? 2
							       : 0;
			if (where == 1 && ak < nk)
				ak += (size_t)snprintf(kit + ak, nk - ak, "%s",
						       line);
			continue;
		}
		if (where == 1 && ak < nk)
			ak += (size_t)snprintf(kit + ak, nk - ak, "%s", line);
		if (where == 2 && af < nf)
			af += (size_t)snprintf(field + af, nf - af, "%s", line);
	}
	fclose(f);
	return ak < nk && af < nf ? 0 : -1;
}

/* Field (statV cm^-1) at n points (x, y) cm, y on the plane z = 0. */
static int field_at(js_tk *tk, js_ctx *fp, size_t n, const double *x,
		    const double *y, double *ex, double *ey)
{
	const js_units *u = js_tk_units(tk);
	if (js_tk_chain(tk, n + 1))
		return -1;
	js_jet *j = js_tk_jet(tk);
	js_state_view v = js_jet_view(j);
	for (size_t i = 0; i < n; i++) {
		v.x[i] = x[i] / u->L0;
		v.y[i] = y[i] / u->L0;
		v.z[i] = 0.0;
	}
	js_tk_chain_changed(tk);
	size_t m = js_tk_size(tk);
	double *f = calloc(m, sizeof *f);
	const js_eval *ev;
	int rc = !f || js_tk_eval(tk, &ev) || js_tk_accel(tk, fp, 0, n, f);
	/* a = (q/m) K E, K = q0 mu^2 / (L0 m0 G^2) as static_field's Phi */
	double K =
	    (u->q0 * (u->mu * u->mu)) / ((u->L0 * u->m0) * (u->G * u->G));
	for (size_t i = 0; i < n && !rc; i++) {
		double a = ev->q[i] / ev->m[i] * K;
		ex[i] = f[3 * (n + 1) + i] / a;
		ey[i] = f[4 * (n + 1) + i] / a;
	}
	free(f);
	return rc ? -1 : 0;
}

/* phi(x_k) = int_{x_k}^{h} E_x along one line, on the fine grid xs. */
static void integrate(size_t m, const double *xs, const double *ex, double *phi)
{
	phi[m - 1] = 0.0;
	for (size_t k = m - 1; k-- > 0;)
		phi[k] = phi[k + 1] +
			 0.5 * (ex[k] + ex[k + 1]) * (xs[k + 1] - xs[k]);
}

typedef struct grid_spec {
	size_t nr, nx;	   /* points in r and in x (nx <= 1024) */
	double rmax, xmax; /* r in [-rmax, rmax], x in [0, xmax], cm */
} grid_spec;

static int write_map(const char *path, const grid_spec *g, const double *v)
{
	FILE *out = fopen(path, "w");
	if (!out)
		return -1;
	fprintf(out, "x_cm,r_cm,E_statV_cm,Ex_statV_cm,Ey_statV_cm,"
		     "phi_statV\n");
	for (size_t k = 0; k < g->nx; k++) {
		for (size_t i = 0; i < g->nr; i++) {
			const double *e = v + 4 * (k * g->nr + i);
			double r = -g->rmax + 2.0 * g->rmax * (double)i /
						  (double)(g->nr - 1);
			fprintf(out, "%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n",
				g->xmax * (double)k / (double)(g->nx - 1), r,
				e[0], e[1], e[2], e[3]);
		}
		fputc('\n', out);
	}
	return fclose(out) ? -1 : 0;
}

/* One map: for each r a fine mapped line x in [0, h] for phi, then the
 * map's points x in [0, xmax] with a fresh field and phi interpolated. */
static int map(js_tk *tk, js_ctx *fp, const grid_spec *g, const char *path)
{
	double h = js_tk_units(tk)->h;
	size_t mf = 4001;
	double *xs = malloc(mf * sizeof *xs), *ys = malloc(mf * sizeof *ys);
	double *fx = malloc(mf * sizeof *fx), *fy = malloc(mf * sizeof *fy);
	double *ph = malloc(mf * sizeof *ph);
	double *v = malloc(g->nr * g->nx * 4 * sizeof *v);
	double c = 0.01, V = asinh(h / c);
	int rc = !xs || !ys || !fx || !fy || !ph || !v;
	for (size_t k = 0; k < mf && !rc; k++)
		xs[k] = c * sinh(V * (double)k / (double)(mf - 1));
	for (size_t i = 0; i < g->nr && !rc; i++) {
		double r =
		    -g->rmax + 2.0 * g->rmax * (double)i / (double)(g->nr - 1);
		for (size_t k = 0; k < mf; k++)
			ys[k] = r;
		rc = field_at(tk, fp, mf, xs, ys, fx, fy);
		if (rc)
			break;
		integrate(mf, xs, fx, ph);
		if (fabs(r) < 1e-12)
			printf("potential at the nozzle from the field along "
			       "the axis: %.6g statV\n",
			       ph[0]);
		double xr[1024], yr[1024], ex[1024], ey[1024];
		for (size_t k = 0; k < g->nx; k++) {
			xr[k] = g->xmax * (double)k / (double)(g->nx - 1);
			yr[k] = r;
		}
		rc = field_at(tk, fp, g->nx, xr, yr, ex, ey);
		for (size_t k = 0, q = 0; k < g->nx && !rc; k++) {
			while (q + 2 < mf && xs[q + 1] < xr[k])
				q++;
			double w = (xr[k] - xs[q]) / (xs[q + 1] - xs[q]);
			double *e = v + 4 * (k * g->nr + i);
			e[0] = hypot(ex[k], ey[k]);
			e[1] = ex[k];
			e[2] = ey[k];
			e[3] = ph[q] + w * (ph[q + 1] - ph[q]);
		}
	}
	if (!rc)
		rc = write_map(path, g, v);
	free(xs);
	free(ys);
	free(fx);
	free(fy);
	free(ph);
	free(v);
	return rc;
}

int main(int argc, char **argv)
{
	if (argc < 4) {
		fprintf(stderr, "usage: fieldmap CONFIG PLUGIN_DIR OUT "
				"[RMAX TIP]\n");
		return 2;
	}
	double rmax = argc > 4 ? atof(argv[4]) : 8.0;
	double tip = argc > 5 ? atof(argv[5]) : 0.5;
	static char kitini[65536], field[65536];
	if (read_config(argv[1], kitini, sizeof kitini, field, sizeof field)) {
		fprintf(stderr, "fieldmap: cannot read %s\n", argv[1]);
		return 2;
	}
	char ini[70000];
	snprintf(ini, sizeof ini, "[run]\nmodel = 3d\n%s", kitini);
	js_tk *tk = NULL;
	js_ctx *fp = NULL;
	char path[4096];
	const char *plugin =
	    strstr(field, "bem_field") ? "bem_field" : "static_field";
	snprintf(path, sizeof path, "%s/js_%s.so", argv[2], plugin);
	int bad = js_tk_create(&tk, ini);
	if (!bad)
		js_tk_set_log(tk, stdout); /* the plugin's set-up report */
	if (bad || js_tk_load(tk, path) ||
	    js_tk_plugin(tk, "field", field, &fp)) {
		fprintf(stderr, "fieldmap: %s\n", js_tk_error(tk));
		js_tk_free(tk);
		return 2;
	}
	grid_spec full = {321, 301, rmax, js_tk_units(tk)->h};
	grid_spec zoom = {241, 241, 0.5 * tip, tip};
	char p1[4096], p2[4096];
	snprintf(p1, sizeof p1, "%s.csv", argv[3]);
	snprintf(p2, sizeof p2, "%s-tip.csv", argv[3]);
	int rc = map(tk, fp, &full, p1) || map(tk, fp, &zoom, p2);
	js_tk_free(tk);
	if (rc) {
		fprintf(stderr, "fieldmap: evaluation or writing %s failed\n",
			argv[3]);
		return 1;
	}
	return 0;
}
