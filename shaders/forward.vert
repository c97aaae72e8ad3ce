#version 460
// The forward pass's vertices: each quad's four corners from its GpuObject, no vertex buffer.
#extension GL_GOOGLE_include_directive : require
#include "gpu_layout.h"

layout(set = HW_SET_FRAME, binding = HW_BINDING_FRAME, std140) uniform Frame { GpuFrame frame; };
layout(set = HW_SET_FRAME, binding = HW_BINDING_OBJECTS, std430) readonly buffer Objects {
    GpuObject objects[];
};

layout(location = 0) out vec3 outPosition; // camera-relative
layout(location = 1) out vec2 outUv;
layout(location = 2) flat out int outObject;

void main() {
    // Triangle strip (−1,−1), (1,−1), (−1,1), (1,1) in the quad's (t, n × t) frame: counter-
    // clockwise seen from the front.
    vec2 corner = vec2((gl_VertexIndex & 1) != 0 ? 1.0 : -1.0, (gl_VertexIndex & 2) != 0 ? 1.0 : -1.0);
    GpuObject object = objects[gl_InstanceIndex];
    vec3 position = object.center.xyz + corner.x * object.axisU.xyz + corner.y * object.axisV.xyz;
    outPosition = position;
    outUv = (corner * 0.5 + 0.5) * object.params.xy;
    outObject = gl_InstanceIndex;
    gl_Position = frame.viewProjection * vec4(position, 1.0);
}
