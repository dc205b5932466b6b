#pragma once
// A meshing scene file (YAML, SI units):
//
//   mesh:
//     size: 0.08            # node spacing h (m); or
//     target_tets: 50000    # the spacing that gives about this many tets (BCC estimate)
//     seed: 1               # order of the surface sample (the result is deterministic per seed)
//     optimise: true        # local optimisation (flips, smoothing)
//     relax_steps: 300      # dynamic-method step limit
//     optimise_passes: 6
//     grading: {h_max: 0.2, rate: 0.3}   # optional: h grows with distance to feature curves
//     curvature: {fraction: 0.25, rate: 0.3} # optional: h <= fraction * r on cylinders and
//                           # spheres of radius r (holes, rods), growing back to h at dh/dd = rate
//     thickness: {across: 3, rate: 0.3, min: 0.02} # optional: h <= max(min, t / across) in
//                           # walls, rods and gaps of thickness t < across * h (min: h / 4)
//   bodies:
//     - name: bar
//       region: 1           # region (material) label of its tets
//       shape: {cylinder: {a: [0, 0, 0], b: [0, 0, 5], radius: 1}}   # see geometry/shape_yaml.hpp
//
// Every error names the file, line, column and field (r3d/common/yaml.hpp).
#include "r3d/mesher/mesher.hpp"

#include <string>

namespace r3d::mesher {

struct MeshScene {
    std::vector<MeshBody> bodies;
    MeshOptions options;      ///< options.size resolved (from target_tets if given)
    double target_tets = 0.0; ///< 0 when `size` was given
    std::string echo;         ///< the scene re-emitted as YAML
};

/// Parses a scene; target_tets needs the object's volume, estimated on a grid when no body has
/// a closed form.
MeshScene load_mesh_scene(const std::string& path);

} // namespace r3d::mesher
