// The built-in procedural textures ("wood" planks with their "wood-normal" and "wood-specular"
// maps, a grey "checker"), generated deterministically.
#include "image/image.h"

#include "base/error.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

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

// What the planks are at one texel of `wood`: the albedo and both maps are made from it, so
// that they line up and tile together.
struct WoodTexel {
    std::uint32_t board; // two boards per plank row
    float grain;         // 0 in early wood, rising to 0.75 in late wood, within each ring
    float fibre;         // fine streaks along the plank, [0, 1)
    int edge;            // texels to the nearest gap (0: in the gap, 1: its bevel)
};

WoodTexel woodAt(int x, int y) {
    const int plank = y / kPlankWidth;
    const int across = y % kPlankWidth;
    // Each plank row holds two boards; their end joints are staggered from row to row.
    const int joint0 = int(hash(plank, 0, 1) % kWoodSize);
    const int joint1 = (joint0 + 384 + int(hash(plank, 0, 2) % 256)) % kWoodSize;
    const bool firstBoard =
        (x - joint0 + kWoodSize) % kWoodSize < (joint1 - joint0 + kWoodSize) % kWoodSize;
    const std::uint32_t board = std::uint32_t(plank * 2 + (firstBoard ? 0 : 1));

    // Growth rings run along the plank, bent by low-frequency noise; within a ring the wood
    // darkens gradually, then starts light again (early wood to late wood).
    const float phase = unitHash(board, 0, 3) * float(kPlankWidth);
    const float warp = 3.0f * (textureNoise(x, y, 4, 8, board) - 0.5f) +
                       0.6f * (textureNoise(x, y, 16, 64, 7) - 0.5f);
    const float rings = (float(across) + phase) * kRingsPerPlank / kPlankWidth + warp;
    const float ring = rings - std::floor(rings);
    // Dark gaps with a bevel between planks and at the board ends.
    const int edge = std::min(
        {across, kPlankWidth - 1 - across, wrappedDistance(x, joint0), wrappedDistance(x, joint1)});
    return {.board = board,
            .grain = 0.75f * std::pow(ring, 2.5f),
            .fibre = textureNoise(x, y, 32, 512, 11),
            .edge = edge};
}

TextureData wood() {
    // Warm browns, chosen as sRGB codes and mixed in linear space.
    const Rgb earlyWood{srgbToLinear(176), srgbToLinear(116), srgbToLinear(68)};
    const Rgb lateWood{srgbToLinear(102), srgbToLinear(60), srgbToLinear(30)};

    TextureData texture;
    texture.width = texture.height = kWoodSize;
    texture.rgba8.resize(std::size_t(kWoodSize) * kWoodSize * 4);
    for (int y = 0; y < kWoodSize; ++y) {
        for (int x = 0; x < kWoodSize; ++x) {
            const WoodTexel w = woodAt(x, y);
            const float brightness = (0.82f + 0.3f * unitHash(w.board, 0, 4)) *
                                     (0.9f + 0.2f * w.fibre) *
                                     (0.85f + 0.3f * textureNoise(x, y, 8, 32, w.board + 100));
            const float warmth = 0.08f * (unitHash(w.board, 0, 5) - 0.5f); // slight per-board tint
            float shade = 1.0f;
            if (w.edge == 0)
                shade = 0.25f;
            else if (w.edge == 1)
                shade = 0.6f;

            const float k = brightness * shade;
            const Rgb c{mix(earlyWood.r, lateWood.r, w.grain) * k * (1.0f + warmth),
                        mix(earlyWood.g, lateWood.g, w.grain) * k,
                        mix(earlyWood.b, lateWood.b, w.grain) * k * (1.0f - warmth)};
            std::uint8_t* texel = &texture.rgba8[(std::size_t(y) * kWoodSize + x) * 4];
            texel[0] = linearToSrgbCode(c.r);
            texel[1] = linearToSrgbCode(c.g);
            texel[2] = linearToSrgbCode(c.b);
            texel[3] = 255;
        }
    }
    return texture;
}

// The planks' relief, in texels of height: the gaps as grooves with a bevel, the late wood of
// each ring a little raised, the fibres a trace.
float woodHeight(const WoodTexel& w) {
    const float groove = w.edge == 0 ? -3.0f : w.edge == 1 ? -1.2f : 0.0f;
    return groove + 0.6f * w.grain + 0.1f * w.fibre;
}

// wood's normal map: the height field's slopes by central differences (wrapping, so it tiles),
// each unit normal stored as round(255·(n + 1)/2). x runs along the texture's columns (the
// tangent), y down its rows (normal × tangent).
TextureData woodNormal() {
    std::vector<float> height(std::size_t(kWoodSize) * kWoodSize);
    for (int y = 0; y < kWoodSize; ++y)
        for (int x = 0; x < kWoodSize; ++x)
            height[std::size_t(y) * kWoodSize + x] = woodHeight(woodAt(x, y));
    const auto at = [&](int x, int y) {
        return height[std::size_t((y + kWoodSize) % kWoodSize) * kWoodSize +
                      std::size_t((x + kWoodSize) % kWoodSize)];
    };
    const auto code = [](double n) {
        return std::uint8_t(std::lround(255.0 * std::clamp((n + 1.0) / 2.0, 0.0, 1.0)));
    };
    TextureData texture;
    texture.width = texture.height = kWoodSize;
    texture.rgba8.resize(std::size_t(kWoodSize) * kWoodSize * 4);
    for (int y = 0; y < kWoodSize; ++y) {
        for (int x = 0; x < kWoodSize; ++x) {
            const double dx = 0.5 * (at(x + 1, y) - at(x - 1, y));
            const double dy = 0.5 * (at(x, y + 1) - at(x, y - 1));
            const double length = std::sqrt(dx * dx + dy * dy + 1.0);
            std::uint8_t* texel = &texture.rgba8[(std::size_t(y) * kWoodSize + x) * 4];
            texel[0] = code(-dx / length);
            texel[1] = code(-dy / length);
            texel[2] = code(1.0 / length);
            texel[3] = 255;
        }
    }
    return texture;
}

// wood's specular map, grey and linear: boards glossy (a little less in late wood and from
// board to board), the bevels duller, the gaps rough.
TextureData woodSpecular() {
    TextureData texture;
    texture.width = texture.height = kWoodSize;
    texture.rgba8.resize(std::size_t(kWoodSize) * kWoodSize * 4);
    for (int y = 0; y < kWoodSize; ++y) {
        for (int x = 0; x < kWoodSize; ++x) {
            const WoodTexel w = woodAt(x, y);
            float gloss = (0.75f + 0.2f * unitHash(w.board, 0, 6)) * (1.0f - 0.5f * w.grain) *
                          (0.9f + 0.1f * w.fibre);
            if (w.edge == 0)
                gloss = 0.04f;
            else if (w.edge == 1)
                gloss *= 0.35f;
            const auto code = std::uint8_t(std::lround(255.0 * std::clamp(gloss, 0.0f, 1.0f)));
            std::uint8_t* texel = &texture.rgba8[(std::size_t(y) * kWoodSize + x) * 4];
            texel[0] = texel[1] = texel[2] = code;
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

TextureData storedNormalMap(TextureData data) {
    for (float& v : data.rgbaF)
        v = 0.5f * (v + 1.0f);
    return data;
}

bool isBuiltinTexture(std::string_view name) {
    return name == "wood" || name == "checker" || name == "wood-normal" || name == "wood-specular";
}

TextureData builtinTexture(std::string_view name) {
    TextureData (*generate)() = name == "wood"            ? wood
                                : name == "checker"       ? checker
                                : name == "wood-normal"   ? woodNormal
                                : name == "wood-specular" ? woodSpecular
                                                          : nullptr;
    if (!generate)
        throwInput("unknown builtin texture \"" + std::string(name) +
                   "\" (expected wood, checker, wood-normal or wood-specular)");
    // Each is generated once a process: a 1024² one takes ~0.3 s, and a check or a gallery
    // renders the same scene's textures, device and reference, many times over.
    static std::mutex mutex;
    static std::map<std::string, TextureData, std::less<>> generated;
    const std::lock_guard lock(mutex);
    auto found = generated.find(name);
    if (found == generated.end()) found = generated.emplace(std::string(name), generate()).first;
    return found->second;
}

} // namespace halfway::image
