// The device test fixture and the render-vs-reference helper.
#include "device_fixture.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "render/decode_table.h"

namespace halfway::test {

std::unique_ptr<vk::Context> DeviceTest::context_;

void DeviceTest::SetUpTestSuite() {
    if (!context_)
        context_ = std::make_unique<vk::Context>(vk::createContext({.validation = true}));
}
void DeviceTest::TearDownTestSuite() {}
void DeviceTest::SetUp() {
    messagesBefore_ = context().validationMessages();
}
void DeviceTest::TearDown() {
    EXPECT_EQ(context().validationMessages(), messagesBefore_)
        << "the validation layer reported messages (stderr)";
}
vk::Context& DeviceTest::context() {
    return *context_;
}

std::filesystem::path sourceDir() {
    const char* dir = std::getenv("HALFWAY_SOURCE_DIR");
    return dir ? dir : HALFWAY_TEST_SOURCE_DIR;
}

std::filesystem::path testOutputDir() {
    std::filesystem::path dir = std::filesystem::path(HALFWAY_TEST_BINARY_DIR) / "test-output";
    std::filesystem::create_directories(dir);
    return dir;
}

nlohmann::json baseScene() {
    return nlohmann::json::parse(R"({
      "camera": {"position": [0, 1, 3], "target": [0, -0.5, 0], "fov_y": 50},
      "background": [0.02, 0.03, 0.04],
      "attenuation": "inverse-square",
      "lights": [{"position": [0.5, 0.5, 0.5], "color": [2, 1.5, 1]}],
      "objects": [{"type": "quad", "center": [0, -0.5, 0], "normal": [0, 1, 0], "tangent": [1, 0, 0],
                   "size": [6, 6],
                   "material": {"albedo": [0.8, 0.6, 0.4], "ambient": 0.05,
                                "specular": {"model": "blinn-phong", "shininess": 32, "color": [0.5, 0.5, 0.5]}}}]
    })");
}

scene::Scene sceneFrom(const nlohmann::json& json) {
    return scene::parseScene(json.dump(), sourceDir() / "tests" / "inline.json");
}

namespace {

// Display-code error as a heat map: black 0, blue 1, yellow 2, red > 2; edge pixels grey.
image::Image8 errorMap(const reference::Result& ref, const image::Image8& refDisplay,
                       const image::Image8& display) {
    image::Image8 map{ref.width, ref.height,
                      std::vector<std::uint8_t>(refDisplay.rgba.size(), 255)};
    for (std::size_t p = 0; p < std::size_t(ref.width) * ref.height; ++p) {
        int worst = 0;
        for (int c = 0; c < 3; ++c)
            worst = std::max(
                worst, std::abs(int(display.rgba[p * 4 + c]) - int(refDisplay.rgba[p * 4 + c])));
        std::array<std::uint8_t, 3> color = worst == 0   ? std::array<std::uint8_t, 3>{0, 0, 0}
                                            : worst == 1 ? std::array<std::uint8_t, 3>{40, 60, 255}
                                            : worst == 2 ? std::array<std::uint8_t, 3>{255, 220, 0}
                                                         : std::array<std::uint8_t, 3>{255, 0, 0};
        if (ref.edge[p]) color = {90, 90, 90};
        std::copy(color.begin(), color.end(), map.rgba.begin() + p * 4);
    }
    return map;
}

} // namespace

Comparison renderAndCompare(vk::Context& context, const scene::Scene& scene,
                            const scene::ResolvedOutput& output, int width, int height,
                            const std::string& name, const reference::Tolerances& tolerances) {
    Comparison result;
    render::Renderer renderer(context, scene,
                              {.width = width,
                               .height = height,
                               .output = output,
                               .readDisplay = true,
                               .readLinear = true});
    result.device = renderer.render(1);
    // Textured scenes: the device's own sRGB decode, bilinear weights quantized as the device
    // does (subTexelPrecisionBits) and the sample position allowed that same slack.
    static const std::array<double, 256> decode = render::readSrgbDecodeTable(context);
    const int subTexelBits = int(context.properties.limits.subTexelPrecisionBits);
    reference::Options options{.width = width,
                               .height = height,
                               .output = output,
                               .srgbDecode = decode,
                               .uvSlackTexels = std::ldexp(1.0, -subTexelBits),
                               .subTexelBits = subTexelBits,
                               .filteredUnormSlack = 1.0 / 255};
    result.reference = reference::render(scene, options);
    result.referenceDisplay = reference::encodeDisplay(result.reference, output);
    result.figures =
        reference::compareImages(result.reference, result.referenceDisplay, result.device.linear,
                                 result.device.display, tolerances, &output);
    if (!result.figures.within(tolerances)) {
        auto dir = testOutputDir();
        image::writePng(dir / (name + "_device.png"), result.device.display);
        image::writePng(dir / (name + "_reference.png"), result.referenceDisplay);
        image::writePng(dir / (name + "_error.png"),
                        errorMap(result.reference, result.referenceDisplay, result.device.display));
    }
    return result;
}

} // namespace halfway::test
