// Selective mass scaling (Model::mass_scaling_dt): the scaled elements take the target step, the
// nodes carry exactly the added inertia, the energy balance stays exact with conversions, and a
// uniformly scaled column carries its waves at c_L / sqrt(s) with the impedance sqrt(s) rho c_L.
#include "r3d/time/solver.hpp"

#include "../support/materials.hpp"
#include "r3d/mesh/box.hpp"
#include "r3d/physics/kinematics.hpp"
#include "r3d/testing/approx.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

using namespace r3d;

namespace {

/// A plastic Al block (10 x 10 x 5 mm, 6 x 6 x 3 cells) at `vz` onto a rigid wall, failing at a
/// plastic strain of 0.02, with two interior nodes moved by a third of a cell so that the elements
/// around them limit the step.
time::Model distorted_block(bool failure, double vz = -300.0) {
    time::Model m;
    auto mat = test::plastic_al();
    mat.failure.enabled = failure;
    mat.failure.plastic_strain = 0.02;
    m.materials.push_back(mat);
    auto mesh =
        mesh::make_box({.origin = {0, 0, 1e-4}, .size = {0.01, 0.01, 0.005}, .cells = {6, 6, 3}});
    const double dx = 0.01 / 6.0;
    int moved = 0;
    for (std::size_t a = 0; a < mesh.x.size(); ++a) {
        const bool interior = mesh.x[a] > 0.5 * dx && mesh.x[a] < 0.01 - 0.5 * dx &&
                              mesh.y[a] > 0.5 * dx && mesh.y[a] < 0.01 - 0.5 * dx &&
                              mesh.z[a] > 1e-4 + 0.5 * dx && mesh.z[a] < 1e-4 + 0.005 - 0.5 * dx;
        if (interior && (moved == 0 || (moved == 1 && mesh.x[a] > 0.006))) {
            mesh.x[a] += 0.3 * dx;
            mesh.y[a] -= 0.2 * dx;
            ++moved;
        }
    }
    m.add_body("block", mesh, 0, {20.0, -10.0, vz});
    m.walls.push_back({.point = {0, 0, 0}, .normal = {0, 0, 1}});
    m.particles.stiffness = 1e7;
    m.particles.restitution = 0.5;
    m.particles.friction = 0.3;
    return m;
}

/// courant * h_e / c_L on the undeformed mesh, per element, as the solver defines it.
std::vector<double> element_steps(const time::Model& m, const time::Solver& s) {
    const auto& mesh = s.model().mesh;
    std::vector<double> dt(mesh.num_tets());
    const double G = m.materials[0].strength->shear_modulus(), rho0 = m.materials[0].rho0;
    for (std::size_t e = 0; e < dt.size(); ++e) {
        double x[4], y[4], z[4];
        for (int a = 0; a < 4; ++a) {
            const auto k = mesh.tets[4 * e + a];
            x[a] = mesh.x[k];
            y[a] = mesh.y[k];
            z[a] = mesh.z[k];
        }
        double h = 1.0;
        (void)physics::tet_geometry(x, y, z, &h);
        const double c = s.elements().sound_speed[e];
        dt[e] = m.courant * h / std::sqrt(c * c + 4.0 * G / (3.0 * rho0));
    }
    return dt;
}

} // namespace

TEST(MassScaling, ScaledElementsTakeTheTargetStepAndTheNodesCarryTheAddedInertia) {
    auto m = distorted_block(false);
    const time::Solver plain(m);
    const auto dt = element_steps(m, plain);
    auto sorted = dt;
    std::sort(sorted.begin(), sorted.end());
    // The step of the regular cells (the median); the distorted ones are below it.
    const double target = sorted[sorted.size() / 2];
    ASSERT_LT(sorted.front(), 0.8 * target);
    EXPECT_TRUE(r3d::testing::Close(plain.dt(), sorted.front(), {.rel = 1e-12}));

    m.mass_scaling_dt = target;
    m.mass_scaling_max_added = 0.05;
    const time::Solver s(m);
    // The same step on every element now: the target.
    EXPECT_TRUE(r3d::testing::Close(s.dt(), target, {.rel = 1e-12}));
    // Scaled: the elements below the target (ties within round-off may go either way).
    std::int64_t below = 0, below_clearly = 0;
    double added = 0.0, inertia = 0.0, mass = 0.0;
    for (std::size_t e = 0; e < dt.size(); ++e) {
        const double me = plain.elements().mass[e];
        const double se = dt[e] < target ? (target / dt[e]) * (target / dt[e]) : 1.0;
        below += dt[e] < target ? 1 : 0;
        below_clearly += dt[e] < target * (1.0 - 1e-12) ? 1 : 0;
        added += (se - 1.0) * me;
        inertia += se * me;
        mass += me;
        EXPECT_TRUE(r3d::testing::Close(s.inertia(e), se * me, {.rel = 1e-12}));
    }
    EXPECT_GE(s.mass_scaled_elements(), below_clearly);
    EXPECT_LE(s.mass_scaled_elements(), below);
    EXPECT_GT(below_clearly, 0);
    EXPECT_TRUE(r3d::testing::Close(s.added_mass_initial(), added, {.rel = 1e-9}));
    EXPECT_TRUE(r3d::testing::Close(s.added_mass(), added, {.rel = 1e-9}));
    EXPECT_TRUE(r3d::testing::Close(s.total_mass(), inertia, {.rel = 1e-13}));
    EXPECT_LT(s.energies().mass_error_rel, 1e-14);
    std::printf("[ measured ] distorted block: %lld of %zu elements scaled, added inertia %.4f %% "
                "of the mass, first step %.4e -> %.4e s\n",
                static_cast<long long>(s.mass_scaled_elements()), dt.size(), 100.0 * added / mass,
                plain.dt(), s.dt());
}

namespace {

struct RunFigures {
    std::int64_t cycles = 0, converted = 0;
    double added0 = 0.0, added_end = 0.0, physical0 = 0.0, wall_work = 0.0;
    double worst_energy = 0.0, worst_mass = 0.0, worst_physical = 0.0, worst_books = 0.0;
};

/// Runs m to t_end (scaled to the median element step when `scaled`), checking the balances
/// after every cycle.
RunFigures run_to(time::Model m, double t_end, bool scaled) {
    if (scaled) {
        const time::Solver probe(m);
        auto dt = element_steps(m, probe);
        std::sort(dt.begin(), dt.end());
        m.mass_scaling_dt = dt[dt.size() / 2];
        m.mass_scaling_max_added = 0.05;
    }
    time::Solver s(m);
    RunFigures f;
    for (double me : s.elements().mass)
        f.physical0 += me;
    f.added0 = s.added_mass_initial();
    while (s.time() < t_end) {
        s.step();
        const auto en = s.energies();
        f.worst_energy = std::max(f.worst_energy, std::fabs(en.total_error_rel));
        f.worst_mass = std::max(f.worst_mass, en.mass_error_rel);
        double physical = s.particles().total_mass();
        for (std::size_t e = 0; e < s.elements().mass.size(); ++e)
            if (s.elements().alive[e])
                physical += s.elements().mass[e];
        f.worst_physical =
            std::max(f.worst_physical, std::fabs(physical - f.physical0) / f.physical0);
        // Nodes + particles = the physical mass + the added inertia still in the mesh.
        f.worst_books = std::max(
            f.worst_books, std::fabs(s.total_mass() - physical - s.added_mass()) / f.physical0);
    }
    f.cycles = s.cycle();
    f.converted = s.failed_elements();
    f.added_end = s.added_mass();
    f.wall_work = s.energies().wall_work;
    std::printf("[ measured ] %s: %lld cycles, %lld converted, added inertia %.3e -> %.3e kg "
                "(%.2f %% of the mass), worst |energy error| %.2e, mass error %.1e, physical "
                "mass %.1e, books %.1e, wall work %.5e J\n",
                scaled ? "scaled" : "unscaled", static_cast<long long>(f.cycles),
                static_cast<long long>(f.converted), f.added0, f.added_end,
                100.0 * f.added0 / f.physical0, f.worst_energy, f.worst_mass, f.worst_physical,
                f.worst_books, f.wall_work);
    return f;
}

} // namespace

TEST(MassScaling, ElasticImpactTakesFewerCyclesWithAnExactBalance) {
    // 150 m/s without failure to 5 us: the scaled run takes the regular cells' step (the
    // distorted elements set the unscaled one), and the balance is exact in both. (The wall's
    // work so far differs by 7.3 % for 2.9 % added inertia: the added mass shifts the transient.
    // It is printed, not bounded: the reactor runs compare what scaling changes, README.md.)
    const auto m = distorted_block(false, -150.0);
    const auto a = run_to(m, 5e-6, false), b = run_to(m, 5e-6, true);
    std::printf("[ measured ] cycles %lld -> %lld; wall work %+.2f %% for %.2f %% added inertia\n",
                static_cast<long long>(a.cycles), static_cast<long long>(b.cycles),
                100.0 * (b.wall_work / a.wall_work - 1.0), 100.0 * b.added0 / b.physical0);
    EXPECT_LT(static_cast<double>(b.cycles), 0.6 * static_cast<double>(a.cycles));
    for (const auto* f : {&a, &b}) {
        EXPECT_LT(f->worst_energy, 1e-12);
        EXPECT_LT(f->worst_mass, 1e-13);
        EXPECT_LT(f->worst_books, 1e-13);
    }
}

TEST(MassScaling, ConversionsKeepThePhysicalMassAndTheBalanceExact) {
    // 300 m/s with failure at 2 % plastic strain: most of the block becomes particles. The
    // physical mass (alive elements + particles) is conserved, the added inertia leaves with the
    // converted elements, and the half-level balance stays exact through the conversions.
    const auto m = distorted_block(true, -300.0);
    const auto f = run_to(m, 5e-6, true);
    EXPECT_GT(f.converted, 100);
    EXPECT_LT(f.added_end, 0.5 * f.added0);
    EXPECT_LT(f.worst_energy, 1e-12);
    EXPECT_LT(f.worst_mass, 1e-13);
    EXPECT_LT(f.worst_physical, 1e-13);
    EXPECT_LT(f.worst_books, 1e-13);
}

// A column at -1 m/s strikes a rigid wall; symmetry planes make the strain uniaxial (as
// ElasticWaves.UniaxialStrainFrontMovesAtLongitudinalSpeed). Scaled to twice its step, every
// element has s = 4: the front must move at c_L / 2 and the stress behind it must be the
// impedance sqrt(s) rho c_L = 2 rho c_L times v (the stiffness is the material's, the inertia 4x).
TEST(MassScaling, UniformlyScaledColumnCarriesItsFrontAtHalfTheSpeed) {
    const double L = 0.05, a = 5e-4, v0 = 1.0;
    time::Model m;
    m.materials.push_back(test::elastic_al());
    m.add_body("column", mesh::make_box({.size = {L, a, a}, .cells = {100, 1, 1}}), 0, {-v0, 0, 0});
    m.walls.push_back({.point = {0, 0, 0}, .normal = {1, 0, 0}});
    m.symmetry = {{1, 0.0}, {1, a}, {2, 0.0}, {2, a}};
    const double dt0 = time::Solver(m).dt();
    m.mass_scaling_dt = 2.0 * dt0;
    m.mass_scaling_max_added = 3.5; // everything is scaled: 300 % added
    time::Solver s(m);
    EXPECT_TRUE(r3d::testing::Close(s.dt(), 2.0 * dt0, {.rel = 1e-12}));
    const double cL = std::sqrt((test::kK + 4.0 / 3.0 * test::kG) / test::kRho);
    const std::int32_t n1 = 30, n2 = 70; // the nodes at x = 15 and 35 mm on y = z = 0
    const double x1 = s.nodes().x[n1], x2 = s.nodes().x[n2];
    double t1 = -1.0, t2 = -1.0, v1p = 0.0, v2p = 0.0, tp = 0.0;
    while (s.time() < 1.2 * x2 / (0.5 * cL)) {
        const double t_before = s.time();
        s.step();
        const double th = 0.5 * (t_before + s.time()); // v^{n+1/2}
        const double v1 = s.nodes().vx[n1], v2 = s.nodes().vx[n2];
        // The arrival of half the velocity jump, by linear interpolation.
        if (t1 < 0.0 && v1 >= -0.5 * v0 && v1p < -0.5 * v0)
            t1 = tp + (-0.5 * v0 - v1p) * (th - tp) / (v1 - v1p);
        if (t2 < 0.0 && v2 >= -0.5 * v0 && v2p < -0.5 * v0)
            t2 = tp + (-0.5 * v0 - v2p) * (th - tp) / (v2 - v2p);
        v1p = v1, v2p = v2, tp = th;
    }
    ASSERT_GT(t1, 0.0);
    ASSERT_GT(t2, 0.0);
    const double c = (x2 - x1) / (t2 - t1);
    const std::size_t e = 6 * 10; // an element of cell 10, behind the front
    const double sigma = s.elements().s[0][e] - s.elements().pressure[e] - s.elements().q[e];
    std::printf("[ measured ] scaled column: front %.2f m/s vs c_L/2 = %.2f m/s (%+.2e); "
                "sigma_xx %.4e Pa vs -2 rho c_L v = %.4e Pa (%+.2e)\n",
                c, 0.5 * cL, c / (0.5 * cL) - 1.0, sigma, -2.0 * test::kRho * cL * v0,
                sigma / (-2.0 * test::kRho * cL * v0) - 1.0);
    EXPECT_TRUE(r3d::testing::Close(c, 0.5 * cL, {.rel = 0.01}));
    EXPECT_TRUE(r3d::testing::Close(sigma, -2.0 * test::kRho * cL * v0, {.rel = 0.01}));
}

TEST(MassScaling, MoreAddedMassThanAllowedIsRefusedWithTheFigures) {
    auto m = distorted_block(false);
    const double dt0 = time::Solver(m).dt();
    m.mass_scaling_dt = 3.0 * dt0; // every element, s up to 9
    m.mass_scaling_max_added = 0.01;
    try {
        const time::Solver s(m);
        FAIL() << "accepted";
    } catch (const std::invalid_argument& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("mass_scaling"), std::string::npos) << what;
        EXPECT_NE(what.find("max_added_mass = 0.01"), std::string::npos) << what;
    }
}
