#version 330 core
// Exercise attenuation: `halfway exercise check attenuation FILE` grades it.
// LearnOpenGL's "Gamma Correction" floor: four lights, the specular tinted by the texture,
// the colour encoded in the shader (pow 1/2.2) for a UNORM framebuffer.
// halfway feeds every uniform by its name (`halfway shader-names`).
out vec4 FragColor;

in VS_OUT {
    vec3 FragPos;
    vec3 Normal;
    vec2 TexCoords;
} fs_in;

uniform sampler2D floorTexture;
uniform vec3 lightPositions[4];
uniform vec3 lightColors[4];
uniform vec3 viewPos;
uniform float shininess;

vec3 light(vec3 N, vec3 P, vec3 lightPosition, vec3 color)
{
    vec3 L = normalize(lightPosition - P);
    vec3 V = normalize(viewPos - P);
    vec3 H = normalize(L + V);
    float d = length(lightPosition - P);
    // TODO: 1/d is the fall-off that looked right before gamma correction. Light falls off as
    // 1/d^2; with the output encoded, that is also what looks right. Make it 1/d^2.
    float attenuation = 1.0 / d;
    return attenuation * color * (max(dot(L, N), 0.0) + pow(max(dot(N, H), 0.0), shininess));
}

void main()
{
    vec3 albedo = texture(floorTexture, fs_in.TexCoords).rgb;
    vec3 sum = vec3(0.0);
    for (int i = 0; i < 4; ++i)
        sum += light(normalize(fs_in.Normal), fs_in.FragPos, lightPositions[i], lightColors[i]);
    vec3 color = albedo * sum;
    color = pow(color, vec3(1.0 / 2.2));
    FragColor = vec4(color, 1.0);
}
