#version 330 core
// The advanced-lighting lesson in LearnOpenGL's dialect: one light, Phong or Blinn-Phong by a
// uniform, the exponent and the material from halfway's uniforms.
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
uniform bool blinn;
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
    float spec = 0.0;
    if (blinn) {
        vec3 halfwayDir = normalize(lightDir + viewDir);
        spec = pow(max(dot(normal, halfwayDir), 0.0), shininess);
    } else {
        vec3 reflectDir = reflect(-lightDir, normal);
        spec = pow(max(dot(viewDir, reflectDir), 0.0), shininess);
    }
    vec3 lit = ambient * color + lightColor * (diff * color + spec * specularColor);
    FragColor = vec4(lit, 1.0);
}
