// Shared by the tests that render: one lavapipe context with the validation layer on for the
// whole suite, a check that each test left the layer silent, and render-vs-reference helpers
// that write the images and an error map into build/test-output/ when a comparison fails.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app/comparison.h"
#include "image/image.h"
#include "reference/compare.h"
#include "reference/reference.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "vk/context.h"

namespace halfway::test {

class DeviceTest : public ::testing::Test {
  protected:
    static void SetUpTestSuite();
    static void TearDownTestSuite();
    void SetUp() override;
    void TearDown() override;
    static vk::Context& context();

  private:
    static std::unique_ptr<vk::Context> context_;
    int messagesBefore_ = 0;
};

std::filesystem::path sourceDir();
std::filesystem::path testOutputDir();

// A small valid scene (one floor quad, one light) as JSON, for tests to modify.
nlohmann::json baseScene();
scene::Scene sceneFrom(const nlohmann::json& json);

using Comparison = app::Comparison;

// app::compareWithReference (mipmaps forced off, the device's decode and filtering slack); on
// a failure of the tolerances, writes NAME_device.png, NAME_reference.png, NAME_error.png.
Comparison renderAndCompare(vk::Context& context, const scene::Scene& scene,
                            const scene::ResolvedOutput& output, int width, int height,
                            const std::string& name, const reference::Tolerances& tolerances = {});

} // namespace halfway::test
