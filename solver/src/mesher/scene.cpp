// Meshing scene files (see scene.hpp).
#include "r3d/mesher/scene.hpp"

#include "r3d/common/yaml.hpp"
#include "r3d/geometry/shape_yaml.hpp"

#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include <set>
#include <stdexcept>

namespace r3d::mesher {

MeshScene load_mesh_scene(const std::string& path) {
    const auto root = yaml::Node::load_file(path);
    root.expect_keys({"mesh", "bodies"});
    const std::string base = std::filesystem::path(path).parent_path().string();
    MeshScene sc;
    const auto m = root["mesh"];
    m.expect_keys({"size", "target_tets", "seed", "optimise", "relax_steps", "optimise_passes",
                   "grading", "curvature", "thickness", "advanced"});
    if (m.has("size") == m.has("target_tets"))
        m.fail("give exactly one of 'size' (m) and 'target_tets'");
    MeshOptions& o = sc.options;
    o.place.seed = static_cast<std::uint64_t>(m.integer_or("seed", 1, yaml::Range::non_negative()));
    o.optimise_enabled = m.boolean_or("optimise", true);
    o.relax.max_steps =
        static_cast<int>(m.integer_or("relax_steps", 100, yaml::Range::closed(0, 100000)));
    o.optimise.passes =
        static_cast<int>(m.integer_or("optimise_passes", 8, yaml::Range::closed(0, 1000)));
    for (const auto& b : root.sequence("bodies")) {
        b.expect_keys({"name", "region", "shape"});
        MeshBody body;
        body.name = b.string("name");
        body.region = static_cast<int>(b.integer_or("region", 1, yaml::Range::closed(0, 1e9)));
        body.shape = geometry::parse_shape(b["shape"], base);
        sc.bodies.push_back(std::move(body));
    }
    if (sc.bodies.empty())
        root["bodies"].fail("needs at least one body");
    std::set<std::string> names;
    for (std::size_t i = 0; i < sc.bodies.size(); ++i)
        if (!names.insert(sc.bodies[i].name).second)
            root.sequence("bodies")[i].fail("duplicate body name '" + sc.bodies[i].name + "'");
    if (const auto a = m.optional("advanced")) {
        // Tuning of the dynamic method (defaults in nodes.hpp); all ratios are to the size h.
        a->expect_keys({"lattice_ratio",  "surface_spacing",   "surface_gap",    "r0_ratio",
                        "free_depth",     "interior_gap",      "peel_below",     "insert_above",
                        "gradient_below", "smooth_below",      "mean_above",     "flip_below",
                        "collapse_below", "polish_mean_above", "odt_iterations", "odt_surface",
                        "shell_rings",    "shell_depth",       "shell_axial",    "repair_rounds",
                        "mean_polish",    "mean_polish_floor", "lattice",        "lattice_shift"});
        const auto pos = yaml::Range::positive();
        o.place.lattice_ratio = a->number_or("lattice_ratio", o.place.lattice_ratio, pos);
        if (a->has("lattice")) {
            const std::string l = a->string_or("lattice", "bcc");
            const auto lat = lattice_from_name(l);
            if (!lat)
                (*a)["lattice"].fail("must be one of bcc, a15, c15; got '" + l + "'");
            o.place.lattice = *lat;
        }
        if (const auto ls = a->optional("lattice_shift")) {
            const auto e = ls->elements();
            if (e.size() != 3)
                ls->fail(
                    fmt::format("needs 3 fractions of the cell edge (x, y, z), got {}", e.size()));
            const yaml::Range frac{0.0, 1.0, false, true};
            o.place.lattice_shift = {e[0].as_number(frac), e[1].as_number(frac),
                                     e[2].as_number(frac)};
        }
        o.place.surface_spacing = a->number_or("surface_spacing", o.place.surface_spacing, pos);
        o.place.surface_gap = a->number_or("surface_gap", o.place.surface_gap, pos);
        o.relax.r0_ratio = a->number_or("r0_ratio", o.relax.r0_ratio, pos);
        o.relax.free_depth = a->number_or("free_depth", o.relax.free_depth, pos);
        o.relax.interior_gap = a->number_or("interior_gap", o.relax.interior_gap, pos);
        o.peel_below = a->number_or("peel_below", o.peel_below, yaml::Range::closed(0, 1));
        o.insert_above = a->number_or("insert_above", o.insert_above, pos);
        o.optimise.gradient_below =
            a->number_or("gradient_below", o.optimise.gradient_below, yaml::Range::closed(0, 1));
        o.optimise.mean_above =
            a->number_or("mean_above", o.optimise.mean_above, yaml::Range::closed(0, 1));
        o.optimise.smooth_below =
            a->number_or("smooth_below", o.optimise.smooth_below, yaml::Range::closed(0, 1));
        o.optimise.polish_mean_above = a->number_or(
            "polish_mean_above", o.optimise.polish_mean_above, yaml::Range::closed(0, 1));
        o.optimise.flip_below =
            a->number_or("flip_below", o.optimise.flip_below, yaml::Range::closed(0, 1));
        o.optimise.collapse_below =
            a->number_or("collapse_below", o.optimise.collapse_below, yaml::Range::closed(0, 1));
        o.odt_iterations =
            static_cast<int>(a->integer_or("odt_iterations", 0, yaml::Range::closed(0, 100)));
        o.optimise.mean_polish_iterations = static_cast<int>(a->integer_or(
            "mean_polish", o.optimise.mean_polish_iterations, yaml::Range::closed(0, 10000)));
        o.optimise.mean_polish_floor = a->number_or(
            "mean_polish_floor", o.optimise.mean_polish_floor, yaml::Range::closed(0, 1));
        o.repair_rounds = static_cast<int>(
            a->integer_or("repair_rounds", o.repair_rounds, yaml::Range::closed(0, 100)));
        o.odt_surface = a->boolean_or("odt_surface", o.odt_surface);
        // The structured cylinder shell: ring and plane spacings / (a / sqrt(2)), node counts.
        const auto spacing = yaml::Range::closed(0.25, 4.0);
        o.place.shell_depth = a->number_or("shell_depth", o.place.shell_depth, spacing);
        o.place.shell_axial = a->number_or("shell_axial", o.place.shell_axial, spacing);
        if (const auto rs = a->optional("shell_rings")) {
            const auto rings = rs->elements();
            if (rings.empty() || rings.size() > 64)
                rs->fail(fmt::format("needs 1 to 64 rings (the surface ring first), got {}",
                                     rings.size()));
            for (const auto& e : rings)
                o.place.shell_rings.push_back(
                    static_cast<int>(e.as_integer(yaml::Range::closed(3, 100000))));
        } else {
            for (const char* k : {"shell_depth", "shell_axial"})
                if (a->has(k))
                    (*a)[k].fail("applies to the cylinder shell only: needs 'shell_rings'");
        }
    }
    if (m.has("size")) {
        o.size = m.number("size", yaml::Range::positive());
    } else {
        sc.target_tets = m.number("target_tets", yaml::Range::closed(10, 1e9));
        double vol = 0;
        for (const auto& b : sc.bodies) {
            const auto e = b.shape->exact_volume();
            vol += e ? *e : geometry::estimate_volume(*b.shape, 1e6);
        }
        if (!(vol > 0))
            m["target_tets"].fail("the object has no volume to fill");
        o.size = size_for_tets(vol, sc.target_tets, o.place.lattice_ratio);
    }
    if (const auto g = m.optional("grading")) {
        g->expect_keys({"h_max", "rate"});
        o.place.sizing.h_max = g->number("h_max", yaml::Range::positive());
        o.place.sizing.grading = g->number("rate", yaml::Range::positive());
        if (o.place.sizing.h_max <= o.size)
            (*g)["h_max"].fail("must exceed the mesh size " + std::to_string(o.size) + " m");
    }
    if (const auto cv = m.optional("curvature")) {
        // h <= fraction * r on cylinder and sphere surfaces of radius r, graded back at `rate`.
        cv->expect_keys({"fraction", "rate"});
        o.place.sizing.curvature = cv->number("fraction", yaml::Range::positive());
        o.place.sizing.curvature_rate =
            cv->number_or("rate", o.place.sizing.curvature_rate, yaml::Range::positive());
        if (m.has("grading"))
            (*cv).fail("cannot be combined with 'grading' (not implemented)");
    }
    if (const auto th = m.optional("thickness")) {
        // h <= t / across in every wall, rod or gap of thickness t < across * h.
        th->expect_keys({"across", "rate", "min"});
        o.place.sizing.thickness = th->number("across", yaml::Range::closed(1.0, 20.0));
        o.place.sizing.thickness_rate =
            th->number_or("rate", o.place.sizing.thickness_rate, yaml::Range::positive());
        o.place.sizing.thickness_min = th->number_or("min", 0.25 * o.size, yaml::Range::positive());
        if (o.place.sizing.thickness_min >= o.size)
            (*th)["min"].fail(fmt::format("must be below the mesh size {:g} m, got {:g}", o.size,
                                          o.place.sizing.thickness_min));
        if (o.place.sizing.thickness_min < 0.05 * o.size)
            (*th)["min"].fail(fmt::format("must be at least a twentieth of the mesh size {:g} m "
                                          "(the finer lattice fills the whole box), got {:g}",
                                          o.size, o.place.sizing.thickness_min));
        if (m.has("grading"))
            (*th).fail("cannot be combined with 'grading' (not implemented)");
    }
    {
        // A size the object cannot hold, named by its field (place_nodes checks it again); with
        // `thickness`, the finest size it allows is what must fit.
        geometry::Aabb bb;
        for (const auto& b : sc.bodies)
            bb.add(b.shape->bounds());
        const geometry::Vec3 sz = bb.size();
        const double smallest = std::min({sz.x, sz.y, sz.z});
        const std::string why =
            fmt::format("is larger than half the object's smallest extent ({:g} m)", smallest);
        const double finest = o.place.sizing.thickness > 0 ? o.place.sizing.thickness_min : o.size;
        if (!bb.empty() && finest > 0.5 * smallest) {
            if (o.place.sizing.thickness > 0)
                m["thickness"].fail(fmt::format("the finest size {:g} m {}", finest, why));
            if (m.has("size"))
                m["size"].fail(fmt::format("mesh size {:g} m {}", o.size, why));
            m["target_tets"].fail(fmt::format("{:g} tets give a mesh size of {:g} m, which {}",
                                              sc.target_tets, o.size, why));
        }
    }
    if (!o.place.shell_rings.empty() &&
        (m.has("grading") || m.has("curvature") || m.has("thickness")))
        m["advanced"]["shell_rings"].fail(
            "needs a uniform size: cannot be combined with 'grading', 'curvature' or 'thickness'");
    if (o.place.lattice != Lattice::bcc && m.has("grading"))
        m["advanced"]["lattice"].fail("cannot be combined with 'grading' (only with a uniform, "
                                      "curvature or thickness size)");
    sc.echo = root.dump();
    return sc;
}

} // namespace r3d::mesher
