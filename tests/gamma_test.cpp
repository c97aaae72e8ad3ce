// Output encodings (docs/shading.md): each mode's display codes against the exact encode of its own
// linear radiance, the compute pass on a synthetic float image with the hard values, and the
// lecture's numbers.
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <stdexcept>

#include "device_fixture.h"
#include "render/gamma_pass.h"
#include "shading.h"
#include "shading/shading_constants.h"
#include "vk/commands.h"
#include "vk/resources.h"
#include "vk/shader_module.h"

namespace halfway::test {
namespace {

// True where 255·T(x) lies within 1e-3 of a rounding tie: there either neighbour is right.
bool nearTie(double x, const scene::ResolvedOutput& output) {
    double v = 255.0 * double(reference::encodeCode(x, output)); // only to get the mode's curve
    (void)v;
    int transfer = output.transfer == scene::Transfer::Power ? shading::kTransferPower
                                                             : shading::kTransferSrgb;
    double scaled = 255.0 * (output.gamma == scene::GammaMode::Off
                                 ? shading::saturateDisplay(x)
                                 : shading::encodeTransfer(transfer, x, output.gammaValue));
    return std::abs(scaled - std::floor(scaled) - 0.5) < 1e-3;
}

class GammaTest : public DeviceTest {
  protected:
    // Runs the pass on a width×height image of `format` holding `texels` (tightly packed);
    // returns each pixel's packed RGBA8 codes.
    std::vector<std::uint32_t> encode(::vk::Format format, std::uint32_t width,
                                      std::uint32_t height, const void* texels, std::size_t bytes,
                                      const render::GammaVariant& variant, double gammaValue) {
        using Usage = ::vk::ImageUsageFlagBits;
        vk::Image image =
            vk::createImage(context(), {.format = format,
                                        .extent = {width, height},
                                        .usage = Usage::eSampled | Usage::eTransferDst,
                                        .flags = ::vk::ImageCreateFlagBits::eMutableFormat});
        vk::Buffer staging = vk::createBuffer(
            context(), bytes, ::vk::BufferUsageFlagBits::eTransferSrc, vk::MemoryUse::Upload);
        std::memcpy(staging.mapped, texels, bytes);
        const std::size_t pixels = std::size_t(width) * height;
        vk::Buffer codes =
            vk::createBuffer(context(), pixels * 4, ::vk::BufferUsageFlagBits::eStorageBuffer,
                             vk::MemoryUse::Readback);
        render::GammaPass pass(context(), image, codes, variant, gammaValue);
        vk::submitAndWait(context(), [&](const ::vk::raii::CommandBuffer& cmd) {
            vk::imageBarrier(cmd, *image.image, vk::ImageState::Undefined,
                             vk::ImageState::TransferDst);
            ::vk::BufferImageCopy region{
                .imageSubresource = {.aspectMask = ::vk::ImageAspectFlagBits::eColor,
                                     .layerCount = 1},
                .imageExtent = {width, height, 1}};
            cmd.copyBufferToImage(*staging.buffer, *image.image,
                                  ::vk::ImageLayout::eTransferDstOptimal, region);
            vk::imageBarrier(cmd, *image.image, vk::ImageState::TransferDst,
                             vk::ImageState::ComputeSampled);
            pass.record(cmd);
            vk::memoryBarrier(cmd, vk::MemoryState::ComputeWrite, vk::MemoryState::HostRead);
        });
        std::vector<std::uint32_t> out(pixels);
        std::memcpy(out.data(), codes.mapped, pixels * 4);
        return out;
    }

    // Largest |device code − exact code of the device's own radiance| over non-tie channels.
    int worstCodeError(const scene::Scene& s, scene::OutputOptions options, int* ties = nullptr) {
        auto output = scene::resolveOutput(s.output, options);
        render::Renderer renderer(context(), s,
                                  {.width = 160,
                                   .height = 90,
                                   .output = output,
                                   .readDisplay = true,
                                   .readLinear = true});
        auto out = renderer.render(1);
        int worst = 0;
        for (std::size_t p = 0; p < std::size_t(160) * 90; ++p) {
            for (int c = 0; c < 3; ++c) {
                double x = out.linear.rgba[p * 4 + c];
                // The UNORM intermediate rounds too: the tie rule applies to that rounding.
                bool quantizeTie = false;
                if (output.gamma == scene::GammaMode::Compute &&
                    output.intermediate == scene::Intermediate::Rgba8) {
                    const double scaled = shading::saturateDisplay(x) * 255.0;
                    quantizeTie = std::abs(scaled - std::floor(scaled) - 0.5) < 1e-3;
                    x = std::nearbyint(scaled) / 255.0; // what the UNORM intermediate stores
                }
                if (quantizeTie || nearTie(x, output)) {
                    if (ties) ++*ties;
                    continue;
                }
                worst = std::max(worst, std::abs(int(out.display.rgba[p * 4 + c]) -
                                                 int(reference::encodeCode(x, output))));
            }
        }
        return worst;
    }
    scene::Scene textured() {
        scene::Scene s = scene::loadScene(sourceDir() / "scenes" / "gamma_correction.json");
        return s;
    }
};

// A program compiled ahead (on a scene resources' worker) serves only the variant it was compiled
// for: the pass refuses one of another width's workgroup or another transfer.
TEST_F(GammaTest, APassRefusesAProgramOfAnotherVariant) {
    using Usage = ::vk::ImageUsageFlagBits;
    const vk::Image image =
        vk::createImage(context(), {.format = ::vk::Format::eR16G16B16A16Sfloat,
                                    .extent = {64, 4},
                                    .usage = Usage::eSampled,
                                    .flags = ::vk::ImageCreateFlagBits::eMutableFormat});
    const vk::Buffer codes = vk::createBuffer(
        context(), 64 * 4 * 4, ::vk::BufferUsageFlagBits::eStorageBuffer, vk::MemoryUse::Readback);
    const render::GammaVariant caller{.transfer = shading::kTransferSrgb};
    const shader::Words module = vk::loadModule("gamma.comp");
    const render::GammaProgram fits = render::compileGamma(
        context(),
        render::gammaVariantFor(context(), caller, ::vk::Format::eR16G16B16A16Sfloat, 64), module,
        /*cached=*/false);
    EXPECT_NO_THROW(render::GammaPass(context(), image, codes, caller, 2.2, &fits));
    const render::GammaProgram wider = render::compileGamma(
        context(),
        render::gammaVariantFor(context(), caller, ::vk::Format::eR16G16B16A16Sfloat, 4096),
        module);
    EXPECT_THROW(render::GammaPass(context(), image, codes, caller, 2.2, &wider), std::logic_error);
    const render::GammaVariant power{.transfer = shading::kTransferPower};
    EXPECT_THROW(render::GammaPass(context(), image, codes, power, 2.2, &fits), std::logic_error);
}

TEST_F(GammaTest, ExactModesEqualTheEncodeOfTheirOwnRadiance) {
    scene::Scene s = textured();
    EXPECT_EQ(worstCodeError(s, {.gamma = scene::GammaMode::Off}), 0);
    EXPECT_EQ(worstCodeError(s, {.gamma = scene::GammaMode::Shader}), 0);
    EXPECT_EQ(worstCodeError(s, {.gamma = scene::GammaMode::Shader,
                                 .transfer = scene::Transfer::Power,
                                 .gammaValue = 2.2}),
              0);
    EXPECT_EQ(worstCodeError(s, {.gamma = scene::GammaMode::Compute,
                                 .intermediate = scene::Intermediate::Rgba32f}),
              0);
    EXPECT_EQ(worstCodeError(s, {.gamma = scene::GammaMode::Compute,
                                 .transfer = scene::Transfer::Power,
                                 .gammaValue = 2.8,
                                 .intermediate = scene::Intermediate::Rgba32f}),
              0);
    EXPECT_EQ(worstCodeError(s, {.gamma = scene::GammaMode::Compute,
                                 .intermediate = scene::Intermediate::Rgba8}),
              0);
}

TEST_F(GammaTest, ApproximateModesWithinOneCode) {
    scene::Scene s = textured();
    EXPECT_LE(worstCodeError(s, {.gamma = scene::GammaMode::Srgb}), 1); // the driver's encoder
    EXPECT_LE(worstCodeError(s, {.gamma = scene::GammaMode::Compute,
                                 .intermediate = scene::Intermediate::Rgba16f}),
              1);
}

TEST_F(GammaTest, LinearHalfGivesTheLecturesCodes) {
    // A quad filling the view lit by ambient only: radiance exactly 0.5 everywhere it covers.
    auto json = baseScene();
    json["lights"] = nlohmann::json::array();
    json["camera"] = {{"position", {0, 3, 0.001}}, {"target", {0, -0.5, 0}}};
    json["objects"][0]["size"] = {100, 100};
    json["objects"][0]["material"] = {{"albedo", {0.5, 0.5, 0.5}}, {"ambient", 1}};
    scene::Scene s = sceneFrom(json);
    auto code = [&](scene::GammaMode mode) {
        render::Renderer r(context(), s,
                           {.width = 8,
                            .height = 8,
                            .output = scene::resolveOutput(s.output, {.gamma = mode}),
                            .readDisplay = true});
        return int(r.render(1).display.rgba[(4 * 8 + 4) * 4]);
    };
    EXPECT_EQ(code(scene::GammaMode::Off), 128);
    int srgb = code(scene::GammaMode::Srgb);
    EXPECT_TRUE(srgb == 187 || srgb == 188) << srgb;
    EXPECT_EQ(code(scene::GammaMode::Shader), 188);
    EXPECT_EQ(code(scene::GammaMode::Compute), 188);
}

TEST_F(GammaTest, Power22AndSrgbDifferByUpToNineCodesNearBlack) {
    scene::ResolvedOutput srgb{.gamma = scene::GammaMode::Shader};
    scene::ResolvedOutput power{
        .gamma = scene::GammaMode::Shader, .transfer = scene::Transfer::Power, .gammaValue = 2.2};
    int worst = 0;
    double at = 0;
    for (double x = 0; x <= 0.01; x += 1e-6) {
        int d =
            std::abs(int(reference::encodeCode(x, srgb)) - int(reference::encodeCode(x, power)));
        if (d > worst) {
            worst = d;
            at = x;
        }
    }
    EXPECT_EQ(worst, 9);
    EXPECT_NEAR(at, 0.0013, 1e-4);
}

// The gamma pass alone on a float image holding [0, 1] densely and the hard values.
TEST_F(GammaTest, ComputePassEncodesSyntheticImageExactly) {
    const float inf = std::numeric_limits<float>::infinity();
    std::vector<float> values = {
        0.0f,  1.0f,    -0.0f,      1e-40f,  1e-45f,
        2.0f,  1e30f,   inf,        -inf,    std::numeric_limits<float>::quiet_NaN(),
        -0.5f, -1e-30f, 0.0031308f, 0.04045f};
    const int dense = 65536;
    for (int i = 0; i <= dense; ++i)
        values.push_back(float(i) / dense);
    const std::uint32_t width = 256, height = std::uint32_t((values.size() + width - 1) / width);
    values.resize(std::size_t(width) * height, 0.5f);

    std::vector<float> texels(values.size() * 4);
    for (std::size_t i = 0; i < values.size(); ++i)
        for (int c = 0; c < 4; ++c)
            texels[i * 4 + c] = values[i];
    for (auto transfer : {scene::Transfer::Srgb, scene::Transfer::Power}) {
        scene::ResolvedOutput output{.gamma = scene::GammaMode::Compute,
                                     .transfer = transfer,
                                     .gammaValue = 2.2,
                                     .intermediate = scene::Intermediate::Rgba32f};
        const std::vector<std::uint32_t> out = encode(
            ::vk::Format::eR32G32B32A32Sfloat, width, height, texels.data(),
            texels.size() * sizeof(float), {.transfer = shading::transferConstant(transfer)}, 2.2);
        int mismatches = 0, ties = 0;
        for (std::size_t i = 0; i < values.size(); ++i) {
            double x = values[i];
            int expected =
                std::isnan(x)
                    ? 0
                    : reference::encodeCode(x, output); // NaN → 0 (the encode clamps first)
            if (!std::isnan(x) && nearTie(x, output)) {
                ++ties;
                continue;
            }
            const int code = int(out[i] & 0xFF), alpha = int(out[i] >> 24);
            if (code != expected || alpha != 255) ++mismatches;
            if (code != expected && mismatches < 5)
                ADD_FAILURE() << "value " << x << ": code " << code << ", exact " << expected;
        }
        EXPECT_EQ(mismatches, 0);
        EXPECT_LT(ties, int(values.size()) / 100);
    }
}

TEST_F(GammaTest, Rgba8IntermediateBandsTheDarkCodes) {
    // A floor lit at a low angle: a smooth ramp from about 1 down to black. Count distinct
    // output codes among the pixels whose linear radiance is in the darkest 10% of [0, 1].
    auto json = baseScene();
    json["lights"][0] = {{"position", {0, 0, -3}}, {"color", {1, 1, 1}}};
    json["attenuation"] = "none";
    json["background"] = {0, 0, 0}; // excluded by the > 0 test below
    json["objects"][0]["size"] = {400, 400};
    json["objects"][0]["material"] = {{"albedo", {1, 1, 1}}, {"specular", {{"color", {0, 0, 0}}}}};
    scene::Scene s = sceneFrom(json);
    auto distinctDark = [&](scene::Intermediate intermediate) {
        auto output = scene::resolveOutput(
            s.output, {.gamma = scene::GammaMode::Compute, .intermediate = intermediate});
        render::Renderer r(context(), s,
                           {.width = 320,
                            .height = 180,
                            .output = output,
                            .readDisplay = true,
                            .readLinear = true});
        auto out = r.render(1);
        std::set<int> codes;
        for (std::size_t p = 0; p < std::size_t(320) * 180; ++p)
            if (out.linear.rgba[p * 4] > 0 && out.linear.rgba[p * 4] < 0.1f)
                codes.insert(out.display.rgba[p * 4]);
        return int(codes.size());
    };
    int rgba8 = distinctDark(scene::Intermediate::Rgba8),
        rgba16f = distinctDark(scene::Intermediate::Rgba16f);
    // An 8-bit linear intermediate holds only 26 values below 0.1 (codes 0..25), so at most 26
    // outputs; fp16 keeps the ramp's gradations.
    EXPECT_LE(rgba8, 26);
    EXPECT_GE(rgba16f, 2 * rgba8) << "rgba8 " << rgba8 << ", rgba16f " << rgba16f;
    RecordProperty("dark_codes_rgba8", rgba8);
    RecordProperty("dark_codes_rgba16f", rgba16f);
    std::printf("distinct dark codes: rgba8 %d, rgba16f %d\n", rgba8, rgba16f);
}

// The gamma pass's tables on every value an rgba16f or rgba8 intermediate can hold: each half
// bit pattern (negative, NaN, ±Inf and denormals included) in each channel, and each byte, must
// give the CPU reference's code exactly, under every transfer and both byte orders.
class GammaTableTest : public GammaTest {
  protected:
    struct Case {
        scene::Transfer transfer;
        double gammaValue;
        bool bgra;
    };
    static std::vector<Case> cases() {
        return {{scene::Transfer::Srgb, 2.2, false},     {scene::Transfer::Srgb, 2.2, true},
                {scene::Transfer::Power, 2.2, false},    {scene::Transfer::Power, 1.7, false},
                {scene::Transfer::SrgbSqrt, 2.2, false}, {scene::Transfer::SrgbPoly, 2.2, false},
                {scene::Transfer::SrgbNear, 2.2, false}};
    }
    static std::int32_t transferConstant(scene::Transfer transfer) {
        return shading::transferConstant(transfer);
    }
    // The reference's code; for a fast curve, the code of that curve in double (what the
    // pass's table holds), since the reference encodes with the exact curve it approximates.
    static int expectedCode(double x, const scene::ResolvedOutput& output) {
        const int own = shading::transferConstant(output.transfer);
        if (own == shading::targetTransferConstant(output.transfer))
            return int(reference::encodeCode(x, output));
        return int(std::lround(255.0 * shading::encodeTransfer(own, x, output.gammaValue)));
    }
    // Counts channels whose code differs from `expected(channel value)`, reporting the first few.
    template <typename Value, typename Expected>
    static int mismatches(const std::vector<std::uint32_t>& out, const std::vector<Value>& values,
                          bool bgra, Expected expected) {
        int wrong = 0;
        for (std::size_t p = 0; p < out.size(); ++p) {
            for (int c = 0; c < 3; ++c) {
                const int byte = bgra ? 2 - c : c;
                const int code = int((out[p] >> (8 * byte)) & 0xFF);
                const int want = expected(values[p * 4 + c]);
                if (code != want && ++wrong <= 5)
                    ADD_FAILURE() << "channel " << c << " value " << std::hex << +values[p * 4 + c]
                                  << std::dec << ": code " << code << ", reference " << want;
            }
            if ((out[p] >> 24) != 255 && ++wrong <= 5) ADD_FAILURE() << "alpha of pixel " << p;
        }
        return wrong;
    }
    // Every texel through the pass under every case: each channel's code equals expectedCode of
    // the texel's value (valueOf: its bits as a number).
    template <typename Texel, typename ValueOf>
    void expectEveryCode(::vk::Format format, std::uint32_t width, std::uint32_t height,
                         const std::vector<Texel>& texels, scene::Intermediate intermediate,
                         ValueOf valueOf) {
        for (const Case& k : cases()) {
            SCOPED_TRACE("transfer " + std::string(scene::name(k.transfer)) + " G " +
                         std::to_string(k.gammaValue) + (k.bgra ? " BGRA" : " RGBA"));
            const scene::ResolvedOutput output{.gamma = scene::GammaMode::Compute,
                                               .transfer = k.transfer,
                                               .gammaValue = k.gammaValue,
                                               .intermediate = intermediate};
            const auto out = encode(
                format, width, height, texels.data(), texels.size() * sizeof(Texel),
                {.transfer = transferConstant(k.transfer), .bgra = k.bgra ? VK_TRUE : VK_FALSE},
                k.gammaValue);
            EXPECT_EQ(mismatches(out, texels, k.bgra,
                                 [&](Texel t) { return expectedCode(valueOf(t), output); }),
                      0);
        }
    }
};

// The value of a half's bits (exact in double).
double halfValue(std::uint16_t bits) {
    const int exponent = (bits >> 10) & 31;
    const int mantissa = bits & 1023;
    double magnitude = exponent == 31  ? (mantissa ? std::numeric_limits<double>::quiet_NaN()
                                                   : std::numeric_limits<double>::infinity())
                       : exponent == 0 ? std::ldexp(mantissa, -24)
                                       : std::ldexp(1024 + mantissa, exponent - 25);
    return (bits & 0x8000) ? -magnitude : magnitude;
}

// One RGBA texel per bit pattern of T; channel c of texel p holds pattern p + c·(count / 3)
// (mod count), so every pattern passes through every channel. Alpha is `one`.
template <typename T> std::vector<T> everyPatternInEveryChannel(T one) {
    constexpr std::uint32_t count = 1u << (8 * sizeof(T));
    std::vector<T> texels(count * 4);
    for (std::uint32_t p = 0; p < count; ++p) {
        for (std::uint32_t c = 0; c < 3; ++c)
            texels[p * 4 + c] = T(p + c * (count / 3));
        texels[p * 4 + 3] = one;
    }
    return texels;
}

TEST_F(GammaTableTest, EveryHalfGivesTheReferenceCode) {
    expectEveryCode(::vk::Format::eR16G16B16A16Sfloat, 256, 256,
                    everyPatternInEveryChannel<std::uint16_t>(0x3C00), scene::Intermediate::Rgba16f,
                    halfValue);
}

TEST_F(GammaTableTest, EveryByteGivesTheReferenceCode) {
    expectEveryCode(::vk::Format::eR8G8B8A8Unorm, 256, 1,
                    everyPatternInEveryChannel<std::uint8_t>(255), scene::Intermediate::Rgba8,
                    [](std::uint8_t byte) { return byte / 255.0; });
}

} // namespace
} // namespace halfway::test
