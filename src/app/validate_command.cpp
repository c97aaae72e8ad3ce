// `halfway validate [PATH ...]`: spirv-val for Vulkan 1.3, then each module's interface against
// render/pipeline_interface.h; --variants builds and runs every specialization on the device,
// --optimize checks that `spirv-opt -O` changes no rendered image.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>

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
    bool pairwise = false;
    bool optimize = false;
    bool json = false;
    std::string sceneDir = sceneDirectory().string();
};

// A module is OK, not checked (it uses what the linked SPIRV-Tools does not know, so the
// validator's verdict says nothing: exit 5 unless another module is invalid), or invalid
// (exit 2).
enum class Status { Ok, NotChecked, Invalid };

struct ModuleReport {
    fs::path path;                            // as given, or "built-in NAME.spv"
    std::string fileName;                     // NAME.spv
    std::string slotName;                     // the file name without ".spv"
    const render::ModuleSlot* slot = nullptr; // nullptr: validated on its own
    shader::Words words;                      // empty when unreadable
    std::vector<std::string> problems;
    std::vector<std::string> unknown;           // to SPIRV-Tools: "capability 4473", ...
    std::optional<shader::Interface> interface; // of the part SPIRV-Tools knows
    Status status() const {
        return !problems.empty()  ? Status::Invalid
               : !unknown.empty() ? Status::NotChecked
                                  : Status::Ok;
    }
    bool ok() const { return status() == Status::Ok; }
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
    nlohmann::json optimized = nlohmann::json::array();
    int failures = 0;
};

double millisecondsSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::string milliseconds(double ms) {
    return std::to_string(std::llround(ms)) + " ms";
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
        // What SPIRV-Tools does not know is named, not called invalid; the validator runs
        // when its parser knows every instruction, the interface is read from what it knows.
        shader::KnownPart known = shader::knownPart(m.words);
        m.unknown = known.unknown;
        if (!known.stripped) {
            std::string invalid = shader::validate(m.words);
            if (!invalid.empty()) {
                m.problems.push_back("invalid SPIR-V: " + invalid);
                return m;
            }
        }
        m.interface = shader::reflect(known.words, name);
        if (m.slot) {
            auto problems = render::compareInterface(*m.slot, *m.interface);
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

// A combination picks one value of each axis, by index.
using Combination = std::vector<std::size_t>;

// Every combination, the last axis varying fastest.
std::vector<Combination> allCombinations(const std::vector<std::vector<std::uint32_t>>& axes) {
    std::vector<Combination> out;
    Combination index(axes.size(), 0);
    for (bool more = true; more;) {
        out.push_back(index);
        more = false;
        for (std::size_t a = axes.size(); a-- > 0;) {
            if (++index[a] < axes[a].size()) {
                more = true;
                break;
            }
            index[a] = 0;
        }
    }
    return out;
}

// Combinations in which every pair of values of two axes occurs at least once (a pairwise
// covering set, greedy and deterministic): each starts from the first pair not yet covered and
// gives every other axis the value that covers the most new pairs. For halfway's forward.frag,
// about 40 combinations instead of 3456.
std::vector<Combination> pairwiseCombinations(const std::vector<std::vector<std::uint32_t>>& axes) {
    const std::size_t n = axes.size();
    if (n < 2) return allCombinations(axes);
    // uncovered[a][b][va * size(b) + vb] for a < b
    std::vector<std::vector<std::vector<bool>>> uncovered(n, std::vector<std::vector<bool>>(n));
    std::size_t left = 0;
    for (std::size_t a = 0; a < n; ++a)
        for (std::size_t b = a + 1; b < n; ++b) {
            uncovered[a][b].assign(axes[a].size() * axes[b].size(), true);
            left += uncovered[a][b].size();
        }
    auto isNew = [&](std::size_t a, std::size_t va, std::size_t b, std::size_t vb) {
        if (a > b) std::swap(a, b), std::swap(va, vb);
        return bool(uncovered[a][b][va * axes[b].size() + vb]);
    };
    std::vector<Combination> out;
    while (left > 0) {
        constexpr std::size_t kUnset = ~std::size_t(0);
        Combination row(n, kUnset);
        for (std::size_t a = 0; a < n && row[a] == kUnset; ++a)
            for (std::size_t b = a + 1; b < n && row[a] == kUnset; ++b)
                for (std::size_t i = 0; i < uncovered[a][b].size(); ++i)
                    if (uncovered[a][b][i]) {
                        row[a] = i / axes[b].size(), row[b] = i % axes[b].size();
                        break;
                    }
        for (std::size_t c = 0; c < n; ++c) {
            if (row[c] != kUnset) continue;
            std::size_t best = 0, bestGain = 0;
            for (std::size_t v = 0; v < axes[c].size(); ++v) {
                std::size_t gain = 0;
                for (std::size_t d = 0; d < n; ++d)
                    if (d != c && row[d] != kUnset) gain += isNew(c, v, d, row[d]);
                if (gain > bestGain) best = v, bestGain = gain;
            }
            row[c] = best;
        }
        for (std::size_t a = 0; a < n; ++a)
            for (std::size_t b = a + 1; b < n; ++b) {
                auto cell = uncovered[a][b][row[a] * axes[b].size() + row[b]];
                if (cell) cell = false, --left;
            }
        out.push_back(row);
    }
    return out;
}

struct VariantOutcome {
    std::vector<std::string> problems;
    double ms = 0;
    bool sameAsEarlier = false; // specialized to the words of a variant already run
};

// What running one specialized module on the device found: the probe's error or the number of
// validation-layer messages. Empty when it ran cleanly.
std::vector<std::string> runOnDevice(const vk::Context& context, render::PipelineProbe& probe,
                                     const ModuleReport& m, const shader::Words& words,
                                     bool linear) {
    std::vector<std::string> problems;
    const int before = context.validationMessages();
    try {
        const auto stage = m.slot->expected.entryPoints.front().stage;
        if (stage == shader::Stage::Compute)
            probe.dispatch(*m.slot, words);
        else if (stage == shader::Stage::Fragment)
            probe.drawForward(words, linear, m.slotName == "uber.frag");
        // A vertex variant (forward.vert's light count) is validated and reflected; the
        // fragment variants are drawn with the default one.
    } catch (const Error& e) {
        problems.push_back(e.what());
    } catch (const ::vk::SystemError& e) {
        problems.push_back(std::string("Vulkan call failed: ") + e.what());
    }
    if (int messages = context.validationMessages() - before)
        problems.push_back("the validation layer reported " + std::to_string(messages) +
                           " message(s)");
    return problems;
}

// Specialize, validate, check the interface (what is left must match), create and run.
// `drawn` holds the specialized modules already run on the device and what their run found: a
// combination that specializes to the same words (a transfer curve without shader encoding, an
// exponent without lights) is the same pipeline, so it is validated and checked but not run
// twice, and it shares the first run's verdict.
VariantOutcome runVariant(const vk::Context& context, render::PipelineProbe& probe,
                          const ModuleReport& m, const std::vector<shader::SpecValue>& values,
                          std::map<shader::Words, std::vector<std::string>>& drawn) {
    VariantOutcome out;
    auto start = Clock::now();
    try {
        auto words = shader::specialize(m.words, values, m.slotName);
        std::string invalid = shader::validate(words);
        if (!invalid.empty()) {
            out.problems.push_back("invalid after specialization: " + invalid);
        } else {
            auto problems =
                render::compareInterface(*m.slot, shader::reflect(words, m.slotName), true);
            out.problems.insert(out.problems.end(), problems.begin(), problems.end());
            const bool linear = std::any_of(values.begin(), values.end(), [](const auto& v) {
                return v.id == HW_SPEC_WRITE_LINEAR && v.bits != 0;
            });
            auto [run, fresh] = drawn.try_emplace(words);
            if (fresh)
                run->second = runOnDevice(context, probe, m, words, linear);
            else
                out.sameAsEarlier = true;
            out.problems.insert(out.problems.end(), run->second.begin(), run->second.end());
        }
    } catch (const Error& e) {
        out.problems.push_back(e.what());
    }
    out.ms = millisecondsSince(start);
    return out;
}

void runVariants(const ValidateArgs& args, Report& report) {
    vk::Context context = openDevice(std::string(), {}); // the probe draws 1×1
    // Forward variants are drawn with the forward.vert under validation when it passed.
    shader::Words vertex;
    for (const auto& m : report.modules)
        if (m.slotName == "forward.vert" && m.ok()) vertex = m.words;
    if (vertex.empty()) vertex = vk::loadModule("forward.vert");
    render::PipelineProbe probe(context, vertex);
    std::map<shader::Words, std::vector<std::string>> drawn;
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
        for (const std::vector<std::size_t>& index :
             args.pairwise ? pairwiseCombinations(axes) : allCombinations(axes)) {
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
                    printLine(
                        stdout,
                        line + ": OK (" + milliseconds(outcome.ms) +
                            (outcome.sameAsEarlier ? ", same module as an earlier variant)" : ")"));
                else
                    printLine(stderr, "halfway: " + line + ": " + joined(outcome.problems));
            }
        }
    }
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

    int bad = 0, notChecked = 0;
    nlohmann::json modules = nlohmann::json::array();
    for (const auto& m : report.modules) {
        const Status status = m.status();
        bad += status == Status::Invalid;
        notChecked += status == Status::NotChecked;
        std::string interface = !m.slot ? "not checked: no module slot named " + m.slotName
                                        : "matches halfway's " + m.slotName;
        nlohmann::json entry = {{"path", m.path.string()},
                                {"builtin", m.path.string().starts_with(kBuiltin)},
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
            printLine(stdout,
                      m.path.string() + ": OK (valid for Vulkan 1.3; interface " + interface + ")");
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
    if (args.variants)
        summary += "; " + std::to_string(report.variants.size()) + " variants, " +
                   std::to_string(variantFailures) + " failed (covered: " + report.covered.dump() +
                   ")";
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
        if (args.variants) out["variants"] = report.variants, out["covered"] = report.covered;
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
    command->add_option("paths", args->paths, ".spv files or folders of them");
    command->add_flag("--variants", args->variants,
                      "Also specialize, validate, build and run every variant halfway can select");
    command->add_flag("--all-light-counts", args->allLightCounts,
                      "With --variants: every light count 0..64, not only 0, 1, 2, 4, 16, 64");
    command->add_flag("--pairwise", args->pairwise,
                      "With --variants: only enough combinations that every pair of values of "
                      "two constants occurs (a quick check; all combinations by default)");
    command->add_flag("--optimize", args->optimize,
                      "Also check spirv-opt -O output renders the seed scenes within 1 code");
    command->add_option("--scenes", args->sceneDir, "Folder of the seed scenes (--optimize)");
    command->add_flag("--json", args->json, "Print one JSON object on stdout instead of lines");
    command->callback([args, &action] { action = [args] { return runValidate(*args); }; });
}

} // namespace halfway::app
