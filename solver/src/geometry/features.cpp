// Feature curves and corners of a CSG solid (see features.hpp).
#include "r3d/geometry/features.hpp"

#include "r3d/common/log.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>

namespace r3d::geometry {

namespace {

/// Integer cell coordinates of x for a grid of spacing h, packed into one key.
struct CellHash {
    double h;
    std::int64_t cell(double v) const { return static_cast<std::int64_t>(std::floor(v / h)); }
    static std::int64_t pack(std::int64_t i, std::int64_t j, std::int64_t k) {
        return ((i & 0x1FFFFF) << 42) | ((j & 0x1FFFFF) << 21) | (k & 0x1FFFFF);
    }
    std::int64_t key(const Vec3& x) const { return pack(cell(x.x), cell(x.y), cell(x.z)); }
};

/// A point cloud with a radius query (cells of size h; queries up to radius h).
class PointGrid {
public:
    explicit PointGrid(double h) : hash_{h} {}
    void add(const Vec3& x, int tag) {
        cells_[hash_.key(x)].push_back(static_cast<int>(pts_.size()));
        pts_.push_back(x);
        tags_.push_back(tag);
    }
    /// Is there a point with this tag (or any tag when tag < 0) within r <= h of x?
    bool near(const Vec3& x, double r, int tag) const {
        const std::int64_t ci = hash_.cell(x.x), cj = hash_.cell(x.y), ck = hash_.cell(x.z);
        for (std::int64_t dz = -1; dz <= 1; ++dz)
            for (std::int64_t dy = -1; dy <= 1; ++dy)
                for (std::int64_t dx = -1; dx <= 1; ++dx) {
                    const auto it = cells_.find(CellHash::pack(ci + dx, cj + dy, ck + dz));
                    if (it == cells_.end())
                        continue;
                    for (int i : it->second)
                        if ((tag < 0 || tags_[static_cast<std::size_t>(i)] == tag) &&
                            norm2(pts_[static_cast<std::size_t>(i)] - x) < r * r)
                            return true;
                }
        return false;
    }

private:
    CellHash hash_;
    std::unordered_map<std::int64_t, std::vector<int>> cells_;
    std::vector<Vec3> pts_;
    std::vector<int> tags_;
};

/// Offsets d with linearised a(x+d) = s1 eps, b(x+d) = s2 eps (minimum-norm solution).
Vec3 quadrant_offset(const Vec3& ga, const Vec3& gb, double s1, double s2) {
    const double aa = dot(ga, ga), ab = dot(ga, gb), bb = dot(gb, gb);
    const double det = aa * bb - ab * ab;
    const double l1 = (bb * s1 - ab * s2) / det;
    const double l2 = (aa * s2 - ab * s1) / det;
    return l1 * ga + l2 * gb;
}

struct Tracer {
    const Shape& shape;
    const std::vector<Atom>& atoms;
    double eps; ///< probe offset for the crease test (m)
    double tol; ///< convergence and on-surface tolerance (m)

    /// x lies on the composite boundary on the curve of atoms a, b, and the boundary creases there.
    bool on_crease(int a, int b, const Vec3& x) const {
        if (std::abs(shape.sdf(x)) > 10 * tol)
            return false;
        const Vec3 ga = atoms[static_cast<std::size_t>(a)].gradient(x);
        const Vec3 gb = atoms[static_cast<std::size_t>(b)].gradient(x);
        if (norm(cross(ga, gb)) < 0.05) // tangent or coincident atoms: no crease
            return false;
        int inside = 0;
        for (double s1 : {-1.0, 1.0})
            for (double s2 : {-1.0, 1.0})
                inside += shape.sdf(x + eps * quadrant_offset(ga, gb, s1, s2)) < 0 ? 1 : 0;
        return inside == 1 || inside == 3;
    }
    bool project(int a, int b, Vec3& x) const {
        return project_to_curve(atoms[static_cast<std::size_t>(a)],
                                atoms[static_cast<std::size_t>(b)], x, tol);
    }
    Vec3 tangent(int a, int b, const Vec3& x) const {
        return normalized(cross(atoms[static_cast<std::size_t>(a)].gradient(x),
                                atoms[static_cast<std::size_t>(b)].gradient(x)));
    }
};

} // namespace

bool project_to_curve(const Atom& a, const Atom& b, Vec3& x, double tol) {
    for (int it = 0; it < 30; ++it) {
        const double fa = a.value(x), fb = b.value(x);
        if (std::abs(fa) < tol && std::abs(fb) < tol)
            return true;
        const Vec3 ga = a.gradient(x), gb = b.gradient(x);
        const double aa = dot(ga, ga), ab = dot(ga, gb), bb = dot(gb, gb);
        const double det = aa * bb - ab * ab;
        if (det < 1e-12)
            return false;
        const double l1 = (bb * fa - ab * fb) / det;
        const double l2 = (aa * fb - ab * fa) / det;
        x -= l1 * ga + l2 * gb;
    }
    return std::abs(a.value(x)) < tol && std::abs(b.value(x)) < tol;
}

Features find_features(const Shape& s, const FeatureOptions& opt) {
    Features f;
    s.collect_atoms(f.atoms);
    const Aabb bb = s.bounds();
    if (bb.empty())
        throw std::invalid_argument("the solid is empty (its bounding box is empty)");
    const Vec3 sz = bb.size();
    if (sz.x > 1e200 || sz.y > 1e200 || sz.z > 1e200)
        throw std::invalid_argument("the solid is unbounded (a half-space not intersected "
                                    "with a bounded shape)");
    if (f.atoms.size() < 2)
        return f; // a curve is where two atoms meet: none to find (an STL solid has no atoms)
    const double scale = std::max(sz.x, std::max(sz.y, sz.z));
    const double hp = opt.probe;
    const double step = opt.step;
    Tracer tr{s, f.atoms, 1e-3 * step, 1e-10 * scale};

    // 1. Seeds: probe points near the boundary projected onto pairs of nearby atoms.
    const Vec3 o = bb.lo - Vec3{hp, hp, hp};
    const auto nx = static_cast<int>(std::ceil(sz.x / hp)) + 3;
    const auto ny = static_cast<int>(std::ceil(sz.y / hp)) + 3;
    const auto nz = static_cast<int>(std::ceil(sz.z / hp)) + 3;
    struct Seed {
        Vec3 x;
        int a, b;
    };
    std::vector<std::vector<Seed>> seeds_by_slab(static_cast<std::size_t>(nz));
    const int na = static_cast<int>(f.atoms.size());
#pragma omp parallel for schedule(dynamic)
    for (int k = 0; k < nz; ++k) {
        auto& out = seeds_by_slab[static_cast<std::size_t>(k)];
        std::vector<int> close;
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const Vec3 x = o + Vec3{i * hp, j * hp, k * hp};
                if (std::abs(s.sdf(x)) > 1.5 * hp)
                    continue;
                close.clear();
                for (int a = 0; a < na; ++a)
                    if (std::abs(f.atoms[static_cast<std::size_t>(a)].value(x)) < 1.5 * hp)
                        close.push_back(a);
                for (std::size_t p = 0; p < close.size(); ++p)
                    for (std::size_t q = p + 1; q < close.size(); ++q) {
                        Vec3 y = x;
                        if (tr.project(close[p], close[q], y) && norm(y - x) < 2.0 * hp &&
                            tr.on_crease(close[p], close[q], y))
                            out.push_back({y, close[p], close[q]});
                    }
            }
    }

    // 2. Trace each seed's curve unless an earlier curve of the same atom pair covers it.
    PointGrid traced(std::max(hp, step));
    for (const auto& slab : seeds_by_slab)
        for (const Seed& sd : slab) {
            const int tag = sd.a * na + sd.b;
            if (traced.near(sd.x, std::max(hp, step), tag))
                continue;
            FeatureCurve c;
            c.atom_a = sd.a;
            c.atom_b = sd.b;
            std::vector<Vec3> fwd{sd.x}, bwd;
            bool closed = false;
            for (int dir = 0; dir < 2 && !closed; ++dir) {
                auto& pts = dir == 0 ? fwd : bwd;
                Vec3 x = sd.x;
                Vec3 t = tr.tangent(sd.a, sd.b, x) * (dir == 0 ? 1.0 : -1.0);
                const auto max_steps = static_cast<long>(1e6);
                for (long n = 0; n < max_steps; ++n) {
                    Vec3 y = x + step * t;
                    const bool ok = tr.project(sd.a, sd.b, y) && tr.on_crease(sd.a, sd.b, y);
                    if (!ok) {
                        // The crease ends between x and x + step t: bisect for the corner.
                        double lo = 0, hi = step;
                        Vec3 good = x;
                        for (int it = 0; it < 40; ++it) {
                            const double mid = 0.5 * (lo + hi);
                            Vec3 z = x + mid * t;
                            if (tr.project(sd.a, sd.b, z) && tr.on_crease(sd.a, sd.b, z)) {
                                lo = mid;
                                good = z;
                            } else {
                                hi = mid;
                            }
                        }
                        if (norm(good - x) > 1e-3 * step)
                            pts.push_back(good);
                        f.corners.push_back(good);
                        break;
                    }
                    if (n > 3 && dir == 0 && norm(y - sd.x) < 0.75 * step) {
                        closed = true;
                        break;
                    }
                    Vec3 tn = tr.tangent(sd.a, sd.b, y);
                    if (dot(tn, t) < 0)
                        tn = -tn;
                    pts.push_back(y);
                    x = y;
                    t = tn;
                }
            }
            c.closed = closed;
            for (auto it = bwd.rbegin(); it != bwd.rend(); ++it)
                c.points.push_back(*it);
            c.points.insert(c.points.end(), fwd.begin(), fwd.end());
            for (std::size_t i = 0; i + 1 < c.points.size(); ++i)
                c.length += norm(c.points[i + 1] - c.points[i]);
            if (closed)
                c.length += norm(c.points.front() - c.points.back());
            for (const Vec3& p : c.points)
                traced.add(p, tag);
            if (c.points.size() >= 2)
                f.curves.push_back(std::move(c));
        }

    // 3. Merge corners found from several curves.
    std::vector<Vec3> corners;
    for (const Vec3& p : f.corners) {
        bool dup = false;
        for (const Vec3& q : corners)
            dup = dup || norm(p - q) < 2 * step;
        if (!dup)
            corners.push_back(p);
    }
    f.corners = std::move(corners);
    log::debug("features: {} atoms, {} curves, {} corners", f.atoms.size(), f.curves.size(),
               f.corners.size());
    return f;
}

} // namespace r3d::geometry
