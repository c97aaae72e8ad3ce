// The JSON reader: the document builder (duplicate keys, nesting, line and column of a syntax
// error) and the typed getters that name the key path in their messages.
#include "scene/json_reader.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <set>
#include <vector>

#include "base/error.h"
#include "base/text.h"

namespace halfway::scene {

bool Range::contains(double x) const {
    return std::isfinite(x) && (minOpen ? x > min : x >= min) && (maxOpen ? x < max : x <= max);
}

std::string formatNumber(double x, int digits) {
    std::array<char, 64> buffer{};
    char* const first = buffer.data();
    char* const last = first + buffer.size();
    const auto end = digits > 0
                         ? std::to_chars(first, last, x, std::chars_format::general, digits).ptr
                         : std::to_chars(first, last, x).ptr;
    std::string text(buffer.data(), end);
    const auto e = text.find('e');
    if (e == std::string::npos) return text;
    std::string exponent = text.substr(e + 1);
    const bool negative = exponent.front() == '-';
    exponent.erase(0, exponent.find_first_not_of("+-0"));
    return text.substr(0, e + 1) + (negative ? "-" : "") + exponent;
}

std::string quoted(const std::string& text) {
    return Json(text).dump(-1, ' ', false, Json::error_handler_t::replace); // any path's bytes
}

std::string shortened(std::string text) {
    constexpr std::size_t kMaxLength = 40;
    if (text.size() <= kMaxLength) return text;
    std::size_t end = kMaxLength;
    while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80)
        --end;
    return text.substr(0, end) + "...";
}

namespace {

constexpr std::size_t kMaxDepth = 64; // nesting of arrays and objects

std::string describe(const Range& range) {
    std::string text;
    if (range.min != -kInfinity) text += (range.minOpen ? "> " : ">= ") + formatNumber(range.min);
    if (range.max != kInfinity) {
        if (!text.empty()) text += " and ";
        text += (range.maxOpen ? "< " : "<= ") + formatNumber(range.max);
    }
    return "must be " + text;
}

// What a value is, for "expected X, got Y".
std::string typeName(const Json& json) {
    switch (json.type()) {
    case Json::value_t::null:
        return "null";
    case Json::value_t::boolean:
        return "a boolean";
    case Json::value_t::string:
        return "a string " + quoted(shortened(json.get<std::string>()));
    case Json::value_t::array:
        return "an array of " + std::to_string(json.size());
    case Json::value_t::object:
        return "an object";
    default:
        return json.is_number() ? "the number " + formatNumber(json.get<double>())
                                : "something else";
    }
}

std::string memberPath(const std::string& parent, std::string_view key) {
    const bool plain = !key.empty() && key.find_first_not_of("abcdefghijklmnopqrstuvwxyz"
                                                             "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                             "0123456789_-") == key.npos;
    if (!plain) return parent + "[" + quoted(std::string(key)) + "]";
    return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string elementPath(const std::string& parent, std::size_t index) {
    return parent + "[" + std::to_string(index) + "]";
}

// Builds the document as nlohmann's own parser does, but rejects duplicate keys (which would let
// the last one win silently) and nesting deeper than kMaxDepth, and keeps the byte offset of a
// syntax error so that it can be given as line and column.
class DocumentBuilder : public nlohmann::json_sax<Json> {
  public:
    Json root;
    std::size_t errorOffset = 0;
    std::string errorText;   // set for a syntax error
    std::string problemPath; // set with problem for a duplicate key or deep nesting
    std::string problem;

    bool null() override { return add(nullptr); }
    bool boolean(bool value) override { return add(value); }
    bool number_integer(number_integer_t value) override { return add(value); }
    bool number_unsigned(number_unsigned_t value) override { return add(value); }
    bool number_float(number_float_t value, const string_t&) override { return add(value); }
    bool string(string_t& value) override { return add(std::move(value)); }
    bool binary(binary_t& value) override { return add(Json::binary(std::move(value))); }
    bool start_object(std::size_t) override { return open(Json::object()); }
    bool start_array(std::size_t) override { return open(Json::array()); }
    bool end_object() override { return close(); }
    bool end_array() override { return close(); }

    bool key(string_t& key) override {
        Frame& frame = stack_.back();
        if (!frame.keys.insert(key).second) {
            return stop(memberPath(frame.path, key), "duplicate key");
        }
        frame.key = key;
        return true;
    }

    bool parse_error(std::size_t offset, const std::string&, const Json::exception& e) override {
        errorOffset = offset;
        errorText = e.what();
        return false;
    }

  private:
    struct Frame {
        Json* node;
        std::string path;
        std::set<std::string> keys;
        std::string key; // the member being read
    };

    // Adds a value where the parser stands.
    Json* insert(Json value) {
        if (stack_.empty()) {
            root = std::move(value);
            return &root;
        }
        Json& parent = *stack_.back().node;
        if (parent.is_array()) {
            parent.push_back(std::move(value));
            return &parent.back();
        }
        Json& member = parent[stack_.back().key];
        member = std::move(value);
        return &member;
    }

    bool add(Json value) {
        insert(std::move(value));
        return true;
    }

    bool open(Json container) {
        std::string path;
        if (!stack_.empty()) {
            const Frame& parent = stack_.back();
            path = parent.node->is_array() ? elementPath(parent.path, parent.node->size())
                                           : memberPath(parent.path, parent.key);
        }
        if (stack_.size() >= kMaxDepth) {
            return stop(path, "nested deeper than " + std::to_string(kMaxDepth) + " levels");
        }
        stack_.push_back({insert(std::move(container)), std::move(path), {}, {}});
        return true;
    }

    bool close() {
        stack_.pop_back();
        return true;
    }

    bool stop(std::string path, std::string what) {
        problemPath = std::move(path);
        problem = std::move(what);
        return false;
    }

    std::vector<Frame> stack_;
};

// nlohmann's text without its "[json.exception...] parse error at line 1, column 2: " prefix,
// and with bytes beyond ASCII escaped (the token it quotes may be invalid UTF-8).
std::string syntaxProblem(const std::string& what) {
    std::string text = what.substr(what.find("] ") == what.npos ? 0 : what.find("] ") + 2);
    if (text.rfind("parse error", 0) == 0 && text.find(": ") != text.npos) {
        text.erase(0, text.find(": ") + 2);
    }
    std::string clean;
    for (unsigned char c : text) {
        if (c < 0x80) {
            clean += static_cast<char>(c);
        } else {
            constexpr char kHex[] = "0123456789ABCDEF";
            clean += {'\\', 'x', kHex[c >> 4], kHex[c & 15]};
        }
    }
    return clean;
}

// "LINE:COLUMN" (1-based, the column in characters) of the byte before `offset`: nlohmann's
// offset counts the bytes read, the offending one last.
std::string lineAndColumn(std::string_view text, std::size_t offset) {
    const std::size_t at = std::min(offset == 0 ? 0 : offset - 1, text.size());
    const std::size_t lineStart = at == 0 ? 0 : text.rfind('\n', at - 1) + 1; // npos + 1 == 0
    std::size_t line = 1;
    for (std::size_t i = 0; i < lineStart; ++i) {
        line += text[i] == '\n';
    }
    std::size_t column = 1;
    for (std::size_t i = lineStart; i < at; ++i) {
        column += (static_cast<unsigned char>(text[i]) & 0xC0) != 0x80; // skip continuation bytes
    }
    return std::to_string(line) + ":" + std::to_string(column);
}

} // namespace

Json parseDocument(std::string_view text, const std::string& origin) {
    DocumentBuilder builder;
    if (Json::sax_parse(text, &builder)) return std::move(builder.root);
    if (!builder.problem.empty()) {
        throwInput(origin + ": " + builder.problemPath + ": " + builder.problem);
    }
    throwInput(origin + ":" + lineAndColumn(text, builder.errorOffset) + ": " +
               syntaxProblem(builder.errorText));
}

void Value::fail(const std::string& problem) const {
    throwInput(*origin_ + ": " + (path_.empty() ? "" : path_ + ": ") + problem);
}

void Value::failAt(std::string_view key, const std::string& problem) const {
    Value(*json_, memberPath(path_, key), *origin_).fail(problem);
}

void Value::object(std::initializer_list<std::string_view> allowed) const {
    if (!json_->is_object()) fail("expected an object, got " + type());
    for (const auto& item : json_->items()) {
        if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end()) {
            failAt(item.key(), "unknown key (allowed: " + joined(allowed, ", ") + ")");
        }
    }
}

std::optional<Value> Value::get(std::string_view key) const {
    if (!json_->is_object()) fail("expected an object, got " + type());
    const auto it = json_->find(key);
    if (it == json_->end()) return std::nullopt;
    return Value(*it, memberPath(path_, key), *origin_);
}

Value Value::require(std::string_view key) const {
    if (auto member = get(key)) return *member;
    failAt(key, "missing (required)");
}

std::size_t Value::array(std::size_t min, std::size_t max) const {
    if (!json_->is_array()) fail("expected an array, got " + type());
    if (json_->size() < min || json_->size() > max) {
        fail("expected " + std::to_string(min) + " to " + std::to_string(max) + " entries, got " +
             std::to_string(json_->size()));
    }
    return json_->size();
}

Value Value::element(std::size_t index) const {
    return Value((*json_)[index], elementPath(path_, index), *origin_);
}

double Value::number(const Range& range) const {
    if (!json_->is_number()) fail("expected a number, got " + type());
    const double x = json_->get<double>();
    if (!range.contains(x)) fail(describe(range) + ", got " + formatNumber(x));
    return x;
}

bool Value::boolean() const {
    if (!json_->is_boolean()) fail("expected true or false, got " + type());
    return json_->get<bool>();
}

bool Value::isString() const {
    return json_->is_string();
}

std::string Value::string() const {
    if (!json_->is_string()) fail("expected a string, got " + type());
    return json_->get<std::string>();
}

std::string Value::type() const {
    return typeName(*json_);
}

bool Value::isArrayOf(std::size_t size) const {
    return json_->is_array() && json_->size() == size;
}

std::size_t Value::indexIn(std::span<const std::string_view> names) const {
    if (json_->is_string()) {
        const auto found = std::find(names.begin(), names.end(), json_->get<std::string>());
        if (found != names.end()) return std::size_t(found - names.begin());
    }
    fail("expected one of " + joined(names, ", ") + ", got " + type());
}

} // namespace halfway::scene
