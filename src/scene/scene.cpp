// The scene file: parsing and validating its JSON (docs/scene-format.md), the enumerations' names,
// the output settings in force and the camera frame.
#include "scene/scene.h"

#include "base/error.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <numeric>
#include <set>
#include <system_error>

#include <nlohmann/json.hpp>

namespace halfway::scene {
namespace {

using Json = nlohmann::json;

// Names of the enumerations' values, indexed by the value (the enums count up from 0).
// Names of the scene file's own enumerations, indexed by the value (the enums count up from 0);
// the settings' names are in settings.h's tables.
constexpr std::string_view kTextureEncodingNames[] = {"srgb", "linear"};
constexpr std::string_view kTextureFilterNames[] = {"linear", "nearest"};
constexpr std::string_view kBuiltinTextureNames[] = {"wood", "checker"};
constexpr std::string_view kObjectTypeNames[] = {"quad"};

template <typename E, std::size_t N>
std::optional<E> parseName(const std::string_view (&names)[N], std::string_view name) {
    for (std::size_t i = 0; i < N; ++i) {
        if (names[i] == name) return static_cast<E>(i);
    }
    return std::nullopt;
}

template <typename Names> std::string joinNames(const Names& names) {
    std::string joined;
    for (std::string_view name : names) {
        if (!joined.empty()) joined += ", ";
        joined += name;
    }
    return joined;
}

// The limits of the contract (so that every valid scene renders finite in float32).
constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kMaxMagnitude = 1e6; // coordinates, colours, sizes, shininess, ambient
constexpr double kMaxDistance = 1e10; // near, far, min_light_distance: ours, for float32
constexpr double kMinDistance = 1e-6; // near, min_light_distance
constexpr double kMaxFarNearRatio = 1e10;
constexpr double kZeroLength = 1e-12;  // a normal, tangent or up shorter than this is zero
constexpr double kParallelSine = 1e-6; // up is parallel to the view direction below this
constexpr double kOrthogonalCosine = 1e-3;
constexpr std::size_t kMaxDepth = 64; // nesting of arrays and objects

// A closed or open interval of allowed numbers; an infinite bound is no bound.
struct Range {
    double min = -kInfinity;
    double max = kInfinity;
    bool minOpen = false;
    bool maxOpen = false;

    bool contains(double x) const {
        return std::isfinite(x) && (minOpen ? x > min : x >= min) && (maxOpen ? x < max : x <= max);
    }
};

constexpr Range kCoordinate{-kMaxMagnitude, kMaxMagnitude};
constexpr Range kMagnitude{0, kMaxMagnitude};               // colours, ambient, shininess
constexpr Range kPositiveMagnitude{0, kMaxMagnitude, true}; // sizes, uv_repeat
constexpr Range kFovY{0, 180, true, true};
constexpr Range kNear{kMinDistance, kMaxDistance};
constexpr Range kFar{0, kMaxDistance, true};
constexpr Range kMinLightDistance{kMinDistance, kMaxDistance};
constexpr Range kGammaValue{0, kInfinity, true};

// Shortest round-trip form (or `digits` significant ones), with the exponent as people write it
// ("1e6", not "1e+06").
std::string formatNumber(double x, int digits = 0) {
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

std::string describe(const Range& range) {
    std::string text;
    if (range.min != -kInfinity) text += (range.minOpen ? "> " : ">= ") + formatNumber(range.min);
    if (range.max != kInfinity) {
        if (!text.empty()) text += " and ";
        text += (range.maxOpen ? "< " : "<= ") + formatNumber(range.max);
    }
    return "must be " + text;
}

// A JSON string literal: keeps messages on one line whatever the text holds.
std::string quoted(const std::string& text) {
    return Json(text).dump(-1, ' ', false, Json::error_handler_t::replace); // any path's bytes
}

// At most about 40 bytes, cut between UTF-8 characters.
std::string shortened(std::string text) {
    constexpr std::size_t kMaxLength = 40;
    if (text.size() <= kMaxLength) return text;
    std::size_t end = kMaxLength;
    while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80)
        --end;
    return text.substr(0, end) + "...";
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

Json parseDocument(std::string_view text, const std::string& origin) {
    DocumentBuilder builder;
    if (Json::sax_parse(text, &builder)) return std::move(builder.root);
    if (!builder.problem.empty()) {
        throwInput(origin + ": " + builder.problemPath + ": " + builder.problem);
    }
    throwInput(origin + ":" + lineAndColumn(text, builder.errorOffset) + ": " +
               syntaxProblem(builder.errorText));
}

// A value of the document with its key path: reads it as the expected type and range, or throws
// the one-line message that names the file and the path.
class Value {
  public:
    Value(const Json& json, std::string path, const std::string& origin)
        : json_(&json), path_(std::move(path)), origin_(&origin) {}

    [[noreturn]] void fail(const std::string& problem) const {
        throwInput(*origin_ + ": " + (path_.empty() ? "" : path_ + ": ") + problem);
    }
    // For a member that may be absent (a default, a required key, a pair of keys at odds).
    [[noreturn]] void failAt(std::string_view key, const std::string& problem) const {
        Value(*json_, memberPath(path_, key), *origin_).fail(problem);
    }

    // Checks that this is an object with no keys but `allowed`.
    void object(std::initializer_list<std::string_view> allowed) const {
        if (!json_->is_object()) fail("expected an object, got " + typeName(*json_));
        for (const auto& item : json_->items()) {
            if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end()) {
                failAt(item.key(), "unknown key (allowed: " + joinNames(allowed) + ")");
            }
        }
    }

    std::optional<Value> get(std::string_view key) const {
        if (!json_->is_object()) fail("expected an object, got " + typeName(*json_));
        const auto it = json_->find(key);
        if (it == json_->end()) return std::nullopt;
        return Value(*it, memberPath(path_, key), *origin_);
    }

    Value require(std::string_view key) const {
        if (auto member = get(key)) return *member;
        failAt(key, "missing (required)");
    }

    // Checks that this is an array of min to max entries; returns its size.
    std::size_t array(std::size_t min, std::size_t max) const {
        if (!json_->is_array()) fail("expected an array, got " + typeName(*json_));
        if (json_->size() < min || json_->size() > max) {
            fail("expected " + std::to_string(min) + " to " + std::to_string(max) +
                 " entries, got " + std::to_string(json_->size()));
        }
        return json_->size();
    }

    Value element(std::size_t index) const {
        return Value((*json_)[index], elementPath(path_, index), *origin_);
    }

    double number(const Range& range) const {
        if (!json_->is_number()) fail("expected a number, got " + typeName(*json_));
        const double x = json_->get<double>();
        if (!range.contains(x)) fail(describe(range) + ", got " + formatNumber(x));
        return x;
    }

    template <int N> glm::vec<N, double> vector(const Range& range) const {
        if (!json_->is_array() || json_->size() != N) {
            fail("expected an array of " + std::to_string(N) + " numbers, got " + typeName(*json_));
        }
        glm::vec<N, double> v;
        for (int i = 0; i < N; ++i) {
            v[i] = element(static_cast<std::size_t>(i)).number(range);
        }
        return v;
    }
    glm::dvec3 vec3(const Range& range) const { return vector<3>(range); }
    glm::dvec2 vec2(const Range& range) const { return vector<2>(range); }

    bool boolean() const {
        if (!json_->is_boolean()) fail("expected true or false, got " + typeName(*json_));
        return json_->get<bool>();
    }

    bool isString() const { return json_->is_string(); }

    std::string string() const {
        if (!json_->is_string()) fail("expected a string, got " + typeName(*json_));
        return json_->get<std::string>();
    }

    // One of `names`, as the value whose index it is.
    template <typename E, std::size_t N> E choice(const std::string_view (&names)[N]) const {
        if (json_->is_string()) {
            if (auto value = parseName<E>(names, json_->get<std::string>())) return *value;
        }
        fail("expected one of " + joinNames(names) + ", got " + typeName(*json_));
    }

    // One value of a setting (settings.h), by its name.
    template <typename E> E setting() const {
        if (json_->is_string()) {
            if (auto value = parse<E>(json_->get<std::string>())) return *value;
        }
        fail("expected one of " + names<E>(", ") + ", got " + typeName(*json_));
    }

  private:
    const Json* json_;
    std::string path_;
    const std::string* origin_;
};

Camera readCamera(const Value& value) {
    value.object({"position", "target", "up", "fov_y", "near", "far"});
    Camera camera;
    camera.position = value.require("position").vec3(kCoordinate);
    camera.target = value.require("target").vec3(kCoordinate);
    if (auto v = value.get("up")) camera.up = v->vec3(kCoordinate);
    if (auto v = value.get("fov_y")) camera.fovY = v->number(kFovY);
    if (auto v = value.get("near")) camera.near = v->number(kNear);
    if (auto v = value.get("far")) camera.far = v->number(kFar);

    // Errors between keys name the one that the check is about, given or defaulted.
    if (!(camera.far > camera.near)) {
        value.failAt("far", "must be > near (" + formatNumber(camera.near) + "), got " +
                                formatNumber(camera.far));
    }
    if (camera.far / camera.near > kMaxFarNearRatio) {
        value.failAt("far", "far/near must be <= " + formatNumber(kMaxFarNearRatio) + ", got " +
                                formatNumber(camera.far / camera.near));
    }
    const glm::dvec3 view = camera.target - camera.position;
    if (glm::length(view) < kZeroLength) value.failAt("target", "must differ from position");
    if (glm::length(camera.up) < kZeroLength) value.failAt("up", "must not be zero");
    if (glm::length(glm::cross(glm::normalize(view), glm::normalize(camera.up))) < kParallelSine) {
        value.failAt("up", "must not be parallel to the view direction (target - position)");
    }
    return camera;
}

Light readLight(const Value& value) {
    value.object({"position", "color"});
    Light light;
    light.position = value.require("position").vec3(kCoordinate);
    light.color = value.require("color").vec3(kMagnitude);
    return light;
}

OutputOptions readOutput(const Value& value) {
    value.object({"gamma", "transfer", "gamma_value", "texture_decode", "intermediate", "view"});
    OutputOptions output;
    if (auto v = value.get("gamma")) output.gamma = v->setting<GammaMode>();
    if (auto v = value.get("transfer")) output.transfer = v->setting<Transfer>();
    if (auto v = value.get("gamma_value")) output.gammaValue = v->number(kGammaValue);
    if (auto v = value.get("texture_decode")) output.textureDecode = v->setting<TextureDecode>();
    if (auto v = value.get("intermediate")) output.intermediate = v->setting<Intermediate>();
    if (auto v = value.get("view")) output.view = v->setting<View>();
    return output;
}

Texture readTexture(const Value& value, const std::filesystem::path& folder) {
    value.object({"file", "builtin", "encoding", "filter", "mipmaps"});
    const auto file = value.get("file");
    const auto builtin = value.get("builtin");
    if (file.has_value() == builtin.has_value()) {
        value.fail("expected exactly one of file and builtin");
    }
    Texture texture;
    if (builtin) {
        texture.builtin = kBuiltinTextureNames[builtin->choice<std::size_t>(kBuiltinTextureNames)];
    } else {
        const std::string name = file->string();
        if (name.empty()) file->fail("expected a file name, got \"\"");
        std::error_code error;
        std::filesystem::path path = std::filesystem::absolute(folder / name, error);
        if (error) file->fail("cannot resolve " + quoted(name) + ": " + error.message());
        path = path.lexically_normal();
        if (!std::filesystem::exists(path, error)) {
            file->fail("no such file " + quoted(path.string()));
        }
        if (!std::filesystem::is_regular_file(path, error)) {
            file->fail("not a regular file " + quoted(path.string()));
        }
        texture.file = path;
    }
    if (auto v = value.get("encoding")) {
        texture.encoding = v->choice<TextureEncoding>(kTextureEncodingNames);
    }
    if (auto v = value.get("filter")) {
        texture.filter = v->choice<TextureFilter>(kTextureFilterNames);
    }
    if (auto v = value.get("mipmaps")) texture.mipmaps = v->boolean();
    return texture;
}

Specular readSpecular(const Value& value) {
    value.object({"model", "shininess", "color"});
    Specular specular;
    if (auto v = value.get("model")) specular.model = v->setting<SpecularModel>();
    if (auto v = value.get("shininess")) specular.shininess = v->number(kMagnitude);
    if (auto v = value.get("color")) {
        if (!v->isString()) {
            specular.color = v->vec3(kMagnitude);
        } else if (v->string() == "albedo") {
            specular.fromAlbedo = true;
        } else {
            v->fail("expected an array of 3 numbers or \"albedo\", got a string " +
                    quoted(shortened(v->string())));
        }
    }
    return specular;
}

Material readMaterial(const Value& value, const std::filesystem::path& folder) {
    value.object({"albedo", "texture", "ambient", "specular"});
    Material material;
    if (auto v = value.get("albedo")) material.albedo = v->vec3(kMagnitude);
    if (auto v = value.get("texture")) material.texture = readTexture(*v, folder);
    if (auto v = value.get("ambient")) material.ambient = v->number(kMagnitude);
    if (auto v = value.get("specular")) material.specular = readSpecular(*v);
    return material;
}

// A direction's unit vector; zero (shorter than kZeroLength) is an error.
glm::dvec3 readDirection(const Value& value) {
    const glm::dvec3 v = value.vec3(kCoordinate);
    if (glm::length(v) < kZeroLength) value.fail("must not be zero");
    return glm::normalize(v);
}

Quad readObject(const Value& value, const std::filesystem::path& folder) {
    // The type first: a sphere's keys are unknown to a quad.
    const Value type = value.require("type");
    if (type.isString() && (type.string() == "box" || type.string() == "sphere")) {
        type.fail(quoted(type.string()) + " is not supported (only quad is)");
    }
    type.choice<std::size_t>(kObjectTypeNames);
    value.object({"type", "center", "normal", "tangent", "size", "uv_repeat", "material"});

    Quad quad;
    quad.center = value.require("center").vec3(kCoordinate);
    quad.normal = readDirection(value.require("normal"));
    const Value tangent = value.require("tangent");
    const glm::dvec3 t = readDirection(tangent);
    const double cosine = glm::dot(quad.normal, t);
    if (std::abs(cosine) > kOrthogonalCosine) {
        tangent.fail("must be orthogonal to the normal within " + formatNumber(kOrthogonalCosine) +
                     " (|cos| = " + formatNumber(std::abs(cosine), 3) + ")");
    }
    quad.tangent = glm::normalize(t - cosine * quad.normal);
    quad.size = value.require("size").vec2(kPositiveMagnitude);
    if (auto v = value.get("uv_repeat")) quad.uvRepeat = v->vec2(kPositiveMagnitude);
    if (auto v = value.get("material")) quad.material = readMaterial(*v, folder);
    return quad;
}

} // namespace

Scene parseScene(std::string_view json, const std::filesystem::path& origin) {
    const std::string originName = origin.empty() ? "<scene>" : origin.string();
    const Json document = parseDocument(json, originName);
    const Value root(document, "", originName);
    root.object({"camera", "background", "attenuation", "min_light_distance", "output", "lights",
                 "objects"});

    Scene scene;
    scene.file = origin;
    scene.camera = readCamera(root.require("camera"));
    if (auto v = root.get("background")) scene.background = v->vec3(kMagnitude);
    if (auto v = root.get("attenuation")) {
        scene.attenuation = v->setting<Attenuation>();
    }
    if (auto v = root.get("min_light_distance")) {
        scene.minLightDistance = v->number(kMinLightDistance);
    }
    if (auto v = root.get("output")) scene.output = readOutput(*v);
    if (auto v = root.get("lights")) {
        const std::size_t count = v->array(0, kMaxLights);
        for (std::size_t i = 0; i < count; ++i) {
            scene.lights.push_back(readLight(v->element(i)));
        }
    }
    const Value objects = root.require("objects");
    const std::size_t count = objects.array(1, kMaxObjects);
    for (std::size_t i = 0; i < count; ++i) {
        scene.objects.push_back(readObject(objects.element(i), origin.parent_path()));
    }
    return scene;
}

Scene loadScene(const std::filesystem::path& file) {
    const auto cannotRead = [&](const std::string& reason) {
        throwInput(file.string() + ": cannot read: " + reason);
    };
    std::error_code error;
    if (std::filesystem::is_directory(file, error)) cannotRead("is a directory");
    std::ifstream in(file, std::ios::binary);
    if (!in) cannotRead(std::generic_category().message(errno));
    std::string text;
    try { // libstdc++'s filebuf throws on a read error (EIO) whatever the stream's mask
        text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    } catch (const std::ios_base::failure&) {
        cannotRead(std::generic_category().message(EIO));
    }
    if (in.bad()) cannotRead(std::generic_category().message(errno));
    return parseScene(text, file);
}

std::vector<std::filesystem::path> inputFiles(const Scene& scene) {
    std::vector<std::filesystem::path> files;
    auto add = [&](const std::filesystem::path& file) {
        if (!file.empty() && std::find(files.begin(), files.end(), file) == files.end())
            files.push_back(file);
    };
    add(scene.file);
    for (const Quad& object : scene.objects)
        if (object.material.texture) add(object.material.texture->file);
    return files;
}

std::vector<int> allObjects(const Scene& scene) {
    std::vector<int> all(scene.objects.size());
    std::iota(all.begin(), all.end(), 0);
    return all;
}

ResolvedOutput resolveOutput(const OutputOptions& scene, const OutputOptions& commandLine) {
    const ResolvedOutput defaults;
    ResolvedOutput out;
    out.gamma = commandLine.gamma.value_or(scene.gamma.value_or(defaults.gamma));
    out.transfer = commandLine.transfer.value_or(scene.transfer.value_or(defaults.transfer));
    out.gammaValue =
        commandLine.gammaValue.value_or(scene.gammaValue.value_or(defaults.gammaValue));
    // The naive pipeline (gamma off) uses textures as they are: the lecture's uncorrected image.
    const TextureDecode decode =
        out.gamma == GammaMode::Off ? TextureDecode::None : defaults.textureDecode;
    out.textureDecode = commandLine.textureDecode.value_or(scene.textureDecode.value_or(decode));
    out.intermediate =
        commandLine.intermediate.value_or(scene.intermediate.value_or(defaults.intermediate));
    out.view = commandLine.view.value_or(scene.view.value_or(defaults.view));
    return out;
}

CameraFrame cameraFrame(const Camera& camera) {
    const glm::dvec3 forward = glm::normalize(camera.target - camera.position);
    const glm::dvec3 right = glm::normalize(glm::cross(forward, camera.up));
    return {forward, right, glm::cross(right, forward)};
}

Scene translated(Scene scene, const glm::dvec3& offset) {
    scene.camera.position += offset;
    scene.camera.target += offset;
    for (auto& light : scene.lights)
        light.position += offset;
    for (auto& object : scene.objects)
        object.center += offset;
    return scene;
}

} // namespace halfway::scene
