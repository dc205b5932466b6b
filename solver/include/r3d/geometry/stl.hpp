#pragma once
// A closed triangulated surface (STL, ASCII or binary) as a solid: signed distance by the closest
// triangle (bounding-volume hierarchy) with the sign from angle-weighted pseudo-normals (Baerentzen
// & Aanaes 2005), which is exact for a closed, consistently oriented, manifold surface. Refused,
// with a message that counts the offenders and locates the first: fewer than 4 triangles, zero-area
// triangles (repeated or collinear vertices), an open surface (an edge used by one triangle) or a
// non-manifold edge (used by more than two), and a surface that intersects itself (two triangles
// meeting anywhere but in the vertices and edges they share; exact predicates, pairs found through
// the bounding-volume hierarchy). Sharp edges of an STL surface are not extracted as features (no
// atoms): nodes are placed on the surface only.
#include "r3d/geometry/shape.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace r3d::geometry {

struct TriangleSoup {
    std::vector<Vec3> vertices;
    std::vector<int> triangles; ///< 3 per triangle, indices into vertices
};

/// Reads an STL file (ASCII "solid ..." or binary) and welds coincident vertices.
TriangleSoup read_stl(const std::string& path);
/// Writes an ASCII STL.
void write_stl(const std::string& path, const TriangleSoup& soup);
/// A closed surface as a solid; throws std::runtime_error for any of the defects above.
ShapePtr make_stl_solid(TriangleSoup soup, const std::string& name);
ShapePtr load_stl(const std::string& path);
/// The pairs of triangles of a closed, manifold surface that intersect anywhere but in the
/// vertices and edges they share (the test make_stl_solid refuses by), and in `first` where the
/// first pair meets; throws std::runtime_error for the other defects above.
std::size_t self_intersections(TriangleSoup soup, Vec3* first = nullptr);
/// The undirected edge (a, b) of two vertex indices (>= 0) as one key: min << 32 | max.
std::int64_t edge_key(int a, int b);
/// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5); `region`
/// is 0 for the face, 1..3 for edges ab, bc, ca, 4..6 for vertices a, b, c.
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, int& region);

} // namespace r3d::geometry
