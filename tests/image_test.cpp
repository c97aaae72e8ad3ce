// Tests of the image module: PNG/JPEG/EXR files, atomic writes and the built-in textures.
#include "base/error.h"
#include "image/image.h"

#include <gtest/gtest.h>
#include <stb/stb_image_write.h> // only to produce a JPEG; libstb comes with halfway_image

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using halfway::Error;
using halfway::ExitCode;
using namespace halfway::image;

using Bytes = std::vector<std::uint8_t>;

Bytes readFile(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return Bytes(std::istreambuf_iterator<char>(in), {});
}

void writeFile(const fs::path& file, const Bytes& bytes) {
    std::ofstream out(file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

// The exit code of the halfway::Error that f throws (nullopt when it throws none).
template <class F> std::optional<ExitCode> errorCode(F&& f, std::string* message = nullptr) {
    try {
        f();
    } catch (const Error& e) {
        if (message) *message = e.what();
        return e.code();
    }
    return std::nullopt;
}

std::uint64_t fnv1a(const Bytes& bytes) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (std::uint8_t b : bytes)
        h = (h ^ b) * 0x100000001b3ull;
    return h;
}

// --- Hand-made PNG files: stored (uncompressed) deflate blocks, so no zlib is needed. ---

std::uint32_t crc32(const Bytes& bytes, std::size_t from) {
    std::uint32_t crc = 0xffffffffu;
    for (std::size_t i = from; i < bytes.size(); ++i) {
        crc ^= bytes[i];
        for (int k = 0; k < 8; ++k)
            crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

void putBigEndian(Bytes& out, std::uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8)
        out.push_back(std::uint8_t(v >> shift));
}

void putChunk(Bytes& png, const char* type, const Bytes& data) {
    putBigEndian(png, std::uint32_t(data.size()));
    const std::size_t start = png.size();
    png.insert(png.end(), type, type + 4);
    png.insert(png.end(), data.begin(), data.end());
    putBigEndian(png, crc32(png, start));
}

// A PNG with the given header and the already filtered scanlines (each starting with its
// filter byte) as its image data.
Bytes makePng(std::uint32_t width, std::uint32_t height, std::uint8_t bitDepth,
              std::uint8_t colorType, const Bytes& scanlines) {
    Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    Bytes header;
    putBigEndian(header, width);
    putBigEndian(header, height);
    header.insert(header.end(), {bitDepth, colorType, 0, 0, 0});
    putChunk(png, "IHDR", header);

    Bytes zlib = {0x78, 0x01};
    std::size_t at = 0;
    do {
        const std::size_t n = std::min<std::size_t>(scanlines.size() - at, 65535);
        const bool last = at + n == scanlines.size();
        zlib.insert(zlib.end(), {std::uint8_t(last ? 1 : 0), std::uint8_t(n), std::uint8_t(n >> 8),
                                 std::uint8_t(~n), std::uint8_t(~n >> 8)});
        zlib.insert(zlib.end(), scanlines.begin() + std::ptrdiff_t(at),
                    scanlines.begin() + std::ptrdiff_t(at + n));
        at += n;
    } while (at < scanlines.size());
    std::uint32_t a = 1, b = 0; // Adler-32
    for (std::uint8_t byte : scanlines) {
        a = (a + byte) % 65521;
        b = (b + a) % 65521;
    }
    putBigEndian(zlib, (b << 16) | a);
    putChunk(png, "IDAT", zlib);
    putChunk(png, "IEND", {});
    return png;
}

// --- The header of an EXR file: magic, version, then (name, type, size, value) attributes. ---

// The offset of the value of the named attribute, or 0 when it is not there.
std::size_t exrAttribute(const Bytes& exr, const std::string& name, const std::string& type,
                         std::uint32_t size) {
    std::size_t at = 8;
    while (at < exr.size() && exr[at] != 0) {
        const std::string attrName(reinterpret_cast<const char*>(&exr[at]));
        at += attrName.size() + 1;
        const std::string attrType(reinterpret_cast<const char*>(&exr[at]));
        at += attrType.size() + 1;
        std::uint32_t attrSize;
        std::memcpy(&attrSize, &exr[at], 4); // little-endian, as is the test machine
        at += 4;
        if (attrName == name && attrType == type && attrSize == size) return at;
        at += attrSize;
    }
    return 0;
}

template <class T> T readValue(const Bytes& bytes, std::size_t at) {
    T v;
    std::memcpy(&v, &bytes[at], sizeof v);
    return v;
}
template <class T> void writeValue(Bytes& bytes, std::size_t at, T v) {
    std::memcpy(&bytes[at], &v, sizeof v);
}

Image8 noisyImage(int width, int height) {
    Image8 image{width, height, {}};
    std::uint32_t state = 12345;
    for (int i = 0; i < width * height * 4; ++i) {
        state = state * 1664525u + 1013904223u;
        image.rgba.push_back(std::uint8_t(state >> 24));
    }
    return image;
}

ImageF noisyFloatImage(int width, int height) {
    const Image8 codes = noisyImage(width, height);
    ImageF image{width, height, {}};
    for (std::uint8_t code : codes.rgba)
        image.rgba.push_back(float(code) * 1.2345f - 100.0f);
    return image;
}

ImageF floatImage() {
    ImageF image{5, 3, {}};
    const float specials[] = {
        0.0f,   1.0f,   2.5f,     1e6f,     65504.0f, -3.25f,
        -1e-3f, 1e-30f, 1e-40f, // 1e-40 is subnormal
        0.18f,  0.5f,   1.0f / 3, 123.456f, -0.0f,    std::numeric_limits<float>::min()};
    for (int i = 0; i < image.width * image.height; ++i)
        for (int c = 0; c < 4; ++c)
            image.rgba.push_back(c == 3 ? 0.25f : specials[(i + c) % 15]);
    return image;
}

void expectSameFloats(const std::vector<float>& expected, const std::vector<float>& actual,
                      bool alphaIsOne) {
    ASSERT_EQ(expected.size(), actual.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
        if (alphaIsOne && i % 4 == 3) {
            EXPECT_EQ(actual[i], 1.0f) << i;
        } else {
            std::uint32_t e, a; // bit for bit: -0 and subnormals included
            std::memcpy(&e, &expected[i], 4);
            std::memcpy(&a, &actual[i], 4);
            EXPECT_EQ(e, a) << "value " << i << ": " << expected[i] << " vs " << actual[i];
        }
    }
}

class ImageFiles : public testing::Test {
  protected:
    void SetUp() override {
        const auto* test = testing::UnitTest::GetInstance()->current_test_info();
        dir = fs::temp_directory_path() /
              ("halfway-image-test-" + std::to_string(::getpid()) + "-" + test->name());
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    void TearDown() override { fs::remove_all(dir); }

    // The names in the folder, to show that no temporary file is left behind.
    std::set<std::string> entries() const {
        std::set<std::string> names;
        for (const auto& entry : fs::directory_iterator(dir))
            names.insert(entry.path().filename().string());
        return names;
    }

    fs::path dir;
};

// --- Writing and reading back ---

TEST_F(ImageFiles, PngRoundTripIsExactAndDropsAlpha) {
    const Image8 image = noisyImage(37, 19);
    writePng(dir / "out.png", image);
    const Image8 back = readPng(dir / "out.png");
    ASSERT_EQ(back.width, 37);
    ASSERT_EQ(back.height, 19);
    ASSERT_EQ(back.rgba.size(), image.rgba.size());
    for (std::size_t i = 0; i < image.rgba.size(); ++i)
        ASSERT_EQ(back.rgba[i], i % 4 == 3 ? 255 : image.rgba[i]) << i;
    // RGB on disk: colour type 2 in the IHDR chunk.
    EXPECT_EQ(readFile(dir / "out.png").at(25), 2);
    EXPECT_EQ(entries(), std::set<std::string>{"out.png"});
}

TEST_F(ImageFiles, ExrRoundTripIsExact) {
    const ImageF image = floatImage();
    writeExr(dir / "out.exr", image);
    const ImageF back = readExr(dir / "out.exr");
    ASSERT_EQ(back.width, image.width);
    ASSERT_EQ(back.height, image.height);
    expectSameFloats(image.rgba, back.rgba, true); // only R, G, B are written: A reads as 1
    EXPECT_EQ(entries(), std::set<std::string>{"out.exr"});
}

TEST_F(ImageFiles, ExrHasFloatChannelsAndRec709Chromaticities) {
    writeExr(dir / "out.exr", floatImage());
    const Bytes exr = readFile(dir / "out.exr");
    ASSERT_GT(exr.size(), 8u);
    EXPECT_EQ(readValue<std::uint32_t>(exr, 0), 20000630u); // the OpenEXR magic number

    const std::size_t chroma = exrAttribute(exr, "chromaticities", "chromaticities", 32);
    ASSERT_NE(chroma, 0u) << "no chromaticities attribute";
    const float expected[8] = {0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f};
    for (int i = 0; i < 8; ++i)
        EXPECT_FLOAT_EQ(readValue<float>(exr, chroma + 4 * i), expected[i]) << i;

    // channels: "B", "G", "R", each name\0 then pixel type 2 (FLOAT) and 12 more bytes.
    const std::size_t channels = exrAttribute(exr, "channels", "chlist", 3 * 18 + 1);
    ASSERT_NE(channels, 0u) << "not exactly the channels B, G, R";
    for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(exr[channels + 18 * c], "BGR"[c]);
        EXPECT_EQ(readValue<std::int32_t>(exr, channels + 18 * c + 2), 2);
    }
}

TEST_F(ImageFiles, WriteIntoMissingFolderThrowsInternalAndLeavesNothing) {
    const fs::path file = dir / "missing" / "out.png";
    EXPECT_EQ(errorCode([&] { writePng(file, noisyImage(4, 4)); }), ExitCode::Internal);
    EXPECT_EQ(errorCode([&] { writeExr(dir / "missing" / "out.exr", floatImage()); }),
              ExitCode::Internal);
    EXPECT_FALSE(fs::exists(dir / "missing"));
    EXPECT_TRUE(entries().empty());
}

TEST_F(ImageFiles, EmptyOrInconsistentImagesAreRefused) {
    std::string message;
    EXPECT_EQ(errorCode([&] { writePng(dir / "a.png", Image8{}); }, &message), ExitCode::Internal);
    EXPECT_NE(message.find("a.png"), std::string::npos) << message;
    EXPECT_EQ(errorCode([&] { writeExr(dir / "a.exr", ImageF{}); }), ExitCode::Internal);
    Image8 wrong = noisyImage(4, 4);
    wrong.rgba.pop_back();
    EXPECT_EQ(errorCode([&] { writePng(dir / "a.png", wrong); }), ExitCode::Internal);
    EXPECT_TRUE(entries().empty());
}

TEST_F(ImageFiles, FailedWriteKeepsTheExistingFile) {
    const fs::path file = dir / "out.png";
    const Bytes old = {'o', 'l', 'd'};
    writeFile(file, old);

    // A real failure halfway through the write: the file size limit (EFBIG, not a signal).
    rlimit saved{};
    ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &saved), 0);
    const auto previousHandler = std::signal(SIGXFSZ, SIG_IGN);
    rlimit small = saved;
    small.rlim_cur = 1000;
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
    // Both encode to well over 1000 bytes: noise does not compress.
    const auto png = errorCode([&] { writePng(file, noisyImage(64, 64)); });
    const auto exr = errorCode([&] { writeExr(file, noisyFloatImage(64, 64)); });
    setrlimit(RLIMIT_FSIZE, &saved);
    std::signal(SIGXFSZ, previousHandler);

    EXPECT_EQ(png, ExitCode::Internal);
    EXPECT_EQ(exr, ExitCode::Internal);
    EXPECT_EQ(readFile(file), old);
    EXPECT_EQ(entries(), std::set<std::string>{"out.png"});
}

TEST_F(ImageFiles, RenameOntoAFolderFailsCleanly) {
    fs::create_directories(dir / "out.png" / "inside");
    EXPECT_EQ(errorCode([&] { writePng(dir / "out.png", noisyImage(4, 4)); }), ExitCode::Internal);
    EXPECT_TRUE(fs::is_directory(dir / "out.png" / "inside"));
    EXPECT_EQ(entries(), std::set<std::string>{"out.png"});
}

TEST_F(ImageFiles, WriteReplacesAnExistingFile) {
    writeFile(dir / "out.png", {'o', 'l', 'd'});
    writePng(dir / "out.png", noisyImage(3, 2));
    EXPECT_EQ(readPng(dir / "out.png").width, 3);
    writePng(dir / "out.png", noisyImage(5, 2)); // again, over a PNG
    EXPECT_EQ(readPng(dir / "out.png").width, 5);
    EXPECT_EQ(entries(), std::set<std::string>{"out.png"});
}

// --- Loading textures ---

TEST_F(ImageFiles, PngTextureLoadsAsRgba8) {
    const Image8 image = noisyImage(9, 7);
    writePng(dir / "t.png", image);
    const TextureData texture = loadTexture(dir / "t.png");
    EXPECT_FALSE(texture.isFloat());
    EXPECT_EQ(texture.width, 9);
    EXPECT_EQ(texture.height, 7);
    ASSERT_EQ(texture.rgba8.size(), 9u * 7 * 4);
    EXPECT_EQ(texture.rgba8[0], image.rgba[0]);
    EXPECT_EQ(texture.rgba8[3], 255);
}

TEST_F(ImageFiles, FormatIsDetectedByContentNotName) {
    writePng(dir / "t.png", noisyImage(4, 4));
    fs::rename(dir / "t.png", dir / "t.exr");
    EXPECT_FALSE(loadTexture(dir / "t.exr").isFloat());
    writeExr(dir / "f.exr", floatImage());
    fs::rename(dir / "f.exr", dir / "f.png");
    EXPECT_TRUE(loadTexture(dir / "f.png").isFloat());
}

TEST_F(ImageFiles, HandMadePngsDecode) {
    // 2×1 RGB, 8-bit: expanded to RGBA with alpha 255.
    writeFile(dir / "rgb.png", makePng(2, 1, 8, 2, {0, 10, 20, 30, 40, 50, 60}));
    const TextureData rgb = loadTexture(dir / "rgb.png");
    EXPECT_EQ(rgb.rgba8, (Bytes{10, 20, 30, 255, 40, 50, 60, 255}));

    // 1×2 grey + alpha, 16-bit: reduced to 8 bits (the high byte).
    writeFile(dir / "ga16.png", makePng(1, 2, 16, 4,
                                        {0, 0xab, 0xcd, 0x80, 0x00, //
                                         0, 0x12, 0x34, 0xff, 0xff}));
    const TextureData grey = loadTexture(dir / "ga16.png");
    EXPECT_EQ(grey.rgba8, (Bytes{0xab, 0xab, 0xab, 0x80, 0x12, 0x12, 0x12, 0xff}));
}

TEST_F(ImageFiles, HugePngIsRefusedFromItsHeader) {
    // Both claim sizes over the limit with a handful of pixel bytes: refused before decoding.
    writeFile(dir / "huge.png", makePng(20000, 20000, 8, 6, Bytes(100, 0)));
    writeFile(dir / "wide.png", makePng(16385, 1, 8, 6, Bytes(100, 0)));
    const auto start = std::chrono::steady_clock::now();
    std::string message;
    EXPECT_EQ(errorCode([&] { loadTexture(dir / "huge.png"); }, &message), ExitCode::BadInput);
    EXPECT_NE(message.find("huge.png"), std::string::npos) << message;
    EXPECT_EQ(errorCode([&] { loadTexture(dir / "wide.png"); }, &message), ExitCode::BadInput);
    EXPECT_NE(message.find("16384"), std::string::npos) << message;
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));

    // Exactly at the limit is allowed (only the header matters here: the data is short).
    writeFile(dir / "edge.png", makePng(16384, 1, 8, 0, Bytes(16385, 0)));
    EXPECT_EQ(loadTexture(dir / "edge.png").width, 16384);
}

// stb would reserve a chunk's declared length before reading it: a lying IDAT length is
// refused from the chunk list, naming the chunk.
TEST_F(ImageFiles, PngChunkLongerThanTheFileIsRefused) {
    Bytes png = makePng(4, 4, 8, 6, Bytes(4 * (1 + 16), 0));
    const std::size_t idat = std::string(png.begin(), png.end()).find("IDAT");
    ASSERT_NE(idat, std::string::npos);
    for (int i = 0; i < 4; ++i)
        png[idat - 4 + i] = std::uint8_t(0x7fffff00u >> (24 - 8 * i));
    writeFile(dir / "lying.png", png);
    std::string message;
    EXPECT_EQ(errorCode([&] { loadTexture(dir / "lying.png"); }, &message), ExitCode::BadInput);
    EXPECT_NE(message.find("lying.png"), std::string::npos) << message;
    EXPECT_NE(message.find("IDAT claims 2147483392 bytes"), std::string::npos) << message;
}

// Within the per-side limit but far more pixels than the bytes could hold at the format's best
// compression: refused before stb sizes its buffers for them (1 GiB for this PNG).
TEST_F(ImageFiles, ImageClaimingMorePixelsThanItsBytesHoldIsRefused) {
    writeFile(dir / "big.png", makePng(16384, 16384, 8, 6, Bytes(100, 0)));
    std::string message;
    EXPECT_EQ(errorCode([&] { loadTexture(dir / "big.png"); }, &message), ExitCode::BadInput);
    EXPECT_NE(message.find("16384x16384 pixels cannot fit in"), std::string::npos) << message;

    Bytes jpeg;
    const Image8 small = noisyImage(16, 16);
    const auto append = [](void* context, void* data, int size) {
        auto* out = static_cast<Bytes*>(context);
        out->insert(out->end(), static_cast<std::uint8_t*>(data),
                    static_cast<std::uint8_t*>(data) + size);
    };
    ASSERT_TRUE(stbi_write_jpg_to_func(append, &jpeg, 16, 16, 4, small.rgba.data(), 90));
    std::size_t sof = 0;
    while (sof + 1 < jpeg.size() && !(jpeg[sof] == 0xff && jpeg[sof + 1] == 0xc0))
        ++sof;
    ASSERT_LT(sof + 9, jpeg.size());
    for (std::size_t at : {sof + 5, sof + 7}) // height, width: big-endian 16 bits
        jpeg[at] = 0x40, jpeg[at + 1] = 0x00;
    writeFile(dir / "big.jpg", jpeg);
    EXPECT_EQ(errorCode([&] { loadTexture(dir / "big.jpg"); }, &message), ExitCode::BadInput);
    EXPECT_NE(message.find("16384x16384 pixels cannot fit in"), std::string::npos) << message;
}

TEST_F(ImageFiles, HugeExrIsRefusedFromItsHeader) {
    writeExr(dir / "t.exr", floatImage());
    Bytes exr = readFile(dir / "t.exr");
    const std::size_t window = exrAttribute(exr, "dataWindow", "box2i", 16);
    ASSERT_NE(window, 0u);
    writeValue<std::int32_t>(exr, window + 8, 19999); // xMax: 20000 wide
    writeFile(dir / "huge.exr", exr);
    std::string message;
    EXPECT_EQ(errorCode([&] { loadTexture(dir / "huge.exr"); }, &message), ExitCode::BadInput);
    EXPECT_NE(message.find("huge.exr"), std::string::npos) << message;
}

TEST_F(ImageFiles, ExrWithAnOffsetDataWindowLoads) {
    const ImageF image = floatImage();
    writeExr(dir / "t.exr", image);
    Bytes exr = readFile(dir / "t.exr");
    const std::size_t window = exrAttribute(exr, "dataWindow", "box2i", 16);
    ASSERT_NE(window, 0u);
    // Shift the window in x only (the pixel data names its rows, not its columns).
    writeValue<std::int32_t>(exr, window, -7);
    writeValue<std::int32_t>(exr, window + 8, -7 + image.width - 1);
    writeFile(dir / "shifted.exr", exr);
    const ImageF back = readExr(dir / "shifted.exr");
    EXPECT_EQ(back.width, image.width);
    expectSameFloats(image.rgba, back.rgba, true);
}

TEST_F(ImageFiles, ExrTextureLoadsAsFloat) {
    const ImageF image = floatImage();
    writeExr(dir / "t.exr", image);
    const TextureData texture = loadTexture(dir / "t.exr");
    EXPECT_TRUE(texture.isFloat());
    EXPECT_TRUE(texture.rgba8.empty());
    EXPECT_EQ(texture.width, image.width);
    EXPECT_EQ(texture.height, image.height);
    expectSameFloats(image.rgba, texture.rgbaF, true);
}

TEST_F(ImageFiles, JpegTextureLoads) {
    // A smooth gradient survives JPEG compression within a few codes.
    constexpr int kW = 64, kH = 48;
    Bytes rgb;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x)
            rgb.insert(rgb.end(), {std::uint8_t(x * 4), std::uint8_t(y * 5), 128});
    const fs::path file = dir / "t.jpg";
    ASSERT_NE(stbi_write_jpg(file.c_str(), kW, kH, 3, rgb.data(), 95), 0);
    const TextureData texture = loadTexture(file);
    EXPECT_FALSE(texture.isFloat());
    ASSERT_EQ(texture.width, kW);
    ASSERT_EQ(texture.height, kH);
    int worst = 0;
    for (int i = 0; i < kW * kH; ++i) {
        for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::abs(texture.rgba8[i * 4 + c] - rgb[i * 3 + c]));
        EXPECT_EQ(texture.rgba8[i * 4 + 3], 255);
    }
    EXPECT_LE(worst, 10);
}

TEST_F(ImageFiles, BrokenFilesAreBadInput) {
    writePng(dir / "good.png", noisyImage(32, 32));
    Bytes png = readFile(dir / "good.png");
    writeFile(dir / "truncated.png",
              Bytes(png.begin(), png.begin() + std::ptrdiff_t(png.size() / 2)));
    writeFile(dir / "header-only.png", Bytes(png.begin(), png.begin() + 20));
    Bytes corrupt = png;
    for (std::size_t i = 40; i < corrupt.size(); ++i)
        corrupt[i] ^= 0x5a;
    writeFile(dir / "corrupt.png", corrupt);
    writeFile(dir / "garbage.bin", Bytes(1000, 0x42));
    writeFile(dir / "empty.png", {});
    writeExr(dir / "good.exr", floatImage());
    const Bytes exr = readFile(dir / "good.exr");
    writeFile(dir / "truncated.exr",
              Bytes(exr.begin(), exr.begin() + std::ptrdiff_t(exr.size() - 40)));
    writeFile(dir / "magic-only.exr", {0x76, 0x2f, 0x31, 0x01});
    writeFile(dir / "magic-only.jpg", {0xff, 0xd8, 0xff});

    for (const char* name :
         {"truncated.png", "header-only.png", "corrupt.png", "garbage.bin", "empty.png",
          "truncated.exr", "magic-only.exr", "magic-only.jpg", "missing.png"}) {
        std::string message;
        EXPECT_EQ(errorCode([&] { loadTexture(dir / name); }, &message), ExitCode::BadInput)
            << name;
        EXPECT_NE(message.find(name), std::string::npos) << message;
    }
    std::string message;
    errorCode([&] { loadTexture(dir / "garbage.bin"); }, &message);
    EXPECT_NE(message.find("unsupported texture format"), std::string::npos) << message;
    EXPECT_EQ(errorCode([&] { loadTexture(dir); }), ExitCode::BadInput); // a folder

    EXPECT_EQ(errorCode([&] { readPng(dir / "good.exr"); }), ExitCode::BadInput);
    EXPECT_EQ(errorCode([&] { readExr(dir / "good.png"); }), ExitCode::BadInput);
    EXPECT_EQ(errorCode([&] { readPng(dir / "missing.png"); }), ExitCode::BadInput);
}

// --- Built-in textures ---

TEST(BuiltinTextures, NamesAreKnown) {
    EXPECT_TRUE(isBuiltinTexture("wood"));
    EXPECT_TRUE(isBuiltinTexture("checker"));
    EXPECT_FALSE(isBuiltinTexture("Wood"));
    EXPECT_FALSE(isBuiltinTexture(""));
    EXPECT_EQ(errorCode([] { builtinTexture("marble"); }), ExitCode::BadInput);
}

TEST(BuiltinTextures, AreDeterministic) {
    for (const char* name : {"wood", "checker"}) {
        const TextureData a = builtinTexture(name);
        const TextureData b = builtinTexture(name);
        EXPECT_EQ(a.rgba8, b.rgba8) << name;
        EXPECT_EQ(fnv1a(a.rgba8), fnv1a(builtinTexture(name).rgba8)) << name;
    }
}

TEST(BuiltinTextures, CheckerIsTwoGreyCodesIn8x8Squares) {
    const TextureData t = builtinTexture("checker");
    ASSERT_EQ(t.width, 256);
    ASSERT_EQ(t.height, 256);
    ASSERT_EQ(t.rgba8.size(), 256u * 256 * 4);
    EXPECT_FALSE(t.isFloat());
    std::set<int> codes;
    for (int y = 0; y < 256; ++y) {
        for (int x = 0; x < 256; ++x) {
            const std::uint8_t* p = &t.rgba8[(std::size_t(y) * 256 + x) * 4];
            ASSERT_EQ(p[0], p[1]);
            ASSERT_EQ(p[0], p[2]);
            ASSERT_EQ(p[3], 255);
            codes.insert(p[0]);
            // Squares of 32² alternate like a chess board.
            const bool light = (x / 32 + y / 32) % 2 == 0;
            ASSERT_EQ(p[0], light ? 215 : 40) << x << "," << y;
        }
    }
    EXPECT_EQ(codes, (std::set<int>{40, 215}));
}

TEST(BuiltinTextures, WoodIsBrownAndOpaque) {
    const TextureData t = builtinTexture("wood");
    ASSERT_EQ(t.width, 1024);
    ASSERT_EQ(t.height, 1024);
    ASSERT_EQ(t.rgba8.size(), 1024u * 1024 * 4);
    EXPECT_FALSE(t.isFloat());
    std::array<double, 3> sum{};
    std::set<int> reds;
    for (std::size_t i = 0; i < t.rgba8.size(); i += 4) {
        ASSERT_EQ(t.rgba8[i + 3], 255);
        for (int c = 0; c < 3; ++c)
            sum[c] += t.rgba8[i + c];
        reds.insert(t.rgba8[i]);
    }
    const double n = 1024.0 * 1024.0;
    const double r = sum[0] / n, g = sum[1] / n, b = sum[2] / n;
    EXPECT_GT(r, g);
    EXPECT_GT(g, b);
    EXPECT_GT(r, 90.0);
    EXPECT_LT(r, 220.0);
    EXPECT_GT(r - b, 40.0);      // warm, not grey
    EXPECT_GT(reds.size(), 50u); // grain, not a flat colour
}

} // namespace
