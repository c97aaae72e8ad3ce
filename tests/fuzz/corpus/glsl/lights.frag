#version 450
layout(location = 0) in vec3 worldPos;
layout(location = 0) out vec4 color;
struct Light { vec4 position; vec4 color; };
layout(set = 0, binding = 0) uniform Lights { Light lights[4]; int count; };
layout(set = 0, binding = 1) uniform sampler2D albedo;
layout(push_constant) uniform Push { float exponent; } push;
void main()
{
    vec3 sum = vec3(0.0);
    for (int i = 0; i < count; ++i) {
        vec3 l = lights[i].position.xyz - worldPos;
        sum += lights[i].color.rgb * max(0.0, 1.0 / (1.0 + dot(l, l)));
    }
    color = vec4(sum * texture(albedo, worldPos.xy).rgb, pow(sum.r, push.exponent));
}
