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
#include "app/render_memory.h"
#include "app/split.h"
#include "base/error.h"
#include "compose/split_image.h"
#include "image/image.h"
#include "reference/compare.h"
#include "render/renderer.h"

namespace halfway::app {
namespace {

struct RenderArgs {
    std::string scene;
    RenderOptions options;
    std::string png, exr;
    std::vector<std::string> split; // LEFT RIGHT
    std::string diff;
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

// --split: each side rendered alone at the same size, then composed on the CPU; the halves
// are the exact codes of each side's own render.
int runSplit(const RenderArgs& args) {
    if (!args.exr.empty() || args.timing)
        throwInput("--split: --exr and --timing take one setting; give --png and/or --diff");
    if (args.png.empty() && args.diff.empty())
        throwInput("render --split: give --png and/or --diff");
    if (args.frames < 1)
        throwInput("--frames: must be at least 1 (got " + std::to_string(args.frames) + ")");
    std::vector<NamedFile> outputs;
    for (auto [option, path] : {std::pair{"--png", args.png}, std::pair{"--diff", args.diff}}) {
        if (path.empty()) continue;
        checkExtension(option, path, {".png"});
        checkOutputPath(option, path);
        outputs.push_back({option, path});
    }
    SplitSides sides = prepareSplit(args.scene, args.options, args.split);
    checkOutputs(sceneInputs(sides.prepared[0].scene), outputs);
    vk::Context context = openDevice(args.options, sides.prepared[0]);
    checkRenderMemory(sides.prepared[0].width, sides.prepared[0].height,
                      {.display = true, .copies = 2});

    image::Image8 images[2];
    for (int i = 0; i < 2; ++i) {
        const Prepared& p = sides.prepared[i];
        render::Renderer renderer(context, p.scene,
                                  {.width = p.width,
                                   .height = p.height,
                                   .output = p.output,
                                   .readDisplay = true,
                                   .shader = p.shader});
        if (args.options.verbose)
            for (const auto& line : renderer.describe())
                std::fprintf(stderr, "halfway: %s: %s\n", i == 0 ? "left" : "right", line.c_str());
        images[i] = renderer.render(args.frames).display;
    }
    const int width = images[0].width;
    if (!args.png.empty())
        image::writePng(args.png, compose::composeSplit(images[0], images[1],
                                                        compose::dividerColumns(width, width / 2)));
    if (!args.diff.empty())
        image::writePng(args.diff,
                        compose::differenceMap(compose::codeDifference(images[0], images[1])));
    return validationExit(context);
}

int runRender(const RenderArgs& args) {
    if (!args.split.empty()) return runSplit(args);
    if (!args.diff.empty()) throwInput("--diff: needs --split LEFT RIGHT");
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
    checkRenderMemory(prepared.width, prepared.height,
                      {.display = !args.png.empty(),
                       .linear = !args.exr.empty() || (prepared.file && !args.png.empty())});
    if (args.timing && context.properties.limits.timestampComputeAndGraphics == VK_FALSE)
        throwDevice(std::string(context.properties.deviceName.data()) +
                    " has no timestamps (--timing)");

    render::RenderSettings settings{.width = prepared.width,
                                    .height = prepared.height,
                                    .output = prepared.output,
                                    .readDisplay = !args.png.empty(),
                                    // A learner's shader whose image is written writes the
                                    // float target too: its NaN and infinities are counted
                                    // there. A --timing run alone times the frame as it is.
                                    .readLinear =
                                        !args.exr.empty() || (prepared.file && !args.png.empty()),
                                    .shader = prepared.shader,
                                    .file = prepared.file};
    render::Renderer renderer(context, prepared.scene, settings);
    if (args.options.verbose)
        for (const auto& line : renderer.describe())
            std::fprintf(stderr, "halfway: %s\n", line.c_str());
    render::RenderOutput out = renderer.render(args.frames);

    if (prepared.file && !out.linear.rgba.empty()) {
        const reference::ErrorFigures finite = reference::countNonFinite(out.linear);
        if (finite.nonFinitePixels)
            std::fprintf(stderr, "halfway: %s: %s\n", prepared.files.describe().c_str(),
                         reference::describeNonFinite(finite).c_str());
    }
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
    addShaderOptions(*command, args->options);
    command->add_option("--png", args->png,
                        "Write the 8-bit display image (RGB PNG; FILE ends in .png)");
    command->add_option("--exr", args->exr,
                        "Write the linear radiance (float32 OpenEXR; FILE ends in .exr)");
    command->add_option("--frames", args->frames, "Render N frames after one warm-up frame [1]");
    command
        ->add_option("--split", args->split,
                     "Two settings side by side: LEFT RIGHT, each NAME=VALUE,... of the render "
                     "options above without their dashes (e.g. --split specular=phong "
                     "specular=blinn-phong,shininess=4); --png gets the left columns of LEFT and "
                     "the right ones of RIGHT")
        ->expected(2);
    command->add_option("--diff", args->diff,
                        "With --split: write |LEFT - RIGHT| in display codes (largest over R, G, "
                        "B) as a heat map with a scale bar, FILE.png");
    command->add_flag("--timing", args->timing, "Print frame times as one JSON line on stdout");
    command->callback([args, &action] { action = [args] { return runRender(*args); }; });
}

} // namespace halfway::app
