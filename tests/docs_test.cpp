// The documentation against the code: every key and value the scene loader accepts is named in
// docs/scene-format.md, every value of a render option in docs/cli.md, and every relative link
// in README.md and docs/ leads to a file (and heading) that exists.
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "scene/scene.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kSource = HALFWAY_TEST_SOURCE_DIR;

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    EXPECT_TRUE(in) << p;
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::stringstream in(text);
    for (std::string line; std::getline(in, line);)
        out.push_back(line);
    return out;
}

// The cells of a Markdown table row, split at the pipes that are not escaped (`\|`).
std::vector<std::string> cells(const std::string& row) {
    std::vector<std::string> out;
    std::string cell;
    for (std::size_t i = 1; i < row.size(); ++i) {
        if (row[i] == '|' && row[i - 1] != '\\') {
            out.push_back(cell);
            cell.clear();
        } else {
            cell += row[i];
        }
    }
    return out;
}

// The contents of the code spans of `text`.
std::vector<std::string> codeSpans(const std::string& text) {
    std::vector<std::string> out;
    for (std::size_t open = text.find('`'); open != std::string::npos;) {
        std::size_t close = text.find('`', open + 1);
        if (close == std::string::npos) break;
        out.push_back(text.substr(open + 1, close - open - 1));
        open = text.find('`', close + 1);
    }
    return out;
}

// The names a code span gives: `a|b` (or `a\|b` inside a table) names a and b; quotes around a
// JSON string are not part of the name.
std::vector<std::string> namesIn(std::string span) {
    std::vector<std::string> out;
    span = std::regex_replace(span, std::regex(R"(\\\|)"), "|");
    std::stringstream in(span);
    for (std::string name; std::getline(in, name, '|');) {
        if (name.size() >= 2 && name.front() == '"' && name.back() == '"')
            name = name.substr(1, name.size() - 2);
        out.push_back(name);
    }
    return out;
}

// docs/scene-format.md's key table: for each key path in a row's first cell, the names given in
// code spans in the rest of the row.
std::map<std::string, std::set<std::string>> sceneFormatRows() {
    std::map<std::string, std::set<std::string>> rows;
    for (const std::string& line : lines(slurp(kSource / "docs/scene-format.md"))) {
        if (line.empty() || line[0] != '|') continue;
        std::vector<std::string> c = cells(line);
        if (c.size() < 2) continue;
        std::set<std::string> values;
        for (std::size_t i = 1; i < c.size(); ++i)
            for (const std::string& span : codeSpans(c[i]))
                for (const std::string& name : namesIn(span))
                    values.insert(name);
        for (const std::string& key : codeSpans(c[0]))
            rows[key].insert(values.begin(), values.end());
    }
    return rows;
}

// A valid scene with every object the format has (output, a light, a textured material), so a
// bad value can be put anywhere in it.
json fullScene() {
    return json::parse(R"({
        "camera": {"position": [0, 1, 3], "target": [0, 0, 0]},
        "attenuation": "inverse",
        "output": {"gamma": "srgb"},
        "lights": [{"position": [0, 1, 0], "color": [1, 1, 1]}],
        "objects": [{"type": "quad", "center": [0, 0, 0], "normal": [0, 1, 0],
                     "tangent": [1, 0, 0], "size": [1, 1],
                     "material": {"specular": {"model": "phong"},
                                  "texture": {"builtin": "checker"},
                                  "specular_map": {"builtin": "wood-specular"},
                                  "normal_map": {"builtin": "wood-normal"}}}]})");
}

// The loader's message for `scene`, which must be refused.
std::string refusal(const json& scene) {
    try {
        halfway::scene::parseScene(scene.dump(), "doc.json");
    } catch (const halfway::Error& e) {
        EXPECT_EQ(e.code(), halfway::ExitCode::BadInput);
        return e.what();
    }
    ADD_FAILURE() << "accepted: " << scene.dump();
    return {};
}

// "doc.json: objects[0].material.specular.model: ..." -> "objects[].material.specular.model".
std::string keyPath(const std::string& message) {
    const std::string prefix = "doc.json: ";
    std::string path =
        message.substr(prefix.size(), message.find(": ", prefix.size()) - prefix.size());
    return std::regex_replace(path, std::regex(R"(\[[0-9]+\])"), "[]");
}

// The names a refusal lists as accepted: "expected one of a, b, got ..." or the quoted strings
// of "expected an array of 3 numbers or "albedo", got ...".
std::vector<std::string> acceptedNames(const std::string& message) {
    std::vector<std::string> names;
    const std::size_t got = message.rfind(", got ");
    if (auto one = message.find("expected one of "); one != std::string::npos && got > one) {
        std::stringstream in(message.substr(one + 16, got - one - 16));
        for (std::string name; std::getline(in, name, ',');)
            names.push_back(name.substr(name.find_first_not_of(' ')));
        return names;
    }
    const std::string before = message.substr(0, got);
    std::regex quoted("\"([^\"]+)\"");
    for (auto it = std::sregex_iterator(before.begin(), before.end(), quoted);
         it != std::sregex_iterator(); ++it)
        names.push_back((*it)[1]);
    return names;
}

// Every place of the scene that takes a name, reached as a JSON pointer.
const char* const kNamedValues[] = {
    "/attenuation",
    "/output/gamma",
    "/output/transfer",
    "/output/texture_decode",
    "/output/intermediate",
    "/output/map_decode",
    "/output/maps",
    "/objects/0/type",
    "/objects/0/material/specular/model",
    "/objects/0/material/specular/color",
    "/objects/0/material/texture/builtin",
    "/objects/0/material/texture/encoding",
    "/objects/0/material/texture/filter",
    "/objects/0/material/specular_map/builtin",
    "/objects/0/material/specular_map/encoding",
    "/objects/0/material/normal_map/builtin",
    "/objects/0/material/normal_map/filter",
};

// What the loader accepts at each named value, from its own refusal of a name it lacks.
std::map<std::string, std::vector<std::string>> loaderNames() {
    std::map<std::string, std::vector<std::string>> out;
    for (const char* pointer : kNamedValues) {
        json scene = fullScene();
        scene[json::json_pointer(pointer)] = "no-such-name";
        std::string message = refusal(scene);
        if (message.empty()) continue;
        std::vector<std::string> names = acceptedNames(message);
        EXPECT_FALSE(names.empty()) << pointer << ": no names in \"" << message << "\"";
        // Each name listed is accepted there, so the list is the loader's own.
        for (const std::string& name : names) {
            scene[json::json_pointer(pointer)] = name;
            EXPECT_NO_THROW(halfway::scene::parseScene(scene.dump(), "doc.json"))
                << pointer << " = " << name;
        }
        out[keyPath(message)] = names;
    }
    return out;
}

TEST(DocsTest, SceneFormatNamesEveryValueTheLoaderAccepts) {
    const auto rows = sceneFormatRows();
    for (const auto& [key, names] : loaderNames()) {
        SCOPED_TRACE(key);
        auto row = rows.find(key);
        ASSERT_NE(row, rows.end()) << "docs/scene-format.md has no row for `" << key << "`";
        for (const std::string& name : names) {
            EXPECT_TRUE(row->second.count(name))
                << "docs/scene-format.md's row `" << key << "` does not name `" << name << "`";
        }
    }
}

// The enumerations' names as the scene module gives them: one per row of the setting's table.
template <typename E> std::vector<std::string> enumNames() {
    std::vector<std::string> out;
    for (const E value : halfway::scene::values<E>())
        out.emplace_back(halfway::scene::name(value));
    return out;
}

struct EnumKey {
    std::string sceneKey, option;
    std::vector<std::string> names;
};

std::vector<EnumKey> enumKeys() {
    using namespace halfway::scene;
    return {{"attenuation", "--attenuation", enumNames<Attenuation>()},
            {"output.gamma", "--gamma", enumNames<GammaMode>()},
            {"output.transfer", "--transfer", enumNames<Transfer>()},
            {"output.texture_decode", "--texture-decode", enumNames<TextureDecode>()},
            {"output.intermediate", "--intermediate", enumNames<Intermediate>()},
            {"output.map_decode", "--map-decode", enumNames<MapDecode>()},
            {"output.maps", "--maps", enumNames<Maps>()},
            {"objects[].material.specular.model", "--specular", enumNames<SpecularModel>()}};
}

TEST(DocsTest, LoaderListsEveryEnumerationValue) {
    // The refusals the other tests read list exactly the names the enumerations have.
    const auto listed = loaderNames();
    for (const EnumKey& key : enumKeys()) {
        SCOPED_TRACE(key.sceneKey);
        ASSERT_TRUE(listed.count(key.sceneKey));
        EXPECT_EQ(listed.at(key.sceneKey), key.names);
    }
}

TEST(DocsTest, SceneFormatHasARowForEveryKey) {
    const auto rows = sceneFormatRows();
    // An unknown key at each level of the scene: the refusal lists the keys allowed there.
    const char* const kObjects[] = {"",
                                    "/camera",
                                    "/output",
                                    "/lights/0",
                                    "/objects/0",
                                    "/objects/0/material",
                                    "/objects/0/material/specular",
                                    "/objects/0/material/texture",
                                    "/objects/0/material/specular_map",
                                    "/objects/0/material/normal_map"};
    int levels = 0;
    for (const char* pointer : kObjects) {
        json scene = fullScene();
        scene[json::json_pointer(pointer)]["no_such_key"] = 1;
        std::string message = refusal(scene);
        auto open = message.find("(allowed: ");
        ASSERT_NE(open, std::string::npos) << message;
        std::string parent = keyPath(message);
        parent = parent.substr(0, parent.size() - std::string("no_such_key").size());
        std::stringstream in(message.substr(open + 10, message.rfind(')') - open - 10));
        for (std::string key; std::getline(in, key, ',');) {
            key = parent + key.substr(key.find_first_not_of(' '));
            EXPECT_TRUE(rows.count(key)) << "docs/scene-format.md has no row for `" << key << "`";
        }
        ++levels;
    }
    EXPECT_EQ(levels, 10);
}

// docs/cli.md names each value of each enumerated render option in the option's row:
// `--gamma off\|srgb\|...`.
TEST(DocsTest, CliNamesEveryValueOfEveryRenderOption) {
    std::map<std::string, std::set<std::string>> options;
    for (const std::string& line : lines(slurp(kSource / "docs/cli.md"))) {
        if (line.empty() || line[0] != '|') continue;
        std::vector<std::string> c = cells(line);
        if (c.empty()) continue;
        for (const std::string& span : codeSpans(c[0])) {
            auto space = span.find(' ');
            if (span.rfind("--", 0) != 0 || space == std::string::npos) continue;
            for (const std::string& name : namesIn(span.substr(space + 1)))
                options[span.substr(0, space)].insert(name);
        }
    }
    for (const EnumKey& key : enumKeys()) {
        SCOPED_TRACE(key.option);
        ASSERT_TRUE(options.count(key.option)) << "docs/cli.md has no row for " << key.option;
        for (const std::string& name : key.names)
            EXPECT_TRUE(options[key.option].count(name))
                << "docs/cli.md's row for " << key.option << " does not name `" << name << "`";
    }
}

// GitHub's anchor of a heading: lower case, spaces to hyphens, punctuation dropped (ASCII
// punctuation, and the few non-ASCII symbols these documents use in headings).
std::string anchorOf(const std::string& heading) {
    static const std::vector<std::string> kDropped = {"—", "–", "×", "·", "→", "↔", "≤", "≥", "’"};
    std::string out;
    for (std::size_t i = 0; i < heading.size();) {
        unsigned char c = heading[i];
        if (c >= 0x80) {
            bool dropped = false;
            for (const std::string& d : kDropped)
                if (heading.compare(i, d.size(), d) == 0) {
                    i += d.size();
                    dropped = true;
                    break;
                }
            if (!dropped) out += heading[i++];
            continue;
        }
        if (std::isalnum(c) || c == '-' || c == '_')
            out += char(std::tolower(c));
        else if (c == ' ')
            out += '-';
        ++i;
    }
    return out;
}

// The anchors of a Markdown file's headings (a repeated heading gets -1, -2, ...).
std::set<std::string> anchors(const fs::path& file) {
    std::set<std::string> out;
    std::map<std::string, int> seen;
    bool fenced = false;
    for (const std::string& line : lines(slurp(file))) {
        if (line.rfind("```", 0) == 0) fenced = !fenced;
        if (fenced || line.empty() || line[0] != '#') continue;
        std::string text = line.substr(line.find_first_not_of('#'));
        text = std::regex_replace(text, std::regex("`"), "");
        std::string anchor = anchorOf(text.substr(text.find_first_not_of(' ')));
        int n = seen[anchor]++;
        out.insert(n == 0 ? anchor : anchor + "-" + std::to_string(n));
    }
    return out;
}

std::vector<fs::path> documents() {
    std::vector<fs::path> files = {kSource / "README.md"};
    for (const auto& entry : fs::recursive_directory_iterator(kSource / "docs"))
        if (entry.path().extension() == ".md") files.push_back(entry.path());
    return files;
}

TEST(DocsTest, EveryRelativeLinkResolves) {
    const std::regex link(R"(\]\(([^()\s]+)\))");
    int checked = 0;
    for (const fs::path& file : documents()) {
        bool fenced = false;
        int number = 0;
        for (std::string line : lines(slurp(file))) {
            ++number;
            if (line.rfind("```", 0) == 0) fenced = !fenced;
            if (fenced || line.rfind("    ", 0) == 0) continue; // code blocks
            line = std::regex_replace(line, std::regex("`[^`]*`"), "");
            for (auto it = std::sregex_iterator(line.begin(), line.end(), link);
                 it != std::sregex_iterator(); ++it) {
                const std::string target = (*it)[1];
                if (target.find("://") != std::string::npos || target.rfind("mailto:", 0) == 0)
                    continue;
                const auto hash = target.find('#');
                const std::string path = target.substr(0, hash);
                const fs::path resolved =
                    path.empty() ? file : (file.parent_path() / path).lexically_normal();
                const std::string where = fs::relative(file, kSource).string() + ":" +
                                          std::to_string(number) + ": " + target;
                ++checked;
                if (!fs::exists(resolved)) {
                    ADD_FAILURE() << where << ": no such file";
                    continue;
                }
                if (hash != std::string::npos && resolved.extension() == ".md") {
                    EXPECT_TRUE(anchors(resolved).count(target.substr(hash + 1)))
                        << where << ": no such heading";
                }
            }
        }
    }
    EXPECT_GT(checked, 10); // the documents do link to each other
}

TEST(DocsTest, AnchorsFollowGitHub) {
    EXPECT_EQ(anchorOf("The approximations and their errors"),
              "the-approximations-and-their-errors");
    EXPECT_EQ(anchorOf("1/d against 1/d², with and without gamma"),
              "1d-against-1d²-with-and-without-gamma");
    EXPECT_EQ(anchorOf("halfway window"), "halfway-window");
}

} // namespace
