// `halfway compare`: one scene on the device and with the CPU reference; prints the error
// figures, optionally writes them as JSON and a heat map, and exits 4 over the tolerances.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include <nlohmann/json.hpp>

#include "app/cli_options.h"
#include "app/commands.h"
#include "app/comparison.h"
#include "app/output_paths.h"
#include "app/render_memory.h"
#include "base/error.h"
#include "image/image.h"

namespace halfway::app {
namespace {

struct CompareArgs {
    std::string scene;
    RenderOptions options;
    std::string report, diff;
    reference::Tolerances tolerances;
};

void checkTolerance(const char* option, double value) {
    if (!(std::isfinite(value) && value >= 0))
        throwInput(std::string(option) + ": must be a finite number >= 0");
}

void print(const Comparison& c, const CompareArgs& args, const Prepared& p, bool within) {
    const reference::ErrorFigures& f = c.figures;
    const reference::Tolerances& t = args.tolerances;
    std::printf("scene %s, %d×%d, gamma %s\n", args.scene.c_str(), p.width, p.height,
                std::string(scene::name(p.output.gamma)).c_str());
    if (f.codesOnly)
        std::printf("linear radiance: not compared (your shader's output is compared as display "
                    "codes)\n");
    else
        std::printf("linear radiance, relative error (R G B): max %.3g %.3g %.3g, 99.9th "
                    "percentile %.3g %.3g %.3g\n",
                    f.relativeMax[0], f.relativeMax[1], f.relativeMax[2], f.relativeP999[0],
                    f.relativeP999[1], f.relativeP999[2]);
    std::printf("display codes: max error %d, mean %.4f, off by more than one: %.4f%%\n", f.codeMax,
                f.codeMean, 100 * f.shareOverOneCode);
    std::printf("PSNR %.2f dB, non-finite values %lld, worst pixel (%d, %d)\n", f.psnr,
                static_cast<long long>(f.nonFinite), f.worstX, f.worstY);
    std::printf("pixels compared %lld, excluded (edges) %lld\n", static_cast<long long>(f.compared),
                static_cast<long long>(f.excluded));
    if (f.nonFinitePixels) std::printf("%s\n", reference::describeNonFinite(f).c_str());
    if (c.decode)
        std::printf("device sRGB texture decode vs the exact curve (codes 1..255): absolute max "
                    "%.3g, relative max %.3g (code %d)\n",
                    c.decode->absoluteMax, c.decode->relativeMax, c.decode->worstCode);
    std::printf("%s the tolerances (relative p99.9 %g, max %g, codes %d)\n",
                within ? "within" : "OVER", t.relativeP999, t.relativeMax, t.codeMax);
}

nlohmann::json report(const Comparison& c, const CompareArgs& args, const Prepared& p,
                      const vk::Context& context, bool within) {
    const reference::Tolerances& t = args.tolerances;
    nlohmann::json json = nlohmann::json::parse(c.figures.json());
    json["scene"] = args.scene;
    json["width"] = p.width;
    json["height"] = p.height;
    json["device"] = std::string(context.properties.deviceName.data());
    json["gamma"] = std::string(scene::name(p.output.gamma));
    json["transfer"] = std::string(scene::name(p.output.transfer));
    json["texture_decode"] = std::string(scene::name(p.output.textureDecode));
    json["tolerances"] = {{"relative_p999", t.relativeP999},
                          {"relative_max", t.relativeMax},
                          {"relative_floor", t.relativeFloor},
                          {"code_max", t.codeMax}};
    json["within"] = within;
    json["texture_decode_error"] =
        c.decode ? nlohmann::json::parse(c.decode->json()) : nlohmann::json(nullptr);
    return json;
}

int runCompare(const CompareArgs& args) {
    checkTolerance("--tolerance-p999", args.tolerances.relativeP999);
    checkTolerance("--tolerance-max", args.tolerances.relativeMax);
    if (args.tolerances.codeMax < 0) throwInput("--tolerance-codes: must be at least 0");
    std::vector<NamedFile> outputs;
    if (!args.report.empty()) outputs.push_back({"--report", args.report});
    if (!args.diff.empty()) {
        checkExtension("--diff", args.diff, {".png"});
        outputs.push_back({"--diff", args.diff});
    }
    Prepared prepared = prepare(args.scene, args.options);
    checkOutputs(sceneInputs(prepared.scene), outputs);
    vk::Context context = openDevice(args.options, prepared);
    // The reference holds at least its radiance in double and its edge data, 38 bytes a pixel.
    checkRenderMemory(prepared.width, prepared.height,
                      {.display = true, .linear = true, .referenceBytes = 38});
    Comparison c = compareWithReference(context, prepared.scene, prepared.output, prepared.width,
                                        prepared.height, args.tolerances, prepared.shader, nullptr,
                                        prepared.file);
    const bool within = c.figures.within(args.tolerances);
    print(c, args, prepared, within);
    if (!args.report.empty())
        image::writeFile(args.report,
                         report(c, args, prepared, context, within)
                                 .dump(2, ' ', false, nlohmann::json::error_handler_t::replace) +
                             "\n");
    if (!args.diff.empty())
        image::writePng(args.diff, reference::errorMap(c.reference, c.referenceDisplay,
                                                       c.device.display, &prepared.output));
    // A validation message makes the whole run suspect: it outranks the figures.
    if (int code = validationExit(context); code != 0) return code;
    return within ? 0 : int(ExitCode::OverTolerance);
}

} // namespace

void addCompareCommand(CLI::App& app, Action& action) {
    auto args = std::make_shared<CompareArgs>();
    CLI::App* command =
        app.add_subcommand("compare", "Render one scene on the device and with the CPU "
                                      "reference, and print the error");
    command->add_option("scene", args->scene, "Scene file (JSON)")->required();
    addRenderOptions(*command, args->options);
    addShaderOptions(*command, args->options);
    command->add_option("--report", args->report, "Write the error figures as JSON");
    command->add_option(
        "--diff", args->diff,
        "Write the display-code error as a PNG heat map, FILE.png (black 0, magenta 1, "
        "orange 2, white more; edge pixels grey)");
    command->add_option("--tolerance-p999", args->tolerances.relativeP999,
                        "Relative radiance error allowed at the 99.9th percentile [2e-3]");
    command->add_option("--tolerance-max", args->tolerances.relativeMax,
                        "Relative radiance error allowed at worst [2e-2]");
    command->add_option("--tolerance-codes", args->tolerances.codeMax,
                        "Display-code error allowed [1]");
    command->callback([args, &action] { action = [args] { return runCompare(*args); }; });
}

} // namespace halfway::app
