// Where the program's own files are: the folder that holds `assets/` (scenarios, their worlds,
// PDDL and links files, meshes). Looked up at run time, in this order (README "Packaging"):
//  1. $ASYMOV_DATA_DIR, when set and not empty: the folder holding `assets/` (or `assets/`
//     itself). An override that holds no `assets/scenarios` is an error (a warning on stderr,
//     and no folder), never silently replaced by another one;
//  2. installed: `<exe>/../share/asymov-studio` — /usr/bin/asymov finds
//     /usr/share/asymov-studio/assets, wherever the prefix is — or, for the binaries that
//     asymov hands commands to (face.hpp), `<exe>/../../share/asymov-studio` from
//     /usr/libexec/asymov-studio/;
//  3. a source tree: the nearest folder above the executable with `assets/scenarios`
//     (build/<preset>/app/asymov finds the source root, and `../shared/` beside it).
// The executable is /proc/self/exe (symlinks resolved). No path of the build tree is compiled
// in (DESIGN.md "Inputs"). Shaders are not looked up: they are embedded in the binary.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace asymov::app {

/// The folder that holds `assets/` (and, beside it in a source tree, `../shared/`), or empty.
inline std::string project_root() {
  namespace fs = std::filesystem;
  std::error_code ec;
  auto holds_assets = [&ec](const fs::path& p) {
    return fs::is_directory(p / "assets" / "scenarios", ec);
  };
  if (const char* env = std::getenv("ASYMOV_DATA_DIR"); env != nullptr && *env != '\0') {
    const fs::path dir(env);
    if (holds_assets(dir)) return dir.string();
    if (dir.filename() == "assets" && fs::is_directory(dir / "scenarios", ec))
      return dir.parent_path().string();
    if (dir.filename().empty() && dir.parent_path().filename() == "assets" &&
        fs::is_directory(dir / "scenarios", ec))  // ".../assets/"
      return dir.parent_path().parent_path().string();
    std::fprintf(stderr, "asymov: ASYMOV_DATA_DIR=%s holds no assets/scenarios folder\n", env);
    return {};
  }
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return {};
  const fs::path bin = exe.parent_path();
  if (const fs::path installed = bin.parent_path() / "share" / "asymov-studio";
      holds_assets(installed))
    return installed.string();
  if (bin.filename() == "asymov-studio" && bin.parent_path().filename() == "libexec") {
    if (const fs::path installed = bin.parent_path().parent_path() / "share" / "asymov-studio";
        holds_assets(installed))
      return installed.string();
  }
  for (fs::path p = bin; !p.empty() && p != p.root_path(); p = p.parent_path()) {
    if (holds_assets(p)) return p.string();
  }
  return {};
}

}  // namespace asymov::app
