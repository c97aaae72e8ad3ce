#version 330 core
// Normal and specular maps in LearnOpenGL's dialect: the tangent frame from halfway's vertex
// stage (TBN), the maps read as stored (they are linear), four lights at 1/d², the specular
// tinted by the texture and scaled by the specular map.
out vec4 FragColor;

in vec3 FragPos;
in vec2 TexCoords;
in mat3 TBN;

uniform sampler2D floorTexture;
uniform sampler2D texture_normal1;
uniform sampler2D specularMap;
uniform vec3 lightPositions[4];
uniform vec3 lightColors[4];
uniform vec3 viewPos;
uniform float shininess;
uniform float normalStrength;
uniform bool blinn;

void main()
{
    vec3 n = texture(texture_normal1, TexCoords).rgb * 2.0 - 1.0;
    n.xy *= normalStrength;
    vec3 N = normalize(TBN * n);
    vec3 V = normalize(viewPos - FragPos);
    vec3 albedo = texture(floorTexture, TexCoords).rgb;
    vec3 specular = albedo * texture(specularMap, TexCoords).rgb;
    vec3 diffuseSum = vec3(0.0), specularSum = vec3(0.0);
    for (int i = 0; i < 4; ++i) {
        vec3 L = normalize(lightPositions[i] - FragPos);
        float d = length(lightPositions[i] - FragPos);
        float attenuation = 1.0 / (d * d);
        float s = blinn ? pow(max(dot(N, normalize(L + V)), 0.0), shininess)
                        : pow(max(dot(V, reflect(-L, N)), 0.0), shininess);
        diffuseSum += attenuation * lightColors[i] * max(dot(N, L), 0.0);
        specularSum += attenuation * lightColors[i] * s;
    }
    FragColor = vec4(albedo * diffuseSum + specular * specularSum, 1.0);
}
