#pragma once
// Element quality and the mesh quality report.
//
// Quality of a tetrahedron is the radius ratio Q = 3 r_in / R_circ (1 for the regular
// tetrahedron, 0 for a degenerate one; BCC lattice tets have 3/sqrt(10) = 0.9487). Meshes are
// compared lexicographically on their sorted quality vectors: the worse mesh is the one with the
// worse worst element, then the next, and so on (lex_better).
#include "r3d/geometry/vec3.hpp"
#include "r3d/mesher/tet_grid.hpp"

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace r3d::mesher {

using geometry::Vec3;

/// Signed volume (m^3), positive when (b-a, c-a, d-a) is right-handed.
double signed_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
/// Radius ratio 3 r_in / R_circ, in [0, 1]; negative (-Q) for an inverted tet.
double radius_ratio(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
/// The radius ratio (as radius_ratio) and its gradient with respect to each corner's position,
/// in closed form: Q = 3 (6V)^2 / (S |n|), S the total face area and n = |u|^2 v x w +
/// |v|^2 w x u + |w|^2 u x v (u, v, w the edges from a; the circumradius is |n| / (12 V)).
/// Degenerate tets give 0 and a zero gradient.
double radius_ratio_gradient(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                             Vec3 grad[4]);
/// The smallest of the six dihedral angles (degrees).
double min_dihedral_deg(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
/// Both the smallest and the largest dihedral angle (degrees).
void dihedral_range_deg(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, double& lo,
                        double& hi);

/// Q of every tet of the grid.
std::vector<double> tet_qualities(const TetGrid& g);

/// True when `candidate` is lexicographically better than `current`: after sorting both
/// ascending, the first differing entry is larger in `candidate`; equal vectors are not better.
/// Both vectors are sorted in place.
bool lex_better(std::vector<double>& candidate, std::vector<double>& current);

struct QualityReport {
    std::size_t tets = 0, nodes = 0;
    double q_mean = 0, q_min = 0, q_p01 = 0, q_p05 = 0, q_median = 0;
    double frac_below_0_3 = 0, frac_below_0_5 = 0;
    double min_dihedral_deg = 0, max_dihedral_deg = 0;
    double volume = 0;                                  ///< meshed volume (m^3)
    double vol_min = 0, vol_max = 0, vol_cv = 0;        ///< volume uniformity: extremes, std/mean
    std::optional<double> exact_volume;                 ///< of the scene's solid, when known
    std::size_t inverted = 0;                           ///< tets with negative volume
    std::vector<std::pair<int, double>> region_volumes; ///< (region, m^3), ascending region
    std::vector<std::size_t> histogram; ///< 20 bins of Q, bin 0 = [0.95, 1], best first
};

QualityReport quality_report(const TetGrid& g);
/// One JSON object with the fields of the issue (tets, nodes, q_mean, q_min, q_p01, ...).
std::string to_json(const QualityReport& r);
/// A human-readable table.
std::string to_text(const QualityReport& r);

} // namespace r3d::mesher
