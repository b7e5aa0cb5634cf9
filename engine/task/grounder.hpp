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
#pragma once

#include <optional>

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
};

struct GroundResult {
  std::optional<GroundTask> task;
  Diagnostic error;
  bool ok() const { return task.has_value(); }
};

GroundResult ground(const pddl::Domain& domain, const pddl::Problem& problem,
                    const GroundOptions& options = {});

}  // namespace asymov::task
