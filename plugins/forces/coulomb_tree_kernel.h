/* coulomb_tree_kernel.h - the interaction kernel of coulomb_tree (the field
 * of a leaf's multipole and bead lists on each of its beads, and the exact
 * sum of small jets), compiled once per instruction set: coulomb_tree.c
 * includes it through simd_variants.h, under a `#pragma GCC target` for
 * each variant, with
 *   KNAME(x)  the name of x in this variant (x_sse2, x_avx2, ...)
 *   KW        the doubles of one register of the variant (2, 4 or 8)
 *   KSQRT(v)  the packed sqrt of one such register,
 * so every function here is generated for that variant's instructions.
 * The tree's build and walk are shared and compiled once.
 *
 * Whatever KW, a sum keeps W = 8 lanes: list entry k goes to lane k % W,
 * which is element k % KW of register (k % W) / KW of a group of
 * G = 8 / KW registers, and the lanes are added in lane order at the end.
 * The variants thus add the same terms in the same order and give the same
 * bits (and those of an AVX-512 native build without FMA).
 * No include guard: being included several times is the point.
 */

#define G (W / KW)
typedef double KNAME(vn) __attribute__((vector_size(8 * KW)));
#define vn KNAME(vn)
/* macros, not functions: no vector is ever passed by value (simd.h) */
#define VLOAD(p)                                                               \
	({                                                                     \
		vn l_;                                                         \
		memcpy(&l_, (p), sizeof l_);                                   \
		l_;                                                            \
	})
#define VSPLAT(x) ((vn){0} + (x))
/* the W lanes of the G registers a, added in lane order from +0 */
#define LANESUM(a)                                                             \
	({                                                                     \
		double t_[W], s_ = 0.0;                                        \
		memcpy(t_, (a), sizeof t_);                                    \
		for (int l_ = 0; l_ < W; l_++)                                 \
			s_ += t_[l_];                                          \
		s_;                                                            \
	})

/* Field of the listed multipoles (nm entries, a multiple of W) at (x, y, z),
 * order 2 or 3, added to e. */
static inline __attribute__((always_inline)) void
KNAME(multipoles)(const tree *t, size_t nm, double x, double y, double z,
		  int octupole, double e[3])
{
	const double *f = t->ml;
	const size_t c = t->mcap;
	const vn vx = VSPLAT(x), vy = VSPLAT(y), vz = VSPLAT(z);
	const vn one = VSPLAT(1.0), three = VSPLAT(3.0), h25 = VSPLAT(2.5);
	const vn h175 = VSPLAT(17.5), h75 = VSPLAT(7.5), h15 = VSPLAT(1.5);
	const vn two = VSPLAT(2.0);
	vn ex[G], ey[G], ez[G];
	for (int g = 0; g < G; g++)
		ex[g] = ey[g] = ez[g] = VSPLAT(0.0);
	for (size_t k0 = 0; k0 < nm; k0 += W)
		for (int g = 0; g < G; g++) {
			const size_t k = k0 + (size_t)g * KW;
#define LD(F) VLOAD(f + (F)*c + k)
			vn rx = vx - LD(F_CX), ry = vy - LD(F_CY);
			vn rz = vz - LD(F_CZ);
			vn xx = rx * rx, yy = ry * ry, zz = rz * rz;
			vn r2 = xx + yy + zz;
			vn ir = one / KSQRT(r2);
			vn ir2 = ir * ir;
			vn ir3 = ir2 * ir, ir5 = ir3 * ir2, ir7 = ir5 * ir2;
			vn dx = LD(F_DX), dy = LD(F_DY), dz = LD(F_DZ);
			vn dr = dx * rx + dy * ry + dz * rz;
			vn qxy = LD(F_QXY), qxz = LD(F_QXZ), qyz = LD(F_QYZ);
			vn qx = LD(F_QXX) * rx + qxy * ry + qxz * rz;
			vn qy = qxy * rx + LD(F_QYY) * ry + qyz * rz;
			vn qz = qxz * rx + qyz * ry + LD(F_QZZ) * rz;
			vn rqr = rx * qx + ry * qy + rz * qz;
			vn radial =
			    LD(F_M) * ir3 + three * dr * ir5 + h25 * rqr * ir7;
			vn gx = dx * ir3 + qx * ir5, gy = dy * ir3 + qy * ir5;
			vn gz = dz * ir3 + qz * ir5;
			if (octupole) {
				/* tv = T(r, r, .), tau = T(r, r, r),
				 * u = V . r */
				vn xy2 = two * rx * ry, xz2 = two * rx * rz;
				vn yz2 = two * ry * rz;
				vn txxy = LD(F_TXXY), txxz = LD(F_TXXZ);
				vn txyy = LD(F_TXYY), tyyz = LD(F_TYYZ);
				vn txzz = LD(F_TXZZ), tyzz = LD(F_TYZZ);
				vn txyz = LD(F_TXYZ);
				vn tvx = LD(F_TXXX) * xx + txyy * yy +
					 txzz * zz + txxy * xy2 + txxz * xz2 +
					 txyz * yz2;
				vn tvy = txxy * xx + LD(F_TYYY) * yy +
					 tyzz * zz + txyy * xy2 + txyz * xz2 +
					 tyyz * yz2;
				vn tvz = txxz * xx + tyyz * yy +
					 LD(F_TZZZ) * zz + txyz * xy2 +
					 txzz * xz2 + tyzz * yz2;
				vn tau = rx * tvx + ry * tvy + rz * tvz;
				vn wx = LD(F_VX), wy = LD(F_VY), wz = LD(F_VZ);
				vn u = wx * rx + wy * ry + wz * rz;
				vn ir9 = ir7 * ir2;
				radial =
				    radial + (h175 * tau - h75 * r2 * u) * ir9;
				gx = gx + (h75 * tvx - h15 * r2 * wx) * ir7;
				gy = gy + (h75 * tvy - h15 * r2 * wy) * ir7;
				gz = gz + (h75 * tvz - h15 * r2 * wz) * ir7;
			}
#undef LD
			ex[g] += radial * rx - gx;
			ey[g] += radial * ry - gy;
			ez[g] += radial * rz - gz;
		}
	e[0] += LANESUM(ex);
	e[1] += LANESUM(ey);
	e[2] += LANESUM(ez);
}

/* Field of listed beads (x, y, z, q arrays, nb entries, a multiple of W) at
 * (x, y, z), added to e. */
static inline __attribute__((always_inline)) void
KNAME(beads)(const double *bx, const double *by, const double *bz,
	     const double *bq, size_t nb, double x, double y, double z,
	     double e[3])
{
	const vn vx = VSPLAT(x), vy = VSPLAT(y), vz = VSPLAT(z);
	const vn one = VSPLAT(1.0), floor2 = VSPLAT(R2_FLOOR);
	vn ex[G], ey[G], ez[G];
	for (int g = 0; g < G; g++)
		ex[g] = ey[g] = ez[g] = VSPLAT(0.0);
	for (size_t k0 = 0; k0 < nb; k0 += W)
		for (int g = 0; g < G; g++) {
			const size_t k = k0 + (size_t)g * KW;
			vn dx = vx - VLOAD(bx + k), dy = vy - VLOAD(by + k);
			vn dz = vz - VLOAD(bz + k);
			vn d2 = dx * dx + dy * dy + dz * dz + floor2;
			/* the bead itself: dx = 0, a zero term */
			vn w = VLOAD(bq + k) * (one / (d2 * KSQRT(d2)));
			ex[g] += w * dx;
			ey[g] += w * dy;
			ez[g] += w * dz;
		}
	e[0] += LANESUM(ex);
	e[1] += LANESUM(ey);
	e[2] += LANESUM(ez);
}

/* The beads of leaf lf in rows [lo, hi): the field of the lists (nm
 * multipoles, nb beads, padded) on each; octupole constant in the inlined
 * copies, so the inner loop does not test it. */
static inline __attribute__((always_inline)) void
KNAME(leaf_order)(const tree *t, const tnode *lf, const js_eval *ev,
		  js_state_view *d, size_t lo, size_t hi, size_t nm, size_t nb,
		  int octupole)
{
	for (uint32_t k = lf->first; k < lf->first + lf->count; k++) {
		size_t i = t->perm[k];
		if (i < lo || i >= hi)
			continue;
		double e[3] = {0.0, 0.0, 0.0};
		KNAME(multipoles)
		(t, nm, t->px[k], t->py[k], t->pz[k], octupole, e);
		KNAME(beads)
		(t->bl, t->bl + t->bcap, t->bl + 2 * t->bcap,
		 t->bl + 3 * t->bcap, nb, t->px[k], t->py[k], t->pz[k], e);
		double kq = t->Q * ev->q[i] / ev->m[i];
		d->vx[i] += kq * e[0];
		d->vy[i] += kq * e[1];
		d->vz[i] += kq * e[2];
	}
}

/* entry of this variant: the beads of one leaf against its lists */
static void KNAME(leaf)(const tree *t, const tnode *lf, const js_eval *ev,
			js_state_view *d, size_t lo, size_t hi, size_t nm,
			size_t nb)
{
	if (t->order >= 3)
		KNAME(leaf_order)(t, lf, ev, d, lo, hi, nm, nb, 1);
	else
		KNAME(leaf_order)(t, lf, ev, d, lo, hi, nm, nb, 0);
}

/* entry of this variant: beads [lo, hi) of a small jet summed directly,
 * against all n beads (the tree-order arrays hold them in jet order,
 * padded to whole blocks of W) */
static void KNAME(direct)(const tree *t, const js_eval *ev, js_state_view *d,
			  size_t lo, size_t hi)
{
	const size_t np = (ev->n + W - 1) / W * W;
	for (size_t i = lo; i < hi; i++) {
		double e[3] = {0.0, 0.0, 0.0};
		KNAME(beads)
		(t->px, t->py, t->pz, t->pq, np, ev->s.x[i], ev->s.y[i],
		 ev->s.z[i], e);
		double k = t->Q * ev->q[i] / ev->m[i];
		d->vx[i] += k * e[0];
		d->vy[i] += k * e[1];
		d->vz[i] += k * e[2];
	}
}

#undef LANESUM
#undef VSPLAT
#undef VLOAD
#undef vn
#undef G
