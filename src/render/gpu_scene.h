// The scene as the GPU reads it: camera-relative float data computed in double (no Vulkan here).
#pragma once

#include <vector>

#include "gpu_layout.h"
#include "scene/scene.h"

namespace halfway::render {

struct GpuScene {
    gpu::GpuFrame frame{};
    // World → view (glm::lookAt's) and view → clip, as a learner's shader takes them; the
    // frame's viewProjection is their product without the camera's translation.
    glm::dmat4 view{1.0}, projection{1.0};
    std::vector<gpu::GpuObject> objects; // one per scene object, in scene order
    std::vector<int> visible;            // objects facing the camera and in view, in scene order
    std::vector<int> vertexCount;        // per object: its clipped polygon's corners (0: unseen)
};

// Camera-relative world → clip for a W×H image: glm::lookAt's frame, Vulkan's y-down clip
// space and reversed depth (near → 1, far → 0) so that depth keeps float precision at
// far/near up to 1e10.
glm::dmat4 viewProjection(const scene::Camera& camera, int width, int height);

GpuScene buildGpuScene(const scene::Scene& scene, int width, int height);

} // namespace halfway::render
