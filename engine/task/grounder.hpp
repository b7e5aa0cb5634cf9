// Grounding: PDDL AST -> GroundTask (ground_task.hpp).
//
// 1. Normalisation. Each precondition, effect condition and the goal goes to negation normal
//    form; `imply` is rewritten; universal quantifiers are expanded over the (finite) objects of
//    their type; existential ones become extra parameters; disjunctions are split into
//    disjunctive normal form (one ground operator per disjunct, at most `max_dnf` of them per
//    formula). Effects become flat lists of (quantified variables, condition, literal).
// 2. Reachability. A Datalog-style fixpoint over the delete relaxation, driven by a queue of
//    facts: each newly reached fact is joined with the rules whose bodies mention its
//    predicate, against the facts reached before it, so each instantiation is found when its
//    last precondition becomes reachable. Negative and numeric conditions are ignored here
//    (an over-approximation) except on static predicates, which are exact.
// 3. Instantiation of the reachable operators, folding static facts and static numeric
//    fluents, compiling negative conditions into complement facts and action costs from the
//    metric.
//
// Limits (README "Limits"): each count is checked as it grows, and where a count is known before
// it is built it is checked first — a universal quantifier's expansion (the product of its
// variables' domains times the nodes of its body), the free parameters of an action (their
// domains' product) and the free variables of a `forall` effect — so an input far over a limit
// trips at once, at the action, instead of after it has filled the memory up to the limit.
#pragma once

#include <optional>

#include "common/budget.hpp"
#include "common/diagnostic.hpp"
#include "pddl/ast.hpp"
#include "task/ground_task.hpp"

namespace asymov::task {

struct GroundOptions {
  /// Widest DNF accepted for one formula (disjuncts); wider is an InputTooLarge error.
  std::size_t max_dnf = 4096;
  /// Most ground operators accepted; more is an InputTooLarge error.
  std::size_t max_operators = 5'000'000;
  /// Most reachable ground facts (atoms) accepted; more is an InputTooLarge error.
  std::size_t max_facts = 5'000'000;
  /// Most formula nodes made by normalisation (quantifiers expanded over the objects); more is
  /// an InputTooLarge error (~150 bytes each: the default bounds this stage near 1 GB).
  std::size_t max_formula_nodes = 5'000'000;
  /// Most ground effects and conditions over all operators (a `forall` effect over a million
  /// objects in each of a million operators); more is an InputTooLarge error.
  std::size_t max_ground_size = 50'000'000;
  /// Time, memory and cancellation (optional, not owned): the grounder counts the bytes of what
  /// it builds (atoms, operators, formula nodes, ground effects; a deterministic estimate, not
  /// the resident size) against the budget's memory limit and polls its deadline and cancel
  /// flag; a stop is a located error with GroundResult::stop set.
  Budget* budget = nullptr;
};

/// The defaults with the environment's overrides (a malformed value is ignored):
/// ASYMOV_GROUND_MAX_FACTS, ASYMOV_GROUND_MAX_OPERATORS, ASYMOV_GROUND_MAX_FORMULA_NODES,
/// ASYMOV_GROUND_MAX_SIZE.
GroundOptions default_ground_options();

struct GroundResult {
  std::optional<GroundTask> task;
  Diagnostic error;
  /// Time, Memory or Cancelled when grounding stopped on GroundOptions::budget (the error says
  /// where); None otherwise.
  Budget::Stop stop = Budget::Stop::None;
  bool ok() const { return task.has_value(); }
};

GroundResult ground(const pddl::Domain& domain, const pddl::Problem& problem,
                    const GroundOptions& options = default_ground_options());

}  // namespace asymov::task
