// Specular and normal maps (docs/shading.md, "Specular and normal maps"): the built-in wood maps,
// the reference's reading of them, and the device against the reference with the maps read as
// stored and decoded as sRGB (the mistake, rendered exactly).
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "device_fixture.h"
#include "image/image.h"
#include "reference/probe.h"
#include "render/renderer.h"
#include "shading.h"

namespace halfway::test {
namespace {

constexpr int kWidth = 320, kHeight = 180;

// The floor of baseScene in wood with both maps, seen low enough for the highlight to cross it.
nlohmann::json woodScene() {
    nlohmann::json json = baseScene();
    json["lights"] = {{{"position", {0.4, 0.2, -0.4}}, {"color", {1.5, 1.5, 1.5}}},
                      {{"position", {-1.2, 0.6, 0.3}}, {"color", {0.8, 0.8, 1.0}}}};
    json["objects"][0]["uv_repeat"] = {3, 3};
    json["objects"][0]["material"] = {
        {"albedo", {1, 1, 1}},
        {"ambient", 0.05},
        {"texture", {{"builtin", "wood"}}},
        {"specular_map", {{"builtin", "wood-specular"}}},
        {"normal_map", {{"builtin", "wood-normal"}}},
        {"specular", {{"model", "blinn-phong"}, {"shininess", 32}, {"color", {1, 1, 1}}}}};
    return json;
}

TEST(MapsTest, WoodMapsMatchTheWoodAndStoreUnitNormals) {
    const image::TextureData wood = image::builtinTexture("wood");
    const image::TextureData normal = image::builtinTexture("wood-normal");
    const image::TextureData specular = image::builtinTexture("wood-specular");
    ASSERT_EQ(normal.width, wood.width);
    ASSERT_EQ(specular.height, wood.height);
    double worst = 0, steepest = 1;
    for (std::size_t i = 0; i < normal.rgba8.size(); i += 4) {
        glm::dvec3 n;
        for (int c = 0; c < 3; ++c)
            n[c] = 2.0 * normal.rgba8[i + c] / 255.0 - 1.0;
        worst = std::max(worst, std::abs(glm::length(n) - 1.0));
        steepest = std::min(steepest, n.z);
    }
    EXPECT_LT(worst, 2.0 / 255); // one code of rounding per channel
    // The grooves' walls lean by up to about 60°; nothing faces into the board.
    EXPECT_GT(steepest, 0.4);
    EXPECT_LT(steepest, 0.6);
    // Row 0 lies in a gap between planks: rough, the board beside it glossy.
    const auto at = [](const image::TextureData& t, int x, int y, int c) {
        return int(t.rgba8[(std::size_t(y) * t.width + x) * 4 + c]);
    };
    EXPECT_LT(at(specular, 300, 0, 0), 16);
    EXPECT_GT(at(specular, 300, 64, 0), 100);
    // The groove's walls face into it: the row below the gap towards −y, the row above the next
    // gap towards +y.
    EXPECT_LT(at(normal, 300, 1, 1), 115);
    EXPECT_GT(at(normal, 300, 127, 1), 140);
}

// normal_strength 0 leaves N = (0, 0, 1) for every texel: the image of the quad without a normal
// map. A texel that decodes to a zero vector (a float map's 0) gives the surface normal too.
TEST(MapsTest, ReferenceFlatNormalsGiveTheUnmappedImage) {
    nlohmann::json mapped = woodScene();
    mapped["objects"][0]["material"].erase("specular_map");
    mapped["objects"][0]["material"]["normal_strength"] = 0;
    nlohmann::json flat = mapped;
    flat["objects"][0]["material"].erase("normal_map");
    const reference::Options options{.width = 64, .height = 36};
    const reference::Result a = reference::render(sceneFrom(mapped), options);
    const reference::Result b = reference::render(sceneFrom(flat), options);
    for (std::size_t i = 0; i < a.radiance.size(); ++i)
        ASSERT_NEAR(a.radiance[i], b.radiance[i], 1e-12 * std::max(1.0, b.radiance[i])) << i;

    EXPECT_EQ(shading::mappedNormal(glm::dvec3(0.5), 1.0), glm::dvec3(0, 0, 1));
    EXPECT_EQ(shading::mappedNormal(glm::dvec3(0.5, 0.5, 0.9), 0.0), glm::dvec3(0, 0, 1));
    EXPECT_EQ(shading::mappedNormal(glm::dvec3(0.2, 0.7, 0.5), 0.0), glm::dvec3(0, 0, 1));
}

// Decoding the specular map as sRGB scales each pixel's specular term by srgb⁻¹ of the map where
// it read the map as stored: ambient 0, no albedo texture, a nearest-filtered specular map.
TEST(MapsTest, ReferenceSrgbDecodedSpecularMapDimsTheHighlight) {
    nlohmann::json json = woodScene();
    auto& material = json["objects"][0]["material"];
    material.erase("texture");
    material.erase("normal_map");
    material["albedo"] = {0, 0, 0};
    material["ambient"] = 0;
    material["specular_map"]["filter"] = "nearest";
    const scene::Scene s = sceneFrom(json);
    const reference::Options linear{.width = 64, .height = 36};
    reference::Options srgb = linear;
    srgb.output.mapDecode = scene::MapDecode::Srgb;
    const reference::PixelTracer a(s, linear), b(s, srgb);
    int lit = 0;
    for (int y = 18; y < 36; y += 3) {
        for (int x = 0; x < 64; x += 5) {
            const reference::SurfaceHit hit = a.trace(x, y);
            if (hit.object < 0) continue;
            const glm::dvec3 map = *a.maps(hit).specularFactor;
            const glm::dvec3 decoded = *b.maps(hit).specularFactor;
            const double expected = shading::srgbDecode(map.x);
            EXPECT_NEAR(decoded.x, expected, 1e-12);
            if (map.x <= 0 || a.radiance(hit).x < 1e-6) continue;
            EXPECT_NEAR(b.radiance(hit).x / a.radiance(hit).x, expected / map.x, 1e-9);
            ++lit;
        }
    }
    EXPECT_GT(lit, 20);
}

// The probe's normal is the mapped one, its cosines are taken with it, and it reports the
// quad's own normal, the normal map's texel and the specular map's factor beside.
TEST(MapsTest, ProbeReportsTheNormalBeforeAndAfterTheMap) {
    const scene::Scene s = sceneFrom(woodScene());
    const reference::Options options{.width = 64, .height = 36};
    const reference::PixelProbe p = reference::probePixel(s, options, 32, 30);
    ASSERT_TRUE(p.object && p.normalMapTexel && p.specularMap);
    EXPECT_EQ(*p.surfaceNormal, glm::dvec3(0, 1, 0));
    const glm::dvec3 m = shading::mappedNormal(*p.normalMapTexel, 1.0);
    // The quad's frame: x along its tangent (1, 0, 0), y along normal × tangent (0, 0, −1).
    const glm::dvec3 expected(m.x, m.z, -m.y);
    EXPECT_NEAR(glm::length(*p.normal - expected), 0, 1e-12);
    EXPECT_GT(glm::length(*p.normal - *p.surfaceNormal), 1e-4);
    for (const reference::LightProbe& l : p.lights) {
        if (glm::dot(*p.surfaceNormal, l.toLight) > 0) {
            EXPECT_NEAR(l.nDotL, glm::dot(*p.normal, l.toLight), 1e-12);
        }
    }
    const reference::PixelTracer tracer(s, options);
    EXPECT_EQ(*tracer.maps(tracer.trace(32, 30)).specularFactor, *p.specularMap);
}

class MapsDeviceTest : public DeviceTest {
  protected:
    reference::ErrorFigures check(const scene::Scene& s, const scene::ResolvedOutput& output,
                                  const std::string& name) {
        const Comparison c = renderAndCompare(context(), s, output, kWidth, kHeight, name);
        const reference::ErrorFigures& f = c.figures;
        EXPECT_TRUE(f.within({})) << name << ": " << f.json();
        EXPECT_EQ(f.nonFinite, 0) << name;
        EXPECT_GT(f.compared, kWidth * kHeight / 3) << name;
        std::printf("[ figures  ] %s %s\n", name.c_str(), f.json().c_str());
        return f;
    }
};

// Both maps as stored and both decoded as sRGB, each model: within docs/accuracy.md's tolerances
// of the reference, which reads the decoded maps through the device's own sRGB table.
TEST_F(MapsDeviceTest, WoodWithBothMapsMatchesTheReference) {
    for (const char* model : {"blinn-phong", "phong"}) {
        nlohmann::json json = woodScene();
        json["objects"][0]["material"]["specular"]["model"] = model;
        const scene::Scene s = sceneFrom(json);
        check(s, {}, std::string("maps_linear_") + model);
        check(s, {.mapDecode = scene::MapDecode::Srgb}, std::string("maps_srgb_") + model);
    }
    // Nearest maps as stored: each sample is a texel as stored, so the bracket is only the
    // sample position's and the linear decode is checked as tightly as the sRGB one.
    nlohmann::json json = woodScene();
    json["objects"][0]["material"]["normal_map"]["filter"] = "nearest";
    json["objects"][0]["material"]["specular_map"]["filter"] = "nearest";
    check(sceneFrom(json), {}, "maps_linear_nearest");
}

// The maps change the image (the test above would pass with maps ignored on both sides
// otherwise), --maps off draws the image without them, and the decoded maps dim it.
TEST_F(MapsDeviceTest, MapsOffDrawsTheVariantWithoutThem) {
    const scene::Scene mapped = sceneFrom(woodScene());
    nlohmann::json json = woodScene();
    json["objects"][0]["material"].erase("normal_map");
    json["objects"][0]["material"].erase("specular_map");
    const scene::Scene plain = sceneFrom(json);
    auto render = [&](const scene::Scene& s, const scene::ResolvedOutput& output,
                      std::vector<std::string>* lines = nullptr) {
        render::Renderer renderer(
            context(), s,
            {.width = kWidth, .height = kHeight, .output = output, .readDisplay = true});
        if (lines) *lines = renderer.describe();
        return renderer.render(1).display.rgba;
    };
    std::vector<std::string> on, off;
    const auto withMaps = render(mapped, {}, &on);
    EXPECT_EQ(render(mapped, {.maps = scene::Maps::Off}, &off), render(plain, {}));
    EXPECT_NE(withMaps, render(plain, {}));
    EXPECT_NE(on.front().find("+normal-map +specular-map"), std::string::npos) << on.front();
    EXPECT_EQ(off.front().find("map"), std::string::npos) << off.front();
    const auto decoded = render(mapped, {.mapDecode = scene::MapDecode::Srgb});
    long sumLinear = 0, sumDecoded = 0;
    for (std::size_t i = 0; i < decoded.size(); ++i) {
        sumLinear += withMaps[i];
        sumDecoded += decoded[i];
    }
    EXPECT_LT(sumDecoded, sumLinear);
}

// A float normal map whose texels decode to a zero vector: the surface normal, no NaN, the image
// of the quad without the map (within the one code of float rounding the two formulas may differ
// by), and the reference's.
TEST_F(MapsDeviceTest, ZeroNormalsFallBackToTheSurfaceNormal) {
    const auto file = testOutputDir() / "zero_normals.exr";
    image::writeExr(file, {.width = 4, .height = 4, .rgba = std::vector<float>(64, 0.0f)});
    nlohmann::json json = woodScene();
    json["objects"][0]["material"].erase("specular_map");
    json["objects"][0]["material"]["normal_map"] = {{"file", file.string()}};
    const scene::Scene zero = sceneFrom(json);
    const reference::ErrorFigures f = check(zero, {}, "maps_zero_normals");
    EXPECT_EQ(f.nonFinitePixels, 0);
    json["objects"][0]["material"].erase("normal_map");
    auto display = [&](const scene::Scene& s) {
        return render::Renderer(context(), s,
                                {.width = kWidth, .height = kHeight, .readDisplay = true})
            .render(1)
            .display.rgba;
    };
    const auto a = display(zero), b = display(sceneFrom(json));
    ASSERT_EQ(a.size(), b.size());
    int worst = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        worst = std::max(worst, std::abs(int(a[i]) - int(b[i])));
    EXPECT_LE(worst, 1);
}

} // namespace
} // namespace halfway::test
