// The order std::greater<> gives (cost, id) pairs, spelled out for the min-heaps of the
// searches: C++20 compares pairs through their synthesized three-way comparison, which GCC 12
// leaves out of line in every heap step.
#pragma once

#include <utility>

namespace asymov {

/// a after b: a larger first member, or the same and a larger second one. The same answer as
/// std::greater<>()(a, b) for every pair, NaN and signed zeros included (both say false where
/// the firsts are unordered, and compare the seconds where they are equal).
struct PairAfter {
  bool operator()(const std::pair<double, int>& a, const std::pair<double, int>& b) const {
    return a.first > b.first || (a.first == b.first && a.second > b.second);
  }
};

}  // namespace asymov
