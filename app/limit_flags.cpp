#include "limit_flags.hpp"

#include <string>

namespace asymov::app {

namespace {

constexpr std::uint64_t kMaxCount = 1'000'000'000'000ull;  // a sane ceiling for any count

void count_option(CLI::App& app, const char* name, std::uint64_t& out, const std::string& what,
                  std::uint64_t default_value, std::uint64_t most = kMaxCount) {
  app.add_option(name, out,
                 what + " (default " + std::to_string(default_value) + "; README \"Limits\")")
      ->check(CLI::Range(std::uint64_t{1}, most));
}

}  // namespace

void add_ground_limit_flags(CLI::App& app, LimitFlags& f) {
  const task::GroundOptions d;
  count_option(app, "--max-ground-facts", f.ground_facts,
               "Most reachable ground facts (exit 34 beyond; $ASYMOV_GROUND_MAX_FACTS)",
               d.max_facts);
  count_option(app, "--max-ground-operators", f.ground_operators,
               "Most reachable ground operators (exit 34 beyond; $ASYMOV_GROUND_MAX_OPERATORS)",
               d.max_operators);
  count_option(app, "--max-formula-nodes", f.formula_nodes,
               "Most formula nodes made by expanding quantifiers over the objects (exit 34 "
               "beyond; $ASYMOV_GROUND_MAX_FORMULA_NODES)",
               d.max_formula_nodes);
  count_option(app, "--max-ground-size", f.ground_size,
               "Most effects and conditions of all ground operators together (exit 34 beyond; "
               "$ASYMOV_GROUND_MAX_SIZE)",
               d.max_ground_size);
}

void add_mesh_limit_flags(CLI::App& app, LimitFlags& f) {
  const world::MeshLimits d;
  count_option(app, "--max-triangles", f.triangles,
               "Most triangles in one mesh file (exit 34 beyond; $ASYMOV_MESH_MAX_TRIANGLES)",
               d.max_triangles, std::uint64_t{1} << 30);
  count_option(app, "--max-world-triangles", f.world_triangles,
               "Most triangles of all the meshes of one world together (exit 34 beyond; "
               "$ASYMOV_MESH_MAX_WORLD_TRIANGLES)",
               d.max_world_triangles);
}

task::GroundOptions ground_options(const LimitFlags& f) {
  task::GroundOptions o = task::default_ground_options();
  if (f.ground_facts) o.max_facts = f.ground_facts;
  if (f.ground_operators) o.max_operators = f.ground_operators;
  if (f.formula_nodes) o.max_formula_nodes = f.formula_nodes;
  if (f.ground_size) o.max_ground_size = f.ground_size;
  return o;
}

world::MeshLimits mesh_limits(const LimitFlags& f) {
  world::MeshLimits l = world::default_mesh_limits();
  if (f.triangles) l.max_triangles = f.triangles;
  if (f.world_triangles) l.max_world_triangles = f.world_triangles;
  return l;
}

hybrid::LoadOptions load_options(const LimitFlags& f) {
  hybrid::LoadOptions o;
  o.ground = ground_options(f);
  o.mesh = mesh_limits(f);
  return o;
}

}  // namespace asymov::app
