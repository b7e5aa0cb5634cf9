// The world model: what aSyMov plans in (seed §2).
//
// A World holds static bodies, robots and movable objects, all plain data with integer ids
// (their index in the World's vectors) and names. Units are SI (metres, radians), z up,
// right-handed. Loaders (scenario_loader.hpp, urdf_loader.hpp, omplapp.hpp) build a whole
// World or report an error; nothing here reads files.
//
// * A Robot (§2.1) is a tree of rigid links joined by revolute / prismatic / fixed joints on a
//   base that is fixed, planar (x, y, θ) or free (SE(3)). A configuration is a flat vector:
//   base coordinates first (planar: x y θ; free: x y z qx qy qz qw; fixed: none), then one value
//   per movable joint in joint order. kinematics.hpp computes link poses from it.
// * An Object is a movable rigid body: "a robot that does not control its dofs". It has grasps
//   (where a robot link may hold it: a discrete transform or a one-parameter family) and
//   placements (how it rests stably on named supports).
// * A Support is a horizontal surface with a region, attached to the world or to an object (a
//   Hanoi disc is a support for the next disc). The floor is one.
// * Composition (§2.2) is a robot plus objects attached to its links — or to objects already
//   attached, recursively; see composition.hpp.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace asymov::world {

using Pose = Eigen::Isometry3d;

/// A triangle mesh in its own frame (metres). Shared, immutable once loaded.
struct TriMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::string source;  ///< file it came from, for messages and the summary
};

struct Box {
  Eigen::Vector3d size{1, 1, 1};  ///< full extents along x, y, z, centred on the frame
};
struct Cylinder {
  double radius = 0.5;
  double length = 1.0;  ///< along z, centred on the frame
};
struct Sphere {
  double radius = 0.5;
};
struct Capsule {
  double radius = 0.5;
  double length = 1.0;  ///< of the cylindrical part, along z, centred on the frame
};
struct Mesh {
  std::shared_ptr<const TriMesh> mesh;
  Eigen::Vector3d scale{1, 1, 1};  ///< applied to the vertices before the pose
};
using Shape = std::variant<Box, Cylinder, Sphere, Capsule, Mesh>;

struct Rgba {
  float r = 0.7f, g = 0.7f, b = 0.7f, a = 1.0f;
};

/// One shape placed in a body's or link's frame.
struct Geom {
  Shape shape;
  Pose origin = Pose::Identity();
  Rgba color;
};

/// A rigid part: collision shapes (what the checker sees) and visual shapes (what is drawn;
/// the collision ones when empty).
struct Link {
  std::string name;
  std::vector<Geom> collision;
  std::vector<Geom> visual;
};

struct StaticBody {
  std::string name;
  Pose pose = Pose::Identity();
  std::vector<Geom> collision;
  std::vector<Geom> visual;
};

enum class JointType { Revolute, Prismatic, Fixed };

struct Joint {
  std::string name;
  JointType type = JointType::Fixed;
  int parent = 0;                  ///< link index
  int child = 0;                   ///< link index; always greater than parent
  Pose origin = Pose::Identity();  ///< child frame in parent frame at value 0
  Eigen::Vector3d axis{0, 0, 1};   ///< unit, in the joint (child) frame
  double lower = 0, upper = 0;     ///< limits (rad or m); lower <= upper
};

enum class BaseType { Fixed, Planar, Free };

/// Number of configuration coordinates of a base type (free: position + unit quaternion).
constexpr int base_coords(BaseType b) {
  return b == BaseType::Fixed ? 0 : b == BaseType::Planar ? 3 : 7;
}

struct Robot {
  std::string name;
  BaseType base = BaseType::Planar;
  /// Where the base frame sits when its coordinates are zero (planar: the plane's height and
  /// tilt; fixed: the robot's mounting pose).
  Pose base_origin = Pose::Identity();
  /// Bounds of the base position (planar: x, y; free: x, y, z). Planar θ is unbounded (wraps);
  /// a free base's orientation is unbounded.
  Eigen::Vector3d position_min{-10, -10, 0}, position_max{10, 10, 0};
  std::vector<Link> links;      ///< links[0] is the base link
  std::vector<Joint> joints;    ///< topological order: a joint's parent link precedes its child
  std::vector<double> initial;  ///< initial configuration (size dof()); empty = zero / home

  /// Indices of the joints that carry a configuration coordinate (non-fixed), in order.
  std::vector<int> movable_joints() const {
    std::vector<int> m;
    for (int j = 0; j < static_cast<int>(joints.size()); ++j)
      if (joints[j].type != JointType::Fixed) m.push_back(j);
    return m;
  }
  /// (Counted without building movable_joints(): every collision query checks it.)
  int dof() const {
    int n = base_coords(base);
    for (const Joint& j : joints) n += j.type != JointType::Fixed ? 1 : 0;
    return n;
  }
  int link_index(const std::string& n) const {
    for (int i = 0; i < static_cast<int>(links.size()); ++i)
      if (links[i].name == n) return i;
    return -1;
  }
};

/// Where a robot link may hold an object: the object's frame in the link's frame is
/// `base * motion(t)` for t in [lower, upper], where motion is a rotation about `axis`
/// (Rotation), a translation along it (Translation), or nothing (Fixed: a discrete grasp).
struct Grasp {
  enum class Kind { Fixed, Rotation, Translation };
  std::string name;
  int object = -1;
  int robot = -1;
  int link = -1;
  Kind kind = Kind::Fixed;
  Pose base = Pose::Identity();
  Eigen::Vector3d axis{0, 0, 1};
  double lower = 0, upper = 0;
  /// How the link comes to the grasp and leaves it (planners use them; zero = straight in):
  /// `approach` is the pre-grasp offset of the link frame, in the link's own frame (a forklift
  /// backs out of the pallet with its tines a little lower: [-0.9, 0, -0.01]); `lift` is how far
  /// up (world z) the link raises the object off its support before transferring it.
  Eigen::Vector3d approach{0, 0, 0};
  double lift = 0;

  /// Object frame in link frame for parameter t (clamped to the family's range).
  Pose at(double t) const;
};

/// A horizontal surface an object may rest on. Its frame's origin is on the surface, z is the
/// surface normal; the region is a rectangle [min, max] in the frame's x-y (or a disc of
/// `radius` when radius > 0). Attached to the world (object == -1) or to an object.
struct Support {
  std::string name;
  int object = -1;
  int body = -1;  ///< static body whose surface this is (contacts with it are resting ones)
  Pose frame = Pose::Identity();
  Eigen::Vector2d min{-1, -1}, max{1, 1};
  double radius = 0;

  bool contains(double x, double y, double margin = 0) const;
};

/// A stable placement: the object rests on `support` with its frame at
/// `support_frame * (x, y, 0) * Rz(θ) * rest`, (x, y) inside the region, θ free or fixed.
struct Placement {
  std::string name;
  int object = -1;
  int support = -1;
  Pose rest = Pose::Identity();  ///< object frame relative to the contact point
  bool free_rotation = true;     ///< θ may be anything; else θ = 0
};

/// A named region of the floor where robots go (a symbolic position's geometric meaning, e.g.
/// the paper's key-position and door-position): a rectangle in the frame's x-y.
struct Zone {
  std::string name;
  Pose frame = Pose::Identity();
  Eigen::Vector2d min{-0.5, -0.5}, max{0.5, 0.5};
};

struct Object {
  std::string name;
  std::vector<Geom> collision;
  std::vector<Geom> visual;
  Pose initial = Pose::Identity();  ///< initial pose in the world
  /// Order of the object's symmetry about its own z axis: rotated by 2π/symmetry it looks and
  /// collides the same (a pallet box forked from either end: 2). Grasps and placements use it.
  int symmetry = 1;
};

/// Names a body for allowed-collision pairs: a static body, a robot link, or an object.
struct BodyRef {
  enum class Kind { Static, Link, Object };
  Kind kind = Kind::Static;
  int index = -1;  ///< static body / robot / object index
  int link = -1;   ///< link index when kind == Link
  bool operator==(const BodyRef&) const = default;
};

struct World {
  std::string name;
  std::vector<StaticBody> statics;
  std::vector<Robot> robots;
  std::vector<Object> objects;
  std::vector<Support> supports;
  std::vector<Grasp> grasps;
  std::vector<Placement> placements;
  std::vector<Zone> zones;
  /// Pairs that never count as colliding (e.g. a forklift's mast and its forks' rails).
  std::vector<std::pair<BodyRef, BodyRef>> allowed_collisions;

  int robot_index(const std::string& n) const;
  int object_index(const std::string& n) const;
  int static_index(const std::string& n) const;
  int support_index(const std::string& n) const;
  int zone_index(const std::string& n) const;
  bool collision_allowed(const BodyRef& a, const BodyRef& b) const;

  /// Pose of a support's frame in the world, given the object poses (support on an object).
  Pose support_pose(int support, const std::vector<Pose>& object_poses) const;
  /// The placement (index) that object pose `pose` realises within `tol` (height, tilt,
  /// region), or -1: how an object's initial pose tells what it rests on.
  int resting_placement(int object, const Pose& pose, const std::vector<Pose>& object_poses,
                        double tol = 1e-3) const;
  /// Object pose for a placement at (x, y, θ) on its support.
  Pose placement_pose(const Placement& p, double x, double y, double theta,
                      const std::vector<Pose>& object_poses) const;
};

/// Totals for `asymov check`'s summary.
struct WorldStats {
  int statics = 0, static_geoms = 0, robots = 0, dofs = 0, links = 0, objects = 0, grasps = 0,
      placements = 0, supports = 0, zones = 0;
  std::size_t triangles = 0;  ///< over every collision mesh (primitives count 0)
};
WorldStats stats(const World& w);

}  // namespace asymov::world
