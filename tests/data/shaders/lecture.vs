#version 330 core
// A vertex shader in LearnOpenGL's dialect: attributes at explicit locations, an interface block
// (its members in another order than the fragment shaders', matched by name), loose matrices.
layout (location = 0) in vec3 aPos;
layout (location = 1) in vec3 aNormal;
layout (location = 2) in vec2 aTexCoords;

out VS_OUT {
    vec2 TexCoords;
    vec3 Normal;
    vec3 FragPos;
} vs_out;

uniform mat4 projection;
uniform mat4 view;
uniform mat4 model;

void main()
{
    vec4 world = model * vec4(aPos, 1.0);
    vs_out.FragPos = world.xyz;
    vs_out.Normal = mat3(model) * aNormal;
    vs_out.TexCoords = aTexCoords;
    gl_Position = projection * view * world;
}
