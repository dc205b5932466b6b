// The YAML input layer: every malformed input names file, line, column and field path.
#include "r3d/common/yaml.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using r3d::yaml::InputError;
using r3d::yaml::Node;
using r3d::yaml::Range;

namespace {

// Runs `f` on the parsed `text` and returns the InputError's message ("" if none was thrown).
template <class F>
std::string error_of(const std::string& text, F f) {
    try {
        f(Node::load_string(text, "scene.yaml"));
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

const char* kScene = R"(end_time: 1.0e-4
bodies:
  - name: plate
    velocity: [0, 0, -200]
  - name: bar
    velocity: [0, 0]
)";

} // namespace

TEST(Yaml, ReadsValuesAndPaths) {
    const Node root = Node::load_string(kScene, "scene.yaml");
    EXPECT_DOUBLE_EQ(root.number("end_time", Range::positive()), 1.0e-4);
    const auto bodies = root.sequence("bodies");
    ASSERT_EQ(bodies.size(), 2u);
    EXPECT_EQ(bodies[1].path(), "bodies[1]");
    EXPECT_EQ(bodies[0].string("name"), "plate");
    const auto v = bodies[0].vec3("velocity");
    EXPECT_DOUBLE_EQ(v[2], -200.0);
    EXPECT_EQ(root.number_or("courant", 0.5), 0.5);
}

// 1. vector of the wrong length (the issue's own example)
TEST(YamlErrors, WrongVectorLength) {
    const auto msg =
        error_of(kScene, [](const Node& r) { r.sequence("bodies")[1].vec3("velocity"); });
    EXPECT_EQ(msg, "scene.yaml:6:15: bodies[1].velocity: expected 3 numbers, got 2");
}

// 2. syntax error
TEST(YamlErrors, SyntaxError) {
    const auto msg = error_of("a: [1, 2\nb: 3\n", [](const Node&) {});
    EXPECT_NE(msg.find("scene.yaml:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("YAML syntax error"), std::string::npos) << msg;
}

// 3. bad indentation
TEST(YamlErrors, BadIndentation) {
    const auto msg = error_of("a:\n  b: 1\n c: 2\n", [](const Node&) {});
    EXPECT_NE(msg.find("YAML syntax error"), std::string::npos) << msg;
}

// 4. wrong type: text where a number is required
TEST(YamlErrors, TextForNumber) {
    const auto msg = error_of("end_time: soon\n", [](const Node& r) { r.number("end_time"); });
    EXPECT_EQ(msg, "scene.yaml:1:11: end_time: expected a number, got 'soon'");
}

// 5. wrong type: a map where a number is required
TEST(YamlErrors, MapForNumber) {
    const auto msg =
        error_of("end_time: {value: 1}\n", [](const Node& r) { r.number("end_time"); });
    EXPECT_EQ(msg, "scene.yaml:1:11: end_time: expected a number, got a map");
}

// 6. missing required field
TEST(YamlErrors, MissingField) {
    const auto msg = error_of("bodies:\n  - name: a\n",
                              [](const Node& r) { r.sequence("bodies")[0].string("material"); });
    EXPECT_EQ(msg, "scene.yaml:2:5: bodies[0]: missing required field 'material'");
}

// 7. unknown key, with the nearest valid key suggested
TEST(YamlErrors, UnknownKeySuggestsNearest) {
    const auto msg = error_of("end_time: 1\nvelocty: [1, 2, 3]\n", [](const Node& r) {
        r.expect_keys({"end_time", "velocity", "courant"});
    });
    EXPECT_EQ(msg, "scene.yaml:2:1: velocty: unknown field 'velocty'; did you mean 'velocity'?");
}

// 8. unknown key with nothing near: lists the valid keys
TEST(YamlErrors, UnknownKeyListsValid) {
    const auto msg = error_of("zzz: 1\n", [](const Node& r) { r.expect_keys({"a", "b"}); });
    EXPECT_EQ(msg, "scene.yaml:1:1: zzz: unknown field 'zzz'; valid fields here: 'a', 'b'");
}

// 9. negative where positive is required
TEST(YamlErrors, NegativeWherePositive) {
    const auto msg = error_of("material:\n  rho0: -8930\n", [](const Node& r) {
        r["material"].number("rho0", Range::positive());
    });
    EXPECT_EQ(msg, "scene.yaml:2:9: material.rho0: must be > 0, got -8930");
}

// 10. non-finite numbers: NaN and infinity
TEST(YamlErrors, NonFinite) {
    auto msg = error_of("k: .nan\n", [](const Node& r) { r.number("k"); });
    EXPECT_EQ(msg, "scene.yaml:1:4: k: expected a finite number, got '.nan'");
    msg = error_of("k: -.inf\n", [](const Node& r) { r.number("k"); });
    EXPECT_EQ(msg, "scene.yaml:1:4: k: expected a finite number, got '-.inf'");
}

// 11. duplicate keys (yaml-cpp would silently keep one)
TEST(YamlErrors, DuplicateKey) {
    const auto msg = error_of("a: 1\nb: 2\na: 3\n", [](const Node& r) {
        r.expect_keys({"a", "b"});
    });
    EXPECT_EQ(msg, "scene.yaml:3:1: a: duplicate field 'a'");
}

// 12. an empty document
TEST(YamlErrors, EmptyFile) {
    const auto msg = error_of("# only a comment\n", [](const Node&) {});
    EXPECT_EQ(msg, "scene.yaml: the file is empty (expected a YAML map)");
}

// 13. the root is a list, not a map
TEST(YamlErrors, RootNotAMap) {
    const auto msg = error_of("- 1\n- 2\n", [](const Node& r) { r.expect_keys({"a"}); });
    EXPECT_EQ(msg, "scene.yaml:1:1: expected a map of fields, got a sequence of 2");
}

// 14. a fraction where a whole number is required
TEST(YamlErrors, FractionForInteger) {
    const auto msg = error_of("cells: 10.5\n", [](const Node& r) { r.integer("cells"); });
    EXPECT_EQ(msg, "scene.yaml:1:8: cells: expected a whole number, got '10.5'");
}

// 15. a bad boolean and a bad choice
TEST(YamlErrors, BadBooleanAndChoice) {
    auto msg = error_of("friction: maybe\n", [](const Node& r) { r.boolean("friction"); });
    EXPECT_EQ(msg, "scene.yaml:1:11: friction: expected true or false, got 'maybe'");
    msg = error_of("eos: mie_gruneissen\n", [](const Node& r) {
        r.choice("eos", {"linear", "mie_gruneisen", "table"});
    });
    EXPECT_EQ(msg, "scene.yaml:1:6: eos: unknown choice 'mie_gruneissen'; did you mean "
                   "'mie_gruneisen'?");
}

// 15b. a quoted value is text: not a number or a boolean, even when it reads as one
TEST(YamlErrors, QuotedNumberOrBooleanIsText) {
    auto msg = error_of("size: [0.5, '0.5', 1]\n", [](const Node& r) { r.vec3("size"); });
    EXPECT_EQ(msg, "scene.yaml:1:13: size[1]: expected a number, got the quoted text '0.5' "
                   "(remove the quotes)");
    msg = error_of("k: \"2\"\n", [](const Node& r) { r.number("k"); });
    EXPECT_EQ(msg, "scene.yaml:1:4: k: expected a number, got the quoted text '2' (remove the "
                   "quotes)");
    msg = error_of("friction: 'true'\n", [](const Node& r) { r.boolean("friction"); });
    EXPECT_EQ(msg, "scene.yaml:1:11: friction: expected true or false, got the quoted text "
                   "'true' (remove the quotes)");
    // Plain scalars still read, and a quoted string is still a string.
    const Node ok = Node::load_string("k: 2\nf: true\nname: '7'\n", "scene.yaml");
    EXPECT_DOUBLE_EQ(ok.number("k"), 2.0);
    EXPECT_TRUE(ok.boolean("f"));
    EXPECT_EQ(ok.string("name"), "7");
}

// 16. out of a closed range
TEST(YamlErrors, OutOfRange) {
    const auto msg = error_of("courant: 1.5\n",
                              [](const Node& r) { r.number("courant", Range::closed(0.0, 1.0)); });
    EXPECT_EQ(msg, "scene.yaml:1:10: courant: must be in [0, 1], got 1.5");
}

TEST(YamlErrors, MissingFile) {
    try {
        Node::load_file("/nonexistent/dir/scene.yaml");
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "/nonexistent/dir/scene.yaml: cannot open file: No such file or directory");
    }
}

TEST(Yaml, EditDistanceAndNearest) {
    EXPECT_EQ(r3d::yaml::edit_distance("kitten", "sitting"), 3u);
    EXPECT_EQ(r3d::yaml::nearest("Kss", {"Ks", "rho0", "beta"}), "Ks");
    EXPECT_EQ(r3d::yaml::nearest("completely_else", {"Ks", "rho0"}), "");
}
