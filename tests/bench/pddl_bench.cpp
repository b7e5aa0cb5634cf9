// The PDDL benchmark: every instance of the shared suite (MANIFEST.tsv), each in a child
// process so peak resident memory is per instance. Prints parse / ground / search times,
// expansions, h_FF evaluations per second, plan cost next to the manifest's costs, RSS, and
// the process's CPU time (user + system: on a shared machine, steadier than wall time).
//
//   asymov_bench_pddl [--suite DIR] [--filter SUBSTRING] [--timeout S] [--optimal]
//                     [--no-symmetry] [--details] [--no-landmarks] [--reasonable-orders]
//                     [--no-landmark-preferred]
//                     [--no-improve] [--no-type-exploration] [--no-novelty]
//                     [--no-lookahead] [--helpful-achievers]
//                     [--first-expansions N] [--improve-max N] [--improve-work W]
//                     [--supporter-ties first|last] [--cost-guidance] [--no-race]
//                     [--threads N] [--race-after N]
//
// --details adds a line per instance: the first plan's cost and time, evaluations, generated
// and registered states, lookahead states, improvement phases, the initial heuristic value.
// --cost-guidance: the first search's h_FF counts cost + 1 per action on tasks with action
// costs, as before SearchOptions::unit_cost_guidance.
// The last sixteen change the default configuration (symbolic::SearchOptions), for comparisons.
// The default search races two configurations on two threads (SearchOptions::race): total_s
// is the wall time, cpu_s both threads' CPU; --threads 1 runs them one after the other.
//
// --optimal runs A* with LM-cut (orbit search over object symmetries unless --no-symmetry)
// on the instances with a listed optimum instead of the default configuration; the cost
// column is then marked '!' where it differs from the optimum.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "pddl/parser.hpp"
#include "symbolic/search.hpp"
#include "task/grounder.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct Entry {
  std::string dir, domain, problem, features, optimal, reference;
};

std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == '\t') {
      out.emplace_back();
    } else if (c != '\r') {
      out.back().push_back(c);
    }
  }
  return out;
}

/// What a child reports to the parent for the totals line.
struct Totals {
  double cost = 0, reference = 0, total_s = 0, cpu_s = 0;
  int compared = 0;
};

struct Config {
  bool optimal = false;
  bool symmetry = true;
  bool details = false;  ///< a second line per instance: first plan, evaluations, phases
  asymov::symbolic::SearchOptions opt;  // the default configuration, with the flags' changes
};

int run_one(const std::string& suite, const Entry& e, double timeout, const Config& cfg,
            int report_fd) {
  using namespace asymov;
  const auto t0 = Clock::now();
  auto d = pddl::parse_domain_file(suite + "/" + e.dir + "/" + e.domain);
  if (!d.ok()) {
    std::printf("%-24s %-24s PARSE ERROR %s\n", e.dir.c_str(), e.problem.c_str(),
                d.error.str().c_str());
    return 1;
  }
  auto p = pddl::parse_problem_file(suite + "/" + e.dir + "/" + e.problem, *d.value);
  if (!p.ok()) {
    std::printf("%-24s %-24s PARSE ERROR %s\n", e.dir.c_str(), e.problem.c_str(),
                p.error.str().c_str());
    return 1;
  }
  const double tp = since(t0);
  const auto t1 = Clock::now();
  auto g = task::ground(*d.value, *p.value);
  if (!g.ok()) {
    std::printf("%-24s %-24s GROUND ERROR %s\n", e.dir.c_str(), e.problem.c_str(),
                g.error.str().c_str());
    return 1;
  }
  const double tg = since(t1);
  symbolic::Transitions tr(*g.task);
  symbolic::Searcher s(tr);
  Budget budget;
  budget.set_timeout(timeout);
  const auto t2 = Clock::now();
  symbolic::SearchOptions opt = cfg.opt;
  if (cfg.optimal) {
    opt.algorithm = symbolic::Algorithm::Astar;
    opt.heuristic = symbolic::HeuristicKind::LmCut;
    opt.symmetry = cfg.symmetry;
  }
  auto r = s.solve(opt, budget);
  const double ts = since(t2);
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  std::string cost = r.status == symbolic::SearchStatus::Solved
                         ? std::to_string(static_cast<long>(r.cost + 0.5))
                         : symbolic::to_string(r.status);
  if (cfg.optimal && r.status == symbolic::SearchStatus::Solved &&
      std::abs(r.cost - std::atof(e.optimal.c_str())) > 1e-6)
    cost += "!";
  const double cpu = static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
                     1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  std::printf("%-24s %-24s %8.4f %8.4f %8.4f %8.4f %9llu %10.0f %8s %6s %6s %8ld %8.3f\n",
              e.dir.c_str(), e.problem.c_str(), tp, tg, ts, since(t0),
              static_cast<unsigned long long>(r.stats.expanded),
              ts > 0 ? static_cast<double>(r.stats.evaluated) / ts : 0.0, cost.c_str(),
              e.reference.empty() ? "-" : e.reference.c_str(),
              e.optimal.empty() ? "-" : e.optimal.c_str(), u.ru_maxrss / 1024, cpu);
  if (cfg.details) {
    std::printf(
        "  first plan: cost %.0f at %.4f s; evaluated %llu, generated %llu, states %llu, "
        "lookaheads %llu, improvement phases %d, initial h %.0f, race %s\n",
        r.stats.first_plan_cost, r.stats.first_plan_seconds,
        static_cast<unsigned long long>(r.stats.evaluated),
        static_cast<unsigned long long>(r.stats.generated),
        static_cast<unsigned long long>(r.stats.states),
        static_cast<unsigned long long>(r.stats.lookaheads), r.stats.improvement_phases,
        r.stats.initial_h,
        !r.stats.raced            ? "none"
        : r.stats.race_second_won ? "won by the second"
                                  : "won by the first");
  }
  std::fflush(stdout);
  Totals t;
  t.total_s = since(t0);
  t.cpu_s = cpu;
  if (r.status == symbolic::SearchStatus::Solved && !e.reference.empty()) {
    t.cost = r.cost;
    t.reference = std::atof(e.reference.c_str());
    t.compared = 1;
  }
  if (write(report_fd, &t, sizeof t) != static_cast<ssize_t>(sizeof t)) return 3;
  return r.status == symbolic::SearchStatus::Solved ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string suite = std::string(ASYMOV_SOURCE_DIR) + "/../shared/benchmarks/pddl";
  std::string filter;
  double timeout = 60;
  Config cfg;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--suite" && i + 1 < argc)
      suite = argv[++i];
    else if (a == "--filter" && i + 1 < argc)
      filter = argv[++i];
    else if (a == "--timeout" && i + 1 < argc)
      timeout = std::atof(argv[++i]);
    else if (a == "--optimal")
      cfg.optimal = true;
    else if (a == "--no-symmetry")
      cfg.symmetry = false;
    else if (a == "--details")
      cfg.details = true;
    else if (a == "--no-landmarks")
      cfg.opt.landmarks = false;
    else if (a == "--reasonable-orders")
      cfg.opt.reasonable_orders = true;
    else if (a == "--cost-guidance")
      cfg.opt.unit_cost_guidance = false;
    else if (a == "--no-landmark-preferred")
      cfg.opt.landmark_preferred = false;
    else if (a == "--no-improve")
      cfg.opt.improve = false;
    else if (a == "--no-type-exploration")
      cfg.opt.type_exploration = false;
    else if (a == "--no-novelty")
      cfg.opt.novelty = false;
    else if (a == "--no-lookahead")
      cfg.opt.lookahead_probe = 0;
    else if (a == "--helpful-achievers")
      cfg.opt.helpful_achievers = true;
    else if (a == "--no-race")
      cfg.opt.race = false;
    else if (a == "--threads" && i + 1 < argc)
      cfg.opt.threads = std::atoi(argv[++i]);
    else if (a == "--race-after" && i + 1 < argc)
      cfg.opt.race_after = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--first-expansions" && i + 1 < argc)
      cfg.opt.first_expansions = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--improve-max" && i + 1 < argc)
      cfg.opt.improve_max = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--improve-work" && i + 1 < argc)
      cfg.opt.improve_work = std::atof(argv[++i]);
    else if (a == "--supporter-ties" && i + 1 < argc && std::string(argv[i + 1]) == "first")
      cfg.opt.supporter_ties = asymov::symbolic::SearchOptions::Ties::First, ++i;
    else if (a == "--supporter-ties" && i + 1 < argc && std::string(argv[i + 1]) == "last")
      cfg.opt.supporter_ties = asymov::symbolic::SearchOptions::Ties::Last, ++i;
    else {
      std::fprintf(
          stderr,
          "usage: %s [--suite DIR] [--filter SUBSTRING] [--timeout S] [--optimal] "
          "[--no-symmetry] [--details]\n"
          "       [--no-landmarks] [--reasonable-orders] [--no-landmark-preferred] [--no-improve] "
          "[--no-type-exploration] [--no-novelty] [--no-lookahead] [--helpful-achievers]\n"
          "       [--first-expansions N] [--improve-max N] [--improve-work W]\n"
          "       [--supporter-ties first|last] [--cost-guidance] [--no-race] [--threads N] "
          "[--race-after N]\n",
          argv[0]);
      return 35;
    }
  }
  std::ifstream in(suite + "/MANIFEST.tsv");
  if (!in) {
    std::fprintf(stderr,
                 "SKIPPED: %s/MANIFEST.tsv not found (the shared benchmark suite is absent)\n",
                 suite.c_str());
    return 0;
  }
  std::vector<Entry> entries;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    auto f = split_tabs(line);
    f.resize(6);
    if ((f[0] + "/" + f[2]).find(filter) == std::string::npos) continue;
    if (cfg.optimal && f[4].empty()) continue;
    entries.push_back({f[0], f[1], f[2], f[3], f[4], f[5]});
  }
  std::printf("%-24s %-24s %8s %8s %8s %8s %9s %10s %8s %6s %6s %8s %8s\n", "domain", "problem",
              "parse_s", "ground_s", "search_s", "total_s", "expanded", "evals/s", "cost", "ref",
              "opt", "rss_MB", "cpu_s");
  int solved = 0, failed = 0;
  Totals sum;
  for (const Entry& e : entries) {
    std::fflush(stdout);
    int fd[2];
    if (pipe(fd) != 0) {
      std::perror("pipe");
      return 40;
    }
    const pid_t pid = fork();
    if (pid == 0) {
      close(fd[0]);
      _exit(run_one(suite, e, timeout, cfg, fd[1]));
    }
    close(fd[1]);
    Totals t;
    if (read(fd[0], &t, sizeof t) == static_cast<ssize_t>(sizeof t)) {
      sum.cost += t.cost;
      sum.reference += t.reference;
      sum.total_s += t.total_s;
      sum.cpu_s += t.cpu_s;
      sum.compared += t.compared;
    }
    close(fd[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
      ++solved;
    else
      ++failed;
  }
  std::printf("solved %d of %zu instances (%d failed)\n", solved, entries.size(), failed);
  std::printf(
      "totals: total_s %.2f, cpu_s %.2f; cost %.0f against reference %.0f (%d instances "
      "with a reference)\n",
      sum.total_s, sum.cpu_s, sum.cost, sum.reference, sum.compared);
  return 0;
}
