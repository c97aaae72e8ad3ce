// Covering arrays: which combinations of choice-list values a variant sweep runs, as a pure
// function of how many values each list has.
#pragma once

#include <cstddef>
#include <vector>

namespace halfway::validate {

// One combination: an index into each axis's values, in axis order.
using Combination = std::vector<std::size_t>;

// Every combination of axes of `sizes[a]` values each, the last axis varying fastest; none when
// an axis has no values.
std::vector<Combination> allCombinations(const std::vector<std::size_t>& sizes);

// Combinations in which every `strength` values of `strength` different axes occur together in
// some combination (a covering array of that strength), and so does every combination of the
// axes of each set in `coupled` (axis indices). Axes of one value count for nothing; a strength
// of at least the number of the other axes gives allCombinations. Greedy and deterministic: each
// combination starts from the first uncovered tuple of the set with most left, then gives every
// other axis the value expected to cover the most uncovered tuples. No combination repeats.
// Throws std::invalid_argument for a strength of 0 or a coupled axis out of range.
std::vector<Combination> coveringArray(const std::vector<std::size_t>& sizes, std::size_t strength,
                                       const std::vector<std::vector<std::size_t>>& coupled = {});

} // namespace halfway::validate
