// EVA_ALSO_FOR_AVX2: compiles a function twice, for the baseline x86-64
// instruction set and for AVX2, and lets the loader pick the one the CPU
// runs (GCC's target_clones, resolved once through an ifunc). The binary
// still runs on any x86-64; on AVX2 machines its loops are twice as wide.
//
// Only for loops whose results do not depend on the vector width: the same
// scalar operations on each element, no reductions reordered across lanes
// and no contraction into FMA (AVX2 alone does not enable FMA). Elsewhere,
// with compilers other than GCC on x86-64, and with EVA_NO_AVX2_CLONES
// defined (CMake: -DEVA_AVX2_CLONES=OFF, which the sanitizer suite uses to
// test the baseline code), it expands to nothing. EVA_AVX2_CLONES_ON says
// which (1 or 0), for code that picks a vector width by the CPU it runs on.
#pragma once

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    !defined(EVA_NO_AVX2_CLONES)
#define EVA_ALSO_FOR_AVX2 __attribute__((target_clones("avx2", "default")))
#define EVA_AVX2_CLONES_ON 1
#else
#define EVA_ALSO_FOR_AVX2
#define EVA_AVX2_CLONES_ON 0
#endif
