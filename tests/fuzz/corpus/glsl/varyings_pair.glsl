#version 330 core
layout (location = 0) in vec3 aPos;
out vec2 uv;
out vec3 tint;
uniform sampler2D heightMap;
uniform mat4 model;
void main() { uv = aPos.xy; tint = aPos; gl_Position = model * vec4(aPos + texture(heightMap, uv).rgb, 1.0); }
//--fragment--
#version 330 core
in vec3 tint;
in vec4 missingOnTheOtherSide;
out vec4 FragColor;
uniform sampler2D floorTexture;
uniform mat4 model;
void main() { FragColor = vec4(tint, 1.0) * texture(floorTexture, tint.xy) * model[0]; }
