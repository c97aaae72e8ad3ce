#version 460
// The forward pass's shading: docs/shading.md per pixel through shading.h, in each quad's own frame
// (N = (0, 0, 1)), variants chosen by specialization constants so each pipeline carries only
// the work its objects need. Per-object data arrives as flat varyings: no buffer is read for
// the first HW_VARYING_LIGHTS lights.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "gpu_layout.h"

layout(constant_id = HW_SPEC_SPECULAR_MODEL) const int kModel = 1;
layout(constant_id = HW_SPEC_LIGHT_COUNT) const int kLightCount = 1;
layout(constant_id = HW_SPEC_ATTENUATION) const int kAttenuation = 2;
layout(constant_id = HW_SPEC_ENCODE) const int kEncode = 0;
layout(constant_id = HW_SPEC_TRANSFER) const int kTransfer = 0;
layout(constant_id = HW_SPEC_TEXTURE) const int kTexture = 0;
layout(constant_id = HW_SPEC_WRITE_LINEAR) const bool kWriteLinear = false;
layout(constant_id = HW_SPEC_EXPONENT) const int kExponent = 0;
layout(constant_id = HW_SPEC_SPECULAR_ALBEDO) const bool kSpecularAlbedo = false;
layout(constant_id = HW_SPEC_MIN_DISTANCE2) const float kMinDistance2 = 1e-4;
layout(constant_id = HW_SPEC_INV_MIN_DISTANCE) const float kInvMinDistance = 100.0;
layout(constant_id = HW_SPEC_GAMMA_VALUE) const float kGammaValue = 2.2;
layout(constant_id = HW_SPEC_GREY_LIGHTS) const bool kGreyLights = false;

layout(set = HW_SET_FRAME, binding = HW_BINDING_FRAME, std140) uniform Frame { GpuFrame frame; };
// The draw's own object (a dynamic offset), for lights past HW_VARYING_LIGHTS.
layout(set = HW_SET_OBJECT, binding = HW_BINDING_OBJECT, std140) uniform Object { GpuObject object; };
layout(set = HW_SET_TEXTURE, binding = HW_BINDING_TEXTURE) uniform sampler2D albedoTexture;

layout(location = 0) in vec4 inPlane;
layout(location = 1) flat in vec4 inAlbedo;
layout(location = 2) flat in vec4 inSpecular;
layout(location = 3) flat in vec4 inCamera;
layout(location = 4) flat in vec4 inLights[HW_VARYING_LIGHT_VECS];

layout(location = 0) out vec4 outDisplay; // what the display attachment stores (docs/shading.md)
layout(location = 1) out vec4 outLinear;  // float32 radiance, for --exr

// Float f of the packed light data; constant after the light loop unrolls.
float lightFloat(int f) {
    return inLights[f / 4][f % 4];
}

void main() {
    vec3 albedo = inAlbedo.rgb;
    if (kTexture != kTextureNone) {
        vec3 texel = texture(albedoTexture, inPlane.zw).rgb;
        albedo *= decodeTexel(kTexture, texel);
    }
    const vec3 N = vec3(0.0, 0.0, 1.0);
    vec3 toCamera = vec3(inCamera.xy - inPlane.xy, inCamera.z);
    vec3 V = toCamera * inversesqrt(dot(toCamera, toCamera));
    vec3 specularColor = kSpecularAlbedo ? albedo : inSpecular.rgb;

    // The light loops are unrolled in SPIR-V once the light count is specialized ([[unroll]]:
    // llvmpipe unrolls only small loops, and a loop that is left indexes the varyings and
    // buffers per lane), so every light's data sits at a constant offset. A grey light's colour
    // is read as one number: its other two varyings are never interpolated.
    vec3 diffuseSum = vec3(0.0), specularSum = vec3(0.0);
    [[unroll]] for (int i = 0; i < min(kLightCount, HW_VARYING_LIGHTS); ++i) {
        vec2 light = vec2(lightFloat(6 * i), lightFloat(6 * i + 1));
        float height = lightFloat(6 * i + 2);
        vec3 color = kGreyLights ? vec3(lightFloat(6 * i + 3))
                                 : vec3(lightFloat(6 * i + 3), lightFloat(6 * i + 4),
                                        lightFloat(6 * i + 5));
        LightFactors f = lightFactors(kModel, kAttenuation, N, V, vec3(light - inPlane.xy, height),
                                      height, inSpecular.w, kExponent, kMinDistance2,
                                      kInvMinDistance);
        diffuseSum += color * f.diffuse;
        specularSum += color * f.specular;
    }
    [[unroll]] for (int i = HW_VARYING_LIGHTS; i < kLightCount; ++i) {
        vec3 light = object.lights[i].xyz;
        vec3 color = kGreyLights ? frame.lightColors[i].rrr : frame.lightColors[i].rgb;
        LightFactors f = lightFactors(kModel, kAttenuation, N, V,
                                      vec3(light.xy - inPlane.xy, light.z), light.z, inSpecular.w,
                                      kExponent, kMinDistance2, kInvMinDistance);
        diffuseSum += color * f.diffuse;
        specularSum += color * f.specular;
    }
    vec3 radiance = surfaceRadiance(inAlbedo.w, albedo, specularColor, diffuseSum, specularSum);

    if (kWriteLinear)
        outLinear = vec4(radiance, 1.0);
    vec3 display = radiance;
    if (kEncode == kEncodeShader)
        display = vec3(encodeTransfer(kTransfer, radiance.r, kGammaValue),
                       encodeTransfer(kTransfer, radiance.g, kGammaValue),
                       encodeTransfer(kTransfer, radiance.b, kGammaValue));
    outDisplay = vec4(display, 1.0);
}
