// halfway's entry point: parses the command line, runs one subcommand, and maps every error to
// the documented exit code with a one-line "halfway: ..." message.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <string>

#include <vulkan/vulkan_raii.hpp>

#include "app/commands.h"
#include "app/version.h"
#include "app/window/cache_warmer.h"
#include "base/error.h"

namespace {

int runCommand(int argc, char** argv) {
    using halfway::ExitCode;
    // stdout line by line (stderr is unbuffered): in a log that holds both, a line of one never
    // lands inside a line of the other.
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    CLI::App app{"halfway: Blinn-Phong vs Phong and gamma-correct lighting, rendered with Vulkan",
                 "halfway"};
    app.require_subcommand(1);
    app.set_help_all_flag("--help-all", "Every subcommand's options");
    app.set_version_flag("--version", halfway::app::versionText,
                         "Print the version, the commit and the libraries built against");
    halfway::app::Action action;
    halfway::app::addRenderCommand(app, action);
    halfway::app::addDevicesCommand(app, action);
    halfway::app::addCompareCommand(app, action);
    halfway::app::addValidateCommand(app, action);
    halfway::app::addGalleryCommand(app, action);
    halfway::app::addWindowCommand(app, action);
    halfway::app::addBenchCommand(app, action);
    halfway::app::addProbeCommand(app, action);
    halfway::app::addShaderNamesCommand(app, action);
    halfway::app::addExerciseCommand(app, action);
    if (argc < 2) { // no subcommand: the usage, not one line about what is missing
        std::fputs(app.help().c_str(), stdout);
        return int(ExitCode::BadInput);
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "halfway: %s (see `halfway --help`)\n", e.what());
        return int(ExitCode::BadInput);
    }
    try {
        return action();
    } catch (const halfway::Error& e) {
        // A message of several lines (every error of a shader's compile) is a "halfway:" line
        // each.
        const std::string message = e.what();
        for (std::size_t at = 0; at <= message.size();) {
            const std::size_t end = std::min(message.find('\n', at), message.size());
            std::fprintf(stderr, "halfway: %.*s\n", int(end - at), message.data() + at);
            at = end + 1;
        }
        return int(e.code());
    } catch (const vk::SystemError& e) {
        // Vulkan-Hpp names the failing call, e.g. "vk::Device::createImage:
        // ErrorOutOfDeviceMemory".
        std::fprintf(stderr, "halfway: Vulkan call failed: %s\n", e.what());
        return int(ExitCode::Internal);
    } catch (const std::bad_alloc&) {
        // Large allocations name themselves (base/memory.h); this is any other.
        std::fputs("halfway: out of memory (a smaller --width and --height need less)\n", stderr);
        return int(ExitCode::Internal);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "halfway: internal error: %s\n", e.what());
        return int(ExitCode::Internal);
    }
}

} // namespace

int main(int argc, char** argv) {
    const int code = runCommand(argc, argv);
    // A window's cache warmer still compiling at the lowest priority is not waited for
    // (app/window/cache_warmer.h): the process ends here, its files written and flushed,
    // without the static destructors that thread's driver code may still be using.
    if (halfway::app::CacheWarmer::left() > 0) {
        std::fflush(nullptr);
        std::_Exit(code);
    }
    return code;
}
