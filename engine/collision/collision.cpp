// The only translation unit that includes FCL (its headers are heavy; DESIGN.md asks for few).
#include "collision/collision.hpp"

#include "collision/box3.hpp"
#include "world/pose_product.hpp"

#include <fcl/fcl.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>
#include <tuple>
#include <utility>

namespace asymov::collision {

using world::Geom;
using world::World;

const char* to_string(MeshBV bv) {
  switch (bv) {
    case MeshBV::OBBRSS:
      return "OBBRSS";
    case MeshBV::RSS:
      return "RSS";
    case MeshBV::OBB:
      return "OBB";
    case MeshBV::AABB:
      return "AABB";
    case MeshBV::kIOS:
      return "kIOS";
  }
  return "?";
}

namespace {

constexpr double kPi = 3.14159265358979323846;

/// One collision shape of a body, in the body's frame.
struct Part {
  std::shared_ptr<fcl::CollisionGeometryd> geom;
  /// For distance queries: geom, or an OBBRSS twin when geom's BV type cannot give distances
  /// (FCL computes mesh distances with RSS-based volumes only).
  std::shared_ptr<fcl::CollisionGeometryd> dist_geom;
  bool is_box = false;  ///< a box: tested by our own separating-axis test, no FCL call
  Eigen::Vector3d box_half = Eigen::Vector3d::Zero();
  Pose local = Pose::Identity();
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< body-frame AABB
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
};

using detail::Box3;

[[gnu::always_inline]] inline Box3 world_box(const Part& p, const Pose& body) {
  const Eigen::Vector3d c = body * p.center;
  const Eigen::Vector3d h = body.linear().cwiseAbs() * p.half;
  return {c - h, c + h};
}

struct Tessellated {
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<std::uint32_t, 3>> t;
};

// A closed convex mesh: rings of points at the given heights and radii, capped at both ends.
Tessellated revolve(const std::vector<std::pair<double, double>>& rings, int segs) {
  Tessellated m;
  const auto n = static_cast<std::uint32_t>(segs);
  for (const auto& [z, r] : rings)
    for (int i = 0; i < segs; ++i) {
      const double a = 2 * kPi * i / segs;
      // Circumscribe the circle so the mesh contains the true shape.
      const double rr = r / std::cos(kPi / segs);
      m.v.emplace_back(rr * std::cos(a), rr * std::sin(a), z);
    }
  const auto bottom = static_cast<std::uint32_t>(m.v.size());
  m.v.emplace_back(0, 0, rings.front().first);
  const auto top = static_cast<std::uint32_t>(m.v.size());
  m.v.emplace_back(0, 0, rings.back().first);
  for (std::uint32_t k = 0; k + 1 < rings.size(); ++k)
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t a = k * n + i, b = k * n + (i + 1) % n;
      m.t.push_back({a, b, b + n});
      m.t.push_back({a, b + n, a + n});
    }
  const auto last = static_cast<std::uint32_t>(rings.size() - 1) * n;
  for (std::uint32_t i = 0; i < n; ++i) {
    m.t.push_back({bottom, (i + 1) % n, i});
    m.t.push_back({top, last + i, last + (i + 1) % n});
  }
  return m;
}

/// Do two boxes (half extents ha, hb, poses ta, tb) overlap? The separating-axis test over the
/// 15 axes (3 + 3 face normals, 9 edge cross products). Touching counts as overlapping, as in
/// FCL; near-parallel edges get a small epsilon so a degenerate cross product cannot separate.
bool boxes_overlap(const Eigen::Vector3d& ha, const Pose& ta, const Eigen::Vector3d& hb,
                   const Pose& tb) {
  const Eigen::Matrix3d& ra = ta.linear();
  // b's axes and centre in a's frame
  const Eigen::Matrix3d r = ra.transpose() * tb.linear();
  const Eigen::Vector3d t = ra.transpose() * (tb.translation() - ta.translation());
  Eigen::Matrix3d ar = r.cwiseAbs();
  ar.array() += 1e-12;
  for (int i = 0; i < 3; ++i)
    if (std::abs(t[i]) > ha[i] + ar.row(i).dot(hb)) return false;
  for (int j = 0; j < 3; ++j)
    if (std::abs(t.dot(r.col(j))) > ar.col(j).dot(ha) + hb[j]) return false;
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double dist = std::abs(t[i2] * r(i1, j) - t[i1] * r(i2, j));
      const double rad =
          ha[i1] * ar(i2, j) + ha[i2] * ar(i1, j) + hb[j1] * ar(i, j2) + hb[j2] * ar(i, j1);
      if (dist > rad) return false;
    }
  }
  return true;
}

/// A static body that a query's `statics_only` (empty: every static body) lets in.
bool static_admitted(const std::vector<int>& only, int body) {
  return only.empty() || std::find(only.begin(), only.end(), body) != only.end();
}

/// A lower bound of the distance between two boxes (half extents, world poses): the largest
/// gap between their projections on the same 15 axes, each normalised (a projection gap on a
/// unit axis is no larger than the distance of any two points of the boxes). 0 when no axis
/// separates them (they overlap or touch). Once an axis gives `stop` or more, the rest are
/// left out: the answer is then some gap of at least `stop` (for callers that only need the
/// gaps under it).
double box_gap(const Eigen::Vector3d& ha, const Pose& ta, const Eigen::Vector3d& hb, const Pose& tb,
               double stop = std::numeric_limits<double>::infinity()) {
  const Eigen::Matrix3d& ra = ta.linear();
  const Eigen::Matrix3d r = ra.transpose() * tb.linear();
  const Eigen::Vector3d t = ra.transpose() * (tb.translation() - ta.translation());
  Eigen::Matrix3d ar = r.cwiseAbs();
  ar.array() += 1e-12;
  double gap = 0;
  for (int i = 0; i < 3; ++i) gap = std::max(gap, std::abs(t[i]) - ha[i] - ar.row(i).dot(hb));
  if (gap >= stop) return gap;
  for (int j = 0; j < 3; ++j)
    gap = std::max(gap, std::abs(t.dot(r.col(j))) - ar.col(j).dot(ha) - hb[j]);
  if (gap >= stop) return gap;
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      // |a_i x b_j| = sin of their angle; near-parallel axes separate nothing new.
      const double len2 = 1 - r(i, j) * r(i, j);
      if (len2 < 1e-6) continue;
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double dist = std::abs(t[i2] * r(i1, j) - t[i1] * r(i2, j));
      const double rad =
          ha[i1] * ar(i2, j) + ha[i2] * ar(i1, j) + hb[j1] * ar(i, j2) + hb[j2] * ar(i, j1);
      if (dist > rad) gap = std::max(gap, (dist - rad) / std::sqrt(len2));
    }
  }
  return gap;
}

template <class BV>
std::shared_ptr<fcl::CollisionGeometryd> bvh(const std::vector<Eigen::Vector3d>& v,
                                             const std::vector<std::array<std::uint32_t, 3>>& t) {
  auto m = std::make_shared<fcl::BVHModel<BV>>();
  std::vector<fcl::Vector3d> ps(v.begin(), v.end());
  std::vector<fcl::Triangle> ts;
  ts.reserve(t.size());
  for (const auto& tri : t) ts.emplace_back(tri[0], tri[1], tri[2]);
  m->beginModel(static_cast<int>(ts.size()), static_cast<int>(ps.size()));
  m->addSubModel(ps, ts);
  m->endModel();
  m->computeLocalAABB();
  return m;
}

std::shared_ptr<fcl::CollisionGeometryd> bvh(MeshBV bv, const std::vector<Eigen::Vector3d>& v,
                                             const std::vector<std::array<std::uint32_t, 3>>& t) {
  switch (bv) {
    case MeshBV::OBBRSS:
      return bvh<fcl::OBBRSSd>(v, t);
    case MeshBV::RSS:
      return bvh<fcl::RSSd>(v, t);
    case MeshBV::OBB:
      return bvh<fcl::OBBd>(v, t);
    case MeshBV::AABB:
      return bvh<fcl::AABBd>(v, t);
    case MeshBV::kIOS:
      return bvh<fcl::kIOSd>(v, t);
  }
  return bvh<fcl::OBBRSSd>(v, t);
}

/// FCL computes mesh distances with RSS-based volumes only.
bool distance_capable(MeshBV bv) {
  return bv != MeshBV::OBB && bv != MeshBV::AABB;
}

/// A tessellated shape: its BVH, and an OBBRSS twin for distances when needed.
void set_mesh(Part& p, const std::vector<Eigen::Vector3d>& v,
              const std::vector<std::array<std::uint32_t, 3>>& t, const ModelOptions& opts) {
  p.geom = bvh(opts.mesh_bv, v, t);
  if (!distance_capable(opts.mesh_bv)) p.dist_geom = bvh(MeshBV::OBBRSS, v, t);
}

}  // namespace

struct CollisionModel::Impl {
  /// Unique over the process (never 0): what per-thread caches of parts are keyed on, since a
  /// model can come where a destroyed one was.
  std::uint64_t uid = [] {
    static std::atomic<std::uint64_t> next{1};
    return next.fetch_add(1, std::memory_order_relaxed);
  }();
  struct StaticPart {
    Part part;
    Pose pose;  ///< world pose of the part (body pose * local)
    Box3 box;
    int body = -1;
  };
  struct Node {
    Box3 box;
    int left = -1, right = -1, first = 0, count = 0;
  };
  std::vector<StaticPart> statics;
  std::vector<Node> tree;
  std::vector<int> order;
  std::vector<std::vector<std::vector<Part>>> links;         // [robot][link]
  std::vector<std::vector<std::pair<int, int>>> self_pairs;  // [robot]
  std::vector<std::vector<Part>> objects;
  std::vector<world::SweptMetric> metrics;  // [robot], the robot alone: motion-check steps
  fcl::CollisionRequestd request;
  std::map<std::tuple<const void*, double, double, double>,
           std::shared_ptr<fcl::CollisionGeometryd>>
      mesh_cache;

  Part make_part(const Geom& g, const ModelOptions& opts) {
    Part p;
    p.local = g.origin;
    std::vector<Eigen::Vector3d> pts;  // points whose hull bounds the shape, in part frame
    auto box_corners = [&](const Eigen::Vector3d& h) {
      for (int i = 0; i < 8; ++i)
        pts.emplace_back(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : -h.z());
    };
    std::visit(
        [&](const auto& s) {
          using T = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<T, world::Box>) {
            p.geom = std::make_shared<fcl::Boxd>(s.size);
            p.is_box = true;
            p.box_half = 0.5 * s.size;
            box_corners(0.5 * s.size);
          } else if constexpr (std::is_same_v<T, world::Sphere>) {
            p.geom = std::make_shared<fcl::Sphered>(s.radius);
            box_corners(Eigen::Vector3d::Constant(s.radius));
          } else if constexpr (std::is_same_v<T, world::Cylinder>) {
            if (opts.cylinders_as_meshes) {
              const Tessellated m =
                  revolve({{-0.5 * s.length, s.radius}, {0.5 * s.length, s.radius}}, 32);
              set_mesh(p, m.v, m.t, opts);
              pts = m.v;
            } else {
              p.geom = std::make_shared<fcl::Cylinderd>(s.radius, s.length);
              box_corners(Eigen::Vector3d(s.radius, s.radius, 0.5 * s.length));
            }
          } else if constexpr (std::is_same_v<T, world::Capsule>) {
            if (opts.cylinders_as_meshes) {
              std::vector<std::pair<double, double>> rings;
              for (int k = 0; k <= 8; ++k) {  // lower hemisphere, then upper
                const double a = -kPi / 2 + k * kPi / 16;
                rings.emplace_back(-0.5 * s.length + s.radius * std::sin(a),
                                   s.radius * std::cos(a) + 1e-9);
              }
              for (int k = 8; k <= 16; ++k) {
                const double a = -kPi / 2 + k * kPi / 16;
                rings.emplace_back(0.5 * s.length + s.radius * std::sin(a),
                                   s.radius * std::cos(a) + 1e-9);
              }
              // Widen each ring by the cosine of the half step so the mesh contains the cap.
              for (auto& r : rings) r.second /= std::cos(kPi / 32);
              const Tessellated m = revolve(rings, 32);
              set_mesh(p, m.v, m.t, opts);
              pts = m.v;
            } else {
              p.geom = std::make_shared<fcl::Capsuled>(s.radius, s.length);
              box_corners(Eigen::Vector3d(s.radius, s.radius, 0.5 * s.length + s.radius));
            }
          } else if constexpr (std::is_same_v<T, world::Mesh>) {
            const auto key = std::make_tuple(static_cast<const void*>(s.mesh.get()), s.scale.x(),
                                             s.scale.y(), s.scale.z());
            std::vector<Eigen::Vector3d> v;
            v.reserve(s.mesh->vertices.size());
            for (const auto& x : s.mesh->vertices) v.push_back(x.cwiseProduct(s.scale));
            auto it = mesh_cache.find(key);
            if (it == mesh_cache.end())
              it = mesh_cache.emplace(key, bvh(opts.mesh_bv, v, s.mesh->triangles)).first;
            p.geom = it->second;
            if (!distance_capable(opts.mesh_bv))
              p.dist_geom = bvh(MeshBV::OBBRSS, v, s.mesh->triangles);
            pts = std::move(v);
          }
        },
        g.shape);
    p.geom->computeLocalAABB();
    if (!p.dist_geom) p.dist_geom = p.geom;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (const auto& x : pts) {
      const Eigen::Vector3d y = g.origin * x;
      lo = lo.cwiseMin(y);
      hi = hi.cwiseMax(y);
    }
    p.center = 0.5 * (lo + hi);
    p.half = 0.5 * (hi - lo) + Eigen::Vector3d::Constant(1e-9);
    return p;
  }

  int build_tree(int first, int count) {
    Node n;
    n.box = statics[order[first]].box;
    for (int i = first; i < first + count; ++i) {
      n.box.lo = n.box.lo.cwiseMin(statics[order[i]].box.lo);
      n.box.hi = n.box.hi.cwiseMax(statics[order[i]].box.hi);
    }
    const int id = static_cast<int>(tree.size());
    tree.push_back(n);
    if (count <= 2) {
      tree[id].first = first;
      tree[id].count = count;
      return id;
    }
    int axis;
    (n.box.hi - n.box.lo).maxCoeff(&axis);
    const int mid = first + count / 2;
    std::nth_element(order.begin() + first, order.begin() + mid, order.begin() + first + count,
                     [&](int a, int b) {
                       return statics[a].box.lo[axis] + statics[a].box.hi[axis] <
                              statics[b].box.lo[axis] + statics[b].box.hi[axis];
                     });
    const int l = build_tree(first, mid - first);
    const int r = build_tree(mid, first + count - mid);
    tree[id].left = l;
    tree[id].right = r;
    return id;
  }

  /// Calls f(i, gap) for every static part i whose box is nearer to b than `bound` (gap: the
  /// boxes' gap), the tree pruned by `bound`, which f may lower as it goes.
  template <class F>
  void near_statics(const Box3& b, const double& bound, F&& f) const {
    if (tree.empty()) return;
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = tree[stack[--top]];
      if (n.box.distance(b) >= bound) continue;
      if (n.left < 0) {
        for (int i = n.first; i < n.first + n.count; ++i) {
          const double d = statics[order[i]].box.distance(b);
          if (d < bound) f(order[i], d);
        }
        continue;
      }
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }

  template <class F>
  void query_tree(const Box3& b, F&& f) const {
    if (tree.empty()) return;
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = tree[stack[--top]];
      if (!n.box.overlaps(b)) continue;
      if (n.left < 0) {
        for (int i = n.first; i < n.first + n.count; ++i)
          if (statics[order[i]].box.overlaps(b) && f(order[i])) return;
        continue;
      }
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
};

CollisionModel::CollisionModel(const World& w, ModelOptions opts)
    : world_(w), opts_(opts), impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.request.num_max_contacts = 1;
  m.request.enable_contact = false;
  for (int b = 0; b < static_cast<int>(w.statics.size()); ++b)
    for (const Geom& g : w.statics[b].collision) {
      Impl::StaticPart s;
      s.part = m.make_part(g, opts);
      s.body = b;
      s.pose = w.statics[b].pose * s.part.local;
      s.box = world_box(s.part, w.statics[b].pose);
      m.statics.push_back(std::move(s));
    }
  for (int i = 0; i < static_cast<int>(m.statics.size()); ++i) m.order.push_back(i);
  // Balanced tree of at most 2 parts per leaf: depth <= log2(n) + 1, far under the stack of 64.
  if (!m.statics.empty()) m.build_tree(0, static_cast<int>(m.statics.size()));
  for (int r = 0; r < static_cast<int>(w.robots.size()); ++r) {
    const world::Robot& robot = w.robots[r];
    auto& links = m.links.emplace_back();
    for (const world::Link& l : robot.links) {
      auto& parts = links.emplace_back();
      for (const Geom& g : l.collision) parts.push_back(m.make_part(g, opts));
    }
    auto& pairs = m.self_pairs.emplace_back();
    const int n = static_cast<int>(robot.links.size());
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b) {
        if (links[a].empty() || links[b].empty()) continue;
        bool adjacent = false;
        for (const world::Joint& j : robot.joints)
          adjacent = adjacent || (j.parent == a && j.child == b) || (j.parent == b && j.child == a);
        if (adjacent) continue;
        if (w.collision_allowed({BodyRef::Kind::Link, r, a}, {BodyRef::Kind::Link, r, b})) continue;
        pairs.emplace_back(a, b);
      }
  }
  for (const world::Robot& r : w.robots) m.metrics.emplace_back(r);
  for (const world::Object& o : w.objects) {
    auto& parts = m.objects.emplace_back();
    for (const Geom& g : o.collision) parts.push_back(m.make_part(g, opts));
  }
}

CollisionModel::~CollisionModel() = default;

// ------------------------------------------------------------------------------ queries
namespace {

using Impl = CollisionModel::Impl;

struct Moving {
  const Part* part;
  Pose pose;  ///< world pose of the part (when `body` is set: not yet, see place())
  Box3 box;
  BodyRef ref;
  const Pose* body = nullptr;  ///< the body's pose, while the part is not placed yet
  /// The part's world pose, computed on first use (the same product as add_body's).
  const Pose& place() {
    if (body) {
      pose = world::pose_product(*body, part->local);
      body = nullptr;
    }
    return pose;
  }
};

void add_body(std::vector<Moving>& out, const std::vector<Part>& parts, const Pose& body,
              BodyRef ref) {
  for (const Part& p : parts)
    out.push_back({&p, world::pose_product(body, p.local), world_box(p, body), ref});
}

/// add_body with the parts' boxes only: each part's pose waits for place(), and `body` must
/// outlive that.
void add_boxes(std::vector<Moving>& out, const std::vector<Part>& parts, const Pose& body,
               BodyRef ref) {
  for (const Part& p : parts) {
    out.push_back({&p, Pose(), world_box(p, body), ref, &body});
  }
}

/// A static part (index into Impl::statics) and its box's gap to a box holding moving parts.
struct NearStatic {
  double gap;
  int part;
};

/// The smallest gap between a moving part's box (for two box shapes under `refine_below`,
/// their separating-axis gap) and the box of a static part it may touch, or `best` when none
/// is nearer: the minimum over every pair of `mine` and `near`. `near` holds every static part
/// whose box is nearer than `best` to a box holding all of `mine`, sorted by that gap: no
/// part's box is nearer to a static box than the box holding it (the corners' min/max are
/// exact; subtraction, max, squares, sums and sqrt are monotone in floating point too), so
/// once a static's gap reaches the best so far, it and every later one are left out whole —
/// the same minimum as over every pair.
double static_gap(const Impl& m, const World& w, const std::vector<NearStatic>& near,
                  std::vector<Moving>& mine, double best, const std::vector<int>* only,
                  double refine_below) {
  for (const NearStatic& ns : near) {
    if (ns.gap >= best) break;
    const Impl::StaticPart& sp = m.statics[ns.part];
    if (only && !static_admitted(*only, sp.body)) continue;
    const BodyRef sref{BodyRef::Kind::Static, sp.body, -1};
    for (Moving& pa : mine) {
      double d = sp.box.distance(pa.box);
      if (d >= best || w.collision_allowed(pa.ref, sref)) continue;
      // Two boxes: their separating-axis gap, tighter than the boxes' when they turn (only
      // whether it reaches best matters once it does).
      if (pa.part->is_box && sp.part.is_box && d < refine_below)
        d = std::max(d, box_gap(pa.part->box_half, pa.place(), sp.part.box_half, sp.pose, best));
      if (d >= best) continue;
      best = d;
      if (best <= 0) return 0;
    }
  }
  return best;
}

/// Per-thread buffers reused by every query of that thread (queries stay allocation-free once
/// warm; thread_local keeps concurrent queries apart).
struct Scratch {
  std::vector<Moving> mine, others;
  std::vector<Pose> links, att;
  std::vector<ContactAllowance> contacts;
  std::vector<int> first;
  std::vector<Moving> box_mine, box_others;  // motion_valid's box advancement
  std::vector<NearStatic> box_statics;       // its sample's static parts within reach
  // valid_at's `others` were composed from these (the model, the query's objects and robots):
  // kept while the next query has the same bodies at the same poses, bit for bit.
  std::uint64_t others_model = 0;  // CollisionModel::Impl::uid (0: none)
  std::vector<ObjectAt> others_objects;
  std::vector<RobotAt> others_robots;
  std::vector<char> box_allowed;               // its [mine][others] allowed pairs
  std::vector<Moving> dist_mine, dist_others;  // distance()
  // motion_valid's metric of the last composition that carried something (the robot alone
  // uses the model's), kept while the next motion's composition is the same, bit for bit.
  std::uint64_t metric_model = 0;  // CollisionModel::Impl::uid (0: none)
  world::Composition metric_of;
  world::SweptMetric metric;
  Config held;                                       // motion_valid's joints-only motion
  std::vector<std::pair<int, int>> box_spans;        // its samples not yet covered
  std::vector<std::pair<double, double>> box_cover;  // its gaps' reach along the motion
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

bool same_bits(const Pose& a, const Pose& b) {
  return std::memcmp(a.matrix().data(), b.matrix().data(), sizeof(double) * 16) == 0;
}

/// Whether two compositions are the same robot carrying the same objects the same way.
bool same_attachments(const world::Composition& a, const world::Composition& b) {
  if (a.robot != b.robot || a.attachments.size() != b.attachments.size()) return false;
  for (std::size_t k = 0; k < a.attachments.size(); ++k) {
    const world::Attachment& x = a.attachments[k];
    const world::Attachment& y = b.attachments[k];
    if (x.object != y.object || x.link != y.link || x.parent_attachment != y.parent_attachment ||
        !same_bits(x.transform, y.transform))
      return false;
  }
  return true;
}

/// Whether valid_at's cached `others` were composed from exactly these bodies.
bool same_others(const Scratch& sc, std::uint64_t model, const Query& q) {
  if (sc.others_model != model || sc.others_objects.size() != q.objects.size() ||
      sc.others_robots.size() != q.robots.size())
    return false;
  for (std::size_t i = 0; i < q.objects.size(); ++i)
    if (sc.others_objects[i].object != q.objects[i].object ||
        !same_bits(sc.others_objects[i].pose, q.objects[i].pose))
      return false;
  for (std::size_t i = 0; i < q.robots.size(); ++i) {
    const RobotAt& a = sc.others_robots[i];
    const RobotAt& b = q.robots[i];
    if (a.q.size() != b.q.size() || !same_attachments(a.composition, b.composition) ||
        (!a.q.empty() && std::memcmp(a.q.data(), b.q.data(), sizeof(double) * a.q.size()) != 0))
      return false;
  }
  return true;
}

/// The swept-distance metric of a composition: the model's for the robot alone; with what it
/// carries, swept_bound's levers widened by attachment_reach() (the same metric, built once
/// per composition instead of once per call: it walks every mesh vertex of the links).
const world::SweptMetric& composition_metric(const Impl& m, const World& w,
                                             const world::Composition& c) {
  if (c.attachments.empty()) return m.metrics[c.robot];
  Scratch& sc = scratch();
  if (sc.metric_model != m.uid || !same_attachments(sc.metric_of, c)) {
    const std::vector<double> extra = world::attachment_reach(w, c);
    sc.metric = world::SweptMetric(w.robots.at(c.robot), &extra);
    sc.metric_of = c;
    sc.metric_model = m.uid;
  }
  return sc.metric;
}

/// Parts of a composition at q (links, then attachments), and its automatic contacts.
/// (`boxes_only`: the parts' poses wait for Moving::place(), until the next compose().)
void compose(const Impl& m, const World& w, const world::Composition& c, const Config& q,
             std::vector<Moving>& out, std::vector<ContactAllowance>* contacts,
             bool boxes_only = false) {
  const world::Robot& r = w.robots[c.robot];
  Scratch& sc = scratch();
  std::vector<Pose>& links = sc.links;
  world::forward_kinematics(r, q, links);
  const auto add = boxes_only ? add_boxes : add_body;
  for (int l = 0; l < static_cast<int>(links.size()); ++l)
    add(out, m.links[c.robot][l], links[l], {BodyRef::Kind::Link, c.robot, l});
  std::vector<Pose>& att = sc.att;
  world::attachment_poses(c, links, att);
  for (std::size_t i = 0; i < c.attachments.size(); ++i) {
    const world::Attachment& a = c.attachments[i];
    const BodyRef obj{BodyRef::Kind::Object, a.object, -1};
    add(out, m.objects[a.object], att[i], obj);
    if (contacts) {
      const bool on_link = a.parent_attachment < 0;
      const BodyRef parent =
          on_link ? BodyRef{BodyRef::Kind::Link, c.robot, a.link}
                  : BodyRef{BodyRef::Kind::Object, c.attachments[a.parent_attachment].object, -1};
      // Rigidly attached, the object touches its parent the same way at every configuration:
      // that contact is checked once per attachment (attachment_valid), not per query.
      contacts->push_back({parent, obj, -1.0, Eigen::Vector3d::UnitZ()});
    }
  }
}

struct Ctx {
  const Impl& m;
  const World& w;
  std::vector<ContactAllowance>& contacts;
  std::uint64_t narrow = 0, culled = 0;
  const std::vector<int>* statics_only = nullptr;  ///< Query::statics_only, when not empty

  bool hit(const Part& a, const Pose& ta, const Part& b, const Pose& tb) {
    ++narrow;
    if (a.is_box && b.is_box) return boxes_overlap(a.box_half, ta, b.box_half, tb);
    fcl::CollisionResultd res;
    fcl::collide(a.geom.get(), ta, b.geom.get(), tb, m.request, res);
    return res.isCollision();
  }

  /// Does part a (ref ra) collide with part b (ref rb), contacts allowed?
  bool pair(const Part& pa, const Pose& ta, const BodyRef& ra, const Part& pb, const Pose& tb,
            const BodyRef& rb) {
    const ContactAllowance* c = nullptr;
    double sign = 1;
    for (const ContactAllowance& x : contacts) {
      if (x.a == ra && x.b == rb) {
        c = &x;
        break;
      }
      if (x.a == rb && x.b == ra) {
        c = &x;
        sign = -1;
        break;
      }
    }
    if (c && c->tolerance < 0) return false;  // exempt: no narrow phase at all
    if (!hit(pa, ta, pb, tb)) return false;
    if (c) {
      // Move the allowance's b side (rb when sign > 0, ra otherwise) by tolerance.
      Eigen::Vector3d dirs[7] = {c->preferred.normalized(), Eigen::Vector3d::UnitZ(),
                                 -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(),
                                 -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                 -Eigen::Vector3d::UnitY()};
      for (const auto& d : dirs) {
        if (!d.allFinite()) continue;
        Pose shifted_b = tb, shifted_a = ta;
        if (sign > 0)
          shifted_b.pretranslate(c->tolerance * d);
        else
          shifted_a.pretranslate(c->tolerance * d);
        if (!hit(pa, shifted_a, pb, shifted_b)) return false;
      }
      return true;
    }
    return true;
  }

  /// AABB cull, then pair(): does moving part a touch moving part b?
  bool moving(Moving& a, Moving& b) {
    if (!a.box.overlaps(b.box)) {
      ++culled;
      return false;
    }
    return pair(*a.part, a.place(), a.ref, *b.part, b.place(), b.ref);
  }

  /// Does moving part a touch a static body? The first one found goes to *hit.
  bool statics(Moving& a, BodyRef* hit) {
    bool found = false;
    m.query_tree(a.box, [&](int si) {
      const auto& s = m.statics[si];
      const BodyRef sref{BodyRef::Kind::Static, s.body, -1};
      if (statics_only && !static_admitted(*statics_only, s.body)) return false;
      if (w.collision_allowed(a.ref, sref)) return false;
      if (!pair(*a.part, a.place(), a.ref, s.part, s.pose, sref)) return false;
      *hit = sref;
      found = true;
      return true;
    });
    return found;
  }
};

}  // namespace

std::string CollisionReport::describe(const World& w) const {
  if (out_of_bounds) return bounds_message;
  if (!message.empty()) return message;
  if (!collision) return "no collision";
  auto name = [&](const BodyRef& r) -> std::string {
    switch (r.kind) {
      case BodyRef::Kind::Static:
        return "static body '" + w.statics.at(r.index).name + "'";
      case BodyRef::Kind::Object:
        return "object '" + w.objects.at(r.index).name + "'";
      case BodyRef::Kind::Link:
        return "link '" + w.robots.at(r.index).name + "/" +
               w.robots.at(r.index).links.at(r.link).name + "'";
    }
    return "?";
  };
  return name(a) + " collides with " + name(b);
}

Query query_for(int robot, Config q) {
  Query out;
  out.composition.robot = robot;
  out.q = std::move(q);
  return out;
}

std::vector<ObjectAt> initial_objects(const World& w) {
  std::vector<Pose> poses;
  for (const auto& o : w.objects) poses.push_back(o.initial);
  std::vector<ObjectAt> out;
  for (int i = 0; i < static_cast<int>(w.objects.size()); ++i) {
    const int p = w.resting_placement(i, poses[i], poses);
    out.push_back({i, poses[i], p >= 0 ? w.placements[p].support : -1});
  }
  return out;
}

Query initial_query(const World& w, int robot, Config q) {
  Query out = query_for(robot, std::move(q));
  out.objects = initial_objects(w);
  for (int r = 0; r < static_cast<int>(w.robots.size()); ++r)
    if (r != robot) out.robots.push_back({world::Composition{r, {}}, w.robots[r].initial});
  return out;
}

namespace {
/// The contact allowance an object resting on support s has with the support's carrier.
void resting_contacts(const World& w, const ObjectAt& o, const std::vector<ObjectAt>& all,
                      double tol, std::vector<ContactAllowance>& out) {
  if (o.support < 0) return;
  const world::Support& s = w.supports.at(o.support);
  std::vector<Pose> poses(w.objects.size(), Pose::Identity());
  for (std::size_t i = 0; i < w.objects.size(); ++i) poses[i] = w.objects[i].initial;
  for (const ObjectAt& p : all) poses.at(p.object) = p.pose;
  const Eigen::Vector3d up = w.support_pose(o.support, poses).linear().col(2);
  const BodyRef ref{BodyRef::Kind::Object, o.object, -1};
  if (s.body >= 0) out.push_back({{BodyRef::Kind::Static, s.body, -1}, ref, tol, up});
  if (s.object >= 0) out.push_back({{BodyRef::Kind::Object, s.object, -1}, ref, tol, up});
}
}  // namespace

bool Checker::object_valid(const ObjectAt& o, const std::vector<ObjectAt>& others,
                           CollisionReport* report, double tol) const {
  const Impl& m = model_.impl();
  const World& w = model_.world();
  configurations_.fetch_add(1, std::memory_order_relaxed);
  CollisionReport local;
  CollisionReport& rep = report ? *report : local;
  rep = CollisionReport{};
  std::vector<ContactAllowance> contacts;
  Ctx ctx{m, w, contacts};
  std::vector<ObjectAt> all = others;
  all.push_back(o);
  resting_contacts(w, o, all, tol, ctx.contacts);
  for (const ObjectAt& x : others)
    if (x.object != o.object) resting_contacts(w, x, all, tol, ctx.contacts);
  std::vector<Moving> mine, rest;
  const BodyRef ref{BodyRef::Kind::Object, o.object, -1};
  add_body(mine, m.objects.at(o.object), o.pose, ref);
  for (const ObjectAt& x : others)
    if (x.object != o.object)
      add_body(rest, m.objects.at(x.object), x.pose, {BodyRef::Kind::Object, x.object, -1});
  bool ok = true;
  for (Moving& a : mine) {
    BodyRef other;
    bool hit = ctx.statics(a, &other);
    for (std::size_t k = 0; !hit && k < rest.size(); ++k)
      if (!w.collision_allowed(a.ref, rest[k].ref) && ctx.moving(a, rest[k])) {
        hit = true;
        other = rest[k].ref;
      }
    if (hit) {
      rep.collision = true;
      rep.a = a.ref;
      rep.b = other;
      ok = false;
      break;
    }
  }
  narrow_.fetch_add(ctx.narrow, std::memory_order_relaxed);
  return ok;
}

bool Checker::valid(const Query& q, CollisionReport* report) const {
  return valid_at(q, q.q, report);
}

bool Checker::valid_at(const Query& q, const Config& at, CollisionReport* report) const {
  const Impl& m = model_.impl();
  const World& w = model_.world();
  configurations_.fetch_add(1, std::memory_order_relaxed);
  CollisionReport local;
  CollisionReport& rep = report ? *report : local;
  rep = CollisionReport{};
  const world::Robot& robot = w.robots.at(q.composition.robot);
  if (q.check_bounds) {
    const std::string why = world::check_bounds(robot, at);
    if (!why.empty()) {
      rep.out_of_bounds = true;
      rep.bounds_message = why;
      return false;
    }
  }
  Scratch& sc = scratch();
  sc.contacts.assign(q.contacts.begin(), q.contacts.end());
  Ctx ctx{m, w, sc.contacts};
  if (!q.statics_only.empty()) ctx.statics_only = &q.statics_only;
  std::vector<Moving>& mine = sc.mine;
  std::vector<Moving>& others = sc.others;
  // The objects' own resting contacts do not matter here: only the queried robot's parts are
  // tested against them. The same bodies as the last query's (a roadmap's nodes checked one by
  // one against a standing body): the same parts, already placed.
  if (!same_others(sc, m.uid, q)) {
    others.clear();
    for (const ObjectAt& o : q.objects)
      add_body(others, m.objects.at(o.object), o.pose, {BodyRef::Kind::Object, o.object, -1});
    for (const RobotAt& r : q.robots) compose(m, w, r.composition, r.q, others, nullptr);
    sc.others_model = m.uid;
    sc.others_objects = q.objects;
    sc.others_robots = q.robots;
  }
  // The robot's parts are placed only where a narrow phase needs their poses (their boxes
  // cull most pairs); composed after `others`, whose compose() reuses the link poses.
  mine.clear();
  compose(m, w, q.composition, at, mine, &ctx.contacts, true);

  auto found = [&](const BodyRef& a, const BodyRef& b) {
    rep.collision = true;
    rep.a = a;
    rep.b = b;
    narrow_.fetch_add(ctx.narrow, std::memory_order_relaxed);
    culled_.fetch_add(ctx.culled, std::memory_order_relaxed);
    return false;
  };
  // Self-collision first: it needs no broad phase and fails fast on folded arms.
  if (q.self_collision) {
    const int nl = static_cast<int>(robot.links.size());
    std::vector<int>& first = sc.first;
    first.assign(nl + 1, 0);  // parts of link l: mine[first[l] .. first[l+1])
    for (int l = 0, k = 0; l <= nl; ++l) {
      first[l] = k;
      if (l < nl) k += static_cast<int>(m.links[q.composition.robot][l].size());
    }
    for (const auto& [la, lb] : m.self_pairs[q.composition.robot])
      for (int i = first[la]; i < first[la + 1]; ++i)
        for (int j = first[lb]; j < first[lb + 1]; ++j)
          if (ctx.moving(mine[i], mine[j])) return found(mine[i].ref, mine[j].ref);
    // Carried objects against the robot's links and each other.
    for (int i = first[nl]; i < static_cast<int>(mine.size()); ++i)
      for (int j = 0; j < i; ++j) {
        if (mine[j].ref == mine[i].ref || w.collision_allowed(mine[i].ref, mine[j].ref)) continue;
        if (ctx.moving(mine[j], mine[i])) return found(mine[i].ref, mine[j].ref);
      }
  }
  for (Moving& a : mine) {
    BodyRef other;
    if (q.statics && ctx.statics(a, &other)) return found(a.ref, other);
    for (Moving& b : others)
      if (!w.collision_allowed(a.ref, b.ref) && ctx.moving(a, b)) return found(a.ref, b.ref);
  }
  narrow_.fetch_add(ctx.narrow, std::memory_order_relaxed);
  culled_.fetch_add(ctx.culled, std::memory_order_relaxed);
  return true;
}

namespace {

/// A lower bound of distance(q) from the parts' boxes alone (for two box shapes their
/// separating-axis gap), over the same pairs: no self-distances, allowed or contact pairs.
/// distance()'s bodies, in the thread's buffers: the query's robot with what it carries
/// (`mine`), its objects and other robots (`others`); the statics stay in the model.
void distance_bodies(const CollisionModel::Impl& m, const World& w, const Query& q) {
  Scratch& sc = scratch();
  sc.dist_mine.clear();
  sc.dist_others.clear();
  compose(m, w, q.composition, q.q, sc.dist_mine, nullptr);
  for (const ObjectAt& o : q.objects)
    add_body(sc.dist_others, m.objects.at(o.object), o.pose, {BodyRef::Kind::Object, o.object, -1});
  for (const RobotAt& r : q.robots) compose(m, w, r.composition, r.q, sc.dist_others, nullptr);
}

/// The pairs distance() leaves out: a body against itself, allowed pairs, the query's contact
/// pairs, and statics the query leaves out.
bool distance_excluded(const World& w, const Query& q, const BodyRef& x, const BodyRef& y) {
  if (y.kind == BodyRef::Kind::Static && !static_admitted(q.statics_only, y.index)) return true;
  if (x == y || w.collision_allowed(x, y)) return true;
  for (const ContactAllowance& c : q.contacts)
    if ((c.a == x && c.b == y) || (c.a == y && c.b == x)) return true;
  return false;
}

/// A lower bound of the distance of two parts from their boxes' gap: for two box shapes the
/// larger separating-axis gap.
double pair_bound(const Part& pa, const Pose& ta, const Part& pb, const Pose& tb, double gap) {
  return pa.is_box && pb.is_box ? std::max(gap, box_gap(pa.box_half, ta, pb.box_half, tb)) : gap;
}

double clearance_bound(const CollisionModel::Impl& m, const World& w, const Query& q) {
  distance_bodies(m, w, q);
  const Scratch& sc = scratch();
  double gap = std::numeric_limits<double>::infinity();
  for (const Moving& a : sc.dist_mine) {
    for (const Moving& b : sc.dist_others) {
      if (distance_excluded(w, q, a.ref, b.ref)) continue;
      const double d = a.box.distance(b.box);
      gap = std::min(gap, d < gap ? pair_bound(*a.part, a.pose, *b.part, b.pose, d) : d);
    }
    if (!q.statics) continue;
    m.near_statics(a.box, gap, [&](int si, double d) {
      const auto& st = m.statics[si];
      if (distance_excluded(w, q, a.ref, {BodyRef::Kind::Static, st.body, -1})) return;
      gap = std::min(gap, pair_bound(*a.part, a.pose, st.part, st.pose, d));
    });
  }
  return gap;
}

}  // namespace

MotionResult Checker::motion_valid(const Query& q, const Config& a, const Config& b,
                                   const MotionOptions& opts) const {
  motions_.fetch_add(1, std::memory_order_relaxed);
  const World& w = model_.world();
  const world::Robot& r = w.robots.at(q.composition.robot);
  MotionResult res;
  // The robot alone uses the model's metric (its link radii are computed once); a carried
  // object widens the levers, so compositions get their own.
  const world::SweptMetric& metric = composition_metric(model_.impl(), w, q.composition);
  auto swept = [&] { return metric(a, b); };
  // The robot's parts against each other (self-collision, what it carries) depend on its
  // joints alone — the base moves them rigidly —, so they are sampled at the resolution of
  // the joints' own swept distance: the motion with the base held still.
  auto joints_swept = [&] {
    Config& held = scratch().held;
    held.assign(a.begin(), a.end());
    std::copy_n(b.begin(), std::min<std::size_t>(world::base_coords(r.base), b.size()),
                held.begin());
    return metric(held, b);
  };
  int n = opts.segments;
  if (n <= 0 && !opts.continuous)
    n = std::max(1, static_cast<int>(std::ceil(swept() / std::max(opts.resolution, 1e-9))));
  if (opts.continuous) {
    Query probe = q;
    constexpr double kExactBelow = 0.01;  // metres
    const double bound = swept();
    // distance() covers every pair but those it leaves out and valid() still checks: the
    // robot's own parts and the query's contact pairs (allowed within their tolerance). So
    // between the end points each configuration is checked exactly only against the bodies
    // the contacts name (`near`), and found invalid where the clearance drops under the minimum.
    Query near = q;
    auto named = [&](BodyRef::Kind kind, int index) {
      for (const ContactAllowance& c : q.contacts)
        if ((c.a.kind == kind && c.a.index == index) || (c.b.kind == kind && c.b.index == index))
          return true;
      return false;
    };
    near.objects.clear();
    for (const ObjectAt& o : q.objects)
      if (named(BodyRef::Kind::Object, o.object)) near.objects.push_back(o);
    near.robots.clear();
    for (const RobotAt& o : q.robots) {
      bool keep = named(BodyRef::Kind::Link, o.composition.robot);
      for (const world::Attachment& at : o.composition.attachments)
        keep = keep || named(BodyRef::Kind::Object, at.object);
      if (keep) near.robots.push_back(o);
    }
    near.statics_only.clear();
    for (const ContactAllowance& c : q.contacts)
      for (const BodyRef& x : {c.a, c.b})
        if (x.kind == BodyRef::Kind::Static && static_admitted(q.statics_only, x.index))
          near.statics_only.push_back(x.index);
    near.statics = q.statics && !near.statics_only.empty();
    double s = 0;
    int guard = 0;
    while (true) {
      const bool end = s <= 0 || s >= 1;
      world::interpolate(r, a, b, s, probe.q);
      near.q = probe.q;
      ++res.checked;
      if (!valid(end ? probe : near, &res.report)) {  // self-collision, bounds, or touching
        res.valid = false;
        res.first_invalid = s;
        return res;
      }
      if (s >= 1) break;
      // The boxes' bound where it is far from everything (a few box tests), the exact
      // distance near it (GJK).
      double d = clearance_bound(model_.impl(), w, probe);
      if (d < std::max(kExactBelow, opts.clearance)) d = distance(probe);
      if (d < opts.clearance || ++guard > 1000000) {
        res.valid = false;
        res.first_invalid = s;
        if (!end && !valid(probe, &res.report)) return res;  // the pair that touches
        res.report = {};
        res.report.message = "clearance " + std::to_string(d) + " is under the minimum of " +
                             std::to_string(opts.clearance) + " (continuous check)";
        return res;
      }
      s = bound <= 0 ? 1.0 : std::min(1.0, s + d / bound);
    }
    // Between the advancement points: self-collision and the contact pairs, on the
    // resolution's grid (box advancement; the joints' own swept distance for self-collision).
    const bool own_parts =
        q.self_collision && (!model_.impl().self_pairs[q.composition.robot].empty() ||
                             !q.composition.attachments.empty());
    if (!own_parts && near.objects.empty() && near.robots.empty() && !near.statics) return res;
    near.check_bounds = false;
    MotionOptions grid;
    grid.resolution = opts.resolution;
    grid.in_order = opts.in_order;
    const MotionResult between = motion_valid(near, a, b, grid);
    res.checked += between.checked;
    if (!between.valid) {
      res.valid = false;
      res.first_invalid = between.first_invalid;
      res.report = between.report;
    }
    return res;
  }
  const Impl& m = model_.impl();
  const bool self = q.self_collision && (!m.self_pairs[q.composition.robot].empty() ||
                                         !q.composition.attachments.empty());
  const double sw = swept();
  // Self-collision (what the robot carries against it too) on every stride-th sample and the
  // last: the joints move at most one sample's swept distance between two of them.
  int stride = n;
  if (self) {
    const double jsw = joints_swept();
    if (jsw > 0) stride = std::max(1, static_cast<int>(std::min(sw / jsw, static_cast<double>(n))));
  }
  // Sample k of the grid, into a buffer reused by every sample (`gq` for the gaps, `cq` for
  // the exact checks: a gap's sample is still in use while its exact check runs).
  Config gq, cq;
  auto sample = [&](int k, Config& out) -> const Config& {
    world::interpolate(r, a, b, static_cast<double>(k) / n, out);
    return out;
  };
  auto check = [&](int k) {
    ++res.checked;
    if (valid_at(q, sample(k, cq), &res.report)) return true;
    res.valid = false;
    res.first_invalid = static_cast<double>(k) / n;
    return false;
  };
  if (opts.in_order) {
    Query world_only = q;  // the samples between two self-collision ones
    world_only.self_collision = false;
    for (int k = 0; k <= n; ++k) {
      if (!self || k % stride == 0 || k == n) {
        if (!check(k)) return res;
        continue;
      }
      ++res.checked;
      if (!valid_at(world_only, sample(k, cq), &res.report)) {
        res.valid = false;
        res.first_invalid = static_cast<double>(k) / n;
        return res;
      }
    }
    return res;
  }
  // Box advancement: cover the grid's samples by gaps and skip those that cannot touch
  // anything (from the middle out where there is no self-collision to sample, below; in order
  // where there is). The parts' boxes hold the parts, so the smallest gap g between the moving
  // parts' boxes and the boxes of what they may hit (statics, the query's objects and robots) — for
  // two box shapes the larger separating-axis gap (box_gap) — bounds the clearance from
  // below, and no point moves more than swept / n per sample: the next
  // floor(g n / swept) samples touch nothing. Every other sample is checked exactly, so the
  // answer is the grid's, with far fewer exact checks — most samples of a roadmap edge are
  // far from the obstacles. Self-collision (links that can meet, carried objects) is checked
  // exactly at every stride-th sample; bounds hold between in-bounds ends (they are boxes in
  // the interpolated coordinates).
  if (q.check_bounds &&
      (!world::check_bounds(r, a).empty() || !world::check_bounds(r, b).empty())) {
    if (check(0)) check(n);  // reports the out-of-bounds end
    return res;
  }
  std::vector<Moving>& others = scratch().box_others;
  others.clear();
  for (const ObjectAt& o : q.objects)
    add_body(others, m.objects.at(o.object), o.pose, {BodyRef::Kind::Object, o.object, -1});
  for (const RobotAt& o : q.robots) compose(m, w, o.composition, o.q, others, nullptr);
  Query self_q;  // the robot alone: its parts against each other
  if (self) {
    self_q.composition = q.composition;
    self_q.contacts = q.contacts;
    self_q.contact_tolerance = q.contact_tolerance;
    self_q.statics = false;
    self_q.check_bounds = false;
  }
  const double per_sample = sw / n;
  std::vector<Moving>& mine = scratch().box_mine;
  // Boxes' gaps of 16 samples or more already skip plenty: only nearer ones are worth their
  // separating-axis gap.
  const double refine_below = 16 * per_sample;
  // The gap at sample k, or 0 once the sample is checked exactly and found valid; -1: invalid.
  // Gaps of `cap` or more are all the same to the caller (cap: what skips every sample left),
  // so the search for the smallest starts there and prunes every pair at least as far.
  // The same minimum as over every pair, for less: boxes are compared with the union of the
  // other side's boxes first. A box's gap to a union of boxes is at most its gap to each of
  // them, in floating point too (the corners' min/max are exact, subtraction, max, squares,
  // sums and sqrt are monotone), and every pair's bound is at least its boxes' gap: whatever
  // the union test drops could not have lowered the minimum.
  Box3 others_box{Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()),
                  Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity())};
  for (const Moving& pb : others) {
    others_box.lo = others_box.lo.cwiseMin(pb.box.lo);
    others_box.hi = others_box.hi.cwiseMax(pb.box.hi);
  }
  // Which pairs the world allows, once per motion (the parts come in the same order at
  // every sample).
  std::vector<char>& allowed = scratch().box_allowed;
  allowed.clear();
  std::vector<NearStatic>& near_statics = scratch().box_statics;
  const std::vector<int>* only = q.statics_only.empty() ? nullptr : &q.statics_only;
  auto gap_at = [&](int k, const Config& qk, double cap) {
    mine.clear();
    compose(m, w, q.composition, qk, mine, nullptr, true);
    if (allowed.empty() && !others.empty()) {
      // Once per pair of bodies: a body's parts come one after another.
      const std::size_t no = others.size();
      allowed.resize(mine.size() * no);
      for (std::size_t i = 0; i < mine.size(); ++i) {
        if (i > 0 && mine[i].ref == mine[i - 1].ref) {
          std::copy_n(allowed.begin() + (i - 1) * no, no, allowed.begin() + i * no);
          continue;
        }
        for (std::size_t j = 0; j < no; ++j)
          allowed[i * no + j] = j > 0 && others[j].ref == others[j - 1].ref
                                    ? allowed[i * no + j - 1]
                                    : w.collision_allowed(mine[i].ref, others[j].ref);
      }
    }
    double gap = cap;
    if (q.statics && !mine.empty()) {
      // The static parts nearer than cap to the union of the moving parts' boxes: the only
      // ones that can lower any part's gap under cap (one walk of the tree, not one a part),
      // nearest first, so that the first ones leave most of the others out.
      Box3 mine_box = mine[0].box;
      for (const Moving& pa : mine) {
        mine_box.lo = mine_box.lo.cwiseMin(pa.box.lo);
        mine_box.hi = mine_box.hi.cwiseMax(pa.box.hi);
      }
      near_statics.clear();
      m.near_statics(mine_box, cap, [&](int si, double d) { near_statics.push_back({d, si}); });
      std::sort(near_statics.begin(), near_statics.end(),
                [](const NearStatic& x, const NearStatic& y) {
                  return x.gap < y.gap || (x.gap == y.gap && x.part < y.part);
                });
      gap = static_gap(m, w, near_statics, mine, gap, only, refine_below);
    }
    for (std::size_t i = 0; i < mine.size() && gap > 0; ++i) {
      Moving& pa = mine[i];
      if (!others.empty() && pa.box.distance(others_box) < gap)
        for (std::size_t j = 0; j < others.size(); ++j) {
          if (allowed[i * others.size() + j]) continue;
          const Moving& pb = others[j];
          double d = pa.box.distance(pb.box);
          // (The separating-axis gap only matters under the gap so far.)
          if (d < gap && d < refine_below && pa.part->is_box && pb.part->is_box)
            d = std::max(d,
                         box_gap(pa.part->box_half, pa.place(), pb.part->box_half, pb.pose, gap));
          gap = std::min(gap, d);
        }
    }
    if (gap > 0) return gap;
    return check(k) ? 0.0 : -1.0;
  };
  if (!self) {
    // Nothing to check but the gaps: each covers the samples within its reach on both sides
    // of it, so the samples still uncovered are split round the middle of each span, in
    // bisection order (breadth first: near an obstacle the middle finds most invalid motions
    // with one gap). Every sample is covered by a gap or checked exactly, as in the walk below,
    // so the answer is the grid's; a gap covers twice the samples it covers there.
    std::vector<std::pair<int, int>>& spans = scratch().box_spans;
    std::vector<std::pair<double, double>>& cover = scratch().box_cover;
    spans.assign(1, {0, n});
    cover.clear();
    bool between = per_sample > 0;
    for (std::size_t head = 0; head < spans.size(); ++head) {
      const auto [lo, hi] = spans[head];
      const int k = lo + (hi - lo) / 2;
      // A gap of cap or more covers the whole span, and a sample beyond it on either side.
      const double cap = per_sample > 0 ? (std::max(k - lo, hi - k) + 1) * per_sample
                                        : std::numeric_limits<double>::infinity();
      const double gap = gap_at(k, sample(k, gq), cap);
      if (gap < 0) return res;
      if (between) {
        // The clearance at sample position x is at least gap - |x - k| per_sample.
        const double reach = (gap - opts.clearance) / per_sample;
        between = gap > opts.clearance;
        cover.emplace_back(k - reach, k + reach);
      }
      // Samples k ± j with j * per_sample < gap are strictly clear (0: k checked exactly).
      const int clear = gap == 0 ? 0
                        : per_sample > 0
                            ? static_cast<int>(std::ceil(std::min(gap / per_sample, 1e9))) - 1
                            : n;
      if (k - clear - 1 >= lo) spans.emplace_back(lo, k - clear - 1);
      if (k + clear + 1 <= hi) spans.emplace_back(k + clear + 1, hi);
    }
    if (between) {
      std::sort(cover.begin(), cover.end());
      double reached = 0;  // the motion is covered from sample 0 up to here
      for (const auto& [from, to] : cover) {
        if (from > reached) break;
        reached = std::max(reached, to);
      }
      res.clear_between = reached >= n;
    }
    return res;
  }
  // The middle first: near an obstacle, it finds most invalid edges with one check, as
  // bisection does. Only whether its boxes touch anything matters there (cap: the least gap).
  if (n >= 2 && gap_at(n / 2, sample(n / 2, gq), std::numeric_limits<double>::min()) < 0)
    return res;
  // Whether the gaps cover the motion between the samples too: no point of it moves more than
  // |x - k| per_sample from sample k to sample position x, so the clearance at x is at least
  // gap_k - |x - k| per_sample; `covered` is how far from 0 that keeps it over opts.clearance.
  bool between = per_sample > 0;
  double covered = 0;
  for (int k = 0, free_until = -1; k <= n; ++k) {
    if (k > free_until) {
      const double cap =
          per_sample > 0 ? (n - k + 1) * per_sample : std::numeric_limits<double>::infinity();
      const double gap = gap_at(k, sample(k, gq), cap);
      if (gap < 0) return res;
      if (between) {
        const double reach = (gap - opts.clearance) / per_sample;
        between = gap > opts.clearance && (k == 0 || k - reach <= covered);
        covered = std::max(covered, k + reach);
      }
      if (gap == 0) continue;  // checked exactly
      // Samples k + j with j * per_sample < gap are strictly clear.
      free_until =
          per_sample > 0 ? k + static_cast<int>(std::ceil(std::min(gap / per_sample, 1e9))) - 1 : n;
    }
    if (k % stride != 0 && k != n) {  // clear, and no self-check due: on to the next one due
      k = std::min({(k / stride + 1) * stride, free_until + 1, n}) - 1;
      continue;
    }
    ++res.checked;
    if (!valid_at(self_q, sample(k, cq), &res.report)) {
      res.valid = false;
      res.first_invalid = static_cast<double>(k) / n;
      return res;
    }
  }
  res.clear_between = between && covered >= n;
  return res;
}

double Checker::distance(const Query& q) const {
  distances_.fetch_add(1, std::memory_order_relaxed);
  const Impl& m = model_.impl();
  const World& w = model_.world();
  distance_bodies(m, w, q);
  const std::vector<Moving>& mine = scratch().dist_mine;
  const std::vector<Moving>& others = scratch().dist_others;
  auto excluded = [&](const BodyRef& x, const BodyRef& y) { return distance_excluded(w, q, x, y); };
  // The parts' boxes bound their distance from below — for two boxes their separating-axis
  // gap, tighter (pair_bound). First the pair of the smallest bound (the statics' tree pruned by
  // it), whose exact distance is the first best; then the exact distance of every other pair
  // whose bound is under the best so far: the same minimum as over every pair, mostly for one
  // or two GJK calls and a few tree nodes.
  auto exact = [&](const Part& pa, const Pose& ta, const Part& pb, const Pose& tb,
                   double box_gap_ab) {
    for (auto solver : {fcl::GST_INDEP, fcl::GST_LIBCCD}) {
      try {
        fcl::DistanceRequestd req;
        req.gjk_solver_type = solver;
        fcl::DistanceResultd res;
        fcl::distance(pa.dist_geom.get(), ta, pb.dist_geom.get(), tb, req, res);
        return std::max(0.0, res.min_distance);
      } catch (const std::exception&) {
        // libccd's EPA throws on degenerate simplices (fcl #319); try the other solver.
      }
    }
    fcl::CollisionResultd res;
    fcl::collide(pa.geom.get(), ta, pb.geom.get(), tb, m.request, res);
    return res.isCollision() ? 0.0 : box_gap_ab;
  };
  auto static_ref = [&](int si) { return BodyRef{BodyRef::Kind::Static, m.statics[si].body, -1}; };
  double bound = std::numeric_limits<double>::infinity();
  int ca = -1, cb = 0;  // the pair of the smallest bound: mine[ca], others[cb] or static ~cb
  double cgap = 0;
  for (int i = 0; i < static_cast<int>(mine.size()); ++i) {
    const Moving& a = mine[i];
    for (int j = 0; j < static_cast<int>(others.size()); ++j) {
      const Moving& b = others[j];
      double g = a.box.distance(b.box);
      if (g >= bound || excluded(a.ref, b.ref)) continue;
      const double lb = pair_bound(*a.part, a.pose, *b.part, b.pose, g);
      if (lb < bound) std::tie(bound, ca, cb, cgap) = std::make_tuple(lb, i, j, g);
    }
    if (!q.statics) continue;
    m.near_statics(a.box, bound, [&](int si, double g) {
      if (excluded(a.ref, static_ref(si))) return;
      const auto& st = m.statics[si];
      const double lb = pair_bound(*a.part, a.pose, st.part, st.pose, g);
      if (lb < bound) std::tie(bound, ca, cb, cgap) = std::make_tuple(lb, i, ~si, g);
    });
  }
  double best = std::numeric_limits<double>::infinity();
  if (ca < 0) return best;
  {
    const Moving& a = mine[ca];
    best = cb >= 0 ? exact(*a.part, a.pose, *others[cb].part, others[cb].pose, cgap)
                   : exact(*a.part, a.pose, m.statics[~cb].part, m.statics[~cb].pose, cgap);
  }
  for (int i = 0; i < static_cast<int>(mine.size()) && best > 0; ++i) {
    const Moving& a = mine[i];
    for (int j = 0; j < static_cast<int>(others.size()) && best > 0; ++j) {
      const Moving& b = others[j];
      const double g = a.box.distance(b.box);
      if ((i == ca && j == cb) || g >= best || excluded(a.ref, b.ref) ||
          pair_bound(*a.part, a.pose, *b.part, b.pose, g) >= best)
        continue;
      best = std::min(best, exact(*a.part, a.pose, *b.part, b.pose, g));
    }
    if (!q.statics || best <= 0) continue;
    m.near_statics(a.box, best, [&](int si, double g) {
      if ((i == ca && ~si == cb) || best <= 0 || excluded(a.ref, static_ref(si))) return;
      const auto& st = m.statics[si];
      if (pair_bound(*a.part, a.pose, st.part, st.pose, g) >= best) return;
      best = std::min(best, exact(*a.part, a.pose, st.part, st.pose, g));
    });
  }
  return best <= 0 ? 0 : best;
}

bool Checker::attachment_valid(const world::Composition& c, CollisionReport* report,
                               double tol) const {
  const Impl& m = model_.impl();
  const World& w = model_.world();
  CollisionReport local;
  CollisionReport& rep = report ? *report : local;
  rep = CollisionReport{};
  const world::Robot& r = w.robots.at(c.robot);
  std::vector<Moving> parts;
  compose(m, w, c, world::home_config(r), parts, nullptr);
  std::vector<Pose> links = world::forward_kinematics(r, world::home_config(r)), att;
  world::attachment_poses(c, links, att);
  std::vector<ContactAllowance> contacts;
  Ctx ctx{m, w, contacts};
  for (std::size_t i = 0; i < c.attachments.size(); ++i) {
    const world::Attachment& a = c.attachments[i];
    const bool on_link = a.parent_attachment < 0;
    const BodyRef parent =
        on_link ? BodyRef{BodyRef::Kind::Link, c.robot, a.link}
                : BodyRef{BodyRef::Kind::Object, c.attachments[a.parent_attachment].object, -1};
    const Pose& pp = on_link ? links[a.link] : att[a.parent_attachment];
    ctx.contacts.push_back(
        {parent, {BodyRef::Kind::Object, a.object, -1}, tol, pp.linear().col(2)});
  }
  for (Moving& x : parts) {
    if (x.ref.kind != BodyRef::Kind::Object) continue;
    for (const ContactAllowance& ca : ctx.contacts) {
      if (!(ca.b == x.ref)) continue;
      for (Moving& y : parts)
        if (y.ref == ca.a && ctx.moving(y, x)) {
          rep.collision = true;
          rep.a = x.ref;
          rep.b = y.ref;
          narrow_.fetch_add(ctx.narrow, std::memory_order_relaxed);
          return false;
        }
    }
  }
  narrow_.fetch_add(ctx.narrow, std::memory_order_relaxed);
  return true;
}

Counters Checker::counters() const {
  Counters c;
  c.configurations = configurations_.load(std::memory_order_relaxed);
  c.motions = motions_.load(std::memory_order_relaxed);
  c.narrow_phase = narrow_.load(std::memory_order_relaxed);
  c.culled = culled_.load(std::memory_order_relaxed);
  c.distances = distances_.load(std::memory_order_relaxed);
  return c;
}

void Checker::reset_counters() {
  configurations_ = 0;
  motions_ = 0;
  narrow_ = 0;
  culled_ = 0;
  distances_ = 0;
}

}  // namespace asymov::collision
