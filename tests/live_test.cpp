// The live renderer's background preparation: new settings whose pipelines are not compiled yet
// leave the frames drawing the previous settings until the worker is done, then exactly the new
// ones; a shininess that moves is drawn with the runtime exponent, within a code of the variant
// with the exponent baked in; a switch forgets the compiles queued for the settings before;
// compiled settings wait for their code where a callback builds it (the window's cache warmer),
// and not past the wait, and so does a new shading, which takes the targets before; a compile that
// fails is kept as failed; prepared compute targets and a screenshot's; the pass times of a slot's
// last frame, across a wrap of the queue's timestamp counter too.
#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <thread>

#include "base/error.h"
#include "device_fixture.h"
#include "render/file_shading.h"
#include "render/live_renderer.h"
#include "vk/commands.h"
#include "vk/resources.h"
#include "vk/shader_module.h"

namespace halfway::test {
namespace {

constexpr int kWidth = 160, kHeight = 90;
constexpr ::vk::Format kTargetFormat = ::vk::Format::eR8G8B8A8Srgb;

// Holds the worker inside its compile while closed: a pipeline queued then is not ready until
// the test opens it, whatever the machine's speed.
struct Gate {
    std::mutex mutex;
    std::condition_variable opened;
    bool closed = false;
    void set(bool close) {
        {
            std::lock_guard lock(mutex);
            closed = close;
        }
        opened.notify_all();
    }
};

// halfway's modules, each handed out once `gate` is open.
render::ModuleSource gatedModules(std::shared_ptr<Gate> gate) {
    return [gate](const std::string& name) {
        std::unique_lock lock(gate->mutex);
        gate->opened.wait(lock, [&] { return !gate->closed; });
        return vk::loadModule(name);
    };
}

class LiveTest : public DeviceTest {
  protected:
    void SetUp() override {
        DeviceTest::SetUp();
        scene_ = scene::loadScene(sourceDir() / "scenes" / "gamma_correction.json");
        target_ = vk::createImage(context(), {.format = kTargetFormat,
                                              .extent = {kWidth, kHeight},
                                              .usage = ::vk::ImageUsageFlagBits::eColorAttachment |
                                                       ::vk::ImageUsageFlagBits::eTransferSrc});
        readback_ =
            vk::createBuffer(context(), std::size_t(kWidth) * kHeight * 4,
                             ::vk::BufferUsageFlagBits::eTransferDst, vk::MemoryUse::Readback);
    }
    void TearDown() override {
        target_.reset();
        readback_.reset();
        DeviceTest::TearDown();
    }
    // Queues ahead the three views one press of C away, each its own variant.
    void prefetchViews(render::LiveRenderer& renderer) const {
        for (scene::View view : {scene::View::Cutoff, scene::View::NDotH, scene::View::VDotR}) {
            scene::ResolvedOutput output = live(scene_).output;
            output.view = view;
            renderer.prefetch(scene_, output);
        }
    }
    // The scene with another attenuation: settings of a variant not compiled yet.
    scene::Scene otherAttenuation() const {
        scene::Scene next = scene_;
        next.attenuation = next.attenuation == scene::Attenuation::None
                               ? scene::Attenuation::Inverse
                               : scene::Attenuation::None;
        return next;
    }
    // `renderer`'s frame of the scene, once it has drawn it and compiled (not drawn) `next`.
    image::Image8 drawnAndCompiled(render::LiveRenderer& renderer, const scene::Scene& next) {
        renderer.configure(scene_, live(scene_));
        const image::Image8 before = draw(renderer, scene_);
        while (!renderer.request(next, live(next)))
            renderer.sharedResources()->waitIdle();
        return before;
    }
    render::LiveSettings live(const scene::Scene& s) const {
        return {.extent = {kWidth, kHeight},
                .targetFormat = kTargetFormat,
                .output = scene::resolveOutput(s.output, {.gamma = scene::GammaMode::Srgb})};
    }
    // One frame of `renderer` into `into` (the fixture's sRGB target when null), read back.
    image::Image8 draw(render::LiveRenderer& renderer, const scene::Scene& s,
                       const vk::Image* into = nullptr) {
        const vk::Image& target = into ? *into : *target_;
        vk::submitAndWait(context(), [&](const ::vk::raii::CommandBuffer& cmd) {
            renderer.record(cmd, s, 0, {*target.image, *target.view}, vk::ImageState::TransferSrc);
            cmd.copyImageToBuffer(
                *target.image, ::vk::ImageLayout::eTransferSrcOptimal, *readback_->buffer,
                ::vk::BufferImageCopy{
                    .imageSubresource = {.aspectMask = ::vk::ImageAspectFlagBits::eColor,
                                         .layerCount = 1},
                    .imageExtent = {kWidth, kHeight, 1}});
            vk::memoryBarrier(cmd, vk::MemoryState::TransferWrite, vk::MemoryState::HostRead);
        });
        image::Image8 out{kWidth, kHeight,
                          std::vector<std::uint8_t>(std::size_t(kWidth) * kHeight * 4)};
        std::memcpy(out.rgba.data(), readback_->mapped, out.rgba.size());
        return out;
    }
    // The frame of `s` from a renderer of its own that compiles everything before drawing.
    image::Image8 drawnAlone(const scene::Scene& s) {
        render::LiveRenderer renderer(context(), scene_, scene::ShaderKind::Specialized, 1);
        renderer.configure(s, live(s));
        return draw(renderer, s);
    }

    scene::Scene scene_;
    std::optional<vk::Image> target_;
    std::optional<vk::Buffer> readback_;
};

int largestDifference(const image::Image8& a, const image::Image8& b) {
    int worst = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i)
        worst = std::max(worst, std::abs(int(a.rgba[i]) - int(b.rgba[i])));
    return worst;
}

TEST_F(LiveTest, SettingsBeforeAreDrawnUntilTheNewPipelinesAreCompiled) {
    auto gate = std::make_shared<Gate>();
    const render::ModuleSource modules = gatedModules(gate);
    render::LiveRenderer renderer(context(), scene_, scene::ShaderKind::Specialized, 1, modules);
    renderer.configure(scene_, live(scene_));
    const image::Image8 before = draw(renderer, scene_);

    scene::Scene next = scene_;
    next.attenuation = next.attenuation == scene::Attenuation::None ? scene::Attenuation::Inverse
                                                                    : scene::Attenuation::None;
    gate->set(true);
    renderer.configure(next, live(next), /*wait=*/false);
    EXPECT_FALSE(renderer.current());
    for (int frame = 0; frame < 2; ++frame)
        EXPECT_EQ(draw(renderer, next).rgba, before.rgba) << "frame " << frame;
    EXPECT_FALSE(renderer.current());

    gate->set(false);
    renderer.sharedResources()->waitIdle();
    const image::Image8 after = draw(renderer, next);
    EXPECT_TRUE(renderer.current());
    EXPECT_GE(renderer.sharedResources()->pipelinesCompiledInBackground(), 1);
    EXPECT_EQ(after.rgba, drawnAlone(next).rgba);
    EXPECT_GT(largestDifference(after, before), 8) << "the attenuation changed nothing";
}

// With a code-ready callback (the window's cache warmer), compiled settings are drawn once it
// says their code is built: it is asked only for pipelines this renderer has not drawn, and
// settings back to ones drawn before switch at once.
TEST_F(LiveTest, CompiledSettingsWaitUntilTheirCodeIsBuilt) {
    render::LiveRenderer renderer(context(), scene_, scene::ShaderKind::Specialized, 1);
    const scene::Scene next = otherAttenuation();
    const image::Image8 before = drawnAndCompiled(renderer, next);

    bool built = false;
    std::vector<std::vector<render::PipelineKey>> asked;
    renderer.setCodeReady([&](const render::LiveRenderer::Settings&,
                              const std::vector<render::PipelineKey>& pipelines) {
        asked.push_back(pipelines);
        return built;
    });
    renderer.configure(next, live(next), /*wait=*/false);
    EXPECT_FALSE(renderer.current()) << "compiled settings were drawn before their code";
    for (int frame = 0; frame < 2; ++frame)
        EXPECT_EQ(draw(renderer, next).rgba, before.rgba) << "frame " << frame;
    ASSERT_FALSE(asked.empty());
    const auto drawnBefore = renderer.pipelinesOf({.scene = scene_, .live = live(scene_)});
    for (const render::PipelineKey& key : asked.back())
        EXPECT_EQ(std::ranges::count(drawnBefore, key), 0) << "asked for a pipeline drawn before";

    built = true;
    const image::Image8 after = draw(renderer, next);
    EXPECT_TRUE(renderer.current());
    EXPECT_EQ(after.rgba, drawnAlone(next).rgba);

    const std::size_t asks = asked.size();
    renderer.configure(scene_, live(scene_), /*wait=*/false);
    EXPECT_TRUE(renderer.current()) << "settings drawn before waited for their code";
    EXPECT_EQ(asked.size(), asks);
    EXPECT_EQ(draw(renderer, scene_).rgba, before.rgba);
}

// Code that is never said to be built does not hold the settings back for long: they are drawn
// kCodeWaitSeconds after their pipelines were compiled.
TEST_F(LiveTest, SettingsWhoseCodeIsNotBuiltAreDrawnAfterTheWait) {
    render::LiveRenderer renderer(context(), scene_, scene::ShaderKind::Specialized, 1);
    const scene::Scene next = otherAttenuation();
    const image::Image8 before = drawnAndCompiled(renderer, next);
    renderer.setCodeReady([](const auto&, const auto&) { return false; });
    renderer.configure(next, live(next), /*wait=*/false);
    EXPECT_EQ(draw(renderer, next).rgba, before.rgba); // the wait starts here
    EXPECT_FALSE(renderer.current());
    std::this_thread::sleep_for(
        std::chrono::duration<double>(render::LiveRenderer::kCodeWaitSeconds + 0.05));
    EXPECT_EQ(draw(renderer, next).rgba, drawnAlone(next).rgba);
    EXPECT_TRUE(renderer.current());
}

// A new shading's renderer (a learner's shader saved again) asks for the code of its first
// frame while its pipelines compile, and is ready for it once the code is built or
// kCodeWaitSeconds after they compiled. It takes the targets of the renderer it replaces: its
// first frame builds none, and draws what a renderer of that shading alone draws.
TEST_F(LiveTest, ANewShadingWaitsForItsCodeAndTakesTheTargets) {
    render::LiveRenderer renderer(context(), scene_, scene::ShaderKind::Specialized, 1);
    renderer.configure(scene_, live(scene_));
    draw(renderer, scene_);
    // A learner's shader of the same settings: targets of the same spec.
    const render::ShadingChoice mine(
        scene::ShaderKind::Specialized,
        render::fileShading(render::compileFiles(
            {.fragment = sourceDir() / "tests" / "data" / "exercises" / "encode-once.fs"},
            {.directory = sourceDir() / "shaders",
             .learnerVertex = vk::loadModule("learner.vert")})));
    render::LiveRenderer next(context(), renderer.sharedResources(), mine, 1);
    std::vector<std::vector<render::PipelineKey>> asked;
    next.setCodeReady([&](const render::LiveRenderer::Settings&,
                          const std::vector<render::PipelineKey>& pipelines) {
        asked.push_back(pipelines);
        return false;
    });
    EXPECT_FALSE(next.codeReadyFor(scene_, live(scene_)));
    while (!next.request(scene_, live(scene_)))
        next.sharedResources()->waitIdle();
    EXPECT_FALSE(next.codeReadyFor(scene_, live(scene_))) << "compiled, and not waited for";
    ASSERT_FALSE(asked.empty());
    EXPECT_EQ(asked.back(), next.pipelinesOf({.scene = scene_, .live = live(scene_)}));
    std::this_thread::sleep_for(
        std::chrono::duration<double>(render::LiveRenderer::kCodeWaitSeconds + 0.05));
    EXPECT_TRUE(next.codeReadyFor(scene_, live(scene_))) << "waited past kCodeWaitSeconds";
    EXPECT_GE(next.codeWaitMs(), render::LiveRenderer::kCodeWaitSeconds * 1e3);

    next.takeTargets(renderer);
    next.configure(scene_, live(scene_), /*wait=*/false);
    const image::Image8 first = draw(next, scene_);
    EXPECT_TRUE(next.current());
    EXPECT_EQ(next.targetSetsBuilt(), 0) << "the new shading's first frame built targets";
    render::LiveRenderer alone(context(), scene_, mine, 1);
    alone.configure(scene_, live(scene_));
    EXPECT_EQ(first.rgba, draw(alone, scene_).rgba);
}

TEST_F(LiveTest, MovingShininessIsDrawnWithTheRuntimeExponent) {
    render::LiveRenderer renderer(context(), scene_, scene::ShaderKind::Specialized, 1);
    renderer.configure(scene_, live(scene_));
    const image::Image8 before = draw(renderer, scene_);

    scene::Scene next = scene_;
    for (auto& object : next.objects)
        object.material.specular.shininess *= 2;
    // One press of ] away: what prefetch() queues is the runtime-exponent variant of the
    // settings drawn, whatever the shininess.
    renderer.prefetch(next, live(next).output);
    renderer.sharedResources()->waitIdle();
    const int compiled = renderer.resources().pipelinesCompiled();
    renderer.configure(next, live(next), /*wait=*/false);
    EXPECT_FALSE(renderer.current()) << "the baked-in exponent was compiled before settling";
    EXPECT_EQ(renderer.resources().pipelinesCompiled(), compiled);
    const image::Image8 runtime = draw(renderer, next);

    renderer.finish();
    EXPECT_TRUE(renderer.current());
    const image::Image8 baked = draw(renderer, next);
    EXPECT_EQ(baked.rgba, drawnAlone(next).rgba);
    EXPECT_LE(largestDifference(runtime, baked), 1);
    EXPECT_GT(largestDifference(runtime, before), 8) << "the shininess changed nothing";
}

// What prefetch() queues for the settings one key press away is forgotten when the settings
// change before it started: the worker then compiles what the new settings need, not the
// neighbours of the settings before (at most the one it had begun).
TEST_F(LiveTest, ASwitchForgetsWhatWasQueuedForTheNeighboursBefore) {
    auto gate = std::make_shared<Gate>();
    const render::ModuleSource modules = gatedModules(gate);
    render::LiveRenderer renderer(context(), scene_, scene::ShaderKind::Specialized, 1, modules);
    renderer.configure(scene_, live(scene_));
    const int before = renderer.resources().pipelinesCompiled();

    gate->set(true);
    prefetchViews(renderer);
    const scene::Scene next = otherAttenuation();
    renderer.configure(next, live(next), /*wait=*/false);
    gate->set(false);
    renderer.sharedResources()->waitIdle();
    EXPECT_TRUE(renderer.current() || (draw(renderer, next), renderer.current()));
    const int compiled = renderer.resources().pipelinesCompiled() - before;
    EXPECT_GE(compiled, 1) << "the new settings' variant";
    EXPECT_LE(compiled, 2) << "the views queued ahead were compiled after the switch";
}

// Another renderer over the same resources (a split view's half, built ahead) forgets only what
// it queued itself: the neighbours the first one queued are still compiled.
TEST_F(LiveTest, AnotherRendererKeepsWhatTheFirstQueuedAhead) {
    auto gate = std::make_shared<Gate>();
    const render::ModuleSource modules = gatedModules(gate);
    render::LiveRenderer renderer(context(), scene_, scene::ShaderKind::Specialized, 1, modules);
    renderer.configure(scene_, live(scene_));
    render::LiveRenderer half(context(), renderer.sharedResources(), scene::ShaderKind::Specialized,
                              1);
    half.configure(scene_, live(scene_)); // the same variant: compiles nothing
    const int before = renderer.resources().pipelinesCompiled();

    gate->set(true);
    prefetchViews(renderer);
    const scene::Scene next = otherAttenuation();
    half.configure(next, live(next), /*wait=*/false);
    gate->set(false);
    renderer.sharedResources()->waitIdle();
    EXPECT_EQ(renderer.resources().pipelinesCompiled() - before, 4)
        << "the three views queued ahead and the half's variant";
}

// prepare() builds compute's targets and gamma pass beside the current ones, so that the switch
// to compute builds no target and compiles nothing; what it draws is what a renderer that built
// everything for compute draws.
TEST_F(LiveTest, PreparedComputeTargetsAreTakenAtTheSwitch) {
    const vk::Image unorm =
        vk::createImage(context(), {.format = ::vk::Format::eR8G8B8A8Unorm,
                                    .extent = {kWidth, kHeight},
                                    .usage = ::vk::ImageUsageFlagBits::eColorAttachment |
                                             ::vk::ImageUsageFlagBits::eTransferDst |
                                             ::vk::ImageUsageFlagBits::eTransferSrc});
    render::LiveSettings shader = live(scene_);
    shader.targetFormat = ::vk::Format::eR8G8B8A8Unorm;
    shader.output = scene::resolveOutput(scene_.output, {.gamma = scene::GammaMode::Shader});
    render::LiveSettings compute = shader;
    compute.output = scene::resolveOutput(scene_.output, {.gamma = scene::GammaMode::Compute});
    auto drawInto = [&](render::LiveRenderer& renderer) {
        return draw(renderer, scene_, &unorm).rgba;
    };

    render::LiveRenderer renderer(context(), scene_, scene::ShaderKind::Specialized, 1);
    renderer.configure(scene_, shader);
    drawInto(renderer);
    renderer.prepare(scene_, compute.output);
    const int built = renderer.targetSetsBuilt();
    EXPECT_EQ(built, 2) << "the shader mode's targets, then compute's";
    // Its forward pipelines, as a window prefetches them one press of G away.
    renderer.prefetch(scene_, compute.output);
    renderer.sharedResources()->waitIdle();
    const int compiled = renderer.resources().pipelinesCompiled();
    // Its intermediate's memory is written by the frames before the switch, a band each: no
    // page of it is first written in the switch's frame.
    EXPECT_FALSE(renderer.sparesWritten());
    int frames = 0;
    for (; !renderer.sparesWritten() && frames < 20; ++frames)
        drawInto(renderer);
    EXPECT_GT(frames, 1) << "written in one frame";
    EXPECT_LT(frames, 20) << "never written";
    renderer.configure(scene_, compute, /*wait=*/false);
    const std::vector<std::uint8_t> switched = drawInto(renderer);
    EXPECT_TRUE(renderer.current());
    EXPECT_EQ(renderer.targetSetsBuilt(), built) << "the switch built targets";
    renderer.configure(scene_, shader, /*wait=*/false);
    drawInto(renderer);
    EXPECT_EQ(renderer.targetSetsBuilt(), built) << "the key back built targets";
    EXPECT_EQ(renderer.resources().pipelinesCompiled(), compiled) << "the switch compiled";

    render::LiveRenderer alone(context(), scene_, scene::ShaderKind::Specialized, 1);
    alone.configure(scene_, compute);
    EXPECT_EQ(switched, drawInto(alone));
}

// prepareShot() builds a screenshot's targets (the radiance's attachment and readback beside the
// frame's) and has its pipelines compiled ahead: the screenshot's frame and the one after it
// build no targets and compile nothing, and its radiance is what a renderer that built everything
// for it reads. A handle to that radiance keeps it through another screenshot's frame (which
// writes a readback of its own). Built again for other settings, the screenshot's targets take
// the radiance's images over, and read that frame's radiance.
TEST_F(LiveTest, ShotTargetsAreBuiltAhead) {
    render::LiveRenderer renderer(context(), scene_, scene::ShaderKind::Specialized, 1);
    renderer.configure(scene_, live(scene_));
    draw(renderer, scene_);
    // The frames after write the new radiance's memory, a band each.
    auto prepared = [&](const scene::Scene& s) {
        int frames = 0;
        for (; !renderer.prepareShot() && frames < 20; ++frames) {
            renderer.sharedResources()->waitIdle();
            draw(renderer, s);
        }
        EXPECT_LT(frames, 20) << "the screenshot's targets are never ready";
        return frames;
    };
    EXPECT_GT(prepared(scene_), 1) << "the radiance's memory is written a band a frame";
    const int built = renderer.targetSetsBuilt();
    EXPECT_EQ(built, 2) << "the frame's targets, then the screenshot's";
    const int compiled = renderer.resources().pipelinesCompiled();
    render::LiveSettings shot = live(scene_);
    shot.readLinear = true;
    renderer.configure(scene_, shot); // waits, as a screenshot's frame does
    draw(renderer, scene_);
    const render::LinearReadback held = renderer.linear();
    renderer.configure(scene_, live(scene_));
    draw(renderer, scene_);
    EXPECT_EQ(renderer.targetSetsBuilt(), built) << "the screenshot or the frame after built";
    EXPECT_EQ(renderer.resources().pipelinesCompiled(), compiled) << "the screenshot compiled";

    auto radiance = [&](const scene::Scene& s, const render::LiveSettings& settings) {
        render::LiveRenderer alone(context(), scene_, scene::ShaderKind::Specialized, 1);
        alone.configure(s, settings);
        draw(alone, s);
        return alone.linear().read().rgba;
    };
    const std::vector<float> expected = radiance(scene_, shot);
    EXPECT_EQ(held.read().rgba, expected);
    scene::Scene turned = scene_;
    turned.camera.position.x += 0.5;
    renderer.configure(scene_, shot);
    draw(renderer, turned);
    EXPECT_NE(renderer.linear().read().rgba, expected) << "the camera did not move";
    EXPECT_EQ(held.read().rgba, expected) << "another screenshot wrote the held radiance";
    renderer.configure(scene_, live(scene_));
    draw(renderer, scene_);

    // Another gamma value is another set of targets (the radiance differs by the attenuation).
    scene::Scene flat = scene_;
    flat.attenuation = scene::Attenuation::None;
    render::LiveSettings other = live(flat);
    other.output.gammaValue = 1.8;
    renderer.configure(flat, other);
    draw(renderer, flat);
    // Ready once its pipelines are compiled: the radiance taken over is written already.
    EXPECT_LE(prepared(flat), 1);
    EXPECT_EQ(renderer.targetSetsBuilt(), built + 2) << "the frame's targets, the screenshot's";
    other.readLinear = true;
    renderer.configure(flat, other);
    draw(renderer, flat);
    EXPECT_EQ(renderer.linear().read().rgba, radiance(flat, other));
    EXPECT_EQ(renderer.targetSetsBuilt(), built + 2);
}

// A compile the new settings need that fails in the worker is kept as failed, not retried: it is
// attempted once and reported once, the frames keep drawing the settings before, nothing waits
// for the new ones any more, and failure() (and finish(), for a screenshot) say why.
TEST_F(LiveTest, ACompileThatFailsInTheBackgroundIsTriedOnceAndTheSettingsBeforeStay) {
    // halfway's modules, but a forward.frag cut short after its header once `broken` is set.
    struct Broken {
        std::mutex mutex;
        bool on = false;
        int calls = 0; // forward.frag asked for while on
    };
    auto broken = std::make_shared<Broken>();
    const render::ModuleSource modules = [broken](const std::string& name) {
        {
            std::lock_guard lock(broken->mutex);
            if (broken->on && name == "forward.frag") {
                ++broken->calls;
                return shader::Words{0x07230203, 0x00010000, 0};
            }
        }
        return vk::loadModule(name);
    };
    std::vector<std::string> failures; // the log's lines of failed compiles
    render::LiveRenderer renderer(context(), scene_, scene::ShaderKind::Specialized, 1, modules,
                                  [&](const std::string& line) {
                                      if (line.find("failed") != std::string::npos)
                                          failures.push_back(line);
                                  });
    renderer.configure(scene_, live(scene_));
    const image::Image8 before = draw(renderer, scene_);

    scene::Scene next = scene_;
    next.attenuation = next.attenuation == scene::Attenuation::None ? scene::Attenuation::Inverse
                                                                    : scene::Attenuation::None;
    {
        std::lock_guard lock(broken->mutex);
        broken->on = true;
    }
    renderer.configure(next, live(next), /*wait=*/false);
    for (int frame = 0; frame < 4; ++frame) {
        renderer.sharedResources()->waitIdle(); // whatever the worker was asked has run
        EXPECT_EQ(draw(renderer, next).rgba, before.rgba) << "frame " << frame;
    }
    {
        std::lock_guard lock(broken->mutex);
        EXPECT_EQ(broken->calls, 1) << "the failed compile was tried again";
    }
    EXPECT_EQ(failures.size(), 1u) << "the failure was not reported once";
    EXPECT_TRUE(renderer.current()) << "still waiting for settings that cannot be drawn";
    ASSERT_TRUE(renderer.failure());
    EXPECT_NE(std::string(renderer.failure()->what()).find("forward.frag"), std::string::npos)
        << renderer.failure()->what();
    EXPECT_THROW(renderer.finish(), Error);
    EXPECT_EQ(draw(renderer, next).rgba, before.rgba);
    std::lock_guard lock(broken->mutex);
    EXPECT_EQ(broken->calls, 1) << "finish() compiled it again";
}

// The pass times of a slot's last frame: none before the slot's first frame; then the scene pass
// within the frame, and a gamma pass only where compute's pass runs, within the frame too.
TEST_F(LiveTest, GpuPassTimesOfASlotsLastFrame) {
    if (context()
            .physicalDevice.getQueueFamilyProperties()[context().queueFamily]
            .timestampValidBits == 0)
        GTEST_SKIP() << "the queue writes no timestamps";
    render::LiveRenderer renderer(context(), scene_, scene::ShaderKind::Specialized, 2);
    EXPECT_FALSE(renderer.gpuTimes(0));
    renderer.configure(scene_, live(scene_));
    for (int frame = 0; frame < 3; ++frame)
        draw(renderer, scene_); // into slot 0, waited for
    const std::optional<render::PassTimes> srgb = renderer.gpuTimes(0);
    ASSERT_TRUE(srgb);
    EXPECT_GT(srgb->scene, 0);
    EXPECT_LE(srgb->scene, srgb->total);
    EXPECT_FALSE(srgb->gamma) << "a gamma pass without --gamma compute";
    EXPECT_FALSE(renderer.gpuTimes(1)) << "slot 1 drew no frame";

    // Compute's codes go into a UNORM image.
    const vk::Image unorm =
        vk::createImage(context(), {.format = ::vk::Format::eR8G8B8A8Unorm,
                                    .extent = {kWidth, kHeight},
                                    .usage = ::vk::ImageUsageFlagBits::eColorAttachment |
                                             ::vk::ImageUsageFlagBits::eTransferDst});
    render::LiveSettings compute = live(scene_);
    compute.targetFormat = ::vk::Format::eR8G8B8A8Unorm;
    compute.output = scene::resolveOutput(scene_.output, {.gamma = scene::GammaMode::Compute});
    renderer.configure(scene_, compute);
    for (int frame = 0; frame < 3; ++frame)
        vk::submitAndWait(context(), [&](const ::vk::raii::CommandBuffer& cmd) {
            renderer.record(cmd, scene_, 1, {*unorm.image, *unorm.view},
                            vk::ImageState::ColorAttachment);
        });
    const std::optional<render::PassTimes> times = renderer.gpuTimes(1);
    ASSERT_TRUE(times);
    ASSERT_TRUE(times->gamma) << "--gamma compute without a gamma pass";
    EXPECT_GT(times->scene, 0);
    EXPECT_GT(*times->gamma, 0);
    EXPECT_LE(times->scene + *times->gamma, times->total * (1 + 1e-9));
}

// A queue writes only the low timestampValidBits of a stamp: a pass across the counter's wrap
// lasts what it lasted, as the headless and the live renderers decode it.
TEST(StampClockTest, DecodesAcrossTheWrapOfTheValidBits) {
    const render::StampClock clock{.mask = (std::uint64_t(1) << 36) - 1, .msPerTick = 1e-6};
    EXPECT_DOUBLE_EQ(clock.ms(1000, 3000), 2000e-6);
    EXPECT_DOUBLE_EQ(clock.ms(clock.mask - 999, 1000), 2000e-6);
    const render::StampClock full{.mask = ~std::uint64_t(0), .msPerTick = 1e-6};
    EXPECT_DOUBLE_EQ(full.ms(~std::uint64_t(0) - 999, 1000), 2000e-6);
}

} // namespace
} // namespace halfway::test
