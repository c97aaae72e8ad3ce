// Key and mouse handling over the scene: each input edits the scene or its output settings.
#include "app/window/controls.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <glm/glm.hpp>

namespace halfway::app {

Controls::Controls(Prepared prepared)
    : initial_(std::move(prepared)), current_(initial_),
      lightOn_(initial_.scene.lights.size(), true),
      hasMaps_(std::any_of(
          initial_.scene.objects.begin(), initial_.scene.objects.end(),
          [](const scene::Quad& o) { return o.material.normalMap || o.material.specularMap; })) {
    resetCamera();
}

void Controls::resetCamera() {
    const auto& c = initial_.scene.camera;
    glm::dvec3 f = glm::normalize(c.target - c.position);
    yaw_ = glm::degrees(std::atan2(f.z, f.x));
    pitch_ = glm::degrees(std::asin(std::clamp(f.y, -1.0, 1.0)));
    speed_ = std::max(glm::length(c.target - c.position), 1e-3);
}

Reaction Controls::apply(const KeyPress& press) {
    const auto& out = current_.output;
    switch (press.action) {
    case KeyAction::SwitchModel:
        return switchModelFourTimes();
    case KeyAction::NextGamma:
        return setGamma(scene::next(out.gamma));
    case KeyAction::NextTextureDecode:
        return setTextureDecode(scene::next(out.textureDecode));
    case KeyAction::NextAttenuation:
        return setAttenuation(scene::next(current_.scene.attenuation));
    case KeyAction::NextView:
        return setView(scene::next(out.view));
    case KeyAction::NextMapDecode:
        return setMapDecode(scene::next(mapDecodeDrawn()));
    case KeyAction::ScaleShininess:
        return scaleShininess(press.index == 0 ? 0.5 : 2.0);
    case KeyAction::ToggleLight:
        if (press.index < lightOn_.size()) return setLight(press.index, !lightOn_[press.index]);
        return {};
    case KeyAction::Reset:
        return reset();
    default:
        return {};
    }
}

Reaction Controls::setSpecularModel(scene::SpecularModel model) {
    Reaction r;
    for (auto& o : current_.scene.objects) {
        r.rebuild |= o.material.specular.model != model;
        o.material.specular.model = model;
    }
    return r;
}

Reaction Controls::switchModelFourTimes() {
    // Same highlight size across the switch: Blinn-Phong's N·H exponent is about four
    // times Phong's V·R exponent.
    for (auto& o : current_.scene.objects) {
        auto& s = o.material.specular;
        const bool phong = s.model == scene::SpecularModel::Phong;
        s.model = phong ? scene::SpecularModel::BlinnPhong : scene::SpecularModel::Phong;
        s.shininess = phong ? s.shininess * 4 : s.shininess / 4;
    }
    return {.rebuild = true};
}

Reaction Controls::setShininess(double exponent) {
    Reaction r;
    for (auto& o : current_.scene.objects) {
        r.rebuild |= o.material.specular.shininess != exponent;
        o.material.specular.shininess = exponent;
    }
    return r;
}

Reaction Controls::scaleShininess(double factor) {
    for (auto& o : current_.scene.objects)
        o.material.specular.shininess =
            std::clamp(o.material.specular.shininess * factor, 0.0, 1e6);
    return {.rebuild = true};
}

Reaction Controls::setGamma(scene::GammaMode gamma) {
    auto& out = current_.output;
    const bool wasSrgb = scene::implies(out.gamma).srgbAttachment;
    Reaction r{.rebuild = out.gamma != gamma};
    out.gamma = gamma;
    // The swapchain's format follows the encoding: sRGB where the attachment encodes.
    r.swapchain = wasSrgb != scene::implies(gamma).srgbAttachment;
    return r;
}

Reaction Controls::setView(scene::View view) {
    Reaction r{.rebuild = current_.output.view != view};
    current_.output.view = view;
    return r;
}

Reaction Controls::setMaps(scene::Maps maps) {
    if (!hasMaps_) return {};
    Reaction r{.rebuild = current_.output.maps != maps};
    current_.output.maps = maps;
    return r;
}

Reaction Controls::setMapDecode(scene::MapDecode decode) {
    if (!hasMaps_) return {};
    Reaction r{.rebuild = current_.output.mapDecode != decode};
    current_.output.mapDecode = decode;
    return r;
}

scene::MapDecode Controls::mapDecodeDrawn() const {
    if (current_.output.mapDecode) return *current_.output.mapDecode;
    for (const scene::Quad& o : current_.scene.objects)
        for (const auto* map : {&o.material.normalMap, &o.material.specularMap})
            if (*map)
                return scene::decodesAsSrgb(**map, current_.output) ? scene::MapDecode::Srgb
                                                                    : scene::MapDecode::Linear;
    return scene::MapDecode::Linear;
}

Reaction Controls::setTransfer(scene::Transfer transfer) {
    Reaction r{.rebuild = current_.output.transfer != transfer};
    current_.output.transfer = transfer;
    return r;
}

Reaction Controls::setGammaValue(double value) {
    Reaction r{.rebuild = current_.output.gammaValue != value};
    current_.output.gammaValue = value;
    return r;
}

Reaction Controls::setTextureDecode(scene::TextureDecode decode) {
    Reaction r{.rebuild = current_.output.textureDecode != decode};
    current_.output.textureDecode = decode;
    return r;
}

Reaction Controls::setAttenuation(scene::Attenuation attenuation) {
    Reaction r{.rebuild = current_.scene.attenuation != attenuation};
    current_.scene.attenuation = attenuation;
    return r;
}

Reaction Controls::setIntermediate(scene::Intermediate intermediate) {
    Reaction r{.rebuild = current_.output.intermediate != intermediate};
    current_.output.intermediate = intermediate;
    return r;
}

Reaction Controls::setShader(scene::ShaderKind shader) {
    Reaction r{.rebuild = current_.shader != shader};
    current_.shader = shader;
    return r;
}

Reaction Controls::setLight(std::size_t index, bool on) {
    Reaction r{.rebuild = lightOn_.at(index) != on};
    lightOn_[index] = on;
    return r;
}

Reaction Controls::reset() {
    current_ = initial_;
    lightOn_.assign(lightOn_.size(), true);
    resetCamera();
    return {.rebuild = true, .swapchain = true};
}

scene::SpecularModel Controls::specularModel() const {
    const auto& objects = current_.scene.objects;
    return objects.empty() ? scene::SpecularModel::BlinnPhong
                           : objects.front().material.specular.model;
}

double Controls::shininess() const {
    const auto& objects = current_.scene.objects;
    return objects.empty() ? 0 : objects.front().material.specular.shininess;
}

std::vector<Controls::Neighbour> Controls::neighbours() const {
    std::vector<Neighbour> out;
    for (const KeyBinding& row : keyBindings()) {
        if (!row.neighbour) continue;
        // A row's keys that do the same (G and Space) are one neighbour; a light's key is one
        // for each light there is.
        const std::size_t presses =
            row.action == KeyAction::ToggleLight
                ? std::min(row.keys.size(), lightOn_.size())
                : (row.action == KeyAction::ScaleShininess ? row.keys.size() : 1);
        for (std::size_t index = 0; index < presses; ++index) {
            Controls next = *this;
            // A press that changes nothing (M in a scene without maps) needs nothing ahead.
            if (next.apply({row.action, index}).rebuild)
                out.push_back({next.scene(), next.output()});
        }
    }
    return out;
}

Controls::Neighbour Controls::withGamma(scene::GammaMode mode) const {
    Controls next = *this;
    // G cycles through every mode: at most one press per mode reaches it.
    for (std::size_t press = 0;
         press < std::size(scene::kGammaModes) && next.output().gamma != mode; ++press)
        next.apply({KeyAction::NextGamma});
    return {next.scene(), next.output()};
}

bool Controls::look(double yawDegrees, double pitchDegrees) {
    if (yawDegrees == 0 && pitchDegrees == 0) return false;
    yaw_ += yawDegrees;
    pitch_ = std::clamp(pitch_ + pitchDegrees, -89.0, 89.0); // never parallel to up
    auto& c = current_.scene.camera;
    const double y = glm::radians(yaw_), p = glm::radians(pitch_);
    glm::dvec3 f{std::cos(y) * std::cos(p), std::sin(p), std::sin(y) * std::cos(p)};
    c.target = c.position + f * glm::length(c.target - c.position);
    return true;
}

bool Controls::move(double forward, double right) {
    if (forward == 0 && right == 0) return false;
    auto& c = current_.scene.camera;
    const auto frame = scene::cameraFrame(c);
    const glm::dvec3 step = frame.forward * forward + frame.right * right;
    c.position += step;
    c.target += step;
    return true;
}

bool Controls::zoom(double scrollY) {
    if (scrollY == 0) return false;
    auto& fov = current_.scene.camera.fovY;
    fov = std::clamp(fov - scrollY, 1.0, 120.0);
    return true;
}

void Controls::orbit(double degrees) {
    auto& c = current_.scene.camera;
    const glm::dvec3 axis = glm::normalize(c.up), offset = c.position - c.target;
    const double a = glm::radians(degrees);
    // Rodrigues' rotation of the offset about the axis.
    const glm::dvec3 turned = offset * std::cos(a) + glm::cross(axis, offset) * std::sin(a) +
                              axis * glm::dot(axis, offset) * (1 - std::cos(a));
    c.position = c.target + turned;
    const glm::dvec3 f = glm::normalize(-turned); // keep mouse look continuous
    yaw_ = glm::degrees(std::atan2(f.z, f.x));
}

scene::Scene Controls::scene() const {
    scene::Scene s = current_.scene;
    s.lights.clear();
    for (std::size_t i = 0; i < lightOn_.size(); ++i)
        if (lightOn_[i]) s.lights.push_back(current_.scene.lights[i]);
    return s;
}

std::string Controls::title(double frameMs) const {
    char ms[32];
    std::snprintf(ms, sizeof ms, " | %.2f ms", frameMs);
    return "halfway - " + describe() + ms;
}

std::string Controls::describe() const {
    std::ostringstream t;
    const auto& objects = current_.scene.objects;
    if (!objects.empty()) {
        const auto& s = objects.front().material.specular;
        t << scene::label(s.model) << " " << s.shininess;
    }
    t << " | " << scene::label(current_.output.gamma) << " | "
      << scene::label(current_.output.textureDecode) << " | "
      << scene::label(current_.scene.attenuation);
    if (current_.output.view != scene::View::Final)
        t << " | " << scene::label(current_.output.view);
    // The maps' settings where there are maps; left to each map's encoding, the scene's own.
    if (hasMaps_ && current_.output.maps == scene::Maps::Off)
        t << " | " << scene::label(current_.output.maps);
    else if (hasMaps_ && current_.output.mapDecode)
        t << " | " << scene::label(*current_.output.mapDecode);
    t << " | lights ";
    for (std::size_t i = 0; i < lightOn_.size(); ++i)
        t << (lightOn_[i] ? char('1' + std::min<std::size_t>(i, 8)) : '-');
    t << " | fov " << current_.scene.camera.fovY;
    if (current_.file) t << " | " << current_.files.describe();
    return t.str();
}

} // namespace halfway::app
