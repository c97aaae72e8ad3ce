// Randomized property test: seeded random quad scenes with extreme but valid parameters must
// render finite, within the tolerances of the CPU reference, with the validation layer silent.
// HALFWAY_PROPERTY_CASES=N runs N cases (default 300); HALFWAY_PROPERTY_SEED=S reruns case S;
// HALFWAY_PROPERTY_SCENE=FILE renders a scene file it wrote on a failure. The cases are split
// into kShards tests (case i in shard i mod kShards), so that ctest -j runs them side by side.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <random>
#include <string>

#include "base/error.h"
#include "device_fixture.h"

namespace halfway::test {
namespace {

using nlohmann::json;

constexpr int kWidth = 64, kHeight = 36;
constexpr std::uint64_t kDefaultCases = 300;
constexpr int kShards = 4;
// Case i uses seed kFirstSeed + i, so that a failure's seed alone reproduces it.
constexpr std::uint64_t kFirstSeed = 1;
// The accuracy tolerances hold for coordinates up to 1e5 (beyond, only finiteness).
constexpr double kAccurateCoordinate = 1e5;
constexpr double kPi = 3.14159265358979323846;

std::optional<std::uint64_t> environmentNumber(const char* name) {
    const char* value = std::getenv(name);
    if (!value || !*value) return std::nullopt;
    return std::stoull(value);
}

// Draws the parameters of one scene; every distribution leans to the ends of its range, where
// the renderer's special cases live.
class Generator {
  public:
    explicit Generator(std::uint64_t seed) : rng_(seed) {}

    json scene() {
        json s;
        const int quadCount = integer(1, 4);
        const double scale = logUniform(1e-3, 1e3);
        std::vector<Plane> planes;
        json objects = json::array();
        for (int i = 0; i < quadCount; ++i) {
            Plane plane = quadPlane(scale, planes.empty() ? glm::dvec3(0) : planes[0].center);
            objects.push_back(quad(plane));
            planes.push_back(plane);
        }
        const json camera = this->camera(planes[0]);
        json lights = json::array();
        for (int i = 0, n = integer(0, 8); i < n; ++i)
            lights.push_back(light(planes[std::size_t(integer(0, quadCount - 1))], scale));

        s["camera"] = camera;
        s["objects"] = objects;
        s["lights"] = lights;
        if (chance(0.5)) s["background"] = array(colour(1e-6, 10));
        s["attenuation"] = pick({"none", "inverse", "inverse-square"});
        s["min_light_distance"] = logUniform(1e-6, 1);
        s["output"] = output();
        if (chance(0.3)) translate(s);
        return s;
    }

  private:
    struct Plane {
        glm::dvec3 center, normal, tangent;
        glm::dvec2 size;
        // Its normal and tangent are coordinate axes: a light can lie exactly in its plane.
        bool axisAligned = false;
    };

    double uniform(double low, double high) {
        return std::uniform_real_distribution<double>(low, high)(rng_);
    }
    double logUniform(double low, double high) {
        return std::exp(uniform(std::log(low), std::log(high)));
    }
    int integer(int low, int high) { return std::uniform_int_distribution<int>(low, high)(rng_); }
    bool chance(double p) { return uniform(0, 1) < p; }
    std::string pick(std::initializer_list<const char*> names) {
        return *(names.begin() + integer(0, int(names.size()) - 1));
    }
    glm::dvec3 unitVector() {
        // Uniform on the sphere: z uniform in [-1, 1], the azimuth uniform.
        const double z = uniform(-1, 1), phi = uniform(0, 2 * kPi), r = std::sqrt(1 - z * z);
        return {r * std::cos(phi), r * std::sin(phi), z};
    }
    // A unit vector orthogonal to n.
    glm::dvec3 orthogonalTo(const glm::dvec3& n) {
        for (;;) {
            const glm::dvec3 v = unitVector();
            const glm::dvec3 t = v - glm::dot(v, n) * n;
            if (glm::length(t) > 1e-3) return glm::normalize(t);
        }
    }
    glm::dvec3 colour(double low, double high) {
        if (chance(0.3)) return glm::dvec3(logUniform(low, high)); // grey
        return {logUniform(low, high), logUniform(low, high), logUniform(low, high)};
    }
    static json array(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }

    double quadSide(double scale) {
        // Mostly near the scene's scale; sometimes anywhere in the range, for slivers.
        if (chance(0.2)) return logUniform(1e-3, 1e3);
        return std::clamp(scale * logUniform(0.1, 10), 1e-3, 1e3);
    }

    Plane quadPlane(double scale, const glm::dvec3& around) {
        Plane p;
        p.axisAligned = chance(0.3);
        if (p.axisAligned) {
            const int axis = integer(0, 2), other = (axis + integer(1, 2)) % 3;
            p.normal = glm::dvec3(0), p.tangent = glm::dvec3(0);
            p.normal[axis] = chance(0.5) ? 1 : -1;
            p.tangent[other] = chance(0.5) ? 1 : -1;
        } else {
            p.normal = unitVector();
            p.tangent = orthogonalTo(p.normal);
        }
        p.size = {quadSide(scale), quadSide(scale)};
        p.center = around + unitVector() * scale * uniform(0, 2);
        return p;
    }

    json quad(const Plane& p) {
        // The normal and tangent need not be unit: the loader normalizes them.
        const double normalLength = chance(0.2) ? logUniform(1e-3, 1e3) : 1;
        const double tangentLength = chance(0.2) ? logUniform(1e-3, 1e3) : 1;
        json material;
        material["albedo"] =
            array(chance(0.8) ? glm::dvec3(uniform(0, 1), uniform(0, 1), uniform(0, 1))
                              : colour(1e-3, 10));
        if (chance(0.6)) material["ambient"] = chance(0.5) ? uniform(0, 0.3) : logUniform(1e-6, 1);
        json specular;
        specular["model"] = pick({"phong", "blinn-phong"});
        specular["shininess"] = shininess();
        if (chance(0.3))
            specular["color"] = "albedo";
        else
            specular["color"] = array(colour(1e-3, 10));
        material["specular"] = specular;
        return {{"type", "quad"},
                {"center", array(p.center)},
                {"normal", array(p.normal * normalLength)},
                {"tangent", array(p.tangent * tangentLength)},
                {"size", json::array({p.size.x, p.size.y})},
                {"material", material}};
    }

    double shininess() {
        switch (integer(0, 4)) {
        case 0:
            return 0;
        case 1:
            return uniform(0, 1); // fractional: pow with an infinite slope at 0
        case 2:
            return double(integer(1, 1024)); // whole: the squaring pipeline variant
        case 3:
            return std::round(logUniform(1, 1024)); // whole, small ones more often
        default:
            return logUniform(1, 1e4); // pow, up to very sharp highlights
        }
    }

    // Looks at a point of the first quad, mostly from its front side.
    json camera(const Plane& p) {
        const double fov = chance(0.2) ? (chance(0.5) ? 1.0 : 179.0) : uniform(1, 179);
        const glm::dvec3 bitangent = glm::cross(p.normal, p.tangent);
        const glm::dvec3 target = p.center + uniform(-0.4, 0.4) * p.size.x * p.tangent +
                                  uniform(-0.4, 0.4) * p.size.y * bitangent;
        glm::dvec3 direction = unitVector();
        if (chance(0.9) && glm::dot(direction, p.normal) < 0.05)
            direction = glm::normalize(
                direction - (glm::dot(direction, p.normal) - 0.05 - uniform(0, 1)) * p.normal);
        const double extent = std::max(p.size.x, p.size.y);
        const double distance = extent * logUniform(0.2, 5) / std::tan(fov * kPi / 360) + 1e-6;
        const glm::dvec3 position = target + direction * distance;
        glm::dvec3 up;
        do
            up = chance(0.5) ? glm::dvec3(0, 1, 0) : unitVector();
        while (glm::length(glm::cross(-direction, up)) < 1e-3);
        // near ≤ distance ≤ far, with far/near up to 1e6 (and far within the format's 1e10).
        const double ratio = logUniform(1.5, 1e6);
        const double near = std::max(distance / std::pow(ratio, uniform(0, 1)), 1e-6);
        return {{"position", array(position)},
                {"target", array(target)},
                {"up", array(up)},
                {"fov_y", fov},
                {"near", near},
                {"far", std::min(near * ratio, 1e10)}};
    }

    // Near a quad: above it, just above, on or just below its plane, or anywhere around.
    json light(const Plane& p, double scale) {
        const glm::dvec3 bitangent = glm::cross(p.normal, p.tangent);
        const glm::dvec3 foot = p.center + uniform(-0.75, 0.75) * p.size.x * p.tangent +
                                uniform(-0.75, 0.75) * p.size.y * bitangent;
        double height = 0;
        switch (integer(0, 3)) {
        case 0:
            height = scale * logUniform(1e-2, 10);
            break;
        case 1:
            height = scale * logUniform(1e-6, 1e-2);
            break;
        case 2:
            // In the plane only where the height is exactly 0 in double: at h = 0 the specular
            // term jumps (h ≤ 0 gives none, h → 0+ a full one), so for an oblique plane the
            // rounding of n·(position − center) would decide the image.
            height = p.axisAligned ? 0 : scale * 1e-6;
            break;
        default:
            height = -scale * logUniform(1e-6, 10);
            break;
        }
        const glm::dvec3 position = integer(0, 4) == 4
                                        ? p.center + unitVector() * scale * logUniform(0.1, 10)
                                        : foot + height * p.normal;
        return {{"position", array(position)}, {"color", array(colour(1e-6, 1e4))}};
    }

    json output() {
        json o;
        const std::string gamma = pick({"off", "srgb", "shader", "compute"});
        o["gamma"] = gamma;
        if (gamma == "shader" || gamma == "compute") {
            // The contract's curves only: the fast approximations have their own error.
            o["transfer"] = pick({"srgb", "power"});
            if (o["transfer"] == "power") o["gamma_value"] = uniform(1, 3);
        }
        if (gamma == "compute") o["intermediate"] = pick({"rgba16f", "rgba32f", "rgba8"});
        return o;
    }

    // Moves camera, lights and quads alike, keeping every coordinate within the accurate range.
    void translate(json& s) {
        double largest = 0;
        const auto measure = [&](const json& v) {
            for (const json& x : v)
                largest = std::max(largest, std::abs(x.get<double>()));
        };
        measure(s["camera"]["position"]);
        measure(s["camera"]["target"]);
        for (const json& l : s["lights"])
            measure(l["position"]);
        for (const json& o : s["objects"])
            measure(o["center"]);
        const double room = std::max(kAccurateCoordinate - largest, 0.0);
        glm::dvec3 offset;
        for (int c = 0; c < 3; ++c)
            offset[c] = (chance(0.5) ? 1 : -1) * room * uniform(0, 1);
        const auto shift = [&](json& v) {
            for (int c = 0; c < 3; ++c)
                v[c] = v[c].get<double>() + offset[c];
        };
        shift(s["camera"]["position"]);
        shift(s["camera"]["target"]);
        for (json& l : s["lights"])
            shift(l["position"]);
        for (json& o : s["objects"])
            shift(o["center"]);
    }

    std::mt19937_64 rng_;
};

// The worst pixel on both sides and the objects around it: enough to tell a wrong hit (an edge
// the reference did not mark) from wrong shading.
std::string worstPixel(const Comparison& c) {
    const int x = c.figures.worstX, y = c.figures.worstY, w = c.reference.width;
    if (x < 0) return "no worst pixel";
    const std::size_t p = std::size_t(y) * w + x;
    std::string out = "worst pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                      "): object " + std::to_string(c.reference.hit[p]) + ", device";
    for (int k = 0; k < 3; ++k)
        out += " " + std::to_string(c.device.linear.rgba[4 * p + k]);
    out += ", reference";
    for (int k = 0; k < 3; ++k)
        out += " " + std::to_string(c.reference.radiance[3 * p + k]);
    out += ", objects around:";
    for (int ny = std::max(y - 1, 0); ny <= std::min(y + 1, c.reference.height - 1); ++ny)
        for (int nx = std::max(x - 1, 0); nx <= std::min(x + 1, w - 1); ++nx)
            out += " " + std::to_string(c.reference.hit[std::size_t(ny) * w + nx]);
    return out;
}

class PropertyTest : public DeviceTest, public ::testing::WithParamInterface<int> {
  protected:
    // `rerun` says how to run this case alone.
    void runCase(const json& description, const std::string& name, const std::string& rerun) {
        const std::string label =
            rerun + " (scene in test-output/" + name + ".json)\n" + description.dump();
        const int messagesBefore = context().validationMessages();
        bool ok = false;
        try {
            const scene::Scene s = sceneFrom(description);
            const auto output = scene::resolveOutput(s.output, {});
            const Comparison c = renderAndCompare(context(), s, output, kWidth, kHeight, name);
            ok = c.figures.nonFinite == 0 && c.figures.within({});
            EXPECT_EQ(c.figures.nonFinite, 0) << label;
            EXPECT_TRUE(c.figures.within({})) << c.figures.json() << "\n"
                                              << worstPixel(c) << "\n"
                                              << label;
        } catch (const Error& e) {
            ADD_FAILURE() << "halfway::Error (exit " << int(e.code()) << "): " << e.what() << "\n"
                          << label;
        }
        EXPECT_EQ(context().validationMessages(), messagesBefore)
            << "the validation layer reported messages (stderr)\n"
            << label;
        ok = ok && context().validationMessages() == messagesBefore;
        // The scene file, for `halfway compare` or HALFWAY_PROPERTY_SCENE after an edit.
        if (!ok) std::ofstream(testOutputDir() / (name + ".json")) << description.dump(2) << "\n";
    }
    void runSeed(std::uint64_t seed) {
        runCase(Generator(seed).scene(), "property_" + std::to_string(seed),
                "HALFWAY_PROPERTY_SEED=" + std::to_string(seed));
    }
};

// HALFWAY_PROPERTY_SCENE=FILE reruns a scene this test wrote (and someone may have reduced);
// it and HALFWAY_PROPERTY_SEED run in shard 0 only.
TEST_P(PropertyTest, RandomScenesMatchTheReference) {
    const int shard = GetParam();
    const bool single = std::getenv("HALFWAY_PROPERTY_SCENE") ||
                        environmentNumber("HALFWAY_PROPERTY_SEED").has_value();
    if (single && shard != 0) GTEST_SKIP() << "HALFWAY_PROPERTY_SCENE or _SEED: shard 0 runs it";
    if (const char* file = std::getenv("HALFWAY_PROPERTY_SCENE")) {
        std::ifstream in(file);
        runCase(json::parse(in), "property_scene", std::string("HALFWAY_PROPERTY_SCENE=") + file);
        return;
    }
    if (const auto seed = environmentNumber("HALFWAY_PROPERTY_SEED")) {
        runSeed(*seed);
        return;
    }
    const std::uint64_t cases = environmentNumber("HALFWAY_PROPERTY_CASES").value_or(kDefaultCases);
    for (std::uint64_t i = std::uint64_t(shard); i < cases; i += kShards)
        runSeed(kFirstSeed + i);
}

INSTANTIATE_TEST_SUITE_P(Shards, PropertyTest, ::testing::Range(0, kShards));

} // namespace
} // namespace halfway::test
