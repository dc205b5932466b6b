#include "r3d/contact/surface.hpp"

#include "r3d/contact/penalty.hpp"

#include "r3d/mesh/box.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>
#include <utility>

using namespace r3d;

namespace {

struct FaceSums {
    double area = 0.0;
    double outward_flux = 0.0; ///< sum of n . (face centre - box centre) A: > 0 if all outward
    int bad_orientation = 0;
};

FaceSums sums(const mesh::TetMesh& m, const contact::Surface& s, const double c[3]) {
    FaceSums r;
    for (std::size_t f = 0; f < s.num_faces(); ++f) {
        const auto* n = &s.face_nodes[3 * f];
        const double e1[3] = {m.x[n[1]] - m.x[n[0]], m.y[n[1]] - m.y[n[0]], m.z[n[1]] - m.z[n[0]]};
        const double e2[3] = {m.x[n[2]] - m.x[n[0]], m.y[n[2]] - m.y[n[0]], m.z[n[2]] - m.z[n[0]]};
        const double nv[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                              e1[0] * e2[1] - e1[1] * e2[0]};
        r.area += 0.5 * std::sqrt(nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2]);
        // Outward: the normal points away from the owning element's centroid.
        const auto ctr = mesh::centroid(m, static_cast<std::size_t>(s.face_elem[f]));
        const double fc[3] = {(m.x[n[0]] + m.x[n[1]] + m.x[n[2]]) / 3.0,
                              (m.y[n[0]] + m.y[n[1]] + m.y[n[2]]) / 3.0,
                              (m.z[n[0]] + m.z[n[1]] + m.z[n[2]]) / 3.0};
        if (nv[0] * (fc[0] - ctr.x) + nv[1] * (fc[1] - ctr.y) + nv[2] * (fc[2] - ctr.z) <= 0.0)
            ++r.bad_orientation;
        r.outward_flux +=
            0.5 * (nv[0] * (fc[0] - c[0]) + nv[1] * (fc[1] - c[1]) + nv[2] * (fc[2] - c[2]));
    }
    return r;
}

} // namespace

TEST(Surface, BoxExteriorIsClosedOutwardAndHasTheBoxArea) {
    for (int tph : {5, 6}) {
        const auto m =
            mesh::make_box({.size = {3.0, 2.0, 1.0}, .cells = {3, 2, 2}, .tets_per_hex = tph});
        const auto s = contact::build_surface(m);
        // Each quad of the box's skin is two triangles: 2 (3*2 + 2*2 + 3*2) quads.
        EXPECT_EQ(s.num_faces(), 2u * 2u * (6u + 4u + 6u)) << tph;
        const double c[3] = {1.5, 1.0, 0.5};
        const auto r = sums(m, s, c);
        EXPECT_NEAR(r.area, 2.0 * (6.0 + 2.0 + 3.0), 1e-12) << tph;
        EXPECT_EQ(r.bad_orientation, 0) << tph;
        // Divergence theorem: (1/3) sum n . x A = V for an outward closed surface.
        EXPECT_NEAR(r.outward_flux / 3.0, 6.0, 1e-12) << tph;
        // Closed: every edge is shared by exactly two faces.
        std::map<std::pair<int, int>, int> edges;
        for (std::size_t f = 0; f < s.num_faces(); ++f)
            for (int k = 0; k < 3; ++k) {
                int a = s.face_nodes[3 * f + k], b = s.face_nodes[3 * f + (k + 1) % 3];
                ++edges[{std::min(a, b), std::max(a, b)}];
            }
        for (const auto& [e, n] : edges)
            EXPECT_EQ(n, 2);
        // Surface nodes: all but the (3-1)(2-1)(2-1) = 2 interior ones.
        EXPECT_EQ(s.nodes.size(), m.num_nodes() - 2u);
    }
}

TEST(Surface, FailedElementOpensTheSurface) {
    // 3x3x3 cells, 6 tets each: kill every element of the central cell -> a cavity whose
    // 6 quads (12 triangles) become exterior, oriented into the cavity (away from the material).
    const auto m = mesh::make_box({.size = {3.0, 3.0, 3.0}, .cells = {3, 3, 3}});
    std::vector<std::uint8_t> alive(m.num_tets(), 1);
    int killed = 0;
    for (std::size_t e = 0; e < m.num_tets(); ++e) {
        const auto c = mesh::centroid(m, e);
        if (c.x > 1 && c.x < 2 && c.y > 1 && c.y < 2 && c.z > 1 && c.z < 2) {
            alive[e] = 0;
            ++killed;
        }
    }
    ASSERT_EQ(killed, 6);
    const auto s0 = contact::build_surface(m);
    const auto s1 = contact::build_surface(m, {}, alive);
    EXPECT_EQ(s1.num_faces(), s0.num_faces() + 12u);
    const double c[3] = {1.5, 1.5, 1.5};
    const auto r = sums(m, s1, c);
    EXPECT_EQ(r.bad_orientation, 0);
    EXPECT_NEAR(r.area, 6.0 * 9.0 + 6.0, 1e-12);
    EXPECT_NEAR(r.outward_flux / 3.0, 27.0 - 1.0, 1e-12); // the cavity's faces point inward
    EXPECT_EQ(s1.nodes.size(), m.num_nodes()); // the cavity's 8 corners and the 56 outer ones
}

// The incremental update after conversions (update_surface) against a full extraction
// (build_surface) of the same alive set: random batches of dead elements, two "bodies" (so that
// the surface nodes' bodies, taken from their first face, are checked too), until almost nothing
// is left. Every vector must be equal, element for element.
TEST(Surface, IncrementalUpdateAfterRandomConversionsEqualsAFullExtraction) {
    for (int tph : {5, 6}) {
        const auto m =
            mesh::make_box({.size = {1.0, 0.8, 0.6}, .cells = {7, 6, 5}, .tets_per_hex = tph});
        const auto ne = m.num_tets();
        std::vector<std::int32_t> body(ne);
        for (std::size_t e = 0; e < ne; ++e)
            body[e] = mesh::centroid(m, e).x < 0.5 ? 0 : 1;
        const auto nbr = contact::face_neighbours(m);
        std::vector<std::int32_t> off, ent;
        const auto corners = contact::node_corners(m, off, ent);
        std::vector<std::uint8_t> alive(ne, 1);
        auto S = contact::build_surface(m, body);
        std::mt19937 rng(1234u + static_cast<unsigned>(tph));
        std::vector<std::int32_t> order(ne);
        for (std::size_t e = 0; e < ne; ++e)
            order[e] = static_cast<std::int32_t>(e);
        std::shuffle(order.begin(), order.end(), rng);
        std::size_t next = 0, batches = 0, max_faces = 0, added_total = 0;
        while (next < ne) {
            // Batches of 1 .. 40 elements, some of them neighbours of each other.
            const auto n = std::min<std::size_t>(ne - next, 1 + rng() % 40);
            std::vector<std::int32_t> dead(order.begin() + std::ptrdiff_t(next),
                                           order.begin() + std::ptrdiff_t(next + n));
            next += n;
            for (const auto e : dead)
                alive[static_cast<std::size_t>(e)] = 0;
            const auto before = S;
            std::vector<std::int32_t> old_face;
            contact::update_surface(S, m, body, alive, nbr, corners, dead, &old_face);
            const auto F = contact::build_surface(m, body, alive);
            ASSERT_EQ(S.face_nodes, F.face_nodes) << tph << " batch " << batches;
            ASSERT_EQ(S.face_elem, F.face_elem) << batches;
            ASSERT_EQ(S.face_body, F.face_body) << batches;
            ASSERT_EQ(S.face_id, F.face_id) << batches;
            ASSERT_EQ(S.nodes, F.nodes) << batches;
            ASSERT_EQ(S.node_body, F.node_body) << batches;
            ASSERT_EQ(S.node_slot, F.node_slot) << batches;
            ASSERT_EQ(S.nbr_offset, F.nbr_offset) << batches;
            ASSERT_EQ(S.nbr, F.nbr) << batches;
            // old_face maps each kept face to itself in the old surface.
            ASSERT_EQ(old_face.size(), S.num_faces());
            for (std::size_t f = 0; f < S.num_faces(); ++f)
                if (old_face[f] >= 0) {
                    ASSERT_EQ(before.face_id[static_cast<std::size_t>(old_face[f])], S.face_id[f]);
                } else {
                    ++added_total;
                }
            max_faces = std::max(max_faces, S.num_faces());
            ++batches;
        }
        EXPECT_EQ(S.num_faces(), 0u);
        EXPECT_TRUE(S.nodes.empty());
        std::printf("[ measured ] %d tets/hex: %zu tets, %zu batches, up to %zu faces, %zu faces "
                    "added by updates: all equal to the full extraction\n",
                    tph, ne, batches, max_faces, added_total);
        EXPECT_GT(added_total, ne); // the updates did expose interior faces
    }
}

// The penalty contact updated in place gives the same forces, step, pairs and candidate lists,
// bit for bit, as one whose surface is re-extracted: two boxes pressed 0.3 mm into each other (one
// mesh, two bodies, with self-contact), elements dying at random, jittered nodes.
TEST(Surface, PenaltyContactUpdateEqualsRebuildBitwise) {
    auto m = mesh::make_box({.size = {0.01, 0.01, 0.006}, .cells = {6, 6, 4}});
    const auto top = mesh::make_box(
        {.origin = {0.001, 0.0005, 0.0057}, .size = {0.008, 0.008, 0.006}, .cells = {5, 5, 4}});
    const auto ne0 = m.num_tets(), nn0 = m.num_nodes();
    m.x.insert(m.x.end(), top.x.begin(), top.x.end());
    m.y.insert(m.y.end(), top.y.begin(), top.y.end());
    m.z.insert(m.z.end(), top.z.begin(), top.z.end());
    for (const auto a : top.tets)
        m.tets.push_back(a + static_cast<std::int32_t>(nn0));
    m.region.insert(m.region.end(), top.region.begin(), top.region.end());
    const auto ne = m.num_tets(), nn = m.num_nodes();
    std::vector<std::int32_t> body(ne, 0);
    for (auto e = ne0; e < ne; ++e)
        body[e] = 1;
    std::vector<double> modulus(ne, 1e11);
    const contact::ContactParams p{.enabled = true, .self = true, .friction = 0.2};
    contact::PenaltyContact full(p, m, body, modulus), inc(p, m, body, modulus);
    const auto nbr = contact::face_neighbours(m);
    std::vector<std::int32_t> off, ent;
    const auto corners = contact::node_corners(m, off, ent);
    std::mt19937 rng(7u);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    // Jittered positions (up to 3 % of a cell), some velocity, equal masses.
    auto x = m.x, y = m.y, z = m.z;
    std::vector<double> vx(nn), vy(nn), vz(nn), mass(nn, 1e-3);
    for (std::size_t a = 0; a < nn; ++a) {
        x[a] += 5e-5 * u(rng);
        y[a] += 5e-5 * u(rng);
        z[a] += 5e-5 * u(rng);
        vx[a] = 10.0 * u(rng);
        vy[a] = 10.0 * u(rng);
        vz[a] = 10.0 * u(rng);
    }
    const contact::NodeView view{x.data(),  y.data(),  z.data(),   vx.data(),
                                 vy.data(), vz.data(), mass.data()};
    std::vector<std::uint8_t> alive(ne, 1);
    std::vector<std::int32_t> order(ne);
    for (std::size_t e = 0; e < ne; ++e)
        order[e] = static_cast<std::int32_t>(e);
    std::shuffle(order.begin(), order.end(), rng);
    std::size_t pairs = 0;
    std::int64_t windows = 0;
    for (std::size_t next = 0; next + 20 < ne / 2; next += 20) {
        std::vector<std::int32_t> dead(order.begin() + std::ptrdiff_t(next),
                                       order.begin() + std::ptrdiff_t(next + 20));
        for (const auto e : dead)
            alive[static_cast<std::size_t>(e)] = 0;
        full.rebuild_surface(m, alive);
        inc.update_surface(m, alive, nbr, corners, dead);
        std::vector<double> fa(3 * nn, 0.0), fb(3 * nn, 0.0);
        const auto ra = full.compute(view, 1e-7, fa);
        const auto rb = inc.compute(view, 1e-7, fb);
        ASSERT_EQ(std::memcmp(fa.data(), fb.data(), fa.size() * sizeof(double)), 0) << next;
        ASSERT_EQ(std::memcmp(&ra.dt, &rb.dt, sizeof(double)), 0) << next;
        ASSERT_EQ(ra.element, rb.element);
        ASSERT_EQ(full.pairs().size(), inc.pairs().size());
        // The carried lists (PenaltyContact::update_candidates) are supersets of the rebuilt
        // ones: the nodes near the change list the faces within dmax + 2 margins.
        ASSERT_GE(inc.candidates(), full.candidates());
        const auto [within, missing] = inc.check_lists(view);
        ASSERT_EQ(missing, 0);
        windows += within;
        pairs += full.pairs().size();
    }
    std::printf("[ measured ] penalty contact, update vs rebuild: %zu contact pairs over the "
                "batches, bitwise equal; %lld list updates; %lld pairs in the detection window, "
                "none missing from the carried lists\n",
                pairs, static_cast<long long>(inc.list_updates()), static_cast<long long>(windows));
    EXPECT_GT(pairs, 0u);
    EXPECT_GT(inc.list_updates(), 5);
    EXPECT_GT(windows, 100);
}
