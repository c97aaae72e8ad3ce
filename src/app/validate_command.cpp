// `halfway validate [PATH ...]`: the command line and the report of validate/'s checks —
// spirv-val for Vulkan 1.3 and each module's interface, --variants' sweep on the device — and
// --optimize's check that `spirv-opt -O` changes no rendered image.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "app/cli_options.h"
#include "app/commands.h"
#include "app/data_dir.h"
#include "base/error.h"
#include "base/text.h"
#include "render/pipeline_interface.h"
#include "render/renderer.h"
#include "render/shader_names.h"
#include "shader/reflect.h"
#include "validate/module_check.h"
#include "validate/variant_sweep.h"
#include "vk/shader_module.h"

namespace halfway::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using validate::ModuleReport;
using validate::Status;

struct ValidateArgs {
    std::vector<std::string> paths;
    std::string interface; // "halfway", "none"; empty: halfway's for its own modules only
    bool variants = false;
    bool allLightCounts = false;
    bool pairwise = false;
    std::size_t strength = 0; // 0: every combination
    bool optimize = false;
    bool json = false;
    std::string sceneDir = sceneDirectory().string();
    std::vector<std::string> fragments, vertices; // GLSL of a stage whatever the extension
    bool names = false;
};

// One whole line, flushed at once: with stdout and stderr in one log, lines never interleave.
void printLine(std::FILE* stream, const std::string& line) {
    const std::string whole = line + "\n";
    std::fputs(whole.c_str(), stream);
    std::fflush(stream);
}

// "capability 4473 is unknown to SPIRV-Tools v2023.1: not checked".
std::string describeUnknown(const std::vector<std::string>& unknown) {
    std::string items;
    for (std::size_t i = 0; i < unknown.size(); ++i)
        items += (i == 0 ? "" : i + 1 == unknown.size() ? " and " : ", ") + unknown[i];
    return items + (unknown.size() == 1 ? " is" : " are") + " unknown to SPIRV-Tools " +
           shader::toolsVersion() + ": not checked";
}

std::string statusName(Status status) {
    switch (status) {
    case Status::Ok:
        return "ok";
    case Status::NotChecked:
        return "not checked";
    case Status::Invalid:
        break;
    }
    return "invalid";
}

// A specialization constant's default as its type reads it.
nlohmann::json defaultValue(const shader::SpecConstant& c) {
    switch (c.type) {
    case shader::Scalar::Bool:
        return c.defaultBits != 0;
    case shader::Scalar::Int:
        return std::int32_t(c.defaultBits);
    case shader::Scalar::Float: {
        float value = 0;
        std::memcpy(&value, &c.defaultBits, sizeof value);
        return value;
    }
    case shader::Scalar::UInt:
    case shader::Scalar::Other:
        break;
    }
    return c.defaultBits;
}

std::vector<std::string> stagesOf(const shader::Interface& interface) {
    std::vector<std::string> stages;
    for (const auto& e : interface.entryPoints)
        if (std::find(stages.begin(), stages.end(), toString(e.stage)) == stages.end())
            stages.push_back(toString(e.stage));
    return stages;
}

// The module's interface as JSON fields: stages, entry points, descriptor bindings, the
// push-constant block's size and the specialization constants with their defaults.
void addInterface(nlohmann::json& out, const shader::Interface& interface) {
    out["stages"] = stagesOf(interface);
    out["entry_points"] = nlohmann::json::array();
    for (const auto& e : interface.entryPoints)
        out["entry_points"].push_back({{"name", e.name}, {"stage", toString(e.stage)}});
    out["bindings"] = nlohmann::json::array();
    for (const auto& b : interface.bindings)
        out["bindings"].push_back(
            {{"set", b.set}, {"binding", b.binding}, {"type", toString(b.type)}});
    out["push_constant_bytes"] = interface.pushConstantSize;
    out["spec_constants"] = nlohmann::json::array();
    for (const auto& c : interface.specConstants)
        out["spec_constants"].push_back(
            {{"id", c.id}, {"type", typeName(c.type, 1)}, {"default", defaultValue(c)}});
}

// The same as one indented line: "  entry points: main (fragment); descriptor bindings: set 0
// binding 0 uniform buffer; push constants: 12 bytes; specialization constants: 0 int = 2".
std::string describeInterface(const shader::Interface& interface) {
    auto list = [](const std::vector<std::string>& items) {
        std::string out;
        for (const auto& item : items)
            out += (out.empty() ? "" : ", ") + item;
        return out.empty() ? std::string("none") : out;
    };
    std::vector<std::string> entries, bindings, constants;
    for (const auto& e : interface.entryPoints)
        entries.push_back(e.name + " (" + toString(e.stage) + ")");
    for (const auto& b : interface.bindings)
        bindings.push_back("set " + std::to_string(b.set) + " binding " +
                           std::to_string(b.binding) + " " + toString(b.type));
    for (const auto& c : interface.specConstants)
        constants.push_back(std::to_string(c.id) + " " + typeName(c.type, 1) + " = " +
                            defaultValue(c).dump());
    return "  entry points: " + list(entries) + "; descriptor bindings: " + list(bindings) +
           "; push constants: " +
           (interface.pushConstantSize ? std::to_string(interface.pushConstantSize) + " bytes"
                                       : std::string("none")) +
           "; specialization constants: " + list(constants);
}

struct Report {
    std::vector<ModuleReport> modules;
    nlohmann::json variants = nlohmann::json::array();
    nlohmann::json covered = nlohmann::json::object();
    nlohmann::json coupled = nlohmann::json::object();
    nlohmann::json optimized = nlohmann::json::array();
    int failures = 0;
};

double millisecondsSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::string milliseconds(double ms) {
    return std::to_string(std::llround(ms)) + " ms";
}

// The sweep's plan and each variant into the report, and each variant as a line as it runs
// (the full sweep takes minutes).
void runVariants(const ValidateArgs& args, Report& report) {
    vk::Context context = openDevice(std::string(), {}); // the probe draws 1×1
    const validate::Coverage coverage{.strength = args.pairwise ? 2 : args.strength,
                                      .coupled = !args.pairwise,
                                      .allLightCounts = args.allLightCounts};
    validate::SweepListener listener{
        .planned =
            [&](const std::string& module, const validate::SweepPlan& plan) {
                nlohmann::json covered = nlohmann::json::object();
                for (const auto& axis : plan.axes)
                    covered[axis.name] = axis.values;
                report.covered[module] = covered;
                if (!plan.coupled.empty()) report.coupled[module] = plan.coupled;
            },
        .ran =
            [&](const validate::VariantResult& v) {
                nlohmann::json constants = nlohmann::json::object();
                for (const auto& [name, value] : v.constants)
                    constants[name] = value;
                if (!v.problems.empty()) ++report.failures;
                report.variants.push_back({{"module", v.module},
                                           {"constants", constants},
                                           {"ok", v.problems.empty()},
                                           {"same_module_as_earlier", v.sameAsEarlier},
                                           {"problems", v.problems},
                                           {"ms", v.ms}});
                if (args.json) return;
                std::string line = v.module + " variant";
                for (const auto& [name, value] : constants.items())
                    line += " " + name + "=" + value.dump();
                if (v.problems.empty())
                    printLine(stdout,
                              line + ": OK (" + milliseconds(v.ms) +
                                  (v.sameAsEarlier ? ", same module as an earlier variant)" : ")"));
                else
                    printLine(stderr, "halfway: " + line + ": " + joined(v.problems));
            }};
    validate::sweepVariants(context, report.modules, coverage, listener);
}

// A module set by name ("forward.frag"): halfway's own, with the given modules over them.
using ModuleSet = std::map<std::string, shader::Words>;

// Renders `scene` at 320×180 with `modules`; the display codes and the wall time.
std::pair<image::Image8, double> renderWith(const ModuleSet& modules, const fs::path& scene) {
    RenderOptions options{.width = 320, .height = 180};
    Prepared prepared = prepare(scene.string(), options);
    vk::Context context = openDevice(options, prepared);
    auto start = Clock::now();
    render::RenderSettings settings{.width = prepared.width,
                                    .height = prepared.height,
                                    .output = prepared.output,
                                    .readDisplay = true};
    render::Renderer renderer(context, prepared.scene, settings,
                              [&modules](const std::string& name) {
                                  auto found = modules.find(name);
                                  if (found == modules.end())
                                      throwIo("validate --optimize: no module " + name);
                                  return found->second;
                              });
    image::Image8 display = renderer.render(1).display;
    double ms = millisecondsSince(start);
    if (validationExit(context) != 0)
        throwIo(scene.string() + ": the validation layer reported messages");
    return {std::move(display), ms};
}

void runOptimize(const ValidateArgs& args, Report& report) {
    // Both module sets in memory, so the baseline is exactly the input modules; modules
    // halfway needs that were not given are its own.
    ModuleSet plain, optimized;
    for (const std::string& name : vk::moduleNames()) {
        plain[name] = vk::loadModule(name);
        optimized[name] = plain[name];
    }
    for (auto& m : report.modules) {
        if (!m.ok()) continue;
        const std::string& file = m.fileName;
        auto start = Clock::now();
        shader::Words words = shader::optimize(m.words, file);
        std::string invalid = shader::validate(words);
        nlohmann::json entry = {{"module", file},
                                {"words_before", m.words.size()},
                                {"words_after", words.size()},
                                {"ms", millisecondsSince(start)},
                                {"ok", invalid.empty()}};
        if (!invalid.empty()) {
            entry["problem"] = "invalid after spirv-opt -O: " + invalid;
            m.problems.push_back(entry["problem"]);
        }
        report.optimized.push_back(entry);
        if (!m.slot) continue;       // not one of halfway's modules: checked, not rendered with
        plain[m.slotName] = m.words; // NAME.spv is module NAME
        optimized[m.slotName] = std::move(words);
    }
    for (const char* name : {"advanced_lighting.json", "gamma_correction.json"}) {
        fs::path scene = fs::path(args.sceneDir) / name;
        auto [before, plainMs] = renderWith(plain, scene);
        auto [after, optimizedMs] = renderWith(optimized, scene);
        int maxDiff = 0, differing = 0;
        for (std::size_t i = 0; i < before.rgba.size(); ++i) {
            int d = std::abs(int(before.rgba[i]) - int(after.rgba[i]));
            maxDiff = std::max(maxDiff, d);
            differing += d != 0;
        }
        bool ok = maxDiff <= 1;
        if (!ok) ++report.failures;
        report.optimized.push_back({{"scene", name},
                                    {"max_code_difference", maxDiff},
                                    {"differing_channels", differing},
                                    {"ms_unoptimized", plainMs},
                                    {"ms_optimized", optimizedMs},
                                    {"ok", ok}});
        if (!args.json)
            printLine(stdout,
                      std::string("optimized ") + name + " at 320x180: max difference " +
                          std::to_string(maxDiff) + (maxDiff == 1 ? " code (" : " codes (") +
                          std::to_string(differing) + " channels differ), " +
                          milliseconds(plainMs) + " unoptimized, " + milliseconds(optimizedMs) +
                          " optimized" + (ok ? "" : " -- over 1 code"));
    }
}

// The interface line of an OK module: what it was compared with, or why it was not.
std::string interfaceVerdict(const ModuleReport& m) {
    if (m.glsl) return "uses only names halfway feeds (halfway shader-names)";
    if (m.slot) return "matches halfway's " + m.slotName;
    if (!render::findSlot(m.slotName)) return "not checked: no module slot named " + m.slotName;
    return "not compared with halfway's " + m.slotName + " without --interface halfway";
}

int runValidate(const ValidateArgs& args) {
    // halfway's own modules (none named: the built-in ones or $HALFWAY_SPIRV_DIR's) are
    // compared with its slots; files named on the command line only when asked.
    if (args.names && args.paths.empty() && args.fragments.empty() && args.vertices.empty()) {
        std::fputs(render::namesTable().c_str(), stdout);
        return 0;
    }
    const bool own = args.paths.empty() && args.fragments.empty() && args.vertices.empty();
    const validate::InterfaceCheck check =
        args.interface == "halfway" || (args.interface.empty() && own)
            ? validate::InterfaceCheck::Halfway
            : validate::InterfaceCheck::None;
    Report report;
    const auto spirvDir = own ? vk::spirvOverride() : std::nullopt;
    std::vector<fs::path> files;
    if (!own)
        files = validate::inputs(args.paths);
    else if (spirvDir)
        files = validate::modulesIn(*spirvDir, false); // halfway loads its top level only
    const std::vector<fs::path> includes = {shaderDirectory()};
    for (const fs::path& file : files)
        report.modules.push_back(validate::isGlsl(file)
                                     ? validate::checkGlsl(file, shader::stageOf(file), includes)
                                     : validate::checkModule(file, check));
    for (const auto& [list, stage] : {std::pair{&args.fragments, shader::GlslStage::Fragment},
                                      std::pair{&args.vertices, shader::GlslStage::Vertex}})
        for (const std::string& file : *list)
            report.modules.push_back(validate::checkGlsl(file, stage, includes));
    if (own && !spirvDir)
        for (const std::string& name : vk::moduleNames())
            report.modules.push_back(validate::checkBuiltin(name, vk::loadModule(name), check));
    if (args.variants) runVariants(args, report);
    if (args.optimize) runOptimize(args, report);

    int bad = 0, notChecked = 0;
    nlohmann::json modules = nlohmann::json::array();
    for (const auto& m : report.modules) {
        const Status status = m.status();
        bad += status == Status::Invalid;
        notChecked += status == Status::NotChecked;
        nlohmann::json entry = {{"path", m.path.string()},
                                {"builtin", m.builtin},
                                {"slot", m.slot ? nlohmann::json(m.slotName) : nlohmann::json()},
                                {"status", statusName(status)},
                                {"ok", status == Status::Ok},
                                {"unknown", m.unknown},
                                {"problems", m.problems}};
        if (m.interface) addInterface(entry, *m.interface);
        modules.push_back(entry);
        if (args.json) continue;
        std::vector<std::string> problems = m.problems;
        if (!m.unknown.empty()) problems.push_back(describeUnknown(m.unknown));
        if (status == Status::Ok)
            printLine(stdout, m.path.string() + ": OK (valid for Vulkan 1.3; interface " +
                                  interfaceVerdict(m) + ")");
        else if (m.glsl)
            for (const std::string& problem : problems)
                printLine(stderr, "halfway: " + problem);
        else
            printLine(stderr, "halfway: " + m.path.string() + ": " + joined(problems));
        if (m.interface) printLine(stdout, describeInterface(*m.interface));
    }
    int variantFailures = 0;
    for (const auto& v : report.variants)
        variantFailures += !v["ok"].get<bool>();
    bool ok = bad == 0 && notChecked == 0 && report.failures == 0;
    std::string summary = "validate: " + std::to_string(report.modules.size()) + " module" +
                          (report.modules.size() == 1 ? "" : "s") + ", " +
                          std::to_string(report.modules.size() - bad - notChecked) + " OK, " +
                          (notChecked ? std::to_string(notChecked) + " not checked (SPIRV-Tools " +
                                            shader::toolsVersion() + "), "
                                      : std::string()) +
                          std::to_string(bad) + " failed";
    const std::size_t strength = args.pairwise ? 2 : args.strength;
    if (args.variants)
        summary += "; " + std::to_string(report.variants.size()) + " variants" +
                   (strength ? " (strength " + std::to_string(strength) +
                                   (report.coupled.empty()
                                        ? std::string()
                                        : ", every combination of " + report.coupled.dump()) +
                                   ")"
                             : std::string()) +
                   ", " + std::to_string(variantFailures) +
                   " failed (covered: " + report.covered.dump() + ")";
    // Exit 2 when something is invalid; else 5 when a module could not be checked.
    const ExitCode exit = ok                               ? ExitCode::Ok
                          : bad > 0 || report.failures > 0 ? ExitCode::BadInput
                                                           : ExitCode::NotChecked;
    if (args.json) {
        nlohmann::json out = {{"modules", modules},
                              {"ok", ok},
                              {"exit_code", int(exit)},
                              {"spirv_tools", shader::toolsVersion()},
                              {"summary", summary}};
        if (args.variants) {
            out["variants"] = report.variants, out["covered"] = report.covered;
            out["strength"] = strength ? nlohmann::json(strength) : nlohmann::json();
            out["coupled"] = report.coupled;
        }
        if (args.optimize) out["optimize"] = report.optimized;
        printLine(stdout, out.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
    } else {
        printLine(stdout, summary);
    }
    return int(exit);
}

} // namespace

void addValidateCommand(CLI::App& app, Action& action) {
    auto args = std::make_shared<ValidateArgs>();
    CLI::App* command = app.add_subcommand(
        "validate", "Validate SPIR-V modules and their interface (default: halfway's own)");
    command->add_option("paths", args->paths,
                        ".spv files or folders of them (searched in full), or GLSL files (.vert "
                        ".vs .frag .fs .comp), compiled and checked against halfway's names");
    command->add_option("--fragment", args->fragments,
                        "A GLSL fragment shader, whatever its extension");
    command->add_option("--vertex", args->vertices, "A GLSL vertex shader, whatever its extension");
    command->add_flag("--names", args->names,
                      "Print the names halfway feeds a shader by (as `halfway shader-names`)");
    command
        ->add_option("--interface", args->interface,
                     "halfway: compare each module with halfway's module of its name "
                     "(forward.frag.spv: forward.frag); none: do not. Default: halfway for "
                     "halfway's own modules, none for the PATHs")
        ->check(CLI::IsMember({"halfway", "none"}));
    CLI::Option* variants = command->add_flag(
        "--variants", args->variants,
        "Also specialize, validate, build and run every variant halfway can select");
    command->add_flag("--all-light-counts", args->allLightCounts,
                      "With --variants: every light count 0..64, not only 0, 1, 2, 4, 16, 64");
    CLI::Option* pairwise =
        command->add_flag("--pairwise", args->pairwise,
                          "With --variants: only enough combinations that every pair of values of "
                          "two constants occurs (a quick check; all combinations by default)");
    command
        ->add_option("--strength", args->strength,
                     "With --variants: only enough combinations that every N values of N "
                     "constants occur together, and every combination of the constants that "
                     "share arithmetic (forward.frag's specular model, integer exponent, "
                     "attenuation and light count); 3 is the test suite's sweep")
        ->check(CLI::Range(1, 64))
        ->needs(variants)
        ->excludes(pairwise);
    command->add_flag("--optimize", args->optimize,
                      "Also check spirv-opt -O output renders the seed scenes within 1 code");
    command->add_option("--scenes", args->sceneDir, "Folder of the seed scenes (--optimize)");
    command->add_flag("--json", args->json, "Print one JSON object on stdout instead of lines");
    command->callback([args, &action] { action = [args] { return runValidate(*args); }; });
}

} // namespace halfway::app
