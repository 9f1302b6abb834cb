/* coulomb_direct_kernel.h - the pair sweep of coulomb_direct, compiled
 * once per instruction set: coulomb_direct.c includes it inside a
 * `#pragma GCC target` region for each variant, with
 *   KNAME(x)  the name of x in this variant (x_sse2, x_avx2, ...)
 *   KW        the doubles of one register of the variant (2, 4 or 8)
 *   KSQRT(v)  the packed sqrt of one such register,
 * so every function here is generated for that variant's instructions.
 *
 * Whatever KW, a row keeps W = 8 lanes: logical lane l is element l % KW
 * of register l / KW of a group of G = 8 / KW registers. The variants thus
 * add the same terms in the same order and give the same bits. (Eight-lane
 * generic vectors would say the same more briefly, but GCC lowers their
 * masks and selects to scalar code on targets narrower than AVX-512.)
 * No include guard: being included several times is the point.
 */

#define G (W / KW)
typedef double KNAME(vn) __attribute__((vector_size(8 * KW)));
typedef int64_t KNAME(vm) __attribute__((vector_size(8 * KW)));
#define vn KNAME(vn)
#define vm KNAME(vm)
/* macros, not functions: no vector is ever passed by value (simd.h) */
#define VLOAD(p)                                                               \
	({                                                                     \
		vn l_;                                                         \
		memcpy(&l_, (p), sizeof l_);                                   \
		l_;                                                            \
	})
#define VSTORE(p, v)                                                           \
	do {                                                                   \
		vn s_ = (v);                                                   \
		memcpy((p), &s_, sizeof s_);                                   \
	} while (0)
#define VSPLAT(x)     ((vn){0} + (x))
#define VSEL(m, a, b) ((vn)(((vm)(a) & (m)) | ((vm)(b) & ~(m))))

/* Row i against the beads j in [ja, jb), all j > i. The lanes of row i
 * come in and go out in ax, ay, az (G registers each); handed terms are
 * subtracted from hx, hy, hz at j. Constant flags specialise the inlined
 * copies. */
static inline __attribute__((always_inline)) void
KNAME(pass)(const coulomb *c, size_t i, size_t ja, size_t jb, int dim3,
	    int soften, int what, vn *ax, vn *ay, vn *az, double *hx,
	    double *hy, double *hz)
{
	if (ja >= jb)
		return;
	const double *x = c->x, *y = c->y, *z = c->z, *qc = c->qc;
	const double *rad = c->rad;
	const vn xi = VSPLAT(x[i]), qi = VSPLAT(qc[i]);
	const vn yi = VSPLAT(dim3 ? y[i] : 0.0), zi = VSPLAT(dim3 ? z[i] : 0.0);
	const vn floor2 = VSPLAT(R2_FLOOR), one = VSPLAT(1.0);
	const vn nzero = VSPLAT(-0.0), pzero = VSPLAT(0.0);
	vn sx[G], sy[G], sz[G];
	for (int g = 0; g < G; g++) {
		sx[g] = ax[g];
		sy[g] = ay[g];
		sz[g] = az[g];
	}

	size_t b0 = ja / W * W;		  /* block of ja */
	size_t jh = (ja + W - 1) / W * W; /* first whole block */
	size_t jt = jb / W * W;		  /* end of the whole blocks */
	/* bead indices as doubles (exact below 2^53): double compares exist
	 * in every variant, 64-bit integer ones not in SSE2 */
	vn lane;
	for (int k = 0; k < KW; k++)
		lane[k] = k;
	const vn jav = VSPLAT((double)ja), jbv = VSPLAT((double)jb);
	const vm none = (vm){0};

	/* the pair kernel on the register at j, lanes l0 = g KW .. of the
	 * row; m selects the lanes that count */
#define PAIR(j, g, MASKED, m)                                                  \
	do {                                                                   \
		vn dx = xi - VLOAD(x + (j));                                   \
		vn d2 = dx * dx;                                               \
		vn dy = pzero, dz = pzero;                                     \
		if (dim3) {                                                    \
			dy = yi - VLOAD(y + (j));                              \
			dz = zi - VLOAD(z + (j));                              \
			d2 = d2 + dy * dy + dz * dz;                           \
		}                                                              \
		d2 = d2 + floor2;                                              \
		vn f;                                                          \
		if (soften) {                                                  \
			/* a of the pair = rad[max(i, j)] = rad[j] */          \
			vn d = KSQRT(d2);                                      \
			vn s = d + VLOAD(rad + (j));                           \
			f = one / (s * s * d);                                 \
		} else {                                                       \
			f = one / (d2 * KSQRT(d2));                            \
		}                                                              \
		if (what & ROW) {                                              \
			vn w = VLOAD(qc + (j)) * f;                            \
			vn tx = w * dx, ty = w * dy, tz = w * dz;              \
			if (MASKED) {                                          \
				tx = VSEL(m, tx, nzero);                       \
				ty = VSEL(m, ty, nzero);                       \
				tz = VSEL(m, tz, nzero);                       \
			}                                                      \
			sx[g] += tx;                                           \
			if (dim3) {                                            \
				sy[g] += ty;                                   \
				sz[g] += tz;                                   \
			}                                                      \
		}                                                              \
		if (what & HAND) {                                             \
			vn v = qi * f;                                         \
			vn tx = v * dx, ty = v * dy, tz = v * dz;              \
			if (MASKED) {                                          \
				tx = VSEL(m, tx, pzero);                       \
				ty = VSEL(m, ty, pzero);                       \
				tz = VSEL(m, tz, pzero);                       \
			}                                                      \
			VSTORE(hx + (j), VLOAD(hx + (j)) - tx);                \
			if (dim3) {                                            \
				VSTORE(hy + (j), VLOAD(hy + (j)) - ty);        \
				VSTORE(hz + (j), VLOAD(hz + (j)) - tz);        \
			}                                                      \
		}                                                              \
	} while (0)

	/* the blocks of W beads in ascending j: a masked head if ja is not
	 * aligned, the whole blocks, a masked tail if jb is not; a range
	 * inside one block is one masked block */
#define EDGE_BLOCK(j)                                                          \
	do {                                                                   \
		for (int g = 0; g < G; g++) {                                  \
			size_t jg_ = (j) + (size_t)g * KW;                     \
			vn jv_ = lane + (double)jg_;                           \
			vm m_ = (jv_ >= jav) & (jv_ < jbv);                    \
			PAIR(jg_, g, 1, m_);                                   \
		}                                                              \
	} while (0)
#define WHOLE_BLOCK(j)                                                         \
	do {                                                                   \
		for (int g = 0; g < G; g++)                                    \
			PAIR((j) + (size_t)g * KW, g, 0, none);                \
	} while (0)
	if (jh > jt) {
		EDGE_BLOCK(b0);
	} else {
		if (b0 < ja)
			EDGE_BLOCK(b0);
		for (size_t j = jh; j < jt; j += W)
			WHOLE_BLOCK(j);
		if (jt < jb)
			EDGE_BLOCK(jt);
	}
#undef WHOLE_BLOCK
#undef EDGE_BLOCK
#undef PAIR
	for (int g = 0; g < G; g++) {
		ax[g] = sx[g];
		ay[g] = sy[g];
		az[g] = sz[g];
	}
}

static inline __attribute__((always_inline)) void
KNAME(sweep)(const coulomb *c, const js_eval *ev, js_state_view *d, size_t lo,
	     size_t hi, int dim3, int soften)
{
	const size_t n = ev->n;
	const size_t cap = c->cap;
	const size_t w = c->window >= 0 ? (size_t)c->window : n;
	/* the end of the window of row i, exclusive */
#define JEND(i) ((i) + 1 + (w < n - (i) ? w : n - (i)-1))
	/* the hand-over buffers of lane i % W */
#define HBUF(i)                                                                \
	c->lx + ((i) % W) * cap, c->ly + ((i) % W) * cap,                      \
	    c->lz + ((i) % W) * cap
	size_t hi_up = (hi + W - 1) / W * W;
	const vn zero = VSPLAT(0.0);

	/* phase A: pairs (i, j) with i < lo <= j, handed to rows j */
	for (size_t i = lo > w ? lo - w : 0; i < lo; i++) {
		size_t jb = JEND(i) < hi ? JEND(i) : hi;
		vn ax[G], ay[G], az[G];
		for (int g = 0; g < G; g++)
			ax[g] = ay[g] = az[g] = zero;
		KNAME(pass)
		(c, i, lo, jb, dim3, soften, HAND, ax, ay, az, HBUF(i));
	}
	/* the rows, in ascending order */
	for (size_t i = lo; i < hi; i++) {
		/* G registers hold lanes 0..W-1 in order: memory order */
		double tx[W], ty[W], tz[W];
		for (int l = 0; l < W; l++) {
			tx[l] = c->lx[(size_t)l * cap + i];
			ty[l] = dim3 ? c->ly[(size_t)l * cap + i] : 0.0;
			tz[l] = dim3 ? c->lz[(size_t)l * cap + i] : 0.0;
		}
		vn ax[G], ay[G], az[G];
		memcpy(ax, tx, sizeof ax);
		memcpy(ay, ty, sizeof ay);
		memcpy(az, tz, sizeof az);
		size_t je = JEND(i);
		size_t jm = je < hi_up ? je : hi_up;
		KNAME(pass)
		(c, i, i + 1, jm, dim3, soften, ROW | HAND, ax, ay, az,
		 HBUF(i));
		KNAME(pass)
		(c, i, jm, je, dim3, soften, ROW, ax, ay, az, HBUF(i));
		memcpy(tx, ax, sizeof tx);
		memcpy(ty, ay, sizeof ty);
		memcpy(tz, az, sizeof tz);
		double sx = 0.0, sy = 0.0, sz = 0.0;
		for (int l = 0; l < W; l++) {
			sx += tx[l];
			sy += ty[l];
			sz += tz[l];
		}
		double k = c->Q * ev->q[i] / ev->m[i];
		d->vx[i] += k * sx;
		if (dim3) {
			d->vy[i] += k * sy;
			d->vz[i] += k * sz;
		}
	}
#undef HBUF
#undef JEND
}

/* the entry of this variant: the sweep specialised for the dimension and
 * the softening, so the inner loop tests neither */
static void KNAME(sweep_rows)(const coulomb *c, const js_eval *ev,
			      js_state_view *d, size_t lo, size_t hi, int dim3,
			      int soften)
{
	if (dim3 && soften)
		KNAME(sweep)(c, ev, d, lo, hi, 1, 1);
	else if (dim3)
		KNAME(sweep)(c, ev, d, lo, hi, 1, 0);
	else if (soften)
		KNAME(sweep)(c, ev, d, lo, hi, 0, 1);
	else
		KNAME(sweep)(c, ev, d, lo, hi, 0, 0);
}

#undef VSEL
#undef VSPLAT
#undef VSTORE
#undef VLOAD
#undef vm
#undef vn
#undef G
