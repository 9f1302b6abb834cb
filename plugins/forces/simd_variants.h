/* simd_variants.h - includes the kernel header named by JS_SIMD_KERNEL
 * once per instruction set, each copy under its `#pragma GCC target` and
 * with the macros the kernel headers expect:
 *   KNAME(x)  the name of x in this variant (x_sse2, x_avx2, x_avx512)
 *   KW        the doubles of one register of the variant (2, 4 or 8)
 *   KSQRT(v)  the packed sqrt of one such register,
 *   KRINV3(v)  (AVX2 only) x^(-3/2) without a division or a square root
 *             (simd.h), to a few ulp: a kernel that uses it gives other
 *             bits in that variant than in the others.
 *   KFMA(a, b, c), KFNMA(a, b, c)  (AVX2 only, built with FMA) a b + c and
 *             c - a b with one rounding; kernels fall back to the product
 *             and the sum where they are not defined.
 * The portable variant is the x86-64 baseline (SSE2), or plain C elsewhere;
 * the others exist only where JS_SIMD_DISPATCH (simd.h) is set. The caller
 * defines JS_SIMD_KERNEL (a quoted header name) and includes this file
 * after simd.h and after the types its kernel uses. No include guard:
 * each kernel includes it once. */
#ifndef JS_SIMD_KERNEL
#error "define JS_SIMD_KERNEL before including simd_variants.h"
#endif

#define KNAME(x) x##_sse2
#define KW	 2
#define KSQRT	 vsqrt_sse2
#include JS_SIMD_KERNEL
#undef KNAME
#undef KW
#undef KSQRT

#if JS_SIMD_DISPATCH
#pragma GCC push_options
#pragma GCC target("avx2,fma")
#define KNAME(x) x##_avx2
#define KW	 4
#define KSQRT	 vsqrt_avx2
#define KRINV3	 vrinv3_avx2
#define KFMA(a, b, c)                                                          \
	((__typeof__(a))_mm256_fmadd_pd((__m256d)(a), (__m256d)(b),            \
					(__m256d)(c)))
#define KFNMA(a, b, c)                                                         \
	((__typeof__(a))_mm256_fnmadd_pd((__m256d)(a), (__m256d)(b),           \
					 (__m256d)(c)))
#include JS_SIMD_KERNEL
#undef KNAME
#undef KW
#undef KSQRT
#undef KRINV3
#undef KFMA
#undef KFNMA
#pragma GCC pop_options

#pragma GCC push_options
#pragma GCC target("avx512f")
#define KNAME(x) x##_avx512
#define KW	 8
#define KSQRT	 vsqrt_avx512
#include JS_SIMD_KERNEL
#undef KNAME
#undef KW
#undef KSQRT
#pragma GCC pop_options
#endif

#undef JS_SIMD_KERNEL
