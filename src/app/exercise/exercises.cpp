// The exercises' table: scenes, settings, cases and mistakes (docs/exercises.md says the same
// in prose; docs_test holds the two together).
#include "app/exercise/exercises.h"

#include <fstream>
#include <iterator>

#include "app/data_dir.h"
#include "base/error.h"

namespace halfway::app::exercise {
namespace {

using scene::Attenuation;
using scene::GammaMode;
using scene::MapDecode;
using scene::Maps;
using scene::SpecularModel;
using scene::TextureDecode;
using scene::Transfer;

// The gallery's overhead view: looking down at the floor at about 70 degrees.
scene::Camera overheadCamera() {
    return {.position = {0, 2.5, 1}, .target = {0, -0.5, 0}, .up = {0, 0, -1}};
}

// A camera off to the side and low, looking across the floor.
scene::Camera sideCamera() {
    return {.position = {2.5, 0.3, 2}, .target = {0, -0.5, -1}, .up = {0, 1, 0}};
}

// The advanced_lighting floor's cases: its one light moves with the camera.
std::vector<Case> oneLightCases(std::vector<double> exponents) {
    std::vector<Case> cases = {
        {.name = "lecture",
         .what = "the lecture's camera, the light 0.5 above the floor",
         .shininess = exponents[0]},
        {.name = "overhead",
         .what = "seen from above, the light ahead of the camera",
         .camera = overheadCamera(),
         .light = glm::dvec3(0, 1.5, -1),
         .shininess = exponents[0]},
        {.name = "grazing",
         .what = "the light 0.1 above the floor, 2 behind the lecture's",
         .light = glm::dvec3(0, -0.4, -2),
         .shininess = exponents[0]},
    };
    for (std::size_t i = 1; i < exponents.size(); ++i) {
        std::string e = std::to_string(exponents[i]);
        e.erase(e.find_last_not_of('0') + 1);
        if (e.back() == '.') e.pop_back();
        cases.push_back({.name = "exponent-" + e,
                         .what = "the lecture's camera, exponent " + e,
                         .shininess = exponents[i]});
    }
    return cases;
}

// The gamma_correction floor's cases: four lights in a row, their exponent the uniform's.
std::vector<Case> fourLightCases() {
    return {
        {.name = "lecture", .what = "the lecture's camera, four lights 0.5 above the floor"},
        {.name = "overhead", .what = "seen from above", .camera = overheadCamera()},
        {.name = "side",
         .what = "a low camera from the side, the lights 0.2 above the floor, exponent 16",
         .camera = sideCamera(),
         .lightOffset = {0, -0.3, 0},
         .shininess = 16},
    };
}

std::vector<Exercise> makeExercises() {
    std::vector<Exercise> all;
    all.push_back({
        .name = "blinn-phong",
        .task = "turn Phong's specular (reflect, V.R) into Blinn-Phong's halfway vector",
        .lesson = "Blinn's H = normalize(L + V) has no cut-off where V and R part by 90 degrees",
        .scene = "advanced_lighting.json",
        .settings = {.specular = SpecularModel::BlinnPhong},
        .cases = oneLightCases({32, 8}),
        .mistakes = {{"starter", "Phong",
                      "the specular is still max(V.R, 0)^shininess; Blinn-Phong's is "
                      "max(N.H, 0)^shininess with H = normalize(L + V)"},
                     {"not-normalized", "the halfway vector not normalized",
                      "L + V is up to 2 long, so N.(L + V) overshoots 1: normalize it"},
                     {"view-reversed", "the view vector reversed",
                      "V goes from the surface to the camera: normalize(viewPos - FragPos)"},
                     {"exponent-scaled", "the exponent scaled",
                      "shininess is already Blinn-Phong's exponent; the 2-4x rule matches a "
                      "Phong highlight, it is not applied on top"}},
    });
    all.push_back({
        .name = "cutoff",
        .task = "paint magenta where Phong's term is cut off and Blinn-Phong's is not",
        .lesson = "Phong's max(V.R, 0) is cut off where V.R <= 0 though N.L > 0 and N.H > 0, "
                  "visible at low exponents",
        .scene = "advanced_lighting.json",
        .settings = {.specular = SpecularModel::Phong, .view = scene::View::Cutoff},
        .cases = oneLightCases({1, 0.5}),
        .mistakes = {{"starter", "no cut-off painted",
                      "paint vec4(1, 0, 1, 1) where N.L > 0, V.R <= 0 and N.H > 0"},
                     {"reflect-flipped", "reflect(lightDir, normal)",
                      "reflect takes the incident vector, from the light to the surface: "
                      "reflect(-lightDir, normal)"},
                     {"blinn-image", "the lit colour is Blinn-Phong's",
                      "outside the magenta the view shows Phong's image: "
                      "max(V.R, 0)^shininess"}},
    });
    all.push_back({
        .name = "encode",
        .task = "encode the output in the shader, pow(color, 1/2.2), for a UNORM framebuffer",
        .lesson = "lighting happens in linear space; the display expects encoded values",
        .scene = "gamma_correction.json",
        .settings = {.gamma = GammaMode::Shader, .transfer = Transfer::Power, .gammaValue = 2.2},
        .cases = fourLightCases(),
        .mistakes = {{"starter", "not encoded",
                      "a UNORM framebuffer shows what the shader writes: encode it with "
                      "pow(color, vec3(1.0 / 2.2))"},
                     {"decode-curve", "pow(color, 2.2)",
                      "2.2 is the decoding exponent; encoding raises to 1/2.2"},
                     {"texture-encoded", "the texture encoded, not the result",
                      "encode the final colour, after all the lighting"}},
    });
    all.push_back({
        .name = "encode-once",
        .task = "the shader encodes and so does the sRGB framebuffer: encode once",
        .lesson = "an sRGB framebuffer encodes what the shader writes; encoding in the shader "
                  "too washes the image out",
        .scene = "gamma_correction.json",
        .settings = {.gamma = GammaMode::Srgb},
        .cases = fourLightCases(),
        .mistakes = {{"starter", "encoded twice",
                      "the framebuffer is sRGB, so the shader must not encode"},
                     {"decoded-instead", "pow(color, 2.2)",
                      "the sRGB framebuffer encodes once; the shader writes linear light, "
                      "neither encoded nor decoded"},
                     {"texture-encoded", "the texture encoded",
                      "the framebuffer encodes the whole image; the shader encodes nothing"}},
    });
    all.push_back({
        .name = "decode",
        .task = "the texture arrives as sRGB codes in a UNORM image: decode it in the shader",
        .lesson = "diffuse textures are sRGB: decode them (pow 2.2) before lighting, once",
        .scene = "gamma_correction.json",
        .settings = {.gamma = GammaMode::Srgb, .textureDecode = TextureDecode::Shader},
        .cases = fourLightCases(),
        .mistakes = {{"starter", "not decoded",
                      "the texel is an sRGB code: pow(texel, vec3(2.2)) makes it linear"},
                     {"decoded-twice", "decoded twice",
                      "the texel is decoded once: one pow(texel, vec3(2.2))"},
                     {"decoded-after-lighting", "decoded after lighting",
                      "decode the texel before it is lit, not the lit colour"}},
    });
    all.push_back({
        .name = "attenuation",
        .task = "make the lights fall off as 1/d^2, with the output gamma-corrected",
        .lesson = "1/d^2 is physically right, and looks right once the output is encoded",
        .scene = "gamma_correction.json",
        .settings = {.attenuation = Attenuation::InverseSquare,
                     .gamma = GammaMode::Shader,
                     .transfer = Transfer::Power,
                     .gammaValue = 2.2},
        .cases = fourLightCases(),
        .mistakes = {{"starter", "1/d for 1/d^2",
                      "light falls off with the square of the distance: 1.0 / (d * d)"},
                     {"none", "no attenuation", "the light falls off as 1.0 / (d * d)"},
                     {"not-encoded", "1/d^2 not encoded",
                      "the framebuffer is UNORM: keep the shader's pow(color, 1/2.2)"}},
    });
    all.push_back({
        .name = "linear-maps",
        .task = "the normal and specular maps are decoded as if sRGB: read them as stored",
        .lesson = "diffuse textures are sRGB; specular and normal maps hold data and are linear",
        .scene = "linear_maps.json",
        .settings = {.gamma = GammaMode::Srgb,
                     .textureDecode = TextureDecode::Hardware,
                     .mapDecode = MapDecode::Linear,
                     .maps = Maps::On},
        .cases = fourLightCases(),
        .mistakes = {{"starter", "both maps decoded",
                      "a normal map holds directions and a specular map factors: read both "
                      "as stored, with no pow(texel, vec3(2.2))"},
                     {"normal-decoded", "the normal map decoded",
                      "the normal map is linear: 2 * texel - 1 of the texel as stored"},
                     {"specular-decoded", "the specular map decoded",
                      "the specular map is linear: its texel as stored scales the highlight"},
                     {"not-expanded", "the normal map's texel used as the normal",
                      "a normal map stores (n + 1) / 2: the normal is 2 * texel - 1"},
                     {"tangent-space", "the normal not turned into world space",
                      "the map's normal is in tangent space: TBN * n is the world's"}},
    });
    return all;
}

} // namespace

const std::vector<Exercise>& exercises() {
    static const std::vector<Exercise> all = makeExercises();
    return all;
}

const Exercise& find(std::string_view name) {
    std::string names;
    for (const Exercise& e : exercises()) {
        if (e.name == name) return e;
        names += (names.empty() ? "" : ", ") + e.name;
    }
    throwInput("no exercise \"" + std::string(name) + "\" (the exercises: " + names + ")");
}

std::filesystem::path directory() {
    return dataDirectory() / "exercises";
}

std::filesystem::path starterFile(const Exercise& exercise) {
    return directory() / exercise.name / "starter.fs";
}

std::filesystem::path mistakeFile(const Exercise& exercise, const Mistake& mistake) {
    return directory() / exercise.name / (mistake.id + ".fs");
}

std::string fileText(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throwInput(file.string() + ": cannot be read");
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

} // namespace halfway::app::exercise
