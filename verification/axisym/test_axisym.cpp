// The axisymmetric reference solver against identities and closed forms (README.md, "Tests").
#include "axisym.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ax = r3d::axisym;

namespace {

/// A distorted quad away from the axis (counter-clockwise in (r, z)).
ax::Quad distorted() {
    return {{{1.0, 0.1}, {2.1, 0.0}, {2.3, 1.2}, {0.9, 0.95}}};
}

/// A 3 x 3 patch of distorted quads on [0.5, 2] x [0, 1.5], node (i, j) at index 4 j + i.
std::array<std::array<double, 2>, 16> patch_nodes() {
    std::array<std::array<double, 2>, 16> x{};
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i)
            x[4 * j + i] = {0.5 + 0.5 * i, 0.5 * j};
    x[5] = {1.12, 0.43}; // the two interior nodes moved off the grid
    x[10] = {1.43, 1.08};
    x[6] = {1.58, 0.56};
    x[9] = {0.95, 1.04};
    return x;
}

ax::Quad patch_quad(const std::array<std::array<double, 2>, 16>& x, int i, int j) {
    return {{x[4 * j + i], x[4 * j + i + 1], x[4 * (j + 1) + i + 1], x[4 * (j + 1) + i]}};
}

ax::Material j2_copper() {
    ax::Material m;
    m.rho0 = 8930.0;
    m.K = 1.3e11;
    m.G = 4.3333333333e10;
    m.A = 4.0e8;
    m.B = 1.0e8;
    return m;
}

} // namespace

// The volume per radian is the integral of r dA: exact against the closed form of a rectangle
// and against the 2 x 2 Gauss rule (exact for the bilinear map) on a distorted quad.
TEST(Axisym, VolumeIsTheIntegralOfRdA) {
    const ax::Quad rect = {{{1.0, 0.0}, {2.0, 0.0}, {2.0, 3.0}, {1.0, 3.0}}};
    EXPECT_NEAR(ax::volume_per_radian(rect), 3.0 * (4.0 - 1.0) / 2.0, 1e-14);
    // A uniform stress of 1 in sigma_zz only: the z-forces' moment about nothing... instead use
    // the identity sum_a f_a . x_a = -integral of tr(sigma) r dA = -3 V for sigma = I (the
    // virtual rate of a uniform dilatation v = x is D = I).
    const ax::Quad q = distorted();
    std::array<std::array<double, 4>, 4> s{};
    for (auto& g : s)
        g = {1.0, 1.0, 1.0, 0.0};
    const auto f = ax::internal_forces(q, s);
    double work = 0.0;
    for (int a = 0; a < 4; ++a)
        work += f[a][0] * q[a][0] + f[a][1] * q[a][1];
    EXPECT_NEAR(work, -3.0 * ax::volume_per_radian(q), 1e-13);
}

// Equilibrated stresses load no interior node of a distorted patch (the patch test of the
// axisymmetric operator). Uniform: sigma_rr = sigma_tt and any sigma_zz (the hoop term balances
// sigma_rr only if they are equal). Linear: sigma_rz = tau r with sigma_zz = s0 - 2 tau z
// (d sigma_rz / dr + sigma_rz / r + d sigma_zz / dz = 0), taken at each Gauss point's position.
TEST(Axisym, EquilibratedStressLoadsNoInteriorNode) {
    const auto x = patch_nodes();
    const double g = 0.57735026918962576;
    const double xi[4] = {-g, g, g, -g}, eta[4] = {-g, -g, g, g};
    for (const bool linear : {false, true}) {
        std::array<std::array<double, 2>, 16> f{};
        for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 3; ++i) {
                const ax::Quad q = patch_quad(x, i, j);
                std::array<std::array<double, 4>, 4> s;
                for (int k = 0; k < 4; ++k) {
                    double r = 0.0, z = 0.0;
                    const double nx[4] = {-1, 1, 1, -1}, ny[4] = {-1, -1, 1, 1};
                    for (int a = 0; a < 4; ++a) {
                        const double N = 0.25 * (1 + nx[a] * xi[k]) * (1 + ny[a] * eta[k]);
                        r += N * q[a][0];
                        z += N * q[a][1];
                    }
                    const double tau = linear ? 0.8e8 : 0.0;
                    s[k] = {3.0e8, -1.2e8 - 2.0 * tau * z, 3.0e8, tau * r};
                }
                const auto fe = ax::internal_forces(q, s);
                const int ids[4] = {4 * j + i, 4 * j + i + 1, 4 * (j + 1) + i + 1, 4 * (j + 1) + i};
                for (int a = 0; a < 4; ++a) {
                    f[ids[a]][0] += fe[a][0];
                    f[ids[a]][1] += fe[a][1];
                }
            }
        // Scale: a boundary node's force is ~ sigma h r ~ 3e8 * 0.5 * 1 ~ 1e8.
        for (int k : {5, 6, 9, 10}) {
            EXPECT_NEAR(f[k][0], 0.0, 1e-6) << "node " << k << (linear ? " linear" : "");
            EXPECT_NEAR(f[k][1], 0.0, 1e-6) << "node " << k << (linear ? " linear" : "");
        }
        EXPECT_GT(std::fabs(f[0][0]), 1e7); // the boundary does carry the load
    }
}

// An affine velocity field vr = a r, vz = d r + b z has D = (a, b, a, d/2) and spin -d/2
// exactly at every Gauss point of a distorted quad.
TEST(Axisym, AffineVelocityGivesExactRates) {
    const ax::Quad q = distorted();
    const double a = 0.3, b = -1.7, d = 0.45;
    std::array<std::array<double, 2>, 4> v;
    for (int k = 0; k < 4; ++k)
        v[k] = {a * q[k][0], d * q[k][0] + b * q[k][1]};
    std::array<std::array<double, 4>, 4> D;
    std::array<double, 4> w;
    ax::rates(q, v, D, w);
    for (int g = 0; g < 4; ++g) {
        EXPECT_NEAR(D[g][0], a, 1e-14);
        EXPECT_NEAR(D[g][1], b, 1e-14);
        EXPECT_NEAR(D[g][2], a, 1e-14);
        EXPECT_NEAR(D[g][3], 0.5 * d, 1e-14);
        EXPECT_NEAR(w[g], -0.5 * d, 1e-14);
    }
}

// Linear hardening (n = 1, C = 0): the return's plastic increment is the closed form
// (q_trial - Y(ep)) / (3 G + B), and the returned stress lies on the surface.
TEST(Axisym, LinearHardeningReturnIsTheClosedForm) {
    const ax::Material m = j2_copper();
    const double ep = 0.8;
    std::array<double, 4> s = {6.0e8, -2.0e8, -4.0e8, 1.5e8};
    const double qt = std::sqrt(1.5 * (s[0] * s[0] + s[1] * s[1] + s[2] * s[2] + 2 * s[3] * s[3]));
    const double d = ax::radial_return(m, s, ep, 1e4, 293.0);
    const double want = (qt - (m.A + m.B * ep)) / (3.0 * m.G + m.B);
    EXPECT_NEAR(d, want, 1e-12 * want);
    const double q = std::sqrt(1.5 * (s[0] * s[0] + s[1] * s[1] + s[2] * s[2] + 2 * s[3] * s[3]));
    EXPECT_NEAR(q, m.A + m.B * (ep + d), 1e-6);
    std::array<double, 4> e = {1.0e8, -0.5e8, -0.5e8, 0.0}; // inside the surface: elastic
    EXPECT_EQ(ax::radial_return(m, e, ep, 1e4, 293.0), 0.0);
    EXPECT_EQ(e[0], 1.0e8);
}

// Johnson-Cook with the rate and thermal factors (OFHC Cu, 1983): the closed form of the flow
// stress, and the return lands on the surface at the frozen rate and temperature.
TEST(Axisym, JohnsonCookReturnLandsOnTheSurface) {
    ax::Material m = j2_copper();
    m.A = 9.0e7;
    m.B = 2.92e8;
    m.n = 0.31;
    m.C = 0.025;
    m.m = 1.09;
    m.Tr = 294.0;
    m.Tm = 1356.0;
    const double ep = 0.2, rate = 3.0e4, T = 500.0;
    const double want = (9.0e7 + 2.92e8 * std::pow(0.2, 0.31)) * (1.0 + 0.025 * std::log(3.0e4)) *
                        (1.0 - std::pow((500.0 - 294.0) / (1356.0 - 294.0), 1.09));
    EXPECT_NEAR(ax::flow_stress(m, ep, rate, T), want, 1e-6);
    EXPECT_NEAR(ax::flow_stress(m, ep, 0.5, 294.0), 9.0e7 + 2.92e8 * std::pow(0.2, 0.31), 1e-6);
    std::array<double, 4> s = {5.0e8, -1.0e8, -4.0e8, 2.0e8};
    const double d = ax::radial_return(m, s, 0.0, rate, T); // from ep = 0, where Y' is infinite
    const double q = std::sqrt(1.5 * (s[0] * s[0] + s[1] * s[1] + s[2] * s[2] + 2 * s[3] * s[3]));
    EXPECT_GT(d, 0.0);
    EXPECT_NEAR(q, ax::flow_stress(m, d, rate, T), 1e-6 * q);
}

// The EOS's squared sound speed is dP/drho at constant entropy: dP/drho|e + P/rho^2 dP/de|rho,
// against central differences of the Steinberg form (Cu) in compression and tension.
TEST(Axisym, MieGruneisenSoundSpeedIsTheIsentropicSlope) {
    ax::Material m;
    m.rho0 = 8930.0;
    m.mie_gruneisen = true;
    m.C0 = 3940.0;
    m.S1 = 1.489;
    m.gamma0 = 2.02;
    m.b = 0.47;
    for (const double rho : {8500.0, 9500.0, 11000.0}) {
        const double e = 2.0e5, hr = 1e-3, he = 1.0;
        double p = 0.0, c2 = 0.0, pa = 0.0, pb = 0.0, pc = 0.0, pd = 0.0, dummy = 0.0;
        ax::eos(m, rho, e, p, c2);
        ax::eos(m, rho + hr, e, pa, dummy);
        ax::eos(m, rho - hr, e, pb, dummy);
        ax::eos(m, rho, e + he, pc, dummy);
        ax::eos(m, rho, e - he, pd, dummy);
        const double want = (pa - pb) / (2 * hr) + p / (rho * rho) * (pc - pd) / (2 * he);
        EXPECT_NEAR(c2, want, 1e-6 * want) << "rho " << rho;
    }
    double p = 1.0, c2 = 0.0;
    ax::eos(m, m.rho0, 0.0, p, c2);
    EXPECT_EQ(p, 0.0);
    EXPECT_NEAR(c2, m.C0 * m.C0, 1e-6);
}

namespace {
ax::Scene rod(int cells_radial) {
    ax::Scene s;
    s.file = "rod";
    s.R0 = 0.005;
    s.L0 = 0.1;
    s.velocity = 10.0;
    s.cells_radial = cells_radial;
    s.cells_axial = 20 * cells_radial;
    s.end_time = 8.0e-5;
    s.q_linear = s.q_quadratic = 0.0;
    s.material = j2_copper();
    s.material.A = 4.0e12; // elastic
    return s;
}
} // namespace

// An elastic rod (L/R = 20) on the rigid wall: the contact lasts the bar-wave time 2 L / c0,
// c0 = sqrt(E / rho) (St-Venant; the finite radius's dispersion lengthens it by ~1-2 % here),
// the rod leaves at nearly its impact speed, and the energy balances (kinetic + internal +
// the wall's share = initial) to the explicit step's O(dt) mismatch of half-step velocities.
TEST(Axisym, ElasticRodReboundsAfterTheBarWaveTime) {
    const ax::Scene s = rod(4);
    const auto res = ax::run(s);
    const double E = 9.0 * s.material.K * s.material.G / (3.0 * s.material.K + s.material.G);
    const double T = 2.0 * s.L0 / std::sqrt(E / s.material.rho0);
    EXPECT_NEAR(res.contact_end / T, 1.0, 0.03);         // measured +1.8 % at 4 cells, +1.1 % at 8
    EXPECT_NEAR(res.velocity_z / s.velocity, 1.0, 0.06); // measured 0.960
    EXPECT_GT(res.velocity_z / s.velocity, 0.9);
    const double balance = (res.kinetic + res.internal + res.wall_work) / res.kinetic0 - 1.0;
    EXPECT_NEAR(balance, 0.0, 2e-3); // measured 5.1e-4
    EXPECT_EQ(res.max_eps_p, 0.0);
}

namespace {
ax::Scene j2_bar() {
    ax::Scene s;
    s.file = "j2";
    s.R0 = 0.0032;
    s.L0 = 0.0324;
    s.velocity = 227.0;
    s.cells_radial = 4;
    s.cells_axial = 40;
    s.end_time = 8.0e-5;
    s.material = j2_copper();
    return s;
}
} // namespace

// The 227 m/s J2 bar at 4 cells across: the energy balances with the plastic work, which takes
// nearly all of the kinetic energy, and the bar's final shape is near the benchmark's.
TEST(Axisym, PlasticBarBalancesItsEnergy) {
    const auto res = ax::run(j2_bar());
    const double balance = (res.kinetic + res.internal + res.wall_work) / res.kinetic0 - 1.0;
    EXPECT_NEAR(balance, 0.0, 3e-3);
    EXPECT_GT(res.plastic_work / res.kinetic0, 0.95);
    EXPECT_LE(res.plastic_work, res.internal);
    EXPECT_NEAR(res.length, 0.02143, 0.02 * 0.02143);
    EXPECT_NEAR(res.face_radius, 0.00722, 0.05 * 0.00722);
}

// The multiplicative (hyperelastic) update: an elastic rod rebounds as with the hypoelastic one
// (elastic strains of 3e-3: the two agree to second order in them), and the plastic bar, whose
// elastic strains stay below 1e-2 while it flows to eps_p ~ 4, ends within 0.3 % of the
// hypoelastic bar's radius and length (measured at 8 cells: -0.06 % and +0.05 %) with its
// energy balanced.
TEST(Axisym, HyperelasticUpdateAgreesWithTheHypoelasticOne) {
    ax::Scene e = rod(4);
    const auto hypo_e = ax::run(e);
    e.hyperelastic = true;
    const auto hyper_e = ax::run(e);
    EXPECT_NEAR(hyper_e.velocity_z, hypo_e.velocity_z, 1e-3 * e.velocity);
    EXPECT_NEAR(hyper_e.contact_end, hypo_e.contact_end, 1e-2 * hypo_e.contact_end);

    ax::Scene p = j2_bar();
    const auto hypo = ax::run(p);
    p.hyperelastic = true;
    const auto hyper = ax::run(p);
    EXPECT_NEAR(hyper.face_radius / hypo.face_radius, 1.0, 3e-3);
    EXPECT_NEAR(hyper.length / hypo.length, 1.0, 3e-3);
    EXPECT_NE(hyper.face_radius, hypo.face_radius); // the update did run
    const double balance =
        (hyper.kinetic + hyper.internal + hyper.wall_work) / hyper.kinetic0 - 1.0;
    EXPECT_NEAR(balance, 0.0, 3e-3);
    EXPECT_GT(hyper.plastic_work / hyper.kinetic0, 0.95);
}

namespace {
ax::Scene cu_plate(int cells, double end_time) {
    ax::Scene s;
    s.file = "plate";
    s.uniaxial = true;
    s.L0 = 0.010;
    s.velocity = 500.0;
    s.cells_axial = cells;
    s.end_time = end_time;
    s.courant = 0.125;
    s.material.rho0 = 8930.0;
    s.material.mie_gruneisen = true;
    s.material.C0 = 3940.0;
    s.material.S1 = 1.489;
    s.material.gamma0 = 2.02;
    s.material.b = 0.47;
    s.material.hydro = true;
    return s;
}
} // namespace

// The plate (uniaxial strain, strength off) on the wall at up = 500 m/s: the shocked state is
// the Hugoniot's, P = rho0 (C0 + S1 up) up for the Steinberg form's linear Us(up), at rest in
// this frame; the shock stands where Us t puts it; the energy balances to the step's second
// order (measured 1.1e-4 at Courant 0.125).
TEST(Axisym, PlateShockIsTheHugoniotState) {
    const double up = 500.0, Us = 3940.0 + 1.489 * up, t = 1.2808e-6;
    const auto s = cu_plate(2000, t);
    const auto res = ax::run(s);
    const double P = 8930.0 * Us * up, Xs = Us * res.time;
    double sum = 0.0;
    int n = 0;
    for (const auto& c : res.cells)
        if (c[0] > 0.15 * Xs && c[0] < 0.75 * Xs) {
            sum += c[2];
            ++n;
        }
    ASSERT_GT(n, 100);
    EXPECT_NEAR(sum / n, P, 2e-4 * P);
    // The shock: where v crosses -up/2 (nodes at the initial spacing L0 / cells).
    const double h = s.L0 / s.cells_axial;
    double x_cross = -1.0;
    for (std::size_t j = 0; j + 1 < res.node_velocity.size(); ++j) {
        const double a = res.node_velocity[j][1], b = res.node_velocity[j + 1][1];
        if (a > -0.5 * up && b <= -0.5 * up)
            x_cross = h * (static_cast<double>(j) + (a + 0.5 * up) / (a - b));
    }
    EXPECT_NEAR(x_cross, Xs, 3.0 * h);
    const double wall_node = 0.5 * (8930.0 * h) * 0.5 * up * up; // its kinetic energy at t = 0
    EXPECT_NEAR((res.kinetic + res.internal) / (res.kinetic0 - wall_node), 1.0, 3e-4);
}

// A perfectly plastic plate (linear EOS p = K ln(rho/rho0)) at 50 m/s: the elastic precursor's
// axial stress is the Hugoniot elastic limit (K + 4G/3) Y0 / (2G), exact in logarithmic strain
// for the hypoelastic update, and it runs at c_L = sqrt((K + 4G/3) / rho0).
TEST(Axisym, PlatePrecursorIsTheHugoniotElasticLimit) {
    ax::Scene s;
    s.file = "hel";
    s.uniaxial = true;
    s.L0 = 0.020;
    s.velocity = 50.0;
    s.cells_axial = 2000;
    s.courant = 0.25;
    s.material.rho0 = 2703.0;
    s.material.K = 7.6e10;
    s.material.G = 2.76e10;
    s.material.A = 2.9e8; // Y0, no hardening
    const double cL = std::sqrt((s.material.K + 4.0 / 3.0 * s.material.G) / s.material.rho0);
    s.end_time = 0.9 * s.L0 / cL;
    const auto res = ax::run(s);
    const double hel =
        (s.material.K + 4.0 / 3.0 * s.material.G) * s.material.A / (2.0 * s.material.G);
    double sum = 0.0;
    int n = 0;
    for (const auto& c : res.cells) {
        const double xi = c[0] / (cL * res.time);
        if (xi > 0.90 && xi < 0.94) {
            sum += -c[3];
            ++n;
        }
    }
    ASSERT_GT(n, 20);
    EXPECT_NEAR(sum / n, hel, 3e-3 * hel);
    EXPECT_GT(res.max_eps_p, 0.0); // the plastic wave behind it
}
