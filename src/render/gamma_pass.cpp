// The gamma pass's set-up: it reads the intermediate's bits through an integer view and the code
// table, writes the display codes into one storage buffer, and runs a pipeline specialized for
// the intermediate's format and width.
#include "render/gamma_pass.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <stdexcept>

#include "shading.h"
#include "vk/shader_module.h"

namespace halfway::render {
namespace {

struct PushConstants {
    std::uint32_t width, height;
    float gammaValue;
};

constexpr ::vk::SpecializationMapEntry kGammaEntries[] = {
    {HW_SPEC_GAMMA_TRANSFER, offsetof(GammaVariant, transfer), sizeof(std::int32_t)},
    {HW_SPEC_GAMMA_GROUP_X, offsetof(GammaVariant, groupX), sizeof(std::uint32_t)},
    {HW_SPEC_GAMMA_GROUP_Y, offsetof(GammaVariant, groupY), sizeof(std::uint32_t)},
    {HW_SPEC_GAMMA_BGRA, offsetof(GammaVariant, bgra), sizeof(VkBool32)},
    {HW_SPEC_GAMMA_READ, offsetof(GammaVariant, read), sizeof(std::int32_t)},
};

// The value a half's bits stand for (exact in double).
double halfValue(std::uint32_t bits) {
    const int exponent = int(bits >> 10) & 31;
    const double mantissa = double(bits & 1023);
    const double magnitude =
        exponent == 0 ? std::ldexp(mantissa, -24) : std::ldexp(1024 + mantissa, exponent - 25);
    return (bits & 0x8000) ? -magnitude : magnitude;
}

// How gamma.comp reads an intermediate format: the integer view of the same texel size and
// the HW_GAMMA_READ_* that decodes its bits.
struct BitsRead {
    ::vk::Format view;
    std::int32_t read;
};

BitsRead bitsRead(::vk::Format intermediate) {
    switch (intermediate) {
    case ::vk::Format::eR16G16B16A16Sfloat:
        return {::vk::Format::eR16G16B16A16Uint, HW_GAMMA_READ_HALF};
    case ::vk::Format::eR32G32B32A32Sfloat:
        return {::vk::Format::eR32G32B32A32Uint, HW_GAMMA_READ_FLOAT};
    case ::vk::Format::eR8G8B8A8Unorm:
        return {::vk::Format::eR8G8B8A8Uint, HW_GAMMA_READ_UNORM8};
    default:
        throw std::logic_error("gamma pass: no integer view for intermediate " +
                               ::vk::to_string(intermediate));
    }
}

ComputePass createPass(const vk::Context& context, const ::vk::raii::Sampler& sampler,
                       const ::vk::raii::ImageView& bits, const ::vk::raii::BufferView& table,
                       const vk::Buffer& codes, const GammaProgram& program) {
    const ComputeResource resources[] = {
        {.binding = HW_BINDING_GAMMA_LINEAR,
         .image = {.sampler = *sampler,
                   .imageView = *bits,
                   .imageLayout = ::vk::ImageLayout::eShaderReadOnlyOptimal}},
        {.binding = HW_BINDING_GAMMA_CODES,
         .buffer = {.buffer = *codes.buffer, .offset = 0, .range = VK_WHOLE_SIZE}},
        {.binding = HW_BINDING_GAMMA_TABLE, .texelBuffer = *table}};
    return ComputePass(context, program.program, resources);
}

// The table as an R8_UINT texel buffer (a float intermediate's is one unused zero word: the
// binding needs a buffer all the same).
vk::Buffer uploadTable(const vk::Context& context, const std::vector<std::uint8_t>& codes) {
    const std::size_t bytes = std::max<std::size_t>((codes.size() + 3) / 4 * 4, 4);
    vk::Buffer table = vk::createBuffer(
        context, bytes, ::vk::BufferUsageFlagBits::eUniformTexelBuffer, vk::MemoryUse::Upload);
    std::memset(table.mapped, 0, bytes);
    if (!codes.empty()) std::memcpy(table.mapped, codes.data(), codes.size());
    return table;
}

// The program a pass runs: the caller's, checked against the variant, or one compiled here.
GammaProgram programFor(const vk::Context& context, const GammaVariant& variant,
                        const GammaProgram* program) {
    if (!program) return compileGamma(context, variant, vk::loadModule("gamma.comp"));
    if (program->variant != variant)
        throw std::logic_error("gamma pass: a program compiled for another variant");
    return *program;
}

} // namespace

// One row per workgroup, as narrow as the row allows (a multiple of 8, lavapipe's vector width):
// a group that overhangs the row wastes its lanes.
GammaVariant gammaVariantFor(const vk::Context& context, GammaVariant variant,
                             ::vk::Format intermediate, std::uint32_t width) {
    const auto& limits = context.properties.limits;
    const std::uint32_t widest =
        std::min(limits.maxComputeWorkGroupSize[0], limits.maxComputeWorkGroupInvocations) / 8 * 8;
    const std::uint32_t perRow =
        (width + HW_GAMMA_PIXELS_PER_INVOCATION - 1) / HW_GAMMA_PIXELS_PER_INVOCATION;
    variant.read = bitsRead(intermediate).read;
    variant.groupX = std::min((perRow + 7) / 8 * 8, widest);
    variant.groupY = 1;
    return variant;
}

GammaProgram compileGamma(const vk::Context& context, const GammaVariant& variant,
                          const shader::Words& module, bool cached) {
    const ::vk::SpecializationInfo specialization{.mapEntryCount = std::size(kGammaEntries),
                                                  .pMapEntries = kGammaEntries,
                                                  .dataSize = sizeof(GammaVariant),
                                                  .pData = &variant};
    return {variant, std::make_shared<const ComputeProgram>(context, "gamma.comp", module,
                                                            &specialization, cached)};
}

std::vector<std::uint8_t> gammaCodeTable(::vk::Format intermediate, std::int32_t transfer,
                                         double gammaValue) {
    auto code = [&](double x) {
        return std::uint8_t(std::lround(255 * shading::encodeTransfer(transfer, x, gammaValue)));
    };
    std::vector<std::uint8_t> table;
    switch (bitsRead(intermediate).read) {
    case HW_GAMMA_READ_HALF:
        for (std::uint32_t bits = 0; bits < HW_GAMMA_HALF_ENTRIES; ++bits)
            table.push_back(code(halfValue(bits)));
        break;
    case HW_GAMMA_READ_UNORM8:
        for (int byte = 0; byte < 256; ++byte)
            table.push_back(code(byte / 255.0));
        break;
    default:
        break;
    }
    return table;
}

GammaPass::GammaPass(const vk::Context& context, const vk::Image& linear, const vk::Buffer& codes,
                     const GammaVariant& variant, double gammaValue, const GammaProgram* program)
    : sampler_(context.device.createSampler(
          {.magFilter = ::vk::Filter::eNearest, .minFilter = ::vk::Filter::eNearest})),
      bitsView_(context.device.createImageView(
          {.image = *linear.image,
           .viewType = ::vk::ImageViewType::e2D,
           .format = bitsRead(linear.desc.format).view,
           .subresourceRange = {.aspectMask = ::vk::ImageAspectFlagBits::eColor,
                                .baseMipLevel = 0,
                                .levelCount = 1,
                                .baseArrayLayer = 0,
                                .layerCount = 1}})),
      table_(
          uploadTable(context, gammaCodeTable(linear.desc.format, variant.transfer, gammaValue))),
      tableView_(context.device.createBufferView(
          {.buffer = *table_.buffer, .format = ::vk::Format::eR8Uint, .range = VK_WHOLE_SIZE})),
      variant_(gammaVariantFor(context, variant, linear.desc.format, linear.desc.extent.width)),
      pass_(createPass(context, sampler_, bitsView_, tableView_, codes,
                       programFor(context, variant_, program))),
      extent_(linear.desc.extent), gammaValue_(float(gammaValue)) {}

void GammaPass::record(const ::vk::raii::CommandBuffer& cmd) const {
    const std::uint32_t groupPixels = variant_.groupX * HW_GAMMA_PIXELS_PER_INVOCATION;
    pass_.dispatch(cmd, (extent_.width + groupPixels - 1) / groupPixels,
                   (extent_.height + variant_.groupY - 1) / variant_.groupY, 1,
                   PushConstants{extent_.width, extent_.height, gammaValue_});
}

std::string describeGamma(const GammaVariant& variant) {
    return "transfer=" + std::to_string(variant.transfer) + ", workgroup " +
           std::to_string(variant.groupX) + "x" + std::to_string(variant.groupY) +
           ", integer view in, " + (variant.read == HW_GAMMA_READ_FLOAT ? "curve" : "code table") +
           ", " + (variant.bgra ? "BGRA8" : "RGBA8") + " storage buffer out";
}

std::string GammaPass::describe() const {
    return "pass gamma: compute, " + describeGamma(variant_);
}

} // namespace halfway::render
