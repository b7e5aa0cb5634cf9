#include "scene/scene.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>

#include "roadmap/roadmap.hpp"
#include "world/kinematics.hpp"

namespace asymov::scene {

namespace {

std::uint8_t to_byte(float v) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
}

Color color_of(const world::Rgba& c) {
  return {c.r, c.g, c.b, c.a};
}

/// Half-extents of a unit primitive: the cube [-0.5, 0.5]^3; the cylinder of radius 1 and
/// length 1; the sphere of radius 1.
Eigen::Vector3f unit_extent(Primitive p) {
  switch (p) {
    case Primitive::Box:
      return Eigen::Vector3f::Constant(0.5f);
    case Primitive::Cylinder:
      return {1.0f, 1.0f, 0.5f};
    default:
      return Eigen::Vector3f::Ones();
  }
}

void extend_bounds(Bounds& b, const Body& body) {
  Eigen::Vector3f lo, hi;
  if (body.primitive == Primitive::Mesh) {
    if (!body.mesh || body.mesh->positions.empty()) return;
    lo = body.mesh->lo;
    hi = body.mesh->hi;
  } else {
    hi = unit_extent(body.primitive);
    lo = -hi;
  }
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3f corner((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(),
                                 (i & 4) ? hi.z() : lo.z());
    b.extend(body.transform * corner);
  }
}

struct Emitter {
  Scene& scene;
  MeshCache& meshes;
  std::uint32_t flags;
  const Color* override;
  BodyRef ref;

  void push(Primitive p, const Eigen::Affine3f& t, const Color& c,
            std::shared_ptr<const MeshData> mesh = nullptr) {
    Body b;
    b.primitive = p;
    b.transform = t;
    b.color = override ? *override : c;
    b.mesh = std::move(mesh);
    b.flags = flags;
    b.ref = ref;
    scene.bodies.push_back(std::move(b));
  }

  void geom(const world::Pose& parent, const world::Geom& g) {
    const Eigen::Affine3f frame = (parent * g.origin).cast<float>();
    const Color c = color_of(g.color);
    std::visit(
        [&](const auto& s) {
          using S = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<S, world::Box>) {
            push(Primitive::Box, frame * Eigen::Scaling(s.size.template cast<float>()), c);
          } else if constexpr (std::is_same_v<S, world::Cylinder>) {
            const float r = static_cast<float>(s.radius);
            push(Primitive::Cylinder, frame * Eigen::Scaling(r, r, static_cast<float>(s.length)),
                 c);
          } else if constexpr (std::is_same_v<S, world::Sphere>) {
            push(Primitive::Sphere, frame * Eigen::Scaling(static_cast<float>(s.radius)), c);
          } else if constexpr (std::is_same_v<S, world::Capsule>) {
            const float r = static_cast<float>(s.radius), h = static_cast<float>(s.length);
            push(Primitive::Cylinder, frame * Eigen::Scaling(r, r, h), c);
            for (float z : {-0.5f * h, 0.5f * h})
              push(Primitive::Sphere, frame * Eigen::Translation3f(0, 0, z) * Eigen::Scaling(r), c);
          } else if constexpr (std::is_same_v<S, world::Mesh>) {
            if (!s.mesh) return;
            push(Primitive::Mesh, frame * Eigen::Scaling(s.scale.template cast<float>()), c,
                 meshes.get(s.mesh));
          }
        },
        g.shape);
  }

  void geoms(const world::Pose& parent, const std::vector<world::Geom>& visual,
             const std::vector<world::Geom>& collision) {
    for (const auto& g : visual.empty() ? collision : visual) geom(parent, g);
  }
};

/// The point of a robot a roadmap or a path is drawn at: its base link's origin (planar and
/// free bases, planar ones a little above the floor so the overlay is not lost in the grid), or
/// its last link's origin (fixed bases: the arm's tip).
Eigen::Vector3f track_point(const world::Robot& r, const world::Config& q, float lift,
                            std::vector<world::Pose>& scratch) {
  if (r.base == world::BaseType::Fixed && !r.links.empty()) {
    world::forward_kinematics(r, q, scratch);
    return scratch.back().translation().cast<float>();
  }
  const Eigen::Vector3f p = world::base_pose(r, q).translation().cast<float>();
  return r.base == world::BaseType::Planar ? Eigen::Vector3f(p.x(), p.y(), p.z() + lift) : p;
}

/// Distinct, readable on the light ground, colour-blind friendlier than a rainbow.
constexpr Color kPalette[] = {
    {0.12f, 0.47f, 0.71f, 1}, {0.89f, 0.45f, 0.07f, 1}, {0.17f, 0.63f, 0.17f, 1},
    {0.84f, 0.15f, 0.16f, 1}, {0.58f, 0.40f, 0.74f, 1}, {0.55f, 0.34f, 0.29f, 1},
    {0.89f, 0.47f, 0.76f, 1}, {0.50f, 0.50f, 0.50f, 1}, {0.74f, 0.74f, 0.13f, 1},
    {0.09f, 0.75f, 0.81f, 1},
};
constexpr int kPaletteSize = static_cast<int>(sizeof kPalette / sizeof kPalette[0]);

/// transit, transfer, grasp-placement
constexpr Color kRoadColors[] = {
    {0.15f, 0.40f, 0.85f, 1}, {0.90f, 0.42f, 0.05f, 1}, {0.10f, 0.62f, 0.30f, 1}};

bool moves(const std::vector<world::Config>& q) {
  for (std::size_t i = 1; i < q.size(); ++i)
    if (q[i] != q[0]) return true;
  return false;
}

}  // namespace

Rgba8 pack(const Color& c) {
  return {to_byte(c.r), to_byte(c.g), to_byte(c.b), to_byte(c.a)};
}

std::shared_ptr<const MeshData> MeshCache::get(const std::shared_ptr<const world::TriMesh>& m) {
  auto it = meshes_.find(m.get());
  if (it != meshes_.end()) return it->second;
  static std::atomic<std::uint64_t> next_id{1};
  auto d = std::make_shared<MeshData>();
  d->id = next_id++;
  d->positions.reserve(m->triangles.size() * 3);
  d->normals.reserve(m->triangles.size() * 3);
  Bounds b;
  for (const auto& t : m->triangles) {
    const Eigen::Vector3f a = m->vertices[t[0]].cast<float>(), bb = m->vertices[t[1]].cast<float>(),
                          c = m->vertices[t[2]].cast<float>();
    Eigen::Vector3f n = (bb - a).cross(c - a);
    const float len = n.norm();
    n = len > 0 ? Eigen::Vector3f(n / len) : Eigen::Vector3f(0, 0, 1);
    for (const auto* p : {&a, &bb, &c}) {
      d->positions.push_back(*p);
      d->normals.push_back(n);
      b.extend(*p);
    }
  }
  if (!b.empty()) d->lo = b.min, d->hi = b.max;
  meshes_.emplace(m.get(), d);
  return d;
}

View view_of(const world::Camera& c) {
  View v;
  v.eye = c.eye.cast<float>();
  v.target = c.target.cast<float>();
  v.up = c.up.cast<float>();
  v.fov_deg = static_cast<float>(c.fov_deg);
  return v;
}

void add_robot(Scene& scene, const world::World& w, int robot, const world::Config& q,
               MeshCache& meshes, std::uint32_t flags, const Color* override) {
  const world::Robot& r = w.robots[static_cast<std::size_t>(robot)];
  const std::vector<world::Pose> poses = world::forward_kinematics(r, q);
  for (std::size_t l = 0; l < r.links.size(); ++l) {
    Emitter e{scene, meshes, flags, override,
              BodyRef{BodyRef::Kind::Link, robot, static_cast<int>(l)}};
    e.geoms(poses[l], r.links[l].visual, r.links[l].collision);
  }
}

Scene build_scene(const world::World& w, const trajectory::WorldState& s, const world::Camera& cam,
                  MeshCache& meshes) {
  Scene scene;
  scene.camera = view_of(cam);
  for (std::size_t i = 0; i < w.statics.size(); ++i) {
    Emitter e{scene, meshes, 0, nullptr, BodyRef{BodyRef::Kind::Static, static_cast<int>(i), -1}};
    e.geoms(w.statics[i].pose, w.statics[i].visual, w.statics[i].collision);
  }
  for (std::size_t r = 0; r < w.robots.size(); ++r) {
    const world::Config& q = r < s.robots.size() && !s.robots[r].empty() ? s.robots[r]
                             : !w.robots[r].initial.empty()              ? w.robots[r].initial
                                                            : world::home_config(w.robots[r]);
    add_robot(scene, w, static_cast<int>(r), q, meshes);
  }
  for (std::size_t o = 0; o < w.objects.size(); ++o) {
    Emitter e{scene, meshes, 0, nullptr, BodyRef{BodyRef::Kind::Object, static_cast<int>(o), -1}};
    e.geoms(o < s.objects.size() ? s.objects[o] : w.objects[o].initial, w.objects[o].visual,
            w.objects[o].collision);
  }
  for (const Body& b : scene.bodies) extend_bounds(scene.bounds, b);
  return scene;
}

void highlight(Scene& scene, const BodyRef& ref) {
  for (Body& b : scene.bodies) {
    if ((b.flags & kGhost) || b.ref.kind != ref.kind || b.ref.index != ref.index) continue;
    if (ref.kind == BodyRef::Kind::Link && ref.link >= 0 && b.ref.link != ref.link) continue;
    b.flags |= kHighlight;
  }
}

RoadmapGraph graph_of(const roadmap::Roadmap& rm) {
  RoadmapGraph g;
  g.robot = rm.composition().robot;
  g.road_type = static_cast<int>(rm.type());
  g.nodes.reserve(static_cast<std::size_t>(rm.node_count()));
  g.component.reserve(static_cast<std::size_t>(rm.node_count()));
  for (int i = 0; i < rm.node_count(); ++i) {
    g.nodes.push_back(rm.node(i).q);
    g.component.push_back(rm.component(i));
  }
  g.edges.reserve(rm.edges().size());
  for (const auto& e : rm.edges()) g.edges.emplace_back(e.a, e.b);
  return g;
}

void add_roadmap(Scene& scene, const world::World& w, const RoadmapGraph& g, ColorBy by) {
  if (g.robot < 0 || g.robot >= static_cast<int>(w.robots.size())) return;
  const world::Robot& r = w.robots[static_cast<std::size_t>(g.robot)];
  const std::size_t n = g.nodes.size();
  // Node colours: by road type, or by component ranked by size (largest gets palette[0]), ties
  // broken by the component id, so the colouring is a pure function of the graph.
  std::vector<Color> node_color(n, kRoadColors[std::clamp(g.road_type, 0, 2)]);
  if (by == ColorBy::Component && g.component.size() == n && n > 0) {
    std::map<int, int> size;
    for (int c : g.component) ++size[c];
    std::vector<std::pair<int, int>> ranked;  // (-size, id)
    for (const auto& [c, k] : size) ranked.emplace_back(-k, c);
    std::sort(ranked.begin(), ranked.end());
    std::map<int, int> rank;
    for (std::size_t i = 0; i < ranked.size(); ++i) rank[ranked[i].second] = static_cast<int>(i);
    for (std::size_t i = 0; i < n; ++i)
      node_color[i] = kPalette[rank[g.component[i]] % kPaletteSize];
  }
  std::vector<Eigen::Vector3f> at(n);
  std::vector<world::Pose> scratch;
  const float lift = 0.03f + 0.01f * static_cast<float>(g.road_type);
  for (std::size_t i = 0; i < n; ++i) at[i] = track_point(r, g.nodes[i], lift, scratch);

  // Edges index the nodes' vertices: a software rasteriser shades each node once, not once
  // per edge end. Opaque colours: the renderer blends only translucent sets, and blending many
  // thousand edges costs llvmpipe several times their drawing.
  LineSet edges;
  edges.name = "roadmap-edges:" + r.name;
  edges.vertices = at;
  edges.colors.reserve(n);
  for (const Color& c : node_color) edges.colors.push_back(pack(c));
  edges.indices.reserve(g.edges.size() * 2);
  for (const auto& [a, b] : g.edges) {
    if (a < 0 || b < 0 || static_cast<std::size_t>(a) >= n || static_cast<std::size_t>(b) >= n)
      continue;
    edges.indices.push_back(static_cast<std::uint32_t>(a));
    edges.indices.push_back(static_cast<std::uint32_t>(b));
  }
  // Nodes as points. Large roadmaps (over 5 000 nodes) draw small squares (no per-fragment
  // discard), and only the nodes with fewer than two edges: the others are where edges meet,
  // already visible, and each point costs a software rasteriser as much as an edge.
  PointSet nodes;
  nodes.name = "roadmap-nodes:" + r.name;
  const bool large = n > 5000;
  nodes.size_px = large ? 3.0f : 5.0f;
  nodes.round = !large;
  std::vector<int> degree(large ? n : 0, 0);
  for (std::size_t k = 0; large && k + 1 < edges.indices.size(); k += 2)
    ++degree[edges.indices[k]], ++degree[edges.indices[k + 1]];
  for (std::size_t i = 0; i < n; ++i) {
    if (large && degree[i] >= 2) continue;
    nodes.positions.push_back(at[i]);
    nodes.colors.push_back(pack(node_color[i]));
  }
  edges.on_floor = nodes.on_floor = r.base == world::BaseType::Planar;
  scene.lines.push_back(std::move(edges));
  scene.points.push_back(std::move(nodes));
}

void add_trajectory(Scene& scene, const world::World& w, const trajectory::Trajectory& tr,
                    double now, MeshCache& meshes, const TrajectoryStyle& style) {
  const double duration = tr.duration();
  const int samples = std::max(2, style.samples);
  std::vector<world::Pose> scratch;
  for (const auto& track : tr.robots) {
    if (track.robot < 0 || track.robot >= static_cast<int>(w.robots.size()) || !moves(track.q))
      continue;
    const world::Robot& r = w.robots[static_cast<std::size_t>(track.robot)];
    const Color base = kPalette[track.robot % kPaletteSize];
    LineSet path;
    path.name = "path:" + r.name;
    path.width_px = 3.0f;
    Eigen::Vector3f prev = Eigen::Vector3f::Zero();
    for (int i = 0; i <= samples; ++i) {
      const double t = duration * i / samples;
      const trajectory::WorldState s = trajectory::sample(w, tr, t);
      const Eigen::Vector3f p =
          track_point(r, s.robots[static_cast<std::size_t>(track.robot)], 0.06f, scratch);
      if (i > 0) {
        // The part already travelled is dimmer than the part ahead.
        Color c = base;
        if (t <= now) c = {0.5f * c.r + 0.25f, 0.5f * c.g + 0.25f, 0.5f * c.b + 0.25f, 0.6f};
        path.vertices.push_back(prev);
        path.vertices.push_back(p);
        path.colors.push_back(pack(c));
        path.colors.push_back(pack(c));
      }
      prev = p;
    }
    scene.lines.push_back(std::move(path));
    // Ghosts at evenly spaced times, the start and the end included.
    const int ghosts = style.ghosts;
    for (int i = 0; i < ghosts; ++i) {
      const double t = ghosts == 1 ? duration / 2 : duration * i / (ghosts - 1);
      if (std::abs(t - now) < 0.04 * std::max(duration, 1e-9)) continue;  // the body is there
      const trajectory::WorldState s = trajectory::sample(w, tr, t);
      Color c = base;
      c.a = style.ghost_alpha;
      add_robot(scene, w, track.robot, s.robots[static_cast<std::size_t>(track.robot)], meshes,
                kGhost, &c);
    }
  }
  for (const auto& track : tr.objects) {
    if (track.object < 0 || track.object >= static_cast<int>(w.objects.size())) continue;
    bool moving = false;
    for (const auto& p : track.pose) moving = moving || !p.isApprox(track.pose.front(), 1e-9);
    for (const auto& c : track.carried) moving = moving || (c.link >= 0 && c.from < c.to);
    if (!moving) continue;
    LineSet path;
    path.name = "path:" + w.objects[static_cast<std::size_t>(track.object)].name;
    path.width_px = 2.5f;
    const Color c{0.85f, 0.2f, 0.55f, 0.9f};
    Eigen::Vector3f prev = Eigen::Vector3f::Zero();
    for (int i = 0; i <= samples; ++i) {
      const trajectory::WorldState s = trajectory::sample(w, tr, duration * i / samples);
      const Eigen::Vector3f p =
          s.objects[static_cast<std::size_t>(track.object)].translation().cast<float>();
      if (i > 0) {
        path.vertices.push_back(prev);
        path.vertices.push_back(p);
        path.colors.push_back(pack(c));
        path.colors.push_back(pack(c));
      }
      prev = p;
    }
    scene.lines.push_back(std::move(path));
  }
}

void add_labels(Scene& scene, const world::World& w, const trajectory::WorldState& s) {
  std::vector<world::Pose> scratch;
  for (std::size_t r = 0; r < w.robots.size() && r < s.robots.size(); ++r) {
    Bounds b;
    for (const Body& body : scene.bodies)
      if (body.ref.kind == BodyRef::Kind::Link && body.ref.index == static_cast<int>(r) &&
          !(body.flags & kGhost))
        extend_bounds(b, body);
    Eigen::Vector3f p = track_point(w.robots[r], s.robots[r], 0, scratch);
    if (!b.empty())
      p = Eigen::Vector3f(0.5f * (b.min.x() + b.max.x()), 0.5f * (b.min.y() + b.max.y()),
                          b.max.z() + 0.25f);
    scene.labels.push_back({p, w.robots[r].name, {1, 1, 1, 1}});
  }
  for (std::size_t o = 0; o < w.objects.size() && o < s.objects.size(); ++o) {
    Bounds b;
    for (const Body& body : scene.bodies)
      if (body.ref.kind == BodyRef::Kind::Object && body.ref.index == static_cast<int>(o))
        extend_bounds(b, body);
    Eigen::Vector3f p = s.objects[o].translation().cast<float>();
    if (!b.empty()) p.z() = b.max.z() + 0.2f;
    scene.labels.push_back({p, w.objects[o].name, {1, 0.95f, 0.8f, 1}});
  }
}

}  // namespace asymov::scene
