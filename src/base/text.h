// Small text helpers for messages.
#pragma once

#include <string>
#include <string_view>

namespace halfway {

// The parts joined by `separator`: "a; b; c".
template <typename Parts>
std::string joined(const Parts& parts, std::string_view separator = "; ") {
    std::string out;
    for (const auto& part : parts) {
        if (!out.empty()) out += separator;
        out += part;
    }
    return out;
}

} // namespace halfway
