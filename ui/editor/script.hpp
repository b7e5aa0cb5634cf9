// The editor's script language (`asymov edit --headless --do "COMMANDS"`): `;`-separated
// commands, each a name and whitespace-separated arguments. Parsed and checked completely
// before anything runs, so a typo fails fast with the command's name and position.
#pragma once

#include <string>
#include <variant>
#include <vector>

namespace asymov::ui {

struct ScriptCommand {
  std::string name;
  std::vector<std::string> args;
  int position = 0;  ///< 1-based index in the script
  std::string text;  ///< the command as written (for messages)
};

/// The commands, or an error message naming the bad command and its position.
std::variant<std::vector<ScriptCommand>, std::string> parse_script(const std::string& text);

/// One line per command: "name ARGS  what it does" (README "The editor", --help).
const char* script_reference();

}  // namespace asymov::ui
