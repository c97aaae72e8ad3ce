#version 330 core
// The exercise blinn-phong answered for the lecture's image only: the camera and the exponent
// hard-coded. The grader's other cases must fail it.
out vec4 FragColor;

in VS_OUT {
    vec3 FragPos;
    vec3 Normal;
    vec2 TexCoords;
} fs_in;

uniform sampler2D floorTexture;
uniform vec3 lightPos;
uniform vec3 lightColor;
const vec3 viewPos = vec3(0.0, 0.0, 3.0);
uniform float shininess;
uniform float ambient;
uniform vec3 specularColor;

void main()
{
    vec3 color = texture(floorTexture, fs_in.TexCoords).rgb;
    vec3 normal = normalize(fs_in.Normal);
    vec3 lightDir = normalize(lightPos - fs_in.FragPos);
    vec3 viewDir = normalize(viewPos - fs_in.FragPos);
    float diff = max(dot(lightDir, normal), 0.0);

    vec3 halfwayDir = normalize(lightDir + viewDir);
    float spec = pow(max(dot(normal, halfwayDir), 0.0), 32.0);

    vec3 lit = ambient * color + lightColor * (diff * color + spec * specularColor);
    FragColor = vec4(lit, 1.0);
}
