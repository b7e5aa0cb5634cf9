#include "limit_flags.hpp"

#include <cstdint>

namespace asymov::app {

void add_mesh_limit_flags(CLI::App& app, LimitFlags& f) {
  const world::MeshLimits d;
  add_count_flag(app, "--max-triangles", f.triangles,
                 "Most triangles in one mesh file (exit 34 beyond; $ASYMOV_MESH_MAX_TRIANGLES)",
                 d.max_triangles, std::uint64_t{1} << 30);
  add_count_flag(app, "--max-world-triangles", f.world_triangles,
                 "Most triangles of all the meshes of one world together (exit 34 beyond; "
                 "$ASYMOV_MESH_MAX_WORLD_TRIANGLES)",
                 d.max_world_triangles);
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
