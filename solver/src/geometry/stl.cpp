// STL surfaces as solids (see stl.hpp).
#include "r3d/geometry/stl.hpp"

#include "r3d/common/log.hpp"
#include "r3d/geometry/intersect.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace r3d::geometry {

Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, int& region) {
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) {
        region = 4;
        return a;
    }
    const Vec3 bp = p - b;
    const double d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) {
        region = 5;
        return b;
    }
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        region = 1;
        return a + (d1 / (d1 - d3)) * ab;
    }
    const Vec3 cp = p - c;
    const double d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) {
        region = 6;
        return c;
    }
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        region = 3;
        return a + (d2 / (d2 - d6)) * ac;
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        region = 2;
        return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    }
    const double den = 1 / (va + vb + vc);
    region = 0;
    return a + ab * (vb * den) + ac * (vc * den);
}

std::int64_t edge_key(int a, int b) {
    return (static_cast<std::int64_t>(std::min(a, b)) << 32) | std::max(a, b);
}

namespace {

class StlSolid final : public Shape {
public:
    /// `refuse_intersections` false: a self-intersecting surface is built anyway (for
    /// self_intersections(), which counts the pairs).
    StlSolid(TriangleSoup s, const std::string& name, bool refuse_intersections = true)
        : s_(std::move(s)) {
        const std::size_t nt = s_.triangles.size() / 3;
        if (nt < 4)
            throw std::runtime_error(name + ": an STL solid needs at least 4 triangles, got " +
                                     std::to_string(nt));
        // Zero-area triangles (repeated or collinear vertices, exact test) have no normal.
        long degenerate = 0;
        std::size_t first_degenerate = 0;
        for (std::size_t t = nt; t-- > 0;)
            if (collinear(v(t, 0), v(t, 1), v(t, 2))) {
                ++degenerate;
                first_degenerate = t;
            }
        if (degenerate > 0) {
            const Vec3 c =
                (v(first_degenerate, 0) + v(first_degenerate, 1) + v(first_degenerate, 2)) *
                (1.0 / 3.0);
            throw std::runtime_error(fmt::format(
                "{}: {} degenerate (zero-area) triangles; first: triangle {} (numbered from 1 in "
                "file order) at ({:.6g}, {:.6g}, {:.6g})",
                name, degenerate, first_degenerate + 1, c.x, c.y, c.z));
        }
        std::unordered_map<std::int64_t, int> uses;
        for (std::size_t t = 0; t < nt; ++t)
            for (int e = 0; e < 3; ++e)
                ++uses[edge_key(tri(t, e), tri(t, (e + 1) % 3))];
        long open = 0, nonmanifold = 0;
        for (const auto& [k, n] : uses) {
            open += n == 1;
            nonmanifold += n > 2;
        }
        if (open > 0 || nonmanifold > 0) {
            // The first offending edge in file order, to find it.
            std::size_t ft = 0;
            int fe = 0, fn = 2;
            for (std::size_t t = 0; t < nt && fn == 2; ++t)
                for (int e = 0; e < 3 && fn == 2; ++e) {
                    fn = uses[edge_key(tri(t, e), tri(t, (e + 1) % 3))];
                    ft = t;
                    fe = e;
                }
            const Vec3 &a = v(ft, fe), &b = v(ft, (fe + 1) % 3);
            throw std::runtime_error(fmt::format(
                "{}: the STL surface is not closed: {} open edges, {} non-manifold edges; first: "
                "the edge ({:.6g}, {:.6g}, {:.6g})-({:.6g}, {:.6g}, {:.6g}) of triangle {} is used "
                "by {} triangle{}",
                name, open, nonmanifold, a.x, a.y, a.z, b.x, b.y, b.z, ft + 1, fn,
                fn == 1 ? "" : "s"));
        }
        // Pseudo-normals: faces, edges (sum of the two faces), vertices (angle-weighted).
        face_n_.resize(nt);
        vert_n_.assign(s_.vertices.size(), {});
        for (std::size_t t = 0; t < nt; ++t) {
            const Vec3 &a = v(t, 0), &b = v(t, 1), &c = v(t, 2);
            face_n_[t] = normalized(cross(b - a, c - a));
            for (int k = 0; k < 3; ++k) {
                const Vec3 e1 = normalized(v(t, (k + 1) % 3) - v(t, k));
                const Vec3 e2 = normalized(v(t, (k + 2) % 3) - v(t, k));
                const double ang = std::acos(std::clamp(dot(e1, e2), -1.0, 1.0));
                vert_n_[static_cast<std::size_t>(tri(t, k))] += ang * face_n_[t];
            }
            for (int e = 0; e < 3; ++e)
                edge_n_[edge_key(tri(t, e), tri(t, (e + 1) % 3))] += face_n_[t];
            box_.add(a);
            box_.add(b);
            box_.add(c);
        }
        // A bounding-volume hierarchy over the triangles (median splits of their centroids
        // along the longest axis, leaves of up to 4): the nearest triangle of any point, near
        // or deep inside, by branch and bound. (A uniform grid searched in growing shells was
        // the hot spot of `mesh improve`: O(depth^3) empty cells for deep points.)
        std::vector<int> order(nt);
        std::vector<Vec3> centroid(nt);
        for (std::size_t t = 0; t < nt; ++t) {
            order[t] = static_cast<int>(t);
            centroid[t] = (v(t, 0) + v(t, 1) + v(t, 2)) * (1.0 / 3.0);
        }
        nodes_.reserve(2 * nt / kLeaf + 2);
        nodes_.emplace_back();
        build(0, order, centroid, 0, nt);
        tri_order_ = std::move(order);
        if (refuse_intersections)
            check_self_intersections(name);
    }

    double sdf(const Vec3& x) const override {
        Vec3 p, n;
        const double d = nearest(x, p, n);
        return dot(x - p, n) < 0 ? -d : d;
    }
    /// The nearest point of the surface itself (one search; Newton would need ~10 distances).
    Vec3 project(Vec3 x, int /*iters*/) const override {
        Vec3 p, n;
        nearest(x, p, n);
        return p;
    }
    Aabb bounds() const override { return box_; }
    void collect_atoms(std::vector<Atom>&) const override {}
    std::optional<double> exact_volume() const override {
        // Divergence theorem over the closed surface: V = sum (a . (b x c)) / 6.
        double vol = 0;
        for (std::size_t t = 0; t < face_n_.size(); ++t)
            vol += dot(v(t, 0), cross(v(t, 1), v(t, 2))) / 6.0;
        return std::abs(vol);
    }

    /// self_intersections(): the pair count and, if asked, where the first pair meets.
    std::size_t intersections(Vec3* first) const {
        std::size_t fa = 0, fb = 0;
        const long pairs = count_self_intersections("surface", fa, fb);
        if (first && pairs > 0)
            *first = *intersect_pair(fa, fb);
        return static_cast<std::size_t>(pairs);
    }

private:
    /// The pairs of triangles that intersect each other anywhere but in the vertices and edges
    /// they share (exact test, intersect.hpp), and in (fa, fb) the first (lowest indices): pairs
    /// of BVH nodes with touching boxes are descended together, each triangle pair is met once.
    long count_self_intersections(const std::string& name, std::size_t& fa, std::size_t& fb) const {
        const auto t0 = std::chrono::steady_clock::now();
        long pairs = 0, candidates = 0;
        fa = 0;
        fb = 0;
        const auto tri_box = [&](std::size_t t) {
            Aabb b;
            for (int k = 0; k < 3; ++k)
                b.add(v(t, k));
            return b;
        };
        const auto test_pair = [&](std::size_t a, std::size_t b) {
            if (a > b)
                std::swap(a, b);
            if (!touching(tri_box(a), tri_box(b)))
                return;
            ++candidates;
            if (!intersect_pair(a, b))
                return;
            if (pairs++ == 0 || a < fa || (a == fa && b < fb)) {
                fa = a;
                fb = b;
            }
        };
        const auto leaf = [&](const Node& nd, std::uint32_t k) {
            return static_cast<std::size_t>(tri_order_[nd.first + k]);
        };
        std::vector<std::pair<std::uint32_t, std::uint32_t>> stack{{0, 0}};
        while (!stack.empty()) {
            const auto [i, j] = stack.back();
            stack.pop_back();
            const Node &na = nodes_[i], &nb = nodes_[j];
            if (i == j) {
                if (na.count > 0) {
                    for (std::uint32_t k = 0; k < na.count; ++k)
                        for (std::uint32_t l = k + 1; l < na.count; ++l)
                            test_pair(leaf(na, k), leaf(na, l));
                } else {
                    stack.push_back({na.first, na.first});
                    stack.push_back({na.first + 1, na.first + 1});
                    stack.push_back({na.first, na.first + 1});
                }
                continue;
            }
            if (!touching(na.box, nb.box))
                continue;
            if (na.count > 0 && nb.count > 0) {
                for (std::uint32_t k = 0; k < na.count; ++k)
                    for (std::uint32_t l = 0; l < nb.count; ++l)
                        test_pair(leaf(na, k), leaf(nb, l));
            } else if (nb.count > 0 || (na.count == 0 && extent(na.box) >= extent(nb.box))) {
                stack.push_back({na.first, j});
                stack.push_back({na.first + 1, j});
            } else {
                stack.push_back({i, nb.first});
                stack.push_back({i, nb.first + 1});
            }
        }
        log::debug("{}: self-intersection check of {} triangles: {} candidate pairs, {} "
                   "intersecting, {:.3f} s",
                   name, face_n_.size(), candidates, pairs,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        return pairs;
    }
    /// Refuses a surface that intersects itself, naming the first pair and where it meets.
    void check_self_intersections(const std::string& name) const {
        std::size_t fa = 0, fb = 0;
        const long pairs = count_self_intersections(name, fa, fb);
        if (pairs == 0)
            return;
        const Vec3 x = *intersect_pair(fa, fb);
        throw std::runtime_error(fmt::format(
            "{}: the STL surface intersects itself: {} pairs of triangles intersect; first: "
            "triangles {} and {} (numbered from 1 in file order) meet at ({:.6g}, {:.6g}, {:.6g})",
            name, pairs, fa + 1, fb + 1, x.x, x.y, x.z));
    }
    std::optional<Vec3> intersect_pair(std::size_t a, std::size_t b) const {
        return triangles_intersect({v(a, 0), v(a, 1), v(a, 2)}, {tri(a, 0), tri(a, 1), tri(a, 2)},
                                   {v(b, 0), v(b, 1), v(b, 2)}, {tri(b, 0), tri(b, 1), tri(b, 2)});
    }
    /// Closed boxes that overlap or touch (exact: the boxes hold the vertices' own coordinates).
    static bool touching(const Aabb& a, const Aabb& b) {
        return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y &&
               a.lo.z <= b.hi.z && b.lo.z <= a.hi.z;
    }
    static double extent(const Aabb& b) {
        const Vec3 s = b.size();
        return s.x + s.y + s.z;
    }
    /// Distance to the nearest surface point `best_p`, with the pseudo-normal `best_n` of the
    /// face, edge or vertex it lies on (its sign test is exact for a closed surface).
    double nearest(const Vec3& x, Vec3& best_p, Vec3& best_n) const {
        double best = 1e300;
        // Depth-first, nearer child first, subtrees farther than the best distance skipped.
        std::array<std::uint32_t, 128> stack{};
        std::size_t top = 0;
        stack[top++] = 0;
        while (top > 0) {
            const Node& nd = nodes_[stack[--top]];
            if (box_distance2(nd.box, x) >= best)
                continue;
            if (nd.count > 0) {
                for (std::uint32_t k = 0; k < nd.count; ++k)
                    test(x, static_cast<std::size_t>(tri_order_[nd.first + k]), best, best_p,
                         best_n);
                continue;
            }
            const std::uint32_t l = nd.first, r = nd.first + 1;
            const double dl = box_distance2(nodes_[l].box, x), dr = box_distance2(nodes_[r].box, x);
            // Push the farther child first so the nearer one is searched first.
            if (dl <= dr) {
                if (dr < best)
                    stack[top++] = r;
                if (dl < best)
                    stack[top++] = l;
            } else {
                if (dl < best)
                    stack[top++] = l;
                if (dr < best)
                    stack[top++] = r;
            }
        }
        return std::sqrt(best);
    }
    int tri(std::size_t t, int k) const {
        return s_.triangles[3 * t + static_cast<std::size_t>(k)];
    }
    const Vec3& v(std::size_t t, int k) const {
        return s_.vertices[static_cast<std::size_t>(tri(t, k))];
    }
    static constexpr std::size_t kLeaf = 4;
    struct Node {
        Aabb box;
        std::uint32_t first = 0; ///< leaf: first index into tri_order_; inner: left child
        std::uint32_t count = 0; ///< leaf: triangle count; inner: 0 (right child = first + 1)
    };
    /// Builds the subtree of order[b, e) into node `id` (already allocated).
    void build(std::uint32_t id, std::vector<int>& order, const std::vector<Vec3>& centroid,
               std::size_t b, std::size_t e) {
        Aabb box, cbox;
        for (std::size_t i = b; i < e; ++i) {
            const auto t = static_cast<std::size_t>(order[i]);
            for (int k = 0; k < 3; ++k)
                box.add(v(t, k));
            cbox.add(centroid[t]);
        }
        nodes_[id].box = box;
        if (e - b <= kLeaf) {
            nodes_[id].first = static_cast<std::uint32_t>(b);
            nodes_[id].count = static_cast<std::uint32_t>(e - b);
            return;
        }
        const Vec3 cs = cbox.size();
        const int axis = cs.x >= cs.y && cs.x >= cs.z ? 0 : (cs.y >= cs.z ? 1 : 2);
        const auto coord = [axis](const Vec3& p) {
            return axis == 0 ? p.x : axis == 1 ? p.y : p.z;
        };
        const std::size_t mid = b + (e - b) / 2;
        std::nth_element(order.begin() + static_cast<std::ptrdiff_t>(b),
                         order.begin() + static_cast<std::ptrdiff_t>(mid),
                         order.begin() + static_cast<std::ptrdiff_t>(e), [&](int p, int q) {
                             const double cp = coord(centroid[static_cast<std::size_t>(p)]),
                                          cq = coord(centroid[static_cast<std::size_t>(q)]);
                             return cp < cq || (cp == cq && p < q);
                         });
        // The two children are stored next to each other (left, right).
        const auto l = static_cast<std::uint32_t>(nodes_.size());
        nodes_.emplace_back();
        nodes_.emplace_back();
        nodes_[id].first = l;
        nodes_[id].count = 0;
        build(l, order, centroid, b, mid);
        build(l + 1, order, centroid, mid, e);
    }
    static double box_distance2(const Aabb& bx, const Vec3& p) {
        const double dx = std::max({bx.lo.x - p.x, 0.0, p.x - bx.hi.x});
        const double dy = std::max({bx.lo.y - p.y, 0.0, p.y - bx.hi.y});
        const double dz = std::max({bx.lo.z - p.z, 0.0, p.z - bx.hi.z});
        return dx * dx + dy * dy + dz * dz;
    }
    void test(const Vec3& x, std::size_t t, double& best, Vec3& bp, Vec3& bn) const {
        int region = 0;
        const Vec3 p = closest_on_triangle(x, v(t, 0), v(t, 1), v(t, 2), region);
        const double d2 = norm2(x - p);
        if (d2 >= best)
            return;
        best = d2;
        bp = p;
        if (region == 0)
            bn = face_n_[t];
        else if (region <= 3)
            bn = edge_n_.at(edge_key(tri(t, region - 1), tri(t, region % 3)));
        else
            bn = vert_n_[static_cast<std::size_t>(tri(t, region - 4))];
    }

    TriangleSoup s_;
    std::vector<Vec3> face_n_, vert_n_;
    std::unordered_map<std::int64_t, Vec3> edge_n_;
    Aabb box_;
    std::vector<Node> nodes_;
    std::vector<int> tri_order_;
};

} // namespace

TriangleSoup read_stl(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw std::runtime_error(path + ": cannot open the STL file");
    std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<Vec3> raw;
    const bool ascii = data.rfind("solid", 0) == 0 && data.find("facet") != std::string::npos;
    if (ascii) {
        std::istringstream s(data);
        std::string w;
        while (s >> w)
            if (w == "vertex") {
                Vec3 p;
                if (!(s >> p.x >> p.y >> p.z))
                    throw std::runtime_error(path + ": malformed 'vertex' line");
                raw.push_back(p);
            }
    } else {
        if (data.size() < 84)
            throw std::runtime_error(path + ": too short for a binary STL");
        std::uint32_t n = 0;
        std::memcpy(&n, data.data() + 80, 4);
        if (data.size() < 84 + 50ull * n)
            throw std::runtime_error(path + ": binary STL truncated (" + std::to_string(n) +
                                     " triangles announced)");
        for (std::uint32_t t = 0; t < n; ++t)
            for (int k = 0; k < 3; ++k) {
                float f[3];
                std::memcpy(f, data.data() + 84 + 50ull * t + 12 + 12ull * k, 12);
                raw.push_back({f[0], f[1], f[2]});
            }
    }
    if (raw.size() % 3 != 0 || raw.empty())
        throw std::runtime_error(path + ": no triangles found");
    TriangleSoup soup;
    std::map<std::array<double, 3>, int> weld;
    for (const Vec3& p : raw) {
        const auto [it, fresh] =
            weld.try_emplace({p.x, p.y, p.z}, static_cast<int>(soup.vertices.size()));
        if (fresh)
            soup.vertices.push_back(p);
        soup.triangles.push_back(it->second);
    }
    return soup;
}

void write_stl(const std::string& path, const TriangleSoup& soup) {
    std::ofstream out(path);
    if (!out)
        throw std::runtime_error(path + ": cannot write");
    out << "solid r3d\n";
    for (std::size_t t = 0; t + 2 < soup.triangles.size(); t += 3) {
        const Vec3& a = soup.vertices[static_cast<std::size_t>(soup.triangles[t])];
        const Vec3& b = soup.vertices[static_cast<std::size_t>(soup.triangles[t + 1])];
        const Vec3& c = soup.vertices[static_cast<std::size_t>(soup.triangles[t + 2])];
        const Vec3 n = normalized(cross(b - a, c - a));
        out << "facet normal " << n.x << ' ' << n.y << ' ' << n.z << "\n outer loop\n";
        for (const Vec3* p : {&a, &b, &c})
            out << "  vertex " << p->x << ' ' << p->y << ' ' << p->z << "\n";
        out << " endloop\nendfacet\n";
    }
    out << "endsolid r3d\n";
}

ShapePtr make_stl_solid(TriangleSoup soup, const std::string& name) {
    return std::make_shared<StlSolid>(std::move(soup), name);
}

std::size_t self_intersections(TriangleSoup soup, Vec3* first) {
    return StlSolid(std::move(soup), "surface", false).intersections(first);
}

ShapePtr load_stl(const std::string& path) {
    return make_stl_solid(read_stl(path), path);
}

} // namespace r3d::geometry
