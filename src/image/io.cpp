// Image files: decoding PNG, JPEG and OpenEXR textures, and writing PNG and EXR atomically.
#include "image/image.h"

#include "base/error.h"
#include "base/memory.h"

#include <ImfChannelList.h>
#include <ImfChromaticities.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStandardAttributes.h>
#include <ImfStdIO.h>
#include <openexr.h>
#include <stb_image.h>
#include <stb_image_write.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <exception>
#include <fstream>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>

namespace halfway::image {
namespace {

namespace fs = std::filesystem;

// Far beyond any real texture (16384² RGBA float is 4 GiB uncompressed, but such files compress);
// it also keeps sizes within the int lengths that stb and OpenEXR take.
constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{1} << 30;

constexpr std::uint8_t kPngMagic[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
constexpr std::uint8_t kJpegMagic[] = {0xff, 0xd8, 0xff};
constexpr std::uint8_t kExrMagic[] = {0x76, 0x2f, 0x31, 0x01};

enum class Format { Png, Jpeg, Exr, Unknown };

std::string name(const fs::path& file) {
    return file.string();
}

std::vector<std::uint8_t> readBytes(const fs::path& file) {
    // file_size also refuses directories and devices, which have no size to trust.
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(file, ec);
    if (ec) throwInput(name(file) + ": cannot read: " + ec.message());
    if (size > kMaxFileBytes) throwInput(name(file) + ": cannot read: file is over 1 GiB");

    std::ifstream in(file, std::ios::binary);
    if (!in) throwInput(name(file) + ": cannot open for reading");
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    // A file that shrank while being read is as unreadable as a failed read.
    if (in.gcount() != static_cast<std::streamsize>(bytes.size()))
        throwInput(name(file) + ": cannot read: read failed");
    if (bytes.empty()) throwInput(name(file) + ": empty file");
    return bytes;
}

bool startsWith(std::span<const std::uint8_t> bytes, std::span<const std::uint8_t> magic) {
    return bytes.size() >= magic.size() && std::equal(magic.begin(), magic.end(), bytes.begin());
}

Format detect(std::span<const std::uint8_t> bytes) {
    if (startsWith(bytes, kPngMagic)) return Format::Png;
    if (startsWith(bytes, kJpegMagic)) return Format::Jpeg;
    if (startsWith(bytes, kExrMagic)) return Format::Exr;
    return Format::Unknown;
}

// A decoder's reason may quote bytes of the file: those outside printable ASCII are escaped,
// so that the message stays one readable line.
[[noreturn]] void throwInvalid(const fs::path& file, const char* reason) {
    std::string text;
    for (const char* c = reason ? reason : "unknown error"; *c; ++c) {
        const auto byte = static_cast<unsigned char>(*c);
        if (byte >= 0x20 && byte < 0x7f) {
            text += *c;
        } else {
            constexpr char kHex[] = "0123456789abcdef";
            text += {'\\', 'x', kHex[byte >> 4], kHex[byte & 15]};
        }
    }
    throwInput(name(file) + ": not a valid PNG/JPEG/OpenEXR image: " + text);
}
[[noreturn]] void throwInvalid(const fs::path& file, const std::string& reason) {
    throwInvalid(file, reason.c_str());
}

void checkSize(const fs::path& file, std::int64_t width, std::int64_t height) {
    if (width <= 0 || height <= 0)
        throwInvalid(file, "size " + std::to_string(width) + "x" + std::to_string(height));
    if (width > kMaxTextureSize || height > kMaxTextureSize)
        throwInput(name(file) + ": image is " + std::to_string(width) + "x" +
                   std::to_string(height) + ", over the limit of " +
                   std::to_string(kMaxTextureSize) + " per side");
}

// stb_image grows its buffer to each PNG chunk's declared length before reading the chunk, so
// a lying length costs gigabytes. So the chunk list is walked first: every chunk must fit in
// the file.
void checkPngChunks(const fs::path& file, std::span<const std::uint8_t> bytes) {
    std::size_t at = sizeof kPngMagic;
    while (at < bytes.size()) {
        if (bytes.size() - at < 12) throwInvalid(file, "truncated chunk");
        const std::uint64_t length = std::uint64_t(bytes[at]) << 24 | bytes[at + 1] << 16 |
                                     bytes[at + 2] << 8 | bytes[at + 3];
        const std::string type(reinterpret_cast<const char*>(&bytes[at + 4]), 4);
        if (length > bytes.size() - at - 12)
            throwInvalid(file, "chunk " + type + " claims " + std::to_string(length) +
                                   " bytes, past the end of the file");
        at += 12 + std::size_t(length);
        if (type == "IEND") return;
    }
}

// stb sizes its buffers from the header before it reads the data: a PNG's whole inflated image,
// a JPEG's component planes. So a file too small to hold the image it claims, even at its
// format's best compression, is refused first: deflate packs at most 1032 bytes into one, and
// a JPEG spends at least one bit on each 8×8 block of its full-resolution component.
void checkClaimedSize(const fs::path& file, std::span<const std::uint8_t> bytes, std::int64_t width,
                      std::int64_t height) {
    std::uint64_t least = 0;
    if (detect(bytes) == Format::Png) {
        // IHDR, which stb_image has checked comes first: bit depth at byte 24, colour type 25.
        const std::uint64_t depth = bytes[24], colour = bytes[25];
        const std::uint64_t samples = colour == 2 ? 3 : colour == 4 ? 2 : colour == 6 ? 4 : 1;
        const std::uint64_t row = 1 + (std::uint64_t(width) * samples * depth + 7) / 8;
        least = row * std::uint64_t(height) / 1032;
    } else {
        least = std::uint64_t((width + 7) / 8) * std::uint64_t((height + 7) / 8) / 8;
    }
    if (bytes.size() < least)
        throwInvalid(file, std::to_string(width) + "x" + std::to_string(height) +
                               " pixels cannot fit in " + std::to_string(bytes.size()) +
                               " bytes (at least " + std::to_string(least) + ")");
}

// PNG or JPEG through stb_image, as 8-bit RGBA (16-bit PNGs are reduced to 8 bits by stb).
Image8 decodeStb(const fs::path& file, std::span<const std::uint8_t> bytes) {
    if (detect(bytes) == Format::Png) checkPngChunks(file, bytes);
    const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
    const int length = static_cast<int>(bytes.size()); // bounded by kMaxFileBytes
    int width = 0, height = 0, channels = 0;
    // The header alone first, so that a file claiming a huge size allocates nothing.
    if (!stbi_info_from_memory(data, length, &width, &height, &channels))
        throwInvalid(file, stbi_failure_reason());
    checkSize(file, width, height);
    checkClaimedSize(file, bytes, width, height);

    int decodedWidth = 0, decodedHeight = 0;
    stbi_uc* pixels =
        stbi_load_from_memory(data, length, &decodedWidth, &decodedHeight, &channels, 4);
    if (!pixels) throwInvalid(file, stbi_failure_reason());
    Image8 image;
    image.width = decodedWidth;
    image.height = decodedHeight;
    const std::size_t count = std::size_t(decodedWidth) * std::size_t(decodedHeight) * 4;
    image.rgba.assign(pixels, pixels + count);
    stbi_image_free(pixels);
    if (decodedWidth != width || decodedHeight != height)
        throwInvalid(file, "size differs from its header");
    return image;
}

// OpenEXR reads through this view of the bytes already in memory.
class MemoryStream : public Imf::IStream {
  public:
    MemoryStream(const fs::path& file, std::span<const std::uint8_t> bytes)
        : Imf::IStream(file.c_str()), bytes_(bytes) {}

    bool read(char c[], int n) override {
        if (n < 0 || std::uint64_t(n) > bytes_.size() - position_)
            throw std::runtime_error("unexpected end of file");
        std::memcpy(c, bytes_.data() + position_, std::size_t(n));
        position_ += std::uint64_t(n);
        return position_ < bytes_.size();
    }
    std::uint64_t tellg() override { return position_; }
    void seekg(std::uint64_t position) override {
        if (position > bytes_.size()) throw std::runtime_error("seek past the end of file");
        position_ = position;
    }

  private:
    std::span<const std::uint8_t> bytes_;
    std::uint64_t position_ = 0;
};

// OpenEXR's C++ reader (3.1) allocates each header attribute at the size the file declares
// before reading it, and parses a known type by its own layout whatever that size says, so a
// few lying bytes cost gigabytes. Its C core checks both, and the image and tile sizes. So the
// core reads the header first, strictly, and only a header it accepts reaches the C++ reader.
void checkExrHeader(const fs::path& file, std::span<const std::uint8_t> bytes) {
    struct Source {
        std::span<const std::uint8_t> bytes;
        std::string error; // the core's first message
    } source{bytes, {}};
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.user_data = &source;
    init.read_fn = [](exr_const_context_t, void* user, void* buffer, std::uint64_t size,
                      std::uint64_t offset, exr_stream_error_func_ptr_t) -> std::int64_t {
        const auto& all = static_cast<const Source*>(user)->bytes;
        if (offset >= all.size()) return 0;
        const std::uint64_t count = std::min<std::uint64_t>(size, all.size() - offset);
        std::memcpy(buffer, all.data() + offset, std::size_t(count));
        return std::int64_t(count);
    };
    init.size_fn = [](exr_const_context_t, void* user) -> std::int64_t {
        return std::int64_t(static_cast<const Source*>(user)->bytes.size());
    };
    init.error_handler_fn = [](exr_const_context_t context, exr_result_t, const char* message) {
        void* user = nullptr;
        if (exr_get_user_data(context, &user) != EXR_ERR_SUCCESS || !user || !message) return;
        std::string& error = static_cast<Source*>(user)->error;
        if (error.empty()) error = std::string(message).substr(0, std::string(message).find('\n'));
    };
    init.max_image_width = init.max_image_height = kMaxTextureSize;
    init.max_tile_width = init.max_tile_height = kMaxTextureSize;
    init.flags = EXR_CONTEXT_FLAG_STRICT_HEADER;
    exr_context_t raw = nullptr;
    const exr_result_t result = exr_start_read(&raw, file.c_str(), &init);
    const std::unique_ptr<std::remove_pointer_t<exr_context_t>,
                          decltype([](exr_context_t c) { exr_finish(&c); })>
        context(raw);
    if (result != EXR_ERR_SUCCESS)
        throwInvalid(file,
                     source.error.empty() ? exr_get_default_error_message(result) : source.error);
}

ImageF decodeExr(const fs::path& file, std::span<const std::uint8_t> bytes) {
    checkExrHeader(file, bytes);
    try {
        MemoryStream stream(file, bytes);
        Imf::InputFile input(stream);
        const Imath::Box2i window = input.header().dataWindow();
        const std::int64_t width = std::int64_t(window.max.x) - window.min.x + 1;
        const std::int64_t height = std::int64_t(window.max.y) - window.min.y + 1;
        checkSize(file, width, height);

        const Imf::ChannelList& channels = input.header().channels();
        for (const char* channel : {"R", "G", "B"})
            if (!channels.findChannel(channel))
                throwInvalid(file, std::string("no ") + channel + " channel");

        ImageF image;
        image.width = int(width);
        image.height = int(height);
        image.rgba.resize(std::size_t(width) * std::size_t(height) * 4);
        constexpr std::size_t kPixelStride = 4 * sizeof(float);
        Imf::FrameBuffer frame;
        const char* names[] = {"R", "G", "B", "A"};
        for (int c = 0; c < 4; ++c) {
            // A missing A channel is filled with the fill value: opaque.
            frame.insert(names[c],
                         Imf::Slice::Make(Imf::FLOAT, image.rgba.data() + c, window, kPixelStride,
                                          kPixelStride * std::size_t(width), 1, 1, 1.0));
        }
        input.setFrameBuffer(frame);
        input.readPixels(window.min.y, window.max.y);
        return image;
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        throwInvalid(file, e.what());
    }
}

// Writes bytes to file through a temporary file in the same folder and a rename, so that a
// failure leaves neither a half-written file nor a changed target.
void writeAtomically(const fs::path& file, std::span<const char> bytes) {
    static std::atomic<unsigned> counter{0};
    const auto fail = [&](const std::string& reason) {
        throwIo(name(file) + ": cannot write: " + reason);
    };
    if (file.filename().empty()) fail("not a file name");

    // O_EXCL: never reuse a name another writer (or a stale temporary) holds.
    fs::path temp;
    int fd = -1;
    for (int attempt = 0; fd < 0; ++attempt) {
        // Appended piece by piece: GCC 12 at -O3 sees a false -Wrestrict overlap in the
        // operator+ chain (GCC bug 105329).
        std::string tempName = ".";
        tempName.append(file.filename().string())
            .append(".tmp-")
            .append(std::to_string(::getpid()))
            .append("-")
            .append(std::to_string(counter.fetch_add(1)));
        temp = file.parent_path() / tempName;
        fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0 && (errno != EEXIST || attempt >= 100)) fail(std::strerror(errno));
    }

    const auto failAndRemove = [&](const std::string& reason) {
        std::error_code ignored;
        fs::remove(temp, ignored);
        fail(reason);
    };
    std::size_t written = 0;
    while (written < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            const int error = n < 0 ? errno : EIO;
            ::close(fd);
            failAndRemove(std::strerror(error));
        }
        written += std::size_t(n);
    }
    // close reports delayed write errors (NFS, quota).
    if (::close(fd) != 0) failAndRemove(std::strerror(errno));

    std::error_code ec;
    fs::rename(temp, file, ec);
    if (ec) failAndRemove(ec.message());
}

void checkWritable(const fs::path& file, int width, int height, std::size_t values, int channels) {
    if (width <= 0 || height <= 0)
        throwIo(name(file) + ": cannot write: empty image (" + std::to_string(width) + "x" +
                std::to_string(height) + ")");
    if (values != std::size_t(width) * std::size_t(height) * std::size_t(channels))
        throwIo(name(file) + ": cannot write: pixel count does not match the image size");
}

} // namespace

void writeFile(const fs::path& file, std::string_view bytes) {
    writeAtomically(file, std::span<const char>(bytes.data(), bytes.size()));
}

TextureData loadTexture(const fs::path& file) {
    const std::vector<std::uint8_t> bytes = readBytes(file);
    TextureData texture;
    switch (detect(bytes)) {
    case Format::Png:
    case Format::Jpeg: {
        Image8 image = decodeStb(file, bytes);
        texture.width = image.width;
        texture.height = image.height;
        texture.rgba8 = std::move(image.rgba);
        return texture;
    }
    case Format::Exr: {
        ImageF image = decodeExr(file, bytes);
        texture.width = image.width;
        texture.height = image.height;
        texture.rgbaF = std::move(image.rgba);
        return texture;
    }
    case Format::Unknown:
        break;
    }
    throwInput(name(file) + ": unsupported texture format (expected PNG, JPEG or OpenEXR)");
}

Image8 readPng(const fs::path& file) {
    const std::vector<std::uint8_t> bytes = readBytes(file);
    if (detect(bytes) != Format::Png) throwInput(name(file) + ": not a PNG file");
    return decodeStb(file, bytes);
}

ImageF readExr(const fs::path& file) {
    const std::vector<std::uint8_t> bytes = readBytes(file);
    if (detect(bytes) != Format::Exr) throwInput(name(file) + ": not an OpenEXR file");
    return decodeExr(file, bytes);
}

void writePng(const fs::path& file, const Image8& image) {
    checkWritable(file, image.width, image.height, image.rgba.size(), 4);
    // stb takes the row stride as an int.
    if (std::int64_t(image.width) * 3 * image.height > (std::int64_t{1} << 30))
        throwIo(name(file) + ": cannot write: image too large for PNG output");

    const std::size_t rgbBytes = std::size_t(image.width) * std::size_t(image.height) * 3;
    const std::string what = name(file) + ": the " + pixelsText(image.width, image.height) + " PNG";
    std::vector<std::uint8_t> rgb =
        allocating(what, rgbBytes, [&] { return std::vector<std::uint8_t>(rgbBytes); });
    for (std::size_t i = 0, n = rgb.size() / 3; i < n; ++i)
        std::copy_n(&image.rgba[i * 4], 3, &rgb[i * 3]);

    std::string png;
    const auto append = [](void* context, void* data, int size) {
        static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                                   std::size_t(size));
    };
    const bool encoded = allocating(what, 2 * rgbBytes, [&] {
        return stbi_write_png_to_func(append, &png, image.width, image.height, 3, rgb.data(),
                                      image.width * 3) != 0;
    });
    if (!encoded) throwIo(name(file) + ": cannot write: PNG encoding failed");
    writeAtomically(file, png);
}

void writeExr(const fs::path& file, const ImageF& image) {
    checkWritable(file, image.width, image.height, image.rgba.size(), 4);
    // Encoded in memory, then written like the PNG: ~OutputFile swallows the errors of its
    // final write, which must not pass silently on a real file.
    std::string exr;
    try {
        Imf::Header header(image.width, image.height);
        header.compression() = Imf::ZIP_COMPRESSION;
        Imf::addChromaticities(header, Imf::Chromaticities()); // Rec.709/sRGB primaries, D65
        constexpr std::size_t kPixelStride = 4 * sizeof(float);
        const std::size_t rowStride = kPixelStride * std::size_t(image.width);
        Imf::FrameBuffer frame;
        const char* names[] = {"R", "G", "B"};
        for (int c = 0; c < 3; ++c) {
            header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
            // OpenEXR takes a non-const base pointer, but only reads through it when writing.
            char* base = reinterpret_cast<char*>(const_cast<float*>(image.rgba.data() + c));
            frame.insert(names[c], Imf::Slice(Imf::FLOAT, base, kPixelStride, rowStride));
        }
        Imf::StdOSStream stream;
        {
            Imf::OutputFile output(stream, header);
            output.setFrameBuffer(frame);
            output.writePixels(image.height);
        } // the destructor completes the file (its line offset table)
        exr = stream.str();
    } catch (const std::bad_alloc&) {
        throwOutOfMemory(name(file) + ": the " + pixelsText(image.width, image.height) + " EXR",
                         std::uint64_t(image.width) * image.height * 12);
    } catch (const std::exception& e) {
        throwIo(name(file) + ": cannot write: " + e.what());
    }
    writeAtomically(file, exr);
}

} // namespace halfway::image
