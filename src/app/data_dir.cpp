// The data files' folder from /proc/self/exe; see data_dir.h.
#include "app/data_dir.h"

namespace halfway::app {
namespace {

namespace fs = std::filesystem;

// The running executable's folder; empty when /proc is unavailable.
fs::path executableDirectory() {
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? fs::path() : exe.parent_path();
}

// Whether this is the binary the build tree made (not an installed or moved copy): only then
// are the source tree's files used, so an installed halfway never depends on the trees.
bool inBuildTree() {
    std::error_code ec;
    return fs::equivalent(executableDirectory(), HALFWAY_BUILD_BINARY_DIR, ec) && !ec;
}

} // namespace

fs::path dataDirectory() {
    if (inBuildTree()) return HALFWAY_SOURCE_TREE;
    return (executableDirectory() / HALFWAY_DATA_RELATIVE).lexically_normal();
}

fs::path shaderDirectory() {
    return dataDirectory() / "shaders";
}

fs::path sceneDirectory() {
    return dataDirectory() / "scenes";
}

fs::path plotScript() {
    return inBuildTree() ? fs::path(HALFWAY_SOURCE_TREE) / "tools" / "plot_bench.py"
                         : dataDirectory() / "plot_bench.py";
}

} // namespace halfway::app
