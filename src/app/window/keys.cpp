// The window's key table, and the help and the script names read from it.
#include "app/window/keys.h"

#include <algorithm>
#include <cctype>
#include <sstream>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "base/error.h"
#include "scene/settings.h"

namespace halfway::app {

const std::vector<KeyBinding>& keyBindings() {
    static const std::vector<KeyBinding> table = [] {
        using A = KeyAction;
        std::vector<KeyBinding> t = {
            {{GLFW_KEY_B},
             {"b"},
             "B",
             "Phong <-> Blinn-Phong, Phong e <-> Blinn-Phong 4e (the 4x rule: holds seen from "
             "above, not at a grazing view)",
             A::SwitchModel,
             true},
            {{GLFW_KEY_G, GLFW_KEY_SPACE},
             {"g", "space"},
             "G, Space",
             "gamma: " + scene::cycleNames<scene::GammaMode>(),
             A::NextGamma,
             true},
            {{GLFW_KEY_T},
             {"t"},
             "T",
             "texture decode: " + scene::cycleNames<scene::TextureDecode>(),
             A::NextTextureDecode,
             true},
            {{GLFW_KEY_A},
             {"a"},
             "A",
             "attenuation: " + scene::cycleNames<scene::Attenuation>() +
                 " (while the right button is held, A strafes)",
             A::NextAttenuation,
             true},
            {{GLFW_KEY_C},
             {"c"},
             "C",
             "view: " + scene::cycleNames<scene::View>(),
             A::NextView,
             true},
            {{GLFW_KEY_M},
             {"m"},
             "M",
             "map decode: " + scene::cycleNames<scene::MapDecode>() +
                 " (the specular and normal maps; nothing in a scene without maps)",
             A::NextMapDecode,
             true},
            {{GLFW_KEY_LEFT_BRACKET, GLFW_KEY_RIGHT_BRACKET},
             {"[", "]"},
             "[, ]",
             "halve / double the shininess",
             A::ScaleShininess,
             true},
            {{}, {}, "1-9", "toggle light 1-9", A::ToggleLight, true},
            {{GLFW_KEY_V},
             {"v"},
             "V",
             "split view on / off: two settings side by side, both as the window was (the "
             "keys act on the half under the cursor, or the one chosen with Tab; drag the "
             "divider with the left mouse button)",
             A::SwapView},
            {{GLFW_KEY_TAB},
             {"tab"},
             "Tab",
             "split view: the keys act on the other half",
             A::OtherHalf},
            {{GLFW_KEY_D},
             {"d"},
             "D",
             "split view: the difference map |left - right| in place of the right half (while "
             "the right button is held, D strafes)",
             A::Difference},
            {{GLFW_KEY_R},
             {"r"},
             "R",
             "reset the scene, the camera and the settings (in the split view: both halves)",
             A::Reset},
            {{GLFW_KEY_P, GLFW_KEY_F12},
             {"p", "f12"},
             "P, F12",
             "save the frame: PNG (display codes) and EXR (linear radiance)",
             A::Screenshot},
            {{GLFW_KEY_F1},
             {"f1"},
             "F1",
             "show or hide the panel (its widgets change what the keys change; the keys go to "
             "the panel while it edits a value, the mouse while over it)",
             A::Panel},
            {{GLFW_KEY_H}, {"h"}, "H", "print these controls", A::Help},
            {{GLFW_KEY_ESCAPE}, {"esc"}, "Esc", "quit", A::Quit},
        };
        for (KeyBinding& row : t)
            if (row.action == A::ToggleLight)
                for (int light = 0; light < 9; ++light) {
                    row.keys.push_back(GLFW_KEY_1 + light);
                    row.scripts.push_back(std::to_string(light + 1));
                }
        return t;
    }();
    return table;
}

std::optional<KeyPress> keyPress(int glfwKey) {
    for (const KeyBinding& row : keyBindings()) {
        const auto at = std::find(row.keys.begin(), row.keys.end(), glfwKey);
        if (at != row.keys.end()) return KeyPress{row.action, std::size_t(at - row.keys.begin())};
    }
    return std::nullopt;
}

std::string controlsHelp() {
    constexpr std::size_t kColumn = 12, kWidth = 96;
    std::string out = "halfway window controls:\n";
    // Each row's help wrapped at word boundaries into the column after its label.
    auto line = [&](const std::string& label, const std::string& help) {
        std::string text = "  " + label;
        text.resize(std::max(text.size() + 1, kColumn), ' ');
        std::istringstream words(help);
        std::size_t width = text.size();
        bool first = true;
        for (std::string word; words >> word;) {
            if (!first && width + 1 + word.size() > kWidth) {
                text += "\n" + std::string(kColumn, ' ');
                width = kColumn;
                first = true;
            }
            if (!first) {
                text += ' ';
                ++width;
            }
            text += word;
            width += word.size();
            first = false;
        }
        out += text + "\n";
    };
    for (const KeyBinding& row : keyBindings())
        line(row.label, row.help);
    line("right drag", "look around, and W A S D move meanwhile");
    line("scroll", "zoom (field of view, 1-120 degrees)");
    line("left click", "pin the probe at the pointer (in the split view: drag the divider)");
    return out;
}

std::string scriptNames() {
    std::string names;
    for (const KeyBinding& row : keyBindings())
        for (const std::string& name : row.scripts)
            names += (names.empty() ? "" : ", ") + name;
    return names;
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
        std::transform(name.begin(), name.end(), name.begin(),
                       [](unsigned char c) { return char(std::tolower(c)); });
        int frame = -1;
        try {
            std::size_t used = 0;
            frame = std::stoi(entry.substr(colon + 1), &used);
            if (used != entry.size() - colon - 1) frame = -1;
        } catch (const std::exception&) {
        }
        if (frame < 0) throwInput("--keys: \"" + entry + "\": the frame must be a number >= 0");
        std::optional<int> key;
        for (const KeyBinding& row : keyBindings())
            for (std::size_t i = 0; i < row.scripts.size() && !key; ++i)
                if (row.scripts[i] == name) key = row.keys[i];
        if (!key) throwInput("--keys: unknown key \"" + name + "\" (" + scriptNames() + ")");
        keys.push_back({frame, *key});
    }
    return keys;
}

} // namespace halfway::app
