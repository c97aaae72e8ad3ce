// `halfway bench`: the speed-against-error sweep; writes results.csv, report.md and a plot.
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

#include "app/bench_copy.h"
#include "app/cli_options.h"
#include "app/commands.h"
#include "app/comparison.h"
#include "app/data_dir.h"
#include "app/frame_stats.h"
#include "app/output_paths.h"
#include "base/error.h"
#include "image/image.h"
#include "render/renderer.h"

extern char** environ;

namespace halfway::app {
namespace {

namespace fs = std::filesystem;

struct Size {
    int width = 0, height = 0;
    std::string text() const { return std::to_string(width) + "x" + std::to_string(height); }
    double pixels() const { return double(width) * height; }
    bool operator==(const Size&) const = default;
};

struct BenchArgs {
    std::vector<std::string> scenes;
    std::string sizes;
    std::optional<int> frames;
    bool quick = false;
    std::string out = "bench";
    std::string device;
};

// One point of the sweep. `lights` is the light count of the derived scene, or -1 for the
// scene's own lights.
struct Config {
    scene::ResolvedOutput output;
    scene::TextureDecode decode = scene::TextureDecode::Hardware;
    scene::SpecularModel specular = scene::SpecularModel::BlinnPhong;
    int lights = -1;
    Size size;
    bool uber = false; // --shader uber: the runtime-switched baseline
};

struct Row {
    std::string scene;
    std::vector<std::string> sweeps;
    Config config;
    int lightCount = 0; // what was rendered
    int frames = 0;
    FrameStats gpu, wall, scenePass;
    std::optional<FrameStats> gammaPass;
    Size errorSize;
    reference::ErrorFigures figures;
    bool pareto = false;
};

std::vector<Size> parseSizes(const std::string& text) {
    std::vector<Size> sizes;
    std::stringstream stream(text);
    for (std::string item; std::getline(stream, item, ',');) {
        Size s;
        char x = 0, extra = 0;
        if (std::sscanf(item.c_str(), "%d%c%d%c", &s.width, &x, &s.height, &extra) != 3 ||
            (x != 'x' && x != 'X'))
            throwInput("--sizes: \"" + item + "\" is not WIDTHxHEIGHT");
        if (s.width < 1 || s.height < 1)
            throwInput("--sizes: \"" + item + "\": both sides must be at least 1");
        sizes.push_back(s);
    }
    if (sizes.empty()) throwInput("--sizes: give at least one WIDTHxHEIGHT");
    return sizes;
}

// Every transfer curve scene::parseTransfer knows, found through the names, so that curves
// added to scene::Transfer join the sweep without a change here.
std::vector<scene::Transfer> allTransfers() {
    std::vector<scene::Transfer> transfers;
    for (int i = 0; i < 64; ++i) {
        const auto t = static_cast<scene::Transfer>(i);
        const auto parsed = scene::parseTransfer(scene::name(t));
        if (!parsed || *parsed != t) break;
        transfers.push_back(t);
    }
    return transfers;
}

// The output encodings of the encoding sweep: off, the sRGB framebuffer, the shader with every
// curve, the compute pass with every intermediate and every curve.
std::vector<scene::ResolvedOutput> allEncodings() {
    using scene::GammaMode;
    std::vector<scene::ResolvedOutput> encodings = {{.gamma = GammaMode::Off},
                                                    {.gamma = GammaMode::Srgb}};
    for (auto transfer : allTransfers())
        encodings.push_back({.gamma = GammaMode::Shader, .transfer = transfer});
    for (auto intermediate :
         {scene::Intermediate::Rgba16f, scene::Intermediate::Rgba32f, scene::Intermediate::Rgba8})
        for (auto transfer : allTransfers())
            encodings.push_back(
                {.gamma = GammaMode::Compute, .transfer = transfer, .intermediate = intermediate});
    return encodings;
}

std::string encodingLabel(const scene::ResolvedOutput& o) {
    std::string label(scene::name(o.gamma));
    if (o.gamma == scene::GammaMode::Compute)
        label += "/" + std::string(scene::name(o.intermediate));
    if (o.gamma == scene::GammaMode::Shader || o.gamma == scene::GammaMode::Compute) {
        label += "/" + std::string(scene::name(o.transfer));
        if (o.transfer == scene::Transfer::Power) {
            char value[32];
            std::snprintf(value, sizeof value, "%g", o.gammaValue);
            label += value;
        }
    }
    return label;
}

std::string lightsLabel(int lights) {
    return lights < 0 ? "scene" : std::to_string(lights);
}

// Identifies a configuration apart from its size (the error cache's key) or with it.
std::string configKey(const Config& c, bool withSize) {
    std::string key = encodingLabel(c.output) + "|" + std::string(scene::name(c.decode)) + "|" +
                      std::string(scene::name(c.specular)) + "|" + lightsLabel(c.lights) +
                      (c.uber ? "|uber" : "");
    return withSize ? key + "|" + c.size.text() : key;
}

// `count` lights from the scene's: replicas step back along −z so that none coincide, and
// colours scale by base/count so the scene's total light output stays the same (the error
// then measures the encoding, not a saturated image).
std::vector<scene::Light> deriveLights(const std::vector<scene::Light>& base, int count) {
    std::vector<scene::Light> lights;
    const double scale = double(base.size()) / count;
    for (int i = 0; i < count; ++i) {
        scene::Light light = base[std::size_t(i) % base.size()];
        light.position.z -= 0.5 * double(std::size_t(i) / base.size());
        light.color *= scale;
        lights.push_back(light);
    }
    return lights;
}

scene::Scene configScene(const scene::Scene& base, const Config& c) {
    scene::Scene s = base;
    for (auto& object : s.objects)
        object.material.specular.model = c.specular;
    if (c.lights >= 0) s.lights = deriveLights(base.lights, c.lights);
    return s;
}

// The configurations, one axis at a time around the default, each once with every sweep it
// belongs to.
struct Plan {
    std::vector<Config> configs;
    std::vector<std::vector<std::string>> sweeps;
    std::map<std::string, std::size_t> index;
    void add(const Config& c, const std::string& sweep) {
        auto [it, fresh] = index.try_emplace(configKey(c, true), configs.size());
        if (fresh) {
            configs.push_back(c);
            sweeps.emplace_back();
        }
        auto& list = sweeps[it->second];
        if (std::find(list.begin(), list.end(), sweep) == list.end()) list.push_back(sweep);
    }
};

Plan makePlan(const std::vector<Size>& sizes, const std::vector<Size>& scalingSizes,
              std::size_t sceneLights) {
    Plan plan;
    const Config base{.size = sizes.front()};
    for (const Size& size : sizes)
        for (const auto& encoding : allEncodings()) {
            Config c = base;
            c.output = encoding;
            c.size = size;
            plan.add(c, "encoding");
        }
    for (auto decode : {scene::TextureDecode::Hardware, scene::TextureDecode::Shader,
                        scene::TextureDecode::None}) {
        Config c = base;
        c.decode = decode;
        plan.add(c, "decode");
    }
    for (auto model : {scene::SpecularModel::BlinnPhong, scene::SpecularModel::Phong}) {
        Config c = base;
        c.specular = model;
        plan.add(c, "specular");
    }
    if (sceneLights > 0)
        for (int count : {1, 4, 16, 64}) {
            Config c = base;
            // The scene's own count is the default configuration, not a derived scene.
            c.lights = std::size_t(count) == sceneLights ? -1 : count;
            plan.add(c, "lights");
        }
    for (const Size& size : scalingSizes) {
        Config c = base;
        c.size = size;
        plan.add(c, "size");
    }
    // What specialization buys: the default configuration through the uber baseline, at every
    // size and light count, beside the specialized rows of the same settings.
    for (const Size& size : sizes)
        for (bool uber : {false, true}) {
            Config c = base;
            c.size = size;
            c.uber = uber;
            plan.add(c, "shader");
        }
    if (sceneLights > 0)
        for (int count : {1, 4, 16, 64}) {
            Config c = base;
            c.lights = std::size_t(count) == sceneLights ? -1 : count;
            c.uber = true;
            plan.add(c, "shader-lights");
        }
    return plan;
}

// The size the error is measured at: the configuration's, or one of the same shape with at most
// `maxPixels` pixels (the double-precision reference is too slow for every 1080p image).
Size errorSize(const Size& size, double maxPixels) {
    if (size.pixels() <= maxPixels) return size;
    const double f = std::sqrt(maxPixels / size.pixels());
    return {std::max(1, int(std::lround(size.width * f))),
            std::max(1, int(std::lround(size.height * f)))};
}

void markPareto(std::vector<Row>& rows) {
    // The front within one scene and size: times at different sizes are not comparable.
    for (Row& r : rows) {
        r.pareto = std::none_of(rows.begin(), rows.end(), [&](const Row& o) {
            if (&o == &r || o.scene != r.scene || !(o.config.size == r.config.size)) return false;
            const double ot = o.gpu.median, rt = r.gpu.median;
            const double oe = o.figures.codeMean, re = r.figures.codeMean;
            return ot <= rt && oe <= re &&
                   (ot < rt || oe < re || o.figures.codeMax < r.figures.codeMax);
        });
    }
}

// Least squares y = a + b·x; b is nullopt without two distinct x.
struct Fit {
    std::optional<double> slope;
    double intercept = 0, r2 = 0;
    std::size_t points = 0;
};

Fit fitLine(const std::vector<std::pair<double, double>>& xy) {
    Fit fit{.points = xy.size()};
    if (xy.size() < 2) return fit;
    double n = double(xy.size()), sx = 0, sy = 0;
    for (auto [x, y] : xy) {
        sx += x;
        sy += y;
    }
    const double mx = sx / n, my = sy / n;
    double sxx = 0, sxy = 0, syy = 0;
    for (auto [x, y] : xy) {
        sxx += (x - mx) * (x - mx);
        sxy += (x - mx) * (y - my);
        syy += (y - my) * (y - my);
    }
    if (sxx <= 0) return fit;
    fit.slope = sxy / sxx;
    fit.intercept = my - *fit.slope * mx;
    fit.r2 = syy > 0 ? (sxy * sxy) / (sxx * syy) : 1;
    return fit;
}

// A CSV or report number; a non-finite value would be a bug in the bench, never a field.
std::string number(double value, const char* format = "%.6g") {
    if (!std::isfinite(value)) throwIo("bench: a non-finite figure reached the results");
    char text[64];
    std::snprintf(text, sizeof text, format, value);
    return text;
}

std::string joinedSweeps(const std::vector<std::string>& sweeps) {
    std::string out;
    for (const auto& s : sweeps)
        out += (out.empty() ? "" : ";") + s;
    return out;
}

constexpr const char* kCsvHeader =
    "scene,sweeps,encoding,gamma,transfer,gamma_value,intermediate,texture_decode,specular,"
    "shader,lights,width,height,frames,gpu_median_ms,gpu_min_ms,gpu_max_ms,wall_median_ms,wall_min_"
    "ms,"
    "wall_max_ms,scene_median_ms,scene_min_ms,scene_max_ms,gamma_median_ms,gamma_min_ms,"
    "gamma_max_ms,error_width,error_height,code_max,code_mean,psnr_db,share_over_1_code,pareto";

std::string csv(const std::vector<Row>& rows) {
    std::string out = std::string(kCsvHeader) + "\n";
    for (const Row& r : rows) {
        const auto& o = r.config.output;
        const auto& f = r.figures;
        std::vector<std::string> fields = {r.scene,
                                           joinedSweeps(r.sweeps),
                                           encodingLabel(o),
                                           std::string(scene::name(o.gamma)),
                                           std::string(scene::name(o.transfer)),
                                           number(o.gammaValue),
                                           std::string(scene::name(o.intermediate)),
                                           std::string(scene::name(r.config.decode)),
                                           std::string(scene::name(r.config.specular)),
                                           std::string(r.config.uber ? "uber" : "specialized"),
                                           std::to_string(r.lightCount),
                                           std::to_string(r.config.size.width),
                                           std::to_string(r.config.size.height),
                                           std::to_string(r.frames)};
        for (const FrameStats& s : {r.gpu, r.wall, r.scenePass})
            for (double v : {s.median, s.min, s.max})
                fields.push_back(number(v));
        for (int i = 0; i < 3; ++i) // a frame without a gamma pass leaves its fields empty
            fields.push_back(r.gammaPass ? number(i == 0   ? r.gammaPass->median
                                                  : i == 1 ? r.gammaPass->min
                                                           : r.gammaPass->max)
                                         : "");
        for (std::string v : {std::to_string(r.errorSize.width), std::to_string(r.errorSize.height),
                              std::to_string(f.codeMax), number(f.codeMean), number(f.psnr),
                              number(f.shareOverOneCode), std::string(r.pareto ? "yes" : "no")})
            fields.push_back(v);
        std::string line;
        for (const auto& field : fields)
            line += (line.empty() ? "" : ",") + field;
        out += line + "\n";
    }
    return out;
}

// What the report says of the machine: the device's own properties and driver.
std::string deviceDescription(const vk::Context& context) {
    const auto chain =
        context.physicalDevice.getProperties2<::vk::PhysicalDeviceProperties2,
                                              ::vk::PhysicalDeviceDriverProperties>();
    const auto& p = chain.get<::vk::PhysicalDeviceProperties2>().properties;
    const auto& d = chain.get<::vk::PhysicalDeviceDriverProperties>();
    const std::uint32_t v = p.apiVersion;
    return std::string(p.deviceName.data()) + " (" + ::vk::to_string(p.deviceType) + "), driver " +
           std::string(d.driverName.data()) + " " + std::string(d.driverInfo.data()) + ", Vulkan " +
           std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) +
           "." + std::to_string(VK_API_VERSION_PATCH(v)) + ", timestamp period " +
           number(p.limits.timestampPeriod) + " ns";
}

std::string loadAverage() {
    std::ifstream file("/proc/loadavg");
    std::string one, five, fifteen;
    if (!(file >> one >> five >> fifteen)) return "unknown";
    return one + " / " + five + " / " + fifteen + " (1, 5, 15 min)";
}

struct Yardstick {
    Size size;
    FrameStats copy, copyWall;
};

struct ReportInputs {
    std::string device, loadBefore, loadAfter;
    std::vector<std::string> scenes;
    int frames = 0;
    bool quick = false;
    double errorPixels = 0;
    std::vector<Yardstick> yardsticks;
    bool plotted = false;
};

std::string msCell(const FrameStats& s) {
    return number(s.median, "%.3f") + " [" + number(s.min, "%.3f") + "–" + number(s.max, "%.3f") +
           "]";
}

std::string fitLines(const std::vector<Row>& rows, const std::string& sceneName) {
    std::vector<std::pair<double, double>> perPixel, perLightPixel, uberPerLightPixel;
    for (const Row& r : rows) {
        if (r.scene != sceneName) continue;
        const auto has = [&](const char* s) {
            return std::find(r.sweeps.begin(), r.sweeps.end(), s) != r.sweeps.end();
        };
        if (has("size")) perPixel.emplace_back(r.config.size.pixels(), r.gpu.median);
        if (has("lights"))
            perLightPixel.emplace_back(r.config.size.pixels() * r.lightCount, r.gpu.median);
        if (has("shader-lights"))
            uberPerLightPixel.emplace_back(r.config.size.pixels() * r.lightCount, r.gpu.median);
    }
    auto line = [](const char* what, const char* unit, const Fit& fit) {
        if (!fit.slope) return std::string("- ") + what + ": not enough distinct points to fit\n";
        return std::string("- ") + what + ": **" + number(*fit.slope * 1e6, "%.4g") + " ns " +
               unit + "** " + (fit.intercept < 0 ? "− " : "+ ") +
               number(std::abs(fit.intercept), "%.4g") + " ms fixed (least squares over " +
               std::to_string(fit.points) + " points, R² " + number(fit.r2, "%.4f") + ")\n";
    };
    return line("GPU time against pixel count (the size sweep)", "per pixel", fitLine(perPixel)) +
           line("GPU time against light count × pixels (the lights sweep)", "per light-pixel",
                fitLine(perLightPixel)) +
           line("The same for the uber baseline (the shader-lights sweep)", "per light-pixel",
                fitLine(uberPerLightPixel));
}

std::string report(const std::vector<Row>& rows, const ReportInputs& in) {
    std::ostringstream md;
    md << "# halfway bench\n\n";
    md << "- Device: " << in.device << "\n";
    md << "- Load average of the machine before / after the run: " << in.loadBefore << "; "
       << in.loadAfter
       << ". On a CPU driver (lavapipe) the \"GPU\" is the host's cores, so other work on the "
          "machine inflates and spreads the times.\n";
    md << "- Frames per configuration: " << in.frames
       << " after one warm-up frame; times are median [min–max] in ms. GPU time is from "
          "timestamps (first to last pass, no readback); wall time is submit to fence."
       << (in.quick ? " **--quick run: few frames and small sizes, a smoke test, not a measure.**"
                    : "")
       << "\n";
    md << "- Error against the double-precision CPU reference (display codes, PSNR capped at "
          "100 dB, share of pixels off by more than one code), measured at the configuration's "
          "size up to "
       << number(in.errorPixels, "%.0f")
       << " pixels and above that at a reduced size of the same shape (the error_width × "
          "error_height columns): the reference is too slow for every full-size image. Edge "
          "pixels are left out as `halfway compare` does, mipmaps are off on both sides. Each "
          "configuration is compared with the reference of its own settings, so the error is "
          "how exactly it computes what it means to (`off` and `power` are exact to their own "
          "curves), not how far it is from a gamma-correct image.\n";
    md << "- Default configuration: gamma srgb, texture decode hardware, blinn-phong, the scene's "
          "own lights, the first size; the scene file's output block is overridden. Each sweep "
          "changes one axis: **encoding** (every output encoding, at every size), **decode**, "
          "**specular**, **lights** (1, 4, 16, 64: the scene's lights replicated, each replica "
          "0.5 further along −z, colours scaled so the total light is the scene's), **size** "
          "(the scaling sweep), **shader** (the default configuration through `--shader uber`, the "
          "runtime-switched baseline, beside the specialized one, at every size) and "
          "**shader-lights** (the uber baseline at 1, 4, 16, 64 lights). A row in several sweeps "
          "is one measurement.\n\n";

    md << "## Results\n\n★ marks the Pareto front of GPU median time against mean code error "
          "(ties broken by max code error) within one scene and size.\n\n";
    md << "| sweeps | scene | encoding | decode | specular | shader | lights | size | GPU ms | "
          "scene pass "
          "ms | gamma pass ms | wall ms | error at | max code | mean code | PSNR dB | > 1 code | "
          "front |\n";
    md << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Row& r : rows) {
        const auto& f = r.figures;
        md << "| " << joinedSweeps(r.sweeps) << " | " << r.scene << " | "
           << encodingLabel(r.config.output) << " | " << scene::name(r.config.decode) << " | "
           << scene::name(r.config.specular) << " | " << (r.config.uber ? "uber" : "specialized")
           << " | " << r.lightCount << " | " << r.config.size.text() << " | " << msCell(r.gpu)
           << " | " << msCell(r.scenePass) << " | " << (r.gammaPass ? msCell(*r.gammaPass) : "–")
           << " | " << msCell(r.wall) << " | " << r.errorSize.text() << " | " << f.codeMax << " | "
           << number(f.codeMean, "%.4f") << " | " << number(f.psnr, "%.2f") << " | "
           << number(100 * f.shareOverOneCode, "%.3f") << "% | " << (r.pareto ? "★" : "") << " |\n";
    }

    md << "\n## Pareto front\n\n";
    for (const Row& r : rows)
        if (r.pareto)
            md << "- " << r.scene << " " << r.config.size.text() << ": "
               << encodingLabel(r.config.output) << ", decode " << scene::name(r.config.decode)
               << ", " << scene::name(r.config.specular) << ", " << r.lightCount << " lights — "
               << number(r.gpu.median, "%.3f") << " ms, mean code error "
               << number(r.figures.codeMean, "%.4f") << ", max " << r.figures.codeMax << "\n";

    md << "\n## Yardstick: the gamma pass against a plain copy\n\n"
          "`shaders/bench_copy.comp` moves the gamma pass's bytes (8 B read, 4 B written per "
          "pixel; storage buffers, four pixels an invocation, 1024-wide groups) and does "
          "nothing else. The ratio is the gamma pass's median over the copy's: how far the pass "
          "is from what its memory traffic alone costs. The copy's wall time (submit to fence, "
          "recording included) is given too: on lavapipe the timestamps do not wait for a "
          "compute dispatch to finish (a 1080p copy reads about 0.1 ms by timestamps, 7 ms "
          "submit to fence), so there the timestamp ratio overstates the gap and the compute "
          "pass's timestamps deserve the same doubt.\n\n";
    md << "| scene | size | gamma pass (rgba16f intermediate) | gamma pass ms | copy ms | ratio "
          "| copy wall ms |\n|---|---|---|---|---|---|---|\n";
    for (const Yardstick& y : in.yardsticks)
        for (const Row& r : rows)
            if (r.gammaPass && r.config.size == y.size &&
                r.config.output.intermediate == scene::Intermediate::Rgba16f &&
                r.config.decode == scene::TextureDecode::Hardware && r.config.lights < 0 &&
                r.config.specular == scene::SpecularModel::BlinnPhong)
                md << "| " << r.scene << " | " << y.size.text() << " | "
                   << encodingLabel(r.config.output) << " | " << msCell(*r.gammaPass) << " | "
                   << msCell(y.copy) << " | "
                   << number(r.gammaPass->median / std::max(y.copy.median, 1e-9), "%.2f") << " | "
                   << msCell(y.copyWall) << " |\n";

    md << "\n## Scaling\n\n";
    for (const auto& name : in.scenes)
        md << "### " << name << "\n\n" << fitLines(rows, name) << "\n";

    md << "## Plot\n\n"
       << (in.plotted ? "![GPU time against error](speed_vs_error.png)\n"
                      : "speed_vs_error.png was not drawn (see the warning on stderr).\n");
    return md.str();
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
    const std::vector<Size> sizes = parseSizes(!args.sizes.empty() ? args.sizes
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

    ReportInputs in{.loadBefore = loadAverage(),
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

    std::vector<Row> rows;
    for (const auto& [name, base] : scenes) {
        in.scenes.push_back(name);
        const Plan plan = makePlan(sizes, scalingSizes, base.lights.size());
        std::map<std::string, std::pair<Size, reference::ErrorFigures>> errors; // by config
        for (std::size_t i = 0; i < plan.configs.size(); ++i) {
            Row row{.scene = name, .sweeps = plan.sweeps[i], .config = plan.configs[i]};
            Config& c = row.config;
            c.output.textureDecode = c.decode;
            const scene::Scene s = configScene(base, c);
            row.lightCount = int(s.lights.size());
            row.frames = frames;
            {
                render::Renderer renderer(context, s,
                                          {.width = c.size.width,
                                           .height = c.size.height,
                                           .output = c.output,
                                           .uber = c.uber});
                const render::FrameTimes times = renderer.render(frames).times;
                row.gpu = frameStats(times.gpu);
                row.wall = frameStats(times.wall);
                row.scenePass = frameStats(times.scene);
                if (!times.gamma.empty()) row.gammaPass = frameStats(times.gamma);
            }
            row.errorSize = errorSize(c.size, errorPixels);
            const std::string key = configKey(c, false) + "|" + row.errorSize.text();
            auto cached = errors.find(key);
            if (cached == errors.end()) {
                const Comparison comparison = compareWithReference(
                    context, s, c.output, row.errorSize.width, row.errorSize.height, {}, c.uber);
                cached = errors.emplace(key, std::pair{row.errorSize, comparison.figures}).first;
            }
            row.figures = cached->second.second;
            std::fprintf(stderr,
                         "halfway: bench [%zu/%zu] %s %s, decode %s, %s, %d lights, %s: GPU %.3f "
                         "ms, wall %.3f ms, mean code error %.4f (max %d)\n",
                         i + 1, plan.configs.size(), name.c_str(), encodingLabel(c.output).c_str(),
                         std::string(scene::name(c.decode)).c_str(),
                         std::string(scene::name(c.specular)).c_str(), row.lightCount,
                         c.size.text().c_str(), row.gpu.median, row.wall.median,
                         row.figures.codeMean, row.figures.codeMax);
            rows.push_back(std::move(row));
        }
    }
    for (const Size& size : sizes) {
        const CopyTimes copy = timeBenchCopy(context, std::uint32_t(size.pixels()), frames);
        in.yardsticks.push_back({size, frameStats(copy.gpu), frameStats(copy.wall)});
        std::fprintf(stderr, "halfway: bench yardstick copy %s: GPU %.3f ms, wall %.3f ms\n",
                     size.text().c_str(), in.yardsticks.back().copy.median,
                     in.yardsticks.back().copyWall.median);
    }
    markPareto(rows);
    in.loadAfter = loadAverage();

    image::writeFile(csvFile, csv(rows));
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
    image::writeFile(reportFile, report(rows, in));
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
