// The window's panel (Dear ImGui): a widget for every setting, over the same Controls the keys
// change; the frame-time graphs (the CPU frame, the GPU passes); the log of what each change
// built; and, in a column of its own, the probe.
#pragma once

#include <array>
#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/window/controls.h"
#include "render/live_renderer.h"

struct GLFWwindow;

namespace halfway::app {

class WindowView;

// What the pixel probe reports, shown in the panel's Probe section: filled by the probe, empty
// while there is none.
// The first light's specular lobe at the probed pixel: its V·R and the material's exponent.
struct SpecularLobe {
    double vDotR = 0;
    double shininess = 1;
};

struct ProbeReport {
    std::string pixel;                                     // e.g. "640, 360 (pinned)"
    std::vector<std::pair<std::string, std::string>> rows; // quantity, value
    std::optional<SpecularLobe> lobe;                      // with an object and a light
};

// A learner's shader as the panel's "Your shader" section shows it: the files, what the last save
// gave, glslang's messages (a click prints one whole to stderr) and, with --exercise, the check.
struct ShaderReport {
    std::string files;               // "my.frag"
    std::string state;               // "drawn, compiled in 4.1 ms", "does not compile: ..."
    std::vector<std::string> errors; // FILE:LINE: message, a line each
    // --exercise: its name, the last verdict (empty until the first), its cases' lines.
    std::string exercise;
    std::string verdict;
    bool pass = false, grading = false;
    std::vector<std::string> cases;
    int caseOnScreen = -1; // the case whose camera, lights and exponent the window shows
};

class Panel {
  public:
    // Creates the ImGui context and its GLFW backend, whose callbacks chain to those the window
    // installed before. `scripted`: the panel ignores the pointer (a --frames run draws the
    // same panel wherever the pointer is).
    Panel(GLFWwindow* window, bool visible, bool scripted);
    ~Panel();
    Panel(const Panel&) = delete;
    Panel& operator=(const Panel&) = delete;

    bool visible() const { return visible_; }
    void toggle() { visible_ = !visible_; } // F1
    // Whether the keyboard and the mouse are the panel's (a value being edited, the pointer over
    // it), as of the last panel built; never while hidden.
    bool wantsKeyboard() const;
    bool wantsMouse() const;

    // One frame's CPU time and, where measured, the GPU pass times of a frame the device
    // finished (LiveRenderer::gpuTimes), for the graphs of the last 240.
    void frameTime(double ms, const std::optional<render::PassTimes>& gpu = std::nullopt);
    void log(int frame, std::string line);

    // Builds this frame's panel for a target of `width` x `height` pixels (ImGui::Render()
    // included: the overlay records its draw data), over each side of the view shown (a tab
    // each where it has several; `controls` are the window's). The widgets change the
    // settings through WindowView::edit() and the Controls' setters; returns what the frame loop
    // must do about it. Nothing while hidden.
    Reaction build(Controls& controls, WindowView& view, int width, int height,
                   const ProbeReport& probe, const ShaderReport* shader = nullptr);
    // The next build() keeps the panel's text as ImGui logs it (the widgets' labels and
    // values, a line per row), for text(): what a test reads of the panel (--test-panel-text).
    void captureText() {
        capture_ = true;
        text_.clear();
    }
    const std::string& text() const { return text_; }

  private:
    void settings(int side, Reaction& r, Controls& controls, WindowView& shown);
    void probeColumn(const ProbeReport& probe, float width);
    void logWindow();     // after a window's Begin, while capturing
    void keepWindowLog(); // before its End
    void frameGraph();
    void gpuGraph();
    void logLines();
    void shaderSection(const ShaderReport& shader);

    bool visible_;
    bool scripted_;
    static constexpr int kGraphFrames = 240;
    std::array<float, kGraphFrames> frameMs_{};
    int graphNext_ = 0, graphCount_ = 0;
    std::array<float, kGraphFrames> shownMs_{}; // the graph as shown, oldest first
    int shownCount_ = 0;
    float shownTop_ = 0;
    char shownText_[64] = "";
    double shownAt_ = -1; // ImGui's clock when it was sampled
    // The GPU pass times of the last frames that had them, as frameMs_; gamma 0 without one.
    struct GpuSeries {
        std::array<float, kGraphFrames> scene{}, gamma{}, total{};
        std::array<bool, kGraphFrames> hasGamma{};
    };
    GpuSeries gpuMs_;
    int gpuNext_ = 0, gpuCount_ = 0;
    GpuSeries gpuShown_; // as shown, oldest first
    int gpuShownCount_ = 0;
    bool gpuShownGamma_ = false;
    float gpuShownTop_ = 0;
    char gpuShownText_[96] = "";
    std::deque<std::string> log_;
    bool logGrew_ = false;
    bool capture_ = false, capturing_ = false; // asked for the next build(), in this one
    std::string text_;
};

} // namespace halfway::app
