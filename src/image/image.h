// Images in memory, their files (PNG, JPEG, OpenEXR) and the built-in procedural textures.
// Knows no Vulkan.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

namespace halfway::image {

// Row 0 is the top row; pixels are RGBA, interleaved.
struct Image8 {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;
};
struct ImageF {
    int width = 0, height = 0;
    std::vector<float> rgba;
};

// A decoded texture: 8-bit (PNG, JPEG, builtin; encoding given by the scene) or float (EXR,
// always linear). Exactly one of the two vectors is filled; RGB sources are expanded to RGBA.
struct TextureData {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba8;
    std::vector<float> rgbaF;
    bool isFloat() const { return !rgbaF.empty(); }
};

inline constexpr int kMaxTextureSize = 16384;

// Loads a PNG, JPEG or OpenEXR texture. Refuses (halfway::Error, BadInput) unreadable,
// corrupt or unknown files and images over kMaxTextureSize² — checked from the header,
// before the pixels are allocated. Messages name the file.
TextureData loadTexture(const std::filesystem::path& file);

// The built-in procedural textures, generated deterministically, 8-bit: "wood" (1024², planks
// with grain, sRGB), its maps "wood-normal" and "wood-specular" (linear, tiling with it) and
// "checker" (256², 8×8 squares of codes 40 and 215, sRGB). Throws BadInput for any other name.
TextureData builtinTexture(std::string_view name);
// A float normal map's texels as halfway stores them: (n + 1)/2 per channel, so that the shading
// reads float and 8-bit normal maps alike (shaders/shading.h's mappedNormal). 8-bit data is
// returned as it is.
TextureData storedNormalMap(TextureData data);
bool isBuiltinTexture(std::string_view name);

// Writes atomically: a temporary file in the same folder, then rename; on failure nothing is
// left behind and an existing file is untouched (halfway::Error, Internal, naming the file).
void writePng(const std::filesystem::path& file, const Image8& image); // RGB, alpha dropped
// Any other output (reports, CSV, Markdown) written the same atomic way.
void writeFile(const std::filesystem::path& file, std::string_view bytes);
// float32 R, G, B with the Rec.709/sRGB D65 chromaticities attribute.
void writeExr(const std::filesystem::path& file, const ImageF& image);

// Readers for tests and tools (PNG as RGBA8; EXR as RGBA float).
Image8 readPng(const std::filesystem::path& file);
ImageF readExr(const std::filesystem::path& file);

} // namespace halfway::image
