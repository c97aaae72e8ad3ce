#version 460
// The uber baseline's vertices (`--shader uber`): camera-relative positions and texture
// coordinates, as LearnOpenGL's vertex shaders pass FragPos and TexCoords.
#extension GL_GOOGLE_include_directive : require
#include "gpu_layout.h"

layout(set = HW_SET_FRAME, binding = HW_BINDING_FRAME, std140) uniform Frame { GpuUberFrame frame; };
layout(set = HW_SET_FRAME, binding = HW_BINDING_OBJECTS, std430) readonly buffer Objects {
    GpuObject objects[];
};

layout(location = 0) out vec3 outPosition; // camera-relative
layout(location = 1) out vec2 outUv;

void main() {
    vec3 position = objects[gl_InstanceIndex].polygon[gl_VertexIndex].xyz;
    outPosition = position;
    outUv = objects[gl_InstanceIndex].polygonPlane[gl_VertexIndex].zw;
    gl_Position = frame.viewProjection * vec4(position, 1.0);
}
