// `asymov bench paper`: the paper's §6 table (seed §6) — problems 1 and 2 (and the Hanoi
// scenarios), 10 seeded runs per setting: the symbolic plan-length heuristic (the paper's "with
// heuristic"), no heuristic (h = 0, "without") and our hybrid heuristic, each with static
// roadmaps (the paper's table is "without learning") and with learning from empty roadmaps.
// Columns: mean steps, mean CPU time (`time_s`: search + post-processing), success rate, and
// which solution was found. The paper's own figures are printed beside ours.
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <map>
#include <string>
#include <vector>

#include "bench_paper.hpp"
#include "common/budget.hpp"
#include "common/diagnostic.hpp"
#include "hybrid/planner.hpp"
#include "hybrid/problem.hpp"
#include "paths.hpp"

namespace asymov::app {

namespace {

double cpu_seconds() {
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}

/// Which of the known solutions a plan is (seed §6), from its actions.
std::string solution_kind(const std::string& scenario, const std::vector<std::string>& plan) {
  auto has = [&](const std::string& needle) {
    for (const auto& a : plan)
      if (a.find(needle) != std::string::npos) return true;
    return false;
  };
  if (scenario.rfind("forklifts", 0) == 0) {
    // The flat-box changes hands through the window: both forklifts carried it.
    if (has("forklift-1-carry-flat-box") && has("forklift-2-carry-flat-box")) return "hand-over";
    if (has("(open-door")) return "key+door";
    if (has("big-box")) return "big-box moved";
    return "direct";
  }
  return std::to_string(plan.size()) + " actions";
}

struct Cell {
  int runs = 0, solved = 0;
  double steps = 0, time = 0, cpu = 0;
  std::map<std::string, int> kinds;
};

}  // namespace

int run_bench_paper(const PaperArgs& a) {
  const std::string root = project_root();
  std::vector<std::string> names = a.scenarios;
  if (names.empty()) names = {"forklifts-blocked", "forklifts-door", "hanoi-p0", "hanoi-p0bis"};
  struct Setting {
    const char* label;
    hybrid::Heuristic h;
    bool learning;
  };
  const Setting settings[] = {
      {"static, symbolic", hybrid::Heuristic::Symbolic, false},
      {"static, none", hybrid::Heuristic::None, false},
      {"static, hybrid", hybrid::Heuristic::Hybrid, false},
      {"learn, symbolic", hybrid::Heuristic::Symbolic, true},
      {"learn, none", hybrid::Heuristic::None, true},
      {"learn, hybrid", hybrid::Heuristic::Hybrid, true},
  };
  std::printf(
      "asymov bench paper: %d seeded runs per setting (seeds 1..%d), at most %d steps "
      "and %.0f s each; time = search + post-processing (time_s), CPU seconds\n",
      a.runs, a.runs, a.max_steps, a.timeout);
  for (const std::string& name : names) {
    const std::string file = name.find('/') != std::string::npos
                                 ? name
                                 : root + "/assets/scenarios/" + name + "/scenario.yaml";
    auto loaded = hybrid::load_problem(file);
    if (auto* ds = std::get_if<std::vector<Diagnostic>>(&loaded)) {
      for (const auto& d : *ds) std::fprintf(stderr, "%s\n", d.str().c_str());
      return static_cast<int>(ExitCode::BadInput);
    }
    const hybrid::Problem& p = *std::get<std::unique_ptr<hybrid::Problem>>(loaded);
    std::printf("\n%s\n", name.c_str());
    std::printf("  %-18s %9s %9s %9s %8s  %s\n", "setting", "steps", "time_s", "cpu_s", "solved",
                "solutions");
    std::map<std::string, Cell> cells;
    for (const Setting& st : settings) {
      if (!a.setting.empty() && a.setting != st.label) continue;
      Cell& c = cells[st.label];
      for (int seed = 1; seed <= a.runs; ++seed) {
        hybrid::PlannerOptions opt;
        opt.seed = static_cast<std::uint64_t>(seed);
        opt.heuristic = st.h;
        opt.learning = st.learning;
        opt.strategy = p.scenario.planner.strategy == "uniform" ? hybrid::Strategy::Uniform
                                                                : hybrid::Strategy::PlanGuided;
        hybrid::Planner planner(p.task, p.model, *p.checker, opt);
        Budget budget;
        budget.set_timeout(a.timeout);
        planner.prepare(&budget);
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = cpu_seconds();
        const hybrid::Status s = planner.run(a.max_steps, &budget);
        const hybrid::PlanResult res = planner.post_process();
        const double t =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double cpu = cpu_seconds() - c0;
        ++c.runs;
        if (s == hybrid::Status::Solved) {
          ++c.solved;
          c.steps += planner.counters().steps;
          c.time += t;
          c.cpu += cpu;
          ++c.kinds[solution_kind(name, planner.plan_actions())];
        }
        std::fprintf(stderr, "  %s / %s / seed %d: %s, %d steps, %.3f s\n", name.c_str(), st.label,
                     seed, hybrid::to_string(s), planner.counters().steps, t);
      }
      std::string kinds;
      for (const auto& [k, n] : c.kinds)
        kinds += (kinds.empty() ? "" : ", ") + k + " " + std::to_string(n);
      const double n = std::max(1, c.solved);
      std::printf("  %-18s %9.1f %9.3f %9.3f %5d/%-2d  %s\n", st.label, c.steps / n, c.time / n,
                  c.cpu / n, c.solved, c.runs, kinds.c_str());
      std::fflush(stdout);
    }
    auto gain = [&](const char* with, const char* without) {
      const Cell &w = cells[with], &o = cells[without];
      if (!w.solved || !o.solved) return;
      const double sw = w.steps / w.solved, so = o.steps / o.solved;
      const double tw = w.time / w.solved, to = o.time / o.solved;
      std::printf("  gain none / symbolic (%s): steps x%.2f, time x%.2f\n",
                  std::string(with).substr(0, std::string(with).find(',')).c_str(), so / sw,
                  to / tw);
    };
    gain("static, symbolic", "static, none");
    gain("learn, symbolic", "learn, none");
    if (name == "forklifts-blocked")
      std::printf(
          "  paper (P4 1.6 GHz, static roadmaps): with heuristic 388 steps / 2.4 s, "
          "without 1120 / 16.6 s: gain x2.88 / x7\n");
    if (name == "forklifts-door")
      std::printf(
          "  paper (P4 1.6 GHz, static roadmaps): with heuristic 92 steps / 0.04 s, "
          "without 401 / 0.08 s: gain x4.35 / x2\n");
  }
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  std::printf("\npeak resident memory of the benchmark process: %.1f MB\n",
              static_cast<double>(ru.ru_maxrss) / 1024.0);
  return 0;
}

}  // namespace asymov::app
