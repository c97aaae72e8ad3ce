// The variant sweep of `halfway validate --variants`: each chosen specialization of a module
// validated, checked against its slot and run on the device under the validation layer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "render/pipeline_interface.h"
#include "validate/covering.h"
#include "validate/module_check.h"
#include "vk/context.h"

namespace halfway::validate {

// Which combinations of the constants' values a sweep runs.
struct Coverage {
    // 0: every combination. Else a covering array: every `strength` values of as many
    // constants occur together, and, when `coupled`, every combination of each set of
    // constants that share arithmetic (coupledConstants).
    std::size_t strength = 0;
    bool coupled = true;
    bool allLightCounts = false; // the light count as 0..64, not only 0, 1, 2, 4, 16, 64
};

// The sets of a slot's constants (ids) whose every combination a covering sweep runs, on top
// of its strength: the constants one function of shading.h combines. Empty for most slots.
std::vector<std::vector<std::uint32_t>> coupledConstants(const render::ModuleSlot& slot);

// What a sweep runs of one module: each constant's covered values and the combinations.
struct SweepPlan {
    std::vector<render::SpecChoice> axes;          // the slot's choices, the values covered
    std::vector<std::vector<std::string>> coupled; // names, the sets of more than `strength`
    std::vector<Combination> combinations;         // indices into the axes' values
};

// The plan for `slot`'s choices, `coupled` given as constant ids (coupledConstants, or a
// hypothetical list); ids the slot lacks are ignored.
SweepPlan planSweep(const render::ModuleSlot& slot, const Coverage& coverage,
                    const std::vector<std::vector<std::uint32_t>>& coupled);

// One variant's outcome; no problems when it passed.
struct VariantResult {
    std::string module;                                           // the slot's name
    std::vector<std::pair<std::string, std::uint32_t>> constants; // by name, in the slot's order
    std::vector<std::string> problems;
    double ms = 0;
    bool sameAsEarlier = false; // specialized to the words of a variant already run
};

// What the sweep tells its caller as it goes: a plan before each module's variants, each
// variant when it has run.
struct SweepListener {
    std::function<void(const std::string& module, const SweepPlan&)> planned;
    std::function<void(const VariantResult&)> ran;
};

// Sweeps every OK module compared with a slot, except vertex modules: forward.vert (the OK one
// among `modules`, else halfway's) draws every forward fragment variant.
void sweepVariants(const vk::Context& context, const std::vector<ModuleReport>& modules,
                   const Coverage& coverage, const SweepListener& listener);

} // namespace halfway::validate
