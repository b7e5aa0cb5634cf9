// The editor worker's figures (issue 7 "Targets"): what publishing a snapshot costs at 1,000
// and at 100,000 roadmap nodes (µs per publication of the roadmap part, after a learning-sized
// step of 20 nodes), and, on forklifts-blocked run to its plan in a PlannerSession: snapshot
// publication (mean, p99, max), step times (p99, max: a pause waits for the step under way),
// pause latency (send(Pause) to a snapshot that is no longer running) and the peak resident
// memory. Prints figures; asserts nothing.
//
//   ./build/release/tests/bench/asymov_bench_session [--big N]
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "collision/collision.hpp"
#include "roadmap/roadmap.hpp"
#include "session/session.hpp"
#include "world/scenario.hpp"

namespace {

using namespace asymov;
using Clock = std::chrono::steady_clock;

double us_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

// An open floor with one small planar robot: roadmap growth is cheap, so 100,000 nodes take
// seconds, and what is measured is the publication, not the collision checks.
const char* kWorld = R"(name: open-floor
robots:
  - name: puck
    base: planar
    bounds: {x: [-50, 50], y: [-50, 50]}
    initial: [0, 0, 0]
    links:
      - name: body
        shapes:
          - box: [0.2, 0.2, 0.1]
            pose: {xyz: [0, 0, 0.05]}
)";

void publication_at(roadmap::Roadmap& rm, int nodes, int rounds) {
  while (rm.node_count() < nodes) rm.extend(std::min(5000, nodes - rm.node_count()));
  ui::RoadmapPublisher pub;
  pub.update(rm, "puck transit");
  std::vector<ui::RoadmapView> keep;  // published views stay alive, as the UI's would
  keep.push_back(pub.publish());
  std::vector<double> us;
  for (int r = 0; r < rounds; ++r) {
    rm.extend(20);
    const auto t0 = Clock::now();
    pub.update(rm, "puck transit");
    keep.push_back(pub.publish());
    us.push_back(us_since(t0));
    if (keep.size() > 4) keep.erase(keep.begin());
  }
  double mean = 0;
  for (double x : us) mean += x;
  mean /= static_cast<double>(us.size());
  std::printf("  %7d-%d nodes: publication mean %.1f us, median %.1f us, max %.1f us\n", nodes,
              rm.node_count(), mean, percentile(us, 0.5), *std::max_element(us.begin(), us.end()));
}

long peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024;
}

}  // namespace

int main(int argc, char** argv) {
  int big = 100000;
  for (int i = 1; i + 1 < argc; ++i)
    if (!std::strcmp(argv[i], "--big")) big = std::atoi(argv[i + 1]);

  // ---- publication cost against roadmap size
  const std::filesystem::path wf =
      std::filesystem::temp_directory_path() / "asymov-bench-floor.yaml";
  { std::ofstream(wf) << kWorld; }
  world::MeshCache meshes;
  auto wr = world::load_world(wf.string(), meshes);
  if (!std::holds_alternative<world::World>(wr)) {
    std::fprintf(stderr, "cannot load the bench world\n");
    return 1;
  }
  const world::World w = std::get<world::World>(wr);
  collision::CollisionModel cm(w);
  collision::Checker checker(cm);
  world::Composition comp;
  comp.robot = 0;
  roadmap::Params params;
  params.max_neighbours = 4;
  params.resolution = 0.2;
  std::printf("snapshot publication (roadmap part; 20 nodes added between publications):\n");
  {
    roadmap::Roadmap small(checker, comp, roadmap::RoadType::Transit, params);
    publication_at(small, 1000, 50);
  }
  {
    roadmap::Roadmap large(checker, comp, roadmap::RoadType::Transit, params);
    const auto t0 = Clock::now();
    publication_at(large, big, 50);
    std::printf("  (growing the large roadmap took %.1f s)\n", us_since(t0) / 1e6);
  }
  std::filesystem::remove(wf);

  // ---- a live session on forklifts-blocked
  const std::string sc =
      std::string(ASYMOV_SOURCE_DIR) + "/assets/scenarios/forklifts-blocked/scenario.yaml";
  ui::PlannerSession s;
  std::mutex mu;
  std::vector<double> publish_us;
  s.set_publish_callback([&] {
    const double us = s.snapshot()->publish_us;
    std::lock_guard lk(mu);
    publish_us.push_back(us);
  });
  s.send(ui::cmd::Load{sc, {}});
  s.wait_idle(600);
  std::vector<double> pause_ms;
  const auto t0 = Clock::now();
  // Run, and pause it every 120 ms to measure how long a pause takes to land.
  for (;;) {
    s.send(ui::cmd::Run{});
    std::this_thread::sleep_for(std::chrono::milliseconds(120));
    const auto tp = Clock::now();
    s.send(ui::cmd::Pause{});
    while (s.snapshot()->phase == ui::Phase::Running)
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    pause_ms.push_back(us_since(tp) / 1000);
    s.wait_idle(600);
    const ui::Phase ph = s.snapshot()->phase;
    if (ph == ui::Phase::Solved || ph == ui::Phase::NoPlan || ph == ui::Phase::Error) break;
  }
  const double wall = us_since(t0) / 1e6;
  const auto snap = s.snapshot();
  std::vector<double> step_ms;
  for (std::size_t i = 0; i < snap->series.size(); ++i) step_ms.push_back(snap->series[i].step_ms);
  std::uint64_t nodes = 0;
  for (const auto& r : snap->roadmaps) nodes += static_cast<std::uint64_t>(r.node_count());
  std::printf(
      "forklifts-blocked in a PlannerSession: %s after %d steps (%.2f s wall, %zu states, "
      "%llu roadmap nodes)\n",
      ui::to_string(snap->phase), snap->counters.steps, wall, snap->states.size(),
      static_cast<unsigned long long>(nodes));
  {
    std::lock_guard lk(mu);
    double mean = 0;
    for (double x : publish_us) mean += x;
    mean /= std::max<std::size_t>(1, publish_us.size());
    std::printf(
        "  %zu snapshot publications (whole snapshot): mean %.1f us, p99 %.1f us, max "
        "%.1f us\n",
        publish_us.size(), mean, percentile(publish_us, 0.99),
        publish_us.empty() ? 0 : *std::max_element(publish_us.begin(), publish_us.end()));
  }
  std::printf("  step time: median %.2f ms, p99 %.2f ms, max %.2f ms\n", percentile(step_ms, 0.5),
              percentile(step_ms, 0.99),
              step_ms.empty() ? 0 : *std::max_element(step_ms.begin(), step_ms.end()));
  std::printf("  pause latency over %zu pauses: median %.2f ms, max %.2f ms\n", pause_ms.size(),
              percentile(pause_ms, 0.5),
              pause_ms.empty() ? 0 : *std::max_element(pause_ms.begin(), pause_ms.end()));
  std::printf("  peak resident memory: %ld MB\n", peak_rss_mb());
  return 0;
}
