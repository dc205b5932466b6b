#pragma once
// Solid shapes by signed distance (negative inside, metres): the primitives box, cylinder, sphere,
// cone (frustum) and half-space with exact signed distances, and CSG union / intersection /
// difference of them (min / max / max(a, -b): the zero set is exact, the distance a bound).
//
// Every primitive also lists its boundary as "atoms": unbounded analytic surfaces (planes,
// infinite cylinders, spheres, cones). A sharp feature of any CSG result -- the rim circles of a
// cylinder, the edges of a box, the circle where a hole meets a cap -- is where two atoms meet
// on the composite surface (features.hpp finds them), and a corner is where three meet.
//
//   auto body = make_difference(make_cylinder({0,0,0}, {0,0,5}, 1.0),
//                               {make_cylinder({0.5,0,-1}, {0.5,0,6}, 0.1)});
//   double d = body->sdf({0,0,2.5});   // -1 (inside, 1 m from the surface)
#include "r3d/geometry/vec3.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace r3d::geometry {

/// An unbounded analytic surface with a signed distance (exact near the surface; negative on the
/// side of the solid it bounds) and its gradient (the unit outward normal on the surface).
struct Atom {
    enum class Kind { plane, cylinder, sphere, cone };
    Kind kind = Kind::plane;
    Vec3 p;         ///< plane: a point on it; cylinder: on the axis; sphere: centre; cone: apex
    Vec3 n;         ///< plane: unit outward normal; cylinder, cone: unit axis (cone opens along +n)
    double r = 0.0; ///< cylinder, sphere: radius (m)
    double sin_a = 0;    ///< cone: sine of the half angle
    double cos_a = 1;    ///< cone: cosine of the half angle
    bool inward = false; ///< the solid lies outside this surface (flips the sign)

    double value(const Vec3& x) const;
    Vec3 gradient(const Vec3& x) const;
};

class Shape {
public:
    virtual ~Shape() = default;
    /// Signed distance to the boundary (m): < 0 inside, > 0 outside.
    virtual double sdf(const Vec3& x) const = 0;
    /// A box containing the solid (infinite components for a half-space).
    virtual Aabb bounds() const = 0;
    /// Appends the unbounded surfaces that carry this solid's boundary.
    virtual void collect_atoms(std::vector<Atom>& out) const = 0;
    /// The exact volume (m^3) where it is known in closed form (primitives).
    virtual std::optional<double> exact_volume() const { return std::nullopt; }
    /// Unit outward normal by central differences of sdf (step `eps`, m).
    Vec3 gradient(const Vec3& x, double eps = 1e-7) const;
    /// Newton projection onto the zero set: x - sdf(x) grad(x), `iters` times (an STL solid
    /// returns its exact nearest surface point instead).
    virtual Vec3 project(Vec3 x, int iters = 4) const;
};
using ShapePtr = std::shared_ptr<const Shape>;

/// Axis-aligned box [lo, hi].
ShapePtr make_box(const Vec3& lo, const Vec3& hi);
/// Solid cylinder of radius r between the centres of its end discs `a` and `b`.
ShapePtr make_cylinder(const Vec3& a, const Vec3& b, double r);
ShapePtr make_sphere(const Vec3& c, double r);
/// Cone frustum between the centres `a` (radius ra) and `b` (radius rb); rb = 0 for a full cone.
ShapePtr make_cone(const Vec3& a, const Vec3& b, double ra, double rb);
/// The half-space {x : (x - p) . n <= 0}; n is its outward normal.
ShapePtr make_half_space(const Vec3& p, const Vec3& n);

ShapePtr make_union(std::vector<ShapePtr> parts);
ShapePtr make_intersection(std::vector<ShapePtr> parts);
/// a minus the union of `cut`.
ShapePtr make_difference(ShapePtr a, std::vector<ShapePtr> cut);

/// The solid rotated by `angle` (radians, right-handed) about the axis through `c` along `axis`.
ShapePtr make_rotated(ShapePtr s, const Vec3& c, const Vec3& axis, double angle);

/// Volume of {sdf < 0} by midpoint integration on a grid of about `cells` cells, with a linear
/// partial-volume weight clamp(1/2 - sdf/h) per cell (m^3; error ~1e-4 relative for 8e6 cells).
/// A bounding box thinner along an axis than cubes of its volume's side gets boxes, at least 8
/// across each axis (a box-shaped solid is then high by ~1.6 %: its edges); a flat one has 0.
double estimate_volume(const Shape& s, double cells = 8e6);

} // namespace r3d::geometry
