// `reactor3d mesh ...` (see mesh_cli.hpp). Thin: parses, calls the library, prints.
#include "r3d/mesher/mesh_cli.hpp"

#include "r3d/common/log.hpp"
#include "r3d/geometry/shape.hpp"
#include "r3d/mesher/mesh_io.hpp"
#include "r3d/mesher/mesher.hpp"
#include "r3d/mesher/optimise.hpp"
#include "r3d/mesher/quality.hpp"
#include "r3d/mesher/reactor_model.hpp"
#include "r3d/mesher/scene.hpp"

#include <chrono>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <stdexcept>

namespace r3d::mesher {

namespace {

std::optional<double> reference_volume(const MeshScene& sc) {
    double v = 0;
    for (const auto& b : sc.bodies) {
        const auto e = b.shape->exact_volume();
        v += e ? *e : geometry::estimate_volume(*b.shape, 8e6);
    }
    return v;
}

void print_report(const QualityReport& r, bool json) {
    fmt::print("{}\n", json ? to_json(r) : to_text(r));
}

} // namespace

MeshCli::MeshCli(CLI::App& app) {
    mesh_ = app.add_subcommand("mesh", "Mesh a scene (YAML) into tetrahedra; or 'mesh quality', "
                                       "'mesh improve'");
    mesh_->add_option("scene", scene_, "Scene file (YAML): mesh options and bodies")
        ->check(CLI::ExistingFile);
    mesh_->add_option("-o,--output", out_, "Output mesh: .msh (Gmsh 4.1), .h5 (+ .xdmf), .xdmf");
    mesh_->add_flag("--json", json_, "Print the quality report as one JSON object");
    mesh_->add_flag("--no-optimise", no_opt_, "Skip the local optimisation");
    mesh_->require_subcommand(0, 1);

    quality_ = mesh_->add_subcommand("quality", "Quality report of a mesh (.msh or .h5)");
    quality_->add_option("mesh", in_, "Mesh file")->required()->check(CLI::ExistingFile);
    quality_
        ->add_option("--scene", quality_scene_,
                     "Scene it was made from: adds the object's exact (or estimated) volume")
        ->check(CLI::ExistingFile);
    quality_->add_flag("--json", json_, "Print one JSON object");

    improve_ = mesh_->add_subcommand("improve", "Optimise a mesh from another generator: flips "
                                                "and smoothing, boundary kept");
    improve_->add_option("input", in_, "Input mesh (.msh v2.2/v4.1 or .h5)")
        ->required()
        ->check(CLI::ExistingFile);
    improve_->add_option("-o,--output", out_, "Output mesh")->required();
    improve_->add_option("--passes", passes_, "Optimisation passes")->check(CLI::Range(1, 1000));
    improve_
        ->add_option("--relax-steps", relax_steps_,
                     "Dynamic-method steps of the interior-node redistribution")
        ->check(CLI::Range(0, 100000));
    improve_
        ->add_option("--mean-polish", mean_polish_,
                     "Steps of the global mean polish after the optimisation (0: off; "
                     "mesher README, 'The global mean polish')")
        ->check(CLI::Range(0, 10000));
    improve_
        ->add_option("--lattice", lattice_,
                     "Interior lattice of the re-triangulated candidates: bcc, a15 or c15 "
                     "(mesher README, 'The close-packed interior lattices')")
        ->check(CLI::IsMember({"bcc", "a15", "c15"}));
    improve_->add_flag("--json", json_, "Print the report after improvement as JSON");
    improve_->add_flag("--no-redistribute", no_redistribute_,
                       "Only flips and smoothing (keep the input's connectivity where it is not "
                       "improved)");
    improve_->add_flag("--lift", lift_,
                       "Move the boundary nodes on smooth parts onto the smooth surface through "
                       "the input's boundary nodes (cubic PN triangles), winning back the volume "
                       "its facets' chords lose");

    reactor_ = mesh_->add_subcommand("reactor-geometry",
                                     "Write the mesher scene of a TOPAZ-II-class reactor (issue 8; "
                                     "papers/reactor3d-2017/README.md)");
    auto& rp = reactor_params_;
    reactor_->add_option("-o,--output", out_, "Mesher scene to write (YAML)")->required();
    reactor_->add_option("--rows", rp.rows, "Rings of fuel channels around the centre one [3]");
    reactor_->add_option("--pitch", rp.pitch, "Ring pitch, m [0.035]");
    reactor_->add_option("--channel-radius", rp.channel_radius, "Fuel channel radius, m [0.0135]");
    reactor_->add_option("--fuel-radius", rp.fuel_radius,
                         "UO2 radius, m; 0: the fuel fills the channel [0]");
    reactor_->add_option("--core-radius", rp.core_radius, "Moderator radius, m [0.130]");
    reactor_->add_option("--core-height", rp.core_height, "Core height, m [0.375]");
    reactor_->add_option("--cover", rp.cover_thickness, "End cover thickness, m [0.065]");
    reactor_->add_option("--reflector-outer", rp.reflector_outer, "Reflector radius, m [0.195]");
    reactor_->add_option("--reflector-height", rp.reflector_height, "Reflector height, m [0.450]");
    reactor_->add_option("--drums", rp.drums, "Number of control drums [12]");
    reactor_->add_option("--drum-radius", rp.drum_radius, "Drum bore radius, m [0.030]");
    reactor_->add_option("--drum-axis-radius", rp.drum_axis_radius,
                         "Radius of the drum axes, m [0.163]");
    reactor_->add_option("--clearance", rp.drum_clearance,
                         "Drum clearance in its bore, m; 0: bonded [0]");
    reactor_->add_option("--absorber", rp.absorber_thickness,
                         "B4C sector thickness, m; 0: none [0.010]");
    reactor_->add_option("--absorber-arc", rp.absorber_arc_deg, "B4C sector angle, deg [120]");
    reactor_->add_option("--tilt", rp.tilt_deg,
                         "Rotation about y through the bottom centre, deg (edge-first) [0]");
    reactor_->add_option("--size", rp.size, "Mesh spacing, m; 0: from --target-tets [0]");
    reactor_->add_option("--target-tets", rp.target_tets, "About this many tets [1e5]");
    reactor_->add_option("--seed", rp.seed, "Mesher seed [1]");
}

bool MeshCli::selected() const {
    return mesh_->parsed();
}

int MeshCli::run() {
    if (reactor_->parsed()) {
        const std::string text = reactor_geometry_yaml(reactor_params_);
        const std::string tmp = out_ + ".tmp";
        {
            std::ofstream f(tmp);
            if (!(f << text) || !f.flush())
                throw std::runtime_error(out_ + ": cannot write");
        }
        std::filesystem::rename(tmp, out_);
        log::info("reactor geometry written to {} (lowest point z = {:.6g} m)", out_,
                  reactor_lowest_z(reactor_params_));
        return 0;
    }
    if (quality_->parsed()) {
        TetGrid g = read_mesh(in_);
        check_and_repair(g, in_);
        QualityReport r = quality_report(g);
        if (!quality_scene_.empty())
            r.exact_volume = reference_volume(load_mesh_scene(quality_scene_));
        print_report(r, json_);
        return 0;
    }
    if (improve_->parsed()) {
        TetGrid g = read_mesh(in_);
        check_and_repair(g, in_); // warns with the count of inverted tets it reoriented
        const QualityReport before = quality_report(g);
        ImproveOptions o;
        o.optimise.passes = passes_;
        o.redistribute = !no_redistribute_;
        o.lift = lift_;
        o.relax.max_steps = relax_steps_;
        o.optimise.mean_polish_iterations = mean_polish_;
        o.interior_lattice = lattice_from_name(lattice_).value_or(Lattice::bcc); // checked
        const MeshResult res = improve_mesh(g, o);
        write_mesh(out_, res.grid);
        const QualityReport after = quality_report(res.grid);
        const OptimiseStats& st = res.stats.optimise;
        log::info("improve {}: {} -> {} nodes, Q mean {:.4f} -> {:.4f}, min {:.4f} -> {:.4f}; {} "
                  "relaxation steps, {} edge removals, {} 2-3 flips, {} smoothings in {:.2f} s",
                  in_, before.nodes, after.nodes, before.q_mean, after.q_mean, before.q_min,
                  after.q_min, res.stats.relax_steps, st.edge_removals, st.flips23, st.smoothed,
                  res.stats.t_total);
        if (res.stats.boundary_faces_off_surface > 0)
            log::warn("improve: {} boundary faces off the input's surface",
                      res.stats.boundary_faces_off_surface);
        print_report(after, json_);
        return 0;
    }
    if (scene_.empty())
        throw std::invalid_argument("mesh: a scene file is required (reactor3d mesh SCENE.yaml "
                                    "-o OUT.msh)");
    if (out_.empty())
        throw std::invalid_argument("mesh: an output file is required (-o OUT.msh|.h5|.xdmf)");
    MeshScene sc = load_mesh_scene(scene_);
    if (no_opt_)
        sc.options.optimise_enabled = false;
    const double h = sc.options.size;
    MeshResult res;
    try {
        Domain d(sc.bodies, {.probe = 0.5 * h, .step = 0.1 * h});
        res = mesh_domain(d, sc.options);
    } catch (const std::invalid_argument& e) {
        // Geometry and size errors name the scene file they came from.
        throw std::invalid_argument(scene_ + ": " + e.what());
    }
    write_mesh(out_, res.grid, sc.echo);
    QualityReport r = quality_report(res.grid);
    r.exact_volume = reference_volume(sc);
    const MeshStats& s = res.stats;
    // Machine-readable figure of merit line (STYLE.md 12).
    log::info("mesh timing: place {:.2f} s, relax {:.2f} s ({} steps), delaunay {:.2f} s, cleanup "
              "{:.2f} s, optimise {:.2f} s, total {:.2f} s; {:.0f} tets/s",
              s.t_place, s.t_relax, s.relax_steps, s.t_delaunay, s.t_cleanup, s.t_optimise,
              s.t_total, static_cast<double>(r.tets) / s.t_total);
    if (s.boundary_faces_off_surface > 0 || s.boundary_edges_nonmanifold > 0 ||
        s.boundary_self_intersections > 0 || s.interface_crossings > 0)
        log::warn("mesh: {} boundary faces off the surface, {} boundary edges of more than two "
                  "boundary faces, {} pairs of boundary faces that intersect (overlapping "
                  "tets), {} tets crossing an interface (-v lists where): usually a wall, gap, "
                  "rod or sharp edge of the object thinner than the size ({:.4g} m){}",
                  s.boundary_faces_off_surface, s.boundary_edges_nonmanifold,
                  s.boundary_self_intersections, s.interface_crossings, sc.options.size,
                  sc.options.place.sizing.thickness > 0
                      ? fmt::format(" (mesh.thickness refines down to min = {:.4g} m; gaps "
                                    "need across: 3)",
                                    sc.options.place.sizing.thickness_min)
                      : std::string("; mesh.thickness: {across: 3} refines such parts"));
    print_report(r, json_);
    return 0;
}

} // namespace r3d::mesher
