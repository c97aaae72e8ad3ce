// The window's interactive state: what the keys, the mouse and a --keys script change.
#pragma once

#include <string>
#include <vector>

#include "app/cli_options.h"

namespace halfway::app {

// What the frame loop must do after an input.
struct Reaction {
    bool rebuild = false;    // the scene or its encoding changed: new renderer settings
    bool swapchain = false;  // the encoding changed between sRGB and UNORM: a new swapchain too
    bool screenshot = false; // save this frame (P, F12)
    bool quit = false;
};

// The scene as loaded (for R) and as the controls left it.
class Controls {
  public:
    explicit Controls(Prepared prepared);

    Reaction key(int glfwKey); // one press
    // Mouse look (degrees of yaw and pitch), movement (units along forward, right), zoom.
    bool look(double yawDegrees, double pitchDegrees);
    bool move(double forward, double right);
    bool zoom(double scrollY);
    // Turns the camera about its target, around its up vector, by `degrees` (--orbit).
    void orbit(double degrees);

    // The scene to render now (disabled lights removed) and its output settings.
    scene::Scene scene() const;
    const scene::ResolvedOutput& output() const { return current_.output; }
    bool uber() const { return current_.uber; }
    std::string title(double frameMs) const;
    // The settings as the title names them, e.g. "Phong 8 | gamma off | decode none | ...".
    std::string describe() const;
    // The scene and output one press away, for each key that changes them (B, G, T, A, [, ],
    // the light toggles): what a renderer can prepare before the key is pressed.
    struct Neighbour {
        scene::Scene scene;
        scene::ResolvedOutput output;
    };
    std::vector<Neighbour> neighbours() const;
    // The speed of WASD, in scene units per second: the camera's distance to its target.
    double moveSpeed() const { return speed_; }

  private:
    void resetCamera();
    Prepared initial_, current_;
    std::vector<bool> lightOn_;
    double yaw_ = 0, pitch_ = 0, speed_ = 1; // degrees; the LearnOpenGL camera's angles
};

// The controls, for H and --help.
std::string controlsHelp();

// The attenuation as a title names it ("att 1/d^2").
const char* attenuationLabel(scene::Attenuation a);

// "b:10,g:20" → (frame, GLFW key) pairs; throws (exit 2) naming a bad entry.
struct ScriptedKey {
    int frame;
    int key;
};
std::vector<ScriptedKey> parseKeyScript(const std::string& script);

} // namespace halfway::app
