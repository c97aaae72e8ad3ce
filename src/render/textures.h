// The scene's textures on the device: uploaded once, mipmapped on the device, one sampler per
// filter/mipmap combination in use. Nothing is created for a scene without textures.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "image/image.h"
#include "scene/scene.h"
#include "vk/resources.h"

namespace halfway::render {

// How a material's texture is stored and read, (docs/shading.md, "Texture decode").
struct TextureBinding {
    int shaderMode = 0; // shading::kTexture*
    ::vk::Format format = ::vk::Format::eUndefined;
    ::vk::Format viewFormat = ::vk::Format::eUndefined; // what the shader samples, when not format
};

// Which of a material's textures a TextureSet holds.
enum class MaterialTexture { Albedo, NormalMap, SpecularMap };
const std::optional<scene::Texture>& materialTexture(const scene::Material& material,
                                                     MaterialTexture which);

// How the materials' maps are read (--maps, --map-decode): whether they are drawn, and the decode
// both take (none: each map's own encoding).
struct MapReading {
    bool on = true;
    std::optional<scene::MapDecode> decode;
    auto operator<=>(const MapReading&) const = default;
};
MapReading mapReading(const scene::ResolvedOutput& output);

// How a map is stored and read: a float map as it is (a normal map as (n + 1)/2, see
// shading.h's mappedNormal), an 8-bit one UNORM, or sRGB where it is decoded as sRGB (the image
// is sRGB and the sampler decodes each texel, as albedo's hardware decode does).
TextureBinding mapBinding(bool isFloat, bool srgb);

// The decode whose upload `decode` shares: decodes that store the same image and view (none
// and shader: UNORM; twice and hardware: sRGB) differ only in the shader's reading.
scene::TextureDecode uploadDecode(scene::TextureDecode decode);

struct DeviceTexture {
    vk::Image image;
    std::string label; // for --verbose
};

class TextureSet {
  public:
    // Loads, uploads and mipmaps every texture the visible objects use. `decoded`, when given,
    // keeps each source's decoded texels across sets (one decode per source, whatever decode
    // modes it is uploaded for); a source already there is not decoded again.
    TextureSet(const vk::Context& context, const scene::Scene& scene,
               const std::vector<int>& visible, scene::TextureDecode decode,
               std::map<std::string, image::TextureData>* decoded = nullptr);
    // The same for one of the materials' maps, each decoded as `decode` says or as its own
    // encoding does.
    TextureSet(const vk::Context& context, const scene::Scene& scene,
               const std::vector<int>& visible, MaterialTexture map,
               std::optional<scene::MapDecode> decode,
               std::map<std::string, image::TextureData>* decoded = nullptr);

    // The shader mode of object k (kTextureNone without a texture).
    int shaderMode(int object) const { return objectMode_[object]; }
    // Index into textures() and samplers() of object k's texture; −1 without.
    int textureOf(int object) const { return objectTexture_[object]; }
    const ::vk::raii::Sampler& samplerOf(int object) const;

    const std::vector<DeviceTexture>& textures() const { return textures_; }
    // The texture files and built-ins decoded, each once, in the order first used.
    const std::vector<std::string>& decodedSources() const { return decodedSources_; }
    std::size_t samplerCount() const { return samplers_.size(); }

  private:
    TextureSet(const vk::Context& context, const scene::Scene& scene,
               const std::vector<int>& visible, MaterialTexture which,
               const std::function<TextureBinding(const scene::Texture&, bool isFloat)>& binding,
               std::map<std::string, image::TextureData>* decoded);
    // Members in creation order; destruction runs bottom-up.
    std::vector<std::string> decodedSources_;
    std::vector<DeviceTexture> textures_;
    std::map<std::tuple<scene::TextureFilter, bool>, ::vk::raii::Sampler> samplers_;
    std::vector<int> objectMode_;
    std::vector<int> objectTexture_;
    std::vector<std::tuple<scene::TextureFilter, bool>> objectSampler_;
};

// A texture's source as --verbose names it (its file, or "builtin NAME"), and its texels.
std::string textureSource(const scene::Texture& texture);
image::TextureData loadTextureData(const scene::Texture& texture);

TextureBinding textureBinding(const scene::Texture& texture, bool isFloat,
                              scene::TextureDecode decode);

} // namespace halfway::render
