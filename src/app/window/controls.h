// The window's interactive state: what the keys, the mouse and a --keys script change.
#pragma once

#include <string>
#include <vector>

#include "app/cli_options.h"
#include "app/window/keys.h"

namespace halfway::app {

// What the frame loop must do after an input.
struct Reaction {
    bool rebuild = false;   // the scene or its encoding changed: new renderer settings
    bool swapchain = false; // the encoding changed between sRGB and UNORM: a new swapchain too
    Reaction& operator|=(const Reaction& other) {
        rebuild |= other.rebuild;
        swapchain |= other.swapchain;
        return *this;
    }
};

// The scene as loaded (for R) and as the controls left it.
class Controls {
  public:
    explicit Controls(Prepared prepared);

    // A settings key of the table (keys.h); any other action changes nothing here.
    Reaction apply(const KeyPress& press);

    // The settings one at a time: the keys and the panel's widgets change them through these
    // (each material of the scene alike). Each asks for a rebuild only when something changed.
    Reaction setSpecularModel(scene::SpecularModel model);
    // B: the other model, the exponent following the 4x rule (Phong e <-> Blinn-Phong 4e).
    Reaction switchModelFourTimes();
    Reaction setShininess(double exponent);
    Reaction scaleShininess(double factor); // [ and ]
    Reaction setGamma(scene::GammaMode gamma);
    Reaction setTransfer(scene::Transfer transfer);
    Reaction setGammaValue(double value);
    Reaction setTextureDecode(scene::TextureDecode decode);
    Reaction setAttenuation(scene::Attenuation attenuation);
    Reaction setIntermediate(scene::Intermediate intermediate);
    Reaction setView(scene::View view);
    // The materials' maps (a scene without any changes nothing): drawn or not, and how both are
    // decoded (--maps, --map-decode).
    Reaction setMaps(scene::Maps maps);
    Reaction setMapDecode(scene::MapDecode decode);
    // The uber baseline or the specialized variants: the window draws with another renderer.
    Reaction setShader(scene::ShaderKind shader);
    // A learner's shading recompiled after a save: drawn from now on (R keeps it).
    void setFile(std::shared_ptr<const render::ForwardShading> file) {
        current_.file = file;
        initial_.file = std::move(file);
    }
    Reaction setLight(std::size_t index, bool on);
    Reaction reset(); // R: everything as loaded, the camera included
    // Mouse look (degrees of yaw and pitch), movement (units along forward, right), zoom.
    bool look(double yawDegrees, double pitchDegrees);
    bool move(double forward, double right);
    bool zoom(double scrollY);
    // Turns the camera about its target, around its up vector, by `degrees` (--orbit).
    void orbit(double degrees);

    // The scene to render now (disabled lights removed) and its output settings.
    scene::Scene scene() const;
    const scene::ResolvedOutput& output() const { return current_.output; }
    scene::ShaderKind shader() const { return current_.shader; }
    // The learner's files (--fragment, --vertex); empty without them.
    const render::ShaderFiles& files() const { return current_.files; }
    // The renderer's shading: --shader's, or the learner's (--fragment, --vertex).
    render::ShadingChoice shading() const { return {current_.shader, current_.file}; }
    // The first object's specular model and exponent (the panel's; the setters set every one).
    scene::SpecularModel specularModel() const;
    double shininess() const;
    scene::Attenuation attenuation() const { return current_.scene.attenuation; }
    // Whether an object of the scene has a normal or a specular map: the maps' settings change
    // nothing without one.
    bool hasMaps() const { return hasMaps_; }
    const std::vector<scene::Light>& lights() const { return current_.scene.lights; } // all
    std::size_t lightCount() const { return lightOn_.size(); }
    // The scene with every light, those switched off included, and which are on (the probe).
    const scene::Scene& sceneWithEveryLight() const { return current_.scene; }
    const std::vector<bool>& lightsOn() const { return lightOn_; }
    int width() const { return current_.width; }
    int height() const { return current_.height; }
    bool lightOn(std::size_t index) const { return lightOn_[index]; }
    std::string title(double frameMs) const;
    // The settings as the title names them, e.g. "Phong 8 | gamma off | decode none | ...".
    std::string describe() const;
    // The scene and output one press away, for each key the table marks as a neighbour (each
    // light's toggle for the lights there are): what a renderer can prepare before the key.
    struct Neighbour {
        scene::Scene scene;
        scene::ResolvedOutput output;
    };
    std::vector<Neighbour> neighbours() const;
    // The scene and output G reaches in the gamma mode `mode`: the current ones if they are in
    // it already.
    Neighbour withGamma(scene::GammaMode mode) const;
    // The speed of WASD, in scene units per second: the camera's distance to its target.
    double moveSpeed() const { return speed_; }

  private:
    void resetCamera();
    // The decode M steps from: the output's, else the one the scene's first map has of its own.
    scene::MapDecode mapDecodeDrawn() const;
    Prepared initial_, current_;
    std::vector<bool> lightOn_;
    bool hasMaps_ = false;
    double yaw_ = 0, pitch_ = 0, speed_ = 1; // degrees; the LearnOpenGL camera's angles
};

} // namespace halfway::app
