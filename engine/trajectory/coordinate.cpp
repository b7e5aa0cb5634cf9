// Greedy coordination in plan order (coordinate.hpp has the contract).
//
// Each step is first laid out on its own clock (local time τ from 0 to its duration): its
// motions one after the other, each waypoint at its share of the motion's swept distance, and,
// for every object the step handles, the phases of that object — carried along a motion,
// detached (a jump to the given pose at the end of the last motion that carries it), slid by a
// Move over the whole step. The layout starts from the plan-order state (every earlier step
// applied), which is the state the planner validated the step in.
//
// Scheduling: a step starts no earlier than the end of its `after` steps, and no earlier than
// the step before it in plan order started (so no step ever runs before an earlier one began:
// the world a step sees while it runs differs from the plan-order one only by the steps running
// beside it, and those are the pairs we check). For every earlier step still running at the
// candidate start, the two are checked at synchronised instants (a grid of resolution / speed
// seconds from the later start until the earlier step ends, both ends included — after the
// candidate ends, its bodies stand where it left them): each one's robots (with what their
// current motion carries) against the other's robots and the objects it handles (carried or
// not), and objects that slide against the other's objects. Two steps that share a robot or an
// object never run together. A collision delays the step to the end of that earlier step, and
// all earlier steps are checked again from the first.
//
// The static world is not part of these checks (the planner validated every motion against
// it); so no contact allowance is needed: carried objects are part of their carrier's
// composition, and bodies of two different steps must simply not touch.
#include "trajectory/coordinate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "world/pose_product.hpp"

namespace asymov::trajectory {

namespace {

using collision::Checker;
using collision::ObjectAt;
using collision::Query;
using collision::RobotAt;
using world::Composition;
using world::World;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

/// A motion on its step's clock, with its dense samples (the checks' instants; the robots'
/// tracks take the waypoints among them).
///
/// The dense samples (every `resolution` of swept distance) are not stored: sample 0 is the
/// first waypoint at t0, then segment i (from waypoint i to i + 1) has pieces[i] of them, its
/// k-th (1-based) at fraction u = k / pieces[i] — exactly waypoint i + 1 at the last — and at
/// τ = tau[i] + u (tau[i + 1] - tau[i]). A one-waypoint path has two, both at that waypoint, at
/// t0 and t1. The configurations are made when they are used (sample()): every 32nd for the
/// bounds, the waypoints (and the half-way sample of big turns) for the tracks.
struct MotionLayout {
  double t0 = 0, t1 = 0;
  std::vector<double> tau;  ///< per waypoint
  std::vector<int> pieces;  ///< per segment
  std::size_t count = 0;    ///< dense samples

  /// Where dense sample k lies: on segment `seg` at fraction `u` (-1: the first waypoint).
  struct At {
    int seg = -1;
    double u = 0, tau = 0;
  };
  /// Calls f(k, At) for each dense sample k in order.
  template <class F>
  void each_sample(F&& f) const {
    std::size_t k = 0;
    f(k++, At{-1, 0, t0});
    for (std::size_t i = 0; i < pieces.size(); ++i)
      for (int p = 1; p <= pieces[i]; ++p) f(k++, on(i, p));
    if (pieces.empty()) f(k, At{-1, 0, t1});
  }
  /// Piece p (1-based) of segment i.
  At on(std::size_t i, int p) const {
    const double u = static_cast<double>(p) / pieces[i];  // 1 exactly at p == pieces[i]
    return At{static_cast<int>(i), u, tau[i] + u * (tau[i + 1] - tau[i])};
  }
};

/// Motion m's configuration at dense sample `at` (of its layout) into `out`.
const Config& sample(const World& w, const StepMotion& m, const MotionLayout::At& at, Config& out) {
  if (at.seg < 0) return m.path.front();
  const std::size_t a = static_cast<std::size_t>(at.seg);
  if (at.u == 1.0) return m.path[a + 1];
  world::interpolate(w.robots[m.robot], m.path[a], m.path[a + 1], at.u, out);
  return out;
}

struct Phase {
  enum class Kind { Carried, Jump, Slide };
  Kind kind = Kind::Jump;
  double t0 = 0, t1 = 0;
  int motion = -1;               ///< Carried: the motion that carries the object
  Pose from = Pose::Identity();  ///< Slide: start pose
  Pose to = Pose::Identity();    ///< pose at the end of the phase
  int support = -1;              ///< support the object rests on after the phase (-1: none)
};

/// One object a step handles.
struct ObjectLayout {
  int object = -1;
  Pose pre = Pose::Identity();
  int pre_support = -1;
  std::vector<Phase> phases;
  bool slides = false;
  /// Holds the object at every pose it rests at during the step, and all along a slide that
  /// only translates it (then it stays within the hull of its two ends' bounds).
  Eigen::AlignedBox3d rest;
  bool turns = false;  ///< a slide turns it: `rest` does not hold it between the ends
};

struct StepLayout {
  double duration = 0;
  std::vector<MotionLayout> motions;
  std::vector<int> robots;            ///< involved robots (moving or taking / leaving), sorted
  std::vector<Config> robot_pre;      ///< per involved robot: its configuration before the step
  std::vector<ObjectLayout> objects;  ///< handled objects, sorted by object
  /// Holds every body of the step at every instant (robots at every 32nd dense sample, widened
  /// by 32 resolutions; objects where they rest or slide), unless an object turns as it
  /// slides (`bounded` false). Only an early answer for steps apart all along: where two steps'
  /// bounds meet, their instants decide.
  Eigen::AlignedBox3d bounds;
  bool bounded = true;
  /// Holds the step's objects wherever they rest during it (before, and after each phase):
  /// where one is not carried it stands at one of those poses.
  Eigen::AlignedBox3d rest_bounds;
};

/// The plan-order state between steps.
struct State {
  std::vector<Config> q;
  std::vector<Pose> pose;
  std::vector<int> support;
  std::vector<int> carrier;   ///< robot holding the object, or -1
  std::vector<double> since;  ///< when that carry began (global time)
  std::vector<int> link;      ///< the carrier's link it hangs on (-1: no motion has carried it yet)
  std::vector<Pose> offset;   ///< its pose in that link's frame
};

int support_of(const World& w, int object, const Pose& pose, const std::vector<Pose>& poses) {
  const int p = w.resting_placement(object, pose, poses);
  return p >= 0 ? w.placements[p].support : -1;
}

/// Configuration of motion m at local time τ (clamped into the motion).
Config motion_at(const World& w, const StepMotion& m, const MotionLayout& ml, double tau) {
  const std::vector<Config>& path = m.path;
  if (path.size() == 1 || tau <= ml.tau.front()) return path.front();
  if (tau >= ml.tau.back()) return path.back();
  const auto it = std::upper_bound(ml.tau.begin(), ml.tau.end(), tau);
  const std::size_t i = static_cast<std::size_t>(it - ml.tau.begin()) - 1;
  const double span = ml.tau[i + 1] - ml.tau[i];
  const double s = span > 0 ? (tau - ml.tau[i]) / span : 1.0;
  return world::interpolate(w.robots[m.robot], path[i], path[i + 1], s);
}

/// How far the base of robot r turns from a to b (radians; 0 for a fixed base).
double base_turn(const world::Robot& r, const Config& a, const Config& b) {
  if (r.base == world::BaseType::Planar) return std::abs(std::remainder(b[2] - a[2], 2 * kPi));
  if (r.base == world::BaseType::Free) {
    const Eigen::Quaterniond qa(a[6], a[3], a[4], a[5]), qb(b[6], b[3], b[4], b[5]);
    return qa.normalized().angularDistance(qb.normalized());
  }
  return 0;
}

/// World pose of carried object `object` when motion m's robot is at q.
Pose carried_pose(const World& w, const StepMotion& m, int object, const Config& q) {
  thread_local std::vector<Pose> links, att;  // scratch: called per dense sample
  world::forward_kinematics(w.robots[m.robot], q, links);
  world::attachment_poses(m.composition, links, att);
  for (std::size_t i = 0; i < m.composition.attachments.size(); ++i)
    if (m.composition.attachments[i].object == object) return att[i];
  throw std::logic_error("coordinate: motion does not carry the object");
}

/// Where motion m's robot holds `object`: the link it hangs on (through the objects it is
/// stacked on) and its pose in that link's frame (the attachments' transforms, chained).
std::pair<int, Pose> hold_of(const StepMotion& m, int object) {
  const std::vector<world::Attachment>& at = m.composition.attachments;
  for (std::size_t i = 0; i < at.size(); ++i) {
    if (at[i].object != object) continue;
    Pose offset = at[i].transform;
    std::size_t root = i;
    while (at[root].parent_attachment >= 0) {
      root = static_cast<std::size_t>(at[root].parent_attachment);
      offset = world::pose_product(at[root].transform, offset);
    }
    return {at[root].link, offset};
  }
  throw std::logic_error("coordinate: motion does not carry the object");
}

class Coordinator {
 public:
  Coordinator(const Checker& checker, const std::vector<PlanStep>& steps,
              const CoordinationOptions& opt)
      : checker_(checker), w_(checker.world()), steps_(steps), opt_(opt) {
    if (!(opt.speed > 0) || !(opt.resolution > 0) || !(opt.min_motion_s >= 0))
      throw std::invalid_argument("coordinate: speed and resolution must be positive");
    dt_ = opt.resolution / opt.speed;
  }

  Coordinated run() {
    Coordinated out;
    out.trajectory = standing(w_);
    State st;
    for (const auto& r : w_.robots) st.q.push_back(r.initial);
    for (const auto& o : w_.objects) st.pose.push_back(o.initial);
    for (int o = 0; o < static_cast<int>(w_.objects.size()); ++o)
      st.support.push_back(support_of(w_, o, st.pose[o], st.pose));
    st.carrier.assign(w_.objects.size(), -1);
    st.since.assign(w_.objects.size(), 0.0);
    st.link.assign(w_.objects.size(), -1);
    st.offset.assign(w_.objects.size(), Pose::Identity());

    const int n = static_cast<int>(steps_.size());
    layouts_.reserve(n);
    start_.assign(n, 0.0);
    end_.assign(n, 0.0);
    ancestors_.assign(n, std::vector<char>(n, 0));
    double latest_end = 0;
    for (int j = 0; j < n; ++j) {
      const PlanStep& step = steps_[j];
      layouts_.push_back(layout(step, st));
      double s = 0;
      for (int a : step.after) {
        if (a < 0 || a >= j) throw std::invalid_argument("coordinate: 'after' names a later step");
        s = std::max(s, end_[a]);
        ancestors_[j][a] = 1;
        for (int k = 0; k < j; ++k)
          if (ancestors_[a][k]) ancestors_[j][k] = 1;
      }
      if (j > 0) s = std::max(s, start_[j - 1]);
      if (!opt_.parallel) s = std::max(s, latest_end);
      for (bool delayed = true; delayed;) {
        delayed = false;
        for (int i = 0; i < j; ++i) {
          if (ancestors_[j][i] || end_[i] <= s) continue;
          if (conflict(i, j, s, out.checks)) {
            s = end_[i];
            delayed = true;
            break;
          }
        }
      }
      if (s < latest_end) ++out.parallel_steps;
      start_[j] = s;
      end_[j] = s + layouts_[j].duration;
      latest_end = std::max(latest_end, end_[j]);
      apply(j, st, out.trajectory);
      out.schedule.push_back({step.action, start_[j], end_[j], 0, 0});
    }
    // The tracks, once every step is scheduled: waypoints for the robots, and for the objects
    // where they rest, slide, and where each carrying motion begins and ends (in between they
    // are on their carrier's link: Carried).
    for (int j = 0; j < n; ++j) record(j, out.trajectory);
    const double total = out.trajectory.duration();
    for (int o = 0; o < static_cast<int>(w_.objects.size()); ++o)
      if (st.carrier[o] >= 0)
        out.trajectory.objects[o].carried.push_back(
            {st.carrier[o], st.since[o], total, st.link[o], st.offset[o]});
    return out;
  }

 private:
  const Checker& checker_;
  const World& w_;
  const std::vector<PlanStep>& steps_;
  const CoordinationOptions& opt_;
  double dt_ = 0;
  std::vector<StepLayout> layouts_;
  std::vector<double> start_, end_;
  std::vector<std::vector<char>> ancestors_;

  StepLayout layout(const PlanStep& step, const State& st) const {
    StepLayout L;
    double t = 0;
    for (const StepMotion& m : step.motions) {
      if (m.robot < 0 || m.robot >= static_cast<int>(w_.robots.size()) || m.path.empty())
        throw std::invalid_argument("coordinate: a motion needs a robot and a path");
      if (m.composition.robot != m.robot)
        throw std::invalid_argument("coordinate: a motion's composition is of another robot");
      const world::Robot& r = w_.robots[m.robot];
      const std::vector<double> extra = world::attachment_reach(w_, m.composition);
      const world::SweptMetric metric(r, &extra);
      MotionLayout ml;
      std::vector<double> seg;
      double length = 0;
      for (std::size_t i = 0; i + 1 < m.path.size(); ++i) {
        seg.push_back(metric(m.path[i], m.path[i + 1]));
        length += seg.back();
      }
      const double d = std::max(opt_.min_motion_s, length / opt_.speed);
      ml.t0 = t;
      ml.t1 = t + d;
      ml.tau.push_back(t);
      double cum = 0;
      for (std::size_t i = 0; i < seg.size(); ++i) {
        cum += seg[i];
        const double f = length > 0 ? cum / length : static_cast<double>(i + 1) / seg.size();
        ml.tau.push_back(i + 1 == seg.size() ? ml.t1 : t + d * f);
      }
      ml.pieces.reserve(seg.size());
      ml.count = 1;
      for (const double sd : seg) {
        ml.pieces.push_back(std::max(1, static_cast<int>(std::ceil(sd / opt_.resolution))));
        ml.count += static_cast<std::size_t>(ml.pieces.back());
      }
      if (m.path.size() == 1) ml.count = 2;
      t = ml.t1;
      L.motions.push_back(std::move(ml));
    }
    L.duration = step.motions.empty() ? std::max(0.0, step.duration) : t;

    auto add_robot = [&](int r) {
      if (r < 0) return;
      if (r >= static_cast<int>(w_.robots.size()))
        throw std::invalid_argument("coordinate: a change names no robot");
      if (std::find(L.robots.begin(), L.robots.end(), r) == L.robots.end()) L.robots.push_back(r);
    };
    std::vector<int> objects;
    auto add_object = [&](int o) {
      if (o < 0 || o >= static_cast<int>(w_.objects.size()))
        throw std::invalid_argument("coordinate: a change names no object");
      if (std::find(objects.begin(), objects.end(), o) == objects.end()) objects.push_back(o);
    };
    for (const StepMotion& m : step.motions) {
      add_robot(m.robot);
      for (const auto& a : m.composition.attachments) add_object(a.object);
    }
    for (const StepChange& c : step.changes) {
      add_object(c.object);
      if (c.kind != StepChange::Kind::Move) add_robot(c.robot);
    }
    std::sort(L.robots.begin(), L.robots.end());
    std::sort(objects.begin(), objects.end());
    for (int r : L.robots) L.robot_pre.push_back(st.q[r]);

    for (int o : objects) {
      ObjectLayout ol;
      ol.object = o;
      ol.pre = st.pose[o];
      ol.pre_support = st.support[o];
      double last_carry_end = -1;
      for (std::size_t k = 0; k < step.motions.size(); ++k) {
        const StepMotion& m = step.motions[k];
        if (!m.composition.carries(o)) continue;
        Phase ph;
        ph.kind = Phase::Kind::Carried;
        ph.t0 = L.motions[k].t0;
        ph.t1 = L.motions[k].t1;
        ph.motion = static_cast<int>(k);
        ph.to = carried_pose(w_, m, o, m.path.back());
        ol.phases.push_back(ph);
        last_carry_end = ph.t1;
      }
      std::vector<Pose> poses = st.pose;
      for (const StepChange& c : step.changes) {
        if (c.object != o || c.kind == StepChange::Kind::Attach) continue;
        Phase ph;
        ph.to = c.pose;
        poses[o] = c.pose;
        ph.support = support_of(w_, o, c.pose, poses);
        if (c.kind == StepChange::Kind::Detach || last_carry_end >= 0) {
          ph.kind = Phase::Kind::Jump;
          ph.t0 = ph.t1 =
              c.kind == StepChange::Kind::Detach ? std::max(0.0, last_carry_end) : L.duration;
        } else {
          ph.kind = Phase::Kind::Slide;
          ph.t0 = 0;
          ph.t1 = L.duration;
          ph.from = ol.pre;
          ol.slides = true;
        }
        ol.phases.push_back(ph);
      }
      std::stable_sort(ol.phases.begin(), ol.phases.end(),
                       [](const Phase& a, const Phase& b) { return a.t1 < b.t1; });
      L.objects.push_back(std::move(ol));
    }
    // Every kStride-th dense sample (and the last): between two of them no point moves more
    // than kStride resolutions, the margin the bounds get. (Every 8th before the time
    // advancement made the instants of steps apart cheap: 1-2 % more instructions on problems
    // 1 and 2; every 64th costs the same as every 32nd.)
    constexpr std::size_t kStride = 32;
    Config buf;
    for (std::size_t k = 0; k < step.motions.size(); ++k) {
      const StepMotion& m = step.motions[k];
      const MotionLayout& ml = L.motions[k];
      ml.each_sample([&](std::size_t i, const MotionLayout::At& at) {
        if (i % kStride == 0 || i + 1 == ml.count)
          L.bounds.extend(world::composition_bounds(w_, m.composition, sample(w_, m, at, buf)));
      });
    }
    for (std::size_t i = 0; i < L.robots.size(); ++i)
      L.bounds.extend(world::composition_bounds(w_, Composition{L.robots[i], {}}, L.robot_pre[i]));
    for (ObjectLayout& ol : L.objects) {
      world::add_bounds(w_.objects[ol.object].collision, ol.pre, ol.rest);
      for (const Phase& ph : ol.phases) {
        world::add_bounds(w_.objects[ol.object].collision, ph.to, ol.rest);
        // A translation (interpolate_pose() keeps the rotation): the bounds at each instant
        // are those at `from` (`pre`, already held) shifted along the segment to those at `to`,
        // inside the hull of the two, which `rest` holds — widened by a nanometre for the
        // rounding of the shifted bounds.
        if (ph.kind != Phase::Kind::Slide) continue;
        if (ph.from.linear() != ph.to.linear()) {
          ol.turns = true;
          continue;
        }
        const Eigen::Vector3d nm = Eigen::Vector3d::Constant(1e-9);
        ol.rest = Eigen::AlignedBox3d(ol.rest.min() - nm, ol.rest.max() + nm);
      }
      L.bounded = L.bounded && !ol.turns;
      L.rest_bounds.extend(ol.rest);
    }
    L.bounds.extend(L.rest_bounds);
    const Eigen::Vector3d margin = Eigen::Vector3d::Constant(kStride * opt_.resolution + 1e-9);
    if (!L.bounds.isEmpty())
      L.bounds = Eigen::AlignedBox3d(L.bounds.min() - margin, L.bounds.max() + margin);
    return L;
  }

  /// Robot r's configuration in step j at local τ; *active is the motion it is in, or -1.
  Config robot_at(int j, int r, double tau, int* active) const {
    const PlanStep& step = steps_[j];
    const StepLayout& L = layouts_[j];
    *active = -1;
    const Config* last = nullptr;
    for (std::size_t k = 0; k < step.motions.size(); ++k) {
      const StepMotion& m = step.motions[k];
      if (m.robot != r) continue;
      const MotionLayout& ml = L.motions[k];
      if (tau < ml.t0) return last ? *last : m.path.front();
      if (tau <= ml.t1) {
        *active = static_cast<int>(k);
        return motion_at(w_, m, ml, tau);
      }
      last = &m.path.back();
    }
    if (last) return *last;
    const auto it = std::find(L.robots.begin(), L.robots.end(), r);
    return L.robot_pre[static_cast<std::size_t>(it - L.robots.begin())];
  }

  /// Object `ol` of step j at local τ: its pose and support (when it is not carried).
  ObjectAt object_at(int j, const ObjectLayout& ol, double tau) const {
    const PlanStep& step = steps_[j];
    const StepLayout& L = layouts_[j];
    ObjectAt at{ol.object, ol.pre, ol.pre_support};
    for (const Phase& ph : ol.phases) {
      if (tau < ph.t0) break;
      if (tau <= ph.t1) {
        switch (ph.kind) {
          case Phase::Kind::Carried: {
            const StepMotion& m = step.motions[ph.motion];
            at.pose = carried_pose(w_, m, ol.object, motion_at(w_, m, L.motions[ph.motion], tau));
            at.support = -1;
            return at;
          }
          case Phase::Kind::Slide: {
            const double span = ph.t1 - ph.t0;
            at.pose = interpolate_pose(ph.from, ph.to, span > 0 ? (tau - ph.t0) / span : 1.0);
            at.support = ph.support;
            return at;
          }
          case Phase::Kind::Jump:
            break;
        }
      }
      at.pose = ph.to;
      at.support = ph.support;
    }
    return at;
  }

  /// The bodies of step j at local τ.
  struct Side {
    std::vector<RobotAt> robots;
    std::vector<ObjectAt> objects;  ///< not carried at τ
    std::vector<ObjectAt> sliding;
  };
  Side side(int j, double tau) const {
    const StepLayout& L = layouts_[j];
    Side s;
    for (int r : L.robots) {
      int active = -1;
      RobotAt ra;
      ra.q = robot_at(j, r, tau, &active);
      ra.composition = active >= 0 ? steps_[j].motions[active].composition : Composition{r, {}};
      s.robots.push_back(std::move(ra));
    }
    for (const ObjectLayout& ol : L.objects) {
      const bool carried = std::any_of(s.robots.begin(), s.robots.end(), [&](const RobotAt& r) {
        return r.composition.carries(ol.object);
      });
      if (carried) continue;
      s.objects.push_back(object_at(j, ol, tau));
      if (ol.slides) s.sliding.push_back(s.objects.back());
    }
    return s;
  }

  /// The bounds of side `s`'s robots (with what their motions carry) where they are.
  std::vector<Eigen::AlignedBox3d> robot_boxes(const Side& s) const {
    std::vector<Eigen::AlignedBox3d> out;
    for (const RobotAt& r : s.robots)
      out.push_back(world::composition_bounds(w_, r.composition, r.q));
    return out;
  }
  /// Holds every body of a side of a step laid out as L: its robots where they are (`robots`,
  /// robot_boxes()), its objects anywhere they rest during the step.
  static Eigen::AlignedBox3d side_box(const StepLayout& L,
                                      const std::vector<Eigen::AlignedBox3d>& robots) {
    Eigen::AlignedBox3d box = L.rest_bounds;
    for (const Eigen::AlignedBox3d& r : robots) box.extend(r);
    return box;
  }
  /// Object o of side s of a step laid out as L: the bounds of every pose it rests at then.
  static const Eigen::AlignedBox3d& rest_box(const StepLayout& L, const ObjectAt& o) {
    for (const ObjectLayout& ol : L.objects)
      if (ol.object == o.object) return ol.rest;
    throw std::logic_error("coordinate: a side's object is not the step's");
  }

  /// Robot `a` (with what its motion carries) against `objects` and `robots`.
  bool robot_touches(const RobotAt& a, const std::vector<ObjectAt>& objects,
                     const std::vector<RobotAt>& robots, int& checks) const {
    if (objects.empty() && robots.empty()) return false;
    Query q;
    q.composition = a.composition;
    q.q = a.q;
    q.objects = objects;
    q.robots = robots;
    q.self_collision = false;
    q.check_bounds = false;
    q.statics = false;
    q.contact_tolerance = opt_.contact_tolerance;
    ++checks;
    return !checker_.valid(q);
  }

  bool object_touches(const ObjectAt& o, const std::vector<ObjectAt>& objects, int& checks) const {
    if (objects.empty()) return false;
    ++checks;
    return !checker_.object_valid(o, objects, nullptr, opt_.contact_tolerance);
  }

  /// Do steps i (scheduled) and j (candidate start s) collide while both run?
  bool conflict(int i, int j, double s, int& checks) const {
    const StepLayout& A = layouts_[i];
    const StepLayout& B = layouts_[j];
    for (int r : B.robots)
      if (std::binary_search(A.robots.begin(), A.robots.end(), r)) return true;
    for (const ObjectLayout& o : B.objects)
      for (const ObjectLayout& p : A.objects)
        if (o.object == p.object) return true;
    // Apart all along: nothing of one can touch the other at any instant.
    if (A.bounded && B.bounded && !A.bounds.intersects(B.bounds)) return false;
    // From when both run until i ends: when j ends first, its robots stand (and its objects
    // rest) where it left them while i still moves — a state i was never validated in, since
    // j comes after i in plan order. When i ends first, j runs in the plan-order state.
    const double lo = std::max(start_[i], s);
    const double hi = end_[i];
    if (hi < lo) return false;
    const int n = std::max(1, static_cast<int>(std::ceil((hi - lo) / dt_)));
    // Time advancement, as the box advancement of a motion check: no point of a step's bodies
    // moves faster than `speed` (a motion's swept distance over its duration; objects not
    // carried rest at the poses of rest_bounds or slide within them, none turns sliding when
    // both are bounded), so from an instant where the two sides' boxes are g apart, nothing
    // touches for g / (2 speed) — the instants of the grid before then need no check: the
    // answer is the grid's.
    const bool advance = A.bounded && B.bounded;
    double clear_until = -kInfinity;
    for (int k = 0; k <= n; ++k) {
      const double t = k == n ? hi : lo + (hi - lo) * k / n;
      if (t < clear_until) continue;
      const Side a = side(i, t - start_[i]);
      const Side b = side(j, t - s);
      if (advance) {
        const std::vector<Eigen::AlignedBox3d> ra = robot_boxes(a), rb = robot_boxes(b);
        double gap = side_box(A, ra).exteriorDistance(side_box(B, rb));
        if (gap <= 0) {
          // The pairs the checks below test, each body by its own bounds (an object by those of
          // every pose it rests at during its step, as in side_box): the same argument.
          gap = kInfinity;
          for (const Eigen::AlignedBox3d& r : rb) {
            for (const ObjectAt& o : a.objects)
              gap = std::min(gap, r.exteriorDistance(rest_box(A, o)));
            for (const Eigen::AlignedBox3d& q : ra) gap = std::min(gap, r.exteriorDistance(q));
          }
          for (const Eigen::AlignedBox3d& r : ra)
            for (const ObjectAt& o : b.objects)
              gap = std::min(gap, r.exteriorDistance(rest_box(B, o)));
          for (const ObjectAt& o : b.sliding)
            for (const ObjectAt& p : a.objects)
              gap = std::min(gap, rest_box(B, o).exteriorDistance(rest_box(A, p)));
          for (const ObjectAt& o : a.sliding)
            for (const ObjectAt& p : b.objects)
              gap = std::min(gap, rest_box(A, o).exteriorDistance(rest_box(B, p)));
        }
        if (gap > 0) {
          clear_until = t + gap / (2 * opt_.speed);
          continue;
        }
      }
      // Robots of each against everything of the other (robot pairs once); sliding objects
      // against the other's objects.
      for (const RobotAt& r : b.robots)
        if (robot_touches(r, a.objects, a.robots, checks)) return true;
      for (const RobotAt& r : a.robots)
        if (robot_touches(r, b.objects, {}, checks)) return true;
      for (const ObjectAt& o : b.sliding)
        if (object_touches(o, a.objects, checks)) return true;
      for (const ObjectAt& o : a.sliding)
        if (object_touches(o, b.objects, checks)) return true;
    }
    return false;
  }

  static bool same(const Config& a, const Config& b) { return a == b; }
  static bool same(const Pose& a, const Pose& b) { return a.matrix() == b.matrix(); }

  /// Appends (t, v) to a track, merging runs of equal values (only the ends of a stand are
  /// kept) and exact duplicates.
  template <class V>
  static void push(std::vector<double>& ts, std::vector<V>& vs, double t, const V& v) {
    const std::size_t n = ts.size();
    if (n >= 1 && ts[n - 1] == t && same(vs[n - 1], v)) return;
    if (n >= 2 && same(vs[n - 1], v) && same(vs[n - 2], v)) {
      ts[n - 1] = t;
      return;
    }
    ts.push_back(t);
    vs.push_back(v);
  }

  /// Records step j (scheduled) into the tracks.
  void record(int j, Trajectory& tr) const {
    const PlanStep& step = steps_[j];
    const StepLayout& L = layouts_[j];
    const double S = start_[j];
    Config buf;  // a dense sample
    for (int r : L.robots) {
      RobotTrack& rt = tr.robots[r];
      int active = -1;
      push(rt.t, rt.q, S, robot_at(j, r, 0, &active));
      // A robot's track needs only the waypoints, at their dense samples' times: between two
      // of them sample() interpolates as the motion does (trajectory.hpp). A segment whose
      // base turns by more than a quarter turn also gets its dense sample half-way (the first
      // at u >= 1/2), so that no turn between two samples comes near the half turn, where the
      // way round is a matter of rounding (the plan file's 8 decimals of a turn from π to 0
      // would go the other way).
      for (std::size_t k = 0; k < step.motions.size(); ++k) {
        const StepMotion& mo = step.motions[k];
        if (mo.robot != r) continue;
        const MotionLayout& ml = L.motions[k];
        auto take = [&](const MotionLayout::At& at) {
          push(rt.t, rt.q, S + at.tau, sample(w_, mo, at, buf));
        };
        take(MotionLayout::At{-1, 0, ml.t0});
        if (ml.pieces.empty()) take(MotionLayout::At{-1, 0, ml.t1});
        for (std::size_t i = 0; i < ml.pieces.size(); ++i) {
          const int pieces = ml.pieces[i];
          if (base_turn(w_.robots[r], mo.path[i], mo.path[i + 1]) > 0.5 * kPi) {
            const int p = (pieces + 1) / 2;  // the first piece at u >= 1/2
            if (p < pieces) take(ml.on(i, p));
          }
          take(ml.on(i, pieces));
        }
      }
      push(rt.t, rt.q, S + L.duration, robot_at(j, r, L.duration, &active));
    }
    for (const ObjectLayout& ol : L.objects) {
      const int o = ol.object;
      ObjectTrack& ot = tr.objects[o];
      push(ot.t, ot.pose, S, ol.pre);
      for (const Phase& ph : ol.phases) {
        switch (ph.kind) {
          case Phase::Kind::Carried: {  // in between, on its carrier's link (apply())
            const StepMotion& m = step.motions[ph.motion];
            push(ot.t, ot.pose, S + ph.t0, carried_pose(w_, m, o, m.path.front()));
            push(ot.t, ot.pose, S + ph.t1, ph.to);
            break;
          }
          case Phase::Kind::Slide:
            push(ot.t, ot.pose, S + ph.t0, ph.from);
            push(ot.t, ot.pose, S + ph.t1, ph.to);
            break;
          case Phase::Kind::Jump:
            push(ot.t, ot.pose, S + ph.t0, ot.pose.back());
            push(ot.t, ot.pose, S + ph.t1, ph.to);
            break;
        }
      }
      push(ot.t, ot.pose, S + L.duration, object_at(j, ol, L.duration).pose);
    }
  }

  /// Advances the plan-order state past step j (now scheduled), and records who holds what.
  void apply(int j, State& st, Trajectory& tr) const {
    const PlanStep& step = steps_[j];
    const StepLayout& L = layouts_[j];
    const double S = start_[j];
    for (int r : L.robots) {
      int active = -1;
      st.q[r] = robot_at(j, r, L.duration, &active);
    }
    // Who holds what: an Attach (or a motion that carries the object) opens an interval, a
    // Detach closes it.
    for (const ObjectLayout& ol : L.objects) {
      const int o = ol.object;
      ObjectTrack& ot = tr.objects[o];
      auto close = [&](double t) {
        if (st.carrier[o] < 0) return;
        ot.carried.push_back(
            {st.carrier[o], st.since[o], std::max(t, st.since[o]), st.link[o], st.offset[o]});
        st.carrier[o] = -1;
      };
      auto open = [&](int r, double t) {
        if (st.carrier[o] == r) return;
        close(t);
        st.carrier[o] = r;
        st.since[o] = t;
        st.link[o] = -1;
      };
      double first_carry = -1, last_carry = -1;
      for (const Phase& ph : ol.phases)
        if (ph.kind == Phase::Kind::Carried) {
          if (first_carry < 0) first_carry = ph.t0;
          last_carry = ph.t1;
        }
      for (const StepChange& c : step.changes)
        if (c.object == o && c.kind == StepChange::Kind::Attach)
          open(c.robot, S + (first_carry >= 0 ? first_carry : L.duration));
      for (const Phase& ph : ol.phases) {
        if (ph.kind != Phase::Kind::Carried) continue;
        const StepMotion& m = step.motions[ph.motion];
        open(m.robot, S + ph.t0);
        // The link and offset this motion holds it at; a motion that holds it otherwise than
        // the interval's earlier ones (not made by the planner: it detaches first) begins a
        // new interval.
        const auto [link, offset] = hold_of(m, o);
        if (st.link[o] >= 0 && (st.link[o] != link || !st.offset[o].isApprox(offset, 1e-12))) {
          close(S + ph.t0);
          open(m.robot, S + ph.t0);
        }
        st.link[o] = link;
        st.offset[o] = offset;
      }
      for (const StepChange& c : step.changes)
        if (c.object == o && c.kind == StepChange::Kind::Detach)
          close(S + (last_carry >= 0 ? last_carry : 0));
    }
    for (const ObjectLayout& ol : L.objects) {
      const ObjectAt fin = object_at(j, ol, L.duration);
      st.pose[ol.object] = fin.pose;
      st.support[ol.object] = st.carrier[ol.object] >= 0 ? -1 : fin.support;
    }
  }
};

}  // namespace

Coordinated coordinate(const collision::Checker& checker, const std::vector<PlanStep>& steps,
                       const CoordinationOptions& options) {
  return Coordinator(checker, steps, options).run();
}

}  // namespace asymov::trajectory
