#include "r3d/io/scene.hpp"

#include "eoslab/material.hpp"
#include "r3d/common/log.hpp"
#include "r3d/io/eos_table.hpp"
#include "r3d/mesh/box.hpp"
#include "r3d/mesh/gmsh.hpp"
#include "r3d/mesher/domain.hpp"
#include "r3d/mesher/mesher.hpp"
#include "r3d/mesher/scene.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace r3d::io {
namespace {

using yaml::Node;
using yaml::Range;

std::shared_ptr<const physics::Eos> parse_eos(const Node& n, double rho0,
                                              const std::string& base_dir) {
    const std::string type = n.choice("type", {"linear", "mie_gruneisen", "table"});
    if (type == "table") {
        n.expect_keys({"type", "file"});
        std::filesystem::path p = n.string("file");
        if (p.is_relative())
            p = std::filesystem::path(base_dir) / p;
        try {
            return std::make_shared<physics::TableEos>(read_eos_table(p.string(), rho0));
        } catch (const std::exception& e) { // missing file, bad dataset, bad grid
            n["file"].fail(e.what());
        }
    }
    if (type == "linear") {
        n.expect_keys({"type", "K"});
        return std::make_shared<physics::LinearEos>(
            physics::LinearEosParams{.rho0 = rho0, .K = n.number("K", Range::positive())});
    }
    n.expect_keys({"type", "C0", "S1", "S2", "S3", "gamma0", "b"});
    physics::MieGruneisenParams p;
    p.rho0 = rho0;
    p.C0 = n.number("C0", Range::positive());
    p.S1 = n.number("S1", Range::non_negative());
    p.S2 = n.number_or("S2", 0.0);
    p.S3 = n.number_or("S3", 0.0);
    p.gamma0 = n.number("gamma0", Range::non_negative());
    p.b = n.number_or("b", 0.0);
    return std::make_shared<physics::MieGruneisenEos>(p);
}

std::shared_ptr<const physics::Strength> parse_strength(const Node& n) {
    const std::string type =
        n.choice("type", {"none", "elastic", "perfectly_plastic", "johnson_cook"});
    if (type == "none") {
        n.expect_keys({"type"});
        return std::make_shared<physics::NoStrength>();
    }
    if (type == "elastic") {
        n.expect_keys({"type", "G"});
        return std::make_shared<physics::ElasticStrength>(n.number("G", Range::positive()));
    }
    if (type == "perfectly_plastic") {
        n.expect_keys({"type", "G", "Y0"});
        return std::make_shared<physics::PerfectlyPlasticStrength>(
            n.number("G", Range::positive()), n.number("Y0", Range::non_negative()));
    }
    n.expect_keys({"type", "G", "A", "B", "n", "C", "m", "Tm", "Tr", "eps_dot0"});
    physics::JohnsonCookParams p;
    p.G = n.number("G", Range::positive());
    p.A = n.number("A", Range::non_negative());
    p.B = n.number("B", Range::non_negative());
    p.n = n.number("n", Range::positive());
    p.C = n.number("C", Range::non_negative());
    p.m = n.number("m", Range::positive());
    p.Tr = n.number_or("Tr", 293.0, Range::positive());
    p.Tm = n.number("Tm", Range::greater_than(p.Tr));
    p.eps_dot0 = n.number_or("eps_dot0", 1.0, Range::positive());
    return std::make_shared<physics::JohnsonCookStrength>(p);
}

std::array<double, 3> nonzero_direction(const Node& parent, std::string_view key) {
    const auto v = parent.vec3(key);
    const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(len > 1e-12))
        parent[key].fail(
            fmt::format("must have non-zero length, got [{}, {}, {}]", v[0], v[1], v[2]));
    return {v[0] / len, v[1] / len, v[2] / len};
}

/// A body's mesh from a mesher scene file (`reactor3d mesh` input): meshed here, in process, by
/// the dynamic method; regions are the scene bodies' `region` labels.
mesh::TetMesh geometry_mesh(const Node& gn, const std::string& base_dir) {
    std::filesystem::path p = gn.as_string();
    if (p.is_relative())
        p = std::filesystem::path(base_dir) / p;
    if (!std::filesystem::exists(p))
        gn.fail(fmt::format("geometry file '{}' does not exist", p.string()));
    try {
        const mesher::MeshScene sc = mesher::load_mesh_scene(p.string());
        const double h = sc.options.size;
        mesher::Domain d(sc.bodies, {.probe = 0.5 * h, .step = 0.1 * h});
        const mesher::MeshResult res = mesher::mesh_domain(d, sc.options);
        const auto& g = res.grid;
        mesh::TetMesh m;
        m.x = g.x;
        m.y = g.y;
        m.z = g.z;
        m.tets = g.tets;
        m.region = g.region;
        log::info("geometry {}: {} nodes, {} tets (h = {:g} m) in {:.1f} s", p.string(),
                  m.num_nodes(), m.num_tets(), h, res.stats.t_total);
        mesh::check_elements(m, p.string());
        return m;
    } catch (const yaml::InputError&) {
        throw; // already names the geometry file, line and field
    } catch (const std::exception& e) {
        gn.fail(fmt::format("meshing {} failed: {}", p.string(), e.what()));
    }
}

mesh::TetMesh body_mesh(const Node& b, const std::string& base_dir, std::int32_t region) {
    const int sources = int(b.has("box")) + int(b.has("mesh")) + int(b.has("geometry"));
    const bool has_box = b.has("box");
    if (sources != 1)
        b.fail("needs exactly one of 'box' (generated), 'mesh' (a .msh file) or 'geometry' (a "
               "mesher scene file)");
    if (b.has("geometry"))
        return geometry_mesh(b["geometry"], base_dir);
    if (has_box) {
        const Node bx = b["box"];
        bx.expect_keys({"origin", "size", "cells", "tets_per_hex"});
        mesh::BoxSpec spec;
        spec.origin = bx.vec3_or("origin", {0.0, 0.0, 0.0});
        spec.size = bx.vec3("size", Range::positive());
        const auto cells = bx.numbers("cells", 3, Range::closed(1, 1e5));
        for (int d = 0; d < 3; ++d) {
            if (cells[d] != std::floor(cells[d]))
                bx["cells"].fail(fmt::format("expected whole numbers, got {}", cells[d]));
            spec.cells[d] = static_cast<int>(cells[d]);
        }
        spec.tets_per_hex = static_cast<int>(bx.integer_or("tets_per_hex", 6, Range::closed(5, 6)));
        spec.region = region;
        auto m = mesh::make_box(spec);
        try { // a box far thinner along one axis than along another (size 1e-300 m)
            mesh::check_elements(m, "the generated box");
        } catch (const mesh::MeshError& e) {
            bx["size"].fail(fmt::format("cells of {:.6g} x {:.6g} x {:.6g} m make degenerate "
                                        "tetrahedra ({})",
                                        spec.size[0] / spec.cells[0], spec.size[1] / spec.cells[1],
                                        spec.size[2] / spec.cells[2], e.what()));
        }
        return m;
    }
    const Node mn = b["mesh"];
    std::filesystem::path p = mn.as_string();
    if (p.is_relative())
        p = std::filesystem::path(base_dir) / p;
    try {
        auto m = mesh::read_gmsh(p.string());
        mesh::check_elements(m, p.string());
        if (m.num_tets() == 0)
            mn.fail(fmt::format("{} contains no tetrahedra", p.string()));
        return m;
    } catch (const mesh::MeshError& e) {
        mn.fail(e.what());
    }
}

int axis_index(const Node& n) {
    const std::string a = n.choice("axis", {"x", "y", "z"});
    return a == "x" ? 0 : a == "y" ? 1 : 2;
}

/// {value, unit, ...} parameter `key` of an eos_lab material file block, unit checked.
double file_param(const Node& block, std::string_view key, std::string_view unit, Range r) {
    const Node p = block[key];
    const std::string u = p.string("unit");
    if (u != unit)
        p["unit"].fail(fmt::format("unit '{}' where '{}' is expected (values are SI)", u, unit));
    return p.number("value", r);
}

/// A value of the material's `failure:` block: a number, or `file` for the eos_lab material
/// file's own (cited) value `failure.<file_key>`.
double failure_value(const Node& n, std::string_view key, const eoslab::Material* f,
                     std::string_view file_key, std::string_view unit, Range r) {
    const Node v = n[key];
    if (v.is_scalar() && v.as_string() == "file") {
        if (!f || !f->failure || !f->failure->has(file_key))
            v.fail(fmt::format("'file' needs a material file with failure.{}{}", file_key,
                               f ? fmt::format(" ({} has none)", f->file) : ""));
        return file_param(*f->failure, file_key, unit, r);
    }
    return v.as_number(r);
}

/// failure: {spall, tuler_butcher, plastic_strain, johnson_cook, principal_stress, distortion,
/// distortion_dt_ratio} (solver/README.md, "Failure and particles").
physics::FailureParams parse_failure(const Node& n, const eoslab::Material* f) {
    n.expect_keys({"spall", "tuler_butcher", "plastic_strain", "johnson_cook", "principal_stress",
                   "distortion", "distortion_dt_ratio"});
    physics::FailureParams p;
    p.enabled = true;
    if (n.has("spall"))
        p.p_spall = failure_value(n, "spall", f, "spall_strength", "Pa", Range::positive());
    if (auto tb = n.optional("tuler_butcher")) {
        tb->expect_keys({"sigma0", "lambda", "K"});
        p.tuler_butcher = true;
        p.tb_sigma0 = tb->number("sigma0", Range::non_negative());
        p.tb_lambda = tb->number("lambda", Range::positive());
        p.tb_K = tb->number("K", Range::positive());
    }
    if (n.has("plastic_strain"))
        p.plastic_strain = n.number("plastic_strain", Range::positive());
    if (n.has("principal_stress"))
        p.principal_stress =
            failure_value(n, "principal_stress", f, "principal_stress", "Pa", Range::positive());
    if (n.has("johnson_cook")) {
        p.johnson_cook = true;
        const Node jc = n["johnson_cook"];
        if (jc.is_scalar() && jc.as_string() == "file") {
            if (!f || !f->failure || !f->failure->has("johnson_cook_damage"))
                jc.fail(fmt::format("'file' needs a material file with "
                                    "failure.johnson_cook_damage{}",
                                    f ? fmt::format(" ({} has none)", f->file) : ""));
            const Node d = (*f->failure)["johnson_cook_damage"];
            p.D1 = file_param(d, "D1", "1", Range::any());
            p.D2 = file_param(d, "D2", "1", Range::any());
            p.D3 = file_param(d, "D3", "1", Range::any());
            p.D4 = file_param(d, "D4", "1", Range::any());
            p.D5 = file_param(d, "D5", "1", Range::any());
            // Reference rate and temperatures of the file's Johnson-Cook strength block.
            if (f->strength && f->strength->has("johnson_cook")) {
                const Node s = (*f->strength)["johnson_cook"];
                if (s.has("eps_dot0"))
                    p.jc_eps_dot0 = file_param(s, "eps_dot0", "1/s", Range::positive());
                if (s.has("Tr"))
                    p.jc_Tr = file_param(s, "Tr", "K", Range::positive());
                if (s.has("Tm"))
                    p.jc_Tm = file_param(s, "Tm", "K", Range::positive());
            }
        } else {
            jc.expect_keys({"D1", "D2", "D3", "D4", "D5", "eps_dot0", "Tr", "Tm"});
            p.D1 = jc.number("D1");
            p.D2 = jc.number("D2");
            p.D3 = jc.number("D3");
            p.D4 = jc.number("D4");
            p.D5 = jc.number("D5");
            p.jc_eps_dot0 = jc.number_or("eps_dot0", 1.0, Range::positive());
            p.jc_Tr = jc.number_or("Tr", 293.0, Range::positive());
            p.jc_Tm = jc.number_or("Tm", 0.0, Range::non_negative());
        }
    }
    p.distortion = n.boolean_or("distortion", true);
    p.dt_ratio = n.number_or("distortion_dt_ratio", 1e-3, {0.0, 1.0, true, true});
    return p;
}

/// `strain_rate: total | plastic` [total]: which rate the Johnson-Cook rate factor sees (only
/// for a johnson_cook strength; anything else with the key is an error).
void apply_strain_rate(physics::Material& m, const Node& n) {
    if (!n.has("strain_rate"))
        return;
    const std::string form = n.choice("strain_rate", {"total", "plastic"});
    const auto* jc = dynamic_cast<const physics::JohnsonCookStrength*>(m.strength.get());
    if (jc == nullptr)
        n["strain_rate"].fail(fmt::format("strain_rate applies to a johnson_cook strength, not {}",
                                          m.strength->name()));
    auto p = jc->params();
    p.plastic_rate = form == "plastic";
    m.strength = std::make_shared<physics::JohnsonCookStrength>(p);
}

/// A material named by an eos_lab material file plus EOS and strength choices:
///   {file: Cu, eos: mie_gruneisen | linear | {type: table, file: ...}, strength: none | elastic
///    | perfectly_plastic | johnson_cook | {type: ..., explicit constants}, cv, T0,
///    taylor_quinney}
/// rho0, T0 and cv (= the file's cp; c_v and c_p of a solid differ by ~1-3%) come from the file.
physics::Material material_from_file(const std::string& name, const Node& n,
                                     const std::string& base_dir) {
    n.expect_keys(
        {"file", "eos", "strength", "strain_rate", "cv", "T0", "taylor_quinney", "failure"});
    eoslab::Material f;
    try {
        std::string file = n.string("file");
        const bool is_path = file.ends_with(".yaml") || file.find('/') != std::string::npos;
        if (is_path && std::filesystem::path(file).is_relative())
            file = (std::filesystem::path(base_dir) / file).string();
        f = eoslab::load_material(file, {base_dir});
    } catch (const yaml::InputError& e) {
        n["file"].fail(e.what());
    }
    physics::Material m;
    m.name = name;
    m.rho0 = f.ambient.rho0;
    const Node eos = n["eos"];
    if (eos.is_map()) {
        m.eos = parse_eos(eos, m.rho0, base_dir);
    } else {
        const std::string type = n.choice("eos", {"linear", "mie_gruneisen"});
        if (type == "linear") {
            m.eos = std::make_shared<physics::LinearEos>(
                physics::LinearEosParams{.rho0 = m.rho0, .K = f.ambient.Ks});
        } else {
            if (!f.mie_gruneisen)
                eos.fail(fmt::format("{} has no mie_gruneisen block", f.file));
            const auto& g = *f.mie_gruneisen;
            m.eos = std::make_shared<physics::MieGruneisenEos>(
                physics::MieGruneisenParams{.rho0 = m.rho0,
                                            .C0 = g.C0,
                                            .S1 = g.S1,
                                            .S2 = g.S2,
                                            .S3 = g.S3,
                                            .gamma0 = g.gamma0,
                                            .b = g.b});
        }
    }
    const Node st = n["strength"];
    if (st.is_map()) {
        m.strength = parse_strength(st);
    } else {
        const std::string type =
            n.choice("strength", {"none", "elastic", "perfectly_plastic", "johnson_cook"});
        if (type == "none") {
            m.strength = std::make_shared<physics::NoStrength>();
        } else {
            if (!f.strength)
                st.fail(fmt::format("{} has no strength block", f.file));
            const Node& b = *f.strength;
            const double G = file_param(b, "G0", "Pa", Range::positive());
            if (type == "elastic") {
                m.strength = std::make_shared<physics::ElasticStrength>(G);
            } else if (type == "perfectly_plastic") {
                m.strength = std::make_shared<physics::PerfectlyPlasticStrength>(
                    G, file_param(b, "Y0", "Pa", Range::non_negative()));
            } else {
                const Node jc = b["johnson_cook"];
                physics::JohnsonCookParams p;
                p.G = G;
                p.A = file_param(jc, "A", "Pa", Range::non_negative());
                p.B = file_param(jc, "B", "Pa", Range::non_negative());
                p.n = file_param(jc, "n", "1", Range::positive());
                p.C = file_param(jc, "C", "1", Range::non_negative());
                p.m = file_param(jc, "m", "1", Range::positive());
                p.Tr = jc.has("Tr") ? file_param(jc, "Tr", "K", Range::positive()) : 293.0;
                p.Tm = file_param(jc, "Tm", "K", Range::greater_than(p.Tr));
                p.eps_dot0 =
                    jc.has("eps_dot0") ? file_param(jc, "eps_dot0", "1/s", Range::positive()) : 1.0;
                m.strength = std::make_shared<physics::JohnsonCookStrength>(p);
            }
        }
    }
    m.cv = n.number_or("cv", f.ambient.cp, Range::non_negative());
    m.T0 = n.number_or("T0", f.ambient.T0, Range::positive());
    m.taylor_quinney = n.number_or("taylor_quinney", 0.9, Range::closed(0.0, 1.0));
    apply_strain_rate(m, n);
    if (n.has("failure"))
        m.failure = parse_failure(n["failure"], &f);
    return m;
}

} // namespace

physics::Material parse_material(const std::string& name, const Node& n,
                                 const std::string& base_dir) {
    if (n.has("file"))
        return material_from_file(name, n, base_dir);
    n.expect_keys(
        {"rho0", "eos", "strength", "strain_rate", "cv", "T0", "taylor_quinney", "failure"});
    physics::Material m;
    m.name = name;
    m.rho0 = n.number("rho0", Range::positive());
    m.eos = parse_eos(n["eos"], m.rho0, base_dir);
    m.strength = parse_strength(n["strength"]);
    m.cv = n.number_or("cv", 0.0, Range::non_negative());
    m.T0 = n.number_or("T0", 293.0, Range::positive());
    m.taylor_quinney = n.number_or("taylor_quinney", 0.9, Range::closed(0.0, 1.0));
    apply_strain_rate(m, n);
    if (n.has("failure"))
        m.failure = parse_failure(n["failure"], nullptr);
    return m;
}

Scene parse_scene(const std::string& text, const std::string& name, const std::string& base_dir) {
    const Node root = Node::load_string(text, name);
    root.expect_keys({"end_time", "max_cycles", "courant", "dt_growth", "viscosity", "output",
                      "materials", "bodies", "walls", "symmetry", "velocity_bcs", "contact",
                      "gravity", "energy_check", "particles", "mass_scaling"});
    Scene sc;
    sc.source_name = name;
    sc.resolved_yaml = root.dump();
    sc.source_text = text;
    sc.base_dir = base_dir;
    auto& model = sc.model;
    sc.end_time = root.number("end_time", Range::positive());
    sc.max_cycles = root.integer_or("max_cycles", 0, Range::closed(0, 1e15));
    model.energy_check = root.number_or("energy_check", 0.01, Range::closed(0.0, 1.0));
    // Above 1 the explicit scheme is unstable on these meshes; values up to 4 are accepted (with a
    // warning) so that the blow-up detection can be exercised from a scene.
    model.courant = root.number_or("courant", 0.6, {0.0, 4.0, true, false});
    if (model.courant > 1.0)
        log::warn("{}: courant = {:g} exceeds the stability limit 1: expect a blow-up",
                  root["courant"].where(), model.courant);
    model.dt_growth = root.number_or("dt_growth", 1.1, Range::closed(1.0, 2.0));
    if (auto ms = root.optional("mass_scaling")) {
        ms->expect_keys({"time_step", "max_added_mass"});
        model.mass_scaling_dt = ms->number("time_step", Range::positive());
        model.mass_scaling_max_added =
            ms->number_or("max_added_mass", 0.01, Range::closed(0.0, 1.0));
    }
    if (auto v = root.optional("viscosity")) {
        v->expect_keys({"linear", "quadratic"});
        model.viscosity.linear = v->number_or("linear", 0.06, Range::non_negative());
        model.viscosity.quadratic = v->number_or("quadratic", 1.5, Range::non_negative());
    }

    // Output: frames at `times` or every `interval` (always including t = 0 and end_time).
    if (auto o = root.optional("output")) {
        o->expect_keys({"interval", "times", "energy_every", "checkpoint_interval"});
        if (o->has("interval") && o->has("times"))
            o->fail("give either 'interval' or 'times', not both");
        if (o->has("interval")) {
            const double dt = o->number("interval", Range::positive());
            if (sc.end_time / dt > 1e5)
                (*o)["interval"].fail(
                    fmt::format("gives {:.3g} frames for end_time {:g} s; at most 1e5 allowed",
                                sc.end_time / dt, sc.end_time));
            for (long k = 0; static_cast<double>(k) * dt < sc.end_time * (1.0 - 1e-12); ++k)
                sc.output_times.push_back(static_cast<double>(k) * dt);
        } else if (o->has("times")) {
            const auto ts = (*o)["times"].as_numbers(Range::closed(0.0, sc.end_time));
            for (std::size_t i = 1; i < ts.size(); ++i)
                if (!(ts[i] > ts[i - 1]))
                    (*o)["times"].fail("times must be strictly increasing");
            sc.output_times = ts;
        }
        sc.energy_every =
            static_cast<int>(o->integer_or("energy_every", 10, Range::closed(1, 1e9)));
        sc.checkpoint_interval = o->number_or("checkpoint_interval", 0.0, Range::non_negative());
    }
    if (sc.output_times.empty() || sc.output_times.front() > 0.0)
        sc.output_times.insert(sc.output_times.begin(), 0.0);
    if (sc.output_times.back() < sc.end_time)
        sc.output_times.push_back(sc.end_time);

    // Materials by name.
    std::map<std::string, int> mat_index;
    const Node mats = root["materials"];
    for (const auto& [mname, mnode] : mats.entries()) {
        mat_index[mname] = static_cast<int>(model.materials.size());
        try {
            model.materials.push_back(parse_material(mname, mnode, base_dir));
        } catch (const std::invalid_argument& e) { // parameter combinations the ranges miss
            mnode.fail(e.what());
        }
        sc.material_names.push_back(mname);
    }
    if (model.materials.empty())
        mats.fail("at least one material is required");

    // Bodies.
    const auto bodies = root.sequence("bodies");
    if (bodies.empty())
        root["bodies"].fail("at least one body is required");
    for (std::size_t i = 0; i < bodies.size(); ++i) {
        const Node& b = bodies[i];
        b.expect_keys({"name", "material", "materials", "box", "mesh", "geometry", "velocity",
                       "angular_velocity", "formulation", "element_weight"});
        auto material_named = [&](const Node& n) {
            const std::string mat = n.as_string();
            auto it = mat_index.find(mat);
            if (it == mat_index.end()) {
                std::vector<std::string> names(sc.material_names);
                const std::string near = yaml::nearest(mat, names);
                n.fail(near.empty()
                           ? fmt::format("unknown material '{}'", mat)
                           : fmt::format("unknown material '{}'; did you mean '{}'?", mat, near));
            }
            return it->second;
        };
        if (b.has("material") == b.has("materials"))
            b.fail("needs exactly one of 'material' (one for the body) or 'materials' (a map "
                   "region -> material)");
        const int body_material = b.has("material") ? material_named(b["material"]) : -1;
        const auto m = body_mesh(b, base_dir, static_cast<std::int32_t>(i));
        const auto formulation =
            b.choice_or("formulation", "constant_strain", {"constant_strain", "nodal_pressure"}) ==
                    "nodal_pressure"
                ? time::Formulation::nodal_pressure
                : time::Formulation::constant_strain;
        double element_weight = 0.0;
        if (b.has("element_weight")) {
            if (formulation != time::Formulation::nodal_pressure)
                b["element_weight"].fail("needs formulation: nodal_pressure (it weights the "
                                         "element's own volume against the nodal average)");
            element_weight = b.number("element_weight", Range::closed(0.0, 1.0));
        }
        const std::string body_name = b.string_or("name", fmt::format("body{}", i));
        const auto v0 = b.vec3_or("velocity", {0, 0, 0});
        const auto w0 = b.vec3_or("angular_velocity", {0, 0, 0});
        if (body_material >= 0) {
            const int bi = model.add_body(body_name, m, body_material, v0, w0, formulation);
            model.bodies[static_cast<std::size_t>(bi)].element_weight = element_weight;
            continue;
        }
        // Materials by region: every region of the mesh must be named.
        const Node mm = b["materials"];
        mm.expect_map();
        std::map<std::int32_t, int> by_region;
        for (const auto& [key, val] : mm.entries()) {
            std::int32_t r = 0;
            const auto [ptr, ec] = std::from_chars(key.data(), key.data() + key.size(), r);
            if (ec != std::errc() || ptr != key.data() + key.size())
                mm.fail(fmt::format("keys are region numbers, got '{}'", key));
            by_region[r] = material_named(val);
        }
        std::vector<std::int32_t> elem_mats(m.num_tets());
        std::map<std::int32_t, std::size_t> present;
        for (std::size_t e = 0; e < m.num_tets(); ++e)
            ++present[m.region[e]];
        for (const auto& [r, count] : present)
            if (!by_region.count(r)) {
                std::string list;
                for (const auto& [r2, c2] : present)
                    list += fmt::format("{}{} ({} tets)", list.empty() ? "" : ", ", r2, c2);
                mm.fail(fmt::format("region {} has no material; the mesh has regions {}", r, list));
            }
        for (const auto& [r, mat] : by_region)
            if (!present.count(r))
                mm.fail(fmt::format("region {} is not in the mesh", r));
        for (std::size_t e = 0; e < m.num_tets(); ++e)
            elem_mats[e] = by_region[m.region[e]];
        const int bi = model.add_body(body_name, m, elem_mats, v0, w0, formulation);
        model.bodies[static_cast<std::size_t>(bi)].element_weight = element_weight;
    }

    if (auto pb = root.optional("particles")) {
        pb->expect_keys({"stiffness", "restitution", "friction", "faces", "soft"});
        model.particles.stiffness = pb->number("stiffness", Range::positive());
        model.particles.restitution = pb->number("restitution", {0.0, 1.0, true, false});
        model.particles.friction = pb->number("friction", Range::non_negative());
        model.particles.faces = pb->boolean_or("faces", true);
        model.particles.soft = pb->boolean_or("soft", true);
    }
    if (auto ws = root.optional("walls"))
        for (const auto& w : ws->elements()) {
            w.expect_keys({"point", "normal", "velocity", "friction"});
            contact::RigidWall wall;
            wall.point = w.vec3("point");
            wall.normal = nonzero_direction(w, "normal");
            wall.velocity = w.vec3_or("velocity", {0, 0, 0});
            wall.friction = w.number_or("friction", 0.0, Range::non_negative());
            model.walls.push_back(wall);
        }
    // Prescribed velocities: the nodes of a body (or of all bodies) inside an axis-aligned box.
    if (auto vs = root.optional("velocity_bcs"))
        for (const auto& v : vs->elements()) {
            v.expect_keys({"body", "box", "velocity", "angular_velocity", "center", "components"});
            time::PrescribedVelocity bc;
            bc.velocity = v.vec3_or("velocity", {0, 0, 0});
            bc.angular_velocity = v.vec3_or("angular_velocity", {0, 0, 0});
            bc.center = v.vec3_or("center", {0, 0, 0});
            if (v.has("components")) {
                bc.components = {false, false, false};
                for (const auto& c : v["components"].elements()) {
                    const std::string k = c.as_string();
                    if (k != "x" && k != "y" && k != "z")
                        c.fail(fmt::format("expected x, y or z, got '{}'", k));
                    bc.components[k[0] - 'x'] = true;
                }
            }
            std::int32_t n0 = 0, n1 = static_cast<std::int32_t>(model.mesh.num_nodes());
            std::string what = "of any body";
            if (v.has("body")) {
                const std::string body = v.string("body");
                std::vector<std::string> names;
                const time::Body* found = nullptr;
                for (const auto& b : model.bodies) {
                    names.push_back(b.name);
                    if (b.name == body)
                        found = &b;
                }
                if (!found) {
                    const auto near = yaml::nearest(body, names);
                    v["body"].fail(
                        near.empty()
                            ? fmt::format("unknown body '{}'", body)
                            : fmt::format("unknown body '{}'; did you mean '{}'?", body, near));
                }
                n0 = found->node_begin;
                n1 = found->node_end;
                what = fmt::format("of body '{}'", body);
            }
            const Node bx = v["box"];
            bx.expect_keys({"min", "max"});
            const auto lo = bx.vec3("min"), hi = bx.vec3("max");
            const auto& M = model.mesh;
            for (auto a = n0; a < n1; ++a)
                if (M.x[a] >= lo[0] && M.x[a] <= hi[0] && M.y[a] >= lo[1] && M.y[a] <= hi[1] &&
                    M.z[a] >= lo[2] && M.z[a] <= hi[2])
                    bc.nodes.push_back(a);
            if (bc.nodes.empty())
                bx.fail(fmt::format("selects no node {}", what));
            model.prescribed.push_back(std::move(bc));
        }
    if (auto c = root.optional("contact")) {
        c->expect_keys({"enabled", "self", "friction", "penalty", "depth", "soft", "damping"});
        auto& p = model.contact;
        p.enabled = c->has("enabled") ? c->boolean("enabled") : true;
        p.self = c->has("self") && c->boolean("self");
        p.friction = c->number_or("friction", 0.0, Range::non_negative());
        p.penalty = c->number_or("penalty", 0.1, {0.0, 100.0, true, false});
        p.depth = c->number_or("depth", 0.5, {0.0, 1.0, true, false});
        p.soft = c->has("soft") && c->boolean("soft");
        p.damping = c->number_or("damping", 0.0, Range::closed(0.0, 1.0));
    }
    model.gravity = root.vec3_or("gravity", {0.0, 0.0, 0.0});
    if (auto ss = root.optional("symmetry"))
        for (const auto& s : ss->elements()) {
            s.expect_keys({"axis", "position"});
            model.symmetry.push_back({axis_index(s), s.number("position")});
        }
    return sc;
}

Scene load_scene(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw yaml::InputError(fmt::format("{}: cannot open scene file", path));
    std::stringstream ss;
    ss << in.rdbuf();
    const auto dir = std::filesystem::absolute(std::filesystem::path(path)).parent_path().string();
    return parse_scene(ss.str(), path, dir);
}

} // namespace r3d::io
