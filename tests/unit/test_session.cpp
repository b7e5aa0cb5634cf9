// PlannerSession (ui/session): the planner in a worker thread, driven by commands, observed
// through immutable snapshots.
// * SessionRun (label "unit", the ci stage): a session's steps give exactly what the planner
//   gives when called directly, also across pauses and resumes; state detail; a run to the
//   plan; located load errors; the trace replay against the run that wrote the trace. They
//   plan tens of steps, which take minutes under TSan.
// * SessionThreads (label "threads": the ci stage and TSan): storms of commands from one thread
//   while another walks every snapshot it can get, a pause and resume compared with a direct
//   run, loading while running, destruction while running, the chunked sequences' copy on
//   write — few planner steps each, so TSan gets through them quickly.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "hybrid/planner.hpp"
#include "hybrid/problem.hpp"
#include "session/session.hpp"

#ifndef ASYMOV_SOURCE_DIR
#error "ASYMOV_SOURCE_DIR must be defined by the build"
#endif

namespace asymov::ui {
namespace {

namespace fs = std::filesystem;

const std::string kScenario =
    std::string(ASYMOV_SOURCE_DIR) + "/assets/scenarios/forklifts-blocked/scenario.yaml";
constexpr double kWait = 600;  // seconds: generous, for TSan builds on two cores

/// The planner called directly, `steps` steps (what the session must reproduce).
struct Direct {
  std::unique_ptr<hybrid::Problem> problem;
  std::unique_ptr<hybrid::Planner> planner;
  std::string trace;
  explicit Direct(int steps, std::uint64_t seed = 1) {
    auto r = hybrid::load_problem(kScenario);
    problem = std::move(std::get<0>(r));
    hybrid::PlannerOptions o;
    o.seed = seed;
    planner =
        std::make_unique<hybrid::Planner>(problem->task, problem->model, *problem->checker, o);
    planner->set_event_sink([this](const std::string& e) { trace += e + "\n"; });
    for (int i = 0; i < steps && planner->status() == hybrid::Status::Running; ++i) planner->step();
  }
};

void expect_same_tree(const Snapshot& s, const hybrid::Planner& p) {
  ASSERT_EQ(s.states.size(), static_cast<std::size_t>(p.state_count()));
  for (int i = 0; i < p.state_count(); ++i) {
    const hybrid::StateInfo a = s.states[static_cast<std::size_t>(i)], b = p.state_info(i);
    EXPECT_EQ(a.parent, b.parent) << "state " << i;
    EXPECT_EQ(a.action, b.action) << "state " << i;
    EXPECT_EQ(a.h, b.h) << "state " << i;
    EXPECT_EQ(a.closed, b.closed) << "state " << i;
    EXPECT_EQ(a.pending, b.pending) << "state " << i;
  }
  ASSERT_EQ(s.roadmaps.size(), p.roadmaps().size());
  for (std::size_t i = 0; i < s.roadmaps.size(); ++i) {
    EXPECT_EQ(s.roadmaps[i].node_count(), p.roadmaps()[i].node_count()) << s.roadmaps[i].name;
    EXPECT_EQ(s.roadmaps[i].edges.size(), p.roadmaps()[i].edges().size()) << s.roadmaps[i].name;
  }
}

TEST(SessionThreads, ChunkedCopyOnWriteKeepsPublishedViews) {
  ChunkedBuilder<int, 4> b;
  for (int i = 0; i < 10; ++i) b.push_back(i);
  const Chunked<int, 4> v1 = b.publish();
  b.set(1, 100);    // chunk 0 is shared with v1: copied
  b.push_back(10);  // chunk 2 (partial, shared): copied
  const Chunked<int, 4> v2 = b.publish();
  ASSERT_EQ(v1.size(), 10u);
  ASSERT_EQ(v2.size(), 11u);
  EXPECT_EQ(v1[1], 1);
  EXPECT_EQ(v2[1], 100);
  EXPECT_EQ(v2[10], 10);
  for (int i = 2; i < 10; ++i) EXPECT_EQ(v2[static_cast<std::size_t>(i)], i);
  // The untouched chunk is the same memory in both views; the written ones are not.
  EXPECT_EQ(v1.chunks()[1].get(), v2.chunks()[1].get());
  EXPECT_NE(v1.chunks()[0].get(), v2.chunks()[0].get());
  EXPECT_NE(v1.chunks()[2].get(), v2.chunks()[2].get());
  // Writing twice between publications copies once.
  b.set(5, 50);
  const Chunked<int, 4>::Chunk* before = nullptr;
  {
    const Chunked<int, 4> v3 = b.publish();
    before = v3.chunks()[1].get();
    EXPECT_NE(before, v2.chunks()[1].get());
    EXPECT_EQ(v3[5], 50);
    EXPECT_EQ(v2[5], 5);
  }
}

TEST(SessionRun, StepsGiveWhatThePlannerGives) {
  PlannerSession s;
  s.send(cmd::Load{kScenario, {}});
  s.send(cmd::Step{30});
  ASSERT_TRUE(s.wait_idle(kWait));
  const auto snap = s.snapshot();
  ASSERT_EQ(snap->phase, Phase::Ready) << snap->message;
  EXPECT_EQ(snap->counters.steps, 30);
  EXPECT_EQ(snap->series.size(), 30u);
  EXPECT_FALSE(snap->log.empty());
  ASSERT_TRUE(snap->problem);
  EXPECT_EQ(snap->problem->scenario.name, "forklifts-blocked");
  Direct d(30);
  expect_same_tree(*snap, *d.planner);
  // The UI's component tracking, from the edges alone, matches the roadmaps' own count.
  for (std::size_t i = 0; i < snap->roadmaps.size(); ++i) {
    ComponentTracker t;
    t.update(snap->roadmaps[i]);
    EXPECT_EQ(t.count(), d.planner->roadmaps()[i].component_count()) << snap->roadmaps[i].name;
  }
  // The published configurations are the roadmap's.
  const RoadmapView& rv = snap->roadmaps[0];
  ASSERT_GT(rv.node_count(), 0);
  EXPECT_EQ(rv.node(rv.node_count() - 1), d.planner->roadmaps()[0].node(rv.node_count() - 1).q);
}

TEST(SessionRun, SelectGivesTheStateDetail) {
  PlannerSession s;
  s.send(cmd::Load{kScenario, {}});
  s.send(cmd::Step{30});
  s.send(cmd::Select{3});
  ASSERT_TRUE(s.wait_idle(kWait));
  const auto snap = s.snapshot();
  ASSERT_TRUE(snap->detail);
  EXPECT_EQ(snap->selected, 3);
  const hybrid::StateDetail& d = *snap->detail;
  EXPECT_EQ(d.info.id, 3);
  EXPECT_FALSE(d.facts.empty());
  EXPECT_FALSE(d.on_facts.empty());
  EXPECT_FALSE(d.added.empty());  // it was reached by an action: something changed
  EXPECT_EQ(d.robots.size(), snap->problem->scenario.world.robots.size());
  EXPECT_EQ(d.world.objects.size(), snap->problem->scenario.world.objects.size());
  EXPECT_FALSE(d.motions.empty());  // every state but the root was reached by moving
  for (const hybrid::MotionInfo& m : d.motions) {
    EXPECT_FALSE(m.accessibility.empty()) << m.action;
    EXPECT_NE(std::find(m.accessibility.begin(), m.accessibility.end(), m.target),
              m.accessibility.end())
        << m.action << ": the target comes from the accessibility list";
    EXPECT_FALSE(m.constraints.empty()) << m.action;
  }
}

TEST(SessionRun, PausesAndResumesAsIfUninterrupted) {
  PlannerSession s;
  s.send(cmd::Load{kScenario, {}});
  ASSERT_TRUE(s.wait_idle(kWait));
  // Run, pause at a moment the scheduler chooses, a few times over.
  for (int round = 0; round < 4; ++round) {
    s.send(cmd::Run{});
    std::this_thread::sleep_for(std::chrono::milliseconds(20 + 15 * round));
    s.send(cmd::Pause{});
    ASSERT_TRUE(s.wait_idle(kWait));
    const auto snap = s.snapshot();
    ASSERT_NE(snap->phase, Phase::Running);
    if (snap->phase == Phase::Solved) break;
  }
  const auto snap = s.snapshot();
  const int steps = snap->counters.steps;
  ASSERT_GT(steps, 0);
  Direct d(steps);
  expect_same_tree(*snap, *d.planner);
}

TEST(SessionRun, RunSolvesAndPostProcesses) {
  PlannerSession s;
  s.send(cmd::Load{kScenario, {}});
  s.send(cmd::Run{});
  ASSERT_TRUE(s.wait_idle(kWait));
  const auto snap = s.snapshot();
  ASSERT_EQ(snap->phase, Phase::Solved) << snap->message;
  ASSERT_TRUE(snap->plan);
  EXPECT_FALSE(snap->plan->actions.empty());
  EXPECT_GT(snap->plan->result.coordinated.trajectory.duration(), 0);
  EXPECT_EQ(snap->plan->result.coordinated.schedule.size(), snap->plan->actions.size());
  // Steps after solving are refused: the phase stays.
  s.send(cmd::Step{5});
  ASSERT_TRUE(s.wait_idle(kWait));
  EXPECT_EQ(s.snapshot()->counters.steps, snap->counters.steps);
  EXPECT_EQ(s.snapshot()->phase, Phase::Solved);
}

TEST(SessionRun, LoadErrorsAreLocated) {
  const fs::path dir = fs::temp_directory_path() / ("asymov-session-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path src = fs::path(kScenario).parent_path();
  for (const auto& f : fs::directory_iterator(src)) fs::copy(f.path(), dir / f.path().filename());
  {
    std::ofstream out(dir / "domain.pddl", std::ios::trunc);
    out << "(define (domain broken)\n  (:requirements :strips)\n  (:action a :parameters (?x\n";
  }
  PlannerSession s;
  s.send(cmd::Load{(dir / "scenario.yaml").string(), {}});
  ASSERT_TRUE(s.wait_idle(kWait));
  const auto snap = s.snapshot();
  EXPECT_EQ(snap->phase, Phase::Error);
  ASSERT_FALSE(snap->diagnostics.empty());
  EXPECT_NE(snap->diagnostics.front().file.find("domain.pddl"), std::string::npos);
  EXPECT_GT(snap->diagnostics.front().line, 0);
  EXPECT_FALSE(snap->problem);
  // Steps on a failed load do nothing and do not crash.
  s.send(cmd::Step{3});
  s.send(cmd::Run{});
  s.send(cmd::Reset{});
  ASSERT_TRUE(s.wait_idle(kWait));
  EXPECT_EQ(s.snapshot()->phase, Phase::Error);
  fs::remove_all(dir);
}

TEST(SessionThreads, LoadWhileRunningStartsOver) {
  PlannerSession s;
  s.send(cmd::Load{kScenario, {}});
  s.send(cmd::Run{});
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const std::uint64_t gen = s.snapshot()->generation;
  s.send(cmd::Load{kScenario, {}});
  ASSERT_TRUE(s.wait_idle(kWait));
  const auto snap = s.snapshot();
  EXPECT_GT(snap->generation, gen);
  EXPECT_EQ(snap->phase, Phase::Ready);
  EXPECT_EQ(snap->counters.steps, 0);
  EXPECT_EQ(snap->states.size(), 1u);
}

TEST(SessionThreads, CommandStormWhileAnotherThreadReads) {
  PlannerSession s;
  std::atomic<bool> stop{false};
  std::atomic<long> walked{0};
  // A reader that walks every published sequence (what the panels do), as fast as it can.
  std::thread reader([&] {
    while (!stop) {
      const auto snap = s.snapshot();
      long n = 0;
      for (std::size_t i = 0; i < snap->states.size(); ++i) n += snap->states[i].depth;
      for (const RoadmapView& r : snap->roadmaps) {
        ComponentTracker t;
        t.update(r);
        n += t.count();
      }
      for (std::size_t i = 0; i < snap->log.size(); ++i) n += snap->log[i].step;
      if (snap->detail) n += static_cast<long>(snap->detail->facts.size());
      if (snap->problem) n += static_cast<long>(snap->problem->scenario.world.robots.size());
      walked += n > 0;
    }
  });
  std::mt19937 rng(7);
  s.send(cmd::Load{kScenario, {}});
  for (int i = 0; i < 120; ++i) {
    switch (rng() % 9) {
      case 0:
        s.send(cmd::Step{static_cast<int>(rng() % 5) + 1});
        break;
      case 1:
        s.send(cmd::Run{});
        break;
      case 2:
        s.send(cmd::Pause{});
        break;
      case 3:
        s.send(cmd::Reset{});
        break;
      case 4:
        s.send(cmd::Select{static_cast<int>(rng() % 4)});
        break;
      case 5:
        s.send(cmd::Cancel{});
        break;
      case 6: {
        hybrid::PlannerOptions o;
        o.seed = rng() % 3 + 1;
        s.send(cmd::SetOptions{o});
        break;
      }
      case 7:
        if (rng() % 4 == 0) s.send(cmd::Load{kScenario, {}});
        break;
      default:
        std::this_thread::sleep_for(std::chrono::milliseconds(rng() % 8));
    }
  }
  s.send(cmd::Cancel{});
  ASSERT_TRUE(s.wait_idle(kWait));
  // The reader walks the final snapshot (a loaded problem, so a walk that sees something) at
  // least once before it stops, however the scheduler treated it during the storm.
  const long seen = walked.load();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (walked.load() == seen && std::chrono::steady_clock::now() < deadline)
    std::this_thread::yield();
  stop = true;
  reader.join();
  const auto snap = s.snapshot();
  EXPECT_NE(snap->phase, Phase::Running);
  EXPECT_NE(snap->phase, Phase::Error) << snap->message;
  EXPECT_GT(walked.load(), seen);
}

TEST(SessionThreads, PauseAndResumeFewSteps) {
  PlannerSession s;
  s.send(cmd::Load{kScenario, {}});
  s.send(cmd::Step{4});
  s.send(cmd::Pause{});  // overtakes the queued steps: none, or some, are made
  ASSERT_TRUE(s.wait_idle(kWait));
  const int made = s.snapshot()->counters.steps;
  EXPECT_LE(made, 4);
  s.send(cmd::Step{2});
  ASSERT_TRUE(s.wait_idle(kWait));
  const auto snap = s.snapshot();
  EXPECT_EQ(snap->counters.steps, made + 2);
  Direct d(made + 2);
  expect_same_tree(*snap, *d.planner);
}

TEST(SessionThreads, DestroyedWhileRunning) {
  for (int i = 0; i < 3; ++i) {
    PlannerSession s;
    s.send(cmd::Load{kScenario, {}});
    s.send(cmd::Run{});
    std::this_thread::sleep_for(std::chrono::milliseconds(10 * i));
  }  // the destructor cancels and joins
  SUCCEED();
}

TEST(SessionRun, TraceReplaysTheRunThatWroteIt) {
  Direct d(40);
  const fs::path file =
      fs::temp_directory_path() / ("asymov-trace-" + std::to_string(::getpid()) + ".jsonl");
  {
    std::ofstream out(file, std::ios::trunc);
    out << d.trace;
  }
  auto r = TraceReplay::load(file.string());
  ASSERT_TRUE(std::holds_alternative<TraceReplay>(r)) << std::get<std::string>(r);
  const TraceReplay& t = std::get<TraceReplay>(r);
  EXPECT_EQ(t.steps(), 40);
  const auto last = t.at(40);
  ASSERT_EQ(last->states.size(), static_cast<std::size_t>(d.planner->state_count()));
  for (int i = 0; i < d.planner->state_count(); ++i) {
    const hybrid::StateInfo a = last->states[static_cast<std::size_t>(i)],
                            b = d.planner->state_info(i);
    EXPECT_EQ(a.parent, b.parent);
    EXPECT_EQ(a.action, b.action);
    EXPECT_EQ(a.pending, b.pending) << "state " << i;
    EXPECT_EQ(a.closed, b.closed);
  }
  // Stepping backwards: the tree only shrinks; step 0 is the root alone.
  for (int k = 40; k > 0; --k) EXPECT_LE(t.at(k - 1)->states.size(), t.at(k)->states.size());
  EXPECT_EQ(t.at(0)->states.size(), 1u);
  EXPECT_EQ(t.at(40)->series.size(), 40u);
  // A selected state's pending actions, as far as the trace tells.
  for (int i = 0; i < d.planner->state_count(); ++i) {
    const auto snap = t.at(40, i);
    ASSERT_TRUE(snap->detail);
    EXPECT_EQ(static_cast<int>(snap->detail->pending.size()), d.planner->state_info(i).pending);
  }
  // Malformed traces: located errors.
  {
    std::ofstream out(file, std::ios::trunc);
    out << d.trace.substr(0, d.trace.find('\n') + 1) << "{not json\n";
  }
  auto bad = TraceReplay::load(file.string());
  ASSERT_TRUE(std::holds_alternative<std::string>(bad));
  EXPECT_NE(std::get<std::string>(bad).find(":2: not a JSON object"), std::string::npos)
      << std::get<std::string>(bad);
  {
    std::ofstream out(file, std::ios::trunc);
    out << "{\"schema\": \"asymov-trace/9\", \"step\": 1, \"event\": \"x\"}\n";
  }
  bad = TraceReplay::load(file.string());
  ASSERT_TRUE(std::holds_alternative<std::string>(bad));
  EXPECT_NE(std::get<std::string>(bad).find(":1: schema 'asymov-trace/9'"), std::string::npos);
  fs::remove(file);
  EXPECT_TRUE(std::holds_alternative<std::string>(TraceReplay::load(file.string())));
}

}  // namespace
}  // namespace asymov::ui
