// TraceReplay: an asymov-trace/1 file (one JSON object a line, written by `asymov plan
// --trace`) turned into one snapshot per step. The search tree follows the state-added,
// state-closed and goal-reached events, the pending counts the actions-evaluated ("pending"),
// pending and pending-reenabled events; successive snapshots share their chunks, so the whole
// replay costs little more than the last snapshot.
#include <algorithm>
#include <fstream>
#include <sstream>

#include "session/events.hpp"
#include "session/session.hpp"

namespace asymov::ui {

std::variant<TraceReplay, std::string> TraceReplay::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return path + ": cannot open the trace file";
  TraceReplay t;
  t.path_ = path;
  ChunkedBuilder<hybrid::StateInfo, 512> states;
  ChunkedBuilder<LogLine, 1024> log;
  ChunkedBuilder<StepSample, 1024> series;
  hybrid::StateInfo root;
  root.id = 0;
  states.push_back(root);
  hybrid::Counters counters;
  int front = 1;
  std::uint64_t nodes = 0;
  bool solved = false, no_plan = false;
  std::string reached;

  auto snapshot = [&](int step) {
    auto s = std::make_shared<Snapshot>();
    s->seq = static_cast<std::uint64_t>(step) + 1;
    s->generation = 1;
    s->phase = step == 0 ? Phase::Ready
               : solved  ? Phase::Solved
               : no_plan ? Phase::NoPlan
                         : Phase::Ready;
    s->message = "trace " + path + ": step " + std::to_string(step) + reached;
    s->source = path;
    s->status = solved    ? hybrid::Status::Solved
                : no_plan ? hybrid::Status::NoPlan
                          : hybrid::Status::Running;
    s->counters = counters;
    s->counters.steps = step;
    s->counters.states = static_cast<int>(states.size()) - 1;
    s->counters.nodes = nodes;
    s->states = states.publish();
    s->log = log.publish();
    s->series = series.publish();
    return s;
  };

  std::string line;
  int lineno = 0, step = 0;
  auto close_step = [&]() {
    if (step == 0) {
      t.at_step_.push_back(snapshot(0));
      return;
    }
    StepSample smp;
    smp.step = step;
    smp.states = static_cast<int>(states.size());
    smp.front = front;
    smp.nodes = nodes;
    series.push_back(smp);
    t.at_step_.push_back(snapshot(step));
  };
  auto set = [&](int id, auto&& change) {
    if (id < 0 || static_cast<std::size_t>(id) >= states.size()) return false;
    hybrid::StateInfo i = states[static_cast<std::size_t>(id)];
    const bool was_open = !i.closed && !i.goal;
    change(i);
    front += (!i.closed && !i.goal ? 1 : 0) - (was_open ? 1 : 0);
    states.set(static_cast<std::size_t>(id), i);
    return true;
  };
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    const nlohmann::json e = nlohmann::json::parse(line, nullptr, false);
    const std::string where = path + ":" + std::to_string(lineno) + ": ";
    if (e.is_discarded() || !e.is_object())
      return where + "not a JSON object; expected one event a line";
    if (e.value("schema", std::string()) != "asymov-trace/1")
      return where + "schema '" + e.value("schema", std::string()) +
             "'; expected \"asymov-trace/1\"";
    const int es = e.value("step", 0);
    if (es < step)
      return where + "step " + std::to_string(es) + " after step " + std::to_string(step) +
             "; expected steps in order";
    while (step < es) {
      close_step();
      ++step;
    }
    const std::string ev = e.value("event", std::string());
    const int sid = e.value("state", -1);
    if (ev == "state-added") {
      hybrid::StateInfo i;
      i.id = sid;
      i.parent = e.value("parent", -1);
      i.action = e.value("action", std::string());
      i.h = e.value("h", 0.0);
      i.g = e.value("g", 0.0);
      i.depth = e.value("depth", 0);
      i.revision = e.value("revision", 0);
      i.closed = i.h >= 1e300;  // h infinite (written 1e308): closed when added
      if (sid != static_cast<int>(states.size()))
        return where + "state " + std::to_string(sid) + " added; expected state " +
               std::to_string(states.size()) + " (states are numbered in order)";
      states.push_back(i);
      front += !i.closed;
    } else if (ev == "state-selected") {
      // The root's h is first written here (it is not added by an event of its own).
      set(sid, [&](hybrid::StateInfo& i) { i.h = e.value("h", i.h); });
    } else if (ev == "state-closed") {
      set(sid, [](hybrid::StateInfo& i) { i.closed = true; });
    } else if (ev == "goal-reached") {
      set(sid, [](hybrid::StateInfo& i) { i.goal = true; });
      solved = true;
      reached = ", goal reached (state " + std::to_string(sid) + ")";
    } else if (ev == "no-plan") {
      no_plan = true;
    } else if (ev == "pending" || ev == "pending-reenabled") {
      const bool added = ev == "pending";
      set(sid,
          [&](hybrid::StateInfo& i) { i.pending = std::max(0, i.pending + (added ? 1 : -1)); });
      PendingEvent p;
      p.step = step;
      p.state = sid;
      p.added = added;
      p.info.action = e.value("action", std::string());
      p.info.why = e.value("reason", std::string());
      t.pending_.push_back(std::move(p));
    } else if (ev == "actions-evaluated") {
      if (const auto it = e.find("actions"); it != e.end() && it->is_array())
        for (const auto& a : *it)
          if (a.value("status", std::string()) == "pending") {
            set(sid, [](hybrid::StateInfo& i) { ++i.pending; });
            PendingEvent p;
            p.step = step;
            p.state = sid;
            p.info.action = a.value("action", std::string());
            p.info.why = a.value("targets", 0) == 0 ? "no target node yet" : "target not connected";
            t.pending_.push_back(std::move(p));
          }
    } else if (ev == "learning") {
      ++counters.learning_steps;
      nodes += e.value("nodes", 0ull);
    } else if (ev == "static-roadmaps") {
      if (const auto it = e.find("roadmaps"); it != e.end() && it->is_array())
        for (const auto& r : *it) nodes += r.value("nodes", 0ull);
    } else if (ev == "validation-failed") {
      ++counters.validation_failures;
    } else if (ev == "reinstantiated") {
      ++counters.reinstantiations;
    }
    log.push_back(log_line(line));
  }
  close_step();
  if (lineno == 0) return path + ":1: empty trace; expected asymov-trace/1 events";
  return t;
}

std::shared_ptr<const Snapshot> TraceReplay::at(int k, int selected) const {
  k = std::clamp(k, 0, steps());
  const std::shared_ptr<const Snapshot>& base = at_step_[static_cast<std::size_t>(k)];
  if (selected < 0 || static_cast<std::size_t>(selected) >= base->states.size()) return base;
  auto s = std::make_shared<Snapshot>(*base);  // chunks are shared, not copied
  s->selected = selected;
  auto d = std::make_shared<hybrid::StateDetail>();
  d->info = base->states[static_cast<std::size_t>(selected)];
  for (const PendingEvent& p : pending_) {
    if (p.step > k) break;
    if (p.state != selected) continue;
    if (p.added) {
      d->pending.push_back(p.info);
    } else {
      for (auto it = d->pending.begin(); it != d->pending.end(); ++it)
        if (it->action == p.info.action) {
          d->pending.erase(it);
          break;
        }
    }
  }
  s->detail = std::move(d);
  return s;
}

}  // namespace asymov::ui
