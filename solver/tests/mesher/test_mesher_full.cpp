// Tier `full` (tens of seconds): the cylinder at ~50k tets and the reactor-like
// multiply connected two-region scene, meshed from their scene files in benchmarks/scenes.
// Floors sit a little under the values measured in solver/src/mesher/README.md.
#include "r3d/mesher/mesher.hpp"
#include "r3d/mesher/quality.hpp"
#include "r3d/mesher/scene.hpp"
#include "r3d/testing/approx.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <gtest/gtest.h>
#include <map>
#include <numbers>

using namespace r3d::mesher;
using r3d::geometry::cross;
using r3d::geometry::norm;
using r3d::geometry::Vec3;
using r3d::testing::Close;
using r3d::testing::source_path;

namespace {
MeshResult mesh_scene(const std::string& rel) {
    const MeshScene sc = load_mesh_scene(source_path(rel));
    const double h = sc.options.size;
    const Domain d(sc.bodies, {.probe = 0.5 * h, .step = 0.1 * h});
    return mesh_domain(d, sc.options);
}

/// The volume each axial hole of radius r (axes at `axes`, parallel to z) encloses in the mesh:
/// its lateral faces (boundary faces, or the region-1 side of interface faces, with centroid
/// within 0.2 r of radius r and normal off z) give V = 1/2 sum (c - a)_perp . n A (divergence
/// theorem for the field (x - a)_perp; the open ends add nothing). Same as scripts/hole_volumes.py.
std::vector<double> hole_volumes(const TetGrid& g, const std::vector<std::array<double, 2>>& axes,
                                 double r) {
    constexpr int kF[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
    std::map<std::array<std::int32_t, 3>, std::vector<std::pair<std::size_t, int>>> faces;
    for (std::size_t t = 0; t < g.num_tets(); ++t)
        for (int f = 0; f < 4; ++f) {
            std::array<std::int32_t, 3> k{};
            for (int q = 0; q < 3; ++q)
                k[static_cast<std::size_t>(q)] = g.tets[4 * t + static_cast<std::size_t>(kF[f][q])];
            std::sort(k.begin(), k.end());
            faces[k].push_back({t, f});
        }
    std::vector<double> v(axes.size(), 0.0);
    for (const auto& [k, users] : faces) {
        const auto [t, f] = users.front();
        std::size_t own = t;
        int fo = f;
        if (users.size() == 2) {
            if (g.region[users[0].first] == g.region[users[1].first])
                continue;
            const bool first_core = g.region[users[0].first] == 1;
            own = first_core ? users[0].first : users[1].first;
            fo = first_core ? users[0].second : users[1].second;
        }
        const Vec3 a = g.corner(own, kF[fo][0]), b = g.corner(own, kF[fo][1]),
                   c = g.corner(own, kF[fo][2]);
        const Vec3 n = 0.5 * cross(b - a, c - a); // out of the tet, |n| = area
        const Vec3 m = (a + b + c) * (1.0 / 3.0);
        if (std::abs(n.z) > 0.5 * norm(n))
            continue;
        for (std::size_t h = 0; h < axes.size(); ++h) {
            const double dx = m.x - axes[h][0], dy = m.y - axes[h][1];
            if (std::abs(std::hypot(dx, dy) - r) < 0.2 * r)
                v[h] -= 0.5 * (dx * n.x + dy * n.y); // the hole's outward normal is -n
        }
    }
    return v;
}
} // namespace

TEST(MesherFull, Cylinder50k) {
    const MeshResult r = mesh_scene("benchmarks/scenes/cylinder_50k.yaml");
    const QualityReport q = quality_report(r.grid);
    EXPECT_TRUE(Close(static_cast<double>(q.tets), 50000.0, {.rel = 0.1}));
    EXPECT_GT(q.q_mean, 0.949);          // measured 0.95005, A15 (the issue asks 0.93, hopes 0.94)
    EXPECT_GE(q.q_min, 0.75);            // measured 0.750162 (the issue asks 0.73, hopes 0.75)
    EXPECT_GT(q.min_dihedral_deg, 30.0); // measured 33.0 (the goal: no angle under 30)
    EXPECT_EQ(r.stats.boundary_faces_off_surface, 0u);
    EXPECT_TRUE(Close(q.volume, 5 * std::numbers::pi, {.rel = 0.005})); // the 0.5 %
}

TEST(MesherFull, Cylinder500k) {
    // benchmarks/scenes/cylinder_500k.yaml: A15 interior, two shell rings of 88, gradient_below
    // 0.78. Measured 503 489 tets, Q 0.959394 / 0.751752, 31.3 deg, volume -0.064 %; 18.3 s
    // (median of five; the 30 s is a benchmark, benchmarks/RESULTS.md, not asserted).
    const MeshResult r = mesh_scene("benchmarks/scenes/cylinder_500k.yaml");
    const QualityReport q = quality_report(r.grid);
    EXPECT_TRUE(Close(static_cast<double>(q.tets), 500000.0, {.rel = 0.1}));
    EXPECT_GT(q.q_mean, 0.959);          // the issue asks 0.93, hopes 0.94
    EXPECT_GE(q.q_min, 0.75);            // the issue asks 0.73, hopes 0.75
    EXPECT_GT(q.min_dihedral_deg, 30.0); // the goal: no angle under 30
    EXPECT_EQ(r.stats.boundary_faces_off_surface, 0u);
    EXPECT_TRUE(Close(q.volume, 5 * std::numbers::pi, {.rel = 0.001}));
}

TEST(MesherFull, ReactorLikeSceneConformsAndKeepsEveryHole) {
    const MeshResult r = mesh_scene("benchmarks/scenes/reactor.yaml");
    const QualityReport q = quality_report(r.grid);
    EXPECT_EQ(r.stats.interface_crossings, 0u);
    EXPECT_EQ(r.stats.boundary_faces_off_surface, 0u);
    EXPECT_GT(q.q_min, 0.5);   // measured 0.534 (the issue asks 0.6: see the README)
    EXPECT_GT(q.q_mean, 0.89); // measured 0.898 (0.901 before the joint smoothing)
    ASSERT_EQ(q.region_volumes.size(), 2u);
    // Exact volumes: 24 holes and 8 rods of radius 0.1 m, length 1.5 m. The polygonal chords
    // of the 0.1 m holes (about 16 segments at h = 0.05) cost ~2.5 % of each hole's area.
    const double hole = std::numbers::pi * 0.01 * 1.5;
    const double core = std::numbers::pi * 1.5 - 24 * hole;
    EXPECT_TRUE(Close(q.region_volumes[1].second, 8 * hole, {.rel = 0.04}));
    EXPECT_TRUE(Close(q.region_volumes[0].second, core, {.rel = 0.015}));
    // Every empty hole is present: the meshed volume misses 16 holes' worth (within 10 %).
    const double missing = std::numbers::pi * 1.5 - q.volume;
    EXPECT_TRUE(Close(missing, 16 * hole, {.rel = 0.1}));
}

TEST(MesherFull, DemoReactorGeometryHasNoTetAcrossAnInterface) {
    // The demo reactor's seven bodies (papers/reactor3d-2017/reactor_demo.geom.yaml, ~1e5 tets,
    // 2-4 min): before the optimiser kept interior nodes inside their body, smoothing moved drum
    // nodes just into the B4C absorbers and left 80 tets spanning an interface.
    const MeshResult r = mesh_scene("papers/reactor3d-2017/reactor_demo.geom.yaml");
    EXPECT_EQ(r.stats.interface_crossings, 0u);
    const QualityReport q = quality_report(r.grid);
    EXPECT_EQ(q.inverted, 0u);
    EXPECT_GT(q.q_min, 0.4); // measured 0.430
    EXPECT_EQ(q.region_volumes.size(), 7u);
}

TEST(MesherFull, CurvatureSizedReactorSliceKeepsEveryHoleWithin1Percent) {
    // reactor_slice_curvature.yaml: the reactor scene's 24 holes and 8 rods (r = 0.1 m), L = 0.3 m,
    // h = 0.05 m with h <= r / 4 on the hole and rod surfaces (mesh.curvature). Measured with
    // the CLI: 193 550 tets, Q 0.864 / 0.642, holes -0.58 to -0.91 %, core +0.21 %, rods
    // -0.61 %; uniform, the same slice gives Q min 0.532 and holes short by up to 4.1 %.
    const MeshResult r = mesh_scene("benchmarks/scenes/reactor_slice_curvature.yaml");
    const QualityReport q = quality_report(r.grid);
    EXPECT_EQ(r.stats.interface_crossings, 0u);
    EXPECT_EQ(r.stats.boundary_faces_off_surface, 0u);
    EXPECT_GT(q.q_min, 0.6);    // the floor (measured 0.642)
    EXPECT_GT(q.q_mean, 0.855); // measured 0.864
    EXPECT_LT(q.tets, 230000u); // measured 193 550
    const double L = 0.3, hole = std::numbers::pi * 0.01 * L;
    ASSERT_EQ(q.region_volumes.size(), 2u);
    EXPECT_TRUE(Close(q.region_volumes[1].second, 8 * hole, {.rel = 0.01}));
    EXPECT_TRUE(Close(q.region_volumes[0].second, std::numbers::pi * L - 24 * hole, {.rel = 0.01}));
    std::vector<std::array<double, 2>> axes;
    for (const auto& [count, rho] : {std::pair{12, 0.75}, {8, 0.45}, {4, 0.2}})
        for (int k = 0; k < count; ++k) {
            const double a = 2 * std::numbers::pi * k / count;
            axes.push_back({rho * std::cos(a), rho * std::sin(a)});
        }
    const std::vector<double> v = hole_volumes(r.grid, axes, 0.1);
    for (std::size_t h = 0; h < v.size(); ++h)
        EXPECT_TRUE(Close(v[h], hole, {.rel = 0.01})) << "hole " << h;
}
