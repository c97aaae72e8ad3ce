// The settings' tables (scene/settings.h) and the values that prove them: the lecture's two
// mistakes (gamma twice, texture decode twice) and the views, on the reference and on the device.
#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "device_fixture.h"
#include "scene/settings.h"
#include "shading.h"

namespace halfway::test {
namespace {

template <typename E> void expectTableIsConsistent() {
    const auto setting = scene::setting<E>();
    SCOPED_TRACE(std::string(setting.name));
    std::set<std::string_view> names, labels;
    for (const auto& row : setting.choices) {
        EXPECT_EQ(scene::parse<E>(row.name), row.value) << row.name;
        EXPECT_TRUE(names.insert(row.name).second) << "name twice: " << row.name;
        EXPECT_TRUE(labels.insert(row.label).second) << "label twice: " << row.label;
        EXPECT_FALSE(row.help.empty()) << row.name;
        if (row.approximates) {
            EXPECT_FALSE(scene::choice(*row.approximates).approximates);
        }
    }
    EXPECT_FALSE(scene::parse<E>("no-such-value"));
    // The window's keys reach every exact value and come back to the first.
    std::set<E> reached;
    E value = setting.choices.front().value;
    for (std::size_t i = 0; i < setting.choices.size(); ++i) {
        EXPECT_FALSE(scene::choice(value).approximates);
        reached.insert(value);
        value = scene::next(value);
    }
    for (const auto& row : setting.choices)
        EXPECT_EQ(reached.count(row.value), row.approximates ? 0u : 1u) << row.name;
}

TEST(SettingsTest, EveryTableParsesItsNamesAndCyclesItsExactValues) {
    expectTableIsConsistent<scene::SpecularModel>();
    expectTableIsConsistent<scene::Attenuation>();
    expectTableIsConsistent<scene::GammaMode>();
    expectTableIsConsistent<scene::Transfer>();
    expectTableIsConsistent<scene::TextureDecode>();
    expectTableIsConsistent<scene::Intermediate>();
    expectTableIsConsistent<scene::View>();
    expectTableIsConsistent<scene::ShaderKind>();
    expectTableIsConsistent<scene::MapDecode>();
    expectTableIsConsistent<scene::Maps>();
}

// A value the table has no row for (one past the last, or below the first) is refused, not read
// past the table.
template <typename E> void expectValuesPastTheTableAreRefused() {
    const auto setting = scene::setting<E>();
    SCOPED_TRACE(std::string(setting.name));
    EXPECT_THROW(scene::name(static_cast<E>(setting.choices.size())), std::out_of_range);
    EXPECT_THROW(scene::name(static_cast<E>(-1)), std::out_of_range);
    EXPECT_THROW(scene::label(static_cast<E>(setting.choices.size())), std::out_of_range);
    EXPECT_EQ(scene::name(setting.choices.back().value), setting.choices.back().name);
}

TEST(SettingsTest, NameOfAValuePastTheTableThrows) {
    expectValuesPastTheTableAreRefused<scene::SpecularModel>();
    expectValuesPastTheTableAreRefused<scene::Attenuation>();
    expectValuesPastTheTableAreRefused<scene::GammaMode>();
    expectValuesPastTheTableAreRefused<scene::Transfer>();
    expectValuesPastTheTableAreRefused<scene::TextureDecode>();
    expectValuesPastTheTableAreRefused<scene::Intermediate>();
    expectValuesPastTheTableAreRefused<scene::View>();
    expectValuesPastTheTableAreRefused<scene::ShaderKind>();
    expectValuesPastTheTableAreRefused<scene::MapDecode>();
    expectValuesPastTheTableAreRefused<scene::Maps>();
}

TEST(SettingsTest, TheSceneFileAndTheResolvedOutputTakeTheNewValues) {
    nlohmann::json json = baseScene();
    json["output"] = {{"gamma", "twice"}, {"texture_decode", "twice"}, {"view", "cutoff"}};
    const scene::Scene s = sceneFrom(json);
    const scene::ResolvedOutput out = scene::resolveOutput(s.output, {});
    EXPECT_EQ(out.gamma, scene::GammaMode::Twice);
    EXPECT_EQ(out.textureDecode, scene::TextureDecode::Twice);
    EXPECT_EQ(out.view, scene::View::Cutoff);
    EXPECT_EQ(scene::resolveOutput(s.output, {.view = scene::View::VDotR}).view,
              scene::View::VDotR);
}

// A map's own encoding holds unless the scene's or the command line's map_decode says otherwise
// (the command line first); maps are on unless one says off.
TEST(SettingsTest, MapDecodeOverridesEachMapsEncoding) {
    nlohmann::json json = baseScene();
    json["objects"][0]["material"]["normal_map"] = {{"builtin", "wood-normal"}};
    json["objects"][0]["material"]["specular_map"] = {{"builtin", "wood-specular"},
                                                      {"encoding", "srgb"}};
    scene::Scene s = sceneFrom(json);
    const auto& m = s.objects[0].material;
    EXPECT_EQ(m.normalMap->encoding, scene::TextureEncoding::Linear);
    scene::ResolvedOutput out = scene::resolveOutput(s.output, {});
    EXPECT_EQ(out.maps, scene::Maps::On);
    EXPECT_FALSE(scene::decodesAsSrgb(*m.normalMap, out));
    EXPECT_TRUE(scene::decodesAsSrgb(*m.specularMap, out));
    json["output"] = {{"map_decode", "srgb"}, {"maps", "off"}};
    s = sceneFrom(json);
    out = scene::resolveOutput(s.output, {});
    EXPECT_EQ(out.maps, scene::Maps::Off);
    EXPECT_TRUE(scene::decodesAsSrgb(*s.objects[0].material.normalMap, out));
    out = scene::resolveOutput(s.output, {.mapDecode = scene::MapDecode::Linear});
    EXPECT_FALSE(scene::decodesAsSrgb(*s.objects[0].material.specularMap, out));
}

// Encoded twice: the shader's curve, then the sRGB attachment's, so every code is brighter than
// once (the lecture's washed-out image) and equals srgb(T(x)).
TEST(SettingsTest, GammaTwiceIsTheSrgbCurveOfTheTransfer) {
    for (auto transfer : {scene::Transfer::Srgb, scene::Transfer::Power}) {
        const scene::ResolvedOutput twice{.gamma = scene::GammaMode::Twice, .transfer = transfer};
        const scene::ResolvedOutput once{.gamma = scene::GammaMode::Shader, .transfer = transfer};
        for (double x : {0.001, 0.02, 0.1, 0.2, 0.5, 0.9}) {
            const double t = shading::encodeTransfer(scene::constant(transfer), x, 2.2);
            EXPECT_EQ(reference::encodeCode(x, twice), std::lround(255 * shading::srgbEncode(t)))
                << x;
            EXPECT_GT(reference::encodeCode(x, twice), reference::encodeCode(x, once)) << x;
        }
        EXPECT_EQ(reference::encodeCode(0, twice), 0);
        EXPECT_EQ(reference::encodeCode(1, twice), 255);
    }
}

// An unlit textured quad with ambient 1 seen head-on: every pixel's radiance is its texel's
// decoded value, so decode twice must be decode once raised to 2.2.
TEST(SettingsTest, TextureDecodeTwiceIsTheHardwareDecodeRaisedAgain) {
    nlohmann::json json = baseScene();
    json["lights"] = nlohmann::json::array();
    json["camera"] = {{"position", {0, 2, 0}}, {"target", {0, -0.5, 0}}, {"up", {0, 0, -1}}};
    json["objects"][0]["material"] = {
        {"ambient", 1},
        {"texture", {{"builtin", "checker"}, {"filter", "nearest"}, {"mipmaps", false}}}};
    const scene::Scene s = sceneFrom(json);
    auto render = [&](scene::TextureDecode decode) {
        return reference::render(s,
                                 {.width = 64, .height = 36, .output = {.textureDecode = decode}});
    };
    const reference::Result once = render(scene::TextureDecode::Hardware);
    const reference::Result twice = render(scene::TextureDecode::Twice);
    int textured = 0;
    for (std::size_t i = 0; i < once.radiance.size(); ++i) {
        if (once.hit[i / 3] < 0) continue;
        ++textured;
        EXPECT_NEAR(twice.radiance[i], std::pow(once.radiance[i], 2.2), 1e-12) << i;
    }
    EXPECT_GT(textured, 64 * 36 / 2);
}

class SettingsDeviceTest : public DeviceTest {};

// The two mistakes on the device, against the reference, with the contract's tolerances.
TEST_F(SettingsDeviceTest, TheLecturesTwoMistakesMatchTheReference) {
    const scene::Scene s = scene::loadScene(sourceDir() / "scenes" / "gamma_correction.json");
    for (auto [name, options] :
         {std::pair{"gamma_twice", scene::OutputOptions{.gamma = scene::GammaMode::Twice}},
          {"gamma_twice_power", scene::OutputOptions{.gamma = scene::GammaMode::Twice,
                                .transfer = scene::Transfer::Power}},
          {"decode_twice", scene::OutputOptions{.textureDecode = scene::TextureDecode::Twice}}}) {
        SCOPED_TRACE(name);
        const scene::ResolvedOutput output = scene::resolveOutput(s.output, options);
        const Comparison c = renderAndCompare(context(), s, output, 160, 90, name);
        EXPECT_TRUE(c.figures.within(reference::Tolerances{})) << c.figures.json();
    }
}

// Decoded twice is darker than once, encoded twice brighter: what the lecture shows.
TEST_F(SettingsDeviceTest, DecodedTwiceIsDarkerAndEncodedTwiceBrighter) {
    const scene::Scene s = scene::loadScene(sourceDir() / "scenes" / "gamma_correction.json");
    auto mean = [&](scene::OutputOptions options) {
        render::Renderer r(context(), s,
                           {.width = 160,
                            .height = 90,
                            .output = scene::resolveOutput(s.output, options),
                            .readDisplay = true});
        const image::Image8 out = r.render(1).display;
        double sum = 0;
        for (std::size_t i = 0; i < out.rgba.size(); ++i)
            if (i % 4 != 3) sum += out.rgba[i];
        return sum / (out.rgba.size() * 3 / 4);
    };
    const double once = mean({});
    EXPECT_LT(mean({.textureDecode = scene::TextureDecode::Twice}), once - 5);
    EXPECT_GT(mean({.gamma = scene::GammaMode::Twice}), once + 20);
}

// Phong at exponent 1 on the lecture's floor: the cut-off view marks where V·R ≤ 0 while N·H
// > 0, in exactly (255, 0, 255), where the reference marks it; the other views match too.
TEST_F(SettingsDeviceTest, ViewsMatchTheReference) {
    scene::Scene s = scene::loadScene(sourceDir() / "scenes" / "advanced_lighting.json");
    for (auto& object : s.objects) {
        object.material.specular.model = scene::SpecularModel::Phong;
        object.material.specular.shininess = 1;
    }
    for (auto view : {scene::View::Cutoff, scene::View::NDotH, scene::View::VDotR}) {
        SCOPED_TRACE(std::string(scene::name(view)));
        const scene::ResolvedOutput output = scene::resolveOutput(s.output, {.view = view});
        const Comparison c = renderAndCompare(context(), s, output, 160, 90,
                                              "view_" + std::string(scene::name(view)));
        EXPECT_TRUE(c.figures.within(reference::Tolerances{})) << c.figures.json();
        if (view != scene::View::Cutoff) continue;
        int masked = 0, agree = 0;
        const auto& device = c.device.display.rgba;
        for (std::size_t p = 0; p < c.reference.hit.size(); ++p) {
            const bool magenta =
                device[4 * p] == 255 && device[4 * p + 1] == 0 && device[4 * p + 2] == 255;
            const bool referenceMagenta = c.referenceDisplay.rgba[4 * p] == 255 &&
                                          c.referenceDisplay.rgba[4 * p + 1] == 0 &&
                                          c.referenceDisplay.rgba[4 * p + 2] == 255;
            masked += magenta;
            if (!c.reference.edge[p]) {
                EXPECT_EQ(magenta, referenceMagenta) << "pixel " << p;
                agree += magenta == referenceMagenta;
            }
        }
        // The cut-off region of the lecture's Phong 1 is a large part of the far floor.
        EXPECT_GT(masked, 160 * 90 / 20);
        EXPECT_GT(agree, 160 * 90 / 2);
    }
}

} // namespace
} // namespace halfway::test
