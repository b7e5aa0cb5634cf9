// The plain-data Scene the renderer draws (DESIGN.md "Layers": engine -> plain-data scene ->
// GL), and the functions that build it from a World at one WorldState, with overlays.
//
// A Scene is values only: bodies (a unit primitive or a mesh, a world transform that includes
// the shape's scale, a colour, flags), line sets, point sets, labels and the camera the scenario
// names. ui/render draws it and knows nothing else of the engine; nothing here includes GL.
//
// Conventions: the unit Box is the cube [-0.5, 0.5]^3, the unit Cylinder has radius 1 and
// length 1 along z centred on its frame, the unit Sphere has radius 1. A capsule becomes a
// cylinder and two spheres. Meshes are converted once per world::TriMesh (flat normals, three
// vertices per triangle) and shared between scenes through a MeshCache.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "trajectory/trajectory.hpp"
#include "world/scenario.hpp"
#include "world/world.hpp"

namespace asymov::roadmap {
class Roadmap;
}

namespace asymov::scene {

struct Color {
  float r = 0.7f, g = 0.7f, b = 0.7f, a = 1.0f;
};
/// Packed colour of a line or point vertex.
struct Rgba8 {
  std::uint8_t r = 255, g = 255, b = 255, a = 255;
};
Rgba8 pack(const Color& c);

enum class Primitive : std::uint8_t { Box, Cylinder, Sphere, Mesh };

/// A triangle soup in its own frame: three vertices per triangle, one normal per vertex.
struct MeshData {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;
  Eigen::Vector3f lo = Eigen::Vector3f::Zero(), hi = Eigen::Vector3f::Zero();  ///< bounding box
  std::uint64_t id = 0;  ///< unique per MeshData within a process (GPU buffer cache key)
};

/// What a body stands for, so overlays can highlight it and labels can name it.
struct BodyRef {
  enum class Kind : std::uint8_t { Static, Link, Object };
  Kind kind = Kind::Static;
  int index = -1;  ///< static body, robot or object index
  int link = -1;   ///< link index for Kind::Link
  bool operator==(const BodyRef&) const = default;
};

enum BodyFlags : std::uint32_t {
  kHighlight = 1u << 0,  ///< drawn with the highlight tint (constraint, collision)
  kGhost = 1u << 1,      ///< translucent copy (a trajectory's past or future pose)
};

struct Body {
  Primitive primitive = Primitive::Box;
  Eigen::Affine3f transform = Eigen::Affine3f::Identity();  ///< unit shape -> world, scale inside
  Color color;
  std::shared_ptr<const MeshData> mesh;  ///< Primitive::Mesh only
  std::uint32_t flags = 0;
  BodyRef ref;
};

/// GL_LINES-style segments: vertices in pairs, or, when `indices` is not empty, index pairs
/// into shared vertices (a roadmap: one vertex per node, one pair per edge).
struct LineSet {
  std::string name;
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Rgba8> colors;  ///< one per vertex
  std::vector<std::uint32_t> indices;
  bool on_top = false;  ///< drawn without depth test (always visible)
  /// Every vertex lies just above the floor (a planar robot's roadmap): the renderer may draw the
  /// set into a floor texture once, and the ground shows it, instead of drawing it each frame.
  bool on_floor = false;
  float width_px = 1.0f;  ///< at 720 lines of output; the renderer scales it
};

struct PointSet {
  std::string name;
  std::vector<Eigen::Vector3f> positions;
  std::vector<Rgba8> colors;
  float size_px = 5.0f;   ///< diameter at 720 lines of output; the renderer scales it
  bool round = true;      ///< discs (a fragment discard each); false: squares, cheaper
  bool on_floor = false;  ///< as LineSet::on_floor
};

struct Label {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
  std::string text;
  Color color{1, 1, 1, 1};
};

struct View {
  Eigen::Vector3f eye{6, -8, 6}, target{0, 0, 0}, up{0, 0, 1};
  float fov_deg = 45;
};

struct Bounds {
  Eigen::Vector3f min = Eigen::Vector3f::Constant(1e30f);
  Eigen::Vector3f max = Eigen::Vector3f::Constant(-1e30f);
  bool empty() const { return min.x() > max.x(); }
  void extend(const Eigen::Vector3f& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
};

struct Scene {
  std::vector<Body> bodies;
  std::vector<LineSet> lines;
  std::vector<PointSet> points;
  std::vector<Label> labels;
  View camera;
  Bounds bounds;  ///< of the bodies (the ground grid, shadows and camera presets fit it)
};

/// world::TriMesh -> MeshData, converted once each. Not thread-safe; one per builder thread.
class MeshCache {
 public:
  std::shared_ptr<const MeshData> get(const std::shared_ptr<const world::TriMesh>& m);

 private:
  std::map<const world::TriMesh*, std::shared_ptr<const MeshData>> meshes_;
};

View view_of(const world::Camera& c);

/// The world's bodies at state `s` (statics, every robot link at its configuration, every
/// object at its pose), the scenario camera, and the bounds.
Scene build_scene(const world::World& w, const trajectory::WorldState& s, const world::Camera& cam,
                  MeshCache& meshes);

/// Appends the visual shapes of one robot at configuration q (e.g. a ghost: flags kGhost and a
/// colour override with alpha).
void add_robot(Scene& scene, const world::World& w, int robot, const world::Config& q,
               MeshCache& meshes, std::uint32_t flags = 0, const Color* override = nullptr);

/// Sets kHighlight on every body of the scene that `ref` names (a link's ref with link -1
/// names the whole robot).
void highlight(Scene& scene, const BodyRef& ref);

/// A roadmap as plain data (what the overlay reads): node configurations of one robot, edges,
/// the connected component of each node and the road type (0 transit, 1 transfer, 2
/// grasp-placement).
struct RoadmapGraph {
  int robot = -1;
  int road_type = 0;
  std::vector<world::Config> nodes;
  std::vector<std::pair<int, int>> edges;
  std::vector<int> component;  ///< per node; empty: all one component
};
RoadmapGraph graph_of(const roadmap::Roadmap& rm);

enum class ColorBy { RoadType, Component };

/// Roadmap nodes (points) and edges (lines) at the robot's base position, a little above the
/// floor (planar bases) or at the base height (free bases); fixed bases draw the tip of the
/// last link. Colours by road type or by connected component (largest first, a fixed palette).
/// Over 5 000 nodes, only the nodes with fewer than two edges get a point.
void add_roadmap(Scene& scene, const world::World& w, const RoadmapGraph& g, ColorBy by);

struct TrajectoryStyle {
  int ghosts = 4;  ///< translucent copies of each moving robot along its path
  float ghost_alpha = 0.22f;
  int samples = 400;  ///< path polyline samples over the duration
};
/// Ghost paths of a trajectory: per moving robot a polyline of its base over [0, duration]
/// (the part before `now` dimmer), its ghosts, and per moving object the path of its frame.
void add_trajectory(Scene& scene, const world::World& w, const trajectory::Trajectory& tr,
                    double now, MeshCache& meshes, const TrajectoryStyle& style = {});

/// A name label above every robot and object.
void add_labels(Scene& scene, const world::World& w, const trajectory::WorldState& s);

}  // namespace asymov::scene
