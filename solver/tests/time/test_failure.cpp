// Failure criteria, element-to-particle conversion (mass, momentum, energy), DEM particles.
#include "../support/materials.hpp"
#include "r3d/contact/particle_contact.hpp"
#include "r3d/contact/surface.hpp"
#include "r3d/mesh/box.hpp"
#include "r3d/physics/failure.hpp"
#include "r3d/time/particles.hpp"
#include "r3d/time/solver.hpp"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>

using namespace r3d;

namespace {

/// A plastic Al block at `v` onto a rigid wall (optionally none), failing by plastic strain.
time::Model failing_block(double eps_limit, bool wall, std::array<double, 3> v,
                          std::array<double, 3> w, double stiffness = 0.0, int cells = 4) {
    time::Model m;
    auto mat = test::plastic_al();
    mat.failure.enabled = true;
    mat.failure.plastic_strain = eps_limit;
    m.materials.push_back(mat);
    m.add_body(
        "block",
        mesh::make_box(
            {.origin = {0, 0, 1e-4}, .size = {0.01, 0.01, 0.005}, .cells = {cells, cells, cells}}),
        0, v, w);
    if (wall)
        m.walls.push_back({.point = {0, 0, 0}, .normal = {0, 0, 1}, .friction = 0.2});
    m.particles.stiffness = stiffness;
    m.particles.restitution = 0.5;
    m.particles.friction = 0.3;
    return m;
}

/// A plastic Al plate at 1500 m/s onto a rigid wall that fragments: plastic strain 0.01 or
/// spall at 0.1 GPa, particles with a spring-dashpot of 1e7 N/m.
time::Model fragmenting_plate(std::array<double, 3> size, std::array<int, 3> cells) {
    time::Model m;
    auto mat = test::plastic_al();
    mat.failure.enabled = true;
    mat.failure.plastic_strain = 0.01;
    mat.failure.p_spall = 1e8;
    m.materials.push_back(mat);
    m.add_body("plate", mesh::make_box({.origin = {0, 0, 1e-5}, .size = size, .cells = cells}), 0,
               {0, 0, -1500});
    m.walls.push_back({.point = {0, 0, 0}, .normal = {0, 0, 1}});
    m.particles.stiffness = 1e7;
    m.particles.restitution = 0.5;
    m.particles.friction = 0.3;
    return m;
}

} // namespace

TEST(Failure, MaxPrincipalMatchesEigenSolver) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1e9, 1e9);
    double worst = 0.0;
    for (int t = 0; t < 10000; ++t) {
        double s[6];
        for (double& x : s)
            x = u(rng);
        Eigen::Matrix3d A;
        A << s[0], s[3], s[5], s[3], s[1], s[4], s[5], s[4], s[2];
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(A);
        worst = std::max(worst, std::fabs(physics::max_principal(s) - es.eigenvalues()(2)) / 1e9);
    }
    std::printf("[ measured ] max principal vs Eigen, 1e4 random tensors: worst %.2e of 1 GPa\n",
                worst);
    EXPECT_LT(worst, 1e-9);
}

TEST(Failure, CriteriaTriggerAtTheirThresholds) {
    physics::FailureParams f;
    f.enabled = true;
    f.p_spall = 1.0e9;
    physics::FailureInput in;
    double D = 0.0, tb = 0.0;
    in.P = -0.999e9;
    EXPECT_EQ(physics::evaluate_failure(f, in, D, tb), physics::kNotFailed);
    in.P = -1.001e9;
    EXPECT_EQ(physics::evaluate_failure(f, in, D, tb), physics::kSpall);
    // Tuler-Butcher: constant sigma_1 = sigma0 + 1e8 Pa, lambda 2, K = 1e16 * 1e-6 Pa^2 s: fails
    // after 1 us, i.e. at step 100 of 10 ns (floating-point sum: 100 or 101).
    physics::FailureParams g;
    g.enabled = true;
    g.tuler_butcher = true;
    g.tb_sigma0 = 5e8;
    g.tb_lambda = 2.0;
    g.tb_K = 1e16 * 1e-6;
    in = {};
    in.P = -6e8; // sigma_1 = 6e8 (s = 0)
    in.dt = 1e-8;
    D = tb = 0.0;
    int steps = 0;
    while (physics::evaluate_failure(g, in, D, tb) == physics::kNotFailed && steps < 1000)
        ++steps;
    std::printf("[ measured ] Tuler-Butcher: failed at step %d (1 us / 10 ns = 100)\n", steps + 1);
    EXPECT_NEAR(steps + 1, 100, 1);
    // Johnson-Cook damage, OFHC Cu D1..D5 (Johnson & Cook 1985): eps_f at triaxiality 1/3,
    // quasi-static, room temperature = 0.54 + 4.89 exp(-3.03/3).
    physics::FailureParams j;
    j.enabled = true;
    j.johnson_cook = true;
    j.D1 = 0.54, j.D2 = 4.89, j.D3 = -3.03, j.D4 = 0.014, j.D5 = 1.12;
    j.jc_Tr = 294, j.jc_Tm = 1356;
    const double ef = physics::jc_fracture_strain(j, 1.0 / 3.0, 1.0, 294.0);
    EXPECT_NEAR(ef, 0.54 + 4.89 * std::exp(-1.01), 1e-12);
    // Uniaxial tension (s = (2/3, -1/3, -1/3) Y, P = -Y/3): D reaches 1 after eps_f of strain.
    in = {};
    in.s[0] = 2e8 / 1.5 * 1.0, in.s[1] = in.s[2] = -0.5 * in.s[0];
    const double seq = 1.5 * in.s[0];
    in.P = -seq / 3.0;
    in.d_eps_p = ef / 50.0;
    in.T = 294.0;
    D = tb = 0.0;
    steps = 0;
    while (physics::evaluate_failure(j, in, D, tb) == physics::kNotFailed && steps < 1000)
        ++steps;
    EXPECT_NEAR(steps + 1, 50, 1);
    // Brittle: principal stress.
    physics::FailureParams b;
    b.enabled = true;
    b.principal_stress = 3e8;
    in = {};
    in.s[3] = 2.9e8; // pure shear: sigma_1 = 2.9e8
    EXPECT_EQ(physics::evaluate_failure(b, in, D, tb), physics::kNotFailed);
    in.s[3] = 3.1e8;
    EXPECT_EQ(physics::evaluate_failure(b, in, D, tb), physics::kPrincipalStress);
}

// A spinning block in free flight (no wall): centrifugal tension makes the plastic strain grow
// and elements convert. Every step conserves mass and momentum to round-off, and the energy
// balance does not move at the steps that convert beyond what ordinary steps do.
TEST(Failure, ConversionConservesMassMomentumAndEnergy) {
    // Free flight, 300 m/s impact-like compression replaced by a wall first, then removed? Keep
    // it simple: a wall impact (momentum not conserved then), so two runs: free spin for momentum,
    // wall impact for the energy with walls.
    for (int with_wall = 0; with_wall < 2; ++with_wall) {
        time::Solver S(with_wall ? failing_block(0.05, true, {20, -10, -300}, {0, 0, 2000}, 1e7)
                                 : failing_block(0.02, false, {20, -10, -30}, {0, 0, 2.0e5}, 1e7));
        const double m0 = S.total_mass();
        double p0[3];
        S.total_momentum(p0);
        const double pscale = m0 * 300.0;
        double worst_dm = 0.0, worst_dp = 0.0, worst_conv_jump = 0.0, worst_plain_jump = 0.0,
               worst_err = 0.0;
        auto prev = S.energies();
        std::int64_t failed_prev = 0;
        const auto ne = static_cast<double>(S.elements().mass.size());
        for (int n = 0; n < 4000 && static_cast<double>(S.failed_elements()) < 0.5 * ne; ++n) {
            S.step();
            const auto en = S.energies();
            worst_dm = std::max(worst_dm, std::fabs(S.total_mass() - m0) / m0);
            if (!with_wall) {
                double p[3];
                S.total_momentum(p);
                for (int k = 0; k < 3; ++k)
                    worst_dp = std::max(worst_dp, std::fabs(p[k] - p0[k]) / pscale);
            }
            const double jump = std::fabs(en.total_error_rel - prev.total_error_rel);
            if (S.failed_elements() > failed_prev)
                worst_conv_jump = std::max(worst_conv_jump, jump);
            else
                worst_plain_jump = std::max(worst_plain_jump, jump);
            worst_err = std::max(worst_err, std::fabs(en.total_error_rel));
            failed_prev = S.failed_elements();
            prev = en;
        }
        const auto en = S.energies();
        std::printf("[ measured ] %s: %lld of %.0f elements converted in %lld cycles; mass %.1e, "
                    "momentum %.1e; energy error worst %.2e, final %.2e (converted %.3e J of "
                    "E0-scale %.3e J); largest step change at conversions %.2e, otherwise %.2e\n",
                    with_wall ? "wall impact" : "free spin",
                    static_cast<long long>(S.failed_elements()), ne,
                    static_cast<long long>(S.cycle()), worst_dm, worst_dp, worst_err,
                    en.total_error_rel, en.converted, en.kinetic + en.internal, worst_conv_jump,
                    worst_plain_jump);
        EXPECT_GE(static_cast<double>(S.failed_elements()), 0.1 * ne);
        EXPECT_LT(worst_dm, 1e-13);
        EXPECT_LT(worst_dp, 1e-12);
        EXPECT_LT(worst_err, 1e-12); // half-level balance with conversion: round-off
        EXPECT_GT(en.converted, 0.0);
        EXPECT_EQ(en.particles, S.failed_elements());
    }
}

// Two equal spheres head-on: the spring-dashpot law returns -e times the approach speed, and
// with e = 1 the kinetic energy.
TEST(Particles, HeadOnCollisionRestitution) {
    for (double e : {1.0, 0.5, 0.2}) {
        time::ParticleSystem P;
        P.reserve(2);
        const double m = 1e-3, r = 1e-3;
        P.add(-1.5e-3, 0, 0, 10.0, 0, 0, m, r, 0.0, 0, 0);
        P.add(1.5e-3, 0, 0, -10.0, 0, 0, m, r, 0.0, 0, 1);
        contact::DemParams p{.stiffness = 1e6, .restitution = e, .friction = 0.0};
        const double dt = 0.02 * P.stable_dt(p);
        double work = 0.0;
        for (int n = 0; n < 200000; ++n)
            work += P.step(dt, dt, (n + 1) * dt, {}, p);
        const auto& s = P.state();
        const double ratio = (s.vx[1] - s.vx[0]) / 20.0;
        const double k = P.kinetic();
        std::printf("[ measured ] head-on e = %.1f: rebound ratio %.5f; K_end/K0 %.5f (e^2 = "
                    "%.4f); K_end - K0 - W = %.1e J\n",
                    e, ratio, k / 0.1, e * e, k - 0.1 - work);
        EXPECT_NEAR(ratio, e, 0.01 * e);
        EXPECT_NEAR(s.vx[0] + s.vx[1], 0.0, 1e-12);
        EXPECT_NEAR(k - 0.1 - work, 0.0, 1e-12);
    }
}

// Oblique impact on a rigid wall with friction: Coulomb caps the tangential impulse at mu times
// the normal impulse; with restitution e the normal speed returns as e v_n.
TEST(Particles, ObliqueWallImpactWithFriction) {
    time::ParticleSystem P;
    P.reserve(1);
    const double m = 1e-3, r = 1e-3;
    P.add(0, 0, 2e-3, 5.0, 0, -10.0, m, r, 0.0, 0, 0);
    contact::DemParams p{.stiffness = 1e6, .restitution = 0.5, .friction = 0.0};
    std::vector<contact::RigidWall> walls{
        {.point = {0, 0, 0}, .normal = {0, 0, 1}, .friction = 0.1}};
    const double dt = 0.02 * P.stable_dt(p);
    for (int n = 0; n < 100000; ++n)
        P.step(dt, dt, (n + 1) * dt, walls, p);
    const auto& s = P.state();
    // Net normal impulse m (1 + e) 10; tangential loss mu of it / m = 0.1 * 15 = 1.5 m/s. Friction
    // acts on the compressive part of F_n only, which exceeds the net impulse by the attractive
    // tail of the damped spring (a few %): hence the tolerance 0.06 m/s.
    std::printf("[ measured ] oblique wall impact: v_n out %.4f (5.0), v_t %.4f (5 - 1.5 = 3.5)\n",
                s.vz[0], s.vx[0]);
    EXPECT_NEAR(s.vz[0], 5.0, 0.05);
    EXPECT_NEAR(s.vx[0], 3.5, 0.06);
}

// The cell-list gather finds exactly the forces of an O(N^2) loop over all pairs.
TEST(Particles, CellListMatchesBruteForce) {
    time::ParticleSystem P;
    const int n = 3000;
    P.reserve(n);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 0.02), v(-5.0, 5.0), rr(0.3e-3, 0.6e-3);
    for (int i = 0; i < n; ++i)
        P.add(u(rng) - 0.01, u(rng), u(rng), v(rng), v(rng), v(rng), 1e-6, rr(rng), 0.0, 0, i);
    const auto s0 = P.state();
    contact::DemParams p{.stiffness = 1e5, .restitution = 0.5, .friction = 0.3};
    const double dt = 1e-7;
    P.step(dt, dt, dt, {}, p);
    const double zeta = p.damping_ratio();
    double worst = 0.0, scale = 0.0;
    std::int64_t pairs = 0;
    for (int i = 0; i < n; ++i) {
        double F[3] = {0, 0, 0};
        for (int j = 0; j < n; ++j) {
            if (j == i)
                continue;
            const double d[3] = {s0.x[j] - s0.x[i], s0.y[j] - s0.y[i], s0.z[j] - s0.z[i]};
            const double vr[3] = {s0.vx[j] - s0.vx[i], s0.vy[j] - s0.vy[i], s0.vz[j] - s0.vz[i]};
            double f[3];
            if (contact::dem_force(d, vr, s0.radius[i] + s0.radius[j], 0.5e-6, zeta, p, dt, f)) {
                for (int k = 0; k < 3; ++k)
                    F[k] += f[k];
                pairs += j > i;
            }
        }
        const double dv[3] = {P.state().vx[i] - s0.vx[i], P.state().vy[i] - s0.vy[i],
                              P.state().vz[i] - s0.vz[i]};
        for (int k = 0; k < 3; ++k) {
            worst = std::max(worst, std::fabs(dv[k] - dt * F[k] / 1e-6));
            scale = std::max(scale, std::fabs(dt * F[k] / 1e-6));
        }
    }
    std::printf("[ measured ] cell list vs all pairs, %d particles, %lld contacts: worst "
                "|dv| difference %.2e of max %.2e m/s\n",
                n, static_cast<long long>(pairs), worst, scale);
    EXPECT_GT(pairs, 100);
    EXPECT_EQ(P.contacts(), pairs);
    EXPECT_LT(worst, 1e-12 * scale);
}

// The Verlet lists over many steps, with particles added between steps (as conversions do),
// fast particles (in no list: every 40th, and the slow ones that collisions push across the
// build's speed cut and back) and rebuilds (moves beyond the skin, a larger particle),
// give bit for bit the all-pairs sum in increasing partner index, on 1 and 2 threads: the forces do
// not depend on when the lists were built nor on which particles are listed.
TEST(Particles, VerletListsGiveTheAllPairsSumBitForBitWithAdditions) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0.0, 0.02), v(-5.0, 5.0), rr(0.3e-3, 0.6e-3),
        um(0.5, 2.0);
    struct Add {
        double x, y, z, vx, vy, vz, m, r;
    };
    std::vector<std::vector<Add>> adds(40);
    for (std::size_t s = 0; s < adds.size(); ++s) {
        const int k = s == 0 ? 4000 : (s % 3 == 0 ? 60 : 0);
        // Up to 1.5 m/s; every 40th at up to 40 m/s, fast (the cut, the 99th percentile of the
        // speeds within 0.01 ... 0.05 r_max / dt, is 3 ... 15 m/s up to step 25, 4.5 ... 22.5 m/s
        // after; collisions push some across it and back).
        for (int i = 0; i < k; ++i) {
            const double c = i % 40 == 7 ? 8.0 : 0.3;
            adds[s].push_back({u(rng) - 0.01, u(rng), u(rng), c * v(rng), c * v(rng), c * v(rng),
                               1e-6 * um(rng), rr(rng)});
        }
        if (s == 25) // larger than every particle so far: the lists are rebuilt
            adds[s].push_back({0.0, 0.01, 0.01, 0.0, 0.0, 0.0, 4e-6, 0.9e-3});
    }
    contact::DemParams p{.stiffness = 1e5, .restitution = 0.5, .friction = 0.3, .soft = true};
    const double dt = 2e-6, zeta = p.damping_ratio();
    // Reference: all pairs, partners in increasing index.
    time::ParticleState R;
    std::int64_t ref_pairs = 0;
    for (const auto& batch : adds) {
        for (const auto& a : batch) {
            for (auto* w : {&R.x, &R.y, &R.z, &R.vx, &R.vy, &R.vz, &R.mass, &R.radius})
                w->push_back(0.0);
            const auto i = R.x.size() - 1;
            R.x[i] = a.x, R.y[i] = a.y, R.z[i] = a.z, R.vx[i] = a.vx, R.vy[i] = a.vy,
            R.vz[i] = a.vz, R.mass[i] = a.m, R.radius[i] = a.r;
        }
        const auto n = R.x.size();
        std::vector<double> nvx(n), nvy(n), nvz(n);
        ref_pairs = 0;
        for (std::size_t i = 0; i < n; ++i) {
            double F[3] = {0.0, 0.0, 0.0};
            for (std::size_t j = 0; j < n; ++j) {
                if (j == i)
                    continue;
                const double d[3] = {R.x[j] - R.x[i], R.y[j] - R.y[i], R.z[j] - R.z[i]};
                const double rs = R.radius[i] + R.radius[j];
                if (!(d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < rs * rs))
                    continue;
                const double vr[3] = {R.vx[j] - R.vx[i], R.vy[j] - R.vy[i], R.vz[j] - R.vz[i]};
                double f[3];
                if (contact::dem_force(d, vr, rs, R.mass[i] * R.mass[j] / (R.mass[i] + R.mass[j]),
                                       zeta, p, dt, f)) {
                    F[0] += f[0], F[1] += f[1], F[2] += f[2];
                    ref_pairs += j > i;
                }
            }
            const double sc = dt / R.mass[i];
            nvx[i] = R.vx[i] + sc * F[0], nvy[i] = R.vy[i] + sc * F[1],
            nvz[i] = R.vz[i] + sc * F[2];
        }
        for (std::size_t i = 0; i < n; ++i) {
            R.vx[i] = nvx[i], R.vy[i] = nvy[i], R.vz[i] = nvz[i];
            R.x[i] += dt * nvx[i], R.y[i] += dt * nvy[i], R.z[i] += dt * nvz[i];
        }
    }
    for (const int threads : {1, 2}) {
        time::set_threads(threads);
        time::ParticleSystem P;
        std::int64_t pairs = 0;
        for (const auto& batch : adds) {
            for (const auto& a : batch)
                P.add(a.x, a.y, a.z, a.vx, a.vy, a.vz, a.m, a.r, 0.0, 0, 0);
            P.step(dt, dt, dt, {}, p);
            pairs = P.contacts();
        }
        const auto& s = P.state();
        const auto n = s.x.size();
        std::printf("[ measured ] Verlet lists, %d thread(s): %zu particles, %zu steps, %lld list "
                    "builds, %lld insertions, %lld fast particle-steps, %lld pairs in contact at "
                    "the last step (all pairs: %lld)\n",
                    threads, n, adds.size(), static_cast<long long>(P.list_builds()),
                    static_cast<long long>(P.list_insertions()),
                    static_cast<long long>(P.fast_particle_steps()), static_cast<long long>(pairs),
                    static_cast<long long>(ref_pairs));
        EXPECT_GE(P.list_builds(), 3);
        EXPECT_LE(P.list_builds(), 20);
        EXPECT_GT(P.list_insertions(), 500); // added ones, and fast ones slow again
        EXPECT_GT(P.fast_particle_steps(), 2000);
        EXPECT_GT(pairs, 100);
        EXPECT_EQ(pairs, ref_pairs);
        for (const auto* a : {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz}) {
            const auto* b = a == &s.x    ? &R.x
                            : a == &s.y  ? &R.y
                            : a == &s.z  ? &R.z
                            : a == &s.vx ? &R.vx
                            : a == &s.vy ? &R.vy
                                         : &R.vz;
            EXPECT_EQ(std::memcmp(a->data(), b->data(), n * sizeof(double)), 0);
        }
    }
    time::set_threads(0);
}

// Sphere on a triangle of (heavy) mesh nodes: momentum goes exactly to the nodes.
TEST(Particles, TriangleContactExchangesMomentumExactly) {
    const std::vector<double> x{0, 1e-2, 0}, y{0, 0, 1e-2}, z{0, 0, 0}, vx(3, 0.0), vy(3, 0.0),
        vz(3, 0.0), mass(3, 1.0);
    std::vector<double> fx(3, 0.0), fy(3, 0.0), fz(3, 0.0);
    const std::vector<contact::SurfaceTriangle> tris{{0, 1, 2}};
    const double xp[3] = {2e-3, 3e-3, 0.9e-3}, vp[3] = {1.0, 0.0, -10.0};
    double Fp[3] = {0, 0, 0};
    contact::DemParams p{.stiffness = 1e6, .restitution = 0.5, .friction = 0.2};
    const int c = contact::particle_triangle_contact(
        xp, vp, 1e-3, 1e-3, tris, {x, y, z, vx, vy, vz, mass, fx, fy, fz}, p, 1e-7, Fp);
    EXPECT_EQ(c, 1);
    EXPECT_GT(Fp[2], 0.0); // pushed back up
    EXPECT_LT(Fp[0], 0.0); // friction opposes the sliding
    for (int k = 0; k < 3; ++k) {
        const double sum = (k == 0   ? fx
                            : k == 1 ? fy
                                     : fz)[0] +
                           (k == 0   ? fx
                            : k == 1 ? fy
                                     : fz)[1] +
                           (k == 0   ? fx
                            : k == 1 ? fy
                                     : fz)[2];
        EXPECT_NEAR(sum + Fp[k], 0.0, 1e-12 * std::fabs(Fp[2]));
    }
    // Far away: no contact.
    const double far[3] = {2e-3, 3e-3, 5e-3};
    EXPECT_EQ(contact::particle_triangle_contact(
                  far, vp, 1e-3, 1e-3, tris, {x, y, z, vx, vy, vz, mass, fx, fy, fz}, p, 1e-7, Fp),
              0);
}

// 1 vs 2 threads with conversion in the parallel range (27 648 tets, > 8192 particles):
// bitwise identical nodes, elements and particles.
TEST(Failure, OneAndTwoThreadsBitwiseWithConversion) {
    auto run = [](int threads) {
        time::set_threads(threads);
        auto S =
            std::make_unique<time::Solver>(fragmenting_plate({0.016, 0.016, 0.018}, {16, 16, 18}));
        for (int n = 0; n < 80; ++n)
            S->step();
        return S;
    };
    const auto a = run(1);
    const auto b = run(2);
    time::set_threads(0);
    auto same = [](const auto& u, const auto& v) {
        return u.size() == v.size() &&
               std::memcmp(u.data(), v.data(), u.size() * sizeof(u[0])) == 0;
    };
    std::printf("[ measured ] 1 vs 2 threads: %zu particles after 80 cycles\n",
                a->particles().size());
    EXPECT_GT(a->particles().size(), 8192u);
    EXPECT_TRUE(same(a->nodes().x, b->nodes().x));
    EXPECT_TRUE(same(a->nodes().vz, b->nodes().vz));
    EXPECT_TRUE(same(a->nodes().mass, b->nodes().mass));
    EXPECT_TRUE(same(a->elements().alive, b->elements().alive));
    EXPECT_TRUE(same(a->elements().energy, b->elements().energy));
    EXPECT_TRUE(same(a->particles().state().x, b->particles().state().x));
    EXPECT_TRUE(same(a->particles().state().vz, b->particles().state().vz));
    EXPECT_TRUE(same(a->particles().state().radius, b->particles().state().radius));
    const auto ea = a->energies(), eb = b->energies();
    EXPECT_EQ(std::memcmp(&ea, &eb, sizeof(ea)), 0)
        << "K " << ea.kinetic - eb.kinetic << " IE " << ea.internal - eb.internal << " pl "
        << ea.plastic_work - eb.plastic_work << " visc " << ea.viscous - eb.viscous << " wall "
        << ea.wall_work - eb.wall_work << " conv " << ea.converted - eb.converted << " pw "
        << ea.particle_work - eb.particle_work << " err " << ea.total_error_rel - eb.total_error_rel
        << " mass " << ea.mass_error_rel - eb.mass_error_rel;
}

// The surfaces updated in place at conversions (the default) against their re-extraction from
// the whole mesh after each conversion (set_full_surface_rebuild): the same run, bit for bit, with
// particle-face contact and self-contact on.
TEST(Failure, IncrementalSurfaceUpdateIsBitwiseTheFullRebuild) {
    auto run = [](bool full, bool self_contact) {
        time::Model m = fragmenting_plate({0.01, 0.01, 0.012}, {8, 8, 9});
        if (self_contact)
            m.contact = {.enabled = true, .self = true, .friction = 0.1};
        auto S = std::make_unique<time::Solver>(std::move(m));
        S->set_full_surface_rebuild(full);
        for (int n = 0; n < 60; ++n)
            S->step();
        return S;
    };
    auto same = [](const auto& u, const auto& v) {
        return u.size() == v.size() &&
               std::memcmp(u.data(), v.data(), u.size() * sizeof(u[0])) == 0;
    };
    for (bool self_contact : {false, true}) {
        const auto a = run(true, self_contact);
        const auto b = run(false, self_contact);
        std::printf("[ measured ] incremental vs full surface (self-contact %d): %zu particles "
                    "after 60 cycles\n",
                    int(self_contact), a->particles().size());
        EXPECT_GT(a->particles().size(), 500u);
        EXPECT_TRUE(same(a->nodes().x, b->nodes().x));
        EXPECT_TRUE(same(a->nodes().vz, b->nodes().vz));
        EXPECT_TRUE(same(a->elements().alive, b->elements().alive));
        EXPECT_TRUE(same(a->particles().state().x, b->particles().state().x));
        EXPECT_TRUE(same(a->particles().state().vz, b->particles().state().vz));
        EXPECT_TRUE(same(a->particles().state().face_radius, b->particles().state().face_radius));
        const auto ea = a->energies(), eb = b->energies();
        EXPECT_EQ(std::memcmp(&ea, &eb, sizeof(ea)), 0);
    }
}

// A contact surface rebuilt from a mask other than the elements' own alive flags (as a test or
// a tool may do) is not the start of the next in-place update: the next conversion re-extracts
// it, so after the conversions the surface is again exactly that of the alive elements.
TEST(Failure, SurfaceOfAForeignMaskIsReExtractedAtTheNextConversion) {
    time::Model m = fragmenting_plate({0.01, 0.01, 0.012}, {8, 8, 9});
    m.contact = {.enabled = true, .self = true, .friction = 0.1};
    time::Solver S(std::move(m));
    std::vector<std::uint8_t> mask(S.elements().alive.begin(), S.elements().alive.end());
    const std::size_t top = mask.size() - 1; // at the plate's far (top) corner, kept alive
    mask[top] = 0;
    S.rebuild_contact_surface(mask);
    // The first conversions happen at the wall, the whole plate away from the mask's hole.
    for (int n = 0; n < 60 && S.particles().size() == 0; ++n)
        S.step();
    ASSERT_GT(S.particles().size(), 0u);
    ASSERT_NE(S.elements().alive[top], 0); // still alive: the mask's hole was not real
    const auto full = contact::build_surface(S.model().mesh, {}, S.elements().alive);
    const auto& now = S.contact()->surface();
    EXPECT_EQ(now.num_faces(), full.num_faces());
    EXPECT_EQ(now.face_nodes, full.face_nodes);
}

// The exterior surface the particles meet (contact/surface.hpp's, as triangles): a 3 x 2 x 4 box of
// 6-tet hexes has 2 triangles per boundary quad, with outward normals that enclose the box's
// volume.
TEST(Particles, ExteriorFacesOfABox) {
    const auto m = mesh::make_box({.size = {3, 2, 4}, .cells = {3, 2, 4}});
    const auto faces = contact::exterior_faces(m);
    EXPECT_EQ(faces.size(), 2u * 2u * (3 * 2 + 2 * 4 + 4 * 3));
    // Divergence theorem: sum over faces of (centroid . n) area / 3 = volume (outward normals).
    double vol = 0.0;
    for (const auto& f : faces) {
        const double a[3] = {m.x[f.a], m.y[f.a], m.z[f.a]}, b[3] = {m.x[f.b], m.y[f.b], m.z[f.b]},
                     c[3] = {m.x[f.c], m.y[f.c], m.z[f.c]};
        const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]},
                     v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                             u[0] * v[1] - u[1] * v[0]}; // 2 x area x unit normal
        vol += (a[0] * n[0] + a[1] * n[1] + a[2] * n[2]) / 6.0;
    }
    EXPECT_NEAR(vol, 24.0, 1e-12);
    // Killing every element leaves no surface; killing none gives the same as no mask.
    std::vector<std::uint8_t> alive(m.num_tets(), 1);
    EXPECT_EQ(contact::exterior_faces(m, alive).size(), faces.size());
    std::fill(alive.begin(), alive.end(), 0);
    EXPECT_TRUE(contact::exterior_faces(m, alive).empty());
}

// The particle-face search (ParticleSystem::face_contact) against a brute-force reference: for
// each particle, in index order, the nearest of all triangles (least squared distance, ties the
// lowest index) within its radius, its contact force and the reactions added to the nodes in
// particle order; and the step's particle pairs against all pairs. Dense grid and sparse grid
// (one particle flown far away: bulk array plus hashed outliers), 1 and 2 threads (the search
// runs in parallel slabs from 4096 particles and 1024 triangles): bit for bit.
TEST(Particles, FaceSearchIsTheBruteForceNearestTriangleOnAnyThreads) {
    const auto mesh =
        mesh::make_box({.origin = {0, 0, 0}, .size = {0.016, 0.016, 0.004}, .cells = {16, 16, 4}});
    const auto tris = contact::triangles(contact::build_surface(mesh));
    const auto nn = mesh.num_nodes();
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> ux(-0.001, 0.017), uz(0.0025, 0.0055), v(-5.0, 5.0),
        rr(0.3e-3, 0.6e-3), um(0.5, 2.0);
    std::vector<double> nvx(nn), nvy(nn), nvz(nn), nmass(nn);
    for (std::size_t a = 0; a < nn; ++a)
        nvx[a] = v(rng), nvy[a] = v(rng), nvz[a] = v(rng), nmass[a] = 1e-5 * um(rng);
    const int n = 6000;
    contact::DemParams p{.stiffness = 1e5, .restitution = 0.5, .friction = 0.3, .soft = true};
    const double dt = 1e-7;
    for (const bool far : {false, true}) {
        time::ParticleSystem P0;
        for (int i = 0; i < n; ++i)
            P0.add(ux(rng), ux(rng), uz(rng), v(rng), v(rng), v(rng), 1e-6 * um(rng), rr(rng), 0.0,
                   0, i);
        if (far) // a box too large for the dense grid: the hashed one
            P0.add(0.008, 0.008, 5.0, 0.0, 0.0, 1.0, 1e-6, 0.5e-3, 0.0, 0, n);
        const auto& s0 = P0.state();
        const auto np = s0.size();
        // Reference: brute force, serial.
        std::vector<double> rx(nn, 0.0), ry(nn, 0.0), rz(nn, 0.0);
        std::int64_t ref_contacts = 0;
        for (std::size_t i = 0; i < np; ++i) {
            const double x[3] = {s0.x[i], s0.y[i], s0.z[i]};
            std::int64_t best = -1;
            double best_d2 = std::numeric_limits<double>::infinity();
            for (std::size_t t = 0; t < tris.size(); ++t) {
                const auto& T = tris[t];
                const double P0p[3] = {mesh.x[T.a], mesh.y[T.a], mesh.z[T.a]},
                             P1p[3] = {mesh.x[T.b], mesh.y[T.b], mesh.z[T.b]},
                             P2p[3] = {mesh.x[T.c], mesh.y[T.c], mesh.z[T.c]};
                const double d2 = contact::distance2_to_triangle(x, P0p, P1p, P2p);
                if (d2 < best_d2 && d2 < s0.radius[i] * s0.radius[i])
                    best_d2 = d2, best = static_cast<std::int64_t>(t);
            }
            if (best < 0)
                continue;
            const double vp[3] = {s0.vx[i], s0.vy[i], s0.vz[i]};
            double F[3] = {0.0, 0.0, 0.0};
            ref_contacts += contact::particle_triangle_contact(
                x, vp, s0.radius[i], s0.mass[i],
                std::span(tris).subspan(static_cast<std::size_t>(best), 1),
                {mesh.x, mesh.y, mesh.z, nvx, nvy, nvz, nmass, rx, ry, rz}, p, dt, F);
        }
        std::int64_t ref_pairs = 0; // particle pairs in contact (dem_force's test), all pairs
        for (std::size_t i = 0; i < np; ++i)
            for (std::size_t j = i + 1; j < np; ++j) {
                const double d[3] = {s0.x[j] - s0.x[i], s0.y[j] - s0.y[i], s0.z[j] - s0.z[i]};
                const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2],
                             rs = s0.radius[i] + s0.radius[j];
                ref_pairs += d2 < rs * rs && d2 > 0.0;
            }
        std::vector<double> vz1;
        for (const int threads : {1, 2}) {
            time::set_threads(threads);
            time::ParticleSystem P = P0;
            std::vector<double> fx(nn, 0.0), fy(nn, 0.0), fz(nn, 0.0);
            const auto c = P.face_contact(
                tris, {mesh.x, mesh.y, mesh.z, nvx, nvy, nvz, nmass, fx, fy, fz}, p, dt);
            P.step(dt, dt, dt, {}, p);
            std::printf(
                "[ measured ] face search, %s grid, %d thread(s): %zu particles, %zu "
                "triangles, %lld face contacts (brute force %lld), %lld particle pairs (%lld)\n",
                far ? "sparse" : "dense", threads, np, tris.size(), static_cast<long long>(c),
                static_cast<long long>(ref_contacts), static_cast<long long>(P.contacts()),
                static_cast<long long>(ref_pairs));
            EXPECT_GT(c, 500);
            EXPECT_EQ(c, ref_contacts);
            EXPECT_EQ(P.contacts(), ref_pairs);
            EXPECT_EQ(std::memcmp(fx.data(), rx.data(), nn * sizeof(double)), 0);
            EXPECT_EQ(std::memcmp(fy.data(), ry.data(), nn * sizeof(double)), 0);
            EXPECT_EQ(std::memcmp(fz.data(), rz.data(), nn * sizeof(double)), 0);
            if (threads == 1)
                vz1 = P.state().vz;
            else
                EXPECT_EQ(std::memcmp(vz1.data(), P.state().vz.data(), np * sizeof(double)), 0);
        }
        time::set_threads(0);
    }
}
