// Searches: every algorithm solves every tiny task with a plan the independent validator
// accepts; A* with admissible heuristics is optimal; runs are deterministic; budgets stop
// runs with the right status; planning from a non-initial state.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "common/budget.hpp"
#include "symbolic/search.hpp"
#include "symbolic/validate.hpp"
#include "test_util.hpp"

namespace asymov::test {
namespace {

using symbolic::Algorithm;
using symbolic::HeuristicKind;
using symbolic::Searcher;
using symbolic::SearchOptions;
using symbolic::SearchResult;
using symbolic::SearchStatus;
using symbolic::Transitions;

struct Task {
  std::unique_ptr<Loaded> l;
  std::unique_ptr<Transitions> tr;
  std::unique_ptr<Searcher> searcher;
};

Task make(const std::string& dir, const std::string& problem = "p01.pddl") {
  Task t;
  t.l = load_dir(dir, problem);
  if (!t.l) return t;
  t.tr = std::make_unique<Transitions>(t.l->task);
  t.searcher = std::make_unique<Searcher>(*t.tr);
  return t;
}

SearchOptions options(Algorithm a, HeuristicKind h) {
  SearchOptions o;
  o.algorithm = a;
  o.heuristic = h;
  return o;
}

/// Validates `res.plan` against the PDDL and checks the search's cost against the metric
/// (or the plan length). Returns the validated cost.
double validated_cost(const Task& t, const SearchResult& res) {
  const auto steps = plan_steps(t.l->task, res.plan);
  const auto v = symbolic::validate_plan(t.l->domain, t.l->problem, steps, "<plan>");
  EXPECT_TRUE(v.valid) << v.message << v.error.str();
  if (!v.valid) return -1;
  const double cost = v.has_metric ? v.metric : static_cast<double>(steps.size());
  EXPECT_NEAR(res.cost, cost, 1e-9) << "search cost differs from the validated cost";
  return cost;
}

struct Instance {
  const char* name;
  const char* dir;
  const char* problem;
  double optimal;  ///< optimal cost (metric, or plan length), derived by hand in the PDDL
};

const Instance kInstances[] = {
    {"gripper_p01", "gripper", "p01.pddl", 5},
    {"gripper_p02", "gripper", "p02.pddl", 10},
    {"briefcase", "briefcase", "p01.pddl", 3},
    {"lights", "lights", "p01.pddl", 2},
    {"doors", "doors", "p01.pddl", 6},
    {"doors_disjunctive_goal", "doors", "p02.pddl", 2},
    {"fuel_metric", "fuel", "p01.pddl", 8},
    {"bank_numeric", "bank", "p01.pddl", 4},
    {"roads_action_costs", "roads", "p01.pddl", 3},
    {"blocks_untyped", "blocks", "p01.pddl", 6},
    {"amphibian_either", "amphibian", "p01.pddl", 4},
    {"goal_at_start", "gripper", "at-goal.pddl", 0},
};

struct Config {
  const char* name;
  Algorithm algorithm;
  HeuristicKind heuristic;
  bool preferred, improve;
  bool optimal;  ///< guaranteed optimal
};

const Config kConfigs[] = {
    {"gbfs_ff", Algorithm::Gbfs, HeuristicKind::FF, true, true, false},
    {"gbfs_ff_first_plan", Algorithm::Gbfs, HeuristicKind::FF, true, false, false},
    {"gbfs_ff_no_preferred", Algorithm::Gbfs, HeuristicKind::FF, false, true, false},
    {"gbfs_add", Algorithm::Gbfs, HeuristicKind::Add, true, true, false},
    {"gbfs_max", Algorithm::Gbfs, HeuristicKind::Max, true, false, false},
    {"gbfs_blind", Algorithm::Gbfs, HeuristicKind::Blind, true, false, false},
    {"ehc_ff", Algorithm::Ehc, HeuristicKind::FF, true, true, false},
    {"ehc_ff_no_preferred", Algorithm::Ehc, HeuristicKind::FF, false, false, false},
    {"ehc_add", Algorithm::Ehc, HeuristicKind::Add, true, false, false},
    {"astar_max", Algorithm::Astar, HeuristicKind::Max, true, true, true},
    {"astar_blind", Algorithm::Astar, HeuristicKind::Blind, true, true, true},
    // LM-cut, or h_max where it is not defined (conditional effects, numeric conditions)
    {"astar_lmcut", Algorithm::Astar, HeuristicKind::LmCut, true, true, true},
    {"gbfs_lmcut", Algorithm::Gbfs, HeuristicKind::LmCut, true, true, false},
    {"astar_ff", Algorithm::Astar, HeuristicKind::FF, true, true, false},
    {"wastar_ff", Algorithm::Wastar, HeuristicKind::FF, true, true, false},
    {"wastar_add", Algorithm::Wastar, HeuristicKind::Add, true, true, false},
};

/// Work (Budget::check units, one per open-list pop) a configuration may use: counted, so the
/// outcome does not depend on the machine's speed; the largest run here uses 675.
constexpr std::uint64_t kWorkLimit = 100'000;

class EveryAlgorithm : public ::testing::TestWithParam<std::tuple<Instance, Config>> {};

TEST_P(EveryAlgorithm, SolvesWithAValidPlan) {
  const auto& [inst, cfg] = GetParam();
  auto t = make(inst.dir, inst.problem);
  ASSERT_TRUE(t.l);
  SearchOptions opt = options(cfg.algorithm, cfg.heuristic);
  opt.preferred = cfg.preferred;
  opt.improve = cfg.improve;
  Budget budget;
  budget.set_work_limit(kWorkLimit);
  const SearchResult res = t.searcher->solve(opt, budget);
  ASSERT_EQ(res.status, SearchStatus::Solved) << "not solved: " << symbolic::to_string(res.status)
                                              << " after " << budget.work() << " work units";
  const double cost = validated_cost(t, res);
  EXPECT_GE(cost, inst.optimal - 1e-9)
      << "cheaper than the optimum: the validator or the PDDL is wrong";
  if (cfg.optimal) {
    EXPECT_DOUBLE_EQ(cost, inst.optimal);
  }
  EXPECT_DOUBLE_EQ(t.searcher->plan_cost(initial_state(*t.tr).data(), res.plan), res.cost);
  EXPECT_TRUE(t.searcher->reaches_goal(initial_state(*t.tr).data(), res.plan));
}

std::string every_algorithm_name(const ::testing::TestParamInfo<std::tuple<Instance, Config>>& p) {
  return std::string(std::get<0>(p.param).name) + "_" + std::get<1>(p.param).name;
}

INSTANTIATE_TEST_SUITE_P(Search, EveryAlgorithm,
                         ::testing::Combine(::testing::ValuesIn(kInstances),
                                            ::testing::ValuesIn(kConfigs)),
                         every_algorithm_name);

// ------------------------------------------------------------------------ no plan

class NoPlan : public ::testing::TestWithParam<Config> {};

TEST_P(NoPlan, StaticallyUnreachableGoal) {
  const Config& cfg = GetParam();
  auto t = make("gripper", "unreachable.pddl");
  ASSERT_TRUE(t.l);
  SearchOptions opt = options(cfg.algorithm, cfg.heuristic);
  opt.preferred = cfg.preferred;
  Budget budget;
  const SearchResult res = t.searcher->solve(opt, budget);
  // A relaxation proves it at the start; without one the (small) space is exhausted.
  EXPECT_EQ(res.status, cfg.heuristic == HeuristicKind::Blind ? SearchStatus::Exhausted
                                                              : SearchStatus::Unsolvable)
      << symbolic::to_string(res.status);
  EXPECT_TRUE(res.plan.empty());
}

TEST_P(NoPlan, RelaxedReachableButUnreachable) {
  const Config& cfg = GetParam();
  auto t = make("trap", "p03.pddl");
  ASSERT_TRUE(t.l);
  SearchOptions opt = options(cfg.algorithm, cfg.heuristic);
  opt.preferred = cfg.preferred;
  opt.symmetry = false;  // the switches are interchangeable: orbit search visits 4 states
  Budget budget;
  const SearchResult res = t.searcher->solve(opt, budget);
  EXPECT_EQ(res.status, SearchStatus::Exhausted) << symbolic::to_string(res.status);
  EXPECT_TRUE(res.plan.empty());
  // All 2^3 switch settings with (ready) were reached (and the dead one after finish, unless
  // the heuristic pruned it at generation).
  EXPECT_GE(res.stats.states, 8u);
}

std::string config_name(const ::testing::TestParamInfo<Config>& p) {
  return p.param.name;
}
INSTANTIATE_TEST_SUITE_P(Search, NoPlan, ::testing::ValuesIn(kConfigs), config_name);

TEST(Search, NumericDeadEndIsUnsolvable) {
  auto t = make("fuel", "p02.pddl");
  ASSERT_TRUE(t.l);
  Budget budget;
  EXPECT_EQ(t.searcher->solve({}, budget).status, SearchStatus::Unsolvable);
}

TEST(Search, BlindSearchSolvesNumericShrinkAndCopy) {
  // Without a relaxation, the tasks of the two numeric-relaxation bugs below are solved.
  const std::pair<const char*, const char*> tasks[] = {
      {"halving", "p01.pddl"}, {"halving", "p02.pddl"}, {"copy", "p01.pddl"}};
  const double optimal[] = {2, 2, 4};
  for (std::size_t i = 0; i < 3; ++i) {
    auto t = make(tasks[i].first, tasks[i].second);
    ASSERT_TRUE(t.l);
    Budget budget;
    const SearchResult res =
        t.searcher->solve(options(Algorithm::Astar, HeuristicKind::Blind), budget);
    ASSERT_EQ(res.status, SearchStatus::Solved) << tasks[i].first << "/" << tasks[i].second;
    EXPECT_DOUBLE_EQ(validated_cost(t, res), optimal[i]) << tasks[i].first;
  }
}

TEST(Search, DefaultSearchSolvesNumericShrink) {
  // Regression (fixed bug): the default search (GBFS with h_FF) reports Unsolvable on
  // tests/data/halving/p01.pddl (16 -> (<= (money) 5) by scale-down 2) and halving/p02.pddl
  // (scale-up 0.5), because the numeric relaxation never lets a scaled value shrink toward 0 (see
  // Heuristics.ScalingTowardZeroIsRelaxedReachable). Expected: Solved with 2 steps.
  for (const char* problem : {"p01.pddl", "p02.pddl"}) {
    auto t = make("halving", problem);
    ASSERT_TRUE(t.l);
    Budget budget;
    const SearchResult res = t.searcher->solve({}, budget);
    ASSERT_EQ(res.status, SearchStatus::Solved)
        << problem << ": " << symbolic::to_string(res.status);
    EXPECT_DOUBLE_EQ(validated_cost(t, res), 2);
  }
}

TEST(Search, DefaultSearchSolvesAssignFromAFluent) {
  // Regression (fixed bug): the default search reports Unsolvable on tests/data/copy/p01.pddl,
  // because the relaxation evaluates (assign (y) (x)) only before (x) is widened by (bump) (see
  // Heuristics.AssignFromAFluentFollowsItsSource). Expected: Solved, 4 steps.
  auto t = make("copy");
  ASSERT_TRUE(t.l);
  Budget budget;
  const SearchResult res = t.searcher->solve({}, budget);
  ASSERT_EQ(res.status, SearchStatus::Solved) << symbolic::to_string(res.status);
  EXPECT_DOUBLE_EQ(validated_cost(t, res), 4);
}

// ------------------------------------------------------------------- optimality & costs

TEST(Search, AstarUsesActionCostsNotPlanLength) {
  auto t = make("roads");
  ASSERT_TRUE(t.l);
  for (HeuristicKind h : {HeuristicKind::Max, HeuristicKind::Blind, HeuristicKind::LmCut}) {
    Budget budget;
    const SearchResult res = t.searcher->solve(options(Algorithm::Astar, h), budget);
    ASSERT_EQ(res.status, SearchStatus::Solved);
    EXPECT_DOUBLE_EQ(res.cost, 3);
    EXPECT_EQ(plan_names(t.l->task, res.plan),
              (std::vector<std::string>{"(drive s m1)", "(drive m1 m2)", "(drive m2 g)"}));
  }
}

TEST(Search, AstarOptimalUnderATimeWeightedMetric) {
  auto t = make("roads", "p03.pddl");  // 10 * (total-time) + (total-cost)
  ASSERT_TRUE(t.l);
  Budget budget;
  const SearchResult res = t.searcher->solve(options(Algorithm::Astar, HeuristicKind::Max), budget);
  ASSERT_EQ(res.status, SearchStatus::Solved);
  EXPECT_DOUBLE_EQ(validated_cost(t, res), 20);
  EXPECT_EQ(plan_names(t.l->task, res.plan), std::vector<std::string>{"(drive s g)"});
}

TEST(Search, AstarOptimalUnderATimeWeightedMetricWithTheFactorFirst) {
  // Regression (fixed bug): with the metric written (+ (* 10 (total-time)) (total-cost))
  // (roads/p02.pddl) the time term is lost in grounding (see
  // Grounder.TimeWeightedMetricWithTheFactorFirst): A* returns (drive s m1) (drive m1 m2) (drive m2
  // g), whose validated metric is 33, and reports cost 3. Expected: (drive s g), metric 20.
  auto t = make("roads", "p02.pddl");
  ASSERT_TRUE(t.l);
  Budget budget;
  const SearchResult res = t.searcher->solve(options(Algorithm::Astar, HeuristicKind::Max), budget);
  ASSERT_EQ(res.status, SearchStatus::Solved);
  EXPECT_DOUBLE_EQ(validated_cost(t, res), 20);
}

TEST(Search, StateDependentCosts) {
  // buy costs 2 * price; inflate is free but raises the price: buying at once (10) is optimal.
  auto d = pddl::parse_domain_text(R"((define (domain varcost)
  (:requirements :numeric-fluents :action-costs)
  (:predicates (done))
  (:functions (price) (total-cost))
  (:action inflate :parameters () :precondition (< (price) 8) :effect (increase (price) 1))
  (:action deflate :parameters () :precondition (> (price) 3) :effect (and (decrease (price) 1)
                                                                           (increase (total-cost) 3)))
  (:action buy :parameters () :precondition ()
     :effect (and (done) (increase (total-cost) (* 2 (price)))))))",
                                   "vc.pddl");
  ASSERT_TRUE(d.ok()) << d.error.str();
  auto p = pddl::parse_problem_text(
      "(define (problem q) (:domain varcost) (:init (= (price) 5) (= (total-cost) 0))\n"
      " (:goal (done)) (:metric minimize (total-cost)))",
      "q.pddl", *d.value);
  ASSERT_TRUE(p.ok()) << p.error.str();
  auto g = task::ground(*d.value, *p.value);
  ASSERT_TRUE(g.ok()) << g.error.str();
  Transitions tr(*g.task);
  Searcher searcher(tr);
  // deflate then buy: 3 + 8 = 11 > 10; buy at once: 10.
  for (HeuristicKind h : {HeuristicKind::Max, HeuristicKind::Blind, HeuristicKind::LmCut}) {
    Budget budget;
    const SearchResult res = searcher.solve(options(Algorithm::Astar, h), budget);
    ASSERT_EQ(res.status, SearchStatus::Solved);
    EXPECT_DOUBLE_EQ(res.cost, 10);
    EXPECT_EQ(plan_names(*g.task, res.plan), std::vector<std::string>{"(buy)"});
  }
  Budget budget;
  const SearchResult res = searcher.solve({}, budget);
  ASSERT_EQ(res.status, SearchStatus::Solved);
  const auto v =
      symbolic::validate_plan(*d.value, *p.value, plan_steps(*g.task, res.plan), "<plan>");
  ASSERT_TRUE(v.valid) << v.message;
  EXPECT_DOUBLE_EQ(v.metric, res.cost);
}

TEST(Search, ImprovementNeverWorsensTheFirstPlan) {
  for (const Instance& inst : kInstances) {
    auto t = make(inst.dir, inst.problem);
    ASSERT_TRUE(t.l);
    Budget budget;
    const SearchResult res = t.searcher->solve({}, budget);
    ASSERT_EQ(res.status, SearchStatus::Solved) << inst.name;
    EXPECT_LE(res.cost, res.stats.first_plan_cost + 1e-9) << inst.name;
  }
}

// roads/p01: the direct road is 1 action of cost 10, the way round 3 actions of cost 1.
// With landmarks (the default) the first search's h_FF counts actions (lama-first's cost type
// "one"): it goes straight; the improvement phases, under the real costs, then find the way
// round. With cost + 1 per action (unit_cost_guidance off, or no landmarks: the hybrid
// planner's searches) the first search goes round already.
TEST(Search, FirstSearchCountsActionsOnCostedTasks) {
  auto t = make("roads");
  ASSERT_TRUE(t.l);
  ASSERT_FALSE(t.l->task.unit_cost);
  SearchOptions opt;
  opt.improve = false;
  Budget b1;
  const SearchResult unit = t.searcher->solve(opt, b1);
  ASSERT_EQ(unit.status, SearchStatus::Solved);
  EXPECT_DOUBLE_EQ(unit.stats.initial_h, 1);
  EXPECT_EQ(plan_names(t.l->task, unit.plan), (std::vector<std::string>{"(drive s g)"}));
  EXPECT_DOUBLE_EQ(validated_cost(t, unit), 10);

  const std::vector<std::string> round{"(drive s m1)", "(drive m1 m2)", "(drive m2 g)"};
  for (bool landmarks : {true, false}) {
    SearchOptions o = opt;
    o.unit_cost_guidance = !landmarks;  // off, or without effect without landmarks
    o.landmarks = landmarks;
    Budget b;
    const SearchResult res = t.searcher->solve(o, b);
    ASSERT_EQ(res.status, SearchStatus::Solved);
    EXPECT_DOUBLE_EQ(res.stats.initial_h, 6) << landmarks;  // (1 + 1) * 3
    EXPECT_EQ(plan_names(t.l->task, res.plan), round) << landmarks;
  }

  Budget b2;
  const SearchResult improved = t.searcher->solve({}, b2);
  ASSERT_EQ(improved.status, SearchStatus::Solved);
  EXPECT_DOUBLE_EQ(improved.stats.first_plan_cost, 10);
  EXPECT_EQ(plan_names(t.l->task, improved.plan), round);
  EXPECT_DOUBLE_EQ(validated_cost(t, improved), 3);
}

/// The default search's first plan (no improvement) with lookahead probe `probe`.
SearchResult first_plan(const Task& t, double probe) {
  SearchOptions opt;
  opt.improve = false;
  opt.race = false;  // the portfolio alone (the race: Search.RaceKeeps...)
  opt.lookahead_probe = probe;
  Budget budget;
  return t.searcher->solve(opt, budget);
}

// gripper/p02: four balls to carry across. The default search's lookahead probe applies most
// of a relaxed plan at once (pick two, move, drop two, ...), so it needs fewer expansions than
// the plan has steps — a search without it expands every state on its plan but the goal.
TEST(Search, LookaheadProbeSolvesInFewerExpansionsThanSteps) {
  auto t = make("gripper", "p02.pddl");
  ASSERT_TRUE(t.l);
  const SearchResult ahead = first_plan(t, SearchOptions{}.lookahead_probe);
  ASSERT_EQ(ahead.status, SearchStatus::Solved);
  EXPECT_GT(ahead.stats.lookaheads, 0u);
  EXPECT_LT(ahead.stats.expanded, ahead.plan.size());
  EXPECT_GT(validated_cost(t, ahead), 0);

  const SearchResult plain = first_plan(t, 0);
  ASSERT_EQ(plain.status, SearchStatus::Solved);
  EXPECT_EQ(plain.stats.lookaheads, 0u);
  EXPECT_GE(plain.stats.expanded, plain.plan.size());
  EXPECT_GT(validated_cost(t, plain), 0);
}

// A probe whose budget runs out leaves the task to the search with FF's helpful actions
// (every applicable achiever of a relaxed-plan subgoal; SearchOptions::helpful_achievers): the
// same plan as that search alone, found after the probe's expansions — not the search that
// prefers the relaxed plan's applicable operators, which the probe has just done better.
// Budget 0.1 expansions per relaxed-plan step: one (the start and its lookahead state), not
// enough. On bank/p01 the two fallbacks find different plans (4 steps each); on gripper/p02
// the probe's lookahead states are counted. (SuiteProbe.OutOfBudgetGoesToTheHelpfulActionsSearch
// checks the same on depot p19.)
TEST(Search, LookaheadProbeOutOfBudgetFallsBackToTheHelpfulActionsSearch) {
  for (const auto& [dir, problem] : {std::pair{"bank", "p01.pddl"}, {"gripper", "p02.pddl"}}) {
    SCOPED_TRACE(std::string(dir) + "/" + problem);
    auto t = make(dir, problem);
    ASSERT_TRUE(t.l);
    const SearchResult probed = first_plan(t, 0.1);
    ASSERT_EQ(probed.status, SearchStatus::Solved);
    SearchOptions opt;
    opt.improve = false;
    opt.helpful_achievers = true;
    Budget budget;
    const SearchResult helpful = t.searcher->solve(opt, budget);
    ASSERT_EQ(helpful.status, SearchStatus::Solved);
    EXPECT_EQ(helpful.stats.lookaheads, 0u);
    EXPECT_EQ(probed.plan, helpful.plan);
    EXPECT_GT(probed.stats.expanded, helpful.stats.expanded);
    EXPECT_GT(validated_cost(t, probed), 0);
    if (std::string(dir) == "bank") {
      const SearchResult preferring_relaxed_plan = first_plan(t, 0);
      EXPECT_NE(preferring_relaxed_plan.plan, helpful.plan);
    } else {
      EXPECT_GT(probed.stats.lookaheads, 0u);
    }
  }
}

// The race (SearchOptions::race): the default portfolio and, once it has expanded race_after
// states, the same with the first achiever's supporter ties; the first plan of the one that
// needs fewer expansions, the second's counted from race_after, is kept (the first's on a
// tie) — the same with two threads as with one, where the second only runs up to where it
// could still win. On these tasks each configuration wins somewhere.
TEST(Search, RaceKeepsThePlanNeedingFewerExpansions) {
  int second_won = 0, first_won = 0;
  for (const auto& [dir, problem] : {std::pair{"blocks", "p01.pddl"},
                                     {"bank", "p01.pddl"},
                                     {"gripper", "p02.pddl"},
                                     {"doors", "p01.pddl"},
                                     {"briefcase", "p01.pddl"},
                                     {"amphibian", "p01.pddl"}}) {
    SCOPED_TRACE(std::string(dir) + "/" + problem);
    auto t = make(dir, problem);
    ASSERT_TRUE(t.l);
    SearchOptions opt;
    opt.improve = false;
    opt.race = false;
    // The budget's work afterwards too: the caller is charged the kept configuration's.
    std::uint64_t work = 0;
    auto solve = [&](const SearchOptions& o) {
      Budget budget;
      const SearchResult r = t.searcher->solve(o, budget);
      EXPECT_EQ(r.status, SearchStatus::Solved);
      work = budget.work();
      return r;
    };
    const SearchResult first = solve(opt);
    const std::uint64_t first_work = work;
    opt.supporter_ties = SearchOptions::Ties::First;
    const SearchResult second = solve(opt);
    const std::uint64_t second_work = work;
    EXPECT_FALSE(first.stats.raced);
    opt.supporter_ties = SearchOptions::Ties::Auto;
    opt.race = true;
    for (std::uint64_t lag : {0, 3}) {
      SCOPED_TRACE(lag);
      opt.race_after = lag;
      for (int threads : {2, 1, 0}) {
        SCOPED_TRACE(threads);
        opt.threads = threads;
        const SearchResult raced = solve(opt);
        // The second starts when the first's count has reached the lag between two
        // expansions (a phase's start and a lookahead state add some at once): not at all on
        // a task solved before, which keeps the first's plan.
        if (first.stats.expanded <= lag) {
          EXPECT_FALSE(raced.stats.raced);
        }
        if (first.stats.expanded > lag + 4) {
          EXPECT_TRUE(raced.stats.raced);
        }
        const bool second_better =
            raced.stats.raced && lag + second.stats.expanded < first.stats.expanded;
        const SearchResult& expected = second_better ? second : first;
        EXPECT_EQ(raced.stats.race_second_won, second_better);
        EXPECT_EQ(work, second_better ? second_work : first_work);
        EXPECT_EQ(raced.stats.race_expansions, expected.stats.expanded);
        EXPECT_EQ(raced.stats.expanded, expected.stats.expanded);
        EXPECT_EQ(raced.plan, expected.plan);
        EXPECT_GT(validated_cost(t, raced), 0);
        if (threads == 2 && raced.stats.raced) (second_better ? second_won : first_won)++;
      }
    }
  }
  EXPECT_GT(second_won, 0);
  EXPECT_GT(first_won, 0);
}

// The race only where the probe runs and the ties are left to the default, and only past
// race_after expansions: costed tasks (roads/p01), an explicit tie rule, the helpful-actions
// search alone and gripper/p02 (374 expansions) with the default lag run one search.
TEST(Search, RaceOnlyInTheProbingDefaultPastItsLag) {
  auto t = make("roads");
  ASSERT_TRUE(t.l);
  SearchOptions opt;
  opt.race_after = 0;
  Budget b1;
  EXPECT_FALSE(t.searcher->solve(opt, b1).stats.raced);
  auto g = make("gripper", "p02.pddl");
  ASSERT_TRUE(g.l);
  opt.supporter_ties = SearchOptions::Ties::Last;
  Budget b2;
  EXPECT_FALSE(g.searcher->solve(opt, b2).stats.raced);
  opt.supporter_ties = SearchOptions::Ties::Auto;
  opt.helpful_achievers = true;
  Budget b3;
  EXPECT_FALSE(g.searcher->solve(opt, b3).stats.raced);
  opt.helpful_achievers = false;
  Budget b4;
  EXPECT_TRUE(g.searcher->solve(opt, b4).stats.raced);
  Budget b5, b6;
  const SearchResult by_default = g.searcher->solve({}, b5);
  EXPECT_FALSE(by_default.stats.raced);
  SearchOptions alone;
  alone.race = false;
  EXPECT_EQ(by_default.plan, g.searcher->solve(alone, b6).plan);
}

// The race shares the memory limit out only once its second configuration starts: a task
// solved before that keeps the whole limit (gripper/p02, 374 expansions, under the least limit
// the search alone solves it with).
TEST(Search, RaceKeepsTheWholeMemoryLimitUntilTheSecondStarts) {
  auto t = make("gripper", "p02.pddl");
  ASSERT_TRUE(t.l);
  auto solves = [&](SearchOptions o, std::uint64_t limit) {
    o.improve = false;
    o.memory_limit = limit;
    Budget budget;
    return t.searcher->solve(o, budget).status == SearchStatus::Solved;
  };
  SearchOptions alone;
  alone.race = false;
  std::uint64_t lo = 1, hi = std::uint64_t{1} << 30;  // fails at lo, solves at hi
  ASSERT_TRUE(solves(alone, hi));
  ASSERT_FALSE(solves(alone, lo));
  while (hi - lo > 1) {
    const std::uint64_t mid = lo + (hi - lo) / 2;
    (solves(alone, mid) ? hi : lo) = mid;
  }
  EXPECT_TRUE(solves({}, hi));
  EXPECT_FALSE(solves({}, lo));
}

// The lookahead follows relaxed plans, blind to action costs: tasks whose first search counts
// actions for costs (roads/p01) get no probe.
TEST(Search, NoLookaheadProbeOnCostedTasks) {
  auto t = make("roads");
  ASSERT_TRUE(t.l);
  Budget budget;
  const SearchResult res = t.searcher->solve({}, budget);
  ASSERT_EQ(res.status, SearchStatus::Solved);
  EXPECT_EQ(res.stats.lookaheads, 0u);
  EXPECT_DOUBLE_EQ(validated_cost(t, res), 3);
}

TEST(Search, StatsAreFilledIn) {
  auto t = make("gripper");
  ASSERT_TRUE(t.l);
  Budget b1;
  SearchOptions opt;
  opt.improve = false;
  const SearchResult g = t.searcher->solve(opt, b1);
  ASSERT_EQ(g.status, SearchStatus::Solved);
  EXPECT_DOUBLE_EQ(g.stats.initial_h, 5);  // h_FF, see test_heuristics
  EXPECT_GT(g.stats.expanded, 0u);
  EXPECT_GE(g.stats.generated, g.stats.expanded);
  EXPECT_GT(g.stats.evaluated, 0u);
  EXPECT_GT(g.stats.states, 0u);
  EXPECT_DOUBLE_EQ(g.stats.first_plan_cost, 5);
  EXPECT_EQ(g.stats.improvement_phases, 0);
  Budget b2;
  const SearchResult a = t.searcher->solve(options(Algorithm::Astar, HeuristicKind::Max), b2);
  ASSERT_EQ(a.status, SearchStatus::Solved);
  EXPECT_DOUBLE_EQ(a.stats.initial_h, 2);  // h_max
}

TEST(Search, EmptyPlanWhenTheGoalHoldsInitially) {
  auto t = make("gripper", "at-goal.pddl");
  ASSERT_TRUE(t.l);
  for (const Config& cfg : kConfigs) {
    Budget budget;
    const SearchResult res = t.searcher->solve(options(cfg.algorithm, cfg.heuristic), budget);
    ASSERT_EQ(res.status, SearchStatus::Solved) << cfg.name;
    EXPECT_TRUE(res.plan.empty()) << cfg.name;
    EXPECT_DOUBLE_EQ(res.cost, 0) << cfg.name;
  }
}

TEST(Search, NamesOfEnums) {
  EXPECT_STREQ(symbolic::to_string(SearchStatus::Solved), "solved");
  EXPECT_STREQ(symbolic::to_string(SearchStatus::Unsolvable), "unsolvable");
  EXPECT_STREQ(symbolic::to_string(SearchStatus::Exhausted), "exhausted");
  EXPECT_STREQ(symbolic::to_string(SearchStatus::TimeLimit), "timeout");
  EXPECT_STREQ(symbolic::to_string(SearchStatus::StepLimit), "step-limit");
  EXPECT_STREQ(symbolic::to_string(Algorithm::Gbfs), "gbfs");
  EXPECT_STREQ(symbolic::to_string(Algorithm::Ehc), "ehc");
  EXPECT_STREQ(symbolic::to_string(Algorithm::Astar), "astar");
  EXPECT_STREQ(symbolic::to_string(Algorithm::Wastar), "wastar");
  EXPECT_STREQ(symbolic::to_string(HeuristicKind::FF), "ff");
  EXPECT_STREQ(symbolic::to_string(HeuristicKind::Max), "max");
  EXPECT_STREQ(symbolic::to_string(HeuristicKind::LmCut), "lmcut");
}

// ----------------------------------------------------------------------- determinism

TEST(Search, Deterministic) {
  for (const Config& cfg : kConfigs) {
    auto t = make("gripper", "p02.pddl");
    ASSERT_TRUE(t.l);
    SearchOptions opt = options(cfg.algorithm, cfg.heuristic);
    opt.preferred = cfg.preferred;
    opt.improve = cfg.improve;
    Budget b1, b2, b3;
    const SearchResult r1 = t.searcher->solve(opt, b1);
    const SearchResult r2 = t.searcher->solve(opt, b2);  // the same Searcher, reused
    Searcher fresh(*t.tr);
    const SearchResult r3 = fresh.solve(opt, b3);
    ASSERT_EQ(r1.status, SearchStatus::Solved) << cfg.name;
    EXPECT_EQ(r1.plan, r2.plan) << cfg.name;
    EXPECT_EQ(r1.plan, r3.plan) << cfg.name;
    EXPECT_EQ(r1.stats.expanded, r2.stats.expanded) << cfg.name;
    EXPECT_EQ(r1.stats.expanded, r3.stats.expanded) << cfg.name;
    EXPECT_EQ(r1.stats.evaluated, r3.stats.evaluated) << cfg.name;
    // A second grounding of the same files gives the same plan, by name.
    auto t2 = make("gripper", "p02.pddl");
    Budget b4;
    const SearchResult r4 = t2.searcher->solve(opt, b4);
    EXPECT_EQ(plan_names(t.l->task, r1.plan), plan_names(t2.l->task, r4.plan)) << cfg.name;
  }
}

// --------------------------------------------------------------------------- budgets

class Budgets : public ::testing::TestWithParam<Config> {
 protected:
  void SetUp() override {
    t_ = make("trap", "p22.pddl");  // 4 million states: no run here finishes on its own
    ASSERT_TRUE(t_.l);
  }
  SearchResult run(Budget& budget, std::uint64_t memory_limit = 0) {
    SearchOptions opt = options(GetParam().algorithm, GetParam().heuristic);
    opt.preferred = GetParam().preferred;
    opt.memory_limit = memory_limit;
    opt.symmetry = false;  // A* over orbits of the 22 interchangeable switches ends at once
    // (Search.OrbitSearchCollapsesInterchangeableSwitches)
    return t_.searcher->solve(opt, budget);
  }
  Task t_;
};

TEST_P(Budgets, WorkLimitIsStepLimit) {
  Budget budget;
  budget.set_work_limit(200);
  const SearchResult res = run(budget);
  EXPECT_EQ(res.status, SearchStatus::StepLimit) << symbolic::to_string(res.status);
  EXPECT_EQ(budget.stopped(), Budget::Stop::Work);
  EXPECT_LE(budget.work(), 201u);
  EXPECT_TRUE(res.plan.empty());
}

TEST_P(Budgets, TimeoutIsTimeLimit) {
  Budget budget;
  budget.set_timeout(1e-6);  // read every 256 checks: over long before the space is
  const SearchResult res = run(budget);
  EXPECT_EQ(res.status, SearchStatus::TimeLimit) << symbolic::to_string(res.status);
  EXPECT_EQ(budget.stopped(), Budget::Stop::Time);
}

TEST_P(Budgets, CancelFlagIsCancelled) {
  std::atomic<bool> cancel{true};
  Budget budget;
  budget.set_cancel_flag(&cancel);
  const SearchResult res = run(budget);
  EXPECT_EQ(res.status, SearchStatus::Cancelled) << symbolic::to_string(res.status);
}

TEST_P(Budgets, MemoryLimitIsMemoryLimit) {
  Budget budget;
  const SearchResult res = run(budget, 64 << 10);
  EXPECT_EQ(res.status, SearchStatus::MemoryLimit) << symbolic::to_string(res.status);
  EXPECT_GT(res.stats.peak_bytes, 0u);
}

INSTANTIATE_TEST_SUITE_P(Search, Budgets, ::testing::ValuesIn(kConfigs), config_name);

TEST(Search, WorkLimitDuringImprovementKeepsTheFirstPlan) {
  auto t = make("gripper", "p02.pddl");
  ASSERT_TRUE(t.l);
  SearchOptions first;
  first.improve = false;
  Budget b1;
  const SearchResult r1 = t.searcher->solve(first, b1);
  ASSERT_EQ(r1.status, SearchStatus::Solved);
  Budget b2;
  b2.set_work_limit(b1.work() + 3);  // enough for the first plan only
  const SearchResult r2 = t.searcher->solve({}, b2);
  ASSERT_EQ(r2.status, SearchStatus::Solved) << symbolic::to_string(r2.status);
  EXPECT_GE(r2.stats.improvement_phases, 1);  // started, then cut short
  EXPECT_EQ(b2.stopped(), Budget::Stop::Work);
  EXPECT_LE(r2.cost, r1.cost);
  validated_cost(t, r2);
}

TEST(Search, BudgetStopsAreSticky) {
  Budget b;
  b.set_work_limit(2);
  EXPECT_EQ(b.check(), Budget::Stop::None);
  EXPECT_EQ(b.check(), Budget::Stop::None);
  EXPECT_EQ(b.check(), Budget::Stop::Work);
  EXPECT_EQ(b.check(), Budget::Stop::Work);
  EXPECT_EQ(b.stopped(), Budget::Stop::Work);
  b.grant_work(10);
  EXPECT_EQ(b.check(), Budget::Stop::None);
  Budget m;
  m.set_memory_limit_bytes(100);
  EXPECT_EQ(m.check(1, 101), Budget::Stop::Memory);
  m.clear_work_limit();
  EXPECT_EQ(m.check(), Budget::Stop::Memory);  // memory stops stay
  Budget t;
  t.set_timeout(1e-9);
  EXPECT_EQ(t.check_now(), Budget::Stop::Time);
}

TEST(Search, HugeTimeoutIsNoTimeout) {
  // Regression (fixed bug): Budget::set_timeout(seconds) converts seconds to steady_clock ticks
  // (int64 nanoseconds) without a bound: 1e10 s (or `asymov pddl-plan --timeout 1e10`, which the
  // CLI accepts) overflows (undefined behaviour; on x86-64 the deadline lands in the past) and the
  // run stops at once with TimeLimit ("time limit of 1e+10 s reached", exit 20). Expected: a limit
  // that far away never fires.
  Budget b;
  b.set_timeout(1e10);
  EXPECT_EQ(b.check_now(), Budget::Stop::None);
  Budget c;
  c.set_timeout(1e300);
  EXPECT_EQ(c.check_now(), Budget::Stop::None);
}

TEST(Search, ReasonableTimeoutDoesNotFire) {
  Budget b;
  b.set_timeout(3600);
  EXPECT_EQ(b.check_now(), Budget::Stop::None);
  auto t = make("gripper", "p02.pddl");
  ASSERT_TRUE(t.l);
  EXPECT_EQ(t.searcher->solve({}, b).status, SearchStatus::Solved);
}

// -------------------------------------------------------------------- other start states

TEST(Search, SolveFromANonInitialState) {
  auto t = make("gripper");
  ASSERT_TRUE(t.l);
  const std::vector<int> prefix =
      ops_by_name(t.l->task, {"(pick b1 ra left)", "(pick b2 ra right)"});
  const auto s = state_after(*t.tr, prefix);
  for (const Config& cfg : kConfigs) {
    Budget budget;
    const SearchResult res =
        t.searcher->solve_from(s.data(), options(cfg.algorithm, cfg.heuristic), budget);
    ASSERT_EQ(res.status, SearchStatus::Solved) << cfg.name;
    EXPECT_TRUE(t.searcher->reaches_goal(s.data(), res.plan)) << cfg.name;
    if (cfg.optimal) {
      EXPECT_DOUBLE_EQ(res.cost, 3) << cfg.name;  // move, drop, drop
    }
    // The prefix and this plan together are a valid plan from the initial state.
    std::vector<int> whole = prefix;
    whole.insert(whole.end(), res.plan.begin(), res.plan.end());
    const auto v =
        symbolic::validate_plan(t.l->domain, t.l->problem, plan_steps(t.l->task, whole), "<plan>");
    EXPECT_TRUE(v.valid) << cfg.name << ": " << v.message;
  }
}

TEST(Search, SolveFromEveryStateOfAnOptimalPlan) {
  auto t = make("gripper", "p02.pddl");
  ASSERT_TRUE(t.l);
  const SearchOptions astar = options(Algorithm::Astar, HeuristicKind::Max);
  Budget b0;
  const SearchResult opt = t.searcher->solve(astar, b0);
  ASSERT_EQ(opt.status, SearchStatus::Solved);
  ASSERT_EQ(opt.plan.size(), 10u);
  std::vector<int> prefix;
  for (std::size_t i = 0; i <= opt.plan.size(); ++i) {
    const auto s = state_after(*t.tr, prefix);
    Budget b;
    const SearchResult r = t.searcher->solve_from(s.data(), astar, b);  // one Searcher, reused
    ASSERT_EQ(r.status, SearchStatus::Solved) << "from step " << i;
    EXPECT_DOUBLE_EQ(r.cost, static_cast<double>(opt.plan.size() - i)) << "from step " << i;
    if (i < opt.plan.size()) prefix.push_back(opt.plan[i]);
  }
}

/// Start states for searches from nearby states: the initial state (first), its successors,
/// and theirs, until at least `at_least` of them.
std::vector<std::vector<std::uint64_t>> nearby_states(const Transitions& tr,
                                                      std::size_t at_least = 40) {
  std::vector<std::vector<std::uint64_t>> starts(1);
  tr.initial_state(starts[0]);
  Transitions::Scratch scratch;
  for (std::size_t k = 0; k < starts.size() && starts.size() < at_least; ++k) {
    std::vector<int> ops;
    tr.applicable_ops(starts[k].data(), ops);
    for (int o : ops) {
      std::vector<std::uint64_t> next(starts[k].size());
      tr.apply(starts[k].data(), o, next.data(), scratch);
      starts.push_back(next);
    }
  }
  return starts;
}

// SearchOptions::keep_evaluations: one Searcher planning from many nearby states (as the
// hybrid planner's symbolic estimates do: each successor of a state, then their successors)
// finds the same plans as fresh searches, with fewer evaluations; also when the kept states
// are forgotten after every few.
TEST(Search, KeptEvaluationsGiveTheSamePlansWithFewerEvaluations) {
  for (const auto& [dir, problem] : {std::pair{"gripper", "p02.pddl"}, {"blocks", "p01.pddl"}}) {
    SCOPED_TRACE(dir);
    auto t = make(dir, problem);
    ASSERT_TRUE(t.l);
    SearchOptions plain;  // the hybrid planner's estimates
    plain.improve = false;
    plain.landmarks = false;
    plain.type_exploration = false;
    SearchOptions kept = plain, capped = plain;
    kept.keep_evaluations = true;
    capped.keep_evaluations = true;
    capped.kept_evaluations_max = 7;
    const auto starts = nearby_states(*t.tr);
    Searcher keeper(*t.tr), capper(*t.tr);
    std::uint64_t evals_plain = 0, evals_kept = 0;
    for (const auto& s : starts) {
      Searcher fresh(*t.tr);
      Budget b1, b2, b3;
      const SearchResult a = fresh.solve_from(s.data(), plain, b1);
      const SearchResult b = keeper.solve_from(s.data(), kept, b2);
      const SearchResult c = capper.solve_from(s.data(), capped, b3);
      ASSERT_EQ(a.status, SearchStatus::Solved);
      EXPECT_EQ(b.status, a.status);
      EXPECT_EQ(b.plan, a.plan);
      EXPECT_EQ(c.plan, a.plan);
      EXPECT_EQ(b.stats.expanded, a.stats.expanded);
      evals_plain += a.stats.evaluated;
      evals_kept += b.stats.evaluated;
    }
    EXPECT_LT(evals_kept, evals_plain / 2) << starts.size() << " starts";
  }
}

// Searcher::adopt_kept: the evaluations kept for a task carried over to the same task with a
// precondition added to one operator, for the states whose relaxed plan does not run it — the
// hybrid planner's learned conditions. Searches there give the same plans as fresh ones.
TEST(Search, AdoptedEvaluationsGiveTheSamePlansInATaskWithAnAddedPrecondition) {
  for (const auto& [dir, problem] : {std::pair{"gripper", "p02.pddl"}, {"blocks", "p01.pddl"}}) {
    SCOPED_TRACE(dir);
    auto t = make(dir, problem);
    ASSERT_TRUE(t.l);
    SearchOptions plain;
    plain.improve = false;
    plain.landmarks = false;
    plain.type_exploration = false;
    SearchOptions kept = plain;
    kept.keep_evaluations = true;
    const auto starts = nearby_states(*t.tr);
    const std::vector<std::uint64_t>& s0 = starts.front();
    Searcher first(*t.tr);
    Budget b0;
    const SearchResult plan0 = first.solve_from(s0.data(), kept, b0);
    ASSERT_EQ(plan0.status, SearchStatus::Solved);
    for (const auto& s : starts) {
      Budget b;
      first.solve_from(s.data(), kept, b);
    }
    // The plan's first operator needs a goal fact too.
    task::GroundTask changed = t.l->task;
    const int x = plan0.plan.front();
    changed.ops[static_cast<std::size_t>(x)].pre.push_back(changed.goal.front());
    Transitions tr2(changed);
    Searcher adopted(tr2);
    std::size_t carried = 0, refused = 0;
    adopted.adopt_kept(
        first, [&](const std::uint64_t* s, const std::vector<int>& rplan, std::uint64_t* out) {
          if (std::find(rplan.begin(), rplan.end(), x) != rplan.end()) {
            ++refused;
            return false;
          }
          std::copy(s, s + tr2.layout().words(), out);
          ++carried;
          return true;
        });
    EXPECT_GT(carried, 0u);
    EXPECT_GT(refused, 0u);
    EXPECT_EQ(adopted.kept_evaluations(), carried);
    std::uint64_t evals_fresh = 0, evals_adopted = 0;
    for (const auto& s : starts) {
      Searcher fresh(tr2);
      Budget b1, b2;
      const SearchResult a = fresh.solve_from(s.data(), plain, b1);
      const SearchResult b = adopted.solve_from(s.data(), kept, b2);
      EXPECT_EQ(b.status, a.status);
      EXPECT_EQ(b.plan, a.plan);
      EXPECT_EQ(b.stats.expanded, a.stats.expanded);
      evals_fresh += a.stats.evaluated;
      evals_adopted += b.stats.evaluated;
    }
    EXPECT_LT(evals_adopted, evals_fresh);
  }
}

// Orbit search (symbolic/symmetry.hpp): A* with and without it proves the same optimum on
// every test task, and the plans mapped back from representatives are real plans of that
// cost (validated against the PDDL).
TEST(Search, OrbitSearchKeepsTheOptimum) {
  for (const Instance& inst : kInstances) {
    for (HeuristicKind hk : {HeuristicKind::LmCut, HeuristicKind::Max, HeuristicKind::Blind}) {
      SCOPED_TRACE(std::string(inst.name) + " " + symbolic::to_string(hk));
      auto t = make(inst.dir, inst.problem);
      ASSERT_TRUE(t.l);
      SearchOptions on = options(Algorithm::Astar, hk), off = on;
      off.symmetry = false;
      Budget b1, b2;
      const SearchResult r_on = t.searcher->solve(on, b1);
      const SearchResult r_off = t.searcher->solve(off, b2);
      ASSERT_EQ(r_on.status, r_off.status);
      if (r_on.status != SearchStatus::Solved) continue;
      EXPECT_DOUBLE_EQ(r_on.cost, r_off.cost);
      EXPECT_DOUBLE_EQ(r_on.cost, inst.optimal);
      EXPECT_DOUBLE_EQ(validated_cost(t, r_on), inst.optimal);
    }
  }
}

TEST(Search, OrbitSearchCollapsesInterchangeableSwitches) {
  // trap p22: 22 switches that play the same part, 4 million states; the orbits of a switch
  // setting are the numbers of switches on
  auto t = make("trap", "p22.pddl");
  ASSERT_TRUE(t.l);
  Budget budget;
  budget.set_work_limit(100'000);
  const SearchResult r = t.searcher->solve(options(Algorithm::Astar, HeuristicKind::Blind), budget);
  EXPECT_EQ(r.status, SearchStatus::Exhausted) << symbolic::to_string(r.status);
  EXPECT_LT(r.stats.states, 1000u);
}

TEST(Search, OrbitSearchPrunesSymmetricStates) {
  // gripper p02: b1 and b2 are twins, and so are the grippers
  auto t = make("gripper", "p02.pddl");
  ASSERT_TRUE(t.l);
  SearchOptions on = options(Algorithm::Astar, HeuristicKind::Blind), off = on;
  off.symmetry = false;
  Budget b1, b2;
  const SearchResult r_on = t.searcher->solve(on, b1);
  const SearchResult r_off = t.searcher->solve(off, b2);
  ASSERT_EQ(r_on.status, SearchStatus::Solved);
  ASSERT_EQ(r_off.status, SearchStatus::Solved);
  EXPECT_EQ(r_on.cost, 10);
  EXPECT_LT(r_on.stats.states * 2, r_off.stats.states);
  // from a state that is not the initial one, the plan is mapped back from there
  const auto s = state_after(*t.tr, ops_by_name(t.l->task, {"(pick b2 ra right)"}));
  Budget b3;
  const SearchResult r = t.searcher->solve_from(s.data(), on, b3);
  ASSERT_EQ(r.status, SearchStatus::Solved);
  EXPECT_EQ(r.cost, 9);
  EXPECT_TRUE(t.searcher->reaches_goal(s.data(), r.plan));
  EXPECT_DOUBLE_EQ(t.searcher->plan_cost(s.data(), r.plan), 9);
}

TEST(Search, SolveFromADeadState) {
  auto t = make("trap", "p03.pddl");
  ASSERT_TRUE(t.l);
  const auto s = state_after(*t.tr, ops_by_name(t.l->task, {"(finish)"}));
  Budget budget;
  EXPECT_EQ(t.searcher->solve_from(s.data(), {}, budget).status, SearchStatus::Unsolvable);
}

// ------------------------------------------------------------------ plan utilities

TEST(Search, PlanCostAndReachesGoal) {
  auto t = make("roads");
  ASSERT_TRUE(t.l);
  const auto s0 = initial_state(*t.tr);
  const auto direct = ops_by_name(t.l->task, {"(drive s g)"});
  const auto around = ops_by_name(t.l->task, {"(drive s m1)", "(drive m1 m2)", "(drive m2 g)"});
  EXPECT_DOUBLE_EQ(t.searcher->plan_cost(s0.data(), direct), 10);
  EXPECT_DOUBLE_EQ(t.searcher->plan_cost(s0.data(), around), 3);
  EXPECT_DOUBLE_EQ(t.searcher->plan_cost(s0.data(), {}), 0);
  EXPECT_TRUE(t.searcher->reaches_goal(s0.data(), direct));
  EXPECT_FALSE(t.searcher->reaches_goal(s0.data(), {}));
  EXPECT_FALSE(t.searcher->reaches_goal(s0.data(), {around[0], around[1]}));
  // Inapplicable: m1 -> m2 from s.
  EXPECT_EQ(t.searcher->plan_cost(s0.data(), {around[1]}), symbolic::kInfinity);
  EXPECT_FALSE(t.searcher->reaches_goal(s0.data(), {around[1], around[2]}));
}

TEST(Search, EliminateRedundantSteps) {
  auto t = make("gripper");
  ASSERT_TRUE(t.l);
  const auto s0 = initial_state(*t.tr);
  const auto plan = ops_by_name(
      t.l->task, {"(move ra rb)", "(move rb ra)", "(pick b1 ra left)", "(pick b2 ra right)",
                  "(move ra rb)", "(drop b1 rb left)", "(drop b2 rb right)"});
  ASSERT_TRUE(t.searcher->reaches_goal(s0.data(), plan));
  const auto shorter = t.searcher->eliminate_redundant(s0.data(), plan);
  EXPECT_TRUE(t.searcher->reaches_goal(s0.data(), shorter));
  EXPECT_EQ(shorter.size(), 5u);
  EXPECT_DOUBLE_EQ(t.searcher->plan_cost(s0.data(), shorter), 5);
  // A plan with nothing to remove stays as it is.
  EXPECT_EQ(t.searcher->eliminate_redundant(s0.data(), shorter), shorter);
}

}  // namespace
}  // namespace asymov::test
