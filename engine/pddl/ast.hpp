// The PDDL 2.1 abstract syntax tree, as read from a domain and a problem file.
//
// Names are lower-cased on reading (PDDL is case-insensitive); variables keep their '?'.
// Every node carries the location it was read at, so later stages (grounding, validation)
// can still point at the source. The tree is plain data: values and vectors, no pointers.
// Supported: :strips :typing (with either) :negative-preconditions :equality
// :disjunctive-preconditions :existential-preconditions :universal-preconditions
// :quantified-preconditions :conditional-effects :adl :numeric-fluents/:fluents :action-costs.
#pragma once

#include <string>
#include <vector>

namespace asymov::pddl {

/// 1-based line and column of the first character of a construct.
struct Loc {
  int line = 0;
  int col = 0;
};

/// A name with its declared type(s): `x - t`, `x - (either t u)`, or untyped (`object`).
struct TypedName {
  std::string name;
  std::vector<std::string> types;  ///< never empty after parsing ("object" by default)
  Loc loc;
};

/// A term: a variable (`?x`) or a constant / object name.
struct Term {
  std::string name;
  bool is_var = false;
  Loc loc;
};

/// Numeric expression: a number, a fluent (function application) or arithmetic.
struct NumExpr {
  enum class Kind { Const, Fluent, Add, Sub, Mul, Div, Neg, TotalTime };
  Kind kind = Kind::Const;
  double value = 0;           ///< Const
  std::string function;       ///< Fluent
  std::vector<Term> args;     ///< Fluent
  std::vector<NumExpr> kids;  ///< Add/Sub/Mul/Div (two), Neg (one)
  Loc loc;
};

enum class CompareOp { Lt, Le, Eq, Ge, Gt };

/// Goal description (preconditions, effect conditions, goals).
struct Condition {
  enum class Kind { True, False, Atom, Equals, Not, And, Or, Imply, Exists, Forall, Compare };
  Kind kind = Kind::True;
  std::string predicate;          ///< Atom
  std::vector<Term> args;         ///< Atom, Equals (two)
  std::vector<Condition> kids;    ///< Not (one), And/Or (any), Imply (two), Exists/Forall (one)
  std::vector<TypedName> vars;    ///< Exists/Forall
  CompareOp cmp = CompareOp::Eq;  ///< Compare
  std::vector<NumExpr> exprs;     ///< Compare (two)
  Loc loc;
};

enum class AssignOp { Assign, Increase, Decrease, ScaleUp, ScaleDown };

struct Effect {
  enum class Kind { And, Add, Delete, Forall, When, Numeric };
  Kind kind = Kind::And;
  std::string predicate;           ///< Add/Delete
  std::vector<Term> args;          ///< Add/Delete
  std::vector<TypedName> vars;     ///< Forall
  std::vector<Condition> cond;     ///< When (one)
  std::vector<Effect> kids;        ///< And (any), Forall/When (one)
  AssignOp op = AssignOp::Assign;  ///< Numeric
  std::vector<NumExpr> exprs;      ///< Numeric: [0] the fluent assigned, [1] the value
  Loc loc;
};

struct Predicate {
  std::string name;
  std::vector<TypedName> params;
  Loc loc;
};

struct Function {
  std::string name;
  std::vector<TypedName> params;
  Loc loc;
};

struct Action {
  std::string name;
  std::vector<TypedName> params;
  Condition precondition;  ///< Kind::True when absent
  Effect effect;           ///< empty And when absent
  Loc loc;
};

struct TypeDecl {
  std::string name;
  std::vector<std::string> parents;  ///< `either` gives several; "object" for roots
  Loc loc;
};

struct Domain {
  std::string file;
  std::string name;
  std::vector<std::string> requirements;
  std::vector<TypeDecl> types;  ///< "object" is implicit and not listed
  std::vector<TypedName> constants;
  std::vector<Predicate> predicates;
  std::vector<Function> functions;
  std::vector<Action> actions;
};

struct GroundAtom {
  std::string predicate;
  std::vector<std::string> args;
  Loc loc;
};

struct NumericInit {
  std::string function;
  std::vector<std::string> args;
  double value = 0;
  Loc loc;
};

struct Metric {
  enum class Sense { None, Minimize, Maximize };
  Sense sense = Sense::None;
  NumExpr expr;
  Loc loc;
};

struct Problem {
  std::string file;
  std::string name;
  std::string domain_name;
  std::vector<TypedName> objects;
  std::vector<GroundAtom> init;
  std::vector<NumericInit> numeric_init;
  Condition goal;
  Metric metric;
};

}  // namespace asymov::pddl
