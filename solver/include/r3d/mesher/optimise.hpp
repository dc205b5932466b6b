#pragma once
// Global optimisation by local transformations that only ever improve quality (the paper's step 7).
//
// Each transformation replaces a small set of tets (a cavity) by another set filling the same
// cavity and is accepted only if the new local quality vector is lexicographically better than
// the old one (quality.hpp: worst element first, then the next, ...):
//   - edge removal: an interior edge with a closed ring of n = 3..7 tets is removed and its ring
//     polygon retriangulated by dynamic programming for the best worst tet (n = 3 is the 3-2 flip,
//     n = 4 the 4-4 flip), after Shewchuk, "Two discrete optimization algorithms for the
//     topological improvement of tetrahedral meshes" (2002);
//   - the 2-3 flip of an interior face;
//   - edge split: a node at the (projected) midpoint of a bad tet's longest edge, every tet of the
//     edge's star cut in two (only where NodeConstraints::split allows: the mesher's own meshes);
//   - edge collapse: one end of a bad tet's edge merged into the other (boundary nodes only along
//     the boundary, where the hook allows);
//   - node smoothing: a node moves to the mean of its ball's "ideal" positions (the apex of a
//     regular tet over each opposite face) or to the mean of its neighbours, or a fraction of
//     either; constrained nodes are projected back onto their surface or curve; fixed nodes stay.
// Tets of different regions are never mixed, so interfaces stay conforming; boundary faces are
// flipped only where its two faces are nearly coplanar (a boundary edge's open ring is closed by
// the new edge), so the boundary stays on the surface and feature edges stay. Where the caller
// can judge boundary faces against the true surface (NodeConstraints::face_defects), no move,
// collapse, split or boundary edge removal may add a face that is off it or folded over.
#include "r3d/mesher/tet_grid.hpp"

#include <cstdint>
#include <functional>
#include <vector>

namespace r3d::mesher {

using geometry::Vec3;

/// How a node may move: free (interior), constrained (moved by `project`), or fixed.
enum class NodeMobility : std::uint8_t { free, constrained, fixed };

struct NodeConstraints {
    std::vector<NodeMobility> mobility; ///< one per node
    /// Moves x onto node i's entity; returns false if it cannot (the move is then rejected).
    std::function<bool(std::size_t i, Vec3& x)> project;
    /// Optional: a node `id` at x (the midpoint of edge a-b on entry) is about to be inserted;
    /// the hook chooses its entity (so that `project(id, ...)` works from then on), moves x onto
    /// it and sets its mobility, or returns false to refuse. Empty: no edge splits.
    std::function<bool(std::size_t a, std::size_t b, std::size_t id, Vec3& x, NodeMobility& m)>
        split;
    /// Optional: may constrained node b be collapsed onto its neighbour a along a boundary edge
    /// (a on b's surface)? Empty: only free nodes are collapsed.
    std::function<bool(std::size_t b, std::size_t a)> collapse;
    /// Optional: may free node i, whose tets are of region `region`, go to y? Every move of a
    /// free node (smoothing, joint ascent, a midpoint collapse, a new split node) asks it, so
    /// that the mesher's interior nodes stay inside their body and no tet comes to span an
    /// interface. Empty: anywhere.
    std::function<bool(std::size_t i, std::int32_t region, const Vec3& y)> admissible;
    /// Optional: the defects of a boundary face with corners a, b, c (outward normal by the
    /// right-hand rule) against the object's surface, as bits: kOffSurface (pulled across a
    /// feature edge, off the surface), kFacingIn (folded over); 0: none. When set, no change of
    /// the boundary adds a defect: a move of constrained nodes (smoothing, joint ascent) none to
    /// any face of their balls, a collapse or a boundary edge's removal none to the count of
    /// either kind among the faces it replaces, a boundary edge's split none to the count of
    /// faces off the surface. Empty: no test.
    std::function<unsigned(const Vec3& a, const Vec3& b, const Vec3& c)> face_defects;
    static constexpr unsigned kOffSurface = 1, kFacingIn = 2;
    /// Optional (empty: no test): the feature curve of each node, -1 for nodes on none. A move
    /// of a curve node (smoothing, joint ascent) may not carry it past a node of the same curve
    /// among its neighbours' neighbours: where the triangulation lacks the curve's edge between
    /// two of its nodes, no tet inverts when one slides past the other, and the boundary folds.
    /// Split nodes between two nodes of one curve are taken to be on it.
    std::vector<std::int32_t> curve;
};

struct OptimiseOptions {
    int passes = 6;
    double flip_below = 0.75;  ///< try flips on tets with Q below this
    double smooth_below = 0.9; ///< smooth nodes of tets with Q below this
    bool smoothing = true;
    /// Gradient ascent on a ball's worst tet only while it is below this Q (the ascent trades
    /// the ball's other tets for its worst one, which lowers the mean).
    double gradient_below = 0.75;
    /// A smoothing move whose ball keeps its worst tet at or above this Q before and after is
    /// accepted when it raises the ball's mean (such a ball cannot hold the mesh's worst
    /// elements); 1 = the pure lexicographic rule.
    double mean_above = 0.85;
    /// After the passes: up to polish_passes smoothing passes with mean_above lowered to this
    /// (off when not below mean_above). Generated meshes use 0.75 (generation_optimise_options).
    double polish_mean_above = 1.0;
    int polish_passes = 4;
    /// Last, up to this many steps of the global mean polish (0: off): limited-memory BFGS
    /// ascent of the sum of Q over all movable nodes at once (constrained ones along their
    /// entities), no tet going below min(the mesh's Q min, mean_polish_floor), tets under
    /// mean_polish_floor + 0.005 penalised; no topology change. Node-by-node smoothing leaves
    /// the collective moves that this finds.
    int mean_polish_iterations = 0;
    double mean_polish_floor = 0.75;
    /// Tets below this Q that no flip improves get their longest edge split (if the hook allows).
    double split_below = 0.6;
    /// Tets below collapse_below (and flip_below) that no flip improves may lose a node: one end
    /// of one of their edges is collapsed onto the other.
    bool collapse = true;
    double collapse_below = 0.75;
    /// If no collapse with the kept node in place is better, also try it moved to the edge's
    /// midpoint (projected onto its entity), judged on both balls.
    bool collapse_midpoint = true;
    bool flips = true;
    /// Also remove boundary edges whose two boundary faces are coplanar within 15 degrees (the
    /// surface 2-2 flip generalised: the open ring is closed by the new boundary edge).
    bool boundary_flips = true;
};

struct OptimiseStats {
    std::size_t flips23 = 0, edge_removals = 0, smoothed = 0, splits = 0, collapses = 0,
                joint_moves = 0;
    int polish_passes = 0;
    int mean_polish_steps = 0;
    /// Old index of every node of the optimised grid when collapses dropped nodes; else empty.
    std::vector<std::int32_t> node_origin;
    int passes = 0;
    double q_min_before = 0, q_min_after = 0, q_mean_before = 0, q_mean_after = 0;
};

/// Improves `g` in place (tets may be renumbered; nodes are appended by edge splits and dropped by
/// collapses, see OptimiseStats::node_origin).
/// Requires positively oriented tets.
OptimiseStats optimise(TetGrid& g, const NodeConstraints& c, const OptimiseOptions& opt);

/// The global mean polish alone (OptimiseOptions::mean_polish_iterations) on g, whose topology
/// it keeps; returns the number of steps taken. c as for optimise (split and collapse unused).
int mean_polish(TetGrid& g, const NodeConstraints& c, int iterations, double floor);

/// Per node of g, its neighbours along feature edges: boundary edges (of the boundary faces bf,
/// three node indices each) whose two faces meet at more than 25 degrees.
std::vector<std::vector<std::int32_t>> feature_edge_neighbours(const TetGrid& g,
                                                               const std::vector<std::int32_t>& bf);
/// Constraints for a mesh from another generator: nodes on its boundary are fixed unless all
/// their boundary faces are coplanar (they then slide in that plane) or, if `surface` is given,
/// their faces' normals are all within 25 degrees of their mean (a smooth curved part: they
/// slide on the surface, `surface` moving a point onto it, false if it cannot); interior nodes
/// are free. Nodes on feature edges (rims) stay fixed.
NodeConstraints boundary_constraints(const TetGrid& g, std::function<bool(Vec3&)> surface = {});

/// Faces used by exactly one tet, as node triples (outward orientation), and the boundary flag
/// of every node.
std::vector<std::int32_t> boundary_faces(const TetGrid& g);

} // namespace r3d::mesher
