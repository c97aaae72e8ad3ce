// The built-in procedural textures ("wood" planks, a grey "checker"), generated deterministically.
#include "image/image.h"

#include "base/error.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

namespace halfway::image {
namespace {

constexpr int kWoodSize = 1024;
constexpr int kPlankWidth = 128;  // 8 planks across the texture, running along x
constexpr int kRingsPerPlank = 9; // growth rings across one plank
constexpr int kCheckerSize = 256;
constexpr int kCheckerSquares = 8; // 8×8 squares of 32² texels
constexpr std::uint8_t kCheckerDark = 40, kCheckerLight = 215;

struct Rgb {
    float r, g, b;
};

// A fixed integer hash (after Chris Wellons' lowbias32): the same texture on every run and
// platform, unlike rand().
std::uint32_t hash(std::uint32_t x, std::uint32_t y, std::uint32_t seed) {
    std::uint32_t h = (x * 0x9e3779b9u) ^ ((y + 0x7f4a7c15u) * 0x85ebca6bu) ^ (seed * 0xc2b2ae35u);
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return h;
}

float unitHash(std::uint32_t x, std::uint32_t y, std::uint32_t seed) {
    return float(hash(x, y, seed) >> 8) * (1.0f / 16777216.0f); // [0, 1)
}

float smooth(float t) {
    return t * t * (3.0f - 2.0f * t);
}
float mix(float a, float b, float t) {
    return a + (b - a) * t;
}

// Value noise in [0, 1) on a lattice that wraps every periodX × periodY cells, so that the
// texture tiles under the scene's repeat wrap mode.
float valueNoise(float x, float y, int periodX, int periodY, std::uint32_t seed) {
    const float fx = std::floor(x), fy = std::floor(y);
    const int ix = int(fx), iy = int(fy);
    const auto at = [&](int i, int j) {
        const auto wrap = [](int v, int period) {
            return std::uint32_t(((v % period) + period) % period);
        };
        return unitHash(wrap(i, periodX), wrap(j, periodY), seed);
    };
    const float tx = smooth(x - fx), ty = smooth(y - fy);
    return mix(mix(at(ix, iy), at(ix + 1, iy), tx), mix(at(ix, iy + 1), at(ix + 1, iy + 1), tx),
               ty);
}

// Noise with `cellsX` × `cellsY` lattice cells over the whole texture.
float textureNoise(int x, int y, int cellsX, int cellsY, std::uint32_t seed) {
    return valueNoise((float(x) + 0.5f) * float(cellsX) / kWoodSize,
                      (float(y) + 0.5f) * float(cellsY) / kWoodSize, cellsX, cellsY, seed);
}

float srgbToLinear(float code) {
    const double c = code / 255.0;
    return float(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
}

// The exact IEC 61966-2-1 encoding, rounded to the nearest code.
std::uint8_t linearToSrgbCode(float linear) {
    const double x = std::clamp(double(linear), 0.0, 1.0);
    const double encoded = x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
    return std::uint8_t(std::lround(255.0 * encoded));
}

// Distance from x to the nearest of two positions on a ring of length kWoodSize.
int wrappedDistance(int x, int at) {
    const int d = std::abs(x - at) % kWoodSize;
    return std::min(d, kWoodSize - d);
}

TextureData wood() {
    // Warm browns, chosen as sRGB codes and mixed in linear space.
    const Rgb earlyWood{srgbToLinear(176), srgbToLinear(116), srgbToLinear(68)};
    const Rgb lateWood{srgbToLinear(102), srgbToLinear(60), srgbToLinear(30)};

    TextureData texture;
    texture.width = texture.height = kWoodSize;
    texture.rgba8.resize(std::size_t(kWoodSize) * kWoodSize * 4);
    for (int y = 0; y < kWoodSize; ++y) {
        const int plank = y / kPlankWidth;
        const int across = y % kPlankWidth;
        // Each plank row holds two boards; their end joints are staggered from row to row.
        const int joint0 = int(hash(plank, 0, 1) % kWoodSize);
        const int joint1 = (joint0 + 384 + int(hash(plank, 0, 2) % 256)) % kWoodSize;
        for (int x = 0; x < kWoodSize; ++x) {
            const bool firstBoard =
                (x - joint0 + kWoodSize) % kWoodSize < (joint1 - joint0 + kWoodSize) % kWoodSize;
            const std::uint32_t board = std::uint32_t(plank * 2 + (firstBoard ? 0 : 1));

            // Growth rings run along the plank, bent by low-frequency noise; within a ring the
            // wood darkens gradually, then starts light again (early wood to late wood).
            const float phase = unitHash(board, 0, 3) * float(kPlankWidth);
            const float warp = 3.0f * (textureNoise(x, y, 4, 8, board) - 0.5f) +
                               0.6f * (textureNoise(x, y, 16, 64, 7) - 0.5f);
            const float rings = (float(across) + phase) * kRingsPerPlank / kPlankWidth + warp;
            const float ring = rings - std::floor(rings);
            const float grain = 0.75f * std::pow(ring, 2.5f);
            // Fine fibres: streaks stretched along the plank.
            const float fibre = textureNoise(x, y, 32, 512, 11);

            const float brightness = (0.82f + 0.3f * unitHash(board, 0, 4)) *
                                     (0.9f + 0.2f * fibre) *
                                     (0.85f + 0.3f * textureNoise(x, y, 8, 32, board + 100));
            const float warmth = 0.08f * (unitHash(board, 0, 5) - 0.5f); // slight per-board tint
            float shade = 1.0f;
            // Dark gaps with a bevel between planks and at the board ends.
            const int edge = std::min({across, kPlankWidth - 1 - across, wrappedDistance(x, joint0),
                                       wrappedDistance(x, joint1)});
            if (edge == 0)
                shade = 0.25f;
            else if (edge == 1)
                shade = 0.6f;

            const float k = brightness * shade;
            const Rgb c{mix(earlyWood.r, lateWood.r, grain) * k * (1.0f + warmth),
                        mix(earlyWood.g, lateWood.g, grain) * k,
                        mix(earlyWood.b, lateWood.b, grain) * k * (1.0f - warmth)};
            std::uint8_t* texel = &texture.rgba8[(std::size_t(y) * kWoodSize + x) * 4];
            texel[0] = linearToSrgbCode(c.r);
            texel[1] = linearToSrgbCode(c.g);
            texel[2] = linearToSrgbCode(c.b);
            texel[3] = 255;
        }
    }
    return texture;
}

TextureData checker() {
    constexpr int kSquare = kCheckerSize / kCheckerSquares;
    TextureData texture;
    texture.width = texture.height = kCheckerSize;
    texture.rgba8.resize(std::size_t(kCheckerSize) * kCheckerSize * 4);
    for (int y = 0; y < kCheckerSize; ++y) {
        for (int x = 0; x < kCheckerSize; ++x) {
            // The top-left square is light.
            const std::uint8_t code =
                (x / kSquare + y / kSquare) % 2 == 0 ? kCheckerLight : kCheckerDark;
            std::uint8_t* texel = &texture.rgba8[(std::size_t(y) * kCheckerSize + x) * 4];
            texel[0] = texel[1] = texel[2] = code;
            texel[3] = 255;
        }
    }
    return texture;
}

} // namespace

bool isBuiltinTexture(std::string_view name) {
    return name == "wood" || name == "checker";
}

TextureData builtinTexture(std::string_view name) {
    if (name == "wood") return wood();
    if (name == "checker") return checker();
    throwInput("unknown builtin texture \"" + std::string(name) + "\" (expected wood or checker)");
}

} // namespace halfway::image
