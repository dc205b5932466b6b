#include "r3d/common/yaml.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

namespace r3d::yaml {

// ---------------------------------------------------------------------------------------- Range

bool Range::contains(double x) const {
    const bool above = lo_open ? x > lo : x >= lo;
    const bool below = hi_open ? x < hi : x <= hi;
    return above && below;
}

std::string Range::describe() const {
    const bool has_lo = std::isfinite(lo);
    const bool has_hi = std::isfinite(hi);
    if (has_lo && has_hi)
        return fmt::format("in {}{:g}, {:g}{}", lo_open ? '(' : '[', lo, hi, hi_open ? ')' : ']');
    if (has_lo)
        return fmt::format("{} {:g}", lo_open ? ">" : ">=", lo);
    if (has_hi)
        return fmt::format("{} {:g}", hi_open ? "<" : "<=", hi);
    return "finite";
}

// ------------------------------------------------------------------------------- suggestions

std::size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j)
        prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t subst = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, subst});
        }
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

std::string nearest(std::string_view word, const std::vector<std::string>& candidates) {
    std::string best;
    std::size_t best_d = std::string::npos;
    for (const auto& c : candidates) {
        const std::size_t d = edit_distance(word, c);
        if (d < best_d) {
            best_d = d;
            best = c;
        }
    }
    // A plausible typo: at most a third of the longer word changed (and at least 2 edits allowed).
    const std::size_t limit = std::max<std::size_t>(2, std::max(word.size(), best.size()) / 3);
    return best_d <= limit ? best : std::string{};
}

namespace {

std::string join_quoted(const std::vector<std::string>& v) {
    std::string out;
    for (std::size_t i = 0; i < v.size(); ++i) {
        if (i)
            out += ", ";
        out += "'" + v[i] + "'";
    }
    return out;
}

std::string scalar_text(const YAML::Node& n) {
    std::string s = n.Scalar();
    if (s.size() > 40)
        s = s.substr(0, 37) + "...";
    return s;
}

} // namespace

// ----------------------------------------------------------------------------------- loading

Node::Node(std::shared_ptr<const std::string> file, std::string path, YAML::Node node,
           YAML::Mark mark)
    : file_(std::move(file)), path_(std::move(path)), node_(std::move(node)), mark_(mark) {}

Node Node::load_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        const int err = errno;
        throw InputError(
            fmt::format("{}: cannot open file: {}", path, err ? std::strerror(err) : "unreadable"));
    }
    std::stringstream ss;
    ss << in.rdbuf();
    return load_string(ss.str(), path);
}

Node Node::load_string(const std::string& text, const std::string& name) {
    auto file = std::make_shared<const std::string>(name);
    try {
        YAML::Node root = YAML::Load(text);
        if (!root.IsDefined() || root.IsNull())
            throw InputError(fmt::format("{}: the file is empty (expected a YAML map)", name));
        return Node(file, "", root, root.Mark());
    } catch (const YAML::ParserException& e) {
        throw InputError(fmt::format("{}:{}:{}: YAML syntax error: {}", name, e.mark.line + 1,
                                     e.mark.column + 1, e.msg));
    }
}

// ------------------------------------------------------------------------------ positions

int Node::line() const {
    return mark_.is_null() ? 0 : mark_.line + 1;
}
int Node::column() const {
    return mark_.is_null() ? 0 : mark_.column + 1;
}

std::string Node::where() const {
    std::string w = *file_;
    if (line() > 0)
        w += fmt::format(":{}:{}", line(), column());
    if (!path_.empty())
        w += ": " + path_;
    return w;
}

void Node::fail(std::string_view what) const {
    throw InputError(fmt::format("{}: {}", where(), what));
}

bool Node::is_quoted() const {
    // yaml-cpp tags a quoted (single, double) or block scalar "!" and a plain one "?".
    return node_.IsScalar() && node_.Tag() == "!";
}

std::string Node::kind() const {
    if (!node_.IsDefined() || node_.IsNull())
        return "nothing";
    if (node_.IsMap())
        return "a map";
    if (node_.IsSequence())
        return fmt::format("a sequence of {}", node_.size());
    return fmt::format("'{}'", scalar_text(node_));
}

// ---------------------------------------------------------------------------------- children

Node Node::child(std::string_view key, YAML::Node n) const {
    std::string p = path_.empty() ? std::string(key) : path_ + "." + std::string(key);
    YAML::Mark m = n.IsDefined() ? n.Mark() : mark_;
    return Node(file_, std::move(p), n, m);
}

Node Node::element(std::size_t i, YAML::Node n) const {
    return Node(file_, fmt::format("{}[{}]", path_, i), n, n.Mark());
}

void Node::expect_map() const {
    if (!node_.IsMap())
        fail(fmt::format("expected a map of fields, got {}", kind()));
}

bool Node::has(std::string_view key) const {
    if (!node_.IsMap())
        return false;
    const YAML::Node n = node_[std::string(key)];
    return n.IsDefined();
}

Node Node::required(std::string_view key) const {
    expect_map();
    const YAML::Node n = node_[std::string(key)];
    if (!n.IsDefined())
        fail(fmt::format("missing required field '{}'", key));
    return child(key, n);
}

std::optional<Node> Node::optional(std::string_view key) const {
    if (is_null())
        return std::nullopt;
    expect_map();
    const YAML::Node n = node_[std::string(key)];
    if (!n.IsDefined() || n.IsNull())
        return std::nullopt;
    return child(key, n);
}

void Node::expect_keys(std::initializer_list<std::string_view> allowed) const {
    std::vector<std::string> v(allowed.begin(), allowed.end());
    expect_keys(v);
}

void Node::expect_keys(const std::vector<std::string>& allowed) const {
    expect_map();
    std::set<std::string> seen;
    for (auto it = node_.begin(); it != node_.end(); ++it) {
        const std::string key = it->first.as<std::string>();
        const Node k = child(key, it->first);
        if (!seen.insert(key).second)
            k.fail(fmt::format("duplicate field '{}'", key));
        if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
            const std::string near = nearest(key, allowed);
            if (!near.empty())
                k.fail(fmt::format("unknown field '{}'; did you mean '{}'?", key, near));
            k.fail(fmt::format("unknown field '{}'; valid fields here: {}", key,
                               join_quoted(allowed)));
        }
    }
}

// ------------------------------------------------------------------------------------ values

double Node::as_number(Range r) const {
    if (!node_.IsScalar())
        fail(fmt::format("expected a number, got {}", kind()));
    if (is_quoted())
        fail(fmt::format("expected a number, got the quoted text {} (remove the quotes)", kind()));
    double x = 0.0;
    if (!YAML::convert<double>::decode(node_, x))
        fail(fmt::format("expected a number, got {}", kind()));
    if (!std::isfinite(x))
        fail(fmt::format("expected a finite number, got {}", kind()));
    if (!r.contains(x))
        fail(fmt::format("must be {}, got {:g}", r.describe(), x));
    return x;
}

std::int64_t Node::as_integer(Range r) const {
    const double x = as_number(r);
    if (x != std::floor(x) || std::fabs(x) > 9.007199254740992e15)
        fail(fmt::format("expected a whole number, got {}", kind()));
    return static_cast<std::int64_t>(x);
}

std::string Node::as_string() const {
    if (!node_.IsScalar())
        fail(fmt::format("expected a string, got {}", kind()));
    return node_.Scalar();
}

bool Node::as_bool() const {
    bool b = false;
    if (is_quoted())
        fail(fmt::format("expected true or false, got the quoted text {} (remove the quotes)",
                         kind()));
    if (!node_.IsScalar() || !YAML::convert<bool>::decode(node_, b))
        fail(fmt::format("expected true or false, got {}", kind()));
    return b;
}

std::vector<double> Node::as_numbers(Range r) const {
    if (!node_.IsSequence())
        fail(fmt::format("expected a sequence of numbers, got {}", kind()));
    std::vector<double> out;
    out.reserve(node_.size());
    for (std::size_t i = 0; i < node_.size(); ++i)
        out.push_back(element(i, node_[i]).as_number(r));
    return out;
}

double Node::number(std::string_view key, Range r) const {
    return required(key).as_number(r);
}

double Node::number_or(std::string_view key, double fallback, Range r) const {
    auto n = optional(key);
    return n ? n->as_number(r) : fallback;
}

std::int64_t Node::integer(std::string_view key, Range r) const {
    return required(key).as_integer(r);
}

std::int64_t Node::integer_or(std::string_view key, std::int64_t fallback, Range r) const {
    auto n = optional(key);
    return n ? n->as_integer(r) : fallback;
}

std::string Node::string(std::string_view key) const {
    return required(key).as_string();
}

std::string Node::string_or(std::string_view key, std::string fallback) const {
    auto n = optional(key);
    return n ? n->as_string() : fallback;
}

std::string Node::choice(std::string_view key,
                         std::initializer_list<std::string_view> choices) const {
    const Node n = required(key);
    const std::string s = n.as_string();
    std::vector<std::string> v(choices.begin(), choices.end());
    if (std::find(v.begin(), v.end(), s) != v.end())
        return s;
    const std::string near = nearest(s, v);
    if (!near.empty())
        n.fail(fmt::format("unknown choice '{}'; did you mean '{}'?", s, near));
    n.fail(fmt::format("unknown choice '{}'; expected one of {}", s, join_quoted(v)));
}

std::string Node::choice_or(std::string_view key, std::string fallback,
                            std::initializer_list<std::string_view> choices) const {
    return has(key) ? choice(key, choices) : fallback;
}

bool Node::boolean(std::string_view key) const {
    return required(key).as_bool();
}

bool Node::boolean_or(std::string_view key, bool fallback) const {
    auto n = optional(key);
    return n ? n->as_bool() : fallback;
}

std::vector<double> Node::numbers(std::string_view key, std::size_t n, Range r) const {
    const Node c = required(key);
    if (!c.is_sequence())
        c.fail(fmt::format("expected {} numbers, got {}", n, c.kind()));
    if (c.node_.size() != n)
        c.fail(fmt::format("expected {} numbers, got {}", n, c.node_.size()));
    return c.as_numbers(r);
}

std::array<double, 3> Node::vec3(std::string_view key, Range r) const {
    const auto v = numbers(key, 3, r);
    return {v[0], v[1], v[2]};
}

std::array<double, 3> Node::vec3_or(std::string_view key, std::array<double, 3> fallback) const {
    return has(key) ? vec3(key) : fallback;
}

std::vector<Node> Node::sequence(std::string_view key) const {
    return required(key).elements();
}

std::vector<Node> Node::elements() const {
    if (!node_.IsSequence())
        fail(fmt::format("expected a sequence, got {}", kind()));
    std::vector<Node> out;
    for (std::size_t i = 0; i < node_.size(); ++i)
        out.push_back(element(i, node_[i]));
    return out;
}

std::vector<std::pair<std::string, Node>> Node::entries() const {
    expect_map();
    std::vector<std::pair<std::string, Node>> out;
    for (auto it = node_.begin(); it != node_.end(); ++it) {
        const std::string key = it->first.as<std::string>();
        out.emplace_back(key, child(key, it->second));
    }
    return out;
}

std::string Node::dump() const {
    YAML::Emitter e;
    e << node_;
    return e.c_str();
}

} // namespace r3d::yaml
