#version 460
// halfway bench's yardstick: the plainest storage-buffer copy of the bytes the gamma pass moves
// (8 B read, an rgba16f texel, and 4 B written, a packed RGBA8 code, per pixel), so the gamma
// pass's time can be read against what the memory alone costs.

// 1024-wide groups, four pixels an invocation, each a group-width apart so that neighbouring
// invocations touch neighbouring words (coalesced on GPUs, sequential on CPU drivers).
layout(local_size_x = 1024) in;

layout(set = 0, binding = 0, std430) readonly buffer Source { uvec2 source[]; };
layout(set = 0, binding = 1, std430) writeonly buffer Destination { uint destination[]; };
layout(push_constant) uniform Params {
    uint pixels;
} params;

void main() {
    uint base = gl_WorkGroupID.x * 4096u + gl_LocalInvocationID.x;
    for (uint k = 0u; k < 4u; ++k) {
        uint p = base + k * 1024u;
        if (p < params.pixels) {
            // Both words are used, so no compiler may drop half of the read.
            uvec2 v = source[p];
            destination[p] = v.x ^ v.y;
        }
    }
}
