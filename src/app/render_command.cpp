// `halfway render`: one scene headless to PNG (display codes), EXR (linear radiance) and timing.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "app/cli_options.h"
#include "app/commands.h"
#include "app/frame_stats.h"
#include "app/output_paths.h"
#include "base/error.h"
#include "image/image.h"
#include "render/renderer.h"

namespace halfway::app {
namespace {

struct RenderArgs {
    std::string scene;
    RenderOptions options;
    std::string png, exr;
    int frames = 1;
    bool timing = false;
};

nlohmann::json summary(std::vector<double> values) {
    const FrameStats s = frameStats(std::move(values));
    return {{"min", s.min}, {"median", s.median}, {"max", s.max}};
}

// An output path must be a file in an existing folder; checked before rendering so that a
// typo costs no frame.
void checkOutputPath(const std::string& option, const std::string& path) {
    namespace fs = std::filesystem;
    fs::path file(path);
    fs::path folder = file.parent_path().empty() ? fs::path(".") : file.parent_path();
    std::error_code ec;
    if (!fs::is_directory(folder, ec))
        throwIo(path + ": cannot write " + option + ": folder " + folder.string() +
                " does not exist");
    if (fs::is_directory(file, ec)) throwIo(path + ": cannot write " + option + ": it is a folder");
}

int runRender(const RenderArgs& args) {
    if (args.png.empty() && args.exr.empty() && !args.timing)
        throwInput("render: give at least one of --png, --exr, --timing");
    if (args.frames < 1)
        throwInput("--frames: must be at least 1 (got " + std::to_string(args.frames) + ")");
    std::vector<NamedFile> outputs;
    if (!args.png.empty()) {
        checkExtension("--png", args.png, {".png"});
        checkOutputPath("--png", args.png);
        outputs.push_back({"--png", args.png});
    }
    if (!args.exr.empty()) {
        checkExtension("--exr", args.exr, {".exr"});
        checkOutputPath("--exr", args.exr);
        outputs.push_back({"--exr", args.exr});
    }
    Prepared prepared = prepare(args.scene, args.options);
    checkOutputs(sceneInputs(prepared.scene), outputs);
    vk::Context context = openDevice(args.options, prepared);
    if (args.timing && context.properties.limits.timestampComputeAndGraphics == VK_FALSE)
        throwDevice(std::string(context.properties.deviceName.data()) +
                    " has no timestamps (--timing)");

    render::RenderSettings settings{.width = prepared.width,
                                    .height = prepared.height,
                                    .output = prepared.output,
                                    .readDisplay = !args.png.empty(),
                                    .readLinear = !args.exr.empty(),
                                    .uber = prepared.uber};
    render::Renderer renderer(context, prepared.scene, settings);
    if (args.options.verbose)
        for (const auto& line : renderer.describe())
            std::fprintf(stderr, "halfway: %s\n", line.c_str());
    render::RenderOutput out = renderer.render(args.frames);

    if (!args.png.empty()) image::writePng(args.png, out.display);
    if (!args.exr.empty()) image::writeExr(args.exr, out.linear);
    if (args.timing) {
        nlohmann::json passes = {{"scene", summary(out.times.scene)}};
        if (!out.times.gamma.empty()) passes["gamma"] = summary(out.times.gamma);
        if (!out.times.readback.empty()) passes["readback"] = summary(out.times.readback);
        nlohmann::json timing = {{"frames", args.frames},
                                 {"gpu_ms", summary(out.times.gpu)},
                                 {"wall_ms", summary(out.times.wall)},
                                 {"passes", passes}};
        std::cout << timing.dump() << std::endl;
    }
    return validationExit(context);
}

} // namespace

void addRenderCommand(CLI::App& app, Action& action) {
    auto args = std::make_shared<RenderArgs>();
    CLI::App* command = app.add_subcommand("render", "Render one scene headless");
    command->add_option("scene", args->scene, "Scene file (JSON)")->required();
    addRenderOptions(*command, args->options);
    command->add_option("--png", args->png,
                        "Write the 8-bit display image (RGB PNG; FILE ends in .png)");
    command->add_option("--exr", args->exr,
                        "Write the linear radiance (float32 OpenEXR; FILE ends in .exr)");
    command->add_option("--frames", args->frames, "Render N frames after one warm-up frame [1]");
    command->add_flag("--timing", args->timing, "Print frame times as one JSON line on stdout");
    command->callback([args, &action] { action = [args] { return runRender(*args); }; });
}

} // namespace halfway::app
