// Exact signed distances of the primitives, CSG, rotation, YAML parsing, volume estimate.
#include "r3d/geometry/shape.hpp"
#include "r3d/geometry/shape_yaml.hpp"
#include "r3d/testing/approx.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <numbers>

using namespace r3d::geometry;
using r3d::testing::Close;

TEST(Shape, BoxExactDistance) {
    auto b = make_box({0, 0, 0}, {1, 2, 3});
    EXPECT_TRUE(Close(b->sdf({0.5, 1, 1.5}), -0.5, {.abs = 1e-14}));
    EXPECT_TRUE(Close(b->sdf({2, 1, 1.5}), 1.0, {.abs = 1e-14}));
    EXPECT_TRUE(Close(b->sdf({2, 3, 1.5}), std::sqrt(2.0), {.abs = 1e-14})); // to an edge
    EXPECT_TRUE(Close(b->sdf({2, 3, 4}), std::sqrt(3.0), {.abs = 1e-14}));   // to a corner
    EXPECT_TRUE(Close(*b->exact_volume(), 6.0, {.abs = 1e-14}));
}

TEST(Shape, CylinderExactDistance) {
    auto c = make_cylinder({0, 0, 0}, {0, 0, 5}, 1.0);
    EXPECT_TRUE(Close(c->sdf({0, 0, 2.5}), -1.0, {.abs = 1e-14}));
    EXPECT_TRUE(Close(c->sdf({0, 0, 0.2}), -0.2, {.abs = 1e-14}));
    EXPECT_TRUE(Close(c->sdf({2, 0, 2.5}), 1.0, {.abs = 1e-14}));
    EXPECT_TRUE(Close(c->sdf({2, 0, -1}), std::sqrt(2.0), {.abs = 1e-14})); // to the rim
    EXPECT_TRUE(Close(*c->exact_volume(), 5 * std::numbers::pi, {.abs = 1e-12}));
    // Tilted cylinder: same distances in its own frame.
    auto t = make_cylinder({0, 0, 0}, {3, 4, 0}, 0.5);
    EXPECT_TRUE(Close(t->sdf({1.5, 2, 1.0}), 0.5, {.abs = 1e-14}));
}

TEST(Shape, SphereConeHalfSpace) {
    auto s = make_sphere({1, 1, 1}, 2);
    EXPECT_TRUE(Close(s->sdf({1, 1, 4}), 1.0, {.abs = 1e-14}));
    auto k = make_cone({0, 0, 0}, {0, 0, 1}, 1.0, 0.0);
    EXPECT_TRUE(Close(k->sdf({0, 0, -0.5}), 0.5, {.abs = 1e-14}));
    EXPECT_TRUE(Close(k->sdf({0, 0, 1.5}), 0.5, {.abs = 1e-14})); // above the apex
    // Point on the slant's outward normal from the midpoint of the slant (0.5, 0.5).
    const double d = 0.3;
    EXPECT_TRUE(
        Close(k->sdf({0.5 + d / std::sqrt(2.0), 0, 0.5 + d / std::sqrt(2.0)}), d, {.abs = 1e-12}));
    EXPECT_TRUE(Close(*k->exact_volume(), std::numbers::pi / 3, {.abs = 1e-14}));
    auto h = make_half_space({0, 0, 1}, {0, 0, 2});
    EXPECT_TRUE(Close(h->sdf({5, 5, 3}), 2.0, {.abs = 1e-14}));
}

TEST(Shape, CsgAndRotation) {
    auto a = make_box({0, 0, 0}, {2, 2, 2});
    auto b = make_sphere({2, 2, 2}, 1);
    EXPECT_LT(make_union({a, b})->sdf({2.5, 2.5, 2.5}), 0);
    EXPECT_GT(make_difference(a, {b})->sdf({1.9, 1.9, 1.9}), 0);
    EXPECT_LT(make_intersection({a, b})->sdf({1.9, 1.9, 1.9}), 0);
    EXPECT_GT(make_intersection({a, b})->sdf({0.1, 0.1, 0.1}), 0);
    auto c = make_cylinder({1, 0, 0}, {1, 0, 1}, 0.2);
    auto r = make_rotated(c, {0, 0, 0}, {0, 0, 1}, std::numbers::pi / 2);
    EXPECT_LT(r->sdf({0, 1, 0.5}), 0); // (1,0) rotated by 90 deg to (0,1)
    EXPECT_TRUE(Close(r->sdf({0, 1, 0.5}), -0.2, {.abs = 1e-12}));
}

TEST(Shape, EstimateVolumeOfCylinderWithHole) {
    auto c = make_difference(make_cylinder({0, 0, 0}, {0, 0, 5}, 1.0),
                             {make_cylinder({0.5, 0, -1}, {0.5, 0, 6}, 0.2)});
    const double exact = std::numbers::pi * (1.0 - 0.04) * 5.0;
    EXPECT_TRUE(Close(estimate_volume(*c, 2e6), exact, {.rel = 2e-3}));
}

TEST(Shape, EstimateVolumeOfAThinSliverAndAFlatBox) {
    // Cubes of the volume's side would number 2e11 here (found by fuzzing `mesh improve` with a
    // node at 1e20 m): boxes 8 across the thin axes instead. The cells centred on the four long
    // edges weigh 1/2 for 1/4 inside, so the estimate is high by 4 (1/4) / 8^2 = 1.6 %.
    auto sliver = make_box({0, 0, 0}, {1e12, 0.01, 0.01});
    EXPECT_TRUE(Close(estimate_volume(*sliver, 2e4), 1e8 * (1 + 1.0 / 64), {.rel = 2e-3}));
    auto plate = make_box({0, 0, 0}, {1.0, 1.0, 1e-7}); // cubes of 1.7e-4 m: 7e7 of them
    EXPECT_TRUE(Close(estimate_volume(*plate, 2e4), 1e-7, {.rel = 0.01}));
    // Thinner than a cube but not by much (cube side 3.7e-3 m): two layers of cubes counted it
    // as 1.85e-3 m^3.
    auto sheet = make_box({0, 0, 0}, {1.0, 1.0, 1e-3});
    EXPECT_TRUE(Close(estimate_volume(*sheet, 2e4), 1e-3, {.rel = 0.01}));
    // Two boxes meeting in a face: a flat intersection, no volume.
    auto face = make_intersection({make_box({0, 0, 0}, {1, 1, 1}), make_box({1, 0, 0}, {2, 1, 1})});
    EXPECT_EQ(estimate_volume(*face, 2e4), 0.0);
}

TEST(ShapeYaml, ParsesCsgAndNamesBadFields) {
    auto n = r3d::yaml::Node::load_string(R"(
difference:
  - cylinder: {a: [0,0,0], b: [0,0,5], radius: 1}
  - ring:
      count: 4
      center: [0,0,0]
      axis: [0,0,1]
      shape: {cylinder: {a: [0.6,0,-1], b: [0.6,0,6], radius: 0.1}}
)",
                                          "scene.yaml");
    auto s = parse_shape(n, ".");
    EXPECT_GT(s->sdf({0.6, 0, 2}), 0);
    EXPECT_GT(s->sdf({0, 0.6, 2}), 0);
    EXPECT_LT(s->sdf({0.3, 0.3, 2}), 0);
    auto bad =
        r3d::yaml::Node::load_string("cylinder: {a: [0,0,0], b: [0,0,5], radius: -1}", "bad.yaml");
    try {
        parse_shape(bad, ".");
        FAIL() << "expected an InputError";
    } catch (const r3d::yaml::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("bad.yaml:1:"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos) << e.what();
    }
    auto typo = r3d::yaml::Node::load_string("cylnder: {radius: 1}", "typo.yaml");
    EXPECT_THROW(parse_shape(typo, "."), r3d::yaml::InputError);
}
