#pragma once
// One run of a scene: load, set up, cycle to end_time writing frames, energies and checkpoints,
// report. Used by `reactor3d run`; tests call it directly.
//
// Progress goes to stderr through the logger: a line every `progress_interval_s` wall seconds
// (simulated time, cycle, dt and its limiting element, ETA, throughput in tet-cycles/s), every
// half second when stderr is a terminal. SIGINT and SIGTERM stop the run after the current cycle
// with a checkpoint (DIR/checkpoint.h5) and committed output; `reactor3d run --restart
// DIR/checkpoint.h5` then continues bit for bit.
#include "r3d/common/timers.hpp"
#include "r3d/time/solver.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>

namespace r3d::io {

struct RunOptions {
    std::string scene_path;             ///< scene YAML (ignored with restart_path)
    std::string restart_path;           ///< a checkpoint to continue from (empty: fresh run)
    std::string out_dir;                ///< empty: out/<scene stem>, or the checkpoint's directory
    int threads = 0;                    ///< 0: OpenMP default
    double progress_interval_s = 10.0;  ///< wall seconds between progress lines (not a terminal)
    std::int64_t stop_after_cycle = -1; ///< >= 0: behave as if SIGINT came after this cycle
    bool full_surface_rebuild = false;  ///< Solver::set_full_surface_rebuild (measurements)
};

struct RunSummary {
    std::int64_t tets = 0, nodes = 0, cycles = 0;
    int threads = 1;
    double wall_s = 0.0;           ///< whole run (setup, cycles, output), s
    double cycle_s = 0.0;          ///< time inside the cycle, s
    double ns_per_tet_cycle = 0.0; ///< cycle_s * threads / (tets * cycles), ns per core
    std::size_t bytes_per_tet = 0; ///< solver state (model, nodes, elements) per tet, bytes
    time::Energies final_energies;
    std::string out_dir;
    std::string timer_table;
    std::size_t peak_rss_bytes = 0; ///< the process's peak resident set (getrusage), bytes
    /// "FOM tets=... cycles=... threads=... wall_s=... ns_per_tet_cycle=..."
    std::string fom_line() const;
    /// What `reactor3d run` prints at the end: the peak memory, the time by phase and the FOM
    /// line (the last line).
    std::string report() const;
};

/// The run was stopped by SIGINT/SIGTERM (or stop_after_cycle) after writing a checkpoint; the
/// summary covers the cycles run until then (so an interrupted segment is measured too).
class Interrupted : public std::runtime_error {
public:
    Interrupted(const std::string& what, RunSummary s) : std::runtime_error(what), summary(s) {}
    RunSummary summary;
};

/// Runs the scene (or continues a checkpoint). Bad input throws yaml::InputError /
/// mesh::MeshError; a blow-up writes the last state as a final frame and a checkpoint
/// (DIR/blowup_checkpoint.h5), closes the output and rethrows time::BlowUp; an interruption
/// throws Interrupted.
RunSummary run_scene(const RunOptions& options);

} // namespace r3d::io
