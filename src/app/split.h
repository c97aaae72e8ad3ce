// The sides of `--split LEFT RIGHT` (one scene under two settings), shared by `halfway render`
// and the window; the images they make are compose/'s.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "app/cli_options.h"

namespace halfway::app {

// The per-image render options a side of --split may set, by their names without dashes.
inline constexpr std::array<const char*, 12> kSplitOptions = {
    "specular",       "shininess",    "attenuation", "gamma", "transfer",   "gamma-value",
    "texture-decode", "intermediate", "shader",      "view",  "map-decode", "maps"};

// One side of --split, "NAME=VALUE,NAME=VALUE" (e.g. "specular=blinn-phong,shininess=4"): the
// command line's render options with the side's given over them, parsed by the same CLI11
// definitions as `--NAME VALUE`. `side` ("left", "right") names it in errors (exit 2).
RenderOptions splitSideOptions(const RenderOptions& base, const std::string& spec,
                               const std::string& side);

// Both sides prepared as if each side's options had been given alone on the command line
// (so `gamma=off` brings the texture decode `none` that it implies).
struct SplitSides {
    RenderOptions options[2];
    Prepared prepared[2];
};
SplitSides prepareSplit(const std::string& sceneFile, const RenderOptions& base,
                        const std::vector<std::string>& specs);

} // namespace halfway::app
