// The GPU data layouts shared by the shaders and the C++ renderer: vec4/mat4 members only, so
// std140 and std430 place them exactly as C++ does (checked by static_assert below).
#ifndef HALFWAY_GPU_LAYOUT_H
#define HALFWAY_GPU_LAYOUT_H

#include "shading.h"

#ifdef __cplusplus
#include <glm/glm.hpp>
namespace halfway::gpu {
using vec4 = glm::vec4;
using mat4 = glm::mat4;
#endif

// Positions are relative to the camera or to the object (computed in double on the CPU), so a
// scene far from the origin keeps float precision.

// Uniform block, one per frame.
struct GpuFrame {
    mat4 viewProjection; // camera-relative world → clip (Vulkan depth 0..1, y down)
    vec4 background;     // rgb linear
    vec4 params;         // x: min_light_distance, y: gamma_value (power transfer), z: 1/x
    vec4 lightColors[HW_MAX_LIGHTS]; // rgb linear
};

// Storage buffer entry, one per quad; the draw's firstInstance indexes it.
struct GpuObject {
    vec4 center;   // xyz camera-relative
    vec4 axisU;    // xyz: tangent · size.x / 2
    vec4 axisV;    // xyz: (n × t) · size.y / 2
    vec4 normal;   // xyz: unit n
    vec4 albedo;   // rgb: albedo, w: ambient
    vec4 specular; // rgb: specular colour (or albedo when w of params is 1), w: shininess
    vec4 params;   // xy: uv_repeat, z: 1 when the specular is tinted by the albedo
    // Light i: xyz its position relative to the object's shading origin, w its height over
    // the plane. The origin is the camera or the quad's centre, whichever its visible part lies
    // closer to: a light vector light − P is then formed from two small floats, not two large
    // ones (a tiny quad lit from 1e-3 and seen from 0.4 keeps 400× more precision).
    vec4 lights[HW_MAX_LIGHTS];
    // The quad clipped to the view frustum in double on the CPU (a huge quad seen from a tiny
    // near distance would otherwise reach the rasterizer's clipper in float and lose pixels):
    // up to HW_MAX_POLYGON vertices in triangle-strip order, camera-relative (xyz) and relative
    // to the shading origin (xyz), and their texture coordinates, two a vec4.
    vec4 polygon[HW_MAX_POLYGON];
    vec4 polygonLocal[HW_MAX_POLYGON];
    vec4 polygonUv[HW_MAX_POLYGON / 2];
};

#ifdef __cplusplus
static_assert(sizeof(GpuFrame) == 64 + 16 + 16 + 16 * HW_MAX_LIGHTS);
static_assert(sizeof(GpuObject) ==
              7 * 16 + 16 * HW_MAX_LIGHTS + 2 * 16 * HW_MAX_POLYGON + 8 * HW_MAX_POLYGON);
} // namespace halfway::gpu
#endif

#endif
