#version 460
// The forward pass's shading: docs/shading.md per pixel through shading.h, in each quad's own frame
// (N = (0, 0, 1)), variants chosen by specialization constants so each pipeline carries only
// the work its objects need. Per-object data arrives as flat varyings: no buffer is read for
// the first HW_VARYING_LIGHTS lights.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "gpu_layout.h"

#define HW_DECLARE_SPEC_CONSTANT(id, type, name, value) layout(constant_id = id) const type name = value;
HW_FORWARD_CONSTANTS(HW_DECLARE_SPEC_CONSTANT)

layout(set = HW_SET_FRAME, binding = HW_BINDING_FRAME, std140) uniform Frame { GpuFrame frame; };
// The draw's own object (a dynamic offset), for lights past HW_VARYING_LIGHTS.
layout(set = HW_SET_OBJECT, binding = HW_BINDING_OBJECT, std140) uniform Object { GpuObject object; };
layout(set = HW_SET_TEXTURE, binding = HW_BINDING_TEXTURE) uniform sampler2D albedoTexture;
layout(set = HW_SET_TEXTURE, binding = HW_BINDING_NORMAL_MAP) uniform sampler2D normalMapTexture;
layout(set = HW_SET_TEXTURE, binding = HW_BINDING_SPECULAR_MAP) uniform sampler2D specularMapTexture;

layout(location = 0) in vec4 inPlane;
layout(location = 1) flat in vec4 inAlbedo;
layout(location = 2) flat in vec4 inSpecular;
layout(location = 3) flat in vec4 inCamera; // w: the normal map's strength
layout(location = 4) flat in vec4 inLights[HW_VARYING_LIGHT_VECS];

layout(location = 0) out vec4 outDisplay; // what the display attachment stores (docs/shading.md)
layout(location = 1) out vec4 outLinear;  // float32 radiance, for --exr

// Float f of the packed light data; constant after the light loop unrolls.
float lightFloat(int f) {
    return inLights[f / 4][f % 4];
}

// What the view shows instead of the radiance where it shows something else (kView*): the
// cut-off mask of any light, or the first light's cosine as a ramp.
struct ViewState {
    bool cutOff;
    float cosine;
};

void viewLight(inout ViewState state, int i, vec3 N, vec3 V, vec3 toLight, float height) {
    if (view == kViewFinal || height <= 0.0) return;
    LightCosines c = normalMap ? mappedLightCosines(N, V, toLight, height)
                               : lightCosines(N, V, toLight, height);
    state.cutOff = state.cutOff || phongCutOff(c);
    if (i == 0) state.cosine = view == kViewNDotH ? c.nh : c.vr;
}

// One light's factors with the quad's normal, or with the normal map's.
LightFactors shadeLight(vec3 N, vec3 V, vec3 toLight, float height) {
    if (normalMap)
        return mappedLightFactors(specularModel, attenuation, N, V, toLight, height, inSpecular.w,
                                  exponent, minDistance2, invMinDistance);
    return lightFactors(specularModel, attenuation, N, V, toLight, height, inSpecular.w, exponent,
                        minDistance2, invMinDistance);
}

void main() {
    vec3 albedo = inAlbedo.rgb;
    if (textureMode != kTextureNone) {
        vec3 texel = texture(albedoTexture, inPlane.zw).rgb;
        albedo *= decodeTexel(textureMode, texel);
    }
    // The quad's own normal, or its normal map's in the quad's frame (= tangent space).
    vec3 N = vec3(0.0, 0.0, 1.0);
    if (normalMap) N = mappedNormal(texture(normalMapTexture, inPlane.zw).rgb, inCamera.w);
    vec3 toCamera = vec3(inCamera.xy - inPlane.xy, inCamera.z);
    vec3 V = toCamera * inversesqrt(dot(toCamera, toCamera));
    vec3 specularColor = specularAlbedo ? albedo : inSpecular.rgb;
    if (specularMap) specularColor *= texture(specularMapTexture, inPlane.zw).rgb;
    ViewState state = ViewState(false, 0.0);

    // The light loops are unrolled in SPIR-V once the light count is specialized ([[unroll]]:
    // llvmpipe unrolls only small loops, and a loop that is left indexes the varyings and
    // buffers per lane), so every light's data sits at a constant offset. A grey light's colour
    // is read as one number: its other two varyings are never interpolated.
    vec3 diffuseSum = vec3(0.0), specularSum = vec3(0.0);
    [[unroll]] for (int i = 0; i < min(lightCount, HW_VARYING_LIGHTS); ++i) {
        vec2 light = vec2(lightFloat(6 * i), lightFloat(6 * i + 1));
        float height = lightFloat(6 * i + 2);
        vec3 color = greyLights ? vec3(lightFloat(6 * i + 3))
                                : vec3(lightFloat(6 * i + 3), lightFloat(6 * i + 4),
                                       lightFloat(6 * i + 5));
        vec3 toLight = vec3(light - inPlane.xy, height);
        LightFactors f = shadeLight(N, V, toLight, height);
        diffuseSum += color * f.diffuse;
        specularSum += color * f.specular;
        viewLight(state, i, N, V, toLight, height);
    }
    [[unroll]] for (int i = HW_VARYING_LIGHTS; i < lightCount; ++i) {
        vec3 light = object.lights[i].xyz;
        vec3 color = greyLights ? frame.lightColors[i].rrr : frame.lightColors[i].rgb;
        vec3 toLight = vec3(light.xy - inPlane.xy, light.z);
        LightFactors f = shadeLight(N, V, toLight, light.z);
        diffuseSum += color * f.diffuse;
        specularSum += color * f.specular;
        viewLight(state, i, N, V, toLight, light.z);
    }
    vec3 radiance = surfaceRadiance(inAlbedo.w, albedo, specularColor, diffuseSum, specularSum);
    if (view == kViewCutoff && state.cutOff) radiance = vec3(1.0, 0.0, 1.0);
    if (view == kViewNDotH || view == kViewVDotR) radiance = signedRamp(state.cosine);

    if (writeLinear)
        outLinear = vec4(radiance, 1.0);
    vec3 display = radiance;
    if (encode == kEncodeShader)
        display = vec3(encodeTransfer(transfer, radiance.r, gammaValue),
                       encodeTransfer(transfer, radiance.g, gammaValue),
                       encodeTransfer(transfer, radiance.b, gammaValue));
    outDisplay = vec4(display, 1.0);
}
