// What the PDDL commands share (cmd_pddl.cpp: pddl-plan, validate DOMAIN PROBLEM PLAN) with the
// hybrid plan's validation (cmd_validate.cpp: validate SCENARIO PLAN.json, whose actions are
// checked against the scenario's PDDL).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/diagnostic.hpp"
#include "pddl/parser.hpp"
#include "symbolic/validate.hpp"

namespace asymov::app {

struct LoadedPddl {
  std::optional<pddl::Domain> domain;
  std::optional<pddl::Problem> problem;
};

/// Reads a domain and its problem; on an error prints it and returns its exit code, else 0.
int load_pddl(const std::string& domain_file, const std::string& problem_file,
              const pddl::ParseLimits& limits, LoadedPddl& out);
/// Prints the diagnostic (stderr) and returns its exit code.
int report(const Diagnostic& d);
/// Prints every diagnostic (stderr) and returns the first one's exit code, or a missing
/// file's: a missing or unsupported file says more than a syntax error found because of it.
int report_all(const std::vector<Diagnostic>& ds);
/// 0 when `v` found `steps` (read from `plan`) valid; else prints where and why it fails
/// (`plan`:line:col of the failing step) and returns the invalid-plan exit code.
int report_validation(const symbolic::Validation& v, const std::vector<symbolic::PlanStep>& steps,
                      const std::string& plan);
/// A cost or metric as the plans print it: integers without a decimal point, else %.6g.
std::string plan_number(double v);

}  // namespace asymov::app
