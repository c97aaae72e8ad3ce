#version 460
// halfway's vertex stage for a learner's fragment shader (--fragment without --vertex): the
// names table's varyings in world space, as LearnOpenGL's vertex shaders write them. Its block
// is fed by name and placed by name, like the learner's own (render/file_shading.h).
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aTexCoords;
layout(location = 3) in vec3 aTangent;
layout(location = 4) in vec3 aBitangent;

layout(location = 0) out vec3 FragPos;
layout(location = 1) out vec3 Normal;
layout(location = 2) out vec2 TexCoords;
layout(location = 3) out vec3 Tangent;
layout(location = 4) out vec3 Bitangent;
layout(location = 5) out mat3 TBN; // tangent space → world

layout(set = 2, binding = 0, std140) uniform HalfwayVertex {
    mat4 projection;
    mat4 view;
};

void main() {
    FragPos = aPos;
    Normal = aNormal;
    TexCoords = aTexCoords;
    Tangent = aTangent;
    Bitangent = aBitangent;
    TBN = mat3(aTangent, aBitangent, aNormal);
    gl_Position = projection * view * vec4(aPos, 1.0);
}
