// Parsing of --test-faults.
#include "app/window/test_faults.h"

#include <sstream>

#include "base/error.h"

namespace halfway::app {
namespace {

constexpr const char* kUsage = "out-of-date=FRAME[,FRAME...];acquire-error=FRAME";

// A frame number, or a comma-separated list of them: the value of one fault.
std::set<int> frames(const std::string& fault, const std::string& list) {
    std::set<int> out;
    std::istringstream items(list);
    for (std::string item; std::getline(items, item, ',');) {
        std::size_t used = 0;
        int frame = -1;
        try {
            frame = std::stoi(item, &used);
        } catch (const std::exception&) {
        }
        if (frame < 0 || used != item.size())
            throwInput("--test-faults: \"" + fault + "=" + list +
                       "\" is not a frame number or a comma-separated list of them");
        out.insert(frame);
    }
    if (out.empty()) throwInput("--test-faults: \"" + fault + "=\" names no frame");
    return out;
}

} // namespace

present::TestFaults parseTestFaults(const std::string& text) {
    present::TestFaults faults;
    std::istringstream parts(text);
    for (std::string part; std::getline(parts, part, ';');) {
        const std::size_t equals = part.find('=');
        const std::string fault = part.substr(0, equals);
        const std::string value = equals == part.npos ? "" : part.substr(equals + 1);
        if (fault == "out-of-date") {
            faults.outOfDateAt = frames(fault, value);
        } else if (fault == "acquire-error") {
            const std::set<int> at = frames(fault, value);
            if (at.size() > 1)
                throwInput("--test-faults: acquire-error takes one frame, not a list");
            faults.acquireErrorAt = *at.begin();
        } else {
            throwInput("--test-faults: unknown fault \"" + part + "\" (expected " + kUsage + ")");
        }
    }
    return faults;
}

} // namespace halfway::app
