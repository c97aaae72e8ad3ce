// Error figures of a device image against the CPU reference (halfway compare, tests, bench).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "image/image.h"
#include "reference/reference.h"

namespace halfway::reference {

// The tolerances of docs/shading.md ("Accuracy tolerances"); compare's options may change them.
struct Tolerances {
    double relativeP999 = 2e-3;  // linear radiance, 99.9th percentile
    double relativeMax = 2e-2;   // linear radiance, worst pixel
    double relativeFloor = 1e-4; // relative to max(|r|, this)
    int codeMax = 1;             // display codes
};

struct ErrorFigures {
    std::array<double, 3> relativeMax{};  // per channel, over compared pixels
    std::array<double, 3> relativeP999{}; // per channel
    int codeMax = 0;                      // display code error, worst
    double codeMean = 0;
    double shareOverOneCode = 0;      // share of compared pixels off by more than one code
    double psnr = 0;                  // dB of the display image, capped at 100
    std::int64_t nonFinite = 0;       // non-finite values in the device's linear image (all pixels)
    std::int64_t nonFinitePixels = 0; // pixels with one, and the first of them in row order
    int nonFiniteX = -1, nonFiniteY = -1;
    // Pixel of the worst relative radiance error (codes only: of the worst code error).
    int worstX = -1, worstY = -1;
    bool codesOnly = false; // radiance not compared (compareImages' `codesOnly`)
    std::int64_t compared = 0;
    std::int64_t excluded = 0; // edge (and cut-off) pixels left out
    bool within(const Tolerances&) const;
    std::string json() const; // one JSON object
};

// linear: the device's float32 radiance (RGBA); display: its 8-bit image (RGBA). Where ref
// has an envelope (Options::uvSlackTexels), a channel's error is its distance outside
// [low, high] in radiance and outside [code(low), code(high)] in display codes, code() being
// encodeCode under `output` — the encoding of refDisplay, required then. The PSNR is always
// against refDisplay's exact codes.
//
// With `codesOnly`, only the display codes are compared and `linear` is read only for its
// non-finite values: a learner's shader writes its own value there, which is radiance only when
// it does not encode.
ErrorFigures compareImages(const Result& ref, const image::Image8& refDisplay,
                           const image::ImageF& linear, const image::Image8& display,
                           const Tolerances& tolerances,
                           const scene::ResolvedOutput* output = nullptr, bool codesOnly = false);

// The non-finite figures alone (nonFinite, nonFinitePixels and the first one's position).
ErrorFigures countNonFinite(const image::ImageF& linear);

// "12 pixels are NaN or infinite, e.g. (640, 20)"; empty when there are none.
std::string describeNonFinite(const ErrorFigures& figures);

// The display-code error of each pixel as a heat map (RGBA) in image::heatColor's palette over
// 0 … 3 codes: black 0, then dark blue through magenta (1) and orange (2) to white (3 and
// more); edge pixels grey. The error is compareImages' (outside the envelope where ref has one,
// `output` then required), so the map shows what the figures count.
image::Image8 errorMap(const Result& ref, const image::Image8& refDisplay,
                       const image::Image8& display, const scene::ResolvedOutput* output = nullptr);

// A decode table's own error against the exact sRGB curve over codes 1..255 (code 0 decodes
// to 0 exactly and has no relative error).
struct DecodeError {
    double absoluteMax = 0, relativeMax = 0;
    int worstCode = 0; // of the relative error
    std::string json() const;
};
DecodeError decodeError(const std::array<double, 256>& table);

} // namespace halfway::reference
