// Texture upload, device-side mipmap generation (blits, each level from the one above), samplers.
#include "render/textures.h"

#include <algorithm>
#include <bit>
#include <cstring>

#include "image/image.h"
#include "shading.h"
#include "vk/commands.h"

namespace halfway::render {

TextureBinding textureBinding(const scene::Texture& texture, bool isFloat,
                              scene::TextureDecode decode) {
    if (isFloat) return {shading::kTextureSample, ::vk::Format::eR32G32B32A32Sfloat};
    if (texture.encoding == scene::TextureEncoding::Linear)
        return {shading::kTextureSample, ::vk::Format::eR8G8B8A8Unorm};
    const scene::DecodeImplies implies = scene::implies(decode);
    // after-filter: the sRGB image keeps the gamma-correct mip chain (blits filter sRGB in
    // linear); its UNORM view samples it on lavapipe's 8-bit path and the shader decodes.
    if (implies.srgbImage)
        return {scene::constant(decode), ::vk::Format::eR8G8B8A8Srgb,
                implies.srgbView ? ::vk::Format::eUndefined : ::vk::Format::eR8G8B8A8Unorm};
    return {scene::constant(decode), ::vk::Format::eR8G8B8A8Unorm};
}

const std::optional<scene::Texture>& materialTexture(const scene::Material& material,
                                                     MaterialTexture which) {
    switch (which) {
    case MaterialTexture::NormalMap:
        return material.normalMap;
    case MaterialTexture::SpecularMap:
        return material.specularMap;
    case MaterialTexture::Albedo:
        break;
    }
    return material.texture;
}

MapReading mapReading(const scene::ResolvedOutput& output) {
    return {.on = output.maps == scene::Maps::On, .decode = output.mapDecode};
}

TextureBinding mapBinding(bool isFloat, bool srgb) {
    if (isFloat) return {shading::kTextureSample, ::vk::Format::eR32G32B32A32Sfloat};
    return {shading::kTextureSample,
            srgb ? ::vk::Format::eR8G8B8A8Srgb : ::vk::Format::eR8G8B8A8Unorm};
}

scene::TextureDecode uploadDecode(scene::TextureDecode decode) {
    for (const auto& row : scene::setting<scene::TextureDecode>().choices)
        if (row.implies.srgbImage == scene::implies(decode).srgbImage &&
            row.implies.srgbView == scene::implies(decode).srgbView)
            return row.value;
    return decode;
}

namespace {

std::uint32_t mipCount(int width, int height) {
    return std::bit_width(static_cast<std::uint32_t>(std::max(width, height)));
}

// The format features a texture's sampling and mip chain need beyond its usage's (which
// vk::createImage checks): a linear filter, or trilinear mipmaps (mipmapMode linear), needs
// linear filtering; the mip chain is made by linear blits.
void requireSamplingFeatures(const vk::Context& context, const scene::Texture& texture,
                             ::vk::Format format, const std::string& source) {
    using Feature = ::vk::FormatFeatureFlagBits;
    ::vk::FormatFeatureFlags needed;
    if (texture.filter == scene::TextureFilter::Linear || texture.mipmaps)
        needed |= Feature::eSampledImageFilterLinear;
    if (texture.mipmaps) needed |= Feature::eBlitSrc | Feature::eBlitDst;
    vk::requireFormatFeatures(context, format, needed,
                              "texture " + source +
                                  (texture.filter == scene::TextureFilter::Linear
                                       ? " (filter linear"
                                       : " (filter nearest") +
                                  (texture.mipmaps ? ", mipmaps)" : ", no mipmaps)"));
}

vk::Image upload(const vk::Context& context, const image::TextureData& data,
                 const TextureBinding& binding, bool mipmaps) {
    using Usage = ::vk::ImageUsageFlagBits;
    std::uint32_t levels = mipmaps ? mipCount(data.width, data.height) : 1;
    vk::Image image = vk::createImage(
        context, {.format = binding.format,
                  .extent = {std::uint32_t(data.width), std::uint32_t(data.height)},
                  .mipLevels = levels,
                  .usage = Usage::eSampled | Usage::eTransferDst | Usage::eTransferSrc,
                  .viewFormat = binding.viewFormat});
    const void* bytes = data.isFloat() ? static_cast<const void*>(data.rgbaF.data())
                                       : static_cast<const void*>(data.rgba8.data());
    std::size_t size = data.isFloat() ? data.rgbaF.size() * sizeof(float) : data.rgba8.size();
    vk::Buffer staging = vk::createBuffer(context, size, ::vk::BufferUsageFlagBits::eTransferSrc,
                                          vk::MemoryUse::Upload);
    std::memcpy(staging.mapped, bytes, size);

    vk::submitAndWait(context, [&](const ::vk::raii::CommandBuffer& cmd) {
        vk::imageBarrier(cmd, *image.image, vk::ImageState::Undefined, vk::ImageState::TransferDst);
        ::vk::BufferImageCopy region{
            .imageSubresource = {.aspectMask = ::vk::ImageAspectFlagBits::eColor,
                                 .mipLevel = 0,
                                 .baseArrayLayer = 0,
                                 .layerCount = 1},
            .imageExtent = {std::uint32_t(data.width), std::uint32_t(data.height), 1}};
        cmd.copyBufferToImage(*staging.buffer, *image.image, ::vk::ImageLayout::eTransferDstOptimal,
                              region);
        std::int32_t w = data.width, h = data.height;
        for (std::uint32_t level = 1; level < levels; ++level) {
            vk::imageBarrier(cmd, *image.image, vk::ImageState::TransferDst,
                             vk::ImageState::TransferSrc, ::vk::ImageAspectFlagBits::eColor,
                             {level - 1, 1});
            std::int32_t nw = std::max(1, w / 2), nh = std::max(1, h / 2);
            ::vk::ImageBlit blit{
                .srcSubresource = {.aspectMask = ::vk::ImageAspectFlagBits::eColor,
                                   .mipLevel = level - 1,
                                   .baseArrayLayer = 0,
                                   .layerCount = 1},
                .srcOffsets =
                    std::array<::vk::Offset3D, 2>{::vk::Offset3D{0, 0, 0}, ::vk::Offset3D{w, h, 1}},
                .dstSubresource = {.aspectMask = ::vk::ImageAspectFlagBits::eColor,
                                   .mipLevel = level,
                                   .baseArrayLayer = 0,
                                   .layerCount = 1},
                .dstOffsets = std::array<::vk::Offset3D, 2>{::vk::Offset3D{0, 0, 0},
                                                            ::vk::Offset3D{nw, nh, 1}}};
            cmd.blitImage(*image.image, ::vk::ImageLayout::eTransferSrcOptimal, *image.image,
                          ::vk::ImageLayout::eTransferDstOptimal, blit, ::vk::Filter::eLinear);
            w = nw;
            h = nh;
        }
        if (levels > 1)
            vk::imageBarrier(cmd, *image.image, vk::ImageState::TransferSrc,
                             vk::ImageState::FragmentSampled, ::vk::ImageAspectFlagBits::eColor,
                             {0, levels - 1});
        vk::imageBarrier(cmd, *image.image, vk::ImageState::TransferDst,
                         vk::ImageState::FragmentSampled, ::vk::ImageAspectFlagBits::eColor,
                         {levels - 1, 1});
    });
    return image;
}

} // namespace

std::string textureSource(const scene::Texture& texture) {
    return texture.builtin.empty() ? texture.file.string() : "builtin " + texture.builtin;
}

image::TextureData loadTextureData(const scene::Texture& texture) {
    return texture.builtin.empty() ? image::loadTexture(texture.file)
                                   : image::builtinTexture(texture.builtin);
}

TextureSet::TextureSet(const vk::Context& context, const scene::Scene& scene,
                       const std::vector<int>& visible, scene::TextureDecode decode,
                       std::map<std::string, image::TextureData>* kept)
    : TextureSet(
          context, scene, visible, MaterialTexture::Albedo,
          [decode](const scene::Texture& texture, bool isFloat) {
              return textureBinding(texture, isFloat, decode);
          },
          kept) {}

TextureSet::TextureSet(const vk::Context& context, const scene::Scene& scene,
                       const std::vector<int>& visible, MaterialTexture map,
                       std::optional<scene::MapDecode> decode,
                       std::map<std::string, image::TextureData>* kept)
    : TextureSet(
          context, scene, visible, map,
          [decode](const scene::Texture& texture, bool isFloat) {
              return mapBinding(isFloat, scene::decodesAsSrgb(texture, {.mapDecode = decode}));
          },
          kept) {}

TextureSet::TextureSet(
    const vk::Context& context, const scene::Scene& scene, const std::vector<int>& visible,
    MaterialTexture which,
    const std::function<TextureBinding(const scene::Texture&, bool isFloat)>& bindingOf,
    std::map<std::string, image::TextureData>* kept) {
    std::size_t count = scene.objects.size();
    objectMode_.assign(count, shading::kTextureNone);
    objectTexture_.assign(count, -1);
    objectSampler_.resize(count);
    // Each source decoded once, however many objects share it; one upload per source, format
    // and mip chain.
    std::map<std::string, image::TextureData> own;
    std::map<std::string, image::TextureData>& decoded = kept ? *kept : own;
    std::map<std::tuple<std::string, ::vk::Format, ::vk::Format, bool>, int> uploaded;
    for (int k : visible) {
        const auto& texture = materialTexture(scene.objects[k].material, which);
        if (!texture) continue;
        const std::string source = textureSource(*texture);
        auto data = decoded.find(source);
        if (data == decoded.end()) data = decoded.emplace(source, loadTextureData(*texture)).first;
        if (std::find(decodedSources_.begin(), decodedSources_.end(), source) ==
            decodedSources_.end())
            decodedSources_.push_back(source);
        const bool isFloat = data->second.isFloat();
        TextureBinding binding = bindingOf(*texture, isFloat);
        auto key = std::make_tuple(source, binding.format, binding.viewFormat, texture->mipmaps);
        auto found = uploaded.find(key);
        if (found == uploaded.end()) {
            requireSamplingFeatures(context, *texture, binding.format, source);
            std::string label = source + " as " + ::vk::to_string(binding.format);
            if (binding.viewFormat != ::vk::Format::eUndefined) {
                requireSamplingFeatures(context, *texture, binding.viewFormat, source);
                label += " viewed as " + ::vk::to_string(binding.viewFormat);
            }
            const bool stored = which == MaterialTexture::NormalMap && isFloat;
            textures_.push_back(
                {upload(context, stored ? image::storedNormalMap(data->second) : data->second,
                        binding, texture->mipmaps),
                 std::move(label)});
            found = uploaded.emplace(key, int(textures_.size()) - 1).first;
        }
        objectMode_[k] = binding.shaderMode;
        objectTexture_[k] = found->second;
        auto samplerKey = std::make_tuple(texture->filter, texture->mipmaps);
        objectSampler_[k] = samplerKey;
        if (!samplers_.contains(samplerKey)) {
            ::vk::Filter filter = texture->filter == scene::TextureFilter::Linear
                                      ? ::vk::Filter::eLinear
                                      : ::vk::Filter::eNearest;
            samplers_.emplace(
                samplerKey, context.device.createSampler(
                                {.magFilter = filter,
                                 .minFilter = filter,
                                 // Linear between levels needs linear filtering; one
                                 // level (maxLod 0) samples the same either way.
                                 .mipmapMode = texture->mipmaps ? ::vk::SamplerMipmapMode::eLinear
                                                                : ::vk::SamplerMipmapMode::eNearest,
                                 .addressModeU = ::vk::SamplerAddressMode::eRepeat,
                                 .addressModeV = ::vk::SamplerAddressMode::eRepeat,
                                 .addressModeW = ::vk::SamplerAddressMode::eRepeat,
                                 .minLod = 0.0f,
                                 .maxLod = texture->mipmaps ? VK_LOD_CLAMP_NONE : 0.0f}));
        }
    }
}

const ::vk::raii::Sampler& TextureSet::samplerOf(int object) const {
    return samplers_.at(objectSampler_[object]);
}

} // namespace halfway::render
