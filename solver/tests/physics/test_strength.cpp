#include "r3d/physics/strength.hpp"

#include "r3d/physics/kinematics.hpp"
#include "r3d/testing/approx.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

using namespace r3d::physics;

namespace {
/// One element's data and a batch view on it.
struct One {
    double D[6]{}, W[3]{}, s[6]{}, eps_p = 0.0, T = 293.0, wp = 0.0;
    DeviatoricBatch batch() {
        DeviatoricBatch b;
        b.n = 1;
        for (int k = 0; k < 6; ++k) {
            b.D[k] = &D[k];
            b.s[k] = &s[k];
        }
        for (int k = 0; k < 3; ++k)
            b.W[k] = &W[k];
        b.eps_p = &eps_p;
        b.temperature = &T;
        b.plastic_work = &wp;
        return b;
    }
};

/// OFHC copper, Johnson & Cook 1983: A 90 MPa, B 292 MPa, n 0.31, C 0.025, m 1.09, Tm 1356 K.
const JohnsonCookParams kOfhcCu{.G = 4.6e10,
                                .A = 9e7,
                                .B = 2.92e8,
                                .n = 0.31,
                                .C = 0.025,
                                .m = 1.09,
                                .Tm = 1356,
                                .Tr = 293,
                                .eps_dot0 = 1.0};
} // namespace

TEST(Strength, ElasticSimpleShearGrowsAtTwoG) {
    const ElasticStrength el(2.6e10);
    One o;
    o.D[3] = 10.0; // D_xy, 1/s; no spin (pure shear)
    for (int i = 0; i < 100; ++i)
        el.update(o.batch(), 1e-7);
    EXPECT_TRUE(r3d::testing::Close(o.s[3], 2.0 * 2.6e10 * 10.0 * 1e-5, {.rel = 1e-12}));
    EXPECT_TRUE(r3d::testing::Close(o.s[0], 0.0, {.abs = 1e-6}));
}

// Objectivity of the Jaumann rate: a prestressed element spun by 90 degrees (W only, D = 0)
// must keep its stress invariants and carry the components over (s_xx <-> s_yy).
TEST(Strength, RigidRotationBy90DegreesKeepsInvariantsAndRotatesComponents) {
    const ElasticStrength el(2.6e10);
    One o;
    o.s[0] = 2e8, o.s[1] = -0.5e8, o.s[2] = -1.5e8, o.s[3] = 0.3e8;
    const double eq0 = von_mises(o.s);
    const double omega = 1e4; // rad/s about z
    o.W[0] = -omega;          // W_xy = -omega for a counter-clockwise rotation about z
    const int steps = 20000;
    const double dt = 0.5 * std::numbers::pi / omega / steps;
    for (int i = 0; i < steps; ++i)
        el.update(o.batch(), dt);
    EXPECT_TRUE(r3d::testing::Close(von_mises(o.s), eq0, {.rel = 1e-3}));
    // R = rotation by +90 deg about z: s'_xx = s_yy, s'_yy = s_xx, s'_xy = -s_xy.
    EXPECT_TRUE(r3d::testing::Close(o.s[0], -0.5e8, {.abs = 1e-3 * eq0}));
    EXPECT_TRUE(r3d::testing::Close(o.s[1], 2e8, {.abs = 1e-3 * eq0}));
    EXPECT_TRUE(r3d::testing::Close(o.s[3], -0.3e8, {.abs = 1e-3 * eq0}));
    EXPECT_TRUE(r3d::testing::Close(o.s[2], -1.5e8, {.abs = 1e-3 * eq0}));
}

TEST(Strength, PerfectlyPlasticReturnsToYieldAndBooksPlasticStrainAndWork) {
    const double G = 2.6e10, Y0 = 3e8;
    const PerfectlyPlasticStrength pp(G, Y0);
    One o;
    o.D[0] = -100.0; // uniaxial strain rate: D' = D (2/3, -1/3, -1/3)
    const double dt = 1e-7;
    double wp_total = 0.0;
    for (int i = 0; i < 1000; ++i) { // total strain 0.01, yield at Y0/(2G) = 0.00577
        pp.update(o.batch(), dt);
        wp_total += o.wp;
    }
    EXPECT_TRUE(r3d::testing::Close(von_mises(o.s), Y0, {.rel = 1e-12}));
    // s_xx - s_yy = -Y0 in uniaxial compression. Past yield s is constant, so D_p' = D' and
    // eps_p_dot = sqrt(2/3 D':D') = 2/3 |D_xx|: eps_p = 2/3 (eps_total - Y0/(2G)).
    const double eps_total = 100.0 * dt * 1000;
    EXPECT_TRUE(r3d::testing::Close(o.s[0] - o.s[1], -Y0, {.rel = 1e-12}));
    EXPECT_TRUE(
        r3d::testing::Close(o.eps_p, 2.0 / 3.0 * (eps_total - Y0 / (2.0 * G)), {.rel = 1e-9}));
    EXPECT_TRUE(r3d::testing::Close(wp_total, Y0 * o.eps_p, {.rel = 1e-12}));
}

TEST(Strength, JohnsonCookFlowStressAndConsistentReturn) {
    // OFHC copper, Johnson & Cook 1983: A 90 MPa, B 292 MPa, n 0.31, C 0.025, m 1.09, Tm 1356 K.
    const JohnsonCookStrength jc(kOfhcCu);
    EXPECT_TRUE(r3d::testing::Close(jc.flow_stress(0.0, 0.5, 293.0), 9e7, {.rel = 1e-14}));
    const double expected = (9e7 + 2.92e8 * std::pow(0.2, 0.31)) * (1 + 0.025 * std::log(1e3)) *
                            (1 - std::pow((600.0 - 293.0) / (1356.0 - 293.0), 1.09));
    EXPECT_TRUE(r3d::testing::Close(jc.flow_stress(0.2, 1e3, 600.0), expected, {.rel = 1e-14}));
    EXPECT_EQ(jc.flow_stress(0.2, 1e3, 1400.0), 0.0);

    One o;
    o.T = 400.0;
    o.D[3] = 2e3; // shear at 2000/s (eps_dot = 2/sqrt(3) * 2000)
    for (int i = 0; i < 200; ++i) {
        jc.update(o.batch(), 1e-6);
        EXPECT_GE(o.wp, 0.0);
    }
    ASSERT_GT(o.eps_p, 0.1);
    const double eps_dot = 2.0 / std::sqrt(3.0) * 2e3;
    EXPECT_TRUE(r3d::testing::Close(von_mises(o.s), jc.flow_stress(o.eps_p, eps_dot, 400.0),
                                    {.rel = 1e-10}));
}

TEST(Strength, JohnsonCookPlasticRateFormSolvesTheViscoplasticReturn) {
    // The viscoplastic form: at every plastic step the returned stress equals the flow stress at
    // the step's own plastic rate d/dt (the root of the return, not a rate fixed beforehand);
    // the quasi-static yield test means first yield at theta A, not at theta A R(total rate).
    JohnsonCookParams p = kOfhcCu;
    const JohnsonCookStrength total(p);
    p.plastic_rate = true;
    const JohnsonCookStrength plastic(p);
    One a, b;
    a.T = b.T = 400.0;
    a.D[3] = b.D[3] = 2e3;
    const double dt = 1e-8; // 1.8 MPa of elastic stress per step
    int first_yield_a = -1, first_yield_b = -1;
    for (int i = 0; i < 20000; ++i) {
        const double ep0 = b.eps_p;
        total.update(a.batch(), dt);
        plastic.update(b.batch(), dt);
        if (first_yield_a < 0 && a.eps_p > 0.0)
            first_yield_a = i;
        if (first_yield_b < 0 && b.eps_p > 0.0)
            first_yield_b = i;
        EXPECT_GE(b.wp, 0.0);
        const double d = b.eps_p - ep0;
        if (d > 0.0) {
            ASSERT_TRUE(r3d::testing::Close(
                von_mises(b.s), plastic.flow_stress(b.eps_p, d / dt, 400.0), {.rel = 1e-10}))
                << "step " << i;
        }
    }
    // Total-rate factor at 2309/s is 1.19: that form yields later than the quasi-static test.
    EXPECT_LT(first_yield_b, first_yield_a);
    // Once fully plastic the plastic rate tends to the total one, and the two forms agree to the
    // elastic part of the rate (small under hardening): here within 0.2 %.
    const double ratio = von_mises(b.s) / von_mises(a.s);
    std::printf("[ measured ] JC plastic/total-rate flow stress after eps_p %.3f: %.6f; first "
                "yield at steps %d / %d\n",
                b.eps_p, ratio, first_yield_b, first_yield_a);
    EXPECT_NEAR(ratio, 1.0, 2e-3);
}

// The return's Taylor-model Newton stops on its error bound (c2 s^2 <= 1e-14 d (3G + H0)) instead
// of a further confirming step: the returned stress must still sit on the yield surface to
// round-off for small returns (d/ep ~ 1e-8 to 0.1: the Taylor branch and beyond it).
// A stop 1e-8 short in d would leave 3G 1e-8 d ~ 7e-12 of the flow stress (d ~ 1e-6).
TEST(Strength, JohnsonCookSmallReturnsSitOnTheYieldSurfaceToRoundOff) {
    const JohnsonCookStrength jc(kOfhcCu);
    const double T = 450.0, dt = 1e-7;
    double worst = 0.0;
    for (const double ep : {0.01, 0.1, 0.5}) {
        for (const double rate : {1.0, 1e1, 1e2, 1e3, 1e4}) {
            One o;
            o.T = T;
            o.eps_p = ep;
            // An axial deviator at the flow stress of this rate; one step of the deviatoric
            // D = rate (1/2, 1/2, -1) (eps_dot = rate) pushes it over yield by 3G dt rate.
            const double eps_dot = rate;
            const double y = jc.flow_stress(ep, eps_dot, T);
            o.s[0] = o.s[1] = y / 3.0, o.s[2] = -2.0 * y / 3.0;
            o.D[0] = o.D[1] = 0.5 * rate, o.D[2] = -rate; // volume-preserving, eps_dot as above
            jc.update(o.batch(), dt);
            const double d = o.eps_p - ep;
            ASSERT_GT(d, 0.0) << ep << " " << rate;
            const double rel = std::fabs(von_mises(o.s) - jc.flow_stress(o.eps_p, eps_dot, T)) / y;
            // The Taylor branch (d <= ep/20) to round-off; beyond it the pow-based Newton keeps
            // its documented stop, a last step below 1e-12 d (a stress error up to 3G 1e-12 d).
            const bool taylor = d <= 0.05 * ep;
            if (taylor)
                worst = std::max(worst, rel);
            const double tol = 1e-14 + (taylor ? 0.0 : 3.0 * kOfhcCu.G * 1e-12 * d / y);
            EXPECT_LT(rel, tol) << "ep " << ep << " rate " << rate << " d/ep " << d / ep;
        }
    }
    std::printf("[ measured ] JC small returns (Taylor branch): worst |sigma_eq - sigma_y| / "
                "sigma_y = %.2e\n",
                worst);
}

// The block form of the Johnson-Cook update (compacted candidates and returns, lockstep Newton
// rounds in vector lanes) on 300 elements (four full blocks of 64 and a tail) mixing elastic
// steps, first yield (eps_p = 0), small returns from a hardened state (the Taylor start), large
// returns and hot elements:
// - each element gets what it gets alone to the return's own stop (a last Newton step below
//   1e-12 d): the vectorised loops' bodies and their scalar remainders round differently, so an
//   element's last bits depend on its place among the block's returns (measured below: up to
//   1.1e-12 of the plastic work; 0 with strength.cpp built with -fno-tree-vectorize). The blocks
//   are the mesh's element chunks, the same for any thread count, so runs stay bitwise reproducible
//   (the solver's 1- vs 2-thread and restart tests);
// - the memos change no bit (a second batch with them filled);
// - every plastic element ends on its yield surface.
TEST(Strength, JohnsonCookBatchMatchesEachElementAloneAndSitsOnTheYieldSurface) {
    const JohnsonCookStrength jc(kOfhcCu);
    constexpr std::size_t n = 300;
    const double dt = 1e-7;
    std::mt19937_64 gen(17);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<One> elems(n);
    for (std::size_t i = 0; i < n; ++i) {
        One& o = elems[i];
        const int kind = static_cast<int>(i % 5);
        o.eps_p = kind == 1 ? 0.0 : std::pow(10.0, -3.0 + 3.0 * u(gen)); // 1e-3 .. 1
        o.T = kind == 4 ? 800.0 + 400.0 * u(gen) : 293.0 + 200.0 * u(gen);
        const double rate = std::pow(10.0, 5.0 * u(gen)); // 1 .. 1e5 /s
        o.D[0] = o.D[1] = 0.5 * rate, o.D[2] = -rate;
        o.D[3] = 0.3 * rate * (u(gen) - 0.5);
        o.W[0] = 1e3 * (u(gen) - 0.5), o.W[2] = 1e3 * (u(gen) - 0.5);
        const double y = jc.flow_stress(o.eps_p, rate, o.T);
        // Elastic (0.5 y), at the surface (small return), or far beyond it (large return).
        const double over = kind == 0 ? 0.5 : (kind == 3 ? 1.0 + 0.2 * u(gen) : 1.0);
        const double sig = over * y + (kind == 3 ? 3.0 * kOfhcCu.G * 0.02 : 0.0);
        o.s[0] = o.s[1] = sig / 3.0, o.s[2] = -2.0 * sig / 3.0;
    }
    // The batch's arrays (SoA), set to the initial states by reset().
    std::vector<double> D[6], W[3], s[6], ep(n), T(n), wp(n), memo[4];
    for (auto* v : {&D[0], &D[1], &D[2], &D[3], &D[4], &D[5], &W[0], &W[1], &W[2], &s[0], &s[1],
                    &s[2], &s[3], &s[4], &s[5]})
        v->resize(n);
    for (auto& v : memo)
        v.assign(n, std::numeric_limits<double>::quiet_NaN());
    auto reset = [&] {
        for (std::size_t i = 0; i < n; ++i) {
            for (int k = 0; k < 6; ++k) {
                D[k][i] = elems[i].D[k];
                s[k][i] = elems[i].s[k];
            }
            for (int k = 0; k < 3; ++k)
                W[k][i] = elems[i].W[k];
            ep[i] = elems[i].eps_p;
            T[i] = elems[i].T;
        }
    };
    DeviatoricBatch b;
    b.n = n;
    for (int k = 0; k < 6; ++k) {
        b.D[k] = D[k].data();
        b.s[k] = s[k].data();
    }
    for (int k = 0; k < 3; ++k)
        b.W[k] = W[k].data();
    b.eps_p = ep.data();
    b.temperature = T.data();
    b.plastic_work = wp.data();

    reset();
    jc.update(b, dt); // without memos
    std::size_t plastic = 0, large = 0;
    double worst_yield = 0.0, worst_alone = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        One o = elems[i];
        jc.update(o.batch(), dt); // alone
        const double sv[6] = {s[0][i], s[1][i], s[2][i], s[3][i], s[4][i], s[5][i]};
        const double eq = von_mises(sv);
        const double d = ep[i] - elems[i].eps_p;
        // Against the element alone, within what the return's stop leaves of d: each of the two
        // solves stops within tol = 1e-12 d + 1e-15 eq / 3G of the root, so their d differ by
        // <= 2 tol, the stresses (s scaled by 1 - 3G d / eq) by <= 3G 2 tol, the plastic work
        // (sigma_y d) by <= eq 2 tol; plus round-off.
        const double dd_tol = 2.0 * (1e-12 * d + 1e-15 * eq / (3.0 * kOfhcCu.G));
        for (int k = 0; k < 6; ++k)
            EXPECT_LE(std::fabs(o.s[k] - s[k][i]), 3.0 * kOfhcCu.G * dd_tol + 1e-14 * eq) << i;
        EXPECT_LE(std::fabs(o.eps_p - ep[i]), dd_tol + 2e-16 * ep[i]) << i;
        EXPECT_LE(std::fabs(o.wp - wp[i]), eq * dd_tol + 1e-14 * wp[i]) << i;
        if (wp[i] > 0.0)
            worst_alone = std::max(worst_alone, std::fabs(o.wp - wp[i]) / wp[i]);
        if (d > 0.0) {
            ++plastic;
            large += d > 0.05 * elems[i].eps_p;
            const double tr3 = (D[0][i] + D[1][i] + D[2][i]) / 3.0;
            const double dd[6] = {D[0][i] - tr3, D[1][i] - tr3, D[2][i] - tr3,
                                  D[3][i],       D[4][i],       D[5][i]};
            const double rate = std::sqrt(2.0 / 3.0 * ddot6(dd, dd));
            const double y = jc.flow_stress(ep[i], rate, T[i]);
            worst_yield = std::max(worst_yield, std::fabs(eq - y) / y);
        }
    }
    EXPECT_GT(plastic, n / 2) << "the mix must return most elements";
    EXPECT_GT(large, n / 10) << "and some of them beyond the Taylor branch";
    // The pow-based Newton's documented stop: a last step below 1e-12 d, a stress error up to
    // 3G 1e-12 d, below 1e-9 of the flow stress for these d (<= ~1).
    EXPECT_LT(worst_yield, 1e-9);
    std::printf(
        "[ measured ] JC batch: %zu of %zu plastic (%zu beyond the Taylor branch), worst "
        "|sigma_eq - sigma_y| / sigma_y = %.2e, worst relative difference of the plastic work "
        "from the element alone %.2e\n",
        plastic, n, large, worst_yield, worst_alone);

    // The same batch again with the memos, filled by a first step from the same states: the bits
    // of the run without them.
    const std::vector<double> s0 = s[0], s3 = s[3], ep_ref = ep, wp_ref = wp;
    for (int k = 0; k < 4; ++k)
        b.memo[k] = memo[k].data();
    reset();
    jc.update(b, dt); // fills the memos (keyed on the initial eps_p and T)
    reset();
    jc.update(b, dt); // memo hits for every element
    auto same = [](double a, double c) { return std::memcmp(&a, &c, sizeof a) == 0; };
    for (std::size_t i = 0; i < n; ++i) {
        ASSERT_TRUE(same(ep[i], ep_ref[i])) << i;
        ASSERT_TRUE(same(wp[i], wp_ref[i])) << i;
        ASSERT_TRUE(same(s[0][i], s0[i])) << i;
        ASSERT_TRUE(same(s[3][i], s3[i])) << i;
    }
}
