// halfway's own dialect for a learner's fragment shader: `#version 450`, then
// `#include <halfway.glsl>`. It declares the inputs, the output and the uniforms of halfway's
// names table (`halfway shader-names`) and brings shading.h, the functions halfway's own
// shaders shade with (lightFactors, surfaceRadiance, encodeTransfer, decodeTexel, ...), so a
// shader can reuse them or write everything itself. Everything is fed by name.
#ifndef HALFWAY_GLSL
#define HALFWAY_GLSL

#include "shading.h"

layout(location = 0) in vec3 FragPos;   // world position
layout(location = 1) in vec3 Normal;    // world normal (not renormalized)
layout(location = 2) in vec2 TexCoords; // the texture coordinate

layout(location = 0) out vec4 FragColor; // what the display attachment stores

uniform sampler2D albedoTexture; // the object's texture, as --texture-decode stores it; white without

uniform vec3 viewPos;
uniform vec3 lightPositions[HW_MAX_LIGHTS];
uniform vec3 lightColors[HW_MAX_LIGHTS]; // zero past lightCount
uniform int lightCount;
uniform vec3 albedo;
uniform float ambient;
uniform vec3 specularColor;
uniform bool specularFromAlbedo; // the texture tints the highlight
uniform float shininess;
uniform int specularModel; // kSpecularPhong, kSpecularBlinnPhong
uniform int attenuation;   // kAttenuationNone, kAttenuationInverse, kAttenuationInverseSquare
uniform float minLightDistance;
uniform bool gamma;        // the shader is to encode (--gamma shader, twice)
uniform int transfer;      // kTransferSrgb, kTransferPower, ...
uniform float gammaValue;  // G of kTransferPower
uniform int textureMode;   // kTextureSample, kTextureShaderDecode, ... (decodeTexel)

#endif
