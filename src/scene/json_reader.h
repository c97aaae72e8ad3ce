// A JSON reader whose values know their key path: typed getters that check type and range and
// throw one-line messages naming the file and the path ("FILE: objects[0].size: ..."). Used by
// the scene schema (scene.cpp); private to scene/.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

namespace halfway::scene {

using Json = nlohmann::json;

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// A closed or open interval of allowed numbers; an infinite bound is no bound.
struct Range {
    double min = -kInfinity;
    double max = kInfinity;
    bool minOpen = false;
    bool maxOpen = false;

    bool contains(double x) const;
};

// Shortest round-trip form (or `digits` significant ones), with the exponent as people write it
// ("1e6", not "1e+06").
std::string formatNumber(double x, int digits = 0);
// A JSON string literal: keeps messages on one line whatever the text holds.
std::string quoted(const std::string& text);
// At most about 40 bytes, cut between UTF-8 characters.
std::string shortened(std::string text);

// Parses `text` as nlohmann does, but rejects duplicate keys (which would let the last one win
// silently) and deep nesting. Throws Error(BadInput): "ORIGIN:LINE:COLUMN: problem" for a
// syntax error, "ORIGIN: PATH: problem" for the others.
Json parseDocument(std::string_view text, const std::string& origin);

// A value of the document with its key path: reads it as the expected type and range, or throws
// the one-line message that names the file and the path.
class Value {
  public:
    Value(const Json& json, std::string path, const std::string& origin)
        : json_(&json), path_(std::move(path)), origin_(&origin) {}

    [[noreturn]] void fail(const std::string& problem) const;
    // For a member that may be absent (a default, a required key, a pair of keys at odds).
    [[noreturn]] void failAt(std::string_view key, const std::string& problem) const;

    // Checks that this is an object with no keys but `allowed`.
    void object(std::initializer_list<std::string_view> allowed) const;
    std::optional<Value> get(std::string_view key) const;
    Value require(std::string_view key) const;

    // Checks that this is an array of min to max entries; returns its size.
    std::size_t array(std::size_t min, std::size_t max) const;
    Value element(std::size_t index) const;

    double number(const Range& range) const;
    template <int N> glm::vec<N, double> vector(const Range& range) const {
        if (!isArrayOf(N))
            fail("expected an array of " + std::to_string(N) + " numbers, got " + type());
        glm::vec<N, double> v;
        for (int i = 0; i < N; ++i)
            v[i] = element(static_cast<std::size_t>(i)).number(range);
        return v;
    }
    glm::dvec3 vec3(const Range& range) const { return vector<3>(range); }
    glm::dvec2 vec2(const Range& range) const { return vector<2>(range); }

    bool boolean() const;
    bool isString() const;
    std::string string() const;

    // One of `names`, as the value whose index it is.
    template <typename E, std::size_t N> E choice(const std::string_view (&names)[N]) const {
        return static_cast<E>(indexIn(names));
    }
    // A string that `parse` maps to a value (an optional); otherwise fails with "expected one
    // of NAMES, got ...".
    template <typename E, typename Parse> E named(Parse parse, const std::string& names) const {
        if (isString())
            if (std::optional<E> value = parse(string())) return *value;
        fail("expected one of " + names + ", got " + type());
    }

  private:
    // What the value is, for "expected X, got Y".
    std::string type() const;
    bool isArrayOf(std::size_t size) const;
    std::size_t indexIn(std::span<const std::string_view> names) const;

    const Json* json_;
    std::string path_;
    const std::string* origin_;
};

} // namespace halfway::scene
