// Fact landmarks of the delete relaxation and the landmark-count heuristic (as in LAMA).
//
// Landmarks are found by Zhu & Givan's label propagation over the relaxed planning graph
// from the start state: LM(f) = {f} ∪ ⋂_{o adds f} ⋃_{p ∈ pre(o)} LM(p), to a fixpoint, with
// LM(f) = {f} for facts true at the start. Every fact in ⋃_{g ∈ goal} LM(g) must become true
// on every plan. Numeric conditions are ignored, which only keeps more operators (sound).
//
// The count heuristic is path-dependent: a state's accepted set is its parent's plus the
// landmarks true in it; h = landmarks not yet accepted + accepted goal landmarks false now.
#pragma once

#include <cstdint>
#include <vector>

#include "symbolic/state.hpp"

namespace asymov::symbolic {

class Landmarks {
 public:
  /// Finds the landmarks for plans from `start`. Gives up (size() == 0) when the task has more
  /// than `max_facts` facts, where the label sets would cost too much memory.
  Landmarks(const Transitions& tr, const std::uint64_t* start, std::size_t max_facts = 20000);

  std::size_t size() const { return facts_.size(); }
  std::size_t words() const { return (facts_.size() + 63) / 64; }
  const std::vector<int>& facts() const { return facts_; }
  /// True when the goal is unreachable even in the relaxation (some goal fact unlabelled).
  bool unreachable() const { return unreachable_; }

  /// acc := parent_acc ∪ {landmarks true in s}; parent_acc may be null (the start state).
  void accept(const std::uint64_t* parent_acc, const std::uint64_t* s, std::uint64_t* acc) const;
  /// The landmark-count value of `s` with accepted set `acc`.
  int count(const std::uint64_t* s, const std::uint64_t* acc) const;

 private:
  std::vector<int> facts_;     // landmark facts
  std::vector<char> is_goal_;  // per landmark
  bool unreachable_ = false;
};

}  // namespace asymov::symbolic
