// The PDDL reader on a large generated problem (README "Benchmarks", "Limits"): no 20 MB file
// is checked in, this writes one — N objects of type o, and for each (p oᵢ), (r oᵢ oᵢ₊₁) and
// (= (w oᵢ) i), with a comment every thousand lines and mixed case every hundred; with
// --one-fact only (p oᵢ) (a million objects in 20 MB) — sized to --mb, and measures, each in a
// child process of its own so peak resident memory is per measurement: parsing (domain +
// problem file), and with --ground parsing then grounding. Prints MB/s (file bytes over wall
// time), wall and CPU time and peak RSS.
//
//   asymov_bench_parse [--mb 20] [--one-fact] [--ground] [--operators] [--keep DIR]
//   asymov_bench_parse --digest DOMAIN PROBLEM
//
// The task is one step (`go` over the two objects of type t) unless --operators adds an
// action over the objects of type o (one ground operator per object). --keep DIR leaves
// DIR/domain.pddl and DIR/problem.pddl (e.g. for `asymov pddl-plan --stats` or perf).
// --digest grounds DOMAIN PROBLEM and prints a 64-bit digest of the whole ground task (every
// fact, operator, condition, effect and number, in order), to check that a change of the
// grounder leaves its output byte-identical.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "pddl/parser.hpp"
#include "task/grounder.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

long peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024;
}

std::string domain_text(bool operators) {
  std::string d =
      "(define (domain big) (:requirements :strips :typing :numeric-fluents)\n"
      "  (:types o t)\n"
      "  (:predicates (p ?x - o) (r ?x ?y - o) (q ?x - o) (at ?t - t) (g))\n"
      "  (:functions (w ?x - o))\n"
      "  (:action go :parameters (?t - t) :precondition (at ?t) :effect (g))\n";
  if (operators) d += "  (:action mark :parameters (?x - o) :precondition (p ?x) :effect (q ?x))\n";
  return d + ")\n";
}

/// Writes the problem in 1 MB pieces; returns the bytes written.
std::size_t write_problem(const std::string& path, std::size_t target_bytes, bool one_fact,
                          long& objects) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return 0;
  // Bytes per object (measured): "o123456\n" in :objects and its three init lines.
  const std::size_t per = one_fact ? 22 : 67;
  objects = static_cast<long>(target_bytes / per);
  std::string buf = "(define (problem big) (:domain big)\n (:objects t1 t2 - t\n";
  std::size_t total = 0;
  auto flush = [&](bool force) {
    if (force || buf.size() > (1u << 20)) {
      total += std::fwrite(buf.data(), 1, buf.size(), f);
      buf.clear();
    }
  };
  // Appended piece by piece: GCC 12's -Wrestrict misfires on `"o" + std::to_string(i)`.
  auto name = [](long i) {
    std::string o(1, 'o');
    o += std::to_string(i);
    return o;
  };
  for (long i = 0; i < objects; ++i) {
    buf += i % 100 == 7 ? 'O' : 'o';
    buf += std::to_string(i);
    buf += '\n';
    flush(false);
  }
  buf += " - o)\n (:init (at t1)\n";
  for (long i = 0; i < objects; ++i) {
    const std::string o = name(i), next = name((i + 1) % objects);
    if (i % 1000 == 0) ((buf += "  ; facts of ") += o) += " and on\n";
    ((buf += i % 100 == 3 ? "  (P " : "  (p ") += o) += ")\n";
    if (!one_fact) {
      ((((buf += "  (r ") += o) += ' ') += next) += ")\n";
      ((((buf += "  (= (w ") += o) += ") ") += std::to_string(i)) += ")\n";
    }
    flush(false);
  }
  buf += " )\n (:goal (g)))\n";
  flush(true);
  std::fclose(f);
  return total;
}

/// FNV-1a over a serialisation of the ground task, every field in order.
class Digest {
 public:
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h_ = (h_ ^ b[i]) * 1099511628211ull;
  }
  void str(const std::string& s) {
    num(s.size());
    bytes(s.data(), s.size());
  }
  template <class T>
  void num(T v) {
    bytes(&v, sizeof v);
  }
  void ints(const std::vector<int>& v) {
    num(v.size());
    bytes(v.data(), v.size() * sizeof(int));
  }
  void expr(const asymov::task::NumExpr& e) {
    num(e.code.size());
    for (const auto& c : e.code) {
      num(static_cast<int>(c.op));
      num(c.var);
      num(c.value);
    }
  }
  void effects(const std::vector<asymov::task::NumEffect>& v) {
    num(v.size());
    for (const auto& e : v) {
      num(static_cast<int>(e.op));
      num(e.var);
      expr(e.value);
    }
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 14695981039346656037ull;
};

int digest(const char* domain, const char* problem) {
  using namespace asymov;
  auto d = pddl::parse_domain_file(domain);
  if (!d.ok()) {
    std::fprintf(stderr, "%s\n", d.error.str().c_str());
    return 1;
  }
  auto p = pddl::parse_problem_file(problem, *d.value);
  if (!p.ok()) {
    std::fprintf(stderr, "%s\n", p.error.str().c_str());
    return 1;
  }
  auto g = task::ground(*d.value, *p.value);
  if (!g.ok()) {
    std::printf("error: %s\n", g.error.str().c_str());
    return 0;
  }
  const task::GroundTask& t = *g.task;
  Digest h;
  h.num(t.facts.size());
  for (const auto& f : t.facts) h.str(f);
  h.ints(t.complement);
  h.num(t.num_vars.size());
  for (const auto& v : t.num_vars) h.str(v);
  h.num(t.num_conditions.size());
  for (const auto& c : t.num_conditions) {
    h.num(static_cast<int>(c.cmp));
    h.expr(c.lhs);
    h.expr(c.rhs);
  }
  h.num(t.ops.size());
  for (const auto& o : t.ops) {
    h.str(o.name);
    h.ints(o.pre);
    h.ints(o.num_pre);
    h.ints(o.add);
    h.ints(o.del);
    h.effects(o.num);
    h.num(o.cond.size());
    for (const auto& c : o.cond) {
      h.ints(c.cond);
      h.ints(c.num_cond);
      h.ints(c.add);
      h.ints(c.del);
      h.effects(c.num);
    }
    h.num(o.cost);
    h.num(o.cost_is_const);
    h.expr(o.cost_expr);
    h.num(o.is_goal_op);
    h.num(o.schema);
  }
  h.ints(t.init);
  h.num(t.init_values.size());
  for (double v : t.init_values) h.num(v);
  h.ints(t.goal);
  h.ints(t.goal_num);
  h.num(t.unit_cost);
  h.num(t.has_numeric);
  h.str(t.metric_description);
  const task::GroundStats& s = t.stats;
  for (std::size_t v :
       {s.lifted_actions, s.ground_operators, s.pruned_unreachable_ops, s.facts, s.static_facts,
        s.complement_facts, s.numeric_vars, s.static_numeric, s.dropped_numeric, s.num_conditions})
    h.num(v);
  std::printf("facts %zu operators %zu num_vars %zu digest %016llx\n", t.facts.size(), t.ops.size(),
              t.num_vars.size(), static_cast<unsigned long long>(h.value()));
  return 0;
}

struct Figures {
  double parse_wall = 0, parse_cpu = 0, ground_wall = 0, ground_cpu = 0;
  long rss_mb = 0, facts = 0, operators = 0;
  int ok = 0;
};

Figures measure(const std::string& dir, bool ground) {
  using namespace asymov;
  Figures r;
  const double c0 = cpu_s();
  const auto t0 = Clock::now();
  auto d = pddl::parse_domain_file(dir + "/domain.pddl");
  if (!d.ok()) {
    std::fprintf(stderr, "%s\n", d.error.str().c_str());
    return r;
  }
  auto p = pddl::parse_problem_file(dir + "/problem.pddl", *d.value);
  if (!p.ok()) {
    std::fprintf(stderr, "%s\n", p.error.str().c_str());
    return r;
  }
  r.parse_wall = std::chrono::duration<double>(Clock::now() - t0).count();
  r.parse_cpu = cpu_s() - c0;
  if (ground) {
    const double c1 = cpu_s();
    const auto t1 = Clock::now();
    auto g = task::ground(*d.value, *p.value);
    if (!g.ok()) {
      std::fprintf(stderr, "%s\n", g.error.str().c_str());
      return r;
    }
    r.ground_wall = std::chrono::duration<double>(Clock::now() - t1).count();
    r.ground_cpu = cpu_s() - c1;
    r.facts = static_cast<long>(g.task->facts.size());
    r.operators = static_cast<long>(g.task->ops.size());
  }
  r.rss_mb = peak_rss_mb();
  r.ok = 1;
  return r;
}

/// measure() in a child process: its peak RSS is its own.
Figures in_child(const std::string& dir, bool ground) {
  int fd[2];
  Figures r;
  if (pipe(fd) != 0) return r;
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    const Figures f = measure(dir, ground);
    const bool sent = write(fd[1], &f, sizeof f) == static_cast<ssize_t>(sizeof f);
    _exit(sent && f.ok ? 0 : 1);
  }
  close(fd[1]);
  if (read(fd[0], &r, sizeof r) != static_cast<ssize_t>(sizeof r)) r = Figures{};
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  double mb = 20;
  bool ground = false, operators = false, one_fact = false;
  std::string keep;
  if (argc == 4 && std::string(argv[1]) == "--digest") return digest(argv[2], argv[3]);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--mb" && i + 1 < argc) {
      mb = std::atof(argv[++i]);
    } else if (a == "--one-fact") {
      one_fact = true;
    } else if (a == "--ground") {
      ground = true;
    } else if (a == "--operators") {
      operators = true;
    } else if (a == "--keep" && i + 1 < argc) {
      keep = argv[++i];
    } else {
      std::fprintf(stderr,
                   "usage: %s [--mb 20] [--one-fact] [--ground] [--operators] [--keep DIR]\n"
                   "       %s --digest DOMAIN PROBLEM\n",
                   argv[0], argv[0]);
      return 35;
    }
  }
  if (!(mb > 0 && mb <= 400)) {
    std::fprintf(stderr, "--mb: expected a size in (0, 400]\n");
    return 35;
  }
  namespace fs = std::filesystem;
  const fs::path dir =
      keep.empty() ? fs::temp_directory_path() / ("asymov-parse-bench." + std::to_string(getpid()))
                   : fs::path(keep);
  std::error_code ec;
  fs::create_directories(dir, ec);
  {
    std::FILE* f = std::fopen((dir / "domain.pddl").c_str(), "w");
    if (!f) {
      std::fprintf(stderr, "%s: cannot write\n", dir.c_str());
      return 32;
    }
    const std::string d = domain_text(operators);
    std::fwrite(d.data(), 1, d.size(), f);
    std::fclose(f);
  }
  long objects = 0;
  const std::size_t bytes = write_problem((dir / "problem.pddl").string(),
                                          static_cast<std::size_t>(mb * 1e6), one_fact, objects);
  const double file_mb = static_cast<double>(bytes) / 1e6;
  std::printf("problem: %.1f MB, %ld objects, %ld init facts (%s)\n", file_mb, objects,
              (one_fact ? 1 : 3) * objects + 1, (dir / "problem.pddl").c_str());
  int rc = 0;
  const Figures p = in_child(dir.string(), false);
  if (!p.ok) {
    rc = 1;
  } else {
    std::printf(
        "parse:  %6.2f s wall, %6.2f s cpu, %7.1f MB/s, peak RSS %5ld MB (%.1f x the file)\n",
        p.parse_wall, p.parse_cpu, file_mb / p.parse_wall, p.rss_mb,
        static_cast<double>(p.rss_mb) / file_mb);
  }
  if (ground && rc == 0) {
    const Figures g = in_child(dir.string(), true);
    if (!g.ok) {
      rc = 1;
    } else {
      std::printf(
          "ground: %6.2f s wall, %6.2f s cpu (after a parse of %.2f s), %ld facts, %ld "
          "operators, peak RSS %5ld MB (parse and ground)\n",
          g.ground_wall, g.ground_cpu, g.parse_wall, g.facts, g.operators, g.rss_mb);
    }
  }
  if (keep.empty()) fs::remove_all(dir, ec);
  return rc;
}
