#include "r3d/physics/vector_math.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

namespace {

using r3d::physics::pow_batch;

/// |a - r| in units of the last place of r (r rounded to double).
double ulps(double a, long double r) {
    const double rd = static_cast<double>(r);
    const double ulp = std::nextafter(rd, INFINITY) - rd;
    return static_cast<double>(std::fabs(static_cast<long double>(a) - r) /
                               static_cast<long double>(ulp));
}

bool same_bits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

} // namespace

// The accuracy the Johnson-Cook model relies on: within 1 ulp of x87 powl (64-bit mantissa) for
// the hardening exponent of OFHC copper (n = 0.31) and its thermal exponent (m = 1.09), over
// plastic strains and homologous temperatures from 1e-6 to 1 and beyond (eps_p up to 10).
TEST(VectorMath, PowBatchIsWithinOneUlpOfLongDoublePow) {
    std::mt19937_64 gen(7);
    std::uniform_real_distribution<double> logx(-6.0, 1.0);
    std::vector<double> x(20000), out(x.size());
    for (auto& v : x)
        v = std::pow(10.0, logx(gen));
    for (const double y : {0.31, 1.09, 0.5, 2.3}) {
        pow_batch(x.data(), y, out.data(), x.size());
        double worst = 0.0;
        for (std::size_t i = 0; i < x.size(); ++i)
            worst = std::max(worst, ulps(out[i], std::pow(static_cast<long double>(x[i]),
                                                          static_cast<long double>(y))));
        EXPECT_LE(worst, 1.0) << "y = " << y;
    }
    // Exact cases.
    const double xs[3] = {1.0, 4.0, 0.25};
    double o[3];
    pow_batch(xs, 0.5, o, 3);
    EXPECT_EQ(o[0], 1.0);
    EXPECT_EQ(o[1], 2.0);
    EXPECT_EQ(o[2], 0.5);
}

// A value never depends on its position in the batch, on the batch's length (full vectors and
// the padded tail) or on its neighbours: the Johnson-Cook memo of eps_p^n, filled in a batch
// during a run, is recomputed alone after a restart and must be the same bits.
TEST(VectorMath, PowBatchValueDependsOnlyOnItsArgument) {
    std::mt19937_64 gen(11);
    std::uniform_real_distribution<double> u(1e-5, 2.0);
    std::vector<double> x(37);
    for (auto& v : x)
        v = u(gen);
    std::vector<double> ref(x.size());
    for (std::size_t i = 0; i < x.size(); ++i)
        pow_batch(&x[i], 0.31, &ref[i], 1); // alone in its vector
    for (std::size_t len = 1; len <= x.size(); ++len) {
        std::vector<double> out(len);
        pow_batch(x.data(), 0.31, out.data(), len);
        for (std::size_t i = 0; i < len; ++i)
            ASSERT_TRUE(same_bits(out[i], ref[i])) << "len " << len << " i " << i;
    }
    std::vector<double> rev(x.rbegin(), x.rend()), out(x.size());
    pow_batch(rev.data(), 0.31, out.data(), rev.size());
    for (std::size_t i = 0; i < x.size(); ++i)
        EXPECT_TRUE(same_bits(out[x.size() - 1 - i], ref[i])) << i;
}

// log_batch as the Johnson-Cook rate factor uses it: ln of the squared rate ratio, from 1 (no
// rate effect) to 1e16 ((1e8 / s)^2). The bound is the one measured, asserted; ln 1 is exactly
// 0 (the factor 1 of a ratio at the reference rate), and a value depends only on its argument.
// Measured with AVX-512 (2026-12-15): worst 1.312 ulp; asserted <= 2 ulp.
// In the rate factor 1 + C/2 ln(ratio^2), 2 ulp of the log is below 1e-17 of the flow stress.
TEST(VectorMath, LogBatchIsWithinTwoUlpOfLongDoubleLogAndPositionFree) {
    std::mt19937_64 gen(13);
    std::uniform_real_distribution<double> logx(0.0, 16.0);
    std::vector<double> x(20000), out(x.size());
    for (auto& v : x)
        v = std::pow(10.0, logx(gen));
    x[0] = 1.0;
    r3d::physics::log_batch(x.data(), out.data(), x.size());
    EXPECT_EQ(out[0], 0.0);
    double worst = 0.0;
    for (std::size_t i = 1; i < x.size(); ++i)
        worst = std::max(worst, ulps(out[i], std::log(static_cast<long double>(x[i]))));
    EXPECT_LE(worst, 2.0);
    std::printf("log_batch: worst %.3f ulp over %zu values\n", worst, x.size() - 1);
    for (std::size_t len : {std::size_t{1}, std::size_t{3}, std::size_t{9}, std::size_t{17}}) {
        std::vector<double> o(len);
        r3d::physics::log_batch(x.data() + 5, o.data(), len);
        for (std::size_t i = 0; i < len; ++i)
            ASSERT_TRUE(same_bits(o[i], out[5 + i])) << "len " << len << " i " << i;
    }
}
