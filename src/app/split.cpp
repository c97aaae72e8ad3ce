// The sides of --split parsed as render options and prepared.
#include "app/split.h"

#include <algorithm>
#include <sstream>

#include "base/error.h"

namespace halfway::app {
namespace {

std::string optionList() {
    std::string list;
    for (const char* name : kSplitOptions)
        list += std::string(list.empty() ? "" : ", ") + name;
    return list;
}

} // namespace

RenderOptions splitSideOptions(const RenderOptions& base, const std::string& spec,
                               const std::string& side) {
    const std::string where = "--split " + side + " side \"" + spec + "\"";
    if (spec.empty()) throwInput(where + ": empty (give NAME=VALUE,..., e.g. gamma=srgb)");
    // The side becomes `--NAME VALUE ...` for the very options `render` registers, so that a
    // side means what the same options mean on the command line.
    std::vector<std::string> args;
    std::stringstream in(spec);
    std::string item;
    while (std::getline(in, item, ',')) {
        const auto eq = item.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
            throwInput(where + ": \"" + item + "\" is not NAME=VALUE (e.g. gamma=srgb)");
        const std::string name = item.substr(0, eq);
        if (std::find(kSplitOptions.begin(), kSplitOptions.end(), name) == kSplitOptions.end())
            throwInput(where + ": \"" + name + "\" is not an option a side can set (" +
                       optionList() + ")");
        args.push_back("--" + name);
        args.push_back(item.substr(eq + 1));
    }
    RenderOptions options = base; // CLI11 leaves what a side does not name as it is
    CLI::App parser;
    addRenderOptions(parser, options);
    std::reverse(args.begin(), args.end()); // CLI11 takes a vector last argument first
    try {
        parser.parse(args);
    } catch (const CLI::ParseError& e) {
        throwInput(where + ": " + e.what());
    }
    return options;
}

SplitSides prepareSplit(const std::string& sceneFile, const RenderOptions& base,
                        const std::vector<std::string>& specs) {
    if (specs.size() != 2)
        throwInput("--split: give two sides, LEFT RIGHT (e.g. --split specular=phong "
                   "specular=blinn-phong)");
    SplitSides sides;
    const char* names[2] = {"left", "right"};
    for (int i = 0; i < 2; ++i)
        sides.options[i] = splitSideOptions(base, specs[i], names[i]);
    // The command line's own options and the scene first, so that their errors are not blamed
    // on a side.
    prepare(sceneFile, base);
    for (int i = 0; i < 2; ++i) {
        try {
            sides.prepared[i] = prepare(sceneFile, sides.options[i]);
        } catch (const Error& e) {
            if (e.code() != ExitCode::BadInput) throw;
            throwInput("--split " + std::string(names[i]) + " side \"" + specs[i] +
                       "\": " + e.what());
        }
    }
    return sides;
}

} // namespace halfway::app
