#include "session/events.hpp"

#include <cstdlib>
#include <string>

namespace asymov::ui {
namespace {

std::string str(const nlohmann::json& e, const char* key) {
  const auto it = e.find(key);
  if (it == e.end()) return "";
  if (it->is_string()) return it->get<std::string>();
  return it->dump();
}

/// Why a body was re-instantiated (traces before the `as` field say nothing).
std::string as_what(const nlohmann::json& e) {
  const std::string as = str(e, "as");
  if (as == "blocker") return " out of the way";
  if (as == "placement") return " to another placement";
  return "";
}

std::string state(const nlohmann::json& e, const char* key = "state") {
  return "state " + str(e, key);
}

}  // namespace

LogLine log_line(std::string json) {
  LogLine l;
  // The planner writes `"step": N` and `"event": "NAME"` (planner.cpp emit()); anything else is
  // still shown, as its JSON.
  if (const auto p = json.find("\"step\": "); p != std::string::npos)
    l.step = std::atoi(json.c_str() + p + 8);
  if (const auto p = json.find("\"event\": \""); p != std::string::npos) {
    const auto q = json.find('"', p + 10);
    if (q != std::string::npos) l.event = json.substr(p + 10, q - p - 10);
  }
  l.json = std::move(json);
  return l;
}

std::string log_text(const LogLine& l) {
  const nlohmann::json j = nlohmann::json::parse(l.json, nullptr, false);
  return j.is_discarded() ? l.json : describe_event(j);
}

std::string describe_event(const nlohmann::json& e) {
  struct {
    std::string text;
  } l;
  const std::string ev = e.value("event", std::string("?"));
  if (ev == "state-selected") {
    l.text = "selected " + state(e) + " (h " + str(e, "h") + ")";
  } else if (ev == "actions-evaluated") {
    int applicable = 0, pending = 0;
    if (const auto it = e.find("actions"); it != e.end() && it->is_array())
      for (const auto& a : *it) {
        const std::string s = a.value("status", std::string());
        if (s == "pending")
          ++pending;
        else if (s != "duplicate" && a.value("action", std::string()) != "learn")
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
    l.text = "re-instantiated " + str(e, "body") + as_what(e) + " at step " + str(e, "at_step") +
             " (" + str(e, "action") + "), " + str(e, "revalidated") + " motions re-validated";
  } else if (ev == "reinstantiation-failed") {
    l.text = "re-instantiating " + str(e, "body") + as_what(e) + " at step " + str(e, "at_step") +
             " failed (" + str(e, "candidates") + " candidates)";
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
  return l.text;
}

}  // namespace asymov::ui
