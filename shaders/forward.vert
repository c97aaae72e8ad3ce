#version 460
// The forward pass's vertices: each quad's frustum-clipped corners from its GpuObject, no
// vertex buffer.
#extension GL_GOOGLE_include_directive : require
#include "gpu_layout.h"

layout(set = HW_SET_FRAME, binding = HW_BINDING_FRAME, std140) uniform Frame { GpuFrame frame; };
layout(set = HW_SET_FRAME, binding = HW_BINDING_OBJECTS, std430) readonly buffer Objects {
    GpuObject objects[];
};

layout(location = 0) out vec3 outPosition; // camera-relative
layout(location = 1) out vec2 outUv;
layout(location = 2) flat out int outObject;
layout(location = 3) out vec3 outLocal; // relative to the object's shading origin

void main() {
    // The CPU clipped the quad to the frustum and ordered its corners as a triangle strip
    // (counter-clockwise seen from the front); gl_VertexIndex walks them.
    // Members read where used: no copy of the whole GpuObject (see forward.frag).
    vec3 position = objects[gl_InstanceIndex].polygon[gl_VertexIndex].xyz;
    vec4 uvPair = objects[gl_InstanceIndex].polygonUv[gl_VertexIndex / 2];
    outPosition = position;
    outLocal = objects[gl_InstanceIndex].polygonLocal[gl_VertexIndex].xyz;
    outUv = (gl_VertexIndex % 2) == 0 ? uvPair.xy : uvPair.zw;
    outObject = gl_InstanceIndex;
    gl_Position = frame.viewProjection * vec4(position, 1.0);
}
