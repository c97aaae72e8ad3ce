// Covering arrays, built greedily one combination at a time in the manner of AETG and the
// density algorithm (Cohen et al.; Bryce and Colbourn): cheap, deterministic and within a small
// factor of the best known sizes for the few short lists a module's constants have.
#include "validate/covering.h"

#include <algorithm>
#include <stdexcept>

namespace halfway::validate {
namespace {

constexpr std::size_t kUnset = ~std::size_t(0);

// A set of axes every combination of whose values must occur. Its cells are numbered in mixed
// radix over the axes' sizes, the last axis fastest; `uncovered` flags those no row has yet.
struct Requirement {
    std::vector<std::size_t> axes; // ascending
    std::vector<bool> uncovered;
    std::size_t left = 0;
};

Requirement makeRequirement(std::vector<std::size_t> axes, const std::vector<std::size_t>& sizes) {
    std::size_t cells = 1;
    for (std::size_t a : axes)
        cells *= sizes[a];
    return {.axes = std::move(axes), .uncovered = std::vector<bool>(cells, true), .left = cells};
}

// The cell `row` falls in (every axis of `r` set in it).
std::size_t cellOf(const Requirement& r, const std::vector<std::size_t>& sizes,
                   const Combination& row) {
    std::size_t cell = 0;
    for (std::size_t a : r.axes)
        cell = cell * sizes[a] + row[a];
    return cell;
}

// Every `k`-element subset of `items`, in lexicographic order.
std::vector<std::vector<std::size_t>> subsets(const std::vector<std::size_t>& items,
                                              std::size_t k) {
    std::vector<std::vector<std::size_t>> out;
    std::vector<std::size_t> pick(k);
    for (std::size_t i = 0; i < k; ++i)
        pick[i] = i;
    while (true) {
        std::vector<std::size_t> subset;
        for (std::size_t i : pick)
            subset.push_back(items[i]);
        out.push_back(std::move(subset));
        std::size_t i = k;
        while (i > 0 && pick[i - 1] == items.size() - k + i - 1)
            --i;
        if (i == 0) return out;
        ++pick[i - 1];
        for (std::size_t j = i; j < k; ++j)
            pick[j] = pick[j - 1] + 1;
    }
}

// How many uncovered cells of `r` a row that extends `row` may still cover, each weighted by the
// share of the row's completions that reach it: 1 for a cell `row` already falls in.
double expectedGain(const Requirement& r, const std::vector<std::size_t>& sizes, Combination row) {
    std::vector<std::size_t> open;
    for (std::size_t a : r.axes)
        if (row[a] == kUnset) open.push_back(a), row[a] = 0;
    std::size_t hits = 0, completions = 0;
    while (true) {
        ++completions;
        hits += r.uncovered[cellOf(r, sizes, row)];
        std::size_t i = open.size();
        while (i > 0 && ++row[open[i - 1]] == sizes[open[i - 1]])
            row[open[--i]] = 0;
        if (i == 0) break;
    }
    return double(hits) / double(completions);
}

} // namespace

std::vector<Combination> allCombinations(const std::vector<std::size_t>& sizes) {
    if (std::find(sizes.begin(), sizes.end(), 0) != sizes.end()) return {};
    std::vector<Combination> out;
    Combination index(sizes.size(), 0);
    for (bool more = true; more;) {
        out.push_back(index);
        more = false;
        for (std::size_t a = sizes.size(); a-- > 0;) {
            if (++index[a] < sizes[a]) {
                more = true;
                break;
            }
            index[a] = 0;
        }
    }
    return out;
}

std::vector<Combination> coveringArray(const std::vector<std::size_t>& sizes, std::size_t strength,
                                       const std::vector<std::vector<std::size_t>>& coupled) {
    if (strength == 0) throw std::invalid_argument("covering array of strength 0");
    for (const auto& group : coupled)
        for (std::size_t a : group)
            if (a >= sizes.size()) throw std::invalid_argument("coupled axis out of range");
    if (std::find(sizes.begin(), sizes.end(), 0) != sizes.end()) return {};
    std::vector<std::size_t> varying;
    for (std::size_t a = 0; a < sizes.size(); ++a)
        if (sizes[a] > 1) varying.push_back(a);
    if (strength >= varying.size()) return allCombinations(sizes);

    std::vector<Requirement> required;
    for (auto& axes : subsets(varying, strength))
        required.push_back(makeRequirement(std::move(axes), sizes));
    // A coupled set no larger than the strength is one of the subsets already.
    for (const auto& group : coupled) {
        std::vector<std::size_t> axes;
        for (std::size_t a : group)
            if (sizes[a] > 1) axes.push_back(a);
        std::sort(axes.begin(), axes.end());
        axes.erase(std::unique(axes.begin(), axes.end()), axes.end());
        if (axes.size() > strength) required.push_back(makeRequirement(std::move(axes), sizes));
    }
    std::vector<std::vector<std::size_t>> involving(sizes.size()); // requirements by axis
    std::size_t left = 0;
    for (std::size_t r = 0; r < required.size(); ++r) {
        for (std::size_t a : required[r].axes)
            involving[a].push_back(r);
        left += required[r].left;
    }

    std::vector<Combination> out;
    while (left > 0) {
        Combination row(sizes.size(), kUnset);
        for (std::size_t a = 0; a < sizes.size(); ++a)
            if (sizes[a] == 1) row[a] = 0;
        // The seed: the first uncovered cell of the requirement with the most left.
        const Requirement& seed = *std::max_element(
            required.begin(), required.end(),
            [](const Requirement& x, const Requirement& y) { return x.left < y.left; });
        std::size_t cell = std::size_t(
            std::find(seed.uncovered.begin(), seed.uncovered.end(), true) - seed.uncovered.begin());
        for (std::size_t i = seed.axes.size(); i-- > 0;) {
            row[seed.axes[i]] = cell % sizes[seed.axes[i]];
            cell /= sizes[seed.axes[i]];
        }
        // The other axes in order, each the value of the largest expected gain (ties: the
        // lowest value).
        for (std::size_t a : varying) {
            if (row[a] != kUnset) continue;
            std::size_t best = 0;
            double bestGain = -1;
            for (std::size_t v = 0; v < sizes[a]; ++v) {
                row[a] = v;
                double gain = 0;
                for (std::size_t r : involving[a])
                    gain += expectedGain(required[r], sizes, row);
                if (gain > bestGain) best = v, bestGain = gain;
            }
            row[a] = best;
        }
        for (Requirement& r : required) {
            auto flag = r.uncovered[cellOf(r, sizes, row)];
            if (flag) flag = false, --r.left, --left;
        }
        out.push_back(std::move(row));
    }
    return out;
}

} // namespace halfway::validate
