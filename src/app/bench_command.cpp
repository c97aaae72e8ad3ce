// `halfway bench`: the speed-against-error sweep, run: each configuration of the plan
// (app/bench/plan.h) rendered and measured, then results.csv, the plot and report.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <spawn.h>
#include <sys/wait.h>

#include "app/bench/plan.h"
#include "app/bench/report.h"
#include "app/bench/results.h"
#include "app/cli_options.h"
#include "app/commands.h"
#include "app/comparison.h"
#include "app/data_dir.h"
#include "app/frame_stats.h"
#include "app/output_paths.h"
#include "base/error.h"
#include "image/image.h"
#include "render/bench_copy.h"
#include "render/renderer.h"

extern char** environ;

namespace halfway::app {
namespace {

namespace fs = std::filesystem;

using bench::Config;
using bench::Row;
using bench::Size;

struct BenchArgs {
    std::vector<std::string> scenes;
    std::string sizes;
    std::optional<int> frames;
    bool quick = false;
    std::string out = "bench";
    std::string device;
};

// The size the error is measured at: the configuration's, or one of the same shape with at most
// `maxPixels` pixels (the double-precision reference is too slow for every 1080p image).
Size errorSize(const Size& size, double maxPixels) {
    if (size.pixels() <= maxPixels) return size;
    const double f = std::sqrt(maxPixels / size.pixels());
    return {std::max(1, int(std::lround(size.width * f))),
            std::max(1, int(std::lround(size.height * f)))};
}

// What the report says of the machine: the device's own properties and driver.
std::string deviceDescription(const vk::Context& context) {
    const vk::DeviceInfo d = vk::describeDevice(context.physicalDevice);
    return d.name + " (" + d.type + "), driver " + d.driver + ", Vulkan " +
           vk::versionString(d.apiVersion) + ", timestamp period " +
           bench::number(context.properties.limits.timestampPeriod) + " ns";
}

std::string loadAverage() {
    std::ifstream file("/proc/loadavg");
    std::string one, five, fifteen;
    if (!(file >> one >> five >> fifteen)) return "unknown";
    return one + " / " + five + " / " + fifteen + " (1, 5, 15 min)";
}

// The reference's figures by configuration (apart from its size) and error size: a row that
// differs from an earlier one only in its size, or only in the pipeline, reuses them.
using ErrorCache = std::map<std::string, reference::ErrorFigures>;

// Renders one configuration `frames` times for its times, and measures its error. Over the
// scene's cached resources: the configurations of a scene upload its textures once per decode
// and compile each variant once; every timed frame still renders in full.
Row measure(const vk::Context& context, render::SceneResourcesCache& resources,
            const std::string& sceneName, const scene::Scene& base, Config c, int frames,
            double errorPixels, ErrorCache& errors) {
    c.output.textureDecode = c.decode;
    const scene::Scene s = bench::configScene(base, c);
    Row row{.scene = sceneName,
            .config = c,
            .lightCount = int(s.lights.size()),
            .frames = frames,
            .errorSize = errorSize(c.size, errorPixels)};
    {
        render::Renderer renderer(context, resources.resources(s), s,
                                  {.width = c.size.width,
                                   .height = c.size.height,
                                   .output = c.output,
                                   .shader = c.shader});
        const render::FrameTimes times = renderer.render(frames).times;
        row.gpu = frameStats(times.gpu);
        row.wall = frameStats(times.wall);
        row.scenePass = frameStats(times.scene);
        if (!times.gamma.empty()) row.gammaPass = frameStats(times.gamma);
    }
    const std::string key = bench::configKey(c, false) + "|" + row.errorSize.text();
    auto cached = errors.find(key);
    if (cached == errors.end())
        cached =
            errors
                .emplace(key, compareWithReference(context, s, c.output, row.errorSize.width,
                                                   row.errorSize.height, {}, c.shader, &resources)
                                  .figures)
                .first;
    row.figures = cached->second;
    return row;
}

// tools/plot_bench.py through Debian's python3 (the one with python3-matplotlib); exec'd
// directly, no shell, so no path needs quoting. Returns the script's exit status, or −1.
int runPlot(const fs::path& csvFile, const fs::path& pngFile) {
    std::string python = "/usr/bin/python3";
    const std::string script = plotScript().string();
    std::string csvArg = csvFile.string(), pngArg = pngFile.string();
    char* argv[] = {python.data(), const_cast<char*>(script.c_str()), csvArg.data(), pngArg.data(),
                    nullptr};
    pid_t pid = 0;
    if (::posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv, environ) != 0) return -1;
    int status = 0;
    if (::waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) return -1;
    return WEXITSTATUS(status);
}

int runBench(const BenchArgs& args) {
    if (args.frames && *args.frames < 1)
        throwInput("--frames: must be at least 1 (got " + std::to_string(*args.frames) + ")");
    const std::vector<Size> sizes = bench::parseSizes(!args.sizes.empty() ? args.sizes
                                                      : args.quick        ? "320x180"
                                                                          : "1280x720,1920x1080");
    const std::vector<Size> scalingSizes =
        args.quick
            ? std::vector<Size>{{160, 90}, {320, 180}}
            : std::vector<Size>{{640, 360}, {1280, 720}, {1920, 1080}, {2560, 1440}, {3840, 2160}};
    const int frames = args.frames.value_or(args.quick ? 3 : 60);
    const double errorPixels = args.quick ? 160.0 * 90 : 320.0 * 180;
    const std::vector<std::string> sceneFiles =
        args.scenes.empty()
            ? std::vector<std::string>{(sceneDirectory() / "gamma_correction.json").string()}
            : args.scenes;
    const fs::path out(args.out);
    checkOutputFolder("--out", out);
    std::vector<std::pair<std::string, scene::Scene>> scenes;
    std::vector<NamedFile> inputs;
    for (const auto& file : sceneFiles) {
        scenes.emplace_back(fs::path(file).stem().string(), scene::loadScene(file));
        for (NamedFile& input : sceneInputs(scenes.back().second))
            inputs.push_back(std::move(input));
    }
    const fs::path csvFile = out / "results.csv", pngFile = out / "speed_vs_error.png",
                   reportFile = out / "report.md";
    checkOutputs(inputs, {{"--out", csvFile}, {"--out", pngFile}, {"--out", reportFile}});
    std::error_code ec;
    fs::create_directories(out, ec);
    if (!fs::is_directory(out, ec)) throwIo(args.out + ": cannot create the --out folder");

    bench::ReportInputs in{.loadBefore = loadAverage(),
                           .frames = frames,
                           .quick = args.quick,
                           .errorPixels = errorPixels};
    std::vector<SizeCheck> sizeChecks;
    for (const auto* list : {&sizes, &scalingSizes})
        for (const Size& s : *list)
            sizeChecks.push_back({"--sizes: " + s.text(), std::max(s.width, s.height)});
    vk::Context context = openDevice(args.device, sizeChecks);
    if (context.properties.limits.timestampComputeAndGraphics == VK_FALSE)
        throwDevice(std::string(context.properties.deviceName.data()) + " has no timestamps");
    in.device = deviceDescription(context);
    std::fprintf(stderr, "halfway: bench on %s\n", in.device.c_str());

    render::SceneResourcesCache resources(context);
    std::vector<Row> rows;
    for (const auto& [name, base] : scenes) {
        in.scenes.push_back(name);
        const bench::Plan plan = bench::makePlan(sizes, scalingSizes, base.lights.size());
        ErrorCache errors;
        for (std::size_t i = 0; i < plan.configs.size(); ++i) {
            rows.push_back(measure(context, resources, name, base, plan.configs[i], frames,
                                   errorPixels, errors));
            rows.back().sweeps = plan.sweeps[i];
            const Row& row = rows.back();
            const Config& c = row.config;
            std::fprintf(
                stderr,
                "halfway: bench [%zu/%zu] %s %s, decode %s, %s, %d lights, %s: GPU %.3f "
                "ms, wall %.3f ms, mean code error %.4f (max %d)\n",
                i + 1, plan.configs.size(), name.c_str(), bench::encodingLabel(c.output).c_str(),
                std::string(scene::name(c.decode)).c_str(),
                std::string(scene::name(c.specular)).c_str(), row.lightCount, c.size.text().c_str(),
                row.gpu.median, row.wall.median, row.figures.codeMean, row.figures.codeMax);
        }
    }
    for (const Size& size : sizes) {
        const render::CopyTimes copy =
            render::timeBenchCopy(context, std::uint32_t(size.pixels()), frames);
        in.yardsticks.push_back({size, frameStats(copy.gpu), frameStats(copy.wall)});
        std::fprintf(stderr, "halfway: bench yardstick copy %s: GPU %.3f ms, wall %.3f ms\n",
                     size.text().c_str(), in.yardsticks.back().copy.median,
                     in.yardsticks.back().copyWall.median);
    }
    bench::markPareto(rows);
    in.loadAfter = loadAverage();

    image::writeFile(csvFile, bench::csv(rows));
    const int plot = runPlot(csvFile, pngFile);
    in.plotted = plot == 0;
    if (plot == 3)
        std::fprintf(stderr, "halfway: warning: /usr/bin/python3 has no matplotlib (Debian: "
                             "apt-get install python3-matplotlib); speed_vs_error.png not drawn\n");
    else if (plot != 0)
        std::fprintf(stderr,
                     "halfway: warning: tools/plot_bench.py failed (status %d); "
                     "speed_vs_error.png not drawn\n",
                     plot);
    image::writeFile(reportFile, bench::report(rows, in));
    std::fprintf(stderr, "halfway: bench wrote %s, %s%s\n", csvFile.c_str(), reportFile.c_str(),
                 in.plotted ? (", " + pngFile.string()).c_str() : "");
    return validationExit(context);
}

} // namespace

void addBenchCommand(CLI::App& app, Action& action) {
    auto args = std::make_shared<BenchArgs>();
    CLI::App* command = app.add_subcommand(
        "bench", "Speed-against-error sweep: writes results.csv, report.md, speed_vs_error.png");
    command->add_option("--scene", args->scenes,
                        "Scene file (JSON), repeatable [scenes/gamma_correction.json]");
    command->add_option("--sizes", args->sizes,
                        "Image sizes WxH, comma-separated; the first is the default "
                        "configuration's [1280x720,1920x1080; --quick 320x180]");
    command->add_option("--frames", args->frames,
                        "Timed frames per configuration after one warm-up frame [60; --quick 3]");
    command->add_flag("--quick", args->quick,
                      "Few frames and small sizes (a smoke test, under a minute on lavapipe)");
    command->add_option("--out", args->out, "Output folder [bench]");
    command->add_option("--device", args->device,
                        "Use the first Vulkan device whose name contains NAME");
    command->callback([args, &action] { action = [args] { return runBench(*args); }; });
}

} // namespace halfway::app
