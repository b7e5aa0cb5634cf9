// Delete-relaxation heuristics: h_max, h_add and h_FF (a relaxed plan with helpful actions),
// with a numeric relaxation for numeric tasks.
//
// One generalised-Dijkstra exploration over "relaxed operators" (an operator's unconditional
// part, and each conditional effect with the operator's precondition added) serves all three:
// costs of facts combine by max (h_max) or by sum (h_add, and h_FF's best supporters). Numeric
// conditions are nodes of the same exploration: each numeric variable carries an interval that
// relaxed operators only widen (an increase by a positive amount may repeat, so it raises the
// upper bound to +inf; an assign adds its value's interval; Metric-FF's monotone relaxation
// made order-free), and a numeric condition becomes reached once some point of its intervals
// satisfies it. Repeated evaluation is allocation-free: every buffer is sized once and reset.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "symbolic/state.hpp"

namespace asymov::symbolic {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

class RelaxedHeuristic {
 public:
  enum class Kind { Max, Add, FF };

  /// `cost_plus_one` counts each action as cost + 1 (for satisficing search on tasks with
  /// zero-cost actions, as LAMA does); `unit` ignores costs (plan length).
  RelaxedHeuristic(const Transitions& tr, Kind kind, bool cost_plus_one = false, bool unit = false);

  /// The heuristic value of `s`, or kInfinity when the goal is relaxed-unreachable.
  double evaluate(const std::uint64_t* s);

  /// After evaluate() with Kind::FF: operators of the relaxed plan applicable in `s` (FF's
  /// helpful actions), in increasing id order.
  const std::vector<int>& preferred() const { return preferred_; }
  /// After evaluate() with Kind::FF: the operators of the relaxed plan.
  const std::vector<int>& relaxed_plan() const { return plan_ops_; }
  /// After evaluate() with Kind::FF: the relaxed plan's operators in order of the cost at which
  /// they fire in the exploration, ties by id — after the operators whose effects they need,
  /// but for ties among zero-cost ones (the order YAHSP's lookahead applies them in).
  std::vector<int> relaxed_plan_by_cost() const;
  /// After evaluate() with Kind::FF: whether `fact` is a subgoal of the relaxed plan (false in
  /// the evaluated state and needed by the plan). FF's helpful actions add such facts.
  bool is_subgoal(int fact) const { return mark_node_[fact] == epoch_; }
  Kind kind() const { return kind_; }
  /// h_FF's best supporter of a fact among achievers reaching it at the same h_add cost: the
  /// first to fire (false, the default, as Fast Downward) or the last (true). Values of all
  /// three kinds are the same either way; the relaxed plan and the helpful actions may differ.
  /// Only achievers with a positive cost are ever swapped in, so supporters stay acyclic.
  void set_supporter_ties_last(bool last) { ties_last_ = last; }
  std::uint64_t evaluations() const { return evaluations_; }

 private:
  struct Interval {
    double lo, hi;
  };
  struct ROp {
    int op;
    std::uint32_t pre_begin, pre_end;
    std::uint32_t add_begin, add_end;
    const std::vector<task::NumEffect>* num;  // may be null
  };
  void prune_irrelevant();
  // kFast: the specialisation for h_add / h_FF with bucketed costs and no numeric effects
  // (fast_), the common case; both give the same values and supporters.
  template <bool kFast>
  void fire(std::uint32_t rec, double acc);
  void push(double c, int node);
  void push_bucket(double c, int node);  // push() where the cost has a bucket
  void push_to_bucket(std::size_t k, int node);
  void tie(int fact, int r, bool positive);
  template <bool kFast>
  void settle(double c, int node);
  template <bool kFast>
  void explore_buckets();
  void sort_nodes(std::vector<int>& bucket);
  Interval eval_interval(const task::NumExpr& e) const;
  bool satisfiable(const task::NumCondition& c) const;
  void widen(int r, double c);
  void recheck(int var, int r, double c);
  double op_cost(int op) const;

  const Transitions& tr_;
  const task::GroundTask& task_;
  Kind kind_;
  bool plus_one_, unit_;
  bool ties_last_ = false;
  int num_facts_, num_nodes_, goal_rop_;
  std::vector<ROp> rops_;
  std::vector<int> pre_, add_;
  std::vector<std::uint32_t> cond_of_var_begin_;  // CSR: numeric var -> condition nodes
  std::vector<int> cond_of_var_;
  std::vector<int> no_pre_rops_;
  std::vector<int> var_cost_ops_;             // operators whose cost depends on the state
  std::vector<int> var_cost_rops_;            // relaxed ops of those operators
  bool any_num_effects_ = false;              // some relaxed op has numeric effects
  std::vector<std::uint32_t> readers_begin_;  // CSR: numeric var -> relaxed ops reading it
  std::vector<int> readers_;
  std::vector<std::uint8_t> fired_;  // per relaxed op, this evaluation
  std::vector<std::uint8_t> refired_;

  // per evaluation
  std::vector<double> cost_;    // per node
  std::vector<int> supporter_;  // per node: relaxed op
  // Per relaxed op, one record in rec_ (at rec_begin_[r]) read when it is visited and when it
  // fires: the index of the precondition it watches (of a node not settled yet in this
  // evaluation, or its last one to settle), its precondition and add counts, its id, its cost
  // in this evaluation (0 for the goal), then its preconditions and adds.
  static constexpr std::uint32_t kPos = 0, kNumPre = 1, kNumAdd = 2, kId = 3, kCost = 4, kHead = 6;
  void set_rec_cost(int r, double c);
  double settle_order_sum(const std::uint32_t* rec);
  std::vector<std::uint32_t> rec_;
  std::vector<std::uint32_t> rec_begin_;
  std::vector<std::uint32_t> watchers_begin_;  // per node: its watch list (record offsets)
  std::vector<std::uint32_t> watchers_size_;
  std::vector<std::uint32_t> watchers_;
  std::vector<std::uint32_t> settled_;  // per node: epoch_ of the evaluation that settled it
  std::vector<double> pre_costs_;       // settle_order_sum's scratch
  // per fact: the settle (event_id_) in which its supporter fired, and whether that one has
  // a positive cost
  std::vector<std::uint32_t> event_;
  std::vector<std::uint8_t> positive_;
  std::uint32_t event_id_ = 0;
  void next_event() {
    if (++event_id_ == 0) {  // wrapped: no fact's event may look current
      std::fill(event_.begin(), event_.end(), 0);
      event_id_ = 1;
    }
  }
  std::vector<double> op_cost_;               // per operator, in this state
  std::vector<Interval> iv_;                  // per numeric var
  std::vector<std::pair<double, int>> heap_;  // the queue (or, with buckets, keys beyond them)
  // With integral constant costs, the queue is buckets of nodes (and numeric pseudo-nodes)
  // indexed by cost, popped in the heap's order, (cost, node) ascending: the same values and
  // supporters.
  static constexpr std::size_t kMaxBuckets = std::size_t{1} << 18;
  bool buckets_on_ = false;
  bool fast_ = false;  // buckets_on_, not h_max, no numeric effects
  std::vector<std::vector<int>> buckets_;
  std::vector<int> extra_;                // min-heap: nodes pushed at the cost being settled
  std::vector<std::uint64_t> node_bits_;  // sort_nodes' scratch, all zero between calls
  std::size_t cur_bucket_ = 0, top_bucket_ = 0;
  bool in_bucket_ = false;
  std::vector<std::uint32_t> mark_node_, mark_op_;
  std::uint32_t epoch_ = 0;
  std::vector<int> stack_, preferred_, plan_ops_;
  std::vector<double>
      plan_level_;  // per plan_ops_ entry: the cost of the fact it was first chosen for
  const std::uint64_t* state_ = nullptr;
  bool goal_reached_ = false;
  std::uint64_t evaluations_ = 0;
};

}  // namespace asymov::symbolic
