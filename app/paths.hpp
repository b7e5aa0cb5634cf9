// Where the program's own files are: found relative to the executable (build tree: the
// source root above build/<preset>/app; installed: <prefix>/share/asymov), never through the
// build directory's path baked in at compile time (DESIGN.md "Inputs").
#pragma once

#include <filesystem>
#include <string>
#include <system_error>

namespace asymov::app {

/// The folder that holds `assets/` (and, beside it in a source tree, `../shared/`), or empty.
inline std::string project_root() {
  std::error_code ec;
  std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  for (std::filesystem::path p = exe.parent_path(); !p.empty() && p != p.root_path();
       p = p.parent_path()) {
    if (std::filesystem::is_directory(p / "assets" / "scenarios", ec)) return p.string();
    if (std::filesystem::is_directory(p / "share" / "asymov" / "assets", ec))
      return (p / "share" / "asymov").string();
  }
  return {};
}

}  // namespace asymov::app
