// The window's pixel probe: the reference's numbers at a pixel, as the panel's rows.
#include "app/window/probe_view.h"

#include <cstdio>
#include <limits>

namespace halfway::app {
namespace {

// The panel's rows for a probed pixel: what makes Phong's highlight end where it does.
ProbeReport probeReport(const reference::PixelProbe& p, bool pinned, double shininess) {
    ProbeReport report;
    report.pixel = std::to_string(p.x) + ", " + std::to_string(p.y) + (pinned ? " (pinned)" : "");
    char text[160];
    auto vec = [&](const glm::dvec3& v) {
        std::snprintf(text, sizeof text, "%.4f %.4f %.4f", v.x, v.y, v.z);
        return std::string(text);
    };
    auto num = [&](double v) {
        std::snprintf(text, sizeof text, "%.6g", v);
        return std::string(text);
    };
    report.rows.push_back({"object", p.object ? std::to_string(*p.object) : "background"});
    if (p.position) report.rows.push_back({"position", vec(*p.position)});
    if (p.normal) report.rows.push_back({"normal N", vec(*p.normal)});
    report.rows.push_back({"view V", vec(p.view)});
    for (const reference::LightProbe& l : p.lights) {
        const std::string n = "light " + std::to_string(l.index + 1) + (l.enabled ? "" : " (off)");
        report.rows.push_back({n + " L", vec(l.toLight)});
        report.rows.push_back({"  distance, att", num(l.distance) + ", " + num(l.attenuation)});
        report.rows.push_back({"  N.L", num(l.nDotL)});
        report.rows.push_back({"  R", vec(l.reflect)});
        report.rows.push_back({"  V.R", num(l.vDotR)});
        report.rows.push_back({"  H", vec(l.halfway)});
        report.rows.push_back({"  N.H", num(l.nDotH)});
        report.rows.push_back({"  Phong, Blinn-Phong", num(l.phong) + ", " + num(l.blinnPhong)});
        report.rows.push_back({"  Phong cut off", l.cutOff ? "yes (V.R <= 0 < N.H)" : "no"});
    }
    if (p.object && !p.lights.empty())
        report.lobe = SpecularLobe{.vDotR = p.lights.front().vDotR, .shininess = shininess};
    report.rows.push_back({"radiance", vec(p.radiance)});
    report.rows.push_back({"reference code", std::to_string(p.code[0]) + " " +
                                                 std::to_string(p.code[1]) + " " +
                                                 std::to_string(p.code[2])});
    return report;
}

} // namespace

ProbeView::ProbeView(const std::string& pin, int width, int height) {
    if (pin.empty()) return;
    pinned_ = parsePixel(pin, "--probe");
    checkPixel(*pinned_, "--probe", pin, width, height);
}

void ProbeView::update(const Controls& controls, std::optional<Pixel> hovered, int width,
                       int height) {
    const std::optional<Pixel> at = pinned_ ? pinned_ : hovered;
    if (!at || at->x >= width || at->y >= height) return;
    const scene::Camera& c = controls.scene().camera;
    char camera[160];
    std::snprintf(camera, sizeof camera, "%d,%d %dx%d %.9g,%.9g,%.9g %.9g,%.9g,%.9g %.9g",
                  int(at->x), int(at->y), width, height, c.position.x, c.position.y, c.position.z,
                  c.target.x, c.target.y, c.target.z, c.fovY);
    const std::string key = std::string(camera) + controls.describe();
    const bool due = pinned_ || Clock::now() - lastTime_ > std::chrono::milliseconds(250);
    if (key == probedKey_ || !due) return;
    const scene::Scene& scene = controls.sceneWithEveryLight();
    probed_ = reference::probePixel(scene,
                                    {.width = width, .height = height, .output = controls.output()},
                                    int(at->x), int(at->y), controls.lightsOn());
    probedKey_ = key;
    lastTime_ = Clock::now();
    report_ = probeReport(
        *probed_, pinned_.has_value(),
        probed_->object ? scene.objects[std::size_t(*probed_->object)].material.specular.shininess
                        : 1.0);
}

void ProbeView::readDevice(const image::Image8& codes, const image::ImageF* linear) {
    if (!pinned_ || !probed_) return;
    const std::size_t p = 4 * (std::size_t(probed_->y) * codes.width + probed_->x);
    DevicePixel d;
    for (int c = 0; c < 3; ++c) {
        d.code[c] = codes.rgba.at(p + c);
        d.radiance[c] = linear ? double(linear->rgba.at(p + c))
                               : std::numeric_limits<double>::quiet_NaN(); // not read back
    }
    device_ = d;
}

std::string ProbeView::exitField() const {
    if (!pinned_ || !probed_) return "";
    return ",\"probe\":" + probeJson(*probed_, device_).dump();
}

} // namespace halfway::app
