// PDDL reader: every error class located as FILE:LINE:COL with the right Kind / exit code,
// plus the accepted language (case, comments, constants, either types, ADL, numeric).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "common/diagnostic.hpp"
#include "pddl/parser.hpp"
#include "test_util.hpp"

namespace asymov::test {
namespace {

using pddl::Condition;
using pddl::Effect;
using pddl::NumExpr;
using Kind = Diagnostic::Kind;

// ------------------------------------------------------------------------------ helpers

std::string read_file(const std::string& path) {
  std::string out;
  if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) out.append(buf, n);
    std::fclose(f);
  }
  return out;
}

const pddl::Domain& gripper_domain() {
  static const pddl::Domain d = [] {
    auto r = pddl::parse_domain_file(data_path("gripper/domain.pddl"));
    if (!r.ok()) throw std::runtime_error(r.error.str());
    return *r.value;
  }();
  return d;
}

/// "FILE:LINE:COL: " — what Diagnostic::str() must start with.
std::string located(const std::string& file, int line, int col) {
  return file + ":" + std::to_string(line) + ":" + std::to_string(col) + ": ";
}

void expect_error(const Diagnostic& e, const std::string& file, int line, int col, Kind kind,
                  const std::string& fragment) {
  EXPECT_EQ(e.file, file);
  EXPECT_EQ(e.line, line) << e.str();
  EXPECT_EQ(e.col, col) << e.str();
  EXPECT_EQ(e.kind, kind) << e.str();
  EXPECT_EQ(e.str().rfind(located(file, line, col), 0), 0u) << e.str();
  EXPECT_NE(e.message.find(fragment), std::string::npos)
      << "message: " << e.message << "\nexpected it to contain: " << fragment;
}

const char* kTinyDomain = R"((define (domain tiny)
  (:requirements :strips)
  (:predicates (p) (q))
  (:action a :parameters () :precondition (p) :effect (q)))
)";

/// A domain whose action precondition nests `levels` (and ...) lists, one per line: the
/// k-th (and is on line 3 + k, column 1, at depth k + 2; the atom inside is at depth
/// levels + 3 on line levels + 4.
std::string deep_domain(int levels) {
  std::string s = "(define (domain deep)\n  (:predicates (p) (q))\n  (:action a :precondition\n";
  for (int i = 0; i < levels; ++i) s += "(and\n";
  s += "(p)";
  s += std::string(static_cast<std::size_t>(levels), ')');
  s += "\n  :effect (q)))\n";
  return s;
}

/// A problem for `deep` whose goal nests `levels` (and ...) lists: the k-th is on line 4 + k,
/// column 1, at depth k + 2.
std::string deep_problem(int levels) {
  std::string s = "(define (problem deep-1)\n  (:domain deep)\n  (:init (p))\n  (:goal\n";
  for (int i = 0; i < levels; ++i) s += "(and\n";
  s += "(q)";
  s += std::string(static_cast<std::size_t>(levels), ')');
  s += "))\n";
  return s;
}

// ------------------------------------------------------------- errors in committed files

struct FileError {
  const char* name;
  const char* domain;   ///< path under tests/data
  const char* problem;  ///< nullptr: the error is in the domain
  int line, col;
  Kind kind;
  const char* fragment;
};

const FileError kFileErrors[] = {
    {"truncated", "errors/truncated.pddl", nullptr, 8, 13, Kind::Syntax, "unclosed '('"},
    {"unbalanced_close", "errors/unbalanced-close.pddl", nullptr, 5, 1, Kind::Syntax,
     "unbalanced ')'"},
    {"unclosed_open", "errors/unclosed-open.pddl", nullptr, 1, 1, Kind::Syntax, "unclosed '('"},
    {"wrong_arity", "errors/wrong-arity.pddl", nullptr, 7, 35, Kind::Syntax,
     "predicate 'connected' takes 2 arguments but is given 1"},
    {"unknown_predicate", "errors/unknown-predicate.pddl", nullptr, 8, 19, Kind::Syntax,
     "unknown predicate 'r'"},
    {"unknown_type", "errors/unknown-type.pddl", nullptr, 6, 47, Kind::Syntax,
     "unknown type 'hallway'"},
    {"duplicate_parameter", "errors/duplicate-parameter.pddl", nullptr, 5, 24, Kind::Syntax,
     "duplicate parameter '?a'"},
    {"unbound_variable", "errors/unbound-variable.pddl", nullptr, 7, 16, Kind::Syntax,
     "unbound variable '?y'"},
    {"type_cycle", "errors/type-cycle.pddl", nullptr, 3, 11, Kind::Syntax,
     "type 'a' is its own ancestor"},
    {"duplicate_action", "errors/duplicate-action.pddl", nullptr, 5, 3, Kind::Syntax,
     "duplicate action 'a'"},
    {"not_define", "errors/not-define.pddl", nullptr, 1, 1, Kind::Syntax, "expected (define"},
    {"trailing_text", "errors/trailing-text.pddl", nullptr, 4, 1, Kind::Syntax,
     "text after the end of (define ...)"},
    {"unknown_requirement", "errors/unknown-requirement.pddl", nullptr, 2, 26, Kind::Syntax,
     "unknown requirement ':teleportation'"},
    {"durative_action", "errors/durative.pddl", nullptr, 6, 3, Kind::Unsupported,
     "durative actions (:durative-action) are not supported"},
    {"derived", "errors/derived.pddl", nullptr, 4, 3, Kind::Unsupported,
     "derived predicates (:derived) are not supported"},
    {"durative_requirement", "errors/durative-requirement.pddl", nullptr, 3, 18, Kind::Unsupported,
     "requirement :durative-actions is not supported"},
    {"problem_as_domain", "gripper/p01.pddl", nullptr, 2, 9, Kind::Syntax,
     "this file defines a problem; expected a domain file here"},
    {"unknown_object", "gripper/domain.pddl", "errors/unknown-object.pddl", 7, 19, Kind::Syntax,
     "unknown object or constant 'b2'"},
    {"domain_name_mismatch", "gripper/domain.pddl", "errors/domain-mismatch.pddl", 2, 12,
     Kind::Syntax, "problem is for domain 'tiny-grabber'"},
    {"init_wrong_arity", "gripper/domain.pddl", "errors/problem-wrong-arity.pddl", 4, 24,
     Kind::Syntax, "predicate 'at' takes 2 arguments but is given 1"},
    {"goal_unknown_predicate", "gripper/domain.pddl", "errors/problem-unknown-predicate.pddl", 5,
     27, Kind::Syntax, "unknown predicate 'painted'"},
    {"objects_unknown_type", "gripper/domain.pddl", "errors/problem-unknown-type.pddl", 5, 20,
     Kind::Syntax, "unknown type 'hand'"},
    {"missing_goal", "gripper/domain.pddl", "errors/problem-missing-goal.pddl", 1, 1, Kind::Syntax,
     "missing (:goal ...)"},
    {"duplicate_object", "gripper/domain.pddl", "errors/problem-object-retyped.pddl", 4, 13,
     Kind::Syntax, "'ra'"},
    {"domain_as_problem", "gripper/domain.pddl", "gripper/domain.pddl", 3, 9, Kind::Syntax,
     "this file defines a domain; expected a problem file here"},
};

class FileErrors : public ::testing::TestWithParam<FileError> {};

TEST_P(FileErrors, LocatedWithKindAndExitCode) {
  const FileError& c = GetParam();
  Diagnostic e;
  std::string file;
  auto d = pddl::parse_domain_file(data_path(c.domain));
  if (!c.problem) {
    ASSERT_FALSE(d.ok()) << c.domain << " parsed";
    e = d.error;
    file = data_path(c.domain);
  } else {
    ASSERT_TRUE(d.ok()) << d.error.str();
    auto p = pddl::parse_problem_file(data_path(c.problem), *d.value);
    ASSERT_FALSE(p.ok()) << c.problem << " parsed";
    e = p.error;
    file = data_path(c.problem);
  }
  expect_error(e, file, c.line, c.col, c.kind, c.fragment);
  EXPECT_EQ(e.exit_code(),
            c.kind == Kind::Unsupported ? ExitCode::Unsupported : ExitCode::BadInput);
}

std::string file_error_name(const ::testing::TestParamInfo<FileError>& p) {
  return p.param.name;
}
INSTANTIATE_TEST_SUITE_P(Parser, FileErrors, ::testing::ValuesIn(kFileErrors), file_error_name);

// -------------------------------------------------------------------- lexical errors

TEST(ParserLexical, NulByteIsLocated) {
  std::string text = "(define (domain nul)\n  (:requirements :strips)\n  (:p";
  text += '\0';
  text += "redicates (p)))\n";
  auto r = pddl::parse_domain_text(text, "nul.pddl");
  ASSERT_FALSE(r.ok());
  expect_error(r.error, "nul.pddl", 3, 6, Kind::Syntax, "binary data (a NUL byte)");
  EXPECT_EQ(r.error.exit_code(), ExitCode::BadInput);
}

TEST(ParserLexical, NulByteInCommentIsRejected) {
  std::string text = "; comment \n; x";
  text += '\0';
  text += "\n(define (domain d))";
  auto r = pddl::parse_domain_text(text, "c.pddl");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.line, 2);
  EXPECT_NE(r.error.message.find("NUL"), std::string::npos) << r.error.str();
}

TEST(ParserLexical, ControlByteIsLocated) {
  auto r = pddl::parse_domain_text("(define (domain c)\n  \x01(:predicates (p)))", "c.pddl");
  ASSERT_FALSE(r.ok());
  expect_error(r.error, "c.pddl", 2, 3, Kind::Syntax, "control byte 0x01");
}

TEST(ParserLexical, BinaryGarbageIsRejectedNotCrashed) {
  std::string text;
  for (int i = 0; i < 512; ++i) text += static_cast<char>((i * 37 + 11) & 0xff);
  auto r = pddl::parse_domain_text(text, "garbage.bin");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.kind, Kind::Syntax);
  EXPECT_GT(r.error.line, 0);
}

TEST(ParserLexical, NonAsciiInNameIsLocatedAtTheByte) {
  auto r = pddl::parse_domain_text("(define (domain u)\n  (:predicates (caf\xc3\xa9)))", "u.pddl");
  ASSERT_FALSE(r.ok());
  expect_error(r.error, "u.pddl", 2, 20, Kind::Syntax, "non-ASCII byte 0xc3");
}

TEST(ParserLexical, NonAsciiInCommentIsFine) {
  auto r = pddl::parse_domain_text(
      "; caf\xc3\xa9 \xe2\x98\x95\n(define (domain u) (:predicates (p)))", "u.pddl");
  ASSERT_TRUE(r.ok()) << r.error.str();
}

TEST(ParserLexical, EmptyFile) {
  auto r = pddl::parse_domain_text("", "empty.pddl");
  ASSERT_FALSE(r.ok());
  expect_error(r.error, "empty.pddl", 1, 1, Kind::Syntax, "empty file");
  auto p = pddl::parse_problem_text("", "empty.pddl", gripper_domain());
  ASSERT_FALSE(p.ok());
  expect_error(p.error, "empty.pddl", 1, 1, Kind::Syntax, "empty file");
}

TEST(ParserLexical, OnlyCommentsAndBlanksIsEmpty) {
  auto r = pddl::parse_domain_text("  ; nothing here\n\n\t; (define (domain x))\n", "c.pddl");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error.message.find("empty file"), std::string::npos) << r.error.str();
}

TEST(ParserLexical, UnbalancedCloseInText) {
  auto r = pddl::parse_domain_text("(define (domain x) (:predicates (p)))\n  )", "x.pddl");
  ASSERT_FALSE(r.ok());
  expect_error(r.error, "x.pddl", 2, 3, Kind::Syntax, "unbalanced ')'");
}

TEST(ParserLexical, UnclosedOpenPointsAtTheInnermostOpenList) {
  auto r = pddl::parse_domain_text("(define (domain x)\n  (:predicates (p)\n     (q", "x.pddl");
  ASSERT_FALSE(r.ok());
  expect_error(r.error, "x.pddl", 3, 6, Kind::Syntax, "unclosed '('");
}

TEST(ParserLexical, CommittedFilesMatchTheirTextParse) {
  // The same text read from memory and from the file gives the same diagnostic.
  const std::string path = data_path("errors/truncated.pddl");
  auto from_file = pddl::parse_domain_file(path);
  auto from_text = pddl::parse_domain_text(read_file(path), path);
  ASSERT_FALSE(from_file.ok());
  ASSERT_FALSE(from_text.ok());
  EXPECT_EQ(from_file.error.str(), from_text.error.str());
}

// --------------------------------------------------------------------------- nesting

TEST(ParserNesting, DocumentedDefaultLimitIs256) {
  EXPECT_EQ(pddl::ParseLimits{}.max_nesting, 256);
}

TEST(ParserNesting, ExactlyTheLimitIsAccepted) {
  // levels + 3 = 256: the deepest list sits exactly at the limit.
  auto r = pddl::parse_domain_text(deep_domain(253), "deep.pddl");
  ASSERT_TRUE(r.ok()) << r.error.str();
}

TEST(ParserNesting, OneDeeperThanTheLimitIsLocatedAtTheCrossingParen) {
  // With 254 levels the atom (p) is at depth 257, on line 254 + 4 = 258, column 1.
  auto r = pddl::parse_domain_text(deep_domain(254), "deep.pddl");
  ASSERT_FALSE(r.ok());
  expect_error(r.error, "deep.pddl", 258, 1, Kind::Limit, "nested deeper than 256 levels");
  EXPECT_EQ(r.error.exit_code(), ExitCode::InputTooLarge);
}

TEST(ParserNesting, FarTooDeepDomainIsLocatedAtLevel257) {
  // The 255th (and is at depth 257, on line 3 + 255.
  auto r = pddl::parse_domain_text(deep_domain(5000), "deep.pddl");
  ASSERT_FALSE(r.ok());
  expect_error(r.error, "deep.pddl", 258, 1, Kind::Limit, "nested deeper than 256 levels");
}

TEST(ParserNesting, TooDeepProblemIsReportedInTheProblemFile) {
  auto d = pddl::parse_domain_text(deep_domain(3), "deep-domain.pddl");
  ASSERT_TRUE(d.ok()) << d.error.str();
  auto p = pddl::parse_problem_text(deep_problem(300), "deep-problem.pddl", *d.value);
  ASSERT_FALSE(p.ok());
  // The 255th (and of the goal: line 4 + 255, depth 257.
  expect_error(p.error, "deep-problem.pddl", 259, 1, Kind::Limit, "nested deeper than 256");
  EXPECT_EQ(p.error.exit_code(), ExitCode::InputTooLarge);
}

TEST(ParserNesting, CustomLimit) {
  pddl::ParseLimits lim;
  lim.max_nesting = 8;
  auto r = pddl::parse_domain_text(deep_domain(10), "deep.pddl", lim);
  ASSERT_FALSE(r.ok());
  // depth 9 is the 7th (and: line 3 + 7.
  expect_error(r.error, "deep.pddl", 10, 1, Kind::Limit, "nested deeper than 8 levels");
  EXPECT_TRUE(pddl::parse_domain_text(deep_domain(5), "deep.pddl", lim).ok());
}

TEST(ParserNesting, TwoHundredLevelsParseGroundAndPlan) {
  auto d = pddl::parse_domain_text(deep_domain(200), "deep-domain.pddl");
  ASSERT_TRUE(d.ok()) << d.error.str();
  auto p = pddl::parse_problem_text(deep_problem(200), "deep-problem.pddl", *d.value);
  ASSERT_TRUE(p.ok()) << p.error.str();
  // The tree really is 200 (and ...) deep.
  int depth = 0;
  for (const Condition* c = &d.value->actions[0].precondition; c->kind == Condition::Kind::And;
       c = &c->kids[0]) {
    ASSERT_EQ(c->kids.size(), 1u);
    ++depth;
  }
  EXPECT_EQ(depth, 200);
  auto g = task::ground(*d.value, *p.value);
  ASSERT_TRUE(g.ok()) << g.error.str();
  ASSERT_EQ(g.task->ops.size(), 1u);
  symbolic::Transitions tr(*g.task);
  symbolic::Searcher s(tr);
  Budget b;
  auto res = s.solve({}, b);
  ASSERT_EQ(res.status, symbolic::SearchStatus::Solved);
  ASSERT_EQ(res.plan.size(), 1u);
  EXPECT_EQ(g.task->ops[static_cast<std::size_t>(res.plan[0])].name, "(a)");
}

TEST(ParserNesting, RaisedLimitDoesNotOverflowTheStack) {
  // Regression (fixed bug): ParseLimits::max_nesting (and `asymov pddl-plan --max-nesting`, which
  // accepts up to 100000) promises that "no input can overflow the stack of the recursive second
  // stage", but with the limit raised to 100000 a goal of 30000 nested (and ...) lists crashes
  // Reader::read_condition with a stack overflow (SIGSEGV near 15000 levels on an 8 MiB
  // stack). Expected: it parses (or is refused with Kind::Limit).
  pddl::ParseLimits lim;
  lim.max_nesting = 100000;
  auto d = pddl::parse_domain_text(deep_domain(3), "deep-domain.pddl", lim);
  ASSERT_TRUE(d.ok()) << d.error.str();
  auto p = pddl::parse_problem_text(deep_problem(30000), "deep-problem.pddl", *d.value, lim);
  EXPECT_TRUE(p.ok() || p.error.kind == Kind::Limit) << p.error.str();
}

// ------------------------------------------------------------------- files and limits

TEST(ParserFiles, MissingFileIsIo) {
  auto r = pddl::parse_domain_file("/no/such/dir/domain.pddl");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.kind, Kind::Io);
  EXPECT_EQ(r.error.exit_code(), ExitCode::MissingFile);
  EXPECT_EQ(r.error.line, 0);
  EXPECT_EQ(r.error.str().rfind("/no/such/dir/domain.pddl: ", 0), 0u) << r.error.str();
  auto p = pddl::parse_problem_file("/no/such/problem.pddl", gripper_domain());
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error.kind, Kind::Io);
}

TEST(ParserFiles, FileOverTheSizeLimitIsLimit) {
  pddl::ParseLimits lim;
  lim.max_file_bytes = 64;
  auto r = pddl::parse_domain_file(data_path("gripper/domain.pddl"), lim);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.kind, Kind::Limit);
  EXPECT_EQ(r.error.exit_code(), ExitCode::InputTooLarge);
  EXPECT_NE(r.error.message.find("over the limit of 64"), std::string::npos) << r.error.str();
}

TEST(ParserFiles, ReadTextFileReadsEveryByte) {
  Diagnostic err;
  auto text = pddl::read_text_file(data_path("gripper/p01.pddl"), 1 << 20, err);
  ASSERT_TRUE(text.has_value()) << err.str();
  EXPECT_EQ(*text, read_file(data_path("gripper/p01.pddl")));
}

TEST(ParserFiles, DirectoryIsIoNotTooLarge) {
  // Regression (fixed bug): read_text_file() on a directory reports Kind::Limit "file is
  // 9223372036854775807 bytes, over the limit of 536870912" (exit 34): on Linux an ifstream opens a
  // directory and tellg() after seekg(end) returns LLONG_MAX instead of -1, so the intended "cannot
  // read file (is it a directory?)" (Kind::Io, exit 32) is never reached.
  auto r = pddl::parse_domain_file(ASYMOV_TEST_DATA);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.kind, Kind::Io) << r.error.str();
  EXPECT_EQ(r.error.exit_code(), ExitCode::MissingFile);
}

// ------------------------------------------------------------------------ diagnostics

TEST(DiagnosticFormat, StrOmitsUnknownLineAndColumn) {
  Diagnostic d{Kind::Syntax, "f.pddl", 3, 7, "bad"};
  EXPECT_EQ(d.str(), "f.pddl:3:7: bad");
  d.col = 0;
  EXPECT_EQ(d.str(), "f.pddl:3: bad");
  d.line = 0;
  d.col = 5;
  EXPECT_EQ(d.str(), "f.pddl: bad");
}

TEST(DiagnosticFormat, ExitCodeTable) {
  auto code = [](Kind k) {
    Diagnostic d;
    d.kind = k;
    return d.exit_code();
  };
  EXPECT_EQ(code(Kind::Syntax), ExitCode::BadInput);
  EXPECT_EQ(code(Kind::Unsupported), ExitCode::Unsupported);
  EXPECT_EQ(code(Kind::Io), ExitCode::MissingFile);
  EXPECT_EQ(code(Kind::Limit), ExitCode::InputTooLarge);
  // The documented numbers (README "Exit codes").
  EXPECT_EQ(static_cast<int>(ExitCode::Ok), 0);
  EXPECT_EQ(static_cast<int>(ExitCode::Unsolvable), 10);
  EXPECT_EQ(static_cast<int>(ExitCode::Exhausted), 11);
  EXPECT_EQ(static_cast<int>(ExitCode::TimeLimit), 20);
  EXPECT_EQ(static_cast<int>(ExitCode::MemoryLimit), 21);
  EXPECT_EQ(static_cast<int>(ExitCode::StepLimit), 22);
  EXPECT_EQ(static_cast<int>(ExitCode::Cancelled), 23);
  EXPECT_EQ(static_cast<int>(ExitCode::BadInput), 30);
  EXPECT_EQ(static_cast<int>(ExitCode::Unsupported), 31);
  EXPECT_EQ(static_cast<int>(ExitCode::MissingFile), 32);
  EXPECT_EQ(static_cast<int>(ExitCode::InvalidPlan), 33);
  EXPECT_EQ(static_cast<int>(ExitCode::InputTooLarge), 34);
  EXPECT_EQ(static_cast<int>(ExitCode::Usage), 35);
  EXPECT_EQ(static_cast<int>(ExitCode::Internal), 40);
}

// ---------------------------------------------------------------- more error classes

struct TextError {
  const char* name;
  const char* domain;   ///< text of the domain
  const char* problem;  ///< text of a problem against it, or nullptr
  int line, col;
  Kind kind;
  const char* fragment;
};

const TextError kTextErrors[] = {
    {"unknown_section", "(define (domain x)\n  (:predicate (p)))", nullptr, 2, 4, Kind::Syntax,
     "unknown domain section ':predicate'"},
    {"duplicate_section", "(define (domain x)\n (:predicates (p))\n (:predicates (q)))", nullptr, 3,
     2, Kind::Syntax, "duplicate :predicates section"},
    {"duplicate_predicate", "(define (domain x)\n (:predicates (p)\n   (p ?x)))", nullptr, 3, 4,
     Kind::Syntax, "duplicate predicate 'p'"},
    {"constraints_unsupported", "(define (domain x)\n (:predicates (p))\n (:constraints (p)))",
     nullptr, 3, 2, Kind::Unsupported, "(:constraints) are not supported"},
    {"object_fluent_unsupported", "(define (domain x)\n (:types t)\n (:functions (f) - t))",
     nullptr, 3, 20, Kind::Unsupported, "object fluents"},
    {"duration_key_unsupported",
     "(define (domain x) (:predicates (p))\n (:action a :parameters ()\n   :duration (= ?duration "
     "1)))",
     nullptr, 3, 4, Kind::Unsupported, ":duration"},
    {"timed_condition_unsupported",
     "(define (domain x) (:predicates (p))\n (:action a :parameters ()\n   :precondition (at start "
     "(p))))",
     nullptr, 3, 18, Kind::Unsupported, "not supported"},
    {"unknown_action_keyword",
     "(define (domain x) (:predicates (p))\n (:action a :parameters () :pre (p)))", nullptr, 2, 28,
     Kind::Syntax, "unknown action keyword ':pre'"},
    {"predicate_as_function",
     "(define (domain x) (:predicates (p)) (:functions (f))\n (:action a :parameters ()\n   "
     ":precondition (> (p) 1)))",
     nullptr, 3, 22, Kind::Syntax, "'p' is a predicate, not a function"},
    {"unknown_function",
     "(define (domain x) (:predicates (p))\n (:action a :parameters ()\n   :effect (increase (g) "
     "1)))",
     nullptr, 3, 23, Kind::Syntax, "unknown function 'g'"},
    {"not_a_variable", "(define (domain x)\n (:predicates (p x)))", nullptr, 2, 18, Kind::Syntax,
     "'x' is not a variable"},
    {"dash_without_name", "(define (domain x)\n (:types - t))", nullptr, 2, 10, Kind::Syntax,
     "'-' with no type before it"},
    {"timed_initial_literal", kTinyDomain,
     "(define (problem y) (:domain tiny)\n  (:init (at 10 (p)))\n  (:goal (q)))", 2, 10,
     Kind::Unsupported, "timed initial literals"},
    {"missing_domain_section", kTinyDomain, "(define (problem y)\n  (:init (p))\n  (:goal (q)))", 1,
     1, Kind::Syntax, "missing (:domain NAME)"},
    {"variable_in_init", kTinyDomain,
     "(define (problem y) (:domain tiny)\n  (:init (p ?x))\n  (:goal (q)))", 2, 10, Kind::Syntax,
     "takes 0 arguments but is given 1"},
    {"metric_direction", kTinyDomain,
     "(define (problem y) (:domain tiny)\n  (:goal (q))\n  (:metric shrink (total-time)))", 3, 12,
     Kind::Syntax, "unknown metric direction 'shrink'"},
};

class TextErrors : public ::testing::TestWithParam<TextError> {};

TEST_P(TextErrors, LocatedWithKind) {
  const TextError& c = GetParam();
  auto d = pddl::parse_domain_text(c.domain, "d.pddl");
  if (!c.problem) {
    ASSERT_FALSE(d.ok());
    expect_error(d.error, "d.pddl", c.line, c.col, c.kind, c.fragment);
    return;
  }
  ASSERT_TRUE(d.ok()) << d.error.str();
  auto p = pddl::parse_problem_text(c.problem, "p.pddl", *d.value);
  ASSERT_FALSE(p.ok());
  expect_error(p.error, "p.pddl", c.line, c.col, c.kind, c.fragment);
}

std::string text_error_name(const ::testing::TestParamInfo<TextError>& p) {
  return p.param.name;
}
INSTANTIATE_TEST_SUITE_P(Parser, TextErrors, ::testing::ValuesIn(kTextErrors), text_error_name);

TEST(ParserTypes, InitFactWithWrongArgumentTypeIsRejected) {
  // Regression (fixed bug): the parser checks names and arities but not argument types: `(connected
  // ra b1)`, where connected takes two rooms and b1 is a ball
  // (tests/data/errors/problem-wrong-type.pddl, line 5, column 10), is accepted silently (the
  // planner then reports exit 10), although parser.hpp says the second stage "checks names,
  // arities, types". Expected: a Syntax error located at the fact or at b1.
  auto p = pddl::parse_problem_file(data_path("errors/problem-wrong-type.pddl"), gripper_domain());
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error.kind, Kind::Syntax);
  EXPECT_EQ(p.error.line, 5);
}

TEST(ParserTypes, PreconditionWithWrongVariableTypeIsRejected) {
  // Regression (fixed bug): as above, in a domain: `(at-robby ?b)` with ?b a ball, where at-robby
  // takes a room, parses. Expected: a Syntax error at line 4, column 37 (?b).
  auto r = pddl::parse_domain_text(
      "(define (domain x) (:requirements :typing) (:types room ball)\n"
      " (:predicates (at-robby ?r - room) (held ?b - ball))\n"
      " (:action grab :parameters (?b - ball)\n"
      "   :precondition (and (at-robby ?b)) :effect (held ?b)))",
      "x.pddl");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.line, 4);
}

TEST(ParserTypes, RedeclaringAConstantWithAnotherTypeIsRejected) {
  auto d = pddl::parse_domain_file(data_path("doors/domain.pddl"));
  ASSERT_TRUE(d.ok()) << d.error.str();
  auto p = pddl::parse_problem_text(
      "(define (problem y) (:domain doors)\n  (:objects hall - room\n    exit - key)\n"
      "  (:init (at hall)) (:goal (escaped)))",
      "p.pddl", *d.value);
  ASSERT_FALSE(p.ok());
  expect_error(p.error, "p.pddl", 3, 5, Kind::Syntax, "already declared with another type");
}

TEST(ParserTypes, RedeclaringAConstantWithItsOwnTypeIsAccepted) {
  auto d = pddl::parse_domain_file(data_path("doors/domain.pddl"));
  ASSERT_TRUE(d.ok()) << d.error.str();
  auto p = pddl::parse_problem_text(
      "(define (problem y) (:domain doors)\n  (:objects hall exit - room)\n"
      "  (:init (at hall)) (:goal (escaped)))",
      "p.pddl", *d.value);
  ASSERT_TRUE(p.ok()) << p.error.str();
}

// ------------------------------------------------------------------ accepted language

TEST(ParserLanguage, CaseInsensitive) {
  auto d = pddl::parse_domain_text(R"((DEFINE (DOMAIN Mixed-Case)
  (:REQUIREMENTS :STRIPS :Typing)
  (:TYPES Room)
  (:PREDICATES (At ?R - ROOM) (Visited ?r - room))
  (:ACTION Go
    :PARAMETERS (?From ?To - Room)
    :PRECONDITION (AND (at ?FROM))
    :EFFECT (and (AT ?to) (NOT (At ?from)) (visited ?TO)))))",
                                   "mixed.pddl");
  ASSERT_TRUE(d.ok()) << d.error.str();
  const pddl::Domain& dom = *d.value;
  EXPECT_EQ(dom.name, "mixed-case");
  EXPECT_EQ(dom.requirements, (std::vector<std::string>{":strips", ":typing"}));
  ASSERT_EQ(dom.types.size(), 1u);
  EXPECT_EQ(dom.types[0].name, "room");
  ASSERT_EQ(dom.actions.size(), 1u);
  EXPECT_EQ(dom.actions[0].name, "go");
  EXPECT_EQ(dom.actions[0].params[0].name, "?from");
  EXPECT_EQ(dom.actions[0].params[1].types, std::vector<std::string>{"room"});
  auto p = pddl::parse_problem_text(R"((define (PROBLEM P) (:DOMAIN MIXED-case)
  (:objects KITCHEN Hall - ROOM)
  (:init (AT kitchen))
  (:goal (Visited HALL))))",
                                    "p.pddl", dom);
  ASSERT_TRUE(p.ok()) << p.error.str();
  EXPECT_EQ(p.value->domain_name, "mixed-case");
  EXPECT_EQ(p.value->objects[0].name, "kitchen");
  EXPECT_EQ(p.value->init[0].args, std::vector<std::string>{"kitchen"});
  auto g = task::ground(dom, *p.value);
  ASSERT_TRUE(g.ok()) << g.error.str();
  EXPECT_GE(op_id(*g.task, "(go kitchen hall)"), 0);
}

TEST(ParserLanguage, CommentsAnywhere) {
  auto d = pddl::parse_domain_text(
      "; header ( with ) parens\n"
      "(define ; after define\n"
      "  (domain commented) ;; (:predicates (bogus))\n"
      "  (:predicates (p) ; (q)\n"
      "               (q))\n"
      "  (:action a :parameters () :precondition (p) :effect (q))) ; trailing, no newline",
      "c.pddl");
  ASSERT_TRUE(d.ok()) << d.error.str();
  ASSERT_EQ(d.value->predicates.size(), 2u);
  EXPECT_EQ(d.value->predicates[1].name, "q");
  EXPECT_EQ(d.value->predicates[1].loc.line, 5);
  EXPECT_EQ(d.value->predicates[1].loc.col, 16);
}

TEST(ParserLanguage, LocationsAreRecorded) {
  auto d = pddl::parse_domain_file(data_path("gripper/domain.pddl"));
  ASSERT_TRUE(d.ok()) << d.error.str();
  const auto& acts = d.value->actions;
  ASSERT_EQ(acts.size(), 3u);
  EXPECT_EQ(acts[0].name, "move");
  EXPECT_EQ(acts[0].loc.line, 12);
  EXPECT_EQ(acts[0].loc.col, 3);
  EXPECT_EQ(acts[1].params[2].name, "?g");
  EXPECT_EQ(acts[1].params[2].loc.line, 18);
  EXPECT_EQ(acts[1].params[2].loc.col, 38);
  EXPECT_EQ(acts[0].precondition.loc.line, 14);
  EXPECT_EQ(acts[0].precondition.loc.col, 19);
}

TEST(ParserLanguage, ConstantsAreUsableInDomainAndProblem) {
  auto d = pddl::parse_domain_file(data_path("doors/domain.pddl"));
  ASSERT_TRUE(d.ok()) << d.error.str();
  ASSERT_EQ(d.value->constants.size(), 1u);
  EXPECT_EQ(d.value->constants[0].name, "exit");
  EXPECT_EQ(d.value->constants[0].types, std::vector<std::string>{"room"});
  // escape's precondition names the constant.
  const Condition& pre = d.value->actions[2].precondition;
  ASSERT_EQ(pre.kind, Condition::Kind::And);
  ASSERT_EQ(pre.kids[0].kind, Condition::Kind::Atom);
  EXPECT_FALSE(pre.kids[0].args[0].is_var);
  EXPECT_EQ(pre.kids[0].args[0].name, "exit");
  // The problem uses `exit` without declaring it.
  auto p = pddl::parse_problem_file(data_path("doors/p01.pddl"), *d.value);
  ASSERT_TRUE(p.ok()) << p.error.str();
  bool found = false;
  for (const auto& a : p.value->init) {
    found =
        found || (a.predicate == "connected" && a.args == std::vector<std::string>{"hall", "exit"});
  }
  EXPECT_TRUE(found);
}

TEST(ParserLanguage, EitherTypes) {
  auto d = pddl::parse_domain_file(data_path("amphibian/domain.pddl"));
  ASSERT_TRUE(d.ok()) << d.error.str();
  const pddl::Domain& dom = *d.value;
  auto type = [&](const std::string& n) -> const pddl::TypeDecl* {
    for (const auto& t : dom.types) {
      if (t.name == n) return &t;
    }
    return nullptr;
  };
  ASSERT_TRUE(type("amphibian"));
  EXPECT_EQ(type("amphibian")->parents, (std::vector<std::string>{"car", "boat"}));
  ASSERT_TRUE(type("car"));
  EXPECT_EQ(type("car")->parents, std::vector<std::string>{"vehicle"});
  ASSERT_TRUE(type("vehicle"));  // named only as a parent: a root under object
  EXPECT_EQ(type("vehicle")->parents, std::vector<std::string>{"object"});
  ASSERT_TRUE(type("cargo"));
  EXPECT_EQ(type("cargo")->parents, std::vector<std::string>{"object"});
  EXPECT_EQ(dom.predicates[0].name, "at");
  EXPECT_EQ(dom.predicates[0].params[0].types, (std::vector<std::string>{"vehicle", "cargo"}));
  // `?a ?b - place`: one type for a group of names.
  EXPECT_EQ(dom.predicates[2].params[0].types, std::vector<std::string>{"place"});
  const pddl::Action& load = dom.actions[2];
  EXPECT_EQ(load.name, "load");
  EXPECT_EQ(load.params[1].types, (std::vector<std::string>{"car", "boat"}));
}

TEST(ParserLanguage, UntypedNamesAreObjects) {
  auto d = pddl::parse_domain_file(data_path("blocks/domain.pddl"));
  ASSERT_TRUE(d.ok()) << d.error.str();
  EXPECT_TRUE(d.value->types.empty());
  for (const auto& p : d.value->predicates) {
    for (const auto& a : p.params) EXPECT_EQ(a.types, std::vector<std::string>{"object"});
  }
  auto p = pddl::parse_problem_file(data_path("blocks/p01.pddl"), *d.value);
  ASSERT_TRUE(p.ok()) << p.error.str();
  ASSERT_EQ(p.value->objects.size(), 3u);
  EXPECT_EQ(p.value->objects[2].types, std::vector<std::string>{"object"});
}

TEST(ParserLanguage, AdlConditionShapes) {
  auto d = pddl::parse_domain_file(data_path("doors/domain.pddl"));
  ASSERT_TRUE(d.ok()) << d.error.str();
  const Condition& move = d.value->actions[0].precondition;
  ASSERT_EQ(move.kind, Condition::Kind::And);
  ASSERT_EQ(move.kids.size(), 3u);
  const Condition& dis = move.kids[2];
  ASSERT_EQ(dis.kind, Condition::Kind::Or);
  ASSERT_EQ(dis.kids.size(), 2u);
  EXPECT_EQ(dis.kids[0].kind, Condition::Kind::Not);
  EXPECT_EQ(dis.kids[0].kids[0].predicate, "locked");
  ASSERT_EQ(dis.kids[1].kind, Condition::Kind::Exists);
  ASSERT_EQ(dis.kids[1].vars.size(), 1u);
  EXPECT_EQ(dis.kids[1].vars[0].name, "?k");
  EXPECT_EQ(dis.kids[1].vars[0].types, std::vector<std::string>{"key"});
  const Condition& esc = d.value->actions[2].precondition;
  ASSERT_EQ(esc.kids[1].kind, Condition::Kind::Forall);
  ASSERT_EQ(esc.kids[1].kids[0].kind, Condition::Kind::Imply);
  EXPECT_EQ(esc.kids[1].kids[0].kids[0].predicate, "important");
  EXPECT_EQ(esc.kids[1].kids[0].kids[1].predicate, "has");
  // An empty parameter list and no :parameters at all are the same.
  EXPECT_TRUE(d.value->actions[2].params.empty());
}

TEST(ParserLanguage, EqualityIsNotNumeric) {
  auto d = pddl::parse_domain_file(data_path("briefcase/domain.pddl"));
  ASSERT_TRUE(d.ok()) << d.error.str();
  const Condition& pre = d.value->actions[0].precondition;
  ASSERT_EQ(pre.kids[1].kind, Condition::Kind::Not);
  EXPECT_EQ(pre.kids[1].kids[0].kind, Condition::Kind::Equals);
  EXPECT_EQ(pre.kids[1].kids[0].args[0].name, "?from");
}

TEST(ParserLanguage, ConditionalEffectShapes) {
  auto d = pddl::parse_domain_file(data_path("briefcase/domain.pddl"));
  ASSERT_TRUE(d.ok()) << d.error.str();
  const Effect& e = d.value->actions[0].effect;
  ASSERT_EQ(e.kind, Effect::Kind::And);
  ASSERT_EQ(e.kids.size(), 3u);
  EXPECT_EQ(e.kids[0].kind, Effect::Kind::Add);
  EXPECT_EQ(e.kids[1].kind, Effect::Kind::Delete);
  const Effect& fa = e.kids[2];
  ASSERT_EQ(fa.kind, Effect::Kind::Forall);
  EXPECT_EQ(fa.vars[0].name, "?p");
  ASSERT_EQ(fa.kids[0].kind, Effect::Kind::When);
  ASSERT_EQ(fa.kids[0].cond.size(), 1u);
  EXPECT_EQ(fa.kids[0].cond[0].predicate, "in");
  EXPECT_EQ(fa.kids[0].kids[0].kids.size(), 2u);
  // A single-atom effect is not wrapped in (and ...).
  EXPECT_EQ(d.value->actions[1].effect.kind, Effect::Kind::Add);
  EXPECT_EQ(d.value->actions[2].effect.kind, Effect::Kind::Delete);
}

TEST(ParserLanguage, NumericShapes) {
  auto d = pddl::parse_domain_file(data_path("fuel/domain.pddl"));
  ASSERT_TRUE(d.ok()) << d.error.str();
  ASSERT_EQ(d.value->functions.size(), 4u);
  EXPECT_EQ(d.value->functions[2].name, "distance");
  EXPECT_EQ(d.value->functions[2].params.size(), 2u);
  const pddl::Action& drive = d.value->actions[0];
  const Condition& cmp = drive.precondition.kids[2];
  ASSERT_EQ(cmp.kind, Condition::Kind::Compare);
  EXPECT_EQ(cmp.cmp, pddl::CompareOp::Ge);
  ASSERT_EQ(cmp.exprs.size(), 2u);
  EXPECT_EQ(cmp.exprs[0].kind, NumExpr::Kind::Fluent);
  EXPECT_EQ(cmp.exprs[0].function, "fuel");
  EXPECT_EQ(cmp.exprs[1].function, "distance");
  const Effect& dec = drive.effect.kids[2];
  ASSERT_EQ(dec.kind, Effect::Kind::Numeric);
  EXPECT_EQ(dec.op, pddl::AssignOp::Decrease);
  EXPECT_EQ(drive.effect.kids[3].op, pddl::AssignOp::Increase);
  EXPECT_EQ(d.value->actions[1].effect.op, pddl::AssignOp::Assign);

  auto p = pddl::parse_problem_file(data_path("fuel/p01.pddl"), *d.value);
  ASSERT_TRUE(p.ok()) << p.error.str();
  EXPECT_EQ(p.value->numeric_init.size(), 9u);
  EXPECT_EQ(p.value->numeric_init[0].function, "fuel");
  EXPECT_EQ(p.value->numeric_init[0].args, std::vector<std::string>{"t1"});
  EXPECT_DOUBLE_EQ(p.value->numeric_init[0].value, 5);
  EXPECT_EQ(p.value->metric.sense, pddl::Metric::Sense::Minimize);
  EXPECT_EQ(p.value->metric.expr.kind, NumExpr::Kind::Fluent);
  EXPECT_EQ(p.value->metric.expr.function, "fuel-used");
}

TEST(ParserLanguage, ScaleAndNumericGoal) {
  auto d = pddl::parse_domain_file(data_path("bank/domain.pddl"));
  ASSERT_TRUE(d.ok()) << d.error.str();
  EXPECT_EQ(d.value->actions[1].effect.op, pddl::AssignOp::ScaleUp);
  EXPECT_EQ(d.value->actions[2].effect.op, pddl::AssignOp::ScaleDown);
  EXPECT_EQ(d.value->actions[0].precondition.kind, Condition::Kind::True);
  auto p = pddl::parse_problem_file(data_path("bank/p01.pddl"), *d.value);
  ASSERT_TRUE(p.ok()) << p.error.str();
  EXPECT_EQ(p.value->goal.kind, Condition::Kind::Compare);
  EXPECT_EQ(p.value->metric.sense, pddl::Metric::Sense::None);
  EXPECT_TRUE(p.value->objects.empty());
}

TEST(ParserLanguage, ArithmeticAndTotalTime) {
  auto d = pddl::parse_domain_text(R"((define (domain arith)
  (:requirements :numeric-fluents)
  (:predicates (p))
  (:functions (x) (y))
  (:action a :parameters ()
    :precondition (< (+ (x) (* 2 (y)) 1) (- (/ (x) 4)))
    :effect (increase (x) (- (y) 0.5))))
)",
                                   "arith.pddl");
  ASSERT_TRUE(d.ok()) << d.error.str();
  const Condition& c = d.value->actions[0].precondition;
  ASSERT_EQ(c.kind, Condition::Kind::Compare);
  EXPECT_EQ(c.cmp, pddl::CompareOp::Lt);
  // n-ary + folds left: (+ (+ x (* 2 y)) 1)
  ASSERT_EQ(c.exprs[0].kind, NumExpr::Kind::Add);
  EXPECT_EQ(c.exprs[0].kids[0].kind, NumExpr::Kind::Add);
  EXPECT_EQ(c.exprs[0].kids[0].kids[1].kind, NumExpr::Kind::Mul);
  EXPECT_DOUBLE_EQ(c.exprs[0].kids[1].value, 1);
  ASSERT_EQ(c.exprs[1].kind, NumExpr::Kind::Neg);
  EXPECT_EQ(c.exprs[1].kids[0].kind, NumExpr::Kind::Div);
  EXPECT_DOUBLE_EQ(d.value->actions[0].effect.exprs[1].kids[1].value, 0.5);
  auto p = pddl::parse_problem_text(
      "(define (problem q) (:domain arith) (:init (= (x) 1) (= (y) -2.5)) (:goal (p))\n"
      " (:metric minimize (+ (total-time) (* 3 (x)))))",
      "q.pddl", *d.value);
  ASSERT_TRUE(p.ok()) << p.error.str();
  EXPECT_DOUBLE_EQ(p.value->numeric_init[1].value, -2.5);
  EXPECT_EQ(p.value->metric.expr.kids[0].kind, NumExpr::Kind::TotalTime);
}

TEST(ParserLanguage, ActionCostsDeclaration) {
  auto d = pddl::parse_domain_file(data_path("roads/domain.pddl"));
  ASSERT_TRUE(d.ok()) << d.error.str();
  ASSERT_EQ(d.value->functions.size(), 2u);
  EXPECT_EQ(d.value->functions[1].name, "total-cost");
  EXPECT_NE(std::find(d.value->requirements.begin(), d.value->requirements.end(), ":action-costs"),
            d.value->requirements.end());
}

TEST(ParserLanguage, NegativeInitialFactsAreIgnored) {
  auto d = pddl::parse_domain_text(kTinyDomain, "tiny.pddl");
  ASSERT_TRUE(d.ok()) << d.error.str();
  auto p = pddl::parse_problem_text(
      "(define (problem y) (:domain tiny) (:init (p) (not (q))) (:goal (q)))", "p.pddl", *d.value);
  ASSERT_TRUE(p.ok()) << p.error.str();
  ASSERT_EQ(p.value->init.size(), 1u);
  EXPECT_EQ(p.value->init[0].predicate, "p");
}

TEST(ParserLanguage, QuestionMarkInsideANameStartsAVariable) {
  // `(at?x)` as FF and VAL read it: (at ?x).
  auto d = pddl::parse_domain_text(
      "(define (domain q) (:predicates (at ?x) (done))\n"
      " (:action a :parameters (?x) :precondition (at?x) :effect (done)))",
      "q.pddl");
  ASSERT_TRUE(d.ok()) << d.error.str();
  const Condition& c = d.value->actions[0].precondition;
  ASSERT_EQ(c.kind, Condition::Kind::Atom);
  ASSERT_EQ(c.args.size(), 1u);
  EXPECT_EQ(c.args[0].name, "?x");
  EXPECT_TRUE(c.args[0].is_var);
}

TEST(ParserLanguage, SectionsInAnyOrder) {
  auto d = pddl::parse_domain_text(
      "(define (domain order)\n"
      " (:action a :parameters (?x - t) :precondition (p ?x) :effect (not (p ?x)))\n"
      " (:predicates (p ?x - t))\n"
      " (:types t))",
      "o.pddl");
  ASSERT_TRUE(d.ok()) << d.error.str();
  EXPECT_EQ(d.value->actions[0].params[0].types, std::vector<std::string>{"t"});
}

TEST(ParserLanguage, AllSupportedRequirementsAreAccepted) {
  auto d = pddl::parse_domain_text(
      "(define (domain reqs) (:requirements :strips :typing :negative-preconditions\n"
      "  :disjunctive-preconditions :equality :existential-preconditions\n"
      "  :universal-preconditions :quantified-preconditions :conditional-effects :adl\n"
      "  :numeric-fluents :fluents :action-costs) (:predicates (p)))",
      "r.pddl");
  ASSERT_TRUE(d.ok()) << d.error.str();
  EXPECT_EQ(d.value->requirements.size(), 13u);
}

TEST(ParserLanguage, EveryTestDomainAndProblemParses) {
  const char* files[][2] = {
      {"gripper/domain.pddl", "gripper/p01.pddl"},
      {"gripper/domain.pddl", "gripper/p02.pddl"},
      {"gripper/domain.pddl", "gripper/unreachable.pddl"},
      {"gripper/domain.pddl", "gripper/at-goal.pddl"},
      {"briefcase/domain.pddl", "briefcase/p01.pddl"},
      {"lights/domain.pddl", "lights/p01.pddl"},
      {"doors/domain.pddl", "doors/p01.pddl"},
      {"doors/domain.pddl", "doors/p02.pddl"},
      {"fuel/domain.pddl", "fuel/p01.pddl"},
      {"fuel/domain.pddl", "fuel/p02.pddl"},
      {"bank/domain.pddl", "bank/p01.pddl"},
      {"roads/domain.pddl", "roads/p01.pddl"},
      {"blocks/domain.pddl", "blocks/p01.pddl"},
      {"amphibian/domain.pddl", "amphibian/p01.pddl"},
      {"trap/domain.pddl", "trap/p03.pddl"},
      {"trap/domain.pddl", "trap/p22.pddl"},
  };
  for (const auto& f : files) {
    auto d = pddl::parse_domain_file(data_path(f[0]));
    ASSERT_TRUE(d.ok()) << d.error.str();
    EXPECT_EQ(d.value->file, data_path(f[0]));
    auto p = pddl::parse_problem_file(data_path(f[1]), *d.value);
    EXPECT_TRUE(p.ok()) << p.error.str();
  }
}

}  // namespace
}  // namespace asymov::test
