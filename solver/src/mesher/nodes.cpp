// Node placement and the dynamic method (see nodes.hpp).
#include "r3d/mesher/nodes.hpp"

#include "sampling.hpp"

#include "r3d/common/log.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace r3d::mesher {

using geometry::dot;
using geometry::norm;
using geometry::norm2;

using detail::HashGrid;
using detail::SplitMix;

namespace {

/// Point at arc length s along a polyline (closed: wraps around).
Vec3 point_at_arclength(const DomainCurve& c, double s) {
    const std::size_t n = c.points.size();
    const std::size_t segs = c.closed ? n : n - 1;
    double acc = 0;
    for (std::size_t i = 0; i < segs; ++i) {
        const Vec3& a = c.points[i];
        const Vec3& b = c.points[(i + 1) % n];
        const double l = norm(b - a);
        if (acc + l >= s && l > 0)
            return a + (b - a) * ((s - acc) / l);
        acc += l;
    }
    return c.closed ? c.points.front() : c.points.back();
}

/// x and y carry the same cylinder or sphere surface (within tol, m): the same kind and radius,
/// and for cylinders parallel axes on one line, for spheres one centre.
bool same_surface(const geometry::Atom& x, const geometry::Atom& y, double tol) {
    if (x.kind != y.kind || std::abs(x.r - y.r) > tol)
        return false;
    const Vec3 dp = x.p - y.p;
    if (x.kind == geometry::Atom::Kind::sphere)
        return norm(dp) <= tol;
    return std::abs(std::abs(dot(x.n, y.n)) - 1.0) < 1e-12 && norm(dp - dot(dp, y.n) * y.n) <= tol;
}

/// The distance t in (t0, tmax] along p + t dir at which g first becomes >= 0 (g < 0 at t0), by
/// sphere tracing (steps of |g|, at least `step`; g is a distance bound) and bisection.
template <class G>
std::optional<double> first_crossing(const G& g, const Vec3& p, const Vec3& dir, double t0,
                                     double tmax, double step) {
    double t = t0;
    double v = g(p + dir * t);
    if (!(v < 0))
        return std::nullopt;
    while (t < tmax) {
        const double tn = std::min(tmax, t + std::max(-v, step));
        const double vn = g(p + dir * tn);
        if (vn >= 0) {
            double lo = t, hi = tn;
            for (int i = 0; i < 40 && hi - lo > 1e-9 * tmax; ++i) {
                const double mid = 0.5 * (lo + hi);
                (g(p + dir * mid) < 0 ? lo : hi) = mid;
            }
            return hi;
        }
        t = tn;
        v = vn;
    }
    return std::nullopt;
}

/// A lateral cylinder patch filled by a shell: the atom and its axial range.
struct ShellPatch {
    geometry::Atom cyl;
    double t0, t1;
    /// x lies on the patch's surface (within tol).
    bool holds(const Vec3& x, double tol) const {
        const double t = dot(x - cyl.p, cyl.n);
        return t > t0 - tol && t < t1 + tol && std::abs(cyl.value(x)) < tol;
    }
};

/// Structured cylinder shells (PlacementOptions::shell_rings): bent (110) layers of the BCC
/// lattice on every lateral cylinder patch between two planar rims of one body. Adds the nodes
/// (frozen) to `nodes`, `taken` and `shell`, marks the rims it filled in `curve_done`, and
/// returns the patches (the surface sample skips them).
std::vector<ShellPatch> add_cylinder_shells(const Domain& d, const PlacementOptions& opt,
                                            NodeSet& nodes, HashGrid& taken, HashGrid& shell,
                                            std::vector<std::uint8_t>& curve_done) {
    std::vector<ShellPatch> patches;
    using K = geometry::Atom::Kind;
    const double h = opt.sizing.h;
    const double a = opt.lattice_ratio * h;
    const double tol = 1e-6 * h;
    struct Rim {
        std::size_t curve;
        double t; // axial coordinate in the group's frame
    };
    struct Group {
        geometry::Atom cyl;
        std::vector<Rim> rims;
    };
    std::vector<Group> groups;
    const auto& curves = d.curves();
    for (std::size_t ci = 0; ci < curves.size(); ++ci) {
        const auto& c = curves[ci];
        if (!c.closed || c.points.empty())
            continue;
        const geometry::Atom* cyl = nullptr;
        const geometry::Atom* pl = nullptr;
        if (c.a.kind == K::cylinder && c.b.kind == K::plane) {
            cyl = &c.a;
            pl = &c.b;
        } else if (c.b.kind == K::cylinder && c.a.kind == K::plane) {
            cyl = &c.b;
            pl = &c.a;
        } else {
            continue;
        }
        if (std::abs(dot(cyl->n, pl->n)) < 1.0 - 1e-9)
            continue; // an oblique cut: the rim is an ellipse
        Group* g = nullptr;
        for (auto& gr : groups)
            if (same_surface(*cyl, gr.cyl, tol))
                g = &gr;
        if (!g) {
            groups.push_back({*cyl, {}});
            g = &groups.back();
        }
        // The rim's axial place from its plane (exact), not from the traced polyline.
        g->rims.push_back({ci, dot(pl->p - g->cyl.p, g->cyl.n)});
    }
    std::size_t added = 0;
    for (auto& g : groups) {
        std::sort(g.rims.begin(), g.rims.end(),
                  [](const Rim& x, const Rim& y) { return x.t < y.t; });
        const Vec3 n = g.cyl.n;
        const Vec3 e1 = geometry::normalized(std::abs(n.x) < 0.9 ? cross(n, Vec3{1, 0, 0})
                                                                 : cross(n, Vec3{0, 1, 0}));
        const Vec3 e2 = cross(n, e1);
        const double r = g.cyl.r;
        auto at = [&](double t, double rad, double th) {
            return g.cyl.p + n * t + e1 * (rad * std::cos(th)) + e2 * (rad * std::sin(th));
        };
        // The half-step turn counts planes along the whole group, so that two patches meeting
        // at a rim (stacked rods) lay that rim's rings once.
        long kbase = 0;
        for (std::size_t i = 0; i + 1 < g.rims.size(); ++i) {
            const double t0 = g.rims[i].t, t1 = g.rims[i + 1].t;
            if (t1 - t0 < a)
                continue;
            // The whole patch must be the boundary of one body, and not an interface.
            int body = -1;
            bool ok = true;
            for (int it = 1; it <= 3 && ok; ++it)
                for (int ia = 0; ia < 12 && ok; ++ia) {
                    const Vec3 x = at(t0 + (t1 - t0) * 0.25 * it, r, 2 * M_PI * ia / 12.0);
                    int on = -1, count = 0;
                    for (std::size_t b = 0; b < d.bodies().size(); ++b)
                        if (std::abs(d.bodies()[b].shape->sdf(x)) < tol) {
                            on = static_cast<int>(b);
                            ++count;
                        }
                    ok = count == 1 && (body < 0 || body == on);
                    body = on;
                }
            if (!ok)
                continue;
            // The material side, by the patch's own body (another body may sit in a hole):
            // -1 inside the cylinder (a solid rod), +1 outside (a hole).
            const auto& shape = *d.bodies()[static_cast<std::size_t>(body)].shape;
            const double side = shape.sdf(at(0.5 * (t0 + t1), r - 0.05 * a, 0.0)) < 0 ? -1.0 : 1.0;
            const auto nplane =
                std::max<long>(1, std::lround((t1 - t0) / (opt.shell_axial * a / std::sqrt(2.0))));
            const double dr = opt.shell_depth * a / std::sqrt(2.0);
            for (long k = 0; k <= nplane; ++k) {
                const double t =
                    t0 + (t1 - t0) * static_cast<double>(k) / static_cast<double>(nplane);
                const bool end = k == 0 || k == nplane;
                for (std::size_t j = 0; j < opt.shell_rings.size(); ++j) {
                    const double rj = r + side * static_cast<double>(j) * dr;
                    if (rj < 0.25 * a)
                        break;
                    const int nr = opt.shell_rings[j];
                    const double shift =
                        0.5 * static_cast<double>((j + static_cast<std::size_t>(kbase + k)) & 1);
                    for (int m = 0; m < nr; ++m) {
                        Vec3 x = at(t, rj, 2 * M_PI * (m + shift) / nr);
                        if (shell.any_within(x, 0.3 * a))
                            continue; // a plane shared with the previous patch
                        if (j == 0 && end) {
                            const auto ci = g.rims[k == 0 ? i : i + 1].curve;
                            if (!d.project_to_curve(x, static_cast<int>(ci)))
                                continue;
                            nodes.add(x, NodeKind::curve, static_cast<std::int32_t>(ci), true);
                        } else if (j == 0 || (end && std::abs(shape.sdf(x)) <= tol)) {
                            nodes.add(x, NodeKind::surface, body, true); // lateral or cap
                        } else {
                            if (!(d.sdf(x) < -0.25 * a))
                                continue;
                            nodes.add(x, NodeKind::interior, -1, true);
                        }
                        taken.add(x);
                        shell.add(x);
                        ++added;
                    }
                }
            }
            curve_done[g.rims[i].curve] = 1;
            curve_done[g.rims[i + 1].curve] = 1;
            patches.push_back({g.cyl, t0, t1});
            kbase += nplane;
        }
    }
    log::debug("cylinder shells: {} nodes on {} patches", added, patches.size());
    return patches;
}

} // namespace

std::vector<Vec3> close_packed_basis(Lattice l) {
    switch (l) {
    case Lattice::a15: // Cr3Si: the cube's corners and centre, two atoms on each face
        return {{0, 0, 0},      {0.5, 0.5, 0.5}, {0.25, 0, 0.5}, {0.75, 0, 0.5},
                {0, 0.5, 0.25}, {0, 0.5, 0.75},  {0.5, 0.25, 0}, {0.5, 0.75, 0}};
    case Lattice::c15: { // MgCu2: Mg on the diamond sites, Cu on the pyrochlore sites
        const Vec3 fcc[4] = {{0, 0, 0}, {0, 0.5, 0.5}, {0.5, 0, 0.5}, {0.5, 0.5, 0}};
        const Vec3 cu[4] = {{0.625, 0.625, 0.625},
                            {0.625, 0.875, 0.875},
                            {0.875, 0.625, 0.875},
                            {0.875, 0.875, 0.625}};
        std::vector<Vec3> b;
        for (const Vec3& f : fcc) {
            b.push_back(f);
            b.push_back(f + Vec3{0.25, 0.25, 0.25});
        }
        const auto wrap = [](double v) { return v >= 1.0 ? v - 1.0 : v; };
        for (const Vec3& f : fcc)
            for (const Vec3& c : cu)
                b.push_back({wrap(f.x + c.x), wrap(f.y + c.y), wrap(f.z + c.z)});
        return b;
    }
    case Lattice::bcc:
        break;
    }
    return {{0, 0, 0}, {0.5, 0.5, 0.5}};
}

std::optional<Lattice> lattice_from_name(std::string_view name) {
    if (name == "bcc")
        return Lattice::bcc;
    if (name == "a15")
        return Lattice::a15;
    if (name == "c15")
        return Lattice::c15;
    return std::nullopt;
}

double close_packed_edge(Lattice l, double a) {
    // Equal tet count: BCC has 2 nodes per a^3 and 6 tets per node; a close-packed Delaunay
    // has Z/2 - 1 tets per node, Z its mean number of neighbours (a15: 2 of 12, 6 of 14;
    // c15: 8 of 16, 16 of 12).
    const double n = static_cast<double>(close_packed_basis(l).size());
    const double per_node = l == Lattice::a15 ? 5.75 : l == Lattice::c15 ? 17.0 / 3.0 : 6.0;
    return a * std::cbrt(0.5 * n * per_node / 6.0);
}

SizeField::SizeField(const Domain& d, const Sizing& s) : s_(s), h_min_(s.h) {
    graded_ = s.h_max > s.h;
    if (graded_) {
        // The feature-curve subsample at spacing ~h (brute-force nearest point).
        for (const auto& c : d.curves()) {
            const std::size_t stride = std::max<std::size_t>(
                1, static_cast<std::size_t>(static_cast<double>(c.points.size()) * s.h /
                                            std::max(c.length, 1e-300)));
            for (std::size_t i = 0; i < c.points.size(); i += stride)
                pts_.push_back(c.points[i]);
        }
        for (const Vec3& p : d.corners())
            pts_.push_back(p);
    }
    if (s.curvature > 0) {
        std::vector<geometry::Atom> atoms;
        for (const auto& b : d.bodies())
            b.shape->collect_atoms(atoms);
        for (const auto& a : atoms) {
            using K = geometry::Atom::Kind;
            if (a.kind != K::cylinder && a.kind != K::sphere)
                continue;
            const double h0 = s.curvature * a.r;
            if (!(h0 < s.h))
                continue;
            // The same surface listed twice (a hole and the rod filling it) counts once.
            bool dup = false;
            for (const auto& c : curved_)
                dup = dup || same_surface(c.atom, a, 1e-12);
            if (!dup)
                curved_.push_back({a, h0});
            h_min_ = std::min(h_min_, h0);
        }
    }
    if (s.thickness > 0)
        add_thin_parts(d);
}

void SizeField::add_thin_parts(const Domain& d) {
    const double h = s_.h;
    const double across = s_.thickness;
    const double floor_h = s_.thickness_min > 0 ? s_.thickness_min : 0.25 * h;
    const double tmax = across * h;
    const double g = 0.4 * h;
    // Facing back: normals more than 150 degrees apart (parallel walls, a rod's far side, a
    // wedge sharper than 30 degrees). On 53 random CSG scenes (mesher README) 120 degrees
    // also refined blunter wedges to the floor and left 42 / 235 non-manifold edges /
    // intersecting face pairs; 150 degrees 30 / 5; 160 degrees 28 / 45.
    constexpr double kFacing = -0.8660;
    auto domain_gap = [&](const Vec3& x) { return -d.sdf(x); }; // < 0 outside the object
    auto domain_normal = [&](const Vec3& x) {
        const double e = 1e-7 * h;
        const Vec3 n{d.sdf(x + Vec3{e, 0, 0}) - d.sdf(x - Vec3{e, 0, 0}),
                     d.sdf(x + Vec3{0, e, 0}) - d.sdf(x - Vec3{0, e, 0}),
                     d.sdf(x + Vec3{0, 0, e}) - d.sdf(x - Vec3{0, 0, e})};
        const double l = norm(n);
        return l > 0 ? n * (1.0 / l) : n;
    };
    for (std::size_t b = 0; b < d.bodies().size(); ++b) {
        const auto& shape = *d.bodies()[b].shape;
        const auto slabs = detail::lattice_slabs(shape.bounds().grown(g), g, 0.0, false,
                                                 [&](const Vec3& x) -> std::optional<Vec3> {
                                                     if (std::abs(shape.sdf(x)) > g)
                                                         return std::nullopt;
                                                     const Vec3 p = shape.project(x, 6);
                                                     if (std::abs(shape.sdf(p)) > 1e-7 * h)
                                                         return std::nullopt;
                                                     return p;
                                                 });
        std::vector<Vec3> pts;
        for (const auto& sl : slabs)
            pts.insert(pts.end(), sl.begin(), sl.end());
        std::vector<double> h0(pts.size(), h);
        const auto np = static_cast<long>(pts.size());
#pragma omp parallel for schedule(dynamic, 64)
        for (long i = 0; i < np; ++i) {
            const Vec3& p = pts[static_cast<std::size_t>(i)];
            const Vec3 n = shape.gradient(p);
            double t = 1e300;
            // Through the body: where the inward ray leaves it, facing back.
            const auto in = first_crossing([&](const Vec3& y) { return shape.sdf(y); }, p, n * -1.0,
                                           1e-3 * h, tmax, 0.02 * h);
            if (in && dot(shape.gradient(p - n * *in), n) < kFacing)
                t = *in;
            // Across a gap: where the outward ray re-enters the object (not at an interface).
            if (domain_gap(p + n * (1e-3 * h)) < 0) {
                const auto out = first_crossing(domain_gap, p, n, 1e-3 * h, tmax, 0.02 * h);
                if (out && dot(domain_normal(p + n * *out), n) < kFacing)
                    t = std::min(t, *out);
            }
            if (t < tmax)
                h0[static_cast<std::size_t>(i)] = std::max(floor_h, t / across);
        }
        for (std::size_t i = 0; i < pts.size(); ++i)
            if (h0[i] < h)
                thin_.push_back({pts[i], h0[i]});
    }
    if (thin_.empty())
        return;
    for (const auto& t : thin_)
        h_min_ = std::min(h_min_, t.h0);
    thin_tree_.reserve(2 * thin_.size() / 8 + 2);
    build_thin(0, static_cast<std::uint32_t>(thin_.size()));
}

std::int32_t SizeField::build_thin(std::uint32_t begin, std::uint32_t end) {
    ThinNode nd{{}, 1e300, begin, end};
    for (std::uint32_t i = begin; i < end; ++i) {
        nd.box.add(thin_[i].p);
        nd.h0_min = std::min(nd.h0_min, thin_[i].h0);
    }
    const auto id = static_cast<std::int32_t>(thin_tree_.size());
    thin_tree_.push_back(nd);
    if (end - begin > 8) {
        // Split at the median of the longest side (nth_element: deterministic for equal input).
        const Vec3 sz = nd.box.size();
        const int axis = sz.x >= sz.y && sz.x >= sz.z ? 0 : (sz.y >= sz.z ? 1 : 2);
        const std::uint32_t mid = begin + (end - begin) / 2;
        auto coord = [axis](const Thin& t) {
            return axis == 0 ? t.p.x : (axis == 1 ? t.p.y : t.p.z);
        };
        std::nth_element(thin_.begin() + begin, thin_.begin() + mid, thin_.begin() + end,
                         [&](const Thin& a, const Thin& b) { return coord(a) < coord(b); });
        const std::int32_t l = build_thin(begin, mid);
        const std::int32_t r = build_thin(mid, end);
        thin_tree_[static_cast<std::size_t>(id)].left = l;
        thin_tree_[static_cast<std::size_t>(id)].right = r;
    }
    return id;
}

void SizeField::query_thin(std::int32_t node, const Vec3& x, double& hx) const {
    const ThinNode& nd = thin_tree_[static_cast<std::size_t>(node)];
    const Vec3 q = geometry::vmin(geometry::vmax(x, nd.box.lo), nd.box.hi);
    if (nd.h0_min + s_.thickness_rate * norm(x - q) >= hx)
        return;
    if (nd.left < 0) {
        for (std::uint32_t i = nd.begin; i < nd.end; ++i)
            hx = std::min(hx, thin_[i].h0 + s_.thickness_rate * norm(x - thin_[i].p));
        return;
    }
    // The nearer child first, so the farther one is more often pruned.
    const ThinNode& l = thin_tree_[static_cast<std::size_t>(nd.left)];
    const Vec3 ql = geometry::vmin(geometry::vmax(x, l.box.lo), l.box.hi);
    const ThinNode& r = thin_tree_[static_cast<std::size_t>(nd.right)];
    const Vec3 qr = geometry::vmin(geometry::vmax(x, r.box.lo), r.box.hi);
    const bool left_first = norm2(x - ql) <= norm2(x - qr);
    query_thin(left_first ? nd.left : nd.right, x, hx);
    query_thin(left_first ? nd.right : nd.left, x, hx);
}

double SizeField::operator()(const Vec3& x) const {
    double hx = s_.h;
    if (graded_) {
        double best = 1e300;
        for (const Vec3& p : pts_)
            best = std::min(best, norm2(p - x));
        hx = s_.at(pts_.empty() ? 1e300 : std::sqrt(best));
    }
    for (const auto& c : curved_)
        hx = std::min(hx, c.h0 + s_.curvature_rate * std::abs(c.atom.value(x)));
    if (!thin_tree_.empty())
        query_thin(0, x, hx);
    return hx;
}

void NodeSet::compact(const std::vector<std::uint8_t>& keep) {
    std::size_t o = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
        if (keep[i]) {
            x[o] = x[i];
            kind[o] = kind[i];
            entity[o] = entity[i];
            frozen[o] = frozen[i];
            ++o;
        }
    x.resize(o);
    kind.resize(o);
    entity.resize(o);
    frozen.resize(o);
}

CellList::CellList(const std::vector<Vec3>& x, double cell) : x_(&x), cell_(cell) {
    geometry::Aabb bb;
    for (const Vec3& p : x)
        bb.add(p);
    if (bb.empty())
        bb = {{0, 0, 0}, {0, 0, 0}};
    lo_ = bb.lo;
    const Vec3 sz = bb.size();
    const double maxcells = 6e7;
    auto dim = [&](double s) {
        return std::max(1, static_cast<int>(std::min(std::floor(s / cell) + 1, maxcells)));
    };
    nx_ = dim(sz.x);
    ny_ = dim(sz.y);
    nz_ = dim(sz.z);
    const std::size_t nc = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) *
                           static_cast<std::size_t>(nz_);
    start_.assign(nc + 1, 0);
    std::vector<std::int64_t> cell_of(x.size());
    int i = 0, j = 0, k = 0;
    for (std::size_t n = 0; n < x.size(); ++n) {
        cell_of[n] = index(x[n], i, j, k);
        ++start_[static_cast<std::size_t>(cell_of[n]) + 1];
    }
    for (std::size_t c = 0; c < nc; ++c)
        start_[c + 1] += start_[c];
    items_.resize(x.size());
    std::vector<std::int32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t n = 0; n < x.size(); ++n)
        items_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[n])]++)] =
            static_cast<std::int32_t>(n);
}

std::int64_t CellList::index(const Vec3& p, int& i, int& j, int& k) const {
    auto c = [&](double v, double lo, int n) {
        return std::clamp(static_cast<int>(std::floor((v - lo) / cell_)), 0, n - 1);
    };
    i = c(p.x, lo_.x, nx_);
    j = c(p.y, lo_.y, ny_);
    k = c(p.z, lo_.z, nz_);
    return (static_cast<std::int64_t>(k) * ny_ + j) * nx_ + i;
}

double pair_force(double s, double cutoff) {
    if (s >= cutoff)
        return 0.0;
    const double s4 = s * s * s * s;
    return (1.0 - s4) * std::exp(-s4);
}

NodeSet place_nodes(const Domain& d, const PlacementOptions& opt) {
    const double h = opt.sizing.h;
    const geometry::Aabb bb = d.bounds();
    const Vec3 sz = bb.size();
    const double smallest = std::min(sz.x, std::min(sz.y, sz.z));
    if (!(h > 0))
        throw std::invalid_argument("mesh size must be > 0, got " + std::to_string(h));
    const SizeField sf(d, opt.sizing);
    // Thickness-refined: the finest size is what must fit.
    if ((opt.sizing.thickness > 0 ? sf.h_min() : h) > 0.5 * smallest)
        throw std::invalid_argument("mesh size " + std::to_string(h) +
                                    " m is larger than half the object's smallest extent (" +
                                    std::to_string(smallest) + " m)");
    const bool graded = opt.sizing.h_max > h;
    const bool curved = sf.refined();
    auto hloc = [&](const Vec3& x) { return sf.varies() ? sf(x) : h; };

    NodeSet nodes;
    HashGrid taken(std::max(h, opt.sizing.h_max) * opt.surface_spacing);
    // Corners: fixed.
    for (const Vec3& p : d.corners()) {
        nodes.add(p, NodeKind::corner, -1, true);
        taken.add(p);
    }
    // Structured cylinder shells (opt-in): their rims are filled here.
    std::vector<std::uint8_t> curve_done(d.curves().size(), 0);
    HashGrid shell(opt.lattice_ratio * h);
    const bool shells = !opt.shell_rings.empty();
    if (shells && sf.varies())
        throw std::invalid_argument("the cylinder shell (shell_rings) needs a uniform size: it "
                                    "cannot be combined with grading or curvature sizing");
    std::vector<ShellPatch> patches;
    if (shells)
        patches = add_cylinder_shells(d, opt, nodes, taken, shell, curve_done);
    // Curves: equal arc length at the local spacing.
    for (std::size_t ci = 0; ci < d.curves().size(); ++ci) {
        const auto& c = d.curves()[ci];
        if (curve_done[ci])
            continue;
        // Curvature-refined: the finest spacing along the curve (a rim of a refined hole).
        double hc = hloc(c.points.front());
        if (curved)
            for (const Vec3& p : c.points)
                hc = std::min(hc, hloc(p));
        const double hs = opt.surface_spacing * hc;
        const auto nseg = std::max<long>(c.closed ? 3 : 1, std::lround(c.length / hs));
        const long first = c.closed ? 0 : 1;
        for (long k = first; k < nseg; ++k) {
            Vec3 p = point_at_arclength(c, c.length * static_cast<double>(k) /
                                               static_cast<double>(nseg));
            d.project_to_curve(p, static_cast<int>(ci));
            if (taken.any_within(p, 0.5 * hs))
                continue;
            nodes.add(p, NodeKind::curve, static_cast<std::int32_t>(ci));
            taken.add(p);
        }
    }
    // Surfaces: greedy Poisson-disk sample of projected grid points, in a seeded random order.
    SplitMix rng{opt.seed};
    for (std::size_t b = 0; b < d.bodies().size(); ++b) {
        const auto& shape = *d.bodies()[b].shape;
        // Candidate grid at half the (finest) surface spacing.
        const double g = 0.5 * opt.surface_spacing * (curved ? sf.h_min() : h);
        const auto slabs = detail::lattice_slabs(
            shape.bounds().grown(g), g, 0.0, false, [&](const Vec3& x) -> std::optional<Vec3> {
                if (std::abs(shape.sdf(x)) > g)
                    return std::nullopt;
                const Vec3 p = shape.project(x, 6);
                if (std::abs(shape.sdf(p)) > 1e-7 * h)
                    return std::nullopt;
                for (std::size_t o = 0; o < d.bodies().size(); ++o)
                    if (o != b && d.bodies()[o].shape->sdf(p) < -1e-6 * h)
                        return std::nullopt;
                return p;
            });
        std::vector<Vec3> cand;
        for (const auto& sl : slabs)
            cand.insert(cand.end(), sl.begin(), sl.end());
        for (std::size_t i = cand.size(); i > 1; --i)
            std::swap(cand[i - 1], cand[rng.next() % i]);
        for (const Vec3& p : cand) {
            const double r = 0.85 * opt.surface_spacing * hloc(p);
            if (taken.any_within(p, r) ||
                std::any_of(patches.begin(), patches.end(),
                            [&](const ShellPatch& sp) { return sp.holds(p, 1e-6 * h); }))
                continue;
            nodes.add(p, NodeKind::surface, static_cast<std::int32_t>(b));
            taken.add(p);
        }
    }
    // Interior: BCC lattice (uniform) or its greedy thinning to the local spacing (graded); or
    // a close-packed lattice (opt-in; not graded), which curvature or thickness sizing thins as
    // the BCC one where h(x) < h.
    const double a = opt.lattice_ratio * h;
    const auto keep_interior = [&](const Vec3& x) {
        int b = 0;
        return d.sdf(x) < 0 && d.boundary_distance(x, b) > opt.surface_gap * hloc(x) &&
               !(shells && shell.any_within(x, 0.7 * a));
    };
    if (opt.lattice != Lattice::bcc && graded)
        throw std::invalid_argument("the a15 and c15 lattices cannot be combined with grading "
                                    "(only with a uniform, curvature or thickness size)");
    // lattice_shift s moves the lattice's origin by s - 1 cells (the same lattice as + s); the
    // box it fills grows by a cell at the top, so it still covers bb.
    const double cell = close_packed_edge(opt.lattice, a);
    geometry::Aabb lb = bb;
    const auto shift = [&](double& lo, double& hi, double sh) {
        if (sh > 0) {
            lo -= (1.0 - sh) * cell;
            hi += cell;
        }
    };
    shift(lb.lo.x, lb.hi.x, opt.lattice_shift.x);
    shift(lb.lo.y, lb.hi.y, opt.lattice_shift.y);
    shift(lb.lo.z, lb.hi.z, opt.lattice_shift.z);
    std::vector<std::vector<Vec3>> slabs =
        detail::lattice_points(lb, a, opt.lattice, keep_interior);
    if (curved) {
        // Exclusion radius of the greedy thinning / local h. Measured on a block with a rod of
        // r = 0.15 m in a hole, h = 0.1, fraction 0.25, rate 0.3 (Q mean / min): 0.8 gave
        // 0.772 / 0.522, 0.7 0.824 / 0.607, 0.6 0.862 / 0.687, 0.5 0.860 / 0.687 (too few
        // nodes leave the relaxation stretched; a random sequential packing of exclusion
        // radius rho holds ~0.73 / rho^3 nodes, the BCC lattice 2 / h^3: rho ~ 0.71 h).
        constexpr double kFineThinning = 0.6;
        // Curvature-refined: the BCC lattice at h stays where h(x) = h; where the size is
        // finer, a BCC lattice at the finest size is thinned greedily to the local spacing (the
        // coarse nodes are taken first, so the fine ones keep their distance from them).
        for (auto& sl : slabs)
            std::erase_if(sl, [&](const Vec3& p) { return hloc(p) < h; });
        const auto fine = detail::bcc_slabs(bb, opt.lattice_ratio * sf.h_min(), [&](const Vec3& x) {
            const double hx = hloc(x);
            int b = 0;
            return hx < h && d.sdf(x) < 0 && d.boundary_distance(x, b) > opt.surface_gap * hx;
        });
        for (const auto& sl : slabs)
            for (const Vec3& p : sl)
                taken.add(p);
        std::vector<Vec3> kept;
        for (const auto& sl : fine)
            for (const Vec3& p : sl) {
                if (taken.any_within(p, kFineThinning * hloc(p)))
                    continue;
                taken.add(p);
                kept.push_back(p);
            }
        slabs.push_back(std::move(kept));
    }
    std::size_t interior = static_cast<std::size_t>(
        std::count(nodes.kind.begin(), nodes.kind.end(), NodeKind::interior)); // shell layers
    for (const auto& sl : slabs)
        for (const Vec3& p : sl) {
            if (graded && !curved) {
                const double r = 0.8 * hloc(p);
                if (taken.any_within(p, std::min(r, std::max(h, opt.sizing.h_max))))
                    continue;
                taken.add(p);
            }
            nodes.add(p, NodeKind::interior, -1);
            ++interior;
        }
    if (interior == 0)
        throw std::invalid_argument("mesh size " + std::to_string(h) +
                                    " m leaves no interior node: the size is too large for the "
                                    "object");
    log::debug("placed {} nodes ({} interior)", nodes.size(), interior);
    return nodes;
}

RelaxStats relax_nodes(const Domain& d, NodeSet& nodes, const Sizing& sizing,
                       const RelaxOptions& opt, const std::vector<double>* r0_per_node) {
    RelaxStats st;
    const std::size_t n = nodes.size();
    const SizeField sf(d, sizing);
    std::vector<double> r0(n, opt.r0_ratio * sizing.h);
    // Interior nodes deep inside stay at their lattice positions.
    std::vector<std::uint8_t> fixed(n);
#pragma omp parallel for
    for (std::size_t i = 0; i < n; ++i) {
        if (r0_per_node)
            r0[i] = (*r0_per_node)[i];
        else if (sf.varies())
            r0[i] = opt.r0_ratio * sf(nodes.x[i]);
        fixed[i] = nodes.frozen[i] != 0 || (nodes.kind[i] == NodeKind::interior &&
                                            d.sdf(nodes.x[i]) < -opt.free_depth * r0[i]);
    }
    const double rmax = *std::max_element(r0.begin(), r0.end());
    // A pair interacts nearer than cutoff (r0_i + r0_j) / 2, so node i looks as far as
    // cutoff (r0_i + rmax) / 2. With a thickness-refined size (down to h/20) the cells are
    // smaller than that range (at least rmax / 4), so the fine nodes do not scan the coarse
    // range's many fine neighbours (the thin-walled cup of the mesher README: relax 31 s ->
    // 13 s). Otherwise one cell of rmax, as before (the same sums in the same order): on the
    // curvature-graded reactor (h/2 at the holes) the small cells saved 15 % of the relaxation
    // and, by the changed order of the sums alone, took its Q min from 0.679 to 0.602.
    const double cell_r0 = sf.thickness_refined() && !r0_per_node
                               ? std::max(*std::min_element(r0.begin(), r0.end()), 0.25 * rmax)
                               : rmax;
    std::vector<Vec3> v(n), f(n);
    std::vector<double> clear(n, 0.0); // see the interior-node constraint below
    for (st.steps = 0; st.steps < opt.max_steps; ++st.steps) {
        const CellList cl(nodes.x, opt.cutoff * cell_r0);
        // Forces: each node sums its own neighbours in cell order (deterministic).
#pragma omp parallel for schedule(static) if (n > 20000)
        for (std::size_t i = 0; i < n; ++i) {
            if (fixed[i]) {
                f[i] = {};
                continue;
            }
            Vec3 fi{};
            const Vec3 xi = nodes.x[i];
            cl.for_neighbours(xi, opt.cutoff * 0.5 * (r0[i] + rmax), [&](std::int32_t j) {
                if (static_cast<std::size_t>(j) == i)
                    return;
                const Vec3 dx = xi - nodes.x[static_cast<std::size_t>(j)];
                const double r = norm(dx);
                const double rr = 0.5 * (r0[i] + r0[static_cast<std::size_t>(j)]);
                if (r <= 0 || r >= opt.cutoff * rr)
                    return;
                fi += dx * (rr * pair_force(r / rr, opt.cutoff) / r);
            });
            f[i] = fi;
        }
        double max_move = 0;
#pragma omp parallel for schedule(static) reduction(max : max_move) if (n > 20000)
        for (std::size_t i = 0; i < n; ++i) {
            if (fixed[i])
                continue;
            Vec3 fi = f[i];
            const Vec3 xi = nodes.x[i];
            const NodeKind k = nodes.kind[i];
            Vec3 nrm{};
            if (k == NodeKind::surface) {
                nrm = d.surface_normal(xi, nodes.entity[i]);
                fi -= dot(fi, nrm) * nrm;
            } else if (k == NodeKind::curve) {
                const auto& c = d.curves()[static_cast<std::size_t>(nodes.entity[i])];
                const Vec3 t = geometry::normalized(cross(c.a.gradient(xi), c.b.gradient(xi)));
                fi = dot(fi, t) * t;
            }
            // m v' + K v = f (m = 1), semi-implicit in the damping term.
            v[i] = (v[i] + opt.dt * fi) * (1.0 / (1.0 + opt.dt * opt.damping));
            Vec3 dx = opt.dt * v[i];
            const double lim = 0.1 * r0[i];
            const double dn = norm(dx);
            if (dn > lim) {
                dx *= lim / dn;
                v[i] *= lim / dn;
            }
            Vec3 y = xi + dx;
            if (k == NodeKind::surface) {
                // The tangential move leaves y about |dx|^2 / (2 R) off the surface: one Newton
                // step along the normal at xi, then full projections only while still off.
                const auto& shape = *d.bodies()[static_cast<std::size_t>(nodes.entity[i])].shape;
                y -= shape.sdf(y) * nrm;
                if (std::abs(shape.sdf(y)) > 1e-9 * r0[i])
                    y = d.project_to_surface(y, nodes.entity[i]);
            } else if (k == NodeKind::curve) {
                if (!d.project_to_curve(y, nodes.entity[i]))
                    y = xi;
            } else {
                // Interior nodes stay a gap away from every body boundary (interfaces included),
                // pushed back along the normal on the side they are on. `clear[i]` is a lower
                // bound of the node's boundary distance (distance minus the moves since it was
                // evaluated), so far nodes skip the signed-distance evaluations.
                const double gap = opt.interior_gap * r0[i];
                clear[i] -= norm(y - xi);
                if (clear[i] < gap) {
                    int b = 0;
                    const double dist = d.boundary_distance(y, b);
                    clear[i] = dist;
                    if (dist < gap) {
                        const double side =
                            d.bodies()[static_cast<std::size_t>(b)].shape->sdf(y) < 0 ? -1.0 : 1.0;
                        y += (side * (gap - dist)) * d.surface_normal(y, b);
                        v[i] = {};
                        clear[i] = 0; // re-evaluated next step
                    }
                }
            }
            max_move = std::max(max_move, norm(y - xi) / r0[i]);
            nodes.x[i] = y;
        }
        st.last_max_move = max_move;
        if (max_move < opt.tolerance)
            break;
    }
    // Density control: drop nodes closer than merge_ratio r0 to an earlier kept node (constrained
    // nodes come first in the set, so an interior node yields to a surface node).
    {
        const CellList cl(nodes.x, cell_r0);
        std::vector<std::uint8_t> keep(n, 1);
        for (std::size_t i = 0; i < n; ++i) {
            if (nodes.kind[i] == NodeKind::corner)
                continue;
            cl.for_neighbours(nodes.x[i], opt.merge_ratio * r0[i], [&](std::int32_t j) {
                if (static_cast<std::size_t>(j) < i && keep[static_cast<std::size_t>(j)])
                    keep[i] = 0;
            });
            st.removed += keep[i] == 0;
        }
        nodes.compact(keep);
    }
    log::debug("relaxation: {} steps, last max move {:.2e} r0, {} nodes removed", st.steps,
               st.last_max_move, st.removed);
    return st;
}

} // namespace r3d::mesher
