// OMPL.app rigid-body problems (`.cfg` + meshes + `.path`), loaded exactly as OMPL.app does
// (../shared/benchmarks/omplapp/README.md): meshes through the node hierarchy, the robot mesh
// re-centred on the mean of its vertices, the environment as is. The problem becomes a world
// with one static body (the environment mesh) and one free-flying robot whose bounds are the
// `volume`; start and goal become configurations `x y z qx qy qz qw`.
//
// `[problem]` is read strictly (every key known, none repeated, every number finite); any
// other section, repeated keys there, comments (`#` or `;`) and blank lines are accepted, as
// OMPL.app's own reader accepts them.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "world/scenario.hpp"

namespace asymov::world {

/// Largest .cfg file read (the limit of a scenario YAML).
inline constexpr std::uintmax_t kMaxCfgBytes = 16ull << 20;

std::variant<Scenario, Diagnostics> load_omplapp(const std::string& cfg_path, MeshCache& meshes);
/// Parses `.cfg` text; `cfg_path` names it in messages, and the meshes are resolved against its
/// folder.
std::variant<Scenario, Diagnostics> parse_omplapp(const std::string& text,
                                                  const std::string& cfg_path, MeshCache& meshes);

/// Reads an OMPL.app path file: one state per line, `x y z qx qy qz qw`; blank lines and
/// trailing spaces are fine; quaternions within 1e-3 of unit length are renormalised.
std::variant<std::vector<std::vector<double>>, Diagnostics> load_omplapp_path(
    const std::string& path);

}  // namespace asymov::world
