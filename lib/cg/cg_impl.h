/* cg_impl.h -- lib/cg/cg.c's internal switches (for tests/test-cg.c). */
#ifndef GRANUM_CG_IMPL_H
#define GRANUM_CG_IMPL_H

/* 1 (the default): the deposit kernels run their AVX2 paths when the
 * processor has AVX2 (asked once, __builtin_cpu_supports); 0: the SSE2
 * and scalar paths only.  Both give the same bits (tests/test-cg.c). */
extern int gni_cg_simd;

#endif
