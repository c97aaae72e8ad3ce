// The live renderer: settings taken without waiting for their pipelines, spare targets built
// ahead, and each frame recorded into a caller's image.
#include "render/live_renderer.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "base/error.h"
#include "render/frame_recording.h"

namespace halfway::render {

LiveRenderer::LiveRenderer(const vk::Context& context, const scene::Scene& sceneFile,
                           ShadingChoice shader, int framesInFlight, ModuleSource modules,
                           std::function<void(const std::string&)> log)
    // A camera that moves may show any object: all of them are drawable from the start, so
    // that turning the camera never uploads or compiles anything.
    : LiveRenderer(context,
                   std::make_shared<SceneResources>(
                       context, sceneFile, scene::allObjects(sceneFile), std::move(modules), log),
                   shader, framesInFlight) {
    log_ = std::move(log);
}

LiveRenderer::LiveRenderer(const vk::Context& context, std::shared_ptr<SceneResources> resources,
                           ShadingChoice shader, int framesInFlight)
    : context_(context), choice_(std::move(shader)), shading_(choice_.shading()),
      resources_(std::move(resources)),
      inputs_(context, resources_->layouts(shading_), resources_->objectCount(), shading_,
              framesInFlight),
      stamped_(std::size_t(inputs_.slots())), stampClock_(stampClock(context)) {
    if (stampClock_.mask == 0) return; // the queue writes no timestamps: gpuTimes() has none
    timestamps_ = context.device.createQueryPool(
        {.queryType = ::vk::QueryType::eTimestamp,
         .queryCount = kStampCount * std::uint32_t(inputs_.slots())});
    stampCopies_ = vk::createBuffer(
        context, ::vk::DeviceSize(kStampCount) * inputs_.slots() * sizeof(std::uint64_t),
        ::vk::BufferUsageFlagBits::eTransferDst, vk::MemoryUse::Readback);
}

LiveRenderer::~LiveRenderer() = default;

namespace {

// A camera that moves may bring any two objects into view: depth as for all of them visible.
ForwardTargets liveFormats(const LiveSettings& settings, const ForwardShading& shading,
                           std::size_t objects) {
    const bool compute = scene::implies(settings.output.gamma).computePass;
    return {.display = compute ? displayFormat(settings.output) : settings.targetFormat,
            .linear = settings.readLinear,
            .depth = shading.needsDepth(objects)};
}

// The caller's format of the same layout for `gamma`: the sRGB one for srgb, else UNORM (as a
// swapchain is recreated for a key that switches between them).
::vk::Format siblingFormat(::vk::Format format, scene::GammaMode gamma) {
    const bool srgb = scene::implies(gamma).srgbAttachment;
    switch (format) {
    case ::vk::Format::eB8G8R8A8Srgb:
    case ::vk::Format::eB8G8R8A8Unorm:
        return srgb ? ::vk::Format::eB8G8R8A8Srgb : ::vk::Format::eB8G8R8A8Unorm;
    case ::vk::Format::eR8G8B8A8Srgb:
    case ::vk::Format::eR8G8B8A8Unorm:
        return srgb ? ::vk::Format::eR8G8B8A8Srgb : ::vk::Format::eR8G8B8A8Unorm;
    default:
        return format;
    }
}

// Writes the pages of rows [y0, y0 + rows) of `t`'s radiance attachment (cleared as a frame
// clears it) and of its readback (a copy of them), leaving both as a frame does.
void touchRadiance(const ::vk::raii::CommandBuffer& cmd, const FrameTargets& t, std::uint32_t y0,
                   std::uint32_t rows) {
    const ::vk::Image image = *t.linear->image;
    const std::uint32_t width = t.spec.extent.width;
    vk::imageBarrier(cmd, image, vk::ImageState::TransferSrc, vk::ImageState::ColorAttachment);
    const ::vk::RenderingAttachmentInfo clear{.imageView = *t.linear->view,
                                              .imageLayout =
                                                  ::vk::ImageLayout::eColorAttachmentOptimal,
                                              .loadOp = ::vk::AttachmentLoadOp::eClear,
                                              .storeOp = ::vk::AttachmentStoreOp::eStore,
                                              .clearValue = {.color = t.linearClear}};
    cmd.beginRendering({.renderArea = {.offset = {0, std::int32_t(y0)}, .extent = {width, rows}},
                        .layerCount = 1,
                        .colorAttachmentCount = 1,
                        .pColorAttachments = &clear});
    cmd.endRendering();
    vk::imageBarrier(cmd, image, vk::ImageState::ColorAttachment, vk::ImageState::TransferSrc);
    cmd.copyImageToBuffer(
        image, ::vk::ImageLayout::eTransferSrcOptimal, *t.linearReadback->buffer,
        ::vk::BufferImageCopy{
            .bufferOffset = ::vk::DeviceSize(y0) * width * vk::bytesPerTexel(kLinearFormat),
            .imageSubresource = {.aspectMask = ::vk::ImageAspectFlagBits::eColor, .layerCount = 1},
            .imageOffset = {0, std::int32_t(y0), 0},
            .imageExtent = {width, rows, 1}});
}

// Whether a frame has written every page of `t`'s memory, or the frames before it have.
bool pagesWritten(const FrameTargets& t) {
    const std::uint32_t height = t.spec.extent.height;
    return (!t.linear || t.linearRowsWritten >= height) &&
           ((!t.display && !t.depth) || t.ownRowsWritten >= height);
}

// Writes the pages of rows [y0, y0 + rows) of `t`'s own images that a frame draws into (compute's
// intermediate, the depth buffer), cleared as a frame clears them and left where a frame leaves
// them.
void touchOwn(const ::vk::raii::CommandBuffer& cmd, const FrameTargets& t, std::uint32_t y0,
              std::uint32_t rows) {
    const std::uint32_t width = t.spec.extent.width;
    std::vector<::vk::RenderingAttachmentInfo> colors;
    if (t.display) {
        vk::imageBarrier(cmd, *t.display->image, t.displayRest, vk::ImageState::ColorAttachment);
        colors.push_back({.imageView = *t.display->view,
                          .imageLayout = ::vk::ImageLayout::eColorAttachmentOptimal,
                          .loadOp = ::vk::AttachmentLoadOp::eClear,
                          .storeOp = ::vk::AttachmentStoreOp::eStore,
                          .clearValue = {.color = t.displayClear}});
    }
    if (t.depth)
        vk::imageBarrier(cmd, *t.depth->image, vk::ImageState::DepthAttachment,
                         vk::ImageState::DepthAttachment, ::vk::ImageAspectFlagBits::eDepth);
    const ::vk::RenderingAttachmentInfo depth{
        .imageView = t.depth ? *t.depth->view : ::vk::ImageView{},
        .imageLayout = ::vk::ImageLayout::eDepthAttachmentOptimal,
        .loadOp = ::vk::AttachmentLoadOp::eClear,
        .storeOp = ::vk::AttachmentStoreOp::eStore,
        .clearValue = ::vk::ClearValue{.depthStencil = {.depth = 0.0f, .stencil = 0}}};
    cmd.beginRendering({.renderArea = {.offset = {0, std::int32_t(y0)}, .extent = {width, rows}},
                        .layerCount = 1,
                        .colorAttachmentCount = std::uint32_t(colors.size()),
                        .pColorAttachments = colors.data(),
                        .pDepthAttachment = t.depth ? &depth : nullptr});
    cmd.endRendering();
    if (t.display)
        vk::imageBarrier(cmd, *t.display->image, vk::ImageState::ColorAttachment, t.displayRest);
}

} // namespace

std::vector<PipelineKey> LiveRenderer::pipelinesOf(const Settings& settings) {
    ForwardOptions options = forwardOptions(settings.scene, settings.live.output, shading_);
    options.runtimeExponent = settings.runtime;
    return ForwardPass::pipelineKeys(
        *resources_, settings.scene,
        liveFormats(settings.live, shading_, settings.scene.objects.size()), options,
        settings.live.output.textureDecode);
}

std::vector<PipelineKey> LiveRenderer::notDrawnHere(const Settings& settings) {
    std::vector<PipelineKey> missing;
    for (const PipelineKey& key : pipelinesOf(settings))
        if (!drawnHere_.contains(key)) missing.push_back(key);
    return missing;
}

bool LiveRenderer::codeBuilt(const Settings& settings) {
    if (!codeReady_) return true;
    const std::vector<PipelineKey> missing = notDrawnHere(settings);
    return missing.empty() || codeReady_(settings, missing);
}

bool LiveRenderer::waitedForCode(std::optional<std::chrono::steady_clock::time_point>& compiledAt) {
    const auto now = std::chrono::steady_clock::now();
    if (!compiledAt) compiledAt = now;
    return std::chrono::duration<double>(now - *compiledAt).count() >= kCodeWaitSeconds;
}

bool LiveRenderer::codeReadyFor(const scene::Scene& scene, const LiveSettings& live) {
    const Settings settings{.scene = scene, .live = live};
    if (std::vector<PipelineKey> pipelines = pipelinesOf(settings); pipelines != codeAsked_) {
        codeAsked_ = std::move(pipelines);
        codeAskedCompiledAt_.reset();
    }
    const bool code = codeBuilt(settings);
    if (!compiledFor(settings)) return code;
    return waitedForCode(codeAskedCompiledAt_) || code;
}

double LiveRenderer::codeWaitMs() const {
    if (!codeAskedCompiledAt_) return 0;
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() -
                                                     *codeAskedCompiledAt_)
        .count();
}

void LiveRenderer::takeTargets(LiveRenderer& from) {
    if (from.resources_ != resources_ || pass_)
        throw std::logic_error("live renderer: targets taken from other resources or too late");
    targets_ = std::move(from.targets_);
    spares_ = std::move(from.spares_);
    from.spares_.clear();
    from.pass_.reset(); // it records nothing more
}

LiveRenderer::Settings LiveRenderer::withRuntime(Settings settings) {
    settings.runtime = true;
    return settings;
}

// Whether the runtime exponent draws `a` and `b` with the same pipelines: they differ at most in
// their shininess.
bool LiveRenderer::sameUnderRuntime(const Settings& a, const Settings& b) {
    return pipelinesOf(withRuntime(a)) == pipelinesOf(withRuntime(b));
}

TargetSpec LiveRenderer::specOf(const Settings& settings) const {
    const LiveSettings& live = settings.live;
    return targetSpec(live.output, live.extent,
                      liveFormats(live, shading_, settings.scene.objects.size()),
                      CallerImage{.format = live.targetFormat});
}

// Whether every pipeline `settings` draws with (the gamma pass's too) is compiled; queues those
// that are not.
bool LiveRenderer::readyFor(const Settings& settings, SceneResources::Urgency urgency) {
    bool ready = true;
    for (const PipelineKey& key : pipelinesOf(settings))
        ready = resources_->request(key, urgency, this) && ready;
    if (const auto gamma = gammaVariantOf(context_, specOf(settings)))
        ready = resources_->requestGamma(*gamma, urgency, this) && ready;
    return ready;
}

// Whether every pipeline `settings` draws with is compiled (queues nothing).
bool LiveRenderer::compiledFor(const Settings& settings) {
    const auto gamma = gammaVariantOf(context_, specOf(settings));
    return std::ranges::all_of(pipelinesOf(settings),
                               [&](const PipelineKey& key) { return resources_->ready(key); }) &&
           (!gamma || resources_->ready(*gamma));
}

// The error of a compile `settings` draws with that failed in the worker; none while each is
// compiled or may still be.
std::optional<Error> LiveRenderer::failureOf(const Settings& settings) {
    for (const PipelineKey& key : pipelinesOf(settings))
        if (std::optional<Error> failed = resources_->failure(key)) return failed;
    if (const auto gamma = gammaVariantOf(context_, specOf(settings)))
        return resources_->failure(*gamma);
    return std::nullopt;
}

bool LiveRenderer::apply(const Settings& settings) {
    const LiveSettings& live = settings.live;
    const TargetSpec spec = specOf(settings);
    const ForwardTargets& formats = spec.formats;
    ForwardOptions options = forwardOptions(settings.scene, live.output, shading_);
    options.runtimeExponent = settings.runtime;
    // Pipelines and textures come from the resources: only the first use of a variant or a
    // texture decode builds anything, and nothing they built is ever destroyed here. The
    // frames in flight keep pointing at the pipelines of the pass before, which stay.
    pass_.emplace(*resources_, settings.scene, formats, options, live.output.textureDecode);
    drawn_ = settings;
    for (const PipelineKey& key : pipelinesOf(settings))
        drawnHere_.insert(key);
    if (targets_ && targets_->spec == spec) return false;
    const auto spare = std::ranges::find_if(
        spares_, [&](const std::unique_ptr<FrameTargets>& t) { return t->spec == spec; });
    if (spare != spares_.end()) {
        // Built ahead (buildSpare()): the frames in flight keep the targets before, which are
        // kept as a spare, so that the key back finds them too.
        std::swap(targets_, *spare);
        targets_->clearTo(settings.scene);
        return true;
    }
    // The frames in flight still use the old targets.
    context_.device.waitIdle();
    targets_.reset();
    targets_ = std::make_unique<FrameTargets>(context_, *resources_, settings.scene, spec);
    ++targetSetsBuilt_;
    return true;
}

// The targets of `settings` (one key press away with others, found by prefetch() or
// prepare(), or a screenshot's), built once their gamma program (if any) is compiled, and their
// gamma pass dispatched once: llvmpipe builds a compute shader's code at its first dispatch,
// which would otherwise fall in the first frame after the key. (Their memory is written by the
// frames after, a band each, touchSparesAhead(): each new page's first write faults, and the
// first frame of compute's intermediate and depth paid ~20 ms of that.) Spares of another
// extent are dropped; at
// most kSpares are kept, the oldest going first. False while the gamma program is still
// compiling.
bool LiveRenderer::buildSpare(const Settings& settings) {
    const TargetSpec spec = specOf(settings);
    const bool built = (targets_ && targets_->spec == spec) ||
                       std::ranges::any_of(spares_, [&](const auto& t) { return t->spec == spec; });
    if (built) return true;
    if (const auto gamma = gammaVariantOf(context_, spec); gamma && !resources_->ready(*gamma))
        return bool(resources_->failure(*gamma)); // one whose compile failed is never built
    const auto stale = [&](const std::unique_ptr<FrameTargets>& t) {
        return t->spec.extent != spec.extent;
    };
    // A screenshot's targets take over the radiance of the spare screenshot targets of other
    // settings, which go: one such spare at a time, its pages written once.
    const auto radiance =
        spec.formats.linear
            ? std::ranges::find_if(spares_, [&](const auto& t) { return t->linear && !stale(t); })
            : spares_.end();
    const bool dropping = std::ranges::any_of(spares_, stale) || spares_.size() >= kSpares ||
                          radiance != spares_.end();
    // Frames in flight may still use a spare: the targets before the last switch.
    if (dropping) context_.device.waitIdle();
    const bool fresh = radiance == spares_.end();
    auto spareBuilt = std::make_unique<FrameTargets>(context_, *resources_, settings.scene, spec,
                                                     fresh ? nullptr : radiance->get());
    if (!fresh) spares_.erase(radiance);
    std::erase_if(spares_, stale);
    if (spares_.size() >= kSpares) spares_.erase(spares_.begin());
    spares_.push_back(std::move(spareBuilt));
    ++targetSetsBuilt_;
    const FrameTargets& spare = *spares_.back();
    if (spare.gamma)
        vk::submitAndWait(context_,
                          [&](const ::vk::raii::CommandBuffer& cmd) { spare.gamma->record(cmd); });
    return true;
}

void LiveRenderer::take(const Settings& wanted) {
    const LiveSettings& settings = wanted.live;
    if (wanted.scene.objects.size() != resources_->objectCount())
        throw std::logic_error("live renderer: the scene's objects changed");
    // An sRGB target where the mode does not ask for one would encode once more, silently:
    // refuse a target of the wrong kind.
    const bool srgbTarget = settings.targetFormat == ::vk::Format::eB8G8R8A8Srgb ||
                            settings.targetFormat == ::vk::Format::eR8G8B8A8Srgb;
    if (srgbTarget != scene::implies(settings.output.gamma).srgbAttachment)
        throwIo("render target " + ::vk::to_string(settings.targetFormat) +
                " does not suit --gamma " + std::string(scene::name(settings.output.gamma)));
    resources_->collect();
    // What was one key press away from the settings before may be two from these; prefetch()
    // queues their neighbours again.
    dropAhead();
    // Textures are uploaded here: an upload is device work on the one queue, which a frame
    // would wait behind wherever it was submitted (prefetch() uploads them ahead of the key).
    resources_->upload(settings.output.textureDecode, mapReading(settings.output));
    wanted_.reset();
    failure_.reset();
}

bool LiveRenderer::configure(const scene::Scene& scene, const LiveSettings& settings, bool wait) {
    const Settings wanted{.scene = scene, .live = settings};
    take(wanted);
    // The frames before can go on only where their targets fit the caller's images.
    if (wait || !fitsTargets(settings)) return apply(wanted);
    // The shininess alone changed: the runtime exponent draws every value with one variant.
    const Settings runtime = withRuntime(wanted);
    const bool exponentOnly = sameUnderRuntime(wanted, drawn_);
    // The code of a shininess that may still be moving is not asked for: its value may be gone
    // by the next frame.
    if (compiledFor(wanted) && (exponentOnly ? notDrawnHere(wanted).empty() : codeBuilt(wanted)))
        return apply(wanted);
    wanted_ = Wanted{.settings = wanted,
                     .since = std::chrono::steady_clock::now(),
                     .exponentOnly = exponentOnly};
    if (exponentOnly && readyFor(runtime) && codeBuilt(runtime)) {
        wanted_->runtimeDrawn = true;
        return apply(runtime);
    }
    if (!exponentOnly) readyFor(wanted); // queued; record() switches once compiled
    return false;
}

bool LiveRenderer::configure(const Settings& settings) {
    take(settings);
    return apply(settings);
}

bool LiveRenderer::fitsTargets(const LiveSettings& settings) const {
    if (!pass_ || !targets_ || targets_->spec.extent != settings.extent ||
        drawn_.live.readLinear != settings.readLinear)
        return false;
    const auto* caller = std::get_if<CallerImage>(&targets_->spec.destination);
    if (!caller) return false;
    const ::vk::Format drawn = caller->format;
    return drawn == settings.targetFormat ||
           (settings.eitherEncoding &&
            drawn == siblingFormat(settings.targetFormat, drawn_.live.output.gamma));
}

// `scene` under `output` in this renderer's images, from the settings last configured (drawn
// yet or not): a format of the kind, sRGB or UNORM, the output asks for.
LiveRenderer::Settings LiveRenderer::oneAway(const scene::Scene& scene,
                                             const scene::ResolvedOutput& output) const {
    const Settings& from = wanted_ ? wanted_->settings : drawn_;
    Settings next{.scene = scene, .live = from.live};
    next.live.output = output;
    next.live.targetFormat = siblingFormat(from.live.targetFormat, output.gamma);
    return next;
}

void LiveRenderer::prepare(const scene::Scene& scene, const scene::ResolvedOutput& output) {
    if (!pass_) return;
    const Settings next = oneAway(scene, output);
    if (const auto gamma = gammaVariantOf(context_, specOf(next)))
        resources_->gammaProgram(*gamma); // compiled here, not in the worker
    buildSpare(next);
}

LiveRenderer::Settings LiveRenderer::shotOf() const {
    Settings shot = wanted_ ? wanted_->settings : drawn_;
    shot.runtime = false;
    shot.live.readLinear = true;
    return shot;
}

bool LiveRenderer::prefetchShot() {
    if (!pass_) return false;
    const Settings shot = shotOf();
    // One that failed to compile is the screenshot's to report.
    return readyFor(shot, SceneResources::Urgency::Ahead) || failureOf(shot);
}

bool LiveRenderer::prepareShot() {
    const bool compiled = prefetchShot();
    if (!pass_ || !buildSpare(shotOf())) return false;
    const TargetSpec spec = specOf(shotOf());
    const auto written = [&](const std::unique_ptr<FrameTargets>& t) {
        return t->spec == spec && pagesWritten(*t);
    };
    return compiled && ((targets_ && written(targets_)) || std::ranges::any_of(spares_, written));
}

LiveRenderer::Settings LiveRenderer::aheadOf(const scene::Scene& scene,
                                             const scene::ResolvedOutput& output) {
    const Settings& from = wanted_ ? wanted_->settings : drawn_;
    const Settings next = oneAway(scene, output);
    // One variant for every shininess, not one per value.
    return sameUnderRuntime(next, from) ? withRuntime(next) : next;
}

void LiveRenderer::prefetch(const scene::Scene& scene, const scene::ResolvedOutput& output) {
    if (!pass_) return;
    constexpr auto Ahead = SceneResources::Urgency::Ahead;
    resources_->upload(output.textureDecode, mapReading(output));
    const Settings next = aheadOf(scene, output);
    readyFor(next, Ahead);
    // Other targets (a change of gamma mode): built ahead once their program is compiled.
    const TargetSpec spec = specOf(next);
    if (targets_ && spec.extent == targets_->spec.extent && spec != targets_->spec)
        spareFor_ = next;
}

void LiveRenderer::finish() {
    resources_->collect();
    if (failure_) throw *failure_; // the settings asked for cannot be drawn
    if (wanted_) {
        apply(wanted_->settings); // compiles here, or waits for the worker's compile
        wanted_.reset();
    }
    if (drawn_.runtime) {
        Settings exact = drawn_;
        exact.runtime = false;
        apply(exact);
    }
    resources_->collect();
}

// Takes the wanted settings once their pipelines are compiled: the specialized ones, or first
// the runtime exponent's while a shininess settles.
void LiveRenderer::advance() {
    resources_->collect();
    if (spareFor_ && buildSpare(*spareFor_)) spareFor_.reset();
    if (!wanted_) return;
    Wanted& w = *wanted_;
    ++w.frames;
    const bool settled =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - w.since).count() >=
        kSettleSeconds;
    // A shininess still moving is not compiled for: its value may be gone by the next frame.
    if (w.exponentOnly && !settled) {
        const Settings runtime = withRuntime(w.settings);
        if (!w.runtimeDrawn && readyFor(runtime) && codeBuilt(runtime)) {
            w.runtimeDrawn = true;
            apply(runtime);
            if (log_)
                log_("settings drawn with the runtime exponent after " + std::to_string(w.frames) +
                     " frames");
        }
        return;
    }
    // A compile they need failed: they are never drawn, and nothing waits for them any more.
    if (std::optional<Error> failed = failureOf(w.settings)) {
        failure_ = std::move(failed);
        wanted_.reset();
        return;
    }
    // Asked for while the compile runs: the code is built on another device meanwhile.
    const bool code = codeBuilt(w.settings);
    if (!readyFor(w.settings)) return;
    if (!waitedForCode(w.compiledAt) && !code) return;
    const int frames = w.frames;
    apply(w.settings);
    wanted_.reset();
    if (log_)
        log_("new settings drawn after " + std::to_string(frames) + " frames of the ones before" +
             (code ? "" : ", their code not built ahead"));
}

void LiveRenderer::record(const ::vk::raii::CommandBuffer& cmd, const scene::Scene& scene, int slot,
                          const ColorTarget& target, vk::ImageState after) {
    if (!pass_ || !targets_) throw std::logic_error("live renderer: record() before configure()");
    advance();
    const ::vk::Extent2D extent = targets_->spec.extent;
    // The materials and lights of the settings drawn (which may be the ones before the last
    // configure()), seen from the caller's camera.
    scene::Scene drawn = drawn_.scene;
    drawn.camera = scene.camera;
    pass_->update(inputs_, slot, drawn,
                  buildGpuScene(drawn, int(extent.width), int(extent.height)));
    // The caller's view is in the encoding of the last configure()'s settings: the ones still
    // drawn after a change of encoding draw into the sibling view until the new ones take over.
    ColorTarget into = target;
    if (target.siblingView && wanted_ &&
        wanted_->settings.live.targetFormat != drawn_.live.targetFormat)
        into.view = target.siblingView;
    const bool stamps = timing_ && bool(*timestamps_);
    // A screenshot's radiance read after this frame is not overwritten by it.
    targets_->renewLinearReadback(context_);
    if (targets_->linear) targets_->linearRowsWritten = extent.height;
    targets_->ownRowsWritten = extent.height;
    touchSparesAhead(cmd);
    recordFrame(cmd, *targets_, *pass_, inputs_, slot, CallerFrame{into, after},
                {.pool = stamps ? &timestamps_ : nullptr,
                 .first = std::uint32_t(slot) * kStampCount,
                 .copies = stamps ? &*stampCopies_ : nullptr});
    stamped_[std::size_t(slot)] = {.recorded = stamps, .gamma = bool(targets_->gamma)};
}

std::optional<PassTimes> LiveRenderer::gpuTimes(int slot) const {
    const Stamped& stamped = stamped_.at(std::size_t(slot));
    if (!stamped.recorded) return std::nullopt;
    // The frame copied its stamps into host memory; the caller has waited for its fence.
    const auto* stamps =
        static_cast<const std::uint64_t*>(stampCopies_->mapped) + std::size_t(slot) * kStampCount;
    auto ms = [&](Stamp a, Stamp b) { return stampClock_.ms(stamps[a], stamps[b]); };
    PassTimes times{.scene = ms(kStampStart, kStampScene),
                    .total = ms(kStampStart, kStampReadback)};
    if (stamped.gamma) times.gamma = ms(kStampScene, kStampGamma);
    return times;
}

bool LiveRenderer::sparesWritten() const {
    return std::ranges::all_of(spares_, [](const auto& t) { return pagesWritten(*t); });
}

// A spare's images and radiance readback are new memory: in a virtual machine each page's first
// write faults, tens of milliseconds at 1280x720 (docs/performance.md), which would otherwise
// fall in the frame of the key that swaps the spare in. Each frame writes a band of one spare's
// rows, before its own passes, until every page is written.
void LiveRenderer::touchSparesAhead(const ::vk::raii::CommandBuffer& cmd) {
    const auto band = [](std::uint32_t height, std::uint32_t written) {
        return std::min((height + kBands - 1) / kBands, height - written);
    };
    for (const std::unique_ptr<FrameTargets>& t : spares_) {
        const std::uint32_t height = t->spec.extent.height;
        if ((t->display || t->depth) && t->ownRowsWritten < height) {
            const std::uint32_t rows = band(height, t->ownRowsWritten);
            touchOwn(cmd, *t, t->ownRowsWritten, rows);
            t->ownRowsWritten += rows;
            return;
        }
        if (t->linear && t->linearRowsWritten < height) {
            const std::uint32_t rows = band(height, t->linearRowsWritten);
            touchRadiance(cmd, *t, t->linearRowsWritten, rows);
            t->linearRowsWritten += rows;
            return;
        }
    }
}

LinearReadback LiveRenderer::linear() const {
    return targets_ ? linearReadback(*targets_) : LinearReadback{};
}

} // namespace halfway::render
