#version 330 core
layout (location = 0) in vec3 aPos;
layout (location = 1) in vec3 aNormal;
layout (location = 2) in vec2 aTexCoords;
out VS_OUT { vec3 FragPos; vec3 Normal; vec2 TexCoords; } vs_out;
uniform mat4 projection;
uniform mat4 view;
void main()
{
    vs_out.FragPos = aPos;
    vs_out.Normal = aNormal;
    vs_out.TexCoords = aTexCoords;
    gl_Position = projection * view * vec4(aPos, 1.0);
}
//--fragment--
#version 330 core
out vec4 FragColor;
in VS_OUT { vec3 FragPos; vec3 Normal; vec2 TexCoords; } fs_in;
uniform sampler2D floorTexture;
uniform vec3 lightPos;
uniform vec3 viewPos;
uniform bool blinn;
void main()
{
    vec3 color = texture(floorTexture, fs_in.TexCoords).rgb;
    vec3 lightDir = normalize(lightPos - fs_in.FragPos);
    vec3 normal = normalize(fs_in.Normal);
    vec3 viewDir = normalize(viewPos - fs_in.FragPos);
    float spec = blinn ? pow(max(dot(normal, normalize(lightDir + viewDir)), 0.0), 32.0)
                       : pow(max(dot(viewDir, reflect(-lightDir, normal)), 0.0), 8.0);
    FragColor = vec4(0.05 * color + max(dot(lightDir, normal), 0.0) * color + vec3(0.3) * spec, 1.0);
}
