// Tests of the CPU reference renderer and the error figures against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>

#include "base/error.h"
#include "reference/compare.h"
#include "reference/reference.h"
#include "shading.h"

namespace {

using namespace halfway;
using glm::dvec3;

constexpr double kClose = 1e-12; // relative: double rounding only

// A camera `height` above the origin looking straight down (right = +x, image up = −z), with
// fov 90° so the view at the plane spans ±height; one floor quad y = 0 of the given size.
scene::Scene topDown(double height, glm::dvec2 size = {20, 20}) {
    scene::Scene s;
    s.camera.position = {0, height, 0};
    s.camera.target = {0, 0, 0};
    s.camera.up = {0, 0, -1};
    s.camera.fovY = 90;
    scene::Quad floor;
    floor.size = size;
    floor.material.albedo = {0.5, 0.25, 0.125};
    floor.material.ambient = 0.1;
    floor.material.specular.color = {0.3, 0.2, 0.1};
    floor.material.specular.shininess = 8;
    s.objects.push_back(floor);
    return s;
}

reference::Options options(int width, int height) {
    reference::Options o;
    o.width = width;
    o.height = height;
    return o;
}

dvec3 radianceAt(const reference::Result& r, int x, int y) {
    const std::size_t p = 3 * (static_cast<std::size_t>(y) * r.width + x);
    return {r.radiance[p], r.radiance[p + 1], r.radiance[p + 2]};
}

int hitAt(const reference::Result& r, int x, int y) {
    return r.hit[y * r.width + x];
}
bool edgeAt(const reference::Result& r, int x, int y) {
    return r.edge[y * r.width + x] != 0;
}

void expectClose(dvec3 actual, dvec3 expected, double relative = kClose) {
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(actual[c], expected[c], relative * std::abs(expected[c])) << "channel " << c;
}

bool allFinite(const reference::Result& r) {
    for (double v : r.radiance)
        if (!std::isfinite(v)) return false;
    return true;
}

int edgeCount(const reference::Result& r) {
    int n = 0;
    for (auto e : r.edge)
        n += e;
    return n;
}

double attenuation(scene::Attenuation mode, double d) {
    switch (mode) {
    case scene::Attenuation::None:
        return 1;
    case scene::Attenuation::Inverse:
        return 1 / d;
    case scene::Attenuation::InverseSquare:
        return 1 / (d * d);
    }
    return 0;
}

const scene::SpecularModel kModels[] = {scene::SpecularModel::Phong,
                                        scene::SpecularModel::BlinnPhong};
const scene::Attenuation kAttenuations[] = {scene::Attenuation::None, scene::Attenuation::Inverse,
                                            scene::Attenuation::InverseSquare};

// The centre pixel of a 9×9 image looks exactly along f and hits the origin. A light at
// (x0, 4, 0) makes cos θ = N·L = 4/d; at the origin V = N, so Phong's V·R = cos θ and
// Blinn-Phong's N·H = cos(θ/2).
TEST(Reference, CentrePixelMatchesClosedForm) {
    struct Case {
        double x0, d, cosTheta, cosHalf;
    };
    const Case cases[] = {{0, 4, 1, 1}, {3, 5, 0.8, std::sqrt(0.9)}};
    const dvec3 lightColor{2, 3, 4};
    for (const Case& k : cases) {
        for (auto model : kModels) {
            for (auto mode : kAttenuations) {
                for (bool fromAlbedo : {false, true}) {
                    scene::Scene s = topDown(2);
                    s.attenuation = mode;
                    s.lights.push_back({{k.x0, 4, 0}, lightColor});
                    scene::Material& m = s.objects[0].material;
                    m.specular.model = model;
                    m.specular.fromAlbedo = fromAlbedo;
                    const auto r = reference::render(s, options(9, 9));
                    const double shininess = m.specular.shininess;
                    const double spec = model == scene::SpecularModel::Phong
                                            ? std::pow(k.cosTheta, shininess)
                                            : std::pow(k.cosHalf, shininess);
                    const dvec3 a = m.albedo, sc = fromAlbedo ? a : m.specular.color;
                    const dvec3 expected = m.ambient * a + lightColor * attenuation(mode, k.d) *
                                                               (a * k.cosTheta + sc * spec);
                    SCOPED_TRACE(testing::Message()
                                 << "x0 " << k.x0 << " model " << static_cast<int>(model)
                                 << " attenuation " << static_cast<int>(mode));
                    EXPECT_EQ(hitAt(r, 4, 4), 0);
                    expectClose(radianceAt(r, 4, 4), expected);
                }
            }
        }
    }
}

TEST(Reference, BackFacingQuadIsInvisible) {
    scene::Scene s = topDown(2);
    s.background = {0.01, 0.02, 0.03};
    s.objects[0].normal = {0, -1, 0};
    s.lights.push_back({{0, 4, 0}, {1, 1, 1}});
    const auto r = reference::render(s, options(16, 9));
    for (int y = 0; y < r.height; ++y) {
        for (int x = 0; x < r.width; ++x) {
            ASSERT_EQ(hitAt(r, x, y), -1);
            ASSERT_EQ(radianceAt(r, x, y), s.background);
        }
    }
}

// Camera 2 above the floor (object 0); a 2×2 quad lifted to y = `lift` covers the centre.
reference::Result withLiftedQuads(std::vector<double> lifts, double near = 0.1, double far = 100) {
    scene::Scene s = topDown(2);
    s.camera.near = near;
    s.camera.far = far;
    for (double lift : lifts) {
        scene::Quad q = s.objects[0];
        q.center.y = lift;
        q.size = {2, 2};
        s.objects.push_back(q);
    }
    return reference::render(s, options(9, 9));
}

TEST(Reference, NearestHitInDepthRangeWinsAndTiesKeepTheLowerIndex) {
    EXPECT_EQ(hitAt(withLiftedQuads({0.5, 1.0}), 4, 4), 2);
    EXPECT_EQ(hitAt(withLiftedQuads({1.0, 0.5}), 4, 4), 1);
    EXPECT_EQ(hitAt(withLiftedQuads({0.5, 0.5}), 4, 4), 1);
    EXPECT_EQ(hitAt(withLiftedQuads({0.5, 0.5}), 0, 0), 0); // outside the lifted quads
    // Depths 1.5 and 2: the near plane at 1.6 clips the lifted quad, the far plane at 1.9 all.
    EXPECT_EQ(hitAt(withLiftedQuads({0.5}, 1.6), 4, 4), 0);
    EXPECT_EQ(hitAt(withLiftedQuads({0.5}, 0.1, 1.9), 4, 4), 1);
    EXPECT_EQ(hitAt(withLiftedQuads({0.5}, 0.1, 1.9), 0, 0), -1);
    EXPECT_EQ(hitAt(withLiftedQuads({0.5}, 0.1, 2.0), 0, 0), 0); // [near, far] is inclusive
    EXPECT_EQ(hitAt(withLiftedQuads({0.5}, 1.5), 4, 4), 1);
}

TEST(Reference, LightBelowThePlaneGivesAmbientOnly) {
    for (auto model : kModels) {
        scene::Scene s = topDown(2);
        s.lights.push_back({{0, -1, 0}, {5, 5, 5}});
        s.lights.push_back({{2, -0.5, 1}, {5, 5, 5}});
        s.objects[0].material.specular.model = model;
        s.objects[0].material.specular.shininess = 0;
        const auto r = reference::render(s, options(16, 9));
        const scene::Material& m = s.objects[0].material;
        for (int y = 0; y < r.height; ++y)
            for (int x = 0; x < r.width; ++x)
                ASSERT_EQ(radianceAt(r, x, y), m.ambient * m.albedo);
    }
}

// The light sits at the camera, so at the centre pixel's point L = V and Phong's
// V·R = 2(N·V)² − 1 = 2/26 − 1 < 0: spec = 0 for shininess 8 but x^0 = 1 for shininess 0.
TEST(Reference, ShininessZeroGivesSpecularOneWherePhongReflectsAway) {
    scene::Scene s = topDown(2);
    s.camera.position = {-5, 1, 0};
    s.camera.up = {0, 1, 0};
    s.attenuation = scene::Attenuation::Inverse;
    const dvec3 lightColor{1, 2, 3};
    s.lights.push_back({s.camera.position, lightColor});
    scene::Material& m = s.objects[0].material;
    m.specular.model = scene::SpecularModel::Phong;
    const double d = std::sqrt(26.0), nl = 1 / d;
    for (double shininess : {0.0, 8.0}) {
        m.specular.shininess = shininess;
        const auto r = reference::render(s, options(9, 9));
        const double spec = shininess == 0 ? 1 : 0;
        const dvec3 expected =
            m.ambient * m.albedo + lightColor / d * (m.albedo * nl + m.specular.color * spec);
        SCOPED_TRACE(testing::Message() << "shininess " << shininess);
        expectClose(radianceAt(r, 4, 4), expected, 1e-10);
    }
}

// L = −V (the light on the view ray behind the surface), lights in the plane — one exactly at
// the centre pixel's point, where d = 0 — and one a hair above it: finite everywhere.
TEST(Reference, DegenerateLightsStayFinite) {
    for (auto model : kModels) {
        for (double shininess : {0.0, 0.5, 32.0}) {
            scene::Scene s = topDown(2);
            s.objects[0].material.specular.model = model;
            s.objects[0].material.specular.shininess = shininess;
            s.lights.push_back({{0, -3, 0}, {1, 1, 1}});
            s.lights.push_back({{0, 0, 0}, {1, 1, 1}});
            s.lights.push_back({{1, 0, 1}, {1, 1, 1}});
            const auto planeOnly = reference::render(s, options(9, 9));
            ASSERT_TRUE(allFinite(planeOnly));
            const scene::Material& m = s.objects[0].material;
            for (int y = 0; y < 9; ++y)
                for (int x = 0; x < 9; ++x)
                    ASSERT_EQ(radianceAt(planeOnly, x, y), m.ambient * m.albedo);

            s.lights.push_back({{0, 1e-300, 0}, {1, 1, 1}});
            EXPECT_TRUE(allFinite(reference::render(s, options(9, 9))));
        }
    }
}

scene::Scene roomScene() {
    scene::Scene s;
    s.camera.position = {0.3, 2.1, 1.7};
    s.camera.target = {0.1, 0, -0.2};
    s.camera.fovY = 60;
    s.attenuation = scene::Attenuation::InverseSquare;
    scene::Quad floor;
    floor.size = {3.1, 2.7};
    floor.tangent = glm::normalize(dvec3(1, 0, 0.2));
    floor.material.ambient = 0.05;
    floor.material.specular.model = scene::SpecularModel::Phong;
    floor.material.specular.shininess = 16;
    scene::Quad wall;
    wall.center = {0, 0.8, -1.1};
    wall.normal = {0, 0, 1};
    wall.size = {2.3, 1.7};
    wall.material.albedo = {0.2, 0.7, 0.4};
    wall.material.ambient = 0.02;
    wall.material.specular.shininess = 64;
    s.objects = {floor, wall};
    s.lights = {{{0.7, 1.3, 0.4}, {1, 0.9, 0.8}}, {{-1.2, 0.6, 0.9}, {0.3, 0.3, 0.6}}};
    return s;
}

TEST(Reference, TranslationByHundredThousandKeepsTheImage) {
    const scene::Scene near = roomScene();
    const scene::Scene far = scene::translated(near, dvec3{1e5, -1e5, 1e5});
    const auto a = reference::render(near, options(64, 36));
    const auto b = reference::render(far, options(64, 36));
    ASSERT_EQ(a.hit, b.hit);
    int hits = 0;
    for (std::size_t i = 0; i < a.radiance.size(); ++i)
        ASSERT_LE(std::abs(a.radiance[i] - b.radiance[i]), 1e-9 * std::abs(a.radiance[i])) << i;
    for (auto h : a.hit)
        hits += h >= 0;
    EXPECT_GT(hits, 64 * 36 / 4); // the comparison saw the quads, not just background
}

// A 2×2 quad seen from height 2 over a 41×41 image covers pixels 10..30 in both directions.
TEST(Reference, EdgeMaskMarksTheQuadBorderOnly) {
    scene::Scene s = topDown(2, {2, 2});
    s.lights.push_back({{0.3, 1, 0.2}, {1, 1, 1}});
    const auto r = reference::render(s, options(41, 41));
    EXPECT_EQ(hitAt(r, 9, 20), -1);
    EXPECT_EQ(hitAt(r, 10, 20), 0);
    EXPECT_EQ(hitAt(r, 30, 20), 0);
    EXPECT_EQ(hitAt(r, 31, 20), -1);
    for (int x : {9, 10, 30, 31}) {
        EXPECT_TRUE(edgeAt(r, x, 20)) << x;
        EXPECT_TRUE(edgeAt(r, 20, x)) << x;
    }
    for (int x : {0, 8, 11, 20, 29, 32, 40}) {
        EXPECT_FALSE(edgeAt(r, x, 20)) << x;
        EXPECT_FALSE(edgeAt(r, 20, x)) << x;
    }
    EXPECT_EQ(edgeCount(r), (23 * 23 - 21 * 21) + (21 * 21 - 19 * 19));
}

// A sliver 0.3 px wide between two pixel centres of a 41×41 view (pixel 4/41 at the plane).
// Its border 1/100 px from column 20's centre may cover that centre on a device, though not in
// the reference: those pixels are edges. Moved to 0.3 px away, nothing is uncertain.
TEST(Reference, SliverNearAPixelCentreIsAnEdge) {
    const double pixel = 4.0 / 41;
    auto render = [&](double offsetPixels) {
        scene::Scene s = topDown(2, {0.3 * pixel, 2});
        // Column 20's centre is x = 0; the sliver spans offset … offset + 0.3 px.
        s.objects[0].center.x = (offsetPixels + 0.15) * pixel;
        return reference::render(s, options(41, 41));
    };
    const auto near = render(0.01);
    const auto far = render(0.35);
    for (const auto* r : {&near, &far})
        for (auto h : r->hit)
            ASSERT_EQ(h, -1); // the reference's rays miss it either way
    EXPECT_EQ(edgeCount(far), 0);
    for (int y = 0; y < 41; ++y) {
        const bool spanned = std::abs((y + 0.5) * pixel - 2) < 1; // rows the quad's 2 units span
        EXPECT_EQ(edgeAt(near, 20, y), spanned) << y;
        EXPECT_FALSE(edgeAt(near, 19, y)) << y;
        EXPECT_FALSE(edgeAt(near, 21, y)) << y;
    }
}

// Two coincident quads: the depth test may pick either anywhere, so every covered pixel is
// uncertain. Lifted by 1% of the distance, only the borders are.
TEST(Reference, DepthTiesAreEdges) {
    auto render = [&](double lift) {
        scene::Scene s = topDown(2, {2, 2});
        s.objects.push_back(s.objects[0]);
        s.objects[1].center.y = lift;
        return reference::render(s, options(41, 41));
    };
    const auto tied = render(0);
    EXPECT_EQ(edgeCount(tied), 23 * 23); // the 21×21 covered pixels and the ring around them
    EXPECT_EQ(edgeCount(render(0.02)), (23 * 23 - 21 * 21) + (21 * 21 - 19 * 19));
}

// Camera 3 above, light at height 0.1 over the origin: at (x, 0, z) Phong's V·R has the sign
// of 3·0.1 − x² − z², so it changes on the circle of radius √0.3 — inside the view (±3).
TEST(Reference, PhongCutOffIsAnEdgeBelowShininessOne) {
    scene::Scene s = topDown(3);
    s.lights.push_back({{0, 0.1, 0}, {1, 1, 1}});
    const int size = 61;
    auto edges = [&](scene::SpecularModel model, double shininess) {
        s.objects[0].material.specular.model = model;
        s.objects[0].material.specular.shininess = shininess;
        return reference::render(s, options(size, size));
    };
    const auto phong = edges(scene::SpecularModel::Phong, 0.5);
    ASSERT_GT(edgeCount(phong), 0);
    EXPECT_FALSE(edgeAt(phong, 30, 30));
    const double pixel = 6.0 / size;
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            if (!edgeAt(phong, x, y)) continue;
            const double px = 3 * (2 * (x + 0.5) / size - 1), pz = 3 * (2 * (y + 0.5) / size - 1);
            EXPECT_NEAR(std::hypot(px, pz), std::sqrt(0.3), 1.5 * pixel) << x << "," << y;
        }
    }
    EXPECT_EQ(edgeCount(edges(scene::SpecularModel::BlinnPhong, 0.5)), 0);
    EXPECT_EQ(edgeCount(edges(scene::SpecularModel::Phong, 2)), 0);
}

scene::ResolvedOutput outputOf(scene::GammaMode gamma,
                               scene::Transfer transfer = scene::Transfer::Srgb) {
    scene::ResolvedOutput o;
    o.gamma = gamma;
    o.transfer = transfer;
    return o;
}

TEST(Reference, EncodeCodeRoundsTheExactCurves) {
    EXPECT_EQ(reference::encodeCode(0.5, outputOf(scene::GammaMode::Off)), 128);
    EXPECT_EQ(reference::encodeCode(0.5, outputOf(scene::GammaMode::Srgb)), 188);
    EXPECT_EQ(reference::encodeCode(0.5, outputOf(scene::GammaMode::Shader)), 188);
    EXPECT_EQ(
        reference::encodeCode(0.5, outputOf(scene::GammaMode::Compute, scene::Transfer::Power)),
        186); // 255 · 0.5^(1/2.2) = 186.07
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (auto gamma : {scene::GammaMode::Off, scene::GammaMode::Srgb, scene::GammaMode::Shader}) {
        EXPECT_EQ(reference::encodeCode(-1, outputOf(gamma)), 0);
        EXPECT_EQ(reference::encodeCode(nan, outputOf(gamma)), 0);
        EXPECT_EQ(reference::encodeCode(7, outputOf(gamma)), 255);
    }
}

TEST(Reference, EncodeDisplayWritesCodesAndOpaqueAlpha) {
    reference::Result r;
    r.width = 2;
    r.height = 1;
    r.radiance = {0.5, 0, 1, 0.2, 2, -1};
    const auto image = reference::encodeDisplay(r, outputOf(scene::GammaMode::Off));
    ASSERT_EQ(image.width, 2);
    ASSERT_EQ(image.height, 1);
    EXPECT_EQ(image.rgba, (std::vector<std::uint8_t>{128, 0, 255, 255, 51, 255, 0, 255}));
}

// Power 2.2 lifts the darkest values far above sRGB's linear toe.
TEST(Reference, PowerAgainstSrgbDiffersByNineCodesNearTheToe) {
    const auto srgb = outputOf(scene::GammaMode::Shader, scene::Transfer::Srgb);
    const auto power = outputOf(scene::GammaMode::Shader, scene::Transfer::Power);
    int worst = 0;
    double worstAt = -1;
    for (int k = 0; k <= 100000; ++k) {
        const double x = 0.01 * k / 100000;
        const int d = std::abs(reference::encodeCode(x, power) - reference::encodeCode(x, srgb));
        if (d > worst) {
            worst = d;
            worstAt = x;
        }
    }
    EXPECT_EQ(worst, 9);
    EXPECT_NEAR(worstAt, 0.00131, 0.00001); // first reached at 0.0013147
}

TEST(Reference, ExactDecodeTableIsTheSrgbCurve) {
    const auto table = reference::Options::exactSrgbDecodeTable();
    EXPECT_EQ(table[0], 0);
    EXPECT_NEAR(table[10], 10 / 255.0 / 12.92, 1e-15);
    EXPECT_NEAR(table[128], 0.21586050011389926, 1e-15);
    EXPECT_NEAR(table[255], 1, 1e-15);
}

// --- Textures, through render(): a 2×2 quad seen from height 1 fills an 8×8 image, so pixel
// (i, j) samples u = (i + 0.5)/8 and v = 1 − (j + 0.5)/8 (v grows up the image).

constexpr int kTexSize = 4;

std::uint8_t texCode(int x, int y, int c) {
    const int codes[3] = {20 + 50 * x + 10 * y, 230 - 40 * y - 5 * x, 7 * (x + 1) * (y + 1)};
    return static_cast<std::uint8_t>(codes[c]);
}

struct TexelWeight {
    int x, y;
    double w;
};
struct TexturePixel {
    int i, j;
    TexelWeight nearest;
    std::vector<TexelWeight> bilinear;
};

// Worked by hand from Vulkan's rules: texel coordinate s = u·4, bilinear from s − 0.5.
const TexturePixel kTexturePixels[] = {
    // s = (0.75, 2.25): nearest (0, 2); bilinear x0 = 0, α = ¼; y0 = 1, β = ¾.
    {1, 3, {0, 2, 1}, {{0, 1, 0.1875}, {1, 1, 0.0625}, {0, 2, 0.5625}, {1, 2, 0.1875}}},
    // s = (0.25, 0.25): bilinear x0 = −1 → 3, α = ¾; y0 = −1 → 3, β = ¾ (both wrap).
    {0, 7, {0, 0, 1}, {{3, 3, 0.0625}, {0, 3, 0.1875}, {3, 0, 0.1875}, {0, 0, 0.5625}}},
    // s = (3.25, 3.75): bilinear x0 = 2, α = ¾; y0 = 3, β = ¼, y1 = 4 → 0.
    {6, 0, {3, 3, 1}, {{2, 3, 0.1875}, {3, 3, 0.5625}, {2, 0, 0.0625}, {3, 0, 0.1875}}},
};

image::TextureData handMadeTexture() {
    image::TextureData t;
    t.width = t.height = kTexSize;
    for (int y = 0; y < kTexSize; ++y)
        for (int x = 0; x < kTexSize; ++x)
            for (int c = 0; c < 4; ++c)
                t.rgba8.push_back(c < 3 ? texCode(x, y, c) : 255);
    return t;
}

std::filesystem::path writeTexturePng(const std::string& name) {
    const auto t = handMadeTexture();
    image::Image8 png;
    png.width = t.width;
    png.height = t.height;
    png.rgba = t.rgba8;
    const auto file = std::filesystem::path(testing::TempDir()) / name;
    image::writePng(file, png);
    return file;
}

scene::Scene texturedScene(scene::Texture texture) {
    scene::Scene s = topDown(1, {2, 2});
    scene::Material& m = s.objects[0].material;
    m.albedo = {1, 1, 1};
    m.ambient = 1; // no lights: radiance = the sampled albedo
    texture.mipmaps = false;
    m.texture = texture;
    return s;
}

// Σ w·f(texel), then g: the expected value of one pixel.
dvec3 filtered(const std::vector<TexelWeight>& weights, const std::function<double(int)>& perCode,
               const std::function<double(double)>& after) {
    dvec3 v{0};
    for (const TexelWeight& t : weights)
        for (int c = 0; c < 3; ++c)
            v[c] += t.w * perCode(texCode(t.x, t.y, c));
    return {after(v.x), after(v.y), after(v.z)};
}

TEST(ReferenceTexture, NearestAndBilinearUnderEachDecode) {
    const auto file = writeTexturePng("reference_test_texture.png");
    const auto exact = reference::Options::exactSrgbDecodeTable();
    std::array<double, 256> squares{};
    for (int c = 0; c < 256; ++c)
        squares[c] = c * c / 65025.0;
    auto unorm = [](int c) { return c / 255.0; };
    auto same = [](double x) { return x; };
    auto pow22 = [](double x) { return std::pow(x, 2.2); };
    struct Mode {
        const char* name;
        scene::TextureEncoding encoding;
        scene::TextureDecode decode;
        const std::array<double, 256>* table;
        std::function<double(int)> perCode;
        std::function<double(double)> after;
    };
    const Mode modes[] = {
        {"hardware", scene::TextureEncoding::Srgb, scene::TextureDecode::Hardware, &exact,
         [&](int c) { return exact[c]; }, same},
        {"hardware, device table", scene::TextureEncoding::Srgb, scene::TextureDecode::Hardware,
         &squares, [&](int c) { return squares[c]; }, same},
        {"shader", scene::TextureEncoding::Srgb, scene::TextureDecode::Shader, &exact, unorm,
         pow22},
        {"none", scene::TextureEncoding::Srgb, scene::TextureDecode::None, &exact, unorm, same},
        {"linear, hardware", scene::TextureEncoding::Linear, scene::TextureDecode::Hardware, &exact,
         unorm, same},
        {"linear, shader", scene::TextureEncoding::Linear, scene::TextureDecode::Shader, &exact,
         unorm, same},
    };
    for (const Mode& mode : modes) {
        for (auto filter : {scene::TextureFilter::Nearest, scene::TextureFilter::Linear}) {
            scene::Texture texture;
            texture.file = file;
            texture.encoding = mode.encoding;
            texture.filter = filter;
            auto o = options(8, 8);
            o.output.textureDecode = mode.decode;
            o.srgbDecode = *mode.table;
            const auto r = reference::render(texturedScene(texture), o);
            for (const TexturePixel& p : kTexturePixels) {
                SCOPED_TRACE(testing::Message()
                             << mode.name
                             << (filter == scene::TextureFilter::Nearest ? " nearest" : " bilinear")
                             << " pixel " << p.i << "," << p.j);
                const auto& weights = filter == scene::TextureFilter::Nearest
                                          ? std::vector<TexelWeight>{p.nearest}
                                          : p.bilinear;
                expectClose(radianceAt(r, p.i, p.j), filtered(weights, mode.perCode, mode.after),
                            1e-12);
            }
        }
    }
}

TEST(ReferenceTexture, UvRepeatWrapsNearestTexels) {
    scene::Texture texture;
    texture.file = writeTexturePng("reference_test_repeat.png");
    texture.encoding = scene::TextureEncoding::Linear;
    texture.filter = scene::TextureFilter::Nearest;
    scene::Scene s = texturedScene(texture);
    s.objects[0].uvRepeat = {2, 3};
    const auto r = reference::render(s, options(8, 8));
    // u = 2(i + 0.5)/8 → texel i mod 4; v = 3(1 − (j + 0.5)/8) → texel floor(12 − 1.5(j + 0.5))
    // mod 4.
    for (int j = 0; j < 8; ++j) {
        for (int i = 0; i < 8; ++i) {
            const int tx = i % 4, ty = static_cast<int>(std::floor(12 - 1.5 * (j + 0.5))) % 4;
            const dvec3 expected{texCode(tx, ty, 0) / 255.0, texCode(tx, ty, 1) / 255.0,
                                 texCode(tx, ty, 2) / 255.0};
            expectClose(radianceAt(r, i, j), expected);
        }
    }
}

TEST(ReferenceTexture, FloatTexturesAreFilteredAsTheyAre) {
    image::ImageF exr;
    exr.width = exr.height = kTexSize;
    for (int y = 0; y < kTexSize; ++y)
        for (int x = 0; x < kTexSize; ++x)
            for (int c = 0; c < 4; ++c)
                exr.rgba.push_back(c < 3 ? texCode(x, y, c) / 64.0f : 1.0f); // exact in float
    scene::Texture texture;
    texture.file = std::filesystem::path(testing::TempDir()) / "reference_test_texture.exr";
    image::writeExr(texture.file, exr);
    texture.encoding = scene::TextureEncoding::Srgb; // ignored: EXR is linear
    auto o = options(8, 8);
    o.output.textureDecode = scene::TextureDecode::Shader;
    const auto r = reference::render(texturedScene(texture), o);
    for (const TexturePixel& p : kTexturePixels)
        expectClose(radianceAt(r, p.i, p.j),
                    filtered(
                        p.bilinear, [](int c) { return c / 64.0; }, [](double x) { return x; }));
}

TEST(ReferenceTexture, BuiltinCheckerGivesItsTwoDecodedCodes) {
    scene::Texture texture;
    texture.builtin = "checker";
    texture.filter = scene::TextureFilter::Nearest;
    const auto r = reference::render(texturedScene(texture), options(32, 32));
    const double dark = shading::srgbDecode(40 / 255.0), light = shading::srgbDecode(215 / 255.0);
    int darkCount = 0, lightCount = 0;
    for (int y = 0; y < 32; ++y) {
        for (int x = 0; x < 32; ++x) {
            const dvec3 v = radianceAt(r, x, y);
            ASSERT_EQ(v.x, v.y);
            ASSERT_EQ(v.y, v.z);
            ASSERT_TRUE(v.x == dark || v.x == light) << v.x;
            (v.x == dark ? darkCount : lightCount)++;
        }
    }
    EXPECT_EQ(darkCount, 512); // 8×8 squares over the whole quad: half each
    EXPECT_EQ(lightCount, 512);
}

// --- The filtering slack: sub-texel rounding and the envelope over nearby sample positions.

dvec3 lowAt(const reference::Result& r, int x, int y) {
    const std::size_t p = 3 * (static_cast<std::size_t>(y) * r.width + x);
    return {r.radianceLow[p], r.radianceLow[p + 1], r.radianceLow[p + 2]};
}
dvec3 highAt(const reference::Result& r, int x, int y) {
    const std::size_t p = 3 * (static_cast<std::size_t>(y) * r.width + x);
    return {r.radianceHigh[p], r.radianceHigh[p + 1], r.radianceHigh[p + 2]};
}

scene::Texture handMadeLinear(scene::TextureFilter filter, const std::string& name) {
    scene::Texture texture;
    texture.file = writeTexturePng(name);
    texture.encoding = scene::TextureEncoding::Linear;
    texture.filter = filter;
    return texture;
}

// uv_repeat 1.3 puts pixel (1, 3) at s = (0.975, 2.25): x0 = 0, α = 0.475; y0 = 1, β = ¾.
// Rounded to 2^-bits: α = 0.5 with 2 bits, 122/256 with 8; β stays ¾.
TEST(ReferenceSlack, SubTexelBitsRoundTheBilinearWeights) {
    scene::Scene s =
        texturedScene(handMadeLinear(scene::TextureFilter::Linear, "reference_test_subtexel.png"));
    s.objects[0].uvRepeat = {1.3, 1};
    auto weights = [](double alpha) {
        const double beta = 0.75;
        return std::vector<TexelWeight>{{0, 1, (1 - alpha) * (1 - beta)},
                                        {1, 1, alpha * (1 - beta)},
                                        {0, 2, (1 - alpha) * beta},
                                        {1, 2, alpha * beta}};
    };
    auto unorm = [](int c) { return c / 255.0; };
    auto same = [](double x) { return x; };
    const dvec3 exact = filtered(weights(0.475), unorm, same);
    struct Case {
        int bits;
        double alpha;
    };
    for (const Case& k : {Case{0, 0.475}, Case{2, 0.5}, Case{8, 122 / 256.0}}) {
        SCOPED_TRACE(testing::Message() << k.bits << " bits");
        auto o = options(8, 8);
        o.subTexelBits = k.bits;
        const dvec3 v = radianceAt(reference::render(s, o), 1, 3);
        expectClose(v, filtered(weights(k.alpha), unorm, same), 1e-12);
        // The shift is (α' − α) times the β-weighted step from column 0 to column 1.
        for (int c = 0; c < 3; ++c) {
            const double step = (0.25 * (texCode(1, 1, c) - texCode(0, 1, c)) +
                                 0.75 * (texCode(1, 2, c) - texCode(0, 2, c))) /
                                255.0;
            EXPECT_NEAR(v[c] - exact[c], (k.alpha - 0.475) * step, 1e-12) << "channel " << c;
        }
    }
}

// Nearest, slack ½ texel: pixel (1, 3) at s = (0.75, 2.25) may sample x ∈ {0.25, 0.75, 1.25},
// y ∈ {1.75, 2.25, 2.75}, i.e. texels {0, 1} × {1, 2}.
TEST(ReferenceSlack, EnvelopeSpansTheTexelsWithinTheSlack) {
    const scene::Scene s =
        texturedScene(handMadeLinear(scene::TextureFilter::Nearest, "reference_test_slack.png"));
    auto o = options(8, 8);
    o.uvSlackTexels = 0.5;
    const auto r = reference::render(s, o);
    ASSERT_EQ(r.radianceLow.size(), r.radiance.size());
    ASSERT_EQ(r.radianceHigh.size(), r.radiance.size());
    for (int c = 0; c < 3; ++c) {
        int lo = 255, hi = 0;
        for (int y : {1, 2}) {
            for (int x : {0, 1}) {
                lo = std::min<int>(lo, texCode(x, y, c));
                hi = std::max<int>(hi, texCode(x, y, c));
            }
        }
        EXPECT_EQ(lowAt(r, 1, 3)[c], lo / 255.0) << "channel " << c;
        EXPECT_EQ(highAt(r, 1, 3)[c], hi / 255.0) << "channel " << c;
    }
    EXPECT_EQ(radianceAt(r, 1, 3), radianceAt(reference::render(s, options(8, 8)), 1, 3));
}

// With a light and specular colour "albedo", the envelope is the shading of the extreme
// albedos: pixel (1, 3) of the slack test above, shaded by hand through lightFactors.
TEST(ReferenceSlack, EnvelopeShadesTheExtremeAlbedos) {
    scene::Scene s =
        texturedScene(handMadeLinear(scene::TextureFilter::Nearest, "reference_test_shaded.png"));
    scene::Quad& floor = s.objects[0];
    floor.material.ambient = 0.1;
    floor.material.albedo = {0.9, 0.8, 0.7};
    floor.material.specular.fromAlbedo = true;
    floor.material.specular.model = scene::SpecularModel::BlinnPhong;
    s.attenuation = scene::Attenuation::InverseSquare;
    const dvec3 lightPosition{0.3, 0.7, -0.2}, lightColor{2, 1.5, 1};
    s.lights.push_back({lightPosition, lightColor});
    auto o = options(8, 8);
    o.uvSlackTexels = 0.5;
    const auto r = reference::render(s, o);

    const int i = 1, j = 3;
    const dvec3 point{2 * (i + 0.5) / 8 - 1, 0, -(1 - 2 * (j + 0.5) / 8)};
    const dvec3 n{0, 1, 0};
    auto shadeByHand = [&](dvec3 albedo) {
        const shading::LightFactors f = shading::lightFactors(
            shading::kSpecularBlinnPhong, shading::kAttenuationInverseSquare, n,
            glm::normalize(s.camera.position - point), lightPosition - point, lightPosition.y,
            floor.material.specular.shininess, 0, s.minLightDistance * s.minLightDistance,
            1.0 / s.minLightDistance);
        return shading::surfaceRadiance(floor.material.ambient, albedo, albedo,
                                        lightColor * f.diffuse, lightColor * f.specular);
    };
    dvec3 lo{INFINITY}, hi{-INFINITY};
    for (int y : {1, 2}) {
        for (int x : {0, 1}) {
            const dvec3 t{texCode(x, y, 0) / 255.0, texCode(x, y, 1) / 255.0,
                          texCode(x, y, 2) / 255.0};
            lo = glm::min(lo, floor.material.albedo * t);
            hi = glm::max(hi, floor.material.albedo * t);
        }
    }
    expectClose(lowAt(r, i, j), shadeByHand(lo), 1e-12);
    expectClose(highAt(r, i, j), shadeByHand(hi), 1e-12);
}

// A textured 2×2 floor under an untextured 1×1 quad, seen from height 2 over 41×41 pixels:
// background, untextured and textured pixels all present.
TEST(ReferenceSlack, EnvelopeIsTheValueExceptOnTextures) {
    scene::Scene s = topDown(2, {2, 2});
    s.background = {0.01, 0.02, 0.03};
    s.lights.push_back({{0.3, 1, 0.2}, {1, 1, 1}});
    scene::Quad lifted = s.objects[0];
    lifted.center.y = 0.5;
    lifted.size = {1, 1};
    scene::Texture texture;
    texture.builtin = "checker";
    texture.mipmaps = false;
    s.objects[0].material.texture = texture;
    s.objects[0].material.specular.fromAlbedo = true;
    s.objects.push_back(lifted);

    const auto exact = reference::render(s, options(41, 41));
    EXPECT_TRUE(exact.radianceLow.empty());
    EXPECT_TRUE(exact.radianceHigh.empty());
    EXPECT_FALSE(exact.hasEnvelope());

    auto o = options(41, 41);
    o.uvSlackTexels = 2;
    const auto r = reference::render(s, o);
    ASSERT_TRUE(r.hasEnvelope());
    EXPECT_EQ(r.radiance, exact.radiance); // the slack changes only the envelope
    int counts[3] = {0, 0, 0};             // background, textured, untextured
    int widened = 0;
    for (int y = 0; y < r.height; ++y) {
        for (int x = 0; x < r.width; ++x) {
            const int object = hitAt(r, x, y);
            ++counts[object + 1];
            const dvec3 v = radianceAt(r, x, y), lo = lowAt(r, x, y), hi = highAt(r, x, y);
            if (object != 0) {
                ASSERT_EQ(lo, v) << x << "," << y;
                ASSERT_EQ(hi, v) << x << "," << y;
                continue;
            }
            for (int c = 0; c < 3; ++c) {
                ASSERT_LE(lo[c], v[c]) << x << "," << y;
                ASSERT_LE(v[c], hi[c]) << x << "," << y;
            }
            widened += lo != hi;
        }
    }
    EXPECT_GT(counts[0], 0);
    EXPECT_GT(counts[1], 0);
    EXPECT_GT(counts[2], 0);
    EXPECT_GT(widened, 0); // the checker's squares meet inside the textured pixels
}

TEST(ReferenceSlack, InvalidSlackIsAnInternalError) {
    const scene::Scene s = topDown(2);
    auto o = options(4, 4);
    for (double slack : {-1.0, std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::infinity()}) {
        o.uvSlackTexels = slack;
        EXPECT_THROW(reference::render(s, o), Error) << slack;
    }
    o.uvSlackTexels = 0;
    for (int bits : {-1, 31}) {
        o.subTexelBits = bits;
        EXPECT_THROW(reference::render(s, o), Error) << bits;
    }
}

// --- compareImages on a hand-made 4×3 reference whose values are exact in float.

struct Images {
    reference::Result ref;
    image::Image8 refDisplay, display;
    image::ImageF linear;
};

Images identicalImages() {
    Images im;
    im.ref.width = 4;
    im.ref.height = 3;
    for (int p = 0; p < 12; ++p) {
        for (int c = 0; c < 3; ++c)
            im.ref.radiance.push_back((p + 1) * 0.0625 + c * 0.125);
        im.ref.hit.push_back(0);
        im.ref.edge.push_back(0);
    }
    im.refDisplay = reference::encodeDisplay(im.ref, outputOf(scene::GammaMode::Srgb));
    im.display = im.refDisplay;
    im.linear.width = 4;
    im.linear.height = 3;
    for (int p = 0; p < 12; ++p)
        for (int c = 0; c < 4; ++c)
            im.linear.rgba.push_back(c < 3 ? static_cast<float>(im.ref.radiance[3 * p + c]) : 1);
    return im;
}

reference::ErrorFigures compare(const Images& im) {
    return reference::compareImages(im.ref, im.refDisplay, im.linear, im.display, {});
}

TEST(Compare, IdenticalImagesHaveNoError) {
    const auto f = compare(identicalImages());
    for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(f.relativeMax[c], 0);
        EXPECT_EQ(f.relativeP999[c], 0);
    }
    EXPECT_EQ(f.codeMax, 0);
    EXPECT_EQ(f.codeMean, 0);
    EXPECT_EQ(f.shareOverOneCode, 0);
    EXPECT_EQ(f.psnr, 100);
    EXPECT_EQ(f.nonFinite, 0);
    EXPECT_EQ(f.compared, 12);
    EXPECT_EQ(f.excluded, 0);
    EXPECT_TRUE(f.within({}));
    EXPECT_NE(f.json().find("\"psnr\":100"), std::string::npos) << f.json();
}

TEST(Compare, FindsThePerturbedPixel) {
    Images im = identicalImages();
    const int x = 2, y = 1, p = y * 4 + x;
    im.linear.rgba[4 * p + 1] *= 1.01f;
    im.display.rgba[4 * p + 2] += 3;
    im.linear.rgba[4 * 5] *= 1.001f; // a smaller error elsewhere
    const auto f = compare(im);
    EXPECT_EQ(f.worstX, x);
    EXPECT_EQ(f.worstY, y);
    EXPECT_NEAR(f.relativeMax[1], 0.01, 1e-6);
    EXPECT_NEAR(f.relativeMax[0], 0.001, 1e-6);
    EXPECT_EQ(f.relativeMax[2], 0);
    EXPECT_EQ(f.codeMax, 3);
    EXPECT_NEAR(f.codeMean, 3.0 / 12, 1e-15);
    EXPECT_NEAR(f.shareOverOneCode, 1.0 / 12, 1e-15);
    EXPECT_NEAR(f.psnr, 10 * std::log10(255.0 * 255.0 / (9.0 / 36)), 1e-9);
    EXPECT_FALSE(f.within({})); // 3 codes and 1% at worst
}

TEST(Compare, EdgePixelsAreLeftOut) {
    Images im = identicalImages();
    im.ref.edge[7] = 1;
    im.linear.rgba[4 * 7] *= 2;
    const auto f = compare(im);
    EXPECT_EQ(f.relativeMax[0], 0);
    EXPECT_EQ(f.compared, 11);
    EXPECT_EQ(f.excluded, 1);
    EXPECT_TRUE(f.within({}));
}

TEST(Compare, CountsNonFiniteValues) {
    Images im = identicalImages();
    im.linear.rgba[4 * 5 + 1] = std::numeric_limits<float>::quiet_NaN();
    im.linear.rgba[4 * 9 + 2] = std::numeric_limits<float>::infinity();
    im.linear.rgba[4 * 9 + 3] = std::numeric_limits<float>::quiet_NaN(); // alpha: not counted
    im.ref.edge[9] = 1; // counted over all pixels, edges too
    const auto f = compare(im);
    EXPECT_EQ(f.nonFinite, 2);
    EXPECT_EQ(f.worstX, 1);
    EXPECT_EQ(f.worstY, 1);
    EXPECT_FALSE(f.within({}));
    const std::string json = f.json();
    EXPECT_EQ(json.find("nan"), std::string::npos) << json;
    EXPECT_EQ(json.find("inf"), std::string::npos) << json;
    EXPECT_NE(json.find("\"non_finite\":2"), std::string::npos) << json;
}

// An envelope of ±0.0625 around each value (exact in float), its codes under sRGB.
Images withEnvelope() {
    Images im = identicalImages();
    for (double v : im.ref.radiance) {
        im.ref.radianceLow.push_back(v - 0.0625);
        im.ref.radianceHigh.push_back(v + 0.0625);
    }
    return im;
}

const scene::ResolvedOutput kSrgb = outputOf(scene::GammaMode::Srgb);

TEST(Compare, DeviceInsideTheEnvelopeHasNoError) {
    Images im = withEnvelope();
    const int p = 6;
    im.linear.rgba[4 * p] = static_cast<float>(im.ref.radianceLow[3 * p]);
    im.linear.rgba[4 * p + 1] = static_cast<float>(im.ref.radianceHigh[3 * p + 1]);
    im.linear.rgba[4 * p + 2] = static_cast<float>(im.ref.radiance[3 * p + 2] + 0.03125);
    for (int c = 0; c < 3; ++c)
        im.display.rgba[4 * p + c] = reference::encodeCode(
            c == 0 ? im.ref.radianceLow[3 * p] : im.ref.radianceHigh[3 * p + c], kSrgb);
    ASSERT_GT(std::abs(im.display.rgba[4 * p] - im.refDisplay.rgba[4 * p]), 1);
    const auto f =
        reference::compareImages(im.ref, im.refDisplay, im.linear, im.display, {}, &kSrgb);
    for (int c = 0; c < 3; ++c)
        EXPECT_EQ(f.relativeMax[c], 0) << c;
    EXPECT_EQ(f.codeMax, 0);
    EXPECT_TRUE(f.within({}));
    // Without the envelope the same images are off.
    Images exact = im;
    exact.ref.radianceLow.clear();
    exact.ref.radianceHigh.clear();
    const auto g = reference::compareImages(exact.ref, exact.refDisplay, exact.linear,
                                            exact.display, {}, &kSrgb);
    EXPECT_GT(g.relativeMax[0], 0);
    EXPECT_GT(g.codeMax, 1);
}

TEST(Compare, DeviceOutsideTheEnvelopeIsOffByTheDistance) {
    Images im = withEnvelope();
    const int p = 9, q = 3;
    const double r = im.ref.radiance[3 * p + 1];
    im.linear.rgba[4 * p + 1] = static_cast<float>(im.ref.radianceHigh[3 * p + 1] + 0.0625);
    im.linear.rgba[4 * q + 2] = static_cast<float>(im.ref.radianceLow[3 * q + 2] - 0.125);
    im.display.rgba[4 * p] =
        static_cast<std::uint8_t>(reference::encodeCode(im.ref.radianceLow[3 * p], kSrgb) - 2);
    im.display.rgba[4 * q + 1] =
        static_cast<std::uint8_t>(reference::encodeCode(im.ref.radianceHigh[3 * q + 1], kSrgb) + 3);
    const auto f =
        reference::compareImages(im.ref, im.refDisplay, im.linear, im.display, {}, &kSrgb);
    EXPECT_EQ(f.relativeMax[0], 0);
    EXPECT_EQ(f.relativeMax[1], 0.0625 / r);
    EXPECT_EQ(f.relativeMax[2], 0.125 / im.ref.radiance[3 * q + 2]);
    EXPECT_EQ(f.codeMax, 3);
    EXPECT_NEAR(f.codeMean, 5.0 / 12, 1e-15);
    EXPECT_NEAR(f.shareOverOneCode, 2.0 / 12, 1e-15);
}

TEST(Compare, EnvelopeWithoutTheOutputIsAnInternalError) {
    const Images im = withEnvelope();
    EXPECT_THROW(compare(im), Error);
    Images partial = withEnvelope();
    partial.ref.radianceHigh.pop_back();
    EXPECT_THROW(reference::compareImages(partial.ref, partial.refDisplay, partial.linear,
                                          partial.display, {}, &kSrgb),
                 Error);
}

TEST(Compare, SizeMismatchIsAnInternalError) {
    Images im = identicalImages();
    im.display.width = 3;
    try {
        compare(im);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ExitCode::Internal);
    }
}

} // namespace
