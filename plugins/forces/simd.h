/* simd.h - the packed double lanes of the Coulomb sums (coulomb_direct,
 * coulomb_tree). sqrt goes through intrinsics because the compiler will not
 * vectorise libm's sqrt while -fmath-errno is in force.
 *
 * Two kinds of use:
 * - code compiled once for the build's target (coulomb_tree): vd, vl, W,
 *   vsqrt, vload, one lane per double of the widest vector the build
 *   targets. The lane count fixes the summation order, so its results
 *   differ between a portable and a native build by rounding only.
 * - code compiled once per instruction set and chosen at run time
 *   (coulomb_direct, which defines JS_SIMD_EIGHT): the packed sqrt of
 *   each variant's register, vsqrt_sse2, vsqrt_avx2, vsqrt_avx512; the
 *   kernel keeps eight lanes in every variant, so all give the same bits.
 */
#ifndef JS_FORCES_SIMD_H
#define JS_FORCES_SIMD_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#if defined(__AVX__) || defined(__SSE2__) || defined(__x86_64__)
#include <immintrin.h>
#endif

/* R^2 floor: keeps 1/R^3 finite (1e150) for coincident beads */
#define R2_FLOOR 1e-100

/* ---- one register per variant, for the dispatched kernels -----------------
 */

#ifdef JS_SIMD_EIGHT

/* Run-time dispatch needs GCC's target pragmas and x86-64 (whose baseline
 * has SSE2); elsewhere only the portable variant is built. */
#if defined(__x86_64__) && defined(__GNUC__)
#define JS_SIMD_DISPATCH 1
#else
#define JS_SIMD_DISPATCH 0
#endif

/* The packed sqrt of one register of 2, 4 or 8 doubles, as the variant's
 * own type; the AVX ones only in code compiled for that target. Macros,
 * so that no vector is passed by value: code without AVX-512 would pass
 * one under another ABI, and GCC warns of that (-Wpsabi) even for calls
 * that are always inlined. */
#if defined(__SSE2__)
#define vsqrt_sse2(v) ((__typeof__(v))_mm_sqrt_pd((__m128d)(v)))
#else
#define vsqrt_sse2(v)                                                          \
	({                                                                     \
		__typeof__(v) r_ = (v);                                        \
		r_[0] = sqrt(r_[0]);                                           \
		r_[1] = sqrt(r_[1]);                                           \
		r_;                                                            \
	})
#endif
#if JS_SIMD_DISPATCH
#define vsqrt_avx2(v)	((__typeof__(v))_mm256_sqrt_pd((__m256d)(v)))
#define vsqrt_avx512(v) ((__typeof__(v))_mm512_sqrt_pd((__m512d)(v)))
#endif

/* ---- the build's own width, for code compiled once ----------------------- */

#else

#if defined(__AVX512F__)
#define W 8
#elif defined(__AVX__)
#define W 4
#else
#define W 2
#endif

typedef double vd __attribute__((vector_size(8 * W)));
typedef int64_t vl __attribute__((vector_size(8 * W)));

static inline __attribute__((always_inline)) vd vsqrt(vd a)
{
#if W == 8
	return (vd)_mm512_sqrt_pd((__m512d)a);
#elif W == 4
	return (vd)_mm256_sqrt_pd((__m256d)a);
#elif defined(__SSE2__)
	return (vd)_mm_sqrt_pd((__m128d)a);
#else
	vd r;
	for (int l = 0; l < W; l++)
		r[l] = sqrt(a[l]);
	return r;
#endif
}

static inline __attribute__((always_inline)) vd vload(const double *p)
{
	vd v;
	memcpy(&v, p, sizeof v);
	return v;
}
#endif

#endif
