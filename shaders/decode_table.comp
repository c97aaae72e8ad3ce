#version 460
// Reads back how the device decodes each 8-bit sRGB code (texelFetch of a 256×1
// R8G8B8A8_SRGB image), so comparisons with the reference use the device's own decode.
layout(local_size_x = 256) in;

layout(set = 0, binding = 0) uniform sampler2D codes;
layout(set = 0, binding = 1, std430) writeonly buffer Decoded { float decoded[256]; };

void main() {
    uint code = gl_LocalInvocationID.x;
    decoded[code] = texelFetch(codes, ivec2(code, 0), 0).r;
}
