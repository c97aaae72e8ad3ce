#version 460
// The gamma post-process: the scene pass's linear float image → 8-bit display codes, exact
// transfer curve, round to nearest. Output is a storage buffer of packed RGBA8, not an sRGB
// storage image: sRGB formats cannot be storage images on lavapipe (nor on most drivers), and a
// buffer the host maps directly needs no readback copy.
// Measured on lavapipe at 1920×1080 (docs/performance.md): four pixels an invocation in 64×4
// groups is 3–4% faster than one in 16×16 (fewer invocations and workgroup coroutines); a
// storage-buffer copy of the attachment read as words and a uniform texel buffer were not faster.
#extension GL_GOOGLE_include_directive : require
#include "shading.h"

layout(local_size_x_id = HW_SPEC_GAMMA_GROUP_X, local_size_y_id = HW_SPEC_GAMMA_GROUP_Y) in;
layout(constant_id = HW_SPEC_GAMMA_TRANSFER) const int kTransfer = 0;
layout(constant_id = HW_SPEC_GAMMA_BGRA) const bool kBgra = false;

layout(set = 0, binding = HW_BINDING_GAMMA_LINEAR) uniform sampler2D linearImage;
layout(set = 0, binding = HW_BINDING_GAMMA_CODES, std430) writeonly buffer Codes { uint codes[]; };
layout(push_constant) uniform Params {
    uvec2 size;
    float gammaValue;
} params;

// saturateDisplay inside encodeTransfer maps NaN to 0 and +Inf to 1 before the curve, so no
// driver's NaN conversion (lavapipe's imageStore makes NaN 255) can reach the output.
uint code(float x) {
    return uint(encodeTransfer(kTransfer, x, params.gammaValue) * 255.0 + 0.5);
}

void main() {
    // HW_GAMMA_PIXELS_PER_INVOCATION pixels of one row, a group width apart, so that neighbouring
    // invocations write neighbouring words: fewer invocations and workgroups (each a coroutine
    // on lavapipe) for the same pixels.
    uint y = gl_GlobalInvocationID.y;
    if (y >= params.size.y)
        return;
    uint groupWidth = gl_WorkGroupSize.x;
    uint x0 = gl_WorkGroupID.x * groupWidth * HW_GAMMA_PIXELS_PER_INVOCATION + gl_LocalInvocationID.x;
    for (uint k = 0u; k < HW_GAMMA_PIXELS_PER_INVOCATION; ++k) {
        uint x = x0 + k * groupWidth;
        if (x < params.size.x) {
            vec3 c = texelFetch(linearImage, ivec2(x, y), 0).rgb;
            if (kBgra)
                c = c.bgr;
            codes[y * params.size.x + x] =
                code(c.r) | (code(c.g) << 8) | (code(c.b) << 16) | (255u << 24);
        }
    }
}
