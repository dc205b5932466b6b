#include "r3d/physics/vector_math.hpp"

#include <cmath>

#if defined(__x86_64__)
#include <immintrin.h>
// glibc's libmvec (linked through libm's linker script), the vector ABI names of pow and log:
// _ZGV<isa>N<lanes><args>_<name> with isa b = SSE2, d = AVX2, e = AVX-512, one v per argument.
extern "C" {
#if defined(__AVX512F__)
__m512d _ZGVeN8vv_pow(__m512d, __m512d);
__m512d _ZGVeN8v_log(__m512d);
#elif defined(__AVX2__)
__m256d _ZGVdN4vv_pow(__m256d, __m256d);
__m256d _ZGVdN4v_log(__m256d);
#else
__m128d _ZGVbN2vv_pow(__m128d, __m128d);
__m128d _ZGVbN2v_log(__m128d);
#endif
}
#endif

namespace r3d::physics {
namespace {

// The widest instruction set the build targets: its vector type, lane count and intrinsics.
#if defined(__x86_64__) && defined(__AVX512F__)
constexpr std::size_t kLanes = 8;
using Vec = __m512d;
#define R3D_VM_LOADU _mm512_loadu_pd
#define R3D_VM_STOREU _mm512_storeu_pd
#define R3D_VM_SET1 _mm512_set1_pd
#define R3D_VM_POW _ZGVeN8vv_pow
#define R3D_VM_LOG _ZGVeN8v_log
#elif defined(__x86_64__) && defined(__AVX2__)
constexpr std::size_t kLanes = 4;
using Vec = __m256d;
#define R3D_VM_LOADU _mm256_loadu_pd
#define R3D_VM_STOREU _mm256_storeu_pd
#define R3D_VM_SET1 _mm256_set1_pd
#define R3D_VM_POW _ZGVdN4vv_pow
#define R3D_VM_LOG _ZGVdN4v_log
#elif defined(__x86_64__)
constexpr std::size_t kLanes = 2;
using Vec = __m128d;
#define R3D_VM_LOADU _mm_loadu_pd
#define R3D_VM_STOREU _mm_storeu_pd
#define R3D_VM_SET1 _mm_set1_pd
#define R3D_VM_POW _ZGVbN2vv_pow
#define R3D_VM_LOG _ZGVbN2v_log
#endif

#if defined(__x86_64__)
inline Vec load(const double* p) {
    return R3D_VM_LOADU(p);
}
inline void store(double* p, Vec v) {
    R3D_VM_STOREU(p, v);
}
inline Vec broadcast(double y) {
    return R3D_VM_SET1(y);
}
inline Vec vpow(Vec x, Vec y) {
    return R3D_VM_POW(x, y);
}
inline Vec vlog(Vec x) {
    return R3D_VM_LOG(x);
}
#else
constexpr std::size_t kLanes = 1;
using Vec = double;
inline Vec load(const double* p) {
    return *p;
}
inline void store(double* p, Vec v) {
    *p = v;
}
inline Vec broadcast(double y) {
    return y;
}
inline Vec vpow(Vec x, Vec y) {
    return std::pow(x, y);
}
inline Vec vlog(Vec x) {
    return std::log(x);
}
#endif

/// out[i] = f(x[i]) in whole vectors of kLanes, the last one padded with 1.
template <class F>
void in_lanes(const double* x, double* out, std::size_t n, F f) {
    std::size_t i = 0;
    for (; i + kLanes <= n; i += kLanes)
        store(out + i, f(load(x + i)));
    if (i < n) {
        double in[kLanes], o[kLanes];
        for (std::size_t k = 0; k < kLanes; ++k)
            in[k] = i + k < n ? x[i + k] : 1.0;
        store(o, f(load(in)));
        for (std::size_t k = 0; i + k < n; ++k)
            out[i + k] = o[k];
    }
}

} // namespace

void pow_batch(const double* x, double y, double* out, std::size_t n) {
    const Vec vy = broadcast(y);
    in_lanes(x, out, n, [&](Vec v) { return vpow(v, vy); });
}

void log_batch(const double* x, double* out, std::size_t n) {
    in_lanes(x, out, n, [](Vec v) { return vlog(v); });
}

} // namespace r3d::physics
