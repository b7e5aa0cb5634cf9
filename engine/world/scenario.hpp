// The scenario bundle (DESIGN.md "Inputs") and its loaders.
//
// A scenario is a small YAML file naming a world file, the PDDL domain and problem, the links
// file, planner defaults and a camera; the world file holds the geometry (assets/README.md is
// the reference of both formats, with a complete example). An OMPL.app `.cfg` is loaded as a
// scenario too (omplapp.hpp). Paths are relative to the file that names them.
//
// Loaders are factories: they return a whole Scenario or every error they found, each located
// as `file:line:col` — never a half-built world.
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "common/diagnostic.hpp"
#include "world/mesh_loader.hpp"
#include "world/world.hpp"

namespace asymov::world {

struct PlannerDefaults {
  std::uint64_t seed = 1;
  std::string heuristic = "hybrid";      ///< hybrid | symbolic | none
  std::string strategy = "plan-guided";  ///< plan-guided | uniform
};

struct Camera {
  Eigen::Vector3d eye{6, -8, 6}, target{0, 0, 0}, up{0, 0, 1};
  double fov_deg = 45;
};

struct Scenario {
  std::string name;
  std::string file;         ///< the scenario file itself
  std::string world_file;   ///< absolute or relative to the working directory, resolved
  std::string domain_file;  ///< empty when the scenario names none
  std::string problem_file;
  std::string links_file;
  PlannerDefaults planner;
  Camera camera;
  World world;
  /// For OMPL.app problems: the robot's start and goal configurations; empty otherwise.
  std::vector<double> start, goal;
};

using Diagnostics = std::vector<Diagnostic>;

/// Loads a scenario YAML (which names a world YAML), or a world YAML directly (a file with a
/// top-level `static`, `robots` or `objects` key and no `world` key), or an OMPL.app `.cfg`.
std::variant<Scenario, Diagnostics> load_scenario(const std::string& path, MeshCache& meshes);

/// Loads only a world YAML.
std::variant<World, Diagnostics> load_world(const std::string& path, MeshCache& meshes);

/// Parses a world YAML given as text (`file` is used in messages and to resolve paths).
std::variant<World, Diagnostics> parse_world(const std::string& text, const std::string& file,
                                             MeshCache& meshes);

}  // namespace asymov::world
