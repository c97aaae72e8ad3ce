// The device test fixture and the render-vs-reference helper.
#include "device_fixture.h"

#include <cstdlib>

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

Comparison renderAndCompare(vk::Context& context, const scene::Scene& scene,
                            const scene::ResolvedOutput& output, int width, int height,
                            const std::string& name, const reference::Tolerances& tolerances) {
    Comparison result =
        app::compareWithReference(context, scene, output, width, height, tolerances);
    if (!result.figures.within(tolerances)) {
        auto dir = testOutputDir();
        image::writePng(dir / (name + "_device.png"), result.device.display);
        image::writePng(dir / (name + "_reference.png"), result.referenceDisplay);
        image::writePng(dir / (name + "_error.png"),
                        reference::errorMap(result.reference, result.referenceDisplay,
                                            result.device.display, &output));
    }
    return result;
}

} // namespace halfway::test
