#pragma once
// The YAML input layer for materials and scenes.
//
// Every value is read through an `r3d::yaml::Node`, which knows the file it came from, its line and
// column, and its field path (`bodies[1].velocity`). Every failure throws `InputError` with the
// message "FILE:LINE:COL: PATH: what is wrong", e.g.
//
//   scene.yaml:12:15: bodies[1].velocity: expected 3 numbers, got 2
//   Cu.yaml:7:3: ambient.Kss: unknown field 'Kss'; did you mean 'Ks'?
//
// Usage:
//   auto root = r3d::yaml::Node::load_file(path);
//   root.expect_keys({"name", "ambient"});                  // unknown or duplicate keys -> error
//   double rho = root["ambient"].number("rho0", r3d::yaml::Range::positive());

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace r3d::yaml {

/// Bad input: the message names the file, line, column and the field path.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// An admissible interval for a number. Violations say "must be > 0, got -5".
struct Range {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool lo_open = false;
    bool hi_open = false;

    static Range any() { return {}; }
    static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
    static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity()}; }
    static Range closed(double a, double b) { return {a, b}; }
    static Range greater_than(double a) {
        return {a, std::numeric_limits<double>::infinity(), true, false};
    }
    bool contains(double x) const;
    std::string describe() const; ///< "> 0", ">= 0", "in [0, 1]", ...
};

class Node {
public:
    /// Reads and parses a file. Missing file or syntax error -> InputError naming the file.
    static Node load_file(const std::string& path);
    /// Parses text; `name` stands in for the file name in messages.
    static Node load_string(const std::string& text, const std::string& name);

    const std::string& file() const { return *file_; }
    const std::string& path() const { return path_; }
    int line() const;   ///< 1-based, 0 if unknown
    int column() const; ///< 1-based, 0 if unknown
    /// "FILE:LINE:COL: PATH" (PATH omitted at the root).
    std::string where() const;
    [[noreturn]] void fail(std::string_view what) const;

    bool is_map() const { return node_.IsMap(); }
    bool is_sequence() const { return node_.IsSequence(); }
    bool is_scalar() const { return node_.IsScalar(); }
    bool is_null() const { return !node_.IsDefined() || node_.IsNull(); }
    std::string kind() const; ///< "a map", "a sequence", "a scalar 'abc'", "nothing"
    bool is_quoted() const;   ///< a scalar written in quotes (text, never a number or a boolean)

    bool has(std::string_view key) const;
    /// The child map entry; missing -> "PATH: missing required field 'key'".
    Node operator[](std::string_view key) const { return required(key); }
    Node required(std::string_view key) const;
    std::optional<Node> optional(std::string_view key) const;

    /// Rejects keys not in `allowed` (suggesting the nearest valid one) and duplicated keys.
    /// Also requires this node to be a map.
    void expect_keys(std::initializer_list<std::string_view> allowed) const;
    void expect_keys(const std::vector<std::string>& allowed) const;
    void expect_map() const;

    // This node as a value.
    double as_number(Range r = Range::any()) const; ///< finite, within r
    std::int64_t as_integer(Range r = Range::any()) const;
    std::string as_string() const;
    bool as_bool() const;
    std::vector<double> as_numbers(Range r = Range::any()) const;

    // Child values by key (required unless *_or).
    double number(std::string_view key, Range r = Range::any()) const;
    double number_or(std::string_view key, double fallback, Range r = Range::any()) const;
    std::int64_t integer(std::string_view key, Range r = Range::any()) const;
    std::int64_t integer_or(std::string_view key, std::int64_t fallback,
                            Range r = Range::any()) const;
    std::string string(std::string_view key) const;
    std::string string_or(std::string_view key, std::string fallback) const;
    /// A string that must be one of `choices`; otherwise the nearest is suggested.
    std::string choice(std::string_view key, std::initializer_list<std::string_view> choices) const;
    std::string choice_or(std::string_view key, std::string fallback,
                          std::initializer_list<std::string_view> choices) const;
    bool boolean(std::string_view key) const;
    bool boolean_or(std::string_view key, bool fallback) const;
    /// A sequence of exactly `n` numbers: "expected 3 numbers, got 2".
    std::vector<double> numbers(std::string_view key, std::size_t n, Range r = Range::any()) const;
    std::array<double, 3> vec3(std::string_view key, Range r = Range::any()) const;
    std::array<double, 3> vec3_or(std::string_view key, std::array<double, 3> fallback) const;

    /// Elements of a sequence child (paths `key[i]`); a missing key -> error.
    std::vector<Node> sequence(std::string_view key) const;
    /// This node's elements when it is a sequence.
    std::vector<Node> elements() const;
    /// Entries of this node when it is a map, in file order.
    std::vector<std::pair<std::string, Node>> entries() const;

    /// Re-emits this node as YAML text (used to echo resolved inputs into outputs).
    std::string dump() const;

    const YAML::Node& raw() const { return node_; }

private:
    Node(std::shared_ptr<const std::string> file, std::string path, YAML::Node node,
         YAML::Mark mark);
    Node child(std::string_view key, YAML::Node n) const;
    Node element(std::size_t i, YAML::Node n) const;

    std::shared_ptr<const std::string> file_;
    std::string path_;
    YAML::Node node_;
    YAML::Mark mark_; ///< position of this node (or of its parent when it is missing)
};

/// Levenshtein distance, for "did you mean" suggestions.
std::size_t edit_distance(std::string_view a, std::string_view b);
/// The nearest candidate to `word` if it is plausibly a typo of it, otherwise empty.
std::string nearest(std::string_view word, const std::vector<std::string>& candidates);

} // namespace r3d::yaml
