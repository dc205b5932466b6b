#pragma once
// Batched elementary functions for the cycle's material models.

#include <cstddef>

namespace r3d::physics {

/// out[i] = x[i]^y for i < n (x[i] > 0 finite, y finite), by glibc's vector pow (libmvec) in
/// lanes of the widest instruction set the build targets: 8 doubles with AVX-512, 4 with AVX2,
/// 2 with SSE2 (a portable x86-64 build); std::pow elsewhere. Every value is the same function of
/// (x[i], y) whatever n and i are (a lane never sees its neighbours; a partly filled vector is
/// padded with 1), so a memo of it is reproducible, e.g. after a restart. Worst error against x87
/// powl, measured standalone (2026-12-14): 0.983-0.996 ulp for each of the SSE2, AVX2 and AVX-512
/// variants on the 20 000 log-uniform x in (1e-6, 10) of tests/physics/test_vector_math.cpp with
/// y = 0.31, 1.09, 0.5, 2.3 (scalar pow 0.503-0.504), which asserts <= 1 ulp; ~4 ns instead of
/// ~15 ns per value with AVX-512 (benchmarks/RESULTS.md, branch vec9).
void pow_batch(const double* x, double y, double* out, std::size_t n);

/// out[i] = ln x[i] for i < n (x[i] > 0 finite), by libmvec's vector log in the same lanes and
/// with the same guarantees of reproducibility as pow_batch; its error bound is asserted in
/// tests/physics/test_vector_math.cpp.
void log_batch(const double* x, double* out, std::size_t n);

} // namespace r3d::physics
