// `asymov pddl-plan` and `asymov validate` (a symbolic plan against PDDL; a hybrid plan file
// against its scenario, validate_hybrid, is cmd_validate.cpp's, in asymov-geometry: face.hpp).
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "common/atomic_write.hpp"
#include "common/budget.hpp"
#include "common/diagnostic.hpp"
#include "ground_limit_flags.hpp"
#include "pddl/parser.hpp"
#include "pddl_cli.hpp"
#include "symbolic/search.hpp"
#include "symbolic/validate.hpp"
#include "task/grounder.hpp"

namespace asymov::app {

int report(const Diagnostic& d) {
  std::fprintf(stderr, "%s\n", d.str().c_str());
  return static_cast<int>(d.exit_code());
}

int report_all(const std::vector<Diagnostic>& ds) {
  int rc = 0;
  for (const Diagnostic& d : ds) {
    const int c = report(d);
    if (rc == 0 || c == static_cast<int>(ExitCode::MissingFile)) rc = c;
  }
  return rc;
}

int report_validation(const symbolic::Validation& v, const std::vector<symbolic::PlanStep>& steps,
                      const std::string& plan) {
  if (!v.error.message.empty()) {
    std::fprintf(stderr, "%s\n", v.error.str().c_str());
    return static_cast<int>(ExitCode::InvalidPlan);
  }
  if (v.valid) return 0;
  if (v.failed_step >= 0 && v.failed_step < static_cast<int>(steps.size())) {
    const auto& st = steps[static_cast<std::size_t>(v.failed_step)];
    std::fprintf(stderr, "%s:%d:%d: plan invalid at %s\n", plan.c_str(), st.line, st.col,
                 v.message.c_str());
  } else {
    std::fprintf(stderr, "%s: plan invalid: %s\n", plan.c_str(), v.message.c_str());
  }
  return static_cast<int>(ExitCode::InvalidPlan);
}

std::string plan_number(double v) {
  char buf[64];
  if (std::fabs(v - std::round(v)) < 1e-9 && std::fabs(v) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
  } else {
    std::snprintf(buf, sizeof buf, "%.6g", v);
  }
  return buf;
}

int load_pddl(const std::string& dfile, const std::string& pfile, const pddl::ParseLimits& lim,
              LoadedPddl& out) {
  auto d = pddl::parse_domain_file(dfile, lim);
  if (!d.ok()) return report(d.error);
  out.domain = std::move(d.value);
  auto p = pddl::parse_problem_file(pfile, *out.domain, lim);
  if (!p.ok()) return report(p.error);
  out.problem = std::move(p.value);
  return 0;
}

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

long peak_rss_kb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

struct PlanArgs {
  std::string domain, problem, plan_file, search = "gbfs", heuristic = "auto";
  double timeout = 0, weight = 3;
  std::uint64_t memory_mb = 8192;
  bool stats = false, no_improve = false, no_preferred = false;
  bool no_symmetry = false, no_lookahead = false, no_race = false;
  int max_nesting = 256, threads = 0;
  LimitFlags limits;
};

int run_pddl_plan(const PlanArgs& a) {
  const auto t0 = Clock::now();
  pddl::ParseLimits lim;
  lim.max_nesting = a.max_nesting;
  LoadedPddl in;
  if (int rc = load_pddl(a.domain, a.problem, lim, in)) return rc;
  const double t_parse = since(t0);

  // One budget for grounding and search: --timeout from the start, --memory-limit against
  // each one's own count of what it builds.
  Budget budget;
  budget.set_timeout(a.timeout > 0 ? std::max(0.0, a.timeout - since(t0)) + 1e-9 : 0);
  if (a.memory_mb && a.memory_mb < (std::uint64_t{1} << 40))
    budget.set_memory_limit_bytes(a.memory_mb << 20);

  const auto t1 = Clock::now();
  task::GroundOptions gopt = ground_options(a.limits);
  gopt.budget = &budget;
  auto g = task::ground(*in.domain, *in.problem, gopt);
  if (!g.ok()) {
    std::fprintf(stderr, "%s\n", g.error.str().c_str());
    switch (g.stop) {
      case Budget::Stop::Time:
        return static_cast<int>(ExitCode::TimeLimit);
      case Budget::Stop::Memory:
        return static_cast<int>(ExitCode::MemoryLimit);
      case Budget::Stop::Cancelled:
        return static_cast<int>(ExitCode::Cancelled);
      default:
        return static_cast<int>(g.error.exit_code());
    }
  }
  const task::GroundTask& task = *g.task;
  const double t_ground = since(t1);

  symbolic::SearchOptions opt;
  opt.algorithm = a.search == "ehc"      ? symbolic::Algorithm::Ehc
                  : a.search == "astar"  ? symbolic::Algorithm::Astar
                  : a.search == "wastar" ? symbolic::Algorithm::Wastar
                                         : symbolic::Algorithm::Gbfs;
  std::string h = a.heuristic;
  if (h == "auto") h = opt.algorithm == symbolic::Algorithm::Astar ? "lmcut" : "ff";
  opt.heuristic = h == "add"     ? symbolic::HeuristicKind::Add
                  : h == "lmcut" ? symbolic::HeuristicKind::LmCut
                  : h == "max"   ? symbolic::HeuristicKind::Max
                  : h == "blind" ? symbolic::HeuristicKind::Blind
                                 : symbolic::HeuristicKind::FF;
  opt.weight = a.weight;
  opt.improve = !a.no_improve;
  opt.preferred = !a.no_preferred;
  opt.symmetry = !a.no_symmetry;
  if (a.no_lookahead) opt.lookahead_probe = 0;
  opt.race = !a.no_race;
  opt.threads = a.threads;

  symbolic::Transitions tr(task);
  symbolic::Searcher searcher(tr);
  const auto t2 = Clock::now();
  symbolic::SearchResult res = searcher.solve(opt, budget);
  const double t_search = since(t2);

  auto print_stats = [&] {
    if (!a.stats) return;
    const auto& s = task.stats;
    std::printf("; parse: %.4f s\n; ground: %.4f s\n; search: %.4f s\n", t_parse, t_ground,
                t_search);
    std::printf("; lifted actions: %zu\n; ground operators: %zu (pruned as unreachable: %zu)\n",
                s.lifted_actions, s.ground_operators, s.pruned_unreachable_ops);
    std::printf("; facts: %zu (static facts folded: %zu, complement facts: %zu)\n", s.facts,
                s.static_facts, s.complement_facts);
    std::printf(
        "; numeric variables: %zu (static folded: %zu, metric-only dropped: %zu), numeric "
        "conditions: %zu\n",
        s.numeric_vars, s.static_numeric, s.dropped_numeric, s.num_conditions);
    std::printf("; cost model: %s\n", task.metric_description.c_str());
    const auto& r = res.stats;
    std::printf("; search: %s, heuristic %s, initial h = %s\n", symbolic::to_string(opt.algorithm),
                symbolic::to_string(opt.heuristic), plan_number(r.initial_h).c_str());
    std::printf("; expanded: %llu\n; generated: %llu\n; evaluated: %llu (%.0f per second)\n",
                static_cast<unsigned long long>(r.expanded),
                static_cast<unsigned long long>(r.generated),
                static_cast<unsigned long long>(r.evaluated),
                r.search_seconds > 0 ? static_cast<double>(r.evaluated) / r.search_seconds : 0.0);
    if (r.lookaheads > 0)
      std::printf("; lookahead states: %llu\n", static_cast<unsigned long long>(r.lookaheads));
    if (r.raced && res.status == symbolic::SearchStatus::Solved) {
      const auto lag = static_cast<unsigned long long>(opt.race_after);
      const auto at = static_cast<unsigned long long>(r.race_expansions);
      if (r.race_second_won)
        std::printf(
            "; race: the second configuration's plan (first-achiever ties; started "
            "after the first's %llu expansions, found after %llu of its own); the "
            "first had none after %llu\n",
            lag, at, lag + at);
      else
        std::printf(
            "; race: the first configuration's plan, found after %llu expansions; the "
            "second (first-achiever ties, started after %llu) had none after %llu\n",
            at, lag, at - std::min(at, lag));
    }
    if (res.status == symbolic::SearchStatus::Solved) {
      std::printf("; first plan: cost %s after %.4f s; improvement phases: %d\n",
                  plan_number(r.first_plan_cost).c_str(), r.first_plan_seconds,
                  r.improvement_phases);
    }
    std::printf("; states: %llu\n; peak memory: %ld KB resident\n",
                static_cast<unsigned long long>(r.states), peak_rss_kb());
  };

  switch (res.status) {
    case symbolic::SearchStatus::Solved:
      break;
    case symbolic::SearchStatus::Unsolvable:
      std::printf(
          "; no plan: the goal is unreachable even when deletes are ignored (proven unsolvable)\n");
      print_stats();
      return static_cast<int>(ExitCode::Unsolvable);
    case symbolic::SearchStatus::Exhausted:
      std::printf("; no plan: search space exhausted\n");
      print_stats();
      return static_cast<int>(ExitCode::Exhausted);
    case symbolic::SearchStatus::TimeLimit:
      std::printf("; no plan: time limit of %g s reached\n", a.timeout);
      print_stats();
      return static_cast<int>(ExitCode::TimeLimit);
    case symbolic::SearchStatus::MemoryLimit:
      std::printf("; no plan: memory limit of %llu MB reached\n",
                  static_cast<unsigned long long>(a.memory_mb));
      print_stats();
      return static_cast<int>(ExitCode::MemoryLimit);
    case symbolic::SearchStatus::StepLimit:
      std::printf("; no plan: step limit reached\n");
      print_stats();
      return static_cast<int>(ExitCode::StepLimit);
    case symbolic::SearchStatus::Cancelled:
      print_stats();
      return static_cast<int>(ExitCode::Cancelled);
  }

  // The plan, checked by the independent validator before anyone sees it.
  std::string text;
  for (int o : res.plan) {
    if (!task.ops[o].is_goal_op) text += task.ops[o].name + "\n";
  }
  const std::vector<symbolic::PlanStep> steps = *symbolic::parse_plan_text(text, "<plan>").steps;
  const symbolic::Validation v = symbolic::validate_plan(*in.domain, *in.problem, steps, "<plan>");
  if (!v.valid) {
    std::fprintf(
        stderr,
        "asymov: internal error: the plan found does not validate: %s%s (please report it)\n",
        v.message.c_str(), v.error.message.c_str());
    return static_cast<int>(ExitCode::Internal);
  }
  text += "; cost = " + plan_number(v.has_metric ? v.metric : static_cast<double>(steps.size())) +
          " (" + (v.has_metric ? "metric" : "plan length") + ")\n";
  std::fputs(text.c_str(), stdout);
  print_stats();
  if (!a.plan_file.empty()) {
    std::string err;
    if (!write_file_atomic(a.plan_file, text, err)) {
      std::fprintf(stderr, "%s\n", err.c_str());
      return static_cast<int>(ExitCode::MissingFile);
    }
  }
  return 0;
}

}  // namespace

Runner add_pddl_plan(CLI::App& app) {
  auto a = std::make_shared<PlanArgs>();
  app.add_option("domain", a->domain, "PDDL domain file")->required();
  app.add_option("problem", a->problem, "PDDL problem file")->required();
  app.add_option("--search", a->search,
                 "gbfs (lazy greedy best-first with helpful actions, then "
                 "anytime improvement), ehc (FF's enforced hill-climbing), "
                 "astar, wastar")
      ->check(CLI::IsMember({"gbfs", "ehc", "astar", "wastar"}))
      ->capture_default_str();
  app.add_option("--heuristic", a->heuristic,
                 "ff, add, max (admissible), lmcut (admissible, stronger; h_max on tasks with "
                 "conditional effects or numeric conditions), blind; auto = lmcut for astar, "
                 "ff otherwise")
      ->check(CLI::IsMember({"auto", "ff", "add", "max", "lmcut", "blind"}))
      ->capture_default_str();
  app.add_option("--weight", a->weight, "weight of h in wastar (f = g + w h)")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  app.add_option("--plan", a->plan_file, "also write the plan to this file (atomically)");
  app.add_option("--timeout", a->timeout, "wall-clock limit in seconds (0 = none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--memory-limit", a->memory_mb,
                 "limit for the memory of grounding and of the search (each counts what it "
                 "builds), in MB (0 = none)")
      ->capture_default_str();
  add_ground_limit_flags(app, a->limits);
  app.add_option("--max-nesting", a->max_nesting, "deepest parenthesis nesting accepted in PDDL")
      ->check(CLI::Range(8, 1000))
      ->capture_default_str();
  app.add_flag("--stats", a->stats, "print sizes, times, expansions and memory as ';' comments");
  app.add_flag("--no-improve", a->no_improve, "stop at the first plan (no anytime improvement)");
  app.add_flag("--no-preferred", a->no_preferred, "do not use helpful actions");
  app.add_flag("--no-lookahead", a->no_lookahead,
               "gbfs: no lookahead probe before the searches (README \"Lookahead probe\")");
  app.add_flag("--no-race", a->no_race,
               "gbfs: no second configuration racing the first for the first plan (README "
               "\"Race\"; another plan where the second would have won)");
  app.add_option("--threads", a->threads,
                 "gbfs race: 1 = one configuration after the other, 2 = side by side; 0 = two "
                 "where the hardware runs two at once (the same plan in every case)")
      ->check(CLI::Range(0, 2))
      ->capture_default_str();
  app.add_flag("--no-symmetry", a->no_symmetry,
               "astar: do not prune object symmetries (orbit search)");
  return [a] { return run_pddl_plan(*a); };
}

namespace {

/// `validate DOMAIN PROBLEM PLAN`: an IPC plan file against the PDDL.
int validate_symbolic(const std::string& domain, const std::string& problem,
                      const std::string& plan) {
  LoadedPddl in;
  if (int rc = load_pddl(domain, problem, {}, in)) return rc;
  auto pp = symbolic::parse_plan_file(plan);
  if (!pp.steps) return report(pp.error);
  const auto v = symbolic::validate_plan(*in.domain, *in.problem, *pp.steps, plan);
  if (int rc = report_validation(v, *pp.steps, plan)) return rc;
  std::printf("plan valid: %zu steps, %s = %s\n", pp.steps->size(),
              v.has_metric ? "metric" : "plan length", plan_number(v.metric).c_str());
  return 0;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

Runner add_validate(CLI::App& app) {
  auto a = std::make_shared<ValidateArgs>();
  app.description(
      "Validate a plan: DOMAIN PROBLEM PLAN (an IPC plan against PDDL), or SCENARIO PLAN.json (a "
      "hybrid plan: its actions against the scenario's PDDL, its trajectories for collisions)");
  app.add_option("files", a->files, "DOMAIN PROBLEM PLAN, or SCENARIO PLAN.json")
      ->required()
      ->expected(2, 3);
  app.add_option("--resolution", a->resolution,
                 "hybrid plans: metres any body may move between two checked instants")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--geometry-only", a->geometry_only,
               "hybrid plans: replay the trajectories only (scenarios without PDDL)");
  return [a]() -> int {
    if (a->files.size() == 3) return validate_symbolic(a->files[0], a->files[1], a->files[2]);
    if (ends_with(a->files[0], ".pddl")) {
      std::fprintf(stderr,
                   "validate: a symbolic plan needs DOMAIN PROBLEM PLAN; the hybrid form is "
                   "SCENARIO PLAN.json\n");
      return static_cast<int>(ExitCode::Usage);
    }
    return validate_hybrid(*a);
  };
}

}  // namespace asymov::app
