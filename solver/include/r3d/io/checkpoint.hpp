#pragma once
// Checkpoints: everything a run needs to continue bit for bit, in one HDF5 file.
//
//   /scene          the scene text as read (string), /scene_name, /scene_dir (mesh paths)
//   /nodes/         x y z vx vy vz                         [nnode] (v at t^{n-1/2}), m, m/s
//   /elements/      volume vbar energy pressure q sound_speed s_xx s_yy s_zz s_xy s_yz s_zx eps_p
//                   temperature [ntet], corner_force [12 ntet]
//   attributes of / format ("reactor3d-checkpoint-2"), t, cycle, dt_prev, dt_next, dt_initial,
//                   limiting_element, limiting_dt, limiting_contact, limiting_viscous,
//                   plastic_work, viscous_work, wall_work, E0, next_frame (frames already
//                   written), nodes, tets
// Node masses, symmetry constraints and materials are not stored: the solver rebuilds them from
// the scene, deterministically, before restore_checkpoint overwrites the evolving state. The file
// is written through r3d::h5's atomic create/commit, so a crash while writing keeps the previous
// checkpoint intact.
#include "r3d/time/solver.hpp"

#include <cstddef>
#include <string>

namespace r3d::io {

/// What a checkpoint holds besides the solver state.
struct CheckpointInfo {
    std::string scene_text; ///< the scene file's text
    std::string scene_name; ///< its path as given (messages, output echo)
    std::string scene_dir;  ///< directory mesh paths are resolved against
    std::size_t next_frame = 0;
};

void write_checkpoint(const std::string& path, const time::Solver& solver,
                      const CheckpointInfo& info);

/// Reads the scene part of a checkpoint; a missing or foreign file -> yaml::InputError naming it.
CheckpointInfo read_checkpoint_info(const std::string& path);

/// Restores the evolving state into `solver`, which must be built from the checkpoint's scene;
/// a size mismatch (the mesh file changed since) -> yaml::InputError naming file and dataset.
void restore_checkpoint(const std::string& path, time::Solver& solver);

} // namespace r3d::io
