// r3d-axisym SCENE.yaml [-o result.json] [--profile profile.csv]: runs an axisymmetric Taylor bar
// (README.md in this directory) and prints its result as one JSON object.
#include "axisym.hpp"

#include "r3d/common/cli.hpp"
#include "r3d/common/yaml.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <stdexcept>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace {

/// Writes text to path through a temporary file renamed over it, so that a failed write never
/// leaves a truncated result behind.
void write_atomically(const std::string& path, const std::string& text) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream f(tmp);
        if (!f)
            throw std::runtime_error(fmt::format("{}: cannot open for writing", tmp));
        f << text;
        if (!f.flush())
            throw std::runtime_error(fmt::format("{}: write failed", tmp));
    }
    std::filesystem::rename(tmp, path);
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"Axisymmetric Q1/P0 Taylor-bar reference solver (verification/axisym)"};
    int verbose = 0;
    r3d::cli::add_common_flags(app, "r3d-axisym", verbose);
    std::string scene_path, out_json, out_profile, out_nodes;
    app.add_option("scene", scene_path, "scene file (README.md)")->required();
    app.add_option("-o,--output", out_json, "write the result JSON here as well");
    app.add_option("--profile", out_profile, "write the final outer profile (z, r in m) as CSV");
    app.add_option("--nodes", out_nodes,
                   "write every node's grid index (i radial, j axial) and final r, z (m) as CSV");
    std::string out_cells;
    app.add_option("--cells", out_cells,
                   "plates: write every cell's initial and final centre z (m), pressure and axial "
                   "stress (Pa) as CSV");
    int threads = 0;
    app.add_option("--threads", threads, "OpenMP threads (default: the OpenMP default)")
        ->check(CLI::Range(1, 1024));
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0)
            return app.exit(e); // --help, --version
        std::fprintf(stderr, "r3d-axisym: %s\nRun 'r3d-axisym --help' for usage.\n", e.what());
        return 2;
    }
#ifdef _OPENMP
    if (threads > 0)
        omp_set_num_threads(threads);
#endif
    try {
        const auto scene = r3d::axisym::read_scene(scene_path);
        if (!out_cells.empty() && !scene.uniaxial)
            throw std::runtime_error(
                fmt::format("{}: --cells is for plates (uniaxial strain) only", scene_path));
        const std::clock_t c0 = std::clock();
        const auto w0 = std::chrono::steady_clock::now();
        std::function<void(long, double, double)> progress;
        if (verbose > 0)
            progress = [](long cycle, double t, double dt) {
                std::fprintf(stderr, "r3d-axisym: cycle %ld, t = %.4e s, dt = %.3e s\n", cycle, t,
                             dt);
            };
        const auto res = r3d::axisym::run(scene, progress);
        const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
        const std::string json = fmt::format(
            "{{\"elements\": {}, \"nodes\": {}, \"cycles\": {}, \"time_s\": {:.9g}, "
            "\"dt_first_s\": {:.6g}, \"dt_min_s\": {:.6g}, \"length_m\": {:.9g}, "
            "\"face_radius_m\": {:.9g}, \"contact_radius_m\": {:.9g}, \"max_radius_m\": {:.9g}, "
            "\"bulge_radius_m\": {:.9g}, "
            "\"kinetic0_J\": {:.9g}, \"kinetic_J\": {:.9g}, \"internal_J\": {:.9g}, "
            "\"plastic_work_J\": {:.9g}, \"wall_J\": {:.9g}, \"max_eps_p\": {:.6g}, "
            "\"contact_end_s\": {:.6g}, \"velocity_z_m_s\": {:.6g}, \"dt_element\": {}, \"cpu_s\": "
            "{:.3f}, \"wall_s\": {:.3f}}}\n",
            res.elements, res.nodes, res.cycles, res.time, res.dt_first, res.dt_min, res.length,
            res.face_radius, res.contact_radius, res.max_radius, res.bulge_radius, res.kinetic0,
            res.kinetic, res.internal, res.plastic_work, res.wall_work, res.max_eps_p,
            res.contact_end, res.velocity_z, res.dt_element, cpu, wall);
        if (!out_profile.empty()) {
            std::string csv = "z_m,r_m\n";
            for (const auto& [zz, rr] : res.outer_profile)
                csv += fmt::format("{:.9g},{:.9g}\n", zz, rr);
            write_atomically(out_profile, csv);
        }
        if (!out_nodes.empty()) {
            std::string csv = "i,j,r_m,z_m,vr_m_s,vz_m_s\n";
            const int nnr = scene.uniaxial ? 1 : scene.cells_radial + 1;
            for (std::size_t a = 0; a < res.final_nodes.size(); ++a)
                csv += fmt::format("{},{},{:.12g},{:.12g},{:.12g},{:.12g}\n",
                                   static_cast<int>(a) % nnr, static_cast<int>(a) / nnr,
                                   res.final_nodes[a][0], res.final_nodes[a][1],
                                   res.node_velocity[a][0], res.node_velocity[a][1]);
            write_atomically(out_nodes, csv);
        }
        if (!out_cells.empty()) {
            std::string csv = "j,z0_m,z_m,p_Pa,sigma_zz_Pa\n";
            for (std::size_t j = 0; j < res.cells.size(); ++j)
                csv += fmt::format("{},{:.12g},{:.12g},{:.12g},{:.12g}\n", j, res.cells[j][0],
                                   res.cells[j][1], res.cells[j][2], res.cells[j][3]);
            write_atomically(out_cells, csv);
        }
        if (!out_json.empty())
            write_atomically(out_json, json);
        std::cout << json;
    } catch (const std::exception& e) {
        // Bad input (the message names the file, line, field and value) or a blow-up (the
        // element, its position and the time): exit 1, as every program of the project.
        std::fprintf(stderr, "r3d-axisym: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
