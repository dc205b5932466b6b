#pragma once
// Node placement by the dynamic method (the paper's section 4, steps 2-5).
//
// 1. Corners are placed and fixed; feature curves get nodes at equal arc length, surfaces get a
//    greedy Poisson-disk sample of projected grid points; the interior is filled from a
//    body-centred-cubic (BCC) lattice over the majorizing box, nodes outside the object or closer
//    than `surface_gap` spacings to its boundary removed.
// 2. The nodes are particles with a finite-range pair force, repulsive nearer and attractive
//    farther than the equilibrium distance r0 = h(x), zero beyond 1.5 r0 (Bossen & Heckbert's
//    f(s) = (1 - s^4) exp(-s^4), s = r / r0, scaled by r0), integrated with damping
//        m x'' + K x' = sum_j f(|x_i - x_j|)
//    (semi-implicit Euler, m = 1) until the largest displacement per step falls below
//    `tolerance` r0. Surface nodes move in the tangent plane of their body and are projected back
//    onto it, curve nodes move along their curve, corners do not move; interior nodes deeper
//    than `free_depth` spacings keep their lattice positions (a perfect BCC core is already an
//    equilibrium; relaxing it buys nothing and lets it drift toward poorer packings).
// 3. Density control: nodes closer than `merge_ratio` r0 to an earlier node are removed, and the
//    pass is repeated (mesher.cpp also inserts nodes where the Delaunay cells are too large).
// Neighbour search is by cell lists; forces are summed per node in a fixed order, so the result
// is bitwise identical for any number of OpenMP threads and depends only on `seed`.
#include "r3d/mesher/domain.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <string_view>
#include <vector>

namespace r3d::mesher {

enum class NodeKind : std::uint8_t { interior, surface, curve, corner };

/// The nodes as struct-of-arrays: position, kind, and the entity a constrained node lives on
/// (surface: body index; curve: curve index; corner, interior: -1).
struct NodeSet {
    std::vector<Vec3> x;
    std::vector<NodeKind> kind;
    std::vector<std::int32_t> entity;
    std::vector<std::uint8_t> frozen; ///< 1: does not move during relaxation

    std::size_t size() const { return x.size(); }
    void add(const Vec3& p, NodeKind k, std::int32_t e, bool fz = false) {
        x.push_back(p);
        kind.push_back(k);
        entity.push_back(e);
        frozen.push_back(fz ? 1 : 0);
    }
    /// Keeps the nodes with keep[i] != 0, in order.
    void compact(const std::vector<std::uint8_t>& keep);
};

/// Target node spacing h(x) (m): uniform, or graded by the distance to the nearest feature curve
/// h = min(h_max, h_min + grading * distance); optionally refined on tightly curved surfaces
/// (see `curvature`).
struct Sizing {
    double h = 0.1;       ///< uniform spacing, or h_min when graded
    double h_max = 0.0;   ///< > h: graded
    double grading = 0.0; ///< dh/ddistance
    /// > 0: curvature-graded. On every cylinder or sphere atom of radius r of the bodies (the
    /// hole and rod surfaces, known exactly) the spacing is at most curvature * r, growing back
    /// at `curvature_rate` (dh/ddistance) with the distance to that (unbounded) atom:
    /// h(x) = min(h_graded(x), min_atoms(curvature * r + curvature_rate * |atom(x)|)). Atoms with
    /// curvature * r >= h (large radii) do not refine.
    double curvature = 0.0;
    double curvature_rate = 0.3;
    /// > 0: thickness-graded, `thickness` spacings across every thin wall, rod or gap. At each
    /// point p of a surface sample (spacing 0.4 h) a ray is cast along the inward normal through
    /// the body, and one along the outward normal through the empty space; where it leaves the
    /// body (re-enters the object) at a distance t < thickness * h through a surface facing
    /// back (normals more than 150 degrees apart, so a box's own edges do not count), the
    /// spacing is at most max(thickness_min, t / thickness), growing back at `thickness_rate`
    /// with the distance to p. thickness_min = 0: h / 4.
    double thickness = 0.0;
    double thickness_rate = 0.3;
    double thickness_min = 0.0;
    double at(double feature_distance) const {
        return h_max > h ? std::min(h_max, h + grading * feature_distance) : h;
    }
};

/// The sizing evaluated at a point: feature-distance grading and curvature refinement.
class SizeField {
public:
    SizeField(const Domain& d, const Sizing& s);
    /// h(x) (m).
    double operator()(const Vec3& x) const;
    /// The smallest spacing anywhere (the refined atoms' curvature * r, the thin parts'
    /// t / thickness, else h).
    double h_min() const { return h_min_; }
    /// Varies in space (graded, curvature- or thickness-refined).
    bool varies() const { return graded_ || refined(); }
    /// Finer than h somewhere (curvature or thickness).
    bool refined() const { return !curved_.empty() || !thin_.empty(); }
    bool thickness_refined() const { return !thin_.empty(); }
    /// The thin-part samples (point, spacing there), for reports and tests.
    struct Thin {
        Vec3 p;
        double h0; ///< max(thickness_min, t / thickness)
    };
    const std::vector<Thin>& thin_samples() const { return thin_; }

private:
    struct Curved {
        geometry::Atom atom;
        double h0; ///< curvature * r
    };
    void add_thin_parts(const Domain& d);
    Sizing s_;
    bool graded_ = false;
    std::vector<Vec3> pts_; ///< feature-curve subsample (graded sizes)
    std::vector<Curved> curved_;
    std::vector<Thin> thin_;
    /// A kd-tree over thin_ (reordered by it): each node's box and smallest h0 bound the
    /// spacing its samples can give, so a query visits only the ones that can lower it.
    struct ThinNode {
        geometry::Aabb box;
        double h0_min;
        std::uint32_t begin, end; ///< thin_[begin, end)
        std::int32_t left = -1, right = -1;
    };
    std::int32_t build_thin(std::uint32_t begin, std::uint32_t end);
    void query_thin(std::int32_t node, const Vec3& x, double& hx) const;
    std::vector<ThinNode> thin_tree_;
    double h_min_ = 0.0;
};

/// The interior lattice. bcc: the body-centred cubic lattice of edge a (every
/// Delaunay tet Q = 3/sqrt(10) = 0.9487). a15 and c15: two tetrahedrally close-packed
/// crystal structures (the Cr3Si / beta-W type and the MgCu2 Laves phase), whose Delaunay
/// tets are all nearly regular (Q 0.9487 / 0.9737 / 0.9875 for a15, 0.9724 / 0.9794 / 1 for
/// c15), laid at the node density that gives BCC's tet count (their 5.75 and 17/3 tets per
/// node against BCC's 6). Not with a graded size; with curvature or thickness sizing the lattice
/// stays where h(x) = h and the finer parts get the thinned fine BCC lattice as before.
enum class Lattice { bcc, a15, c15 };

struct PlacementOptions {
    Sizing sizing;
    Lattice lattice = Lattice::bcc;
    /// The interior lattice moved by this fraction of its cell edge along x, y, z (each in
    /// [0, 1); zero: the lattice as it always was, BCC's first node a/2 and a close-packed
    /// cell's corner c/4 in from the bounding box's low corner).
    Vec3 lattice_shift{0, 0, 0};
    double lattice_ratio = 1.0;   ///< BCC cube edge / h
    double surface_gap = 0.6;     ///< interior lattice nodes kept this many h from the boundary
    double surface_spacing = 0.8; ///< surface and curve node spacing / h
    std::uint64_t seed = 1;       ///< order of the greedy surface sample
    /// Structured cylinder shells (opt-in; empty: off). On every lateral patch of a cylinder
    /// atom between two planar rims of one body (an exterior boundary, not an interface), the
    /// nodes are laid in rings: ring j (0: the surface) holds shell_rings[j] nodes, rings are
    /// `shell_depth` a / sqrt(2) apart toward the material, in planes `shell_axial` a / sqrt(2)
    /// apart between the rims, and each ring is turned by half its step from its neighbours in
    /// radius and in axis: the (110) layers of a BCC lattice of edge a = lattice_ratio h, bent
    /// round the axis. The rims take the end planes' surface rings, the caps their other rings
    /// (interior nodes where there is no cap); the turn counts planes along all patches of one
    /// cylinder. Shell nodes stay frozen during the relaxation. The same counts serve every
    /// patch; shell_rings[0] is the surface ring. place_nodes refuses a varying size.
    std::vector<int> shell_rings{};
    double shell_depth = 0.96;
    double shell_axial = 1.0;
};

struct RelaxOptions {
    int max_steps = 100;
    double dt = 0.2;           ///< time step (units with m = 1, forces in r0)
    double damping = 4.0;      ///< K
    double tolerance = 2e-3;   ///< stop when max |dx| per step < tolerance r0
    double cutoff = 1.5;       ///< force range / r0
    double free_depth = 3.0;   ///< interior nodes deeper than this (in h) stay fixed
    double interior_gap = 0.5; ///< interior nodes are kept this many h inside the boundary
    double merge_ratio = 0.55; ///< density control: remove nodes closer than this r0
    /// r0 / h. 0.92 makes the BCC lattice (h = cube edge) force-free under pair_force: the
    /// virial 8 f(0.866 a/r0) 0.866 + 6 f(a/r0) vanishes at a/r0 = 1.09.
    double r0_ratio = 0.92;
};

struct RelaxStats {
    int steps = 0;
    double last_max_move = 0.0; ///< / r0
    std::size_t removed = 0;
};

/// The fractional offsets of one cubic cell of lattice l (bcc: 2, a15: 8, c15: 24 nodes).
std::vector<Vec3> close_packed_basis(Lattice l);
/// The lattice named "bcc", "a15" or "c15" (scene field and CLI option); nullopt otherwise.
std::optional<Lattice> lattice_from_name(std::string_view name);
/// The cell edge of lattice l with the tet count of a BCC lattice of edge a.
double close_packed_edge(Lattice l, double a);

/// Step 1: initial nodes. Throws std::invalid_argument when h is not positive or so large that no
/// interior node fits (the message names both).
NodeSet place_nodes(const Domain& d, const PlacementOptions& opt);

/// Step 2-3: the dynamic method in place; `r0` is the local equilibrium distance per node.
/// `r0_per_node`, when given, overrides the sizing (one equilibrium distance per node, m).
RelaxStats relax_nodes(const Domain& d, NodeSet& nodes, const Sizing& sizing,
                       const RelaxOptions& opt, const std::vector<double>* r0_per_node = nullptr);

/// The pair force of the dynamic method, in units of r0 (positive = repulsive), s = r / r0.
double pair_force(double s, double cutoff);

/// For each node, the indices of other nodes within `radius` (cell lists).
class CellList {
public:
    CellList(const std::vector<Vec3>& x, double cell);
    /// Calls f(j) for every node j (p's own node included) with |x_j - p| < radius <= cell.
    template <class F>
    void for_neighbours(const Vec3& p, double radius, F&& f) const;
    double cell() const { return cell_; }

private:
    std::int64_t index(const Vec3& p, int& i, int& j, int& k) const;
    const std::vector<Vec3>* x_;
    double cell_;
    Vec3 lo_;
    int nx_ = 1, ny_ = 1, nz_ = 1;
    std::vector<std::int32_t> start_, items_;
};

template <class F>
void CellList::for_neighbours(const Vec3& p, double radius, F&& f) const {
    int ci = 0, cj = 0, ck = 0;
    index(p, ci, cj, ck);
    const double r2 = radius * radius;
    // Cells within the radius (one each way when it is at most a cell).
    const int m = std::max(1, static_cast<int>(std::ceil(radius / cell_)));
    for (int k = std::max(ck - m, 0); k <= std::min(ck + m, nz_ - 1); ++k)
        for (int j = std::max(cj - m, 0); j <= std::min(cj + m, ny_ - 1); ++j)
            for (int i = std::max(ci - m, 0); i <= std::min(ci + m, nx_ - 1); ++i) {
                const std::size_t c = (static_cast<std::size_t>(k) * static_cast<std::size_t>(ny_) +
                                       static_cast<std::size_t>(j)) *
                                          static_cast<std::size_t>(nx_) +
                                      static_cast<std::size_t>(i);
                for (std::int32_t s = start_[c]; s < start_[c + 1]; ++s) {
                    const std::int32_t n = items_[static_cast<std::size_t>(s)];
                    if (geometry::norm2((*x_)[static_cast<std::size_t>(n)] - p) < r2)
                        f(n);
                }
            }
}

} // namespace r3d::mesher
