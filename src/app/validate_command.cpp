// `halfway validate [PATH ...]`: spirv-val for Vulkan 1.3, then each module's interface against
// render/pipeline_interface.h; --variants builds and runs every specialization on the device,
// --optimize checks that `spirv-opt -O` changes no rendered image.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <set>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "app/cli_options.h"
#include "app/commands.h"
#include "app/data_dir.h"
#include "base/error.h"
#include "render/pipeline_interface.h"
#include "render/pipeline_probe.h"
#include "render/renderer.h"
#include "shader/reflect.h"
#include "shading.h"
#include "vk/shader_module.h"

namespace halfway::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// How the modules built into halfway are named in the report ("built-in forward.frag.spv").
const std::string kBuiltin = "built-in ";

struct ValidateArgs {
    std::vector<std::string> paths;
    bool variants = false;
    bool allLightCounts = false;
    bool optimize = false;
    bool json = false;
    std::string sceneDir = sceneDirectory().string();
};

struct ModuleReport {
    fs::path path;                            // as given, or "built-in NAME.spv"
    std::string fileName;                     // NAME.spv
    std::string slotName;                     // the file name without ".spv"
    const render::ModuleSlot* slot = nullptr; // nullptr: validated on its own
    shader::Words words;                      // empty when unreadable
    std::vector<std::string> problems;
    bool ok() const { return problems.empty(); }
};

struct Report {
    std::vector<ModuleReport> modules;
    nlohmann::json variants = nlohmann::json::array();
    nlohmann::json covered = nlohmann::json::object();
    nlohmann::json optimized = nlohmann::json::array();
    int failures = 0;
};

double millisecondsSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::string joined(const std::vector<std::string>& parts) {
    std::string out;
    for (const auto& p : parts)
        out += (out.empty() ? "" : "; ") + p;
    return out;
}

// The .spv files of a folder, sorted; a folder without any is bad input.
std::vector<fs::path> modulesIn(const fs::path& folder) {
    std::vector<fs::path> files;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(folder, ec))
        if (entry.path().extension() == ".spv") files.push_back(entry.path());
    if (ec) throwInput(folder.string() + ": cannot list the folder (" + ec.message() + ")");
    if (files.empty()) throwInput(folder.string() + ": folder holds no .spv modules");
    std::sort(files.begin(), files.end());
    return files;
}

// The files named on the command line, folders expanded; none: $HALFWAY_SPIRV_DIR's modules
// when it is set, else none (the built-in modules are checked).
std::vector<fs::path> inputs(const std::vector<std::string>& paths) {
    if (paths.empty()) {
        if (auto dir = vk::spirvOverride()) return modulesIn(*dir);
        return {};
    }
    std::vector<fs::path> files;
    for (const fs::path p : paths) {
        std::error_code ec;
        if (fs::is_directory(p, ec)) {
            auto inFolder = modulesIn(p);
            files.insert(files.end(), inFolder.begin(), inFolder.end());
        } else {
            files.push_back(p); // readSpirv names what is wrong with it
        }
    }
    return files;
}

// Read, spirv-val, reflect, compare: the first failing step's message is the problem. `builtin`
// holds the words of a module built into halfway (`file` then only names it).
ModuleReport checkModule(const fs::path& file, const shader::Words* builtin = nullptr) {
    std::string name = builtin ? file.string().substr(kBuiltin.size()) : file.filename().string();
    ModuleReport m{.path = file, .fileName = name};
    m.slotName = name.ends_with(".spv") ? name.substr(0, name.size() - 4) : name;
    m.slot = render::findSlot(m.slotName);
    try {
        m.words = builtin ? *builtin : shader::readSpirv(file);
        std::string invalid = shader::validate(m.words);
        if (!invalid.empty()) {
            m.problems.push_back("invalid SPIR-V: " + invalid);
            return m;
        }
        if (m.slot) {
            auto problems = render::compareInterface(*m.slot, shader::reflect(m.words, name));
            if (!problems.empty())
                m.problems.push_back("interface differs from halfway's " + m.slotName + ": " +
                                     joined(problems));
        }
    } catch (const Error& e) {
        // readSpirv's and reflect's messages already start with the file.
        std::string message = e.what();
        std::string prefix = file.string() + ": ";
        m.problems.push_back(message.starts_with(prefix) ? message.substr(prefix.size()) : message);
    }
    return m;
}

// The values of one constant the run covers: all of them, except that a long range (the light
// count, 0..64) is covered by its ends and 1, 2, 4, 16 unless `all`: the light loop is unrolled,
// so the count changes the code's size, not its paths, and the full range costs ~10× the time.
std::vector<std::uint32_t> coveredValues(const render::SpecChoice& choice, bool all) {
    if (all || choice.values.size() <= 8) return choice.values;
    std::vector<std::uint32_t> out;
    for (std::uint32_t v : choice.values)
        if (v == choice.values.front() || v == choice.values.back() || v == 1 || v == 2 || v == 4 ||
            v == 16)
            out.push_back(v);
    return out;
}

struct VariantOutcome {
    std::vector<std::string> problems;
    double ms = 0;
    bool sameAsEarlier = false; // specialized to the words of a variant already run
};

// Specialize, validate, check the interface (what is left must match), create and run.
// `drawn` holds the specialized modules already run on the device: a combination that
// specializes to the same words (a transfer curve without shader encoding, an exponent
// without lights) is the same pipeline, so it is validated and checked but not run twice.
VariantOutcome runVariant(const vk::Context& context, render::PipelineProbe& probe,
                          const ModuleReport& m, const std::vector<shader::SpecValue>& values,
                          std::set<shader::Words>& drawn) {
    VariantOutcome out;
    auto start = Clock::now();
    int before = context.validationMessages();
    try {
        auto words = shader::specialize(m.words, values, m.slotName);
        std::string invalid = shader::validate(words);
        if (!invalid.empty()) {
            out.problems.push_back("invalid after specialization: " + invalid);
        } else {
            auto problems =
                render::compareInterface(*m.slot, shader::reflect(words, m.slotName), true);
            out.problems.insert(out.problems.end(), problems.begin(), problems.end());
            bool linear = std::any_of(values.begin(), values.end(), [](const auto& v) {
                return v.id == HW_SPEC_WRITE_LINEAR && v.bits != 0;
            });
            if (!drawn.insert(words).second)
                out.sameAsEarlier = true;
            else if (m.slot->expected.entryPoints.front().stage == shader::Stage::Compute)
                probe.dispatch(*m.slot, words);
            else
                probe.drawForward(words, linear);
        }
    } catch (const Error& e) {
        out.problems.push_back(e.what());
    } catch (const ::vk::SystemError& e) {
        out.problems.push_back(std::string("Vulkan call failed: ") + e.what());
    }
    if (int messages = context.validationMessages() - before)
        out.problems.push_back("the validation layer reported " + std::to_string(messages) +
                               " message(s)");
    out.ms = millisecondsSince(start);
    return out;
}

void runVariants(const ValidateArgs& args, Report& report) {
    vk::Context context = vk::createContext({.validation = validationRequested()});
    // Forward variants are drawn with the forward.vert under validation when it passed.
    shader::Words vertex;
    for (const auto& m : report.modules)
        if (m.slotName == "forward.vert" && m.ok()) vertex = m.words;
    if (vertex.empty()) vertex = vk::loadModule("forward.vert");
    render::PipelineProbe probe(context, vertex);
    std::set<shader::Words> drawn;
    for (const auto& m : report.modules) {
        if (!m.ok() || !m.slot) continue;
        auto stage = m.slot->expected.entryPoints.front().stage;
        if (stage == shader::Stage::Vertex) continue; // drawn with every forward.frag variant
        std::vector<std::vector<std::uint32_t>> axes;
        nlohmann::json covered = nlohmann::json::object();
        for (const auto& choice : m.slot->choices) {
            axes.push_back(coveredValues(choice, args.allLightCounts));
            covered[choice.name] = axes.back();
        }
        report.covered[m.slotName] = covered;
        // Every combination of the covered values, the last constant varying fastest.
        std::vector<std::size_t> index(axes.size(), 0);
        for (bool more = true; more;) {
            std::vector<shader::SpecValue> values;
            nlohmann::json constants = nlohmann::json::object();
            for (std::size_t a = 0; a < axes.size(); ++a) {
                values.push_back({m.slot->choices[a].id, axes[a][index[a]]});
                constants[m.slot->choices[a].name] = axes[a][index[a]];
            }
            VariantOutcome outcome = runVariant(context, probe, m, values, drawn);
            if (!outcome.problems.empty()) ++report.failures;
            report.variants.push_back({{"module", m.slotName},
                                       {"constants", constants},
                                       {"ok", outcome.problems.empty()},
                                       {"same_module_as_earlier", outcome.sameAsEarlier},
                                       {"problems", outcome.problems},
                                       {"ms", outcome.ms}});
            if (!args.json) {
                std::string line = m.slotName + " variant";
                for (const auto& [name, value] : constants.items())
                    line += " " + name + "=" + value.dump();
                if (outcome.problems.empty())
                    std::printf("%s: OK (%.0f ms%s)\n", line.c_str(), outcome.ms,
                                outcome.sameAsEarlier ? ", same module as an earlier variant" : "");
                else
                    std::fprintf(stderr, "halfway: %s: %s\n", line.c_str(),
                                 joined(outcome.problems).c_str());
            }
            more = false;
            for (std::size_t a = axes.size(); a-- > 0;) {
                if (++index[a] < axes[a].size()) {
                    more = true;
                    break;
                }
                index[a] = 0;
            }
        }
    }
}

// Renders `scene` at 320×180 with the modules of `dir`; the display codes and the wall time.
std::pair<image::Image8, double> renderWith(const fs::path& dir, const fs::path& scene) {
    ::setenv("HALFWAY_SPIRV_DIR", dir.c_str(), 1);
    RenderOptions options{.width = 320, .height = 180};
    Prepared prepared = prepare(scene.string(), options);
    vk::Context context = openDevice(options, prepared);
    auto start = Clock::now();
    render::RenderSettings settings{.width = prepared.width,
                                    .height = prepared.height,
                                    .output = prepared.output,
                                    .readDisplay = true};
    render::Renderer renderer(context, prepared.scene, settings);
    image::Image8 display = renderer.render(1).display;
    double ms = millisecondsSince(start);
    if (validationExit(context) != 0)
        throwIo(scene.string() + ": the validation layer reported messages");
    return {std::move(display), ms};
}

void runOptimize(const ValidateArgs& args, Report& report) {
    // Both module sets in temporary folders, so the baseline is exactly the input modules;
    // modules halfway needs that were not given come from its own folder.
    fs::path root = fs::temp_directory_path() / ("halfway_validate_" + std::to_string(::getpid()));
    fs::path plain = root / "plain", optimized = root / "optimized";
    fs::create_directories(plain);
    fs::create_directories(optimized);
    auto writeWords = [](const fs::path& file, const shader::Words& words) {
        std::FILE* out = std::fopen(file.c_str(), "wb");
        if (!out) throwIo(file.string() + ": cannot write");
        std::fwrite(words.data(), sizeof(std::uint32_t), words.size(), out);
        std::fclose(out);
    };
    for (const std::string& name : vk::moduleNames()) {
        const shader::Words words = vk::loadModule(name);
        writeWords(plain / (name + ".spv"), words);
        writeWords(optimized / (name + ".spv"), words);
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
        writeWords(plain / file, m.words);
        writeWords(optimized / file, words);
    }
    const char* saved = std::getenv("HALFWAY_SPIRV_DIR");
    std::string restore = saved ? saved : "";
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
            std::printf("optimized %s at 320x180: max difference %d code%s (%d channels differ), "
                        "%.0f ms unoptimized, %.0f ms optimized%s\n",
                        name, maxDiff, maxDiff == 1 ? "" : "s", differing, plainMs, optimizedMs,
                        ok ? "" : " -- over 1 code");
    }
    if (saved)
        ::setenv("HALFWAY_SPIRV_DIR", restore.c_str(), 1);
    else
        ::unsetenv("HALFWAY_SPIRV_DIR");
    fs::remove_all(root);
}

int runValidate(const ValidateArgs& args) {
    Report report;
    for (const fs::path& file : inputs(args.paths))
        report.modules.push_back(checkModule(file));
    if (args.paths.empty() && !vk::spirvOverride())
        for (const std::string& name : vk::moduleNames()) {
            const shader::Words words = vk::loadModule(name);
            report.modules.push_back(checkModule(kBuiltin + name + ".spv", &words));
        }
    if (args.variants) runVariants(args, report);
    if (args.optimize) runOptimize(args, report);

    int bad = 0;
    nlohmann::json modules = nlohmann::json::array();
    for (const auto& m : report.modules) {
        bad += !m.ok();
        std::string interface = !m.slot ? "not checked: no module slot named " + m.slotName
                                        : "matches halfway's " + m.slotName;
        modules.push_back({{"path", m.path.string()},
                           {"slot", m.slot ? nlohmann::json(m.slotName) : nlohmann::json()},
                           {"ok", m.ok()},
                           {"problems", m.problems}});
        if (args.json) continue;
        if (m.ok())
            std::printf("%s: OK (valid for Vulkan 1.3; interface %s)\n", m.path.c_str(),
                        interface.c_str());
        else
            std::fprintf(stderr, "halfway: %s: %s\n", m.path.c_str(), joined(m.problems).c_str());
    }
    int variantFailures = 0;
    for (const auto& v : report.variants)
        variantFailures += !v["ok"].get<bool>();
    bool ok = bad == 0 && report.failures == 0;
    std::string summary = "validate: " + std::to_string(report.modules.size()) + " module" +
                          (report.modules.size() == 1 ? "" : "s") + ", " +
                          std::to_string(report.modules.size() - bad) + " OK, " +
                          std::to_string(bad) + " failed";
    if (args.variants)
        summary += "; " + std::to_string(report.variants.size()) + " variants, " +
                   std::to_string(variantFailures) + " failed (covered: " + report.covered.dump() +
                   ")";
    if (args.json) {
        nlohmann::json out = {{"modules", modules}, {"ok", ok}, {"summary", summary}};
        if (args.variants) out["variants"] = report.variants, out["covered"] = report.covered;
        if (args.optimize) out["optimize"] = report.optimized;
        std::cout << out.dump() << std::endl;
    } else {
        std::printf("%s\n", summary.c_str());
    }
    return ok ? 0 : int(ExitCode::BadInput);
}

} // namespace

void addValidateCommand(CLI::App& app, Action& action) {
    auto args = std::make_shared<ValidateArgs>();
    CLI::App* command = app.add_subcommand(
        "validate", "Validate SPIR-V modules and their interface (default: halfway's own)");
    command->add_option("paths", args->paths, ".spv files or folders of them");
    command->add_flag("--variants", args->variants,
                      "Also specialize, validate, build and run every variant halfway can select");
    command->add_flag("--all-light-counts", args->allLightCounts,
                      "With --variants: every light count 0..64, not only 0, 1, 2, 4, 16, 64");
    command->add_flag("--optimize", args->optimize,
                      "Also check spirv-opt -O output renders the seed scenes within 1 code");
    command->add_option("--scenes", args->sceneDir, "Folder of the seed scenes (--optimize)");
    command->add_flag("--json", args->json, "Print one JSON object on stdout instead of lines");
    command->callback([args, &action] { action = [args] { return runValidate(*args); }; });
}

} // namespace halfway::app
