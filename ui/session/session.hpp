// PlannerSession: the hybrid planner in a worker thread of its own (DESIGN.md "Threads").
//
// The UI talks to it in one direction only, with typed commands (load, step n, run, pause,
// reset, set options, select a state, cancel) put on a queue; the worker answers with
// immutable snapshots (`std::shared_ptr<const Snapshot>`) that it publishes after every batch
// of steps (at most every `publish_interval_s` while running, and after every command). The UI
// draws the newest snapshot without holding any lock; the planner's own state is touched by
// the worker alone.
//
// Publishing costs time proportional to what changed, not to the total size: the search tree,
// the roadmaps' nodes and edges, the step log and the per-step series are append-only, kept in
// fixed-size chunks that successive snapshots share (`Chunked<T>`); only the chunks a step
// wrote are copied. What changes after it was added (a state closed, its pending actions) is
// re-copied chunk by chunk from the planner's change log (Planner::changed_states). Roadmap
// components are not published at all: they follow from the edges, and `ComponentTracker`
// rebuilds them on the UI side from the new edges only.
//
// Pause and stop take effect between two steps (a step is the paper's unit and is never left
// half done, so a paused run continues exactly as an uninterrupted one would); cancel also
// interrupts the static roadmaps' construction, which is checked against one Budget token.
//
// No GL and no ImGui here: the session is a library of its own, built with the tests even
// when the renderer is not (the TSan stage).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "hybrid/planner.hpp"
#include "hybrid/problem.hpp"

namespace asymov::ui {

// ------------------------------------------------------------------ chunked sequences

/// An immutable view of an append-only sequence, shared between snapshots in chunks of N.
template <class T, std::size_t N = 1024>
class Chunked {
 public:
  using Chunk = std::vector<T>;
  static constexpr std::size_t chunk_size = N;

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const T& operator[](std::size_t i) const { return (*chunks_[i / N])[i % N]; }
  const T& back() const { return (*this)[size_ - 1]; }
  /// The chunks (for bulk reads); every chunk but the last holds N elements.
  const std::vector<std::shared_ptr<const Chunk>>& chunks() const { return chunks_; }

 private:
  template <class, std::size_t>
  friend class ChunkedBuilder;
  std::vector<std::shared_ptr<const Chunk>> chunks_;
  std::size_t size_ = 0;
};

/// The writer's side of a Chunked<T, N>: appends and overwrites, copying a chunk only when a
/// published view still shares it (copy on write).
template <class T, std::size_t N = 1024>
class ChunkedBuilder {
 public:
  using Chunk = std::vector<T>;

  std::size_t size() const { return size_; }
  void clear() {
    chunks_.clear();
    shared_.clear();
    size_ = 0;
  }
  void push_back(T v) {
    if (size_ % N == 0) {
      chunks_.push_back(std::make_shared<Chunk>());
      chunks_.back()->reserve(N);
      shared_.push_back(false);
    }
    writable(chunks_.size() - 1).push_back(std::move(v));
    ++size_;
  }
  void set(std::size_t i, T v) { writable(i / N)[i % N] = std::move(v); }
  const T& operator[](std::size_t i) const { return (*chunks_[i / N])[i % N]; }
  /// The current contents as an immutable view. O(number of chunks) pointer copies; the
  /// chunks themselves are shared until written again.
  Chunked<T, N> publish() {
    Chunked<T, N> v;
    v.chunks_.assign(chunks_.begin(), chunks_.end());
    v.size_ = size_;
    std::fill(shared_.begin(), shared_.end(), true);
    return v;
  }

 private:
  Chunk& writable(std::size_t c) {
    if (shared_[c]) {
      auto copy = std::make_shared<Chunk>();
      copy->reserve(N);
      copy->assign(chunks_[c]->begin(), chunks_[c]->end());
      chunks_[c] = std::move(copy);
      shared_[c] = false;
    }
    return *chunks_[c];
  }
  std::vector<std::shared_ptr<Chunk>> chunks_;
  std::vector<bool> shared_;
  std::size_t size_ = 0;
};

// ------------------------------------------------------------------ snapshot

/// A roadmap as published: node configurations (flattened, `dim` numbers a node), edges.
struct RoadmapView {
  std::string name;   ///< "forklift-1 transit", "forklift-1-carry-flat-box transfer"
  int robot = -1;     ///< the world robot
  int road_type = 0;  ///< 0 transit, 1 transfer, 2 grasp∩placement
  int dim = 0;
  int components = 0;  ///< the roadmap's own count, at publication
  Chunked<double, 8192> coords;
  Chunked<std::pair<int, int>, 4096> edges;
  int node_count() const { return dim ? static_cast<int>(coords.size()) / dim : 0; }
  world::Config node(int i) const;
};

/// The worker's side of one RoadmapView: copies what the roadmap added since the last call
/// (nodes and edges are append-only) and publishes views that share the untouched chunks.
class RoadmapPublisher {
 public:
  void update(const roadmap::Roadmap& rm, const std::string& name);
  RoadmapView publish();

 private:
  ChunkedBuilder<double, 8192> coords_;
  ChunkedBuilder<std::pair<int, int>, 4096> edges_;
  int nodes_ = 0;
  RoadmapView head_;  ///< name, robot, road type, dim, components (no data)
};

/// Connected components of a published roadmap, maintained from its edges as they arrive
/// (union-find); call update() with each newer view of the same roadmap.
class ComponentTracker {
 public:
  void update(const RoadmapView& rm);
  int component(int node);  ///< the representative node of its component
  int count() const { return count_; }
  std::size_t nodes() const { return parent_.size(); }
  std::size_t edges_seen() const { return edges_; }

 private:
  std::vector<int> parent_;
  std::size_t edges_ = 0;
  int count_ = 0;
};

/// One line of the step log: a planner event (asymov-trace/1), kept as the planner wrote it;
/// the readable sentence is made when a line is shown (log_text), so publishing costs no JSON
/// parsing.
struct LogLine {
  int step = 0;
  std::string event;  ///< "state-added", "learning", ...
  std::string json;   ///< the event's JSON line
};
/// Step and event name read from an event's JSON line (without parsing all of it).
LogLine log_line(std::string json);
/// A readable one-line summary of the event ("added state 12 <- 7 by (goto ...)").
std::string log_text(const LogLine& l);

/// Figures after each step, for the plots.
struct StepSample {
  int step = 0;
  int states = 0;
  int front = 0;
  std::uint64_t nodes = 0;
  int components = 0;  ///< summed over the roadmaps
  float step_ms = 0;
  bool learning = false;
};

enum class Phase {
  Empty,    ///< nothing loaded
  Loading,  ///< a load command is being worked on
  Ready,    ///< loaded, not running (never stepped, or paused)
  Running,  ///< stepping on its own (run, or step n)
  Solved,   ///< a plan was found and post-processed
  NoPlan,   ///< the search exhausted its front
  Error,    ///< the last load failed (diagnostics) or the planner threw (message)
};
const char* to_string(Phase p);

struct PlanView {
  std::vector<std::string> actions;
  hybrid::PlanResult result;  ///< steps, coordinated schedule and trajectory
};

struct Snapshot {
  std::uint64_t seq = 0;         ///< increases with every publication
  std::uint64_t generation = 0;  ///< increases with every load and reset: drop caches
  Phase phase = Phase::Empty;
  std::string message;              ///< error or status text
  hybrid::Diagnostics diagnostics;  ///< the failed load's located errors
  /// The loaded problem (world, PDDL, task, links model); immutable once published.
  std::shared_ptr<const hybrid::Problem> problem;
  std::string source;  ///< the scenario file, or the world file for separate files
  hybrid::ProblemFiles files;
  hybrid::PlannerOptions options;
  hybrid::Status status = hybrid::Status::Running;
  hybrid::Counters counters;
  double elapsed_s = 0;  ///< planning time (steps and static roadmaps), not idle time
  std::uint64_t collision_checks = 0;
  double checks_per_s = 0;  ///< over the last batch
  Chunked<hybrid::StateInfo, 512> states;
  std::vector<RoadmapView> roadmaps;
  Chunked<LogLine, 1024> log;
  Chunked<StepSample, 1024> series;
  int selected = -1;  ///< the state the UI asked about (SelectState), or -1
  std::shared_ptr<const hybrid::StateDetail> detail;  ///< of `selected`, refreshed per batch
  std::shared_ptr<const PlanView> plan;               ///< once solved
  double publish_us = 0;  ///< what building this snapshot cost the worker
};

// ------------------------------------------------------------------ commands

namespace cmd {
struct Load {
  std::string scenario;                       ///< a scenario file, or
  std::optional<hybrid::ProblemFiles> files;  ///< the four files one by one
};
struct Step {
  int n = 1;
};
struct Run {
  int max_steps = 0;  ///< 0: until solved, no plan or paused
};
struct Pause {};
struct Reset {};  ///< a new planner on the loaded problem, same options
struct SetOptions {
  hybrid::PlannerOptions options;  ///< applied by the next Reset (or now, if never stepped)
};
struct Select {
  int state = -1;
};
struct Cancel {};  ///< stops whatever runs now and drops queued steps
}  // namespace cmd
using Command = std::variant<cmd::Load, cmd::Step, cmd::Run, cmd::Pause, cmd::Reset,
                             cmd::SetOptions, cmd::Select, cmd::Cancel>;

struct SessionOptions {
  double publish_interval_s = 0.03;  ///< while running: publish at least this often
  int max_log_lines = 200000;        ///< events past this many are not logged
  /// The worker thread's niceness (Linux; 0 leaves it): the planner yields the CPU to the UI
  /// thread and the software rasterizer's threads, so frames stay on time while it runs flat
  /// out; with a free core it runs as fast as before. Results never depend on it.
  int worker_nice = 10;
};

class PlannerSession {
 public:
  explicit PlannerSession(SessionOptions options = {});
  /// Cancels what runs and joins the worker.
  ~PlannerSession();
  PlannerSession(const PlannerSession&) = delete;
  PlannerSession& operator=(const PlannerSession&) = delete;

  /// Queues a command; never waits for the worker. Pause and Cancel also raise flags the
  /// worker reads between steps, so they overtake queued steps.
  void send(const Command& c);
  /// The newest snapshot (never null).
  std::shared_ptr<const Snapshot> snapshot() const;
  /// Blocks until the queue is empty and the worker is not stepping, or `timeout_s` passed.
  /// For scripts and tests; the UI never calls it.
  bool wait_idle(double timeout_s);
  /// Called on the worker thread after each publication (e.g. glfwPostEmptyEvent).
  void set_publish_callback(std::function<void()> f);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Reads an asymov-trace/1 file (`asymov plan --trace`) into snapshots, one per step, so a
/// recorded search can be stepped forwards and backwards with the same panels as a live one.
/// Errors name the file and line.
class TraceReplay {
 public:
  static std::variant<TraceReplay, std::string> load(const std::string& path);
  int steps() const { return static_cast<int>(at_step_.size()) - 1; }
  /// The search as it stood after step k (1..steps()); 0: before the first step. With
  /// `selected` >= 0, that state's detail as far as the trace tells it (its action, h, g,
  /// status and pending actions with their reasons; a trace records no geometry).
  std::shared_ptr<const Snapshot> at(int k, int selected = -1) const;
  const std::string& path() const { return path_; }

 private:
  struct PendingEvent {
    int step = 0;
    int state = -1;
    bool added = true;  ///< false: re-enabled (no longer pending)
    hybrid::PendingInfo info;
  };
  std::string path_;
  std::vector<std::shared_ptr<const Snapshot>> at_step_;  ///< [0] before the first step
  std::vector<PendingEvent> pending_;
};

}  // namespace asymov::ui
