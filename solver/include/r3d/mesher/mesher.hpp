#pragma once
// The mesher pipeline (the paper's section 4, steps 1-7) for a Domain of one or more bodies:
//   place nodes (nodes.hpp) -> dynamic relaxation -> CGAL Delaunay (delaunay.hpp) -> remove cells
//   outside the object -> density control (insert nodes in oversized cells, relax again,
//   re-triangulate) -> interface conformity (Steiner nodes where a cell edge joins interior nodes
//   of two bodies, re-triangulate) -> peel flat boundary slivers -> region labels -> boundary and
//   interface checks -> local optimisation (optimise.hpp).
//
//   Domain d({{"bar", 1, make_cylinder({0,0,0}, {0,0,5}, 1.0)}}, {});
//   MeshOptions o;  o.size = size_for_tets(5 * M_PI, 50000);
//   MeshResult r = mesh_domain(d, o);   // r.grid: nodes, tets, region labels
#include "r3d/mesher/domain.hpp"
#include "r3d/mesher/nodes.hpp"
#include "r3d/mesher/optimise.hpp"
#include "r3d/mesher/tet_grid.hpp"

#include <string>
#include <vector>

namespace r3d::mesher {

/// The optimiser's settings for generated meshes: after the passes, smoothing passes whose mean
/// rule opens at 0.75, the Q below which the worst-tet ascent works (see the mesher README for
/// the figures). `mesh improve` keeps OptimiseOptions' own defaults.
inline OptimiseOptions generation_optimise_options() {
    OptimiseOptions o;
    o.polish_mean_above = 0.75;
    return o;
}

struct MeshOptions {
    double size = 0.0; ///< node spacing h (m); required > 0
    PlacementOptions place;
    RelaxOptions relax;
    OptimiseOptions optimise = generation_optimise_options();
    bool optimise_enabled = true;
    double peel_below = 0.25;   ///< peel boundary tets with all nodes on the surface below this Q
    double insert_above = 1.25; ///< insert a node in cells whose circumradius exceeds this h
    /// At most this many rounds of the boundary repair after the Delaunay stage (edges of more
    /// than two boundary faces, faces off the surface; see mesher.cpp repair_boundary). 0: off.
    int repair_rounds = 4;
    /// Opt-in: this many ODT smoothing steps after the first relaxation and triangulation, each
    /// followed by a re-triangulation (interior nodes to the volume-weighted mean of their cells'
    /// circumcentres; with `odt_surface` surface nodes too, projected back). 0: off.
    int odt_iterations = 0;
    bool odt_surface = false;
};

/// The node spacing that gives about `tets` tets in `volume` (m^3) for a BCC-like interior:
/// 12 tets per cube of edge a, a = h * lattice_ratio.
double size_for_tets(double volume, double tets, double lattice_ratio = 1.0);

struct MeshStats {
    std::size_t nodes_placed = 0, nodes_inserted = 0, nodes_removed = 0;
    int relax_steps = 0;
    std::size_t delaunay_cells = 0, outside_cells = 0, peeled = 0;
    std::size_t boundary_faces = 0;
    std::size_t boundary_faces_off_surface = 0;  ///< boundary faces not on the object's surface
    std::size_t boundary_edges_nonmanifold = 0;  ///< boundary edges of more than two boundary faces
    std::size_t boundary_self_intersections = 0; ///< pairs of boundary faces that intersect
    std::size_t interface_crossings = 0;         ///< tets with nodes strictly inside two bodies
    std::size_t interface_nodes = 0;             ///< Steiner nodes added to conform interfaces
    int repair_rounds = 0; ///< rounds of the Delaunay stage's boundary repair that were kept
    OptimiseStats optimise;
    double t_place = 0, t_relax = 0, t_delaunay = 0, t_cleanup = 0, t_optimise = 0,
           t_total = 0; ///< s
};

struct MeshResult {
    TetGrid grid;
    std::vector<NodeKind> kind; ///< per node
    MeshStats stats;
};

/// Throws std::invalid_argument (bad size) or std::runtime_error (a meshing step failed).
MeshResult mesh_domain(const Domain& d, const MeshOptions& opt);

struct ImproveOptions {
    bool redistribute = true; ///< relax interior nodes and re-triangulate (one region only)
    bool lattice = true;      ///< also try a BCC interior with the input's interior node count
    bool resample = true;     ///< also try the boundary re-sampled (features, surface, BCC)
    /// A re-triangulated candidate must keep the input's volume within this fraction (its
    /// boundary faces are chords of the input's, which are chords of the true surface: measured
    /// -1.1 % on gmsh's 5k cylinder, -0.3 % at 50k) and its node count within node_tolerance.
    /// When the input optimised in place is beyond it and no re-triangulated candidate meets
    /// it, those changing the volume by no more than the in-place one are eligible instead.
    double volume_tolerance = 0.02;
    double node_tolerance = 0.10;
    /// After the choice, move the boundary nodes on smooth parts from the input's facets onto
    /// the smooth surface through the input's boundary nodes (cubic PN triangles from its
    /// normals; `--lift`): the volume lost to the facets' chords is won back.
    bool lift = false;
    /// The interior lattice of candidates (c) and (d) (`--lattice`; nodes.hpp Lattice). An input
    /// that fills a vanishing part of its bounding box keeps BCC (only its lattice is built near
    /// the input's tetrahedra).
    Lattice interior_lattice = Lattice::bcc;
    RelaxOptions relax;
    OptimiseOptions optimise;
};

/// `reactor3d mesh improve`: the same treatment for a mesh from another generator. Its boundary
/// faces become a closed surface (an STL solid, the geometry); candidates: (a) the input itself;
/// (b) its interior nodes redistributed by the dynamic method (equilibrium distance per node =
/// the mean length of its edges in the input) and (c) replaced by a BCC lattice with as many
/// nodes, both with the input's boundary nodes, relaxed and re-triangulated by Delaunay; (d) the
/// boundary re-sampled as the mesher samples a CSG object (feature polylines where faces meet at
/// more than 25 degrees, a Poisson-disk surface sample, a BCC interior) at the input's node
/// count, relaxed and re-triangulated. All are optimised (boundary nodes sliding on the input's
/// surface, rim nodes along their polyline, planar ones in their plane, corners fixed); the
/// lexicographically best of the eligible ones (see volume_tolerance) is kept.
MeshResult improve_mesh(const TetGrid& in, const ImproveOptions& opt);

/// Boundary faces with a node off the surface or whose centroid lies farther than
/// max(tol, 0.2 x its longest edge) from the object's surface (a chord of a curved surface lies
/// e^2 / (8 R) off it), boundary edges shared by more than two boundary faces (a non-manifold
/// boundary), pairs of boundary faces that intersect (overlapping tets; counted when the
/// boundary is manifold), and tets with nodes strictly inside two different bodies (a
/// non-conforming interface).
void check_mesh(const Domain& d, const TetGrid& g, const std::vector<NodeKind>& kind, double tol,
                MeshStats& st);

} // namespace r3d::mesher
