// The window's single view: the controls' settings drawn whole by one live renderer, which
// compiles ahead what a key one press away needs.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "app/window/cache_warmer.h"
#include "app/window/window_view.h"
#include "render/live_renderer.h"
#include "vk/context.h"

namespace halfway::app {

class SingleView final : public WindowView {
  public:
    // Builds the scene resources (textures, the pipelines' worker) for the controls' scene.
    // `warmer`, when set, is handed what one press away needs, as it is queued, and builds the
    // code of new settings before the frames draw them.
    SingleView(const vk::Context& context, const Controls& controls, int framesInFlight,
               CacheWarmer* warmer, ViewLog log);

    // The scene resources every view draws over: a texture is uploaded and a variant compiled
    // once for all of them.
    const std::shared_ptr<render::SceneResources>& resources() const {
        return renderer_->sharedResources();
    }
    // Whether the frames draw the controls' settings and what one press away needs is queued:
    // the view has nothing left to do for them.
    bool settled() const { return configured_ && !prefetchFrom_ && renderer_->current(); }

    Reaction key(const KeyPress& press, Controls& controls) override {
        return controls.apply(press);
    }
    bool oneSetting() const override { return true; }
    // Back from another view, whose keys changed the controls without a rebuild of this one.
    void enter(const Controls& /*controls*/) override { configured_ = false; }
    // A new shader's renderer; the settings configured when they changed; the neighbours' compiles
    // queued two frames after, and a screenshot's targets built once they have stayed the same;
    // for a screenshot, the settings asked for compiled now.
    void prepare(const Controls& controls, const ViewFrame& frame) override;
    void record(const ::vk::raii::CommandBuffer& cmd, const render::ColorTarget& target,
                vk::ImageState after, int slot, const Controls& controls) override;
    std::string title(const Controls& controls, double frameMs) const override {
        return controls.title(frameMs);
    }
    // The shading the frames draw with now (a new one is drawn once its pipelines are compiled
    // and their code is built).
    const render::ShadingChoice& drawing() const { return renderer_->shadingChoice(); }
    // How long the last new shading waited for the warmer to build its code, from when its
    // pipelines were compiled to its first frame's switch.
    double codeWaitMs() const { return codeWaitMs_; }
    bool buildingShading() const override { return switching_; }
    // Whether `shading`'s pipelines failed to compile: the frames keep the shading before.
    bool failed(const render::ShadingChoice& shading) const { return failed_ == shading; }
    std::optional<render::PassTimes> gpuTimes(int slot) const override {
        return renderer_->gpuTimes(slot);
    }
    void setTiming(bool on) override { renderer_->setTiming(on); }
    render::LinearReadback linear() const override { return renderer_->linear(); }

  private:
    // Another shading (the uber baseline, the specialized variants, a learner's shader saved
    // again) is another renderer over the same scene resources. It is built beside this one,
    // whose frames go on while the worker compiles its pipelines and the warmer builds their
    // code; the frame after both switches to it, with this one's targets, and this one is
    // destroyed once the frames in flight are done with it. A screenshot's frame waits for the
    // compiles, not for the code.
    void switchShading(const Controls& controls, const ViewFrame& frame);
    // New settings of `renderer` are drawn once the warmer has built their code
    // (LiveRenderer::setCodeReady), and so is a new shading's first frame.
    void waitForCode(render::LiveRenderer& renderer);
    // The renderer takes the controls' settings for the presenter's images, without waiting
    // for their pipelines unless the frame is a screenshot's.
    void configure(const Controls& controls, const ViewFrame& frame);
    // Compute's targets and pass, built beside the first frame's, which builds targets anyway:
    // its first dispatch never falls in a frame after a key.
    void prepareCompute(const Controls& controls);
    // What one press away needs, queued once the configured settings are drawn and a frame
    // after: the switch's frames do not share the cores with those compiles.
    void prefetchNeighbours(const Controls& controls, int frame);
    // What a screenshot (P) of the settings draws with: its pipelines queued with the
    // neighbours' (before them), its targets built once the settings have stayed the same for
    // kShotAheadFrames (and asked for every frame until all of it is ready): its frame then
    // swaps targets and compiles nothing.
    void prepareShot(int frame);
    static constexpr int kShotAheadFrames = 15;

    const vk::Context& context_;
    int framesInFlight_;
    CacheWarmer* warmer_;
    ViewLog log_;
    std::unique_ptr<render::LiveRenderer> renderer_;
    std::unique_ptr<render::LiveRenderer> next_;  // a new shading's, until its pipelines are ready
    std::optional<render::ShadingChoice> failed_; // a shading whose pipelines did not compile
    double codeWaitMs_ = 0; // how long the last switch waited for the code (codeWaitMs())
    struct Retired {
        std::unique_ptr<render::LiveRenderer> renderer;
        int until = 0; // the frame from which no frame in flight uses it
    };
    std::vector<Retired> retired_;
    // What the renderer was last configured for.
    bool configured_ = false, configuredLinear_ = false;
    ::vk::Format configuredFormat_ = ::vk::Format::eUndefined;
    ::vk::Extent2D configuredExtent_{};
    std::optional<int> prefetchFrom_, shotFrom_;
    bool computePrepared_ = false;
    bool switched_ = false; // a new shading drawn: compute's targets wait for the neighbours
    std::optional<int> codeReadyAt_; // the frame the new shading's code was found built
    bool switching_ = false; // the last prepare() kept the shading before: the new one is built
};

} // namespace halfway::app
