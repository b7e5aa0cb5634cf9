#include "editor/script.hpp"

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace asymov::ui {

namespace {

enum class Arg { Int, Number, Word, Rest };

struct Spec {
  const char* name;
  std::vector<Arg> args;  ///< required arguments (Rest: one or more words, joined)
  int optional = 0;       ///< how many of the trailing ones may be left out
};

const std::vector<Spec>& specs() {
  static const std::vector<Spec> s = {
      {"run-steps", {Arg::Int}, 0},
      {"run", {Arg::Number}, 1},
      {"step", {Arg::Int}, 1},
      {"pause", {}, 0},
      {"reset", {}, 0},
      {"seed", {Arg::Int}, 0},
      {"select-state", {Arg::Int}, 0},
      {"select-body", {Arg::Rest}, 0},
      {"select-node", {Arg::Int, Arg::Int}, 0},
      {"scrub", {Arg::Number}, 0},
      {"toggle-roadmaps", {}, 0},
      {"roadmaps", {Arg::Word}, 0},
      {"camera", {Arg::Word}, 0},
      {"panel", {Arg::Word, Arg::Word}, 0},
      {"tab", {Arg::Word}, 0},
      {"frames", {Arg::Int}, 0},
      {"measure-frames", {Arg::Int}, 0},
      {"load", {Arg::Rest}, 0},
      {"load-trace", {Arg::Rest}, 0},
      {"trace-step", {Arg::Int}, 0},
      {"move-object", {Arg::Word, Arg::Number, Arg::Number, Arg::Number, Arg::Number}, 1},
      {"open-file", {Arg::Word}, 0},
      {"save", {}, 0},
      {"quit", {}, 0},
  };
  return s;
}

// README "Limits": integers fit an int, numbers are finite and within +-1e6 (poses, times),
// and `frames` / `measure-frames` draw at most kMaxFrames.
constexpr long kMaxFrames = 100000;

bool is_int(const std::string& s) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  return end && *end == '\0' && errno == 0 && v >= INT_MIN && v <= INT_MAX;
}
bool is_number(const std::string& s) {
  if (s.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && std::isfinite(v) && std::abs(v) <= 1e6;
}

std::string names() {
  std::string n;
  for (const Spec& s : specs()) n += (n.empty() ? "" : ", ") + std::string(s.name);
  return n;
}

}  // namespace

std::variant<std::vector<ScriptCommand>, std::string> parse_script(const std::string& text) {
  std::vector<ScriptCommand> out;
  std::stringstream in(text);
  std::string piece;
  int position = 0;
  while (std::getline(in, piece, ';')) {
    std::istringstream words(piece);
    ScriptCommand c;
    if (!(words >> c.name)) continue;  // empty command (";;", trailing ';')
    c.position = ++position;
    for (std::string w; words >> w;) c.args.push_back(w);
    c.text = c.name;
    for (const auto& a : c.args) c.text += " " + a;
    const std::string where = "--do: command " + std::to_string(c.position) + " '" + c.text + "': ";
    const Spec* spec = nullptr;
    for (const Spec& s : specs())
      if (c.name == s.name) spec = &s;
    if (!spec) return where + "unknown command '" + c.name + "'; expected one of " + names();
    const int required = static_cast<int>(spec->args.size()) - spec->optional;
    const bool rest = !spec->args.empty() && spec->args.back() == Arg::Rest;
    const int given = static_cast<int>(c.args.size());
    if (given < required || (!rest && given > static_cast<int>(spec->args.size())))
      return where + "takes " +
             (spec->optional ? std::to_string(required) + " to " + std::to_string(spec->args.size())
                             : std::to_string(required)) +
             " argument(s), got " + std::to_string(given);
    if (rest) {  // join the words back into one argument (paths, names with spaces)
      std::string joined;
      for (std::size_t i = spec->args.size() - 1; i < c.args.size(); ++i)
        joined += (joined.empty() ? "" : " ") + c.args[i];
      c.args.resize(spec->args.size() - 1);
      c.args.push_back(joined);
    }
    for (std::size_t i = 0; i < c.args.size() && i < spec->args.size(); ++i) {
      if (spec->args[i] == Arg::Int && !is_int(c.args[i]))
        return where + "argument " + std::to_string(i + 1) + " '" + c.args[i] +
               "' is not an integer";
      if (spec->args[i] == Arg::Number && !is_number(c.args[i]))
        return where + "argument " + std::to_string(i + 1) + " '" + c.args[i] +
               "' is not a finite number within +-1e6";
    }
    if ((c.name == "frames" || c.name == "measure-frames") &&
        (std::strtol(c.args[0].c_str(), nullptr, 10) < 0 ||
         std::strtol(c.args[0].c_str(), nullptr, 10) > kMaxFrames))
      return where + "expected from 0 to " + std::to_string(kMaxFrames) + " frames (the limit)";
    out.push_back(std::move(c));
  }
  return out;
}

const char* script_reference() {
  return "run-steps N          step the search N times and wait for it\n"
         "run [TIMEOUT_S]      run until solved, no plan or the timeout (default 300 s)\n"
         "step [N]             send a step of N (default 1) without waiting\n"
         "pause                pause a run\n"
         "reset                a new search on the loaded problem\n"
         "seed N               set the planner's seed (applied with a reset)\n"
         "select-state K       select search state K (viewport and inspector show it)\n"
         "select-body NAME     select a static body, robot or object by name\n"
         "select-node R N      select node N of roadmap R (its configuration as a ghost)\n"
         "scrub T              show the plan at time T seconds (needs a plan)\n"
         "toggle-roadmaps      show / hide the roadmap overlays\n"
         "roadmaps on|off      show or hide the roadmap overlays\n"
         "camera NAME          scenario, top, iso, front, or 'frame' (the selection)\n"
         "panel NAME on|off    left, right, bottom, tree, inspector\n"
         "tab NAME             bottom tab: timeline, log, plots, planner\n"
         "frames N             draw N more frames\n"
         "measure-frames N     draw N frames while the planner runs flat out, print frame times\n"
         "load FILE            load a scenario\n"
         "load-trace FILE      replay a recorded search (asymov plan --trace)\n"
         "trace-step K         show the replayed search after step K\n"
         "move-object NAME X Y Z [YAW]  edit an object's initial pose (not saved)\n"
         "open-file WHICH      show world, domain, problem or links in the text view\n"
         "save                 save the edited world (atomic) and reload it\n"
         "quit                 end here (window: close without asking; unsaved work is lost)\n";
}

}  // namespace asymov::ui
