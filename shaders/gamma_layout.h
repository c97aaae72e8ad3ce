// gamma.comp's layout beyond shading.h's HW_*GAMMA* numbers, shared by the shader and
// render/gamma_pass.cpp: how the intermediate's bits are read, and the code table.
#ifndef HALFWAY_GAMMA_LAYOUT_H
#define HALFWAY_GAMMA_LAYOUT_H

#define HW_SPEC_GAMMA_READ 4   // HW_GAMMA_READ_*: what the integer view's bits are
#define HW_GAMMA_READ_HALF 0   // R16G16B16A16_UINT view of rgba16f: codes by table
#define HW_GAMMA_READ_FLOAT 1  // R32G32B32A32_UINT view of rgba32f: the curve in float
#define HW_GAMMA_READ_UNORM8 2 // R8G8B8A8_UINT view of rgba8: codes by table
// uniform usamplerBuffer (R8_UINT): the code of every non-negative half up to 1.0, or of every
// byte. Larger halfs (+Inf included) saturate to 1.0's code; negative ones and NaN are 0.
#define HW_BINDING_GAMMA_TABLE 2
#define HW_GAMMA_HALF_ONE 0x3C00
#define HW_GAMMA_HALF_INF 0x7C00
#define HW_GAMMA_HALF_ENTRIES (HW_GAMMA_HALF_ONE + 1)

#endif
