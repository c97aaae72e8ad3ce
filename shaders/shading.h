// The one description of halfway's shading model and display encoding (docs/shading.md):
// compiled as GLSL (float) by the shaders and as C++ (double) by the CPU reference, so the
// two cannot drift. Only the common subset of GLSL and C++/GLM may appear below.
#ifndef HALFWAY_SHADING_H
#define HALFWAY_SHADING_H

#ifdef __cplusplus
#include <glm/glm.hpp>
namespace halfway::shading {
using real = double;
using vec3 = glm::dvec3;
using glm::clamp;
using glm::dot;
using glm::inversesqrt;
using glm::length;
using glm::max;
using glm::min;
using glm::pow;
using glm::sqrt;
#define HW_FN inline
#define HW_CONST inline constexpr
#else
#define real float
#define HW_FN
#define HW_CONST const
#endif

// Layout numbers: these appear in GLSL layout() qualifiers, hence macros.
// forward.frag's specialization constants, one line each: X(id, type, name, default). The
// shader declares them from this list (HW_DECLARE_SPEC_CONSTANT below); the C++ side builds the
// variant's members, its map entries, the expected interface and the variant's description from
// it (render/forward_pass.h), so a new constant is one line here and its use in the shader.
#define HW_FORWARD_CONSTANTS(X)                                                                  \
    X(0, int, specularModel, 1)     /* kSpecular* */                                            \
    X(1, int, lightCount, 1)        /* 0..HW_MAX_LIGHTS: the light loop's bound, unrolled */    \
    X(2, int, attenuation, 2)       /* kAttenuation* */                                         \
    X(3, int, encode, 0)            /* kEncode*: what the shader writes to location 0 */        \
    X(4, int, transfer, 0)          /* kTransfer*: the curve of kEncodeShader */                \
    X(5, int, textureMode, 0)       /* kTexture*: where the albedo comes from */                \
    X(6, bool, writeLinear, false)  /* also write float32 radiance to location 1 (--exr) */     \
    X(7, int, exponent, 0)          /* n > 0: the shininess is the integer n (powInteger) */    \
    X(8, bool, specularAlbedo, false) /* the specular colour is the albedo */                   \
    X(9, float, minDistance2, 1e-4)   /* min_light_distance² */                                 \
    X(10, float, invMinDistance, 100.0) /* 1 / min_light_distance */                            \
    X(11, float, gammaValue, 2.2)     /* the power transfer's G */                              \
    X(12, bool, greyLights, false)    /* every light has r = g = b: one varying its colour */   \
    X(13, int, view, 0)               /* kView*: what the frame shows */                        \
    X(14, bool, normalMap, false)     /* the normal comes from the material's normal map */     \
    X(15, bool, specularMap, false)   /* the specular colour is scaled by its specular map */
// The constants other modules share with forward.frag (forward.vert, uber.frag).
#define HW_SPEC_LIGHT_COUNT 1
#define HW_SPEC_WRITE_LINEAR 6

// gamma.comp's constants
#define HW_SPEC_GAMMA_TRANSFER 0  // kTransfer*
#define HW_SPEC_GAMMA_GROUP_X 1   // workgroup width
#define HW_SPEC_GAMMA_GROUP_Y 2   // workgroup height
#define HW_SPEC_GAMMA_BGRA 3      // bool: write B, G, R, A bytes (the window copies the codes
                                  // into a B8G8R8A8 swapchain image, which a copy cannot swizzle)
#define HW_GAMMA_PIXELS_PER_INVOCATION 4 // along x, a workgroup width apart
#define HW_BINDING_GAMMA_LINEAR 0 // usampler2D: the linear intermediate's bits (an integer view)
#define HW_BINDING_GAMMA_CODES 1  // writeonly buffer uint[]: packed RGBA8 display codes
#define HW_SPEC_GAMMA_READ 4      // HW_GAMMA_READ_*: what the integer view's bits are
#define HW_GAMMA_READ_HALF 0      // R16G16B16A16_UINT view of rgba16f: codes by table
#define HW_GAMMA_READ_FLOAT 1     // R32G32B32A32_UINT view of rgba32f: the curve in float
#define HW_GAMMA_READ_UNORM8 2    // R8G8B8A8_UINT view of rgba8: codes by table
// uniform usamplerBuffer (R8_UINT): the code of every non-negative half up to 1.0, or of every
// byte. Larger halfs (+Inf included) saturate to 1.0's code; negative ones and NaN are 0.
#define HW_BINDING_GAMMA_TABLE 2
#define HW_GAMMA_HALF_ONE 0x3C00
#define HW_GAMMA_HALF_INF 0x7C00
#define HW_GAMMA_HALF_ENTRIES (HW_GAMMA_HALF_ONE + 1)

#define HW_SET_FRAME 0
#define HW_BINDING_FRAME 0   // uniform GpuFrame
#define HW_BINDING_OBJECTS 1 // readonly buffer GpuObject[]
#define HW_SET_TEXTURE 1
#define HW_BINDING_TEXTURE 0      // sampler2D of a textured object
#define HW_BINDING_NORMAL_MAP 1   // sampler2D: the material's normal map
#define HW_BINDING_SPECULAR_MAP 2 // sampler2D: the material's specular map
#define HW_SET_OBJECT 2
#define HW_BINDING_OBJECT 0 // uniform GpuObject at the draw's dynamic offset (lights past
                             // HW_VARYING_LIGHTS)
// The largest minUniformBufferOffsetAlignment Vulkan allows: GpuObject is a multiple of it, so
// that every object of the object buffer can be bound as one uniform block.
#define HW_MAX_UNIFORM_OFFSET_ALIGNMENT 256

#define HW_MAX_LIGHTS 64
#define HW_MAX_OBJECTS 256
#define HW_MAX_POLYGON 10 // a quad clipped by the six frustum planes: at most 4 + 6 corners
// Lights 0 .. HW_VARYING_LIGHTS−1 reach the fragment shader as flat varyings, six floats each
// (x, y, height in the quad's frame; colour), packed into HW_VARYING_LIGHT_VECS vec4s: together
// with the four other varyings and gl_Position that fills the 128 components a device must
// offer. Further lights are read from the draw's object as a uniform block at constant offsets
// (HW_SET_OBJECT): a load and a broadcast each, where a storage-buffer read in a fragment shader
// is a loop over the lanes (docs/performance.md).
#define HW_VARYING_LIGHTS 17
#define HW_VARYING_LIGHT_VECS 26

HW_CONST int kSpecularPhong = 0;
HW_CONST int kSpecularBlinnPhong = 1;

HW_CONST int kAttenuationNone = 0;
HW_CONST int kAttenuationInverse = 1;
HW_CONST int kAttenuationInverseSquare = 2;

HW_CONST int kEncodeNone = 0;   // linear radiance (off, srgb attachment, compute intermediate)
HW_CONST int kEncodeShader = 1; // the fragment shader applies the transfer curve

HW_CONST int kTransferSrgb = 0;     // IEC 61966-2-1
HW_CONST int kTransferPower = 1;    // x^(1/G)
HW_CONST int kTransferSrgbSqrt = 2; // fast sRGB: three square roots (docs/accuracy.md)
HW_CONST int kTransferSrgbPoly = 3; // fast sRGB: a quintic in sqrt(x)
HW_CONST int kTransferSrgbNear = 4; // near-exact sRGB: a quintic in x^(1/4)

HW_CONST int kTextureNone = 0;   // constant albedo: no sampler at all
HW_CONST int kTextureSample = 1; // sampled value is linear (sRGB format decoded it, or linear data)
HW_CONST int kTextureShaderDecode = 2; // UNORM sRGB data: pow(filtered, 2.2) after filtering
HW_CONST int kTextureDecodeAfterFilter = 3; // UNORM view of sRGB data: srgbDecodeFit(filtered)

HW_CONST int kViewFinal = 0;  // the lit image
HW_CONST int kViewCutoff = 1; // (1, 0, 1) where some light cuts Phong off (phongCutOff), else final
HW_CONST int kViewNDotH = 2;  // the first light's N·H as a signed ramp (signedRamp)
HW_CONST int kViewVDotR = 3;  // the first light's V·R as a signed ramp

HW_CONST real kShaderDecodeGamma = real(2.2);

// The largest shininess a pipeline bakes in as an integer exponent (kept small so that the
// squarings' rounding stays far below the tolerances).
HW_CONST int kMaxIntegerExponent = 1024;

// x^n for x >= 0 and an integer 1 <= n <= kMaxIntegerExponent by repeated squaring: with n a
// specialization constant the loop unrolls to about 2·log2(n) multiplies, where pow costs a
// log2 and an exp2.
HW_FN real powInteger(real x, int n) {
    real result = real(1);
    real square = x;
    for (int bit = 0; bit < 11; ++bit) {
        if ((n & (1 << bit)) != 0) result *= square;
        if ((n >> (bit + 1)) == 0) break;
        square *= square;
    }
    return result;
}

// x^e for x >= 0 with x^0 = 1 everywhere: GLSL leaves pow(0, y) undefined for y <= 0 and
// lavapipe returns 0 for pow(0, 0), so both ends are handled before pow. integerExponent > 0
// says e is that integer (see powInteger).
HW_FN real powSafe(real x, real e, int integerExponent) {
    if (integerExponent > 0) return powInteger(x, integerExponent);
    if (e == real(0)) return real(1);
    if (x <= real(0)) return real(0);
    return pow(x, e);
}

// x^(e/2) for x = c² >= 0, that is c^e without forming c = sqrt(x): Blinn-Phong's N·H is a
// ratio whose square needs no square root. integerExponent > 0 says e is that integer; an even
// one is (c²)^(e/2) by squaring, an odd one takes the one square root.
HW_FN real powHalf(real x, real e, int integerExponent) {
    if (integerExponent > 0) {
        real even = powInteger(x, integerExponent / 2);
        return (integerExponent % 2) == 0 ? even : even * sqrt(x);
    }
    if (e == real(0)) return real(1);
    if (x <= real(0)) return real(0);
    return pow(x, e * real(0.5));
}

// One light's distance terms as docs/shading.md forms them from toLight = light − P and the light's
// height over the plane: d², 1/d and N·L = h/d (≤ 1 where rounding makes d < h). One square root
// and one division serve all three. d² is kept from 0 (and from the fragment shader's flushed
// denormals) so that a light at P gives finite numbers; it lights nothing (h = 0 there).
struct LightGeometry {
    real d2;
    real invD;
    real nl;
};

HW_FN LightGeometry lightGeometry(vec3 toLight, real height) {
    LightGeometry g;
    g.d2 = max(dot(toLight, toLight), real(1e-30));
    g.invD = real(1) / sqrt(g.d2);
    g.nl = min(height * g.invD, real(1));
    return g;
}

// The same for a normal N of a normal map, in the quad's frame: N·L = N·(light − P)/d, signed
// (the reflection R takes the sign; the diffuse term clamps it). For N = (0, 0, 1) it is h/d.
HW_FN LightGeometry mappedGeometry(vec3 N, vec3 toLight, real height) {
    LightGeometry g = lightGeometry(toLight, height);
    g.nl = clamp(dot(N, toLight) * g.invD, real(-1), real(1));
    return g;
}

// Phong's V·R with R = 2(N·L)N − L, as 2(N·L)(N·V) − L·V: no reflected vector is formed.
HW_FN real phongCosine(vec3 N, vec3 V, vec3 toLight, LightGeometry g) {
    return real(2) * g.nl * dot(N, V) - g.invD * dot(toLight, V);
}

// Phong: max(V·R, 0)^shininess. integerExponent > 0 says the shininess is that integer.
HW_FN real phongFactor(vec3 N, vec3 V, vec3 toLight, LightGeometry g, real shininess,
                       int integerExponent) {
    real base = max(phongCosine(N, V, toLight, g), real(0));
    if (integerExponent > 0) return powInteger(base, integerExponent);
    return powSafe(base, shininess, 0);
}

// Blinn-Phong: max(N·H, 0)^shininess with H = normalize(L + V), raised as (N·H)² = (N·(L + V))² /
// |L + V|² to half the exponent, so that no square root is taken. L = −V has no halfway vector;
// it only happens for lights behind the surface, which never reach here, but a zero vector must
// not become NaN.
HW_FN real blinnPhongFactor(vec3 N, vec3 V, vec3 toLight, LightGeometry g, real shininess,
                            int integerExponent) {
    vec3 h = toLight * g.invD + V;
    real len2 = dot(h, h);
    real c = dot(N, h);
    if (len2 <= real(1e-12) || c <= real(0)) return real(0);
    return powHalf(c * c / len2, shininess, integerExponent);
}

// The specular factor of one light under a model (kSpecular*). V is a unit vector.
HW_FN real specularFactor(int model, vec3 N, vec3 V, vec3 toLight, LightGeometry g,
                          real shininess, int integerExponent) {
    switch (model) {
    case kSpecularPhong:
        return phongFactor(N, V, toLight, g, shininess, integerExponent);
    default:
        return blinnPhongFactor(N, V, toLight, g, shininess, integerExponent);
    }
}

// The cosines the lecture compares, for one light: N·L, V·R and N·H (H = normalize(L + V); 0 when
// L = −V). The probe prints them and the views draw them.
struct LightCosines {
    real nl;
    real vr;
    real nh;
};

HW_FN LightCosines cosinesOf(vec3 N, vec3 V, vec3 toLight, LightGeometry g) {
    vec3 h = toLight * g.invD + V;
    real len2 = dot(h, h);
    LightCosines c;
    c.nl = g.nl;
    c.vr = phongCosine(N, V, toLight, g);
    c.nh = len2 > real(1e-12) ? dot(N, h) * inversesqrt(len2) : real(0);
    return c;
}

HW_FN LightCosines lightCosines(vec3 N, vec3 V, vec3 toLight, real height) {
    return cosinesOf(N, V, toLight, lightGeometry(toLight, height));
}

// The cosines for a normal N of a normal map (mappedGeometry's N·L).
HW_FN LightCosines mappedLightCosines(vec3 N, vec3 V, vec3 toLight, real height) {
    return cosinesOf(N, V, toLight, mappedGeometry(N, toLight, height));
}

// Where Phong's term is cut off and Blinn-Phong's is not: the light reaches the surface
// (N·L > 0), V·R ≤ 0 but N·H > 0.
HW_FN bool phongCutOff(LightCosines c) {
    return c.nl > real(0) && c.vr <= real(0) && c.nh > real(0);
}

// A cosine in [−1, 1] as a colour: green for positive values, red for negative ones, each
// channel the magnitude. It goes through the output encoding like any radiance.
HW_FN vec3 signedRamp(real s) {
    return vec3(max(-s, real(0)), max(s, real(0)), real(0));
}

// One light's share of the radiance at a surface point (docs/shading.md, "What every pixel
// equals") as two factors of its colour: att·N·L, which the albedo scales, and att·spec, which
// the specular colour scales. Callers sum colour·factor over the lights and apply the albedo
// and the specular colour once, in surfaceRadiance. toLight = light − P and height = n·(light −
// quad centre), the light's height over the quad's plane, so that N·L is exact on the plane and a
// light in or under the plane lights nothing. The shaders light in each quad's own frame, where
// N = (0, 0, 1) and the dot products with N fold to one component. minDistance2 is
// min_light_distance², invMinDistance its reciprocal, both from the caller.
struct LightFactors {
    real diffuse;
    real specular;
};

// att(d) of docs/shading.md under an attenuation mode (kAttenuation*), with d from `g`.
HW_FN real attenuationFactor(int attenuationMode, LightGeometry g, real minDistance2,
                             real invMinDistance) {
    real invClamped = g.d2 >= minDistance2 ? g.invD : invMinDistance; // 1/max(d, minDistance)
    return attenuationMode == kAttenuationInverse         ? invClamped
           : attenuationMode == kAttenuationInverseSquare ? invClamped * invClamped
                                                          : real(1);
}

HW_FN LightFactors lightFactors(int model, int attenuationMode, vec3 N, vec3 V, vec3 toLight,
                                real height, real shininess, int integerExponent,
                                real minDistance2, real invMinDistance) {
    LightFactors f;
    f.diffuse = real(0);
    f.specular = real(0);
    if (height <= real(0)) return f;
    LightGeometry g = lightGeometry(toLight, height);
    real att = attenuationFactor(attenuationMode, g, minDistance2, invMinDistance);
    f.diffuse = att * g.nl;
    f.specular = att * specularFactor(model, N, V, toLight, g, shininess, integerExponent);
    return f;
}

// lightFactors for a normal N of a normal map, in the quad's frame (mappedNormal): the light
// must still be over the plane (height > 0), N·L is mappedGeometry's, clamped at 0 for the
// diffuse term; the specular term is the model's with N, as in LearnOpenGL's normal mapping.
HW_FN LightFactors mappedLightFactors(int model, int attenuationMode, vec3 N, vec3 V,
                                      vec3 toLight, real height, real shininess,
                                      int integerExponent, real minDistance2,
                                      real invMinDistance) {
    LightFactors f;
    f.diffuse = real(0);
    f.specular = real(0);
    if (height <= real(0)) return f;
    LightGeometry g = mappedGeometry(N, toLight, height);
    real att = attenuationFactor(attenuationMode, g, minDistance2, invMinDistance);
    f.diffuse = att * max(g.nl, real(0));
    f.specular = att * specularFactor(model, N, V, toLight, g, shininess, integerExponent);
    return f;
}

// The unit normal of a normal map's filtered texel, in the quad's frame (x along its tangent,
// y along normal × tangent, z along the normal): m = 2·texel − 1 (a float map is uploaded as
// (n + 1)/2, so one form serves both), x and y scaled by `strength`, renormalized. A texel that
// gives a zero vector (or one too short to normalize in float) gives the surface normal.
HW_FN vec3 mappedNormal(vec3 texel, real strength) {
    vec3 m = real(2) * texel - vec3(real(1));
    m = vec3(m.x * strength, m.y * strength, m.z);
    real len2 = dot(m, m);
    if (!(len2 > real(1e-12))) return vec3(real(0), real(0), real(1));
    return m * inversesqrt(len2);
}

// The radiance at a surface point: ambient·albedo plus the albedo times Σ colour·diffuse and the
// specular colour times Σ colour·specular over the lights (lightFactors). Applying the two
// colours once, after the sum, saves the shaders two vector products a light; with grey lights
// each sum is one number.
HW_FN vec3 surfaceRadiance(real ambient, vec3 albedo, vec3 specularColor, vec3 diffuseSum,
                           vec3 specularSum) {
    return ambient * albedo + albedo * diffuseSum + specularColor * specularSum;
}

// A linear channel clamped to [0, 1] for display, NaN → 0, +Inf → 1.
HW_FN real saturateDisplay(real x) {
    return x > real(0) ? min(x, real(1)) : real(0);
}

HW_FN real srgbEncode(real x) {
    return x <= real(0.0031308) ? real(12.92) * x
                                : real(1.055) * pow(x, real(1) / real(2.4)) - real(0.055);
}

HW_FN real srgbDecode(real c) {
    return c <= real(0.04045) ? c / real(12.92) : pow((c + real(0.055)) / real(1.055), real(2.4));
}

// Fast approximations of srgbEncode above the linear segment, for speed against error:
// no pow (exp2 and log2), only square roots and multiply-adds. Max error before rounding,
// measured over [0.0031308, 1] in double: sqrt fit 0.40 codes (the quintics below: their own).
HW_FN real srgbEncodeSqrt(real x) {
    if (x <= real(0.0031308)) return real(12.92) * x;
    real s1 = sqrt(x), s2 = sqrt(s1), s3 = sqrt(s2);
    return min(real(0.585122381) * s1 + real(0.783140355) * s2 - real(0.368262736) * s3, real(1));
}

// Two quintics above the linear segment, one evaluation: a runtime transfer (the uber baseline,
// where both sides of an `if` run) pays for one polynomial, a specialized one folds to its own.
// - srgb-poly: least squares in r = x^(1/2), within 0.41 code.
// - srgb-near: minimax in r = x^(1/4), where the curve is 1.055·r^(5/3) − 0.055 over
//   r in [0.2365, 1], smooth enough for five multiply-adds. Within 0.0018 code of 255·srgbEncode
//   before rounding (in double; float adds ~1e-4), so the code is exact except where
//   255·srgbEncode lies within 0.002 of a tie. Two square roots and five multiply-adds against
//   pow's log2 and exp2: ~1 ms less on lavapipe at 1920×1080 (docs/performance.md).
HW_FN real srgbEncodeQuintic(int transfer, real x) {
    if (x <= real(0.0031308)) return real(12.92) * x;
    bool fourthRoot = transfer == kTransferSrgbNear;
    real t = sqrt(x);
    real r = fourthRoot ? sqrt(t) : t;
    real p = fourthRoot ? real(-0.06582602195932816) : real(0.2740657839);
    p = p * r + (fourthRoot ? real(0.28285534256648276) : real(-0.9426622314));
    p = p * r + (fourthRoot ? real(-0.5701763013123705) : real(1.3318564971));
    p = p * r + (fourthRoot ? real(1.2516251781131724) : real(-1.0821824755));
    p = p * r + (fourthRoot ? real(0.16294615456869152) : real(1.4552859116));
    p = p * r + (fourthRoot ? real(-0.06142435197664746) : real(-0.0362070254));
    return clamp(p, real(0), real(1));
}
HW_FN real srgbEncodePoly(real x) {
    return srgbEncodeQuintic(kTransferSrgbPoly, x);
}
HW_FN real srgbEncodeNear(real x) {
    return srgbEncodeQuintic(kTransferSrgbNear, x);
}

// srgbDecode by a minimax quartic above the linear segment (within 0.17% relative, 1 at 1), for
// texture_decode after-filter: a UNORM view of the sRGB texture takes lavapipe's 8-bit integer
// sampling path, where an sRGB view decodes every texel on the float path before filtering.
// Decoding after the filter is the approximation (the same as before it on flat texels); the fit
// costs four multiply-adds where srgbDecode's pow costs a log2 and an exp2.
HW_FN real srgbDecodeFit(real c) {
    if (c <= real(0.04045)) return c / real(12.92);
    real p = real(-0.13548391828735126) * c + real(0.5599801771019148);
    p = p * c + real(0.543744562617825);
    p = p * c + real(0.030795279030003408);
    p = p * c + real(0.0009638995376081437);
    return p;
}

// The linear albedo factor of a filtered texel under a texture mode (kTexture*).
HW_FN vec3 decodeTexel(int mode, vec3 texel) {
    if (mode == kTextureShaderDecode) return pow(texel, vec3(kShaderDecodeGamma));
    if (mode == kTextureDecodeAfterFilter)
        return vec3(srgbDecodeFit(texel.x), srgbDecodeFit(texel.y), srgbDecodeFit(texel.z));
    return texel;
}

// The display value in [0, 1] of a linear channel under a transfer curve (docs/shading.md, "Output
// encoding"); the code is round(255 · this). sRGB and the power curve share one form, k·s below a
// threshold and a·s^e − b above it, so that a runtime transfer (the uber baseline) costs one pow.
HW_FN real encodeTransfer(int transfer, real x, real gammaValue) {
    real s = saturateDisplay(x);
    if (transfer == kTransferSrgbSqrt) return srgbEncodeSqrt(s);
    if (transfer == kTransferSrgbPoly || transfer == kTransferSrgbNear)
        return srgbEncodeQuintic(transfer, s);
    bool power = transfer == kTransferPower;
    real threshold = power ? real(0) : real(0.0031308);
    real slope = power ? real(0) : real(12.92);
    real scale = power ? real(1) : real(1.055);
    real exponent = power ? real(1) / gammaValue : real(1) / real(2.4);
    real offset = power ? real(0) : real(0.055);
    return s <= threshold ? slope * s : scale * pow(s, exponent) - offset;
}

// The display value in [0, 1] of a linear channel: the fragment shader's transfer when it
// encodes (kEncodeShader), then the sRGB attachment's curve when the attachment is sRGB. Both
// together are the lecture's "encoded twice" (gamma twice); the GPU runs the first step in the
// shader and the attachment does the second.
HW_FN real displayEncode(bool shaderEncodes, bool srgbAttachment, int transfer, real x,
                         real gammaValue) {
    real s = shaderEncodes ? encodeTransfer(transfer, x, gammaValue) : saturateDisplay(x);
    return srgbAttachment ? srgbEncode(s) : s;
}

#ifdef __cplusplus
} // namespace halfway::shading
#undef HW_FN
#undef HW_CONST
#else
#undef real
#endif

#endif
