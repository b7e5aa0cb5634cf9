// Configuration checks per second: our Checker beside the straightforward FCL use (a
// DynamicAABBTree manager over the same bodies, one query per configuration), on the same
// seeded random configurations, in the same run. Prints figures; asserts nothing.
//
//   ./build/release/tests/bench/asymov_bench_collision [--n 20000] [--seed 1]
//
// Cases: a forklift in forklifts-blocked (other forklift and boxes at their initial poses), the
// same forklift carrying flat-box, and the OMPL.app cubicles robot (needs ../shared; skipped
// with a message otherwise), plus cubicles with each mesh bounding-volume type.
#include <fcl/fcl.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "collision/collision.hpp"
#include "world/scenario.hpp"

namespace {

using namespace asymov;
using Clock = std::chrono::steady_clock;
using world::Config;
using world::Pose;

double secs(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::shared_ptr<fcl::CollisionGeometryd> geometry(const world::Geom& g) {
  if (const auto* b = std::get_if<world::Box>(&g.shape))
    return std::make_shared<fcl::Boxd>(b->size);
  if (const auto* s = std::get_if<world::Sphere>(&g.shape))
    return std::make_shared<fcl::Sphered>(s->radius);
  if (const auto* c = std::get_if<world::Cylinder>(&g.shape))
    return std::make_shared<fcl::Cylinderd>(c->radius, c->length);
  if (const auto* c = std::get_if<world::Capsule>(&g.shape))
    return std::make_shared<fcl::Capsuled>(c->radius, c->length);
  const auto& m = std::get<world::Mesh>(g.shape);
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Vector3d> v;
  for (const auto& x : m.mesh->vertices) v.push_back(x.cwiseProduct(m.scale));
  std::vector<fcl::Triangle> t;
  for (const auto& x : m.mesh->triangles) t.emplace_back(x[0], x[1], x[2]);
  model->beginModel();
  model->addSubModel(v, t);
  model->endModel();
  return model;
}

/// The straightforward FCL use: every obstacle in one DynamicAABBTree manager, the robot's
/// parts in another; per configuration set transforms, computeAABB, update, collide.
class Baseline {
 public:
  Baseline(const world::World& w, const collision::Query& q) : w_(w), q_(q) {
    auto add_env = [&](const std::vector<world::Geom>& gs, const Pose& body) {
      for (const auto& g : gs) {
        auto* o = new fcl::CollisionObjectd(geometry(g), body * g.origin);
        o->computeAABB();
        env_objs_.emplace_back(o);
        env_.registerObject(o);
      }
    };
    for (const auto& s : w.statics) add_env(s.collision, s.pose);
    for (const auto& o : q.objects) add_env(w.objects[o.object].collision, o.pose);
    for (const auto& r : q.robots) {
      const auto poses = world::forward_kinematics(w.robots[r.composition.robot], r.q);
      for (std::size_t l = 0; l < poses.size(); ++l)
        add_env(w.robots[r.composition.robot].links[l].collision, poses[l]);
    }
    env_.setup();
    const world::Robot& robot = w.robots[q.composition.robot];
    for (int l = 0; l < static_cast<int>(robot.links.size()); ++l)
      for (const auto& g : robot.links[l].collision) add_robot(g, l);
    for (const auto& a : q.composition.attachments)
      for (const auto& g : w.objects[a.object].collision) add_robot(g, -1 - a.link);
    robot_.setup();
  }

  bool valid(const Config& q) {
    const world::Robot& robot = w_.robots[q_.composition.robot];
    const auto links = world::forward_kinematics(robot, q);
    std::vector<Pose> att;
    world::attachment_poses(q_.composition, links, att);
    for (std::size_t i = 0; i < robot_objs_.size(); ++i) {
      const Part& p = parts_[i];
      const Pose body = p.link >= 0 ? links[p.link] : att[p.attachment];
      robot_objs_[i]->setTransform(body * p.local);
      robot_objs_[i]->computeAABB();  // PITFALLS.md: or the broad phase misses collisions
    }
    robot_.update();
    Data d{this};
    env_.collide(&robot_, &d, &callback);
    if (d.hit) return false;
    // Self-collision: the same non-adjacent link pairs the Checker tests, and each carried
    // object against the links it does not rest on.
    for (std::size_t i = 0; i < robot_objs_.size(); ++i)
      for (std::size_t j = i + 1; j < robot_objs_.size(); ++j) {
        const Part &a = parts_[i], &b = parts_[j];
        if (!self_pair(a, b)) continue;
        fcl::CollisionRequestd req;
        fcl::CollisionResultd res;
        if (fcl::collide(robot_objs_[i].get(), robot_objs_[j].get(), req, res) > 0) return false;
      }
    return true;
  }

 private:
  struct Part {
    int link;        // >= 0: a link; else carried
    int attachment;  // index into the composition's attachments
    int parent_link;
    Pose local;
  };
  struct Data {
    Baseline* self;
    bool hit = false;
  };

  void add_robot(const world::Geom& g, int code) {
    Part p{code >= 0 ? code : -1, 0, code >= 0 ? code : -1 - code, g.origin};
    if (code < 0) {
      int k = 0;
      for (const auto& a : q_.composition.attachments) {
        if (a.link == p.parent_link) break;
        ++k;
      }
      p.attachment = k;
    }
    parts_.push_back(p);
    auto* o = new fcl::CollisionObjectd(geometry(g), Pose::Identity());
    robot_objs_.emplace_back(o);
    robot_.registerObject(o);
  }

  bool self_pair(const Part& a, const Part& b) const {
    const world::Robot& r = w_.robots[q_.composition.robot];
    if (a.link >= 0 && b.link >= 0) {
      if (a.link == b.link) return false;
      for (const auto& j : r.joints)
        if ((j.parent == a.link && j.child == b.link) || (j.parent == b.link && j.child == a.link))
          return false;
      return true;
    }
    if (a.link < 0 && b.link < 0) return false;
    const Part& carried = a.link < 0 ? a : b;
    const Part& link = a.link < 0 ? b : a;
    return carried.parent_link != link.link;  // the grasp contact is allowed
  }

  static bool callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
    auto* d = static_cast<Data*>(data);
    fcl::CollisionRequestd req;
    fcl::CollisionResultd res;
    fcl::collide(o1, o2, req, res);
    if (res.isCollision()) d->hit = true;
    return d->hit;  // true stops the traversal
  }

  const world::World& w_;
  collision::Query q_;
  fcl::DynamicAABBTreeCollisionManagerd env_, robot_;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> env_objs_, robot_objs_;
  std::vector<Part> parts_;
};

std::vector<Config> samples(const world::Robot& r, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Config> out;
  for (int i = 0; i < n; ++i) {
    Config q = world::home_config(r);
    if (r.base == world::BaseType::Planar) {
      q[0] = r.position_min.x() + u(rng) * (r.position_max.x() - r.position_min.x());
      q[1] = r.position_min.y() + u(rng) * (r.position_max.y() - r.position_min.y());
      q[2] = (2 * u(rng) - 1) * 3.14159265358979323846;
    } else if (r.base == world::BaseType::Free) {
      for (int k = 0; k < 3; ++k)
        q[k] = r.position_min[k] + u(rng) * (r.position_max[k] - r.position_min[k]);
      Eigen::Quaterniond o = Eigen::Quaterniond::UnitRandom();
      // UnitRandom uses std::rand: replace with our seeded draws for determinism.
      const double u1 = u(rng), u2 = u(rng), u3 = u(rng);
      o = Eigen::Quaterniond(
          std::sqrt(u1) * std::cos(2 * M_PI * u3), std::sqrt(1 - u1) * std::sin(2 * M_PI * u2),
          std::sqrt(1 - u1) * std::cos(2 * M_PI * u2), std::sqrt(u1) * std::sin(2 * M_PI * u3));
      q[3] = o.x(), q[4] = o.y(), q[5] = o.z(), q[6] = o.w();
    }
    std::size_t k = static_cast<std::size_t>(world::base_coords(r.base));
    for (int ji : r.movable_joints()) {
      const auto& j = r.joints[ji];
      q[k++] = j.lower + u(rng) * (j.upper - j.lower);
    }
    out.push_back(q);
  }
  return out;
}

void run_case(const char* name, const world::World& w, const collision::Query& base, int n,
              std::uint64_t seed, bool with_baseline, collision::ModelOptions opts = {}) {
  const auto qs = samples(w.robots[base.composition.robot], n, seed);
  const collision::CollisionModel model(w, opts);
  const collision::Checker checker(model);
  collision::Query q = base;
  std::vector<char> ours(qs.size());
  auto t0 = Clock::now();
  for (std::size_t i = 0; i < qs.size(); ++i) {
    q.q = qs[i];
    ours[i] = checker.valid(q);
  }
  const double t_ours = secs(t0);
  long valid = 0;
  for (char c : ours) valid += c;
  const auto c = checker.counters();
  std::printf("%-34s ours     %9.0f checks/s  (%5.1f%% valid, %.2f narrow-phase tests/check)\n",
              name, qs.size() / t_ours, 100.0 * valid / qs.size(),
              static_cast<double>(c.narrow_phase) / qs.size());
  if (!with_baseline) return;
  Baseline b(w, base);
  std::vector<char> theirs(qs.size());
  t0 = Clock::now();
  for (std::size_t i = 0; i < qs.size(); ++i) theirs[i] = b.valid(qs[i]);
  const double t_base = secs(t0);
  long agree = 0;
  for (std::size_t i = 0; i < qs.size(); ++i) agree += ours[i] == theirs[i];
  std::printf("%-34s baseline %9.0f checks/s  (same answer on %ld of %zu; ours %.2fx)\n", "",
              qs.size() / t_base, agree, qs.size(), t_base / t_ours);
}

}  // namespace

int main(int argc, char** argv) {
  int n = 20000;
  std::uint64_t seed = 1;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--n") && i + 1 < argc)
      n = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc)
      seed = std::strtoull(argv[++i], nullptr, 10);
    else {
      std::fprintf(stderr, "usage: %s [--n N] [--seed S]\n", argv[0]);
      return 35;
    }
  }
  const std::string root = ASYMOV_SOURCE_DIR;
  world::MeshCache meshes;
  auto fl =
      world::load_scenario(root + "/assets/scenarios/forklifts-blocked/scenario.yaml", meshes);
  if (auto* d = std::get_if<world::Diagnostics>(&fl)) {
    std::fprintf(stderr, "%s\n", d->front().str().c_str());
    return 30;
  }
  const world::World& w = std::get<world::Scenario>(fl).world;
  std::printf("%d random configurations per case, seed %llu\n", n,
              static_cast<unsigned long long>(seed));
  collision::Query alone = collision::initial_query(w, 0, w.robots[0].initial);
  run_case("forklift (forklifts-blocked)", w, alone, n, seed, true);
  collision::Query carrying = alone;
  const int box = w.object_index("flat-box");
  carrying.objects.erase(std::remove_if(carrying.objects.begin(), carrying.objects.end(),
                                        [&](const auto& o) { return o.object == box; }),
                         carrying.objects.end());
  for (int g = 0; g < static_cast<int>(w.grasps.size()); ++g)
    if (w.grasps[g].object == box && w.grasps[g].robot == 0) carrying.composition.grasp(w, g, 0.44);
  run_case("forklift + flat-box", w, carrying, n, seed, true);

  const std::string cfg = root + "/../shared/benchmarks/omplapp/cubicles.cfg";
  if (!std::filesystem::exists(cfg)) {
    std::printf("cubicles: SKIPPED, %s not found (../shared is absent)\n", cfg.c_str());
    return 0;
  }
  auto cu = world::load_scenario(cfg, meshes);
  if (auto* d = std::get_if<world::Diagnostics>(&cu)) {
    std::fprintf(stderr, "%s\n", d->front().str().c_str());
    return 30;
  }
  const world::World& cw = std::get<world::Scenario>(cu).world;
  const collision::Query cq = collision::query_for(0, cw.robots[0].initial);
  run_case("cubicles robot (OMPL.app)", cw, cq, n, seed, true);
  for (auto bv : {collision::MeshBV::RSS, collision::MeshBV::OBB, collision::MeshBV::AABB,
                  collision::MeshBV::kIOS}) {
    collision::ModelOptions o;
    o.mesh_bv = bv;
    const std::string label = std::string("cubicles, meshes as ") + collision::to_string(bv);
    run_case(label.c_str(), cw, cq, n, seed, false, o);
  }
  return 0;
}
