#version 460
// The uber baseline (`--shader uber`): one fragment module for every setting, its switches
// runtime values in a uniform block and push constants, the lights a uniform array, the loop
// bound a uniform and the exponent through pow — the way LearnOpenGL and most samples write it.
// It shades through the same shading.h as forward.frag, so its images are the same up to float
// rounding; what it measures is what specialization saves.
#extension GL_GOOGLE_include_directive : require
#include "gpu_layout.h"

// The one constant: whether the pipeline has the --exr attachment at location 1 at all.
layout(constant_id = HW_SPEC_WRITE_LINEAR) const bool kWriteLinear = false;

layout(set = HW_SET_FRAME, binding = HW_BINDING_FRAME, std140) uniform Frame { GpuUberFrame frame; };
layout(set = HW_SET_TEXTURE, binding = HW_BINDING_TEXTURE) uniform sampler2D albedoTexture;
layout(push_constant, std430) uniform Object { GpuUberObject object; };

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec2 inUv;

layout(location = 0) out vec4 outDisplay;
layout(location = 1) out vec4 outLinear;

void main() {
    vec3 albedo = object.albedo.rgb;
    int textureMode = object.modes.y;
    if (textureMode != kTextureNone) {
        vec3 texel = texture(albedoTexture, inUv).rgb;
        albedo *= decodeTexel(textureMode, texel);
    }
    vec3 N = object.normal.xyz;
    vec3 V = normalize(-inPosition);
    vec3 specularColor = object.modes.z != 0 ? albedo : object.specular.rgb;

    // The switches are read once, before the loop: llvmpipe does not hoist loads out of a loop
    // it cannot unroll, and a fragment shader's uniform load is a gather per lane.
    int model = object.modes.x;
    int attenuation = frame.switches.x;
    int lightCount = frame.switches.w;
    float planeOffset = object.normal.w;
    float shininess = object.specular.w;
    float minDistance2 = frame.params.x;
    float invMinDistance = frame.params.y;
    // The exit test comes last: llvmpipe leaves a loop only at the end of an iteration in which
    // no lane is left, so a for loop's test at the top runs the whole body once more after the
    // last light (docs/performance.md). The `if` is for a scene without lights.
    vec3 diffuseSum = vec3(0.0), specularSum = vec3(0.0);
    int i = 0;
    do {
        vec3 light = frame.lightPositions[i].xyz;
        float height = dot(N, light) - planeOffset;
        if (i < lightCount) {
            LightFactors f = lightFactors(model, attenuation, N, V, light - inPosition, height,
                                          shininess, 0, minDistance2, invMinDistance);
            diffuseSum += frame.lightColors[i].rgb * f.diffuse;
            specularSum += frame.lightColors[i].rgb * f.specular;
        }
    } while (++i < lightCount);
    vec3 radiance = surfaceRadiance(object.albedo.w, albedo, specularColor, diffuseSum, specularSum);

    if (kWriteLinear)
        outLinear = vec4(radiance, 1.0);
    vec3 display = radiance;
    if (frame.switches.y == kEncodeShader) {
        int transfer = frame.switches.z;
        float g = frame.params.z;
        display = vec3(encodeTransfer(transfer, radiance.r, g), encodeTransfer(transfer, radiance.g, g),
                       encodeTransfer(transfer, radiance.b, g));
    }
    outDisplay = vec4(display, 1.0);
}
