#pragma once
// The mesher's output: a linear tetrahedral mesh as plain struct-of-arrays.
#include "r3d/geometry/vec3.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace r3d::mesher {

struct TetGrid {
    std::vector<double> x, y, z;      ///< node coordinates (m), one entry per node
    std::vector<std::int32_t> tets;   ///< 4 node indices per tet (0-based), positive orientation
    std::vector<std::int32_t> region; ///< region (material) label per tet

    std::size_t num_nodes() const { return x.size(); }
    std::size_t num_tets() const { return tets.size() / 4; }
    geometry::Vec3 node(std::size_t i) const { return {x[i], y[i], z[i]}; }
    geometry::Vec3 corner(std::size_t t, int k) const {
        return node(static_cast<std::size_t>(tets[4 * t + static_cast<std::size_t>(k)]));
    }
    void add_node(const geometry::Vec3& p) {
        x.push_back(p.x);
        y.push_back(p.y);
        z.push_back(p.z);
    }
    void set_node(std::size_t i, const geometry::Vec3& p) {
        x[i] = p.x;
        y[i] = p.y;
        z[i] = p.z;
    }
};

} // namespace r3d::mesher
