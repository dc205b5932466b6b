// Radius ratio and dihedral angles of known tetrahedra; the lexicographic order.
#include "r3d/mesher/quality.hpp"
#include "r3d/testing/approx.hpp"

#include <cmath>
#include <cstdint>
#include <gtest/gtest.h>

using namespace r3d::mesher;
using r3d::testing::Close;

TEST(Quality, RegularTetHasQOne) {
    const Vec3 a{1, 1, 1}, b{1, -1, -1}, c{-1, 1, -1}, d{-1, -1, 1};
    // (b-a, c-a, d-a) is left-handed here: (a, b, d, c) is the positive order.
    EXPECT_TRUE(Close(radius_ratio(a, b, d, c), 1.0, {.abs = 1e-14}));
    EXPECT_TRUE(
        Close(min_dihedral_deg(a, b, c, d), std::acos(1.0 / 3) * 180 / M_PI, {.abs = 1e-10}));
    EXPECT_TRUE(Close(radius_ratio(a, b, c, d), -1.0, {.abs = 1e-14})); // inverted
}

TEST(Quality, BccTetHasThreeOverSqrtTen) {
    // BCC Delaunay tet: two adjacent cube centres and the two cube corners of their shared edge.
    const Vec3 a{0.5, 0.5, 0.5}, b{0.5, 0.5, -0.5}, c{0, 0, 0}, d{1, 0, 0};
    EXPECT_TRUE(Close(std::abs(radius_ratio(a, b, c, d)), 3 / std::sqrt(10.0), {.abs = 1e-14}));
}

TEST(Quality, RadiusRatioGradientMatchesCentralDifferences) {
    // Closed form against central differences (step 1e-6, error O(1e-12) / Q's curvature) on
    // 200 pseudo-random tets of either orientation, and zero at the regular tet (Q's maximum).
    std::uint64_t s = 12345;
    const auto rnd = [&s]() {
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        return static_cast<double>(s >> 11) / 9007199254740992.0 * 2 - 1;
    };
    double worst = 0;
    for (int n = 0; n < 200; ++n) {
        Vec3 p[4];
        for (Vec3& v : p)
            v = {rnd(), rnd(), rnd()};
        Vec3 g[4];
        const double q = radius_ratio_gradient(p[0], p[1], p[2], p[3], g);
        ASSERT_TRUE(Close(q, radius_ratio(p[0], p[1], p[2], p[3]), {.abs = 1e-13}));
        if (std::abs(q) < 0.05)
            continue; // near-flat: differences are ill-conditioned there
        for (int k = 0; k < 4; ++k)
            for (int j = 0; j < 3; ++j) {
                Vec3 a[4] = {p[0], p[1], p[2], p[3]}, b[4] = {p[0], p[1], p[2], p[3]};
                const double h = 1e-6;
                (j == 0 ? a[k].x : j == 1 ? a[k].y : a[k].z) += h;
                (j == 0 ? b[k].x : j == 1 ? b[k].y : b[k].z) -= h;
                const double fd =
                    (radius_ratio(a[0], a[1], a[2], a[3]) - radius_ratio(b[0], b[1], b[2], b[3])) /
                    (2 * h);
                const double an = j == 0 ? g[k].x : j == 1 ? g[k].y : g[k].z;
                worst = std::max(worst, std::abs(an - fd) / std::max(1.0, std::abs(fd)));
            }
    }
    EXPECT_LT(worst, 1e-6);
    const Vec3 a{1, 1, 1}, b{1, -1, -1}, c{-1, 1, -1}, d{-1, -1, 1};
    Vec3 g[4];
    EXPECT_TRUE(Close(radius_ratio_gradient(a, b, d, c, g), 1.0, {.abs = 1e-14}));
    for (const Vec3& v : g)
        EXPECT_LT(r3d::geometry::norm(v), 1e-13);
}

TEST(Quality, LexicographicOrderComparesWorstFirst) {
    std::vector<double> a{0.9, 0.5, 0.8}, b{0.6, 0.6, 0.6};
    EXPECT_TRUE(lex_better(b, a));
    EXPECT_FALSE(lex_better(a, b));
    std::vector<double> c{0.5, 0.9}, d{0.5, 0.8};
    EXPECT_TRUE(lex_better(c, d));
    std::vector<double> e{0.5}, f{0.5};
    EXPECT_FALSE(lex_better(e, f));
}

TEST(Quality, ReportOfOneTet) {
    TetGrid g;
    for (const Vec3& p : {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}})
        g.add_node(p);
    g.tets = {0, 1, 2, 3};
    g.region = {1};
    const QualityReport r = quality_report(g);
    EXPECT_EQ(r.tets, 1u);
    EXPECT_TRUE(Close(r.volume, 1.0 / 6, {.abs = 1e-15}));
    EXPECT_EQ(r.inverted, 0u);
    const std::string j = to_json(r);
    for (const char* key :
         {"\"tets\"", "\"nodes\"", "\"q_mean\"", "\"q_min\"", "\"q_p01\"", "\"frac_below_0_3\"",
          "\"frac_below_0_5\"", "\"min_dihedral_deg\"", "\"volume\""})
        EXPECT_NE(j.find(key), std::string::npos) << key;
}
