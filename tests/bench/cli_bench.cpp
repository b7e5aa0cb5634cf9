// The CLI's own peak resident memory: `asymov pddl-plan DOMAIN PROBLEM` started as a user
// starts it (fork + exec of the installed or built binary, its plan to /dev/null), on the six
// instances of issue 2's memory target, beside Fast Downward's peak there; and `asymov
// --version`, the start-up alone. Prints a table; asserts nothing (README "CLI memory").
//
//   asymov_bench_cli [--asymov PATH] [--suite DIR] [--runs N]
//
// PATH defaults to the build's asymov, DIR to ../shared/benchmarks/pddl beside the source
// tree. Each figure is the largest of N runs (default 3) of wait4's ru_maxrss, the child's
// peak; the kernel carries the forking process's resident size over the exec, so a figure
// cannot go below this program's own, printed as the floor (it links no library of ours).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

struct Instance {
  const char* dir;
  const char* problem;
  int fd_mb;  ///< Fast Downward's peak resident memory, MB (issue 2, this machine class)
};

// Issue 2's memory target: FD (lama-first) measured on this machine class.
const Instance kInstances[] = {
    {"gripper", "prob20.pddl", 28},        {"blocks", "probBLOCKS-17-0.pddl", 30},
    {"satellite", "p20-pfile20.pddl", 39}, {"depot", "p19.pddl", 40},
    {"zenotravel", "p15.pddl", 60},        {"rovers", "p35.pddl", 172},
};

struct Run {
  bool ok = false;
  long maxrss_kb = 0;
  double cpu_s = 0;
  int status = 0;
};

/// Runs ARGS (ARGS[0] the program) with stdout on /dev/null; its peak RSS and CPU time.
Run run(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) return {};
  if (pid == 0) {
    if (std::FILE* null = std::freopen("/dev/null", "w", stdout); null == nullptr) _exit(127);
    execv(argv[0], argv.data());
    _exit(127);
  }
  Run r;
  rusage u{};
  if (wait4(pid, &r.status, 0, &u) != pid) return {};
  r.ok = WIFEXITED(r.status) && WEXITSTATUS(r.status) == 0;
  r.maxrss_kb = u.ru_maxrss;
  r.cpu_s = static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
            1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  return r;
}

/// The largest peak of RUNS runs, the smallest CPU time; not ok if any run failed.
Run worst_of(const std::vector<std::string>& args, int runs) {
  Run all;
  all.ok = true;
  for (int i = 0; i < runs; ++i) {
    const Run r = run(args);
    if (!r.ok) return r;
    if (r.maxrss_kb > all.maxrss_kb) all.maxrss_kb = r.maxrss_kb;
    if (i == 0 || r.cpu_s < all.cpu_s) all.cpu_s = r.cpu_s;
  }
  return all;
}

}  // namespace

int main(int argc, char** argv) {
  std::string asymov = ASYMOV_CLI;
  std::string suite = std::string(ASYMOV_SOURCE_DIR) + "/../shared/benchmarks/pddl";
  int runs = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--asymov" && i + 1 < argc) {
      asymov = argv[++i];
    } else if (a == "--suite" && i + 1 < argc) {
      suite = argv[++i];
    } else if (a == "--runs" && i + 1 < argc) {
      runs = std::atoi(argv[++i]);
      if (runs < 1) runs = 1;
    } else {
      std::fprintf(stderr, "usage: %s [--asymov PATH] [--suite DIR] [--runs N]\n", argv[0]);
      return 35;
    }
  }
  if (access(asymov.c_str(), X_OK) != 0) {
    std::fprintf(stderr, "asymov_bench_cli: %s: %s\n", asymov.c_str(), std::strerror(errno));
    return 32;
  }
  std::printf("%s, peak resident memory (MB, largest of %d runs) and CPU (s, least)\n",
              asymov.c_str(), runs);
  std::printf("%-40s %10s %8s %8s\n", "command", "asymov MB", "FD MB", "CPU s");
  const Run version = worst_of({asymov, "--version"}, runs);
  std::printf("%-40s %10.1f %8s %8.2f\n", "asymov --version", version.maxrss_kb / 1024.0, "-",
              version.cpu_s);
  bool all_ok = version.ok;
  for (const Instance& in : kInstances) {
    const std::string dir = suite + "/" + in.dir + "/";
    const std::string name = std::string(in.dir) + "/" + in.problem;
    if (access((dir + in.problem).c_str(), R_OK) != 0) {
      std::printf("%-40s SKIPPED: %s%s not found\n", name.c_str(), dir.c_str(), in.problem);
      continue;
    }
    const Run r = worst_of({asymov, "pddl-plan", dir + "domain.pddl", dir + in.problem}, runs);
    if (!r.ok) {
      std::printf("%-40s FAILED (wait status %d)\n", name.c_str(), r.status);
      all_ok = false;
      continue;
    }
    std::printf("%-40s %10.1f %8d %8.2f\n", ("pddl-plan " + name).c_str(), r.maxrss_kb / 1024.0,
                in.fd_mb, r.cpu_s);
  }
  rusage self{};
  getrusage(RUSAGE_SELF, &self);
  std::printf("floor (this program's own peak): %.1f MB\n", self.ru_maxrss / 1024.0);
  return all_ok ? 0 : 1;
}
