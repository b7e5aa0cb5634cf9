// Packed search states over a GroundTask, the registry that de-duplicates them, and the
// transition function (applicable operators, successor states).
//
// A state is `words()` 64-bit words: the fact bits, then one word per numeric variable (the
// double's bits; NaN canonicalised so equal states hash equally). States live contiguously in
// the registry and are named by a dense StateId; a search node is just that id plus parallel
// arrays, so memory per state is its packed size plus a few bytes.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

#include "task/ground_task.hpp"

namespace asymov::symbolic {

using StateId = std::uint32_t;
constexpr StateId kNoState = 0xffffffffu;

class StateLayout {
 public:
  explicit StateLayout(const task::GroundTask& t)
      : fact_words_((t.facts.size() + 63) / 64), num_vars_(t.num_vars.size()) {}
  std::size_t words() const { return fact_words_ + num_vars_; }
  std::size_t fact_words() const { return fact_words_; }
  std::size_t num_vars() const { return num_vars_; }

  static bool test(const std::uint64_t* s, int f) { return (s[f >> 6] >> (f & 63)) & 1u; }
  static void set(std::uint64_t* s, int f) { s[f >> 6] |= std::uint64_t{1} << (f & 63); }
  static void reset(std::uint64_t* s, int f) { s[f >> 6] &= ~(std::uint64_t{1} << (f & 63)); }
  double value(const std::uint64_t* s, int v) const {
    double d;
    std::memcpy(&d, s + fact_words_ + v, sizeof d);
    return d;
  }
  void set_value(std::uint64_t* s, int v, double d) const;
  /// The numeric values as a double array (they are stored as such).
  const double* values(const std::uint64_t* s) const {
    return reinterpret_cast<const double*>(s + fact_words_);
  }

 private:
  std::size_t fact_words_;
  std::size_t num_vars_;
};

/// De-duplicating store of packed states (open addressing on a hash of the words).
class StateRegistry {
 public:
  explicit StateRegistry(std::size_t words);
  /// Returns the id of `s` and whether it was new.
  std::pair<StateId, bool> insert(const std::uint64_t* s);
  const std::uint64_t* get(StateId id) const { return data_.data() + std::size_t{id} * words_; }
  std::size_t size() const { return count_; }
  std::size_t bytes() const { return data_.capacity() * 8 + table_.capacity() * 4; }
  void clear();

 private:
  std::uint64_t hash(const std::uint64_t* s) const;
  void grow();
  std::size_t words_;
  std::size_t count_ = 0;
  std::vector<std::uint64_t> data_;
  std::vector<StateId> table_;
  std::size_t mask_ = 0;
};

/// Applicability and application of operators. Read-only after construction; one instance
/// may serve many searches.
class Transitions {
 public:
  /// `walk_index` false: operators stay indexed under their rarest precondition, without the
  /// seeded walk that finds the one least often true (the same successors in the same order;
  /// for tasks built again and again, such as the hybrid planner's learned-condition tasks,
  /// where the walk costs more than it saves).
  explicit Transitions(const task::GroundTask& t, bool walk_index = true);
  const task::GroundTask& task() const { return task_; }
  const StateLayout& layout() const { return layout_; }

  void initial_state(std::vector<std::uint64_t>& out) const;
  bool is_goal(const std::uint64_t* s) const;
  bool applicable(const std::uint64_t* s, int op) const;
  /// Appends the operators applicable in `s`, in increasing id order.
  void applicable_ops(const std::uint64_t* s, std::vector<int>& out) const;
  /// Reusable buffers for apply(): one per thread of use.
  struct Scratch {
    std::vector<int> add, del;
    std::vector<std::pair<int, double>> num;
  };
  /// Writes the successor of `s` under `op` into `out` (words() words). PDDL semantics: every
  /// condition and value is read in `s`; deletes come before adds.
  void apply(const std::uint64_t* s, int op, std::uint64_t* out, Scratch& scratch) const;
  /// The cost of `op` in `s` (constant for most tasks; never negative).
  double cost(const std::uint64_t* s, int op) const;

 private:
  /// The fact preconditions of `op` hold in `s` (numeric ones not looked at).
  bool facts_hold(const std::uint64_t* s, int op) const {
    for (std::uint32_t i = pre_begin_[op]; i < pre_begin_[op + 1]; ++i) {
      if ((s[pre_word_[i]] & pre_mask_[i]) != pre_mask_[i]) return false;
    }
    return true;
  }
  bool numeric_hold(const std::uint64_t* s, int op) const;
  void index_by(const std::vector<int>& key);
  /// The walk of the constructor's `walk_index` (key: each operator's precondition so far).
  void walk_and_index(
      std::vector<int>& key,
      const std::vector<std::size_t>& uses);  // by_fact_: op o under fact key[o] (-1: none)

  const task::GroundTask& task_;
  StateLayout layout_;
  // Per operator, its fact preconditions grouped by state word (CSR: word index and mask), so
  // a test reads a few contiguous words instead of the operator record.
  std::vector<std::uint32_t> pre_begin_;
  std::vector<std::uint32_t> pre_word_;
  std::vector<std::uint64_t> pre_mask_;
  std::vector<std::uint8_t> has_num_pre_;
  // CSR: ops indexed by their rarest precondition (see the constructor)
  std::vector<std::uint32_t> by_fact_begin_;
  std::vector<int> by_fact_;
  std::vector<int> no_fact_pre_;
  std::vector<std::uint64_t> goal_mask_;
};

}  // namespace asymov::symbolic
