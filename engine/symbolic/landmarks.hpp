// Fact and disjunctive landmarks of the delete relaxation and the landmark-count heuristic
// with its preferred operators (as in LAMA).
//
// Fact landmarks are found by Zhu & Givan's label propagation over the relaxed planning graph
// from the start state: LM(f) = {f} ∪ ⋂_{o adds f} ⋃_{p ∈ pre(o)} LM(p), to a fixpoint, with
// LM(f) = {f} for facts true at the start. Every fact in ⋃_{g ∈ goal} LM(g) must become true
// on every plan. Numeric conditions are ignored, which only keeps more operators (sound).
// Disjunctive landmarks come from backchaining (Richter, Helmert & Westphal): when every first
// achiever of a landmark needs some fact of one predicate, the set of those facts (at most 4,
// none true at the start nor a fact landmark) is one, and is backchained from in turn.
//
// Orderings: natural (p in LM(l): p is true before l on every path from the start) and
// greedy-necessary (p ->gn l: p is a precondition of every first achiever of l, a relaxed
// operator adding l reachable without l, so p must hold right before l first becomes true;
// a disjunction is ->gn the landmark it was found from).
//
// The count heuristic is path-dependent (LAMA): a state's accepted set is its parent's plus the
// landmarks true in it (a disjunction: some fact of it); h = landmarks not yet accepted +
// accepted fact landmarks false now that are required again (goals, and p ->gn l with l not
// accepted). Its preferred operators are the applicable ones achieving an interesting landmark:
// one not accepted whose predecessors (natural and greedy-necessary) all are, or one required
// again.
//
// Optionally (SearchOptions::reasonable_orders, off by default: over the shared suite they cost
// more expansions than they save), reasonable orderings A ->r B between fact landmarks, as Fast
// Downward approximates Hoffmann, Porteous & Sebastia's: A interferes with B (they are mutex,
// every achiever of A deletes B, or every one adds a fact mutex with B), and B is a goal, or
// B ->gn C with A a predecessor (or one's ancestor) of C. Mutexes are the pairs that the
// initial state and every operator preserve (mutex_pairs in landmarks.cpp). A landmark with a
// reasonable predecessor not accepted yet is pending, and stays pending while false once it
// was (it must be achieved again after it): pending landmarks count, as FD's future ones.
#pragma once

#include <cstdint>
#include <vector>

#include "symbolic/relaxed.hpp"
#include "symbolic/state.hpp"

namespace asymov::symbolic {

/// Pairs of facts never true together in a state reachable from the task's initial state, as
/// a symmetric bit matrix: row f is (facts + 63) / 64 words, bit q set when {f, q} is mutex.
/// Empty when the task is too large for it (over 8192 facts, or too much work per sweep).
std::vector<std::uint64_t> mutex_pairs(const task::GroundTask& t);

class Landmarks {
 public:
  /// Finds the landmarks for plans from `start`. Gives up (size() == 0) when the task has more
  /// than `max_facts` facts, where the label sets would cost too much memory.
  /// With `reasonable`, also reasonable orderings (see above).
  Landmarks(const Transitions& tr, const std::uint64_t* start, std::size_t max_facts = 20000,
            bool reasonable = false);

  /// Landmarks found: facts, then disjunctions of facts.
  std::size_t size() const { return is_goal_.size(); }
  std::size_t disjunctive() const { return num_disjunctive_; }
  /// Words of a state's landmark record (accept(), count(), preferred()): the accepted set,
  /// then, with reasonable orderings, the pending set.
  std::size_t words() const { return acc_words() * (r_parent_.empty() ? 1 : 2); }
  /// True when the goal is unreachable even in the relaxation (some goal fact unlabelled).
  bool unreachable() const { return unreachable_; }

  /// acc := parent_acc ∪ {landmarks true in s}; parent_acc may be null (the start state).
  void accept(const std::uint64_t* parent_acc, const std::uint64_t* s, std::uint64_t* acc) const;
  /// The landmark-count value of `s` with accepted set `acc`.
  int count(const std::uint64_t* s, const std::uint64_t* acc) const;
  /// The operators of `ops` (applicable in `s`, increasing ids) that achieve an interesting
  /// landmark of `s` with accepted set `acc`, in the same order. Not thread-safe (scratch).
  void preferred(const task::GroundTask& t, const std::uint64_t* s, const std::uint64_t* acc,
                 const std::vector<int>& ops, std::vector<int>& out) const;
  /// Greedy-necessary orderings found (natural ones are all pairs p in LM(l)).
  std::size_t gn_orderings() const { return gn_child_.size(); }
  /// Reasonable orderings found, and whether mutexes were computed for them.
  std::size_t reasonable_orderings() const { return r_parent_.size(); }
  bool has_mutexes() const { return has_mutexes_; }

 private:
  std::size_t acc_words() const { return (is_goal_.size() + 63) / 64; }
  void add_reasonable_orderings(const task::GroundTask& t, const std::uint64_t* start,
                                std::size_t num_fact_lms, const std::vector<int>& lm_fact,
                                const std::vector<std::vector<int>>& parents,
                                const std::vector<std::vector<int>>& gn_parents);
  bool required_again(std::size_t i, const std::uint64_t* acc) const;
  bool holds(std::size_t i, const std::uint64_t* s) const;  // some fact of landmark i is true

  std::vector<std::uint32_t> lm_begin_;  // CSR: landmark -> its facts (one for fact landmarks)
  std::vector<int> lm_facts_;
  std::vector<char> is_goal_;  // per landmark
  std::size_t num_disjunctive_ = 0;
  std::vector<std::uint32_t> fact_lm_begin_;  // CSR: fact -> landmarks containing it
  std::vector<int> fact_lm_;
  std::vector<std::uint64_t> parents_;  // per landmark: words() words, its natural predecessors
  std::vector<std::uint32_t> gn_child_begin_;  // CSR: landmark p -> landmarks l with p ->gn l
  std::vector<int> gn_child_;
  std::vector<std::uint32_t> r_parent_begin_;  // CSR: landmark B -> A with A ->r B
  std::vector<int> r_parent_;
  bool has_mutexes_ = false;
  mutable std::vector<char> interesting_;  // preferred()'s scratch, per landmark
  bool unreachable_ = false;
};

}  // namespace asymov::symbolic

namespace asymov::symbolic {

/// The LM-cut heuristic (Helmert & Domshlak 2009): admissible, and on most tasks far closer to
/// the optimum than h_max, so A* proves optima h_max cannot reach in time.
///
/// Each round computes h_max under the current (reduced) costs, takes every operator's
/// precondition of highest h_max as its supporter, and finds the cut between the facts that
/// reach the goal through zero-cost supporter edges (the goal zone) and those reached from the
/// state without entering it: a disjunctive action landmark. Its cheapest operator's cost is
/// added to h and taken off every operator of the cut; rounds end when h_max of the goal is 0.
///
/// Defined for tasks without conditional effects, numeric conditions or effects, and
/// state-dependent costs (supported() is false otherwise: a split conditional operator would
/// be counted once per effect, which is not admissible). Costs are the operators' own (unit
/// for plan length); goal operators of disjunctive goals cost 0. Allocation-free after
/// construction.
class LmCut {
 public:
  explicit LmCut(const Transitions& tr);
  bool supported() const { return supported_; }
  /// The LM-cut value of `s`, or kInfinity when the goal is relaxed-unreachable.
  double evaluate(const std::uint64_t* s);

 private:
  void hmax(const std::uint64_t* s);
  void hmax_decrease();  // after a cut: h_max under the reduced costs, from the cut's operators

  bool supported_ = true;
  int num_facts_ = 0;  // facts, then the artificial goal fact G and start fact I
  int goal_fact_ = 0, start_fact_ = 0;
  std::vector<double> base_cost_;  // per operator (the goal operator last)
  std::vector<std::uint32_t> pre_begin_, add_begin_;
  std::vector<int> pre_, add_;
  std::vector<std::uint32_t> pre_of_begin_, adder_begin_;  // CSR: fact -> ops
  std::vector<int> pre_of_, adder_;
  // per evaluation
  std::vector<double> cost_, hmax_, op_hmax_;
  std::vector<int> unsat_, pcf_;
  std::vector<std::uint8_t> zone_, reached_, in_cut_;
  std::vector<std::pair<double, int>> heap_;
  std::vector<int> stack_, cut_;
};

}  // namespace asymov::symbolic
