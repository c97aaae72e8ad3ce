// validate/'s covering arrays: every t-tuple of values and every coupled set's combinations
// occur, on random small inputs and on forward.frag's choice lists (as declared, and with a value
// added), in few rows.
#include <algorithm>
#include <cstdint>
#include <iostream>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "render/pipeline_interface.h"
#include "shading.h"
#include "validate/covering.h"
#include "validate/variant_sweep.h"

namespace {

using halfway::validate::allCombinations;
using halfway::validate::Combination;
using halfway::validate::coveringArray;

// Every subset of `k` of the axes 0..n-1.
std::vector<std::vector<std::size_t>> subsetsOf(std::size_t n, std::size_t k) {
    std::vector<std::vector<std::size_t>> out;
    for (std::size_t mask = 0; mask < (std::size_t(1) << n); ++mask)
        if (std::size_t(__builtin_popcountll(mask)) == k) {
            std::vector<std::size_t> subset;
            for (std::size_t a = 0; a < n; ++a)
                if (mask >> a & 1) subset.push_back(a);
            out.push_back(subset);
        }
    return out;
}

// The combinations of values of `axes` that no row has, described for a failure message.
std::vector<std::string> missing(const std::vector<Combination>& rows,
                                 const std::vector<std::size_t>& sizes,
                                 const std::vector<std::size_t>& axes) {
    std::vector<std::size_t> sub;
    for (std::size_t a : axes)
        sub.push_back(sizes[a]);
    std::set<std::vector<std::size_t>> seen;
    for (const Combination& row : rows) {
        std::vector<std::size_t> tuple;
        for (std::size_t a : axes)
            tuple.push_back(row[a]);
        seen.insert(tuple);
    }
    std::vector<std::string> out;
    for (const Combination& tuple : allCombinations(sub))
        if (!seen.count(tuple)) {
            std::string text;
            for (std::size_t i = 0; i < axes.size(); ++i)
                text += " axis " + std::to_string(axes[i]) + "=" + std::to_string(tuple[i]);
            out.push_back(text);
        }
    return out;
}

// Rows in range and distinct, every `strength`-tuple and every coupled combination present.
void expectCovering(const std::vector<Combination>& rows, const std::vector<std::size_t>& sizes,
                    std::size_t strength, const std::vector<std::vector<std::size_t>>& coupled) {
    std::set<Combination> distinct;
    for (const Combination& row : rows) {
        ASSERT_EQ(row.size(), sizes.size());
        for (std::size_t a = 0; a < sizes.size(); ++a)
            ASSERT_LT(row[a], sizes[a]);
        EXPECT_TRUE(distinct.insert(row).second) << "a row repeats";
    }
    for (const auto& axes : subsetsOf(sizes.size(), std::min(strength, sizes.size())))
        for (const std::string& gap : missing(rows, sizes, axes))
            ADD_FAILURE() << "strength " << strength << ": no row with" << gap;
    for (auto axes : coupled) {
        std::sort(axes.begin(), axes.end());
        axes.erase(std::unique(axes.begin(), axes.end()), axes.end());
        for (const std::string& gap : missing(rows, sizes, axes))
            ADD_FAILURE() << "coupled set: no row with" << gap;
    }
}

TEST(CoveringTest, AllCombinationsIsTheProductLastAxisFastest) {
    auto rows = allCombinations({2, 3, 1, 2});
    ASSERT_EQ(rows.size(), 12u);
    EXPECT_EQ(rows[0], (Combination{0, 0, 0, 0}));
    EXPECT_EQ(rows[1], (Combination{0, 0, 0, 1}));
    EXPECT_EQ(rows[2], (Combination{0, 1, 0, 0}));
    EXPECT_EQ(rows.back(), (Combination{1, 2, 0, 1}));
    expectCovering(rows, {2, 3, 1, 2}, 4, {});
    EXPECT_TRUE(allCombinations({2, 0, 3}).empty());
    EXPECT_EQ(allCombinations({}).size(), 1u); // no constants: the one unspecialized module
}

TEST(CoveringTest, RandomInputsAreCovered) {
    std::mt19937 random(20221);
    for (int trial = 0; trial < 300; ++trial) {
        std::vector<std::size_t> sizes(1 + random() % 7);
        for (auto& s : sizes)
            s = 1 + random() % 4;
        const std::size_t strength = 1 + random() % 4;
        std::vector<std::vector<std::size_t>> coupled(random() % 3);
        for (auto& group : coupled)
            for (std::size_t k = 2 + random() % 4; k-- > 0;)
                group.push_back(random() % sizes.size());
        SCOPED_TRACE("trial " + std::to_string(trial));
        auto rows = coveringArray(sizes, strength, coupled);
        expectCovering(rows, sizes, strength, coupled);
        EXPECT_EQ(rows, coveringArray(sizes, strength, coupled)) << "not deterministic";
        std::size_t varying = 0, product = 1;
        for (std::size_t s : sizes)
            varying += s > 1, product *= s;
        EXPECT_LE(rows.size(), product);
        if (strength >= varying) {
            EXPECT_EQ(rows, allCombinations(sizes));
        }
    }
}

TEST(CoveringTest, ZeroStrengthAndCoupledAxisOutOfRangeAreRefused) {
    EXPECT_THROW(coveringArray({2, 2}, 0), std::invalid_argument);
    EXPECT_THROW(coveringArray({2, 2}, 2, {{0, 2}}), std::invalid_argument);
    EXPECT_TRUE(coveringArray({2, 0, 2}, 2).empty());
}

// A covering array of strength t has at least as many rows as the t largest lists' product, and
// one with a coupled set at least that set's product: the greedy rows stay within 25% of it.
std::size_t lowerBound(const std::vector<std::size_t>& sizes, std::size_t strength,
                       const std::vector<std::vector<std::size_t>>& coupled) {
    std::size_t bound = 1;
    for (const auto& group : coupled) {
        std::size_t product = 1;
        for (std::size_t a : group)
            product *= sizes[a];
        bound = std::max(bound, product);
    }
    std::vector<std::size_t> largest = sizes;
    std::sort(largest.rbegin(), largest.rend());
    std::size_t product = 1;
    for (std::size_t i = 0; i < strength && i < largest.size(); ++i)
        product *= largest[i];
    return std::max(bound, product);
}

// forward.frag's plan at strength 3, as `validate --variants --strength 3` runs it: covering,
// and close to the least any covering array can have; printed with the full product.
std::size_t forwardRows(const halfway::render::ModuleSlot& slot,
                        const std::vector<std::vector<std::uint32_t>>& coupled, const char* what) {
    namespace v = halfway::validate;
    v::SweepPlan plan = v::planSweep(slot, {.strength = 3}, coupled);
    std::vector<std::size_t> sizes;
    std::size_t product = 1;
    for (const auto& axis : plan.axes)
        sizes.push_back(axis.values.size()), product *= axis.values.size();
    std::vector<std::vector<std::size_t>> groups;
    for (const auto& names : plan.coupled) {
        groups.emplace_back();
        for (const auto& name : names)
            for (std::size_t a = 0; a < plan.axes.size(); ++a)
                if (plan.axes[a].name == name) groups.back().push_back(a);
    }
    expectCovering(plan.combinations, sizes, 3, groups);
    const std::size_t bound = lowerBound(sizes, 3, groups);
    EXPECT_LE(plan.combinations.size() * 4, bound * 5)
        << what << ": " << plan.combinations.size() << " rows, at least " << bound;
    std::cout << "forward.frag " << what << ": " << plan.combinations.size()
              << " combinations at strength 3 with the coupled set (at least " << bound
              << " possible), of " << product << "\n";
    return plan.combinations.size();
}

TEST(CoveringTest, ForwardFragmentVariantsCoverEveryTripleAndTheCoupledSet) {
    const halfway::render::ModuleSlot* slot = halfway::render::findSlot("forward.frag");
    ASSERT_NE(slot, nullptr);
    const auto coupled = halfway::validate::coupledConstants(*slot);
    ASSERT_EQ(coupled.size(), 1u);
    const std::size_t now = forwardRows(*slot, coupled, "now");

    // A value added to a setting (here a third encode value) only grows the rows.
    halfway::render::ModuleSlot grown = *slot;
    for (auto& choice : grown.choices)
        if (choice.id == halfway::render::forwardConstantId("encode")) choice.values.push_back(2);
    EXPECT_GE(forwardRows(grown, coupled, "with a third encode value"), now);
    // Without the view in the coupled set, strength 3 alone decides for it.
    auto uncoupled = coupled;
    std::erase(uncoupled[0], halfway::render::forwardConstantId("view"));
    EXPECT_LE(forwardRows(*slot, uncoupled, "the view not coupled"), now);
}

} // namespace
