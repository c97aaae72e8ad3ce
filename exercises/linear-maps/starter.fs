#version 330 core
// Exercise linear-maps: `halfway exercise check linear-maps FILE` grades it.
// LearnOpenGL's "Gamma Correction" floor with the wood's normal map and specular map: four
// lights, 1/d^2, Blinn-Phong, an sRGB framebuffer. The diffuse texture is an sRGB image that the
// sampler decodes; the two maps are UNORM images of what they hold. halfway feeds every uniform
// and sampler by its name.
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
    // TODO: these two lines decode the maps as if they were sRGB colours. A normal map holds
    // directions and a specular map holds factors: both are linear data, stored as they are
    // meant. Read them as stored.
    vec3 n = pow(texture(normalMap, TexCoords).rgb, vec3(2.2)) * 2.0 - 1.0;
    vec3 ks = pow(texture(specularMap, TexCoords).rgb, vec3(2.2));
    vec3 N = normalize(TBN * n); // the map's normal, in world space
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
