// The GPU data layouts shared by the shaders and the C++ renderer: vec4/mat4 members only, so
// std140 and std430 place them exactly as C++ does (checked by static_assert below).
#ifndef HALFWAY_GPU_LAYOUT_H
#define HALFWAY_GPU_LAYOUT_H

#include "shading.h"

#ifdef __cplusplus
#include <glm/glm.hpp>
namespace halfway::gpu {
using vec4 = glm::vec4;
using ivec4 = glm::ivec4;
using mat4 = glm::mat4;
#endif

// Per frame, read by the vertex shader (and by the fragment shader only for the colours of
// lights past HW_VARYING_LIGHTS). Computed in double on the CPU, rewritten whenever the camera moves.
struct GpuFrame {
    mat4 viewProjection; // camera-relative world → clip (Vulkan depth 0..1, y down)
    vec4 lightColors[HW_MAX_LIGHTS]; // rgb linear
};

// One per quad, per frame; the draw's firstInstance indexes it. The vertex shader hands the
// fragment shader everything as varyings: a fragment shader's buffer loads are per-lane loops
// on a CPU rasterizer, its varyings are not (docs/performance.md).
//
// Shading happens in the quad's own frame: x along its tangent, y along n × t, z along n, so
// N = (0, 0, 1). The frame's origin lies in the plane, at the quad's centre or at the foot of
// the camera, whichever its visible part lies closer to: a vector light − P is then formed from
// two small floats, not two large ones (a tiny quad lit from 1e-3 and seen from 0.4 keeps 400×
// more precision), and P's height is exactly 0.
struct GpuObject {
    vec4 albedo;   // rgb: albedo, w: ambient
    vec4 specular; // rgb: specular colour, w: shininess
    vec4 camera;   // xyz: the camera in the quad's frame (z its height, > 0), w: normal_strength
    vec4 lights[HW_MAX_LIGHTS]; // xy: light i in the quad's frame, z: its height over the plane
    // The quad clipped to the view frustum in double on the CPU (a huge quad seen from a tiny
    // near distance would otherwise reach the rasterizer's clipper in float and lose pixels):
    // up to HW_MAX_POLYGON vertices in triangle-strip order, camera-relative (xyz), and in the
    // quad's frame (xy) with their texture coordinates (zw).
    vec4 polygon[HW_MAX_POLYGON];
    vec4 polygonPlane[HW_MAX_POLYGON];
    // Up to a multiple of HW_MAX_UNIFORM_OFFSET_ALIGNMENT: the fragment shader binds its draw's
    // object as a uniform block at offset k · sizeof(GpuObject).
    vec4 padding[9];
};

// The uber baseline (`--shader uber`, uber.vert/uber.frag): one module for every setting, the
// way LearnOpenGL writes it. Its frame block holds the switches and the lights (camera-relative
// positions) as runtime values; each draw pushes its object's material.
struct GpuUberFrame {
    mat4 viewProjection;
    vec4 lightPositions[HW_MAX_LIGHTS]; // xyz camera-relative
    vec4 lightColors[HW_MAX_LIGHTS];    // rgb linear
    ivec4 switches; // x: attenuation, y: encode, z: transfer, w: light count (kAttenuation* ...)
    vec4 params;    // x: min_light_distance², y: 1/min_light_distance, z: gamma value
};

// Push constants of one uber draw.
struct GpuUberObject {
    vec4 normal;   // xyz: unit n, w: n·centre (camera-relative)
    vec4 albedo;   // rgb, w: ambient
    vec4 specular; // rgb, w: shininess
    ivec4 modes;   // x: specular model, y: texture mode, z: 1 when the specular colour is the albedo
};

#ifdef __cplusplus
static_assert(sizeof(GpuUberFrame) == 64 + 32 * HW_MAX_LIGHTS + 32);
static_assert(sizeof(GpuUberObject) == 64);
static_assert(sizeof(GpuFrame) == 64 + 16 * HW_MAX_LIGHTS);
static_assert(sizeof(GpuObject) == 3 * 16 + 16 * HW_MAX_LIGHTS + 2 * 16 * HW_MAX_POLYGON + 9 * 16);
static_assert(sizeof(GpuObject) % HW_MAX_UNIFORM_OFFSET_ALIGNMENT == 0);
static_assert(HW_VARYING_LIGHT_VECS * 4 >= HW_VARYING_LIGHTS * 6);
} // namespace halfway::gpu
#endif

#endif
