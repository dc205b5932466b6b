#include "r3d/io/scene.hpp"
#include "r3d/testing/temp_dir.hpp"

#include "r3d/mesh/tet_mesh.hpp"
#include "r3d/testing/approx.hpp"
#include "r3d/time/solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

using r3d::io::parse_scene;

namespace {

const char* kScene = R"(end_time: 2.0e-5
courant: 0.5
viscosity: {linear: 0.1, quadratic: 2.0}
output: {interval: 1.0e-5, energy_every: 3}
materials:
  Cu:
    rho0: 8930
    eos: {type: mie_gruneisen, C0: 3940, S1: 1.489, gamma0: 2.02, b: 0.47}
    strength: {type: johnson_cook, G: 4.6e10, A: 9.0e7, B: 2.92e8, n: 0.31, C: 0.025, m: 1.09,
               Tm: 1356}
    cv: 383
  Steel:
    rho0: 7850
    eos: {type: linear, K: 1.6e11}
    strength: {type: elastic, G: 8.0e10}
bodies:
  - name: rod
    material: Cu
    box: {size: [0.01, 0.01, 0.03], cells: [2, 2, 6], tets_per_hex: 5}
    velocity: [0, 0, -200]
    angular_velocity: [0, 0, 100]
  - material: Steel
    box: {origin: [-0.02, -0.02, -0.01], size: [0.04, 0.04, 0.01], cells: [4, 4, 1]}
walls:
  - {point: [0, 0, -0.01], normal: [0, 0, 2], friction: 0.2}
symmetry:
  - {axis: y, position: 0.0}
)";

std::string error_of(const std::string& text) {
    try {
        parse_scene(text, "s.yaml", ".");
    } catch (const std::exception& e) {
        return e.what();
    }
    return "(no error)";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
    const auto p = s.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    return p == std::string::npos ? s : s.replace(p, from.size(), to);
}

} // namespace

TEST(Scene, ParsesMaterialsBodiesWallsSymmetryAndOutput) {
    const auto sc = parse_scene(kScene, "s.yaml", ".");
    EXPECT_EQ(sc.end_time, 2.0e-5);
    EXPECT_EQ(sc.model.courant, 0.5);
    EXPECT_EQ(sc.model.viscosity.quadratic, 2.0);
    ASSERT_EQ(sc.output_times.size(), 3u);
    EXPECT_EQ(sc.output_times[1], 1.0e-5);
    EXPECT_EQ(sc.energy_every, 3);
    ASSERT_EQ(sc.model.materials.size(), 2u);
    EXPECT_EQ(sc.model.materials[0].eos->name(), "mie_gruneisen");
    EXPECT_EQ(sc.model.materials[0].strength->name(), "johnson_cook");
    EXPECT_EQ(sc.model.materials[1].strength->shear_modulus(), 8.0e10);
    ASSERT_EQ(sc.model.bodies.size(), 2u);
    EXPECT_EQ(sc.model.bodies[0].elem_end, 5 * 24);
    EXPECT_EQ(sc.model.bodies[1].material, 1);
    EXPECT_EQ(sc.model.bodies[1].name, "body1");
    EXPECT_EQ(sc.model.bodies[0].angular_velocity[2], 100.0);
    ASSERT_EQ(sc.model.walls.size(), 1u);
    EXPECT_EQ(sc.model.walls[0].normal[2], 1.0); // normalised
    EXPECT_EQ(sc.model.walls[0].friction, 0.2);
    ASSERT_EQ(sc.model.symmetry.size(), 1u);
    EXPECT_EQ(sc.model.symmetry[0].axis, 1);
}

TEST(Scene, UnknownMaterialIsNamedWithItsFieldAndASuggestion) {
    const auto msg = error_of(replace(kScene, "material: Steel", "material: Stel"));
    EXPECT_NE(msg.find("s.yaml:22:15: bodies[1].material: unknown material 'Stel'; did you mean "
                       "'Steel'?"),
              std::string::npos)
        << msg;
}

TEST(Scene, ZeroLengthWallNormalIsRejected) {
    const auto msg = error_of(replace(kScene, "normal: [0, 0, 2]", "normal: [0, 0, 0]"));
    EXPECT_NE(msg.find("walls[0].normal: must have non-zero length"), std::string::npos) << msg;
}

TEST(Scene, ABoxOfDegenerateCellsIsNamedWithItsSizeField) {
    // A size of 1e-300 m against 0.01 m (found by fuzzing): positive, so the range check passes,
    // but its tetrahedra are 1e-298 of regular ones. The error names the box's size, not only
    // an element of the generated mesh.
    const auto msg =
        error_of(replace(kScene, "size: [0.01, 0.01, 0.03]", "size: [1e-300, 0.01, 0.03]"));
    EXPECT_NE(
        msg.find(
            "s.yaml:19:17: bodies[0].box.size: cells of 5e-301 x 0.005 x 0.005 m make degenerate "
            "tetrahedra (the generated box: element 0"),
        std::string::npos)
        << msg;
    // A thin but sound box (1e-6 of the others) still parses.
    EXPECT_EQ(error_of(replace(kScene, "size: [0.01, 0.01, 0.03]", "size: [1e-8, 0.01, 0.03]")),
              "(no error)");
}

TEST(Scene, NegativeEndTimeIsRejected) {
    const auto msg = error_of(replace(kScene, "end_time: 2.0e-5", "end_time: -1"));
    EXPECT_NE(msg.find("s.yaml:1:11: end_time: must be > 0, got -1"), std::string::npos) << msg;
}

TEST(Scene, UnknownKeysAndBadChoicesAreRejected) {
    auto msg = error_of(replace(kScene, "courant: 0.5", "courrant: 0.5"));
    EXPECT_NE(msg.find("unknown field 'courrant'; did you mean 'courant'?"), std::string::npos)
        << msg;
    msg = error_of(replace(kScene, "type: elastic", "type: elastik"));
    EXPECT_NE(msg.find("materials.Steel.strength.type: unknown choice 'elastik'"),
              std::string::npos)
        << msg;
    msg = error_of(replace(kScene, "K: 1.6e11", "K: 1.6e11, G: 3"));
    EXPECT_NE(msg.find("materials.Steel.eos.G: unknown field 'G'; did you mean 'K'?"),
              std::string::npos)
        << msg;
    msg = error_of(replace(kScene, "Tm: 1356", "Tm: 200"));
    EXPECT_NE(msg.find("materials.Cu.strength.Tm: must be > 293"), std::string::npos) << msg;
    msg = error_of(replace(kScene, "courant: 0.5", "courant: 4.5"));
    EXPECT_NE(msg.find("courant: must be in (0, 4], got 4.5"), std::string::npos) << msg;
}

TEST(Scene, MassScalingIsParsedAndItsBadValuesAreNamed) {
    const auto sc = parse_scene(
        replace(kScene, "courant: 0.5", "courant: 0.5\nmass_scaling: {time_step: 2.0e-7}"),
        "s.yaml", ".");
    EXPECT_EQ(sc.model.mass_scaling_dt, 2.0e-7);
    EXPECT_EQ(sc.model.mass_scaling_max_added, 0.01);                         // the default
    EXPECT_EQ(parse_scene(kScene, "s.yaml", ".").model.mass_scaling_dt, 0.0); // off
    auto msg = error_of(
        replace(kScene, "courant: 0.5", "courant: 0.5\nmass_scaling: {time_step: -1.0e-7}"));
    EXPECT_NE(msg.find("mass_scaling.time_step: must be > 0, got -1e-07"), std::string::npos)
        << msg;
    msg = error_of(replace(kScene, "courant: 0.5",
                           "courant: 0.5\nmass_scaling: {time_step: 1.0e-7, max_added_mass: 2}"));
    EXPECT_NE(msg.find("mass_scaling.max_added_mass: must be in [0, 1], got 2"), std::string::npos)
        << msg;
    msg = error_of(replace(kScene, "courant: 0.5", "courant: 0.5\nmass_scaling: {dt: 1.0e-7}"));
    EXPECT_NE(msg.find("mass_scaling.dt: unknown field 'dt'"), std::string::npos) << msg;
}

TEST(Scene, SoftContactIsParsedAndABadValueIsNamed) {
    const auto sc = parse_scene(
        replace(kScene, "courant: 0.5", "courant: 0.5\ncontact: {self: true, soft: true}"),
        "s.yaml", ".");
    EXPECT_TRUE(sc.model.contact.enabled);
    EXPECT_TRUE(sc.model.contact.soft);
    EXPECT_FALSE(parse_scene(replace(kScene, "courant: 0.5", "courant: 0.5\ncontact: {self: true}"),
                             "s.yaml", ".")
                     .model.contact.soft); // the default
    const auto msg =
        error_of(replace(kScene, "courant: 0.5", "courant: 0.5\ncontact: {soft: sometimes}"));
    EXPECT_NE(msg.find("contact.soft"), std::string::npos) << msg;
    EXPECT_NE(msg.find("sometimes"), std::string::npos) << msg;
    EXPECT_EQ(parse_scene(replace(kScene, "courant: 0.5", "courant: 0.5\ncontact: {damping: 0.1}"),
                          "s.yaml", ".")
                  .model.contact.damping,
              0.1);
    const auto dmsg =
        error_of(replace(kScene, "courant: 0.5", "courant: 0.5\ncontact: {damping: -0.2}"));
    EXPECT_NE(dmsg.find("contact.damping"), std::string::npos) << dmsg;
    EXPECT_NE(dmsg.find("-0.2"), std::string::npos) << dmsg;
}

// nodal_pressure's element_weight: parsed, 0 by default, in [0, 1], and only with nodal_pressure.
TEST(Scene, ElementWeightIsParsedAndABadValueIsNamed) {
    const std::string body = "    velocity: [0, 0, -200]\n";
    const auto with = [&](const std::string& keys) { return replace(kScene, body, body + keys); };
    const auto sc = parse_scene(with("    formulation: nodal_pressure\n    element_weight: 0.1\n"),
                                "s.yaml", ".");
    EXPECT_EQ(sc.model.bodies[0].formulation, r3d::time::Formulation::nodal_pressure);
    EXPECT_EQ(sc.model.bodies[0].element_weight, 0.1);
    EXPECT_EQ(sc.model.bodies[1].element_weight, 0.0);
    EXPECT_EQ(parse_scene(with("    formulation: nodal_pressure\n"), "s.yaml", ".")
                  .model.bodies[0]
                  .element_weight,
              0.0); // the default: pure average nodal pressure
    auto msg = error_of(with("    formulation: nodal_pressure\n    element_weight: 1.5\n"));
    EXPECT_NE(msg.find("bodies[0].element_weight"), std::string::npos) << msg;
    EXPECT_NE(msg.find("1.5"), std::string::npos) << msg;
    msg = error_of(with("    element_weight: 0.1\n")); // the plain tet has no nodal average
    EXPECT_NE(msg.find("bodies[0].element_weight"), std::string::npos) << msg;
    EXPECT_NE(msg.find("needs formulation: nodal_pressure"), std::string::npos) << msg;
}

TEST(Scene, InvertedElementInMeshFileIsNamedWithBodyAndElement) {
    const auto dir = r3d::testing::temp_dir() / "r3d_test_scene";
    std::filesystem::create_directories(dir);
    {
        std::ofstream m(dir / "inverted.msh");
        m << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n5\n1 0 0 0\n2 1 0 0\n3 0 1 0\n"
             "4 0 0 1\n5 1 1 1\n$EndNodes\n$Elements\n2\n1 4 2 1 1 1 2 3 4\n"
             "2 4 2 1 1 2 3 5 4\n$EndElements\n";
    }
    const std::string text =
        replace(kScene, "box: {size: [0.01, 0.01, 0.03], cells: [2, 2, 6], tets_per_hex: 5}",
                "mesh: inverted.msh");
    try {
        parse_scene(text, "s.yaml", dir.string());
        FAIL() << "expected an error";
    } catch (const std::exception& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("bodies[0].mesh: "), std::string::npos) << msg;
        EXPECT_NE(msg.find("inverted.msh: element 1 at (0.5, 0.5, 0.5) m is inverted"),
                  std::string::npos)
            << msg;
    }
}

// A material named by its eos_lab file (eos_lab/materials/Al6061.yaml) plus model choices: the
// constants are the file's (Steinberg 1996 Mie-Grueneisen, Johnson-Cook 6061-T6).
TEST(Scene, MaterialFromEosLabFileTakesTheFilesConstants) {
    const std::string text = R"(end_time: 1.0e-6
materials:
  Al: {file: Al6061, eos: mie_gruneisen, strength: johnson_cook}
  Al_pp: {file: Al6061, eos: linear, strength: perfectly_plastic, taylor_quinney: 0.8}
bodies:
  - material: Al
    box: {size: [0.01, 0.01, 0.01], cells: [1, 1, 1]}
)";
    const auto sc = parse_scene(text, "f.yaml", ".");
    const auto& m = sc.model.materials[0];
    EXPECT_EQ(m.rho0, 2703.0);
    EXPECT_EQ(m.cv, 885.0);
    EXPECT_EQ(m.T0, 293.0);
    ASSERT_EQ(m.eos->name(), "mie_gruneisen");
    const auto& mg = dynamic_cast<const r3d::physics::MieGruneisenEos&>(*m.eos).params();
    EXPECT_EQ(mg.C0, 5240.0);
    EXPECT_EQ(mg.S1, 1.4);
    EXPECT_EQ(mg.gamma0, 1.97);
    EXPECT_EQ(mg.b, 0.48);
    ASSERT_EQ(m.strength->name(), "johnson_cook");
    EXPECT_EQ(m.strength->shear_modulus(), 2.76e10);
    const auto& jc = dynamic_cast<const r3d::physics::JohnsonCookStrength&>(*m.strength);
    // At eps_p = 0, reference rate and T = Tr the flow stress is A; at eps_p = 1 it is A + B.
    EXPECT_TRUE(r3d::testing::Close(jc.flow_stress(0.0, 1.0, 294.0), 3.24e8, {.rel = 1e-12}));
    EXPECT_TRUE(
        r3d::testing::Close(jc.flow_stress(1.0, 1.0, 294.0), 3.24e8 + 1.14e8, {.rel = 1e-12}));
    const auto& pp = sc.model.materials[1];
    EXPECT_EQ(pp.eos->name(), "linear");
    EXPECT_EQ(pp.strength->name(), "perfectly_plastic");
    EXPECT_EQ(pp.taylor_quinney, 0.8);
    // linear: K = the file's adiabatic Ks (7.59e10 Pa): P = K ln(rho/rho0).
    double rho = 2703.0 * 1.01, e = 0.0, P = 0.0, c = 0.0;
    pp.eos->evaluate({&rho, 1}, {&e, 1}, {&P, 1}, {&c, 1});
    EXPECT_TRUE(r3d::testing::Close(P, 7.59e10 * std::log(1.01), {.rel = 1e-12}));
}

TEST(Scene, UnknownMaterialFileIsNamedWithASuggestion) {
    const std::string text = R"(end_time: 1.0e-6
materials:
  Al: {file: Al6016, eos: mie_gruneisen, strength: elastic}
bodies:
  - material: Al
    box: {size: [0.01, 0.01, 0.01], cells: [1, 1, 1]}
)";
    const auto msg = error_of(text);
    EXPECT_NE(msg.find("s.yaml:3:14: materials.Al.file: unknown material 'Al6016' (did you mean "
                       "'Al6061'?)"),
              std::string::npos)
        << msg;
    const auto msg2 = error_of(
        replace(replace(text, "Al6016", "Al6061"), "strength: elastic", "strength: plastic"));
    EXPECT_NE(msg2.find("materials.Al.strength: unknown choice 'plastic'"), std::string::npos)
        << msg2;
}

TEST(Scene, VelocityBcsSelectNodesOfABodyInABox) {
    const std::string text = kScene + std::string(R"(velocity_bcs:
  - {body: rod, box: {min: [-1, -1, 0.029], max: [1, 1, 1]}, velocity: [0, 0, -5],
     components: [z]}
)");
    const auto sc = parse_scene(text, "s.yaml", ".");
    ASSERT_EQ(sc.model.prescribed.size(), 1u);
    const auto& bc = sc.model.prescribed[0];
    EXPECT_EQ(bc.nodes.size(), 9u); // the rod's top face: 3 x 3 nodes at z = 0.03
    EXPECT_EQ(bc.velocity[2], -5.0);
    EXPECT_FALSE(bc.components[0]);
    EXPECT_TRUE(bc.components[2]);
    for (auto n : bc.nodes)
        EXPECT_EQ(sc.model.mesh.z[n], 0.03);
    auto msg = error_of(replace(text, "body: rod", "body: rood"));
    EXPECT_NE(msg.find("velocity_bcs[0].body: unknown body 'rood'; did you mean 'rod'?"),
              std::string::npos)
        << msg;
    msg = error_of(replace(text, "min: [-1, -1, 0.029]", "min: [-1, -1, 0.5]"));
    EXPECT_NE(msg.find("velocity_bcs[0].box: selects no node of body 'rod'"), std::string::npos)
        << msg;
}

// A body from a Gmsh file (paths relative to the scene's directory): the six Kuhn tets of a 1 cm
// cube, 1e-6 m^3 in total.
TEST(Scene, BodyFromGmshFileRelativeToTheScene) {
    const std::string text = R"(end_time: 1.0e-6
materials:
  Al: {file: Al6061, eos: mie_gruneisen, strength: elastic}
bodies:
  - {material: Al, mesh: unit_cube.msh, formulation: nodal_pressure}
)";
    const auto sc = parse_scene(text, "s.yaml", r3d::testing::source_path("solver/tests/scenes"));
    ASSERT_EQ(sc.model.mesh.num_tets(), 6u);
    EXPECT_EQ(sc.model.mesh.num_nodes(), 8u);
    EXPECT_EQ(sc.model.bodies[0].formulation, r3d::time::Formulation::nodal_pressure);
    double v = 0.0;
    for (std::size_t e = 0; e < 6; ++e)
        v += r3d::mesh::signed_volume(sc.model.mesh, e);
    EXPECT_TRUE(r3d::testing::Close(v, 1e-6, {.rel = 1e-12}));
}

// A body meshed in process from a mesher scene (`geometry:`) with one material per region: the
// elements are grouped by material, every region keeps its tets, and the run conserves energy.
TEST(Scene, GeometryBodyWithMaterialsByRegion) {
    const auto sc =
        r3d::io::load_scene(r3d::testing::source_path("solver/tests/scenes/two_region_rod.yaml"));
    const auto& M = sc.model;
    ASSERT_EQ(M.bodies.size(), 1u);
    ASSERT_EQ(M.element_material.size(), M.mesh.num_tets());
    std::size_t changes = 0, n_region[3] = {0, 0, 0};
    for (std::size_t e = 0; e < M.mesh.num_tets(); ++e) {
        if (e > 0 && M.element_material[e] != M.element_material[e - 1])
            ++changes;
        ASSERT_GE(M.mesh.region[e], 1);
        ASSERT_LE(M.mesh.region[e], 2);
        ++n_region[M.mesh.region[e]];
        // region 1 -> Cu (material 0), region 2 -> Al (material 1)
        EXPECT_EQ(M.element_material[e], M.mesh.region[e] - 1) << e;
    }
    EXPECT_EQ(changes, 1u); // materials contiguous: full chunks
    EXPECT_GT(n_region[1], 1000u);
    EXPECT_GT(n_region[2], 100u);
    r3d::time::Solver s(M);
    const double E0 = s.energies().kinetic;
    while (s.time() < 2e-6)
        s.step();
    const auto en = s.energies();
    std::printf("[ measured ] two-region rod: %zu + %zu tets, %lld cycles, total_error_rel %.2e\n",
                n_region[1], n_region[2], static_cast<long long>(s.cycle()), en.total_error_rel);
    EXPECT_LT(std::fabs(en.total_error_rel), 1e-12);
    // The wall has decelerated the rod (negative work, ~3 % of E0 by 2 us).
    EXPECT_LT(en.wall_work, -0.01 * E0);
    EXPECT_GT(en.wall_work, -E0);
}

TEST(Scene, MaterialsByRegionMustNameEveryRegion) {
    const std::string dir = r3d::testing::source_path("solver/tests/scenes");
    const std::string text = R"(end_time: 1.0e-6
materials:
  Cu: {file: Cu, eos: mie_gruneisen, strength: none}
bodies:
  - geometry: two_region_rod.geom.yaml
    materials: {1: Cu}
)";
    try {
        r3d::io::parse_scene(text, "s.yaml", dir);
        FAIL() << "no error";
    } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("s.yaml:6:16: bodies[0].materials: region 2 has no "
                                             "material; the mesh has regions 1 ("),
                  std::string::npos)
            << e.what();
    }
    EXPECT_NE(error_of("end_time: 1.0e-6\nmaterials:\n  Cu: {file: Cu, eos: linear, strength: "
                       "none}\nbodies:\n  - material: Cu\n"
                       "    materials: {1: Cu}\n    box: {size: [1, 1, 1], cells: [1, 1, 1]}\n")
                  .find("needs exactly one of 'material'"),
              std::string::npos);
}

TEST(Scene, StrainRateFormSelectsTheJohnsonCookRate) {
    const std::string text = R"(end_time: 1.0e-6
materials:
  Cu: {file: Cu, eos: mie_gruneisen, strength: johnson_cook, strain_rate: plastic}
  Cu_total: {file: Cu, eos: mie_gruneisen, strength: johnson_cook}
bodies:
  - material: Cu
    box: {size: [0.01, 0.01, 0.01], cells: [1, 1, 1]}
)";
    const auto sc = parse_scene(text, "f.yaml", ".");
    using r3d::physics::JohnsonCookStrength;
    EXPECT_TRUE(dynamic_cast<const JohnsonCookStrength&>(*sc.model.materials[0].strength)
                    .params()
                    .plastic_rate);
    EXPECT_FALSE(dynamic_cast<const JohnsonCookStrength&>(*sc.model.materials[1].strength)
                     .params()
                     .plastic_rate);
    const std::string bad = R"(end_time: 1.0e-6
materials:
  Cu: {file: Cu, eos: mie_gruneisen, strength: elastic, strain_rate: plastic}
bodies:
  - material: Cu
    box: {size: [0.01, 0.01, 0.01], cells: [1, 1, 1]}
)";
    const auto msg = error_of(bad);
    EXPECT_NE(msg.find("s.yaml:3:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("strain_rate applies to a johnson_cook strength, not elastic"),
              std::string::npos)
        << msg;
    const auto msg2 = error_of(replace(bad, "strain_rate: plastic", "strain_rate: elastic"));
    EXPECT_NE(msg2.find("strain_rate"), std::string::npos) << msg2;
}
