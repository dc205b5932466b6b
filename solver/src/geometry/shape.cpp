// Primitives with exact signed distances, CSG combinations, atoms (see shape.hpp).
#include "r3d/geometry/shape.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace r3d::geometry {

namespace {

constexpr double kHuge = 1e300;

double clampd(double v, double lo, double hi) {
    return std::min(std::max(v, lo), hi);
}

/// A unit vector orthogonal to u.
Vec3 any_orthogonal(const Vec3& u) {
    const Vec3 t = std::abs(u.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    return normalized(cross(u, t));
}

void require(bool ok, const char* what) {
    if (!ok)
        throw std::invalid_argument(what);
}

class Box final : public Shape {
public:
    Box(const Vec3& lo, const Vec3& hi) : lo_(lo), hi_(hi) {
        require(hi.x > lo.x && hi.y > lo.y && hi.z > lo.z, "box: max must exceed min in x, y, z");
    }
    double sdf(const Vec3& x) const override {
        const Vec3 c = 0.5 * (lo_ + hi_);
        const Vec3 h = 0.5 * (hi_ - lo_);
        const Vec3 q{std::abs(x.x - c.x) - h.x, std::abs(x.y - c.y) - h.y,
                     std::abs(x.z - c.z) - h.z};
        const Vec3 qp = vmax(q, {0, 0, 0});
        return norm(qp) + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0);
    }
    Aabb bounds() const override { return {lo_, hi_}; }
    void collect_atoms(std::vector<Atom>& out) const override {
        const Vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        for (const auto& a : axes) {
            out.push_back({Atom::Kind::plane, hi_, a});
            out.push_back({Atom::Kind::plane, lo_, -a});
        }
    }
    std::optional<double> exact_volume() const override {
        const Vec3 s = hi_ - lo_;
        return s.x * s.y * s.z;
    }

private:
    Vec3 lo_, hi_;
};

class Cylinder final : public Shape {
public:
    Cylinder(const Vec3& a, const Vec3& b, double r) : a_(a), b_(b), r_(r) {
        require(r > 0, "cylinder: radius must be > 0");
        len_ = norm(b - a);
        require(len_ > 0, "cylinder: the two end centres coincide");
        u_ = (b - a) * (1.0 / len_);
    }
    double sdf(const Vec3& x) const override {
        const Vec3 m = 0.5 * (a_ + b_);
        const double t = dot(x - m, u_);
        const double rho = norm(x - m - t * u_);
        const double dr = rho - r_;
        const double dz = std::abs(t) - 0.5 * len_;
        const double ox = std::max(dr, 0.0), oz = std::max(dz, 0.0);
        return std::sqrt(ox * ox + oz * oz) + std::min(std::max(dr, dz), 0.0);
    }
    Aabb bounds() const override {
        // Exact box of a cylinder: the disc extent along each axis is r * sqrt(1 - u_i^2).
        const Vec3 e{r_ * std::sqrt(std::max(0.0, 1 - u_.x * u_.x)),
                     r_ * std::sqrt(std::max(0.0, 1 - u_.y * u_.y)),
                     r_ * std::sqrt(std::max(0.0, 1 - u_.z * u_.z))};
        Aabb bb;
        bb.add(a_ - e);
        bb.add(a_ + e);
        bb.add(b_ - e);
        bb.add(b_ + e);
        return bb;
    }
    void collect_atoms(std::vector<Atom>& out) const override {
        out.push_back({Atom::Kind::cylinder, a_, u_, r_});
        out.push_back({Atom::Kind::plane, b_, u_});
        out.push_back({Atom::Kind::plane, a_, -u_});
    }
    std::optional<double> exact_volume() const override {
        return std::numbers::pi * r_ * r_ * len_;
    }

private:
    Vec3 a_, b_, u_;
    double r_ = 0, len_ = 0;
};

class Sphere final : public Shape {
public:
    Sphere(const Vec3& c, double r) : c_(c), r_(r) { require(r > 0, "sphere: radius must be > 0"); }
    double sdf(const Vec3& x) const override { return norm(x - c_) - r_; }
    Aabb bounds() const override { return {c_ - Vec3{r_, r_, r_}, c_ + Vec3{r_, r_, r_}}; }
    void collect_atoms(std::vector<Atom>& out) const override {
        out.push_back({Atom::Kind::sphere, c_, {0, 0, 1}, r_});
    }
    std::optional<double> exact_volume() const override {
        return 4.0 / 3.0 * std::numbers::pi * r_ * r_ * r_;
    }

private:
    Vec3 c_;
    double r_ = 0;
};

/// Frustum; exact distance after I. Quilez' capped cone in the (radial, axial) half plane.
class Cone final : public Shape {
public:
    Cone(const Vec3& a, const Vec3& b, double ra, double rb) : a_(a), b_(b), ra_(ra), rb_(rb) {
        require(ra >= 0 && rb >= 0 && ra + rb > 0, "cone: radii must be >= 0 and not both zero");
        len_ = norm(b - a);
        require(len_ > 0, "cone: the two end centres coincide");
        u_ = (b - a) * (1.0 / len_);
    }
    double sdf(const Vec3& x) const override {
        const double h = 0.5 * len_;
        const Vec3 m = 0.5 * (a_ + b_);
        const double qy = dot(x - m, u_);
        const double qx = norm(x - m - qy * u_);
        const double k1x = rb_, k1y = h;
        const double k2x = rb_ - ra_, k2y = 2 * h;
        const double cax = qx - std::min(qx, qy < 0 ? ra_ : rb_);
        const double cay = std::abs(qy) - h;
        const double tt =
            clampd(((k1x - qx) * k2x + (k1y - qy) * k2y) / (k2x * k2x + k2y * k2y), 0, 1);
        const double cbx = qx - k1x + k2x * tt;
        const double cby = qy - k1y + k2y * tt;
        const double s = (cbx < 0 && cay < 0) ? -1.0 : 1.0;
        return s * std::sqrt(std::min(cax * cax + cay * cay, cbx * cbx + cby * cby));
    }
    Aabb bounds() const override {
        const double r = std::max(ra_, rb_);
        Aabb bb;
        bb.add(a_ - Vec3{r, r, r});
        bb.add(a_ + Vec3{r, r, r});
        bb.add(b_ - Vec3{r, r, r});
        bb.add(b_ + Vec3{r, r, r});
        return bb;
    }
    void collect_atoms(std::vector<Atom>& out) const override {
        if (ra_ == rb_) {
            out.push_back({Atom::Kind::cylinder, a_, u_, ra_});
        } else {
            // Apex where the radius, linear in the axial coordinate, reaches zero.
            const double s_apex = ra_ / (ra_ - rb_) * len_; // from a along u
            const Vec3 apex = a_ + s_apex * u_;
            const Vec3 n = ra_ > rb_ ? -u_ : u_;
            const double slant = std::hypot(ra_ - rb_, len_);
            Atom c{Atom::Kind::cone, apex, n};
            c.sin_a = std::abs(ra_ - rb_) / slant;
            c.cos_a = len_ / slant;
            out.push_back(c);
        }
        if (rb_ > 0)
            out.push_back({Atom::Kind::plane, b_, u_});
        if (ra_ > 0)
            out.push_back({Atom::Kind::plane, a_, -u_});
    }
    std::optional<double> exact_volume() const override {
        return std::numbers::pi * len_ / 3.0 * (ra_ * ra_ + ra_ * rb_ + rb_ * rb_);
    }

private:
    Vec3 a_, b_, u_;
    double ra_ = 0, rb_ = 0, len_ = 0;
};

class HalfSpace final : public Shape {
public:
    HalfSpace(const Vec3& p, const Vec3& n) : p_(p), n_(normalized(n)) {
        require(norm(n) > 0, "half_space: the normal must not be zero");
    }
    double sdf(const Vec3& x) const override { return dot(x - p_, n_); }
    Aabb bounds() const override { return {{-kHuge, -kHuge, -kHuge}, {kHuge, kHuge, kHuge}}; }
    void collect_atoms(std::vector<Atom>& out) const override {
        out.push_back({Atom::Kind::plane, p_, n_});
    }

private:
    Vec3 p_, n_;
};

enum class Op { unite, intersect, subtract };

class Csg final : public Shape {
public:
    Csg(Op op, std::vector<ShapePtr> parts) : op_(op), parts_(std::move(parts)) {
        require(!parts_.empty(), "CSG: an operation needs at least one operand");
        for (const auto& p : parts_) {
            require(p != nullptr, "CSG: null operand");
            boxes_.push_back(p->bounds());
        }
    }
    double sdf(const Vec3& x) const override {
        double d = parts_[0]->sdf(x);
        for (std::size_t i = 1; i < parts_.size(); ++i) {
            // Culling by bounding box: outside its box (only there) an operand's signed distance is
            // at least the distance to the box, so it cannot change a min (union) or max(d, -di)
            // (difference) once that bound passes d; the result is unchanged.
            if (op_ != Op::intersect) {
                const double lb = box_distance(boxes_[i], x);
                if (lb > 0 && ((op_ == Op::unite && lb >= d) || (op_ == Op::subtract && lb >= -d)))
                    continue;
            }
            const double di = parts_[i]->sdf(x);
            switch (op_) {
            case Op::unite:
                d = std::min(d, di);
                break;
            case Op::intersect:
                d = std::max(d, di);
                break;
            case Op::subtract:
                d = std::max(d, -di);
                break;
            }
        }
        return d;
    }
    Aabb bounds() const override {
        Aabb bb = parts_[0]->bounds();
        for (std::size_t i = 1; i < parts_.size(); ++i) {
            if (op_ == Op::unite)
                bb.add(parts_[i]->bounds());
            else if (op_ == Op::intersect)
                bb = intersect(bb, parts_[i]->bounds());
        }
        return bb;
    }
    void collect_atoms(std::vector<Atom>& out) const override {
        for (std::size_t i = 0; i < parts_.size(); ++i) {
            const std::size_t first = out.size();
            parts_[i]->collect_atoms(out);
            if (op_ == Op::subtract && i > 0)
                for (std::size_t k = first; k < out.size(); ++k)
                    out[k].inward = !out[k].inward;
        }
    }

private:
    /// Distance from x to the box (0 inside it).
    static double box_distance(const Aabb& b, const Vec3& x) {
        const double dx = std::max({b.lo.x - x.x, 0.0, x.x - b.hi.x});
        const double dy = std::max({b.lo.y - x.y, 0.0, x.y - b.hi.y});
        const double dz = std::max({b.lo.z - x.z, 0.0, x.z - b.hi.z});
        return std::sqrt(dx * dx + dy * dy + dz * dz);
    }
    Op op_;
    std::vector<ShapePtr> parts_;
    std::vector<Aabb> boxes_;
};

/// Rodrigues rotation about a unit axis.
struct Rotation {
    Vec3 c, k;
    double cs = 1, sn = 0;
    Vec3 vec(const Vec3& v, double sgn) const {
        const double s = sgn * sn;
        return cs * v + s * cross(k, v) + (1 - cs) * dot(k, v) * k;
    }
    Vec3 point(const Vec3& x, double sgn) const { return c + vec(x - c, sgn); }
};

class Rotated final : public Shape {
public:
    Rotated(ShapePtr s, const Vec3& c, const Vec3& axis, double angle) : s_(std::move(s)) {
        require(s_ != nullptr, "rotate: null shape");
        require(norm(axis) > 0, "rotate: the axis must not be zero");
        rot_ = {c, normalized(axis), std::cos(angle), std::sin(angle)};
    }
    double sdf(const Vec3& x) const override { return s_->sdf(rot_.point(x, -1.0)); }
    Aabb bounds() const override {
        const Aabb b = s_->bounds();
        Aabb out;
        for (int i = 0; i < 8; ++i)
            out.add(rot_.point(
                {(i & 1) ? b.hi.x : b.lo.x, (i & 2) ? b.hi.y : b.lo.y, (i & 4) ? b.hi.z : b.lo.z},
                1.0));
        return out;
    }
    void collect_atoms(std::vector<Atom>& out) const override {
        const std::size_t first = out.size();
        s_->collect_atoms(out);
        for (std::size_t k = first; k < out.size(); ++k) {
            out[k].p = rot_.point(out[k].p, 1.0);
            out[k].n = rot_.vec(out[k].n, 1.0);
        }
    }
    std::optional<double> exact_volume() const override { return s_->exact_volume(); }

private:
    ShapePtr s_;
    Rotation rot_;
};

} // namespace

double Atom::value(const Vec3& x) const {
    double d = 0;
    switch (kind) {
    case Kind::plane:
        d = dot(x - p, n);
        break;
    case Kind::sphere:
        d = norm(x - p) - r;
        break;
    case Kind::cylinder: {
        const Vec3 v = x - p;
        d = norm(v - dot(v, n) * n) - r;
        break;
    }
    case Kind::cone: {
        const Vec3 v = x - p;
        const double t = dot(v, n);
        d = norm(v - t * n) * cos_a - t * sin_a;
        break;
    }
    }
    return inward ? -d : d;
}

Vec3 Atom::gradient(const Vec3& x) const {
    Vec3 g;
    switch (kind) {
    case Kind::plane:
        g = n;
        break;
    case Kind::sphere:
        g = normalized(x - p);
        break;
    case Kind::cylinder: {
        const Vec3 v = x - p;
        g = normalized(v - dot(v, n) * n);
        break;
    }
    case Kind::cone: {
        const Vec3 v = x - p;
        const Vec3 radial = v - dot(v, n) * n;
        const Vec3 er = norm(radial) > 0 ? normalized(radial) : any_orthogonal(n);
        g = cos_a * er - sin_a * n;
        break;
    }
    }
    return inward ? -g : g;
}

Vec3 Shape::gradient(const Vec3& x, double eps) const {
    const Vec3 g{sdf(x + Vec3{eps, 0, 0}) - sdf(x - Vec3{eps, 0, 0}),
                 sdf(x + Vec3{0, eps, 0}) - sdf(x - Vec3{0, eps, 0}),
                 sdf(x + Vec3{0, 0, eps}) - sdf(x - Vec3{0, 0, eps})};
    return normalized(g);
}

Vec3 Shape::project(Vec3 x, int iters) const {
    for (int i = 0; i < iters; ++i) {
        const double d = sdf(x);
        if (std::abs(d) < 1e-14)
            break;
        x -= d * gradient(x);
    }
    return x;
}

ShapePtr make_box(const Vec3& lo, const Vec3& hi) {
    return std::make_shared<Box>(lo, hi);
}
ShapePtr make_cylinder(const Vec3& a, const Vec3& b, double r) {
    return std::make_shared<Cylinder>(a, b, r);
}
ShapePtr make_sphere(const Vec3& c, double r) {
    return std::make_shared<Sphere>(c, r);
}
ShapePtr make_cone(const Vec3& a, const Vec3& b, double ra, double rb) {
    return std::make_shared<Cone>(a, b, ra, rb);
}
ShapePtr make_half_space(const Vec3& p, const Vec3& n) {
    return std::make_shared<HalfSpace>(p, n);
}
ShapePtr make_union(std::vector<ShapePtr> parts) {
    return parts.size() == 1 ? parts[0] : std::make_shared<Csg>(Op::unite, std::move(parts));
}
ShapePtr make_intersection(std::vector<ShapePtr> parts) {
    return parts.size() == 1 ? parts[0] : std::make_shared<Csg>(Op::intersect, std::move(parts));
}
ShapePtr make_difference(ShapePtr a, std::vector<ShapePtr> cut) {
    cut.insert(cut.begin(), std::move(a));
    return std::make_shared<Csg>(Op::subtract, std::move(cut));
}

ShapePtr make_rotated(ShapePtr s, const Vec3& c, const Vec3& axis, double angle) {
    return std::make_shared<Rotated>(std::move(s), c, axis, angle);
}

double estimate_volume(const Shape& s, double cells) {
    const Aabb bb = s.bounds();
    if (bb.empty())
        return 0.0;
    const Vec3 sz = bb.size();
    if (sz.x > 1e200 || sz.y > 1e200 || sz.z > 1e200)
        throw std::invalid_argument("estimate_volume: the shape is unbounded");
    if (!(sz.x > 0 && sz.y > 0 && sz.z > 0))
        return 0.0; // flat: no volume (and no cube side to weight by)
    // Cubes of side h, one more per axis than the box needs (centres from lo to past hi).
    const double hc = std::cbrt(sz.x * sz.y * sz.z / cells);
    std::array<double, 3> e{sz.x, sz.y, sz.z}, step{hc, hc, hc}, count{};
    for (std::size_t a = 0; a < 3; ++a)
        count[a] = std::ceil(e[a] / hc) + 1; // in doubles: an extreme box would overflow a long
    if (std::min({e[0], e[1], e[2]}) < hc || count[0] * count[1] * count[2] > 8 * cells) {
        // A box thinner than a cube along an axis: two layers of cubes would count it up to
        // twice (a 1 x 1 x 0.001 m plate at 2e4 cells: +85 %), and a very thin one would need
        // far more cubes than `cells` (a 1e12 m sliver of 0.01 m: 2e11). Boxes instead, at
        // least 8 across every axis, the rest of the count spread over the longer axes, each
        // axis divided exactly.
        std::array<int, 3> order{0, 1, 2};
        std::sort(order.begin(), order.end(), [&](int x, int y) { return e[x] < e[y]; });
        double left = cells, prod = sz.x * sz.y * sz.z;
        for (int m = 3, k = 0; k < 3; ++k, --m) {
            const int a = order[static_cast<std::size_t>(k)];
            const double side = std::pow(prod / left, 1.0 / m);
            const double na = std::max(8.0, std::round(e[a] / side));
            step[a] = e[a] / na;
            count[a] = na + 1;
            left = std::max(1.0, left / na);
            prod /= e[a];
        }
    }
    std::array<long, 3> n{};
    for (std::size_t a = 0; a < 3; ++a)
        n[a] = static_cast<long>(count[a]);
    const double h = std::min({step[0], step[1], step[2]}); // the partial-volume width
    std::vector<double> slab(static_cast<std::size_t>(n[2]), 0.0);
    const Vec3 o = bb.lo - Vec3{0.5 * step[0], 0.5 * step[1], 0.5 * step[2]};
#pragma omp parallel for schedule(dynamic)
    for (long k = 0; k < n[2]; ++k) {
        double sum = 0;
        for (long j = 0; j < n[1]; ++j)
            for (long i = 0; i < n[0]; ++i) {
                const Vec3 x = o + Vec3{(static_cast<double>(i) + 0.5) * step[0],
                                        (static_cast<double>(j) + 0.5) * step[1],
                                        (static_cast<double>(k) + 0.5) * step[2]};
                sum += clampd(0.5 - s.sdf(x) / h, 0.0, 1.0);
            }
        slab[static_cast<std::size_t>(k)] = sum;
    }
    double total = 0;
    for (double v : slab)
        total += v;
    return total * step[0] * step[1] * step[2];
}

} // namespace r3d::geometry
