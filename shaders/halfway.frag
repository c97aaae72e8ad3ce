#version 450
// halfway's shading model (docs/shading.md) in halfway's own dialect: what the built-in
// forward.frag computes, from world-space inputs and uniforms fed by name. It is the fragment
// stage of a learner's --vertex given alone, and a starting point for writing one's own.
#include <halfway.glsl>

void main() {
    vec3 base = albedo * decodeTexel(textureMode, texture(albedoTexture, TexCoords).rgb);
    vec3 N = normalize(Normal);
    vec3 V = normalize(viewPos - FragPos);
    vec3 diffuseSum = vec3(0.0), specularSum = vec3(0.0);
    for (int i = 0; i < lightCount; ++i) {
        vec3 toLight = lightPositions[i] - FragPos;
        LightFactors f = lightFactors(specularModel, attenuation, N, V, toLight, dot(N, toLight),
                                      shininess, 0, minLightDistance * minLightDistance,
                                      1.0 / minLightDistance);
        diffuseSum += lightColors[i] * f.diffuse;
        specularSum += lightColors[i] * f.specular;
    }
    vec3 radiance = surfaceRadiance(ambient, base, specularFromAlbedo ? base : specularColor,
                                    diffuseSum, specularSum);
    if (gamma)
        radiance = vec3(encodeTransfer(transfer, radiance.r, gammaValue),
                        encodeTransfer(transfer, radiance.g, gammaValue),
                        encodeTransfer(transfer, radiance.b, gammaValue));
    FragColor = vec4(radiance, 1.0);
}
