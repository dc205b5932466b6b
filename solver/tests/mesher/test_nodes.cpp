// Node placement and the dynamic method: the pair force's shape, constrained nodes staying on
// their entities, the BCC lattice as an equilibrium, determinism for a seed and thread count.
#include "../../src/mesher/sampling.hpp"
#include "r3d/mesher/delaunay.hpp"
#include "r3d/mesher/nodes.hpp"
#include "r3d/mesher/quality.hpp"
#include "r3d/testing/approx.hpp"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#ifdef R3D_HAVE_OPENMP
#include <omp.h>
#endif

using namespace r3d::mesher;
using namespace r3d::geometry;
using r3d::testing::Close;

namespace {
Domain cylinder_domain() {
    return Domain({{"bar", 1, make_cylinder({0, 0, 0}, {0, 0, 2}, 0.5)}},
                  {.probe = 0.05, .step = 0.01});
}
} // namespace

TEST(Nodes, PairForceRepelsNearAttractsFarVanishesBeyondCutoff) {
    EXPECT_GT(pair_force(0.5, 1.5), 0.5);
    EXPECT_TRUE(Close(pair_force(1.0, 1.5), 0.0, {.abs = 1e-15}));
    EXPECT_LT(pair_force(1.2, 1.5), -0.1);
    EXPECT_EQ(pair_force(1.5, 1.5), 0.0);
    // (1 - s^4) exp(-s^4) at s = 0.8.
    EXPECT_TRUE(Close(pair_force(0.8, 1.5), (1 - 0.4096) * std::exp(-0.4096), {.rel = 1e-14}));
}

TEST(Nodes, BccLatticeIsForceFreeAtTheDefaultEquilibriumRatio) {
    // Virial of a BCC node's neighbour shells with a = 1, r0 = 0.92 (nodes.hpp): small compared
    // with one shell's contribution (8 f(0.866/0.92) 0.866 ~ 1.6).
    const double r0 = RelaxOptions{}.r0_ratio;
    auto f = [&](double r) { return pair_force(r / r0, 1.5) * r; };
    const double virial = 8 * f(std::sqrt(3.0) / 2) + 6 * f(1.0) + 12 * f(std::sqrt(2.0));
    EXPECT_LT(std::abs(virial), 0.15);
}

TEST(Nodes, PlacedNodesLieOnTheirEntities) {
    const Domain d = cylinder_domain();
    PlacementOptions po;
    po.sizing.h = 0.1;
    const NodeSet n = place_nodes(d, po);
    std::size_t counts[4] = {0, 0, 0, 0};
    for (std::size_t i = 0; i < n.size(); ++i) {
        ++counts[static_cast<int>(n.kind[i])];
        const double s = d.sdf(n.x[i]);
        if (n.kind[i] == NodeKind::interior) {
            EXPECT_LT(s, -po.surface_gap * po.sizing.h + 1e-12);
        } else {
            EXPECT_TRUE(Close(s, 0.0, {.abs = 1e-9}));
        }
        if (n.kind[i] == NodeKind::curve) { // on a rim circle: radius 0.5 at z = 0 or 2
            EXPECT_TRUE(Close(std::hypot(n.x[i].x, n.x[i].y), 0.5, {.abs = 1e-9}));
        }
    }
    // Two rims of length pi at spacing 0.8 h = 0.08: 39 nodes each.
    EXPECT_EQ(counts[static_cast<int>(NodeKind::curve)], 2u * 39u);
    EXPECT_GT(counts[static_cast<int>(NodeKind::surface)], 300u);
    EXPECT_GT(counts[static_cast<int>(NodeKind::interior)], 500u);
}

TEST(Nodes, RelaxationKeepsConstraintsAndIsDeterministicForAnyThreadCount) {
    const Domain d = cylinder_domain();
    PlacementOptions po;
    po.sizing.h = 0.1;
    RelaxOptions ro;
    ro.max_steps = 30;
    NodeSet a = place_nodes(d, po);
    NodeSet b = a;
    int threads = 1;
#ifdef R3D_HAVE_OPENMP
    threads = omp_get_max_threads();
    omp_set_num_threads(1);
#endif
    relax_nodes(d, a, po.sizing, ro);
#ifdef R3D_HAVE_OPENMP
    omp_set_num_threads(std::max(2, threads));
#endif
    relax_nodes(d, b, po.sizing, ro);
#ifdef R3D_HAVE_OPENMP
    omp_set_num_threads(threads);
#endif
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a.x[i].x, b.x[i].x);
        EXPECT_EQ(a.x[i].z, b.x[i].z);
        if (a.kind[i] != NodeKind::interior) {
            EXPECT_TRUE(Close(d.sdf(a.x[i]), 0.0, {.abs = 1e-8}));
        } else {
            EXPECT_LT(d.sdf(a.x[i]), 0.0);
        }
    }
}

TEST(Nodes, SeedChangesTheSurfaceSampleOnly) {
    const Domain d = cylinder_domain();
    PlacementOptions po;
    po.sizing.h = 0.1;
    const NodeSet a = place_nodes(d, po);
    po.seed = 2;
    const NodeSet b = place_nodes(d, po);
    const NodeSet a2 = place_nodes(d, PlacementOptions{.sizing = {.h = 0.1}});
    ASSERT_EQ(a.size(), a2.size());
    for (std::size_t i = 0; i < a.size(); ++i)
        EXPECT_EQ(a.x[i].y, a2.x[i].y);
    bool differs = a.size() != b.size();
    for (std::size_t i = 0; i < std::min(a.size(), b.size()) && !differs; ++i)
        differs = a.x[i].x != b.x[i].x;
    EXPECT_TRUE(differs);
}

TEST(Nodes, SizeLargerThanTheObjectIsRefused) {
    const Domain d = cylinder_domain();
    PlacementOptions po;
    po.sizing.h = 0.8;
    try {
        place_nodes(d, po);
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("larger than half the object"), std::string::npos);
    }
}

TEST(Nodes, CylinderShellRingsAreBentBccLayersFrozenWithTheirRims) {
    // The bar (R = 0.5, L = 2) at h = 0.1 with rings of 24, 24, 17, 10 nodes: planes
    // a / sqrt(2) apart (K = round(2 / 0.0707) = 28), rings 0.96 a / sqrt(2) apart. Every ring
    // point lies inside or on the bar, so each of the K + 1 planes holds 75 frozen nodes: the
    // end planes' outer rings are the rims (curve nodes), their other rings cap nodes.
    const Domain d = cylinder_domain();
    PlacementOptions po;
    po.sizing.h = 0.1;
    po.shell_rings = {24, 24, 17, 10};
    const NodeSet n = place_nodes(d, po);
    const long planes = std::lround(2.0 / (0.1 / std::sqrt(2.0))) + 1;
    const double dz = 2.0 / static_cast<double>(planes - 1);
    // Ring j of plane k sits at 2 pi (m + ((j + k) mod 2) / 2) / 24: checked on rings 0 and 1.
    const auto check_turn = [&](const Vec3& p, int j) {
        const double k = p.z / dz;
        EXPECT_TRUE(Close(k, std::round(k), {.abs = 1e-9}));
        const double m = std::atan2(p.y, p.x) / (2 * M_PI) * 24 -
                         0.5 * static_cast<double>((j + std::lround(k)) & 1);
        EXPECT_TRUE(Close(m, std::round(m), {.abs = 1e-9})) << "ring " << j << " at z " << p.z;
        return std::size_t{1};
    };
    std::size_t frozen = 0, rim = 0, lateral = 0, rings_checked = 0, ring1 = 0;
    const double r1 = 0.5 - 0.96 * 0.1 / std::sqrt(2.0);
    for (std::size_t i = 0; i < n.size(); ++i) {
        if (n.kind[i] == NodeKind::curve) {
            ++rim;
            EXPECT_EQ(n.frozen[i], 1);
        }
        if (!n.frozen[i])
            continue;
        ++frozen;
        const Vec3 p = n.x[i];
        const double r = std::hypot(p.x, p.y);
        if (std::abs(r - r1) < 1e-9) {
            ++ring1;
            check_turn(p, 1);
        }
        if (std::abs(r - 0.5) > 1e-9 || p.z < 1e-9 || p.z > 2 - 1e-9)
            continue;
        ++lateral;
        rings_checked += check_turn(p, 0);
    }
    EXPECT_EQ(rings_checked, lateral);
    EXPECT_EQ(ring1, static_cast<std::size_t>(24 * planes)); // cap nodes at both ends included
    EXPECT_EQ(rim, 48u); // the two rims hold only the shell's outer ring
    EXPECT_EQ(lateral, static_cast<std::size_t>(24 * (planes - 2)));
    EXPECT_EQ(frozen, static_cast<std::size_t>(75 * planes));
    // A denser surface sample (exclusion 0.85 * 0.5 h, smaller than the rings' gaps) still
    // leaves the patch to the rings: every lateral node is a frozen ring node.
    po.surface_spacing = 0.5;
    const NodeSet dense = place_nodes(d, po);
    std::size_t on_patch = 0;
    for (std::size_t i = 0; i < dense.size(); ++i) {
        const Vec3 p = dense.x[i];
        if (std::abs(std::hypot(p.x, p.y) - 0.5) < 1e-9 && p.z > 1e-9 && p.z < 2 - 1e-9) {
            ++on_patch;
            EXPECT_EQ(dense.frozen[i], 1) << "node " << i;
        }
    }
    EXPECT_EQ(on_patch, lateral);
}

TEST(Nodes, CylinderShellGoesOutwardRoundAHoleAndLaysAStackOnce) {
    // A hole's rings go into the block, also with a pellet 3 mm inside the hole (the side is
    // judged by the hole's own body, not by whatever is next to it).
    PlacementOptions po;
    po.sizing.h = 0.1;
    po.shell_rings = {19, 19};
    const double dr = 0.96 * 0.1 / std::sqrt(2.0);
    const auto block = make_difference(make_box({-1, -1, 0}, {1, 1, 1}),
                                       {make_cylinder({0, 0, -0.1}, {0, 0, 1.1}, 0.3)});
    const Domain d({{"block", 1, block}, {"pellet", 2, make_cylinder({0, 0, 0}, {0, 0, 1}, 0.297)}},
                   {.probe = 0.01, .step = 0.001});
    const NodeSet n = place_nodes(d, po);
    std::size_t outward = 0, inward = 0;
    for (std::size_t i = 0; i < n.size(); ++i) {
        const double r = std::hypot(n.x[i].x, n.x[i].y);
        outward += n.frozen[i] && std::abs(r - (0.3 + dr)) < 1e-9;
        inward += n.frozen[i] && std::abs(r - (0.3 - dr)) < 1e-9;
    }
    const long planes = std::lround(1.0 / (0.1 / std::sqrt(2.0))) + 1;
    EXPECT_EQ(outward, static_cast<std::size_t>(19 * planes));
    EXPECT_EQ(inward, 0u);

    // Two coaxial rods stacked at z = 1.08 (15 and 13 plane gaps): the shared rim and its
    // rings are laid once, turned as one stack, so 16 + 14 - 1 planes of 24 + 24 + 17 + 10.
    po.shell_rings = {24, 24, 17, 10};
    const Domain s({{"lower", 1, make_cylinder({0, 0, 0}, {0, 0, 1.08}, 0.5)},
                    {"upper", 2, make_cylinder({0, 0, 1.08}, {0, 0, 2}, 0.5)}},
                   {.probe = 0.05, .step = 0.01});
    const NodeSet st = place_nodes(s, po);
    EXPECT_EQ(std::count(st.frozen.begin(), st.frozen.end(), 1), 75 * 29);
    EXPECT_EQ(std::count(st.kind.begin(), st.kind.end(), NodeKind::curve), 3 * 24);
}

TEST(Nodes, LatticeNearPartsIsTheBoxLatticeRestrictedToThem) {
    // improve's lattice for an input filling a vanishing part of its bounding box
    // (detail::bcc_near) against the whole box's (detail::bcc_slabs): two unit spheres 40 m
    // apart, covered by boxes of 0.3 m; keep = inside a sphere. Every point inside lies in a
    // covering box, so the two must agree point for point (to rounding: the
    // compiler may fuse i a + off differently) and in order.
    const Aabb bb{{-1, -1, -1}, {41, 1, 1}};
    const Vec3 c1{0, 0, 0}, c2{40, 0, 0};
    const auto inside = [&](const Vec3& x) { return norm(x - c1) < 1 || norm(x - c2) < 1; };
    const double a = 0.11;
    std::vector<Vec3> whole;
    for (const auto& sl : detail::bcc_slabs(bb, a, inside))
        whole.insert(whole.end(), sl.begin(), sl.end());
    std::vector<Aabb> parts;
    for (const Vec3& c : {c1, c2})
        for (double x = -1; x < 1; x += 0.3)
            for (double y = -1; y < 1; y += 0.3)
                for (double z = -1; z < 1; z += 0.3)
                    parts.push_back({c + Vec3{x, y, z}, c + Vec3{x + 0.3, y + 0.3, z + 0.3}});
    const auto near = detail::bcc_near(bb, a, parts, 1e7, inside);
    ASSERT_TRUE(near.has_value());
    ASSERT_GT(whole.size(), 2000u); // 2 x 2 (4/3 pi) / a^3 = 12.6k
    ASSERT_EQ(near->size(), whole.size());
    for (std::size_t i = 0; i < whole.size(); ++i)
        ASSERT_LT(norm((*near)[i] - whole[i]), 1e-12) << i; // the same point, to rounding
    // The parts count ~ (0.3 / a + 1)^3 = 52 cells each (with repeats): over a budget, nothing.
    EXPECT_FALSE(detail::bcc_near(bb, a, parts, 1000, inside).has_value());
}

TEST(Nodes, CloseLatticesTriangulateIntoNearlyRegularTets) {
    // The Delaunay tets of a 5 x 5 x 5 block of cells of each lattice (edge 1), counted once
    // each by the centroid in the central 3 x 3 x 3 cells (half-open, shifted off the planes
    // the centroids can lie on), are a periodic tiling's: per node, Z / 2 - 1 tets (BCC 6,
    // A15 5.75, C15 17/3, the figures close_packed_edge uses) and the shapes of those
    // structures (Q = 3 / sqrt(10) for every BCC tet; for A15 0.9487 / 0.9737 / 0.9875, mean
    // 0.9752 over its tets; for C15 0.9724 / 0.9794 / 1, mean 0.9790; computed independently
    // with scipy.spatial.Delaunay).
    struct Case {
        Lattice l;
        double per_node, q_mean, q_min;
    };
    for (const Case& c : {Case{Lattice::bcc, 6.0, 3 / std::sqrt(10.0), 3 / std::sqrt(10.0)},
                          Case{Lattice::a15, 5.75, 0.975207, 3 / std::sqrt(10.0)},
                          Case{Lattice::c15, 17.0 / 3.0, 0.978991, 0.972449}}) {
        const auto basis = close_packed_basis(c.l);
        std::vector<Vec3> pts;
        for (int k = 0; k < 5; ++k)
            for (int j = 0; j < 5; ++j)
                for (int i = 0; i < 5; ++i)
                    for (const Vec3& b : basis)
                        pts.push_back(b + Vec3{double(i), double(j), double(k)});
        const auto t = delaunay_tets(pts);
        std::size_t count = 0;
        double sum = 0, qmin = 1;
        for (std::size_t e = 0; e + 3 < t.size(); e += 4) {
            const Vec3 &p0 = pts[std::size_t(t[e])], &p1 = pts[std::size_t(t[e + 1])],
                       &p2 = pts[std::size_t(t[e + 2])], &p3 = pts[std::size_t(t[e + 3])];
            const Vec3 g = (p0 + p1 + p2 + p3) * 0.25;
            const auto in = [](double v) { return v >= 1.001 && v < 4.001; };
            if (!(in(g.x) && in(g.y) && in(g.z)))
                continue;
            const double q = radius_ratio(p0, p1, p2, p3);
            ++count;
            sum += q;
            qmin = std::min(qmin, q);
        }
        const double nodes = 27.0 * static_cast<double>(basis.size());
        EXPECT_TRUE(Close(static_cast<double>(count) / nodes, c.per_node, {.abs = 1e-12}));
        EXPECT_TRUE(Close(sum / static_cast<double>(count), c.q_mean, {.abs = 2e-6}));
        EXPECT_TRUE(Close(qmin, c.q_min, {.abs = 2e-6}));
    }
    // The cell edge for BCC's tet count: n / c^3 nodes of (Z / 2 - 1) tets = 12 / a^3.
    for (Lattice l : {Lattice::a15, Lattice::c15}) {
        const double c = close_packed_edge(l, 0.5);
        const double n = static_cast<double>(close_packed_basis(l).size());
        const double per_node = l == Lattice::a15 ? 5.75 : 17.0 / 3.0;
        EXPECT_TRUE(Close(n * per_node / (c * c * c), 12.0 / 0.125, {.rel = 1e-12}));
    }
    EXPECT_EQ(close_packed_edge(Lattice::bcc, 0.5), 0.5);
}

TEST(Nodes, LatticeShiftMovesTheInteriorLatticeByAFractionOfItsCell) {
    // The cylinder at h = 0.1: every interior node placed with lattice_shift s sits on the
    // unshifted lattice moved by s cells (BCC: corners at bb.lo + a/2 + a (i, j, k) and the
    // centres; A15: bb.lo + c/4 + c (i, j, k) + its basis), and the shift changes the set.
    const Domain d = cylinder_domain();
    const Vec3 lo = d.bounds().lo;
    for (Lattice l : {Lattice::bcc, Lattice::a15}) {
        PlacementOptions po{.sizing = {.h = 0.1}, .lattice = l};
        const double c = close_packed_edge(l, 0.1);
        const Vec3 first =
            l == Lattice::bcc ? Vec3{0.05, 0.05, 0.05} : Vec3{0.25 * c, 0.25 * c, 0.25 * c};
        const auto basis = close_packed_basis(l);
        const auto on_lattice = [&](const Vec3& p, const Vec3& s) {
            const Vec3 f = (p - lo - first) * (1.0 / c) - s;
            for (const Vec3& b : basis) {
                const Vec3 g = f - b;
                const auto whole = [](double v) { return std::abs(v - std::round(v)) < 1e-9; };
                if (whole(g.x) && whole(g.y) && whole(g.z))
                    return true;
            }
            return false;
        };
        const Vec3 s{0.5, 0.25, 0.125};
        for (const Vec3& shift : {Vec3{0, 0, 0}, s}) {
            po.lattice_shift = shift;
            const NodeSet n = place_nodes(d, po);
            std::size_t interior = 0, on = 0, on_unshifted = 0;
            for (std::size_t i = 0; i < n.size(); ++i) {
                if (n.kind[i] != NodeKind::interior)
                    continue;
                ++interior;
                on += on_lattice(n.x[i], shift) ? 1 : 0;
                on_unshifted += on_lattice(n.x[i], {0, 0, 0}) ? 1 : 0;
            }
            ASSERT_GT(interior, 100u);
            EXPECT_EQ(on, interior);
            if (shift.x > 0) {
                EXPECT_EQ(on_unshifted, 0u); // half a cell in x: no node on the old lattice
            }
        }
    }
}
