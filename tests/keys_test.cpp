// The window's key table against what reads it and what documents it: H's help lists every
// row, --keys accepts every name, no key is bound twice, and docs/window.md's key table and its
// --keys row name them all.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "app/window/keys.h"
#include "base/error.h"

namespace {

namespace fs = std::filesystem;
using halfway::app::keyBindings;

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    EXPECT_TRUE(in) << p;
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The first cells of the rows of the Markdown table under `heading` in `text`.
std::vector<std::string> firstCells(const std::string& text, const std::string& heading) {
    std::vector<std::string> cells;
    std::istringstream in(text.substr(text.find(heading)));
    std::string line;
    std::getline(in, line); // the heading
    bool inTable = false;
    while (std::getline(in, line)) {
        if (line.rfind("|", 0) != 0) {
            if (inTable) break;
            continue;
        }
        inTable = true;
        const std::size_t end = line.find(" |", 1);
        cells.push_back(line.substr(2, end - 2));
    }
    return cells;
}

TEST(WindowKeysTest, HelpListsEveryRow) {
    const std::string help = halfway::app::controlsHelp();
    for (const auto& row : keyBindings()) {
        // The label at the start of a line, then the help's first words.
        EXPECT_NE(help.find("\n  " + row.label + " "), std::string::npos) << row.label;
        EXPECT_NE(help.find(row.help.substr(0, row.help.find(' ', 12))), std::string::npos)
            << row.label << ": " << help;
    }
}

TEST(WindowKeysTest, ScriptsAcceptEveryName) {
    for (const auto& row : keyBindings()) {
        ASSERT_EQ(row.keys.size(), row.scripts.size()) << row.label;
        for (std::size_t i = 0; i < row.keys.size(); ++i) {
            std::string upper = row.scripts[i];
            std::transform(upper.begin(), upper.end(), upper.begin(), ::toupper);
            const auto keys = halfway::app::parseKeyScript(row.scripts[i] + ":3," + upper + ":7");
            ASSERT_EQ(keys.size(), 2u) << row.scripts[i];
            EXPECT_EQ(keys[0].frame, 3);
            EXPECT_EQ(keys[0].key, row.keys[i]) << row.scripts[i];
            EXPECT_EQ(keys[1].key, row.keys[i]) << upper;
            const auto press = halfway::app::keyPress(row.keys[i]);
            ASSERT_TRUE(press) << row.scripts[i];
            EXPECT_EQ(press->action, row.action) << row.scripts[i];
            EXPECT_EQ(press->index, i) << row.scripts[i];
        }
    }
}

TEST(WindowKeysTest, NoKeyOrNameIsBoundTwice) {
    std::set<int> keys;
    std::set<std::string> names, labels;
    for (const auto& row : keyBindings()) {
        EXPECT_TRUE(labels.insert(row.label).second) << row.label;
        for (int key : row.keys)
            EXPECT_TRUE(keys.insert(key).second) << row.label << ": key " << key;
        for (const std::string& name : row.scripts)
            EXPECT_TRUE(names.insert(name).second) << row.label << ": " << name;
    }
}

TEST(WindowKeysTest, UnknownScriptNameIsUsageErrorListingTheNames) {
    try {
        halfway::app::parseKeyScript("b:1,q:2");
        FAIL() << "q accepted";
    } catch (const halfway::Error& e) {
        EXPECT_EQ(e.code(), halfway::ExitCode::BadInput);
        const std::string message = e.what();
        EXPECT_NE(message.find("\"q\""), std::string::npos) << message;
        EXPECT_NE(message.find(halfway::app::scriptNames()), std::string::npos) << message;
    }
}

// Every key that steps a setting has what its press needs compiled ahead; no other key does.
TEST(WindowKeysTest, SettingStepsAreTheNeighbours) {
    using halfway::app::KeyAction;
    for (const auto& row : keyBindings()) {
        const bool steps = row.action <= KeyAction::ToggleLight;
        EXPECT_EQ(row.neighbour, steps) << row.label;
    }
}

TEST(WindowKeysTest, DocsListEveryKeyAndScriptName) {
    const std::string doc = slurp(fs::path(HALFWAY_TEST_SOURCE_DIR) / "docs/window.md");
    const std::vector<std::string> cells = firstCells(doc, "## Keys");
    ASSERT_FALSE(cells.empty());
    for (const auto& row : keyBindings())
        EXPECT_NE(std::find(cells.begin(), cells.end(), row.label), cells.end())
            << "docs/window.md's key table has no row \"" << row.label << "\"";
    // The scripting table's --keys row names every script name in a code span.
    const std::size_t at = doc.find("| `--keys");
    ASSERT_NE(at, std::string::npos);
    const std::string keysRow = doc.substr(at, doc.find('\n', at) - at);
    for (const auto& row : keyBindings())
        for (const std::string& name : row.scripts)
            EXPECT_NE(keysRow.find("`" + name + "`"), std::string::npos)
                << "docs/window.md's --keys row lacks `" << name << "`";
}

} // namespace
