// EVA_ALSO_FOR_AVX2: compiles a function twice, for the baseline x86-64
// instruction set and for AVX2, and lets the loader pick the one the CPU
// runs (GCC's target_clones, resolved once through an ifunc). The binary
// still runs on any x86-64; on AVX2 machines its loops are twice as wide.
//
// Only for loops whose results do not depend on the vector width: the same
// scalar operations on each element, no reductions reordered across lanes
// and no contraction into FMA (AVX2 alone does not enable FMA). Elsewhere,
// and with compilers other than GCC on x86-64, it expands to nothing.
#pragma once

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define EVA_ALSO_FOR_AVX2 __attribute__((target_clones("avx2", "default")))
#else
#define EVA_ALSO_FOR_AVX2
#endif
