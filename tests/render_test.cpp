// The device against the CPU reference: the seed scenes and the core cases at 320×180, within
// the contract's tolerances, with the validation layer silent.
#include <cmath>

#include "base/error.h"
#include "device_fixture.h"

namespace halfway::test {
namespace {

constexpr int kWidth = 320, kHeight = 180;

class RenderTest : public DeviceTest {
  protected:
    reference::ErrorFigures check(const scene::Scene& scene, const std::string& name,
                                  scene::OutputOptions options = {}) {
        auto output = scene::resolveOutput(scene.output, options);
        Comparison c = renderAndCompare(context(), scene, output, kWidth, kHeight, name);
        EXPECT_TRUE(c.figures.within({})) << name << ": " << c.figures.json();
        EXPECT_EQ(c.figures.nonFinite, 0);
        EXPECT_GT(c.figures.compared, kWidth * kHeight / 4) << "too few pixels compared";
        return c.figures;
    }
    scene::Scene seed(const std::string& file) {
        scene::Scene s = scene::loadScene(sourceDir() / "scenes" / file);
        for (auto& object : s.objects)
            if (object.material.texture)
                object.material.texture->mipmaps = false; // the reference filters level 0 only
        return s;
    }
};

// The uber baseline (--shader uber) shades through the same shading.h with runtime switches:
// its images equal the specialized pipelines' within one code in every mode, textures and
// mipmaps included, and it passes the reference comparison like every other mode. A scene
// without lights is among them: the uber's light loop tests its bound at the end.
TEST_F(RenderTest, UberBaselineEqualsTheSpecializedPipelines) {
    struct Case {
        const char* file;
        bool lightless;
    };
    for (const Case& k :
         {Case{"advanced_lighting.json", false}, Case{"gamma_correction.json", false},
          Case{"gamma_correction.json", true}}) {
        auto prepare = [&](scene::Scene s) {
            if (k.lightless) {
                s.lights.clear();
                s.objects[0].material.ambient = 0.5; // something to see
            }
            return s;
        };
        const char* file = k.file;
        const scene::Scene s = prepare(scene::loadScene(sourceDir() / "scenes" / file));
        for (auto gamma : {scene::GammaMode::Off, scene::GammaMode::Srgb, scene::GammaMode::Shader,
                           scene::GammaMode::Compute}) {
            const auto output = scene::resolveOutput(s.output, {.gamma = gamma});
            auto render = [&](scene::ShaderKind shader) {
                return render::Renderer(context(), s,
                                        {.width = kWidth,
                                         .height = kHeight,
                                         .output = output,
                                         .readDisplay = true,
                                         .shader = shader})
                    .render(1)
                    .display;
            };
            const image::Image8 specialized = render(scene::ShaderKind::Specialized),
                                uber = render(scene::ShaderKind::Uber);
            int worst = 0;
            for (std::size_t i = 0; i < specialized.rgba.size(); ++i)
                worst = std::max(worst, std::abs(int(specialized.rgba[i]) - int(uber.rgba[i])));
            EXPECT_LE(worst, 1) << file << (k.lightless ? " without lights" : "") << " gamma "
                                << scene::name(gamma);
            const Comparison c =
                app::compareWithReference(context(), prepare(seed(file)), output, kWidth, kHeight,
                                          {}, scene::ShaderKind::Uber);
            EXPECT_TRUE(c.figures.within({})) << file << ": " << c.figures.json();
        }
    }
}

TEST_F(RenderTest, AdvancedLightingSeedMatchesReference) {
    check(seed("advanced_lighting.json"), "advanced_lighting");
}

TEST_F(RenderTest, AdvancedLightingSeedWithPhongMatchesReference) {
    scene::Scene s = seed("advanced_lighting.json");
    s.objects[0].material.specular = {
        .model = scene::SpecularModel::Phong, .shininess = 8, .color = glm::dvec3(0.3)};
    check(s, "advanced_lighting_phong");
}

TEST_F(RenderTest, GammaCorrectionSeedMatchesReference) {
    check(seed("gamma_correction.json"), "gamma_correction");
}

// Far inside the contract's 2e-3: docs/accuracy.md gives 1.8e-6–2.1e-6 at p99.9 for the lecture
// scenes at 640×360. A regression to ~3e-4 (the floor cut into thin triangles at the view's
// sides) passed the contract's tolerance unnoticed; this bound catches it. (At 320×180 the
// far floor is minified so far that the worst 0.1% sit between very different texels.)
TEST_F(RenderTest, LectureScenesKeepTheirDocumentedPrecision) {
    for (const char* file : {"advanced_lighting.json", "gamma_correction.json"}) {
        const scene::Scene s = seed(file);
        const auto output = scene::resolveOutput(s.output, {.gamma = scene::GammaMode::Srgb});
        const Comparison c =
            renderAndCompare(context(), s, output, 640, 360, std::string("precision_") + file);
        EXPECT_TRUE(c.figures.within({})) << file << ": " << c.figures.json();
        for (int channel = 0; channel < 3; ++channel)
            EXPECT_LT(c.figures.relativeP999[channel], 2e-5) << file << " channel " << channel;
    }
}

TEST_F(RenderTest, PhongConstantAlbedo) {
    auto json = baseScene();
    json["objects"][0]["material"]["specular"]["model"] = "phong";
    json["objects"][0]["material"]["specular"]["shininess"] = 8;
    check(sceneFrom(json), "phong");
}

TEST_F(RenderTest, BlinnPhongConstantAlbedo) {
    check(sceneFrom(baseScene()), "blinn_phong");
}

TEST_F(RenderTest, EachAttenuation) {
    for (const char* attenuation : {"none", "inverse", "inverse-square"}) {
        auto json = baseScene();
        json["attenuation"] = attenuation;
        check(sceneFrom(json), std::string("attenuation_") + attenuation);
    }
}

TEST_F(RenderTest, EachGammaMode) {
    for (auto mode : {scene::GammaMode::Off, scene::GammaMode::Srgb, scene::GammaMode::Shader}) {
        check(sceneFrom(baseScene()), "gamma_" + std::string(scene::name(mode)), {.gamma = mode});
    }
    check(
        sceneFrom(baseScene()), "gamma_shader_power",
        {.gamma = scene::GammaMode::Shader, .transfer = scene::Transfer::Power, .gammaValue = 2.2});
}

TEST_F(RenderTest, TwoOverlappingObjectsUseDepth) {
    auto json = baseScene();
    json["objects"].push_back(
        {{"type", "quad"},
         {"center", {0.3, 0.2, -0.5}},
         {"normal", {0, 0.3, 1}},
         {"tangent", {1, 0, 0}},
         {"size", {1.5, 1.5}},
         {"material",
          {{"albedo", {0.2, 0.5, 0.9}}, {"specular", {{"model", "phong"}, {"shininess", 16}}}}}});
    scene::Scene s = sceneFrom(json);
    auto figures = check(s, "two_objects");
    EXPECT_GT(figures.excluded, 0) << "the second quad's outline should be excluded as edge";
}

TEST_F(RenderTest, BackFaceIsCulled) {
    auto json = baseScene();
    json["objects"][0]["normal"] = {0, -1, 0}; // facing away from the camera above it
    scene::Scene s = sceneFrom(json);
    auto output = scene::resolveOutput(s.output, {});
    Comparison c = renderAndCompare(context(), s, output, kWidth, kHeight, "back_face");
    EXPECT_TRUE(c.figures.within({})) << c.figures.json();
    for (std::size_t p = 0; p < std::size_t(kWidth) * kHeight; ++p)
        ASSERT_FLOAT_EQ(c.device.linear.rgba[p * 4], float(s.background.r)) << "pixel " << p;
}

TEST_F(RenderTest, LightBelowTheFloorLightsNothing) {
    auto json = baseScene();
    json["lights"][0]["position"] = {0.5, -0.6, 0.5};
    scene::Scene s = sceneFrom(json);
    auto c = renderAndCompare(context(), s, scene::resolveOutput(s.output, {}), kWidth, kHeight,
                              "light_below");
    EXPECT_TRUE(c.figures.within({})) << c.figures.json();
    // Ambient only: 0.05 · albedo on the floor.
    std::size_t centre = (std::size_t(kHeight) * 3 / 4 * kWidth + kWidth / 2) * 4;
    EXPECT_NEAR(c.device.linear.rgba[centre], 0.05 * 0.8, 1e-6);
}

TEST_F(RenderTest, ShininessZeroBothModels) {
    for (const char* model : {"phong", "blinn-phong"}) {
        auto json = baseScene();
        json["objects"][0]["material"]["specular"] = {{"model", model}, {"shininess", 0}};
        check(sceneFrom(json), std::string("shininess0_") + model);
    }
}

TEST_F(RenderTest, SpecularTintedByAlbedo) {
    auto json = baseScene();
    json["objects"][0]["material"]["specular"]["color"] = "albedo";
    check(sceneFrom(json), "specular_albedo");
}

TEST_F(RenderTest, TranslatedFarFromTheOriginRendersTheSameImage) {
    auto json = baseScene();
    check(scene::translated(sceneFrom(json), glm::dvec3(1e5, -1e5, 1e5)), "translated_1e5");
}

// The scene resources compile a variant at its first use only: passes built for settings seen
// before (the specular model switched back, an untextured object under another decode) reuse
// the cached pipeline, and a second set of frame inputs draws with it.
TEST_F(RenderTest, SceneResourcesCompileEachVariantOnce) {
    scene::Scene s = sceneFrom(baseScene());
    render::SceneResources resources(context(), s, {0});
    const render::ForwardTargets targets{.display = ::vk::Format::eR8G8B8A8Unorm};
    auto pass = [&](const scene::Scene& settings, scene::TextureDecode decode) {
        return render::ForwardPass(resources, settings, targets, {}, decode);
    };
    pass(s, scene::TextureDecode::Hardware);
    EXPECT_EQ(resources.pipelinesCompiled(), 1);
    pass(s, scene::TextureDecode::None); // no texture: the same variant
    EXPECT_EQ(resources.pipelinesCompiled(), 1);
    scene::Scene phong = s;
    phong.objects[0].material.specular.model = scene::SpecularModel::Phong;
    pass(phong, scene::TextureDecode::Hardware);
    EXPECT_EQ(resources.pipelinesCompiled(), 2);
    const render::ForwardPass back = pass(s, scene::TextureDecode::Hardware);
    EXPECT_EQ(resources.pipelinesCompiled(), 2);
    EXPECT_EQ(resources.texturesUploaded(), 0);

    const render::ForwardShading& shading = render::forwardShading(scene::ShaderKind::Specialized);
    render::FrameInputs inputs(context(), resources.layouts(shading), s.objects.size(), shading, 2);
    back.update(inputs, 1, s, render::buildGpuScene(s, 64, 36));
    ASSERT_EQ(inputs.slot(1).draws.size(), 1u);
    EXPECT_TRUE(inputs.slot(0).draws.empty());
    EXPECT_EQ(resources.pipelinesCompiled(), 2);
}

// Renderers over a SceneResourcesCache (gallery, bench) share their scene's resources: scenes
// whose objects have the same textures get one SceneResources, its texture is uploaded once per
// decode, each variant compiles once however many renderers use it, and the images equal those
// of a renderer with resources of its own.
TEST_F(RenderTest, CachedSceneResourcesAreBuiltOncePerScene) {
    const scene::Scene s = scene::loadScene(sourceDir() / "scenes" / "advanced_lighting.json");
    scene::Scene phong = s;
    phong.objects[0].material.specular.model = scene::SpecularModel::Phong;
    phong.camera.position += glm::dvec3(0.2, 0.1, 0); // per-frame data: the same resources
    scene::Scene untextured = s;
    untextured.objects[0].material.texture.reset();

    render::SceneResourcesCache cache(context());
    const std::shared_ptr<render::SceneResources> resources = cache.resources(s);
    EXPECT_EQ(cache.resources(phong), resources);
    EXPECT_NE(cache.resources(untextured), resources);
    EXPECT_EQ(cache.size(), 2u);

    auto settings = [&](scene::TextureDecode decode) {
        return render::RenderSettings{
            .width = 64,
            .height = 36,
            .output = scene::resolveOutput(
                s.output, {.gamma = scene::GammaMode::Shader, .textureDecode = decode}),
            .readDisplay = true};
    };
    const auto hardware = settings(scene::TextureDecode::Hardware);
    const image::Image8 own = render::Renderer(context(), s, hardware).render(0).display;
    const image::Image8 shared =
        render::Renderer(context(), cache.resources(s), s, hardware).render(0).display;
    EXPECT_EQ(shared.rgba, own.rgba);
    EXPECT_EQ(resources->texturesUploaded(), 1);
    EXPECT_EQ(resources->pipelinesCompiled(), 1);
    for (int i = 0; i < 2; ++i) {
        for (const scene::Scene* scene : std::initializer_list<const scene::Scene*>{&s, &phong})
            render::Renderer(context(), cache.resources(*scene), *scene, hardware).render(0);
        render::Renderer(context(), cache.resources(s), s, settings(scene::TextureDecode::Shader))
            .render(0);
    }
    EXPECT_EQ(resources->texturesUploaded(), 2); // as sRGB, and as UNORM for the shader's decode
    EXPECT_EQ(resources->pipelinesCompiled(), 3);
    // Resources of another scene's textures cannot draw it: a programmer error.
    EXPECT_THROW(render::Renderer(context(), resources, untextured, hardware), std::logic_error);
}

TEST_F(RenderTest, VerboseDescribesOnlyWhatTheSceneNeeds) {
    scene::Scene s = sceneFrom(baseScene());
    render::Renderer renderer(context(), s,
                              {.width = 64,
                               .height = 36,
                               .output = scene::resolveOutput(s.output, {}),
                               .readDisplay = true});
    auto lines = renderer.describe();
    std::string all;
    for (const auto& line : lines)
        all += line + "\n";
    EXPECT_NE(all.find("lights=1"), std::string::npos) << all;
    EXPECT_NE(all.find("albedo=constant"), std::string::npos) << all;
    EXPECT_NE(all.find("depth: none"), std::string::npos) << all;
    EXPECT_NE(all.find("samplers: 0"), std::string::npos) << all;
    EXPECT_EQ(all.find("linear radiance"), std::string::npos) << "no float target without --exr\n"
                                                              << all;
}

// Every format feature an image or texture uses is checked before use, with a message naming
// the device, the format, the use and the missing feature. lavapipe has them all, so the check
// is fed a device without linear filtering or blits for RGBA32F (as many mobile GPUs are).
TEST_F(RenderTest, MissingFormatFeatureIsNamed) {
    using Feature = ::vk::FormatFeatureFlagBits;
    const ::vk::FormatFeatureFlags sampledOnly = Feature::eSampledImage | Feature::eTransferDst;
    try {
        vk::requireFormatFeatures("Some GPU", ::vk::Format::eR32G32B32A32Sfloat, sampledOnly,
                                  Feature::eSampledImage | Feature::eSampledImageFilterLinear |
                                      Feature::eBlitSrc,
                                  "texture sky.exr (filter linear, mipmaps)");
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ExitCode::NoDevice);
        const std::string message = e.what();
        for (const char* word :
             {"Some GPU", "R32G32B32A32Sfloat", "sky.exr", "SampledImageFilterLinear", "BlitSrc"})
            EXPECT_NE(message.find(word), std::string::npos) << word << ": " << message;
        EXPECT_EQ(message.find("| SampledImage |"), std::string::npos) << message;
    }
    EXPECT_NO_THROW(vk::requireFormatFeatures("Some GPU", ::vk::Format::eR32G32B32A32Sfloat,
                                              sampledOnly, Feature::eSampledImage, "an image"));
    // The device's own features: what halfway's RGBA32F textures use is there on lavapipe.
    EXPECT_NO_THROW(vk::requireFormatFeatures(context(), ::vk::Format::eR32G32B32A32Sfloat,
                                              Feature::eSampledImage |
                                                  Feature::eSampledImageFilterLinear |
                                                  Feature::eBlitSrc | Feature::eBlitDst,
                                              "texture"));
}

} // namespace
} // namespace halfway::test
