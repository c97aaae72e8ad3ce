// The window's keys as one table: the key handler, H's help, --keys' names and the prefetch of
// what one press away needs all read it (docs/window.md's key table is tested against it).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace halfway::app {

// What a key does. The settings' actions change the controls of the side the keys act on
// (Controls::apply), the view's go to the view shown (WindowView::key), the window's to the loop.
enum class KeyAction {
    // The settings'.
    SwitchModel,
    NextGamma,
    NextTextureDecode,
    NextAttenuation,
    NextView,
    NextMapDecode,
    ScaleShininess, // [ halves, ] doubles
    ToggleLight,    // the light of the key's place in its row
    Reset,
    // The view's.
    OtherHalf,
    Difference,
    // The window's.
    SwapView,
    Panel,
    Screenshot,
    Help,
    Quit,
};

struct KeyBinding {
    std::vector<int> keys;            // GLFW key codes
    std::vector<std::string> scripts; // each key's name in --keys
    std::string label;                // the keys as the help and docs/window.md's table name them
    std::string help;                 // what H prints after the label
    KeyAction action;
    bool neighbour = false; // what one press away needs is compiled ahead (Controls::neighbours)
};

// Every key of the window, in the order H lists them.
const std::vector<KeyBinding>& keyBindings();

// A key pressed: its action and its place among its row's keys (a light's index).
struct KeyPress {
    KeyAction action;
    std::size_t index = 0;
};
std::optional<KeyPress> keyPress(int glfwKey);

// The controls, for H and --help: the table's rows, then the mouse.
std::string controlsHelp();

// "b:10,g:20" → (frame, GLFW key) pairs; throws (exit 2) naming a bad entry.
struct ScriptedKey {
    int frame;
    int key;
};
std::vector<ScriptedKey> parseKeyScript(const std::string& script);
// The names --keys accepts, as its help and errors list them ("b, g, space, ...").
std::string scriptNames();

} // namespace halfway::app
