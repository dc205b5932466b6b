#pragma once
// Discrete particles (spheres) made from failed elements, and their dynamics.
//
// Leap-frog like the nodes: positions at t^n, velocities at t^{n-1/2}. One step (dt from t^n):
//   F_i = sum_j F_ij (contact law of contact/particle_contact.hpp with x^n, v^{n-1/2}) + walls;
//   v^{n+1/2} = v^{n-1/2} + dt_avg F/m;  x^{n+1} = x^n + dt v^{n+1/2}.
// Pair search (step): Verlet lists. Each particle lists the particles within r_i + r_j + skin of
// it (the grid below with cells 2 r_max + 2 skin); the lists are rebuilt only when some listed
// particle has moved more than skin/2 since, when the particles were replaced, when a new
// particle is larger than the build's r_max, or when many were inserted since. Between builds a
// particle without a list (added by a conversion, or fast before) is inserted at the next step:
// the pairs within r_k + r_j + 1.5 skin at that moment, so a pair left out can never touch before
// the next build. Fast particles (faster than v_cut: the 99th percentile of the speeds at the
// build, kept within 0.01 ... 0.05 r_max per step; a few ejected at km/s would otherwise set the
// skin and the rebuilds) are in no list; their pairs are searched in the grid every step.
// Skin = clamp(20 v_max dt, 0.1 r_max, r_max) over the listed particles.
// Every particle sums its pair forces in increasing partner index, whichever list or search
// found the pair (the pairs its own list lacks arrive as extras, merged in order), so the forces
// depend on the state only: a restart, the thread count, the rebuild schedule and which
// particles are listed give the same bits.
// Face search: a uniform grid of cells of edge 2 r_max over the particles' bounding box,
// filled by a counting sort (stable, O(N)), the particle data gathered in cell order; each
// particle gathers the forces of the particles in its 27 neighbour cells (9 contiguous row
// ranges). When the bounding box is too large for a dense grid (a few particles flying far
// away), a sparse grid instead: cells of the same edge on a global origin, the bulk's cells (the
// 0.5-99.5 % quantile box) a dense z-fastest array and the others hashed into 2^k >= 2 N_out
// buckets (collisions filtered by comparing the cell key); each particle visits its 27 cells in
// a fixed order and each cell's particles in index order, so its force is summed in the same
// order as with a hash of all cells. The grid is built once per state (the face search and the
// face-radius limits of a conversion share it). F_ij = -F_ji bit for bit (see dem_force).
// Kinetic energy K = 1/2 sum m v.v of the stored velocities; the work of the contact forces is
// booked per particle as m dv . (v_old + v_new)/2, so K - W changes only by round-off and W is
// what the contacts exchanged (after the last contact ends: minus the dissipated energy).
#include "r3d/contact/particle_contact.hpp"
#include "r3d/contact/rigid_wall.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace r3d::time {

struct ParticleState {
    std::vector<double> x, y, z;    ///< position at t^n, m
    std::vector<double> vx, vy, vz; ///< velocity at t^{n-1/2}, m/s
    std::vector<double> mass;       ///< kg
    std::vector<double> radius;     ///< m
    /// Radius against the exterior faces of the mesh, m (<= radius): a particle never starts in
    /// overlap with a face. It is clipped to the gap to the nearest face when the particle is born
    /// (the faces of the cavity it leaves) and when new faces appear near it (conversions), and
    /// grows back towards `radius` only while the particle is out of contact (never inside a
    /// contact, so the spring of a contact keeps its rest length: no energy from the clipping).
    std::vector<double> face_radius;
    std::vector<double> energy;         ///< specific internal energy, J/kg (kept from the element)
    std::vector<std::int32_t> material; ///< material index
    std::vector<std::int64_t> origin;   ///< element it came from
    std::size_t size() const { return mass.size(); }
};

class ParticleSystem {
public:
    ParticleSystem() = default;
    /// Capacity for n particles (no allocation below it).
    void reserve(std::size_t n);
    void add(double x, double y, double z, double vx, double vy, double vz, double mass,
             double radius, double energy, std::int32_t material, std::int64_t origin);
    /// After the arrays were replaced (checkpoint restore): rebuilds the derived sizes.
    void rebuilt();

    /// One step: contact forces at x^n, v^{n-1/2}, then the leap-frog update; returns the work
    /// done on the particles by the contacts (J). dt_avg = (dt^{n-1/2} + dt^{n+1/2})/2.
    double step(double dt, double dt_avg, double t_next,
                const std::vector<contact::RigidWall>& walls, const contact::DemParams& p);
    /// Contact of the particles with mesh surface triangles (x^n, v^{n-1/2} of both): the forces
    /// on the particles are kept for the next step(); the reactions are added to N.fx/fy/fz (the
    /// caller zeroes them) in particle order. Candidates come from the grid of the particles;
    /// each particle meets only its nearest triangle (edge/vertex de-duplication: the least
    /// squared distance, ties the lowest index). The search runs in slabs of z cells, one per
    /// thread (each particle searched by one slab, its candidates in triangle order), the
    /// contact forces per particle in parallel, the reactions serially: the same bits for any
    /// number of threads. Returns the number of particle-triangle contacts.
    std::int64_t face_contact(std::span<const contact::SurfaceTriangle> tris,
                              contact::SurfaceNodes N, const contact::DemParams& p, double dt);
    /// face_radius[i] = min(face_radius[i], gap to the nearest of `tris`) for the particles i in
    /// [begin, end), at the current positions (after a conversion: the new particles against the
    /// whole surface, the older ones against the faces that just appeared). Deterministic (the
    /// search of face_contact, restricted to the cells of those particles).
    void limit_face_radius(std::span<const contact::SurfaceTriangle> tris,
                           std::span<const double> x, std::span<const double> y,
                           std::span<const double> z, std::size_t begin, std::size_t end);
    /// Stable step of the contact law: 0.2 sqrt(m_min / k) (>= 11 steps per contact); inf if
    /// k = 0 or no particles.
    double stable_dt(const contact::DemParams& p) const;
    double min_mass() const { return m_min_; }
    /// Smallest gap |x - x_j| - r_j to the particles indexed by the last grid (those that
    /// existed then, at their current positions); +inf if none or no grid.
    double clearance(double x, double y, double z) const;
    double kinetic() const;  ///< 1/2 sum m v.v, J
    double internal() const; ///< sum m e, J
    double total_mass() const;
    void momentum(double p[3]) const;

    /// Mutable state (checkpoint restore, tests): the grid is rebuilt at the next search.
    ParticleState& state() {
        grid_current_ = false;
        lists_valid_ = false;
        return s_;
    }
    const ParticleState& state() const { return s_; }
    std::size_t size() const { return s_.size(); }
    /// Contacts found in the last step (pairs counted once).
    std::int64_t contacts() const { return contacts_; }
    /// Verlet list builds so far (all particles' lists made anew), for tests and benchmarks.
    std::int64_t list_builds() const { return list_builds_; }
    /// Particles listed between builds so far (added ones, and fast ones slow again).
    std::int64_t list_insertions() const { return list_insertions_; }
    /// Fast particles summed over the steps so far (searched every step, in no list).
    std::int64_t fast_particle_steps() const { return fast_steps_; }

private:
    /// Calls f(j) for every particle j in the 27 hashed cells around (x, y, z), cells of size
    /// 1/inv, in bucket order (the hashed grid; defined in particles.cpp).
    template <class F>
    void each_hashed_neighbour(double x, double y, double z, double inv, F&& f) const;
    /// Calls f(q) for the grid positions q of the particles in cell (i, j, k) of the sparse grid
    /// (bulk array or hashed outliers), in index order.
    template <class F>
    void each_in_cell(std::int64_t i, std::int64_t j, std::int64_t k, F&& f) const;

    void build_grid();
    /// Verlet lists: (re)builds them for all particles, or lists the particles added since.
    void update_lists(double dt);
    void build_lists(double dt);
    /// Lists the slow particles that have none (added since the build, or fast before).
    void insert_slow_unlisted();
    /// Calls f(q) for the grid positions q of the particles in the 27 cells around particle i's.
    template <class F>
    void each_grid_candidate(std::int64_t i, F&& f) const;
    /// out = the particles j != i within r_i + r_j + reach of i (the current grid), ascending.
    void gather_near(std::int64_t i, double reach, std::vector<std::int32_t>& out) const;
    /// The grid's cell: 2 r_max, with Verlet lists 2 r_max + 2 skin (a particle added since the
    /// lists' build finds its partners within r_k + r_j + 1.5 skin in the 27 cells around it).
    double grid_cell() const { return 2.0 * r_max_ + (lists_valid_ ? 2.0 * skin_ : 0.0); }
    /// Skin = this many steps of the fastest listed particle (clamped to [0.1, 1] r_max).
    static constexpr double kSkinSteps = 20.0;

public:
    /// A particle moving more than v_cut dt per step is fast: in no list, its pairs are searched
    /// every step (a few ejected at km/s would otherwise set the skin). v_cut, set at each build:
    /// the speed below which kListedShare of the particles are, within [kFastMove, kFastMoveMax]
    /// r_max / dt (a body of particles falling at 200 m/s must not make most of them fast when
    /// the step is long).
    static constexpr double kFastMove = 0.01, kFastMoveMax = 0.05, kListedShare = 0.99;

private:
    static constexpr std::uint8_t kBuilt = 0, kInserted = 1, kUnlisted = 2;
    /// A pair force found outside the target's own list, added to its sum in partner order.
    struct Extra {
        std::int32_t target, partner;
        std::array<double, 3> f;
    };
    /// build_grid() unless the grid is current: built since the particles last moved, were added
    /// or replaced (face_contact and step in one cycle search the same x^n and v^{n-1/2}, and the
    /// two searches of a conversion the same x^{n+1}), so every search sees the same grid as if
    /// each had built its own.
    void ensure_grid();
    /// Pass 1 of the face contact: best_tri_[i] / best_d2_[i] = the nearest of `tris` within the
    /// particle's radius (index into tris, -1: none) and its squared distance, over the grid of
    /// build_grid(), for the particles in [begin, end) (the others: -1, not searched).
    void nearest_triangles(std::span<const contact::SurfaceTriangle> tris,
                           std::span<const double> x, std::span<const double> y,
                           std::span<const double> z, std::int64_t begin, std::int64_t end);
    ParticleState s_;
    double m_min_ = 0.0, r_max_ = 0.0;
    std::int64_t contacts_ = 0;
    // Grid scratch.
    std::vector<std::int64_t> key_;    ///< packed cell of each particle
    std::vector<std::int32_t> bucket_; ///< [nb + 1] starts
    std::vector<std::int32_t> sorted_; ///< particles by bucket (stable: index order)
    std::vector<std::int64_t> skey_;   ///< key_ in bucket order (hashed grid)
    // Sparse grid (when the dense one would be too large): the bulk's cells [blo_, blo_ + bn_) on
    // the global origin as a dense z-fastest array (bulk_start_), the other cells hashed.
    std::int64_t blo_[3] = {0, 0, 0}, bn_[3] = {0, 0, 0};
    std::vector<std::int32_t> bulk_start_;
    std::vector<std::int64_t> quant_;                 ///< scratch of the bulk's quantiles
    std::vector<double> fx_, fy_, fz_;                ///< forces
    std::vector<double> block_work_;                  ///< per block of particles
    std::vector<double> face_fx_, face_fy_, face_fz_; ///< from face_contact, used by step
    bool face_forces_ = false;
    std::vector<std::int64_t> best_tri_; ///< nearest triangle in contact per particle (-1: none)
    std::vector<double> best_d2_;
    std::vector<double> wall_offset_; ///< n . p of each wall at t^n
    std::vector<std::int64_t> block_contacts_;
    // Dense grid (when the particles' bounding box holds at most 4N + 64 cells): cells in
    // x-fastest order, particles sorted by cell with their data gathered contiguously and
    // interleaved ({x, y, z, r} per particle), so that the 3 cells of a row are one contiguous
    // range (9 ranges per particle) and a candidate costs one cache access.
    bool dense_ = false;
    std::int64_t nx_ = 0, ny_ = 0, nz_ = 0;
    double lo_[3] = {0.0, 0.0, 0.0};
    std::vector<std::int32_t> cell_start_; ///< [ncell + 1]
    std::vector<std::int32_t> cell_of_;    ///< per particle
    std::vector<double> sp_;               ///< sorted copies, 4 per particle
    std::uint64_t mask_ = 0;
    std::int64_t grid_n_ = 0;           ///< particles indexed by the grid
    bool grid_current_ = false;         ///< the grid and sp_ match the current state
    std::vector<double> face_w_;        ///< per particle: face contact weights w[3], force F[3]
    std::vector<std::int8_t> face_hit_; ///< 1: the particle touches its nearest triangle
    std::vector<std::int64_t> slab_k_;  ///< z-planes of the slabs of the parallel face search
    std::vector<double> tri_tight_;     ///< per triangle: its own box (visit())
    std::vector<std::int32_t> tri_box_; ///< per triangle: its cells {i0, j0, k0, i1, j1, k1}
    double cell_ = 0.0;
    // Verlet lists (see the header comment).
    bool lists_valid_ = false;
    double skin_ = 0.0, list_rmax_ = 0.0, max_move_ = 0.0;
    double v_cut_ = 0.0;         ///< fast above this speed (set at each build), m/s
    std::vector<double> speed2_; ///< scratch: |v|^2 per particle at a build
    std::int64_t n_built_ = 0;   ///< particles at the last build
    std::int64_t list_builds_ = 0, list_insertions_ = 0, fast_steps_ = 0;
    std::vector<double> xr_, yr_, zr_;   ///< position at the build (added ones: at insertion)
    struct BlockLists {                  ///< the lists of one block of kBlock particles
        std::vector<std::int32_t> start; ///< [particles + 1] into nb
        std::vector<std::int32_t> nb;    ///< partners, ascending per particle
    };
    std::vector<BlockLists> lists_;
    std::vector<std::uint8_t> kind_; ///< per particle: kBuilt, kInserted or kUnlisted
    std::vector<std::uint8_t> fast_; ///< per particle, this step
    std::vector<std::int32_t> fast_list_, ins_, ins_slot_; ///< fast ones; inserted; slot in ins_nb_
    std::vector<std::vector<std::int32_t>> ins_nb_;        ///< inserted ones' partners, ascending
    std::vector<Extra> extras_, hit_;
    std::vector<std::int32_t> ex_first_; ///< per particle: its first extra (-1: none)
};

} // namespace r3d::time
