// `halfway --version`: the version, the commit it was built from, and the versions of the
// Vulkan headers, SPIRV-Tools and glslang it was built against.
#pragma once

#include <string>

namespace halfway::app {

// Several lines, without a trailing newline.
std::string versionText();

} // namespace halfway::app
