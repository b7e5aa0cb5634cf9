#include "world/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "world/pose_product.hpp"

namespace asymov::world {

namespace {
constexpr double kPi = 3.14159265358979323846;

double wrap(double a) {
  // fmod(x, 2 pi) is x itself for |x| < 2 pi (fmod is exact): skip the call there, the same
  // result bit for bit (the metric and interpolate() call this for every motion sample).
  const double x = a + kPi;
  a = std::abs(x) < 2 * kPi ? x : std::fmod(x, 2 * kPi);
  if (a <= 0) a += 2 * kPi;
  return a - kPi;
}

Eigen::Quaterniond quat(const Config& q) {
  return Eigen::Quaterniond(q[6], q[3], q[4], q[5]);  // stored x y z w
}

double shape_radius(const Geom& g) {
  const double off = g.origin.translation().norm();
  return std::visit(
      [&](const auto& s) -> double {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Box>) return off + 0.5 * s.size.norm();
        if constexpr (std::is_same_v<T, Cylinder>)
          return off + std::hypot(s.radius, 0.5 * s.length);
        if constexpr (std::is_same_v<T, Sphere>) return off + s.radius;
        if constexpr (std::is_same_v<T, Capsule>) return off + s.radius + 0.5 * s.length;
        if constexpr (std::is_same_v<T, Mesh>) {
          double r = 0;
          for (const auto& v : s.mesh->vertices)
            r = std::max(r, (g.origin * v.cwiseProduct(s.scale)).norm());
          return r;
        }
      },
      g.shape);
}
}  // namespace

void add_bounds(const std::vector<Geom>& shapes, const Pose& at, Eigen::AlignedBox3d& box) {
  constexpr double kRound = 1.02;
  for (const Geom& g : shapes) {
    const Pose p = at * g.origin;
    // The box's eight corners, extreme along each world axis where every term of the rotation
    // times the half sizes counts positively: the bounds of the corners without transforming
    // them one by one.
    auto corners = [&](const Eigen::Vector3d& half) {
      const Eigen::Vector3d ext = p.linear().cwiseAbs() * half;
      box.extend(p.translation() - ext);
      box.extend(p.translation() + ext);
    };
    std::visit(
        [&](const auto& s) {
          using T = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<T, Box>) corners(0.5 * s.size);
          // Round shapes 2 % wider: the collision model may tessellate them into meshes
          // circumscribing them (ModelOptions::cylinders_as_meshes: 32 sides, 1 % out).
          if constexpr (std::is_same_v<T, Cylinder>)
            corners(Eigen::Vector3d(kRound * s.radius, kRound * s.radius, 0.5 * s.length));
          if constexpr (std::is_same_v<T, Sphere>)
            corners(Eigen::Vector3d::Constant(kRound * s.radius));
          if constexpr (std::is_same_v<T, Capsule>)
            corners(Eigen::Vector3d(kRound * s.radius, kRound * s.radius,
                                    0.5 * s.length + kRound * s.radius));
          if constexpr (std::is_same_v<T, Mesh>)
            for (const auto& v : s.mesh->vertices) box.extend(p * v.cwiseProduct(s.scale));
        },
        g.shape);
  }
}

double link_radius(const Link& l) {
  double r = 0;
  for (const Geom& g : l.collision) r = std::max(r, shape_radius(g));
  return r;
}

namespace {
/// Whether p is the identity bit for bit (every entry +0 or 1).
bool is_identity(const Pose& p) {
  static const Pose kIdentity = Pose::Identity();
  return std::memcmp(p.matrix().data(), kIdentity.matrix().data(), sizeof(double) * 16) == 0;
}
}  // namespace

Pose base_pose(const Robot& r, const Config& q) {
  if (r.base == BaseType::Planar && is_identity(r.base_origin)) {
    // What the general case below computes from the identity, spelled out (forward
    // kinematics runs at every motion sample): translate() adds I * (x, y, 0) and rotate()
    // multiplies I by AngleAxis(θ, z).toRotationMatrix(), Eigen's formula with the axis
    // (0, 0, 1). Products of I add only exact zeros to each entry, so they give the entries
    // back, zeros as +0; so does 0 + x here. test_kinematics compares the two bit for bit.
    const double s = std::sin(q[2]), c = std::cos(q[2]);
    const double c1 = 1.0 - c;  // (1 - c) * axis.z
    Pose p;
    Eigen::Matrix4d& m = p.matrix();
    m(0, 0) = 0.0 + c;
    m(1, 0) = 0.0 + s;
    m(2, 0) = 0.0;
    m(0, 1) = 0.0 - s;
    m(1, 1) = 0.0 + c;
    m(2, 1) = 0.0;
    m(0, 2) = 0.0;
    m(1, 2) = 0.0;
    m(2, 2) = c1 + c;
    m(0, 3) = 0.0 + q[0];
    m(1, 3) = 0.0 + q[1];
    m(2, 3) = 0.0;
    m(3, 0) = m(3, 1) = m(3, 2) = 0.0;
    m(3, 3) = 1.0;
    return p;
  }
  Pose p = r.base_origin;
  if (r.base == BaseType::Planar) {
    p.translate(Eigen::Vector3d(q[0], q[1], 0));
    p.rotate(Eigen::AngleAxisd(q[2], Eigen::Vector3d::UnitZ()));
  } else if (r.base == BaseType::Free) {
    p.translate(Eigen::Vector3d(q[0], q[1], q[2]));
    p.rotate(quat(q).normalized());
  }
  return p;
}

Eigen::Vector3d base_position(const Robot& r, const Config& q) {
  // base_pose()'s translation column for the planar base at the identity origin.
  if (r.base == BaseType::Planar && is_identity(r.base_origin))
    return {0.0 + q[0], 0.0 + q[1], 0.0};
  return base_pose(r, q).translation();
}

void forward_kinematics(const Robot& r, const Config& q, std::vector<Pose>& out) {
  out.resize(r.links.size());
  out[0] = base_pose(r, q);
  std::size_t k = static_cast<std::size_t>(base_coords(r.base));
  for (const Joint& j : r.joints) {
    Pose p = pose_product(out[j.parent], j.origin);
    if (j.type == JointType::Revolute) {
      p.rotate(Eigen::AngleAxisd(q[k++], j.axis));
    } else if (j.type == JointType::Prismatic) {
      p.translate(q[k++] * j.axis);
    }
    out[j.child] = p;
  }
}

std::vector<Pose> forward_kinematics(const Robot& r, const Config& q) {
  std::vector<Pose> out;
  forward_kinematics(r, q, out);
  return out;
}

Config home_config(const Robot& r) {
  Config q(static_cast<std::size_t>(r.dof()), 0.0);
  if (r.base == BaseType::Planar) {
    q[0] = std::clamp(0.0, r.position_min.x(), r.position_max.x());
    q[1] = std::clamp(0.0, r.position_min.y(), r.position_max.y());
  } else if (r.base == BaseType::Free) {
    for (int i = 0; i < 3; ++i) q[i] = std::clamp(0.0, r.position_min[i], r.position_max[i]);
    q[6] = 1;
  }
  std::size_t k = static_cast<std::size_t>(base_coords(r.base));
  for (int ji : r.movable_joints()) {
    const Joint& j = r.joints[ji];
    q[k++] = std::clamp(0.0, j.lower, j.upper);
  }
  return q;
}

std::string check_bounds(const Robot& r, const Config& q) {
  // Called for every collision query: the message stream is built only on failure.
  if (static_cast<int>(q.size()) != r.dof()) {
    std::ostringstream os;
    os << "robot '" << r.name << "' has " << r.dof() << " configuration coordinates, got "
       << q.size();
    return os.str();
  }
  for (std::size_t i = 0; i < q.size(); ++i)
    if (!std::isfinite(q[i])) {
      std::ostringstream os;
      os << "coordinate " << i << " of robot '" << r.name << "' is not a finite number";
      return os.str();
    }
  const double tol = 1e-9;
  if (r.base == BaseType::Planar || r.base == BaseType::Free) {
    const int n = r.base == BaseType::Planar ? 2 : 3;
    for (int i = 0; i < n; ++i)
      if (q[i] < r.position_min[i] - tol || q[i] > r.position_max[i] + tol) {
        std::ostringstream os;
        os << "base "
           << "xyz"[i] << " = " << q[i] << " of robot '" << r.name << "' is outside its bounds ["
           << r.position_min[i] << ", " << r.position_max[i] << "]";
        return os.str();
      }
  }
  if (r.base == BaseType::Free && std::abs(quat(q).norm() - 1) > 1e-6) {
    std::ostringstream os;
    os << "base orientation of robot '" << r.name << "' is not a unit quaternion";
    return os.str();
  }
  std::size_t k = static_cast<std::size_t>(base_coords(r.base));
  for (const Joint& j : r.joints) {  // the movable ones, in order, without a list of them
    if (j.type == JointType::Fixed) continue;
    if (q[k] < j.lower - tol || q[k] > j.upper + tol) {
      std::ostringstream os;
      os << "joint '" << j.name << "' of robot '" << r.name << "' = " << q[k]
         << " is outside its limits [" << j.lower << ", " << j.upper << "]";
      return os.str();
    }
    ++k;
  }
  return {};
}

void normalize(const Robot& r, Config& q) {
  if (r.base == BaseType::Planar) q[2] = wrap(q[2]);
  if (r.base == BaseType::Free) {
    Eigen::Quaterniond o = quat(q).normalized();
    q[3] = o.x(), q[4] = o.y(), q[5] = o.z(), q[6] = o.w();
  }
}

Config interpolate(const Robot& r, const Config& a, const Config& b, double s) {
  Config out;
  interpolate(r, a, b, s, out);
  return out;
}

void interpolate(const Robot& r, const Config& a, const Config& b, double s, Config& out) {
  out.resize(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) out[i] = a[i] + s * (b[i] - a[i]);
  if (r.base == BaseType::Planar) out[2] = wrap(a[2] + s * wrap(b[2] - a[2]));
  if (r.base == BaseType::Free) {
    const Eigen::Quaterniond o = quat(a).normalized().slerp(s, quat(b).normalized());
    out[3] = o.x(), out[4] = o.y(), out[5] = o.z(), out[6] = o.w();
  }
}

SweptMetric::SweptMetric(const Robot& r, const std::vector<double>* link_extra) : base_(r.base) {
  // reach[l]: largest distance from link l's frame to any point of l or its descendants,
  // over all joint values (prismatic joints counted at their largest extension).
  std::vector<double> reach(r.links.size(), 0.0);
  for (std::size_t l = 0; l < r.links.size(); ++l)
    reach[l] = link_radius(r.links[l]) + (link_extra ? (*link_extra)[l] : 0.0);
  std::vector<double> joint_lever(r.joints.size(), 0.0);
  for (int ji = static_cast<int>(r.joints.size()) - 1; ji >= 0; --ji) {
    const Joint& j = r.joints[ji];
    const double ext =
        j.type == JointType::Prismatic ? std::max(std::abs(j.lower), std::abs(j.upper)) : 0.0;
    joint_lever[ji] = reach[j.child] + ext;
    reach[j.parent] = std::max(reach[j.parent], j.origin.translation().norm() + joint_lever[ji]);
  }
  base_lever_ = reach[0];
  // A joint's motion moves its subtree; its lever is measured from its own frame, and the
  // base rotation already covers how far that frame itself travels.
  for (int ji = 0; ji < static_cast<int>(r.joints.size()); ++ji) {
    const Joint& j = r.joints[ji];
    if (j.type == JointType::Revolute) levers_.push_back(joint_lever[ji]);
    if (j.type == JointType::Prismatic) levers_.push_back(1.0);
  }
}

double SweptMetric::operator()(const Config& a, const Config& b) const {
  double d = 0;
  if (base_ == BaseType::Planar) {
    // (sqrt of the sum of squares, not std::hypot: a base's coordinates are far from where
    // their squares overflow, and the metric runs for every edge and A* relaxation.)
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    d += std::sqrt(dx * dx + dy * dy) + std::abs(wrap(b[2] - a[2])) * base_lever_;
  } else if (base_ == BaseType::Free) {
    d += (Eigen::Vector3d(b[0], b[1], b[2]) - Eigen::Vector3d(a[0], a[1], a[2])).norm();
    d += quat(a).normalized().angularDistance(quat(b).normalized()) * base_lever_;
  }
  const std::size_t k0 = static_cast<std::size_t>(base_coords(base_));
  for (std::size_t i = 0; i < levers_.size(); ++i)
    d += std::abs(b[k0 + i] - a[k0 + i]) * levers_[i];
  return d;
}

double swept_bound(const Robot& r, const Config& a, const Config& b,
                   const std::vector<double>* link_extra) {
  return SweptMetric(r, link_extra)(a, b);
}

}  // namespace asymov::world
