// The whole pipeline on small objects: quality floor, watertight boundary on the surface,
// meshed volume, conforming multi-region interfaces, and refusals of bad input.
#include "r3d/mesher/mesh_io.hpp"
#include "r3d/mesher/mesher.hpp"
#include "r3d/mesher/optimise.hpp"
#include "r3d/mesher/quality.hpp"
#include "r3d/mesher/scene.hpp"
#include "r3d/testing/approx.hpp"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <numbers>
#include <regex>
#include <set>

using namespace r3d::mesher;
using namespace r3d::geometry;
using r3d::testing::Close;
using r3d::testing::source_path;

namespace {

/// check_mesh found no face off the surface, no boundary edge of more than two boundary faces
/// and no two boundary faces intersecting each other.
void expect_clean_boundary(const MeshStats& st) {
    EXPECT_EQ(st.boundary_faces_off_surface, 0u);
    EXPECT_EQ(st.boundary_edges_nonmanifold, 0u);
    EXPECT_EQ(st.boundary_self_intersections, 0u);
}

/// The scene solver/tests/mesher/data/NAME.yaml.
MeshScene data_scene(const std::string& name) {
    return load_mesh_scene(source_path("solver/tests/mesher/data/" + name + ".yaml"));
}

/// A scene's domain, its features probed at h / 2 in steps of h / 10 (as the CLI does).
Domain scene_domain(const MeshScene& sc) {
    return Domain(sc.bodies, {.probe = 0.5 * sc.options.size, .step = 0.1 * sc.options.size});
}

} // namespace

TEST(Mesher, CylinderIsWatertightGoodAndHasItsVolume) {
    const Domain d({{"bar", 1, make_cylinder({0, 0, 0}, {0, 0, 2}, 0.5)}},
                   {.probe = 0.075, .step = 0.015});
    MeshOptions o;
    o.size = 0.15;
    const MeshResult r = mesh_domain(d, o);
    const QualityReport q = quality_report(r.grid);
    EXPECT_GT(q.tets, 1500u);
    EXPECT_EQ(q.inverted, 0u);
    // Measured 0.901 / 0.656 (the same scene as tests/mesher/data/small.yaml); floors leave room.
    EXPECT_GT(q.q_mean, 0.88);
    EXPECT_GT(q.q_min, 0.55);
    EXPECT_EQ(r.stats.boundary_faces_off_surface, 0u);
    EXPECT_GT(r.stats.boundary_faces, 300u);
    // Chords of the rims cut a little off: within 3 % of pi r^2 L at h = 0.15 (3 h / R = 0.9).
    EXPECT_TRUE(Close(q.volume, std::numbers::pi * 0.25 * 2, {.rel = 0.03}));
}

TEST(Mesher, ARodTwoTetsAcrossHasAManifoldBoundary) {
    // tests/mesher/data/thin_rod.yaml: r = 0.05 m, L = 6 m at h = 0.045 m. Before
    // 2026-12-16 one lateral chord was shared by four boundary faces, two fans of tets with the
    // cell between them removed as outside; the optimiser then moved the lone all-surface tet
    // of one fan over the other (Q min 0.639, and mesh improve refused the mesh as its input).
    // Measured now: 0 such edges, 8002 tets, Q 0.890 / 0.750.
    const MeshScene sc = data_scene("thin_rod");
    const Domain d = scene_domain(sc);
    const MeshResult r = mesh_domain(d, sc.options);
    EXPECT_EQ(r.stats.boundary_edges_nonmanifold, 0u);
    EXPECT_EQ(r.stats.boundary_faces_off_surface, 0u);
    const QualityReport q = quality_report(r.grid);
    EXPECT_GT(q.q_min, 0.7);
    // check_mesh counts such an edge: two tets sharing only the edge (0, 1) of a box's surface.
    TetGrid bow;
    for (const Vec3& x : {Vec3{0, 0, 0}, Vec3{0, 0, 1}, Vec3{1, 0, 0}, Vec3{0, 1, 0},
                          Vec3{-1, 0, 0}, Vec3{0, -1, 0}})
        bow.add_node(x);
    bow.tets = {0, 1, 2, 3, 0, 1, 4, 5};
    bow.region = {1, 1};
    const Domain box({{"box", 1, make_box({-1, -1, 0}, {1, 1, 1})}}, {});
    MeshStats st;
    check_mesh(box, bow, std::vector<NodeKind>(6, NodeKind::surface), 0.1, st);
    EXPECT_EQ(st.boundary_faces, 8u);
    EXPECT_EQ(st.boundary_edges_nonmanifold, 1u);
    // ... and overlapping tets: two corner tets, the second shifted by (0.2, 0.2, 0.2) into the
    // first. Each alone is sound; their boundaries cross (the STL solid's exact test).
    TetGrid two;
    for (const Vec3& o : {Vec3{0, 0, 0}, Vec3{0.2, 0.2, 0.2}})
        for (const Vec3& x : {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}})
            two.add_node(o + x);
    two.tets = {0, 1, 2, 3, 4, 5, 6, 7};
    two.region = {1, 1};
    MeshStats so;
    check_mesh(box, two, std::vector<NodeKind>(8, NodeKind::surface), 0.1, so);
    EXPECT_EQ(so.boundary_edges_nonmanifold, 0u);
    EXPECT_GT(so.boundary_self_intersections, 0u);
    EXPECT_EQ(r.stats.boundary_self_intersections, 0u); // the rod's own boundary
}

TEST(Mesher, PolishRaisesTheMeanAndKeepsTheWorstTets) {
    // The final smoothing passes with the mean rule opened at 0.75 (generation default) against
    // none: both start from the same meshes (the runs with and without midpoint collapses), and
    // no polish move takes a ball's worst tet below min(its worst, 0.75), so the kept mesh's
    // worst tet cannot fall below min(the unpolished one's, 0.75); the mean rises.
    const Domain d({{"bar", 1, make_cylinder({0, 0, 0}, {0, 0, 2}, 0.5)}},
                   {.probe = 0.075, .step = 0.015});
    MeshOptions o;
    o.size = 0.15;
    const QualityReport on = quality_report(mesh_domain(d, o).grid);
    o.optimise.polish_mean_above = 1.0;
    const QualityReport off = quality_report(mesh_domain(d, o).grid);
    EXPECT_GE(on.q_min, std::min(off.q_min, 0.75) - 1e-12);
    // Measured 0.9034 -> 0.9067 (4379 tets, both Q min 0.7268).
    EXPECT_GT(on.q_mean, off.q_mean + 0.002);
}

TEST(Mesher, OdtSmoothingRaisesTheFiveThousandTetCylindersMean) {
    // The 5k cylinder (R = 1 m, L = 5 m, target_tets 6100, ~4.9k tets; benchmarks/scenes/
    // cylinder_5k.yaml before its structured shell, 2026-12-17) with the BCC interior and
    // smooth_below 1.0, with and without the opt-in ODT steps (mesh.advanced: {odt_iterations: 5,
    // odt_surface: true}). Measured: off 0.9117 / 0.7430 (4888 tets), on 0.9156 / 0.7500 (4811
    // tets); with the default smoothing 0.9114 / 0.7437 and 0.9160 / 0.7501; deterministic per
    // seed. The gain is the seed's (1): seeds 2-4 gave +0.0009, -0.0012 (Q min 0.684), +0.0048
    // (default smoothing), which is why ODT is opt-in (mesher README).
    MeshOptions o;
    o.size = size_for_tets(5 * std::numbers::pi, 6100, o.place.lattice_ratio);
    const Domain d({{"cylinder", 1, make_cylinder({0, 0, 0}, {0, 0, 5}, 1.0)}},
                   {.probe = 0.5 * o.size, .step = 0.1 * o.size}); // as the CLI probes
    o.optimise.smooth_below = 1.0;
    const QualityReport off = quality_report(mesh_domain(d, o).grid);
    o.odt_iterations = 5;
    o.odt_surface = true;
    const MeshResult r = mesh_domain(d, o);
    const QualityReport on = quality_report(r.grid);
    EXPECT_GT(on.tets, 4500u);
    EXPECT_LT(on.tets, 5500u);
    EXPECT_EQ(r.stats.boundary_faces_off_surface, 0u);
    EXPECT_GT(on.q_mean, off.q_mean + 0.003);
    EXPECT_GT(on.q_mean, 0.914);
    EXPECT_GE(on.q_min, 0.745);
    EXPECT_TRUE(Close(on.volume, 5 * std::numbers::pi, {.rel = 0.015}));
}

TEST(Mesher, FiveThousandTetCylinderReachesTheMeanOfTheIssue) {
    // benchmarks/scenes/cylinder_5k.yaml: the structured shell (rings of 16, 16, 11, 6 nodes), the
    // axis filled from the A15 lattice moved by lattice_shift [0.5833, 0.0833, 0], and the global
    // mean polish (floor 0.8). Measured: 5154 tets, Q 0.93114 / 0.8049, min dihedral 47.2 deg,
    // volume -1.92 % of 5 pi (16 chords round the rim); the same scene with the BCC lattice and
    // no shift (cylinder_5k_shell.yaml until 2026-12-17): 5130 tets, 0.92974 / 0.8049, 47.2 deg.
    MeshScene sc = load_mesh_scene(source_path("benchmarks/scenes/cylinder_5k.yaml"));
    const Domain d = scene_domain(sc);
    const MeshResult r = mesh_domain(d, sc.options);
    const QualityReport on = quality_report(r.grid);
    EXPECT_GT(on.tets, 4500u);
    EXPECT_LT(on.tets, 5500u);
    EXPECT_EQ(r.stats.boundary_faces_off_surface, 0u);
    EXPECT_GT(on.q_mean, 0.931); // the issue asks 0.93 (deterministic per seed)
    EXPECT_GE(on.q_min, 0.8);    // the polish's floor
    EXPECT_GT(on.min_dihedral_deg, 40.0);
    EXPECT_TRUE(Close(on.volume, 5 * std::numbers::pi, {.rel = 0.025}));
    sc.options.place.lattice = Lattice::bcc;
    sc.options.place.lattice_shift = {0, 0, 0};
    const QualityReport bcc = quality_report(mesh_domain(d, sc.options).grid);
    EXPECT_GT(on.q_mean, bcc.q_mean + 0.001); // the shifted A15 axis fill's gain (+0.0014)
}

TEST(Mesher, A15LatticeRaisesTheMeanAtTheSameTetCount) {
    // A cylinder R = 0.5 m, L = 2 m at h = 0.08 m with the default BCC interior and with the
    // opt-in A15 lattice (mesh.advanced.lattice) at BCC's tet count. Measured: BCC 31 828 tets,
    // Q 0.9273 / 0.7159; A15 32 248 tets, 0.9423 / 0.7389 (its interior tets 0.95-0.99 against
    // BCC's 0.9487 each).
    const Domain d({{"bar", 1, make_cylinder({0, 0, 0}, {0, 0, 2}, 0.5)}},
                   {.probe = 0.04, .step = 0.008});
    MeshOptions o;
    o.size = 0.08;
    const QualityReport bcc = quality_report(mesh_domain(d, o).grid);
    o.place.lattice = Lattice::a15;
    const MeshResult r = mesh_domain(d, o);
    const QualityReport a15 = quality_report(r.grid);
    EXPECT_TRUE(Close(static_cast<double>(a15.tets), static_cast<double>(bcc.tets), {.rel = 0.03}));
    EXPECT_GT(a15.q_mean, bcc.q_mean + 0.012);
    EXPECT_GT(a15.q_min, bcc.q_min);
    EXPECT_EQ(r.stats.boundary_faces_off_surface, 0u);
    EXPECT_TRUE(Close(a15.volume, 0.5 * std::numbers::pi, {.rel = 0.01}));
}

TEST(Mesher, RodInAHoleConformsAtTheInterface) {
    const auto block = make_difference(make_box({0, 0, 0}, {1, 1, 1}),
                                       {make_cylinder({0.5, 0.5, -0.1}, {0.5, 0.5, 1.1}, 0.25)});
    const auto rod = make_cylinder({0.5, 0.5, 0}, {0.5, 0.5, 1}, 0.25);
    const Domain d({{"block", 1, block}, {"rod", 2, rod}}, {.probe = 0.05, .step = 0.01});
    MeshOptions o;
    o.size = 0.1;
    const MeshResult r = mesh_domain(d, o);
    const QualityReport q = quality_report(r.grid);
    EXPECT_EQ(r.stats.interface_crossings, 0u);
    EXPECT_EQ(r.stats.boundary_faces_off_surface, 0u);
    ASSERT_EQ(q.region_volumes.size(), 2u);
    const double rod_v = std::numbers::pi * 0.0625;
    EXPECT_TRUE(Close(q.region_volumes[1].second, rod_v, {.rel = 0.03}));
    EXPECT_TRUE(Close(q.region_volumes[0].second, 1.0 - rod_v, {.rel = 0.02}));
    EXPECT_GT(q.q_min, 0.3);
}

// `mesh improve` on a poor mesh from another generator: gmsh 4.8 (Delaunay + its optimiser) on
// benchmarks/mesh_compare/cylinder.geo at h = 0.3 (R = 1 m, L = 5 m; 3018 tets, 777 nodes,
// Q 0.782 / 0.300), committed as tests/mesher/data/gmsh_cylinder_3k.msh (msh 4.1).
/// That mesh improved as `reactor3d mesh improve` does (with `--lift` if `lift`); the input's
/// report in q0. Measured 0.895 / 0.750 either way with the re-sampled boundary (candidate (d));
/// the best of (a)-(c) alone gave 0.861 / 0.712, which the floors checked here refuse.
static MeshResult improve_gmsh_3k(bool lift, QualityReport& q0, QualityReport& q) {
    TetGrid in = read_mesh(R3D_SOURCE_DIR "/solver/tests/mesher/data/gmsh_cylinder_3k.msh");
    check_and_repair(in, "gmsh_cylinder_3k.msh");
    q0 = quality_report(in);
    ImproveOptions o;
    o.optimise.passes = 8;
    o.relax.max_steps = 300;
    o.lift = lift;
    MeshResult r = improve_mesh(in, o);
    q = quality_report(r.grid);
    EXPECT_EQ(q.inverted, 0u);
    EXPECT_GT(q.q_mean, 0.88);
    EXPECT_GT(q.q_min, 0.73);
    EXPECT_EQ(r.stats.boundary_faces_off_surface, 0u);
    return r;
}

TEST(Mesher, ImproveRaisesAGmshCylinderToTheMeshersOwnQuality) {
    QualityReport q0, q;
    const MeshResult r = improve_gmsh_3k(false, q0, q);
    // Every boundary face on the input's surface; the node count within 10 % of the input's;
    // the volume within 2.5 % of the input's (measured -1.69 %: the new boundary faces are
    // chords of gmsh's facets, which are chords of the cylinder; coarse here, 3 h / R = 0.9).
    EXPECT_GT(r.stats.boundary_faces, 300u);
    EXPECT_TRUE(Close(static_cast<double>(q.nodes), static_cast<double>(q0.nodes), {.rel = 0.1}));
    EXPECT_TRUE(Close(q.volume, q0.volume, {.rel = 0.025}));
}

// `mesh improve --lift` on the same mesh: the boundary nodes on the lateral face go from the
// chords of gmsh's facets onto the cubic (PN) triangles through gmsh's nodes, which lie on the
// cylinder. Measured: the kept (re-sampled) candidate's volume -1.69 % -> -0.67 % of the
// input's, its lateral boundary nodes' mean r - R -0.0062 -> -0.0008 m (gmsh's: 0 to 1e-16),
// Q min unchanged (0.7509; no ball may fall below the mesh's worst).
TEST(Mesher, ImproveLiftPutsTheNewBoundaryNodesBackOnTheCylinder) {
    QualityReport q0, q;
    const MeshResult r = improve_gmsh_3k(true, q0, q);
    EXPECT_TRUE(Close(q.volume, q0.volume, {.rel = 0.01})); // -1.69 % without the lift
    // The lateral boundary nodes (off the caps z = 0, 5) against the cylinder R = 1.
    std::set<std::int32_t> lateral;
    for (std::int32_t v : boundary_faces(r.grid)) {
        const auto p = r.grid.node(static_cast<std::size_t>(v));
        if (p.z > 1e-9 && p.z < 5 - 1e-9)
            lateral.insert(v);
    }
    ASSERT_GT(lateral.size(), 200u);
    double dev = 0;
    for (std::int32_t v : lateral) {
        const auto p = r.grid.node(static_cast<std::size_t>(v));
        dev += std::hypot(p.x, p.y) - 1.0;
    }
    dev /= static_cast<double>(lateral.size());
    EXPECT_LT(std::abs(dev), 0.002); // -0.0062 m without the lift: the chords' mean sagitta
}

TEST(Mesher, CurvatureSizingRefinesTheHoleAndKeepsItsVolume) {
    // The rod-in-a-hole block with a thinner rod (r = 0.15 m) at h = 0.1: uniform, the hole is a
    // polygon of ~12 chords (an inscribed 12-gon loses 4.5 % of the area); with h <= r / 4 on
    // the cylinder (graded back at 0.3) it has ~30 and loses ~0.7 % (measured 0.6 %).
    const double r = 0.15;
    const auto block = make_difference(make_box({0, 0, 0}, {1, 1, 1}),
                                       {make_cylinder({0.5, 0.5, -0.1}, {0.5, 0.5, 1.1}, r)});
    const auto rod = make_cylinder({0.5, 0.5, 0}, {0.5, 0.5, 1}, r);
    const Domain d({{"block", 1, block}, {"rod", 2, rod}}, {.probe = 0.05, .step = 0.01});
    Sizing sz;
    sz.h = 0.1;
    sz.curvature = 0.25;
    sz.curvature_rate = 0.3;
    const SizeField sf(d, sz);
    EXPECT_TRUE(sf.refined());
    EXPECT_TRUE(Close(sf.h_min(), 0.0375, {.rel = 1e-14}));
    EXPECT_TRUE(Close(sf({0.5 + r, 0.5, 0.5}), 0.0375, {.rel = 1e-12}));       // on the hole
    EXPECT_TRUE(Close(sf({0.5 + r + 0.1, 0.5, 0.5}), 0.0675, {.rel = 1e-12})); // 0.1 m off
    EXPECT_TRUE(Close(sf({0.5, 0.5, 0.5}), 0.0375 + 0.3 * r, {.rel = 1e-12})); // rod axis
    EXPECT_EQ(sf({0.05, 0.05, 0.5}), 0.1);                                     // far: h
    const double rod_v = std::numbers::pi * r * r;
    // Measured with the CLI: Q 0.862 / 0.687 (uniform 0.879 / 0.680), rod -0.62 %, block +0.05 %.
    // With the A15 interior lattice where h(x) = h (the refined parts near the hole get the
    // thinned fine BCC lattice as with BCC): 32 287 tets, 0.8629 / 0.6846, rod -0.62 %, block
    // +0.05 %; on a block this refined the lattice changes little (on the reactor slice it lifts
    // Q min, README).
    for (Lattice l : {Lattice::bcc, Lattice::a15}) {
        MeshOptions o;
        o.size = 0.1;
        o.place.sizing = sz;
        o.place.lattice = l;
        const MeshResult m = mesh_domain(d, o);
        const QualityReport q = quality_report(m.grid);
        EXPECT_EQ(m.stats.interface_crossings, 0u);
        EXPECT_EQ(m.stats.boundary_faces_off_surface, 0u);
        ASSERT_EQ(q.region_volumes.size(), 2u);
        EXPECT_TRUE(Close(q.region_volumes[1].second, rod_v, {.rel = 0.01}));
        EXPECT_TRUE(Close(q.region_volumes[0].second, 1.0 - rod_v, {.rel = 0.005}));
        EXPECT_GT(q.q_min, 0.6);
        EXPECT_GT(q.q_mean, 0.84);
    }
    // Uniform at the same h the rod is short by more than 2 %.
    MeshOptions u;
    u.size = 0.1;
    const QualityReport qu = quality_report(mesh_domain(d, u).grid);
    ASSERT_EQ(qu.region_volumes.size(), 2u);
    EXPECT_LT(qu.region_volumes[1].second, 0.98 * rod_v);
}

TEST(Mesher, ThicknessSizingMeshesAPlateThinnerThanTheSize) {
    // tests/mesher/data/thin_plate.yaml: a 0.6 x 0.6 m plate 0.06 m thick at h = 0.1 with
    // `thickness: {across: 2}`; uniform, the size is refused (more than half the thickness).
    const MeshScene sc = data_scene("thin_plate");
    const double h = sc.options.size;
    const Domain d = scene_domain(sc);
    const Sizing& sz = sc.options.place.sizing;
    EXPECT_EQ(sz.thickness, 2.0);
    EXPECT_EQ(sz.thickness_min, 0.25 * h); // the default floor
    const SizeField sf(d, sz);
    ASSERT_TRUE(sf.refined());
    // A ray from a face crosses the plate in 0.06 m (the bisection to 1e-9 of its range): h0 =
    // 0.03 there, so h is 0.03 on the faces, +0.3 per metre off them, and h far away. On an
    // edge or corner the normal is a mixed one and the ray longer (up to 0.117 m measured).
    EXPECT_TRUE(Close(sf.h_min(), 0.03, {.rel = 1e-6}));
    std::size_t on_faces = 0;
    for (const auto& t : sf.thin_samples()) {
        const bool face = t.p.x > 0.01 && t.p.x < 0.59 && t.p.y > 0.01 && t.p.y < 0.59;
        ASSERT_TRUE(face ? Close(t.h0, 0.03, {.rel = 1e-6}) : t.h0 >= 0.03 && t.h0 < h)
            << t.p.x << " " << t.p.y << " " << t.p.z << ": " << t.h0;
        on_faces += face;
    }
    EXPECT_GT(on_faces, 2 * 13 * 13u); // both faces, sampled 0.04 m apart
    const double top = sf({0.3, 0.3, 0.06});
    EXPECT_GE(top, 0.03 * (1 - 1e-6));
    EXPECT_LE(top, 0.03 + 0.3 * 0.03); // a sample within 0.03 m (they are 0.04 m apart)
    const double above = sf({0.3, 0.3, 0.06 + 0.1}); // 0.1 m off: 0.03 + 0.3 sqrt(0.1^2 + d^2)
    EXPECT_GE(above, 0.06 * (1 - 1e-6));
    EXPECT_LE(above, 0.06 + 0.0015);
    EXPECT_EQ(sf({0.3, 0.3, 2.0}), h);
    // A 1 m cube at the same h has no thin part: its edges and corners do not count (a ray
    // from a face near an edge runs along the other face and leaves the cube opposite).
    const Domain cube({{"cube", 1, make_box({0, 0, 0}, {1, 1, 1})}}, {});
    EXPECT_FALSE(SizeField(cube, sz).refined());
    // Nor does an 80-degree edge (the cube cut by a plane leaning 10 degrees out at x = 0.5):
    // a ray from the top face 0.03 m from it meets the cut 0.17 m down, under the 0.2 m reach,
    // but through a face whose normal is 100 degrees from the top's, not facing back.
    const double c = std::cos(10 * std::numbers::pi / 180),
                 s10 = std::sin(10 * std::numbers::pi / 180);
    const Domain wedge({{"wedge", 1,
                         make_intersection({make_box({0, 0, 0}, {1, 1, 1}),
                                            make_half_space({0.5, 0, 1}, {c, 0, -s10})})}},
                       {});
    EXPECT_FALSE(SizeField(wedge, sz).refined());
    // The mesh: watertight on the surface, manifold, the exact volume (a box), and the quality.
    // Measured with the CLI: 4656 tets, Q 0.863 / 0.678, min dihedral 30.4 degrees.
    const MeshResult r = mesh_domain(d, sc.options);
    expect_clean_boundary(r.stats);
    const QualityReport q = quality_report(r.grid);
    EXPECT_EQ(q.inverted, 0u);
    EXPECT_TRUE(Close(q.volume, 0.6 * 0.6 * 0.06, {.rel = 1e-9}));
    EXPECT_GT(q.tets, 3000u);
    EXPECT_GT(q.q_min, 0.6);
    EXPECT_GT(q.q_mean, 0.83);
}

TEST(Mesher, OptimiserKeepsBoundaryFacesOnTheSurface) {
    // Four sharp features where the optimiser's moves had spoilt a clean boundary (the
    // unoptimised meshes have no defect): a 33-degree knife edge (2 faces pulled across it, off
    // the surface), the rim of a sphere-cylinder lens (the boundary folded: 9 pairs of faces
    // intersecting each other), the concave rim of a sphere's bite out of a cylinder (2
    // boundary edges of four faces, made by collapses) and the 33-degree rim of a thin box cut
    // by a sphere (21 pairs: rim nodes slid past each other). Measured with the CLI after the
    // test was added: knife 15 379 tets, Q 0.918 / 0.702; lens 1756 tets, 0.800 / 0.529 (0.788
    // / 0.557 with the fold); bite 9283 tets, 0.899 / 0.568 (0.899 / 0.609 with the two edges);
    // thin knife 4816 tets, 0.861 / 0.553 (4913, 0.862 / 0.552 with the 21 pairs).
    for (const char* name : {"knife_edge", "lens", "cylinder_minus_sphere", "thin_knife"}) {
        SCOPED_TRACE(name);
        const MeshScene sc = data_scene(name);
        const Domain d = scene_domain(sc);
        MeshOptions raw = sc.options;
        raw.optimise_enabled = false;
        const MeshResult r0 = mesh_domain(d, raw);
        expect_clean_boundary(r0.stats);
        const MeshResult r = mesh_domain(d, sc.options);
        expect_clean_boundary(r.stats);
        const QualityReport q = quality_report(r.grid), q0 = quality_report(r0.grid);
        EXPECT_EQ(q.inverted, 0u);
        // The optimiser did its work (unoptimised: Q min 0.036, 0.004, 0.034, 0.015, mean 0.901,
        // 0.760, 0.883, 0.830).
        EXPECT_GT(q.q_min, 0.5);
        EXPECT_LT(q0.q_min, 0.1);
        EXPECT_GT(q.q_mean, q0.q_mean + 0.01);
    }
}

TEST(Mesher, PeelingOpensNoPocketUnderAFlatTet) {
    // tests/mesher/data/rod_pocket.yaml: a rod r = 0.0351 m, 1.5 h. Peeling had removed a tet
    // of four lateral nodes from under a flat one, which left a pocket whose roof faced in (the
    // unoptimised mesh had 1 such face and no defect check_mesh counts); the optimiser then
    // folded the roof over the surface: 5 pairs of boundary faces intersecting, Q min 0.632.
    // Measured now with the CLI: 1337 tets, Q 0.858 / 0.750.
    const MeshScene sc = data_scene("rod_pocket");
    const Domain d = scene_domain(sc);
    const Vec3 a{0.2810, 0.8538, 0.6023}, b{0.4089, 0.2705, 0.6193}; // the scene's rod
    const double radius = 0.0351;
    const Vec3 axis = normalized(b - a);
    // Lateral boundary faces (all three nodes on the rod's side) whose outward normal points
    // towards the axis.
    const auto facing_in = [&](const TetGrid& g) {
        const auto bf = boundary_faces(g);
        int in = 0, lateral = 0;
        for (std::size_t f = 0; f + 2 < bf.size(); f += 3) {
            Vec3 p[3];
            bool side = true;
            for (int k = 0; k < 3; ++k) {
                p[k] = g.node(static_cast<std::size_t>(bf[f + static_cast<std::size_t>(k)]));
                const Vec3 r = p[k] - a - dot(p[k] - a, axis) * axis;
                side = side && std::abs(norm(r) - radius) < 1e-6;
            }
            if (!side)
                continue;
            ++lateral;
            const Vec3 c = (p[0] + p[1] + p[2]) * (1.0 / 3.0);
            const Vec3 radial = c - a - dot(c - a, axis) * axis;
            in += dot(cross(p[1] - p[0], p[2] - p[0]), radial) < 0;
        }
        EXPECT_GT(lateral, 300);
        return in;
    };
    MeshOptions raw = sc.options;
    raw.optimise_enabled = false;
    EXPECT_EQ(facing_in(mesh_domain(d, raw).grid), 0);
    const MeshResult r = mesh_domain(d, sc.options);
    expect_clean_boundary(r.stats);
    EXPECT_EQ(facing_in(r.grid), 0);
    const QualityReport q = quality_report(r.grid);
    EXPECT_EQ(q.inverted, 0u);
    EXPECT_GT(q.q_min, 0.7);
}

TEST(Mesher, BoundaryRepairRemovesTheDelaunayStagesDefects) {
    // Two unions whose Delaunay stage leaves defects where the primitives join (repair off,
    // unoptimised; measured with the CLI): two cones 2 boundary edges of four faces and 1 face
    // off the surface, repaired by dropping interior nodes; a cone and a thin box 1 and 1, which
    // need added boundary nodes. Repaired and optimised: 4101 tets, Q 0.884 / 0.572, and 2690
    // tets, 0.877 / 0.706.
    for (const char* name : {"two_cones", "cone_and_fin"}) {
        SCOPED_TRACE(name);
        const MeshScene sc = data_scene(name);
        const Domain d = scene_domain(sc);
        MeshOptions raw = sc.options;
        raw.optimise_enabled = false;
        MeshOptions off = raw;
        off.repair_rounds = 0;
        const MeshStats s_off = mesh_domain(d, off).stats;
        EXPECT_EQ(s_off.repair_rounds, 0);
        EXPECT_GE(s_off.boundary_edges_nonmanifold, 1u);
        EXPECT_GE(s_off.boundary_faces_off_surface, 1u);
        const MeshResult r0 = mesh_domain(d, raw);
        EXPECT_GE(r0.stats.repair_rounds, 1);
        expect_clean_boundary(r0.stats);
        const MeshResult r = mesh_domain(d, sc.options);
        expect_clean_boundary(r.stats);
        const QualityReport q = quality_report(r.grid);
        EXPECT_EQ(q.inverted, 0u);
        EXPECT_GT(q.q_min, 0.5);
        EXPECT_GT(q.q_mean, 0.86);
    }
}

TEST(Mesher, EmptyCsgResultIsRefusedByName) {
    const auto nothing =
        make_difference(make_box({0, 0, 0}, {1, 1, 1}), {make_box({-1, -1, -1}, {2, 2, 2})});
    try {
        Domain d({{"ghost", 1, nothing}}, {});
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("body 'ghost' is empty"), std::string::npos);
    }
}

TEST(Mesher, EmptyIntersectionsAreRefusedByName) {
    // Disjoint primitives: with disjoint boxes (the bounding box is empty), and with overlapping
    // boxes but no common point (two spheres whose boxes meet at a corner region).
    const auto apart =
        make_intersection({make_sphere({0, 0, 0}, 0.5), make_sphere({2, 0, 0}, 0.5)});
    const auto corner =
        make_intersection({make_sphere({0, 0, 0}, 0.5), make_sphere({0.6, 0.6, 0.6}, 0.5)});
    for (const auto& [shape, why] :
         {std::pair{apart, "is empty (its bounding box is empty)"},
          std::pair{corner, "is empty: no point of its bounding box is inside"}}) {
        try {
            Domain d({{"nothing", 1, shape}}, {});
            ADD_FAILURE() << why;
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find(std::string("body 'nothing' ") + why),
                      std::string::npos)
                << e.what();
        }
    }
}

/// The message of the std::invalid_argument a domain of these two boxes throws ("" if none).
std::string overlap_refusal(const Vec3& lo2, const Vec3& hi2, double step) {
    try {
        Domain d({{"left", 1, make_box({0, 0, 0}, {1, 1, 1})}, {"right", 2, make_box(lo2, hi2)}},
                 {.probe = 0.05, .step = step});
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}

TEST(Mesher, OverlappingBodiesAreRefusedWithAPointInsideBoth) {
    const double step = 0.01; // the overlap depth: a point deeper than it in both is always found
    const std::string m = overlap_refusal({0.7, 0.2, 0.2}, {1.7, 0.8, 0.8}, step);
    const std::regex re(R"(bodies 'left' and 'right' overlap: the point \(([-\d.e]+), ([-\d.e]+), )"
                        R"(([-\d.e]+)\) m is inside both \(more than 0.005 m deep in each\))");
    std::smatch g;
    ASSERT_TRUE(std::regex_search(m, g, re)) << m;
    const Vec3 x{std::stod(g[1]), std::stod(g[2]), std::stod(g[3])};
    EXPECT_LT(make_box({0, 0, 0}, {1, 1, 1})->sdf(x), -0.5 * step);
    EXPECT_LT(make_box({0.7, 0.2, 0.2}, {1.7, 0.8, 0.8})->sdf(x), -0.5 * step);
    // A slab of overlap 2.4 steps thick (1.2 steps deep in each body) is found; a slab of
    // 0.8 steps (0.4 deep in each) is below the resolution and never reported.
    EXPECT_NE(overlap_refusal({1 - 2.4 * step, 0, 0}, {2, 1, 1}, step).find("overlap"),
              std::string::npos);
    EXPECT_EQ(overlap_refusal({1 - 0.8 * step, 0, 0}, {2, 1, 1}, step), "");
    // Touching bodies (a shared face, a rod filling its hole) are not overlapping.
    EXPECT_EQ(overlap_refusal({1, 0, 0}, {2, 1, 1}, step), "");
    const auto block = make_difference(make_box({-1, -1, 0}, {1, 1, 1}),
                                       {make_cylinder({0, 0, -1}, {0, 0, 2}, 0.3)});
    EXPECT_NO_THROW(
        Domain({{"block", 1, block}, {"rod", 2, make_cylinder({0, 0, 0}, {0, 0, 1}, 0.3)}},
               {.probe = 0.05, .step = step}));
    // The rod without its hole overlaps the block everywhere along it.
    try {
        Domain({{"block", 1, make_box({-1, -1, 0}, {1, 1, 1})},
                {"rod", 2, make_cylinder({0, 0, 0}, {0, 0, 1}, 0.3)}},
               {.probe = 0.05, .step = step});
        ADD_FAILURE();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("bodies 'block' and 'rod' overlap"), std::string::npos)
            << e.what();
    }
}

TEST(Mesher, SizeForTetsFollowsTheBccCount) {
    // 12 tets per cube of edge h: 12 V / h^3 tets.
    EXPECT_TRUE(Close(size_for_tets(12.0, 1000.0), 0.1 * std::cbrt(144.0), {.rel = 1e-14}));
    EXPECT_THROW(size_for_tets(-1.0, 10.0), std::invalid_argument);
}

TEST(Mesher, GradedSizingIsFineAtFeaturesAndCoarseAway) {
    // A cylinder R = 0.5, L = 2: h = 0.08 at the rim circles, growing by 0.5 per metre of
    // distance to h_max = 0.2 (reached 0.24 m from a rim).
    const Domain d({{"bar", 1, make_cylinder({0, 0, 0}, {0, 0, 2}, 0.5)}},
                   {.probe = 0.04, .step = 0.008});
    MeshOptions o;
    o.size = 0.08;
    o.place.sizing.h_max = 0.2;
    o.place.sizing.grading = 0.5;
    const MeshResult graded = mesh_domain(d, o);
    MeshOptions u;
    u.size = 0.08;
    const MeshResult uniform = mesh_domain(d, u);
    // Mean edge length of tets near a rim (centroid within 0.1 m) and near the middle (z in
    // [0.8, 1.2], more than 0.8 m from both rims).
    auto mean_edge = [](const TetGrid& g, bool near_rim) {
        double sum = 0;
        int n = 0;
        for (std::size_t t = 0; t < g.num_tets(); ++t) {
            const Vec3 c =
                (g.corner(t, 0) + g.corner(t, 1) + g.corner(t, 2) + g.corner(t, 3)) * 0.25;
            const double rho = std::hypot(c.x, c.y);
            const double to_rim =
                std::min(std::hypot(rho - 0.5, c.z), std::hypot(rho - 0.5, c.z - 2));
            if (near_rim ? to_rim > 0.1 : std::abs(c.z - 1) > 0.2)
                continue;
            for (int a = 0; a < 4; ++a)
                for (int b = a + 1; b < 4; ++b)
                    sum += norm(g.corner(t, a) - g.corner(t, b));
            n += 6;
        }
        return sum / n;
    };
    const double rim = mean_edge(graded.grid, true), mid = mean_edge(graded.grid, false);
    EXPECT_LT(rim, 0.125);     // measured 0.113 (h = 0.08 to 0.13 within 0.1 m of a rim)
    EXPECT_GT(mid, 1.4 * rim); // measured 0.172: coarser away from the rims
    EXPECT_LT(graded.grid.num_nodes(), uniform.grid.num_nodes() / 2);
    const QualityReport q = quality_report(graded.grid);
    EXPECT_EQ(q.inverted, 0u);
    EXPECT_EQ(graded.stats.boundary_faces_off_surface, 0u);
    EXPECT_GT(q.q_min, 0.2);
    EXPECT_TRUE(Close(q.volume, std::numbers::pi * 0.25 * 2, {.rel = 0.03}));
}
