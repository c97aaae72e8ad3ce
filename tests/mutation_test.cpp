// Deterministic mutations of valid scenes and textures (truncation, byte flips, type swaps,
// extreme numbers, deep nesting, bad UTF-8, lying image headers): each must load or throw
// halfway::Error(BadInput), quickly, within a 4 GiB address-space limit and without one huge
// allocation, and never crash.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <new>
#include <string>
#include <sys/resource.h>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <stb_image_write.h>

#include "base/error.h"
#include "image/image.h"
#include "scene/scene.h"

// The largest single operator new request since the last reset. OpenEXR's C++ reader sizes
// attributes and tables with new; such an allocation driven by a lying header shows here even
// though, never touched, it would not show in resident memory.
static std::atomic<std::size_t> largestNew{0};

void* operator new(std::size_t size) {
    for (std::size_t seen = largestNew;
         size > seen && !largestNew.compare_exchange_weak(seen, size);) {
    }
    if (void* p = std::malloc(size ? size : 1)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
    return ::operator new(size);
}
// libstdc++'s operator delete frees with std::free, so it stays as it is.

namespace halfway {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Bytes = std::string;

constexpr std::chrono::duration<double> kMaxCaseTime{1.0};
constexpr rlim_t kAddressSpaceLimit = rlim_t{4} << 30;
// Peak resident memory after each case: the inputs are tiny, so anything near this is a
// header-driven allocation that slipped through.
constexpr long kMaxResidentKiB = 1l << 20;
// The inputs decode to a few KiB; the largest legitimate request is the 1 MiB text case.
constexpr std::size_t kMaxAllocation = std::size_t{64} << 20;

// A huge allocation fails (std::bad_alloc, caught as a test failure) instead of swapping.
const bool kLimited = [] {
    const rlimit limit{kAddressSpaceLimit, kAddressSpaceLimit};
    return setrlimit(RLIMIT_AS, &limit) == 0;
}();

// Runs one load of mutated input: it may succeed or throw Error(BadInput); anything else
// (another exception, another exit code, over a second) fails the test, naming the case.
void expectLoadsOrRefuses(const std::string& label, const std::function<void()>& load) {
    ASSERT_TRUE(kLimited) << "setrlimit(RLIMIT_AS) failed";
    const auto start = std::chrono::steady_clock::now();
    largestNew = 0;
    try {
        load();
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ExitCode::BadInput) << label << ": " << e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << label << ": exception other than halfway::Error: " << e.what();
    } catch (...) {
        ADD_FAILURE() << label << ": non-standard exception";
    }
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
    EXPECT_LT(elapsed.count(), kMaxCaseTime.count())
        << label << " took " << elapsed.count() << " s";
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    EXPECT_LT(usage.ru_maxrss, kMaxResidentKiB) << label << ": peak resident KiB";
    EXPECT_LT(largestNew.load(), kMaxAllocation) << label << ": largest allocation";
}

// Offsets to cut or flip at: every one of the first and last 64 bytes (headers, trailers) and
// about 200 spread over the rest.
std::vector<std::size_t> offsets(std::size_t size) {
    std::vector<std::size_t> result;
    const std::size_t stride = std::max<std::size_t>(1, size / 200);
    for (std::size_t i = 0; i < size; i += (i < 64 || i + 64 >= size) ? 1 : stride)
        result.push_back(i);
    return result;
}

// Truncations and single-byte changes (all bits, one bit, a zero byte) at offsets().
void forEachByteMutation(const Bytes& original,
                         const std::function<void(const std::string&, const Bytes&)>& run) {
    for (std::size_t at : offsets(original.size())) {
        run("truncated at " + std::to_string(at), original.substr(0, at));
        for (unsigned char mask : {0xffu, 1u << (at % 8)}) {
            Bytes flipped = original;
            flipped[at] = char(flipped[at] ^ mask);
            run("byte " + std::to_string(at) + " ^ " + std::to_string(mask), flipped);
        }
        Bytes zeroed = original;
        zeroed[at] = 0;
        run("byte " + std::to_string(at) + " = 0", zeroed);
    }
}

// ---- Scenes -------------------------------------------------------------------------------

std::vector<fs::path> seedScenes() {
    std::vector<fs::path> files;
    for (const char* dir : {"scenes", "scenes/hard"})
        for (const auto& entry : fs::directory_iterator(fs::path(HALFWAY_TEST_SOURCE_DIR) / dir))
            if (entry.path().extension() == ".json") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

Bytes readFile(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The scene is parsed as if it lay where the seed does, so that relative texture paths resolve.
void parseMutated(const fs::path& seed, const std::string& label, const Bytes& text) {
    expectLoadsOrRefuses(seed.filename().string() + ": " + label,
                         [&] { scene::parseScene(text, seed); });
}

// The values of the document by JSON pointer, the root excluded.
void collectPointers(const json& value, const json::json_pointer& at,
                     std::vector<json::json_pointer>& out) {
    if (!at.empty()) out.push_back(at);
    if (value.is_object())
        for (const auto& [key, child] : value.items())
            collectPointers(child, at / key, out);
    else if (value.is_array())
        // The first two elements stand for the rest (many_quads.json has 256 alike).
        for (std::size_t i = 0; i < std::min<std::size_t>(value.size(), 2); ++i)
            collectPointers(value[i], at / i, out);
}

// Values that stand in for any value: other types, and numbers JSON can write but a double
// cannot hold or the ranges exclude (spliced in as text, since nlohmann cannot hold 1e400).
const std::vector<std::string> kReplacements = {
    R"("1")",
    "[]",
    "{}",
    "null",
    "true",
    "1e308",
    "-1e308",
    "1e400",
    "-1e400",
    "1e-400",
    "-0",
    "0",
    "-1",
    "2147483648",
    "123456789012345678901234567890",
    R"([1e308, 1e308, 1e308])",
    R"({"0": 1})",
    R"("\ud800")",
};

TEST(SceneMutation, TruncationsAndByteChanges) {
    for (const fs::path& seed : seedScenes())
        forEachByteMutation(readFile(seed), [&](const std::string& label, const Bytes& text) {
            parseMutated(seed, label, text);
        });
}

TEST(SceneMutation, EveryValueReplacedByOtherTypesAndExtremeNumbers) {
    constexpr const char* kMarker = "\"@@mutation@@\"";
    for (const fs::path& seed : seedScenes()) {
        const json original = json::parse(readFile(seed));
        std::vector<json::json_pointer> pointers;
        collectPointers(original, json::json_pointer(), pointers);
        for (const auto& pointer : pointers) {
            json marked = original;
            marked[pointer] = "@@mutation@@";
            const std::string text = marked.dump();
            const std::size_t at = text.find(kMarker);
            std::vector<std::string> replacements = kReplacements;
            // The value's own type swapped: an array as an object, an object as an array.
            const json& value = original[pointer];
            if (value.is_array()) {
                json object = json::object();
                for (std::size_t i = 0; i < value.size(); ++i)
                    object[std::to_string(i)] = value[i];
                replacements.push_back(object.dump());
            } else if (value.is_object()) {
                json array = json::array();
                for (const auto& [key, child] : value.items())
                    array.push_back(child);
                replacements.push_back(array.dump());
            } else if (value.is_number()) {
                replacements.push_back("\"" + value.dump() + "\"");
            }
            for (const std::string& replacement : replacements)
                parseMutated(seed, pointer.to_string() + " = " + replacement,
                             std::string(text).replace(at, std::strlen(kMarker), replacement));
        }
    }
}

TEST(SceneMutation, DeepNesting) {
    const fs::path seed = seedScenes().front();
    for (std::size_t depth : {63u, 64u, 65u, 1000u, 100000u, 1000000u}) {
        const std::string d = std::to_string(depth);
        const std::string arrays = std::string(depth, '[') + std::string(depth, ']');
        std::string objects;
        for (std::size_t i = 0; i < depth; ++i)
            objects += R"({"a":)";
        objects += "1" + std::string(depth, '}');
        parseMutated(seed, "arrays " + d, arrays);
        parseMutated(seed, "objects " + d, objects);
        parseMutated(seed, "unclosed arrays " + d, std::string(depth, '['));
        parseMutated(seed, "background nested " + d,
                     R"({"camera": {"position": [0, 0, 3], "target": [0, 0, 0]}, "background": )" +
                         arrays + "}");
    }
}

TEST(SceneMutation, InvalidUtf8AndOddText) {
    const fs::path seed = fs::path(HALFWAY_TEST_SOURCE_DIR) / "scenes" / "hard" / "floor.json";
    const Bytes original = readFile(seed);
    const std::vector<std::pair<std::string, Bytes>> bad = {
        {"lone continuation", "\x80"},
        {"truncated sequence", "\xc3"},
        {"bad continuation", "\xc3\x28"},
        {"overlong slash", "\xc0\xaf"},
        {"surrogate", "\xed\xa0\x80"},
        {"over U+10FFFF", "\xf4\x90\x80\x80"},
        {"0xff", "\xff"},
        {"NUL", Bytes(1, '\0')},
        {"escaped lone surrogate", "\\ud800"},
        {"escaped NUL", "\\u0000"},
    };
    for (const auto& [name, bytes] : bad) {
        // Inside a key, inside a string value, and outside any string.
        const std::size_t key = original.find("\"camera\"") + 1;
        const std::size_t type = original.find("\"quad\"") + 1;
        parseMutated(seed, name + " in a key", Bytes(original).insert(key, bytes));
        parseMutated(seed, name + " in a value", Bytes(original).insert(type, bytes));
        parseMutated(seed, name + " outside strings", Bytes(original).insert(0, bytes));
    }
    for (const Bytes& text :
         {Bytes(), Bytes("null"), Bytes("[]"), Bytes("{}"), Bytes("\xef\xbb\xbf{}"),
          Bytes(1 << 20, ' '), "\"" + Bytes(1 << 20, 'a') + "\""})
        parseMutated(seed, "text of " + std::to_string(text.size()) + " bytes", text);
}

// ---- Textures -----------------------------------------------------------------------------

class TextureMutation : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("halfway_mutation_" + std::to_string(::getpid()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    // A small gradient, so that every decoder has real data to work through.
    static image::Image8 gradient8() {
        image::Image8 image{.width = 13, .height = 7};
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x)
                image.rgba.insert(image.rgba.end(), {std::uint8_t(x * 19), std::uint8_t(y * 36),
                                                     std::uint8_t((x * y) * 3), 255});
        return image;
    }
    Bytes png() const {
        image::writePng(dir_ / "seed.png", gradient8());
        return readFile(dir_ / "seed.png");
    }
    Bytes exr() const {
        const image::Image8 source = gradient8();
        image::ImageF image{.width = source.width, .height = source.height};
        for (std::uint8_t code : source.rgba)
            image.rgba.push_back(code / 64.0f);
        image::writeExr(dir_ / "seed.exr", image);
        return readFile(dir_ / "seed.exr");
    }
    static Bytes jpeg() {
        const image::Image8 image = gradient8();
        Bytes out;
        const auto append = [](void* context, void* data, int size) {
            static_cast<Bytes*>(context)->append(static_cast<const char*>(data), std::size_t(size));
        };
        EXPECT_TRUE(stbi_write_jpg_to_func(append, &out, image.width, image.height, 4,
                                           image.rgba.data(), 90));
        return out;
    }

    void load(const std::string& label, const Bytes& bytes) const {
        const fs::path file = dir_ / "mutated";
        std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
        expectLoadsOrRefuses(label, [&] { image::loadTexture(file); });
    }
    void mutateBytes(const std::string& format, const Bytes& original) const {
        load(format + " unchanged", original);
        forEachByteMutation(original, [&](const std::string& label, const Bytes& bytes) {
            load(format + " " + label, bytes);
        });
    }
    // The header's size fields set to values a decoder must not trust.
    void lyingSizes(const std::string& format, const Bytes& original, std::size_t at, int bytes,
                    bool bigEndian, const std::vector<std::uint32_t>& values) const {
        ASSERT_LE(at + bytes, original.size()) << format;
        for (std::uint32_t value : values) {
            Bytes lying = original;
            for (int i = 0; i < bytes; ++i) {
                const int shift = 8 * (bigEndian ? bytes - 1 - i : i);
                lying[at + i] = char((value >> shift) & 0xff);
            }
            load(format + " size field at " + std::to_string(at) + " = " + std::to_string(value),
                 lying);
        }
    }

    fs::path dir_;
};

const std::vector<std::uint32_t> kLyingValues = {0,          1,          65535,     16385,
                                                 0x7fffffff, 0x80000000, 0xffffffff};

TEST_F(TextureMutation, Png) {
    const Bytes original = png();
    mutateBytes("PNG", original);
    // IHDR: width at byte 16, height at 20, big-endian (stb does not check the CRC).
    lyingSizes("PNG", original, 16, 4, true, kLyingValues);
    lyingSizes("PNG", original, 20, 4, true, kLyingValues);
    // Every chunk's length field (stb reserves a chunk's declared length before reading it).
    for (std::size_t at = 8; at + 12 <= original.size();) {
        const std::uint32_t length = std::uint32_t(std::uint8_t(original[at])) << 24 |
                                     std::uint32_t(std::uint8_t(original[at + 1])) << 16 |
                                     std::uint32_t(std::uint8_t(original[at + 2])) << 8 |
                                     std::uint8_t(original[at + 3]);
        lyingSizes("PNG chunk " + original.substr(at + 4, 4), original, at, 4, true, kLyingValues);
        at += 12 + length;
    }
}

TEST_F(TextureMutation, Jpeg) {
    const Bytes original = jpeg();
    mutateBytes("JPEG", original);
    // Baseline SOF0 (FF C0): length (2), precision (1), height (2), width (2), big-endian.
    const std::size_t sof = original.find("\xff\xc0");
    ASSERT_NE(sof, Bytes::npos);
    const std::vector<std::uint32_t> values16 = {0, 1, 16385, 65535};
    lyingSizes("JPEG", original, sof + 5, 2, true, values16);
    lyingSizes("JPEG", original, sof + 7, 2, true, values16);
}

TEST_F(TextureMutation, Exr) {
    const Bytes original = exr();
    mutateBytes("EXR", original);
    // Every header attribute's size field lies, with its own type and with a type OpenEXR does
    // not know (its value is then allocated at the declared size).
    for (std::size_t at = 8; at < original.size() && original[at] != 0;) {
        const std::string name = original.c_str() + at;
        const std::size_t type = at + name.size() + 1;
        const std::size_t size = type + std::strlen(original.c_str() + type) + 1;
        ASSERT_LE(size + 4, original.size()) << name;
        lyingSizes("EXR " + name, original, size, 4, false, kLyingValues);
        Bytes unknownType = original;
        unknownType[type] = 'X';
        lyingSizes("EXR " + name + " of an unknown type", unknownType, size, 4, false,
                   kLyingValues);
        std::uint32_t length = 0;
        std::memcpy(&length, original.data() + size, 4); // little-endian, as x86
        at = size + 4 + length;
    }
    // The box2i of dataWindow and displayWindow: xMin, yMin, xMax, yMax, little-endian int32
    // after the name, the type name and a 4-byte size.
    for (const char* attribute : {"dataWindow", "displayWindow"}) {
        const std::size_t name = original.find(attribute);
        ASSERT_NE(name, Bytes::npos) << attribute;
        const std::size_t box = name + std::strlen(attribute) + 1 + std::strlen("box2i") + 1 + 4;
        for (int field = 0; field < 4; ++field)
            lyingSizes(std::string("EXR ") + attribute, original, box + 4 * field, 4, false,
                       kLyingValues);
    }
}

} // namespace
} // namespace halfway
