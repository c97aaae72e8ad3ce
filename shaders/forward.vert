#version 460
// The forward pass's vertices: each quad's frustum-clipped corners from its GpuObject, no
// vertex buffer. Everything per object reaches the fragment shader as flat varyings.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "gpu_layout.h"

layout(constant_id = HW_SPEC_LIGHT_COUNT) const int kLightCount = 1;

layout(set = HW_SET_FRAME, binding = HW_BINDING_FRAME, std140) uniform Frame { GpuFrame frame; };
layout(set = HW_SET_FRAME, binding = HW_BINDING_OBJECTS, std430) readonly buffer Objects {
    GpuObject objects[];
};

layout(location = 0) out vec4 outPlane;          // xy: P in the quad's frame, zw: uv
layout(location = 1) flat out vec4 outAlbedo;    // rgb, w: ambient
layout(location = 2) flat out vec4 outSpecular;  // rgb, w: shininess
layout(location = 3) flat out vec4 outCamera;    // xyz: camera in the quad's frame, w: normal
                                                 // map strength
layout(location = 4) flat out vec4 outLights[HW_VARYING_LIGHT_VECS]; // six floats a light

void main() {
    // The CPU clipped the quad to the frustum and ordered its corners as a triangle strip
    // (counter-clockwise seen from the front); gl_VertexIndex walks them.
    const int k = gl_InstanceIndex;
    outPlane = objects[k].polygonPlane[gl_VertexIndex];
    outAlbedo = objects[k].albedo;
    outSpecular = objects[k].specular;
    outCamera = objects[k].camera;
    [[unroll]] for (int i = 0; i < min(kLightCount, HW_VARYING_LIGHTS); ++i) {
        vec3 light = objects[k].lights[i].xyz;
        vec3 color = frame.lightColors[i].rgb;
        float data[6] = float[6](light.x, light.y, light.z, color.r, color.g, color.b);
        for (int c = 0; c < 6; ++c)
            outLights[(6 * i + c) / 4][(6 * i + c) % 4] = data[c];
    }
    gl_Position = frame.viewProjection * vec4(objects[k].polygon[gl_VertexIndex].xyz, 1.0);
}
