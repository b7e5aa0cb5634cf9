#include "session/session.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <utility>

#ifdef __linux__
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace asymov::ui {

const char* to_string(Phase p) {
  switch (p) {
    case Phase::Empty:
      return "empty";
    case Phase::Loading:
      return "loading";
    case Phase::Ready:
      return "ready";
    case Phase::Running:
      return "running";
    case Phase::Solved:
      return "solved";
    case Phase::NoPlan:
      return "no plan";
    case Phase::Error:
      return "error";
  }
  return "?";
}

world::Config RoadmapView::node(int i) const {
  world::Config q(static_cast<std::size_t>(dim));
  for (int k = 0; k < dim; ++k)
    q[static_cast<std::size_t>(k)] = coords[static_cast<std::size_t>(i) * dim + k];
  return q;
}

void RoadmapPublisher::update(const roadmap::Roadmap& rm, const std::string& name) {
  for (; nodes_ < rm.node_count(); ++nodes_)
    for (double x : rm.node(nodes_).q) coords_.push_back(x);
  for (std::size_t e = edges_.size(); e < rm.edges().size(); ++e)
    edges_.push_back({rm.edges()[e].a, rm.edges()[e].b});
  head_.name = name;
  head_.robot = rm.composition().robot;
  head_.road_type = static_cast<int>(rm.type());
  if (rm.node_count() > 0) head_.dim = static_cast<int>(rm.node(0).q.size());
  head_.components = rm.component_count();
}

RoadmapView RoadmapPublisher::publish() {
  RoadmapView v;
  v.name = head_.name;
  v.robot = head_.robot;
  v.road_type = head_.road_type;
  v.dim = head_.dim;
  v.components = head_.components;
  v.coords = coords_.publish();
  v.edges = edges_.publish();
  return v;
}

void ComponentTracker::update(const RoadmapView& rm) {
  const std::size_t n = static_cast<std::size_t>(rm.node_count());
  if (n < parent_.size() || rm.edges.size() < edges_) {  // a different roadmap: start over
    parent_.clear();
    edges_ = 0;
    count_ = 0;
  }
  while (parent_.size() < n) {
    parent_.push_back(static_cast<int>(parent_.size()));
    ++count_;
  }
  for (; edges_ < rm.edges.size(); ++edges_) {
    const auto [a, b] = rm.edges[edges_];
    if (a < 0 || b < 0 || static_cast<std::size_t>(a) >= n || static_cast<std::size_t>(b) >= n)
      continue;
    const int ra = component(a), rb = component(b);
    if (ra == rb) continue;
    parent_[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
    --count_;
  }
}

int ComponentTracker::component(int node) {
  int r = node;
  while (parent_[static_cast<std::size_t>(r)] != r) r = parent_[static_cast<std::size_t>(r)];
  while (parent_[static_cast<std::size_t>(node)] != r) {  // path compression
    const int next = parent_[static_cast<std::size_t>(node)];
    parent_[static_cast<std::size_t>(node)] = r;
    node = next;
  }
  return r;
}

// ------------------------------------------------------------------ the worker

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

hybrid::PlannerOptions options_of(const world::PlannerDefaults& d) {
  hybrid::PlannerOptions o;
  o.seed = d.seed;
  if (auto h = hybrid::parse_heuristic(d.heuristic)) o.heuristic = *h;
  if (auto s = hybrid::parse_strategy(d.strategy)) o.strategy = *s;
  return o;
}

}  // namespace

struct PlannerSession::Impl {
  SessionOptions opt;

  // Shared between threads.
  mutable std::mutex snap_mu;
  std::shared_ptr<const Snapshot> snap = std::make_shared<Snapshot>();
  std::mutex q_mu;
  std::condition_variable q_cv, idle_cv;
  std::deque<Command> queue;
  bool busy = false;  ///< the worker is handling a command or stepping (under q_mu)
  bool quit = false;  ///< under q_mu
  std::atomic<bool> pause_flag{false}, cancel_flag{false};
  /// pause_flag || cancel_flag: the token the static roadmaps' construction checks.
  std::atomic<bool> interrupt{false};
  std::mutex cb_mu;
  std::function<void()> on_publish;

  // Worker only.
  std::shared_ptr<hybrid::Problem> problem;
  std::unique_ptr<hybrid::Planner> planner;
  hybrid::PlannerOptions options;
  bool options_given = false;  ///< SetOptions seen: a reload keeps them
  std::string source;
  hybrid::ProblemFiles files;
  Phase phase = Phase::Empty;
  std::string message;
  hybrid::Diagnostics diagnostics;
  std::uint64_t seq = 0, generation = 0;
  int steps_left = 0;  ///< > 0: steps still to make; -1: run until stopped
  bool stepped = false;
  double elapsed = 0, checks_per_s = 0;
  std::uint64_t checks_at_batch = 0;
  ChunkedBuilder<hybrid::StateInfo, 512> states;
  std::size_t changed_cursor = 0;
  std::vector<RoadmapPublisher> roadmaps;
  ChunkedBuilder<LogLine, 1024> log;
  std::vector<std::string> pending_events;  ///< from the planner's sink, parsed at publication
  ChunkedBuilder<StepSample, 1024> series;
  int selected = -1;
  std::shared_ptr<const PlanView> plan;

  std::thread worker;

  explicit Impl(SessionOptions o) : opt(o) {
    worker = std::thread([this] {
#ifdef __linux__
      if (opt.worker_nice != 0)  // this thread only (Linux's per-thread niceness); best effort
        (void)setpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid)), opt.worker_nice);
#endif
      loop();
    });
  }

  ~Impl() {
    cancel_flag = true;
    {
      std::lock_guard lk(q_mu);
      quit = true;
    }
    q_cv.notify_all();
    worker.join();
  }

  std::uint64_t checks() const {
    if (!problem || !problem->checker) return 0;
    const collision::Counters c = problem->checker->counters();
    return c.configurations + c.motions;
  }

  // ---------------------------------------------------------------- loop
  void loop() {
    for (;;) {
      std::optional<Command> c;
      {
        std::unique_lock lk(q_mu);
        if (queue.empty() && steps_left == 0) {
          busy = false;
          idle_cv.notify_all();
          q_cv.wait(lk, [&] { return quit || !queue.empty(); });
        }
        if (quit) return;
        busy = true;
        if (!queue.empty()) {
          c = std::move(queue.front());
          queue.pop_front();
        }
      }
      try {
        if (c)
          handle(*c);
        else
          batch();
      } catch (const std::exception& e) {
        fail(std::string("the planner stopped: ") + e.what());
      }
    }
  }

  void fail(std::string why) {
    steps_left = 0;
    planner.reset();
    phase = Phase::Error;
    message = std::move(why);
    publish();
  }

  void handle(Command& c) {
    if (auto* l = std::get_if<cmd::Load>(&c)) {
      load(*l);
    } else if (auto* s = std::get_if<cmd::Step>(&c)) {
      if (!pause_flag && !cancel_flag && s->n > 0 && runnable()) {
        steps_left = s->n;
        phase = Phase::Running;
      }
      publish();
    } else if (auto* r = std::get_if<cmd::Run>(&c)) {
      if (!pause_flag && !cancel_flag && runnable()) {
        steps_left = r->max_steps > 0 ? r->max_steps : -1;
        phase = Phase::Running;
      }
      publish();
    } else if (std::holds_alternative<cmd::Pause>(c)) {
      pause_flag = false;
      interrupt = cancel_flag.load();
      stop_running();
      publish();
    } else if (std::holds_alternative<cmd::Cancel>(c)) {
      cancel_flag = false;
      interrupt = pause_flag.load();
      stop_running();
      publish();
    } else if (std::holds_alternative<cmd::Reset>(c)) {
      reset();
      publish();
    } else if (auto* o = std::get_if<cmd::SetOptions>(&c)) {
      options = o->options;
      options_given = true;
      if (!stepped) reset();
      publish();
    } else if (auto* sel = std::get_if<cmd::Select>(&c)) {
      selected = sel->state;
      publish();
    }
  }

  bool runnable() const {
    return planner && planner->status() == hybrid::Status::Running && phase != Phase::Error;
  }

  void stop_running() {
    steps_left = 0;
    if (phase == Phase::Running) phase = Phase::Ready;
  }

  void load(const cmd::Load& l) {
    stop_running();
    planner.reset();
    problem.reset();
    phase = Phase::Loading;
    message.clear();
    diagnostics.clear();
    source = l.files ? l.files->world : l.scenario;
    files = l.files ? *l.files : hybrid::ProblemFiles{};
    clear_views();
    publish();
    auto r = l.files ? hybrid::load_problem(*l.files) : hybrid::load_problem(l.scenario);
    if (auto* ds = std::get_if<hybrid::Diagnostics>(&r)) {
      diagnostics = *ds;
      phase = Phase::Error;
      message = ds->empty() ? "could not load " + source : ds->front().str();
      publish();
      return;
    }
    problem = std::shared_ptr<hybrid::Problem>(std::move(std::get<0>(r)));
    if (!l.files) {
      files.world = problem->scenario.world_file;
      files.domain = problem->scenario.domain_file;
      files.problem = problem->scenario.problem_file;
      files.links = problem->scenario.links_file;
    }
    if (!options_given) options = options_of(problem->scenario.planner);
    reset();
    message = "loaded " + problem->scenario.name + " in " +
              std::to_string(static_cast<int>(problem->load_s * 1000)) + " ms";
    publish();
  }

  void clear_views() {
    ++generation;
    states.clear();
    roadmaps.clear();
    log.clear();
    pending_events.clear();
    series.clear();
    changed_cursor = 0;
    selected = -1;
    plan.reset();
    elapsed = 0;
    checks_per_s = 0;
    stepped = false;
  }

  void reset() {
    stop_running();
    planner.reset();
    clear_views();
    if (!problem) return;
    planner = std::make_unique<hybrid::Planner>(problem->task, problem->model, *problem->checker,
                                                options);
    planner->set_event_sink([this](const std::string& e) { pending_events.push_back(e); });
    roadmaps.resize(planner->roadmaps().size());
    problem->checker->reset_counters();
    checks_at_batch = 0;
    phase = Phase::Ready;
  }

  // ---------------------------------------------------------------- stepping
  /// Steps until the publication interval passed, the requested count is made, the planner
  /// finishes, or a pause / cancel / new command arrives; then publishes.
  void batch() {
    const auto t0 = Clock::now();
    if (!runnable()) {
      stop_running();
      publish();
      return;
    }
    stepped = true;
    const std::uint64_t checks0 = checks();
    // Static roadmaps: built once, before the first step, against the pause / cancel token;
    // an interrupted build is thrown away (a new planner), so a resumed run stays
    // deterministic.
    {
      Budget b;
      b.set_cancel_flag(&interrupt);
      const auto tp = Clock::now();
      planner->prepare(&b);
      if (b.stopped() != Budget::Stop::None) {
        reset();
        publish();
        return;
      }
      elapsed += seconds_since(tp);
    }
    for (;;) {
      if (pause_flag || cancel_flag) break;
      const auto ts = Clock::now();
      const int learning0 = planner->counters().learning_steps;
      const hybrid::Status st = planner->step();
      const double dt = seconds_since(ts);
      elapsed += dt;
      sample(dt, planner->counters().learning_steps != learning0);
      if (steps_left > 0) --steps_left;
      if (st != hybrid::Status::Running) {
        steps_left = 0;
        finish(st);
        break;
      }
      if (steps_left == 0) {
        phase = Phase::Ready;
        break;
      }
      if (seconds_since(t0) >= opt.publish_interval_s) break;
      std::lock_guard lk(q_mu);
      if (!queue.empty()) break;
    }
    const double bt = seconds_since(t0);
    if (bt > 0) checks_per_s = static_cast<double>(checks() - checks0) / bt;
    publish();
  }

  void sample(double dt, bool learning) {
    StepSample s;
    s.step = planner->counters().steps;
    s.states = planner->state_count();
    s.front = planner->front_size();
    for (const roadmap::Roadmap& rm : planner->roadmaps()) {
      s.nodes += static_cast<std::uint64_t>(rm.node_count());
      s.components += rm.component_count();
    }
    s.step_ms = static_cast<float>(dt * 1000);
    s.learning = learning;
    series.push_back(s);
  }

  void finish(hybrid::Status st) {
    if (st == hybrid::Status::Solved) {
      auto pv = std::make_shared<PlanView>();
      pv->result = planner->post_process();
      pv->actions = planner->plan_actions();
      plan = std::move(pv);
      phase = Phase::Solved;
      message = "solved in " + std::to_string(planner->counters().steps) +
                " steps: " + std::to_string(plan->actions.size()) + " actions, " +
                std::to_string(plan->result.coordinated.trajectory.duration()).substr(0, 6) +
                " s of trajectory";
    } else if (st == hybrid::Status::NoPlan) {
      phase = Phase::NoPlan;
      message = "no plan: every state of the front is closed";
    } else {
      phase = Phase::Ready;
      message = std::string("stopped: ") + hybrid::to_string(st);
    }
  }

  // ---------------------------------------------------------------- publication
  void publish() {
    const auto t0 = Clock::now();
    auto s = std::make_shared<Snapshot>();
    s->seq = ++seq;
    s->generation = generation;
    s->phase = phase;
    s->message = message;
    s->diagnostics = diagnostics;
    s->problem = problem;
    s->source = source;
    s->files = files;
    s->options = options;
    s->elapsed_s = elapsed;
    s->checks_per_s = checks_per_s;
    s->selected = selected;
    s->plan = plan;
    if (planner) {
      s->status = planner->status();
      s->counters = planner->counters();
      s->collision_checks = checks();
      // New states, then the ones changed since the last publication.
      const int n = planner->state_count();
      const std::size_t old = states.size();
      for (int i = static_cast<int>(old); i < n; ++i) states.push_back(planner->state_info(i));
      const std::vector<int>& changed = planner->changed_states();
      for (; changed_cursor < changed.size(); ++changed_cursor) {
        const int id = changed[changed_cursor];
        if (static_cast<std::size_t>(id) < old)
          states.set(static_cast<std::size_t>(id), planner->state_info(id));
      }
      s->states = states.publish();
      // Roadmaps: the nodes and edges added since (they are append-only).
      const auto& rms = planner->roadmaps();
      const auto names = planner->roadmap_names();
      s->roadmaps.resize(rms.size());
      for (std::size_t i = 0; i < rms.size(); ++i) {
        roadmaps[i].update(rms[i], i < names.size() ? names[i] : "");
        s->roadmaps[i] = roadmaps[i].publish();
      }
      if (selected >= 0 && selected < n)
        s->detail = std::make_shared<const hybrid::StateDetail>(planner->state_detail(selected));
    }
    for (std::string& e : pending_events)
      if (log.size() < static_cast<std::size_t>(opt.max_log_lines))
        log.push_back(log_line(std::move(e)));
    pending_events.clear();
    s->log = log.publish();
    s->series = series.publish();
    s->publish_us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    {
      std::lock_guard lk(snap_mu);
      snap = std::move(s);
    }
    std::function<void()> cb;
    {
      std::lock_guard lk(cb_mu);
      cb = on_publish;
    }
    if (cb) cb();
  }
};

PlannerSession::PlannerSession(SessionOptions options) : impl_(std::make_unique<Impl>(options)) {}
PlannerSession::~PlannerSession() = default;

void PlannerSession::send(const Command& c) {
  if (std::holds_alternative<cmd::Pause>(c)) {
    impl_->pause_flag = true;
    impl_->interrupt = true;
  }
  if (std::holds_alternative<cmd::Cancel>(c)) {
    impl_->cancel_flag = true;
    impl_->interrupt = true;
    std::lock_guard lk(impl_->q_mu);
    // Queued steps are dropped: a cancel means "stop what was asked".
    std::erase_if(impl_->queue, [](const Command& q) {
      return std::holds_alternative<cmd::Step>(q) || std::holds_alternative<cmd::Run>(q);
    });
  }
  {
    std::lock_guard lk(impl_->q_mu);
    impl_->queue.push_back(c);
  }
  impl_->q_cv.notify_all();
}

std::shared_ptr<const Snapshot> PlannerSession::snapshot() const {
  std::lock_guard lk(impl_->snap_mu);
  return impl_->snap;
}

bool PlannerSession::wait_idle(double timeout_s) {
  std::unique_lock lk(impl_->q_mu);
  return impl_->idle_cv.wait_for(lk, std::chrono::duration<double>(timeout_s),
                                 [&] { return !impl_->busy && impl_->queue.empty(); });
}

void PlannerSession::set_publish_callback(std::function<void()> f) {
  std::lock_guard lk(impl_->cb_mu);
  impl_->on_publish = std::move(f);
}

}  // namespace asymov::ui
