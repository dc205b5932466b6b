// Gmsh .msh v2.2 / v4.1 ASCII and HDF5 + XDMF mesh IO (see mesh_io.hpp).
#include "r3d/mesher/mesh_io.hpp"

#include "r3d/common/h5.hpp"
#include "r3d/common/log.hpp"
#include "r3d/mesh/gmsh.hpp"
#include "r3d/mesher/quality.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace r3d::mesher {

namespace {

std::string ext_of(const std::string& path) {
    std::string e = std::filesystem::path(path).extension().string();
    std::transform(e.begin(), e.end(), e.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return e;
}

/// Writes through "path.tmp" then renames, so a failure never leaves a partial file.
class AtomicText {
public:
    explicit AtomicText(std::string path) : path_(std::move(path)), tmp_(path_ + ".tmp") {
        f_ = std::fopen(tmp_.c_str(), "w");
        if (!f_)
            throw std::runtime_error(path_ + ": cannot open for writing");
    }
    ~AtomicText() {
        if (f_) {
            std::fclose(f_);
            std::remove(tmp_.c_str());
        }
    }
    AtomicText(const AtomicText&) = delete;
    AtomicText& operator=(const AtomicText&) = delete;
    std::FILE* f() { return f_; }
    void commit() {
        const bool ok = std::fflush(f_) == 0;
        std::fclose(f_);
        f_ = nullptr;
        if (!ok || std::rename(tmp_.c_str(), path_.c_str()) != 0)
            throw std::runtime_error(path_ + ": write failed");
    }

private:
    std::string path_, tmp_;
    std::FILE* f_ = nullptr;
};

std::map<int, std::vector<std::size_t>> tets_by_region(const TetGrid& g) {
    std::map<int, std::vector<std::size_t>> out;
    for (std::size_t t = 0; t < g.num_tets(); ++t)
        out[g.region.empty() ? 1 : g.region[t]].push_back(t);
    return out;
}

} // namespace

void write_msh(const std::string& path, const TetGrid& g, MshVersion v) {
    AtomicText out(path);
    std::FILE* f = out.f();
    const auto groups = tets_by_region(g);
    const std::size_t nn = g.num_nodes(), nt = g.num_tets();
    if (v == MshVersion::v2_2) {
        fmt::print(f, "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n{}\n", nn);
        for (std::size_t i = 0; i < nn; ++i)
            fmt::print(f, "{} {:.17g} {:.17g} {:.17g}\n", i + 1, g.x[i], g.y[i], g.z[i]);
        fmt::print(f, "$EndNodes\n$Elements\n{}\n", nt);
        std::size_t id = 1;
        for (const auto& [reg, ts] : groups)
            for (std::size_t t : ts) {
                const auto* c = &g.tets[4 * t];
                fmt::print(f, "{} 4 2 {} {} {} {} {} {}\n", id++, reg, reg, c[0] + 1, c[1] + 1,
                           c[2] + 1, c[3] + 1);
            }
        fmt::print(f, "$EndElements\n");
    } else {
        fmt::print(f, "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n");
        // One volume entity per region, carrying the region as its physical tag.
        fmt::print(f, "$Entities\n0 0 0 {}\n", groups.size());
        for (const auto& [reg, ts] : groups) {
            geometry::Aabb bb;
            for (std::size_t t : ts)
                for (int k = 0; k < 4; ++k)
                    bb.add(g.corner(t, k));
            fmt::print(f, "{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} 1 {} 0\n", reg,
                       bb.lo.x, bb.lo.y, bb.lo.z, bb.hi.x, bb.hi.y, bb.hi.z, reg);
        }
        fmt::print(f, "$EndEntities\n");
        const int first = groups.empty() ? 1 : groups.begin()->first;
        fmt::print(f, "$Nodes\n1 {} 1 {}\n3 {} 0 {}\n", nn, nn, first, nn);
        for (std::size_t i = 0; i < nn; ++i)
            fmt::print(f, "{}\n", i + 1);
        for (std::size_t i = 0; i < nn; ++i)
            fmt::print(f, "{:.17g} {:.17g} {:.17g}\n", g.x[i], g.y[i], g.z[i]);
        fmt::print(f, "$EndNodes\n$Elements\n{} {} 1 {}\n", groups.size(), nt, nt);
        std::size_t id = 1;
        for (const auto& [reg, ts] : groups) {
            fmt::print(f, "3 {} 4 {}\n", reg, ts.size());
            for (std::size_t t : ts) {
                const auto* c = &g.tets[4 * t];
                fmt::print(f, "{} {} {} {} {}\n", id++, c[0] + 1, c[1] + 1, c[2] + 1, c[3] + 1);
            }
        }
        fmt::print(f, "$EndElements\n");
    }
    out.commit();
}

TetGrid read_msh(const std::string& path) {
    // One Gmsh parser for the whole code (r3d/mesh/gmsh.hpp); the mesher only changes the
    // container. Orientation is repaired later by check_and_repair (the solver instead refuses an
    // inverted element).
    mesh::TetMesh m = mesh::read_gmsh(path);
    TetGrid g;
    g.x = std::move(m.x);
    g.y = std::move(m.y);
    g.z = std::move(m.z);
    g.tets = std::move(m.tets);
    g.region = std::move(m.region);
    return g;
}

void write_h5(const std::string& path, const TetGrid& g, const std::string& scene_echo) {
    auto f = h5::File::create(path);
    auto m = f.root().create_group("mesh");
    m.write("x", std::span<const double>(g.x));
    m.write("y", std::span<const double>(g.y));
    m.write("z", std::span<const double>(g.z));
    m.write_2d("tets", std::span<const std::int32_t>(g.tets), g.num_tets(), 4);
    m.write("region", std::span<const std::int32_t>(g.region));
    m.set_attr("units", "m");
    m.set_attr("writer", std::string("reactor3d mesh ") + R3D_VERSION);
    if (!scene_echo.empty())
        m.write_string("scene", scene_echo);
    f.commit();

    const std::string h5name = std::filesystem::path(path).filename().string();
    const std::string xdmf = std::filesystem::path(path).replace_extension(".xdmf").string();
    AtomicText out(xdmf);
    fmt::print(out.f(), R"(<?xml version="1.0" ?>
<Xdmf Version="3.0">
  <Domain>
    <Grid Name="mesh" GridType="Uniform">
      <Topology TopologyType="Tetrahedron" NumberOfElements="{0}">
        <DataItem Dimensions="{0} 4" NumberType="Int" Precision="4" Format="HDF">{2}:/mesh/tets</DataItem>
      </Topology>
      <Geometry GeometryType="X_Y_Z">
        <DataItem Dimensions="{1}" NumberType="Float" Precision="8" Format="HDF">{2}:/mesh/x</DataItem>
        <DataItem Dimensions="{1}" NumberType="Float" Precision="8" Format="HDF">{2}:/mesh/y</DataItem>
        <DataItem Dimensions="{1}" NumberType="Float" Precision="8" Format="HDF">{2}:/mesh/z</DataItem>
      </Geometry>
      <Attribute Name="region" AttributeType="Scalar" Center="Cell">
        <DataItem Dimensions="{0}" NumberType="Int" Precision="4" Format="HDF">{2}:/mesh/region</DataItem>
      </Attribute>
    </Grid>
  </Domain>
</Xdmf>
)",
               g.num_tets(), g.num_nodes(), h5name);
    out.commit();
}

TetGrid read_h5(const std::string& path) {
    auto f = h5::File::open_read(path);
    auto m = f.root().open_group("mesh");
    TetGrid g;
    g.x = m.read_doubles("x").values;
    g.y = m.read_doubles("y").values;
    g.z = m.read_doubles("z").values;
    g.tets = m.read_int32("tets").values;
    g.region = m.read_int32("region").values;
    return g;
}

void write_mesh(const std::string& path, const TetGrid& g, const std::string& scene_echo) {
    const std::string e = ext_of(path);
    if (e == ".msh")
        write_msh(path, g, MshVersion::v4_1);
    else if (e == ".h5")
        write_h5(path, g, scene_echo);
    else if (e == ".xdmf")
        write_h5(std::filesystem::path(path).replace_extension(".h5").string(), g, scene_echo);
    else
        throw std::runtime_error(path + ": unknown mesh format '" + e +
                                 "' (use .msh, .h5 or .xdmf)");
}

TetGrid read_mesh(const std::string& path) {
    const std::string e = ext_of(path);
    if (e == ".msh")
        return read_msh(path);
    if (e == ".h5")
        return read_h5(path);
    throw std::runtime_error(path + ": unknown mesh format '" + e + "' (use .msh or .h5)");
}

CheckResult check_and_repair(TetGrid& g, const std::string& name) {
    CheckResult res;
    const auto nn = static_cast<std::int32_t>(g.num_nodes());
    if (g.tets.size() % 4 != 0)
        throw std::runtime_error(name + ": tet array length is not a multiple of 4");
    if (g.num_tets() == 0)
        throw std::runtime_error(name + ": the mesh has no tetrahedra");
    if (g.region.size() != g.num_tets())
        g.region.resize(g.num_tets(), 1);
    std::set<std::array<std::int32_t, 4>> seen;
    for (std::size_t t = 0; t < g.num_tets(); ++t) {
        std::array<std::int32_t, 4> k{};
        for (int i = 0; i < 4; ++i) {
            k[static_cast<std::size_t>(i)] = g.tets[4 * t + static_cast<std::size_t>(i)];
            if (k[static_cast<std::size_t>(i)] < 0 || k[static_cast<std::size_t>(i)] >= nn)
                throw std::runtime_error(fmt::format("{}: tet {} refers to node {} of {}", name,
                                                     t + 1, k[static_cast<std::size_t>(i)] + 1,
                                                     nn));
        }
        std::sort(k.begin(), k.end());
        if (k[0] == k[1] || k[1] == k[2] || k[2] == k[3])
            throw std::runtime_error(
                fmt::format("{}: tet {} repeats a node (degenerate element)", name, t + 1));
        if (!seen.insert(k).second)
            throw std::runtime_error(
                fmt::format("{}: tet {} duplicates an earlier tet (same four nodes {} {} {} {})",
                            name, t + 1, k[0] + 1, k[1] + 1, k[2] + 1, k[3] + 1));
        const double v =
            signed_volume(g.corner(t, 0), g.corner(t, 1), g.corner(t, 2), g.corner(t, 3));
        // Zero volume, or a needle or sliver whose volume is a vanishing part of its size's
        // regular tet (say one node 1e20 m away: `mesh improve` would then sample 1e15 points
        // along its edges).
        double l2 = 0;
        for (int i = 0; i < 4; ++i)
            for (int j = i + 1; j < 4; ++j) {
                const Vec3 e = g.corner(t, i) - g.corner(t, j);
                l2 += dot(e, e);
            }
        const double v_regular = std::pow(l2 / 6.0, 1.5) / (6.0 * std::sqrt(2.0));
        if (!(std::abs(v) >= 1e-12 * v_regular))
            throw std::runtime_error(fmt::format(
                "{}: tet {} is degenerate: volume {:.6g} m^3 is {:.3g} of a regular tetrahedron "
                "of its size (edges rms {:.6g} m; below 1e-12 is refused)",
                name, t + 1, std::abs(v), std::abs(v) / v_regular, std::sqrt(l2 / 6.0)));
        if (v < 0) {
            std::swap(g.tets[4 * t + 2], g.tets[4 * t + 3]);
            ++res.inverted_fixed;
        }
    }
    if (res.inverted_fixed)
        log::warn("{}: {} inverted tetrahedra (negative volume) reoriented", name,
                  res.inverted_fixed);
    return res;
}

} // namespace r3d::mesher
