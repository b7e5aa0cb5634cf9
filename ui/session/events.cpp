#include "session/events.hpp"

#include <string>

namespace asymov::ui {
namespace {

std::string str(const nlohmann::json& e, const char* key) {
  const auto it = e.find(key);
  if (it == e.end()) return "";
  if (it->is_string()) return it->get<std::string>();
  return it->dump();
}

std::string state(const nlohmann::json& e, const char* key = "state") {
  return "state " + str(e, key);
}

}  // namespace

LogLine describe_event(const nlohmann::json& e) {
  LogLine l;
  l.step = e.value("step", 0);
  l.event = e.value("event", std::string("?"));
  const std::string& ev = l.event;
  if (ev == "state-selected") {
    l.text = "selected " + state(e) + " (h " + str(e, "h") + ")";
  } else if (ev == "actions-evaluated") {
    int applicable = 0, pending = 0;
    if (const auto it = e.find("actions"); it != e.end() && it->is_array())
      for (const auto& a : *it) {
        const std::string s = a.value("status", std::string());
        if (s == "pending")
          ++pending;
        else if (a.value("action", std::string()) != "learn")
          ++applicable;
      }
    l.text = state(e) + ": " + std::to_string(applicable) + " applicable, " +
             std::to_string(pending) + " pending";
  } else if (ev == "action-chosen") {
    l.text = "chose " + str(e, "action") + " (value " + str(e, "value") + ")";
  } else if (ev == "learning") {
    l.text = "learning from " + state(e) + ": +" + str(e, "nodes") + " nodes, +" + str(e, "edges") +
             " edges, success " + str(e, "success");
  } else if (ev == "state-added") {
    l.text = "added " + state(e) + " <- " + str(e, "parent") + " by " + str(e, "action") + " (h " +
             str(e, "h") + ", g " + str(e, "g") + ")";
    if (e.value("revision", 0) > 0) l.text += ", earlier positions re-instantiated";
  } else if (ev == "pending") {
    l.text = state(e) + ": " + str(e, "action") + " pending: " + str(e, "reason");
  } else if (ev == "pending-reenabled") {
    l.text = state(e) + ": " + str(e, "action") + " reconsidered (its roadmaps grew)";
  } else if (ev == "validation-failed") {
    l.text = state(e) + ": " + str(e, "action") + " failed validation: " + str(e, "reason");
  } else if (ev == "reinstantiated") {
    l.text = "re-instantiated " + str(e, "body") + " at step " + str(e, "at_step") + " (" +
             str(e, "action") + "), " + str(e, "revalidated") + " motions re-validated";
  } else if (ev == "reinstantiation-failed") {
    l.text = "re-instantiating " + str(e, "body") + " at step " + str(e, "at_step") + " failed (" +
             str(e, "candidates") + " candidates)";
  } else if (ev == "duplicate") {
    l.text =
        state(e) + ": " + str(e, "action") + " reaches a known state (" + str(e, "same_as") + ")";
  } else if (ev == "state-closed") {
    l.text = "closed " + state(e) + " (nothing left to try)";
  } else if (ev == "goal-reached") {
    l.text = "goal reached: " + state(e) + " at depth " + str(e, "depth");
  } else if (ev == "no-plan") {
    l.text = "no plan: " + str(e, "reason");
  } else if (ev == "static-roadmaps") {
    l.text = "static roadmaps built";
  } else if (ev == "error") {
    l.text = "error: " + str(e, "message");
  } else {
    l.text = e.dump();
  }
  return l;
}

}  // namespace asymov::ui
