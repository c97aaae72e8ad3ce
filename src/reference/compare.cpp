// The error figures of a device image against the CPU reference, and their JSON form.
#include "reference/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "base/error.h"
#include "image/draw.h"

namespace halfway::reference {
namespace {

inline constexpr double kPsnrCap = 100;
// The error map's scale ends at 3 codes, white: one code is within the default tolerance.
inline constexpr int kErrorMapTop = 3;

void checkSize(const Result& ref, int width, int height, const char* what) {
    if (width != ref.width || height != ref.height)
        throw Error(ExitCode::Internal, std::string("compare: ") + what + " is " +
                                            std::to_string(width) + "×" + std::to_string(height) +
                                            ", the reference " + std::to_string(ref.width) + "×" +
                                            std::to_string(ref.height));
}

// The nearest-rank percentile q of values (reordered); 0 when empty.
double percentile(std::vector<double>& values, double q) {
    if (values.empty()) return 0;
    auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
    auto nth = values.begin() +
               static_cast<std::ptrdiff_t>(std::clamp<std::size_t>(rank, 1, values.size()) - 1);
    std::nth_element(values.begin(), nth, values.end());
    return *nth;
}

std::string number(double x) {
    if (!std::isfinite(x)) return "null";
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", x);
    return text;
}

std::string triple(const std::array<double, 3>& v) {
    return "[" + number(v[0]) + "," + number(v[1]) + "," + number(v[2]) + "]";
}

// The display-code error of pixel p (worst channel): without an envelope |device − reference|,
// with one the distance outside [code(low), code(high)].
int pixelCodeError(const Result& ref, const image::Image8& refDisplay, const image::Image8& display,
                   const scene::ResolvedOutput* output, std::size_t p) {
    const bool envelope = ref.hasEnvelope();
    int error = 0;
    for (int c = 0; c < 3; ++c) {
        const std::size_t i = 3 * p + c;
        const int code = display.rgba[4 * p + c];
        const int low =
            envelope ? encodeCode(ref.radianceLow[i], *output) : refDisplay.rgba[4 * p + c];
        const int high =
            envelope ? encodeCode(ref.radianceHigh[i], *output) : refDisplay.rgba[4 * p + c];
        error = std::max({error, low - code, code - high});
    }
    return error;
}

void checkInputs(const Result& ref, const image::Image8& refDisplay, const image::Image8& display,
                 const scene::ResolvedOutput* output) {
    checkSize(ref, refDisplay.width, refDisplay.height, "the reference display image");
    checkSize(ref, display.width, display.height, "the display image");
    if (ref.hasEnvelope() && (ref.radianceLow.size() != ref.radiance.size() ||
                              ref.radianceHigh.size() != ref.radiance.size()))
        throw Error(ExitCode::Internal, "compare: the reference's envelope is incomplete");
    if (ref.hasEnvelope() && !output)
        throw Error(ExitCode::Internal, "compare: a reference envelope needs the output encoding");
}

} // namespace

bool ErrorFigures::within(const Tolerances& tolerances) const {
    if (nonFinite != 0 || codeMax > tolerances.codeMax) return false;
    for (int c = 0; c < 3; ++c) {
        // Written so that a NaN figure fails too.
        if (!(relativeP999[c] <= tolerances.relativeP999) ||
            !(relativeMax[c] <= tolerances.relativeMax))
            return false;
    }
    return true;
}

ErrorFigures countNonFinite(const image::ImageF& linear) {
    ErrorFigures f;
    for (std::size_t p = 0; p < std::size_t(linear.width) * linear.height; ++p) {
        int bad = 0;
        for (int c = 0; c < 3; ++c)
            bad += !std::isfinite(linear.rgba[4 * p + c]);
        f.nonFinite += bad;
        if (bad && f.nonFinitePixels++ == 0) {
            f.nonFiniteX = static_cast<int>(p % linear.width);
            f.nonFiniteY = static_cast<int>(p / linear.width);
        }
    }
    return f;
}

std::string describeNonFinite(const ErrorFigures& f) {
    if (f.nonFinitePixels == 0) return "";
    return std::to_string(f.nonFinitePixels) +
           (f.nonFinitePixels == 1 ? " pixel is" : " pixels are") + " NaN or infinite, e.g. (" +
           std::to_string(f.nonFiniteX) + ", " + std::to_string(f.nonFiniteY) + ")";
}

std::string ErrorFigures::json() const {
    return "{\"relative_max\":" + triple(relativeMax) +
           ",\"relative_p999\":" + triple(relativeP999) +
           ",\"code_max\":" + std::to_string(codeMax) + ",\"code_mean\":" + number(codeMean) +
           ",\"share_over_one_code\":" + number(shareOverOneCode) + ",\"psnr\":" + number(psnr) +
           ",\"non_finite\":" + std::to_string(nonFinite) +
           ",\"non_finite_pixels\":" + std::to_string(nonFinitePixels) +
           (nonFinitePixels ? ",\"non_finite_at\":[" + std::to_string(nonFiniteX) + "," +
                                  std::to_string(nonFiniteY) + "]"
                            : "") +
           ",\"codes_only\":" + (codesOnly ? "true" : "false") + ",\"worst\":[" +
           std::to_string(worstX) + "," + std::to_string(worstY) +
           "],\"compared\":" + std::to_string(compared) +
           ",\"excluded\":" + std::to_string(excluded) + "}";
}

ErrorFigures compareImages(const Result& ref, const image::Image8& refDisplay,
                           const image::ImageF& linear, const image::Image8& display,
                           const Tolerances& tolerances, const scene::ResolvedOutput* output,
                           bool codesOnly) {
    checkInputs(ref, refDisplay, display, output);
    checkSize(ref, linear.width, linear.height, "the linear image");
    const bool envelope = ref.hasEnvelope();

    ErrorFigures figures;
    figures.codesOnly = codesOnly;
    const std::size_t pixels = static_cast<std::size_t>(ref.width) * ref.height;
    std::array<std::vector<double>, 3> relative;
    for (auto& channel : relative)
        channel.reserve(pixels);
    double worst = -1, squaredSum = 0, codeSum = 0;
    std::int64_t overOne = 0;
    for (std::size_t p = 0; p < pixels; ++p) {
        bool finite = true;
        for (int c = 0; c < 3; ++c) {
            const double d = double(display.rgba[4 * p + c]) - double(refDisplay.rgba[4 * p + c]);
            squaredSum += d * d;
            if (!std::isfinite(linear.rgba[4 * p + c])) {
                ++figures.nonFinite;
                finite = false;
            }
        }
        if (!finite && figures.nonFinitePixels++ == 0) {
            figures.nonFiniteX = static_cast<int>(p % ref.width);
            figures.nonFiniteY = static_cast<int>(p / ref.width);
        }
        if (ref.edge[p]) {
            ++figures.excluded;
            continue;
        }
        ++figures.compared;
        double pixelWorst = 0;
        for (int c = 0; c < 3 && !codesOnly; ++c) {
            // Without an envelope low = high = the exact value, and the distances below are
            // |device − reference|.
            const std::size_t i = 3 * p + c;
            const double r = ref.radiance[i];
            const double low = envelope ? ref.radianceLow[i] : r;
            const double high = envelope ? ref.radianceHigh[i] : r;
            const double dev = linear.rgba[4 * p + c];
            // A non-finite device value is an infinite error (and keeps nth_element's order);
            // so is any difference to an exact zero when the floor is 0.
            const double diff =
                std::isfinite(dev) ? std::max({0.0, low - dev, dev - high}) : INFINITY;
            const double e = diff == 0 ? 0 : diff / std::max(std::abs(r), tolerances.relativeFloor);
            relative[c].push_back(e);
            figures.relativeMax[c] = std::max(figures.relativeMax[c], e);
            pixelWorst = std::max(pixelWorst, e);
        }
        const int codeError = pixelCodeError(ref, refDisplay, display, output, p);
        if (codesOnly) pixelWorst = codeError;
        if (pixelWorst > worst) {
            worst = pixelWorst;
            figures.worstX = static_cast<int>(p % ref.width);
            figures.worstY = static_cast<int>(p / ref.width);
        }
        figures.codeMax = std::max(figures.codeMax, codeError);
        codeSum += codeError;
        overOne += codeError > 1;
    }
    for (int c = 0; c < 3; ++c)
        figures.relativeP999[c] = percentile(relative[c], 0.999);
    if (figures.compared > 0) {
        figures.codeMean = codeSum / static_cast<double>(figures.compared);
        figures.shareOverOneCode =
            static_cast<double>(overOne) / static_cast<double>(figures.compared);
    }
    const double mse = squaredSum / (3.0 * static_cast<double>(pixels));
    figures.psnr = mse > 0 ? std::min(kPsnrCap, 10 * std::log10(255.0 * 255.0 / mse)) : kPsnrCap;
    return figures;
}

image::Image8 errorMap(const Result& ref, const image::Image8& refDisplay,
                       const image::Image8& display, const scene::ResolvedOutput* output) {
    checkInputs(ref, refDisplay, display, output);
    using Rgb = std::array<std::uint8_t, 3>;
    image::Image8 map{ref.width, ref.height,
                      std::vector<std::uint8_t>(refDisplay.rgba.size(), 255)};
    for (std::size_t p = 0; p < std::size_t(ref.width) * ref.height; ++p) {
        const int error = pixelCodeError(ref, refDisplay, display, output, p);
        const Rgb color = ref.edge[p] ? Rgb{90, 90, 90} : image::heatColor(error, kErrorMapTop);
        std::copy(color.begin(), color.end(), map.rgba.begin() + std::ptrdiff_t(p * 4));
    }
    return map;
}

std::string DecodeError::json() const {
    return "{\"absolute_max\":" + number(absoluteMax) + ",\"relative_max\":" + number(relativeMax) +
           ",\"worst_code\":" + std::to_string(worstCode) + "}";
}

DecodeError decodeError(const std::array<double, 256>& table) {
    const std::array<double, 256> exact = Options::exactSrgbDecodeTable();
    DecodeError error;
    for (int code = 1; code < 256; ++code) {
        const double difference = std::abs(table[code] - exact[code]);
        error.absoluteMax = std::max(error.absoluteMax, difference);
        if (difference / exact[code] > error.relativeMax) {
            error.relativeMax = difference / exact[code];
            error.worstCode = code;
        }
    }
    return error;
}

} // namespace halfway::reference
