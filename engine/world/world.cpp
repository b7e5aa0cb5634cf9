#include "world/world.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

namespace asymov::world {

Pose Grasp::at(double t) const {
  t = std::clamp(t, std::min(lower, upper), std::max(lower, upper));
  Pose m = Pose::Identity();
  if (kind == Kind::Rotation) m.rotate(Eigen::AngleAxisd(t, axis.normalized()));
  if (kind == Kind::Translation) m.translate(t * axis.normalized());
  return base * m;
}

bool Support::contains(double x, double y, double margin) const {
  if (radius > 0) return std::hypot(x, y) <= radius - margin;
  return x >= min.x() + margin && x <= max.x() - margin && y >= min.y() + margin &&
         y <= max.y() - margin;
}

namespace {
template <class V>
int find_name(const V& v, const std::string& n) {
  for (int i = 0; i < static_cast<int>(v.size()); ++i)
    if (v[i].name == n) return i;
  return -1;
}
}  // namespace

int World::robot_index(const std::string& n) const {
  return find_name(robots, n);
}
int World::object_index(const std::string& n) const {
  return find_name(objects, n);
}
int World::static_index(const std::string& n) const {
  return find_name(statics, n);
}
int World::support_index(const std::string& n) const {
  return find_name(supports, n);
}
int World::zone_index(const std::string& n) const {
  return find_name(zones, n);
}

bool World::collision_allowed(const BodyRef& a, const BodyRef& b) const {
  for (const auto& [x, y] : allowed_collisions)
    if ((x == a && y == b) || (x == b && y == a)) return true;
  return false;
}

Pose World::support_pose(int s, const std::vector<Pose>& object_poses) const {
  const Support& sp = supports.at(s);
  if (sp.object < 0) return sp.frame;
  const Pose& op = sp.object < static_cast<int>(object_poses.size())
                       ? object_poses[sp.object]
                       : objects.at(sp.object).initial;
  return op * sp.frame;
}

Pose World::placement_pose(const Placement& p, double x, double y, double theta,
                           const std::vector<Pose>& object_poses) const {
  Pose local = Pose::Identity();
  local.translate(Eigen::Vector3d(x, y, 0));
  if (p.free_rotation) local.rotate(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
  return support_pose(p.support, object_poses) * local * p.rest;
}

int World::resting_placement(int object, const Pose& pose, const std::vector<Pose>& object_poses,
                             double tol) const {
  for (int i = 0; i < static_cast<int>(placements.size()); ++i) {
    const Placement& p = placements[i];
    if (p.object != object) continue;
    const Pose local = support_pose(p.support, object_poses).inverse() * pose * p.rest.inverse();
    const Eigen::Vector3d t = local.translation();
    if (std::abs(t.z()) > tol) continue;
    if ((local.linear().col(2) - Eigen::Vector3d::UnitZ()).norm() > tol) continue;
    if (!p.free_rotation) {
      // θ = 0, or a rotation the object's symmetry makes the same (a pallet turned round).
      const int sym = std::max(1, objects[object].symmetry);
      // The sym turns' rotation matrices, computed once per order (the search asks for every
      // grasp∩placement whose objects moved).
      thread_local std::map<int, std::vector<Eigen::Matrix3d>> turns;
      std::vector<Eigen::Matrix3d>& rzs = turns[sym];
      if (rzs.empty())
        for (int k = 0; k < sym; ++k)
          rzs.push_back(
              Eigen::AngleAxisd(2 * 3.14159265358979323846 * k / sym, Eigen::Vector3d::UnitZ())
                  .toRotationMatrix());
      bool ok = false;
      for (int k = 0; k < sym && !ok; ++k) ok = (local.linear() - rzs[k]).norm() <= tol;
      if (!ok) continue;
    }
    if (!supports[p.support].contains(t.x(), t.y())) continue;
    return i;
  }
  return -1;
}

WorldStats stats(const World& w) {
  WorldStats s;
  auto count = [&](const std::vector<Geom>& gs) {
    for (const Geom& g : gs)
      if (const auto* m = std::get_if<Mesh>(&g.shape)) s.triangles += m->mesh->triangles.size();
  };
  s.statics = static_cast<int>(w.statics.size());
  for (const auto& b : w.statics) {
    s.static_geoms += static_cast<int>(b.collision.size());
    count(b.collision);
  }
  s.robots = static_cast<int>(w.robots.size());
  for (const auto& r : w.robots) {
    s.dofs += r.dof();
    s.links += static_cast<int>(r.links.size());
    for (const auto& l : r.links) count(l.collision);
  }
  s.objects = static_cast<int>(w.objects.size());
  for (const auto& o : w.objects) count(o.collision);
  s.grasps = static_cast<int>(w.grasps.size());
  s.placements = static_cast<int>(w.placements.size());
  s.supports = static_cast<int>(w.supports.size());
  s.zones = static_cast<int>(w.zones.size());
  return s;
}

}  // namespace asymov::world
