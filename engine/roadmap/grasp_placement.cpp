#include "roadmap/grasp_placement.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "world/composition.hpp"

namespace asymov::roadmap {

namespace {
constexpr double kPi = 3.14159265358979323846;

Eigen::Matrix<double, 6, 1> pose_error(const world::Pose& have, const world::Pose& want) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = have.translation() - want.translation();
  const Eigen::AngleAxisd aa(want.linear().transpose() * have.linear());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

void clamp_into_bounds(const world::Robot& r, world::Config& q) {
  world::normalize(r, q);
  if (r.base == world::BaseType::Planar || r.base == world::BaseType::Free) {
    const int n = r.base == world::BaseType::Planar ? 2 : 3;
    for (int i = 0; i < n; ++i) q[i] = std::clamp(q[i], r.position_min[i], r.position_max[i]);
  }
  std::size_t k = static_cast<std::size_t>(world::base_coords(r.base));
  for (int ji : r.movable_joints()) {
    q[k] = std::clamp(q[k], r.joints[ji].lower, r.joints[ji].upper);
    ++k;
  }
}
}  // namespace

std::optional<world::Config> solve_ik(const world::Robot& r, int link, const world::Pose& target,
                                      world::Config q, int iterations) {
  const int n = r.dof();
  if (n == 0) return std::nullopt;
  clamp_into_bounds(r, q);
  std::vector<world::Pose> poses;
  auto error = [&](const world::Config& c) {
    world::forward_kinematics(r, c, poses);
    return pose_error(poses[link], target);
  };
  Eigen::Matrix<double, 6, 1> e = error(q);
  double lambda = 1e-3;
  for (int it = 0; it < iterations; ++it) {
    if (e.norm() < 1e-9) break;
    Eigen::MatrixXd jac(6, n);
    for (int i = 0; i < n; ++i) {
      world::Config d = q;
      const double h = 1e-7;
      d[i] += h;
      jac.col(i) = (error(d) - e) / h;
    }
    const Eigen::MatrixXd jtj = jac.transpose() * jac;
    const Eigen::VectorXd g = jac.transpose() * e;
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      const Eigen::MatrixXd a = jtj + lambda * Eigen::MatrixXd::Identity(n, n);
      const Eigen::VectorXd step = a.ldlt().solve(-g);
      world::Config c = q;
      for (int i = 0; i < n; ++i) c[i] += step[i];
      clamp_into_bounds(r, c);
      const Eigen::Matrix<double, 6, 1> ec = error(c);
      if (ec.norm() < e.norm()) {
        q = c;
        e = ec;
        lambda = std::max(lambda * 0.3, 1e-9);
        improved = true;
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  if (error(q).head<3>().norm() > 1e-6 || e.tail<3>().norm() > 1e-6) return std::nullopt;
  if (!world::check_bounds(r, q).empty()) return std::nullopt;
  return q;
}

GraspPlacementSampler::GraspPlacementSampler(const collision::Checker& checker, int robot,
                                             int object, std::uint32_t seed)
    : checker_(checker), robot_(robot), object_(object), state_(seed * 0x9E3779B97F4A7C15ull + 1) {
  const world::World& w = checker.world();
  for (int g = 0; g < static_cast<int>(w.grasps.size()); ++g)
    if (w.grasps[g].robot == robot && w.grasps[g].object == object) grasps_.push_back(g);
  for (int p = 0; p < static_cast<int>(w.placements.size()); ++p)
    if (w.placements[p].object == object && w.supports[w.placements[p].support].object != object)
      placements_.push_back(p);
}

double GraspPlacementSampler::uniform() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

std::optional<GraspPlacement> GraspPlacementSampler::sample(
    const std::vector<collision::ObjectAt>& others, int attempts) {
  if (grasps_.empty() || placements_.empty()) return std::nullopt;
  const world::World& w = checker_.world();
  const world::Robot& r = w.robots[robot_];
  std::vector<world::Pose> poses(w.objects.size());
  for (std::size_t i = 0; i < w.objects.size(); ++i) poses[i] = w.objects[i].initial;
  for (const auto& o : others) poses.at(o.object) = o.pose;
  // IK starts put the base within this distance of the object (a forklift's forks reach
  // about 1.5 m ahead of its base; LM walks the rest of the way).
  constexpr double reach = 3.0;
  for (int a = 0; a < attempts; ++a) {
    ++draws_;
    GraspPlacement gp;
    gp.grasp = grasps_[static_cast<std::size_t>(uniform() * grasps_.size())];
    gp.placement = placements_[static_cast<std::size_t>(uniform() * placements_.size())];
    const world::Grasp& g = w.grasps[gp.grasp];
    const world::Placement& pl = w.placements[gp.placement];
    const world::Support& s = w.supports[pl.support];
    gp.t = g.lower + uniform() * (g.upper - g.lower);
    if (s.radius > 0) {
      const double rho = s.radius * std::sqrt(uniform()), phi = 2 * kPi * uniform();
      gp.x = rho * std::cos(phi);
      gp.y = rho * std::sin(phi);
    } else {
      gp.x = s.min.x() + uniform() * (s.max.x() - s.min.x());
      gp.y = s.min.y() + uniform() * (s.max.y() - s.min.y());
    }
    gp.theta = pl.free_rotation ? (2 * uniform() - 1) * kPi : 0;
    gp.object_pose = w.placement_pose(pl, gp.x, gp.y, gp.theta, poses);
    // The link must reach object_pose · grasp(t)⁻¹; start from a random configuration whose
    // base is near the object.
    const world::Pose link_target = gp.object_pose * g.at(gp.t).inverse();
    world::Config seed = world::home_config(r);
    const Eigen::Vector3d c = gp.object_pose.translation();
    if (r.base == world::BaseType::Planar) {
      const double phi = 2 * kPi * uniform(), rho = reach * uniform();
      seed[0] = c.x() + rho * std::cos(phi);
      seed[1] = c.y() + rho * std::sin(phi);
      seed[2] = (2 * uniform() - 1) * kPi;
    } else if (r.base == world::BaseType::Free) {
      for (int i = 0; i < 3; ++i) seed[i] = c[i] + reach * (2 * uniform() - 1);
    }
    std::size_t k = static_cast<std::size_t>(world::base_coords(r.base));
    for (int ji : r.movable_joints())
      seed[k++] = r.joints[ji].lower + uniform() * (r.joints[ji].upper - r.joints[ji].lower);
    auto q = solve_ik(r, g.link, link_target, seed);
    if (!q) continue;
    collision::Query query = collision::query_for(robot_, *q);
    query.composition.grasp(w, gp.grasp, gp.t);
    for (const auto& o : others)
      if (o.object != object_) query.objects.push_back(o);
    const collision::BodyRef obj{collision::BodyRef::Kind::Object, object_, -1};
    if (s.body >= 0)
      query.contacts.push_back({{collision::BodyRef::Kind::Static, s.body, -1}, obj});
    if (s.object >= 0)
      query.contacts.push_back({{collision::BodyRef::Kind::Object, s.object, -1}, obj});
    if (!checker_.attachment_valid(query.composition) || !checker_.valid(query)) continue;
    gp.q = *q;
    return gp;
  }
  return std::nullopt;
}

}  // namespace asymov::roadmap
