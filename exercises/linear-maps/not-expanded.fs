#version 330 core
// A mistake of the exercise linear-maps: the normal map's texel used as the normal,
// without 2 * texel - 1 (every normal leans towards +x and +y).
out vec4 FragColor;

in vec3 FragPos;
in vec2 TexCoords;
in mat3 TBN; // tangent space -> world: the floor's tangent, bitangent and normal

uniform sampler2D floorTexture;
uniform sampler2D normalMap;
uniform sampler2D specularMap;
uniform vec3 lightPositions[4];
uniform vec3 lightColors[4];
uniform vec3 viewPos;
uniform float shininess;

void main()
{
    vec3 albedo = texture(floorTexture, TexCoords).rgb; // an sRGB image: decoded by the sampler
    vec3 n = texture(normalMap, TexCoords).rgb;
    vec3 ks = texture(specularMap, TexCoords).rgb;
    vec3 N = normalize(TBN * n);
    vec3 V = normalize(viewPos - FragPos);
    vec3 diffuseSum = vec3(0.0), specularSum = vec3(0.0);
    for (int i = 0; i < 4; ++i) {
        vec3 L = normalize(lightPositions[i] - FragPos);
        vec3 H = normalize(L + V);
        float d = length(lightPositions[i] - FragPos);
        float attenuation = 1.0 / (d * d);
        diffuseSum += attenuation * lightColors[i] * max(dot(N, L), 0.0);
        specularSum += attenuation * lightColors[i] * pow(max(dot(N, H), 0.0), shininess);
    }
    // The highlight is tinted by the texture and scaled by the specular map.
    FragColor = vec4(albedo * diffuseSum + albedo * ks * specularSum, 1.0);
}
