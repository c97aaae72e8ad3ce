#version 460
// The gamma post-process: the scene pass's linear image → 8-bit display codes, exact transfer
// curve, round to nearest. Output is a storage buffer of packed RGBA8, not an sRGB storage
// image: sRGB formats cannot be storage images on lavapipe (nor on most drivers), and a buffer
// the host maps directly needs no readback copy.
// The intermediate is read as raw bits through an integer view: a half or a byte has few
// enough values that its code comes from a table the CPU computed with the reference's own
// encode, and lavapipe's float fetch (conversion, clamps) and pow are the pass's largest costs
// (docs/performance.md). A float32 intermediate keeps the curve.
#extension GL_GOOGLE_include_directive : require
#include "shading.h"

layout(local_size_x_id = HW_SPEC_GAMMA_GROUP_X, local_size_y_id = HW_SPEC_GAMMA_GROUP_Y) in;
layout(constant_id = HW_SPEC_GAMMA_TRANSFER) const int kTransfer = 0;
layout(constant_id = HW_SPEC_GAMMA_BGRA) const bool kBgra = false;
layout(constant_id = HW_SPEC_GAMMA_READ) const int kRead = HW_GAMMA_READ_HALF;

layout(set = 0, binding = HW_BINDING_GAMMA_LINEAR) uniform usampler2D linearBits;
layout(set = 0, binding = HW_BINDING_GAMMA_CODES, std430) writeonly buffer Codes { uint codes[]; };
// A texel buffer, not a storage buffer: lavapipe gathers its texels, where a storage-buffer
// load at a varying index is a branch per lane.
layout(set = 0, binding = HW_BINDING_GAMMA_TABLE) uniform usamplerBuffer codeTable;
layout(push_constant) uniform Params {
    uvec2 size;
    float gammaValue;
} params;

uint tableCode(uint index) {
    return texelFetch(codeTable, int(index)).r;
}

// Sign bit set (negative, −0, −NaN) or NaN: 0, as saturateDisplay makes them; above 1.0, up to
// +Inf: 1.0's code.
uint halfCode(uint bits) {
    uint code = tableCode(min(bits, uint(HW_GAMMA_HALF_ONE)));
    return bits <= uint(HW_GAMMA_HALF_INF) ? code : 0u;
}

// saturateDisplay inside encodeTransfer maps NaN to 0 and +Inf to 1 before the curve.
uint floatCode(uint bits) {
    return uint(encodeTransfer(kTransfer, uintBitsToFloat(bits), params.gammaValue) * 255.0 + 0.5);
}

uint channelCode(uint bits) {
    if (kRead == HW_GAMMA_READ_HALF)
        return halfCode(bits);
    if (kRead == HW_GAMMA_READ_UNORM8)
        return tableCode(bits);
    return floatCode(bits);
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
            uvec3 c = texelFetch(linearBits, ivec2(x, y), 0).rgb;
            if (kBgra)
                c = c.bgr;
            codes[y * params.size.x + x] = channelCode(c.r) | (channelCode(c.g) << 8) |
                                           (channelCode(c.b) << 16) | (255u << 24);
        }
    }
}
