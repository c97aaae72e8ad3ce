// The single view: one live renderer, configured when the settings or the images change.
#include "app/window/single_view.h"

#include <chrono>
#include <cstdio>
#include <utility>

#include "base/error.h"

namespace halfway::app {

SingleView::SingleView(const vk::Context& context, const Controls& controls, int framesInFlight,
                       CacheWarmer* warmer, ViewLog log)
    : context_(context), framesInFlight_(framesInFlight), warmer_(warmer), log_(std::move(log)),
      renderer_(std::make_unique<render::LiveRenderer>(
          context, controls.scene(), controls.shading(), framesInFlight, render::ModuleSource{},
          [this](const std::string& line) {
              log_.panel(line);
              log_.verbose(line);
          })) {
    waitForCode(*renderer_);
}

void SingleView::waitForCode(render::LiveRenderer& renderer) {
    if (!warmer_) return;
    renderer.setCodeReady([warmer = warmer_, shading = renderer.shadingChoice()](
                              const render::LiveRenderer::Settings& settings,
                              const std::vector<render::PipelineKey>& pipelines) {
        return warmer->drawnOrAsk(shading, settings, pipelines);
    });
}

void SingleView::prepare(const Controls& controls, const ViewFrame& frame) {
    std::erase_if(retired_, [&](const Retired& r) { return frame.number >= r.until; });
    switching_ = false;
    if (controls.shading() != renderer_->shadingChoice()) switchShading(controls, frame);
    if (!configured_ || frame.imagesNew || frame.rebuild || frame.linear != configuredLinear_ ||
        frame.format != configuredFormat_ || frame.extent != configuredExtent_)
        configure(controls, frame);
    prefetchNeighbours(controls, frame.number);
    prepareShot(frame.number);
    // A screenshot shows the settings asked for, compiled now if they are not yet; a script's
    // last frame without one draws what is ready, as every frame does.
    if (frame.shot) renderer_->finish();
}

void SingleView::switchShading(const Controls& controls, const ViewFrame& frame) {
    const render::ShadingChoice wanted = controls.shading();
    if (failed_ == wanted) return; // said once; the frames keep the shading before
    if (!next_ || next_->shadingChoice() != wanted) {
        // What was one key away under the old shading would only delay the new one's compiles.
        renderer_->dropAhead();
        next_ = std::make_unique<render::LiveRenderer>(context_, renderer_->sharedResources(),
                                                       wanted, framesInFlight_);
        codeReadyAt_.reset();
        waitForCode(*next_);
    }
    const render::LiveSettings settings{.extent = frame.extent,
                                        .targetFormat = frame.format,
                                        .eitherEncoding = frame.eitherEncoding,
                                        .output = controls.output(),
                                        .readLinear = frame.linear};
    if (frame.shot) renderer_->sharedResources()->waitIdle();
    bool ready = next_->request(controls.scene(), settings);
    if (frame.shot && !ready) {
        next_->sharedResources()->waitIdle();
        ready = next_->request(controls.scene(), settings);
    }
    if (!ready) {
        if (const auto failure = next_->failureFor(controls.scene(), settings)) {
            log_.panel(std::string("the new shader's pipeline failed: ") + failure->what());
            log_.verbose(std::string("the new shader's pipeline failed: ") + failure->what());
            failed_ = wanted;
            next_.reset();
            return;
        }
        switching_ = true;
        return;
    }
    // The code is asked for once the compile is done, not beside it: the warmer's compile of
    // the same pipeline and its build of the code then do not share the cores with this
    // compile and the frames at once. A screenshot does not wait for the code.
    if (!frame.shot && !next_->codeReadyFor(controls.scene(), settings)) {
        switching_ = true; // the frames keep the shading before meanwhile
        return;
    }
    // Mesa writes the lane's cache entry on a thread of the lowest priority (SCHED_IDLE, its
    // disk cache's queue), after the lane's draw: one paced frame more leaves the cores idle
    // for it before this renderer's first draw looks for the code, which it would otherwise
    // build itself, in its frame.
    if (warmer_ && !frame.shot && codeReadyAt_.value_or(frame.number) == frame.number) {
        codeReadyAt_ = frame.number;
        switching_ = true;
        return;
    }
    codeReadyAt_.reset();
    codeWaitMs_ = next_->codeWaitMs();
    // The same targets serve the new shading: its first frame builds none (new memory, each
    // page's first write a fault) where their spec is the same.
    next_->takeTargets(*renderer_);
    // Two frames in flight may still read the old renderer's inputs: kept until they are done.
    retired_.push_back({std::move(renderer_), frame.number + framesInFlight_ + 1});
    renderer_ = std::move(next_);
    failed_.reset();
    computePrepared_ = false; // the new shading's compute targets may have another spec
    configured_ = false;
    switched_ = true;
    log_.verbose("shading switched at frame " + std::to_string(frame.number));
}

void SingleView::configure(const Controls& controls, const ViewFrame& frame) {
    // Said before: what the new settings build (--verbose) follows it.
    log_.verbose("settings applied at frame " + std::to_string(frame.number));
    const auto start = std::chrono::steady_clock::now();
    // Without waiting: until what the new settings need is compiled in the background, the
    // frames keep drawing the settings before (a screenshot waits for it).
    const bool targetsNew = renderer_->configure(controls.scene(),
                                                 {.extent = frame.extent,
                                                  .targetFormat = frame.format,
                                                  .eitherEncoding = frame.eitherEncoding,
                                                  .output = controls.output(),
                                                  .readLinear = frame.linear},
                                                 /*wait=*/frame.shot);
    if (targetsNew) log_.verbose("targets built at frame " + std::to_string(frame.number));
    char took[96];
    std::snprintf(
        took, sizeof took, "settings applied%s in %.1f ms", targetsNew ? ", targets built," : "",
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count());
    log_.panel(took);
    configured_ = true;
    configuredLinear_ = frame.linear;
    configuredFormat_ = frame.format;
    configuredExtent_ = frame.extent;
    // A new shading's first frame builds its targets already: compute's wait for the neighbours.
    if (!switched_) prepareCompute(controls);
    // The textures a key press away reads are uploaded now, with the settings' own; the
    // compiles wait (prefetchNeighbours).
    for (const auto& next : controls.neighbours())
        renderer_->prefetchTextures(next.output);
    prefetchFrom_ = frame.number + 2;
    shotFrom_ = frame.number + kShotAheadFrames;
}

void SingleView::prepareCompute(const Controls& controls) {
    // After a resize, the targets of the mode one G away are built ahead as for any key.
    if (computePrepared_) return;
    computePrepared_ = true;
    // A device that cannot build them says so when G reaches compute, not before.
    if (controls.output().gamma == scene::GammaMode::Compute) return;
    const auto compute = controls.withGamma(scene::GammaMode::Compute);
    try {
        renderer_->prepare(compute.scene, compute.output);
    } catch (const Error& e) {
        log_.verbose(std::string("compute's targets not prepared: ") + e.what());
    }
}

void SingleView::prefetchNeighbours(const Controls& controls, int frame) {
    if (!prefetchFrom_ || frame < *prefetchFrom_ || !renderer_->current()) return;
    if (std::exchange(switched_, false)) prepareCompute(controls);
    // P's first: a screenshot waits for what it draws, where the other keys' frames draw the
    // settings before until theirs are compiled.
    renderer_->prefetchShot();
    for (const auto& next : controls.neighbours())
        renderer_->prefetch(next.scene, next.output);
    prefetchFrom_.reset();
    // The same settings, drawn once on the warmer's device: a key's first frame then finds
    // their code in Mesa's cache. The screenshot's last, as the rarer key.
    if (!warmer_) return;
    std::vector<render::LiveRenderer::Settings> ahead;
    for (const auto& next : controls.neighbours()) {
        ahead.push_back(renderer_->aheadOf(next.scene, next.output));
        // A new shininess is drawn with the runtime exponent, and once it has settled with its
        // own: that one's first frame too.
        if (ahead.back().runtime) {
            ahead.push_back(ahead.back());
            ahead.back().runtime = false;
        }
    }
    ahead.push_back(renderer_->shotSettings());
    warmer_->warm(renderer_->shadingChoice(), std::move(ahead));
}

void SingleView::prepareShot(int frame) {
    if (!shotFrom_ || frame < *shotFrom_ || prefetchFrom_ || !renderer_->current()) return;
    try {
        if (renderer_->prepareShot()) shotFrom_.reset();
    } catch (const Error& e) { // a device that cannot says so at P, not before
        shotFrom_.reset();
        log_.verbose(std::string("the screenshot's targets not prepared: ") + e.what());
    }
}

void SingleView::record(const ::vk::raii::CommandBuffer& cmd, const render::ColorTarget& target,
                        vk::ImageState after, int slot, const Controls& controls) {
    renderer_->record(cmd, controls.scene(), slot, target, after);
}

} // namespace halfway::app
