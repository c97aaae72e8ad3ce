#version 330 core
#include "missing.glsl"
out vec4 FragColor;
uniform vec3 tint
void main() { FragColor = vec4(tint + undeclared, 1.0); }
