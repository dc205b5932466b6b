// reactor3d — the Reactor3D solver's command line.
//
//   reactor3d --help
//   reactor3d --version
//   reactor3d info                     # build configuration: version, compiler, OpenMP threads
//   reactor3d run scene.yaml           # run a scene; output in out/scene/
//   reactor3d run scene.yaml -o DIR --threads 2
//   reactor3d run --restart DIR/checkpoint.h5     # continue an interrupted run bit for bit
//
// `run` writes DIR/results.h5 + results.xdmf + energy.jsonl, logs progress on stderr, and prints
// the named-timer table and then the line
//   FOM tets=... cycles=... threads=... wall_s=... ns_per_tet_cycle=...
// on stdout. A blow-up (inverted element, NaN, time-step collapse) exits 1 with a message naming
// the element, its position and the time.
//
//   reactor3d mesh SCENE.yaml -o m.msh  # tetrahedral mesher (see r3d/mesher/mesh_cli.hpp)
//
// The app is thin: it parses arguments and calls the library. Exit codes: 0 success,
// 1 bad input or a failed run, 2 bad command line.
#include "r3d/common/cli.hpp"
#include "r3d/io/run.hpp"
#include "r3d/mesher/mesh_cli.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <string>

#ifdef R3D_HAVE_OPENMP
#include <omp.h>
#endif

int main(int argc, char** argv) {
    CLI::App app{"reactor3d: 3D Lagrangian simulation of high-velocity impact, deformation and "
                 "fracture of solids"};
    int verbose = 0;
    r3d::cli::add_common_flags(app, "reactor3d", verbose);
    auto* info = app.add_subcommand("info", "Print the build configuration");
    auto* run = app.add_subcommand("run", "Run a scene (SI units; see solver/README.md)");
    r3d::io::RunOptions run_opt;
    run->add_option("scene", run_opt.scene_path, "Scene YAML file");
    run->add_option("--restart", run_opt.restart_path,
                    "Continue from a checkpoint (DIR/checkpoint.h5), bit for bit");
    run->add_option("--stop-after", run_opt.stop_after_cycle,
                    "Stop after this cycle with a checkpoint, as SIGINT does (tests)")
        ->check(CLI::NonNegativeNumber);
    run->add_flag("--full-surface-rebuild", run_opt.full_surface_rebuild,
                  "Re-extract the contact surface from the whole mesh at each conversion "
                  "(the old O(N) path, same results; for measurements)");
    run->add_option("-o,--output", run_opt.out_dir, "Output directory (default out/<scene stem>)");
    run->add_option("--threads", run_opt.threads, "OpenMP threads (default: OpenMP's choice)")
        ->check(CLI::PositiveNumber);
    r3d::mesher::MeshCli mesh(app);

    return r3d::cli::run(app, argc, argv, verbose, [&] {
        if (mesh.selected())
            return mesh.run();
        if (*info) {
            int threads = 1;
#ifdef R3D_HAVE_OPENMP
            threads = omp_get_max_threads();
#endif
            fmt::print("version {}\ncompiler {}\ncxx_standard {}\nopenmp_threads {}\n", R3D_VERSION,
                       __VERSION__, __cplusplus, threads);
        }
        if (*run) {
            if (run_opt.scene_path.empty() == run_opt.restart_path.empty()) {
                std::fprintf(stderr, "reactor3d run: give either SCENE or --restart CHECKPOINT\n");
                return 2;
            }
            try {
                fmt::print("{}\n", r3d::io::run_scene(run_opt).report());
            } catch (const r3d::io::Interrupted& stopped) {
                // The segment's figures, then the message and exit code of an interruption.
                fmt::print("{}\n", stopped.summary.report());
                std::fflush(stdout);
                throw;
            }
        }
        return 0;
    });
}
