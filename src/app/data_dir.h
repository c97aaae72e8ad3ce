// Where halfway finds the files it ships besides its own code: the seed scenes and the bench's
// plot script. Installed, they are found relative to the executable (bin/halfway →
// share/halfway/); the build tree's binary uses the source tree instead.
#pragma once

#include <filesystem>

namespace halfway::app {

// share/halfway beside the installed binary (CMAKE_INSTALL_DATADIR/halfway, relative to
// CMAKE_INSTALL_BINDIR), or the source tree for the binary in the build tree.
std::filesystem::path dataDirectory();

// dataDirectory()/shaders: what a learner's shader includes (halfway.glsl, shading.h) and
// halfway.frag (the source tree's shaders/).
std::filesystem::path shaderDirectory();

// dataDirectory()/scenes: the seed scenes (the source tree's scenes/).
std::filesystem::path sceneDirectory();

// The plot script halfway bench runs: dataDirectory()/plot_bench.py installed, the source
// tree's tools/plot_bench.py in the build tree.
std::filesystem::path plotScript();

} // namespace halfway::app
