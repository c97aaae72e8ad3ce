// The window's cache warmer: what either lane draws, small and on a device of its own, leaves in
// Mesa's shader cache all the code that a frame of the same settings at another size, on another
// device, needs; settings it did not draw still need new code; what the window waits for is
// drawn once; a cache that runs before filled is found, and then nothing waits. Each test opens its
// own devices, with the validation layer on, over a shader cache folder of its own.
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

#include "app/window/cache_warmer.h"
#include "render/file_shading.h"
#include "render/live_renderer.h"
#include "scene/scene.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/resources.h"
#include "vk/shader_module.h"

namespace halfway::test {
namespace {

namespace fs = std::filesystem;

vk::Context openLavapipe() {
    return vk::createContext({.deviceName = "llvmpipe", .validation = true});
}

// The cache's entries: its files but the index.
int cacheEntries(const fs::path& dir) {
    int n = 0;
    for (const auto& entry : fs::recursive_directory_iterator(dir))
        if (entry.is_regular_file() && entry.path().filename() != "index") ++n;
    return n;
}

render::LiveRenderer::Settings settingsOf(const scene::Scene& file, scene::SpecularModel model,
                                          double shininess) {
    scene::Scene s = file;
    for (scene::Quad& quad : s.objects) {
        quad.material.specular.model = model;
        quad.material.specular.shininess = shininess;
    }
    return {.scene = s,
            .live = {.extent = {1280, 720},
                     .targetFormat = ::vk::Format::eB8G8R8A8Srgb,
                     .output = scene::resolveOutput(s.output, {})}};
}

// One frame of `settings` at 320x180 on a device of its own, closed after it: a device writes
// its cache entries by the time it is destroyed.
void drawAlone(render::LiveRenderer::Settings settings, const render::ShadingChoice& shading) {
    vk::Context context = openLavapipe();
    {
        settings.live.extent = ::vk::Extent2D{320, 180};
        render::LiveRenderer renderer(context, settings.scene, shading, 1);
        renderer.configure(settings);
        const vk::Image image =
            vk::createImage(context, {.format = settings.live.targetFormat,
                                      .extent = settings.live.extent,
                                      .usage = ::vk::ImageUsageFlagBits::eColorAttachment |
                                               ::vk::ImageUsageFlagBits::eTransferSrc |
                                               ::vk::ImageUsageFlagBits::eTransferDst});
        vk::submitAndWait(context, [&](const ::vk::raii::CommandBuffer& cmd) {
            renderer.record(
                cmd, settings.scene, 0,
                {.image = *image.image, .view = *image.view, .before = vk::ImageState::Undefined},
                vk::ImageState::TransferSrc);
        });
    }
    EXPECT_EQ(context.validationMessages(), 0);
}

class CacheWarmerTest : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ =
            fs::temp_directory_path() / ("halfway-cache-warmer-test-" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        // Read when a device is opened: every device of this test uses the folder.
        ::setenv("MESA_SHADER_CACHE_DIR", dir_.c_str(), 1);
        scene_ = scene::loadScene(fs::path(HALFWAY_TEST_SOURCE_DIR) / "scenes" /
                                  "gamma_correction.json");
    }
    void TearDown() override {
        ::unsetenv("MESA_SHADER_CACHE_DIR");
        fs::remove_all(dir_);
    }
    // The pipelines `settings` draw with (on a device of their own, closed after).
    std::vector<render::PipelineKey> pipelinesOf(const render::LiveRenderer::Settings& settings,
                                                 const render::ShadingChoice& shading = {}) {
        vk::Context context = openLavapipe();
        render::LiveRenderer renderer(context, settings.scene, shading, 1);
        return renderer.pipelinesOf(settings);
    }
    // Once the warmer is idle: it drew `drawn` settings, and nothing went wrong.
    static void expectDrew(app::CacheWarmer& warmer, int drawn) {
        warmer.waitIdle();
        EXPECT_EQ(warmer.drawn(), drawn);
        EXPECT_EQ(warmer.failure(), "");
        EXPECT_EQ(warmer.validationMessages(), 0);
    }
    // A frame of `settings` at another size, on another device, adds no entry to the cache.
    void expectCached(const render::LiveRenderer::Settings& settings,
                      const render::ShadingChoice& shading = {}) {
        const int entries = cacheEntries(dir_);
        drawAlone(settings, shading);
        EXPECT_EQ(cacheEntries(dir_), entries) << "a frame of settings drawn before built new code";
    }
    fs::path dir_;
    scene::Scene scene_;
};

TEST_F(CacheWarmerTest, WhatItDrewNeedsNoNewCodeAtAnotherSize) {
    const auto phong = settingsOf(scene_, scene::SpecularModel::Phong, 16);
    const auto blinn = settingsOf(scene_, scene::SpecularModel::BlinnPhong, 64);
    {
        app::CacheWarmer warmer(openLavapipe, scene_, {}, 0, 0);
        warmer.warm({}, {phong});
        expectDrew(warmer, 1);
    }
    if (cacheEntries(dir_) == 0)
        GTEST_SKIP() << "Mesa's shader cache is off (MESA_SHADER_CACHE_DISABLE?)";
    expectCached(phong);
    const int warmed = cacheEntries(dir_);
    drawAlone(blinn, {});
    EXPECT_GT(cacheEntries(dir_), warmed) << "settings the warmer did not draw built no code";
}

// What the window waits for is drawn by the wanted lane, once: then it is said to be drawn, its
// code needs no new cache entry on another device, and the ahead lane passes it over.
TEST_F(CacheWarmerTest, WhatTheWindowWaitsForIsDrawnOnceAndLeftInTheCache) {
    const auto phong = settingsOf(scene_, scene::SpecularModel::Phong, 16);
    const std::vector<render::PipelineKey> pipelines = pipelinesOf(phong);
    ASSERT_FALSE(pipelines.empty());
    {
        app::CacheWarmer warmer(openLavapipe, scene_, {}, 0, 0);
        EXPECT_FALSE(warmer.drawnOrAsk({}, phong, pipelines));
        EXPECT_FALSE(warmer.drawnOrAsk({}, phong, pipelines)); // asked once: not queued again
        warmer.waitIdle();
        EXPECT_TRUE(warmer.drawnOrAsk({}, phong, pipelines));
        warmer.warm({}, {phong});
        expectDrew(warmer, 1);
    }
    if (cacheEntries(dir_) == 0)
        GTEST_SKIP() << "Mesa's shader cache is off (MESA_SHADER_CACHE_DISABLE?)";
    expectCached(phong);
}

// The wanted lane's first draw tells whether runs before filled the cache: over an empty
// cache folder, settings not drawn are waited for; over the folder a warmer before filled, its
// first draw finds its code there, and settings not drawn are not waited for.
TEST_F(CacheWarmerTest, AFilledCacheIsFoundByTheFirstDrawAndThenNothingWaits) {
    const auto phong = settingsOf(scene_, scene::SpecularModel::Phong, 16);
    const auto blinn = settingsOf(scene_, scene::SpecularModel::BlinnPhong, 64);
    const std::vector<render::PipelineKey> phongPipelines = pipelinesOf(phong),
                                           blinnPipelines = pipelinesOf(blinn);
    for (const bool filled : {false, true}) {
        app::CacheWarmer warmer(openLavapipe, scene_, {}, 0, 0);
        EXPECT_FALSE(warmer.drawnOrAsk({}, phong, phongPipelines)) << "filled " << filled;
        warmer.waitIdle();
        if (!filled && cacheEntries(dir_) == 0)
            GTEST_SKIP() << "Mesa's shader cache is off (MESA_SHADER_CACHE_DISABLE?)";
        EXPECT_EQ(warmer.drawnOrAsk({}, blinn, blinnPipelines), filled) << "filled " << filled;
        warmer.waitIdle();
        EXPECT_EQ(warmer.drawn(), filled ? 1 : 2);
        EXPECT_EQ(warmer.validationMessages(), 0);
    }
}

// A learner's shader saved again is new code, which no run before can have cached: over a
// cache that halfway's shaders found filled, it is still waited for, drawn once, and left in
// the cache.
TEST_F(CacheWarmerTest, ALearnersNewShaderIsWaitedForOverAFilledCache) {
    const scene::Scene lecture =
        scene::loadScene(fs::path(HALFWAY_TEST_SOURCE_DIR) / "scenes" / "advanced_lighting.json");
    auto blinn = settingsOf(lecture, scene::SpecularModel::BlinnPhong, 32);
    blinn.live.targetFormat = ::vk::Format::eB8G8R8A8Unorm; // the lecture's scene: gamma off
    const render::ShadingChoice mine(
        scene::ShaderKind::Specialized,
        render::fileShading(
            render::compileFiles({.fragment = fs::path(HALFWAY_TEST_SOURCE_DIR) / "tests" / "data" /
                                              "exercises" / "blinn-phong.fs"},
                                 {.directory = fs::path(HALFWAY_TEST_SOURCE_DIR) / "shaders",
                                  .learnerVertex = vk::loadModule("learner.vert")})));
    const std::vector<render::PipelineKey> builtIn = pipelinesOf(blinn),
                                           learners = pipelinesOf(blinn, mine);
    ASSERT_FALSE(learners.empty());
    for (const bool filled : {false, true}) {
        app::CacheWarmer warmer(openLavapipe, lecture, {}, 0, 0);
        EXPECT_FALSE(warmer.drawnOrAsk({}, blinn, builtIn)) << "filled " << filled;
        warmer.waitIdle();
        ASSERT_EQ(warmer.failure(), "");
        if (!filled && cacheEntries(dir_) == 0)
            GTEST_SKIP() << "Mesa's shader cache is off (MESA_SHADER_CACHE_DISABLE?)";
        if (!filled) continue;
        // The learner's text is new to this warmer: its first draw is what tells.
        EXPECT_FALSE(warmer.drawnOrAsk(mine, blinn, learners));
        expectDrew(warmer, 2);
        EXPECT_TRUE(warmer.drawnOrAsk(mine, blinn, learners));
    }
    expectCached(blinn, mine);
}

TEST_F(CacheWarmerTest, NewSettingsReplaceThoseNotDrawnYet) {
    app::CacheWarmer warmer(openLavapipe, scene_, {}, 0, 0);
    // Six exponents, six pipelines: the first warm() also opens the wanted lane, which draws
    // the last of them.
    std::vector<render::LiveRenderer::Settings> many;
    for (int i = 0; i < 6; ++i)
        many.push_back(settingsOf(scene_, scene::SpecularModel::Phong, 16 + i));
    warmer.warm({}, many);
    warmer.warm({}, {settingsOf(scene_, scene::SpecularModel::BlinnPhong, 64)});
    warmer.waitIdle();
    // At most the one the ahead lane had started, the wanted lane's, and the new one.
    EXPECT_GE(warmer.drawn(), 2);
    EXPECT_LE(warmer.drawn(), 3);
    EXPECT_EQ(warmer.failure(), "");
}

TEST_F(CacheWarmerTest, ADeviceThatCannotOpenIsSaidAndDrawsNothing) {
    app::CacheWarmer warmer([]() -> vk::Context { throw std::runtime_error("no such device"); },
                            scene_, {}, 0, 0);
    const auto phong = settingsOf(scene_, scene::SpecularModel::Phong, 16);
    warmer.warm({}, {phong});
    warmer.waitIdle();
    EXPECT_EQ(warmer.drawn(), 0);
    EXPECT_NE(warmer.failure().find("no such device"), std::string::npos) << warmer.failure();
    // Nothing waits for code it cannot build.
    const render::PipelineKey key{};
    EXPECT_TRUE(warmer.drawnOrAsk({}, phong, {key}));
}

} // namespace
} // namespace halfway::test
