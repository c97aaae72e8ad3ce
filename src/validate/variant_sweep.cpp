// The variant sweep: which specializations of each module run, and running each one.
#include "validate/variant_sweep.h"

#include <algorithm>
#include <chrono>
#include <map>

#include "base/error.h"
#include "render/pipeline_probe.h"
#include "shading.h"
#include "vk/shader_module.h"

namespace halfway::validate {
namespace {

using Clock = std::chrono::steady_clock;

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
            probe.drawForward(words, linear,
                              m.slotName == "uber.frag" ? scene::ShaderKind::Uber
                                                        : scene::ShaderKind::Specialized);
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

// The specialized modules already run on the device and what their run found: a combination
// that specializes to the same words (a transfer curve without shader encoding, an exponent
// without lights) is the same pipeline, so it is validated and checked but not run twice, and
// it shares the first run's verdict.
using Drawn = std::map<shader::Words, std::vector<std::string>>;

// Specialize, validate, check the interface (what is left must match), create and run.
void runVariant(const vk::Context& context, render::PipelineProbe& probe, const ModuleReport& m,
                const std::vector<shader::SpecValue>& values, Drawn& drawn, VariantResult& out) {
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
    out.ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

} // namespace

std::vector<std::vector<std::uint32_t>> coupledConstants(const render::ModuleSlot& slot) {
    // forward.frag's per-light arithmetic: lightFactors combines the specular model, its
    // exponent's form and the attenuation, once per light, through the varyings for the first
    // HW_VARYING_LIGHTS lights and the object's buffer past them; the view reads the same
    // light's cosines. The encoding (encodeTransfer of encode, transfer and gamma value) has no
    // more constants than a strength of 3 covers.
    using render::forwardConstantId;
    if (slot.name == "forward.frag")
        return {{forwardConstantId("specularModel"), forwardConstantId("exponent"),
                 forwardConstantId("attenuation"), forwardConstantId("lightCount"),
                 forwardConstantId("view")}};
    return {};
}

SweepPlan planSweep(const render::ModuleSlot& slot, const Coverage& coverage,
                    const std::vector<std::vector<std::uint32_t>>& coupled) {
    SweepPlan plan;
    std::vector<std::size_t> sizes;
    for (const auto& choice : slot.choices) {
        plan.axes.push_back({.id = choice.id,
                             .name = choice.name,
                             .values = coveredValues(choice, coverage.allLightCounts)});
        sizes.push_back(plan.axes.back().values.size());
    }
    if (coverage.strength == 0) {
        plan.combinations = allCombinations(sizes);
        return plan;
    }
    std::vector<std::vector<std::size_t>> groups;
    if (coverage.coupled)
        for (const auto& ids : coupled) {
            std::vector<std::size_t> group;
            std::vector<std::string> names;
            for (std::size_t a = 0; a < plan.axes.size(); ++a)
                if (std::find(ids.begin(), ids.end(), plan.axes[a].id) != ids.end())
                    group.push_back(a), names.push_back(plan.axes[a].name);
            if (group.empty()) continue;
            groups.push_back(std::move(group));
            plan.coupled.push_back(std::move(names));
        }
    plan.combinations = coveringArray(sizes, coverage.strength, groups);
    return plan;
}

void sweepVariants(const vk::Context& context, const std::vector<ModuleReport>& modules,
                   const Coverage& coverage, const SweepListener& listener) {
    shader::Words vertex;
    for (const auto& m : modules)
        if (m.slot && m.slotName == "forward.vert" && m.ok()) vertex = m.words;
    if (vertex.empty()) vertex = vk::loadModule("forward.vert");
    render::PipelineProbe probe(context, vertex);
    Drawn drawn;
    for (const auto& m : modules) {
        if (!m.ok() || !m.slot) continue;
        // A vertex variant (forward.vert's light count) is drawn with every forward.frag variant.
        if (m.slot->expected.entryPoints.front().stage == shader::Stage::Vertex) continue;
        const SweepPlan plan = planSweep(*m.slot, coverage, coupledConstants(*m.slot));
        if (listener.planned) listener.planned(m.slotName, plan);
        for (const Combination& index : plan.combinations) {
            VariantResult result{.module = m.slotName};
            std::vector<shader::SpecValue> values;
            for (std::size_t a = 0; a < plan.axes.size(); ++a) {
                values.push_back({plan.axes[a].id, plan.axes[a].values[index[a]]});
                result.constants.emplace_back(plan.axes[a].name, plan.axes[a].values[index[a]]);
            }
            runVariant(context, probe, m, values, drawn, result);
            if (listener.ran) listener.ran(result);
        }
    }
}

} // namespace halfway::validate
