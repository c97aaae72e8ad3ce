#version 330 core
// Exercise blinn-phong: `halfway exercise check blinn-phong FILE` grades it.
// The floor of LearnOpenGL's "Advanced Lighting" under one light, with Phong's specular
// term. halfway feeds every uniform by its name (`halfway shader-names`).
out vec4 FragColor;

in VS_OUT {
    vec3 FragPos;
    vec3 Normal;
    vec2 TexCoords;
} fs_in;

uniform sampler2D floorTexture;
uniform vec3 lightPos;
uniform vec3 lightColor;
uniform vec3 viewPos;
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

    // TODO: this is Phong's term, max(V.R, 0)^shininess, cut off where the angle between V and
    // R passes 90 degrees. Make it Blinn-Phong's: the halfway vector H = normalize(L + V), and
    // max(N.H, 0)^shininess.
    vec3 reflectDir = reflect(-lightDir, normal);
    float spec = pow(max(dot(viewDir, reflectDir), 0.0), shininess);

    vec3 lit = ambient * color + lightColor * (diff * color + spec * specularColor);
    FragColor = vec4(lit, 1.0);
}
