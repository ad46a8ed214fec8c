/* cg_impl.h -- lib/cg/cg.c's internal switches (for tests/test-cg.c). */
#ifndef GRANUM_CG_IMPL_H
#define GRANUM_CG_IMPL_H

/* 2 (the default): the deposit kernels run their AVX-512 paths when the
 * processor has AVX-512 F and DQ, else their AVX2 paths when it has AVX2
 * (__builtin_cpu_supports); 1: the AVX2 paths at most; 0: the SSE2 and
 * scalar paths only.  All give the same bits (tests/test-cg.c). */
extern int gni_cg_simd;

#endif
