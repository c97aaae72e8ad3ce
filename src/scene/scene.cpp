// The scene schema (docs/scene-format.md): which keys each block has, their types, ranges and
// defaults, read through scene/json_reader.h; the output settings in force and the camera frame.
#include "scene/scene.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <fstream>
#include <iterator>
#include <numeric>
#include <system_error>

#include "base/error.h"
#include "scene/json_reader.h"

namespace halfway::scene {
namespace {

// Names of the scene file's own enumerations, indexed by the value (the enums count up from 0);
// the settings' names are in settings.h's tables.
constexpr std::string_view kTextureEncodingNames[] = {"srgb", "linear"};
constexpr std::string_view kTextureFilterNames[] = {"linear", "nearest"};
constexpr std::string_view kBuiltinTextureNames[] = {"wood", "checker", "wood-normal",
                                                     "wood-specular"};
constexpr std::string_view kObjectTypeNames[] = {"quad"};

// The limits of the contract (so that every valid scene renders finite in float32).
constexpr double kMaxMagnitude = 1e6; // coordinates, colours, sizes, shininess, ambient
constexpr double kMaxDistance = 1e10; // near, far, min_light_distance: ours, for float32
constexpr double kMinDistance = 1e-6; // near, min_light_distance
constexpr double kMaxFarNearRatio = 1e10;
constexpr double kZeroLength = 1e-12;  // a normal, tangent or up shorter than this is zero
constexpr double kParallelSine = 1e-6; // up is parallel to the view direction below this
constexpr double kOrthogonalCosine = 1e-3;

constexpr Range kCoordinate{-kMaxMagnitude, kMaxMagnitude};
constexpr Range kMagnitude{0, kMaxMagnitude};               // colours, ambient, shininess
constexpr Range kPositiveMagnitude{0, kMaxMagnitude, true}; // sizes, uv_repeat
constexpr Range kFovY{0, 180, true, true};
constexpr Range kNear{kMinDistance, kMaxDistance};
constexpr Range kFar{0, kMaxDistance, true};
constexpr Range kMinLightDistance{kMinDistance, kMaxDistance};
constexpr Range kGammaValue{0, kInfinity, true};

// One value of a setting (settings.h), by its name.
template <typename E> E readSetting(const Value& value) {
    return value.named<E>([](const std::string& name) { return parse<E>(name); }, names<E>(", "));
}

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
    value.object({"gamma", "transfer", "gamma_value", "texture_decode", "intermediate", "view",
                  "map_decode", "maps"});
    OutputOptions output;
    if (auto v = value.get("gamma")) output.gamma = readSetting<GammaMode>(*v);
    if (auto v = value.get("transfer")) output.transfer = readSetting<Transfer>(*v);
    if (auto v = value.get("gamma_value")) output.gammaValue = v->number(kGammaValue);
    if (auto v = value.get("texture_decode")) output.textureDecode = readSetting<TextureDecode>(*v);
    if (auto v = value.get("intermediate")) output.intermediate = readSetting<Intermediate>(*v);
    if (auto v = value.get("view")) output.view = readSetting<View>(*v);
    if (auto v = value.get("map_decode")) output.mapDecode = readSetting<MapDecode>(*v);
    if (auto v = value.get("maps")) output.maps = readSetting<Maps>(*v);
    return output;
}

// A texture or a map; `encoding` is the default of its kind (maps are linear).
Texture readTexture(const Value& value, const std::filesystem::path& folder,
                    TextureEncoding encoding) {
    value.object({"file", "builtin", "encoding", "filter", "mipmaps"});
    const auto file = value.get("file");
    const auto builtin = value.get("builtin");
    if (file.has_value() == builtin.has_value()) {
        value.fail("expected exactly one of file and builtin");
    }
    Texture texture{.encoding = encoding};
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
    if (auto v = value.get("model")) specular.model = readSetting<SpecularModel>(*v);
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
    value.object({"albedo", "texture", "ambient", "specular", "specular_map", "normal_map",
                  "normal_strength"});
    Material material;
    if (auto v = value.get("albedo")) material.albedo = v->vec3(kMagnitude);
    if (auto v = value.get("texture"))
        material.texture = readTexture(*v, folder, TextureEncoding::Srgb);
    if (auto v = value.get("ambient")) material.ambient = v->number(kMagnitude);
    if (auto v = value.get("specular")) material.specular = readSpecular(*v);
    if (auto v = value.get("specular_map"))
        material.specularMap = readTexture(*v, folder, TextureEncoding::Linear);
    if (auto v = value.get("normal_map"))
        material.normalMap = readTexture(*v, folder, TextureEncoding::Linear);
    if (auto v = value.get("normal_strength")) material.normalStrength = v->number(kMagnitude);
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
        scene.attenuation = readSetting<Attenuation>(*v);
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
        for (const auto* texture :
             {&object.material.texture, &object.material.specularMap, &object.material.normalMap})
            if (*texture) add((*texture)->file);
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
    out.maps = commandLine.maps.value_or(scene.maps.value_or(defaults.maps));
    out.mapDecode = commandLine.mapDecode ? commandLine.mapDecode : scene.mapDecode;
    return out;
}

bool decodesAsSrgb(const Texture& map, const ResolvedOutput& output) {
    if (output.mapDecode) return implies(*output.mapDecode).srgbView;
    return map.encoding == TextureEncoding::Srgb;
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
