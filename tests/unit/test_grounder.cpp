// Grounding: operator counts on the tiny tasks (derived by hand in the comments), static facts
// folded away, complement facts for negative conditions, conditional effects, numeric
// variables and conditions, action costs from the metric and the unit-cost flag.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "pddl/parser.hpp"
#include "task/grounder.hpp"
#include "test_util.hpp"

namespace asymov::test {
namespace {

using task::GroundTask;
using task::Operator;

const Operator* find_op(const GroundTask& t, const std::string& name) {
  const int i = op_id(t, name);
  return i < 0 ? nullptr : &t.ops[static_cast<std::size_t>(i)];
}

std::vector<std::string> names_of(const GroundTask& t, const std::vector<int>& facts) {
  return fact_names(t, facts);
}

using Names = std::vector<std::string>;

bool contains_fact_like(const GroundTask& t, const std::string& prefix) {
  for (const auto& f : t.facts) {
    if (f.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

// --------------------------------------------------------------------------- gripper

TEST(Grounder, GripperOperatorCounts) {
  auto l = load_dir("gripper");
  ASSERT_TRUE(l);
  const GroundTask& t = l->task;
  // move: only the two (connected ...) pairs; pick and drop: 2 balls x 2 rooms x 2 grippers,
  // every ball can reach every room in the relaxation.
  EXPECT_EQ(count_ops(t, "move"), 2u);
  EXPECT_EQ(count_ops(t, "pick"), 8u);
  EXPECT_EQ(count_ops(t, "drop"), 8u);
  EXPECT_EQ(t.ops.size(), 18u);
  EXPECT_EQ(t.stats.ground_operators, 18u);
  EXPECT_EQ(t.stats.lifted_actions, 3u);
  // 2 at-robby + 4 at + 2 free + 4 carry.
  EXPECT_EQ(t.facts.size(), 12u);
  EXPECT_EQ(t.stats.facts, 12u);
  EXPECT_EQ(t.stats.complement_facts, 0u);
  EXPECT_EQ(names_of(t, t.init),
            (Names{"(at b1 ra)", "(at b2 ra)", "(at-robby ra)", "(free left)", "(free right)"}));
  EXPECT_EQ(names_of(t, t.goal), (Names{"(at b1 rb)", "(at b2 rb)"}));
  EXPECT_TRUE(t.goal_num.empty());
}

TEST(Grounder, StaticFactsAreFoldedAway) {
  auto l = load_dir("gripper");
  ASSERT_TRUE(l);
  const GroundTask& t = l->task;
  EXPECT_FALSE(contains_fact_like(t, "(connected"));
  EXPECT_EQ(t.stats.static_facts, 2u);
  // (move ra ra) would need (connected ra ra), false in the initial state.
  EXPECT_EQ(find_op(t, "(move ra ra)"), nullptr);
  const Operator* m = find_op(t, "(move ra rb)");
  ASSERT_TRUE(m);
  EXPECT_EQ(names_of(t, m->pre), Names{"(at-robby ra)"});
  EXPECT_EQ(names_of(t, m->add), Names{"(at-robby rb)"});
  EXPECT_EQ(names_of(t, m->del), Names{"(at-robby ra)"});
}

TEST(Grounder, OperatorContentsAndNames) {
  auto l = load_dir("gripper");
  ASSERT_TRUE(l);
  const GroundTask& t = l->task;
  const Operator* p = find_op(t, "(pick b1 ra left)");
  ASSERT_TRUE(p);
  EXPECT_EQ(names_of(t, p->pre), (Names{"(at b1 ra)", "(at-robby ra)", "(free left)"}));
  EXPECT_EQ(names_of(t, p->add), Names{"(carry b1 left)"});
  EXPECT_EQ(names_of(t, p->del), (Names{"(at b1 ra)", "(free left)"}));
  EXPECT_TRUE(p->cond.empty());
  EXPECT_TRUE(p->num.empty());
  EXPECT_FALSE(p->is_goal_op);
  EXPECT_EQ(p->schema, 1);  // the second action of the domain
  EXPECT_DOUBLE_EQ(p->cost, 1);
  EXPECT_TRUE(p->cost_is_const);
  for (const auto& op : t.ops) {
    // add and del are disjoint; pre, add and del are sorted and free of duplicates
    for (int f : op.add) EXPECT_EQ(std::count(op.del.begin(), op.del.end(), f), 0) << op.name;
    EXPECT_TRUE(std::is_sorted(op.pre.begin(), op.pre.end())) << op.name;
    EXPECT_EQ(std::set<int>(op.pre.begin(), op.pre.end()).size(), op.pre.size()) << op.name;
  }
}

TEST(Grounder, UnitCostWithoutMetric) {
  auto l = load_dir("gripper");
  ASSERT_TRUE(l);
  EXPECT_TRUE(l->task.unit_cost);
  EXPECT_FALSE(l->task.has_numeric);
  EXPECT_EQ(l->task.metric_description, "plan length");
  for (const auto& op : l->task.ops) EXPECT_DOUBLE_EQ(op.cost, 1) << op.name;
}

TEST(Grounder, UnreachableGoalHasNoAchiever) {
  auto l = load_dir("gripper", "unreachable.pddl");
  ASSERT_TRUE(l);
  const GroundTask& t = l->task;
  // Only ra and rb are connected: nothing moves to the attic.
  EXPECT_EQ(find_op(t, "(move ra attic)"), nullptr);
  EXPECT_EQ(fact_id(t, "(at b1 attic)"), -1);
  EXPECT_EQ(t.ops.size(), 6u);
  ASSERT_FALSE(t.goal.empty());
  // Some goal fact is neither initially true nor added by any operator.
  bool some_unreachable = false;
  for (int g : t.goal) {
    bool achievable = std::count(t.init.begin(), t.init.end(), g) > 0;
    for (const auto& op : t.ops) {
      achievable = achievable || std::count(op.add.begin(), op.add.end(), g) > 0;
      for (const auto& ce : op.cond)
        achievable = achievable || std::count(ce.add.begin(), ce.add.end(), g) > 0;
    }
    some_unreachable = some_unreachable || !achievable;
  }
  EXPECT_TRUE(some_unreachable);
}

TEST(Grounder, GoalTrueInTheInitialState) {
  auto l = load_dir("gripper", "at-goal.pddl");
  ASSERT_TRUE(l);
  for (int g : l->task.goal) {
    EXPECT_EQ(std::count(l->task.init.begin(), l->task.init.end(), g), 1) << l->task.facts[g];
  }
}

TEST(Grounder, Deterministic) {
  auto a = load_dir("gripper", "p02.pddl");
  auto b = load_dir("gripper", "p02.pddl");
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->task.facts, b->task.facts);
  ASSERT_EQ(a->task.ops.size(), b->task.ops.size());
  for (std::size_t i = 0; i < a->task.ops.size(); ++i) {
    EXPECT_EQ(a->task.ops[i].name, b->task.ops[i].name);
    EXPECT_EQ(a->task.ops[i].pre, b->task.ops[i].pre);
    EXPECT_EQ(a->task.ops[i].add, b->task.ops[i].add);
  }
}

// -------------------------------------------------------------------------- untyped

TEST(Grounder, UntypedBlocks) {
  auto l = load_dir("blocks");
  ASSERT_TRUE(l);
  const GroundTask& t = l->task;
  // pick-up and put-down: 3 each; stack and unstack: 3 x 3 pairs each (an untyped domain
  // without inequality lets x = y through the relaxation).
  EXPECT_EQ(count_ops(t, "pick-up"), 3u);
  EXPECT_EQ(count_ops(t, "put-down"), 3u);
  EXPECT_EQ(count_ops(t, "stack"), 9u);
  EXPECT_EQ(count_ops(t, "unstack"), 9u);
  EXPECT_EQ(t.ops.size(), 24u);
  EXPECT_FALSE(contains_fact_like(t, "(block"));  // static
  EXPECT_EQ(t.stats.static_facts, 3u);
}

// ---------------------------------------------------------------------------- either

TEST(Grounder, EitherTypesAndMultipleInheritance) {
  auto l = load_dir("amphibian");
  ASSERT_TRUE(l);
  const GroundTask& t = l->task;
  // The amphibian is a car and a boat: it drives and sails; the jeep only drives, the ferry
  // only sails.
  EXPECT_TRUE(find_op(t, "(drive duck town port)"));
  EXPECT_TRUE(find_op(t, "(sail duck port island)"));
  EXPECT_TRUE(find_op(t, "(drive jeep port town)"));
  EXPECT_TRUE(find_op(t, "(sail ferry island port)"));
  EXPECT_FALSE(find_op(t, "(drive ferry island port)"));
  EXPECT_FALSE(find_op(t, "(sail jeep port island)"));
  // drive: 2 cars x 2 roads; sail: 2 boats x 2 rivers; load (either car boat) and unload
  // (vehicle): duck at 3 places, jeep and ferry at 2 each.
  EXPECT_EQ(count_ops(t, "drive"), 4u);
  EXPECT_EQ(count_ops(t, "sail"), 4u);
  EXPECT_EQ(count_ops(t, "load"), 7u);
  EXPECT_EQ(count_ops(t, "unload"), 7u);
  EXPECT_FALSE(find_op(t, "(load crate jeep island)"));  // the jeep never gets there
}

// ------------------------------------------------------------------ negative conditions

TEST(Grounder, ComplementFactsForNegativePreconditions) {
  auto l = load_dir("lights");
  ASSERT_TRUE(l);
  const GroundTask& t = l->task;
  EXPECT_EQ(t.ops.size(), 4u);
  const int on_a = fact_id(t, "(on a)"), not_on_a = fact_id(t, "(not (on a))");
  const int on_b = fact_id(t, "(on b)"), not_on_b = fact_id(t, "(not (on b))");
  ASSERT_GE(on_a, 0);
  ASSERT_GE(not_on_a, 0);
  ASSERT_GE(on_b, 0);
  ASSERT_GE(not_on_b, 0);
  ASSERT_EQ(t.complement.size(), t.facts.size());
  EXPECT_EQ(t.complement[on_a], not_on_a);
  EXPECT_EQ(t.complement[not_on_a], on_a);
  EXPECT_EQ(t.complement[on_b], not_on_b);
  EXPECT_EQ(t.stats.complement_facts, 2u);
  // Exactly one of each pair is initially true.
  EXPECT_EQ(names_of(t, t.init), (Names{"(not (on a))", "(on b)"}));
  const Operator* on = find_op(t, "(switch-on a)");
  ASSERT_TRUE(on);
  EXPECT_EQ(names_of(t, on->pre), Names{"(not (on a))"});  // (lamp a) is static
  EXPECT_EQ(names_of(t, on->add), Names{"(on a)"});
  EXPECT_EQ(names_of(t, on->del), Names{"(not (on a))"});
  const Operator* off = find_op(t, "(switch-off b)");
  ASSERT_TRUE(off);
  EXPECT_EQ(names_of(t, off->add), Names{"(not (on b))"});
  EXPECT_EQ(names_of(t, off->del), Names{"(on b)"});
  // The negative goal is the complement fact.
  EXPECT_EQ(names_of(t, t.goal), (Names{"(not (on b))", "(on a)"}));
}

TEST(Grounder, FactsWithoutNegationHaveNoComplement) {
  auto l = load_dir("gripper");
  ASSERT_TRUE(l);
  for (int c : l->task.complement) EXPECT_EQ(c, -1);
}

// ---------------------------------------------------------------- conditional effects

TEST(Grounder, ConditionalEffectsFromForallWhen) {
  auto l = load_dir("briefcase");
  ASSERT_TRUE(l);
  const GroundTask& t = l->task;
  // move-briefcase: 2 ordered pairs of distinct locations; put-in: 2 portables x 2
  // locations; take-out: 2 portables.
  EXPECT_EQ(count_ops(t, "move-briefcase"), 2u);
  EXPECT_EQ(find_op(t, "(move-briefcase home home)"), nullptr);  // (not (= ?from ?to))
  EXPECT_EQ(count_ops(t, "put-in"), 4u);
  EXPECT_EQ(count_ops(t, "take-out"), 2u);
  const Operator* m = find_op(t, "(move-briefcase home office)");
  ASSERT_TRUE(m);
  EXPECT_EQ(names_of(t, m->pre), Names{"(at-bc home)"});
  EXPECT_EQ(names_of(t, m->add), Names{"(at-bc office)"});
  EXPECT_EQ(names_of(t, m->del), Names{"(at-bc home)"});
  // One condition per portable, whatever the grouping of its effects into CondEffects.
  for (const std::string p : {"dictionary", "paycheck"}) {
    std::set<std::string> add, del;
    for (const auto& ce : m->cond) {
      if (names_of(t, ce.cond) != Names{"(in " + p + ")"}) continue;
      for (const auto& f : names_of(t, ce.add)) add.insert(f);
      for (const auto& f : names_of(t, ce.del)) del.insert(f);
    }
    EXPECT_EQ(add, std::set<std::string>{"(at " + p + " office)"}) << p;
    EXPECT_EQ(del, std::set<std::string>{"(at " + p + " home)"}) << p;
  }
  for (const auto& ce : m->cond) {
    ASSERT_EQ(ce.cond.size(), 1u);
    EXPECT_TRUE(ce.num.empty());
  }
  // The negative precondition of put-in gets complements for (in ...).
  EXPECT_GE(fact_id(t, "(not (in dictionary))"), 0);
  EXPECT_EQ(t.stats.complement_facts, 2u);
}

TEST(Grounder, ConditionalEffectOnAComplementedFactKeepsItsComplementInStep) {
  // (when (a) (not (b))) with (b) also negated somewhere: deleting (b) must add (not (b)).
  auto d = pddl::parse_domain_text(R"((define (domain cx)
  (:requirements :conditional-effects :negative-preconditions)
  (:predicates (a) (b) (c))
  (:action set-b :parameters () :precondition (not (b)) :effect (b))
  (:action go :parameters () :precondition (b) :effect (when (a) (not (b))))
  (:action mark :parameters () :precondition (not (b)) :effect (c))
  (:action drop-a :parameters () :precondition (a) :effect (not (a)))))",
                                   "cx.pddl");
  ASSERT_TRUE(d.ok()) << d.error.str();
  auto p = pddl::parse_problem_text("(define (problem q) (:domain cx) (:init (a)) (:goal (c)))",
                                    "q.pddl", *d.value);
  ASSERT_TRUE(p.ok()) << p.error.str();
  auto g = task::ground(*d.value, *p.value);
  ASSERT_TRUE(g.ok()) << g.error.str();
  const GroundTask& t = *g.task;
  const Operator* go = find_op(t, "(go)");
  ASSERT_TRUE(go);
  ASSERT_EQ(go->cond.size(), 1u);
  EXPECT_EQ(names_of(t, go->cond[0].cond), Names{"(a)"});
  EXPECT_EQ(names_of(t, go->cond[0].del), Names{"(b)"});
  EXPECT_EQ(names_of(t, go->cond[0].add), Names{"(not (b))"});
}

// ---------------------------------------------------------------------------- ADL

TEST(Grounder, DisjunctionExistsForallImply) {
  auto l = load_dir("doors");
  ASSERT_TRUE(l);
  const GroundTask& t = l->task;
  // (locked ?to) is static: into the hall or the exit the first disjunct holds; into the
  // vault only the existential one, with the red key (the only key that opens it).
  const Operator* into_vault = find_op(t, "(move hall vault)");
  ASSERT_TRUE(into_vault);
  EXPECT_EQ(names_of(t, into_vault->pre), (Names{"(at hall)", "(has red)"}));
  EXPECT_EQ(names_of(t, find_op(t, "(move vault hall)")->pre), Names{"(at vault)"});
  EXPECT_EQ(count_ops(t, "move"), 4u);
  EXPECT_EQ(count_ops(t, "take"), 3u);
  // forall + imply: only the important (gold) key is needed, not red or blue.
  const Operator* esc = find_op(t, "(escape)");
  ASSERT_TRUE(esc);
  EXPECT_EQ(names_of(t, esc->pre), (Names{"(at exit)", "(has gold)"}));
  EXPECT_EQ(t.ops.size(), 8u);
  EXPECT_FALSE(contains_fact_like(t, "(locked"));
  EXPECT_FALSE(contains_fact_like(t, "(opens"));
  EXPECT_FALSE(contains_fact_like(t, "(important"));
  for (const auto& op : t.ops) EXPECT_FALSE(op.is_goal_op);
}

TEST(Grounder, DisjunctiveGoalBecomesZeroCostGoalOperators) {
  auto l = load_dir("doors", "p02.pddl");
  ASSERT_TRUE(l);
  const GroundTask& t = l->task;
  std::vector<const Operator*> goal_ops;
  for (const auto& op : t.ops) {
    if (op.is_goal_op) goal_ops.push_back(&op);
  }
  // (or (at vault) (and (escaped) (forall (?k) (has ?k)))): one operator per disjunct.
  ASSERT_EQ(goal_ops.size(), 2u);
  std::set<Names> pres;
  for (const Operator* op : goal_ops) {
    EXPECT_DOUBLE_EQ(op->cost, 0);
    ASSERT_EQ(op->add.size(), 1u);
    EXPECT_EQ(t.goal, op->add);  // the goal is the one fact they reach
    pres.insert(names_of(t, op->pre));
  }
  EXPECT_EQ(pres,
            (std::set<Names>{Names{"(at vault)"}, Names{"(escaped)", "(has gold)", "(has red)"}}));
  EXPECT_TRUE(t.unit_cost);  // goal operators do not count
}

TEST(Grounder, DnfWidthLimit) {
  auto d = pddl::parse_domain_file(data_path("doors/domain.pddl"));
  ASSERT_TRUE(d.ok());
  auto p = pddl::parse_problem_file(data_path("doors/p01.pddl"), *d.value);
  ASSERT_TRUE(p.ok());
  task::GroundOptions opt;
  opt.max_dnf = 1;  // move's (or ...) has two disjuncts
  auto g = task::ground(*d.value, *p.value, opt);
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.error.kind, Diagnostic::Kind::Limit);
  EXPECT_EQ(g.error.exit_code(), ExitCode::InputTooLarge);
  EXPECT_EQ(g.error.file, data_path("doors/domain.pddl"));
  EXPECT_GT(g.error.line, 0);
  EXPECT_NE(g.error.message.find("disjunctive normal form"), std::string::npos) << g.error.str();
}

TEST(Grounder, OperatorLimit) {
  task::GroundOptions opt;
  opt.max_operators = 5;
  auto d = pddl::parse_domain_file(data_path("gripper/domain.pddl"));
  ASSERT_TRUE(d.ok());
  auto p = pddl::parse_problem_file(data_path("gripper/p01.pddl"), *d.value);
  ASSERT_TRUE(p.ok());
  auto g = task::ground(*d.value, *p.value, opt);
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.error.kind, Diagnostic::Kind::Limit);
  EXPECT_NE(g.error.message.find("more than 5"), std::string::npos) << g.error.str();
  opt.max_operators = 18;
  EXPECT_TRUE(task::ground(*d.value, *p.value, opt).ok());
}

TEST(Grounder, TrapForallImplyNegated) {
  auto l = load_dir("trap", "p03.pddl");
  ASSERT_TRUE(l);
  const GroundTask& t = l->task;
  EXPECT_EQ(t.ops.size(), 7u);  // 3 flip-on, 3 flip-off, finish
  const Operator* f = find_op(t, "(finish)");
  ASSERT_TRUE(f);
  EXPECT_EQ(names_of(t, f->pre),
            (Names{"(not (on s1))", "(not (on s2))", "(not (on s3))", "(ready)"}));
  EXPECT_EQ(t.stats.complement_facts, 3u);
}

// --------------------------------------------------------------------------- numeric

TEST(Grounder, NumericVariablesConditionsAndEffects) {
  auto l = load_dir("fuel");
  ASSERT_TRUE(l);
  const GroundTask& t = l->task;
  EXPECT_TRUE(t.has_numeric);
  // capacity and distance are static (folded into constants), fuel-used only feeds the
  // metric (dropped): (fuel t1) is the only numeric variable left.
  ASSERT_EQ(t.num_vars, std::vector<std::string>{"(fuel t1)"});
  ASSERT_EQ(t.init_values.size(), 1u);
  EXPECT_DOUBLE_EQ(t.init_values[0], 5);
  EXPECT_EQ(t.stats.static_numeric, 7u);
  EXPECT_EQ(t.stats.dropped_numeric, 1u);
  // 6 directed roads, refuel only at the station.
  EXPECT_EQ(count_ops(t, "drive"), 6u);
  EXPECT_EQ(count_ops(t, "refuel"), 1u);
  const Operator* ab = find_op(t, "(drive t1 a b)");
  ASSERT_TRUE(ab);
  ASSERT_EQ(ab->num_pre.size(), 1u);
  const auto& c = t.num_conditions[static_cast<std::size_t>(ab->num_pre[0])];
  EXPECT_EQ(c.cmp, pddl::CompareOp::Ge);
  EXPECT_EQ(c.str(t.num_vars), "(>= (fuel t1) 4)");
  double vals[1] = {4};
  EXPECT_TRUE(c.holds(vals));
  vals[0] = 3.5;
  EXPECT_FALSE(c.holds(vals));
  ASSERT_EQ(ab->num.size(), 1u);
  EXPECT_EQ(ab->num[0].op, pddl::AssignOp::Decrease);
  EXPECT_EQ(ab->num[0].var, 0);
  ASSERT_TRUE(ab->num[0].value.is_const());
  EXPECT_DOUBLE_EQ(ab->num[0].value.const_value(), 4);
  const Operator* refuel = find_op(t, "(refuel t1 b)");
  ASSERT_TRUE(refuel);
  ASSERT_EQ(refuel->num.size(), 1u);
  EXPECT_EQ(refuel->num[0].op, pddl::AssignOp::Assign);
  ASSERT_TRUE(refuel->num[0].value.is_const());
  EXPECT_DOUBLE_EQ(refuel->num[0].value.const_value(), 6);  // (capacity t1)
  // Two distinct conditions: fuel >= 4 and fuel >= 10.
  EXPECT_EQ(t.num_conditions.size(), 2u);
}

TEST(Grounder, MetricOverAFluentGivesActionCosts) {
  auto l = load_dir("fuel");
  ASSERT_TRUE(l);
  const GroundTask& t = l->task;
  EXPECT_FALSE(t.unit_cost);
  EXPECT_EQ(t.metric_description, "metric");
  EXPECT_DOUBLE_EQ(find_op(t, "(drive t1 a b)")->cost, 4);
  EXPECT_DOUBLE_EQ(find_op(t, "(drive t1 a c)")->cost, 10);
  EXPECT_DOUBLE_EQ(find_op(t, "(drive t1 c b)")->cost, 4);
  EXPECT_DOUBLE_EQ(find_op(t, "(refuel t1 b)")->cost, 0);
  for (const auto& op : t.ops) EXPECT_TRUE(op.cost_is_const) << op.name;
}

TEST(Grounder, ScaleAssignAndNumericGoal) {
  auto l = load_dir("bank");
  ASSERT_TRUE(l);
  const GroundTask& t = l->task;
  EXPECT_EQ(t.ops.size(), 5u);
  ASSERT_EQ(t.num_vars, std::vector<std::string>{"(money)"});
  EXPECT_DOUBLE_EQ(t.init_values[0], 1);
  EXPECT_TRUE(t.goal.empty());
  ASSERT_EQ(t.goal_num.size(), 1u);
  EXPECT_EQ(t.num_conditions[static_cast<std::size_t>(t.goal_num[0])].str(t.num_vars),
            "(>= (money) 10)");
  EXPECT_EQ(find_op(t, "(double)")->num[0].op, pddl::AssignOp::ScaleUp);
  EXPECT_EQ(find_op(t, "(halve)")->num[0].op, pddl::AssignOp::ScaleDown);
  EXPECT_EQ(find_op(t, "(deposit)")->num[0].op, pddl::AssignOp::Increase);
  EXPECT_EQ(find_op(t, "(buy-ticket)")->num[0].op, pddl::AssignOp::Decrease);
  const Operator* jp = find_op(t, "(jackpot)");
  ASSERT_TRUE(jp);
  EXPECT_EQ(jp->num[0].op, pddl::AssignOp::Assign);
  EXPECT_DOUBLE_EQ(jp->num[0].value.const_value(), 20);
  EXPECT_TRUE(t.unit_cost);  // no metric: plan length
  EXPECT_TRUE(find_op(t, "(deposit)")->pre.empty());
  EXPECT_TRUE(find_op(t, "(deposit)")->num_pre.empty());
}

TEST(Grounder, NumExprEvaluation) {
  task::NumExpr e;
  using Op = task::NumExpr::Op;
  // (x0 + 2) * x1 / (x1 - 3)
  e.code = {{Op::Var, 0, 0},    {Op::Const, -1, 2}, {Op::Add, -1, 0},
            {Op::Var, 1, 0},    {Op::Mul, -1, 0},   {Op::Var, 1, 0},
            {Op::Const, -1, 3}, {Op::Sub, -1, 0},   {Op::Div, -1, 0}};
  const double v[2] = {1, 5};
  EXPECT_DOUBLE_EQ(e.eval(v), 7.5);
  const double z[2] = {1, 3};
  EXPECT_TRUE(std::isnan(e.eval(z)));  // division by zero is undefined
  std::vector<int> vars;
  e.collect_vars(vars);
  EXPECT_EQ(vars, (std::vector<int>{0, 1, 1}));
  EXPECT_FALSE(e.is_const());
  EXPECT_EQ(e.str({"(x)", "(y)"}), "(/ (* (+ (x) 2) (y)) (- (y) 3))");
}

TEST(Grounder, ActionCostsFromTotalCost) {
  auto l = load_dir("roads");
  ASSERT_TRUE(l);
  const GroundTask& t = l->task;
  EXPECT_FALSE(t.unit_cost);
  EXPECT_EQ(t.metric_description, "metric");
  EXPECT_TRUE(t.num_vars.empty());  // total-cost only feeds the metric
  EXPECT_FALSE(t.has_numeric);
  EXPECT_DOUBLE_EQ(find_op(t, "(drive s g)")->cost, 10);
  EXPECT_DOUBLE_EQ(find_op(t, "(drive s m1)")->cost, 1);
  EXPECT_DOUBLE_EQ(find_op(t, "(drive m2 g)")->cost, 1);
  EXPECT_DOUBLE_EQ(find_op(t, "(wait m1)")->cost, 2);
  // drive along the 4 roads; wait at each of the 4 reachable places.
  EXPECT_EQ(count_ops(t, "drive"), 4u);
  EXPECT_EQ(count_ops(t, "wait"), 4u);
}

TEST(Grounder, TimeWeightedMetric) {
  // 10 * (total-time) + (total-cost): every step costs 10 on top of its road length.
  auto l = load_dir("roads", "p03.pddl");  // written (* (total-time) 10)
  ASSERT_TRUE(l);
  const GroundTask& t = l->task;
  EXPECT_EQ(t.metric_description, "metric");
  EXPECT_DOUBLE_EQ(find_op(t, "(drive s g)")->cost, 20);
  EXPECT_DOUBLE_EQ(find_op(t, "(drive s m1)")->cost, 11);
  EXPECT_DOUBLE_EQ(find_op(t, "(wait m1)")->cost, 12);
}

TEST(Grounder, TimeWeightedMetricWithTheFactorFirst) {
  // Regression (fixed bug): the metric (+ (* 10 (total-time)) (total-cost))
  // (tests/data/roads/p02.pddl) loses its time term: in Grounder::linearize, (total-time) grounds
  // to the constant 0, so for
  // (* 10 (total-time)) the right factor "is constant" and the product is linearized as
  // 10 * 0. Observed: (drive s g) costs 10 and (drive s m1) 1, as if the metric were
  // (total-cost); A* then returns the 3-step plan of metric 33 instead of the direct road
  // (metric 20). Written (* (total-time) 10) (roads/p03.pddl) it works. The IPC suite's
  // zenotravel-numeric instances, (+ (* 4 (total-time)) (* 5 (total-fuel-used))), hit it.
  // Expected: the same costs as TimeWeightedMetric.
  auto l = load_dir("roads", "p02.pddl");
  ASSERT_TRUE(l);
  const GroundTask& t = l->task;
  EXPECT_DOUBLE_EQ(find_op(t, "(drive s g)")->cost, 20);
  EXPECT_DOUBLE_EQ(find_op(t, "(drive s m1)")->cost, 11);
  EXPECT_DOUBLE_EQ(find_op(t, "(wait m1)")->cost, 12);
}

TEST(Grounder, StateDependentCost) {
  auto d = pddl::parse_domain_text(R"((define (domain varcost)
  (:requirements :numeric-fluents :action-costs)
  (:predicates (done))
  (:functions (price) (total-cost))
  (:action inflate :parameters () :precondition () :effect (increase (price) 1))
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
  const GroundTask& t = *g.task;
  const Operator* buy = find_op(t, "(buy)");
  ASSERT_TRUE(buy);
  EXPECT_FALSE(buy->cost_is_const);
  EXPECT_FALSE(t.unit_cost);
  // (price) is read by the cost, so it stays a variable.
  ASSERT_EQ(t.num_vars, std::vector<std::string>{"(price)"});
  const double five[1] = {5};
  EXPECT_DOUBLE_EQ(buy->cost_expr.eval(five), 10);
  EXPECT_DOUBLE_EQ(find_op(t, "(inflate)")->cost, 0);
}

TEST(Grounder, MaximizedMetricFallsBackToPlanLength) {
  auto d = pddl::parse_domain_file(data_path("roads/domain.pddl"));
  ASSERT_TRUE(d.ok());
  auto p = pddl::parse_problem_text(
      "(define (problem r2) (:domain roads) (:objects s g - place)\n"
      " (:init (at s) (road s g) (= (road-length s g) 3) (= (total-cost) 0))\n"
      " (:goal (at g)) (:metric maximize (total-cost)))",
      "r2.pddl", *d.value);
  ASSERT_TRUE(p.ok()) << p.error.str();
  auto g = task::ground(*d.value, *p.value);
  ASSERT_TRUE(g.ok()) << g.error.str();
  EXPECT_TRUE(g.task->unit_cost);
  EXPECT_NE(g.task->metric_description.find("plan length"), std::string::npos);
}

}  // namespace
}  // namespace asymov::test
