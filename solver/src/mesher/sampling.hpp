#pragma once
// Small helpers shared by the node placement (nodes.cpp) and improve's re-sampling (mesher.cpp):
// a seeded generator for the greedy Poisson-disk order, an incremental hash grid and the BCC
// lattice points of a box.
#include "r3d/geometry/shape.hpp"
#include "r3d/geometry/vec3.hpp"
#include "r3d/mesher/nodes.hpp"

#include <algorithm>
#include <cmath>
#include <compare>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

namespace r3d::mesher::detail {

using geometry::Vec3;

/// splitmix64: a portable, seedable generator (std::shuffle's algorithm is unspecified).
struct SplitMix {
    std::uint64_t s;
    std::uint64_t next() {
        std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
        return z ^ (z >> 31);
    }
};

/// An incremental hash grid for the greedy Poisson-disk sample (query radius <= cell).
class HashGrid {
public:
    explicit HashGrid(double cell) : h_(cell) {}
    void add(const Vec3& p) { cells_[key(cx(p.x), cx(p.y), cx(p.z))].push_back(p); }
    bool any_within(const Vec3& p, double r) const {
        const auto i = cx(p.x), j = cx(p.y), k = cx(p.z);
        for (std::int64_t c = -1; c <= 1; ++c)
            for (std::int64_t b = -1; b <= 1; ++b)
                for (std::int64_t a = -1; a <= 1; ++a) {
                    const auto it = cells_.find(key(i + a, j + b, k + c));
                    if (it == cells_.end())
                        continue;
                    for (const Vec3& q : it->second)
                        if (norm2(q - p) < r * r)
                            return true;
                }
        return false;
    }

private:
    std::int64_t cx(double v) const { return static_cast<std::int64_t>(std::floor(v / h_)); }
    static std::int64_t key(std::int64_t i, std::int64_t j, std::int64_t k) {
        return ((i & 0x1FFFFF) << 42) | ((j & 0x1FFFFF) << 21) | (k & 0x1FFFFF);
    }
    double h_;
    std::unordered_map<std::int64_t, std::vector<Vec3>> cells_;
};

/// The points o + a (i, j, k), o = bb.lo + first (1, 1, 1), of a cubic lattice of edge a over the
/// box bb (with `centres`, also each cell's centre, a BCC lattice), mapped by `map` (a point to
/// keep, or nothing), by z-slab: slab k holds, in (j, i, corner then centre) order, the kept points
/// of layer k. The same for any thread count.
template <class Map>
std::vector<std::vector<Vec3>> lattice_slabs(const geometry::Aabb& bb, double a, double first,
                                             bool centres, const Map& map) {
    const Vec3 o = bb.lo + Vec3{first, first, first};
    const Vec3 sz = bb.size();
    const auto nx = static_cast<long>(sz.x / a) + 1, ny = static_cast<long>(sz.y / a) + 1,
               nz = static_cast<long>(sz.z / a) + 1;
    const int per_cell = centres ? 2 : 1;
    std::vector<std::vector<Vec3>> slabs(static_cast<std::size_t>(nz));
#pragma omp parallel for schedule(dynamic)
    for (long k = 0; k < nz; ++k)
        for (long j = 0; j < ny; ++j)
            for (long i = 0; i < nx; ++i)
                for (int c = 0; c < per_cell; ++c) {
                    const double off = 0.5 * a * c;
                    const Vec3 x =
                        o + Vec3{static_cast<double>(i) * a + off, static_cast<double>(j) * a + off,
                                 static_cast<double>(k) * a + off};
                    if (const std::optional<Vec3> p = map(x))
                        slabs[static_cast<std::size_t>(k)].push_back(*p);
                }
    return slabs;
}

/// The points o + c (i, j, k) + c b, o = bb.lo + (c / 4)(1, 1, 1), for every fractional offset b
/// of `basis` in [0, 1)^3, of a lattice of cubic cells of edge c over the box bb that `keep`
/// accepts, by z-slab of cells (slab k in (j, i, basis) order). The same for any thread count.
template <class Keep>
std::vector<std::vector<Vec3>> basis_slabs(const geometry::Aabb& bb, double c,
                                           const std::vector<Vec3>& basis, const Keep& keep) {
    const Vec3 o = bb.lo + Vec3{0.25 * c, 0.25 * c, 0.25 * c};
    const Vec3 sz = bb.size();
    const auto nx = static_cast<long>(sz.x / c) + 1, ny = static_cast<long>(sz.y / c) + 1,
               nz = static_cast<long>(sz.z / c) + 1;
    std::vector<std::vector<Vec3>> slabs(static_cast<std::size_t>(nz));
#pragma omp parallel for schedule(dynamic)
    for (long k = 0; k < nz; ++k)
        for (long j = 0; j < ny; ++j)
            for (long i = 0; i < nx; ++i)
                for (const Vec3& b : basis) {
                    const Vec3 x = o + Vec3{(static_cast<double>(i) + b.x) * c,
                                            (static_cast<double>(j) + b.y) * c,
                                            (static_cast<double>(k) + b.z) * c};
                    if (keep(x))
                        slabs[static_cast<std::size_t>(k)].push_back(x);
                }
    return slabs;
}

/// The points of a body-centred-cubic lattice of edge a over the box bb (first node at
/// bb.lo + a/2 in each direction) that `keep` accepts, by z-slab (lattice_slabs).
template <class Keep>
std::vector<std::vector<Vec3>> bcc_slabs(const geometry::Aabb& bb, double a, const Keep& keep) {
    return lattice_slabs(bb, a, 0.5 * a, true, [&](const Vec3& x) -> std::optional<Vec3> {
        if (keep(x))
            return x;
        return std::nullopt;
    });
}

/// The interior lattice l at BCC's tet count for edge a over bb (bcc_slabs, or basis_slabs with
/// close_packed_edge and close_packed_basis), by z-slab.
template <class Keep>
std::vector<std::vector<Vec3>> lattice_points(const geometry::Aabb& bb, double a, Lattice l,
                                              const Keep& keep) {
    if (l == Lattice::bcc)
        return bcc_slabs(bb, a, keep);
    return basis_slabs(bb, close_packed_edge(l, a), close_packed_basis(l), keep);
}

/// The same BCC lattice as bcc_slabs(bb, a, keep), flattened in its order (slab by slab), but
/// only over the lattice cells that meet one of `parts` (boxes covering the object, e.g. its
/// tetrahedra's bounding boxes): for an object that fills a vanishing part of bb, whose full
/// lattice would cost bb's volume. Every lattice point inside a part is among those visited, so
/// when `keep` accepts only points inside the parts the result equals bcc_slabs'. nullopt when
/// the parts would cover more than `max_cells` cells (counted with repeats).
template <class Keep>
std::optional<std::vector<Vec3>> bcc_near(const geometry::Aabb& bb, double a,
                                          const std::vector<geometry::Aabb>& parts,
                                          double max_cells, const Keep& keep) {
    const Vec3 o = bb.lo + Vec3{0.5 * a, 0.5 * a, 0.5 * a};
    const Vec3 sz = bb.size();
    const double n[3] = {std::floor(sz.x / a) + 1, std::floor(sz.y / a) + 1,
                         std::floor(sz.z / a) + 1};
    // Cell range of a part along one axis: the corner points o + a i and the centres
    // o + a (i + 1/2) in [lo, hi] have i in [floor((lo - o) / a - 1/2), floor((hi - o) / a)]
    // (widened by 1e-9 of a cell against rounding).
    const auto range = [&](double lo, double hi, double oc, int ax) {
        const double i0 = std::max(0.0, std::floor((lo - oc) / a - 0.5 - 1e-9));
        const double i1 = std::min(n[ax] - 1, std::floor((hi - oc) / a + 1e-9));
        return std::pair<double, double>{i0, i1};
    };
    double total = 0;
    for (const auto& p : parts) {
        const auto [x0, x1] = range(p.lo.x, p.hi.x, o.x, 0);
        const auto [y0, y1] = range(p.lo.y, p.hi.y, o.y, 1);
        const auto [z0, z1] = range(p.lo.z, p.hi.z, o.z, 2);
        if (x1 >= x0 && y1 >= y0 && z1 >= z0)
            total += (x1 - x0 + 1) * (y1 - y0 + 1) * (z1 - z0 + 1);
        if (total > max_cells)
            return std::nullopt;
    }
    struct Cell {
        std::int64_t k, j, i;
        auto operator<=>(const Cell&) const = default;
    };
    std::vector<Cell> cells;
    cells.reserve(static_cast<std::size_t>(total));
    for (const auto& p : parts) {
        const auto [x0, x1] = range(p.lo.x, p.hi.x, o.x, 0);
        const auto [y0, y1] = range(p.lo.y, p.hi.y, o.y, 1);
        const auto [z0, z1] = range(p.lo.z, p.hi.z, o.z, 2);
        for (auto k = static_cast<std::int64_t>(z0); k <= static_cast<std::int64_t>(z1); ++k)
            for (auto j = static_cast<std::int64_t>(y0); j <= static_cast<std::int64_t>(y1); ++j)
                for (auto i = static_cast<std::int64_t>(x0); i <= static_cast<std::int64_t>(x1);
                     ++i)
                    cells.push_back({k, j, i});
    }
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    std::vector<Vec3> out;
    for (const Cell& c : cells)
        for (int h = 0; h < 2; ++h) {
            const double off = 0.5 * a * h;
            const Vec3 x =
                o + Vec3{static_cast<double>(c.i) * a + off, static_cast<double>(c.j) * a + off,
                         static_cast<double>(c.k) * a + off};
            if (keep(x))
                out.push_back(x);
        }
    return out;
}

} // namespace r3d::mesher::detail
