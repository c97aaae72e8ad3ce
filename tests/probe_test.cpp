// The pixel probe (reference/probe.h) at pixels whose answer is known, its agreement with
// reference::render(), the cut-off mask, and `halfway probe` as a user meets it (on lavapipe).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "reference/probe.h"
#include "reference/reference.h"
#include "run_halfway.h"
#include "scene/scene.h"

namespace {

namespace fs = std::filesystem;
using glm::dvec3;
using halfway::reference::LightProbe;
using halfway::reference::PixelProbe;
using halfway::test::Outcome;

fs::path dataFile(const std::string& name) {
    return fs::path(HALFWAY_TEST_SOURCE_DIR) / "tests" / "data" / name;
}

// Camera and light on the quad's normal line (light at height 1, camera at 2); 33×33, so that
// pixel (16, 16)'s ray is the camera's forward axis and meets the quad's centre.
const fs::path kOverhead = dataFile("probe_overhead.json");
// A low camera and a light between it and the quad's centre, Phong at shininess 0.5; 41×41, so
// that pixel (20, 20) meets the centre, and row 0 looks above the horizon.
const fs::path kGrazing = dataFile("probe_grazing.json");

halfway::reference::Options options(int width, int height) {
    return {.width = width, .height = height};
}

void expectNear(const dvec3& actual, const dvec3& expected, double tolerance,
                const std::string& what) {
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(actual[c], expected[c], tolerance) << what << "[" << c << "]";
}

void expectFinite(const PixelProbe& p) {
    auto finite = [](const dvec3& v) {
        return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
    };
    EXPECT_TRUE(finite(p.view) && finite(p.radiance));
    for (const LightProbe& l : p.lights) {
        EXPECT_TRUE(finite(l.toLight) && finite(l.reflect) && finite(l.halfway)) << l.index;
        for (double x :
             {l.distance, l.attenuation, l.nDotL, l.vDotR, l.nDotH, l.phong, l.blinnPhong})
            EXPECT_TRUE(std::isfinite(x)) << "light " << l.index;
    }
}

TEST(Probe, UnderTheLightSeenFromAboveIt) {
    const halfway::scene::Scene scene = halfway::scene::loadScene(kOverhead);
    const PixelProbe p = halfway::reference::probePixel(scene, options(33, 33), 16, 16);
    ASSERT_EQ(p.object, 0);
    expectNear(*p.position, dvec3(0), 1e-12, "position");
    expectNear(*p.normal, dvec3(0, 1, 0), 0, "normal");
    expectNear(p.view, dvec3(0, 1, 0), 1e-12, "view");
    ASSERT_EQ(p.lights.size(), 1u);
    const LightProbe& l = p.lights[0];
    EXPECT_EQ(l.index, 0);
    EXPECT_TRUE(l.enabled);
    expectNear(l.toLight, dvec3(0, 1, 0), 1e-12, "to_light");
    EXPECT_NEAR(l.distance, 1, 1e-12);
    EXPECT_NEAR(l.attenuation, 1, 1e-12); // inverse-square at d = 1
    EXPECT_NEAR(l.nDotL, 1, 1e-12);
    expectNear(l.reflect, dvec3(0, 1, 0), 1e-12, "reflect");
    EXPECT_NEAR(l.vDotR, 1, 1e-12);
    expectNear(l.halfway, dvec3(0, 1, 0), 1e-12, "halfway");
    EXPECT_NEAR(l.nDotH, 1, 1e-6);
    EXPECT_NEAR(l.phong, 1, 1e-9);
    EXPECT_NEAR(l.blinnPhong, 1, 1e-9);
    EXPECT_FALSE(l.cutOff);
    // albedo 0.5 · N·L 1 + specular 0.25 · 1, ambient 0, light 1 at attenuation 1.
    expectNear(p.radiance, dvec3(0.75), 1e-12, "radiance");
    const int code = halfway::reference::encodeCode(0.75, {});
    EXPECT_EQ(p.code, (std::array<int, 3>{code, code, code}));
}

// The same geometry on a tilted quad far from the origin: V = L by construction, so N·H = 1 up to
// rounding only.
TEST(Probe, UnderTheLightOnATiltedQuad) {
    const dvec3 n = glm::normalize(dvec3(1, 2, -0.5));
    const dvec3 t = glm::normalize(glm::cross(n, dvec3(0, 0, 1)));
    const dvec3 c(1000.25, -37.5, 12);
    auto json = [](const dvec3& v) { return nlohmann::json{v.x, v.y, v.z}; };
    const nlohmann::json scene = {
        {"camera",
         {{"position", json(c + 3.0 * n)}, {"target", json(c)}, {"up", json(t)}, {"fov_y", 30}}},
        {"attenuation", "inverse"},
        {"lights", {{{"position", json(c + 1.25 * n)}, {"color", {1, 1, 1}}}}},
        {"objects",
         {{{"type", "quad"},
           {"center", json(c)},
           {"normal", json(n)},
           {"tangent", json(t)},
           {"size", {2, 2}},
           {"material", {{"specular", {{"model", "phong"}, {"shininess", 7.5}}}}}}}}};
    const auto parsed = halfway::scene::parseScene(scene.dump(), "tilted.json");
    const PixelProbe p = halfway::reference::probePixel(parsed, options(31, 31), 15, 15);
    ASSERT_EQ(p.object, 0);
    expectNear(*p.position, c, 1e-9, "position");
    ASSERT_EQ(p.lights.size(), 1u);
    const LightProbe& l = p.lights[0];
    expectNear(l.toLight, p.view, 1e-9, "to_light against view");
    EXPECT_NEAR(l.distance, 1.25, 1e-9);
    EXPECT_NEAR(l.attenuation, 1 / 1.25, 1e-9);
    EXPECT_NEAR(l.nDotH, 1, 1e-6);
    EXPECT_NEAR(l.vDotR, 1, 1e-6);
    EXPECT_NEAR(l.phong, 1, 1e-5);
    EXPECT_NEAR(l.blinnPhong, 1, 1e-5);
    EXPECT_FALSE(l.cutOff);
}

// Light between a low camera and the point: R leans away from V (V·R < 0) while H still leans
// towards N, so Phong's term is cut and Blinn-Phong's is not.
TEST(Probe, GrazingViewIsInPhongsCutOff) {
    const halfway::scene::Scene scene = halfway::scene::loadScene(kGrazing);
    const PixelProbe p = halfway::reference::probePixel(scene, options(41, 41), 20, 20);
    ASSERT_EQ(p.object, 0);
    expectNear(*p.position, dvec3(0), 1e-12, "position");
    // The closed forms at P = 0: L towards (0, 1, 1.5), V towards (0, 0.3, 3).
    const dvec3 n(0, 1, 0), light = glm::normalize(dvec3(0, 1, 1.5)),
                            view = glm::normalize(dvec3(0, 0.3, 3));
    const dvec3 reflected = glm::reflect(-light, n), half = glm::normalize(light + view);
    expectNear(p.view, view, 1e-12, "view");
    ASSERT_EQ(p.lights.size(), 1u);
    const LightProbe& l = p.lights[0];
    expectNear(l.toLight, light, 1e-12, "to_light");
    EXPECT_NEAR(l.distance, std::sqrt(3.25), 1e-12);
    EXPECT_EQ(l.attenuation, 1); // attenuation none
    EXPECT_NEAR(l.nDotL, light.y, 1e-12);
    expectNear(l.reflect, reflected, 1e-12, "reflect");
    EXPECT_NEAR(l.vDotR, glm::dot(view, reflected), 1e-12);
    EXPECT_LT(l.vDotR, -0.5);
    expectNear(l.halfway, half, 1e-12, "halfway");
    EXPECT_NEAR(l.nDotH, half.y, 1e-12);
    EXPECT_TRUE(l.cutOff);
    EXPECT_EQ(l.phong, 0);
    EXPECT_NEAR(l.blinnPhong, std::sqrt(half.y), 1e-12); // (N·H)^0.5
    // Phong is the model in force: diffuse only, albedo 0.1 · N·L.
    expectNear(p.radiance, dvec3(0.1 * light.y), 1e-12, "radiance");
}

TEST(Probe, BackgroundHasNoObjectAndNoLights) {
    const halfway::scene::Scene scene = halfway::scene::loadScene(kGrazing);
    const PixelProbe p = halfway::reference::probePixel(scene, options(41, 41), 20, 0);
    EXPECT_FALSE(p.object);
    EXPECT_FALSE(p.position);
    EXPECT_FALSE(p.normal);
    EXPECT_TRUE(p.lights.empty());
    EXPECT_EQ(p.radiance, scene.background);
    EXPECT_NEAR(glm::length(p.view), 1, 1e-12);
    EXPECT_GT(p.view.z, 0); // towards the camera: back along a ray that looks down −z
    for (int c = 0; c < 3; ++c)
        EXPECT_EQ(p.code[c], halfway::reference::encodeCode(scene.background[c], {}));
}

// L = −V (the light mirrored through P from the camera, under the plane) has no halfway vector;
// a light exactly at P has no direction. Both give defined, finite numbers.
TEST(Probe, DegenerateGeometryIsFinite) {
    halfway::scene::Scene mirrored = halfway::scene::loadScene(
        fs::path(HALFWAY_TEST_SOURCE_DIR) / "scenes" / "hard" / "l_equals_minus_v.json");
    const PixelProbe p = halfway::reference::probePixel(mirrored, options(33, 33), 16, 16);
    ASSERT_EQ(p.object, 0);
    expectFinite(p);
    ASSERT_EQ(p.lights.size(), 1u);
    expectNear(p.lights[0].toLight, -p.view, 1e-9, "to_light against −view");
    EXPECT_EQ(p.lights[0].halfway, dvec3(0));
    EXPECT_EQ(p.lights[0].nDotH, 0);
    EXPECT_EQ(p.lights[0].blinnPhong, 0);
    EXPECT_FALSE(p.lights[0].cutOff);

    halfway::scene::Scene atP = halfway::scene::loadScene(kOverhead);
    atP.lights[0].position = dvec3(0);
    const PixelProbe q = halfway::reference::probePixel(atP, options(33, 33), 16, 16);
    expectFinite(q);
    EXPECT_EQ(q.lights[0].toLight, dvec3(0));
    EXPECT_EQ(q.lights[0].distance, 0);
    EXPECT_NEAR(q.lights[0].attenuation, 1e4, 1e-6); // 1/min_light_distance², 0.01
    EXPECT_EQ(q.lights[0].nDotL, 0);
    EXPECT_FALSE(q.lights[0].cutOff);
}

TEST(Probe, LightsOffAreListedAndAddNothing) {
    halfway::scene::Scene scene = halfway::scene::loadScene(kOverhead);
    scene.lights.push_back({.position = dvec3(0.2, 0.5, 0.1), .color = dvec3(0.5, 0.25, 1)});
    const auto o = options(33, 33);
    const PixelProbe both = halfway::reference::probePixel(scene, o, 16, 16);
    const PixelProbe second = halfway::reference::probePixel(scene, o, 16, 16, {false, true});
    ASSERT_EQ(second.lights.size(), 2u);
    EXPECT_FALSE(second.lights[0].enabled);
    EXPECT_TRUE(second.lights[1].enabled);
    EXPECT_EQ(second.lights[1].index, 1);
    EXPECT_EQ(second.lights[0].nDotH, both.lights[0].nDotH); // geometry kept
    halfway::scene::Scene only = scene;
    only.lights.erase(only.lights.begin());
    EXPECT_EQ(second.radiance, halfway::reference::probePixel(only, o, 16, 16).radiance);
    EXPECT_NE(second.radiance, both.radiance);

    scene.lights.clear();
    const PixelProbe none = halfway::reference::probePixel(scene, o, 16, 16);
    EXPECT_EQ(none.object, 0);
    EXPECT_TRUE(none.lights.empty());
    EXPECT_EQ(none.radiance, dvec3(0)); // ambient 0, no lights
}

// The probe is render()'s own pixel: same hit, same radiance, bit for bit, on a textured scene.
TEST(Probe, EqualsTheReferenceRender) {
    const halfway::scene::Scene scene = halfway::scene::loadScene(
        fs::path(HALFWAY_TEST_SOURCE_DIR) / "scenes" / "gamma_correction.json");
    const auto o = options(40, 24);
    const halfway::reference::Result image = halfway::reference::render(scene, o);
    const halfway::image::Image8 codes = halfway::reference::encodeDisplay(image, o.output);
    const halfway::reference::PixelProber prober(scene, o);
    int hits = 0;
    for (int y = 0; y < o.height; ++y) {
        for (int x = 0; x < o.width; ++x) {
            const PixelProbe p = prober.probe(x, y);
            const std::size_t i = static_cast<std::size_t>(y) * o.width + x;
            EXPECT_EQ(p.object.value_or(-1), image.hit[i]) << x << "," << y;
            hits += p.object.has_value();
            for (int c = 0; c < 3; ++c) {
                EXPECT_EQ(p.radiance[c], image.radiance[3 * i + c]) << x << "," << y;
                EXPECT_EQ(p.code[c], codes.rgba[4 * i + c]) << x << "," << y;
            }
        }
    }
    EXPECT_GT(hits, 0);
}

TEST(CutOffMask, MarksExactlyThePixelsWhoseProbeIsCutOff) {
    const halfway::scene::Scene scene = halfway::scene::loadScene(kGrazing);
    const auto o = options(41, 41);
    const std::vector<std::uint8_t> mask = halfway::reference::cutOffMask(scene, o);
    ASSERT_EQ(mask.size(), 41u * 41u);
    EXPECT_EQ(mask[20 * 41 + 20], 1);
    EXPECT_EQ(mask[0 * 41 + 20], 0); // background
    const halfway::reference::PixelProber prober(scene, o);
    int masked = 0;
    for (int y = 0; y < o.height; ++y) {
        for (int x = 0; x < o.width; ++x) {
            const PixelProbe p = prober.probe(x, y);
            const bool cut = std::any_of(p.lights.begin(), p.lights.end(),
                                         [](const LightProbe& l) { return l.cutOff; });
            EXPECT_EQ(mask[static_cast<std::size_t>(y) * o.width + x], cut) << x << "," << y;
            masked += cut;
        }
    }
    EXPECT_GT(masked, 0);
    EXPECT_LT(masked, 41 * 41); // the background and the near floor are not cut off

    // Blinn-Phong or not, the mask is geometry: the model does not change it.
    halfway::scene::Scene blinn = scene;
    blinn.objects[0].material.specular.model = halfway::scene::SpecularModel::BlinnPhong;
    EXPECT_EQ(halfway::reference::cutOffMask(blinn, o), mask);
}

// `halfway probe` on lavapipe.
class ProbeCli : public ::testing::Test {
  protected:
    static Outcome probe(const fs::path& scene, const std::string& args) {
        return halfway::test::runHalfway("probe " + scene.string() + " " + args);
    }
    // The JSON object of a successful --json run, with every key the contract lists.
    static nlohmann::json parse(const Outcome& run) {
        EXPECT_EQ(run.code, 0) << run.err;
        EXPECT_EQ(std::count(run.out.begin(), run.out.end(), '\n'), 1) << run.out;
        nlohmann::json j = nlohmann::json::parse(run.out);
        for (const char* key : {"pixel", "object", "position", "normal", "view", "lights",
                                "radiance", "code", "device"})
            EXPECT_TRUE(j.contains(key)) << key;
        EXPECT_TRUE(j["device"].contains("code") && j["device"].contains("radiance"));
        for (const auto& light : j["lights"]) {
            for (const char* key :
                 {"index", "to_light", "distance", "attenuation", "n_dot_l", "reflect", "v_dot_r",
                  "halfway", "n_dot_h", "specular", "cut_off"})
                EXPECT_TRUE(light.contains(key)) << key;
            EXPECT_TRUE(light["specular"]["phong"].is_number());
            EXPECT_TRUE(light["specular"]["blinn_phong"].is_number());
            for (const char* key : {"distance", "attenuation", "n_dot_l", "v_dot_r", "n_dot_h"})
                EXPECT_TRUE(light[key].is_number()) << key << " is not a finite number";
        }
        for (const char* key : {"radiance", "code", "view"})
            for (const auto& x : j[key])
                EXPECT_TRUE(x.is_number()) << key;
        return j;
    }
    // The device's code within the contract's one code of the reference's.
    static void expectDeviceMatches(const nlohmann::json& j) {
        for (int c = 0; c < 3; ++c) {
            EXPECT_LE(std::abs(j["device"]["code"][c].get<int>() - j["code"][c].get<int>()), 1)
                << j.dump();
            EXPECT_TRUE(j["device"]["radiance"][c].is_number());
        }
    }
};

TEST_F(ProbeCli, UnderTheLight) {
    for (const char* gamma : {"srgb", "compute"}) {
        const nlohmann::json j =
            parse(probe(kOverhead, "--pixel 16,16 --width 33 --height 33 --json --gamma " +
                                       std::string(gamma)));
        EXPECT_EQ(j["pixel"], (nlohmann::json{16, 16}));
        EXPECT_EQ(j["object"], 0);
        ASSERT_EQ(j["lights"].size(), 1u);
        EXPECT_NEAR(j["lights"][0]["n_dot_h"].get<double>(), 1, 1e-6);
        expectDeviceMatches(j);
    }
}

TEST_F(ProbeCli, CutOff) {
    const nlohmann::json j = parse(probe(kGrazing, "--pixel 20,20 --width 41 --height 41 --json"));
    ASSERT_EQ(j["lights"].size(), 1u);
    EXPECT_TRUE(j["lights"][0]["cut_off"].get<bool>());
    EXPECT_EQ(j["lights"][0]["specular"]["phong"].get<double>(), 0);
    EXPECT_GT(j["lights"][0]["specular"]["blinn_phong"].get<double>(), 0);
    expectDeviceMatches(j);
    // The same pixel under Blinn-Phong: the factors do not depend on the model in force.
    const nlohmann::json b = parse(
        probe(kGrazing, "--pixel 20,20 --width 41 --height 41 --json --specular blinn-phong"));
    EXPECT_EQ(b["lights"][0]["specular"], j["lights"][0]["specular"]);
    EXPECT_GT(b["radiance"][0].get<double>(), j["radiance"][0].get<double>());
    expectDeviceMatches(b);
}

TEST_F(ProbeCli, Background) {
    const nlohmann::json j = parse(probe(kGrazing, "--pixel 20,0 --width 41 --height 41 --json"));
    EXPECT_TRUE(j["object"].is_null());
    EXPECT_TRUE(j["position"].is_null());
    EXPECT_TRUE(j["lights"].empty());
    expectDeviceMatches(j);
}

TEST_F(ProbeCli, TableNamesTheTerms) {
    const Outcome run = probe(kGrazing, "--pixel 20,20 --width 41 --height 41");
    ASSERT_EQ(run.code, 0) << run.err;
    for (const char* word : {"object", "light 0", "V.R", "N.H", "cut off", "yes", "radiance",
                             "device code", "device - code"})
        EXPECT_NE(run.out.find(word), std::string::npos) << word << " missing:\n" << run.out;
}

TEST_F(ProbeCli, PixelOutsideOrMalformedIsAUsageError) {
    for (const char* pixel :
         {"41,0", "0,41", "-1,3", "99999999999999999999,0", "3", "a,b", "1,2,3", "1.5,2", ""}) {
        const Outcome run =
            probe(kGrazing, "--width 41 --height 41 --pixel '" + std::string(pixel) + "'");
        EXPECT_EQ(run.code, 2) << pixel << ": " << run.err;
        EXPECT_EQ(run.err.rfind("halfway: ", 0), 0u) << run.err;
        EXPECT_NE(run.err.find("--pixel"), std::string::npos) << run.err;
        EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
        EXPECT_EQ(run.out, "") << pixel;
    }
    const Outcome missing = probe(kGrazing, "--json");
    EXPECT_EQ(missing.code, 2);
    EXPECT_NE(missing.err.find("--pixel"), std::string::npos) << missing.err;
}

TEST_F(ProbeCli, IsListedAndHasHelp) {
    const Outcome usage = halfway::test::runHalfway("");
    EXPECT_NE(usage.out.find("\n  probe"), std::string::npos) << usage.out;
    const Outcome help = halfway::test::runHalfway("probe --help");
    EXPECT_EQ(help.code, 0) << help.err;
    for (const char* word : {"--pixel", "--json", "--gamma", "--width"})
        EXPECT_NE(help.out.find(word), std::string::npos) << word << " missing:\n" << help.out;
}

} // namespace
