// Key and mouse handling over the scene: each input edits the scene or its output settings.
#include "app/window/controls.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <glm/glm.hpp>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "base/error.h"

namespace halfway::app {

Controls::Controls(Prepared prepared)
    : initial_(std::move(prepared)), current_(initial_),
      lightOn_(initial_.scene.lights.size(), true) {
    resetCamera();
}

void Controls::resetCamera() {
    const auto& c = initial_.scene.camera;
    glm::dvec3 f = glm::normalize(c.target - c.position);
    yaw_ = glm::degrees(std::atan2(f.z, f.x));
    pitch_ = glm::degrees(std::asin(std::clamp(f.y, -1.0, 1.0)));
    speed_ = std::max(glm::length(c.target - c.position), 1e-3);
}

Reaction Controls::key(int key) {
    const auto& out = current_.output;
    switch (key) {
    case GLFW_KEY_B:
        return switchModelFourTimes();
    case GLFW_KEY_G:
    case GLFW_KEY_SPACE:
        return setGamma(scene::next(out.gamma));
    case GLFW_KEY_T:
        return setTextureDecode(scene::next(out.textureDecode));
    case GLFW_KEY_A:
        return setAttenuation(scene::next(current_.scene.attenuation));
    case GLFW_KEY_C:
        return setView(scene::next(out.view));
    case GLFW_KEY_LEFT_BRACKET:
    case GLFW_KEY_RIGHT_BRACKET:
        return scaleShininess(key == GLFW_KEY_RIGHT_BRACKET ? 2.0 : 0.5);
    case GLFW_KEY_R:
        return reset();
    case GLFW_KEY_P:
    case GLFW_KEY_F12:
        return {.screenshot = true};
    case GLFW_KEY_H:
        std::fputs(controlsHelp().c_str(), stdout);
        std::fflush(stdout);
        return {};
    case GLFW_KEY_ESCAPE:
        return {.quit = true};
    default:
        if (key >= GLFW_KEY_1 && key <= GLFW_KEY_9 &&
            std::size_t(key - GLFW_KEY_1) < lightOn_.size())
            return setLight(std::size_t(key - GLFW_KEY_1), !lightOn_[key - GLFW_KEY_1]);
    }
    return {};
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
    std::vector<int> keys = {GLFW_KEY_B,
                             GLFW_KEY_G,
                             GLFW_KEY_T,
                             GLFW_KEY_A,
                             GLFW_KEY_C,
                             GLFW_KEY_LEFT_BRACKET,
                             GLFW_KEY_RIGHT_BRACKET};
    for (std::size_t i = 0; i < lightOn_.size() && i < 9; ++i)
        keys.push_back(GLFW_KEY_1 + int(i));
    std::vector<Neighbour> out;
    for (int key : keys) {
        Controls next = *this;
        next.key(key);
        out.push_back({next.scene(), next.output()});
    }
    return out;
}

Controls::Neighbour Controls::withGamma(scene::GammaMode mode) const {
    Controls next = *this;
    // G cycles through every mode: at most one press per mode reaches it.
    for (std::size_t press = 0;
         press < std::size(scene::kGammaModes) && next.output().gamma != mode; ++press)
        next.key(GLFW_KEY_G);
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
    t << " | lights ";
    for (std::size_t i = 0; i < lightOn_.size(); ++i)
        t << (lightOn_[i] ? char('1' + std::min<std::size_t>(i, 8)) : '-');
    t << " | fov " << current_.scene.camera.fovY;
    return t.str();
}

std::string controlsHelp() {
    return "halfway window controls:\n"
           "  B          Phong <-> Blinn-Phong, Phong e <-> Blinn-Phong 4e (the 4x rule: holds "
           "seen from above, not at a grazing view)\n"
           "  G, Space   gamma: " +
           scene::cycleNames<scene::GammaMode>() +
           "\n"
           "  T          texture decode: " +
           scene::cycleNames<scene::TextureDecode>() +
           "\n"
           "  A          attenuation: " +
           scene::cycleNames<scene::Attenuation>() +
           "\n"
           "  C          view: " +
           scene::cycleNames<scene::View>() +
           "\n"
           "  [ / ]      halve / double the shininess\n"
           "  1-9        toggle light 1-9\n"
           "  right drag look around, and W A S D move meanwhile (so A alone stays attenuation)\n"
           "  scroll     zoom (field of view, 1-120 degrees)\n"
           "  V          split view: two settings side by side (the keys act on the half under\n"
           "             the cursor, or the one chosen with Tab; drag the divider with the left\n"
           "             mouse button)\n"
           "  Tab        split view: the keys act on the other half\n"
           "  R          reset everything\n"
           "  P, F12     save the frame: PNG (display codes) and EXR (linear radiance)\n"
           "  F1         show or hide the panel (its widgets change what the keys change; the\n"
           "             keys go to the panel while it edits a value, the mouse while over it)\n"
           "  H          print these controls\n"
           "  Esc        quit\n";
}

std::vector<ScriptedKey> parseKeyScript(const std::string& script) {
    std::vector<ScriptedKey> keys;
    std::stringstream in(script);
    std::string entry;
    while (std::getline(in, entry, ',')) {
        auto colon = entry.rfind(':');
        if (colon == std::string::npos || colon == 0)
            throwInput("--keys: \"" + entry + "\" is not KEY:FRAME... expected e.g. b:10");
        std::string name = entry.substr(0, colon);
        std::transform(name.begin(), name.end(), name.begin(), ::tolower);
        int frame = -1;
        try {
            std::size_t used = 0;
            frame = std::stoi(entry.substr(colon + 1), &used);
            if (used != entry.size() - colon - 1) frame = -1;
        } catch (const std::exception&) {
        }
        if (frame < 0) throwInput("--keys: \"" + entry + "\": the frame must be a number >= 0");
        int key = GLFW_KEY_UNKNOWN;
        if (name.size() == 1 && name[0] >= 'a' && name[0] <= 'z')
            key = GLFW_KEY_A + (name[0] - 'a');
        else if (name.size() == 1 && name[0] >= '0' && name[0] <= '9')
            key = GLFW_KEY_0 + (name[0] - '0');
        else if (name == "[")
            key = GLFW_KEY_LEFT_BRACKET;
        else if (name == "]")
            key = GLFW_KEY_RIGHT_BRACKET;
        else if (name == "space")
            key = GLFW_KEY_SPACE;
        else if (name == "tab")
            key = GLFW_KEY_TAB;
        else if (name == "f12")
            key = GLFW_KEY_F12;
        else if (name == "f1")
            key = GLFW_KEY_F1;
        else if (name == "esc" || name == "escape")
            key = GLFW_KEY_ESCAPE;
        if (key == GLFW_KEY_UNKNOWN)
            throwInput("--keys: unknown key \"" + name +
                       "\" (a-z, 0-9, [, ], space, tab, f1, f12, esc)");
        keys.push_back({frame, key});
    }
    return keys;
}

} // namespace halfway::app
