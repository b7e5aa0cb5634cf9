// Plan files and plan validation against the PDDL itself (not the ground task), so a plan
// found by our search is checked by code that shares nothing with grounding or search.
//
// Plan format (IPC): one `(action arg ...)` per line; `;` comments; an optional `N:` time
// prefix and `[D]` duration suffix are accepted and ignored.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/diagnostic.hpp"
#include "pddl/ast.hpp"

namespace asymov::symbolic {

struct PlanStep {
  std::string action;
  std::vector<std::string> args;
  int line = 0, col = 0;
};

struct PlanParse {
  std::optional<std::vector<PlanStep>> steps;
  Diagnostic error;
};

PlanParse parse_plan_text(std::string_view text, const std::string& file);
PlanParse parse_plan_file(const std::string& path);

struct Validation {
  bool valid = false;
  /// When invalid: the step that fails (0-based), or the number of steps when the goal fails,
  /// or -1 when the plan does not fit the domain (see `error`).
  int failed_step = -1;
  std::string message;  ///< why it fails, e.g. "precondition (clear b) is false"
  Diagnostic error;     ///< located error for unknown actions / objects / arity
  double metric = 0;    ///< metric value (plan length when the problem has no metric)
  bool has_metric = false;
};

Validation validate_plan(const pddl::Domain& domain, const pddl::Problem& problem,
                         const std::vector<PlanStep>& plan, const std::string& plan_file);

}  // namespace asymov::symbolic
