#version 330 core
// Exercise cutoff: `halfway exercise check cutoff FILE` grades it.
// Phong's specular on the lecture's floor, at the low exponents (1, 0.5) where its cut-off
// shows. halfway feeds every uniform by its name (`halfway shader-names`).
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

    vec3 reflectDir = reflect(-lightDir, normal);
    float spec = pow(max(dot(viewDir, reflectDir), 0.0), shininess);

    // TODO: paint the pixel magenta, vec4(1.0, 0.0, 1.0, 1.0), where Phong's term is cut off and
    // Blinn-Phong's is not: the light reaches the surface (N.L > 0), V.R <= 0, and N.H > 0 with
    // H = normalize(L + V). Everywhere else keep the lit colour below.

    vec3 lit = ambient * color + lightColor * (diff * color + spec * specularColor);
    FragColor = vec4(lit, 1.0);
}
