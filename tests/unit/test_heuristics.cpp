// Delete-relaxation heuristics: values computed by hand on tiny tasks, h_max <= h_add (and
// h_max <= h*), dead ends, goal states, preferred operators, costs, numeric relaxation; LM-cut
// between h_max and h*; object symmetries (orbit search's representatives); landmarks (fact
// and disjunctive, greedy-necessary orderings, the count and its preferred operators).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "pddl/parser.hpp"
#include "symbolic/landmarks.hpp"
#include "symbolic/relaxed.hpp"
#include "symbolic/search.hpp"
#include "symbolic/state.hpp"
#include "symbolic/symmetry.hpp"
#include "task/grounder.hpp"
#include "test_util.hpp"

namespace asymov::test {
namespace {

using symbolic::kInfinity;
using symbolic::RelaxedHeuristic;
using symbolic::Transitions;
using HK = RelaxedHeuristic::Kind;

struct Task {
  std::unique_ptr<Loaded> l;
  std::unique_ptr<Transitions> tr;
};

Task make(const std::string& dir, const std::string& problem = "p01.pddl") {
  Task t;
  t.l = load_dir(dir, problem);
  if (t.l) t.tr = std::make_unique<Transitions>(t.l->task);
  return t;
}

double h(const Transitions& tr, HK kind, const std::vector<std::uint64_t>& s, bool plus_one = false,
         bool unit = false) {
  RelaxedHeuristic rh(tr, kind, plus_one, unit);
  return rh.evaluate(s.data());
}

std::vector<std::uint64_t> init(const Transitions& tr) {
  return initial_state(tr);
}

// ------------------------------------------------------------------ hand-computed values

TEST(Heuristics, GripperInitialValues) {
  auto t = make("gripper");
  ASSERT_TRUE(t.l);
  const auto s0 = init(*t.tr);
  // Goal (at b1 rb), (at b2 rb). Each needs drop(b, rb, g): pre (carry b g) [1: a pick] and
  // (at-robby rb) [1: a move], plus the drop itself.
  //   h_max = max(1, 1) + 1 = 2
  //   h_add = 2 * (1 + 1 + 1) = 6
  //   h_FF  = pick b1, pick b2, move, drop b1, drop b2 = 5 (the move is shared)
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::Max, s0), 2);
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::Add, s0), 6);
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::FF, s0), 5);
}

TEST(Heuristics, GripperAfterMovingEmptyHanded) {
  auto t = make("gripper");
  ASSERT_TRUE(t.l);
  // After (move ra rb): picks need (at-robby ra) again, so each (carry b g) costs 2, drops 3.
  //   h_max = max(2, 0) + 1 = 3; h_add = 2 * (2 + 0 + 1) = 6;
  //   h_FF = move back, pick, pick, drop, drop = 5.
  const auto s = state_after(*t.tr, ops_by_name(t.l->task, {"(move ra rb)"}));
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::Max, s), 3);
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::Add, s), 6);
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::FF, s), 5);
}

TEST(Heuristics, BriefcaseConditionalEffects) {
  auto t = make("briefcase");
  ASSERT_TRUE(t.l);
  // (at dictionary office) comes from the conditional effect of (move-briefcase home office)
  // under (in dictionary), which (put-in dictionary home) gives at cost 1. (at paycheck home)
  // holds already (deletes are ignored). All three heuristics: 2.
  const auto s0 = init(*t.tr);
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::Max, s0), 2);
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::Add, s0), 2);
  RelaxedHeuristic ff(*t.tr, HK::FF);
  EXPECT_DOUBLE_EQ(ff.evaluate(s0.data()), 2);
  // Both operators of the relaxed plan apply in the initial state.
  EXPECT_EQ(plan_names(t.l->task, ff.preferred()),
            (std::vector<std::string>{"(move-briefcase home office)", "(put-in dictionary home)"}));
}

TEST(Heuristics, NegativeGoalThroughComplements) {
  auto t = make("lights");
  ASSERT_TRUE(t.l);
  const auto s0 = init(*t.tr);
  // (on a) by switch-on a, (not (on b)) by switch-off b: independent, 1 each.
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::Max, s0), 1);
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::Add, s0), 2);
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::FF, s0), 2);
}

TEST(Heuristics, ActionCostsCount) {
  auto t = make("roads");
  ASSERT_TRUE(t.l);
  const auto s0 = init(*t.tr);
  // (at g): directly at cost 10, or via m1 and m2 at 1 + 1 + 1.
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::Max, s0), 3);
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::Add, s0), 3);
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::FF, s0), 3);
  // unit: plan length, so the direct road (1 step) wins.
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::Max, s0, false, true), 1);
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::FF, s0, false, true), 1);
  // cost + 1: direct 11, around (1+1) * 3 = 6.
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::Add, s0, true, false), 6);
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::FF, s0, true, false), 6);
}

TEST(Heuristics, ZeroCostActionsWithPlusOne) {
  auto t = make("fuel");
  ASSERT_TRUE(t.l);
  const auto s0 = init(*t.tr);
  // (at t1 c): drive a c (10) or drive a b (4) + drive b c (4). The relaxation keeps fuel in
  // [5, 5] until a drive fires: (>= fuel 4) holds, (>= fuel 10) needs the refuel... which only
  // assigns 6. Once drive a b fires (decrease: fuel may drop to -inf, never rise), refuel at b
  // (cost 0) widens it to [-inf, 6]: still no 10. So the cheapest relaxed route is 4 + 4.
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::Max, s0), 8);
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::Add, s0), 8);
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::FF, s0), 8);
}

// --------------------------------------------------------------- goals and dead ends

TEST(Heuristics, ZeroOnGoalStates) {
  struct Case {
    const char* dir;
    const char* problem;
    std::vector<std::string> plan;
  };
  const Case cases[] = {
      {"gripper",
       "p01.pddl",
       {"(pick b1 ra left)", "(pick b2 ra right)", "(move ra rb)", "(drop b1 rb left)",
        "(drop b2 rb right)"}},
      {"gripper", "at-goal.pddl", {}},
      {"lights", "p01.pddl", {"(switch-on a)", "(switch-off b)"}},
      {"bank", "p01.pddl", {"(double)", "(double)", "(double)", "(double)"}},
      {"fuel", "p01.pddl", {"(drive t1 a b)", "(refuel t1 b)", "(drive t1 b c)"}},
  };
  for (const Case& c : cases) {
    auto t = make(c.dir, c.problem);
    ASSERT_TRUE(t.l);
    const auto s = state_after(*t.tr, ops_by_name(t.l->task, c.plan));
    ASSERT_TRUE(t.tr->is_goal(s.data())) << c.dir;
    for (HK k : {HK::Max, HK::Add, HK::FF}) {
      RelaxedHeuristic rh(*t.tr, k);
      EXPECT_DOUBLE_EQ(rh.evaluate(s.data()), 0) << c.dir << " kind " << static_cast<int>(k);
      EXPECT_TRUE(rh.preferred().empty());
      EXPECT_TRUE(rh.relaxed_plan().empty());
    }
  }
}

TEST(Heuristics, DeadEndIsInfinity) {
  auto t = make("gripper", "unreachable.pddl");
  ASSERT_TRUE(t.l);
  const auto s0 = init(*t.tr);
  for (HK k : {HK::Max, HK::Add, HK::FF}) {
    RelaxedHeuristic rh(*t.tr, k);
    EXPECT_EQ(rh.evaluate(s0.data()), kInfinity);
    EXPECT_TRUE(rh.preferred().empty());
  }
}

TEST(Heuristics, DeadEndAfterAnIrreversibleStep) {
  auto t = make("trap", "p03.pddl");
  ASSERT_TRUE(t.l);
  const auto s0 = init(*t.tr);
  // Initially relaxed-solvable: flip-on s1 and finish, in any order: 2.
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::FF, s0), 2);
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::Max, s0), 1);
  // After (finish) nothing can flip s1 any more.
  const auto s = state_after(*t.tr, ops_by_name(t.l->task, {"(finish)"}));
  for (HK k : {HK::Max, HK::Add, HK::FF}) EXPECT_EQ(h(*t.tr, k, s), kInfinity);
}

TEST(Heuristics, NumericDeadEnd) {
  auto t = make("fuel", "p02.pddl");
  ASSERT_TRUE(t.l);
  const auto s0 = init(*t.tr);
  // Fuel never exceeds 3, every road is 4 long.
  for (HK k : {HK::Max, HK::Add, HK::FF}) EXPECT_EQ(h(*t.tr, k, s0), kInfinity);
}

TEST(Heuristics, NumericGoal) {
  auto t = make("bank");
  ASSERT_TRUE(t.l);
  const auto s0 = init(*t.tr);
  // One increase (deposit) makes the upper bound of money infinite: one step relaxed.
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::Max, s0), 1);
  EXPECT_DOUBLE_EQ(h(*t.tr, HK::FF, s0), 1);
}

TEST(Heuristics, ScalingTowardZeroIsRelaxedReachable) {
  // Regression (fixed bug): the numeric relaxation (RelaxedHeuristic::widen) widens a variable for
  // scale-up / scale-down only when the factor makes values grow (or flips the sign), so a value
  // that can only shrink toward 0 keeps its initial interval. tests/data/halving/p01.pddl: money =
  // 16, goal (<= (money) 5), (halve) = (scale-down (money) 2). Observed: h = infinity for max, add
  // and FF (and `asymov pddl-plan` says "proven unsolvable", exit 10). Expected: a finite h (the
  // plan (halve) (halve) is valid, so h_max <= 2). Same with (scale-up (money) 0.5) in
  // halving/p02.pddl.
  for (const char* problem : {"p01.pddl", "p02.pddl"}) {
    auto t = make("halving", problem);
    ASSERT_TRUE(t.l);
    const auto s0 = init(*t.tr);
    for (HK k : {HK::Max, HK::Add, HK::FF}) EXPECT_LT(h(*t.tr, k, s0), kInfinity) << problem;
    EXPECT_LE(h(*t.tr, HK::Max, s0), 2) << problem;
  }
}

TEST(Heuristics, AssignFromAFluentFollowsItsSource) {
  // Regression (fixed bug): a numeric effect whose value reads another fluent is evaluated once,
  // when its relaxed operator first fires; when the source fluent widens later, the effect is not
  // applied again. tests/data/copy/p01.pddl: (copy) = (assign (y) (x)) is declared before (bump) =
  // (increase (x) 1); x = y = 0; goal (>= (y) 3). Observed: h = infinity (exit 10 from the
  // CLI). Expected: finite (bump bump bump copy is valid, so h_max <= 4). Declaring bump
  // first hides the bug.
  auto t = make("copy");
  ASSERT_TRUE(t.l);
  const auto s0 = init(*t.tr);
  for (HK k : {HK::Max, HK::Add, HK::FF}) EXPECT_LT(h(*t.tr, k, s0), kInfinity);
  EXPECT_LE(h(*t.tr, HK::Max, s0), 4);
}

// ------------------------------------------------------------------ preferred operators

TEST(Heuristics, PreferredOperatorsAreApplicableRelaxedPlanOps) {
  for (const char* dir : {"gripper", "briefcase", "doors", "blocks", "amphibian", "fuel", "bank",
                          "roads", "lights"}) {
    auto t = make(dir);
    ASSERT_TRUE(t.l);
    const auto s0 = init(*t.tr);
    RelaxedHeuristic ff(*t.tr, HK::FF);
    const double v = ff.evaluate(s0.data());
    ASSERT_LT(v, kInfinity) << dir;
    ASSERT_GT(v, 0) << dir;
    const auto& pref = ff.preferred();
    const auto& plan = ff.relaxed_plan();
    EXPECT_FALSE(pref.empty()) << dir;
    EXPECT_TRUE(std::is_sorted(pref.begin(), pref.end())) << dir;
    for (int o : pref) {
      EXPECT_TRUE(t.tr->applicable(s0.data(), o)) << dir << " " << t.l->task.ops[o].name;
      EXPECT_NE(std::find(plan.begin(), plan.end(), o), plan.end()) << dir;
    }
    // Every applicable operator of the relaxed plan is preferred.
    for (int o : plan) {
      if (t.tr->applicable(s0.data(), o)) {
        EXPECT_NE(std::find(pref.begin(), pref.end(), o), pref.end()) << dir;
      }
    }
  }
}

TEST(Heuristics, GripperPreferredOperators) {
  auto t = make("gripper");
  ASSERT_TRUE(t.l);
  const auto s0 = init(*t.tr);
  RelaxedHeuristic ff(*t.tr, HK::FF);
  ASSERT_DOUBLE_EQ(ff.evaluate(s0.data()), 5);
  EXPECT_EQ(ff.relaxed_plan().size(), 5u);
  // The two picks and the move apply now; the drops do not.
  const auto names = plan_names(t.l->task, ff.preferred());
  ASSERT_EQ(names.size(), 3u);
  EXPECT_NE(std::find(names.begin(), names.end(), "(move ra rb)"), names.end());
  int picks = 0;
  for (const auto& n : names) picks += n.rfind("(pick b", 0) == 0 ? 1 : 0;
  EXPECT_EQ(picks, 2);
}

// ------------------------------------------------------------- properties over states

/// States of a deterministic random walk from the initial state.
std::vector<std::vector<std::uint64_t>> walk(const Transitions& tr, int steps, unsigned seed) {
  std::vector<std::vector<std::uint64_t>> out;
  std::mt19937 rng(seed);
  auto s = init(tr);
  std::vector<std::uint64_t> next(s.size());
  Transitions::Scratch scratch;
  std::vector<int> ops;
  out.push_back(s);
  for (int i = 0; i < steps; ++i) {
    ops.clear();
    tr.applicable_ops(s.data(), ops);
    if (ops.empty()) break;
    const int o = ops[rng() % ops.size()];
    tr.apply(s.data(), o, next.data(), scratch);
    s.swap(next);
    out.push_back(s);
  }
  return out;
}

TEST(Heuristics, MaxAtMostAddAtMostOnDeleteFreeTasks) {
  for (const char* dir :
       {"gripper", "briefcase", "doors", "blocks", "amphibian", "lights", "roads", "trap"}) {
    auto t = make(dir, std::string(dir) == "trap" ? "p03.pddl" : "p01.pddl");
    ASSERT_TRUE(t.l);
    RelaxedHeuristic hmax(*t.tr, HK::Max), hadd(*t.tr, HK::Add), hff(*t.tr, HK::FF);
    for (const auto& s : walk(*t.tr, 60, 7)) {
      const double m = hmax.evaluate(s.data()), a = hadd.evaluate(s.data());
      const double f = hff.evaluate(s.data());
      EXPECT_LE(m, a) << dir;
      // The relaxed plan counts each operator once, h_add once per use.
      EXPECT_LE(f, a) << dir;
      EXPECT_LE(m, f) << dir;
      EXPECT_EQ(m == kInfinity, a == kInfinity) << dir;
      EXPECT_EQ(m == kInfinity, f == kInfinity) << dir;
      EXPECT_EQ(m == 0, t.tr->is_goal(s.data())) << dir;
    }
  }
}

// Indexed with or without the applicability walk, the same operators are applicable, in the
// same order, in every state (and they are exactly those whose preconditions hold).
TEST(Transitions, ApplicableOpsAreTheSameWithOrWithoutTheWalkIndex) {
  for (const char* dir : {"gripper", "briefcase", "doors", "blocks", "lights", "roads", "trap"}) {
    auto t = make(dir, std::string(dir) == "trap" ? "p03.pddl" : "p01.pddl");
    ASSERT_TRUE(t.l);
    const Transitions plain(t.l->task, false);
    std::vector<int> a, b;
    for (const auto& s : walk(*t.tr, 60, 9)) {
      a.clear();
      b.clear();
      t.tr->applicable_ops(s.data(), a);
      plain.applicable_ops(s.data(), b);
      EXPECT_EQ(a, b) << dir;
      std::vector<int> every;
      for (int o = 0; o < static_cast<int>(t.l->task.ops.size()); ++o)
        if (plain.applicable(s.data(), o)) every.push_back(o);
      std::vector<int> sorted = b;
      std::sort(sorted.begin(), sorted.end());
      EXPECT_EQ(sorted, every) << dir;
    }
  }
}

TEST(Heuristics, MaxIsAdmissibleAlongOptimalPlans) {
  for (const char* dir : {"gripper", "briefcase", "doors", "blocks", "amphibian", "lights", "roads",
                          "fuel", "bank"}) {
    auto t = make(dir);
    ASSERT_TRUE(t.l);
    symbolic::Searcher searcher(*t.tr);
    symbolic::SearchOptions opt;
    opt.algorithm = symbolic::Algorithm::Astar;
    opt.heuristic = symbolic::HeuristicKind::Blind;
    Budget b;
    auto res = searcher.solve(opt, b);
    ASSERT_EQ(res.status, symbolic::SearchStatus::Solved) << dir;
    // h*(s_i) is the cost of the rest of the optimal plan.
    RelaxedHeuristic hmax(*t.tr, HK::Max);
    std::vector<int> prefix;
    for (std::size_t i = 0; i <= res.plan.size(); ++i) {
      const auto s = state_after(*t.tr, prefix);
      const std::vector<int> rest(res.plan.begin() + static_cast<std::ptrdiff_t>(i),
                                  res.plan.end());
      const double hstar = searcher.plan_cost(s.data(), rest);
      EXPECT_LE(hmax.evaluate(s.data()), hstar + 1e-9) << dir << " step " << i;
      if (i < res.plan.size()) prefix.push_back(res.plan[i]);
    }
  }
}

TEST(Heuristics, EvaluationsAreCountedAndRepeatable) {
  auto t = make("gripper", "p02.pddl");
  ASSERT_TRUE(t.l);
  RelaxedHeuristic ff(*t.tr, HK::FF);
  const auto states = walk(*t.tr, 20, 3);
  std::vector<double> first;
  for (const auto& s : states) first.push_back(ff.evaluate(s.data()));
  for (std::size_t i = 0; i < states.size(); ++i) {
    EXPECT_DOUBLE_EQ(ff.evaluate(states[i].data()), first[i]);
  }
  EXPECT_EQ(ff.evaluations(), 2 * states.size());
  EXPECT_EQ(ff.kind(), HK::FF);
}

/// A task with many facts true at once (items spread over a corridor), so the relaxed
/// exploration's cost buckets hold many nodes each.
std::unique_ptr<Loaded> corridor(int cells, int items) {
  std::string dom = R"((define (domain corridor) (:requirements :strips :typing)
    (:types cell item)
    (:predicates (at ?c - cell) (adj ?a ?b - cell) (item-at ?i - item ?c - cell)
                 (holding ?i - item) (free))
    (:action move :parameters (?a ?b - cell) :precondition (and (at ?a) (adj ?a ?b))
      :effect (and (at ?b) (not (at ?a))))
    (:action pick :parameters (?i - item ?c - cell)
      :precondition (and (at ?c) (item-at ?i ?c) (free))
      :effect (and (holding ?i) (not (item-at ?i ?c)) (not (free))))
    (:action drop :parameters (?i - item ?c - cell) :precondition (and (at ?c) (holding ?i))
      :effect (and (item-at ?i ?c) (free) (not (holding ?i))))))";
  // Appended piece by piece: GCC 12 warns (-Wrestrict, falsely) on "c" + std::to_string(i).
  auto name = [](char kind, int i) {
    std::string n(1, kind);
    n += std::to_string(i);
    return n;
  };
  std::string prob = "(define (problem c) (:domain corridor) (:objects";
  for (int c = 0; c < cells; ++c) (prob += ' ') += name('c', c);
  prob += " - cell";
  for (int i = 0; i < items; ++i) (prob += ' ') += name('i', i);
  prob += " - item) (:init (at c0) (free)";
  for (int c = 0; c + 1 < cells; ++c) {
    const std::string a = name('c', c), b = name('c', c + 1);
    prob += " (adj ";
    prob += a;
    prob += ' ';
    prob += b;
    prob += ") (adj ";
    prob += b;
    prob += ' ';
    prob += a;
    prob += ')';
  }
  auto item_at = [&](int i, int c) {
    prob += " (item-at ";
    prob += name('i', i);
    prob += ' ';
    prob += name('c', c);
    prob += ')';
  };
  for (int i = 0; i < items; ++i) item_at(i, i % cells);
  prob += ") (:goal (and";
  for (int i = 0; i < items; ++i) item_at(i, (i * 7 + 3) % cells);
  prob += ")))";
  return load_text(dom, prob, "corridor");
}

/// h_max or h_add by a plain fixpoint over the ground operators (STRIPS and conditional
/// effects, constant costs), the definition the exploration must agree with.
double fixpoint(const task::GroundTask& t, const std::uint64_t* s, bool max) {
  std::vector<double> cost(t.facts.size(), kInfinity);
  for (std::size_t f = 0; f < t.facts.size(); ++f)
    if (symbolic::StateLayout::test(s, static_cast<int>(f))) cost[f] = 0;
  auto combine = [&](const std::vector<int>& a, const std::vector<int>* b) {
    double c = 0;
    for (int f : a) c = max ? std::max(c, cost[f]) : c + cost[f];
    if (b) {
      for (int f : *b) c = max ? std::max(c, cost[f]) : c + cost[f];
    }
    return c;
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (const auto& op : t.ops) {
      auto relax = [&](const std::vector<int>* extra, const std::vector<int>& adds) {
        const double c = combine(op.pre, extra) + op.cost;
        for (int f : adds) {
          if (c < cost[f]) {
            cost[f] = c;
            changed = true;
          }
        }
      };
      relax(nullptr, op.add);
      for (const auto& ce : op.cond) relax(&ce.cond, ce.add);
    }
  }
  return combine(t.goal, nullptr);
}

TEST(Heuristics, MaxAndAddAgreeWithAFixpointOnLargeBuckets) {
  for (int items : {8, 40, 120}) {
    auto l = corridor(12, items);
    ASSERT_TRUE(l);
    Transitions tr(l->task);
    RelaxedHeuristic hmax(tr, HK::Max), hadd(tr, HK::Add), hff(tr, HK::FF);
    for (const auto& s : walk(tr, 80, 11)) {
      EXPECT_EQ(hmax.evaluate(s.data()), fixpoint(l->task, s.data(), true)) << items;
      EXPECT_EQ(hadd.evaluate(s.data()), fixpoint(l->task, s.data(), false)) << items;
      const double f = hff.evaluate(s.data());
      EXPECT_LE(f, hadd.evaluate(s.data())) << items;
      for (int o : hff.preferred()) EXPECT_TRUE(tr.applicable(s.data(), o));
    }
  }
  for (const char* dir : {"gripper", "briefcase", "doors", "blocks", "lights", "roads"}) {
    auto t = make(dir);
    ASSERT_TRUE(t.l);
    RelaxedHeuristic hmax(*t.tr, HK::Max), hadd(*t.tr, HK::Add);
    for (const auto& s : walk(*t.tr, 40, 5)) {
      EXPECT_EQ(hmax.evaluate(s.data()), fixpoint(t.l->task, s.data(), true)) << dir;
      EXPECT_EQ(hadd.evaluate(s.data()), fixpoint(t.l->task, s.data(), false)) << dir;
    }
  }
}

/// h_FF by the definition its exploration must match, step by step (STRIPS and conditional
/// effects, constant costs): relaxed operators in id order (each operator's unconditional
/// part, then its conditional effects, then the goal); nodes settle in (cost, node) order,
/// and when a node settles, the operators whose last precondition it was fire in id order; a
/// fact's supporter is the first to reach its cost (with `ties_last`, the last one of positive
/// cost); the exploration stops when the goal fires. Returns h, the relaxed plan's operators
/// (sorted) and the preferred operators.
struct RefFF {
  double h = kInfinity;
  std::vector<int> plan, preferred;
};
RefFF reference_ff(const Transitions& tr, const std::uint64_t* s, bool ties_last, bool plus_one,
                   bool unit) {
  const task::GroundTask& t = tr.task();
  struct ROp {
    int op;
    std::vector<int> pre, add;
    double cost;
  };
  std::vector<ROp> rops;
  auto op_cost = [&](const task::Operator& op) {
    double c = unit ? (op.is_goal_op ? 0 : 1) : op.cost;
    if (plus_one && !op.is_goal_op && !unit) c += 1;
    return c;
  };
  auto add_rop = [&](int o, std::vector<int> pre, const std::vector<int>& adds, double cost) {
    std::sort(pre.begin(), pre.end());
    pre.erase(std::unique(pre.begin(), pre.end()), pre.end());
    ROp r{o, pre, {}, cost};
    for (int f : adds) {
      if (!std::binary_search(pre.begin(), pre.end(), f)) r.add.push_back(f);
    }
    if (o < 0 || !r.add.empty()) rops.push_back(r);
  };
  for (std::size_t o = 0; o < t.ops.size(); ++o) {
    const auto& op = t.ops[o];
    if (!op.add.empty()) add_rop(static_cast<int>(o), op.pre, op.add, op_cost(op));
    for (const auto& ce : op.cond) {
      std::vector<int> pre = op.pre;
      pre.insert(pre.end(), ce.cond.begin(), ce.cond.end());
      if (!ce.add.empty()) add_rop(static_cast<int>(o), pre, ce.add, op_cost(op));
    }
  }
  const int goal = static_cast<int>(rops.size());
  add_rop(-1, t.goal, {}, 0);
  const std::size_t F = t.facts.size();
  std::vector<double> cost(F, kInfinity);
  std::vector<int> sup(F, -1);
  std::vector<char> settled(F, 0);
  for (std::size_t f = 0; f < F; ++f)
    if (symbolic::StateLayout::test(s, static_cast<int>(f))) cost[f] = 0;
  bool reached = false;
  auto fire = [&](int r) {
    if (r == goal) {
      reached = true;
      return;
    }
    std::vector<double> pc;
    for (int f : rops[r].pre) pc.push_back(cost[f]);
    std::sort(pc.begin(), pc.end());  // the order they settled in
    double c = 0;
    for (double v : pc) c += v;
    c += rops[r].cost;
    for (int f : rops[r].add) {
      if (c < cost[f]) {
        cost[f] = c;
        sup[f] = r;
      } else if (ties_last && c == cost[f] && rops[r].cost > 0) {
        sup[f] = r;
      }
    }
  };
  for (std::size_t r = 0; r < rops.size() && !reached; ++r) {
    if (rops[r].pre.empty()) fire(static_cast<int>(r));
  }
  while (!reached) {
    int n = -1;
    for (std::size_t f = 0; f < F; ++f) {
      if (!settled[f] && cost[f] < kInfinity && (n < 0 || cost[f] < cost[n]))
        n = static_cast<int>(f);
    }
    if (n < 0) break;
    settled[n] = 1;
    for (std::size_t r = 0; r < rops.size() && !reached; ++r) {
      const auto& pre = rops[r].pre;
      if (!std::binary_search(pre.begin(), pre.end(), n)) continue;
      if (std::all_of(pre.begin(), pre.end(), [&](int f) { return settled[f] != 0; }))
        fire(static_cast<int>(r));
    }
  }
  RefFF out;
  if (!reached) return out;
  out.h = 0;
  std::vector<char> seen(F, 0), used(t.ops.size(), 0);
  std::vector<int> stack(t.goal.begin(), t.goal.end());
  while (!stack.empty()) {
    const int f = stack.back();
    stack.pop_back();
    if (seen[f] || cost[f] == 0) continue;
    seen[f] = 1;
    const ROp& r = rops[sup[f]];
    if (!used[r.op]) {
      used[r.op] = 1;
      out.h += op_cost(t.ops[r.op]);
      out.plan.push_back(r.op);
      if (tr.applicable(s, r.op)) out.preferred.push_back(r.op);
    }
    stack.insert(stack.end(), r.pre.begin(), r.pre.end());
  }
  std::sort(out.plan.begin(), out.plan.end());
  std::sort(out.preferred.begin(), out.preferred.end());
  return out;
}

TEST(Heuristics, RelaxedPlansFollowTheSettleOrderAcrossEvaluations) {
  // The exploration keeps state between evaluations (each relaxed operator watches one
  // precondition) and fires the operators of one settle in an order of its own: values,
  // relaxed plans and preferred operators must still be the definition's, in every state of a
  // walk, visited forwards and then backwards by the same heuristic.
  struct Case {
    std::unique_ptr<Loaded> l;
    const char* name;
  };
  // `one` and `two` reach g at the same cost 4 when y settles; `two` comes to watch y first
  // (its other precondition q settles before one's p), so it fires first, though `one` has
  // the lower id: `one` must support g (h = 3), or with ties_last `two` (h = 4).
  const std::string tie_domain = R"((define (domain tie) (:requirements :strips :action-costs)
    (:predicates (q) (p) (y) (g)) (:functions (total-cost))
    (:action a :precondition (q) :effect (and (p) (increase (total-cost) 1)))
    (:action b :precondition (p) :effect (and (y) (increase (total-cost) 1)))
    (:action one :precondition (and (p) (y)) :effect (and (g) (increase (total-cost) 1)))
    (:action two :precondition (and (q) (y)) :effect (and (g) (increase (total-cost) 2)))))";
  const std::string tie_problem = R"((define (problem tie) (:domain tie) (:init (q)
    (= (total-cost) 0)) (:goal (g)) (:metric minimize (total-cost))))";
  {
    auto l = load_text(tie_domain, tie_problem, "tie");
    ASSERT_TRUE(l);
    Transitions tr(l->task);
    const auto s = init(tr);
    for (bool ties_last : {false, true}) {
      RelaxedHeuristic ff(tr, HK::FF);
      ff.set_supporter_ties_last(ties_last);
      EXPECT_EQ(ff.evaluate(s.data()), ties_last ? 4 : 3);
      EXPECT_EQ(ff.evaluate(s.data()), ties_last ? 4 : 3);
    }
  }
  std::vector<Case> cases;
  cases.push_back({load_text(tie_domain, tie_problem, "tie"), "tie"});
  cases.push_back({corridor(12, 8), "corridor 8"});
  cases.push_back({corridor(6, 30), "corridor 30"});
  for (const char* dir : {"gripper", "briefcase", "doors", "blocks", "lights", "roads"})
    cases.push_back({load_dir(dir, "p01.pddl"), dir});
  for (const auto& c : cases) {
    ASSERT_TRUE(c.l) << c.name;
    Transitions tr(c.l->task);
    auto states = walk(tr, 60, 13);
    const std::size_t n = states.size();
    for (std::size_t i = n; i-- > 0;) states.push_back(states[i]);
    for (bool ties_last : {false, true}) {
      for (int costs = 0; costs < 3; ++costs) {
        const bool plus_one = costs == 1, unit = costs == 2;
        RelaxedHeuristic ff(tr, HK::FF, plus_one, unit);
        ff.set_supporter_ties_last(ties_last);
        for (const auto& s : states) {
          const RefFF ref = reference_ff(tr, s.data(), ties_last, plus_one, unit);
          EXPECT_EQ(ff.evaluate(s.data()), ref.h) << c.name;
          std::vector<int> plan = ff.relaxed_plan();
          std::sort(plan.begin(), plan.end());
          EXPECT_EQ(plan, ref.plan) << c.name << " ties_last " << ties_last << " costs " << costs;
          EXPECT_EQ(ff.preferred(), ref.preferred) << c.name;
        }
      }
    }
  }
}

TEST(Transitions, ApplicableOperatorsAreExactlyThoseWhosePreconditionsHold) {
  auto l = corridor(10, 50);
  ASSERT_TRUE(l);
  Transitions tr(l->task);
  std::vector<int> ops, expected;
  for (const auto& s : walk(tr, 60, 13)) {
    ops.clear();
    tr.applicable_ops(s.data(), ops);
    expected.clear();
    for (std::size_t o = 0; o < l->task.ops.size(); ++o) {
      bool ok = true;
      for (int f : l->task.ops[o].pre) ok = ok && symbolic::StateLayout::test(s.data(), f);
      if (ok) expected.push_back(static_cast<int>(o));
    }
    EXPECT_EQ(ops, expected);
    for (int o : expected) EXPECT_TRUE(tr.applicable(s.data(), o));
  }
}

// ------------------------------------------------------------------------- symmetries

TEST(Symmetry, GripperBallsAndGrippersAreClasses) {
  // p02: b1 and b2 go from ra to rc, b3 from rc to ra; left and right are alike.
  auto t = make("gripper", "p02.pddl");
  ASSERT_TRUE(t.l);
  symbolic::Symmetry sym(*t.tr);
  EXPECT_TRUE(sym.active());
  EXPECT_EQ(sym.num_classes(), 2u);            // {b1, b2}, {left, right}
  EXPECT_EQ(sym.num_symmetric_objects(), 4u);  // not b3, not the rooms
}

TEST(Symmetry, InactiveWithConditionalEffects) {
  auto b = make("briefcase");
  ASSERT_TRUE(b.l);
  EXPECT_FALSE(symbolic::Symmetry(*b.tr).active());
}

TEST(Symmetry, SymmetricStatesShareARepresentativeOfTheSameCost) {
  auto t = make("gripper", "p02.pddl");
  ASSERT_TRUE(t.l);
  symbolic::Symmetry sym(*t.tr);
  const std::size_t W = t.tr->layout().words();
  const std::vector<std::vector<std::string>> twins = {
      {"(pick b1 ra left)", "(pick b2 ra right)"},
      {"(pick b1 ra right)", "(pick b2 ra left)"},
      {"(pick b1 ra left)", "(pick b2 ra left)"},
  };
  std::vector<std::vector<std::uint64_t>> reps;
  symbolic::Searcher searcher(*t.tr);
  symbolic::SearchOptions opt;
  opt.algorithm = symbolic::Algorithm::Astar;
  opt.heuristic = symbolic::HeuristicKind::Blind;
  opt.symmetry = false;
  for (const auto& plan : twins) {
    for (const auto& step : plan) {
      const auto s = state_after(*t.tr, ops_by_name(t.l->task, {step}));
      std::vector<std::uint64_t> rep(W);
      sym.canonicalize(s.data(), rep.data());
      reps.push_back(rep);
      Budget b1, b2;
      const auto from_s = searcher.solve_from(s.data(), opt, b1);
      const auto from_rep = searcher.solve_from(rep.data(), opt, b2);
      ASSERT_EQ(from_s.status, symbolic::SearchStatus::Solved);
      ASSERT_EQ(from_rep.status, symbolic::SearchStatus::Solved);
      EXPECT_DOUBLE_EQ(from_s.cost, from_rep.cost) << step;
    }
  }
  // one pick of b1 or b2 with either gripper: four states, one orbit, one representative
  for (const auto& r : reps) EXPECT_EQ(r, reps[0]);
  // picking b3 (in rc: not reachable first, but a state all the same) is another orbit
  const auto s3 = state_after(*t.tr, ops_by_name(t.l->task, {"(move ra rb)"}));
  std::vector<std::uint64_t> rep3(W);
  sym.canonicalize(s3.data(), rep3.data());
  EXPECT_NE(rep3, reps[0]);
}

// ------------------------------------------------------------------------------ LM-cut

TEST(Heuristics, LmCutGripperInitial) {
  auto t = make("gripper");
  ASSERT_TRUE(t.l);
  symbolic::LmCut lc(*t.tr);
  ASSERT_TRUE(lc.supported());
  // Landmarks {drop b1}, {drop b2}, {pick b1}, {pick b2}, {move ra rb}: 5, the optimum
  // (h_max says 2).
  EXPECT_DOUBLE_EQ(lc.evaluate(init(*t.tr).data()), 5);
}

TEST(Heuristics, LmCutUnsupportedWithConditionalEffects) {
  auto t = make("briefcase");
  ASSERT_TRUE(t.l);
  EXPECT_FALSE(symbolic::LmCut(*t.tr).supported());
}

TEST(Heuristics, LmCutBetweenMaxAndOptimalAlongOptimalPlans) {
  int supported = 0;
  for (const char* dir :
       {"gripper", "doors", "blocks", "amphibian", "lights", "roads", "fuel", "bank", "trap"}) {
    auto t = make(dir, std::string(dir) == "trap" ? "p03.pddl" : "p01.pddl");
    ASSERT_TRUE(t.l);
    symbolic::LmCut lc(*t.tr);
    if (!lc.supported()) continue;
    ++supported;
    symbolic::Searcher searcher(*t.tr);
    symbolic::SearchOptions opt;
    opt.algorithm = symbolic::Algorithm::Astar;
    opt.heuristic = symbolic::HeuristicKind::Blind;
    Budget b;
    auto res = searcher.solve(opt, b);
    if (res.status != symbolic::SearchStatus::Solved) {
      // unsolvable: LM-cut may say so only where the relaxation does
      RelaxedHeuristic hmax(*t.tr, HK::Max);
      const auto s0 = init(*t.tr);
      EXPECT_EQ(lc.evaluate(s0.data()) == kInfinity, hmax.evaluate(s0.data()) == kInfinity);
      continue;
    }
    RelaxedHeuristic hmax(*t.tr, HK::Max);
    std::vector<int> prefix;
    for (std::size_t i = 0; i <= res.plan.size(); ++i) {
      const auto s = state_after(*t.tr, prefix);
      const std::vector<int> rest(res.plan.begin() + static_cast<std::ptrdiff_t>(i),
                                  res.plan.end());
      const double hstar = searcher.plan_cost(s.data(), rest);
      const double v = lc.evaluate(s.data());
      EXPECT_LE(v, hstar + 1e-9) << dir << " step " << i;
      EXPECT_GE(v, hmax.evaluate(s.data()) - 1e-9) << dir << " step " << i;
      EXPECT_DOUBLE_EQ(lc.evaluate(s.data()), v) << "repeatable";
      if (i < res.plan.size()) prefix.push_back(res.plan[i]);
    }
    // random states too: never above h_max's dead-end verdict, zero exactly at goals
    for (const auto& s : walk(*t.tr, 40, 11)) {
      const double m = hmax.evaluate(s.data()), v = lc.evaluate(s.data());
      EXPECT_EQ(m == kInfinity, v == kInfinity) << dir;
      if (m != kInfinity) {
        EXPECT_GE(v, m - 1e-9) << dir;
      }
      EXPECT_EQ(v == 0, t.tr->is_goal(s.data())) << dir;
    }
  }
  EXPECT_GE(supported, 3);
}

// ------------------------------------------------------------------ landmarks (LAMA)

/// The landmark-count value and preferred operators after `plan`, with the accepted set
/// carried along the path as the search does.
struct LmAfter {
  int h = 0;
  std::vector<std::string> preferred;
};
LmAfter lm_after(const Task& t, const symbolic::Landmarks& lms,
                 const std::vector<std::string>& plan) {
  const auto ops = ops_by_name(t.l->task, plan);
  std::vector<std::uint64_t> acc(lms.words()), next(lms.words());
  std::vector<int> prefix;
  auto s = init(*t.tr);
  lms.accept(nullptr, s.data(), acc.data());
  for (int o : ops) {
    prefix.push_back(o);
    s = state_after(*t.tr, prefix);
    lms.accept(acc.data(), s.data(), next.data());
    acc.swap(next);
  }
  LmAfter r;
  r.h = lms.count(s.data(), acc.data());
  std::vector<int> app, pref;
  t.tr->applicable_ops(s.data(), app);
  lms.preferred(t.l->task, s.data(), acc.data(), app, pref);
  for (int o : pref) r.preferred.push_back(t.l->task.ops[static_cast<std::size_t>(o)].name);
  std::sort(r.preferred.begin(), r.preferred.end());
  return r;
}

TEST(Landmarks, GripperFactAndDisjunctiveLandmarks) {
  auto t = make("gripper");
  ASSERT_TRUE(t.l);
  const auto s0 = init(*t.tr);
  symbolic::Landmarks lms(*t.tr, s0.data());
  // Facts: (at b1 rb), (at b2 rb), (at-robby rb), and (at b1 ra), (at b2 ra), (at-robby ra)
  // true at the start. Disjunctions: (carry b g) for either gripper, one per ball (every first
  // achiever of (at b rb) is a drop needing one); (free left|right) is true at the start.
  EXPECT_EQ(lms.size(), 8u);
  EXPECT_EQ(lms.disjunctive(), 2u);
  EXPECT_FALSE(lms.unreachable());
  // e.g. (at-robby rb) ->gn (at b rb), (at-robby ra) ->gn (at-robby rb), (carry b *) ->gn (at b rb)
  EXPECT_GE(lms.gn_orderings(), 6u);
  // Not accepted at the start: the two goals, (at-robby rb) and the two disjunctions (h_FF's 5).
  EXPECT_EQ(lm_after(t, lms, {}).h, 5);
  EXPECT_EQ(lm_after(t, lms, {"(pick b1 ra left)"}).h, 4);
}

TEST(Landmarks, RequiredAgainThroughGreedyNecessaryOrderings) {
  auto t = make("gripper");
  ASSERT_TRUE(t.l);
  const auto s0 = init(*t.tr);
  symbolic::Landmarks lms(*t.tr, s0.data());
  // After pick b1, move: (at-robby ra), accepted but false, is needed again right before
  // (carry b2 *), not accepted yet: goals 2 + (carry b2 *) + (at-robby ra) = 4 (h* is 5).
  EXPECT_EQ(lm_after(t, lms, {"(pick b1 ra left)", "(move ra rb)"}).h, 4);
  // With both balls held the robot need not come back: the two goals remain, and at rb the
  // ball-holding disjunctions are accepted and true.
  EXPECT_EQ(lm_after(t, lms, {"(pick b1 ra left)", "(pick b2 ra right)", "(move ra rb)"}).h, 2);
}

TEST(Landmarks, PreferredOperatorsAchieveInterestingLandmarks) {
  auto t = make("gripper");
  ASSERT_TRUE(t.l);
  const auto s0 = init(*t.tr);
  symbolic::Landmarks lms(*t.tr, s0.data());
  // Holding both balls in ra: (at-robby rb) is the only landmark left whose predecessors are
  // all accepted (the goals need it first): moving is preferred, dropping back in ra is not.
  const auto r = lm_after(t, lms, {"(pick b1 ra left)", "(pick b2 ra right)"});
  EXPECT_EQ(r.preferred, std::vector<std::string>{"(move ra rb)"});
  // At rb, the drops achieve the goals.
  const auto r2 = lm_after(t, lms, {"(pick b1 ra left)", "(pick b2 ra right)", "(move ra rb)"});
  EXPECT_EQ(r2.preferred, (std::vector<std::string>{"(drop b1 rb left)", "(drop b2 rb right)"}));
}

TEST(Landmarks, MutexPairsHoldInReachableStates) {
  // Soundness: no state on random walks has both facts of a pair; and some pairs are found
  // (blocks: (holding x) with (handempty); gripper: the robot's two rooms).
  for (const char* dir : {"gripper", "briefcase", "doors", "blocks", "amphibian", "lights", "roads",
                          "fuel", "bank"}) {
    auto t = make(dir);
    ASSERT_TRUE(t.l) << dir;
    const auto m = symbolic::mutex_pairs(t.l->task);
    const std::size_t F = t.l->task.facts.size(), W = (F + 63) / 64;
    ASSERT_EQ(m.size(), F * W) << dir;
    for (const auto& s : walk(*t.tr, 60, 5)) {
      for (std::size_t p = 0; p < F; ++p) {
        if (!symbolic::StateLayout::test(s.data(), static_cast<int>(p))) continue;
        for (std::size_t q = 0; q < F; ++q) {
          if (symbolic::StateLayout::test(s.data(), static_cast<int>(q))) {
            EXPECT_FALSE(symbolic::StateLayout::test(m.data() + p * W, static_cast<int>(q)))
                << dir << ": " << t.l->task.facts[p] << " / " << t.l->task.facts[q];
          }
        }
      }
    }
  }
  auto fact = [](const Task& t, const std::string& name) {
    const auto& f = t.l->task.facts;
    return static_cast<int>(std::find(f.begin(), f.end(), name) - f.begin());
  };
  auto t = make("blocks");
  const auto m = symbolic::mutex_pairs(t.l->task);
  const std::size_t W = (t.l->task.facts.size() + 63) / 64;
  const int holding = fact(t, "(holding a)"), empty = fact(t, "(handempty)");
  ASSERT_LT(static_cast<std::size_t>(std::max(holding, empty)), t.l->task.facts.size());
  EXPECT_TRUE(symbolic::StateLayout::test(m.data() + std::size_t(holding) * W, empty));
  EXPECT_TRUE(symbolic::StateLayout::test(m.data() + std::size_t(empty) * W, holding));
}

TEST(Landmarks, ReasonableOrderingsMakeEarlyGoalsPending) {
  // Reverse a tower (a on b on c -> c on b on a): the one achiever of (on b a), (stack b a),
  // adds (clear b), mutex with (on c b): (on b a) ->r (on c b). Putting c on b first leaves
  // (on c b) pending (counted) until (on b a) is accepted.
  auto t = make("blocks");
  ASSERT_TRUE(t.l);
  const auto s0 = init(*t.tr);
  symbolic::Landmarks plain(*t.tr, s0.data());
  symbolic::Landmarks lms(*t.tr, s0.data(), 20000, true);
  EXPECT_TRUE(lms.has_mutexes());
  EXPECT_GE(lms.reasonable_orderings(), 1u);
  EXPECT_EQ(plain.reasonable_orderings(), 0u);
  EXPECT_EQ(lms.size(), plain.size());
  EXPECT_EQ(lms.words(), 2 * plain.words());
  const std::vector<std::string> c_on_b_first = {"(unstack a b)", "(put-down a)", "(unstack b c)",
                                                 "(put-down b)",  "(pick-up c)",  "(stack c b)"};
  EXPECT_EQ(lm_after(t, lms, c_on_b_first).h, lm_after(t, plain, c_on_b_first).h + 1);
  // Along an optimal plan the orderings are respected: the same values, 0 at the goal.
  const std::vector<std::string> optimal = {"(unstack a b)", "(put-down a)", "(unstack b c)",
                                            "(stack b a)",   "(pick-up c)",  "(stack c b)"};
  for (std::size_t k = 0; k <= optimal.size(); ++k) {
    const std::vector<std::string> prefix(optimal.begin(),
                                          optimal.begin() + static_cast<std::ptrdiff_t>(k));
    EXPECT_EQ(lm_after(t, lms, prefix).h, lm_after(t, plain, prefix).h) << k;
  }
  EXPECT_EQ(lm_after(t, lms, optimal).h, 0);
}

}  // namespace
}  // namespace asymov::test
