// The opt-in approximations (docs/accuracy.md, "Fast curves and decodes"): each within its
// documented error of the exact curve it stands for, on the CPU over the whole domain and on the
// device in the renders that use it.
#include <algorithm>
#include <cmath>

#include "device_fixture.h"
#include "shading.h"

namespace halfway::test {
namespace {

// The largest |255·(curve(x) − srgbEncode(x))| over [0, 1] in steps of 1e-6, in double.
template <typename Curve> double worstEncodeError(Curve curve) {
    double worst = 0;
    for (int i = 0; i <= 1000000; ++i) {
        const double x = i * 1e-6;
        worst = std::max(worst, 255.0 * std::abs(curve(x) - shading::srgbEncode(x)));
    }
    return worst;
}

TEST(FastCurves, EachWithinItsDocumentedErrorOfExactSrgb) {
    EXPECT_LE(worstEncodeError(shading::srgbEncodeSqrt), 0.41);
    EXPECT_LE(worstEncodeError(shading::srgbEncodePoly), 0.42);
    const double near = worstEncodeError(shading::srgbEncodeNear);
    EXPECT_LE(near, 0.0018);
    EXPECT_GT(near, 0.0) << "srgb-near is a fit, not the exact curve";
}

TEST(FastCurves, NearRoundsToTheExactCodeAwayFromTies) {
    int differ = 0, nearTies = 0;
    for (int i = 0; i <= 1000000; ++i) {
        const double x = i * 1e-6;
        const double exact = 255.0 * shading::srgbEncode(x);
        const bool tie = std::abs(exact - std::floor(exact) - 0.5) < 0.002;
        nearTies += tie;
        if (std::lround(255.0 * shading::srgbEncodeNear(x)) != std::lround(exact)) {
            ++differ;
            EXPECT_TRUE(tie) << "x = " << x;
        }
    }
    EXPECT_LE(differ, nearTies);
}

TEST(FastCurves, NearAndFitAreMonotonicAndReachOne) {
    double lastEncode = 0, lastDecode = 0;
    for (int i = 0; i <= 1000000; ++i) {
        const double x = i * 1e-6;
        const double e = shading::srgbEncodeNear(x), d = shading::srgbDecodeFit(x);
        ASSERT_GE(e, lastEncode) << x;
        ASSERT_GE(d, lastDecode) << x;
        lastEncode = e;
        lastDecode = d;
    }
    EXPECT_NEAR(shading::srgbEncodeNear(1.0), 1.0, 1e-9);
    EXPECT_NEAR(shading::srgbDecodeFit(1.0), 1.0, 1e-9);
    EXPECT_EQ(shading::srgbDecodeFit(0.0), 0.0);
}

TEST(FastCurves, DecodeFitWithinItsDocumentedRelativeError) {
    double worst = 0;
    for (int i = 1; i <= 1000000; ++i) {
        const double c = i * 1e-6;
        const double exact = shading::srgbDecode(c);
        worst = std::max(worst, std::abs(shading::srgbDecodeFit(c) - exact) / exact);
    }
    EXPECT_LE(worst, 0.0017);
    EXPECT_GT(worst, 0.0);
}

class ApproximationTest : public DeviceTest {
  protected:
    static constexpr int kWidth = 320, kHeight = 180;
    static scene::Scene textured() {
        return scene::loadScene(sourceDir() / "scenes" / "gamma_correction.json");
    }
    render::RenderOutput render(const scene::Scene& s, const scene::ResolvedOutput& output,
                                scene::ShaderKind shader = scene::ShaderKind::Specialized) {
        return render::Renderer(context(), s,
                                {.width = kWidth,
                                 .height = kHeight,
                                 .output = output,
                                 .readDisplay = true,
                                 .readLinear = true,
                                 .shader = shader})
            .render(1);
    }
};

int worstDifference(const image::Image8& a, const image::Image8& b) {
    int worst = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i)
        worst = std::max(worst, std::abs(int(a.rgba[i]) - int(b.rgba[i])));
    return worst;
}

// srgb-near in the fragment shader and in the compute pass: each channel's code is the exact
// encode of the device's own radiance, except within 0.003 code of a tie (0.0018 of the fit
// plus float rounding).
TEST_F(ApproximationTest, SrgbNearGivesTheExactCodesAwayFromTies) {
    const scene::Scene s = textured();
    for (auto gamma : {scene::GammaMode::Shader, scene::GammaMode::Compute}) {
        const auto output =
            scene::resolveOutput(s.output, {.gamma = gamma,
                                            .transfer = scene::Transfer::SrgbNear,
                                            .intermediate = scene::Intermediate::Rgba32f});
        const render::RenderOutput out = render(s, output);
        int wrong = 0, checked = 0;
        for (std::size_t p = 0; p < std::size_t(kWidth) * kHeight; ++p)
            for (int c = 0; c < 3; ++c) {
                const double x = out.linear.rgba[p * 4 + c];
                const double exact =
                    255.0 * shading::encodeTransfer(shading::kTransferSrgb, x, 2.2);
                if (std::abs(exact - std::floor(exact) - 0.5) < 0.003) continue;
                ++checked;
                wrong += int(out.display.rgba[p * 4 + c]) != int(std::lround(exact));
            }
        EXPECT_EQ(wrong, 0) << scene::name(gamma);
        // The background (linear 0.010022, display 25.495) is a tie in every channel.
        EXPECT_GT(checked, kWidth * kHeight);
    }
}

// Mean |a − b| over the colour channels of two display images.
double meanDifference(const image::Image8& a, const image::Image8& b) {
    double sum = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i)
        if (i % 4 != 3) sum += std::abs(int(a.rgba[i]) - int(b.rgba[i]));
    return sum / double(a.rgba.size() / 4 * 3);
}

// after-filter samples a UNORM view of the sRGB texture and decodes the filtered value. It is
// judged against the hardware decode's meaning with the exact curve (the reference's target):
// the order of filter and decode and the fit's 0.17% are its whole error, largest where
// neighbouring texels differ most (mipmaps are off in a comparison: wood grain seen from afar).
// Measured on lavapipe at 320×180: max 4 codes, mean 0.18, 0.55% of pixels off by more than one
// (docs/accuracy.md); the bounds hold that with little room. Against the device's own hardware
// decode it must be closer than the lecture's pow-2.2 decode, which is not a fit of sRGB.
TEST_F(ApproximationTest, AfterFilterIsCloseToTheHardwareDecode) {
    scene::Scene s = textured();
    for (auto& object : s.objects)
        if (object.material.texture) object.material.texture->mipmaps = false;
    const auto output =
        scene::resolveOutput(s.output, {.textureDecode = scene::TextureDecode::AfterFilter});
    const Comparison c = app::compareWithReference(context(), s, output, kWidth, kHeight, {});
    EXPECT_LE(c.figures.codeMax, 5) << c.figures.json();
    EXPECT_LE(c.figures.codeMean, 0.25) << c.figures.json();
    EXPECT_LE(c.figures.shareOverOneCode, 0.008) << c.figures.json();
    EXPECT_EQ(c.figures.nonFinite, 0);

    auto display = [&](scene::TextureDecode decode) {
        return render(s, scene::resolveOutput(s.output, {.textureDecode = decode})).display;
    };
    const image::Image8 hardware = display(scene::TextureDecode::Hardware);
    const double afterFilter = meanDifference(display(scene::TextureDecode::AfterFilter), hardware);
    const double pow22 = meanDifference(display(scene::TextureDecode::Shader), hardware);
    EXPECT_LT(afterFilter, 0.5 * pow22) << afterFilter << " vs " << pow22;
}

// The uber baseline reads the same switches at run time: its images equal the specialized
// pipelines' within one code for the new curve and decode too.
TEST_F(ApproximationTest, UberEqualsSpecializedForTheApproximations) {
    const scene::Scene s = textured();
    const scene::OutputOptions settings[] = {
        {.gamma = scene::GammaMode::Shader, .transfer = scene::Transfer::SrgbNear},
        {.gamma = scene::GammaMode::Compute, .transfer = scene::Transfer::SrgbNear},
        {.textureDecode = scene::TextureDecode::AfterFilter},
        {.gamma = scene::GammaMode::Shader,
         .transfer = scene::Transfer::SrgbNear,
         .textureDecode = scene::TextureDecode::AfterFilter}};
    for (const auto& setting : settings) {
        const auto output = scene::resolveOutput(s.output, setting);
        EXPECT_LE(worstDifference(render(s, output).display,
                                  render(s, output, scene::ShaderKind::Uber).display),
                  1)
            << scene::name(output.gamma) << " " << scene::name(output.transfer) << " "
            << scene::name(output.textureDecode);
    }
}

} // namespace
} // namespace halfway::test
