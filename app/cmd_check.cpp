// `asymov check SCENARIO [--path FILE]`: load a scenario (YAML) or an OMPL.app problem (.cfg),
// print a summary, validate the initial state, and with --path check every waypoint of a path
// and the motions between them.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "collision/collision.hpp"
#include "commands.hpp"
#include "common/diagnostic.hpp"
#include "limit_flags.hpp"
#include "pddl/parser.hpp"
#include "pddl_cli.hpp"
#include "world/omplapp.hpp"
#include "world/scenario.hpp"

namespace asymov::app {

namespace {

namespace fs = std::filesystem;
using collision::Checker;
using collision::CollisionModel;
using world::Scenario;

struct CheckArgs {
  std::string scenario, path;
  double resolution = 0;  // metres; 0 = the convention of the input (OMPL.app: 1 % of extent)
  bool continuous = false;
  LimitFlags limits;  // 0: the default (README "Limits")
};

const char* base_name(world::BaseType b) {
  switch (b) {
    case world::BaseType::Fixed:
      return "fixed";
    case world::BaseType::Planar:
      return "planar";
    case world::BaseType::Free:
      return "free";
  }
  return "?";
}

void summary(const Scenario& sc) {
  const world::World& w = sc.world;
  const world::WorldStats s = world::stats(w);
  std::printf("scenario %s (%s)\n", sc.name.c_str(), sc.file.c_str());
  std::printf("  static bodies: %d (%d shapes), triangles: %zu\n", s.statics, s.static_geoms,
              s.triangles);
  std::printf("  robots: %d (%d dofs in all)\n", s.robots, s.dofs);
  for (const auto& r : w.robots) {
    std::printf("    %s: %s base, %zu links, %zu joints, %d dofs\n", r.name.c_str(),
                base_name(r.base), r.links.size(), r.joints.size(), r.dof());
  }
  std::printf("  objects: %d", s.objects);
  for (std::size_t i = 0; i < w.objects.size(); ++i)
    std::printf("%s%s", i ? ", " : " (", w.objects[i].name.c_str());
  std::printf("%s\n", w.objects.empty() ? "" : ")");
  std::printf(
      "  grasps: %d, placements: %d, supports: %d, zones: %d, allowed-collision pairs: "
      "%zu\n",
      s.grasps, s.placements, s.supports, s.zones, w.allowed_collisions.size());
}

int check_pddl(const Scenario& sc) {
  if (sc.domain_file.empty()) return 0;
  auto d = pddl::parse_domain_file(sc.domain_file);
  if (!d.ok()) {
    std::fprintf(stderr, "%s\n", d.error.str().c_str());
    return static_cast<int>(d.error.exit_code());
  }
  std::printf("  domain: %s (%zu actions)\n", d.value->name.c_str(), d.value->actions.size());
  if (sc.problem_file.empty()) return 0;
  auto p = pddl::parse_problem_file(sc.problem_file, *d.value);
  if (!p.ok()) {
    std::fprintf(stderr, "%s\n", p.error.str().c_str());
    return static_cast<int>(p.error.exit_code());
  }
  std::printf("  problem: %s (%zu objects)\n", p.value->name.c_str(), p.value->objects.size());
  return 0;
}

/// Every robot at its initial configuration among the others, every object at its initial
/// pose: a world that starts in collision is bad input.
int check_initial(const Scenario& sc, const Checker& checker) {
  const world::World& w = sc.world;
  int rc = 0;
  for (int r = 0; r < static_cast<int>(w.robots.size()); ++r) {
    collision::CollisionReport rep;
    if (!checker.valid(collision::initial_query(w, r, w.robots[r].initial), &rep)) {
      std::fprintf(stderr, "%s: initial configuration of robot '%s' is invalid: %s\n",
                   sc.world_file.c_str(), w.robots[r].name.c_str(), rep.describe(w).c_str());
      rc = static_cast<int>(ExitCode::BadInput);
    }
  }
  // Grasp contacts (a carried object on its link) within tolerance, over each family's range.
  for (int g = 0; g < static_cast<int>(w.grasps.size()); ++g) {
    const world::Grasp& gr = w.grasps[g];
    for (double t : {gr.lower, 0.5 * (gr.lower + gr.upper), gr.upper}) {
      world::Composition c;
      c.grasp(w, g, t);
      collision::CollisionReport rep;
      if (!checker.attachment_valid(c, &rep)) {
        std::fprintf(stderr,
                     "%s: grasp '%s' of object '%s' by robot '%s' (parameter %g) is invalid: %s "
                     "deeper than the contact tolerance of 5 mm\n",
                     sc.world_file.c_str(), gr.name.c_str(), w.objects[gr.object].name.c_str(),
                     w.robots[gr.robot].name.c_str(), t, rep.describe(w).c_str());
        rc = static_cast<int>(ExitCode::BadInput);
        break;
      }
    }
  }
  const auto objects = collision::initial_objects(w);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    std::vector<collision::ObjectAt> others;
    for (std::size_t k = i + 1; k < objects.size(); ++k) others.push_back(objects[k]);
    collision::CollisionReport rep;
    if (!checker.object_valid(objects[i], others, &rep)) {
      std::fprintf(stderr, "%s: initial pose of object '%s' is invalid: %s\n",
                   sc.world_file.c_str(), w.objects[i].name.c_str(), rep.describe(w).c_str());
      rc = static_cast<int>(ExitCode::BadInput);
    }
  }
  return rc;
}

/// OMPL's segment count for an SE(3) motion: ceil(d / (1 % of the space's extent)), with
/// d = translation distance + quaternion arc, extent = bounds diagonal + π/2.
int ompl_segments(const world::Robot& r, const world::Config& a, const world::Config& b) {
  const double extent = (r.position_max - r.position_min).norm() + 3.14159265358979323846 / 2;
  const Eigen::Vector3d d(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
  double dq = std::abs(a[3] * b[3] + a[4] * b[4] + a[5] * b[5] + a[6] * b[6]);
  const double arc = dq > 1 - 1e-9 ? 0.0 : std::acos(dq);
  return std::max(1, static_cast<int>(std::ceil((d.norm() + arc) / (0.01 * extent))));
}

std::variant<std::vector<world::Config>, world::Diagnostics> read_path(const Scenario& sc,
                                                                       const std::string& file) {
  if (!sc.start.empty()) return world::load_omplapp_path(file);
  return world::Diagnostics{
      Diagnostic::at(Diagnostic::Kind::Unsupported, file, 0, 0,
                     "--path is supported for OMPL.app problems (.cfg); scenario paths come "
                     "with plans")};
}

int check_path(const Scenario& sc, const Checker& checker, const CheckArgs& a) {
  auto loaded = read_path(sc, a.path);
  if (auto* ds = std::get_if<world::Diagnostics>(&loaded)) return report_all(*ds);
  const auto& states = std::get<std::vector<world::Config>>(loaded);
  const world::World& w = sc.world;
  const world::Robot& r = w.robots.front();
  const auto t0 = std::chrono::steady_clock::now();
  collision::Query q = collision::initial_query(w, 0, states.front());
  long checked = 0;
  for (std::size_t i = 0; i < states.size(); ++i) {
    q.q = states[i];
    collision::CollisionReport rep;
    ++checked;
    if (!checker.valid(q, &rep)) {
      std::printf("path %s: waypoint %zu is invalid: %s\n", a.path.c_str(), i + 1,
                  rep.describe(w).c_str());
      return static_cast<int>(ExitCode::InvalidPlan);
    }
  }
  for (std::size_t i = 0; i + 1 < states.size(); ++i) {
    collision::MotionOptions mo;
    if (a.resolution > 0)
      mo.resolution = a.resolution;
    else
      mo.segments = ompl_segments(r, states[i], states[i + 1]);
    mo.in_order = true;  // so the collision reported is the first along the path
    mo.continuous = a.continuous;
    const collision::MotionResult m = checker.motion_valid(q, states[i], states[i + 1], mo);
    checked += m.checked;
    if (!m.valid) {
      std::printf("path %s: motion %zu -> %zu is invalid at %.3f of the way: %s\n", a.path.c_str(),
                  i + 1, i + 2, m.first_invalid, m.report.describe(w).c_str());
      return static_cast<int>(ExitCode::InvalidPlan);
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "path %s: %zu waypoints, %zu motions, %ld configurations checked in %.3f s: "
      "collision-free\n",
      a.path.c_str(), states.size(), states.size() - 1, checked, secs);
  return 0;
}

int run_check(const CheckArgs& a) {
  world::MeshCache meshes(mesh_limits(a.limits));
  auto loaded = world::load_scenario(a.scenario, meshes);
  if (auto* ds = std::get_if<world::Diagnostics>(&loaded)) return report_all(*ds);
  const Scenario& sc = std::get<Scenario>(loaded);
  summary(sc);
  if (int rc = check_pddl(sc)) return rc;
  const CollisionModel model(sc.world);
  const Checker checker(model);
  if (int rc = check_initial(sc, checker)) return rc;
  std::printf("  initial state and grasps: collision-free\n");
  if (!a.path.empty()) return check_path(sc, checker, a);
  return 0;
}

}  // namespace

Runner add_check(CLI::App& app) {
  auto a = std::make_shared<CheckArgs>();
  app.add_option("scenario", a->scenario, "Scenario YAML, world YAML or OMPL.app .cfg")->required();
  app.add_option("--path", a->path,
                 "Path file to check (OMPL.app: one 'x y z qx qy qz qw' per line)");
  app.add_option("--resolution", a->resolution,
                 "Motion-check resolution in metres of swept distance (default: OMPL.app's 1 % "
                 "of the space's extent)")
      ->check(CLI::PositiveNumber);
  add_mesh_limit_flags(app, a->limits);
  app.add_flag("--continuous", a->continuous,
               "Check motions continuously (conservative advancement on distances: nothing "
               "thinner than the resolution is missed) instead of at samples");
  return [a] { return run_check(*a); };
}

}  // namespace asymov::app
