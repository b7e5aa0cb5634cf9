#include "roadmap/roadmap.hpp"

// NearestNeighborsGNATNoThreadSafety.h uses std::cout without including <iostream>.
#include <iostream>
// (kept apart so that include sorting cannot move it below the OMPL header)

#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <type_traits>
#include <unordered_map>
#include <variant>

#include "common/pair_order.hpp"
#include "roadmap/kd_nearest.hpp"
#include "world/kinematics.hpp"

namespace asymov::roadmap {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
/// Candidate paths a lazy search tries before the exact (check-on-expansion) one takes over.
constexpr int kLazyRounds = 8;
// Roadmap::cut_ per edge: not checked beyond the resolution, cut, checked exactly (or found,
// when it was added, clear all along: Roadmap::edge_valid).
constexpr std::uint8_t kCut = 1, kExact = 2;
/// A body cache's edge state (Impl::BodyCache): valid, and clear of the body by more than the
/// continuous check's least clearance (MotionOptions::clearance) all along.
constexpr std::int8_t kSettled = 3;
const double kClearance = collision::MotionOptions{}.clearance;
/// Roadmap size from which Params::nn_epsilon applies.
constexpr int kApproximateFrom = 4096;
constexpr double kPi = 3.14159265358979323846;
constexpr char kMagic[8] = {'A', 'S', 'Y', 'R', 'O', 'A', 'D', '1'};
constexpr std::uint32_t kVersion = 2;  // 2: the world fingerprint after the header

/// FNV-1a over the saved payload: a truncated or altered file is refused, not half-loaded.
std::uint64_t fnv(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

/// FNV-1a, fed field by field (Roadmap::world_fingerprint).
struct Hasher {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ull;
  }
  void u(std::uint64_t v) { bytes(&v, sizeof v); }
  void d(double v) { bytes(&v, sizeof v); }
  void pose(const world::Pose& p) {
    for (int i = 0; i < 16; ++i) d(p.matrix().data()[i]);
  }
  void vec(const Eigen::Vector3d& v) {
    d(v.x());
    d(v.y());
    d(v.z());
  }
  void geoms(const std::vector<world::Geom>& gs) {
    u(gs.size());
    for (const world::Geom& g : gs) {
      u(g.shape.index());
      pose(g.origin);
      std::visit(
          [&](const auto& sh) {
            using T = std::decay_t<decltype(sh)>;
            if constexpr (std::is_same_v<T, world::Box>) {
              vec(sh.size);
            } else if constexpr (std::is_same_v<T, world::Cylinder> ||
                                 std::is_same_v<T, world::Capsule>) {
              d(sh.radius);
              d(sh.length);
            } else if constexpr (std::is_same_v<T, world::Sphere>) {
              d(sh.radius);
            } else {
              vec(sh.scale);
              u(sh.mesh ? sh.mesh->vertices.size() : 0);
              if (sh.mesh) {
                for (const auto& v : sh.mesh->vertices) vec(v);
                for (const auto& t : sh.mesh->triangles) bytes(t.data(), sizeof t);
              }
            }
          },
          g.shape);
    }
  }
};

/// A body standing still while the roadmap is queried, keyed by its exact pose / configuration
/// bits (a cache hit needs the same pose, not a nearby one).
struct BodyKey {
  int kind;  // 0 object, 1 robot
  int index;
  std::vector<std::uint64_t> bits;
  bool operator<(const BodyKey& o) const {
    return std::tie(kind, index, bits) < std::tie(o.kind, o.index, o.bits);
  }
};

/// Radius around the base origin that holds every point of the robot (and what its links
/// carry) at any configuration: along each chain, joint offsets plus prismatic travel, plus the
/// link's own radius. Conservative, used only to skip exact checks for far-away bodies.

void put_bits(std::vector<std::uint64_t>& out, double d) {
  std::uint64_t u;
  std::memcpy(&u, &d, sizeof u);
  out.push_back(u);
}
}  // namespace

double composition_reach(const world::Robot& r, const std::vector<double>& extra) {
  std::vector<double> d(r.links.size(), 0.0);
  for (const world::Joint& j : r.joints) {
    double travel = j.origin.translation().norm();
    if (j.type == world::JointType::Prismatic)
      travel += std::max(std::abs(j.lower), std::abs(j.upper));
    d[j.child] = d[j.parent] + travel;
  }
  double reach = 0;
  for (std::size_t i = 0; i < r.links.size(); ++i)
    reach = std::max(reach,
                     d[i] + world::link_radius(r.links[i]) + (i < extra.size() ? extra[i] : 0.0));
  return reach;
}

const char* to_string(RoadType t) {
  switch (t) {
    case RoadType::Transit:
      return "transit";
    case RoadType::Transfer:
      return "transfer";
    case RoadType::GraspPlacement:
      return "grasp-placement";
  }
  return "?";
}

namespace {

/// A planar base whose other joints are all prismatic or fixed (a forklift): every point of
/// the composition, at any joint values, lies in the vertical cylinder of radius `rho` round
/// the base point, between `zlo` and `zhi` above it — a much tighter bound than reach() for
/// bodies beside it. `planar` false: reach()'s sphere only.
struct MoverBound {
  bool planar = false;
  double rho = 0, zlo = 0, zhi = 0;
  /// The footprint: the bounds' horizontal rectangle in the frame of the base coordinates
  /// (x, y, θ), and circles of radius `disc` round `discs` that cover it (squares or nearly
  /// along its longer side): far tighter than the cylinder round a long mover (a forklift).
  Eigen::Vector2d foot_lo = Eigen::Vector2d::Zero(), foot_hi = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> discs;
  double disc = 0;
};

/// The composition's vertical-cylinder bound, when its base is
/// planar, the base origin is not turned, and no revolute joint turns links against the base:
/// then every point is an affine function of the joint values with a constant orientation in
/// the base frame, so the bounds at the corners of the joint limits hold every configuration.
MoverBound mover_bound(const world::World& w, const world::Composition& c) {
  MoverBound b;
  const world::Robot& r = w.robots.at(c.robot);
  if (r.base != world::BaseType::Planar || !r.base_origin.linear().isIdentity(1e-12)) return b;
  std::vector<const world::Joint*> prismatic;
  for (const world::Joint& j : r.joints) {
    if (j.type == world::JointType::Revolute) return b;
    if (j.type == world::JointType::Prismatic) prismatic.push_back(&j);
  }
  if (prismatic.size() > 10) return b;
  const Eigen::Vector3d origin = r.base_origin.translation();
  Eigen::AlignedBox3d box;
  const int base = world::base_coords(r.base);
  for (unsigned corner = 0; corner < (1u << prismatic.size()); ++corner) {
    Config q(static_cast<std::size_t>(r.dof()), 0.0);
    for (std::size_t k = 0; k < prismatic.size(); ++k)
      q[base + k] = corner >> k & 1 ? prismatic[k]->upper : prismatic[k]->lower;
    box.extend(world::composition_bounds(w, c, q));
  }
  if (box.isEmpty()) return b;
  b.planar = true;
  for (int k = 0; k < 4; ++k)
    b.rho = std::max(b.rho,
                     std::hypot(k & 1 ? box.max().x() - origin.x() : box.min().x() - origin.x(),
                                k & 2 ? box.max().y() - origin.y() : box.min().y() - origin.y()));
  b.zlo = box.min().z() - origin.z();
  b.zhi = box.max().z() - origin.z();
  b.foot_lo = box.min().head<2>();
  b.foot_hi = box.max().head<2>();
  const Eigen::Vector2d size = b.foot_hi - b.foot_lo;
  const int along = size.x() >= size.y() ? 0 : 1;
  const int pieces = static_cast<int>(
      std::clamp(std::ceil(size[along] / std::max(size[1 - along], 1e-9) - 1e-9), 1.0, 4.0));
  Eigen::Vector2d piece = size;
  piece[along] /= pieces;
  b.disc = 0.5 * piece.norm();
  for (int k = 0; k < pieces; ++k) {
    Eigen::Vector2d centre = b.foot_lo + 0.5 * piece;
    centre[along] += k * piece[along];
    b.discs.push_back(centre);
  }
  return b;
}

}  // namespace

/// ALT lower bounds (Goldberg & Harrelson's A*, landmarks, triangle inequality) for the
/// roadmap's searches: the roadmap distance from a few landmark nodes to every node, over every
/// edge ever added (cut ones too, so a bound for any search that takes fewer). For a landmark
/// L, |d(L, v) - d(L, t)| <= d(v, t); the largest of these and the metric is still admissible
/// and consistent, so A* returns the same shortest paths and expands fewer nodes (hanoi-p0bis:
/// about 150 nodes popped per node of the path found with the metric alone, the transit
/// roadmaps' walls and pegs in between). Edges are only ever added, and an added edge only
/// shortens distances: the distances are caught up by a Dijkstra that propagates the decreases
/// from the new edges' ends. Landmarks are picked farthest-first in the largest component and
/// picked again when the roadmap has doubled since.
struct Roadmap::Landmarks {
  static constexpr int kMax = 8;
  static constexpr std::size_t kMinNodes = 256;  ///< below: the metric alone
  int k = 0;                                     ///< landmarks in use
  std::vector<double> dist;                      ///< node-major: dist[v * k + i]
  std::size_t edges_seen = 0, nodes_at_build = 0, builds = 0;
  std::vector<std::pair<double, int>> open;  ///< Dijkstra's heap (scratch)
  /// Changes whenever the bounds may: cached heuristic values are kept only while it holds.
  std::size_t stamp() const { return edges_seen ^ (builds << 40); }

  /// max over the landmarks of |d(L, v) - d(L, t)|, shrunk by a relative 1e-12 so that the
  /// rounding of the distances' sums never makes it exceed d(v, t).
  double bound(int v, int t) const {
    const double* dv = &dist[static_cast<std::size_t>(v) * static_cast<std::size_t>(k)];
    const double* dt = &dist[static_cast<std::size_t>(t) * static_cast<std::size_t>(k)];
    double best = 0;
    // (Where either distance is infinite the difference is infinite or NaN, and fails the
    // test: the pairs of finite distances only, without a branch per landmark.)
    for (int i = 0; i < k; ++i) {
      const double x = std::abs(dv[i] - dt[i]);
      best = x < kInfinity && x > best ? x : best;
    }
    return best * (1 - 1e-12);
  }
};

struct Roadmap::Impl {
  ompl::RNG rng;
  ompl::RNG shortcut_rng;
  world::SweptMetric metric;
  const std::vector<Node>* nodes = nullptr;
  Config query;  // the configuration id -1 stands for in nearest-neighbour queries
  ompl::NearestNeighborsGNATNoThreadSafety<int> nn;
  /// Free bases: the k-d tree over embed()'s bound instead of GNAT (the same neighbours, far
  /// fewer metric evaluations in SE(3)).
  std::optional<KdNearest> kd;
  double kd_lever = 0;                 ///< the metric's rotation lever (measured, rounded down)
  std::vector<double> kd_joint_lever;  ///< per movable joint coordinate
  std::vector<double> kd_f, kd_g;      ///< scratch: a query's two embeddings
  double epsilon = 0;                  ///< Params::nn_epsilon
  MoverBound mover;                    ///< the composition's vertical-cylinder bound
  /// Per node: where its base stands (the constraints' culling asks for it per edge and body),
  /// made with the node (add_node_record()).
  std::vector<Eigen::Vector3d> base_points;
  /// Id -> check result, open addressing with linear probing: IdStates' table while few ids
  /// are known (a fifth of the hybrid search's time once went to the chains of a node-based
  /// hash map).
  class SparseStates {
   public:
    /// The entry of `e` (0 when it was not there: unknown).
    /// (The growth out of line: the lookup, asked for every edge a search relaxes, stays
    /// small.)
    std::int8_t& at(int e) {
      if ((size_ + 1) * 2 > keys_.size()) grow();
      return values_[probe(e)];
    }
    std::int8_t get(int e) const {
      if (keys_.empty()) return 0;
      for (std::size_t i = slot(e);; i = (i + 1) & (keys_.size() - 1)) {
        if (keys_[i] == e) return values_[i];
        if (keys_[i] < 0) return 0;
      }
    }

    std::size_t size() const { return size_; }
    template <class F>
    void for_each(F&& f) const {
      for (std::size_t i = 0; i < keys_.size(); ++i)
        if (keys_[i] >= 0) f(keys_[i], values_[i]);
    }

   private:
    std::size_t slot(int e) const {
      return (static_cast<std::uint32_t>(e) * 0x9E3779B1u) & (keys_.size() - 1);
    }
    /// The slot of e, taken for it when it was not there.
    std::size_t probe(int e) {
      std::size_t i = slot(e);
      while (keys_[i] != e) {
        if (keys_[i] < 0) {
          keys_[i] = e;
          ++size_;
          return i;
        }
        i = (i + 1) & (keys_.size() - 1);
      }
      return i;
    }
    [[gnu::noinline]] void grow() {
      std::vector<int> keys = std::move(keys_);
      std::vector<std::int8_t> values = std::move(values_);
      keys_.assign(std::max<std::size_t>(64, keys.size() * 2), -1);
      values_.assign(keys_.size(), 0);
      size_ = 0;
      for (std::size_t i = 0; i < keys.size(); ++i)
        if (keys[i] >= 0) values_[probe(keys[i])] = values[i];
    }
    std::vector<int> keys_;  // -1: empty
    std::vector<std::int8_t> values_;
    std::size_t size_ = 0;
  };
  /// Node (or edge) id -> check result: sparse while few are known, an array over the
  /// roadmap's nodes (edges) once a sixteenth of them are (the caches the searches keep
  /// asking; the array takes no more room than the table it replaces).
  class IdStates {
   public:
    std::int8_t get(int n) const {
      if (dense_.empty()) return sparse_.get(n);
      return static_cast<std::size_t>(n) < dense_.size() ? dense_[static_cast<std::size_t>(n)] : 0;
    }
    /// The entry of node n of a roadmap of `count` nodes (0 when unknown).
    std::int8_t& at(int n, std::size_t count) {
      if (dense_.empty() && count >= 64 && sparse_.size() * 16 >= count) {
        dense_.assign(count, 0);
        sparse_.for_each([&](int k, std::int8_t v) { dense_[static_cast<std::size_t>(k)] = v; });
        sparse_ = SparseStates();
      }
      if (dense_.empty()) return sparse_.at(n);
      if (static_cast<std::size_t>(n) >= dense_.size()) dense_.resize(count, 0);
      return dense_[static_cast<std::size_t>(n)];
    }

   private:
    SparseStates sparse_;
    std::vector<std::int8_t> dense_;
  };
  /// What one standing body (at one pose) leaves valid: only the nodes and edges checked
  /// against it. A body stands at many poses over a search, most never asked about again
  /// (hanoi-p0bis: thousands of caches beside roadmaps of thousands of nodes), so a cache
  /// takes nothing per node of the roadmap until it knows many of them.
  struct BodyCache {
    IdStates nodes;  // node id -> 0 unknown, 1 valid, 2 invalid
    /// The same per edge id, and kSettled: valid, and clear of the body by more than the
    /// continuous check's clearance all along the motion (its bound, or its check's boxes,
    /// say so).
    IdStates edges;
    /// The nodes and edges found invalid (2) above, in the order found: a constraint marks
    /// them in its memo at once instead of asking every cache about every entry it visits.
    std::vector<int> bad_nodes, bad_edges;
    /// The body's bounds where it stands (a function of the key), once computed.
    bool has_bounds = false;
    Eigen::AlignedBox3d bounds;
  };
  std::map<BodyKey, BodyCache> caches;
  /// A constraint's per-node and per-edge memos (Constraint::memos): handed back, emptied,
  /// when the constraint ends, and leased again by the next.
  struct Memos {
    std::vector<std::int8_t> node, edge;
  };
  struct MemoReturn {
    std::vector<std::unique_ptr<Memos>>* spare;
    void operator()(Memos* m) const {
      m->node.clear();
      m->edge.clear();
      spare->emplace_back(m);
    }
  };
  using MemoLease = std::unique_ptr<Memos, MemoReturn>;
  std::vector<std::unique_ptr<Memos>> spare_memos;
  MemoLease lease_memos() {
    if (spare_memos.empty()) return MemoLease(new Memos, MemoReturn{&spare_memos});
    Memos* m = spare_memos.back().release();
    spare_memos.pop_back();
    return MemoLease(m, MemoReturn{&spare_memos});
  }
  BodyKey lookup{0, -1, {}};  ///< constraint()'s key buffer
  // graph_distance's scratch (growth is single-threaded, like every mutation of a roadmap).
  std::vector<double> gd_dist;
  std::vector<int> gd_touched;
  std::vector<std::pair<double, int>> gd_open;
  Landmarks lm;

  const Config& cfg(int i) const { return i < 0 ? query : (*nodes)[i].q; }

  /// A*'s heuristic toward one target, per node (-1: not computed yet), kept from one search
  /// to the next while the target stays the same (the lazy searches' rounds, and reach_random's
  /// draws of the same target): a node's configuration never changes once added, and the
  /// landmark bounds only while no edge is added (`stamp`: the landmarks' edge count).
  std::vector<double> astar_h;
  int astar_h_target = -1;
  std::size_t astar_h_stamp = 0;
  std::vector<double>& heuristic_to(int b, std::size_t count, std::size_t stamp) {
    if (astar_h_target != b || astar_h_stamp != stamp) {
      astar_h.assign(count, -1);
      astar_h_target = b;
      astar_h_stamp = stamp;
    } else {
      astar_h.resize(count, -1);
    }
    return astar_h;
  }

  /// Free base: position, 2 × lever × unit quaternion (`flip`: its antipode), lever × each joint.
  /// Its Euclidean distance is at most the metric: the angle θ between two rotations is at
  /// least twice the chord between their nearer quaternions (θ = 4 asin(chord / 2)), and a
  /// sum of norms is at least the norm of the whole.
  void embed(const Config& q, bool flip, std::vector<double>& f) const {
    f.resize(7 + kd_joint_lever.size());
    Eigen::Vector4d u(q[3], q[4], q[5], q[6]);
    u.normalize();
    if (flip) u = -u;
    for (int i = 0; i < 3; ++i) f[i] = q[i];
    for (int i = 0; i < 4; ++i) f[3 + i] = 2 * kd_lever * u[i];
    for (std::size_t i = 0; i < kd_joint_lever.size(); ++i) f[7 + i] = kd_joint_lever[i] * q[7 + i];
  }
  void index(int id) {
    if (!kd) {
      nn.add(id);
      return;
    }
    const Config& q = (*nodes)[id].q;
    embed(q, q[6] < 0, kd_f);  // stored with w >= 0: one hemisphere, a tighter tree
    kd->add(id, kd_f.data());
  }
  void nearest(const Config& q, std::size_t k, std::vector<int>& out) {
    if (!kd) {
      query = q;
      nn.nearestK(-1, k, out);
      return;
    }
    // Small roadmaps are searched exactly: cheap there, and their exact neighbours give shorter
    // edges (cubicles: 20 % more collision checks with approximate ones).
    kd->set_epsilon(kd->size() >= kApproximateFrom ? epsilon : 0);
    embed(q, false, kd_f);
    embed(q, true, kd_g);
    kd->nearest_k(
        {kd_f.data(), kd_g.data()}, k, [&](int id) { return metric(q, (*nodes)[id].q); }, out);
  }
};

Roadmap::Roadmap(const collision::Checker& checker, world::Composition composition, RoadType type,
                 Params params)
    : checker_(&checker),
      comp_(std::move(composition)),
      type_(type),
      params_(params),
      impl_(std::make_unique<Impl>()) {
  const world::World& w = checker.world();
  const std::vector<double> extra = world::attachment_reach(w, comp_);
  impl_->metric = world::SweptMetric(w.robots.at(comp_.robot), &extra);
  reach_ = composition_reach(w.robots.at(comp_.robot), extra);
  impl_->rng.setLocalSeed(params.seed);
  impl_->shortcut_rng.setLocalSeed(params.seed ^ 0x9e3779b9u);
  impl_->nodes = &nodes_;
  Impl* im = impl_.get();
  impl_->nn.setDistanceFunction(
      [im](const int& a, const int& b) { return im->metric(im->cfg(a), im->cfg(b)); });
  const world::Robot& r = w.robots.at(comp_.robot);
  impl_->mover = mover_bound(w, comp_);
  if (r.base == world::BaseType::Free) {
    // The metric's levers, measured on it (a sum of independent terms), rounded down so that
    // the embedding stays a lower bound.
    constexpr double kDown = 1 - 1e-9;
    Config a(static_cast<std::size_t>(r.dof()), 0.0);
    a[6] = 1;
    Config b = a;
    b[3] = std::sin(kPi / 4);
    b[6] = std::cos(kPi / 4);
    impl_->kd_lever = impl_->metric(a, b) / (kPi / 2) * kDown;
    for (std::size_t i = 7; i < a.size(); ++i) {
      b = a;
      b[i] = 1;
      impl_->kd_joint_lever.push_back(impl_->metric(a, b) * kDown);
    }
    std::vector<int> group(a.size(), 0);  // position; rotation; each joint
    for (std::size_t i = 3; i < a.size(); ++i) group[i] = i < 7 ? 1 : static_cast<int>(i) - 5;
    impl_->kd.emplace(std::move(group));
    impl_->epsilon = params_.nn_epsilon;
  }
}

Roadmap::~Roadmap() = default;
Roadmap::Roadmap(Roadmap&& o) noexcept
    : checker_(o.checker_),
      comp_(std::move(o.comp_)),
      type_(o.type_),
      params_(o.params_),
      nodes_(std::move(o.nodes_)),
      edges_(std::move(o.edges_)),
      cut_(std::move(o.cut_)),
      cut_count_(o.cut_count_),
      adj_(std::move(o.adj_)),
      parent_(std::move(o.parent_)),
      components_(o.components_),
      contacts_(std::move(o.contacts_)),
      leaf_(std::move(o.leaf_)),
      version_(o.version_),
      reach_(o.reach_),
      impl_(std::move(o.impl_)) {
  impl_->nodes = &nodes_;  // the neighbour structure reads this roadmap's nodes
}

Roadmap& Roadmap::operator=(Roadmap&& o) noexcept {
  checker_ = o.checker_;
  comp_ = std::move(o.comp_);
  type_ = o.type_;
  params_ = o.params_;
  nodes_ = std::move(o.nodes_);
  edges_ = std::move(o.edges_);
  cut_ = std::move(o.cut_);
  cut_count_ = o.cut_count_;
  adj_ = std::move(o.adj_);
  parent_ = std::move(o.parent_);
  components_ = o.components_;
  contacts_ = std::move(o.contacts_);
  leaf_ = std::move(o.leaf_);
  version_ = o.version_;
  reach_ = o.reach_;
  impl_ = std::move(o.impl_);
  impl_->nodes = &nodes_;
  return *this;
}

double Roadmap::distance(const Config& a, const Config& b) const {
  return impl_->metric(a, b);
}

int Roadmap::find(int x) const {
  while (parent_[x] != x) {
    parent_[x] = parent_[parent_[x]];
    x = parent_[x];
  }
  return x;
}

bool Roadmap::unite(int a, int b) {
  a = find(a);
  b = find(b);
  if (a == b) return false;
  if (a > b) std::swap(a, b);  // the smaller id is the root: labels are deterministic
  parent_[b] = a;
  --components_;
  return true;
}

int Roadmap::component(int n) const {
  return find(n);
}

collision::Query Roadmap::base_query(const Config& q) const {
  collision::Query query = collision::query_for(comp_.robot, q);
  query.composition = comp_;
  query.contacts = contacts_;
  return query;
}

void Roadmap::set_contacts(std::vector<collision::ContactAllowance> contacts) {
  contacts_ = std::move(contacts);
}

bool Roadmap::edge_valid(const Config& a, const Config& b, ExtendStats* s, bool* exact) const {
  collision::Query q = base_query(a);
  collision::MotionOptions mo;
  mo.segments = std::max(1, static_cast<int>(std::ceil(distance(a, b) / params_.resolution)));
  const collision::MotionResult r = checker_->motion_valid(q, a, b, mo);
  if (s) s->checks += static_cast<std::uint64_t>(r.checked);
  // This is the very check edge_exact() starts with on the edge a -> b (the same query and
  // samples: distance() is the checker's swept bound for this composition, so the resolution
  // gives the same count); where its boxes' gaps cover the whole motion, edge_exact() would
  // conclude at once that the continuous check passes.
  if (exact) *exact = r.valid && r.clear_between;
  return r.valid;
}

void Roadmap::add_node_record(Config q) {
  impl_->base_points.push_back(world::base_position(checker_->world().robots[comp_.robot], q));
  nodes_.push_back({std::move(q)});
  adj_.emplace_back();
}

int Roadmap::insert(const Config& q, ExtendStats* s) {
  const int id = static_cast<int>(nodes_.size());
  const int n = id;
  int k = params_.max_neighbours;
  if (k <= 0) {
    const double d = static_cast<double>(q.size());
    k = std::max(5, static_cast<int>(std::ceil(std::exp(1.0) * (1 + 1 / d) *
                                               std::log(static_cast<double>(n) + 1))));
  }
  std::vector<int> near;
  if (n > 0) impl_->nearest(q, static_cast<std::size_t>(k), near);
  add_node_record(q);
  parent_.push_back(id);
  leaf_.push_back(0);
  ++components_;
  ++version_;
  if (s) ++s->nodes_added;
  for (int u : near) {
    if (leaf_[u]) continue;
    const double len = distance(q, nodes_[u].q);
    if (params_.max_edge > 0 && len > params_.max_edge) continue;
    // Once linked, only neighbours of other components are worth an edge check — or, with
    // useful cycles, those the roadmap reaches only by a detour.
    if (!adj_[id].empty() && find(u) == find(id) &&
        (params_.cycle_factor <= 0 ||
         graph_distance(id, u, params_.cycle_factor * len) <= params_.cycle_factor * len))
      continue;
    bool exact = false;
    if (!edge_valid(nodes_[u].q, q, s, &exact)) continue;
    const int e = static_cast<int>(edges_.size());
    edges_.push_back({u, id, len});
    cut_.push_back(exact ? kExact : 0);
    adj_[id].emplace_back(u, e);
    adj_[u].emplace_back(id, e);
    if (s) ++s->edges_added;
    if (unite(u, id)) {
      ++version_;
      if (s) ++s->merges;
    }
  }
  impl_->index(id);
  return id;
}

double Roadmap::graph_distance(int from, int to, double bound) const {
  // Local: only nodes within `bound` of `from` are settled; the distance array is kept between
  // calls and only the entries touched are reset.
  std::vector<double>& dist = impl_->gd_dist;
  std::vector<int>& touched = impl_->gd_touched;
  auto& open = impl_->gd_open;
  if (dist.size() < nodes_.size()) dist.resize(nodes_.size(), kInfinity);
  const auto reset = [&] {
    for (int n : touched) dist[n] = kInfinity;
    touched.clear();
    open.clear();
  };
  const auto greater = [](const std::pair<double, int>& x, const std::pair<double, int>& y) {
    return x.first > y.first;
  };
  dist[from] = 0;
  touched.push_back(from);
  open.push_back({0.0, from});
  while (!open.empty()) {
    std::pop_heap(open.begin(), open.end(), greater);
    const auto [d, n] = open.back();
    open.pop_back();
    if (n == to) {
      reset();
      return d;
    }
    if (d > dist[n]) continue;
    for (const auto& [v, e] : adj_[n]) {
      const double nd = d + edges_[e].length;
      if (nd > bound || nd >= dist[v]) continue;
      if (dist[v] == kInfinity) touched.push_back(v);
      dist[v] = nd;
      open.push_back({nd, v});
      std::push_heap(open.begin(), open.end(), greater);
    }
  }
  reset();
  return kInfinity;
}

int Roadmap::add_node(const Config& q, ExtendStats* s) {
  const collision::Query query = base_query(q);
  if (s) ++s->checks;
  if (!checker_->valid(query)) return -1;
  return insert(q, s);
}

int Roadmap::add_leaf(const Config& q, int to, ExtendStats* s) {
  if (to < 0 || to >= node_count()) return -1;
  const collision::Query query = base_query(q);
  if (s) ++s->checks;
  if (!checker_->valid(query)) return -1;
  bool exact = false;
  if (!edge_valid(nodes_[to].q, q, s, &exact)) return -1;
  const int id = static_cast<int>(nodes_.size());
  add_node_record(q);
  parent_.push_back(id);
  leaf_.push_back(1);
  ++components_;
  const int e = static_cast<int>(edges_.size());
  edges_.push_back({to, id, distance(q, nodes_[to].q)});
  cut_.push_back(exact ? kExact : 0);
  adj_[id].emplace_back(to, e);
  adj_[to].emplace_back(id, e);
  unite(to, id);
  version_ += 2;
  if (s) {
    ++s->nodes_added;
    ++s->edges_added;
  }
  return id;
}

ExtendStats Roadmap::extend(int nodes, Budget* budget, std::uint64_t max_samples) {
  const auto t0 = std::chrono::steady_clock::now();
  ExtendStats s;
  const world::Robot& r = checker_->world().robots.at(comp_.robot);
  if (max_samples == 0) max_samples = 100ull * static_cast<std::uint64_t>(std::max(nodes, 1));
  const std::vector<int> movable = r.movable_joints();
  collision::Query query = base_query({});
  ompl::RNG& rng = impl_->rng;
  auto uniform = [&] {
    Config q(static_cast<std::size_t>(r.dof()), 0.0);
    if (r.base == world::BaseType::Planar) {
      q[0] = rng.uniformReal(r.position_min.x(), r.position_max.x());
      q[1] = rng.uniformReal(r.position_min.y(), r.position_max.y());
      q[2] = rng.uniformReal(-kPi, kPi);
    } else if (r.base == world::BaseType::Free) {
      for (int i = 0; i < 3; ++i) q[i] = rng.uniformReal(r.position_min[i], r.position_max[i]);
      double v[4];
      rng.quaternion(v);  // x y z w: our layout
      for (int i = 0; i < 4; ++i) q[3 + i] = v[i];
    }
    std::size_t k = static_cast<std::size_t>(world::base_coords(r.base));
    for (int ji : movable) q[k++] = rng.uniformReal(r.joints[ji].lower, r.joints[ji].upper);
    return q;
  };
  const int nb = r.base == world::BaseType::Planar ? 2 : r.base == world::BaseType::Free ? 3 : 0;
  double sigma = params_.bridge_sigma;
  if (sigma <= 0) sigma = 0.08 * (r.position_max - r.position_min).head(std::max(nb, 1)).norm();
  auto near = [&](const Config& a) {
    Config q = a;
    for (int i = 0; i < nb; ++i)
      q[i] = std::clamp(q[i] + rng.gaussian(0, sigma), r.position_min[i], r.position_max[i]);
    if (r.base == world::BaseType::Planar) q[2] += rng.gaussian(0, 0.2);
    std::size_t k = static_cast<std::size_t>(world::base_coords(r.base));
    for (int ji : movable) {
      const world::Joint& j = r.joints[ji];
      q[k] = std::clamp(q[k] + rng.gaussian(0, 0.1 * (j.upper - j.lower)), j.lower, j.upper);
      ++k;
    }
    world::normalize(r, q);
    return q;
  };
  auto valid = [&](const Config& q) {
    ++s.checks;
    query.q = q;
    return checker_->valid(query);
  };
  while (s.nodes_added < nodes && s.samples < max_samples) {
    if (budget && budget->check() != Budget::Stop::None) break;
    const bool bridge = params_.bridge > 0 && rng.uniform01() < params_.bridge;
    Config q = uniform();
    ++s.samples;
    if (valid(q)) {
      insert(q, &s);
      continue;
    }
    if (!bridge) continue;
    const Config q2 = near(q);
    if (valid(q2)) continue;
    Config mid = world::interpolate(r, q, q2, 0.5);
    if (valid(mid)) insert(mid, &s);
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

std::vector<int> Roadmap::shortest_path(int a, int b) const {
  if (a < 0 || b < 0 || a >= node_count() || b >= node_count() || !connected(a, b)) return {};
  return astar(
      a, b, [](int) { return true; }, [&](int e) { return cut_[e] != kCut; });
}

void Roadmap::cut_edge(int e) {
  if (e < 0 || e >= edge_count() || cut_[e] == kCut) return;
  cut_[e] = kCut;
  ++cut_count_;
  ++version_;
}

int Roadmap::edge_between(int a, int b) const {
  if (a < 0 || a >= node_count()) return -1;
  for (auto [v, e] : adj_[a])
    if (v == b && cut_[e] != kCut) return e;
  return -1;
}

bool Roadmap::exact_between(int a, int b) const {
  if (a < 0 || a >= node_count()) return false;
  for (auto [v, e] : adj_[a])
    if (v == b && cut_[e] == kExact) return true;
  return false;
}

const Roadmap::Landmarks* Roadmap::landmarks() {
  Landmarks& L = impl_->lm;
  const std::size_t n = nodes_.size();
  if (n < Landmarks::kMinNodes) return nullptr;
  const auto later = [](const std::pair<double, int>& x, const std::pair<double, int>& y) {
    return x.first > y.first;
  };
  // Dijkstra for landmark i from the nodes already in L.open (their distances set): every
  // distance it lowers is propagated.
  const auto settle = [&](int i) {
    const std::size_t k = static_cast<std::size_t>(L.k);
    std::make_heap(L.open.begin(), L.open.end(), later);
    while (!L.open.empty()) {
      std::pop_heap(L.open.begin(), L.open.end(), later);
      const auto [d, u] = L.open.back();
      L.open.pop_back();
      if (d > L.dist[static_cast<std::size_t>(u) * k + static_cast<std::size_t>(i)]) continue;
      for (const auto& [v, e] : adj_[u]) {
        double& dv = L.dist[static_cast<std::size_t>(v) * k + static_cast<std::size_t>(i)];
        const double nd = d + edges_[e].length;
        if (nd >= dv) continue;
        dv = nd;
        L.open.push_back({nd, v});
        std::push_heap(L.open.begin(), L.open.end(), later);
      }
    }
  };
  if (L.k == 0 || n >= 2 * L.nodes_at_build) {
    // Farthest first within the largest component: each landmark is the node whose nearest
    // landmark so far is farthest (the first: the farthest from the component's first node).
    std::vector<int> size(n, 0);
    int root = -1;
    for (std::size_t v = 0; v < n; ++v) {
      const int r = find(static_cast<int>(v));
      if (++size[static_cast<std::size_t>(r)] >
          (root < 0 ? 0 : size[static_cast<std::size_t>(root)]))
        root = r;
    }
    int first = -1;
    for (std::size_t v = 0; v < n && first < 0; ++v)
      if (find(static_cast<int>(v)) == root) first = static_cast<int>(v);
    L.k = Landmarks::kMax;
    const std::size_t k = static_cast<std::size_t>(L.k);
    L.dist.assign(n * k, kInfinity);
    std::vector<double> nearest(n, kInfinity);
    int from = first;
    for (int i = -1; i < L.k; ++i) {
      // i = -1: a scratch pass from `first` (into column 0) that only picks the first landmark.
      const std::size_t col = static_cast<std::size_t>(std::max(i, 0));
      for (std::size_t v = 0; v < n; ++v) L.dist[v * k + col] = kInfinity;
      L.dist[static_cast<std::size_t>(from) * k + col] = 0;
      L.open.assign(1, {0.0, from});
      settle(static_cast<int>(col));
      int far = -1;
      for (std::size_t v = 0; v < n; ++v) {
        const double d = L.dist[v * k + col];
        if (d == kInfinity) continue;
        if (i >= 0) nearest[v] = std::min(nearest[v], d);
        const double score = i >= 0 ? nearest[v] : d;
        if (far < 0 || score > (i >= 0 ? nearest[static_cast<std::size_t>(far)]
                                       : L.dist[static_cast<std::size_t>(far) * k + col]))
          far = static_cast<int>(v);
      }
      from = far;
    }
    L.nodes_at_build = n;
    L.edges_seen = edges_.size();
    ++L.builds;
    return &L;
  }
  if (L.edges_seen == edges_.size()) return &L;
  // Catch up: new nodes start unreachable; each new edge lowers what it can, and Dijkstra
  // carries the decreases on.
  const std::size_t k = static_cast<std::size_t>(L.k);
  L.dist.resize(n * k, kInfinity);
  for (int i = 0; i < L.k; ++i) {
    L.open.clear();
    for (std::size_t e = L.edges_seen; e < edges_.size(); ++e) {
      const Edge& ed = edges_[e];
      double& da = L.dist[static_cast<std::size_t>(ed.a) * k + static_cast<std::size_t>(i)];
      double& db = L.dist[static_cast<std::size_t>(ed.b) * k + static_cast<std::size_t>(i)];
      if (da + ed.length < db) {
        db = da + ed.length;
        L.open.push_back({db, ed.b});
      } else if (db + ed.length < da) {
        da = db + ed.length;
        L.open.push_back({da, ed.a});
      }
    }
    settle(i);
  }
  L.edges_seen = edges_.size();
  return &L;
}

template <class NodeOk, class EdgeOk>
std::vector<int> Roadmap::astar(int a, int b, NodeOk&& node_ok, EdgeOk&& edge_ok,
                                std::vector<double>* h_cache, const Landmarks* lm) const {
  const auto n = static_cast<std::size_t>(node_count());
  // The search's arrays and its binary heap (the operations of a std::priority_queue with
  // std::greater, so the same order) are kept per thread between calls: on roadmaps of
  // thousands of nodes, many searches are short. (No search runs inside another.)
  thread_local std::vector<double> g, h_local;
  thread_local std::vector<int> from;
  using Item = std::pair<double, int>;
  thread_local std::vector<Item> open;
  g.assign(n, std::numeric_limits<double>::infinity());
  if (!h_cache) h_local.assign(n, -1);
  // the heuristic, computed once per node reached (h_cache: this target's, kept between calls)
  std::vector<double>& h = h_cache ? *h_cache : h_local;
  from.assign(n, -1);
  auto h_of = [&](int v) {
    if (h[v] < 0) {
      h[v] = distance(nodes_[v].q, nodes_[b].q);
      if (lm) h[v] = std::max(h[v], lm->bound(v, b));
    }
    return h[v];
  };
  const PairAfter later;
  const auto push = [&](double f, int v) {
    open.emplace_back(f, v);
    std::push_heap(open.begin(), open.end(), later);
  };
  open.clear();
  g[a] = 0;
  push(h_of(a), a);
  while (!open.empty()) {
    const auto [f, u] = open.front();
    std::pop_heap(open.begin(), open.end(), later);
    open.pop_back();
    if (u == b) break;
    if (f > g[u] + h[u] + 1e-12) continue;  // stale entry
    for (const auto& [v, e] : adj_[u]) {
      const double ng = g[u] + edges_[e].length;
      if (ng >= g[v] || !node_ok(v) || !edge_ok(e)) continue;
      g[v] = ng;
      from[v] = u;
      push(ng + h_of(v), v);
    }
  }
  if (from[b] < 0 && a != b) return {};
  std::vector<int> path;
  for (int v = b; v != -1; v = from[v]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

namespace {
/// The distance between the 2-D segment p..q and the rectangle [lo, hi]: 0 where they meet,
/// else the least over the segment's ends against the rectangle and the rectangle's corners
/// against the segment (two disjoint convex polygons are nearest at a vertex of one of them).
double segment_rect_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& q,
                             const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const Eigen::Vector2d d = q - p;
  double t0 = 0, t1 = 1;  // the part of the segment inside the slabs (Liang-Barsky)
  for (int k = 0; k < 2 && t0 <= t1; ++k) {
    if (d[k] == 0) {
      if (p[k] < lo[k] || p[k] > hi[k]) t1 = -1;
      continue;
    }
    double ta = (lo[k] - p[k]) / d[k], tb = (hi[k] - p[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 <= t1) return 0;
  auto point_rect = [&](const Eigen::Vector2d& x) {
    return (lo - x).cwiseMax(x - hi).cwiseMax(Eigen::Vector2d::Zero()).norm();
  };
  const double dd = d.squaredNorm();
  auto point_segment = [&](const Eigen::Vector2d& x) {
    const double t = dd > 0 ? std::clamp((x - p).dot(d) / dd, 0.0, 1.0) : 0.0;
    return (p + t * d - x).norm();
  };
  double best = std::min(point_rect(p), point_rect(q));
  for (int c = 0; c < 4; ++c)
    best = std::min(best, point_segment({c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y()}));
  return best;
}

/// The least horizontal distance between the planar mover's footprint (mb) and the body's
/// horizontal rectangle (of its bounds) along the motion qa -> qb as interpolate() makes it — x, y
/// and θ linear in the motion parameter, θ the short way round — or a lower bound of it (negative:
/// they may meet). A disc centre o of the footprint is at p(s) + R(θ(s)) o: the point at s of the
/// segment between its ends, off it by at most |o| (1 - cos(Δθ / 2)) (the arc against its chord at
/// the same parameter, largest half-way), so the disc stays within its radius plus that of the
/// segment.
double footprint_gap(const MoverBound& mb, const Config& qa, const Config& qb,
                     const Eigen::AlignedBox3d& body) {
  const Eigen::Vector2d lo = body.min().head<2>(), hi = body.max().head<2>();
  const double turn = std::remainder(qb[2] - qa[2], 2 * kPi);
  // Half a turn either way: interpolate()'s side is a matter of rounding.
  if (std::abs(turn) > kPi - 1e-3) return -1;
  // (The rotations' matrices once: Rotation2D's product takes the sine and cosine again at
  // every disc. A node's two ends are the same configuration.)
  const Eigen::Matrix2d ra = Eigen::Rotation2Dd(qa[2]).toRotationMatrix();
  const Eigen::Matrix2d rb = &qa == &qb ? ra : Eigen::Rotation2Dd(qb[2]).toRotationMatrix();
  const Eigen::Vector2d pa(qa[0], qa[1]), pb(qb[0], qb[1]);
  const double bow = 1 - std::cos(0.5 * turn);
  double gap = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& o : mb.discs)
    gap = std::min(
        gap, segment_rect_distance(pa + ra * o, pb + rb * o, lo, hi) - mb.disc - o.norm() * bow);
  return gap - 1e-9;
}
}  // namespace

/// Validity against a set of standing bodies, node by node and edge by edge, through the
/// per-body caches (a node is valid under the set iff valid against each body alone).
struct Roadmap::Constraint {
  Roadmap* rm;
  std::vector<Impl::BodyCache*> caches;
  /// Each body as the caller gave it (an object or a robot, the other null): a constraint
  /// lives only within the Roadmap call that made it from the caller's lists.
  std::vector<std::pair<const collision::ObjectAt*, const collision::RobotAt*>> bodies;
  /// The query of each body's exact checks, made at its first (most constraints find every
  /// answer in the caches or clear by bounds, and need none).
  std::vector<collision::Query> probes;
  /// Each body's bounds where it stands, and their bounding sphere: nodes and edges whose
  /// composition (reach() round the base point, or the vertical cylinder of a planar mover,
  /// MoverBound, then the discs of its footprint) stays clear of them are valid against the
  /// body without an exact check.
  std::vector<Eigen::AlignedBox3d> bounds;
  std::vector<Eigen::Vector3d> centres;
  std::vector<double> radii;
  /// Per node and edge, whether one of the caches knows it invalid (0: not looked up yet, 1:
  /// none, 2: one): the searches ask again and again, and over the constraint's life only its
  /// own node_ok() and edge_ok() write the caches, which keep these in step. Filled whole from
  /// the caches' lists of what they found invalid when a search first asks (node_bad(),
  /// edge_bad()); entries past the roadmap's size then are looked up one by one.
  /// (Their storage leased from the roadmap: constraints are many, and most short-lived.)
  Impl::MemoLease memos;
  mutable bool node_memo_full = false, edge_memo_full = false;

  /// Body i's probe query (made at its first use).
  collision::Query& probe(std::size_t i) {
    if (probes.empty()) probes.resize(bodies.size());
    collision::Query& q = probes[i];
    if (q.composition.robot < 0) {
      q.composition = rm->comp_;
      q.contacts = rm->contacts_;
      q.self_collision = false;
      q.check_bounds = false;
      q.statics = false;  // nodes and edges are already valid against the static world
      if (bodies[i].first) q.objects = {*bodies[i].first};
      if (bodies[i].second) q.robots = {*bodies[i].second};
    }
    return q;
  }

  static std::int8_t& memo(std::vector<std::int8_t>& m, int i, std::size_t size) {
    if (static_cast<std::size_t>(i) >= m.size())
      m.resize(std::max(size, static_cast<std::size_t>(i) + 1), 0);
    return m[static_cast<std::size_t>(i)];
  }

  /// (A reference into base_points: good until the next node is added, so callers copy it.)
  const Eigen::Vector3d& base_point(int n) const {
    return rm->impl_->base_points[static_cast<std::size_t>(n)];
  }
  void add_body(const Eigen::AlignedBox3d& b) {
    bounds.push_back(b);
    centres.push_back(b.center());
    radii.push_back(0.5 * b.diagonal().norm());
  }
  /// The planar mover's cylinder at base point p stays clear of body i.
  bool cylinder_clear(const Eigen::Vector3d& p, std::size_t i) const {
    const MoverBound& mb = rm->impl_->mover;
    const Eigen::AlignedBox3d& b = bounds[i];
    if (p.z() + mb.zhi < b.min().z() || p.z() + mb.zlo > b.max().z()) return true;
    const double dx = std::max({b.min().x() - p.x(), 0.0, p.x() - b.max().x()});
    const double dy = std::max({b.min().y() - p.y(), 0.0, p.y() - b.max().y()});
    return dx * dx + dy * dy > mb.rho * mb.rho;  // (rho >= 0: hypot(dx, dy) > rho, no libm call)
  }
  bool node_clear(int n, std::size_t i) const {
    const Eigen::Vector3d p = base_point(n);
    const MoverBound& mb = rm->impl_->mover;
    if (mb.planar) {
      if (cylinder_clear(p, i)) return true;
      const Config& q = rm->nodes_[n].q;
      return footprint_gap(mb, q, q, bounds[i]) > 0;
    }
    return (p - centres[i]).norm() > radii[i] + rm->reach_;
  }
  bool node_ok(int n) {
    // (No early answer from the memo: every cache before the one that fails is still asked,
    // and so filled, as before: what later searches know depends on it.)
    for (std::size_t i = 0; i < caches.size(); ++i) {
      std::int8_t& st = caches[i]->nodes.at(n, rm->nodes_.size());
      if (st == 0) {
        if (node_clear(n, i)) {
          st = 1;
        } else {
          collision::Query& pr = probe(i);
          pr.q = rm->nodes_[n].q;
          st = rm->checker_->valid(pr) ? 1 : 2;
          if (st == 2) caches[i]->bad_nodes.push_back(n);
        }
      }
      if (st == 2) {
        memo(memos->node, n, rm->nodes_.size()) = 2;
        return false;
      }
    }
    return true;
  }
  /// Whether one of the caches knows entry i invalid (`get`: that entry of a cache), looked up
  /// once and kept in `m`.
  template <class Get>
  bool known_bad(std::vector<std::int8_t>& m, int i, std::size_t size, Get&& get) const {
    std::int8_t& known = memo(m, i, size);
    if (known == 0) {
      known = 1;
      for (const Impl::BodyCache* c : caches)
        if (get(*c) == 2) known = 2;
    }
    return known == 2;
  }
  /// The memo `m` over `size` entries from the caches' invalid lists (`list`): 2 where one
  /// of them found the entry invalid, else 1 — what known_bad() would find entry by entry.
  template <class List>
  void fill_memo(std::vector<std::int8_t>& m, std::size_t size, List&& list) const {
    m.assign(size, 1);
    for (const Impl::BodyCache* c : caches)
      for (int i : list(*c)) m[static_cast<std::size_t>(i)] = 2;
  }
  /// Known invalid (checked and cached) against one of the bodies; unknown counts as valid.
  /// (The memo's answer inline, the searches ask for every node and edge they relax; the
  /// lookup that fills it out of line, so that the answer stays small enough to inline.)
  [[gnu::always_inline]] bool node_bad(int n) const {
    if (node_memo_full && static_cast<std::size_t>(n) < memos->node.size()) {
      const std::int8_t known = memos->node[static_cast<std::size_t>(n)];
      if (known != 0) return known == 2;
    }
    return node_bad_lookup(n);
  }
  [[gnu::always_inline]] bool edge_bad(int e) const {
    if (rm->cut_[e] == kCut) return true;
    if (edge_memo_full && static_cast<std::size_t>(e) < memos->edge.size()) {
      const std::int8_t known = memos->edge[static_cast<std::size_t>(e)];
      if (known != 0) return known == 2;
    }
    return edge_bad_lookup(e);
  }
  [[gnu::noinline]] bool node_bad_lookup(int n) const {
    if (!node_memo_full) {
      fill_memo(memos->node, rm->nodes_.size(),
                [](const Impl::BodyCache& c) -> const std::vector<int>& { return c.bad_nodes; });
      node_memo_full = true;
    }
    return known_bad(memos->node, n, rm->nodes_.size(),
                     [n](const Impl::BodyCache& c) { return c.nodes.get(n); });
  }
  [[gnu::noinline]] bool edge_bad_lookup(int e) const {
    if (!edge_memo_full) {
      fill_memo(memos->edge, rm->edges_.size(),
                [](const Impl::BodyCache& c) -> const std::vector<int>& { return c.bad_edges; });
      edge_memo_full = true;
    }
    return known_bad(memos->edge, e, rm->edges_.size(),
                     [e](const Impl::BodyCache& c) { return c.edges.get(e); });
  }
  /// Valid against every body (checked and cached); a cut edge is not, unless `even_cut`
  /// (whether the bodies block it, whatever the static world's continuous check said).
  bool edge_ok(int e, bool even_cut = false) {
    if (rm->cut_[e] == kCut && !even_cut) return false;
    for (std::size_t i = 0; i < caches.size(); ++i) {
      std::int8_t& state = caches[i]->edges.at(e, rm->edges_.size());
      if (state == 0) {
        const Edge& ed = rm->edges_[e];
        // Only the part of the motion whose base comes within reach of the body needs exact
        // checks: the base moves linearly, so that part is one interval [s0, s1] of the edge.
        const Eigen::Vector3d pa = base_point(ed.a), pb = base_point(ed.b);
        const MoverBound& mb = rm->impl_->mover;
        // A planar mover: the base moves in the horizontal plane, so its cylinder misses a
        // body above or below it all along, and otherwise the part of the edge within rho of
        // the body's horizontal bounding circle is the one to check.
        // (kSettled where the margin also exceeds the continuous check's clearance.)
        const double c = kClearance;
        if (mb.planar &&
            (pa.z() + mb.zhi < bounds[i].min().z() || pa.z() + mb.zlo > bounds[i].max().z())) {
          state =
              pa.z() + mb.zhi + c < bounds[i].min().z() || pa.z() + mb.zlo - c > bounds[i].max().z()
                  ? kSettled
                  : 1;
          continue;
        }
        Eigen::Vector3d d = pb - pa, f = pa - centres[i];
        double r = radii[i] + rm->reach_;
        if (mb.planar) {
          d.z() = 0;
          f.z() = 0;
          r = mb.rho + 0.5 * Eigen::Vector2d(bounds[i].sizes().x(), bounds[i].sizes().y()).norm();
        }
        const double A = d.squaredNorm(), B = 2 * f.dot(d), C = f.squaredNorm() - r * r;
        double s0 = 0, s1 = 1;
        if (A < 1e-12) {
          if (C > 0) s1 = -1;
        } else {
          const double disc = B * B - 4 * A * C;
          if (disc < 0) {
            s1 = -1;
          } else {
            const double sq = std::sqrt(disc);
            s0 = std::max(0.0, (-B - sq) / (2 * A));
            s1 = std::min(1.0, (-B + sq) / (2 * A));
          }
        }
        // A planar mover whose cylinder stays clear of the body's horizontal bounds all along
        // (the base's segment more than rho from the body's rectangle, with a micrometre for
        // rounding): every sample of the exact check below would be clear, so the edge is
        // valid against the body — the same answer, without the samples. (The bounding circle
        // above is far looser for thin bodies: a door, a turned robot's box.)
        if (s1 < s0) {
          // Nearest approach of the base to the bound's centre, against its radius.
          const double s_near = A < 1e-12 ? 0.0 : std::clamp(-B / (2 * A), 0.0, 1.0);
          state = (f + s_near * d).norm() > r + c ? kSettled : 1;
          continue;
        }
        if (mb.planar) {
          const double gap = segment_rect_distance(
              pa.head<2>(), pb.head<2>(), bounds[i].min().head<2>(), bounds[i].max().head<2>());
          if (gap > mb.rho + 1e-6) {
            state = gap > mb.rho + c ? kSettled : 1;
            continue;
          }
          // The footprint's discs, turning with the base, clear of the body all along.
          const double foot = footprint_gap(mb, rm->nodes_[ed.a].q, rm->nodes_[ed.b].q, bounds[i]);
          if (foot > 0) {
            state = foot > c ? kSettled : 1;
            continue;
          }
        }
        const world::Robot& robot = rm->checker_->world().robots[rm->comp_.robot];
        const Config& qa = rm->nodes_[ed.a].q;
        const Config& qb = rm->nodes_[ed.b].q;
        const Config a = s0 > 0 ? world::interpolate(robot, qa, qb, s0) : qa;
        const Config b = s1 < 1 ? world::interpolate(robot, qa, qb, s1) : qb;
        collision::MotionOptions mo;
        mo.segments = std::max(
            1, static_cast<int>(std::ceil(ed.length * (s1 - s0) / rm->params_.resolution)));
        const collision::MotionResult res = rm->checker_->motion_valid(probe(i), a, b, mo);
        // Outside [s0, s1] the body is beyond the bound's reach; inside, the boxes' gaps
        // (clear_between) cover every configuration by more than the clearance.
        state = !res.valid ? 2 : res.clear_between ? kSettled : 1;
        if (state == 2) caches[i]->bad_edges.push_back(e);
      }
      if (state == 2) {
        memo(memos->edge, e, rm->edges_.size()) = 2;
        return false;
      }
    }
    return true;
  }
};

Roadmap::Constraint Roadmap::constraint(const std::vector<collision::ObjectAt>& objects,
                                        const std::vector<collision::RobotAt>& robots) {
  Constraint c{this, {}, {}, {}, {}, {}, {}, impl_->lease_memos(), false, false};
  const world::World& w = checker_->world();
  const std::size_t n = objects.size() + robots.size();
  c.caches.reserve(n);
  c.bodies.reserve(n);
  c.bounds.reserve(n);
  c.centres.reserve(n);
  c.radii.reserve(n);
  BodyKey& key = impl_->lookup;  // (its bits keep their storage from one lookup to the next)
  for (const auto& o : objects) {
    key.kind = 0;
    key.index = o.object;
    key.bits.clear();
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) put_bits(key.bits, o.pose.matrix()(i, j));
    auto& cache = impl_->caches[key];
    c.caches.push_back(&cache);
    c.bodies.emplace_back(&o, nullptr);
    if (!cache.has_bounds) {
      world::add_bounds(w.objects.at(o.object).collision, o.pose, cache.bounds);
      cache.has_bounds = true;
    }
    c.add_body(cache.bounds);
  }
  for (const auto& r : robots) {
    key.kind = 1;
    key.index = r.composition.robot;
    key.bits.clear();
    for (double v : r.q) put_bits(key.bits, v);
    for (const auto& a : r.composition.attachments) {
      put_bits(key.bits, a.object);
      for (int i = 0; i < 16; ++i) put_bits(key.bits, a.transform.matrix().data()[i]);
    }
    auto& cache = impl_->caches[key];
    c.caches.push_back(&cache);
    c.bodies.emplace_back(nullptr, &r);
    if (!cache.has_bounds) {
      cache.bounds = world::composition_bounds(w, r.composition, r.q);
      cache.has_bounds = true;
    }
    c.add_body(cache.bounds);
  }
  return c;
}

/// Each node is visited as it is reached, not as it leaves the queue: the order is the same (the
/// queue's), and a search that stops at a node does not check the edges of those ahead of it.
template <class Visit>
void Roadmap::bfs(int from, Constraint& c, Visit&& visit) const {
  std::vector<char> seen(nodes_.size(), 0);
  std::vector<int> todo{from};
  seen[from] = 1;
  if (visit(from)) return;
  for (std::size_t k = 0; k < todo.size(); ++k)
    for (const auto& [v, e] : adj_[todo[k]]) {
      if (seen[v]) continue;
      if (!c.node_ok(v) || !c.edge_ok(e)) continue;
      seen[v] = 1;
      todo.push_back(v);
      if (visit(v)) return;
    }
}

std::vector<int> Roadmap::accessible(int from, const std::vector<collision::ObjectAt>& objects,
                                     const std::vector<collision::RobotAt>& robots) {
  Constraint c = constraint(objects, robots);
  std::vector<int> out;
  if (from < 0 || from >= node_count() || !c.node_ok(from)) return out;
  bfs(from, c, [&](int u) {
    out.push_back(u);
    return false;
  });
  std::sort(out.begin(), out.end());
  return out;
}

int Roadmap::reach_any(int from, const std::vector<int>& targets,
                       const std::vector<collision::ObjectAt>& objects,
                       const std::vector<collision::RobotAt>& robots) {
  if (from < 0 || from >= node_count() || targets.empty()) return -1;
  Constraint c = constraint(objects, robots);
  if (!c.node_ok(from)) return -1;
  std::vector<int> prev(nodes_.size());
  // The breadth-first queue: each node enters it at most once a round, so it is written by
  // index into an array of the roadmap's size.
  std::vector<int> todo(nodes_.size());
  std::vector<char> is_target(nodes_.size(), 0);
  for (int t : targets)
    if (t >= 0 && t < node_count()) is_target[static_cast<std::size_t>(t)] = 1;
  for (int round = 0; round < kLazyRounds; ++round) {
    // Breadth-first through what is not known invalid: the candidate with the fewest edges.
    std::fill(prev.begin(), prev.end(), -2);
    todo[0] = from;
    std::size_t tail = 1;
    prev[from] = -1;
    int hit = -1;
    for (std::size_t k = 0; k < tail && hit < 0; ++k) {
      const int u = todo[k];
      if (is_target[static_cast<std::size_t>(u)]) {
        hit = u;
        break;
      }
      for (const auto& [v, e] : adj_[u])
        if (prev[v] == -2 && !c.node_bad(v) && !c.edge_bad(e)) {
          prev[v] = u;
          todo[tail++] = v;
        }
    }
    if (hit < 0) return -1;  // every way is known to be cut
    bool ok = true;
    for (int v = hit; ok && prev[v] >= 0; v = prev[v]) {
      const int e = taken_edge(prev[v], v, c);
      ok = c.node_ok(v) && e >= 0 && c.edge_ok(e);
    }
    if (ok) return hit;
  }
  int found = -1;
  bfs(from, c, [&](int u) {
    if (!std::binary_search(targets.begin(), targets.end(), u)) return false;
    found = u;
    return true;
  });
  return found;
}

std::vector<char> Roadmap::bodies_settled(const std::vector<int>& path,
                                          const std::vector<collision::ObjectAt>& objects,
                                          const std::vector<collision::RobotAt>& robots) {
  std::vector<char> out(path.size() > 1 ? path.size() - 1 : 0, 0);
  Constraint c = constraint(objects, robots);
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    if (path[k] < 0 || path[k] >= node_count()) continue;
    for (const auto& [v, e] : adj_[path[k]]) {
      if (v != path[k + 1] || out[k]) continue;
      bool all = true;
      for (const Impl::BodyCache* bc : c.caches) all = all && bc->edges.get(e) == kSettled;
      out[k] = all;
    }
  }
  return out;
}

bool Roadmap::path_clear(const std::vector<int>& path,
                         const std::vector<collision::ObjectAt>& objects,
                         const std::vector<collision::RobotAt>& robots) {
  Constraint c = constraint(objects, robots);
  for (std::size_t k = 0; k < path.size(); ++k) {
    if (path[k] < 0 || path[k] >= node_count() || !c.node_ok(path[k])) return false;
    if (k == 0) continue;
    bool any = false;  // some edge between the two is valid
    for (const auto& [v, e] : adj_[path[k - 1]])
      if (v == path[k] && !any) any = c.edge_ok(e, true);
    if (!any) return false;
  }
  return true;
}

std::vector<int> Roadmap::reach_all(int from, const std::vector<int>& targets,
                                    const std::vector<collision::ObjectAt>& objects,
                                    const std::vector<collision::RobotAt>& robots) {
  std::vector<int> out;
  if (from < 0 || from >= node_count() || targets.empty()) return out;
  Constraint c = constraint(objects, robots);
  if (!c.node_ok(from)) return out;
  bfs(from, c, [&](int u) {
    if (std::binary_search(targets.begin(), targets.end(), u)) out.push_back(u);
    return out.size() == targets.size();
  });
  std::sort(out.begin(), out.end());
  return out;
}

bool Roadmap::edge_exact(int e) {
  if (cut_[e] == kExact) return true;
  if (cut_[e] == kCut) return false;
  const Edge& ed = edges_[e];
  collision::MotionOptions grid, mo;
  grid.resolution = params_.resolution;
  mo.resolution = params_.resolution;
  mo.continuous = true;
  const collision::Query q = base_query(nodes_[ed.a].q);
  // The resolution's boxes first: where their gaps cover the whole edge, so would the
  // continuous check's clearances.
  const collision::MotionResult coarse =
      checker_->motion_valid(q, nodes_[ed.a].q, nodes_[ed.b].q, grid);
  if (coarse.valid && (coarse.clear_between ||
                       checker_->motion_valid(q, nodes_[ed.a].q, nodes_[ed.b].q, mo).valid)) {
    cut_[e] = kExact;
    return true;
  }
  cut_edge(e);
  return false;
}

int Roadmap::taken_edge(int a, int b, const Constraint& c) const {
  int best = -1;
  for (const auto& [v, e] : adj_[a])
    if (v == b && !c.edge_bad(e) && (best < 0 || edges_[e].length < edges_[best].length)) best = e;
  return best;
}

bool Roadmap::path_exact(const std::vector<int>& path, Constraint& c) {
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const int e = taken_edge(path[k], path[k + 1], c);
    if (e < 0 || !edge_exact(e)) return false;
  }
  return true;
}

std::vector<int> Roadmap::exact_astar(int a, int b, Constraint& c) {
  for (int round = 0; round < kLazyRounds; ++round) {
    const Landmarks* lm = landmarks();
    std::vector<int> path = astar(
        a, b, [&](int n) { return c.node_ok(n); }, [&](int e) { return c.edge_ok(e); },
        &impl_->heuristic_to(b, nodes_.size(), impl_->lm.stamp()), lm);
    if (path.empty() || path_exact(path, c)) return path;
  }
  return {};
}

std::vector<int> Roadmap::lazy_path(int a, int b, Constraint& c, int max_rounds, bool* gave_up) {
  *gave_up = false;
  for (int round = 0; round < max_rounds; ++round) {
    const Landmarks* lm = landmarks();
    std::vector<int> path = astar(
        a, b, [&](int n) { return !c.node_bad(n); }, [&](int e) { return !c.edge_bad(e); },
        &impl_->heuristic_to(b, nodes_.size(), impl_->lm.stamp()), lm);
    if (path.empty()) return path;
    bool ok = true;
    for (int v : path)
      if (!c.node_ok(v)) {
        ok = false;
        break;
      }
    for (std::size_t k = 0; ok && k + 1 < path.size(); ++k) {
      const int e = taken_edge(path[k], path[k + 1], c);
      ok = e >= 0 && c.edge_ok(e);
    }
    if (ok && path_exact(path, c)) return path;
  }
  *gave_up = true;
  return {};
}

std::vector<int> Roadmap::reach_random(int from, const std::vector<int>& targets,
                                       const std::vector<collision::ObjectAt>& objects,
                                       const std::vector<collision::RobotAt>& robots,
                                       const std::function<int(int)>& pick) {
  if (from < 0 || from >= node_count() || targets.empty()) return {};
  Constraint c = constraint(objects, robots);
  if (!c.node_ok(from)) return {};
  std::vector<int> left;
  for (int t : targets)
    if (t >= 0 && t < node_count() && connected(from, t)) left.push_back(t);
  while (!left.empty()) {
    const int i = pick(static_cast<int>(left.size()));
    const int t = left[static_cast<std::size_t>(i)];
    if (c.node_ok(t)) {
      bool gave_up = false;
      std::vector<int> path = lazy_path(from, t, c, kLazyRounds, &gave_up);
      if (!path.empty()) return path;
      if (!gave_up) {
        // Cut off: so is every target that no way through what is not known invalid reaches
        // (no check needed); the draw goes on among the others.
        // (The queue written by index: each node enters it at most once.)
        std::vector<char> seen(nodes_.size(), 0);
        std::vector<int> todo(nodes_.size());
        todo[0] = from;
        std::size_t tail = 1;
        seen[from] = 1;
        for (std::size_t k = 0; k < tail; ++k)
          for (const auto& [v, e] : adj_[todo[k]])
            if (!seen[v] && !c.node_bad(v) && !c.edge_bad(e)) {
              seen[v] = 1;
              todo[tail++] = v;
            }
        left.erase(
            std::remove_if(left.begin(), left.end(), [&](int u) { return !seen[u] || u == t; }),
            left.end());
        continue;
      }
      // Too many invalid candidates: the draw among what is reachable, from the exact
      // accessibility ∩ targets.
      std::vector<int> acc;
      bfs(from, c, [&](int u) {
        if (std::binary_search(left.begin(), left.end(), u)) acc.push_back(u);
        return acc.size() == left.size();
      });
      if (acc.empty()) return {};
      std::sort(acc.begin(), acc.end());
      const int u = acc[static_cast<std::size_t>(pick(static_cast<int>(acc.size())))];
      return exact_astar(from, u, c);
    }
    left.erase(left.begin() + i);
  }
  return {};
}

std::vector<int> Roadmap::shortest_path(int a, int b,
                                        const std::vector<collision::ObjectAt>& objects,
                                        const std::vector<collision::RobotAt>& robots) {
  if (a < 0 || b < 0 || a >= node_count() || b >= node_count() || !connected(a, b)) return {};
  Constraint c = constraint(objects, robots);
  if (!c.node_ok(a) || !c.node_ok(b)) return {};
  bool gave_up = false;
  std::vector<int> path = lazy_path(a, b, c, kLazyRounds, &gave_up);
  if (!gave_up) return path;
  return exact_astar(a, b, c);
}

std::vector<Config> Roadmap::shortcut(const std::vector<Config>& path, int iterations) {
  std::vector<Config> p = path;
  for (int it = 0; it < iterations && p.size() > 2; ++it) {
    const int n = static_cast<int>(p.size());
    int i = impl_->shortcut_rng.uniformInt(0, n - 1);
    int j = impl_->shortcut_rng.uniformInt(0, n - 1);
    if (i > j) std::swap(i, j);
    if (j - i < 2) continue;
    if (!edge_valid(p[i], p[j], nullptr)) continue;
    p.erase(p.begin() + i + 1, p.begin() + j);
  }
  return p;
}

std::vector<Config> Roadmap::densify(const std::vector<Config>& path, double step) const {
  if (path.empty() || step <= 0) return path;
  const world::Robot& r = checker_->world().robots.at(comp_.robot);
  std::vector<Config> out{path.front()};
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const int n = std::max(1, static_cast<int>(std::ceil(distance(path[i], path[i + 1]) / step)));
    for (int k = 1; k < n; ++k)
      out.push_back(world::interpolate(r, path[i], path[i + 1], static_cast<double>(k) / n));
    out.push_back(path[i + 1]);
  }
  return out;
}

std::size_t Roadmap::memory_bytes() const {
  std::size_t b = sizeof(*this) + sizeof(Impl);
  for (const Node& n : nodes_) b += sizeof(Node) + n.q.capacity() * sizeof(double);
  b += impl_->base_points.capacity() * sizeof(Eigen::Vector3d);
  b += edges_.capacity() * sizeof(Edge);
  for (const auto& a : adj_) b += sizeof(a) + a.capacity() * sizeof(a[0]);
  b += parent_.capacity() * sizeof(int);
  b += impl_->lm.dist.capacity() * sizeof(double);
  if (impl_->kd)
    b += impl_->kd->memory_bytes();
  else
    b += nodes_.size() * (sizeof(int) * 2 + sizeof(void*));  // GNAT: ids in leaves and pivots
  return b;
}

std::uint64_t Roadmap::world_fingerprint() const {
  const world::World& w = checker_->world();
  Hasher h;
  h.u(w.statics.size());
  for (const world::StaticBody& b : w.statics) {
    h.pose(b.pose);
    h.geoms(b.collision);
  }
  const world::Robot& r = w.robots.at(comp_.robot);
  h.u(static_cast<std::uint64_t>(r.base));
  h.pose(r.base_origin);
  h.vec(r.position_min);
  h.vec(r.position_max);
  h.u(r.links.size());
  for (const world::Link& l : r.links) h.geoms(l.collision);
  h.u(r.joints.size());
  for (const world::Joint& j : r.joints) {
    h.u(static_cast<std::uint64_t>(j.type));
    h.u(static_cast<std::uint64_t>(j.parent));
    h.u(static_cast<std::uint64_t>(j.child));
    h.pose(j.origin);
    h.vec(j.axis);
    h.d(j.lower);
    h.d(j.upper);
  }
  h.u(comp_.attachments.size());
  for (const world::Attachment& a : comp_.attachments) {
    h.u(static_cast<std::uint64_t>(a.object));
    h.u(static_cast<std::uint64_t>(a.link + 1));
    h.u(static_cast<std::uint64_t>(a.parent_attachment + 1));
    h.pose(a.transform);
    h.geoms(w.objects.at(static_cast<std::size_t>(a.object)).collision);
  }
  h.u(w.allowed_collisions.size());
  for (const auto& [a, b] : w.allowed_collisions)
    for (const world::BodyRef& x : {a, b}) {
      h.u(static_cast<std::uint64_t>(x.kind));
      h.u(static_cast<std::uint64_t>(x.index + 1));
      h.u(static_cast<std::uint64_t>(x.link + 1));
    }
  h.u(static_cast<std::uint64_t>(type_));
  return h.h;
}

bool Roadmap::save(const std::string& path, std::string* error) const {
  const world::Robot& r = checker_->world().robots.at(comp_.robot);
  std::string body;
  auto put = [&](const void* p, std::size_t n) { body.append(static_cast<const char*>(p), n); };
  auto u32 = [&](std::uint32_t v) { put(&v, 4); };
  auto u64 = [&](std::uint64_t v) { put(&v, 8); };
  u64(world_fingerprint());
  u32(static_cast<std::uint32_t>(type_));
  u32(static_cast<std::uint32_t>(r.dof()));
  u32(static_cast<std::uint32_t>(r.name.size()));
  put(r.name.data(), r.name.size());
  u32(static_cast<std::uint32_t>(comp_.attachments.size()));
  for (const auto& a : comp_.attachments) u32(static_cast<std::uint32_t>(a.object));
  u64(nodes_.size());
  for (const Node& n : nodes_) put(n.q.data(), n.q.size() * sizeof(double));
  u64(edges_.size());
  for (const Edge& e : edges_) {
    u32(static_cast<std::uint32_t>(e.a));
    u32(static_cast<std::uint32_t>(e.b));
    put(&e.length, 8);
  }
  for (int i = 0; i < node_count(); ++i) u32(static_cast<std::uint32_t>(find(i)));
  std::string file(kMagic, sizeof kMagic);
  const std::uint32_t version = kVersion;
  file.append(reinterpret_cast<const char*>(&version), 4);
  const std::uint64_t sum = fnv(body);
  file.append(reinterpret_cast<const char*>(&sum), 8);
  file += body;
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out || !out.write(file.data(), static_cast<std::streamsize>(file.size())) ||
        !out.flush()) {
      if (error) *error = "cannot write " + tmp;
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    if (error) *error = "cannot rename " + tmp + " to " + path + ": " + ec.message();
    std::filesystem::remove(tmp, ec);
    return false;
  }
  return true;
}

std::variant<Roadmap, Diagnostic> Roadmap::load(const std::string& path,
                                                const collision::Checker& checker,
                                                world::Composition composition, RoadType type,
                                                Params params) {
  Diagnostic d;
  d.file = path;
  auto fail = [&](Diagnostic::Kind k, std::string m) {
    d.kind = k;
    d.message = std::move(m);
    return d;
  };
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(Diagnostic::Kind::Io, "cannot open roadmap file");
  std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (file.size() < 20 || std::memcmp(file.data(), kMagic, 8) != 0)
    return fail(Diagnostic::Kind::Syntax, "not an aSyMov roadmap file");
  std::uint32_t version;
  std::memcpy(&version, file.data() + 8, 4);
  if (version != kVersion)
    return fail(Diagnostic::Kind::Unsupported, "roadmap format version " + std::to_string(version) +
                                                   "; expected " + std::to_string(kVersion));
  std::uint64_t sum;
  std::memcpy(&sum, file.data() + 12, 8);
  const std::string body = file.substr(20);
  if (fnv(body) != sum)
    return fail(Diagnostic::Kind::Syntax, "roadmap file is truncated or corrupt");
  std::size_t pos = 0;
  bool short_read = false;
  auto get = [&](void* p, std::size_t n) {
    if (pos + n > body.size()) {
      short_read = true;
      std::memset(p, 0, n);
      return;
    }
    std::memcpy(p, body.data() + pos, n);
    pos += n;
  };
  auto u32 = [&] {
    std::uint32_t v;
    get(&v, 4);
    return v;
  };
  auto u64 = [&] {
    std::uint64_t v;
    get(&v, 8);
    return v;
  };
  const world::Robot& r = checker.world().robots.at(composition.robot);
  const std::uint64_t saved_world = u64();
  const std::uint32_t t = u32(), dof = u32(), name_len = u32();
  if (short_read || name_len > 4096)
    return fail(Diagnostic::Kind::Syntax, "roadmap header is malformed");
  std::string name(name_len, '\0');
  get(name.data(), name_len);
  if (t != static_cast<std::uint32_t>(type) || dof != static_cast<std::uint32_t>(r.dof()) ||
      name != r.name)
    return fail(Diagnostic::Kind::Syntax,
                "roadmap is for robot '" + name + "' (" + std::to_string(dof) + " dofs, " +
                    to_string(static_cast<RoadType>(std::min<std::uint32_t>(t, 2))) +
                    "); expected '" + r.name + "' (" + std::to_string(r.dof()) + " dofs, " +
                    to_string(type) + ")");
  const std::uint32_t natt = u32();
  if (natt != composition.attachments.size())
    return fail(Diagnostic::Kind::Syntax, "roadmap was built for another composition");
  for (std::uint32_t i = 0; i < natt; ++i)
    if (u32() != static_cast<std::uint32_t>(composition.attachments[i].object))
      return fail(Diagnostic::Kind::Syntax, "roadmap was built for another composition");
  Roadmap rm(checker, std::move(composition), type, params);
  if (const std::uint64_t here = rm.world_fingerprint(); here != saved_world) {
    char fp[96];
    std::snprintf(fp, sizeof fp, "fingerprint %016llx, here %016llx",
                  static_cast<unsigned long long>(saved_world),
                  static_cast<unsigned long long>(here));
    return fail(Diagnostic::Kind::Syntax,
                "roadmap was built in another world (its static bodies, the robot or what it "
                "carries differ: " +
                    std::string(fp) + "); build it again in this world");
  }
  const std::uint64_t n = u64();
  if (short_read || n > (body.size() - pos) / std::max<std::size_t>(8, dof * 8))
    return fail(Diagnostic::Kind::Syntax, "roadmap node count is malformed");
  for (std::uint64_t i = 0; i < n; ++i) {
    Config q(dof);
    get(q.data(), dof * sizeof(double));
    const int id = static_cast<int>(i);
    rm.add_node_record(std::move(q));
    rm.parent_.push_back(id);
    rm.leaf_.push_back(0);
    ++rm.components_;
    rm.impl_->index(id);
  }
  const std::uint64_t m = u64();
  if (short_read || m > (body.size() - pos) / 16)
    return fail(Diagnostic::Kind::Syntax, "roadmap edge count is malformed");
  for (std::uint64_t i = 0; i < m; ++i) {
    Edge e;
    e.a = static_cast<int>(u32());
    e.b = static_cast<int>(u32());
    get(&e.length, 8);
    if (e.a < 0 || e.b < 0 || static_cast<std::uint64_t>(e.a) >= n ||
        static_cast<std::uint64_t>(e.b) >= n || e.a == e.b || !std::isfinite(e.length) ||
        e.length < 0)
      return fail(Diagnostic::Kind::Syntax, "roadmap edge " + std::to_string(i) + " is malformed");
    const int id = static_cast<int>(rm.edges_.size());
    rm.edges_.push_back(e);
    rm.cut_.push_back(0);
    rm.adj_[e.a].emplace_back(e.b, id);
    rm.adj_[e.b].emplace_back(e.a, id);
    rm.unite(e.a, e.b);
  }
  // The saved component labels must be the ones the edges give (a check on the whole file).
  for (std::uint64_t i = 0; i < n; ++i)
    if (u32() != static_cast<std::uint32_t>(rm.find(static_cast<int>(i))) || short_read)
      return fail(Diagnostic::Kind::Syntax, "roadmap components do not match its edges");
  if (pos != body.size()) return fail(Diagnostic::Kind::Syntax, "roadmap file has trailing data");
  return rm;
}

Solution solve(Roadmap& rm, const Config& start, const Config& goal, Budget* budget, int max_nodes,
               int shortcut_iterations, const std::vector<collision::ObjectAt>& objects,
               const std::vector<collision::RobotAt>& robots) {
  const bool constrained = !objects.empty() || !robots.empty();
  Solution out;
  auto add = [&](const ExtendStats& st) {
    out.growth.nodes_added += st.nodes_added;
    out.growth.edges_added += st.edges_added;
    out.growth.samples += st.samples;
    out.growth.checks += st.checks;
    out.growth.merges += st.merges;
    out.growth.seconds += st.seconds;
  };
  ExtendStats ends;
  out.start_node = rm.add_node(start, &ends);
  if (out.start_node < 0) {
    out.status = Solution::Status::InvalidStart;
    return out;
  }
  out.goal_node = rm.add_node(goal, &ends);
  add(ends);
  if (out.goal_node < 0) {
    out.status = Solution::Status::InvalidGoal;
    return out;
  }
  std::vector<int> nodes;
  auto reached = [&] {
    if (!rm.connected(out.start_node, out.goal_node)) return false;
    if (!constrained) return true;
    nodes = rm.shortest_path(out.start_node, out.goal_node, objects, robots);
    return !nodes.empty();
  };
  while (!reached()) {
    if (rm.node_count() >= max_nodes) {
      out.status = Solution::Status::NodeLimit;
      return out;
    }
    add(rm.extend(std::min(50, max_nodes - rm.node_count()), budget));
    if (budget && budget->stopped() != Budget::Stop::None) {
      out.status = Solution::Status::Stopped;
      return out;
    }
  }
  if (!constrained) nodes = rm.shortest_path(out.start_node, out.goal_node);
  for (int n : nodes) out.path.push_back(rm.node(n).q);
  if (!constrained) out.path = rm.shortcut(out.path, shortcut_iterations);
  for (std::size_t i = 0; i + 1 < out.path.size(); ++i)
    out.length += rm.distance(out.path[i], out.path[i + 1]);
  out.status = Solution::Status::Solved;
  return out;
}

}  // namespace asymov::roadmap
