// STL solids: signed distance of a closed surface; refusal of an open, non-manifold, degenerate or
// self-intersecting one (exact triangle-triangle tests, checked case by case and against all
// pairs).
#include "r3d/geometry/intersect.hpp"
#include "r3d/geometry/stl.hpp"
#include "r3d/testing/approx.hpp"
#include "r3d/testing/temp_dir.hpp"

#include <cmath>
#include <filesystem>
#include <gtest/gtest.h>
#include <numbers>
#include <regex>

using namespace r3d::geometry;
using r3d::testing::Close;

namespace {
TriangleSoup cube_soup(const Vec3& lo = {0, 0, 0}, double edge = 1) {
    TriangleSoup s;
    for (int i = 0; i < 8; ++i)
        s.vertices.push_back(
            lo + edge * Vec3{double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
    // Outward-oriented faces of the unit cube, two triangles each.
    const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                          {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    for (const auto& t : f)
        s.triangles.insert(s.triangles.end(), {t[0], t[1], t[2]});
    return s;
}

/// The message of the std::runtime_error that making a solid of `s` throws ("" if none).
std::string refusal(const TriangleSoup& s, const std::string& name) {
    try {
        make_stl_solid(s, name);
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "";
}

/// Intersecting pairs by testing every pair (no hierarchy), to check the BVH traversal's count.
long brute_force_pairs(const TriangleSoup& s) {
    const std::size_t nt = s.triangles.size() / 3;
    const auto tri = [&](std::size_t t) {
        return std::array<int, 3>{s.triangles[3 * t], s.triangles[3 * t + 1],
                                  s.triangles[3 * t + 2]};
    };
    const auto pts = [&](std::size_t t) {
        const auto i = tri(t);
        return std::array<Vec3, 3>{s.vertices[static_cast<std::size_t>(i[0])],
                                   s.vertices[static_cast<std::size_t>(i[1])],
                                   s.vertices[static_cast<std::size_t>(i[2])]};
    };
    long n = 0;
    for (std::size_t a = 0; a < nt; ++a)
        for (std::size_t b = a + 1; b < nt; ++b)
            n += triangles_intersect(pts(a), tri(a), pts(b), tri(b)).has_value();
    return n;
}

/// The two soups in one (vertices of `b` renumbered after those of `a`).
TriangleSoup merged(TriangleSoup a, const TriangleSoup& b) {
    const int off = static_cast<int>(a.vertices.size());
    a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
    for (int i : b.triangles)
        a.triangles.push_back(i + off);
    return a;
}

/// Distance from p to the surface of the axis-aligned cube [lo, lo + edge]^3.
double cube_surface_distance(const Vec3& p, const Vec3& lo, double edge) {
    const Vec3 c = lo + Vec3{0.5, 0.5, 0.5} * edge;
    const Vec3 q{std::abs(p.x - c.x) - 0.5 * edge, std::abs(p.y - c.y) - 0.5 * edge,
                 std::abs(p.z - c.z) - 0.5 * edge};
    const double out = norm(Vec3{std::max(q.x, 0.0), std::max(q.y, 0.0), std::max(q.z, 0.0)});
    return std::abs(out + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0));
}
} // namespace

TEST(Stl, ClosedCubeSignedDistanceAndVolume) {
    const std::string path = (r3d::testing::temp_dir() / "r3d_test_cube.stl").string();
    write_stl(path, cube_soup());
    auto c = load_stl(path);
    EXPECT_TRUE(Close(c->sdf({0.5, 0.5, 0.5}), -0.5, {.abs = 1e-6}));
    EXPECT_TRUE(Close(c->sdf({0.5, 0.5, 1.25}), 0.25, {.abs = 1e-6}));
    EXPECT_TRUE(Close(c->sdf({2, 2, 0.5}), std::sqrt(2.0), {.abs = 1e-6}));
    EXPECT_TRUE(Close(c->sdf({0.9, 0.5, 0.5}), -0.1, {.abs = 1e-6}));
    EXPECT_TRUE(Close(*c->exact_volume(), 1.0, {.abs = 1e-6}));
    std::filesystem::remove(path);
}

TEST(Stl, OpenSurfaceIsRefused) {
    TriangleSoup s = cube_soup();
    s.triangles.resize(s.triangles.size() - 3); // drop one triangle
    try {
        make_stl_solid(s, "open.stl");
        FAIL() << "expected an error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("not closed: 3 open edges, 0 non-manifold edges; "
                                             "first: the edge (1, 0, 1)-(1, 1, 1) of triangle 4 "
                                             "is used by 1 triangle"),
                  std::string::npos)
            << e.what();
    }
}

TEST(Stl, EdgeOfThreeTrianglesIsRefused) {
    // A cube with an extra triangle on one of its edges: that edge is used by three triangles.
    TriangleSoup s = cube_soup();
    s.vertices.push_back({0.5, -1, 0.5});
    s.triangles.insert(s.triangles.end(), {0, 1, 8});
    const std::string m = refusal(s, "fin.stl");
    EXPECT_NE(m.find("fin.stl: the STL surface is not closed: 2 open edges, 1 non-manifold "
                     "edges; first: the edge (1, 0, 0)-(0, 0, 0) of triangle 1 is used by 3 "
                     "triangles"),
              std::string::npos)
        << m;
}

TEST(Stl, ZeroAreaTrianglesAreRefused) {
    // Closed and manifold, but one triangle is flat: the cube's edge 0-1 gets a midpoint m, the
    // bottom triangle (0, 2, 1) is split at it, and the sliver (0, 1, m) closes the edge.
    TriangleSoup s = cube_soup();
    s.vertices.push_back({0.5, 0, 0});
    const int m = 8;
    s.triangles[0] = 0;
    s.triangles[1] = 2;
    s.triangles[2] = m;
    s.triangles.insert(s.triangles.end(), {m, 2, 1, 0, m, 1});
    const std::string msg = refusal(s, "sliver.stl");
    EXPECT_NE(msg.find("sliver.stl: 1 degenerate (zero-area) triangles; first: triangle 14 "
                       "(numbered from 1 in file order) at (0.5, 0, 0)"),
              std::string::npos)
        << msg;
    // A triangle with a repeated vertex is zero-area too (checked before the edges).
    TriangleSoup r = cube_soup();
    r.triangles[5] = r.triangles[4];
    EXPECT_NE(refusal(r, "r.stl").find("1 degenerate (zero-area) triangles; first: triangle 2 "),
              std::string::npos);
}

TEST(Stl, TriangleIntersectionCases) {
    const std::array<Vec3, 3> t{Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}};
    const std::array<int, 3> it{0, 1, 2};
    const auto meets = [&](std::array<Vec3, 3> q, std::array<int, 3> iq) {
        return triangles_intersect(t, it, q, iq).has_value();
    };
    // Nothing shared: crossing, touching at a vertex, parallel, coplanar overlap and apart.
    EXPECT_TRUE(meets({Vec3{0.2, 0.2, -1}, Vec3{0.2, 0.2, 1}, Vec3{2, 2, 0.5}}, {3, 4, 5}));
    EXPECT_TRUE(meets({Vec3{0.5, 0.5, 0}, Vec3{1, 1, 1}, Vec3{1, 1, -1}}, {3, 4, 5}));
    EXPECT_FALSE(meets({Vec3{0, 0, 1e-12}, Vec3{1, 0, 1e-12}, Vec3{0, 1, 1e-12}}, {3, 4, 5}));
    EXPECT_TRUE(meets({Vec3{0.1, 0.1, 0}, Vec3{2, 0.1, 0}, Vec3{0.1, 2, 0}}, {3, 4, 5}));
    EXPECT_FALSE(meets({Vec3{0.6, 0.6, 0}, Vec3{2, 0.6, 0}, Vec3{0.6, 2, 0}}, {3, 4, 5}));
    // Exactly on the hypotenuse x + y = 1 (0.5 + 0.5): touching counts when nothing is shared.
    EXPECT_TRUE(meets({Vec3{0.5, 0.5, 0}, Vec3{2, 0.5, 0}, Vec3{0.5, 2, 0}}, {3, 4, 5}));
    // A shared edge: a fold onto each other (coplanar, same side) meets, a flat or bent pair not.
    EXPECT_TRUE(meets({Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0.1, 0.1, 0}}, {1, 2, 5}));
    EXPECT_FALSE(meets({Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{1, 1, 0}}, {1, 2, 5}));
    EXPECT_FALSE(meets({Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}}, {1, 2, 5}));
    EXPECT_FALSE(meets({Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0.1, 0.1, 1e-300}}, {1, 2, 5}));
    // A shared vertex: meeting only there is fine; an edge through the other triangle is not.
    EXPECT_FALSE(meets({Vec3{0, 0, 0}, Vec3{-1, 0, 0}, Vec3{0, 0, 1}}, {0, 6, 7}));
    EXPECT_FALSE(meets({Vec3{0, 0, 0}, Vec3{-1, 0, 0}, Vec3{0, -1, 0}}, {0, 6, 7}));
    EXPECT_TRUE(meets({Vec3{0, 0, 0}, Vec3{0.3, 0.3, -1}, Vec3{0.3, 0.3, 1}}, {0, 6, 7}));
    EXPECT_TRUE(meets({Vec3{0, 0, 0}, Vec3{0.5, 0.1, 0}, Vec3{0.5, -0.1, 0}}, {0, 6, 7}));
    EXPECT_TRUE(meets({Vec3{0, 0, 0}, Vec3{2, 0, 0}, Vec3{0, 0, 1}}, {0, 6, 7})); // along an edge
    // The same three vertices.
    EXPECT_TRUE(meets(t, {2, 0, 1}));
    // The reported point is where they cross.
    const auto x = triangles_intersect(
        t, it, {Vec3{0.2, 0.3, -1}, Vec3{0.2, 0.3, 1}, Vec3{5, 5, 1}}, {3, 4, 5});
    ASSERT_TRUE(x.has_value());
    EXPECT_TRUE(Close(norm(*x - Vec3{0.2, 0.3, 0}), 0.0, {.abs = 1e-15}));
}

TEST(Stl, TwoOverlappingBoxesInOneFileAreRefused) {
    // Both closed and manifold, so only the intersection test sees it.
    const TriangleSoup s = merged(cube_soup(), cube_soup({0.5, 0.5, 0.5}, 1));
    const std::string path = (r3d::testing::temp_dir() / "r3d_test_two_boxes.stl").string();
    write_stl(path, s);
    std::string msg;
    try {
        load_stl(path);
    } catch (const std::runtime_error& e) {
        msg = e.what();
    }
    std::filesystem::remove(path);
    const std::regex re(
        R"(r3d_test_two_boxes\.stl: the STL surface intersects itself: (\d+) pairs )"
        R"(of triangles intersect; first: triangles (\d+) and (\d+) \(numbered from )"
        R"(1 in file order\) meet at \(([-\d.e]+), ([-\d.e]+), ([-\d.e]+)\))");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(msg, m, re)) << msg;
    // The hierarchy finds every pair that testing all 276 pairs finds (measured 18).
    EXPECT_EQ(std::stol(m[1]), brute_force_pairs(s));
    EXPECT_GE(std::stol(m[1]), 6); // the common curve has six segments
    EXPECT_LE(std::stoi(m[2]), 12);
    EXPECT_GT(std::stoi(m[3]), 12);
    // The point is on both boxes' surfaces.
    const Vec3 x{std::stod(m[4]), std::stod(m[5]), std::stod(m[6])};
    EXPECT_LT(cube_surface_distance(x, {0, 0, 0}, 1), 1e-6);
    EXPECT_LT(cube_surface_distance(x, {0.5, 0.5, 0.5}, 1), 1e-6);
    // self_intersections (the mesher's check of its own boundary) counts the same pairs and
    // names a point on both surfaces; one cube alone has none.
    Vec3 y;
    EXPECT_EQ(static_cast<long>(self_intersections(s, &y)), brute_force_pairs(s));
    EXPECT_LT(cube_surface_distance(y, {0, 0, 0}, 1), 1e-6);
    EXPECT_LT(cube_surface_distance(y, {0.5, 0.5, 0.5}, 1), 1e-6);
    EXPECT_EQ(self_intersections(cube_soup()), 0u);
}

TEST(Stl, SurfacePushedThroughItselfIsRefused) {
    // The cube's corner (1, 1, 1) pulled through the bottom face to (0.4, 0.3, -0.5): still
    // closed and manifold, but its three top / side faces now cross the bottom.
    TriangleSoup s = cube_soup();
    s.vertices[7] = {0.4, 0.3, -0.5};
    const std::string msg = refusal(s, "dent.stl");
    EXPECT_NE(msg.find("dent.stl: the STL surface intersects itself: " +
                       std::to_string(brute_force_pairs(s)) + " pairs"),
              std::string::npos)
        << msg;
    EXPECT_GT(brute_force_pairs(s), 0);
}

TEST(Stl, FinelyTriangulatedSphereIsAccepted) {
    // A UV sphere of 20 x 40 quads split in two (1520 triangles): thousands of neighbours sharing
    // edges and vertices, none may be taken for an intersection; the BVH agrees with all pairs.
    TriangleSoup s;
    const int nu = 20, nv = 40;
    s.vertices.push_back({0, 0, 1});
    for (int i = 1; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const double th = std::numbers::pi * i / nu, ph = 2 * std::numbers::pi * j / nv;
            s.vertices.push_back(
                {std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)});
        }
    s.vertices.push_back({0, 0, -1});
    const auto id = [&](int i, int j) { return 1 + (i - 1) * nv + (j % nv); };
    const int south = static_cast<int>(s.vertices.size()) - 1;
    for (int j = 0; j < nv; ++j) {
        s.triangles.insert(s.triangles.end(), {0, id(1, j), id(1, j + 1)});
        s.triangles.insert(s.triangles.end(), {south, id(nu - 1, j + 1), id(nu - 1, j)});
    }
    for (int i = 1; i + 1 < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            s.triangles.insert(s.triangles.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            s.triangles.insert(s.triangles.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    EXPECT_EQ(refusal(s, "sphere.stl"), "");
    EXPECT_EQ(brute_force_pairs(s), 0);
}
