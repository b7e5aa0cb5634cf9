// The ground task: what every search and heuristic works on.
//
// Produced from a PDDL domain + problem by `ground()` (grounder.hpp): ADL is normalised
// (quantifiers expanded or lifted to parameters, disjunctions split into several operators,
// negative preconditions compiled into complement facts, disjunctive goals into zero-cost goal
// operators), static facts and static numeric fluents are folded away, and only operators
// reachable in the delete-relaxation from the initial state are kept.
//
// Facts are dense ints [0, facts.size()); numeric variables dense ints; numeric expressions are
// small postfix programs. All of it is plain data, built once and read concurrently.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pddl/ast.hpp"

namespace asymov::task {

/// Postfix program over numeric variables.
struct NumExpr {
  /// Deepest evaluation stack a program may need; the grounder rejects deeper expressions.
  static constexpr int kMaxStack = 512;
  enum class Op : std::uint8_t { Const, Var, Add, Sub, Mul, Div, Neg };
  struct Instr {
    Op op;
    int var;       // Var
    double value;  // Const
  };
  std::vector<Instr> code;

  bool is_const() const { return code.size() == 1 && code[0].op == Op::Const; }
  double const_value() const { return code[0].value; }
  /// Evaluates with the given variable values; NaN (undefined) propagates.
  double eval(const double* values) const;
  /// Appends the numeric variables read.
  void collect_vars(std::vector<int>& out) const;
  std::string str(const std::vector<std::string>& var_names) const;
};

/// `lhs CMP rhs`.
struct NumCondition {
  pddl::CompareOp cmp = pddl::CompareOp::Eq;
  NumExpr lhs, rhs;
  bool holds(const double* values) const;
  std::string str(const std::vector<std::string>& var_names) const;
};

struct NumEffect {
  pddl::AssignOp op = pddl::AssignOp::Assign;
  int var = -1;
  NumExpr value;
};

/// An effect that fires when its condition holds in the state the operator is applied in.
struct CondEffect {
  std::vector<int> cond;      ///< facts that must hold
  std::vector<int> num_cond;  ///< indices into GroundTask::num_conditions
  std::vector<int> add, del;
  std::vector<NumEffect> num;
};

struct Operator {
  std::string name;           ///< "(schema arg ...)" as printed in plans
  std::vector<int> pre;       ///< facts (negative preconditions are complement facts)
  std::vector<int> num_pre;   ///< indices into GroundTask::num_conditions
  std::vector<int> add, del;  ///< unconditional; add and del are disjoint
  std::vector<NumEffect> num;
  std::vector<CondEffect> cond;
  double cost = 1;  ///< constant cost, when !cost_expr_used
  bool cost_is_const = true;
  NumExpr cost_expr;        ///< state-dependent cost (metric delta), when !cost_is_const
  bool is_goal_op = false;  ///< artificial: reaches the goal fact of a disjunctive goal
  int schema = -1;          ///< index of the PDDL action
};

struct GroundStats {
  std::size_t lifted_actions = 0;
  std::size_t ground_operators = 0;
  std::size_t pruned_unreachable_ops = 0;  ///< instantiations dropped as relaxed-unreachable
  std::size_t facts = 0;
  std::size_t static_facts = 0;  ///< folded away
  std::size_t complement_facts = 0;
  std::size_t numeric_vars = 0;
  std::size_t static_numeric = 0;
  std::size_t dropped_numeric = 0;  ///< numeric fluents no condition depends on (metric only)
  std::size_t num_conditions = 0;
};

struct GroundTask {
  std::vector<std::string> facts;     ///< "(pred a b)" or "(not (pred a b))"
  std::vector<int> complement;        ///< complement fact, or -1
  std::vector<std::string> num_vars;  ///< "(fn a b)"
  std::vector<NumCondition> num_conditions;
  std::vector<Operator> ops;
  std::vector<int> init;            ///< facts true initially
  std::vector<double> init_values;  ///< numeric values (NaN = undefined)
  std::vector<int> goal;
  std::vector<int> goal_num;  ///< indices into num_conditions
  bool unit_cost = true;      ///< all operator costs are 1 (plan length)
  bool has_numeric = false;
  /// How the plan cost is reported: the metric expression, made of total-time and fluents.
  std::string metric_description;
  GroundStats stats;
};

}  // namespace asymov::task
