#pragma once
// Run-time choice of the AVX-512 hot loops (HardSphere predictions, NeighbourList rebuilds). Each vector loop
// does the same IEEE operations in the same order as its scalar twin (the build forbids fused multiply-add
// contraction), so the choice changes speed only, never a trajectory.
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define RICOCHET_AVX512 1
#define RICOCHET_AVX512_TARGET __attribute__((target("avx512f,avx512vl")))
#endif

namespace ricochet {

inline bool processorHasAvx512() {
#ifdef RICOCHET_AVX512
    static const bool has = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
    return has;
#else
    return false;
#endif
}

}  // namespace ricochet
