// Shared helpers of the unit tests: loading the tiny tasks of tests/data, looking facts and
// operators up by name, turning a search plan into plan steps for the validator.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "pddl/parser.hpp"
#include "symbolic/search.hpp"
#include "symbolic/state.hpp"
#include "symbolic/validate.hpp"
#include "task/grounder.hpp"

#ifndef ASYMOV_TEST_DATA
#error "ASYMOV_TEST_DATA (tests/data) must be defined by the build"
#endif

namespace asymov::test {

inline std::string data_path(const std::string& rel) {
  return std::string(ASYMOV_TEST_DATA) + "/" + rel;
}

/// A parsed and grounded task. Held by pointer: Transitions keep a reference to `task`.
struct Loaded {
  pddl::Domain domain;
  pddl::Problem problem;
  task::GroundTask task;
};

/// Grounds a parsed domain + problem, or adds a test failure naming the error and returns null.
inline std::unique_ptr<Loaded> ground_parsed(pddl::ParseResult<pddl::Domain> d,
                                             pddl::ParseResult<pddl::Problem> p,
                                             const task::GroundOptions& opt = {}) {
  auto g = task::ground(*d.value, *p.value, opt);
  if (!g.ok()) {
    ADD_FAILURE() << "task does not ground: " << g.error.str();
    return nullptr;
  }
  auto out = std::make_unique<Loaded>();
  out->domain = std::move(*d.value);
  out->problem = std::move(*p.value);
  out->task = std::move(*g.task);
  return out;
}

/// Parses and grounds `domain` + `problem` (paths relative to tests/data); on any error adds
/// a test failure naming it and returns null.
inline std::unique_ptr<Loaded> load(const std::string& domain, const std::string& problem,
                                    const task::GroundOptions& opt = {}) {
  auto d = pddl::parse_domain_file(data_path(domain));
  if (!d.ok()) {
    ADD_FAILURE() << "domain does not parse: " << d.error.str();
    return nullptr;
  }
  auto p = pddl::parse_problem_file(data_path(problem), *d.value);
  if (!p.ok()) {
    ADD_FAILURE() << "problem does not parse: " << p.error.str();
    return nullptr;
  }
  return ground_parsed(std::move(d), std::move(p), opt);
}

/// The same from PDDL texts (`name` names them in error messages).
inline std::unique_ptr<Loaded> load_text(const std::string& domain, const std::string& problem,
                                         const std::string& name = "text") {
  auto d = pddl::parse_domain_text(domain, name + "-domain");
  if (!d.ok()) {
    ADD_FAILURE() << "domain does not parse: " << d.error.str();
    return nullptr;
  }
  auto p = pddl::parse_problem_text(problem, name + "-problem", *d.value);
  if (!p.ok()) {
    ADD_FAILURE() << "problem does not parse: " << p.error.str();
    return nullptr;
  }
  return ground_parsed(std::move(d), std::move(p));
}

/// `dir/domain.pddl` + `dir/problem`.
inline std::unique_ptr<Loaded> load_dir(const std::string& dir,
                                        const std::string& problem = "p01.pddl") {
  return load(dir + "/domain.pddl", dir + "/" + problem);
}

inline int fact_id(const task::GroundTask& t, const std::string& name) {
  auto it = std::find(t.facts.begin(), t.facts.end(), name);
  return it == t.facts.end() ? -1 : static_cast<int>(it - t.facts.begin());
}

inline int op_id(const task::GroundTask& t, const std::string& name) {
  for (std::size_t i = 0; i < t.ops.size(); ++i) {
    if (t.ops[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

inline std::size_t count_ops(const task::GroundTask& t, const std::string& schema_prefix) {
  return static_cast<std::size_t>(std::count_if(t.ops.begin(), t.ops.end(), [&](const auto& op) {
    return op.name.rfind("(" + schema_prefix + " ", 0) == 0 || op.name == "(" + schema_prefix + ")";
  }));
}

inline std::vector<std::string> fact_names(const task::GroundTask& t, const std::vector<int>& ids) {
  std::vector<std::string> out;
  for (int f : ids) out.push_back(t.facts.at(static_cast<std::size_t>(f)));
  std::sort(out.begin(), out.end());
  return out;
}

/// The plan as validator steps: operator names parsed as plan lines, goal operators dropped.
inline std::vector<symbolic::PlanStep> plan_steps(const task::GroundTask& t,
                                                  const std::vector<int>& plan) {
  std::vector<symbolic::PlanStep> steps;
  for (int o : plan) {
    const auto& op = t.ops.at(static_cast<std::size_t>(o));
    if (op.is_goal_op) continue;
    auto parsed = symbolic::parse_plan_text(op.name, "<plan>");
    EXPECT_TRUE(parsed.steps && parsed.steps->size() == 1) << op.name;
    if (parsed.steps && !parsed.steps->empty()) steps.push_back((*parsed.steps)[0]);
  }
  return steps;
}

inline std::vector<std::string> plan_names(const task::GroundTask& t,
                                           const std::vector<int>& plan) {
  std::vector<std::string> out;
  for (int o : plan) out.push_back(t.ops.at(static_cast<std::size_t>(o)).name);
  return out;
}

inline symbolic::PlanParse parse_plan(std::string_view text) {
  return symbolic::parse_plan_text(text, "test.plan");
}

/// Validates `text` (IPC plan format) against the loaded task.
inline symbolic::Validation validate_text(const Loaded& l, std::string_view text) {
  auto pp = parse_plan(text);
  EXPECT_TRUE(pp.steps.has_value()) << pp.error.str();
  if (!pp.steps) return {};
  return symbolic::validate_plan(l.domain, l.problem, *pp.steps, "test.plan");
}

/// Operator ids for a plan written as operator names, in order; -1 for unknown names.
inline std::vector<int> ops_by_name(const task::GroundTask& t,
                                    const std::vector<std::string>& names) {
  std::vector<int> out;
  for (const auto& n : names) out.push_back(op_id(t, n));
  return out;
}

inline std::vector<std::uint64_t> initial_state(const symbolic::Transitions& tr) {
  std::vector<std::uint64_t> s;
  tr.initial_state(s);
  return s;
}

/// The state reached from the initial state by `plan` (which must be applicable).
inline std::vector<std::uint64_t> state_after(const symbolic::Transitions& tr,
                                              const std::vector<int>& plan) {
  std::vector<std::uint64_t> s, next(tr.layout().words());
  tr.initial_state(s);
  symbolic::Transitions::Scratch scratch;
  for (int o : plan) {
    EXPECT_GE(o, 0);
    if (o < 0) break;
    EXPECT_TRUE(tr.applicable(s.data(), o)) << tr.task().ops[static_cast<std::size_t>(o)].name;
    tr.apply(s.data(), o, next.data(), scratch);
    s.swap(next);
  }
  return s;
}

inline bool holds(const symbolic::Transitions& tr, const std::vector<std::uint64_t>& s,
                  const std::string& fact) {
  const int f = fact_id(tr.task(), fact);
  EXPECT_GE(f, 0) << "no fact " << fact;
  return f >= 0 && symbolic::StateLayout::test(s.data(), f);
}

}  // namespace asymov::test
