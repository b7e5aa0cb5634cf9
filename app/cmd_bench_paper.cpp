// `asymov bench paper`: the paper's §6 table (seed §6) — problems 1 and 2 (and the Hanoi
// scenarios), 10 seeded runs per setting: the symbolic plan-length heuristic (the paper's "with
// heuristic"), no heuristic (h = 0, "without") and our hybrid heuristic, each with static
// roadmaps (the paper's table is "without learning") and with learning from empty roadmaps.
// Columns: mean steps, mean CPU time (`time_s`: search + post-processing), success rate, and
// which solution was found. The paper's own figures are printed beside ours.
//
// Beyond one machine: `--shard I/N` runs every N-th run (scenario x setting x seed, in order)
// and `--jsonl FILE` writes one JSON line per run; `asymov bench merge FILE...` reads the
// shards' lines back and prints the tables one unsharded run would (README "Benchmarks").
//
// Each run is made in a child process of its own (fork), so that no run starts from what the
// one before left (the heap of a long Hanoi P0bis run made the next one about a fifth slower),
// and each run's peak memory is its own. Where fork fails, the run is made in this process.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "bench_paper.hpp"
#include "common/atomic_write.hpp"
#include "common/budget.hpp"
#include "common/diagnostic.hpp"
#include "hybrid/planner.hpp"
#include "hybrid/problem.hpp"
#include "paths.hpp"

namespace asymov::app {

namespace {

constexpr const char* kSchema = "asymov-bench-paper/1";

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

struct Setting {
  const char* label;
  hybrid::Heuristic h;
  bool learning;
};
const Setting kSettings[] = {
    {"static, symbolic", hybrid::Heuristic::Symbolic, false},
    {"static, none", hybrid::Heuristic::None, false},
    {"static, hybrid", hybrid::Heuristic::Hybrid, false},
    {"learn, symbolic", hybrid::Heuristic::Symbolic, true},
    {"learn, none", hybrid::Heuristic::None, true},
    {"learn, hybrid", hybrid::Heuristic::Hybrid, true},
};

/// One run's outcome: a row of the JSON lines, and what the tables sum.
struct Record {
  std::string scenario, setting, status, solution;
  int seed = 0, steps = 0;
  double time_s = 0, cpu_s = 0;
  // The sweep it belongs to (so a merge can tell missing runs and mixed sweeps).
  int runs = 0, max_steps = 0;
  double timeout = 0;
  bool solved() const { return status == "solved"; }
};

nlohmann::json to_json(const Record& r, const std::string& host) {
  return {{"schema", kSchema},  {"scenario", r.scenario},   {"setting", r.setting},
          {"seed", r.seed},     {"status", r.status},       {"steps", r.steps},
          {"time_s", r.time_s}, {"cpu_s", r.cpu_s},         {"solution", r.solution},
          {"runs", r.runs},     {"max_steps", r.max_steps}, {"timeout_s", r.timeout},
          {"host", host}};
}

struct Cell {
  int runs = 0, solved = 0;
  double steps = 0, steps2 = 0, time = 0, cpu = 0;  // sums over the solved runs (steps2: squares)
  std::map<std::string, int> kinds;
  double mean_steps() const { return steps / std::max(1, solved); }
  /// The standard error of mean_steps() (sample deviation / sqrt(n)); -1 under two runs.
  double steps_se() const {
    if (solved < 2) return -1;
    const double n = solved, m = steps / n;
    return std::sqrt(std::max(0.0, (steps2 - n * m * m) / (n - 1)) / n);
  }
};

/// The tables of `records` (scenarios in first-seen order, settings in the table's order):
/// what run_bench_paper prints after its runs, and bench merge after reading the shards.
void print_tables(const std::vector<Record>& records) {
  std::vector<std::string> names;
  for (const Record& r : records)
    if (std::find(names.begin(), names.end(), r.scenario) == names.end())
      names.push_back(r.scenario);
  for (const std::string& name : names) {
    std::printf("\n%s\n", name.c_str());
    std::printf("  %-18s %9s %7s %9s %9s %8s  %s\n", "setting", "steps", "(se)", "time_s", "cpu_s",
                "solved", "solutions");
    std::map<std::string, Cell> cells;
    for (const Setting& st : kSettings) {
      Cell& c = cells[st.label];
      for (const Record& r : records) {
        if (r.scenario != name || r.setting != st.label) continue;
        ++c.runs;
        if (!r.solved()) continue;
        ++c.solved;
        c.steps += r.steps;
        c.steps2 += static_cast<double>(r.steps) * r.steps;
        c.time += r.time_s;
        c.cpu += r.cpu_s;
        ++c.kinds[r.solution];
      }
      if (c.runs == 0) continue;
      std::string kinds;
      for (const auto& [k, n] : c.kinds)
        kinds += (kinds.empty() ? "" : ", ") + k + " " + std::to_string(n);
      const double n = std::max(1, c.solved);
      char se[32] = "-";
      if (c.steps_se() >= 0) std::snprintf(se, sizeof se, "%.1f", c.steps_se());
      std::printf("  %-18s %9.1f %7s %9.3f %9.3f %5d/%-2d  %s\n", st.label, c.mean_steps(), se,
                  c.time / n, c.cpu / n, c.solved, c.runs, kinds.c_str());
    }
    // Whether the hybrid heuristic's mean differs from the symbolic one's by more than the
    // seeds' spread explains: with learning one run's steps vary by a standard deviation of
    // 55-130 (README), so ten seeds tell apart only large differences.
    auto versus = [&](const std::string& roadmaps) {
      const Cell &a = cells[roadmaps + ", hybrid"], &b = cells[roadmaps + ", symbolic"];
      if (a.steps_se() < 0 || b.steps_se() < 0) return;
      const double d = a.mean_steps() - b.mean_steps();
      const double se = std::hypot(a.steps_se(), b.steps_se());
      std::printf("  hybrid - symbolic (%s): %+.1f steps, standard error %.1f (%s)\n",
                  roadmaps.c_str(), d, se,
                  std::abs(d) < 2 * se ? "within two: the seeds do not tell them apart"
                  : d < 0              ? "hybrid fewer"
                                       : "symbolic fewer");
    };
    versus("static");
    versus("learn");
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
  std::fflush(stdout);
}

/// The fields of a JSON line (to_json's) into `r`; false when one is missing or of the wrong
/// type (`why` then says which).
bool record_from_json(const nlohmann::json& j, Record& r, std::string& why) {
  try {
    r.scenario = j.at("scenario").get<std::string>();
    r.setting = j.at("setting").get<std::string>();
    r.seed = j.at("seed").get<int>();
    r.status = j.at("status").get<std::string>();
    r.steps = j.at("steps").get<int>();
    r.time_s = j.at("time_s").get<double>();
    r.cpu_s = j.at("cpu_s").get<double>();
    r.solution = j.value("solution", std::string());
    r.runs = j.at("runs").get<int>();
    r.max_steps = j.at("max_steps").get<int>();
    r.timeout = j.at("timeout_s").get<double>();
  } catch (const nlohmann::json::exception& e) {
    why = e.what();
    return false;
  }
  return true;
}

/// A run's record before it runs: which run, and the sweep's limits.
Record record_of(const std::string& name, const Setting& st, int seed, const PaperArgs& a) {
  Record r;
  r.scenario = name;
  r.setting = st.label;
  r.seed = seed;
  r.runs = a.runs;
  r.max_steps = a.max_steps;
  r.timeout = a.timeout;
  return r;
}

/// One run of the sweep: a planner for `st` with `seed` on `p`, search and post-processing.
Record run_one(const hybrid::Problem& p, const std::string& name, const Setting& st, int seed,
               const PaperArgs& a) {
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
  planner.post_process();  // timed with the search (time_s); its result is not kept
  Record r = record_of(name, st, seed, a);
  r.status = hybrid::to_string(s);
  r.steps = planner.counters().steps;
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cpu_s = cpu_seconds() - c0;
  if (s == hybrid::Status::Solved) r.solution = solution_kind(name, planner.plan_actions());
  return r;
}

/// run_one() in a child process: its record comes back as a JSON line through a pipe, and
/// `peak_kb` gets the child's peak resident memory. A child that dies or says nothing gives a
/// record with status "crashed: signal N" or "crashed: exit N".
Record run_isolated(const hybrid::Problem& p, const std::string& name, const Setting& st, int seed,
                    const PaperArgs& a, long& peak_kb) {
  int fds[2];
  if (pipe(fds) != 0) return run_one(p, name, st, seed, a);
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    return run_one(p, name, st, seed, a);
  }
  if (pid == 0) {
    close(fds[0]);
    const std::string line = to_json(run_one(p, name, st, seed, a), "").dump() + "\n";
    std::size_t off = 0;
    while (off < line.size()) {
      const ssize_t n = write(fds[1], line.data() + off, line.size() - off);
      if (n <= 0) break;
      off += static_cast<std::size_t>(n);
    }
    close(fds[1]);
    _exit(off == line.size() ? 0 : 1);
  }
  close(fds[1]);
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  close(fds[0]);
  int status = 0;
  rusage ru{};
  while (wait4(pid, &status, 0, &ru) < 0 && errno == EINTR) {
  }
  peak_kb = std::max(peak_kb, ru.ru_maxrss);
  Record r;
  std::string why;
  const nlohmann::json j = nlohmann::json::parse(out, nullptr, false);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && j.is_object() && record_from_json(j, r, why))
    return r;
  r = record_of(name, st, seed, a);
  r.status = WIFSIGNALED(status) ? "crashed: signal " + std::to_string(WTERMSIG(status))
                                 : "crashed: exit " + std::to_string(WEXITSTATUS(status));
  return r;
}

std::string host_name() {
  char h[256] = "";
  if (gethostname(h, sizeof h - 1) != 0) return "?";
  return h;
}

}  // namespace

int run_bench_paper(const PaperArgs& a) {
  const std::string root = project_root();
  std::vector<std::string> names = a.scenarios;
  if (names.empty()) names = {"forklifts-blocked", "forklifts-door", "hanoi-p0", "hanoi-p0bis"};
  if (a.shards < 1 || a.shard < 1 || a.shard > a.shards) {
    std::fprintf(stderr, "--shard %d/%d: expected I/N with 1 <= I <= N\n", a.shard, a.shards);
    return static_cast<int>(ExitCode::Usage);
  }
  std::printf(
      "asymov bench paper: %d seeded runs per setting (seeds 1..%d), at most %d steps "
      "and %.0f s each; time_s = search + post-processing, wall seconds (cpu_s: their CPU "
      "seconds)\n",
      a.runs, a.runs, a.max_steps, a.timeout);
  if (a.shards > 1)
    std::printf("shard %d of %d: every %d-th run of the sweep; bench merge combines the shards\n",
                a.shard, a.shards, a.shards);
  const std::string host = host_name();
  std::vector<Record> records;
  std::string lines;
  std::string err;
  long run_peak_kb = 0;  // the largest child's (a run made in this process counts in its own)
  int index = 0;         // position in the whole sweep (scenario x setting x seed)
  for (const std::string& name : names) {
    const std::string file = name.find('/') != std::string::npos
                                 ? name
                                 : root + "/assets/scenarios/" + name + "/scenario.yaml";
    // Only the shard's runs are made, but every shard walks the same sweep.
    std::vector<std::pair<const Setting*, int>> mine;
    for (const Setting& st : kSettings) {
      if (!a.setting.empty() && a.setting != st.label) continue;
      for (int seed = 1; seed <= a.runs; ++seed, ++index)
        if (index % a.shards == a.shard - 1) mine.emplace_back(&st, seed);
    }
    if (mine.empty()) continue;
    auto loaded = hybrid::load_problem(file);
    if (auto* ds = std::get_if<std::vector<Diagnostic>>(&loaded)) {
      for (const auto& d : *ds) std::fprintf(stderr, "%s\n", d.str().c_str());
      return static_cast<int>(ExitCode::BadInput);
    }
    const hybrid::Problem& p = *std::get<std::unique_ptr<hybrid::Problem>>(loaded);
    for (const auto& [st, seed] : mine) {
      const Record r = run_isolated(p, name, *st, seed, a, run_peak_kb);
      std::fprintf(stderr, "  %s / %s / seed %d: %s, %d steps, %.3f s\n", name.c_str(), st->label,
                   seed, r.status.c_str(), r.steps, r.time_s);
      records.push_back(r);
      if (!a.jsonl.empty()) {
        // Rewritten whole after every run (atomically): a killed shard keeps what it finished.
        lines += to_json(r, host).dump() + "\n";
        if (!write_file_atomic(a.jsonl, lines, err)) {
          std::fprintf(stderr, "%s\n", err.c_str());
          return static_cast<int>(ExitCode::MissingFile);
        }
      }
    }
  }
  print_tables(records);
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  std::printf("\npeak resident memory of a run: %.1f MB (the benchmark process: %.1f MB)\n",
              static_cast<double>(std::max(run_peak_kb, ru.ru_maxrss)) / 1024.0,
              static_cast<double>(ru.ru_maxrss) / 1024.0);
  return 0;
}

int run_bench_merge(const std::vector<std::string>& files) {
  if (files.empty()) {
    std::fprintf(stderr,
                 "asymov bench merge: no files; expected the --jsonl files of the shards\n");
    return static_cast<int>(ExitCode::Usage);
  }
  std::vector<Record> records;
  std::map<std::tuple<std::string, std::string, int>, std::string> seen;  // run -> where
  std::set<std::tuple<int, int, double>> sweeps;
  std::set<std::string> hosts;
  for (const std::string& f : files) {
    std::ifstream in(f);
    if (!in) {
      std::fprintf(stderr, "%s: cannot open\n", f.c_str());
      return static_cast<int>(ExitCode::MissingFile);
    }
    std::string line;
    for (int no = 1; std::getline(in, line); ++no) {
      if (line.empty()) continue;
      const std::string at = f + ":" + std::to_string(no) + ": ";
      const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_discarded() || !j.is_object()) {
        std::fprintf(stderr, "%snot a JSON object; expected one run a line\n", at.c_str());
        return static_cast<int>(ExitCode::BadInput);
      }
      if (j.value("schema", std::string()) != kSchema) {
        std::fprintf(stderr, "%sschema '%s'; expected \"%s\"\n", at.c_str(),
                     j.value("schema", std::string()).c_str(), kSchema);
        return static_cast<int>(ExitCode::BadInput);
      }
      Record r;
      std::string why;
      if (!record_from_json(j, r, why)) {
        std::fprintf(stderr, "%sa field is missing or of the wrong type (%s)\n", at.c_str(),
                     why.c_str());
        return static_cast<int>(ExitCode::BadInput);
      }
      const auto key = std::make_tuple(r.scenario, r.setting, r.seed);
      if (auto it = seen.find(key); it != seen.end()) {
        std::fprintf(stderr,
                     "%s%s / %s / seed %d is also at %s; expected each run once (the same shard "
                     "given twice?)\n",
                     at.c_str(), r.scenario.c_str(), r.setting.c_str(), r.seed, it->second.c_str());
        return static_cast<int>(ExitCode::BadInput);
      }
      seen[key] = at.substr(0, at.size() - 2);
      sweeps.insert({r.runs, r.max_steps, r.timeout});
      hosts.insert(j.value("host", std::string("?")));
      records.push_back(std::move(r));
    }
  }
  if (records.empty()) {
    std::fprintf(stderr, "asymov bench merge: the files hold no runs\n");
    return static_cast<int>(ExitCode::BadInput);
  }
  const auto& [runs, max_steps, timeout] = *sweeps.begin();
  std::printf(
      "asymov bench merge: %zu runs from %zu files (%zu hosts); %d seeded runs per setting, at "
      "most %d steps and %.0f s each\n",
      records.size(), files.size(), hosts.size(), runs, max_steps, timeout);
  if (sweeps.size() > 1)
    std::printf(
        "warning: the files come from %zu sweeps with different --runs, --max-steps or "
        "--time-limit\n",
        sweeps.size());
  // Runs of the sweep no file holds (a shard missing or killed early).
  int missing = 0;
  std::set<std::pair<std::string, std::string>> cells;
  for (const Record& r : records) cells.insert({r.scenario, r.setting});
  for (const auto& [sc, st] : cells)
    for (int seed = 1; seed <= runs; ++seed)
      if (!seen.count({sc, st, seed})) ++missing;
  if (missing) std::printf("warning: %d runs of the sweep are in no file\n", missing);
  print_tables(records);
  return 0;
}

}  // namespace asymov::app
