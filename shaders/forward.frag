#version 460
// The forward pass's shading: contract §3 per pixel through shading.h, variants chosen by
// specialization constants so each pipeline carries only the work its objects need.
#extension GL_GOOGLE_include_directive : require
#include "gpu_layout.h"

layout(constant_id = HW_SPEC_SPECULAR_MODEL) const int kModel = 1;
layout(constant_id = HW_SPEC_LIGHT_COUNT) const int kLightCount = 1;
layout(constant_id = HW_SPEC_ATTENUATION) const int kAttenuation = 2;
layout(constant_id = HW_SPEC_ENCODE) const int kEncode = 0;
layout(constant_id = HW_SPEC_TRANSFER) const int kTransfer = 0;
layout(constant_id = HW_SPEC_TEXTURE) const int kTexture = 0;
layout(constant_id = HW_SPEC_WRITE_LINEAR) const bool kWriteLinear = false;
layout(constant_id = HW_SPEC_EXPONENT) const int kExponent = 0;

layout(set = HW_SET_FRAME, binding = HW_BINDING_FRAME, std140) uniform Frame { GpuFrame frame; };
layout(set = HW_SET_FRAME, binding = HW_BINDING_OBJECTS, std430) readonly buffer Objects {
    GpuObject objects[];
};
layout(set = HW_SET_TEXTURE, binding = HW_BINDING_TEXTURE) uniform sampler2D albedoTexture;

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec2 inUv;
layout(location = 2) flat in int inObject;
layout(location = 3) in vec3 inLocal;

layout(location = 0) out vec4 outDisplay; // what the display attachment stores (§4)
layout(location = 1) out vec4 outLinear;  // float32 radiance, for --exr

void main() {
    // Members are read from the buffer where they are used: a copy of the whole GpuObject
    // (1.5 KiB) into a local made lavapipe compile a 64-light variant 6× slower.
    vec3 albedo = objects[inObject].albedo.rgb;
    if (kTexture != kTextureNone) {
        vec3 texel = texture(albedoTexture, inUv).rgb;
        if (kTexture == kTextureShaderDecode)
            texel = pow(texel, vec3(kShaderDecodeGamma));
        albedo *= texel;
    }
    vec3 N = objects[inObject].normal.xyz;
    vec3 V = normalize(-inPosition);
    vec4 specular = objects[inObject].specular; // rgb: colour, w: shininess
    vec3 specularColor = objects[inObject].params.z > 0.5 ? albedo : specular.rgb;

    vec3 radiance = objects[inObject].albedo.w * albedo;
    for (int i = 0; i < kLightCount; ++i) {
        vec4 light = objects[inObject].lights[i]; // xyz: relative to the shading origin, w: height
        radiance += lightRadiance(kModel, kAttenuation, N, V, light.xyz - inLocal, light.w,
                                  frame.lightColors[i].rgb, albedo, specularColor, specular.w,
                                  kExponent, frame.params.x, frame.params.z);
    }

    if (kWriteLinear)
        outLinear = vec4(radiance, 1.0);
    vec3 display = radiance;
    if (kEncode == kEncodeShader) {
        float g = frame.params.y;
        display = vec3(encodeTransfer(kTransfer, radiance.r, g), encodeTransfer(kTransfer, radiance.g, g),
                       encodeTransfer(kTransfer, radiance.b, g));
    }
    outDisplay = vec4(display, 1.0);
}
