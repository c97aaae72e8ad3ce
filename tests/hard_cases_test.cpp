// The hard cases of docs/shading.md on lavapipe against the reference: degenerate shininess, lights
// on, under and grazing the surface, L = −V, extreme intensities, far translations, extreme
// cameras, many lights and quads, and degenerate image sizes. Every case must be finite
// everywhere with the validation layer silent; all but the ones the contract only asks to be
// finite must also match the reference within the tolerances.
#include <algorithm>
#include <cmath>
#include <string>

#include "device_fixture.h"

namespace halfway::test {
namespace {

constexpr int kWidth = 160, kHeight = 90;
// Odd, so that the centre pixel's ray is exactly the view direction: the cases that put a light
// on the line of sight of one pixel aim it at the camera's target.
constexpr int kOddWidth = 63, kOddHeight = 35;

using scene::GammaMode;
using scene::SpecularModel;

class HardCaseTest : public DeviceTest {
  protected:
    static scene::Scene load(const std::string& file) {
        return scene::loadScene(sourceDir() / "scenes" / "hard" / file);
    }
    static void setSpecular(scene::Scene& s, SpecularModel model, double shininess) {
        for (auto& object : s.objects)
            object.material.specular.model = model, object.material.specular.shininess = shininess;
    }
    Comparison check(const scene::Scene& s, const std::string& name,
                     scene::OutputOptions options = {}, int width = kWidth, int height = kHeight) {
        const auto output = scene::resolveOutput(s.output, options);
        Comparison c = renderAndCompare(context(), s, output, width, height, name);
        EXPECT_EQ(c.figures.nonFinite, 0) << name;
        EXPECT_TRUE(c.figures.within({})) << name << ": " << c.figures.json();
        return c;
    }
    // Both specular models at one shininess.
    void checkBothModels(scene::Scene s, const std::string& name, double shininess,
                         int width = kWidth, int height = kHeight) {
        for (auto model : {SpecularModel::Phong, SpecularModel::BlinnPhong}) {
            setSpecular(s, model, shininess);
            check(s, name + "_" + std::string(scene::name(model)) + "_" + std::to_string(shininess),
                  {}, width, height);
        }
    }
    // Cases the contract only asks to be finite (beyond 1e5 from the origin): the device's linear
    // image alone.
    void checkFinite(const scene::Scene& s, const std::string& name) {
        render::Renderer renderer(context(), s,
                                  {.width = kWidth,
                                   .height = kHeight,
                                   .output = scene::resolveOutput(s.output, {}),
                                   .readLinear = true});
        const image::ImageF linear = renderer.render(1).linear;
        int nonFinite = 0;
        for (std::size_t p = 0; p < linear.rgba.size(); p += 4)
            for (int c = 0; c < 3; ++c)
                nonFinite += !std::isfinite(linear.rgba[p + c]);
        EXPECT_EQ(nonFinite, 0) << name;
    }
};

// The largest jump of the radiance's slope along row y within columns [x0, x1)
// (|r(x−1) − 2r(x) + r(x+1)| of the RGB sum), over triples of pixels none of which is an edge
// pixel.
double slopeJump(const Comparison& c, int y, int x0, int x1) {
    const int w = c.reference.width;
    auto radiance = [&](int x) {
        const float* p = &c.device.linear.rgba[4 * (std::size_t(y) * w + x)];
        return double(p[0]) + p[1] + p[2];
    };
    double worst = 0;
    for (int x = std::max(x0, 1); x + 1 < std::min(x1, w); ++x) {
        bool edge = false;
        for (int k = -1; k <= 1; ++k)
            edge |= c.reference.edge[std::size_t(y) * w + x + k] != 0;
        if (!edge)
            worst = std::max(worst, std::abs(radiance(x - 1) - 2 * radiance(x) + radiance(x + 1)));
    }
    return worst;
}

TEST_F(HardCaseTest, ShininessZero) {
    checkBothModels(load("floor.json"), "shininess0", 0);
}

// Phong's max(V·R, 0)^s has a kink (s = 1) or an infinite slope (s < 1) where V·R changes sign;
// Blinn-Phong's N·H stays positive there and its image is smooth. In the middle row of
// phong_cutoff.json V·R crosses 0 near x = 20 (and 138); the left quarter holds that crossing
// but not the highlight, whose curvature would dominate Blinn-Phong's figure.
TEST_F(HardCaseTest, PhongCutOffIsADiscontinuityBlinnPhongHasNone) {
    for (double shininess : {0.5, 1.0}) {
        scene::Scene s = load("phong_cutoff.json");
        setSpecular(s, SpecularModel::Phong, shininess);
        const Comparison phong = check(s, "cutoff_phong_" + std::to_string(shininess));
        setSpecular(s, SpecularModel::BlinnPhong, shininess);
        const Comparison blinn = check(s, "cutoff_blinn_phong_" + std::to_string(shininess));
        const double phongJump = slopeJump(phong, kHeight / 2, 0, kWidth / 4),
                     blinnJump = slopeJump(blinn, kHeight / 2, 0, kWidth / 4);
        EXPECT_GT(phongJump, 10 * blinnJump) << "shininess " << shininess << ": Phong " << phongJump
                                             << ", Blinn-Phong " << blinnJump;
    }
}

TEST_F(HardCaseTest, LightOppositeTheViewDirection) {
    for (double shininess : {0.0, 32.0})
        checkBothModels(load("l_equals_minus_v.json"), "l_minus_v", shininess, kOddWidth,
                        kOddHeight);
}

TEST_F(HardCaseTest, LightOnTheSurface) {
    for (auto attenuation : {scene::Attenuation::None, scene::Attenuation::InverseSquare}) {
        scene::Scene s = load("light_on_surface.json");
        s.attenuation = attenuation;
        for (double shininess : {0.0, 32.0})
            checkBothModels(s, "light_on_surface_" + std::string(scene::name(attenuation)),
                            shininess, kOddWidth, kOddHeight);
    }
}

TEST_F(HardCaseTest, LightBelowThePlane) {
    checkBothModels(load("light_just_below.json"), "light_just_below", 32);
    checkBothModels(load("light_far_below.json"), "light_far_below", 32);
}

TEST_F(HardCaseTest, GrazingLight) {
    for (double shininess : {0.5, 32.0})
        checkBothModels(load("grazing_light.json"), "grazing", shininess);
}

TEST_F(HardCaseTest, SharpHighlight) {
    for (double shininess : {1000.0, 10000.0})
        checkBothModels(load("sharp_highlight.json"), "sharp", shininess, kOddWidth, kOddHeight);
}

// A 6 mm quad lit from 1–2 mm, seen from 5 units through a 0.08° lens: camera-relative float
// positions there carry ~3e-7, which turn the light vector by ~2e-4 rad and, through Phong's
// exponent 256, put the specular 2.3e-2 off at p99.9. Light vectors relative to the quad's own
// centre (the per-object shading origin) keep it near 3e-4.
TEST_F(HardCaseTest, TinyQuadLitFromMillimetresSeenFromAfar) {
    checkBothModels(load("tiny_quad_near_light.json"), "tiny_quad", 256);
}

TEST_F(HardCaseTest, BrightAndDimLightsInEveryGammaMode) {
    const std::vector<std::pair<std::string, scene::OutputOptions>> modes = {
        {"off", {.gamma = GammaMode::Off}},
        {"srgb", {.gamma = GammaMode::Srgb}},
        {"shader", {.gamma = GammaMode::Shader}},
        {"compute_rgba16f",
         {.gamma = GammaMode::Compute, .intermediate = scene::Intermediate::Rgba16f}},
        {"compute_rgba32f",
         {.gamma = GammaMode::Compute, .intermediate = scene::Intermediate::Rgba32f}}};
    for (double intensity : {1e4, 1e6, 1e-4, 1e-8}) {
        scene::Scene s = load("floor.json");
        s.lights[0].color = glm::dvec3(1, 0.75, 0.5) * intensity;
        for (const auto& [mode, options] : modes)
            check(s, "intensity_" + std::to_string(intensity) + "_" + mode, options, 64, 36);
        // The rgba8 intermediate: reference::encodeDisplay does not quantize to 8 bits before
        // the compute encode as the device does (its comment leaves that to the caller, and
        // no caller does), so its display codes are off by up to 2 codes; until the
        // reference models it, only finiteness and the linear radiance (which never passes
        // through the intermediate) are checked here.
        const scene::OutputOptions rgba8{.gamma = GammaMode::Compute,
                                         .intermediate = scene::Intermediate::Rgba8};
        const std::string name = "intensity_" + std::to_string(intensity) + "_compute_rgba8";
        const Comparison c =
            renderAndCompare(context(), s, scene::resolveOutput(s.output, rgba8), 64, 36, name);
        EXPECT_EQ(c.figures.nonFinite, 0) << name;
        reference::Tolerances codesAside;
        codesAside.codeMax = 255;
        EXPECT_TRUE(c.figures.within(codesAside)) << name << ": " << c.figures.json();
    }
}

// Camera-relative positions: far from the origin the image is the one at the origin.
TEST_F(HardCaseTest, TranslatedSceneRendersTheSameImage) {
    const scene::Scene origin = load("floor.json");
    const Comparison atOrigin = check(origin, "translate_0");
    const auto output = scene::resolveOutput(origin.output, {});
    for (double offset : {1e4, 1e5}) {
        const std::string name = "translate_" + std::to_string(offset);
        const Comparison far =
            check(scene::translated(origin, glm::dvec3(offset, -offset, offset)), name);
        const reference::ErrorFigures againstOrigin =
            reference::compareImages(atOrigin.reference, atOrigin.referenceDisplay,
                                     far.device.linear, far.device.display, {}, &output);
        EXPECT_TRUE(againstOrigin.within({})) << name << " vs origin: " << againstOrigin.json();
    }
    // Beyond 1e5 the contract asks for a finite image only.
    checkFinite(scene::translated(origin, glm::dvec3(1e6, -1e6, 1e6)), "translate_1e6");
}

TEST_F(HardCaseTest, ExtremeCameras) {
    for (double fov : {1.0, 179.0}) {
        scene::Scene s = load("floor.json");
        s.camera.fovY = fov;
        check(s, "fov_" + std::to_string(fov));
    }
    scene::Scene depth = load("floor.json");
    depth.camera.near = 1e-4;
    depth.camera.far = 1e5;
    check(depth, "near_1e-4_far_1e5");
    check(load("camera_at_light.json"), "camera_at_light");
    // |f × up| about 1e-5: valid (the limit is 1e-6), the frame is built from a tiny cross
    // product.
    scene::Scene up = load("floor.json");
    up.camera.up = glm::normalize(up.camera.target - up.camera.position) + glm::dvec3(1e-5, 0, 0);
    check(up, "up_nearly_parallel");
}

TEST_F(HardCaseTest, ManyLightsNoLightsManyQuads) {
    check(load("many_lights.json"), "many_lights");
    // The same 64 lights grey: the grey-lights variant, whose lights past the varyings come
    // from the uniform block as one channel.
    scene::Scene grey = load("many_lights.json");
    for (scene::Light& light : grey.lights)
        light.color = glm::dvec3(light.color.g);
    check(grey, "many_grey_lights");
    check(load("no_lights.json"), "no_lights");
    check(load("many_quads.json"), "many_quads");
}

TEST_F(HardCaseTest, DegenerateImageSizes) {
    const scene::Scene s = load("floor.json");
    const Comparison single = check(s, "size_1x1", {}, 1, 1);
    EXPECT_EQ(single.figures.compared, 1);
    check(s, "size_1x4096", {}, 1, 4096);
    check(s, "size_4096x1", {}, 4096, 1);
}

} // namespace
} // namespace halfway::test
