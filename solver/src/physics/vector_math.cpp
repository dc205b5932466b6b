#include "r3d/physics/vector_math.hpp"

#include <cmath>

#if defined(__x86_64__)
#include <immintrin.h>
// glibc's libmvec (linked through libm's linker script), the vector ABI names of pow:
// _ZGV<isa>N<lanes>vv_pow with isa b = SSE2, d = AVX2, e = AVX-512.
extern "C" {
#if defined(__AVX512F__)
__m512d _ZGVeN8vv_pow(__m512d, __m512d);
#elif defined(__AVX2__)
__m256d _ZGVdN4vv_pow(__m256d, __m256d);
#else
__m128d _ZGVbN2vv_pow(__m128d, __m128d);
#endif
}
#endif

namespace r3d::physics {

void pow_batch(const double* x, double y, double* out, std::size_t n) {
#if defined(__x86_64__) && defined(__AVX512F__)
    constexpr std::size_t kLanes = 8;
    const __m512d vy = _mm512_set1_pd(y);
    auto lanes = [&](const double* in, double* o) {
        _mm512_storeu_pd(o, _ZGVeN8vv_pow(_mm512_loadu_pd(in), vy));
    };
#elif defined(__x86_64__) && defined(__AVX2__)
    constexpr std::size_t kLanes = 4;
    const __m256d vy = _mm256_set1_pd(y);
    auto lanes = [&](const double* in, double* o) {
        _mm256_storeu_pd(o, _ZGVdN4vv_pow(_mm256_loadu_pd(in), vy));
    };
#elif defined(__x86_64__)
    constexpr std::size_t kLanes = 2;
    const __m128d vy = _mm_set1_pd(y);
    auto lanes = [&](const double* in, double* o) {
        _mm_storeu_pd(o, _ZGVbN2vv_pow(_mm_loadu_pd(in), vy));
    };
#else
    constexpr std::size_t kLanes = 1;
    auto lanes = [&](const double* in, double* o) { *o = std::pow(*in, y); };
#endif
    std::size_t i = 0;
    for (; i + kLanes <= n; i += kLanes)
        lanes(x + i, out + i);
    if (i < n) {
        double in[kLanes], o[kLanes];
        for (std::size_t k = 0; k < kLanes; ++k)
            in[k] = i + k < n ? x[i + k] : 1.0;
        lanes(in, o);
        for (std::size_t k = 0; i + k < n; ++k)
            out[i + k] = o[k];
    }
}

} // namespace r3d::physics
