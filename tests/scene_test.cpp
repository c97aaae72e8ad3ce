// Tests of the scene loader: defaults, every rule of the scene format and its error messages, the
// enumerations' names, the output precedence and the camera frame.
#include "scene/scene.h"

#include "base/error.h"

#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

namespace halfway::scene {
namespace {

using Members = std::map<std::string, std::string>; // key → JSON text; an empty text drops the key

std::string object(const Members& members) {
    std::string text = "{";
    for (const auto& [key, value] : members) {
        if (value.empty()) continue;
        text += (text.size() > 1 ? ", \"" : "\"") + key + "\": " + value;
    }
    return text + "}";
}

Members with(Members base, const Members& changes) {
    for (const auto& [key, value] : changes)
        base[key] = value;
    return base;
}

std::string camera(const Members& changes = {}) {
    return object(with({{"position", "[0, 0, 3]"}, {"target", "[0, 0, 0]"}}, changes));
}

std::string quad(const Members& changes = {}) {
    return object(with({{"type", "\"quad\""},
                        {"center", "[0, 0, 0]"},
                        {"normal", "[0, 0, 1]"},
                        {"tangent", "[1, 0, 0]"},
                        {"size", "[1, 1]"}},
                       changes));
}

std::string repeated(const std::string& item, int count) {
    std::string text = "[";
    for (int i = 0; i < count; ++i)
        text += (i ? ", " : "") + item;
    return text + "]";
}

// The minimal valid scene with top-level members changed.
std::string scene(const Members& changes = {}) {
    return object(with({{"camera", camera()}, {"objects", "[" + quad() + "]"}}, changes));
}
std::string sceneWithQuad(const Members& quadChanges) {
    return scene({{"objects", "[" + quad(quadChanges) + "]"}});
}
std::string sceneWithMaterial(const std::string& material) {
    return sceneWithQuad({{"material", material}});
}

::testing::AssertionResult accepts(const std::string& json) {
    try {
        parseScene(json, "test.json");
        return ::testing::AssertionSuccess();
    } catch (const Error& e) {
        return ::testing::AssertionFailure() << "rejected: " << e.what() << "\n  " << json;
    }
}

// Rejected with exit code 2 and a one-line message that contains `expected`.
::testing::AssertionResult rejects(const std::string& json, const std::string& expected,
                                   const std::filesystem::path& origin = "test.json") {
    try {
        parseScene(json, origin);
    } catch (const Error& e) {
        const std::string message = e.what();
        if (e.code() != ExitCode::BadInput) {
            return ::testing::AssertionFailure()
                   << "exit code " << int(e.code()) << ": " << message;
        }
        if (message.find('\n') != std::string::npos) {
            return ::testing::AssertionFailure() << "not one line: " << message;
        }
        if (message.find(expected) == std::string::npos) {
            return ::testing::AssertionFailure()
                   << "message \"" << message << "\" lacks \"" << expected << "\"";
        }
        return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure() << "accepted: " << json;
}

void expectNear(const glm::dvec3& actual, const glm::dvec3& expected, double tolerance = 1e-12) {
    for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(actual[i], expected[i], tolerance) << "component " << i;
}

// A fresh folder per test for files the loader reads.
class SceneFiles : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
        folder_ = std::filesystem::temp_directory_path() /
                  ("halfway_scene_test_" + std::to_string(::getpid()) + "_" + test->name());
        std::filesystem::remove_all(folder_);
        std::filesystem::create_directories(folder_);
    }
    void TearDown() override { std::filesystem::remove_all(folder_); }

    std::filesystem::path write(const std::filesystem::path& relative, const std::string& text) {
        const auto path = folder_ / relative;
        std::filesystem::create_directories(path.parent_path());
        std::ofstream(path, std::ios::binary) << text;
        return path;
    }

    std::filesystem::path folder_;
};

TEST(SceneDefaults, MinimalSceneGetsTheContractDefaults) {
    const Scene s = parseScene(scene(), "test.json");
    EXPECT_EQ(s.file, std::filesystem::path("test.json"));
    expectNear(s.camera.position, {0, 0, 3});
    expectNear(s.camera.target, {0, 0, 0});
    expectNear(s.camera.up, {0, 1, 0});
    EXPECT_EQ(s.camera.fovY, 45);
    EXPECT_EQ(s.camera.near, 0.1);
    EXPECT_EQ(s.camera.far, 100);
    expectNear(s.background, {0, 0, 0});
    EXPECT_EQ(s.attenuation, Attenuation::InverseSquare);
    EXPECT_EQ(s.minLightDistance, 0.01);
    EXPECT_FALSE(s.output.gamma || s.output.transfer || s.output.gammaValue ||
                 s.output.textureDecode || s.output.intermediate);
    EXPECT_TRUE(s.lights.empty());
    ASSERT_EQ(s.objects.size(), 1u);
    const Quad& q = s.objects[0];
    EXPECT_EQ(q.uvRepeat, glm::dvec2(1, 1));
    expectNear(q.material.albedo, {1, 1, 1});
    EXPECT_FALSE(q.material.texture.has_value());
    EXPECT_EQ(q.material.ambient, 0);
    EXPECT_EQ(q.material.specular.model, SpecularModel::BlinnPhong);
    EXPECT_EQ(q.material.specular.shininess, 32);
    expectNear(q.material.specular.color, {1, 1, 1});
    EXPECT_FALSE(q.material.specular.fromAlbedo);
}

TEST(SceneDefaults, TextureDefaults) {
    const Scene s = parseScene(sceneWithMaterial(R"({"texture": {"builtin": "checker"}})"), "t");
    const Texture& t = *s.objects[0].material.texture;
    EXPECT_EQ(t.builtin, "checker");
    EXPECT_TRUE(t.file.empty());
    EXPECT_EQ(t.encoding, TextureEncoding::Srgb);
    EXPECT_EQ(t.filter, TextureFilter::Linear);
    EXPECT_TRUE(t.mipmaps);
}

TEST(SceneParse, FullSceneRoundTrip) {
    const std::string json = R"({
  "camera": {"position": [1, 2, 3], "target": [0, 0.5, 0], "up": [0, 1, 0.5],
             "fov_y": 60, "near": 0.5, "far": 50},
  "background": [0.01, 0.02, 0.03],
  "attenuation": "inverse",
  "min_light_distance": 0.25,
  "output": {"gamma": "compute", "transfer": "power", "gamma_value": 2.4,
             "texture_decode": "shader", "intermediate": "rgba32f"},
  "lights": [{"position": [-3, 0, 0], "color": [0.25, 0.5, 2]},
             {"position": [1, 1, 1], "color": [1, 1, 1]}],
  "objects": [{
    "type": "quad",
    "center": [0, -0.5, 0], "normal": [0, 1, 0], "tangent": [1, 0, 0],
    "size": [20, 10], "uv_repeat": [10, 5],
    "material": {
      "albedo": [0.5, 0.6, 0.7],
      "texture": {"builtin": "wood", "encoding": "linear", "filter": "nearest", "mipmaps": false},
      "ambient": 0.05,
      "specular": {"model": "phong", "shininess": 8, "color": [0.3, 0.3, 0.3]}
    }
  }, {"type": "quad", "center": [0, 0, -1], "normal": [0, 0, 1], "tangent": [0, 1, 0],
      "size": [1, 2], "material": {"specular": {"color": "albedo"}}}]
})";
    const Scene s = parseScene(json, "full.json");
    expectNear(s.camera.position, {1, 2, 3});
    expectNear(s.camera.target, {0, 0.5, 0});
    expectNear(s.camera.up, {0, 1, 0.5});
    EXPECT_EQ(s.camera.fovY, 60);
    EXPECT_EQ(s.camera.near, 0.5);
    EXPECT_EQ(s.camera.far, 50);
    expectNear(s.background, {0.01, 0.02, 0.03});
    EXPECT_EQ(s.attenuation, Attenuation::Inverse);
    EXPECT_EQ(s.minLightDistance, 0.25);
    EXPECT_EQ(s.output.gamma, GammaMode::Compute);
    EXPECT_EQ(s.output.transfer, Transfer::Power);
    EXPECT_EQ(s.output.gammaValue, 2.4);
    EXPECT_EQ(s.output.textureDecode, TextureDecode::Shader);
    EXPECT_EQ(s.output.intermediate, Intermediate::Rgba32f);
    ASSERT_EQ(s.lights.size(), 2u);
    expectNear(s.lights[0].position, {-3, 0, 0});
    expectNear(s.lights[0].color, {0.25, 0.5, 2});
    expectNear(s.lights[1].position, {1, 1, 1});
    ASSERT_EQ(s.objects.size(), 2u);
    const Quad& floor = s.objects[0];
    expectNear(floor.center, {0, -0.5, 0});
    expectNear(floor.normal, {0, 1, 0});
    expectNear(floor.tangent, {1, 0, 0});
    EXPECT_EQ(floor.size, glm::dvec2(20, 10));
    EXPECT_EQ(floor.uvRepeat, glm::dvec2(10, 5));
    const Material& m = floor.material;
    expectNear(m.albedo, {0.5, 0.6, 0.7});
    ASSERT_TRUE(m.texture.has_value());
    EXPECT_EQ(m.texture->builtin, "wood");
    EXPECT_EQ(m.texture->encoding, TextureEncoding::Linear);
    EXPECT_EQ(m.texture->filter, TextureFilter::Nearest);
    EXPECT_FALSE(m.texture->mipmaps);
    EXPECT_EQ(m.ambient, 0.05);
    EXPECT_EQ(m.specular.model, SpecularModel::Phong);
    EXPECT_EQ(m.specular.shininess, 8);
    expectNear(m.specular.color, {0.3, 0.3, 0.3});
    EXPECT_FALSE(m.specular.fromAlbedo);
    EXPECT_TRUE(s.objects[1].material.specular.fromAlbedo);
    expectNear(s.objects[1].tangent, {0, 1, 0});
}

TEST(SceneParse, NormalIsNormalizedAndTangentReorthogonalized) {
    const Scene s = parseScene(
        sceneWithQuad({{"normal", "[0, 2, 0]"}, {"tangent", "[3, 0.002, 0]"}}), "test.json");
    const Quad& q = s.objects[0];
    expectNear(q.normal, {0, 1, 0});
    EXPECT_NEAR(glm::length(q.tangent), 1, 1e-15);
    EXPECT_NEAR(glm::dot(q.normal, q.tangent), 0, 1e-15);
    EXPECT_GT(q.tangent.x, 0.999);
}

TEST(SceneSyntax, ReportsLineAndColumn) {
    // Line 3 holds a second number where a comma belongs.
    const std::string json = "{\n  \"camera\": {\n    \"near\": 0.1 0.2\n  }\n}";
    EXPECT_TRUE(rejects(json, "test.json:3:"));
    EXPECT_TRUE(rejects(json, "syntax error"));
    EXPECT_TRUE(rejects("{\"camera\": {,}}", "test.json:1:13: "));
}

TEST(SceneSyntax, ColumnsCountCharactersNotBytes) {
    EXPECT_TRUE(rejects("{\"é\": x}", "test.json:1:7: "));
}

TEST(SceneSyntax, UnexpectedEndOfInput) {
    EXPECT_TRUE(rejects("", "test.json:1:1: "));
    EXPECT_TRUE(rejects("{\n\"camera\": {", "test.json:2:12: "));
    EXPECT_TRUE(rejects("{\n\"camera\": {", "end of input"));
}

TEST(SceneSyntax, TrailingCommaAndCommentsAreErrors) {
    EXPECT_TRUE(rejects("{\"a\": 1,}", "test.json:1:"));
    EXPECT_TRUE(rejects("// scene\n{}", "test.json:1:"));
}

TEST(SceneSyntax, InvalidUtf8IsASyntaxErrorAndStaysPrintable) {
    EXPECT_TRUE(rejects("{\n\"camera\": \"\xff\"}", "test.json:2:"));
    EXPECT_TRUE(rejects("{\n\"camera\": \"\xff\"}", "UTF-8"));
    EXPECT_TRUE(rejects("{\n\"camera\": \"\xff\"}", "\\xFF"));
    EXPECT_TRUE(rejects("\xc3\x28", "test.json:1:"));
}

TEST(SceneSyntax, NumberOverflowingDoubleIsRejected) {
    // JSON has no NaN or Inf; nlohmann turns 1e400 into an out_of_range error while parsing.
    EXPECT_TRUE(rejects(scene({{"background", "[1e400, 0, 0]"}}), "test.json:1:"));
    EXPECT_TRUE(rejects(scene({{"background", "[1e400, 0, 0]"}}), "number overflow"));
    EXPECT_TRUE(rejects(scene({{"background", "[-1e400, 0, 0]"}}), "number overflow"));
    EXPECT_TRUE(rejects("{\n\n  \"background\": [0, 1e400, 0]}", "test.json:3:"));
    // Underflow to zero is a plain, valid zero.
    EXPECT_TRUE(accepts(scene({{"background", "[1e-400, 0, 0]"}})));
}

TEST(SceneSyntax, DeepNestingIsRejected) {
    const int depth = 100000;
    const std::string deep = std::string(depth, '[') + std::string(depth, ']');
    EXPECT_TRUE(rejects(deep, "nested deeper than 64 levels"));
    EXPECT_TRUE(rejects(scene({{"background", deep}}), "test.json: background"));
    // 64 levels in all (the scene object, then 63 arrays) reach the type check.
    const std::string ok = std::string(63, '[') + std::string(63, ']');
    EXPECT_TRUE(rejects(scene({{"background", ok}}), "background: expected an array of 3 numbers"));
    const std::string over = std::string(64, '[') + std::string(64, ']');
    EXPECT_TRUE(rejects(scene({{"background", over}}), "nested deeper than 64 levels"));
}

TEST(SceneSyntax, DuplicateKeysAreRejected) {
    EXPECT_TRUE(rejects(scene({{"camera", R"({"position": [0, 0, 3], "target": [0, 0, 0],
                                              "near": 0.1, "near": 1})"}}),
                        "test.json: camera.near: duplicate key"));
    EXPECT_TRUE(
        rejects(R"({"objects": [1, {"a": 1, "a": 2}]})", "test.json: objects[1].a: duplicate"));
}

TEST(SceneErrors, TopLevelMustBeAnObject) {
    EXPECT_TRUE(rejects("[]", "test.json: expected an object, got an array of 0"));
    EXPECT_TRUE(rejects("3", "test.json: expected an object, got the number 3"));
}

TEST(SceneErrors, EmptyOriginIsNamedInMessages) {
    EXPECT_TRUE(rejects(scene({{"foo", "1"}}), "<scene>: foo: unknown key", ""));
}

TEST(SceneErrors, UnknownKeysAtEveryLevel) {
    EXPECT_TRUE(rejects(scene({{"foo", "1"}}), "test.json: foo: unknown key (allowed: camera, "));
    EXPECT_TRUE(
        rejects(scene({{"camera", camera({{"fov", "45"}})}}), "test.json: camera.fov: unknown"));
    EXPECT_TRUE(
        rejects(scene({{"output", R"({"gama": "srgb"})"}}), "test.json: output.gama: unknown"));
    EXPECT_TRUE(rejects(scene({{"lights", R"([{"position": [0, 0, 1], "color": [1, 1, 1],
                                               "intensity": 2}])"}}),
                        "test.json: lights[0].intensity: unknown key"));
    EXPECT_TRUE(rejects(sceneWithQuad({{"radius", "1"}}), "test.json: objects[0].radius: unknown"));
    EXPECT_TRUE(rejects(sceneWithMaterial(R"({"roughness": 1})"),
                        "test.json: objects[0].material.roughness: unknown key"));
    EXPECT_TRUE(rejects(sceneWithMaterial(R"({"texture": {"builtin": "wood", "wrap": "clamp"}})"),
                        "test.json: objects[0].material.texture.wrap: unknown key"));
    EXPECT_TRUE(rejects(sceneWithMaterial(R"({"specular": {"power": 2}})"),
                        "test.json: objects[0].material.specular.power: unknown key"));
}

TEST(SceneErrors, UnusualKeysAreQuotedInThePath) {
    EXPECT_TRUE(rejects(scene({{"camera", camera({{"a b", "1"}})}}), R"(camera["a b"]: unknown)"));
    EXPECT_TRUE(
        rejects(scene({{"camera", camera({{"a\\nb", "1"}})}}), R"(camera["a\nb"]: unknown)"));
}

TEST(SceneErrors, MissingRequiredKeys) {
    EXPECT_TRUE(rejects(scene({{"camera", ""}}), "test.json: camera: missing (required)"));
    EXPECT_TRUE(rejects(scene({{"objects", ""}}), "test.json: objects: missing (required)"));
    EXPECT_TRUE(rejects(scene({{"camera", camera({{"position", ""}})}}),
                        "test.json: camera.position: missing (required)"));
    EXPECT_TRUE(rejects(scene({{"camera", camera({{"target", ""}})}}),
                        "test.json: camera.target: missing (required)"));
    for (const char* key : {"type", "center", "normal", "tangent", "size"}) {
        EXPECT_TRUE(rejects(sceneWithQuad({{key, ""}}),
                            "test.json: objects[0]." + std::string(key) + ": missing (required)"));
    }
    EXPECT_TRUE(rejects(scene({{"lights", R"([{"color": [1, 1, 1]}])"}}),
                        "test.json: lights[0].position: missing (required)"));
    EXPECT_TRUE(rejects(scene({{"lights", R"([{"position": [1, 1, 1]}])"}}),
                        "test.json: lights[0].color: missing (required)"));
}

TEST(SceneErrors, WrongTypes) {
    EXPECT_TRUE(
        rejects(scene({{"camera", "[]"}}), "test.json: camera: expected an object, got an array"));
    EXPECT_TRUE(
        rejects(scene({{"camera", camera({{"position", "\"origin\""}})}}),
                "test.json: camera.position: expected an array of 3 numbers, got a string"));
    EXPECT_TRUE(
        rejects(scene({{"camera", camera({{"position", "[0, 3]"}})}}),
                "test.json: camera.position: expected an array of 3 numbers, got an array of 2"));
    EXPECT_TRUE(rejects(scene({{"camera", camera({{"position", "[0, \"3\", 1]"}})}}),
                        "test.json: camera.position[1]: expected a number, got a string \"3\""));
    EXPECT_TRUE(rejects(scene({{"camera", camera({{"fov_y", "\"45\""}})}}),
                        "test.json: camera.fov_y: expected a number"));
    EXPECT_TRUE(rejects(scene({{"camera", camera({{"near", "null"}})}}),
                        "test.json: camera.near: expected a number, got null"));
    EXPECT_TRUE(rejects(scene({{"attenuation", "2"}}),
                        "test.json: attenuation: expected one of none, inverse, inverse-square"));
    EXPECT_TRUE(rejects(scene({{"attenuation", "\"quadratic\""}}),
                        "attenuation: expected one of none, inverse, inverse-square, got a string "
                        "\"quadratic\""));
    EXPECT_TRUE(
        rejects(scene({{"lights", "{}"}}), "test.json: lights: expected an array, got an object"));
    EXPECT_TRUE(rejects(scene({{"objects", "[1]"}}), "test.json: objects[0]: expected an object"));
    EXPECT_TRUE(rejects(scene({{"output", R"({"gamma": "linear"})"}}),
                        "test.json: output.gamma: expected one of off, srgb, shader, compute"));
    EXPECT_TRUE(rejects(scene({{"output", R"({"transfer": "rec709"})"}}),
                        "test.json: output.transfer: expected one of srgb, power"));
    EXPECT_TRUE(
        rejects(scene({{"output", R"({"texture_decode": true})"}}),
                "test.json: output.texture_decode: expected one of hardware, shader, none"));
    EXPECT_TRUE(rejects(scene({{"output", R"({"intermediate": "rgb8"})"}}),
                        "test.json: output.intermediate: expected one of rgba16f, rgba32f, rgba8"));
    EXPECT_TRUE(rejects(scene({{"output", R"({"gamma_value": "2.2"})"}}),
                        "test.json: output.gamma_value: expected a number"));
    EXPECT_TRUE(rejects(sceneWithMaterial(R"({"specular": {"model": "cook-torrance"}})"),
                        "objects[0].material.specular.model: expected one of phong, blinn-phong"));
    EXPECT_TRUE(rejects(sceneWithMaterial(R"({"specular": {"color": "red"}})"),
                        "objects[0].material.specular.color: expected an array of 3 numbers or "
                        "\"albedo\""));
    EXPECT_TRUE(rejects(sceneWithMaterial(R"({"ambient": [0.1, 0.1, 0.1]})"),
                        "objects[0].material.ambient: expected a number, got an array of 3"));
    EXPECT_TRUE(rejects(sceneWithMaterial(R"({"texture": {"builtin": "wood", "mipmaps": 1}})"),
                        "objects[0].material.texture.mipmaps: expected true or false"));
    EXPECT_TRUE(
        rejects(sceneWithMaterial(R"({"texture": {"builtin": "wood", "encoding": "gamma"}})"),
                "objects[0].material.texture.encoding: expected one of srgb, linear"));
    EXPECT_TRUE(rejects(sceneWithMaterial(R"({"texture": {"builtin": "wood", "filter": "cubic"}})"),
                        "objects[0].material.texture.filter: expected one of linear, nearest"));
    EXPECT_TRUE(rejects(sceneWithMaterial(R"({"texture": "wood.png"})"),
                        "objects[0].material.texture: expected an object"));
    EXPECT_TRUE(rejects(sceneWithQuad({{"size", "[1, 1, 1]"}}),
                        "objects[0].size: expected an array of 2 numbers"));
}

TEST(SceneErrors, LongStringsAreShortenedInMessages) {
    const std::string value = "\"" + std::string(100, 'x') + "\"";
    EXPECT_TRUE(rejects(scene({{"attenuation", value}}),
                        "got a string \"" + std::string(40, 'x') + "...\""));
}

TEST(SceneErrors, WindowsLineEndingsCountLines) {
    EXPECT_TRUE(rejects("{\r\n\"camera\": {\r\n\"near\": x}}", "test.json:3:"));
}

TEST(SceneErrors, OnlyQuadsAreSupported) {
    EXPECT_TRUE(
        rejects(scene({{"objects", R"([{"type": "sphere", "center": [0, 0, 0], "radius": 1}])"}}),
                "test.json: objects[0].type: \"sphere\" is not supported (only quad is)"));
    EXPECT_TRUE(
        rejects(sceneWithQuad({{"type", "\"box\""}}), "objects[0].type: \"box\" is not supported"));
    EXPECT_TRUE(rejects(sceneWithQuad({{"type", "\"triangle\""}}),
                        "objects[0].type: expected one of quad, got a string \"triangle\""));
}

TEST(SceneRanges, FieldOfView) {
    EXPECT_TRUE(accepts(scene({{"camera", camera({{"fov_y", "0.001"}})}})));
    EXPECT_TRUE(accepts(scene({{"camera", camera({{"fov_y", "179.999"}})}})));
    EXPECT_TRUE(rejects(scene({{"camera", camera({{"fov_y", "0"}})}}),
                        "test.json: camera.fov_y: must be > 0 and < 180, got 0"));
    EXPECT_TRUE(rejects(scene({{"camera", camera({{"fov_y", "180"}})}}),
                        "test.json: camera.fov_y: must be > 0 and < 180, got 180"));
    EXPECT_TRUE(rejects(scene({{"camera", camera({{"fov_y", "-10"}})}}), "camera.fov_y: must be"));
}

TEST(SceneRanges, NearAndFar) {
    EXPECT_TRUE(accepts(scene({{"camera", camera({{"near", "1e-6"}, {"far", "1"}})}})));
    EXPECT_TRUE(rejects(scene({{"camera", camera({{"near", "9.99e-7"}})}}),
                        "test.json: camera.near: must be >= 1e-6"));
    EXPECT_TRUE(
        rejects(scene({{"camera", camera({{"near", "0"}})}}), "camera.near: must be >= 1e-6"));
    EXPECT_TRUE(
        rejects(scene({{"camera", camera({{"near", "-1"}})}}), "camera.near: must be >= 1e-6"));
    EXPECT_TRUE(accepts(scene({{"camera", camera({{"near", "1"}, {"far", "1.0000001"}})}})));
    EXPECT_TRUE(rejects(scene({{"camera", camera({{"near", "1"}, {"far", "1"}})}}),
                        "test.json: camera.far: must be > near (1), got 1"));
    EXPECT_TRUE(rejects(scene({{"camera", camera({{"far", "0.05"}})}}),
                        "camera.far: must be > near (0.1), got 0.05"));
    // A near beyond the default far names far, the key to change.
    EXPECT_TRUE(
        rejects(scene({{"camera", camera({{"near", "200"}})}}), "camera.far: must be > near"));
    EXPECT_TRUE(rejects(scene({{"camera", camera({{"far", "0"}})}}), "camera.far: must be > 0"));
}

TEST(SceneRanges, FarOverNearRatio) {
    EXPECT_TRUE(accepts(scene({{"camera", camera({{"near", "0.5"}, {"far", "5e9"}})}})));
    EXPECT_TRUE(rejects(scene({{"camera", camera({{"near", "0.5"}, {"far", "5.00001e9"}})}}),
                        "test.json: camera.far: far/near must be <= 1e10"));
    EXPECT_TRUE(rejects(scene({{"camera", camera({{"near", "1e-6"}, {"far", "1e5"}})}}),
                        "camera.far: far/near must be <= 1e10"));
}

TEST(SceneRanges, LightCount) {
    const std::string light = R"({"position": [0, 0, 1], "color": [1, 1, 1]})";
    EXPECT_TRUE(accepts(scene({{"lights", "[]"}})));
    EXPECT_TRUE(accepts(scene({{"lights", repeated(light, kMaxLights)}})));
    EXPECT_EQ(parseScene(scene({{"lights", repeated(light, 64)}}), "t").lights.size(), 64u);
    EXPECT_TRUE(rejects(scene({{"lights", repeated(light, 65)}}),
                        "test.json: lights: expected 0 to 64 entries, got 65"));
}

TEST(SceneRanges, ObjectCount) {
    EXPECT_TRUE(rejects(scene({{"objects", "[]"}}),
                        "test.json: objects: expected 1 to 256 entries, got 0"));
    EXPECT_TRUE(accepts(scene({{"objects", repeated(quad(), kMaxObjects)}})));
    EXPECT_TRUE(rejects(scene({{"objects", repeated(quad(), 257)}}),
                        "test.json: objects: expected 1 to 256 entries, got 257"));
}

TEST(SceneRanges, Shininess) {
    const auto withShininess = [](const std::string& x) {
        return sceneWithMaterial(R"({"specular": {"shininess": )" + x + "}}");
    };
    EXPECT_TRUE(accepts(withShininess("0")));
    EXPECT_TRUE(accepts(withShininess("1e6")));
    EXPECT_TRUE(
        rejects(withShininess("-1e-9"),
                "test.json: objects[0].material.specular.shininess: must be >= 0 and <= 1e6"));
    EXPECT_TRUE(rejects(withShininess("1000001"),
                        "specular.shininess: must be >= 0 and <= 1e6, got 1000001"));
}

TEST(SceneRanges, Colours) {
    EXPECT_TRUE(accepts(scene({{"background", "[0, 1e6, 2.5]"}})));
    EXPECT_TRUE(rejects(scene({{"background", "[-0.001, 0, 0]"}}),
                        "test.json: background[0]: must be >= 0 and <= 1e6, got -0.001"));
    EXPECT_TRUE(
        rejects(scene({{"background", "[0, 0, 1.000001e6]"}}), "background[2]: must be >= 0"));
    EXPECT_TRUE(rejects(scene({{"lights", R"([{"position": [0, 0, 1], "color": [1, -1, 1]}])"}}),
                        "test.json: lights[0].color[1]: must be >= 0"));
    EXPECT_TRUE(rejects(sceneWithMaterial(R"({"albedo": [1, 1, -0.5]})"),
                        "objects[0].material.albedo[2]: must be >= 0"));
    EXPECT_TRUE(rejects(sceneWithMaterial(R"({"specular": {"color": [2e6, 0, 0]}})"),
                        "objects[0].material.specular.color[0]: must be >= 0 and <= 1e6, got 2e6"));
    EXPECT_TRUE(accepts(sceneWithMaterial(R"({"ambient": 1e6})")));
    EXPECT_TRUE(rejects(sceneWithMaterial(R"({"ambient": -0.1})"),
                        "objects[0].material.ambient: must be >= 0"));
}

TEST(SceneRanges, Coordinates) {
    EXPECT_TRUE(accepts(scene({{"camera", camera({{"position", "[1e6, -1e6, 1e6]"}})}})));
    EXPECT_TRUE(rejects(scene({{"camera", camera({{"target", "[0, -1000000.1, 0]"}})}}),
                        "test.json: camera.target[1]: must be >= -1e6 and <= 1e6"));
    EXPECT_TRUE(
        rejects(sceneWithQuad({{"center", "[2e6, 0, 0]"}}), "objects[0].center[0]: must be"));
    EXPECT_TRUE(rejects(scene({{"lights", R"([{"position": [0, 0, 1e7], "color": [1, 1, 1]}])"}}),
                        "lights[0].position[2]: must be >= -1e6 and <= 1e6"));
}

TEST(SceneRanges, SizesAndRepeat) {
    EXPECT_TRUE(accepts(sceneWithQuad({{"size", "[1e6, 1e-9]"}})));
    EXPECT_TRUE(rejects(sceneWithQuad({{"size", "[0, 1]"}}),
                        "test.json: objects[0].size[0]: must be > 0 and <= 1e6, got 0"));
    EXPECT_TRUE(
        rejects(sceneWithQuad({{"size", "[1, 1000000.5]"}}), "objects[0].size[1]: must be > 0"));
    EXPECT_TRUE(
        rejects(sceneWithQuad({{"uv_repeat", "[1, 0]"}}), "objects[0].uv_repeat[1]: must be > 0"));
    EXPECT_TRUE(
        rejects(sceneWithQuad({{"uv_repeat", "[-1, 1]"}}), "objects[0].uv_repeat[0]: must be > 0"));
}

TEST(SceneRanges, MinLightDistanceAndGammaValue) {
    EXPECT_TRUE(accepts(scene({{"min_light_distance", "1e-6"}})));
    EXPECT_TRUE(rejects(scene({{"min_light_distance", "9e-7"}}),
                        "test.json: min_light_distance: must be >= 1e-6"));
    EXPECT_TRUE(
        rejects(scene({{"min_light_distance", "0"}}), "min_light_distance: must be >= 1e-6"));
    EXPECT_TRUE(accepts(scene({{"output", R"({"gamma_value": 0.001})"}})));
    EXPECT_TRUE(rejects(scene({{"output", R"({"gamma_value": 0})"}}),
                        "test.json: output.gamma_value: must be > 0, got 0"));
}

TEST(SceneGeometry, UpParallelToTheViewIsRejected) {
    EXPECT_TRUE(rejects(scene({{"camera", camera({{"up", "[0, 0, 1]"}})}}),
                        "test.json: camera.up: must not be parallel to the view direction"));
    EXPECT_TRUE(rejects(scene({{"camera", camera({{"up", "[0, 0, -5]"}})}}),
                        "camera.up: must not be parallel"));
    EXPECT_TRUE(rejects(scene({{"camera", camera({{"up", "[0, 1e-7, 1]"}})}}),
                        "camera.up: must not be parallel"));
    EXPECT_TRUE(accepts(scene({{"camera", camera({{"up", "[0, 1e-5, 1]"}})}})));
    // The default up counts too: looking straight down needs an up of its own.
    EXPECT_TRUE(rejects(scene({{"camera", camera({{"position", "[0, 3, 0]"}})}}),
                        "camera.up: must not be parallel"));
    EXPECT_TRUE(
        accepts(scene({{"camera", camera({{"position", "[0, 3, 0]"}, {"up", "[0, 0, -1]"}})}})));
    EXPECT_TRUE(
        rejects(scene({{"camera", camera({{"up", "[0, 0, 0]"}})}}), "camera.up: must not be zero"));
}

TEST(SceneGeometry, PositionEqualToTargetIsRejected) {
    EXPECT_TRUE(
        rejects(scene({{"camera", camera({{"position", "[1, 2, 3]"}, {"target", "[1, 2, 3]"}})}}),
                "test.json: camera.target: must differ from position"));
}

TEST(SceneGeometry, ZeroNormalOrTangentIsRejected) {
    EXPECT_TRUE(rejects(sceneWithQuad({{"normal", "[0, 0, 0]"}}),
                        "test.json: objects[0].normal: must not be zero"));
    EXPECT_TRUE(rejects(sceneWithQuad({{"normal", "[0, 0, 9e-13]"}}),
                        "objects[0].normal: must not be zero"));
    EXPECT_TRUE(accepts(sceneWithQuad({{"normal", "[0, 0, 1e-11]"}})));
    EXPECT_TRUE(rejects(sceneWithQuad({{"tangent", "[0, 0, 0]"}}),
                        "test.json: objects[0].tangent: must not be zero"));
}

TEST(SceneGeometry, TangentMustBeOrthogonalToTheNormal) {
    EXPECT_TRUE(accepts(sceneWithQuad({{"tangent", "[1, 0, 0.0009]"}})));
    EXPECT_TRUE(rejects(sceneWithQuad({{"tangent", "[1, 0, 0.0011]"}}),
                        "test.json: objects[0].tangent: must be orthogonal to the normal within "
                        "0.001 (|cos| = 0.0011)"));
    EXPECT_TRUE(rejects(sceneWithQuad({{"tangent", "[0, 0, 1]"}}),
                        "objects[0].tangent: must be orthogonal"));
    EXPECT_TRUE(
        rejects(scene({{"objects", "[" + quad() + ", " + quad({{"tangent", "[1, 1, 1]"}}) + "]"}}),
                "test.json: objects[1].tangent: must be orthogonal"));
}

TEST(SceneTexture, ExactlyOneOfFileAndBuiltin) {
    EXPECT_TRUE(rejects(
        sceneWithMaterial(R"({"texture": {"builtin": "wood", "file": "a.png"}})"),
        "test.json: objects[0].material.texture: expected exactly one of file and builtin"));
    EXPECT_TRUE(rejects(sceneWithMaterial(R"({"texture": {"encoding": "srgb"}})"),
                        "objects[0].material.texture: expected exactly one of file and builtin"));
    EXPECT_TRUE(rejects(sceneWithMaterial(R"({"texture": {"builtin": "marble"}})"),
                        "objects[0].material.texture.builtin: expected one of wood, checker"));
    EXPECT_TRUE(rejects(sceneWithMaterial(R"({"texture": {"file": ""}})"),
                        "objects[0].material.texture.file: expected a file name"));
    EXPECT_TRUE(rejects(sceneWithMaterial(R"({"texture": {"file": 3}})"),
                        "objects[0].material.texture.file: expected a string"));
}

TEST_F(SceneFiles, MissingTextureFileIsNamed) {
    const auto origin = folder_ / "scene.json";
    EXPECT_TRUE(rejects(sceneWithMaterial(R"({"texture": {"file": "missing.png"}})"),
                        origin.string() + ": objects[0].material.texture.file: no such file \"" +
                            (folder_ / "missing.png").string() + "\"",
                        origin));
}

TEST_F(SceneFiles, TextureFileMustBeARegularFile) {
    std::filesystem::create_directories(folder_ / "textures");
    EXPECT_TRUE(rejects(sceneWithMaterial(R"({"texture": {"file": "textures"}})"),
                        "objects[0].material.texture.file: not a regular file",
                        folder_ / "s.json"));
}

TEST_F(SceneFiles, RelativeTexturePathsResolveAgainstTheSceneFolder) {
    const auto texture = write("textures/wood.png", "not really a PNG");
    const auto shared = write("shared.png", "x");
    const auto file = write("scenes/room.json",
                            sceneWithMaterial(R"({"texture": {"file": "../textures/wood.png"}})"));
    const Scene s = loadScene(file);
    EXPECT_EQ(s.file, file);
    ASSERT_TRUE(s.objects[0].material.texture.has_value());
    const auto& resolved = s.objects[0].material.texture->file;
    EXPECT_TRUE(resolved.is_absolute());
    EXPECT_EQ(resolved, texture.lexically_normal());
    EXPECT_TRUE(s.objects[0].material.texture->builtin.empty());

    // An absolute path stays as it is.
    const Scene absolute =
        parseScene(sceneWithMaterial(R"({"texture": {"file": ")" + shared.string() + R"("}})"),
                   "elsewhere.json");
    EXPECT_EQ(absolute.objects[0].material.texture->file, shared);
}

// What a command must not write over: the scene file, then each texture file once (builtin
// textures are no file).
TEST_F(SceneFiles, InputFilesAreTheSceneAndEachTextureFileOnce) {
    const auto wood = write("wood.png", "x");
    const auto tiles = write("tiles.png", "x");
    const std::string objects =
        "[" + quad({{"material", R"({"texture": {"file": "wood.png"}})"}}) + ", " +
        quad({{"material", R"({"texture": {"builtin": "checker"}})"}}) + ", " +
        quad({{"material", R"({"texture": {"file": "tiles.png"}})"}}) + ", " +
        quad({{"material", R"({"texture": {"file": "wood.png"}})"}}) + ", " + quad() + "]";
    const auto file = write("s.json", scene({{"objects", objects}}));
    EXPECT_EQ(inputFiles(loadScene(file)), (std::vector<std::filesystem::path>{file, wood, tiles}));
    EXPECT_EQ(inputFiles(parseScene(scene(), "")), std::vector<std::filesystem::path>{});
}

TEST_F(SceneFiles, RelativeSceneFileResolvesAgainstTheWorkingDirectory) {
    write("wood.png", "x");
    const auto previous = std::filesystem::current_path();
    std::filesystem::current_path(folder_);
    const Scene s =
        parseScene(sceneWithMaterial(R"({"texture": {"file": "wood.png"}})"), "scene.json");
    std::filesystem::current_path(previous);
    EXPECT_EQ(s.objects[0].material.texture->file, folder_ / "wood.png");
}

TEST_F(SceneFiles, LoadSceneReportsUnreadableFiles) {
    const auto missing = folder_ / "missing.json";
    try {
        loadScene(missing);
        ADD_FAILURE() << "loaded a missing file";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ExitCode::BadInput);
        EXPECT_EQ(std::string(e.what()),
                  missing.string() + ": cannot read: No such file or directory");
    }
    try {
        loadScene(folder_);
        ADD_FAILURE() << "loaded a directory";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ExitCode::BadInput);
        EXPECT_EQ(std::string(e.what()), folder_.string() + ": cannot read: is a directory");
    }
}

TEST_F(SceneFiles, LoadSceneNamesTheFileInErrors) {
    const auto file = write("bad.json", "{\n  \"camera\": 3\n}");
    try {
        loadScene(file);
        ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()),
                  file.string() + ": camera: expected an object, got the number 3");
    }
}

TEST(SceneNames, EveryNameRoundTrips) {
    for (auto v : {SpecularModel::Phong, SpecularModel::BlinnPhong}) {
        EXPECT_EQ(parse<SpecularModel>(name(v)), v);
    }
    for (auto v : {Attenuation::None, Attenuation::Inverse, Attenuation::InverseSquare}) {
        EXPECT_EQ(parse<Attenuation>(name(v)), v);
    }
    for (auto v : {GammaMode::Off, GammaMode::Srgb, GammaMode::Shader, GammaMode::Compute}) {
        EXPECT_EQ(parse<GammaMode>(name(v)), v);
    }
    for (auto v : {Transfer::Srgb, Transfer::Power, Transfer::SrgbSqrt, Transfer::SrgbPoly,
                   Transfer::SrgbNear})
        EXPECT_EQ(parse<Transfer>(name(v)), v);
    for (auto v : {TextureDecode::Hardware, TextureDecode::Shader, TextureDecode::None,
                   TextureDecode::AfterFilter}) {
        EXPECT_EQ(parse<TextureDecode>(name(v)), v);
    }
    for (auto v : {Intermediate::Rgba16f, Intermediate::Rgba32f, Intermediate::Rgba8}) {
        EXPECT_EQ(parse<Intermediate>(name(v)), v);
    }
}

TEST(SceneNames, ContractNames) {
    EXPECT_EQ(name(SpecularModel::BlinnPhong), "blinn-phong");
    EXPECT_EQ(name(Attenuation::InverseSquare), "inverse-square");
    EXPECT_EQ(name(GammaMode::Off), "off");
    EXPECT_EQ(name(Transfer::Power), "power");
    EXPECT_EQ(name(TextureDecode::Hardware), "hardware");
    EXPECT_EQ(name(TextureDecode::AfterFilter), "after-filter");
    EXPECT_EQ(name(Transfer::SrgbNear), "srgb-near");
    EXPECT_EQ(name(Intermediate::Rgba8), "rgba8");
    EXPECT_EQ(parse<SpecularModel>("Phong"), std::nullopt); // names are case-sensitive
    EXPECT_EQ(parse<Attenuation>("inverse_square"), std::nullopt);
    EXPECT_EQ(parse<GammaMode>(""), std::nullopt);
    EXPECT_EQ(parse<Transfer>("gamma"), std::nullopt);
    EXPECT_EQ(parse<TextureDecode>("software"), std::nullopt);
    EXPECT_EQ(parse<Intermediate>("rgba16"), std::nullopt);
}

TEST(SceneOutput, DefaultsWithNothingSet) {
    const ResolvedOutput r = resolveOutput({}, {});
    EXPECT_EQ(r.gamma, GammaMode::Srgb);
    EXPECT_EQ(r.transfer, Transfer::Srgb);
    EXPECT_EQ(r.gammaValue, 2.2);
    EXPECT_EQ(r.textureDecode, TextureDecode::Hardware);
    EXPECT_EQ(r.intermediate, Intermediate::Rgba16f);
}

TEST(SceneOutput, CommandLineBeatsSceneBeatsDefault) {
    OutputOptions scene;
    scene.gamma = GammaMode::Shader;
    scene.transfer = Transfer::Power;
    scene.gammaValue = 1.8;
    scene.intermediate = Intermediate::Rgba8;
    OutputOptions commandLine;
    commandLine.gamma = GammaMode::Compute;
    commandLine.gammaValue = 2.4;
    const ResolvedOutput r = resolveOutput(scene, commandLine);
    EXPECT_EQ(r.gamma, GammaMode::Compute); // command line
    EXPECT_EQ(r.transfer, Transfer::Power); // scene
    EXPECT_EQ(r.gammaValue, 2.4);           // command line
    EXPECT_EQ(r.intermediate, Intermediate::Rgba8);
    EXPECT_EQ(r.textureDecode, TextureDecode::Hardware); // default

    commandLine.textureDecode = TextureDecode::Shader;
    scene.textureDecode = TextureDecode::None;
    EXPECT_EQ(resolveOutput(scene, commandLine).textureDecode, TextureDecode::Shader);
    commandLine.textureDecode.reset();
    EXPECT_EQ(resolveOutput(scene, commandLine).textureDecode, TextureDecode::None);
}

TEST(SceneOutput, GammaOffDefaultsTextureDecodeToNone) {
    OutputOptions off;
    off.gamma = GammaMode::Off;
    EXPECT_EQ(resolveOutput(off, {}).textureDecode, TextureDecode::None);
    EXPECT_EQ(resolveOutput({}, off).textureDecode, TextureDecode::None);
    // The command line's gamma decides, not the scene's.
    OutputOptions srgb;
    srgb.gamma = GammaMode::Srgb;
    EXPECT_EQ(resolveOutput(off, srgb).textureDecode, TextureDecode::Hardware);
    EXPECT_EQ(resolveOutput(srgb, off).textureDecode, TextureDecode::None);
    // An explicit decode stays, whatever the gamma.
    OutputOptions offWithDecode = off;
    offWithDecode.textureDecode = TextureDecode::Hardware;
    EXPECT_EQ(resolveOutput(offWithDecode, {}).textureDecode, TextureDecode::Hardware);
}

TEST(SceneOutput, SceneOutputBlockFeedsResolution) {
    const Scene s = parseScene(scene({{"output", R"({"gamma": "off"})"}}), "test.json");
    EXPECT_EQ(resolveOutput(s.output, {}).textureDecode, TextureDecode::None);
}

TEST(SceneCamera, FrameOfTheDefaultCamera) {
    const CameraFrame f = cameraFrame(Camera{});
    expectNear(f.forward, {0, 0, -1});
    expectNear(f.right, {1, 0, 0});
    expectNear(f.up, {0, 1, 0});
}

TEST(SceneCamera, FrameIsOrthonormalForATiltedUp) {
    Camera camera;
    camera.position = {2, 1, 2};
    camera.target = {0, 0, 0};
    camera.up = {0.3, 1, 0};
    const CameraFrame f = cameraFrame(camera);
    expectNear(f.forward, glm::normalize(glm::dvec3(-2, -1, -2)));
    EXPECT_NEAR(glm::length(f.right), 1, 1e-15);
    EXPECT_NEAR(glm::length(f.up), 1, 1e-15);
    EXPECT_NEAR(glm::dot(f.right, f.forward), 0, 1e-15);
    EXPECT_NEAR(glm::dot(f.up, f.forward), 0, 1e-15);
    EXPECT_NEAR(glm::dot(f.right, f.up), 0, 1e-15);
    EXPECT_GT(glm::dot(f.up, camera.up), 0);                  // u leans towards the given up
    expectNear(glm::cross(f.right, f.up), -f.forward, 1e-15); // right-handed, looking down −z
}

} // namespace
} // namespace halfway::scene
