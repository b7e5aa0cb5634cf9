// Regression over the shared IPC suite (../shared/benchmarks/pddl/MANIFEST.tsv, relative to
// the project root): every instance parses, grounds, is solved by the default search and
// its plan validates; instances with a known optimum of at most 14 are solved optimally by
// A* with h_max, and those with one of at most 20 (and a few named larger ones) by A* with
// LM-cut. Each instance test writes its plan cost to ASYMOV_SUITE_RESULTS_DIR, and SuiteTally
// sums them against the manifest's reference costs (ctest runs it last).
//
// The manifest is tab-separated with '#' comment lines: domain_dir, domain_file,
// problem_file, features_used, optimal_cost (may be empty), reference_cost (may be empty).
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "common/budget.hpp"
#include "pddl/parser.hpp"
#include "symbolic/search.hpp"
#include "symbolic/validate.hpp"
#include "task/grounder.hpp"

#ifndef ASYMOV_SOURCE_DIR
#error "ASYMOV_SOURCE_DIR (the project root) must be defined by the build"
#endif
#ifndef ASYMOV_SUITE_RESULTS_DIR
#error "ASYMOV_SUITE_RESULTS_DIR must be defined by the build"
#endif

namespace asymov::test {
namespace {

namespace fs = std::filesystem;

/// Largest optimal cost for which A* with h_max is asked to prove the optimum.
constexpr double kMaxOptimalForAstar = 14;
/// The same for A* with LM-cut (each within a few seconds; h_max does not prove satellite p05's
/// 15 in a minute, LM-cut proves satellite p06's 20 in about 6 s on a loaded 2-core machine).
constexpr double kMaxOptimalForLmCut = 20;
/// Work (Budget::check units: one per open-list pop, summed over a run's phases) each search
/// may use. Counted, never timed, so a test's outcome does not depend on the machine's speed
/// or load; hitting the limit fails the test with "step-limit". The largest runs of the suite
/// use 198 002 (default search, depots-numeric instance-6) and 461 437 (A* with h_max,
/// zenotravel p08); the limits leave a margin of 20 or more over them (each test prints its
/// "[ work ]"), and ctest's TIMEOUT (tests/CMakeLists.txt) is the only wall-clock guard,
/// against hangs.
constexpr std::uint64_t kDefaultSearchWork = 5'000'000;
constexpr std::uint64_t kOptimalSearchWork = 10'000'000;
/// Larger optima A* with LM-cut proves within seconds all the same: gripper's with orbit search
/// over its interchangeable balls and grippers (tens of milliseconds), satellite p07's 21 in
/// about 4 s of CPU. driverlog p08's 22 takes about 18 s: it is in the benchmark
/// (asymov_bench_pddl --optimal), not here.
const char* const kAlsoProvedByLmCut[] = {"gripper_prob05", "gripper_prob06",
                                          "satellite_p07_pfile7"};

const std::string& suite_dir() {
  static const std::string d = std::string(ASYMOV_SOURCE_DIR) + "/../shared/benchmarks/pddl";
  return d;
}
std::string manifest_path() {
  return suite_dir() + "/MANIFEST.tsv";
}

std::string skip_message() {
  return "SKIPPED: ../shared/benchmarks not found (looked for " + manifest_path() +
         "); the IPC regression suite did not run";
}

struct Instance {
  std::string dir, domain, problem, features;
  std::optional<double> optimal, reference;
  int line = 0;
  std::string name;  ///< dir_problem, as a test name
};

std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t tab = line.find('\t', start);
    out.push_back(line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
    if (tab == std::string::npos) break;
    start = tab + 1;
  }
  return out;
}

std::optional<double> number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  std::size_t used = 0;
  const double v = std::stod(s, &used);
  if (used != s.size()) throw std::runtime_error("not a number: '" + s + "'");
  return v;
}

std::string test_name(const std::string& dir, const std::string& problem) {
  std::string stem = problem;
  if (stem.size() > 5 && stem.compare(stem.size() - 5, 5, ".pddl") == 0)
    stem.resize(stem.size() - 5);
  std::string n;
  for (char c : dir + "_" + stem) n += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return n;
}

/// The instances of the manifest; empty when it is absent. Malformed lines throw.
std::vector<Instance> read_manifest() {
  std::vector<Instance> out;
  std::ifstream in(manifest_path());
  if (!in) return out;
  std::string line;
  std::map<std::string, int> names;
  for (int no = 1; std::getline(in, line); ++no) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f = split_tabs(line);
    if (f.size() < 3 || f.size() > 6) {
      throw std::runtime_error(manifest_path() + ":" + std::to_string(no) +
                               ": expected 3 to 6 "
                               "tab-separated fields, got " +
                               std::to_string(f.size()));
    }
    f.resize(6);
    Instance i;
    i.dir = f[0];
    i.domain = f[1];
    i.problem = f[2];
    i.features = f[3];
    i.optimal = number(f[4]);
    i.reference = number(f[5]);
    i.line = no;
    i.name = test_name(i.dir, i.problem);
    if (int k = ++names[i.name]; k > 1) i.name += "_" + std::to_string(k);
    out.push_back(std::move(i));
  }
  return out;
}

const std::vector<Instance>& instances() {
  static const std::vector<Instance> all = read_manifest();
  return all;
}

std::vector<Instance> small_optimal_instances(double max_optimal = kMaxOptimalForAstar) {
  std::vector<Instance> out;
  for (const auto& i : instances()) {
    if (i.optimal && *i.optimal <= max_optimal) out.push_back(i);
  }
  return out;
}

/// The instances A* with LM-cut is asked to prove: optima up to kMaxOptimalForLmCut and the
/// named larger ones.
std::vector<Instance> lmcut_optimal_instances() {
  std::vector<Instance> out;
  for (const auto& i : instances()) {
    if (!i.optimal) continue;
    bool named = false;
    for (const char* n : kAlsoProvedByLmCut) named = named || i.name == n;
    if (*i.optimal <= kMaxOptimalForLmCut || named) out.push_back(i);
  }
  return out;
}

std::string result_path(const Instance& i) {
  return std::string(ASYMOV_SUITE_RESULTS_DIR) + "/" + i.name + ".tsv";
}

/// Everything one instance needs, kept alive together (Transitions refer to the task).
struct Solved {
  pddl::Domain domain;
  pddl::Problem problem;
  task::GroundTask task;
};

std::unique_ptr<Solved> load(const Instance& i) {
  const std::string base = suite_dir() + "/" + i.dir + "/";
  auto d = pddl::parse_domain_file(base + i.domain);
  if (!d.ok()) {
    ADD_FAILURE() << "domain does not parse: " << d.error.str();
    return nullptr;
  }
  auto p = pddl::parse_problem_file(base + i.problem, *d.value);
  if (!p.ok()) {
    ADD_FAILURE() << "problem does not parse: " << p.error.str();
    return nullptr;
  }
  auto g = task::ground(*d.value, *p.value);
  if (!g.ok()) {
    ADD_FAILURE() << "task does not ground: " << g.error.str();
    return nullptr;
  }
  auto s = std::make_unique<Solved>();
  s->domain = std::move(*d.value);
  s->problem = std::move(*p.value);
  s->task = std::move(*g.task);
  return s;
}

/// Validates the plan (goal operators dropped, steps parsed from operator names, as the CLI
/// does) and returns its metric (or length); adds a failure when it is invalid.
std::optional<double> validate(const Solved& s, const std::vector<int>& plan) {
  std::vector<symbolic::PlanStep> steps;
  for (int o : plan) {
    const task::Operator& op = s.task.ops[static_cast<std::size_t>(o)];
    if (op.is_goal_op) continue;
    auto parsed = symbolic::parse_plan_text(op.name, "<plan>");
    if (!parsed.steps || parsed.steps->size() != 1) {
      ADD_FAILURE() << "operator name is not a plan step: " << op.name;
      return std::nullopt;
    }
    steps.push_back((*parsed.steps)[0]);
  }
  const symbolic::Validation v = symbolic::validate_plan(s.domain, s.problem, steps, "<plan>");
  if (!v.valid) {
    ADD_FAILURE() << "plan does not validate: " << v.message << v.error.str();
    return std::nullopt;
  }
  return v.has_metric ? v.metric : static_cast<double>(steps.size());
}

std::string str(const std::optional<double>& v) {
  if (!v) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", *v);
  return buf;
}

std::string describe(const Instance& i) {
  return "MANIFEST.tsv:" + std::to_string(i.line) + ": " + i.dir + "/" + i.problem + " [" +
         i.features + "]";
}

// ------------------------------------------------------------------------- the suite

TEST(SuiteManifest, Present) {
  if (instances().empty()) GTEST_SKIP() << skip_message();
  for (const auto& i : instances()) {
    EXPECT_TRUE(fs::exists(suite_dir() + "/" + i.dir + "/" + i.domain)) << describe(i);
    EXPECT_TRUE(fs::exists(suite_dir() + "/" + i.dir + "/" + i.problem)) << describe(i);
    if (i.optimal && i.reference) {
      EXPECT_LE(*i.optimal, *i.reference) << describe(i);
    }
  }
  std::printf("[ suite    ] %zu instances, %zu with an optimum <= %g, %zu proved by LM-cut\n",
              instances().size(), small_optimal_instances().size(), kMaxOptimalForAstar,
              lmcut_optimal_instances().size());
}

class SuiteInstance : public ::testing::TestWithParam<Instance> {};

TEST_P(SuiteInstance, SolvedAndValid) {
  const Instance& inst = GetParam();
  SCOPED_TRACE(describe(inst));
  std::error_code ec;
  fs::create_directories(ASYMOV_SUITE_RESULTS_DIR, ec);
  fs::remove(result_path(inst), ec);  // a failure must not leave an old result behind

  auto s = load(inst);
  ASSERT_TRUE(s);
  symbolic::Transitions tr(s->task);
  symbolic::Searcher searcher(tr);
  Budget budget;
  budget.set_work_limit(kDefaultSearchWork);
  const symbolic::SearchResult res = searcher.solve(symbolic::SearchOptions{}, budget);
  std::printf("[ work     ] %s: %llu of %llu\n", inst.name.c_str(),
              static_cast<unsigned long long>(budget.work()),
              static_cast<unsigned long long>(kDefaultSearchWork));
  ASSERT_EQ(res.status, symbolic::SearchStatus::Solved)
      << "not solved: " << symbolic::to_string(res.status) << " after " << budget.work()
      << " work units";
  const std::optional<double> cost = validate(*s, res.plan);
  ASSERT_TRUE(cost.has_value());
  if (s->task.metric_description == "metric" ||
      s->problem.metric.sense == pddl::Metric::Sense::None) {
    EXPECT_NEAR(res.cost, *cost, 1e-6) << "the search's cost differs from the validated one";
  }
  if (inst.optimal) {
    EXPECT_GE(*cost, *inst.optimal - 1e-6) << "a plan cheaper than the proven optimum";
  }
  std::ofstream out(result_path(inst));
  out << inst.name << '\t' << *cost << '\n';
  std::printf("[ cost     ] %s: %g (reference %s, optimal %s)\n", inst.name.c_str(), *cost,
              str(inst.reference).c_str(), str(inst.optimal).c_str());
}

/// A* with heuristic `h` reaches the instance's listed optimum and the plan validates at
/// that cost; an admissible heuristic's initial estimate stays at or under it.
void expect_optimum(const Instance& inst, symbolic::HeuristicKind h) {
  SCOPED_TRACE(describe(inst));
  auto s = load(inst);
  ASSERT_TRUE(s);
  symbolic::Transitions tr(s->task);
  symbolic::Searcher searcher(tr);
  symbolic::SearchOptions opt;
  opt.algorithm = symbolic::Algorithm::Astar;
  opt.heuristic = h;
  Budget budget;
  budget.set_work_limit(kOptimalSearchWork);
  const symbolic::SearchResult res = searcher.solve(opt, budget);
  std::printf("[ work     ] %s (%s): %llu of %llu\n", inst.name.c_str(), symbolic::to_string(h),
              static_cast<unsigned long long>(budget.work()),
              static_cast<unsigned long long>(kOptimalSearchWork));
  ASSERT_EQ(res.status, symbolic::SearchStatus::Solved)
      << "not solved: " << symbolic::to_string(res.status) << " after " << budget.work()
      << " work units";
  EXPECT_DOUBLE_EQ(res.cost, *inst.optimal);
  if (h == symbolic::HeuristicKind::LmCut) {
    EXPECT_LE(res.stats.initial_h, *inst.optimal + 1e-9) << "LM-cut above the optimum";
  }
  const std::optional<double> cost = validate(*s, res.plan);
  ASSERT_TRUE(cost.has_value());
  EXPECT_DOUBLE_EQ(*cost, *inst.optimal);
}

class SuiteOptimal : public ::testing::TestWithParam<Instance> {};

TEST_P(SuiteOptimal, AstarMaxFindsTheOptimum) {
  expect_optimum(GetParam(), symbolic::HeuristicKind::Max);
}

class SuiteOptimalLmCut : public ::testing::TestWithParam<Instance> {};

TEST_P(SuiteOptimalLmCut, AstarLmCutFindsTheOptimum) {
  expect_optimum(GetParam(), symbolic::HeuristicKind::LmCut);
}

std::string instance_name(const ::testing::TestParamInfo<Instance>& p) {
  return p.param.name;
}

GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(SuiteInstance);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(SuiteOptimal);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(SuiteOptimalLmCut);
INSTANTIATE_TEST_SUITE_P(Ipc, SuiteInstance, ::testing::ValuesIn(instances()), instance_name);
INSTANTIATE_TEST_SUITE_P(Ipc, SuiteOptimal, ::testing::ValuesIn(small_optimal_instances()),
                         instance_name);
INSTANTIATE_TEST_SUITE_P(Ipc, SuiteOptimalLmCut, ::testing::ValuesIn(lmcut_optimal_instances()),
                         instance_name);

// ------------------------------------------------------------------ the portfolio

// depot p19: the default search's lookahead probe runs out (the relaxed plans put crates down
// on the wrong stacks); what follows is the search with FF's helpful actions from scratch, so
// the first plan is that search's alone. The search preferring the relaxed plan's applicable
// operators, which used to follow the probe, finds another plan there (10 549 expansions
// against 1 258).
/// One instance of the suite, loaded, with a Searcher whose solve() runs under the suite's
/// work limit and expects a plan; nullopt where the suite does not have it.
struct SuiteSearch {
  std::unique_ptr<Solved> s;
  std::unique_ptr<symbolic::Transitions> tr;
  std::unique_ptr<symbolic::Searcher> searcher;
  symbolic::SearchResult solve(const symbolic::SearchOptions& opt) {
    Budget b;
    b.set_work_limit(kDefaultSearchWork);
    symbolic::SearchResult r = searcher->solve(opt, b);
    EXPECT_EQ(r.status, symbolic::SearchStatus::Solved);
    return r;
  }
};
std::optional<SuiteSearch> suite_search(const std::string& dir, const std::string& problem) {
  for (const auto& i : instances()) {
    if (i.dir != dir || i.problem != problem) continue;
    SuiteSearch out;
    out.s = load(i);
    if (!out.s) {
      ADD_FAILURE() << "cannot load " << dir << "/" << problem;
      return std::nullopt;
    }
    out.tr = std::make_unique<symbolic::Transitions>(out.s->task);
    out.searcher = std::make_unique<symbolic::Searcher>(*out.tr);
    return out;
  }
  return std::nullopt;
}

TEST(SuiteProbe, OutOfBudgetGoesToTheHelpfulActionsSearch) {
  auto t = suite_search("depot", "p19.pddl");
  if (!t) GTEST_SKIP() << skip_message();
  symbolic::SearchOptions opt;
  opt.improve = false;
  opt.race = false;  // the portfolio alone
  const symbolic::SearchResult probed = t->solve(opt);
  EXPECT_GT(probed.stats.lookaheads, 0u);
  opt.helpful_achievers = true;
  const symbolic::SearchResult helpful = t->solve(opt);
  EXPECT_EQ(probed.plan, helpful.plan);
  EXPECT_GT(probed.stats.expanded, helpful.stats.expanded);
  EXPECT_TRUE(validate(*t->s, probed.plan).has_value());
}

// depot p06: the default portfolio walks one plateau for some 16 000 expansions (22 013 to its
// first plan); with the first achiever's supporter ties it finds one in under half as many.
// The race keeps that plan (started after the first's race_after expansions, it still gets
// there first), with one thread as with two.
TEST(SuiteRace, DepotP06TakesTheFirstAchieverTiesPlan) {
  auto t = suite_search("depot", "p06.pddl");
  if (!t) GTEST_SKIP() << skip_message();
  symbolic::SearchOptions opt;
  opt.improve = false;
  opt.race = false;
  const symbolic::SearchResult first = t->solve(opt);
  opt.supporter_ties = symbolic::SearchOptions::Ties::First;
  const symbolic::SearchResult second = t->solve(opt);
  EXPECT_LT(2 * second.stats.expanded, first.stats.expanded);
  opt.supporter_ties = symbolic::SearchOptions::Ties::Auto;
  opt.race = true;
  for (int threads : {2, 1}) {
    SCOPED_TRACE(threads);
    opt.threads = threads;
    const symbolic::SearchResult raced = t->solve(opt);
    EXPECT_TRUE(raced.stats.race_second_won);
    EXPECT_EQ(raced.stats.race_expansions, second.stats.expanded);
    EXPECT_EQ(raced.plan, second.plan);
    EXPECT_TRUE(validate(*t->s, raced.plan).has_value());
  }
}

// ----------------------------------------------------------------------------- tally

TEST(SuiteTally, CostsVersusReference) {
  if (instances().empty()) GTEST_SKIP() << skip_message();
  double ours = 0, reference = 0;
  int compared = 0, better = 0, worse = 0, missing = 0;
  std::map<std::string, std::pair<double, double>> by_domain;
  for (const auto& i : instances()) {
    std::ifstream in(result_path(i));
    std::string name;
    double cost = 0;
    if (!(in >> name >> cost)) {
      ++missing;
      continue;
    }
    if (!i.reference) continue;
    ++compared;
    ours += cost;
    reference += *i.reference;
    better += cost < *i.reference - 1e-9 ? 1 : 0;
    worse += cost > *i.reference + 1e-9 ? 1 : 0;
    by_domain[i.dir].first += cost;
    by_domain[i.dir].second += *i.reference;
  }
  if (compared == 0 && missing > 0) {
    GTEST_SKIP() << "no results in " << ASYMOV_SUITE_RESULTS_DIR
                 << ": run the suite instance tests first (ctest -L suite does)";
  }
  std::printf("[ tally    ] %-26s %10s %10s\n", "domain", "ours", "reference");
  for (const auto& [dom, c] : by_domain) {
    std::printf("[ tally    ] %-26s %10g %10g\n", dom.c_str(), c.first, c.second);
  }
  std::printf(
      "[ tally    ] %-26s %10g %10g  (%d instances with both; %d cheaper, %d dearer than "
      "the reference; %d without a result)\n",
      "total", ours, reference, compared, better, worse, missing);
  RecordProperty("our_cost_sum", std::to_string(ours));
  RecordProperty("reference_cost_sum", std::to_string(reference));
  RecordProperty("instances_compared", compared);
  RecordProperty("instances_without_result", missing);
}

}  // namespace
}  // namespace asymov::test
