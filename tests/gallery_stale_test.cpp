// The committed docs/gallery/ is what `halfway gallery` makes now: the same files, every sheet
// within one display code of a fresh run, index.md the same text with the same measured numbers
// (each within one unit of its last printed digit). Regenerate it with
// `build/halfway gallery --out docs/gallery`.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "image/image.h"

namespace {

namespace fs = std::filesystem;

const fs::path kCommitted = fs::path(HALFWAY_TEST_SOURCE_DIR) / "docs" / "gallery";
const char* const kRegenerate = "regenerate: build/halfway gallery --out docs/gallery";

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::set<std::string> names(const fs::path& folder) {
    std::set<std::string> out;
    for (const auto& entry : fs::directory_iterator(folder))
        out.insert(entry.path().filename().string());
    return out;
}

// The numbers of a line, and the line with each number replaced by '#'.
struct Numbers {
    std::string text;
    std::vector<std::string> values;
};
Numbers numbers(const std::string& line) {
    static const std::regex number(R"(\d+(\.\d+)?)");
    Numbers out{std::regex_replace(line, number, "#"), {}};
    for (auto it = std::sregex_iterator(line.begin(), line.end(), number);
         it != std::sregex_iterator(); ++it)
        out.values.push_back(it->str());
    return out;
}

// One unit of the last digit printed: "0.70" -> 0.01, "26" -> 1.
double lastDigit(const std::string& value) {
    auto dot = value.find('.');
    return dot == std::string::npos ? 1.0 : std::pow(10.0, -double(value.size() - dot - 1));
}

void expectSameIndex(const std::string& committed, const std::string& made) {
    std::istringstream a(committed), b(made);
    std::string lineA, lineB;
    int number = 0;
    while (true) {
        const bool moreA = bool(std::getline(a, lineA)), moreB = bool(std::getline(b, lineB));
        ++number;
        ASSERT_EQ(moreA, moreB) << "index.md: the committed file and the gallery's differ in "
                                   "length at line "
                                << number << " (" << kRegenerate << ")";
        if (!moreA) break;
        if (lineA == lineB) continue;
        Numbers x = numbers(lineA), y = numbers(lineB);
        ASSERT_EQ(x.text, y.text) << "index.md:" << number << " differs (" << kRegenerate
                                  << ")\n  committed: " << lineA << "\n  gallery:   " << lineB;
        for (std::size_t i = 0; i < x.values.size(); ++i) {
            const double tolerance = std::max(lastDigit(x.values[i]), lastDigit(y.values[i]));
            EXPECT_LE(std::abs(std::stod(x.values[i]) - std::stod(y.values[i])), tolerance * 1.001)
                << "index.md:" << number << ": " << x.values[i] << " committed, " << y.values[i]
                << " measured now (" << kRegenerate << ")";
        }
    }
}

void expectSameSheet(const fs::path& committedFile, const fs::path& madeFile) {
    SCOPED_TRACE(committedFile.filename().string());
    const halfway::image::Image8 a = halfway::image::readPng(committedFile);
    const halfway::image::Image8 b = halfway::image::readPng(madeFile);
    ASSERT_EQ(a.width, b.width) << kRegenerate;
    ASSERT_EQ(a.height, b.height) << kRegenerate;
    ASSERT_EQ(a.rgba.size(), b.rgba.size());
    int worst = 0;
    std::size_t over = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i) {
        const int d = std::abs(int(a.rgba[i]) - int(b.rgba[i]));
        worst = std::max(worst, d);
        over += d > 1;
    }
    EXPECT_LE(worst, 1) << over << " channel values differ by more than one code (" << kRegenerate
                        << ")";
}

TEST(GalleryStaleTest, CommittedGalleryIsWhatTheGalleryMakes) {
    ASSERT_TRUE(fs::is_directory(kCommitted))
        << kCommitted << " is missing (" << kRegenerate << ")";
    const fs::path dir =
        fs::temp_directory_path() / ("halfway_gallery_stale_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path made = dir / "gallery";
    const std::string command = std::string(HALFWAY_BINARY) + " gallery --out " + made.string() +
                                " >" + (dir / "stdout.txt").string() + " 2>" +
                                (dir / "stderr.txt").string();
    const int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << slurp(dir / "stderr.txt");

    // Nothing but the gallery's own files in docs/gallery/, and all of them.
    EXPECT_EQ(names(kCommitted), names(made)) << kRegenerate;
    for (const std::string& name : names(made)) {
        if (!fs::exists(kCommitted / name)) continue;
        if (fs::path(name).extension() == ".png")
            expectSameSheet(kCommitted / name, made / name);
        else
            expectSameIndex(slurp(kCommitted / name), slurp(made / name));
    }
    fs::remove_all(dir);
}

} // namespace
