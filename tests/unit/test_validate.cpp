// Plan files and the validator: a valid plan passes with its metric; each failure mode is
// reported with the failing step, a message naming the literal, or a located error.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "symbolic/validate.hpp"
#include "test_util.hpp"

namespace asymov::test {
namespace {

using symbolic::PlanStep;
using symbolic::Validation;

bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// ----------------------------------------------------------------------- plan parsing

TEST(PlanParse, Steps) {
  auto pp = parse_plan("(pick b1 ra left)\n\n  (move ra rb)\n");
  ASSERT_TRUE(pp.steps) << pp.error.str();
  ASSERT_EQ(pp.steps->size(), 2u);
  const PlanStep& a = (*pp.steps)[0];
  EXPECT_EQ(a.action, "pick");
  EXPECT_EQ(a.args, (std::vector<std::string>{"b1", "ra", "left"}));
  EXPECT_EQ(a.line, 1);
  EXPECT_EQ(a.col, 1);
  const PlanStep& b = (*pp.steps)[1];
  EXPECT_EQ(b.action, "move");
  EXPECT_EQ(b.line, 3);
  EXPECT_EQ(b.col, 3);
}

TEST(PlanParse, IpcDecorationsCommentsAndCase) {
  auto pp = parse_plan(
      "; header comment\n"
      "0: (PICK B1 RA LEFT) [1]\n"
      "1.5:   (Move ra rb)   ; trailing comment\n"
      "\t(drop b1 rb left)[2.0]\r\n"
      "; cost = 3 (plan length)");
  ASSERT_TRUE(pp.steps) << pp.error.str();
  ASSERT_EQ(pp.steps->size(), 3u);
  EXPECT_EQ((*pp.steps)[0].action, "pick");
  EXPECT_EQ((*pp.steps)[0].args, (std::vector<std::string>{"b1", "ra", "left"}));
  EXPECT_EQ((*pp.steps)[0].line, 2);
  EXPECT_EQ((*pp.steps)[0].col, 4);
  EXPECT_EQ((*pp.steps)[1].action, "move");
  EXPECT_EQ((*pp.steps)[2].action, "drop");
  EXPECT_EQ((*pp.steps)[2].line, 4);
}

TEST(PlanParse, EmptyAndCommentOnlyPlans) {
  auto empty = parse_plan("");
  ASSERT_TRUE(empty.steps);
  EXPECT_TRUE(empty.steps->empty());
  auto comments = parse_plan("; nothing\n\n; at all\n");
  ASSERT_TRUE(comments.steps);
  EXPECT_TRUE(comments.steps->empty());
}

struct BadPlan {
  const char* name;
  const char* text;
  int line, col;
  const char* fragment;
};

const BadPlan kBadPlans[] = {
    {"no_paren", "(move ra rb)\n  move rb ra\n", 2, 3, "expected '('"},
    {"unclosed", "(move ra rb)\n(move rb ra\n", 2, 1, "unclosed '('"},
    {"nested", "(move (ra) rb)\n", 1, 1, "nested '('"},
    {"empty_step", "\n ( )\n", 2, 2, "empty plan step"},
    {"two_steps_on_a_line", "(move ra rb) (move rb ra)\n", 1, 14, "one step per line"},
    {"text_after_duration", "(move ra rb) [1] x\n", 1, 18, "unexpected text"},
};

class BadPlans : public ::testing::TestWithParam<BadPlan> {};

TEST_P(BadPlans, LocatedSyntaxError) {
  const BadPlan& c = GetParam();
  auto pp = parse_plan(c.text);
  ASSERT_FALSE(pp.steps.has_value());
  EXPECT_EQ(pp.error.kind, Diagnostic::Kind::Syntax);
  EXPECT_EQ(pp.error.file, "test.plan");
  EXPECT_EQ(pp.error.line, c.line) << pp.error.str();
  EXPECT_EQ(pp.error.col, c.col) << pp.error.str();
  EXPECT_TRUE(has(pp.error.message, c.fragment)) << pp.error.str();
}

std::string bad_plan_name(const ::testing::TestParamInfo<BadPlan>& p) {
  return p.param.name;
}
INSTANTIATE_TEST_SUITE_P(PlanParse, BadPlans, ::testing::ValuesIn(kBadPlans), bad_plan_name);

TEST(PlanParse, BinaryDataIsRejected) {
  std::string text = "(move ra rb)\n(move";
  text += '\0';
  text += " rb ra)\n";
  auto pp = parse_plan(text);
  ASSERT_FALSE(pp.steps.has_value());
  EXPECT_EQ(pp.error.line, 2);
  EXPECT_TRUE(has(pp.error.message, "binary")) << pp.error.str();
}

TEST(PlanParse, Files) {
  auto ok = symbolic::parse_plan_file(data_path("plans/gripper-p01-valid.plan"));
  ASSERT_TRUE(ok.steps) << ok.error.str();
  EXPECT_EQ(ok.steps->size(), 5u);
  EXPECT_EQ((*ok.steps)[0].line, 2);  // after the comment line
  auto missing = symbolic::parse_plan_file(data_path("plans/no-such.plan"));
  ASSERT_FALSE(missing.steps.has_value());
  EXPECT_EQ(missing.error.kind, Diagnostic::Kind::Io);
  EXPECT_EQ(missing.error.exit_code(), ExitCode::MissingFile);
  auto syntax = symbolic::parse_plan_file(data_path("plans/gripper-p01-syntax.plan"));
  ASSERT_FALSE(syntax.steps.has_value());
  EXPECT_EQ(syntax.error.file, data_path("plans/gripper-p01-syntax.plan"));
  EXPECT_EQ(syntax.error.line, 2);
}

// ------------------------------------------------------------------------- validation

Validation validate_file(const Loaded& l, const std::string& plan) {
  auto pp = symbolic::parse_plan_file(data_path(plan));
  EXPECT_TRUE(pp.steps) << pp.error.str();
  if (!pp.steps) return {};
  return symbolic::validate_plan(l.domain, l.problem, *pp.steps, plan);
}

TEST(Validate, ValidPlan) {
  auto l = load_dir("gripper");
  ASSERT_TRUE(l);
  for (const char* plan : {"plans/gripper-p01-valid.plan", "plans/gripper-p01-timed.plan"}) {
    const Validation v = validate_file(*l, plan);
    EXPECT_TRUE(v.valid) << plan << ": " << v.message << v.error.str();
    EXPECT_EQ(v.failed_step, -1);
    EXPECT_TRUE(v.message.empty());
    EXPECT_TRUE(v.error.message.empty());
    EXPECT_FALSE(v.has_metric);
    EXPECT_DOUBLE_EQ(v.metric, 5);  // plan length
  }
}

TEST(Validate, EmptyPlanOnAGoalState) {
  auto l = load_dir("gripper", "at-goal.pddl");
  ASSERT_TRUE(l);
  const Validation v = validate_text(*l, "");
  EXPECT_TRUE(v.valid) << v.message;
  EXPECT_DOUBLE_EQ(v.metric, 0);
}

TEST(Validate, PreconditionFalse) {
  auto l = load_dir("gripper");
  ASSERT_TRUE(l);
  const Validation v = validate_file(*l, "plans/gripper-p01-bad-pre.plan");
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.failed_step, 1);  // 0-based: the second pick
  EXPECT_TRUE(has(v.message, "step 2")) << v.message;
  EXPECT_TRUE(has(v.message, "(pick b2 ra left)")) << v.message;
  EXPECT_TRUE(has(v.message, "precondition (free left) is false")) << v.message;
  EXPECT_TRUE(v.error.message.empty());  // fits the domain; it just does not apply
}

TEST(Validate, GoalNotReached) {
  auto l = load_dir("gripper");
  ASSERT_TRUE(l);
  const Validation v = validate_file(*l, "plans/gripper-p01-short.plan");
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.failed_step, 3);  // the number of steps
  EXPECT_TRUE(has(v.message, "goal")) << v.message;
  EXPECT_TRUE(has(v.message, "(at b2 rb)")) << v.message;
  EXPECT_FALSE(has(v.message, "(at b1 rb)")) << v.message;  // that part holds
  const Validation e = validate_file(*l, "plans/gripper-p01-empty.plan");
  EXPECT_FALSE(e.valid);
  EXPECT_EQ(e.failed_step, 0);
}

TEST(Validate, UnknownAction) {
  auto l = load_dir("gripper");
  ASSERT_TRUE(l);
  const Validation v = validate_file(*l, "plans/gripper-p01-unknown-action.plan");
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.failed_step, -1);
  EXPECT_EQ(v.error.file, "plans/gripper-p01-unknown-action.plan");
  EXPECT_EQ(v.error.line, 2);
  EXPECT_EQ(v.error.col, 1);
  EXPECT_TRUE(has(v.error.message, "unknown action 'teleport'")) << v.error.str();
}

TEST(Validate, WrongArity) {
  auto l = load_dir("gripper");
  ASSERT_TRUE(l);
  const Validation v = validate_file(*l, "plans/gripper-p01-wrong-arity.plan");
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.failed_step, -1);
  EXPECT_EQ(v.error.line, 1);
  EXPECT_TRUE(has(v.error.message, "'pick' takes 3 arguments but the plan gives 2"))
      << v.error.str();
}

TEST(Validate, UnknownObject) {
  auto l = load_dir("gripper");
  ASSERT_TRUE(l);
  const Validation v = validate_file(*l, "plans/gripper-p01-unknown-object.plan");
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.error.line, 2);
  EXPECT_TRUE(has(v.error.message, "unknown object 'b9'")) << v.error.str();
}

TEST(Validate, WrongType) {
  auto l = load_dir("gripper");
  ASSERT_TRUE(l);
  const Validation v = validate_file(*l, "plans/gripper-p01-wrong-type.plan");
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.error.line, 2);
  EXPECT_TRUE(has(v.error.message, "object 'b2' is not of type room")) << v.error.str();
  EXPECT_TRUE(has(v.error.message, "?to")) << v.error.str();
}

TEST(Validate, EitherTypesAndInheritance) {
  auto l = load_dir("amphibian");
  ASSERT_TRUE(l);
  EXPECT_TRUE(validate_text(*l,
                            "(load crate duck town)\n(drive duck town port)\n"
                            "(sail duck port island)\n(unload crate duck island)\n")
                  .valid);
  // The jeep is a car, not a boat.
  const Validation v = validate_text(*l, "(sail jeep port island)\n");
  EXPECT_FALSE(v.valid);
  EXPECT_TRUE(has(v.error.message, "object 'jeep' is not of type boat")) << v.error.str();
  // load takes (either car boat): the ferry (a boat) is fine, the crate is not.
  const Validation w = validate_text(*l, "(load crate crate town)\n");
  EXPECT_TRUE(has(w.error.message, "is not of type (either car boat)")) << w.error.str();
}

TEST(Validate, NegativePrecondition) {
  auto l = load_dir("lights");
  ASSERT_TRUE(l);
  EXPECT_TRUE(validate_text(*l, "(switch-off b)\n(switch-on a)\n").valid);
  const Validation v = validate_text(*l, "(switch-on b)\n");
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.failed_step, 0);
  EXPECT_TRUE(has(v.message, "(not (on b))")) << v.message;
  // A negative goal that fails.
  const Validation g = validate_text(*l, "(switch-on a)\n");
  EXPECT_FALSE(g.valid);
  EXPECT_EQ(g.failed_step, 1);
  EXPECT_TRUE(has(g.message, "(not (on b))")) << g.message;
}

TEST(Validate, ConditionalEffectsMoveTheContents) {
  auto l = load_dir("briefcase");
  ASSERT_TRUE(l);
  EXPECT_TRUE(validate_text(*l,
                            "(take-out paycheck)\n(put-in dictionary home)\n"
                            "(move-briefcase home office)\n")
                  .valid);
  // Without take-out the paycheck travels along and is no longer home.
  const Validation v =
      validate_text(*l, "(put-in dictionary home)\n(move-briefcase home office)\n");
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.failed_step, 2);
  EXPECT_TRUE(has(v.message, "(at paycheck home)")) << v.message;
  // Nothing in the briefcase: the dictionary stays home.
  const Validation w = validate_text(*l, "(take-out paycheck)\n(move-briefcase home office)\n");
  EXPECT_FALSE(w.valid);
  EXPECT_TRUE(has(w.message, "(at dictionary office)")) << w.message;
  // (not (= ?from ?to))
  const Validation x = validate_text(*l, "(move-briefcase home home)\n");
  EXPECT_FALSE(x.valid);
  EXPECT_EQ(x.failed_step, 0);
}

TEST(Validate, QuantifiedAndDisjunctivePreconditions) {
  auto l = load_dir("doors");
  ASSERT_TRUE(l);
  EXPECT_TRUE(validate_text(*l,
                            "(take red hall)\n(move hall vault)\n(take gold vault)\n"
                            "(move vault hall)\n(move hall exit)\n(escape)\n")
                  .valid);
  // The vault is locked and no key is held: neither disjunct holds.
  const Validation v = validate_text(*l, "(move hall vault)\n");
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.failed_step, 0);
  EXPECT_TRUE(has(v.message, "no disjunct holds")) << v.message;
  // Escaping without the important gold key breaks the forall/imply.
  const Validation w = validate_text(*l, "(move hall exit)\n(escape)\n");
  EXPECT_FALSE(w.valid);
  EXPECT_EQ(w.failed_step, 1);
  EXPECT_TRUE(has(w.message, "(has gold)")) << w.message;
  // The disjunctive goal of p02.
  auto l2 = load_dir("doors", "p02.pddl");
  ASSERT_TRUE(l2);
  EXPECT_TRUE(validate_text(*l2, "(take red hall)\n(move hall vault)\n").valid);
  EXPECT_FALSE(validate_text(*l2, "(take red hall)\n").valid);
}

TEST(Validate, NumericPlanAndMetric) {
  auto l = load_dir("fuel");
  ASSERT_TRUE(l);
  const Validation v = validate_file(*l, "plans/fuel-p01-valid.plan");
  EXPECT_TRUE(v.valid) << v.message;
  EXPECT_TRUE(v.has_metric);
  EXPECT_DOUBLE_EQ(v.metric, 8);
  // Not enough fuel for the direct road: the comparison names both values.
  const Validation w = validate_text(*l, "(drive t1 a c)\n");
  EXPECT_FALSE(w.valid);
  EXPECT_EQ(w.failed_step, 0);
  EXPECT_TRUE(has(w.message, "(>= (fuel t1) (distance a c))")) << w.message;
  EXPECT_TRUE(has(w.message, "5 vs 10")) << w.message;
  // Refuelling twice and driving back and forth: still valid, more fuel used.
  const Validation x = validate_text(*l,
                                     "(drive t1 a b)\n(refuel t1 b)\n(drive t1 b a)\n"
                                     "(drive t1 a b)\n(refuel t1 b)\n(drive t1 b c)\n");
  EXPECT_FALSE(x.valid);  // (drive t1 a b) needs 4 but only 2 are left after b -> a
  EXPECT_EQ(x.failed_step, 3);
}

TEST(Validate, AssignScaleAndNumericGoal) {
  auto l = load_dir("bank");
  ASSERT_TRUE(l);
  EXPECT_TRUE(validate_text(*l, "(double)\n(double)\n(double)\n(double)\n").valid);         // 16
  EXPECT_TRUE(validate_text(*l, "(deposit)\n(deposit)\n(buy-ticket)\n(jackpot)\n").valid);  // 20
  const Validation v = validate_text(*l, "(double)\n(double)\n(double)\n");  // 8 < 10
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.failed_step, 3);
  EXPECT_TRUE(has(v.message, "(>= (money) 10)")) << v.message;
  EXPECT_TRUE(has(v.message, "8 vs 10")) << v.message;
  EXPECT_FALSE(
      validate_text(*l, "(deposit)\n(double)\n(halve)\n(halve)\n(deposit)\n(buy-ticket)\n").valid);
}

TEST(Validate, ActionCostMetric) {
  auto l = load_dir("roads");
  ASSERT_TRUE(l);
  const Validation direct = validate_text(*l, "(drive s g)\n");
  EXPECT_TRUE(direct.valid) << direct.message;
  EXPECT_TRUE(direct.has_metric);
  EXPECT_DOUBLE_EQ(direct.metric, 10);
  const Validation around =
      validate_text(*l, "(drive s m1)\n(wait m1)\n(drive m1 m2)\n(drive m2 g)\n");
  EXPECT_TRUE(around.valid) << around.message;
  EXPECT_DOUBLE_EQ(around.metric, 5);
}

TEST(Validate, UndefinedFluent) {
  auto d = pddl::parse_domain_file(data_path("fuel/domain.pddl"));
  ASSERT_TRUE(d.ok());
  // No (fuel t1) in :init: the comparison reads an undefined fluent.
  auto p = pddl::parse_problem_text(
      "(define (problem u) (:domain fuel-trucks) (:objects t1 - truck a b - city)\n"
      " (:init (at t1 a) (road a b) (= (distance a b) 1) (= (fuel-used) 0))\n"
      " (:goal (at t1 b)))",
      "u.pddl", *d.value);
  ASSERT_TRUE(p.ok()) << p.error.str();
  auto pp = parse_plan("(drive t1 a b)\n");
  ASSERT_TRUE(pp.steps);
  const Validation v = symbolic::validate_plan(*d.value, *p.value, *pp.steps, "u.plan");
  EXPECT_FALSE(v.valid);
  EXPECT_TRUE(has(v.message, "undefined")) << v.message;
}

TEST(Validate, PlansFromTheSearchValidateOnEveryTask) {
  // The validator shares nothing with grounding: check the pair on every tiny task.
  const char* tasks[][2] = {
      {"gripper", "p01.pddl"}, {"gripper", "p02.pddl"},  {"briefcase", "p01.pddl"},
      {"lights", "p01.pddl"},  {"doors", "p01.pddl"},    {"doors", "p02.pddl"},
      {"fuel", "p01.pddl"},    {"bank", "p01.pddl"},     {"roads", "p01.pddl"},
      {"blocks", "p01.pddl"},  {"amphibian", "p01.pddl"}};
  for (const auto& tk : tasks) {
    auto l = load_dir(tk[0], tk[1]);
    ASSERT_TRUE(l);
    symbolic::Transitions tr(l->task);
    symbolic::Searcher s(tr);
    Budget b;
    const auto res = s.solve({}, b);
    ASSERT_EQ(res.status, symbolic::SearchStatus::Solved) << tk[0];
    const auto steps = plan_steps(l->task, res.plan);
    const Validation v = symbolic::validate_plan(l->domain, l->problem, steps, "<plan>");
    EXPECT_TRUE(v.valid) << tk[0] << "/" << tk[1] << ": " << v.message << v.error.str();
    // Dropping the last real step breaks it (every plan here is non-empty and minimal-ish).
    if (!steps.empty()) {
      std::vector<PlanStep> cut(steps.begin(), steps.end() - 1);
      EXPECT_FALSE(symbolic::validate_plan(l->domain, l->problem, cut, "<plan>").valid) << tk[0];
    }
  }
}

}  // namespace
}  // namespace asymov::test
