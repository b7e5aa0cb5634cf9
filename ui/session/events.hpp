// The planner's events (asymov-trace/1, assets/README.md "Trace files") as step-log lines:
// shared by the live session and the trace replay, so both logs read the same.
#pragma once

#include <nlohmann/json.hpp>

#include "session/session.hpp"

namespace asymov::ui {

/// A readable one-line summary of one event.
std::string describe_event(const nlohmann::json& e);

}  // namespace asymov::ui
