#version 450
// halfway's own dialect with the specular model as a specialization constant set by name.
#include <halfway.glsl>

layout(constant_id = 0) const bool blinn = false;

void main() {
    vec3 base = albedo * decodeTexel(textureMode, texture(albedoTexture, TexCoords).rgb);
    vec3 N = normalize(Normal);
    vec3 V = normalize(viewPos - FragPos);
    vec3 toLight = lightPositions[0] - FragPos;
    LightFactors f = lightFactors(blinn ? kSpecularBlinnPhong : kSpecularPhong, attenuation, N, V,
                                  toLight, dot(N, toLight), shininess, 0,
                                  minLightDistance * minLightDistance, 1.0 / minLightDistance);
    FragColor = vec4(surfaceRadiance(ambient, base, specularColor, lightColors[0] * f.diffuse,
                                     lightColors[0] * f.specular), 1.0);
}
