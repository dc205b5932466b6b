// Local optimisation: each transformation improves the worst tet, keeps the volume and the
// boundary, and never inverts a tet.
#include "r3d/mesher/delaunay.hpp"
#include "r3d/mesher/optimise.hpp"
#include "r3d/mesher/quality.hpp"
#include "r3d/testing/approx.hpp"

#include <algorithm>
#include <gtest/gtest.h>

using namespace r3d::mesher;
using r3d::testing::Close;

namespace {
double total_volume(const TetGrid& g) {
    double v = 0;
    for (std::size_t t = 0; t < g.num_tets(); ++t)
        v += signed_volume(g.corner(t, 0), g.corner(t, 1), g.corner(t, 2), g.corner(t, 3));
    return v;
}
std::vector<std::int32_t> sorted_faces(const TetGrid& g) {
    auto f = boundary_faces(g);
    std::vector<std::int32_t> out;
    for (std::size_t i = 0; i < f.size(); i += 3) {
        std::array<std::int32_t, 3> k{f[i], f[i + 1], f[i + 2]};
        std::sort(k.begin(), k.end());
        out.insert(out.end(), k.begin(), k.end());
    }
    return out;
}
NodeConstraints all_fixed_boundary(const TetGrid& g) {
    NodeConstraints c;
    c.mobility.assign(g.num_nodes(), NodeMobility::free);
    const auto f = boundary_faces(g);
    for (std::int32_t v : f)
        c.mobility[static_cast<std::size_t>(v)] = NodeMobility::fixed;
    c.project = [](std::size_t, Vec3&) { return true; };
    return c;
}
// A 4 x 4 x 4 cube grid with a node at each cell centre, the last centre pushed to
// (2.88, 2.2, 2.83): its Delaunay tets around that node are poor.
std::vector<Vec3> displaced_cube_points() {
    std::vector<Vec3> pts;
    for (int k = 0; k <= 3; ++k)
        for (int j = 0; j <= 3; ++j)
            for (int i = 0; i <= 3; ++i)
                pts.push_back({double(i), double(j), double(k)});
    for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 3; ++i)
                pts.push_back({i + 0.5, j + 0.5, k + 0.5});
    pts.back() = {2.5 + 0.38, 2.5 - 0.3, 2.5 + 0.33};
    return pts;
}
TetGrid delaunay_grid(const std::vector<Vec3>& pts, std::int32_t region) {
    TetGrid g;
    for (const Vec3& p : pts)
        g.add_node(p);
    g.tets = delaunay_tets(pts);
    g.region.assign(g.num_tets(), region);
    return g;
}
// The displaced-node cube's grid (region 3) with its boundary fixed; with `hook`, the
// admissibility hook keeps node `moved` at x >= `limit` and counts how often it was asked.
NodeConstraints hooked_cube(const TetGrid& g, std::size_t moved, bool hook, double limit,
                            std::size_t& asked) {
    NodeConstraints c = all_fixed_boundary(g);
    if (hook)
        c.admissible = [&asked, moved, limit](std::size_t i, std::int32_t region, const Vec3& y) {
            EXPECT_EQ(region, 3);
            asked += i == moved;
            return i != moved || y.x >= limit;
        };
    return c;
}
} // namespace

TEST(Optimise, ThreeTwoFlipRemovesTheBadEdge) {
    // Three needles around the long edge (3, 4) that pierces the triangle (0, 1, 2); the two
    // tets over that triangle (apex height = the regular tet's 1.41) are near regular.
    TetGrid g;
    for (const Vec3& p : {Vec3{1, 0, 0}, Vec3{-0.5, 0.866, 0}, Vec3{-0.5, -0.866, 0},
                          Vec3{0, 0, 1.4}, Vec3{0, 0, -1.4}})
        g.add_node(p);
    g.tets = {3, 4, 0, 1, 3, 4, 1, 2, 3, 4, 2, 0};
    for (std::size_t t = 0; t < 3; ++t)
        if (signed_volume(g.corner(t, 0), g.corner(t, 1), g.corner(t, 2), g.corner(t, 3)) < 0)
            std::swap(g.tets[4 * t], g.tets[4 * t + 1]);
    g.region = {1, 1, 1};
    const double v0 = total_volume(g);
    const double q0 = quality_report(g).q_min;
    OptimiseOptions o;
    o.smoothing = false;
    o.boundary_flips = false;
    const OptimiseStats st = optimise(g, all_fixed_boundary(g), o);
    EXPECT_EQ(st.edge_removals, 1u);
    EXPECT_EQ(g.num_tets(), 2u);
    EXPECT_TRUE(Close(total_volume(g), v0, {.rel = 1e-12}));
    EXPECT_GT(quality_report(g).q_min, q0 + 0.2);
}

TEST(Optimise, SmoothingRecentresADisplacedNodeAndKeepsTheBoundary) {
    // A cube's corners + a BCC-like interior: Delaunay of a cube grid with one node pushed.
    const std::vector<Vec3> pts = displaced_cube_points();
    TetGrid g = delaunay_grid(pts, 1);
    const double v0 = total_volume(g);
    const auto faces0 = sorted_faces(g);
    const QualityReport before = quality_report(g);
    const OptimiseStats st = optimise(g, all_fixed_boundary(g), OptimiseOptions{});
    const QualityReport after = quality_report(g);
    EXPECT_GT(st.smoothed, 0u);
    EXPECT_GT(after.q_min, before.q_min + 0.1);
    EXPECT_GE(after.q_mean, before.q_mean);
    EXPECT_EQ(after.inverted, 0u);
    EXPECT_TRUE(Close(total_volume(g), v0, {.rel = 1e-12}));
    // Boundary flips may swap diagonals on a cube face, but every boundary face stays on one,
    // and the boundary area stays 6 x 9 m^2.
    const auto f = boundary_faces(g);
    double area = 0;
    for (std::size_t i = 0; i < f.size(); i += 3) {
        const Vec3 a = g.node(f[i]), b = g.node(f[i + 1]), c = g.node(f[i + 2]);
        area += 0.5 * r3d::geometry::norm(r3d::geometry::cross(b - a, c - a));
        const bool on_face = (a.x == b.x && b.x == c.x && (a.x == 0 || a.x == 3)) ||
                             (a.y == b.y && b.y == c.y && (a.y == 0 || a.y == 3)) ||
                             (a.z == b.z && b.z == c.z && (a.z == 0 || a.z == 3));
        EXPECT_TRUE(on_face);
    }
    EXPECT_TRUE(Close(area, 54.0, {.rel = 1e-12}));
    // Without boundary flips the boundary triangulation is untouched.
    TetGrid g2 = delaunay_grid(pts, 1);
    OptimiseOptions o;
    o.boundary_flips = false;
    optimise(g2, all_fixed_boundary(g2), o);
    EXPECT_EQ(sorted_faces(g2), faces0);
}

TEST(Optimise, FreeNodesStayWhereTheAdmissibilityHookAllows) {
    // The displaced-node cube of the test above: smoothing recentres the node (2.88, 2.2, 2.83)
    // towards its cube centre (2.5, 2.5, 2.5). With a hook that keeps every free node at
    // x >= 2.8 (as the mesher keeps interior nodes inside their body), no move may take it past.
    const std::vector<Vec3> pts = displaced_cube_points();
    const std::size_t moved = pts.size() - 1;
    const auto run = [&](bool hook, std::size_t& asked) {
        TetGrid g = delaunay_grid(pts, 3);
        const NodeConstraints c = hooked_cube(g, moved, hook, 2.8, asked);
        OptimiseOptions o;
        o.collapse = false; // keep the node (a collapse would drop it)
        o.flips = false;
        optimise(g, c, o);
        return g.node(moved);
    };
    std::size_t asked = 0;
    const Vec3 free_x = run(false, asked);
    EXPECT_LT(free_x.x, 2.7); // without the hook it goes most of the way to 2.5
    const Vec3 held = run(true, asked);
    EXPECT_GT(asked, 0u);
    EXPECT_GE(held.x, 2.8);
    EXPECT_GT(r3d::geometry::norm(held - pts[moved]), 0.05); // it still moved, in y and z
}

TEST(Optimise, PlanarBoundaryNodesSlideInTheirPlaneOnly) {
    TetGrid g;
    for (const Vec3& p : {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}})
        g.add_node(p);
    g.tets = {0, 1, 2, 3};
    g.region = {1};
    const NodeConstraints c = boundary_constraints(g);
    // A corner of a single tet has three non-coplanar faces: fixed.
    for (auto m : c.mobility)
        EXPECT_EQ(m, NodeMobility::fixed);
}

TEST(Optimise, LongEdgeSplitHalvesANeedle) {
    // One tet with the long edge (0, 1): Q = 0.316; cut at its midpoint, both halves have
    // Q = 0.637 (computed independently). No flip applies to a single tet.
    TetGrid g;
    for (const Vec3& p : {Vec3{-1, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 0.5, 0}, Vec3{0, 0.25, 0.43}})
        g.add_node(p);
    g.tets = {0, 1, 2, 3};
    g.region = {1};
    const double v0 = total_volume(g);
    EXPECT_TRUE(Close(quality_report(g).q_min, 0.31628, {.abs = 1e-4}));
    NodeConstraints c = all_fixed_boundary(g);
    std::vector<std::size_t> split_ends;
    c.split = [&](std::size_t a, std::size_t b, std::size_t id, Vec3&, NodeMobility& m) {
        split_ends = {a, b, id};
        m = NodeMobility::fixed; // it lies on the boundary edge
        return true;
    };
    const OptimiseStats st = optimise(g, c, OptimiseOptions{});
    EXPECT_EQ(st.splits, 1u);
    ASSERT_EQ(split_ends.size(), 3u);
    EXPECT_EQ(std::min(split_ends[0], split_ends[1]), 0u);
    EXPECT_EQ(std::max(split_ends[0], split_ends[1]), 1u);
    EXPECT_EQ(g.num_nodes(), 5u);
    EXPECT_EQ(g.num_tets(), 2u);
    EXPECT_TRUE(Close(g.x[4], 0.0, {.abs = 1e-15}));
    EXPECT_TRUE(Close(total_volume(g), v0, {.rel = 1e-12}));
    EXPECT_TRUE(Close(quality_report(g).q_min, 0.63738, {.abs = 1e-4}));
}

TEST(Optimise, MeanPolishRaisesTheMeanOnAFixedTopology) {
    // The displaced-node cube, planar boundary nodes sliding in their faces (boundary_constraints):
    // the global polish moves every node at once. It keeps the tets and the volume, keeps the
    // sliding nodes in their faces, raises the mean and lets no tet below min(Q min, floor).
    const std::vector<Vec3> pts = displaced_cube_points();
    TetGrid g = delaunay_grid(pts, 1);
    const NodeConstraints c = boundary_constraints(g);
    std::size_t sliding = 0;
    for (auto m : c.mobility)
        sliding += m == NodeMobility::constrained;
    EXPECT_GT(sliding, 0u);
    const auto tets0 = g.tets;
    const double v0 = total_volume(g);
    const QualityReport before = quality_report(g);
    const int steps = mean_polish(g, c, 200, 0.5);
    const QualityReport after = quality_report(g);
    EXPECT_GT(steps, 10);
    EXPECT_EQ(g.tets, tets0);
    EXPECT_TRUE(Close(total_volume(g), v0, {.rel = 1e-12}));
    EXPECT_GT(after.q_mean, before.q_mean + 0.01);
    EXPECT_GE(after.q_min, std::min(before.q_min, 0.5));
    for (std::size_t i = 0; i < g.num_nodes(); ++i) {
        const Vec3 p = pts[i], x = g.node(i);
        if (c.mobility[i] == NodeMobility::fixed) {
            EXPECT_EQ(x.x, p.x);
            EXPECT_EQ(x.y, p.y);
            EXPECT_EQ(x.z, p.z);
        } else if (c.mobility[i] == NodeMobility::constrained) { // still on its cube face
            const bool on = (p.x == x.x && (p.x == 0 || p.x == 3)) ||
                            (p.y == x.y && (p.y == 0 || p.y == 3)) ||
                            (p.z == x.z && (p.z == 0 || p.z == 3));
            EXPECT_TRUE(on);
        }
    }
    // A second polish from there finds little more: the first converged.
    mean_polish(g, c, 200, 0.5);
    EXPECT_LT(quality_report(g).q_mean, after.q_mean + 1e-4);
}

TEST(Optimise, MeanPolishHoldsANodeTheAdmissibilityHookRefuses) {
    // The displaced-node cube, boundary fixed: the polish would take the node at (2.88, 2.2,
    // 2.83) towards its cube centre (2.5, 2.5, 2.5). A hook that keeps it at x >= 2.87 is asked,
    // refuses, and the node is held where it was then; the other nodes still move and the mean
    // rises.
    const std::vector<Vec3> pts = displaced_cube_points();
    const std::size_t moved = pts.size() - 1;
    const auto run = [&](bool hook, std::size_t& asked) {
        TetGrid g = delaunay_grid(pts, 3);
        const NodeConstraints c = hooked_cube(g, moved, hook, 2.87, asked);
        const double q0 = quality_report(g).q_mean;
        mean_polish(g, c, 100, 0.3);
        EXPECT_GT(quality_report(g).q_mean, q0 + 0.005);
        return g.node(moved);
    };
    std::size_t asked = 0;
    const Vec3 free_x = run(false, asked);
    EXPECT_LT(free_x.x, 2.8);
    const Vec3 held = run(true, asked);
    EXPECT_GT(asked, 0u);
    EXPECT_GE(held.x, 2.87); // held where the hook first refused it
}
