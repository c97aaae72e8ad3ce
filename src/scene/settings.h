// The enumerated settings, one table each: every value's name in scene files and on the command
// line, its label in the window and the sheets, its help text, the shaders/shading.h constant it
// selects and what it implies. Parsing, CLI choices and errors, the window's cycling and labels,
// validate's choice lists and the bench all read these tables; adding a value is adding a row.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "shading.h"

namespace halfway::scene {

enum class SpecularModel { Phong, BlinnPhong };
enum class Attenuation { None, Inverse, InverseSquare };
enum class GammaMode { Off, Srgb, Shader, Compute, Twice };
enum class Transfer { Srgb, Power, SrgbSqrt, SrgbPoly, SrgbNear };
enum class TextureDecode { Hardware, Shader, None, AfterFilter, Twice };
enum class Intermediate { Rgba16f, Rgba32f, Rgba8 };
enum class View { Final, Cutoff, NDotH, VDotR };
// --shader: a specialized pipeline per variant, or the runtime-switched uber baseline.
enum class ShaderKind { Specialized, Uber };
// How the specular and normal maps are read: as stored (right), or run through the sRGB curve.
enum class MapDecode { Linear, Srgb };
// Whether the materials' specular and normal maps are drawn.
enum class Maps { On, Off };

// What a gamma mode builds: who encodes, and into which attachment.
struct GammaImplies {
    bool shaderEncodes = false;  // the fragment shader applies the transfer curve
    bool srgbAttachment = false; // the display attachment is R8G8B8A8_SRGB (the hardware encodes)
    bool computePass = false;    // a float intermediate, encoded by the gamma pass
};

// How an sRGB-encoded 8-bit texture is read: the image's view format and what the shader does.
struct DecodeImplies {
    bool srgbImage = false; // the image is R8G8B8A8_SRGB (its mip chain filtered in linear)
    bool srgbView = false;  // ... and sampled through an sRGB view: the sampler decodes
};

// How an 8-bit map is read: through an sRGB view (the sampler decodes, as for albedo's hardware
// decode) or a UNORM one.
struct MapDecodeImplies {
    bool srgbView = false;
};

struct NoImplies {};

template <typename E> struct ImpliesOf { using type = NoImplies; };
template <> struct ImpliesOf<GammaMode> { using type = GammaImplies; };
template <> struct ImpliesOf<TextureDecode> { using type = DecodeImplies; };
template <> struct ImpliesOf<MapDecode> { using type = MapDecodeImplies; };

// One value of a setting.
template <typename E> struct Choice {
    E value;
    std::string_view name;  // in scene files and on the command line: "blinn-phong"
    std::string_view label; // in the window, split labels and gallery sheets: "Blinn-Phong"
    std::string_view help;  // one phrase for --help and the docs
    int constant = -1;      // the shading.h constant it selects (-1: none)
    // A faster stand-in for `approximates` (checked against it); the window's keys skip it.
    std::optional<E> approximates = std::nullopt;
    typename ImpliesOf<E>::type implies = {};
};

// A setting: its name (the scene key and the option without dashes) and its values, in the
// enumeration's order.
template <typename E> struct Setting {
    std::string_view name;
    std::span<const Choice<E>> choices;
};

inline constexpr Choice<SpecularModel> kSpecularModels[] = {
    {SpecularModel::Phong, "phong", "Phong", "max(V.R, 0)^e", shading::kSpecularPhong},
    {SpecularModel::BlinnPhong, "blinn-phong", "Blinn-Phong",
     "max(N.H, 0)^e with the halfway vector H", shading::kSpecularBlinnPhong},
};

inline constexpr Choice<Attenuation> kAttenuations[] = {
    {Attenuation::None, "none", "att 1", "no fall-off", shading::kAttenuationNone},
    {Attenuation::Inverse, "inverse", "att 1/d", "1/d", shading::kAttenuationInverse},
    {Attenuation::InverseSquare, "inverse-square", "att 1/d^2", "1/d^2, the physical fall-off",
     shading::kAttenuationInverseSquare},
};

inline constexpr Choice<GammaMode> kGammaModes[] = {
    {GammaMode::Off, "off", "gamma off", "no encoding: the naive pipeline", shading::kEncodeNone},
    {GammaMode::Srgb,
     "srgb",
     "gamma srgb",
     "an sRGB attachment: the hardware encodes",
     shading::kEncodeNone,
     std::nullopt,
     {.srgbAttachment = true}},
    {GammaMode::Shader,
     "shader",
     "gamma shader",
     "the fragment shader encodes with --transfer",
     shading::kEncodeShader,
     std::nullopt,
     {.shaderEncodes = true}},
    {GammaMode::Compute,
     "compute",
     "gamma compute",
     "a float intermediate, encoded by a compute pass with --transfer",
     shading::kEncodeNone,
     std::nullopt,
     {.computePass = true}},
    {GammaMode::Twice,
     "twice",
     "gamma twice",
     "the shader encodes and an sRGB attachment encodes again (washed out)",
     shading::kEncodeShader,
     std::nullopt,
     {.shaderEncodes = true, .srgbAttachment = true}},
};

inline constexpr Choice<Transfer> kTransfers[] = {
    {Transfer::Srgb, "srgb", "sRGB", "the sRGB curve (IEC 61966-2-1)", shading::kTransferSrgb},
    {Transfer::Power, "power", "power", "x^(1/G), G from --gamma-value", shading::kTransferPower},
    {Transfer::SrgbSqrt, "srgb-sqrt", "sRGB (sqrt fit)",
     "fast sRGB: three square roots, within 0.4 code", shading::kTransferSrgbSqrt, Transfer::Srgb},
    {Transfer::SrgbPoly, "srgb-poly", "sRGB (quintic in sqrt)",
     "fast sRGB: a quintic in sqrt(x), within 0.41 code", shading::kTransferSrgbPoly,
     Transfer::Srgb},
    {Transfer::SrgbNear, "srgb-near", "sRGB (near)",
     "near-exact sRGB: a quintic in x^(1/4), the exact code except next to a rounding tie",
     shading::kTransferSrgbNear, Transfer::Srgb},
};

inline constexpr Choice<TextureDecode> kTextureDecodes[] = {
    {TextureDecode::Hardware,
     "hardware",
     "decode hardware",
     "an sRGB texture format: decoded per texel, then filtered",
     shading::kTextureSample,
     std::nullopt,
     {.srgbImage = true, .srgbView = true}},
    {TextureDecode::Shader, "shader", "decode shader",
     "a UNORM texture, the shader raises the filtered value to 2.2", shading::kTextureShaderDecode},
    {TextureDecode::None, "none", "decode none", "a UNORM texture used as it is (too bright)",
     shading::kTextureSample},
    {TextureDecode::AfterFilter,
     "after-filter",
     "decode after-filter",
     "fast hardware decode: a UNORM view of the sRGB texture, decoded after filtering",
     shading::kTextureDecodeAfterFilter,
     TextureDecode::Hardware,
     {.srgbImage = true}},
    {TextureDecode::Twice,
     "twice",
     "decode twice",
     "the sampler decodes and the shader raises to 2.2 again (too dark)",
     shading::kTextureShaderDecode,
     std::nullopt,
     {.srgbImage = true, .srgbView = true}},
};

inline constexpr Choice<Intermediate> kIntermediates[] = {
    {Intermediate::Rgba16f, "rgba16f", "rgba16f", "half floats"},
    {Intermediate::Rgba32f, "rgba32f", "rgba32f", "floats"},
    {Intermediate::Rgba8, "rgba8", "rgba8", "8-bit UNORM (banding in the dark)"},
};

inline constexpr Choice<View> kViews[] = {
    {View::Final, "final", "view final", "the lit image", shading::kViewFinal},
    {View::Cutoff, "cutoff", "view cutoff",
     "magenta where Phong is cut off (N.L > 0, V.R <= 0, N.H > 0) for some light",
     shading::kViewCutoff},
    {View::NDotH, "n-dot-h", "view N.H", "the first light's N.H as a signed ramp",
     shading::kViewNDotH},
    {View::VDotR, "v-dot-r", "view V.R", "the first light's V.R as a signed ramp",
     shading::kViewVDotR},
};

inline constexpr Choice<ShaderKind> kShaderKinds[] = {
    {ShaderKind::Specialized, "specialized", "specialized", "a pipeline per variant"},
    {ShaderKind::Uber, "uber", "uber", "one runtime-switched module, the baseline"},
};

// The maps' shading constants are whether the variant samples them (HW_FORWARD_CONSTANTS'
// normalMap and specularMap); the decode is the image view's, so it selects none.
inline constexpr Choice<MapDecode> kMapDecodes[] = {
    {MapDecode::Linear, "linear", "maps linear",
     "specular and normal maps read as stored (right: they hold data, not colour)"},
    {MapDecode::Srgb,
     "srgb",
     "maps srgb",
     "specular and normal maps decoded as sRGB (the mistake: highlights dim, bumps flatten)",
     -1,
     std::nullopt,
     {.srgbView = true}},
};

inline constexpr Choice<Maps> kMaps[] = {
    {Maps::On, "on", "maps on", "the materials' specular and normal maps are drawn"},
    {Maps::Off, "off", "maps off", "every material drawn without its maps"},
};

template <typename E> constexpr Setting<E> setting();
template <> constexpr Setting<SpecularModel> setting() {
    return {"specular", kSpecularModels};
}
template <> constexpr Setting<Attenuation> setting() {
    return {"attenuation", kAttenuations};
}
template <> constexpr Setting<GammaMode> setting() {
    return {"gamma", kGammaModes};
}
template <> constexpr Setting<Transfer> setting() {
    return {"transfer", kTransfers};
}
template <> constexpr Setting<TextureDecode> setting() {
    return {"texture-decode", kTextureDecodes};
}
template <> constexpr Setting<Intermediate> setting() {
    return {"intermediate", kIntermediates};
}
template <> constexpr Setting<View> setting() {
    return {"view", kViews};
}
template <> constexpr Setting<ShaderKind> setting() {
    return {"shader", kShaderKinds};
}
template <> constexpr Setting<MapDecode> setting() {
    return {"map-decode", kMapDecodes};
}
template <> constexpr Setting<Maps> setting() {
    return {"maps", kMaps};
}

// Each table lists its enumeration's values in order, so a value's row is at its index.
template <typename E> constexpr bool inOrder() {
    const auto choices = setting<E>().choices;
    for (std::size_t i = 0; i < choices.size(); ++i)
        if (static_cast<std::size_t>(choices[i].value) != i) return false;
    return true;
}
static_assert(inOrder<SpecularModel>() && inOrder<Attenuation>() && inOrder<GammaMode>() &&
              inOrder<Transfer>() && inOrder<TextureDecode>() && inOrder<Intermediate>() &&
              inOrder<View>() && inOrder<ShaderKind>() && inOrder<MapDecode>() && inOrder<Maps>());

// A value's row. An enumeration can hold a value its table has no row for (a cast, a count past
// the last value): that is refused here, for every lookup below, rather than read past the table.
template <typename E> constexpr const Choice<E>& choice(E value) {
    const auto choices = setting<E>().choices;
    const auto row = static_cast<std::size_t>(value);
    if (row >= choices.size())
        throw std::out_of_range(std::string(setting<E>().name) + " has no value " +
                                std::to_string(static_cast<long long>(value)));
    return choices[row];
}
template <typename E> constexpr std::string_view name(E value) {
    return choice(value).name;
}
template <typename E> constexpr std::string_view label(E value) {
    return choice(value).label;
}
template <typename E> constexpr int constant(E value) {
    return choice(value).constant;
}
template <typename E> constexpr const auto& implies(E value) {
    return choice(value).implies;
}
// The value an approximation is judged against; itself for an exact value.
template <typename E> constexpr E target(E value) {
    return choice(value).approximates.value_or(value);
}

// The first value that selects shading constant `c` (describing a variant).
template <typename E> constexpr E fromConstant(int c) {
    for (const Choice<E>& row : setting<E>().choices)
        if (row.constant == c) return row.value;
    return setting<E>().choices.front().value;
}

// The value named `text`, or nullopt.
template <typename E> constexpr std::optional<E> parse(std::string_view text) {
    for (const Choice<E>& c : setting<E>().choices)
        if (c.name == text) return c.value;
    return std::nullopt;
}

// Every value, in order.
template <typename E> std::vector<E> values() {
    std::vector<E> all;
    for (const Choice<E>& c : setting<E>().choices)
        all.push_back(c.value);
    return all;
}

// The names joined by `separator`: "phong|blinn-phong".
template <typename E> std::string names(std::string_view separator = "|") {
    std::string joined;
    for (const Choice<E>& c : setting<E>().choices) {
        if (!joined.empty()) joined += separator;
        joined += c.name;
    }
    return joined;
}

// The names of the values the window's keys cycle through (no approximations): "a -> b -> c".
template <typename E> std::string cycleNames() {
    std::string joined;
    for (const Choice<E>& c : setting<E>().choices) {
        if (c.approximates) continue;
        if (!joined.empty()) joined += " -> ";
        joined += c.name;
    }
    return joined;
}

// The next exact value after `value`, wrapping around: the window's keys cycle through these.
template <typename E> constexpr E next(E value) {
    const auto choices = setting<E>().choices;
    std::size_t i = static_cast<std::size_t>(value);
    do
        i = (i + 1) % choices.size();
    while (choices[i].approximates);
    return choices[i].value;
}

// The distinct shading constants a setting's values select, in table order (validate's choices).
template <typename E> std::vector<int> constants() {
    std::vector<int> distinct;
    for (const Choice<E>& c : setting<E>().choices) {
        bool seen = c.constant < 0;
        for (int d : distinct)
            seen = seen || d == c.constant;
        if (!seen) distinct.push_back(c.constant);
    }
    return distinct;
}

} // namespace halfway::scene
