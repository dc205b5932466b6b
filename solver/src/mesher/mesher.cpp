// The mesher pipeline (see mesher.hpp).
#include "r3d/mesher/mesher.hpp"

#include "r3d/common/log.hpp"
#include "r3d/geometry/stl.hpp"
#include "r3d/mesher/delaunay.hpp"
#include "r3d/mesher/quality.hpp"

#include "sampling.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>
#include <unordered_map>

namespace r3d::mesher {

using geometry::cross;
using geometry::dot;
using geometry::norm;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Circumcentre and circumradius of a tet.
Vec3 circumcentre(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, double& radius) {
    const Vec3 u = b - a, v = c - a, w = d - a;
    const double det = dot(u, cross(v, w));
    const Vec3 oc = (dot(u, u) * cross(v, w) + dot(v, v) * cross(w, u) + dot(w, w) * cross(u, v)) *
                    (1.0 / (2.0 * det));
    radius = norm(oc);
    return a + oc;
}

struct Cells {
    std::vector<std::int32_t> tets;
    std::vector<Vec3> centroid;
};

/// The grid's volume: the sum of its tets' signed volumes (m^3).
double grid_volume(const TetGrid& g) {
    double vol = 0;
    for (std::size_t t = 0; t < g.num_tets(); ++t)
        vol += signed_volume(g.corner(t, 0), g.corner(t, 1), g.corner(t, 2), g.corner(t, 3));
    return vol;
}

/// Delaunay of the nodes, keeping the cells whose centroid is inside the object.
Cells inside_cells(const Domain& d, const NodeSet& nodes, MeshStats& st) {
    Cells c;
    const std::vector<std::int32_t> all = delaunay_tets(nodes.x);
    const std::size_t n = all.size() / 4;
    st.delaunay_cells = n;
    std::vector<std::uint8_t> keep(n);
#pragma omp parallel for schedule(static)
    for (std::size_t t = 0; t < n; ++t) {
        const Vec3 m = (nodes.x[static_cast<std::size_t>(all[4 * t])] +
                        nodes.x[static_cast<std::size_t>(all[4 * t + 1])] +
                        nodes.x[static_cast<std::size_t>(all[4 * t + 2])] +
                        nodes.x[static_cast<std::size_t>(all[4 * t + 3])]) *
                       0.25;
        // A cell with an interior node is inside (interior nodes keep a gap from every
        // boundary); one spanned by boundary nodes only is judged by its centroid.
        bool interior = false;
        for (int k = 0; k < 4; ++k)
            interior =
                interior ||
                nodes.kind[static_cast<std::size_t>(all[4 * t + static_cast<std::size_t>(k)])] ==
                    NodeKind::interior;
        keep[t] = interior || d.sdf(m) < 0;
    }
    for (std::size_t t = 0; t < n; ++t)
        if (keep[t]) {
            c.tets.insert(c.tets.end(), all.begin() + static_cast<std::ptrdiff_t>(4 * t),
                          all.begin() + static_cast<std::ptrdiff_t>(4 * t + 4));
        }
    st.outside_cells = n - c.tets.size() / 4;
    return c;
}

/// Density control: a node at the circumcentre of every cell that is too large (well inside).
std::size_t insert_nodes(const Domain& d, NodeSet& nodes, const Cells& c, double h,
                         double insert_above, double gap, const SizeField& sf) {
    const std::size_t nt = c.tets.size() / 4;
    std::vector<Vec3> add;
    for (std::size_t t = 0; t < nt; ++t) {
        double r = 0;
        const Vec3 cc = circumcentre(nodes.x[static_cast<std::size_t>(c.tets[4 * t])],
                                     nodes.x[static_cast<std::size_t>(c.tets[4 * t + 1])],
                                     nodes.x[static_cast<std::size_t>(c.tets[4 * t + 2])],
                                     nodes.x[static_cast<std::size_t>(c.tets[4 * t + 3])], r);
        int b = 0;
        // Curvature- or thickness-refined sizes: judged by the local size (uniform and
        // feature-graded sizes keep h, their smallest size, as before).
        const double hc = sf.refined() ? sf(cc) : h;
        if (r > insert_above * hc && d.sdf(cc) < 0 && d.boundary_distance(cc, b) > gap * hc)
            add.push_back(cc);
    }
    // Several large cells can share a void: keep inserted nodes at least h/2 apart.
    std::vector<Vec3> kept;
    for (const Vec3& p : add) {
        bool close = false;
        const double hp = sf.refined() ? sf(p) : h;
        for (std::size_t k = kept.size(); k-- > 0 && !close;)
            close = norm2(kept[k] - p) < 0.25 * hp * hp;
        if (!close)
            kept.push_back(p);
    }
    for (const Vec3& p : kept)
        nodes.add(p, NodeKind::interior, -1);
    return kept.size();
}

/// Steiner nodes on the interfaces crossed by cell edges between interior nodes of two bodies
/// (bisection on the first body's signed distance, then projection onto its surface); returns
/// the number of nodes added or removed.
std::size_t add_interface_nodes(const Domain& d, NodeSet& nodes, const Cells& c, double h,
                                const SizeField& sf) {
    std::vector<int> body(nodes.size(), -1);
    for (std::size_t i = 0; i < nodes.size(); ++i)
        if (nodes.kind[i] == NodeKind::interior)
            body[i] = d.body_at(nodes.x[i]);
    struct Steiner {
        Vec3 x;
        int body;
        std::size_t nearer; ///< the crossing edge's interior node nearer the interface
    };
    std::vector<Steiner> add;
    const std::size_t nt = c.tets.size() / 4;
    for (std::size_t t = 0; t < nt; ++t)
        for (int p = 0; p < 4; ++p)
            for (int q = p + 1; q < 4; ++q) {
                const auto u =
                    static_cast<std::size_t>(c.tets[4 * t + static_cast<std::size_t>(p)]);
                const auto v =
                    static_cast<std::size_t>(c.tets[4 * t + static_cast<std::size_t>(q)]);
                if (body[u] < 0 || body[v] < 0 || body[u] == body[v])
                    continue;
                const auto& s = *d.bodies()[static_cast<std::size_t>(body[u])].shape;
                Vec3 lo = nodes.x[u], hi = nodes.x[v]; // s < 0 at lo, >= 0 at hi
                for (int it = 0; it < 40; ++it) {
                    const Vec3 mid = 0.5 * (lo + hi);
                    (s.sdf(mid) < 0 ? lo : hi) = mid;
                }
                int bu = 0, bv = 0;
                const std::size_t nearer =
                    d.boundary_distance(nodes.x[u], bu) < d.boundary_distance(nodes.x[v], bv) ? u
                                                                                              : v;
                add.push_back({s.project(0.5 * (lo + hi), 4), body[u], nearer});
            }
    // Where a boundary node already sits at the crossing, the interior node nearer the
    // interface goes instead.
    std::size_t changed = 0;
    std::vector<std::uint8_t> keep(nodes.size(), 1);
    const std::size_t n0 = nodes.size();
    for (const auto& a : add) {
        bool close = false;
        const double ha = sf.refined() ? sf(a.x) : h;
        for (std::size_t i = 0; i < nodes.size() && !close; ++i)
            close = nodes.kind[i] != NodeKind::interior && norm2(nodes.x[i] - a.x) < 0.04 * ha * ha;
        if (!close) {
            nodes.add(a.x, NodeKind::surface, a.body);
            keep.push_back(1);
            ++changed;
        } else if (keep[a.nearer]) {
            keep[a.nearer] = 0;
            ++changed;
        }
    }
    if (nodes.size() > n0 || changed > 0)
        nodes.compact(keep);
    return changed;
}

/// A boundary face is "on the surface" when its centroid is within this fraction of its longest
/// edge from it: a chord of a curved surface lies e^2 / (8 R) off it, under 0.2 e for e < 1.6 R,
/// while a face cutting through the object lies ~e deep.
constexpr double kChordDepth = 0.2;

using FaceKey = std::array<std::int32_t, 3>;

/// How a face with corners a, b, c sits on the object's surface: its centroid, longest edge,
/// the distance at the centroid, and whether that is within max(tol, kChordDepth * the longest
/// edge) (check_mesh's test, also the peeling's and the optimiser's).
struct FaceFit {
    Vec3 centroid;
    double emax, sdf;
    bool on;
};
FaceFit face_fit(const Domain& d, const Vec3& a, const Vec3& b, const Vec3& c, double tol) {
    FaceFit f;
    f.centroid = (a + b + c) * (1.0 / 3.0);
    f.emax = std::max({norm(b - a), norm(c - b), norm(a - c)});
    f.sdf = d.sdf(f.centroid);
    f.on = std::abs(f.sdf) < std::max(tol, kChordDepth * f.emax);
    return f;
}
/// Does face (a, b, c) of fit `f`, its normal (b - a) x (c - a) taken as its outward one, face
/// into the object (folded over): its normal more than 90 degrees from the distance's gradient
/// at the centroid, and at a point 0.3 of its longest edge out along the normal (inside the body
/// when the face is folded over)? By a sharp edge the centroid's gradient can be the other
/// surface's; on the random scenes the second point halved the optimiser's loss of Q min (mean
/// -0.0016 -> -0.0009), same defects.
bool faces_in(const Domain& d, const Vec3& a, const Vec3& b, const Vec3& c, const FaceFit& f) {
    // One-sided differences of the distance, whose value at x is sx.
    const double e = 1e-4 * f.emax;
    const auto gradient = [&d, e](const Vec3& x, double sx) {
        return Vec3{d.sdf(x + Vec3{e, 0, 0}) - sx, d.sdf(x + Vec3{0, e, 0}) - sx,
                    d.sdf(x + Vec3{0, 0, e}) - sx};
    };
    const Vec3 n = cross(b - a, c - a);
    if (dot(n, gradient(f.centroid, f.sdf)) > 0)
        return false;
    const Vec3 q = f.centroid + n * (0.3 * f.emax / norm(n));
    return !(dot(n, gradient(q, d.sdf(q))) > 0);
}
struct FaceKeyHash {
    std::size_t operator()(const FaceKey& k) const {
        return (static_cast<std::size_t>(k[0]) * 73856093u) ^
               (static_cast<std::size_t>(k[1]) * 19349663u) ^
               (static_cast<std::size_t>(k[2]) * 83492791u);
    }
};
constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

FaceKey sorted_face(const std::int32_t* t, int f) {
    FaceKey k{t[kFace[f][0]], t[kFace[f][1]], t[kFace[f][2]]};
    std::sort(k.begin(), k.end());
    return k;
}

using geometry::edge_key;

/// Adds `delta` to the count of each of face k's three edges.
void count_face_edges(std::unordered_map<std::int64_t, int>& edges, const FaceKey& k, int delta) {
    for (std::size_t q = 0; q < 3; ++q)
        edges[edge_key(k[q], k[(q + 1) % 3])] += delta;
}

/// Peels boundary tets that are flat slivers spanned by surface nodes (their removal leaves the
/// boundary on the surface: the exposed faces join surface nodes too), repeatedly. Only tets
/// whose four nodes are constrained can be peeled. Such a tet is also peeled, whatever its
/// quality, when it alone forms a fan round a boundary edge that more than two boundary faces
/// share (on a part two or three tets across, two fans of cells can meet along a chord with the
/// cell between them removed as outside: a non-manifold boundary, which the optimiser's moves
/// can turn into overlapping tets). Only faces of constrained nodes are counted: no other face
/// can be a boundary face.
std::size_t peel_slivers(const Domain& d, const NodeSet& nodes, std::vector<std::int32_t>& tets,
                         double peel_below, double h) {
    const std::size_t nt = tets.size() / 4;
    const auto constrained = [&](std::int32_t v) {
        return nodes.kind[static_cast<std::size_t>(v)] != NodeKind::interior;
    };
    std::vector<std::size_t> cand;
    std::unordered_map<FaceKey, int, FaceKeyHash> count;
    for (std::size_t t = 0; t < nt; ++t) {
        int n_constrained = 0;
        for (int k = 0; k < 4; ++k)
            n_constrained += constrained(tets[4 * t + static_cast<std::size_t>(k)]);
        if (n_constrained == 4)
            cand.push_back(t);
        if (n_constrained >= 3)
            for (int f = 0; f < 4; ++f) {
                const FaceKey k = sorted_face(&tets[4 * t], f);
                if (constrained(k[0]) && constrained(k[1]) && constrained(k[2]))
                    ++count[k];
            }
    }
    // Boundary faces per edge, kept up to date as tets are peeled.
    std::unordered_map<std::int64_t, int> edge_open;
    for (const auto& [k, n] : count)
        if (n == 1)
            count_face_edges(edge_open, k, 1);
    // Tet tt alone forms a fan round one of its edges shared by > 2 boundary faces: both its
    // faces through that edge (those opposite the edge's other two corners) are open.
    constexpr int kEdge[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2},
                                 {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
    const auto lone_fan = [&](const std::int32_t* tt) {
        for (const auto& e : kEdge)
            if (count[sorted_face(tt, e[2])] == 1 && count[sorted_face(tt, e[3])] == 1 &&
                edge_open[edge_key(tt[e[0]], tt[e[1]])] > 2)
                return true;
        return false;
    };
    // An open face of tt, of three surface nodes (none on a feature, where the distance's
    // gradient can be the other surface's), faces in: tt lies between it and the surface, over
    // a pocket that peeling opened under it (on a rod 1.5 h in radius, a tet of four surface
    // nodes peeled from under a flat one; the optimiser then folded the pocket's roof over the
    // surface). Such a tet goes too.
    const auto faces_in_open = [&](const std::int32_t* tt) {
        for (int f = 0; f < 4; ++f) {
            if (count[sorted_face(tt, f)] != 1)
                continue;
            bool smooth = true;
            for (int k = 0; k < 3; ++k)
                smooth = smooth &&
                         nodes.kind[static_cast<std::size_t>(tt[kFace[f][k]])] == NodeKind::surface;
            if (!smooth)
                continue;
            Vec3 p0 = nodes.x[static_cast<std::size_t>(tt[kFace[f][0]])],
                 p1 = nodes.x[static_cast<std::size_t>(tt[kFace[f][1]])],
                 p2 = nodes.x[static_cast<std::size_t>(tt[kFace[f][2]])];
            // Outward for tt: away from its corner off the face.
            if (dot(cross(p1 - p0, p2 - p0), nodes.x[static_cast<std::size_t>(tt[f])] - p0) > 0)
                std::swap(p1, p2);
            if (faces_in(d, p0, p1, p2, face_fit(d, p0, p1, p2, 0.1 * h)))
                return true;
        }
        return false;
    };
    std::vector<std::uint8_t> keep(nt, 1);
    std::size_t peeled_total = 0;
    for (int round = 0; round < 10; ++round) {
        std::size_t peeled = 0;
        for (std::size_t t : cand) {
            if (!keep[t])
                continue;
            const std::int32_t* tt = &tets[4 * t];
            int open = 0;
            for (int f = 0; f < 4; ++f)
                open += count[sorted_face(tt, f)] == 1;
            if (open == 0)
                continue;
            const Vec3 a = nodes.x[static_cast<std::size_t>(tt[0])],
                       b = nodes.x[static_cast<std::size_t>(tt[1])],
                       c = nodes.x[static_cast<std::size_t>(tt[2])],
                       e = nodes.x[static_cast<std::size_t>(tt[3])];
            if (radius_ratio(a, b, c, e) >= peel_below && !lone_fan(tt) && !faces_in_open(tt))
                continue;
            // The faces it would expose must lie on the surface.
            bool exposed_ok = true;
            for (int f = 0; f < 4 && exposed_ok; ++f) {
                if (count[sorted_face(tt, f)] == 1)
                    continue;
                const auto X = [&](int k) {
                    return nodes.x[static_cast<std::size_t>(tt[kFace[f][k]])];
                };
                exposed_ok = face_fit(d, X(0), X(1), X(2), 0.1 * h).on;
            }
            if (exposed_ok) {
                keep[t] = 0;
                ++peeled;
                for (int f = 0; f < 4; ++f) {
                    const FaceKey k = sorted_face(tt, f);
                    const int n = --count[k];
                    count_face_edges(edge_open, k,
                                     n == 1   ? 1
                                     : n == 0 ? -1
                                              : 0); // exposed, or gone
                }
            }
        }
        peeled_total += peeled;
        if (peeled == 0)
            break;
    }
    if (peeled_total > 0) {
        std::vector<std::int32_t> out;
        out.reserve(tets.size());
        for (std::size_t t = 0; t < nt; ++t)
            if (keep[t])
                out.insert(out.end(), tets.begin() + static_cast<std::ptrdiff_t>(4 * t),
                           tets.begin() + static_cast<std::ptrdiff_t>(4 * t + 4));
        tets.swap(out);
    }
    return peeled_total;
}

/// The boundary defects of a set of cells (check_mesh's counts, before there is a grid): the
/// boundary edges of more than two boundary faces, and the boundary faces off the surface.
/// Only faces of two or more constrained nodes are counted: both tets of such a face have as
/// many, so the count is exact for them, and the other tets need no hashing (on the 500k
/// cylinder about 0.05 s, against 0.9 s for every face). A boundary face of two or three
/// interior nodes could only be a face of the Delaunay triangulation's hull (cells with an
/// interior node are all kept); check_mesh still reports it.
struct CellDefects {
    std::vector<std::array<std::int32_t, 2>> edges;
    std::vector<FaceKey> faces;
    std::size_t size() const { return edges.size() + faces.size(); }
};
CellDefects cell_defects(const Domain& d, const NodeSet& nodes,
                         const std::vector<std::int32_t>& tets, double tol) {
    const auto constrained = [&](std::int32_t v) {
        return nodes.kind[static_cast<std::size_t>(v)] != NodeKind::interior;
    };
    std::unordered_map<FaceKey, int, FaceKeyHash> count;
    const std::size_t nt = tets.size() / 4;
    for (std::size_t t = 0; t < nt; ++t) {
        const std::int32_t* tt = &tets[4 * t];
        if (constrained(tt[0]) + constrained(tt[1]) + constrained(tt[2]) + constrained(tt[3]) < 2)
            continue;
        for (int f = 0; f < 4; ++f) {
            const FaceKey k = sorted_face(tt, f);
            if (constrained(k[0]) + constrained(k[1]) + constrained(k[2]) >= 2)
                ++count[k];
        }
    }
    CellDefects df;
    std::unordered_map<std::int64_t, int> edge_faces;
    for (const auto& [k, n] : count) {
        if (n != 1)
            continue;
        count_face_edges(edge_faces, k, 1);
        bool on = true;
        for (std::int32_t v : k)
            on = on && nodes.kind[static_cast<std::size_t>(v)] != NodeKind::interior;
        const auto X = [&](int q) { return nodes.x[static_cast<std::size_t>(k[q])]; };
        if (!on || !face_fit(d, X(0), X(1), X(2), tol).on)
            df.faces.push_back(k);
    }
    for (const auto& [e, n] : edge_faces)
        if (n > 2)
            df.edges.push_back(
                {static_cast<std::int32_t>(e >> 32), static_cast<std::int32_t>(e & 0xFFFFFFFFu)});
    std::sort(df.edges.begin(), df.edges.end());
    std::sort(df.faces.begin(), df.faces.end());
    return df;
}

/// Repairs the boundary defects that the Delaunay stage leaves where the surface triangulation
/// is not a subset of the nodes' Delaunay triangulation: at concave edges where two primitives
/// join, a cell kept for its interior node can reach across the outside wedge (a boundary edge
/// of four faces, or a face off the surface), and on parts about one size across a face can
/// cut through. Each round takes the cells' defects (cell_defects) and, for each, either drops
/// the interior nodes of the cells holding it, or, when it has none (or dropping did not
/// reduce the count), adds a node on the surface (on the curve, for an edge of two nodes of
/// one feature curve) where the defect's edge midpoint or face centroid projects; then
/// re-triangulates and peels. A round is kept only when the count falls; at most max_rounds.
/// Nothing runs on a defect-free triangulation. Returns the rounds kept.
int repair_boundary(const Domain& d, NodeSet& nodes, Cells& cells, MeshStats& st, double peel_below,
                    double h, int max_rounds) {
    if (max_rounds <= 0)
        return 0;
    const double tol = 0.1 * h;
    CellDefects df = cell_defects(d, nodes, cells.tets, tol);
    const auto has = [](const std::int32_t* tt, std::int32_t v) {
        return tt[0] == v || tt[1] == v || tt[2] == v || tt[3] == v;
    };
    // One try; `dropped_any` tells whether it dropped a node (if not, a try without dropping
    // would do the same).
    bool dropped_any = false;
    const auto attempt = [&](bool drop) {
        std::vector<std::uint8_t> keep(nodes.size(), 1);
        const auto X = [&](std::int32_t v) { return nodes.x[static_cast<std::size_t>(v)]; };
        // Marks the interior nodes of the cells holding all of `v`; false if there are none.
        const auto drop_interior = [&](std::initializer_list<std::int32_t> v) {
            bool any = false;
            for (std::size_t t = 0; drop && t < cells.tets.size() / 4; ++t) {
                const std::int32_t* tt = &cells.tets[4 * t];
                if (!std::all_of(v.begin(), v.end(), [&](std::int32_t u) { return has(tt, u); }))
                    continue;
                for (int k = 0; k < 4; ++k)
                    if (nodes.kind[static_cast<std::size_t>(tt[k])] == NodeKind::interior) {
                        keep[static_cast<std::size_t>(tt[k])] = 0;
                        any = true;
                    }
            }
            return any;
        };
        struct Add {
            Vec3 x;
            NodeKind kind;
            std::int32_t entity;
        };
        std::vector<Add> add;
        const auto add_on_surface = [&](const Vec3& p) {
            int b = 0;
            d.boundary_distance(p, b);
            add.push_back({d.project_to_surface(p, b), NodeKind::surface, b});
        };
        for (const auto& e : df.edges) {
            if (drop_interior({e[0], e[1]}))
                continue;
            const auto u = static_cast<std::size_t>(e[0]), w = static_cast<std::size_t>(e[1]);
            Vec3 m = 0.5 * (X(e[0]) + X(e[1]));
            if (nodes.kind[u] == NodeKind::curve && nodes.kind[w] == NodeKind::curve &&
                nodes.entity[u] == nodes.entity[w] && d.project_to_curve(m, nodes.entity[u]))
                add.push_back({m, NodeKind::curve, nodes.entity[u]});
            else
                add_on_surface(m);
        }
        for (const auto& k : df.faces)
            if (!drop_interior({k[0], k[1], k[2]}))
                add_on_surface((X(k[0]) + X(k[1]) + X(k[2])) * (1.0 / 3.0));
        const auto dropped = static_cast<std::size_t>(std::count(keep.begin(), keep.end(), 0));
        dropped_any = dropped > 0;
        nodes.compact(keep);
        // A new node next to a boundary node (within 0.2 h) would make a sliver: not added.
        std::size_t added = 0;
        for (const Add& a : add) {
            bool close = false;
            for (std::size_t i = 0; i < nodes.size() && !close; ++i)
                close =
                    nodes.kind[i] != NodeKind::interior && norm2(nodes.x[i] - a.x) < 0.04 * h * h;
            if (!close) {
                nodes.add(a.x, a.kind, a.entity);
                ++added;
            }
        }
        if (dropped + added == 0)
            return df;
        cells = inside_cells(d, nodes, st);
        peel_slivers(d, nodes, cells.tets, peel_below, h);
        CellDefects after = cell_defects(d, nodes, cells.tets, tol);
        log::debug("boundary repair: {} interior nodes dropped, {} boundary nodes added: {} + {} "
                   "defects -> {} + {} (edges of > 2 faces + faces off the surface)",
                   dropped, added, df.edges.size(), df.faces.size(), after.edges.size(),
                   after.faces.size());
        return after;
    };
    int kept = 0;
    for (int round = 0; round < max_rounds && df.size() > 0; ++round) {
        const NodeSet saved = nodes;
        const Cells saved_cells = cells;
        CellDefects next = attempt(true);
        if (next.size() >= df.size() && dropped_any) {
            nodes = saved;
            cells = saved_cells;
            next = attempt(false);
        }
        if (next.size() >= df.size()) {
            nodes = saved;
            cells = saved_cells;
            break;
        }
        df = std::move(next);
        ++kept;
    }
    return kept;
}

/// One optimal-Delaunay-triangulation (ODT) smoothing step (opt-in,
/// `mesh.advanced.odt_iterations`; Chen & Xu's ODT as in Alliez et al. 2005, "Variational
/// tetrahedral meshing"): every interior node goes to the volume-weighted mean of the
/// circumcentres of its cells (the position that minimises the interpolation error of |x|^2 over
/// its star, which drives the cells towards regular ones); with `surface`, surface nodes go to
/// the same mean projected back onto their surface (curve and corner nodes stay). A move is
/// capped at 0.3 h and taken only if an interior node stays in its body, `gap` (m) inside every
/// boundary.
/// Returns the number of nodes moved.
std::size_t odt_step(const Domain& d, NodeSet& nodes, const Cells& c, double h, double gap,
                     bool surface) {
    const std::size_t n = nodes.size();
    std::vector<Vec3> acc(n, Vec3{0, 0, 0});
    std::vector<double> w(n, 0.0);
    const std::size_t nt = c.tets.size() / 4;
    for (std::size_t t = 0; t < nt; ++t) {
        const auto* tt = &c.tets[4 * t];
        const Vec3 a = nodes.x[static_cast<std::size_t>(tt[0])],
                   b = nodes.x[static_cast<std::size_t>(tt[1])],
                   q = nodes.x[static_cast<std::size_t>(tt[2])],
                   e = nodes.x[static_cast<std::size_t>(tt[3])];
        const double vol = std::abs(dot(b - a, cross(q - a, e - a))) / 6.0;
        if (!(vol > 1e-12 * h * h * h))
            continue;
        double r = 0;
        const Vec3 cc = circumcentre(a, b, q, e, r);
        for (int k = 0; k < 4; ++k) {
            const auto v = static_cast<std::size_t>(tt[k]);
            acc[v] += vol * cc;
            w[v] += vol;
        }
    }
    std::size_t moved = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (nodes.frozen[i] || w[i] <= 0)
            continue;
        const NodeKind k = nodes.kind[i];
        if (k != NodeKind::interior && !(surface && k == NodeKind::surface))
            continue;
        const Vec3 x0 = nodes.x[i];
        Vec3 y = acc[i] * (1.0 / w[i]);
        if (norm(y - x0) > 0.3 * h)
            y = x0 + (0.3 * h / norm(y - x0)) * (y - x0);
        if (k == NodeKind::surface) {
            y = d.project_to_surface(y, nodes.entity[i]);
            if (std::abs(d.bodies()[static_cast<std::size_t>(nodes.entity[i])].shape->sdf(y)) >
                    1e-7 * h ||
                norm(y - x0) > 0.3 * h)
                continue;
        } else {
            int b = 0;
            if (!(d.sdf(y) < 0) || d.boundary_distance(y, b) < gap || d.body_at(y) != d.body_at(x0))
                continue;
        }
        nodes.x[i] = y;
        ++moved;
    }
    return moved;
}

/// Node kinds after an optimisation that may have dropped nodes (origin: see OptimiseStats).
void remap_kinds(std::vector<NodeKind>& kind, const std::vector<std::int32_t>& origin,
                 std::size_t n) {
    if (!origin.empty()) {
        std::vector<NodeKind> k2;
        for (std::int32_t v : origin)
            k2.push_back(static_cast<std::size_t>(v) < kind.size()
                             ? kind[static_cast<std::size_t>(v)]
                             : NodeKind::interior);
        kind = std::move(k2);
    }
    kind.resize(n, NodeKind::interior);
}

} // namespace

double size_for_tets(double volume, double tets, double lattice_ratio) {
    if (!(volume > 0) || !(tets > 0))
        throw std::invalid_argument("size_for_tets: volume and tet count must be > 0");
    return std::cbrt(12.0 * volume / tets) / lattice_ratio;
}

void check_mesh(const Domain& d, const TetGrid& g, const std::vector<NodeKind>& kind, double tol,
                MeshStats& st) {
    const std::size_t nt = g.num_tets();
    std::unordered_map<FaceKey, int, FaceKeyHash> count;
    count.reserve(nt * 3);
    for (std::size_t t = 0; t < nt; ++t)
        for (int f = 0; f < 4; ++f)
            ++count[sorted_face(&g.tets[4 * t], f)];
    st.boundary_faces = 0;
    st.boundary_faces_off_surface = 0;
    std::unordered_map<std::int64_t, int> edge_faces; // boundary faces per edge
    for (const auto& [k, n] : count) {
        if (n != 1)
            continue;
        ++st.boundary_faces;
        count_face_edges(edge_faces, k, 1);
        bool on = true;
        for (std::int32_t v : k)
            on = on && kind[static_cast<std::size_t>(v)] != NodeKind::interior;
        const FaceFit fit = face_fit(d, g.node(static_cast<std::size_t>(k[0])),
                                     g.node(static_cast<std::size_t>(k[1])),
                                     g.node(static_cast<std::size_t>(k[2])), tol);
        const bool nodes_on = on;
        on = on && fit.on;
        if (!on && st.boundary_faces_off_surface < 10)
            log::debug("boundary face off the surface: centroid ({:.4f}, {:.4f}, {:.4f}), sdf "
                       "{:.3g} m, longest edge {:.3g} m, {}",
                       fit.centroid.x, fit.centroid.y, fit.centroid.z, fit.sdf, fit.emax,
                       nodes_on ? "all nodes on the boundary" : "an interior node");
        st.boundary_faces_off_surface += !on;
    }
    // A closed, manifold boundary has every boundary edge on exactly two boundary faces; more
    // means two fans of tets meet along the edge (a notch between them, or, once nodes have
    // moved, an overlap).
    st.boundary_edges_nonmanifold = 0;
    for (const auto& [e, n] : edge_faces)
        if (n > 2) {
            if (st.boundary_edges_nonmanifold < 10) {
                const Vec3 a = g.node(static_cast<std::size_t>(e >> 32)),
                           b = g.node(static_cast<std::size_t>(e & 0xFFFFFFFFu));
                log::debug("boundary edge of {} boundary faces: ({:.4f}, {:.4f}, {:.4f})-({:.4f}, "
                           "{:.4f}, {:.4f})",
                           n, a.x, a.y, a.z, b.x, b.y, b.z);
            }
            ++st.boundary_edges_nonmanifold;
        }
    // Overlapping tets show as a boundary that intersects itself (the STL solid's exact test);
    // it needs a closed, manifold boundary, so only then.
    st.boundary_self_intersections = 0;
    if (st.boundary_edges_nonmanifold == 0 && st.boundary_faces >= 4) {
        geometry::TriangleSoup soup;
        std::unordered_map<std::int32_t, int> vid;
        for (const auto& [k, n] : count)
            if (n == 1)
                for (std::int32_t v : k) {
                    const auto [it, added] = vid.try_emplace(v, static_cast<int>(vid.size()));
                    if (added)
                        soup.vertices.push_back(g.node(static_cast<std::size_t>(v)));
                    soup.triangles.push_back(it->second);
                }
        try {
            Vec3 x;
            st.boundary_self_intersections = geometry::self_intersections(std::move(soup), &x);
            if (st.boundary_self_intersections > 0)
                log::debug("boundary faces intersecting each other (overlapping tets): {} pairs, "
                           "the first at ({:.4f}, {:.4f}, {:.4f})",
                           st.boundary_self_intersections, x.x, x.y, x.z);
        } catch (const std::runtime_error& e) { // a zero-area boundary face
            log::debug("boundary self-intersection check skipped: {}", e.what());
        }
    }
    st.interface_crossings = 0;
    if (d.bodies().size() > 1) {
        for (std::size_t t = 0; t < nt; ++t) {
            int body = -1;
            bool cross_ok = true;
            for (int k = 0; k < 4; ++k) {
                const auto v =
                    static_cast<std::size_t>(g.tets[4 * t + static_cast<std::size_t>(k)]);
                if (kind[v] != NodeKind::interior)
                    continue;
                const int b = d.body_at(g.node(v));
                if (body >= 0 && b != body)
                    cross_ok = false;
                body = b;
            }
            if (body >= 0 && d.bodies()[static_cast<std::size_t>(body)].region != g.region[t])
                cross_ok = false;
            if (!cross_ok && st.interface_crossings < 10) {
                std::string what;
                for (int k = 0; k < 4; ++k) {
                    const auto v =
                        static_cast<std::size_t>(g.tets[4 * t + static_cast<std::size_t>(k)]);
                    int b = 0;
                    what += fmt::format(" {}:{}/body {} ({:.2g} h from a boundary)", v,
                                        static_cast<int>(kind[v]), d.body_at(g.node(v)),
                                        d.boundary_distance(g.node(v), b) / tol * 0.1);
                }
                log::debug("interface crossing: tet {} region {}, nodes (kind/body){}", t,
                           g.region[t], what);
            }
            st.interface_crossings += !cross_ok;
        }
    }
}

MeshResult mesh_domain(const Domain& d, const MeshOptions& opt) {
    const auto t_start = std::chrono::steady_clock::now();
    MeshResult res;
    MeshStats& st = res.stats;
    const double h = opt.size;
    PlacementOptions po = opt.place;
    po.sizing.h = h;

    auto t0 = std::chrono::steady_clock::now();
    NodeSet nodes = place_nodes(d, po);
    st.nodes_placed = nodes.size();
    st.t_place = seconds_since(t0);

    t0 = std::chrono::steady_clock::now();
    RelaxStats rs = relax_nodes(d, nodes, po.sizing, opt.relax);
    st.relax_steps = rs.steps;
    st.nodes_removed = rs.removed;
    st.t_relax = seconds_since(t0);

    t0 = std::chrono::steady_clock::now();
    Cells cells = inside_cells(d, nodes, st);
    st.t_delaunay = seconds_since(t0);

    // A short relaxation of the nodes (at most max_steps, 0: none), then a re-triangulation,
    // both timed and counted: after inserting nodes and after each interface round.
    const auto relax_and_retriangulate = [&](int max_steps) {
        if (max_steps > 0) {
            t0 = std::chrono::steady_clock::now();
            RelaxOptions ro = opt.relax;
            ro.max_steps = std::min(ro.max_steps, max_steps);
            rs = relax_nodes(d, nodes, po.sizing, ro);
            st.relax_steps += rs.steps;
            st.nodes_removed += rs.removed;
            st.t_relax += seconds_since(t0);
        }
        t0 = std::chrono::steady_clock::now();
        cells = inside_cells(d, nodes, st);
        st.t_delaunay += seconds_since(t0);
    };

    const SizeField sf(d, po.sizing);
    // Opt-in ODT smoothing, each step followed by a re-triangulation; interior nodes keep the
    // relaxation's gap from the boundary.
    for (int it = 0; it < opt.odt_iterations; ++it) {
        t0 = std::chrono::steady_clock::now();
        const std::size_t moved = odt_step(
            d, nodes, cells, h, opt.relax.interior_gap * opt.relax.r0_ratio * h, opt.odt_surface);
        st.t_relax += seconds_since(t0);
        relax_and_retriangulate(0);
        log::debug("odt step {}: {} nodes moved", it, moved);
    }

    // Density control: fill voids, relax the newcomers with their neighbourhood, re-triangulate.
    const std::size_t inserted =
        insert_nodes(d, nodes, cells, h, opt.insert_above, opt.relax.interior_gap, sf);
    st.nodes_inserted = inserted;
    if (inserted > 0)
        relax_and_retriangulate(100);

    // Conforming interfaces: a cell joining interior nodes of two bodies crosses an interface;
    // a Steiner node goes where that edge meets it, the nodes relax briefly and are
    // re-triangulated, until no cell crosses.
    if (d.bodies().size() > 1) {
        for (int round = 0; round < 10; ++round) {
            const std::size_t added = add_interface_nodes(d, nodes, cells, h, sf);
            st.interface_nodes += added;
            log::debug("interface round {}: {} nodes added or removed", round, added);
            if (added == 0)
                break;
            // The Steiner nodes join the dynamic method for a few steps (they would otherwise
            // sit where the crossing edge happened to be); the last rounds only re-triangulate.
            relax_and_retriangulate(round < 6 ? 20 : 0);
        }
    }

    t0 = std::chrono::steady_clock::now();
    st.peeled = peel_slivers(d, nodes, cells.tets, opt.peel_below, h);
    st.repair_rounds = repair_boundary(d, nodes, cells, st, opt.peel_below, h, opt.repair_rounds);
    if (st.repair_rounds > 0)
        log::info("mesh: the Delaunay stage's boundary defects repaired in {} round(s) (-v: how)",
                  st.repair_rounds);
    // Drop nodes no tet uses (possible after peeling) and label regions.
    TetGrid& g = res.grid;
    {
        std::vector<std::int32_t> map(nodes.size(), -1);
        for (std::int32_t v : cells.tets)
            map[static_cast<std::size_t>(v)] = 0;
        std::int32_t next = 0;
        for (std::size_t i = 0; i < nodes.size(); ++i)
            if (map[i] == 0) {
                map[i] = next++;
                g.add_node(nodes.x[i]);
                res.kind.push_back(nodes.kind[i]);
            }
        g.tets.resize(cells.tets.size());
        for (std::size_t i = 0; i < cells.tets.size(); ++i)
            g.tets[i] = map[static_cast<std::size_t>(cells.tets[i])];
        // Entities of the kept nodes, for the optimiser's projections.
        std::vector<std::int32_t> entity;
        for (std::size_t i = 0; i < nodes.size(); ++i)
            if (map[i] >= 0)
                entity.push_back(nodes.entity[i]);
        nodes.entity = std::move(entity);
    }
    const std::size_t nt = g.num_tets();
    if (nt == 0)
        throw std::runtime_error("meshing produced no tetrahedra inside the object");
    g.region.resize(nt);
#pragma omp parallel for schedule(static)
    for (std::size_t t = 0; t < nt; ++t) {
        // The body of its interior nodes (one body when the interface conforms), else of its
        // centroid.
        Vec3 probe = (g.corner(t, 0) + g.corner(t, 1) + g.corner(t, 2) + g.corner(t, 3)) * 0.25;
        for (int k = 0; k < 4; ++k)
            if (res.kind[static_cast<std::size_t>(g.tets[4 * t + static_cast<std::size_t>(k)])] ==
                NodeKind::interior)
                probe = g.corner(t, k);
        g.region[t] = d.bodies()[static_cast<std::size_t>(d.body_at(probe))].region;
    }
    st.t_cleanup = seconds_since(t0);

    if (opt.optimise_enabled) {
        t0 = std::chrono::steady_clock::now();
        NodeConstraints c;
        std::vector<NodeKind>& kind = res.kind;
        std::vector<std::int32_t>& entity = nodes.entity;
        // Mobility and feature curve of every node of g, from its kind and entity.
        const auto set_mobility = [&]() {
            c.mobility.resize(g.num_nodes());
            c.curve.resize(g.num_nodes());
            for (std::size_t i = 0; i < g.num_nodes(); ++i) {
                c.mobility[i] = kind[i] == NodeKind::interior ? NodeMobility::free
                                : kind[i] == NodeKind::corner ? NodeMobility::fixed
                                                              : NodeMobility::constrained;
                c.curve[i] = kind[i] == NodeKind::curve ? entity[i] : -1;
            }
        };
        set_mobility();
        // A split node lives on the entity its edge shares: interior if either end is interior,
        // the surface of a surface end, the curve of two nodes of one curve (or a corner and a
        // curve node); an edge joining two corners or two different curves is not split.
        c.split = [&d, &kind, &entity, h](std::size_t a, std::size_t b, std::size_t id, Vec3& x,
                                          NodeMobility& m) {
            const NodeKind ka = kind[a], kb = kind[b];
            NodeKind k = NodeKind::interior;
            std::int32_t e = -1;
            if (ka == NodeKind::interior || kb == NodeKind::interior) {
                k = NodeKind::interior;
            } else if (ka == NodeKind::surface || kb == NodeKind::surface) {
                k = NodeKind::surface;
                e = ka == NodeKind::surface ? entity[a] : entity[b];
            } else if (ka == NodeKind::curve && kb == NodeKind::curve) {
                if (entity[a] != entity[b])
                    return false;
                k = NodeKind::curve;
                e = entity[a];
            } else if (ka == NodeKind::curve || kb == NodeKind::curve) {
                k = NodeKind::curve;
                e = ka == NodeKind::curve ? entity[a] : entity[b];
            } else {
                return false; // two corners
            }
            if (k == NodeKind::surface) {
                x = d.project_to_surface(x, e);
                if (std::abs(d.bodies()[static_cast<std::size_t>(e)].shape->sdf(x)) >= 1e-6 * h)
                    return false;
            } else if (k == NodeKind::curve && !d.project_to_curve(x, e)) {
                return false;
            }
            // Nodes are appended in order; a rejected split leaves its entry, which the next
            // split (same id) overwrites and the final resize drops.
            if (id > kind.size())
                return false;
            if (id == kind.size()) {
                kind.push_back(k);
                entity.push_back(e);
            } else {
                kind[id] = k;
                entity[id] = e;
            }
            m = k == NodeKind::interior ? NodeMobility::free : NodeMobility::constrained;
            return true;
        };
        c.project = [&d, &kind, &entity, h](std::size_t i, Vec3& x) {
            if (kind[i] == NodeKind::surface) {
                x = d.project_to_surface(x, entity[i]);
                return std::abs(d.bodies()[static_cast<std::size_t>(entity[i])].shape->sdf(x)) <
                       1e-6 * h;
            }
            return d.project_to_curve(x, entity[i]);
        };
        // A surface node may merge into a neighbour on its surface (same surface, or a curve or
        // corner node, which lie on the surfaces they bound), a curve node into one on its curve.
        c.collapse = [&kind, &entity](std::size_t b, std::size_t a) {
            if (kind[b] == NodeKind::curve)
                return kind[a] == NodeKind::corner ||
                       (kind[a] == NodeKind::curve && entity[a] == entity[b]);
            return kind[b] == NodeKind::surface &&
                   (kind[a] == NodeKind::curve || kind[a] == NodeKind::corner ||
                    (kind[a] == NodeKind::surface && entity[a] == entity[b]));
        };
        // With several bodies, an interior node stays inside the body of its tets' region
        // (a little way in): smoothing moved some just across a curved interface (the demo
        // reactor's drum nodes into the absorbers), leaving tets that span two bodies.
        if (d.bodies().size() > 1)
            c.admissible = [&d, h](std::size_t, std::int32_t region, const Vec3& y) {
                const auto& b = d.bodies()[static_cast<std::size_t>(d.body_at(y))];
                return b.region == region && b.shape->sdf(y) < -1e-3 * h;
            };
        // A boundary face is on the surface as check_mesh judges it (its centroid within
        // max(0.1 h, kChordDepth * its longest edge) of the surface) and faces outward (its
        // normal within 90 degrees of the distance's gradient at the centroid, or at a point out
        // along the normal): on random CSG scenes the optimiser's moves had pulled faces across
        // feature edges and folded them over (mesher README). Near a sharp edge both gradients
        // can still be the other surface's, so a face may face "in" from the start; the two
        // defects are kept apart so that such a face is still held on the surface.
        c.face_defects = [&d, h](const Vec3& a, const Vec3& b, const Vec3& p) {
            const FaceFit fit = face_fit(d, a, b, p, 0.1 * h);
            unsigned bits = fit.on ? 0u : NodeConstraints::kOffSurface;
            if (faces_in(d, a, b, p, fit))
                bits |= NodeConstraints::kFacingIn;
            return bits;
        };
        OptimiseOptions oo = opt.optimise;
        // Collapses lengthen edges (up to twice): in a graded mesh they would coarsen the fine
        // parts towards the coarse ones, so they are for uniform sizes only.
        oo.collapse = oo.collapse && !sf.varies();
        // Measured on the reactor scene (two bodies): midpoint collapses (then tried with the
        // in-place one per edge) left Q min 0.415 against 0.534 without; on single bodies they
        // help (cylinder 500k 0.694 -> 0.730).
        oo.collapse_midpoint = oo.collapse_midpoint && d.bodies().size() == 1;
        // One optimisation of a copy of the grid; the node kinds and entities follow it.
        struct Run {
            TetGrid grid;
            std::vector<NodeKind> kind;
            std::vector<std::int32_t> entity;
            OptimiseStats stats;
        };
        const std::vector<NodeKind> kind0 = kind;
        const std::vector<std::int32_t> entity0 = entity;
        const auto run = [&](const OptimiseOptions& o) {
            kind = kind0;
            entity = entity0;
            Run r{g, {}, {}, {}};
            r.stats = optimise(r.grid, c, o);
            kind.resize(std::max(kind.size(), r.grid.num_nodes()));
            entity.resize(kind.size());
            if (!r.stats.node_origin.empty()) {
                for (std::int32_t v : r.stats.node_origin) {
                    r.kind.push_back(kind[static_cast<std::size_t>(v)]);
                    r.entity.push_back(entity[static_cast<std::size_t>(v)]);
                }
            } else {
                r.kind = kind;
                r.entity = entity;
            }
            r.kind.resize(r.grid.num_nodes());
            r.entity.resize(r.grid.num_nodes());
            return r;
        };
        // The mean polish runs once, on the mesh kept.
        const int polish = oo.mean_polish_iterations;
        oo.mean_polish_iterations = 0;
        Run best = run(oo);
        if (oo.collapse && oo.collapse_midpoint) {
            // Midpoint collapses help some meshes and cost others (cylinder 500k 0.694 -> 0.730,
            // but 5k 0.743 -> 0.722: a few more rim collapses); both are run and the
            // lexicographically better mesh is kept, which only ever improves on either.
            OptimiseOptions in_place = oo;
            in_place.collapse_midpoint = false;
            Run other = run(in_place);
            std::vector<double> qa = tet_qualities(other.grid), qb = tet_qualities(best.grid);
            const bool in_place_better = lex_better(qa, qb); // sorts both
            log::debug("optimise: Q min {:.4f} with midpoint collapses, {:.4f} in place only",
                       qb.front(), qa.front());
            if (in_place_better)
                best = std::move(other);
        }
        g = std::move(best.grid);
        kind = std::move(best.kind);
        entity = std::move(best.entity);
        st.optimise = std::move(best.stats);
        if (polish > 0) {
            set_mobility(); // the kept mesh's nodes
            const double q0 = st.optimise.q_mean_after;
            st.optimise.mean_polish_steps =
                mean_polish(g, c, polish, opt.optimise.mean_polish_floor);
            const std::vector<double> q = tet_qualities(g);
            st.optimise.q_min_after = *std::min_element(q.begin(), q.end());
            st.optimise.q_mean_after =
                std::accumulate(q.begin(), q.end(), 0.0) / static_cast<double>(q.size());
            log::debug("mesh: mean polish, {} steps: Q mean {:.6f} -> {:.6f}, min {:.4f}",
                       st.optimise.mean_polish_steps, q0, st.optimise.q_mean_after,
                       st.optimise.q_min_after);
        }
        st.t_optimise = seconds_since(t0);
    }
    check_mesh(d, g, res.kind, 0.1 * h, st);
    st.t_total = seconds_since(t_start);
    log::info("mesh: {} nodes, {} tets; {} boundary faces ({} off the surface), {} interface "
              "crossings; {:.2f} s",
              g.num_nodes(), g.num_tets(), st.boundary_faces, st.boundary_faces_off_surface,
              st.interface_crossings, st.t_total);
    return res;
}

} // namespace r3d::mesher

namespace r3d::mesher {

namespace {

using detail::HashGrid;
using detail::SplitMix;

/// The BCC points of improve's candidates (c) and (d) that `keep` accepts, flattened slab by
/// slab: over the whole bounding box of `d`, or, when `parts` is given (the input's tetrahedra's
/// bounding boxes, for an input that fills a vanishing part of its box), only near them.
/// nullopt when the parts would need more than 256 lattice cells per input node.
/// `l` other than BCC: that lattice at BCC's tet count over the whole box (not with `parts`).
template <class Keep>
std::optional<std::vector<Vec3>>
improve_lattice(const Domain& d, const std::vector<geometry::Aabb>* parts, std::size_t input_nodes,
                double a, Lattice l, const Keep& keep) {
    if (parts)
        return detail::bcc_near(d.bounds(), a, *parts, 256.0 * static_cast<double>(input_nodes),
                                keep);
    std::vector<Vec3> out;
    for (const auto& sl : detail::lattice_points(d.bounds(), a, l, keep))
        out.insert(out.end(), sl.begin(), sl.end());
    return out;
}

/// The input's boundary re-sampled as our mesher samples a CSG object's (improve's candidate
/// (d)): feature polylines (boundary edges whose two faces meet at more than 25 degrees) chained
/// between corners (vertices on 1 or 3+ feature edges) get nodes at equal arc length, the rest of
/// the surface a greedy Poisson-disk sample of points on its triangles, the interior a BCC
/// lattice; the lattice edge is chosen so that the node count matches `target_nodes`.
/// Feature nodes are frozen corners (the optimiser's boundary_constraints later lets rim nodes
/// slide along their polyline), surface nodes entity 0 (the one body), interior nodes free.
/// `parts` as for improve_lattice; an empty set when the lattice would cost too much.
NodeSet resample_boundary(const TetGrid& in, const std::vector<std::int32_t>& bf, const Domain& d,
                          std::size_t target_nodes, const PlacementOptions& po,
                          const std::vector<geometry::Aabb>* parts, double& a_out) {
    const auto fnb = feature_edge_neighbours(in, bf);
    // Chains of feature edges: from every corner along each of its unvisited edges to the next
    // corner, then the closed loops left.
    std::vector<std::int32_t> corners;
    for (std::size_t v = 0; v < in.num_nodes(); ++v)
        if (!fnb[v].empty() && fnb[v].size() != 2)
            corners.push_back(static_cast<std::int32_t>(v));
    std::set<std::pair<std::int32_t, std::int32_t>> used;
    const auto take = [&used](std::int32_t u, std::int32_t w) {
        return used.insert({std::min(u, w), std::max(u, w)}).second;
    };
    struct Chain {
        std::vector<Vec3> pts;
        bool closed = false;
    };
    std::vector<Chain> chains;
    const auto walk = [&](std::int32_t start, std::int32_t next) {
        Chain c;
        c.pts.push_back(in.node(static_cast<std::size_t>(start)));
        std::int32_t prev = start, cur = next;
        while (true) {
            c.pts.push_back(in.node(static_cast<std::size_t>(cur)));
            const auto& nb = fnb[static_cast<std::size_t>(cur)];
            if (cur == start) {
                c.closed = true;
                c.pts.pop_back();
                break;
            }
            if (nb.size() != 2)
                break;
            const std::int32_t nx = nb[0] == prev ? nb[1] : nb[0];
            if (!take(cur, nx))
                break;
            prev = cur;
            cur = nx;
        }
        chains.push_back(std::move(c));
    };
    for (std::int32_t c : corners)
        for (std::int32_t w : fnb[static_cast<std::size_t>(c)])
            if (take(c, w))
                walk(c, w);
    for (std::size_t v = 0; v < in.num_nodes(); ++v)
        for (std::int32_t w : fnb[v])
            if (take(static_cast<std::int32_t>(v), w))
                walk(static_cast<std::int32_t>(v), w);
    // Candidate surface points: a barycentric grid on every boundary triangle (fine enough for
    // the smallest spacing tried), in a fixed pseudo-random order.
    const double vol = grid_volume(in);
    double a = std::cbrt(2.0 * vol / static_cast<double>(target_nodes));
    NodeSet best;
    double best_ratio = 1e300;
    for (int pass = 0; pass < 4; ++pass) {
        NodeSet nodes;
        const double hs = po.surface_spacing * a;
        HashGrid taken(hs);
        for (std::int32_t c : corners) {
            const Vec3 p = in.node(static_cast<std::size_t>(c));
            nodes.add(p, NodeKind::corner, -1, true);
            taken.add(p);
        }
        for (const Chain& c : chains) {
            const std::size_t n = c.pts.size();
            const std::size_t segs = c.closed ? n : n - 1;
            double len = 0;
            for (std::size_t i = 0; i < segs; ++i)
                len += norm(c.pts[(i + 1) % n] - c.pts[i]);
            const auto nseg = std::max<long>(c.closed ? 3 : 1, std::lround(len / hs));
            // Walk the polyline once, emitting a node every len / nseg.
            const double step = len / static_cast<double>(nseg);
            double acc = 0, next_s = c.closed ? 0.0 : step;
            long placed = 0;
            const long want = c.closed ? nseg : nseg - 1;
            for (std::size_t i = 0; i < segs && placed < want; ++i) {
                const Vec3 p0 = c.pts[i], p1 = c.pts[(i + 1) % n];
                const double l = norm(p1 - p0);
                while (placed < want && next_s <= acc + l + 1e-12 * len) {
                    const Vec3 p = p0 + (p1 - p0) * (l > 0 ? (next_s - acc) / l : 0.0);
                    if (!taken.any_within(p, 0.5 * hs)) {
                        nodes.add(p, NodeKind::corner, -1, true);
                        taken.add(p);
                    }
                    ++placed;
                    next_s += step;
                }
                acc += l;
            }
        }
        // Uniformly random candidate points, ~16 per hs^2 of area: a regular grid of candidates
        // on each triangle made the greedy sample's density jump by 20 % with the spacing
        // (its exclusion radius passing multiples of the grid step).
        SplitMix rng{po.seed};
        const auto uniform = [&rng] { return static_cast<double>(rng.next() >> 11) * 0x1.0p-53; };
        std::vector<Vec3> cand;
        const double density = 16.0 / (hs * hs);
        double carry = 0;
        for (std::size_t f = 0; f < bf.size(); f += 3) {
            const Vec3 pa = in.node(static_cast<std::size_t>(bf[f])),
                       pb = in.node(static_cast<std::size_t>(bf[f + 1])),
                       pc = in.node(static_cast<std::size_t>(bf[f + 2]));
            carry += 0.5 * norm(cross(pb - pa, pc - pa)) * density;
            for (; carry >= 1.0; carry -= 1.0) {
                const double r1 = std::sqrt(uniform()), r2 = uniform();
                cand.push_back(pa * (1.0 - r1) + pb * (r1 * (1.0 - r2)) + pc * (r1 * r2));
            }
        }
        for (std::size_t i = cand.size(); i > 1; --i)
            std::swap(cand[i - 1], cand[rng.next() % i]);
        for (const Vec3& p : cand) {
            if (taken.any_within(p, 0.85 * hs))
                continue;
            nodes.add(p, NodeKind::surface, 0);
            taken.add(p);
        }
        const std::size_t n_boundary = nodes.size();
        const auto lattice =
            improve_lattice(d, parts, in.num_nodes(), a, po.lattice, [&](const Vec3& x) {
                int b = 0;
                return d.sdf(x) < 0 && d.boundary_distance(x, b) > po.surface_gap * a;
            });
        if (!lattice)
            break; // the best pass so far (or none)
        for (const Vec3& p : *lattice)
            nodes.add(p, NodeKind::interior, -1);
        const double ratio = static_cast<double>(nodes.size()) / static_cast<double>(target_nodes);
        log::debug("improve: resampled at a = {:.5g}: {} chains, {} boundary, {} interior nodes "
                   "({:.3f} of the input's)",
                   a, chains.size(), n_boundary, nodes.size() - n_boundary, ratio);
        if (std::abs(ratio - 1.0) < std::abs(best_ratio - 1.0)) {
            best_ratio = ratio;
            best = std::move(nodes);
            a_out = a;
        }
        if (std::abs(best_ratio - 1.0) < 0.01)
            break;
        a *= ratio > 0 ? std::cbrt(ratio) : 0.5;
    }
    return best;
}

/// `mesh improve --lift`: the output's boundary nodes on smooth parts moved from the input's flat
/// facets onto a smooth surface through the input's boundary nodes, so that the new boundary
/// faces are chords of that surface rather than chords of the facets. Each facet becomes the
/// cubic triangle of its corners and their normals (the "PN triangle" of Vlachos, Peters, Boyd
/// & Mitchell, I3D 2001): an edge's two inner control points are its 1/3 and 2/3 points moved
/// onto the tangent plane of the nearer corner, the centre point is the mean of those six moved
/// away from the corners' mean by half their difference. It passes through the corners and is
/// tangent to their normals there. A corner's normal is the angle-weighted mean of the facets at
/// it on the same smooth side (joined through edges where facets meet at under 25 degrees; a
/// rim's lateral and cap facets keep their own), so two facets across a smooth edge share its
/// curve. Nodes on features of the output (their boundary faces more than 25 degrees from their
/// mean normal) stay. A lift is taken, or halved up to twice, only if no tet of the node's ball
/// inverts and the ball's worst Q falls by no more than 0.01 and not below the mesh's worst
/// before the lift (each move by itself: neighbours' moves may add up, never below that worst).
/// Returns the number of nodes moved.
std::size_t lift_to_smooth_surface(const TetGrid& in, const std::vector<std::int32_t>& bf,
                                   TetGrid& g) {
    constexpr double kCos25 = 0.9063;
    const std::size_t nf = bf.size() / 3;
    if (nf == 0)
        return 0;
    const auto corner = [&](std::size_t f, int k) {
        return in.node(static_cast<std::size_t>(bf[3 * f + static_cast<std::size_t>(k)]));
    };
    // Facet normals, and the facets at each input node.
    std::vector<Vec3> fn(nf);
    std::unordered_map<std::int32_t, std::vector<std::size_t>> at;
    for (std::size_t f = 0; f < nf; ++f) {
        fn[f] =
            geometry::normalized(cross(corner(f, 1) - corner(f, 0), corner(f, 2) - corner(f, 0)));
        for (int k = 0; k < 3; ++k)
            at[bf[3 * f + static_cast<std::size_t>(k)]].push_back(f);
    }
    const auto angle_at = [&](std::size_t f, std::int32_t v) {
        int k = 0;
        while (bf[3 * f + static_cast<std::size_t>(k)] != v)
            ++k;
        const Vec3 p = corner(f, k);
        const Vec3 e1 = geometry::normalized(corner(f, (k + 1) % 3) - p);
        const Vec3 e2 = geometry::normalized(corner(f, (k + 2) % 3) - p);
        return std::acos(std::clamp(dot(e1, e2), -1.0, 1.0));
    };
    // One normal per node and smooth side: the facets at a node are grouped through the edges
    // at it whose two facets meet at under 25 degrees; a group's facets share its angle-weighted
    // normal, so two facets across a smooth edge share the edge's curve.
    std::vector<Vec3> cn(3 * nf);
    for (const auto& [v, fs] : at) {
        std::vector<std::size_t> group(fs.size());
        for (std::size_t i = 0; i < fs.size(); ++i)
            group[i] = i;
        const auto root = [&group](std::size_t i) {
            while (group[i] != i)
                i = group[i] = group[group[i]];
            return i;
        };
        const auto shares_edge = [&](std::size_t f, std::size_t o) {
            int common = 0;
            for (std::size_t a = 0; a < 3; ++a)
                for (std::size_t b = 0; b < 3; ++b)
                    common += bf[3 * f + a] == bf[3 * o + b];
            return common == 2; // v and one more node
        };
        for (std::size_t i = 0; i < fs.size(); ++i)
            for (std::size_t j = i + 1; j < fs.size(); ++j)
                if (dot(fn[fs[i]], fn[fs[j]]) >= kCos25 && shares_edge(fs[i], fs[j]))
                    group[root(i)] = root(j);
        std::vector<Vec3> sum(fs.size());
        for (std::size_t i = 0; i < fs.size(); ++i)
            sum[root(i)] += angle_at(fs[i], v) * fn[fs[i]];
        for (std::size_t i = 0; i < fs.size(); ++i)
            for (std::size_t k = 0; k < 3; ++k)
                if (bf[3 * fs[i] + k] == v)
                    cn[3 * fs[i] + k] = geometry::normalized(sum[root(i)]);
    }
    // The facets by grid cell (cells as long as the longest facet edge; each facet in the 27
    // cells round its centroid's, which hold every point within a third of an edge of it).
    double cell = 0;
    for (std::size_t f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k)
            cell = std::max(cell, norm(corner(f, k) - corner(f, (k + 1) % 3)));
    const auto key = [cell](const Vec3& x, int dx = 0, int dy = 0, int dz = 0) {
        const auto c = [cell](double u, int d) {
            const double i = std::clamp(std::floor(u / cell), -1e15, 1e15) + d;
            return static_cast<std::uint64_t>(static_cast<std::int64_t>(i));
        };
        return (c(x.x, dx) * 73856093u) ^ (c(x.y, dy) * 19349663u) ^ (c(x.z, dz) * 83492791u);
    };
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> grid;
    for (std::size_t f = 0; f < nf; ++f) {
        Vec3 c = (corner(f, 0) + corner(f, 1) + corner(f, 2)) * (1.0 / 3.0);
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz)
                    grid[key(c, dx, dy, dz)].push_back(f);
    }
    // The cubic triangle of facet f at barycentric weights l (of its corners 0, 1, 2).
    const auto pn_point = [&](std::size_t f, const std::array<double, 3>& l) {
        std::array<Vec3, 3> p{corner(f, 0), corner(f, 1), corner(f, 2)};
        std::array<Vec3, 3> n{cn[3 * f], cn[3 * f + 1], cn[3 * f + 2]};
        // inner[i][j]: the control point of edge ij next to corner i.
        const auto inner = [&](int i, int j) {
            const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
            return (2.0 * p[ui] + p[uj] - dot(p[uj] - p[ui], n[ui]) * n[ui]) * (1.0 / 3.0);
        };
        const Vec3 b210 = inner(0, 1), b120 = inner(1, 0), b021 = inner(1, 2), b012 = inner(2, 1),
                   b102 = inner(2, 0), b201 = inner(0, 2);
        const Vec3 e = (b210 + b120 + b021 + b012 + b102 + b201) * (1.0 / 6.0);
        const Vec3 vm = (p[0] + p[1] + p[2]) * (1.0 / 3.0);
        const Vec3 b111 = e + (e - vm) * 0.5;
        const double u = l[0], v = l[1], w = l[2];
        return p[0] * (u * u * u) + p[1] * (v * v * v) + p[2] * (w * w * w) +
               b210 * (3 * u * u * v) + b120 * (3 * u * v * v) + b021 * (3 * v * v * w) +
               b012 * (3 * v * w * w) + b102 * (3 * u * w * w) + b201 * (3 * u * u * w) +
               b111 * (6 * u * v * w);
    };
    // The output's boundary nodes, their faces' normals, and their balls.
    const std::vector<std::int32_t> obf = boundary_faces(g);
    std::unordered_map<std::int32_t, std::vector<Vec3>> normals;
    for (std::size_t f = 0; f < obf.size(); f += 3) {
        const Vec3 a = g.node(static_cast<std::size_t>(obf[f])),
                   b = g.node(static_cast<std::size_t>(obf[f + 1])),
                   c = g.node(static_cast<std::size_t>(obf[f + 2]));
        const Vec3 nrm = geometry::normalized(cross(b - a, c - a));
        for (std::size_t k = 0; k < 3; ++k)
            normals[obf[f + k]].push_back(nrm);
    }
    std::unordered_map<std::int32_t, std::vector<std::size_t>> ball;
    for (std::size_t t = 0; t < g.num_tets(); ++t)
        for (std::size_t k = 0; k < 4; ++k)
            if (normals.count(g.tets[4 * t + k]))
                ball[g.tets[4 * t + k]].push_back(t);
    const auto worst = [&g](const std::vector<std::size_t>& tets, bool& inverted) {
        double q = 1;
        for (std::size_t t : tets) {
            const Vec3 a = g.corner(t, 0), b = g.corner(t, 1), c = g.corner(t, 2),
                       d = g.corner(t, 3);
            inverted = inverted || !(signed_volume(a, b, c, d) > 0);
            q = std::min(q, radius_ratio(a, b, c, d));
        }
        return q;
    };
    std::vector<std::int32_t> order;
    for (const auto& [v, ns] : normals)
        order.push_back(v);
    std::sort(order.begin(), order.end()); // deterministic
    const std::vector<double> q_all = tet_qualities(g);
    const double q_floor = q_all.empty() ? 0.0 : *std::min_element(q_all.begin(), q_all.end());
    std::size_t moved = 0;
    for (std::int32_t v : order) {
        const auto& ns = normals[v];
        Vec3 mean{};
        for (const Vec3& n : ns)
            mean += n;
        mean = geometry::normalized(mean);
        if (std::any_of(ns.begin(), ns.end(), [&](const Vec3& n) { return dot(n, mean) < kCos25; }))
            continue; // on a feature
        const Vec3 x = g.node(static_cast<std::size_t>(v));
        // The facet under the node: the nearest one (ties to the one whose normal agrees
        // best with the node's); none within 1e-6 of an edge, or one facing another way: stay.
        double best = 1e300, best_dot = -2;
        std::size_t bf_best = nf;
        Vec3 foot{};
        const auto it = grid.find(key(x));
        if (it == grid.end())
            continue;
        for (std::size_t f : it->second) {
            int region = 0;
            const Vec3 c =
                geometry::closest_on_triangle(x, corner(f, 0), corner(f, 1), corner(f, 2), region);
            const double dist = norm(c - x);
            const double agree = dot(fn[f], mean);
            if (dist < best - 1e-9 * cell || (dist <= best + 1e-9 * cell && agree > best_dot)) {
                best = std::min(best, dist);
                best_dot = agree;
                bf_best = f;
                foot = c;
            }
        }
        if (bf_best == nf || best > 1e-6 * cell || best_dot < kCos25)
            continue;
        // Barycentric weights of the foot point.
        const Vec3 a = corner(bf_best, 0), e0 = corner(bf_best, 1) - a, e1 = corner(bf_best, 2) - a,
                   ep = foot - a;
        const double d00 = dot(e0, e0), d01 = dot(e0, e1), d11 = dot(e1, e1), d20 = dot(ep, e0),
                     d21 = dot(ep, e1), den = d00 * d11 - d01 * d01;
        if (!(den > 0))
            continue;
        const double l1 = std::clamp((d11 * d20 - d01 * d21) / den, 0.0, 1.0);
        const double l2 = std::clamp((d00 * d21 - d01 * d20) / den, 0.0, 1.0 - l1);
        const Vec3 target = pn_point(bf_best, {1.0 - l1 - l2, l1, l2});
        auto& tets = ball[v];
        bool inv0 = false;
        const double q0 = worst(tets, inv0);
        for (double frac : {1.0, 0.5, 0.25}) {
            g.set_node(static_cast<std::size_t>(v), x + (target - x) * frac);
            bool inv = false;
            const double q = worst(tets, inv);
            if (!inv && q >= std::min(q0, std::max(q0 - 0.01, q_floor))) {
                moved += norm(target - x) > 1e-12 * cell; // input nodes stay where they are
                break;
            }
            g.set_node(static_cast<std::size_t>(v), x);
        }
    }
    return moved;
}

/// The lift, logged with the volume before and after (as fractions of the input's); the grid's
/// Q after it goes to `stats` (q_min_after, q_mean_after: what the candidates are logged with).
void lift_and_report(const TetGrid& in, const std::vector<std::int32_t>& bf, TetGrid& g,
                     double vol_in, const std::string& name, OptimiseStats& stats) {
    if (g.num_tets() == 0)
        return;
    const double before = grid_volume(g) / vol_in - 1.0;
    const std::size_t moved = lift_to_smooth_surface(in, bf, g);
    const std::vector<double> q = tet_qualities(g);
    stats.q_min_after = *std::min_element(q.begin(), q.end());
    stats.q_mean_after = std::accumulate(q.begin(), q.end(), 0.0) / static_cast<double>(q.size());
    log::info("improve: candidate '{}': lifted {} boundary nodes onto the smooth surface through "
              "the input's; volume {:+.2f} % -> {:+.2f} % of the input's, Q min {:.4f}",
              name, moved, 100 * before, 100 * (grid_volume(g) / vol_in - 1.0), stats.q_min_after);
}

} // namespace

MeshResult improve_mesh(const TetGrid& in, const ImproveOptions& opt_in) {
    // Midpoint collapses thin gmsh's 50k cylinder by 5 % and leave its candidates worse (kept:
    // the input optimised, 0.831 / 0.682, against 0.878 / 0.683 without): in place only.
    ImproveOptions opt = opt_in;
    opt.optimise.collapse_midpoint = false;
    const auto t_start = std::chrono::steady_clock::now();
    MeshResult res;
    MeshStats& st = res.stats;
    const std::vector<std::int32_t> bf = boundary_faces(in);
    std::vector<std::uint8_t> on_boundary(in.num_nodes(), 0);
    for (std::int32_t v : bf)
        on_boundary[static_cast<std::size_t>(v)] = 1;
    bool one_region = true;
    for (std::int32_t r : in.region)
        one_region = one_region && r == in.region.front();
    TetGrid g = in;
    if (opt.redistribute && one_region) {
        // The input's boundary as a closed surface: the solid the nodes are relaxed in.
        geometry::TriangleSoup soup;
        std::vector<std::int32_t> map(in.num_nodes(), -1);
        for (std::int32_t v : bf) {
            auto& m = map[static_cast<std::size_t>(v)];
            if (m < 0) {
                m = static_cast<std::int32_t>(soup.vertices.size());
                soup.vertices.push_back(in.node(static_cast<std::size_t>(v)));
            }
            soup.triangles.push_back(m);
        }
        const Domain d({{"input", in.region.empty() ? 1 : in.region.front(),
                         geometry::make_stl_solid(std::move(soup), "input boundary")}},
                       {});
        // Equilibrium distance per node: the mean length of its edges (graded inputs stay
        // graded; the count of each tet's edge per node does not matter for the mean).
        double edge_sum = 0;
        std::vector<double> r0(in.num_nodes(), 0.0), cnt(in.num_nodes(), 0.0);
        for (std::size_t t = 0; t < in.num_tets(); ++t)
            for (int a = 0; a < 4; ++a)
                for (int b = a + 1; b < 4; ++b) {
                    const double l = norm(in.corner(t, a) - in.corner(t, b));
                    edge_sum += l;
                    for (int k : {a, b}) {
                        const auto v =
                            static_cast<std::size_t>(in.tets[4 * t + static_cast<std::size_t>(k)]);
                        r0[v] += l;
                        cnt[v] += 1;
                    }
                }
        const double mean_edge = edge_sum / (6.0 * static_cast<double>(in.num_tets()));
        for (std::size_t v = 0; v < in.num_nodes(); ++v)
            r0[v] = cnt[v] > 0 ? r0[v] / cnt[v] : mean_edge;
        const std::int32_t region = in.region.empty() ? 1 : in.region.front();
        // Boundary nodes on smooth curved parts slide on the input's boundary (Newton
        // projection onto the triangle soup), so the first layer is not held by them.
        const geometry::Shape& soup_shape = *d.bodies().front().shape;
        const double tol = 1e-6 * mean_edge;
        const std::function<bool(Vec3&)> on_surface = [&soup_shape, tol](Vec3& x) {
            x = soup_shape.project(x, 4);
            return std::abs(soup_shape.sdf(x)) < tol;
        };
        // One candidate: relax the nodes, Delaunay, keep the inside cells, peel, optimise.
        struct Candidate {
            TetGrid grid;
            std::vector<NodeKind> kind;
            OptimiseStats opt;
            std::string name;
            double seconds = 0;
        };
        auto build = [&](NodeSet nodes, std::vector<double> r0n, const std::string& name,
                         double h_nodes = 0.0) {
            Candidate c;
            c.name = name;
            const auto t_cand = std::chrono::steady_clock::now();
            RelaxOptions ro = opt.relax;
            Sizing sz;
            sz.h = h_nodes > 0 ? h_nodes : mean_edge / ro.r0_ratio;
            auto t0 = std::chrono::steady_clock::now();
            const RelaxStats rs = relax_nodes(d, nodes, sz, ro, &r0n);
            st.relax_steps += rs.steps;
            st.t_relax += seconds_since(t0);
            t0 = std::chrono::steady_clock::now();
            Cells cells = inside_cells(d, nodes, st);
            st.t_delaunay += seconds_since(t0);
            peel_slivers(d, nodes, cells.tets, 0.25, sz.h);
            std::vector<std::int32_t> keep(nodes.size(), -1);
            for (std::int32_t v : cells.tets)
                keep[static_cast<std::size_t>(v)] = 0;
            std::int32_t next = 0;
            for (std::size_t i = 0; i < nodes.size(); ++i)
                if (keep[i] == 0) {
                    keep[i] = next++;
                    c.grid.add_node(nodes.x[i]);
                    c.kind.push_back(nodes.kind[i]);
                }
            for (std::int32_t v : cells.tets)
                c.grid.tets.push_back(keep[static_cast<std::size_t>(v)]);
            c.grid.region.assign(c.grid.num_tets(), region);
            if (c.grid.num_tets() > 0) {
                t0 = std::chrono::steady_clock::now();
                c.opt = optimise(c.grid, boundary_constraints(c.grid, on_surface), opt.optimise);
                remap_kinds(c.kind, c.opt.node_origin, c.grid.num_nodes());
                st.t_optimise += seconds_since(t0);
            }
            c.seconds = seconds_since(t_cand);
            return c;
        };
        std::vector<Candidate> cands;
        // (a) The input's own nodes and connectivity, optimised.
        {
            Candidate c;
            c.name = "input";
            c.grid = g;
            const auto t0 = std::chrono::steady_clock::now();
            c.opt = optimise(c.grid, boundary_constraints(c.grid, on_surface), opt.optimise);
            st.t_optimise += seconds_since(t0);
            c.seconds = seconds_since(t0);
            cands.push_back(std::move(c));
        }
        // (b) The input's interior nodes redistributed (r0 per node = its mean edge length).
        std::size_t n_interior = 0;
        {
            NodeSet nodes;
            for (std::size_t i = 0; i < in.num_nodes(); ++i) {
                nodes.add(in.node(i), on_boundary[i] ? NodeKind::surface : NodeKind::interior,
                          on_boundary[i] ? 0 : -1, on_boundary[i] != 0);
                n_interior += on_boundary[i] ? 0 : 1;
            }
            cands.push_back(build(std::move(nodes), r0, "redistributed"));
        }
        // Candidates (c) and (d) fill the input's bounding box with a lattice and keep what is
        // inside. For an input that fills under 1/1000 of its box (two parts 3e6 m apart, or a
        // long rod lying diagonally, found by fuzzing) the box's lattice would cost its volume,
        // so only the lattice cells near the input's tetrahedra are visited (bcc_near; the
        // same points for an input that fills its box).
        const double vol_in = grid_volume(in);
        const geometry::Vec3 box = d.bounds().size();
        const double box_ratio = box.x * box.y * box.z / vol_in;
        std::vector<geometry::Aabb> parts;
        if (box_ratio > 1000) {
            parts.resize(in.num_tets());
            for (std::size_t t = 0; t < in.num_tets(); ++t)
                for (int k = 0; k < 4; ++k)
                    parts[t].add(in.node(static_cast<std::size_t>(in.tets[4 * t + k])));
            log::info("improve: the input fills {:.3g} of its bounding box ({:.6g} x {:.6g} x "
                      "{:.6g} m): the lattices of candidates 'lattice' and 'resampled' only near "
                      "its tetrahedra",
                      1 / box_ratio, box.x, box.y, box.z);
        }
        const std::vector<geometry::Aabb>* near = parts.empty() ? nullptr : &parts;
        if (near && opt.interior_lattice != Lattice::bcc)
            log::info("improve: the lattices near the input's tetrahedra are BCC (the requested "
                      "close-packed lattice is built over whole boxes only)");
        const auto skipped = [](const char* name) {
            log::info("improve: candidate '{}' skipped: its lattice would need more than 256 "
                      "cells per input node",
                      name);
        };
        // (c) The input's boundary nodes and a BCC lattice inside with as many nodes as the
        // input has interior nodes (the mesher's own interior), relaxed near the boundary.
        if (opt.lattice && n_interior > 0) {
            double a = std::cbrt(2.0 * vol_in / static_cast<double>(n_interior));
            std::optional<std::vector<Vec3>> lattice;
            double a_prev = a;
            for (int pass = 0; pass < 3; ++pass) {
                auto pts = improve_lattice(
                    d, near, in.num_nodes(), a, opt.interior_lattice, [&](const Vec3& x) {
                        int b = 0;
                        return d.sdf(x) < 0 && d.boundary_distance(x, b) > 0.6 * a;
                    });
                if (!pts) { // over the budget: the previous pass's lattice, if any
                    a = a_prev;
                    break;
                }
                lattice = std::move(pts);
                // Match the input's interior node count (within the 10 % the issue allows).
                const double ratio =
                    static_cast<double>(lattice->size()) / static_cast<double>(n_interior);
                if (std::abs(ratio - 1.0) < 0.02)
                    break;
                // No site at all (a rod two tets across: none 0.6 a from its surface): a finer
                // lattice, not a = 0.
                a_prev = a;
                a *= ratio > 0 ? std::cbrt(ratio) : 0.5;
            }
            if (lattice) {
                NodeSet nodes;
                std::vector<double> r0l;
                for (std::size_t i = 0; i < in.num_nodes(); ++i)
                    if (on_boundary[i]) {
                        nodes.add(in.node(i), NodeKind::surface, 0, true);
                        r0l.push_back(r0[i]);
                    }
                for (const Vec3& x : *lattice) {
                    nodes.add(x, NodeKind::interior, -1);
                    r0l.push_back(opt.relax.r0_ratio * a);
                }
                cands.push_back(build(std::move(nodes), r0l, "lattice"));
            } else {
                skipped("lattice");
            }
        }
        // (d) The input's boundary re-sampled as the mesher samples a CSG object (feature
        // polylines, Poisson-disk surface, BCC interior) at the input's node count: the
        // mesher's own pipeline with the input's surface as its geometry.
        if (opt.resample) {
            const auto t0 = std::chrono::steady_clock::now();
            double a = 0;
            PlacementOptions po;
            po.lattice = opt.interior_lattice;
            NodeSet nodes = resample_boundary(in, bf, d, in.num_nodes(), po, near, a);
            const double t_sample = seconds_since(t0);
            if (nodes.size() > 0) {
                std::vector<double> r0d(nodes.size(), opt.relax.r0_ratio * a);
                cands.push_back(build(std::move(nodes), r0d, "resampled", a));
                cands.back().seconds += t_sample;
            } else {
                skipped("resampled");
            }
        }
        // A re-triangulated candidate is eligible only if every boundary face lies on the
        // input's surface and every boundary edge on two of them (check_mesh), its volume is within
        // opt.volume_tolerance of the input's and its node count within opt.node_tolerance; the
        // input optimised in place (its own boundary faces) always is. A coarse curved input can
        // lose more than the tolerance in place (boundary collapses cut chords): when no
        // re-triangulated candidate meets the tolerance, those changing the volume by no more than
        // the in-place one are eligible too.
        if (opt.lift)
            for (Candidate& c : cands)
                lift_and_report(in, bf, c.grid, vol_in, c.name, c.opt);
        std::vector<double> volume_change(cands.size(), 0.0), node_change(cands.size(), 0.0);
        std::vector<std::size_t> off_surface(cands.size(), 0), nonmanifold(cands.size(), 0);
        for (std::size_t k = 0; k < cands.size(); ++k) {
            const Candidate& c = cands[k];
            volume_change[k] = grid_volume(c.grid) / vol_in - 1.0;
            node_change[k] =
                static_cast<double>(c.grid.num_nodes()) / static_cast<double>(in.num_nodes()) - 1.0;
            MeshStats cs;
            if (!c.kind.empty())
                check_mesh(d, c.grid, c.kind, 0.1 * mean_edge, cs);
            off_surface[k] = cs.boundary_faces_off_surface;
            nonmanifold[k] = cs.boundary_edges_nonmanifold + cs.boundary_self_intersections;
        }
        const auto eligible_within = [&](double bound) {
            std::vector<std::uint8_t> e(cands.size(), 0);
            for (std::size_t k = 0; k < cands.size(); ++k)
                e[k] = cands[k].grid.num_tets() > 0 &&
                       (k == 0 || (!cands[k].kind.empty() && off_surface[k] == 0 &&
                                   nonmanifold[k] == 0 && std::abs(volume_change[k]) <= bound &&
                                   std::abs(node_change[k]) <= opt.node_tolerance));
            return e;
        };
        std::vector<std::uint8_t> eligible = eligible_within(opt.volume_tolerance);
        const bool widened = std::abs(volume_change[0]) > opt.volume_tolerance &&
                             std::count(eligible.begin() + 1, eligible.end(), 1) == 0;
        if (widened)
            eligible = eligible_within(std::abs(volume_change[0]));
        for (std::size_t k = 0; k < cands.size(); ++k) {
            const Candidate& c = cands[k];
            log::info("improve: candidate '{}': {} nodes ({:+.1f} %), {} tets, Q min {:.4f}, "
                      "mean {:.4f}, volume {:+.2f} % of the input's, {} boundary faces off its "
                      "surface{}; {:.1f} s{}",
                      c.name, c.grid.num_nodes(), 100 * node_change[k], c.grid.num_tets(),
                      c.opt.q_min_after, c.opt.q_mean_after, 100 * volume_change[k], off_surface[k],
                      nonmanifold[k] > 0
                          ? fmt::format(", {} non-manifold boundary edges or intersecting "
                                        "boundary face pairs",
                                        nonmanifold[k])
                          : std::string(),
                      c.seconds, eligible[k] ? "" : " (not eligible)");
        }
        std::size_t best = 0;
        for (std::size_t k = 1; k < cands.size(); ++k) {
            if (!eligible[k])
                continue;
            std::vector<double> qa = tet_qualities(cands[k].grid),
                                qb = tet_qualities(cands[best].grid);
            if (lex_better(qa, qb))
                best = k;
        }
        log::info("improve: kept the '{}' candidate", cands[best].name);
        // Say so when the kept candidate is beyond the tolerance (a coarse curved input, e.g. a
        // Gmsh rod with two elements across its radius: 2.4 % in place, 2.0 % redistributed).
        if (std::abs(volume_change[best]) > opt.volume_tolerance)
            log::warn("improve: the kept '{}' candidate changes the volume by {:+.2f} % of the "
                      "input's, beyond the {:g} % tolerance{}; a finer input mesh loses less",
                      cands[best].name, 100 * volume_change[best], 100 * opt.volume_tolerance,
                      widened ? fmt::format(", which no candidate met (in place: {:+.2f} %)",
                                            100 * volume_change[0])
                              : std::string(" (the input optimised in place is kept whatever "
                                            "its volume)"));
        g = std::move(cands[best].grid);
        st.optimise = cands[best].opt;
        res.kind = std::move(cands[best].kind);
        if (!res.kind.empty())
            check_mesh(d, g, res.kind, 0.1 * mean_edge, st);
    } else {
        const auto t0 = std::chrono::steady_clock::now();
        st.optimise = optimise(g, boundary_constraints(g), opt.optimise);
        st.t_optimise = seconds_since(t0);
        if (opt.lift)
            lift_and_report(in, bf, g, grid_volume(in), "input", st.optimise);
    }
    res.grid = std::move(g);
    st.t_total = seconds_since(t_start);
    return res;
}

} // namespace r3d::mesher
