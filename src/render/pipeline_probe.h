// Each pipeline variant created on the device and run once at 1×1, for `halfway validate
// --variants`: drivers such as lavapipe compile a pipeline's code only at its first use.
#pragma once

#include <memory>

#include "render/pipeline_interface.h"
#include "scene/settings.h"
#include "shader/spirv.h"
#include "vk/context.h"

namespace halfway::render {

class PipelineProbe {
  public:
    // `vertex`: the forward.vert every forward variant is drawn with.
    PipelineProbe(const vk::Context& context, const shader::Words& vertex);
    ~PipelineProbe();

    // A forward pipeline of the vertex module and this (specialized) fragment module, drawn
    // over one pixel, with the float32 attachment when `writeLinear`. Throws on failure.
    // `shader`: whose fragment module it is (an uber.frag is drawn with uber.vert and the uber
    // baseline's layout and push constants).
    void drawForward(const shader::Words& fragment, bool writeLinear,
                     scene::ShaderKind shader = scene::ShaderKind::Specialized);

    // A compute pipeline of the slot's layout and this module, dispatched once with zero push
    // constants. Throws on failure.
    void dispatch(const ModuleSlot& slot, const shader::Words& compute);

  private:
    struct Resources;
    const vk::Context& context_;
    std::unique_ptr<Resources> resources_;
};

} // namespace halfway::render
