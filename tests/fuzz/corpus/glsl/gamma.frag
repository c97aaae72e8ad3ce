#version 330 core
out vec4 FragColor;
in vec2 TexCoords;
uniform sampler2D scene;
uniform float gamma;
uniform bool encode;
#define LUMA(c) dot(c, vec3(0.2126, 0.7152, 0.0722))
vec3 toDisplay(vec3 linear) { return encode ? pow(linear, vec3(1.0 / gamma)) : linear; }
void main()
{
    vec3 c = texture(scene, TexCoords).rgb;
    for (int i = 0; i < 4; ++i)
        c += 0.01 * vec3(LUMA(c));
    FragColor = vec4(toDisplay(c), 1.0);
}
