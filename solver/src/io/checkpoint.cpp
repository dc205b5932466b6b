#include "r3d/io/checkpoint.hpp"

#include "r3d/common/h5.hpp"
#include "r3d/common/log.hpp"
#include "r3d/common/yaml.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <filesystem>
#include <vector>

namespace r3d::io {
namespace {

constexpr const char* kFormat = "reactor3d-checkpoint-2";
constexpr std::array<const char*, 6> kStressNames = {"s_xx", "s_yy", "s_zz",
                                                     "s_xy", "s_yz", "s_zx"};

/// The element arrays by name, in one place for writing and reading.
template <class Elements, class F>
void for_each_element_array(Elements& E, F&& f) {
    f("volume", E.volume);
    f("vbar", E.vbar);
    f("energy", E.energy);
    f("pressure", E.pressure);
    f("q", E.q);
    f("sound_speed", E.sound_speed);
    for (int k = 0; k < 6; ++k)
        f(kStressNames[k], E.s[k]);
    f("eps_p", E.eps_p);
    f("plastic_work", E.plastic_work);
    f("temperature", E.temperature);
    f("corner_force", E.corner_force);
    f("de_scheme", E.de_scheme);
    f("damage", E.damage);
    f("tuler_butcher", E.tuler_butcher);
}

template <class Particles, class F>
void for_each_particle_array(Particles& P, F&& f) {
    f("x", P.x);
    f("y", P.y);
    f("z", P.z);
    f("vx", P.vx);
    f("vy", P.vy);
    f("vz", P.vz);
    f("mass", P.mass);
    f("radius", P.radius);
    f("face_radius", P.face_radius);
    f("energy", P.energy);
}

template <class Nodes, class F>
void for_each_node_array(Nodes& N, F&& f) {
    f("x", N.x);
    f("y", N.y);
    f("z", N.z);
    f("vx", N.vx);
    f("vy", N.vy);
    f("vz", N.vz);
}

h5::File open_checkpoint(const std::string& path) {
    try {
        auto f = h5::File::open_read(path);
        if (!f.root().has_attr("format") || f.root().attr_string("format") != kFormat)
            throw yaml::InputError(fmt::format(
                "{}: not a reactor3d checkpoint (attribute format != '{}')", path, kFormat));
        return f;
    } catch (const h5::Error& e) {
        throw yaml::InputError(fmt::format("checkpoint: {}", e.what()));
    }
}

} // namespace

void write_checkpoint(const std::string& path, const time::Solver& solver,
                      const CheckpointInfo& info) {
    auto f = h5::File::create(path);
    auto root = f.root();
    const auto c = solver.clock();
    root.set_attr("format", kFormat);
    root.set_attr("t", c.t);
    root.set_attr("cycle", c.cycle);
    root.set_attr("dt_prev", c.dt_prev);
    root.set_attr("dt_next", c.dt_next);
    root.set_attr("dt_initial", c.dt_initial);
    root.set_attr("limiting_element", c.limiting.element);
    root.set_attr("limiting_dt", c.limiting.dt);
    root.set_attr("limiting_contact", std::int64_t{c.limiting.contact ? 1 : 0});
    root.set_attr("limiting_viscous", c.limiting.viscous);
    root.set_attr("plastic_work", c.plastic_work);
    root.set_attr("viscous_work", c.viscous_work);
    root.set_attr("wall_work", c.wall_work);
    root.set_attr("contact_work", c.contact_work);
    root.set_attr("body_force_work", c.body_force_work);
    root.set_attr("E0", c.E0);
    root.set_attr("converted", c.converted);
    root.set_attr("particle_work", c.particle_work);
    root.set_attr("next_frame", static_cast<std::int64_t>(info.next_frame));
    root.set_attr("nodes", static_cast<std::int64_t>(solver.nodes().x.size()));
    root.set_attr("tets", static_cast<std::int64_t>(solver.elements().volume.size()));
    root.write_string("scene", info.scene_text);
    root.write_string("scene_name", info.scene_name);
    root.write_string("scene_dir", info.scene_dir);
    auto gn = root.create_group("nodes");
    for_each_node_array(solver.nodes(),
                        [&](const char* name, const std::vector<double>& v) { gn.write(name, v); });
    auto ge = root.create_group("elements");
    for_each_element_array(solver.elements(), [&](const char* name, const std::vector<double>& v) {
        ge.write(name, v);
    });
    {
        const auto& E = solver.elements();
        std::vector<std::int32_t> flags(E.alive.size());
        for (std::size_t e = 0; e < flags.size(); ++e)
            flags[e] = E.alive[e] | (E.failure_cause[e] << 1);
        ge.write("alive_and_cause", flags);
    }
    if (const auto* pc = solver.contact()) {
        gn.write("contact_rest_gap", pc->rest_gap());
        gn.write("contact_rest_face", pc->rest_face());
        gn.write("contact_rest_depth", pc->rest_depth());
    }
    const auto& P = solver.particles().state();
    auto gp = root.create_group("particles");
    gp.set_attr("count", static_cast<std::int64_t>(P.size()));
    if (P.size() > 0) {
        for_each_particle_array(
            P, [&](const char* name, const std::vector<double>& v) { gp.write(name, v); });
        gp.write("material", P.material);
        gp.write("origin", P.origin);
    }
    f.commit();
}

CheckpointInfo read_checkpoint_info(const std::string& path) {
    const auto f = open_checkpoint(path);
    const auto root = f.root();
    CheckpointInfo info;
    info.scene_text = root.read_string("scene");
    info.scene_name = root.read_string("scene_name");
    info.scene_dir = root.read_string("scene_dir");
    info.next_frame = static_cast<std::size_t>(root.attr_int("next_frame"));
    return info;
}

void restore_checkpoint(const std::string& path, time::Solver& solver) {
    const auto f = open_checkpoint(path);
    const auto root = f.root();
    const auto nn = static_cast<std::int64_t>(solver.nodes().x.size());
    const auto ne = static_cast<std::int64_t>(solver.elements().volume.size());
    if (root.attr_int("nodes") != nn || root.attr_int("tets") != ne)
        throw yaml::InputError(fmt::format(
            "{}: checkpoint has {} nodes and {} tets, the scene's mesh {} and {} (did a mesh "
            "file change?)",
            path, root.attr_int("nodes"), root.attr_int("tets"), nn, ne));
    auto load = [&](const h5::Group& g, const char* name, std::vector<double>& dst) {
        const auto a = g.read_doubles(name);
        if (a.values.size() != dst.size())
            throw yaml::InputError(fmt::format("{}: {}/{} has {} values, expected {}", path,
                                               g.path(), name, a.values.size(), dst.size()));
        std::memcpy(dst.data(), a.values.data(), dst.size() * sizeof(double));
    };
    const auto gn = root.open_group("nodes");
    for_each_node_array(solver.mutable_nodes(),
                        [&](const char* name, std::vector<double>& v) { load(gn, name, v); });
    const auto ge = root.open_group("elements");
    for_each_element_array(solver.mutable_elements(),
                           [&](const char* name, std::vector<double>& v) { load(ge, name, v); });
    time::Clock c;
    c.t = root.attr_double("t");
    c.cycle = root.attr_int("cycle");
    c.dt_prev = root.attr_double("dt_prev");
    c.dt_next = root.attr_double("dt_next");
    c.dt_initial = root.attr_double("dt_initial");
    c.limiting = {root.attr_int("limiting_element"), root.attr_double("limiting_dt")};
    if (root.has_attr("limiting_viscous")) { // checkpoints before 2026-12-15 lack the two
        c.limiting.contact = root.attr_int("limiting_contact") != 0;
        c.limiting.viscous = root.attr_double("limiting_viscous");
    }
    c.plastic_work = root.attr_double("plastic_work");
    c.viscous_work = root.attr_double("viscous_work");
    c.wall_work = root.attr_double("wall_work");
    c.contact_work = root.attr_double("contact_work");
    c.body_force_work = root.attr_double("body_force_work");
    c.E0 = root.attr_double("E0");
    c.converted = root.attr_double("converted");
    c.particle_work = root.attr_double("particle_work");
    {
        auto& E = solver.mutable_elements();
        const auto flags = ge.read_int32("alive_and_cause").values;
        if (flags.size() != E.alive.size())
            throw yaml::InputError(
                fmt::format("{}: elements/alive_and_cause has {} values", path, flags.size()));
        for (std::size_t e = 0; e < flags.size(); ++e) {
            E.alive[e] = static_cast<std::uint8_t>(flags[e] & 1);
            E.failure_cause[e] = static_cast<std::uint8_t>(flags[e] >> 1);
        }
    }
    {
        const auto gp = root.open_group("particles");
        const auto count = static_cast<std::size_t>(gp.attr_int("count"));
        auto& P = solver.mutable_particles().state();
        auto resize = [&](auto& v) { v.resize(count); };
        for_each_particle_array(P, [&](const char*, std::vector<double>& v) { resize(v); });
        resize(P.material);
        resize(P.origin);
        if (count > 0) {
            for_each_particle_array(
                P, [&](const char* name, std::vector<double>& v) { load(gp, name, v); });
            const auto mat = gp.read_int32("material").values;
            std::memcpy(P.material.data(), mat.data(), count * sizeof(std::int32_t));
            const auto org = gp.read_int64("origin").values;
            std::memcpy(P.origin.data(), org.data(), count * sizeof(std::int64_t));
        }
    }
    if (auto* pc = solver.mutable_contact()) {
        load(gn, "contact_rest_gap", pc->mutable_rest_gap());
        if (!gn.has("contact_rest_face") && !gn.has("contact_rest_depth")) {
            // Written before the rest gap kept its face (2026-12-14): every node's face is
            // unknown, and a node in contact adopts the first face found as its rest gap's own,
            // as the rule before it did (PenaltyContact::kRestFaceUnknown).
            auto& faces = pc->mutable_rest_face();
            std::fill(faces.begin(), faces.end(), contact::PenaltyContact::kRestFaceUnknown);
            log::warn("{}: no {}/contact_rest_face (a checkpoint from before the per-face rest "
                      "gap): each node in contact keeps its rest gap on the first face found; "
                      "not bit for bit what the binary that wrote it would continue",
                      path, gn.path());
        } else {
            load(gn, "contact_rest_depth", pc->mutable_rest_depth());
            const auto rf = gn.read_int64("contact_rest_face").values;
            auto& dst = pc->mutable_rest_face();
            if (rf.size() != dst.size())
                throw yaml::InputError(fmt::format("{}: {}/contact_rest_face has {} values, "
                                                   "expected {}",
                                                   path, gn.path(), rf.size(), dst.size()));
            std::memcpy(dst.data(), rf.data(), dst.size() * sizeof(std::int64_t));
        }
    }
    solver.set_clock(c);
    solver.rebuild_after_restore();
}

} // namespace r3d::io
