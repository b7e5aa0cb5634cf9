#include "trajectory/replay.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace asymov::trajectory {

namespace {

using collision::BodyRef;
using collision::ContactAllowance;
using collision::ObjectAt;
using collision::Query;
using collision::RobotAt;
using world::Composition;
using world::World;

double object_radius(const world::Object& o) {
  world::Link l;
  l.collision = o.collision;
  return world::link_radius(l);
}

int support_of(const World& w, int object, const Pose& pose, const std::vector<Pose>& poses) {
  const int p = w.resting_placement(object, pose, poses);
  return p >= 0 ? w.placements[p].support : -1;
}

void allow(std::vector<ContactAllowance>& out, const BodyRef& a, const BodyRef& b, double tol,
           const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ()) {
  for (const ContactAllowance& c : out)
    if ((c.a == a && c.b == b) || (c.a == b && c.b == a)) return;
  out.push_back({a, b, tol, up});
}

/// The contacts handling objects makes (replay.hpp).
std::vector<ContactAllowance> handling_contacts(const World& w, const Trajectory& tr, double tol) {
  std::vector<ContactAllowance> out;
  std::vector<std::vector<int>> held(w.robots.size());  // objects each robot holds at some time
  for (const ObjectTrack& ot : tr.objects) {
    if (ot.object < 0) continue;
    const BodyRef obj{BodyRef::Kind::Object, ot.object, -1};
    for (const Carried& c : ot.carried) {
      if (c.robot < 0 || c.robot >= static_cast<int>(w.robots.size())) continue;
      for (int l = 0; l < static_cast<int>(w.robots[c.robot].links.size()); ++l)
        allow(out, {BodyRef::Kind::Link, c.robot, l}, obj, tol);
      if (std::find(held[c.robot].begin(), held[c.robot].end(), ot.object) == held[c.robot].end())
        held[c.robot].push_back(ot.object);
      // A carried object may touch (within tol) any surface it can be placed on, as the
      // planner's transfer roadmaps allow: setting a box down on the sill it passes over.
      for (const world::Placement& p : w.placements) {
        if (p.object != ot.object) continue;
        const world::Support& su = w.supports[p.support];
        if (su.body >= 0) allow(out, {BodyRef::Kind::Static, su.body, -1}, obj, tol);
        if (su.object >= 0 && su.object != ot.object)
          allow(out, {BodyRef::Kind::Object, su.object, -1}, obj, tol);
      }
      for (double t : {c.from, c.to}) {
        const WorldState s = sample(w, tr, t);
        const int sup = support_of(w, ot.object, s.objects[ot.object], s.objects);
        if (sup < 0) continue;
        const world::Support& su = w.supports[sup];
        const Eigen::Vector3d up = w.support_pose(sup, s.objects).linear().col(2);
        if (su.body >= 0) allow(out, {BodyRef::Kind::Static, su.body, -1}, obj, tol, up);
        if (su.object >= 0) allow(out, {BodyRef::Kind::Object, su.object, -1}, obj, tol, up);
      }
    }
  }
  // A grasping link may touch an object it has a grasp of (within tol), as the planner's
  // transit roadmaps allow: a motion that ends at a grasp configuration and leaves without
  // taking the object (a goto to the place where it could be taken, then elsewhere).
  for (const world::Grasp& g : w.grasps)
    if (g.robot >= 0 && g.robot < static_cast<int>(w.robots.size()) && g.object >= 0)
      allow(out, {BodyRef::Kind::Link, g.robot, g.link}, {BodyRef::Kind::Object, g.object, -1},
            tol);
  for (const std::vector<int>& objs : held)
    for (std::size_t i = 0; i < objs.size(); ++i)
      for (std::size_t k = 0; k < i; ++k)
        allow(out, {BodyRef::Kind::Object, objs[k], -1}, {BodyRef::Kind::Object, objs[i], -1}, tol);
  return out;
}

/// Every instant to check: the dt grid and every track sample time, sorted, without repeats.
std::vector<double> instants(const Trajectory& tr, double dt) {
  const double d = tr.duration();
  std::vector<double> ts;
  const long n = static_cast<long>(std::ceil(d / dt));
  for (long k = 0; k <= n; ++k) ts.push_back(std::min(d, static_cast<double>(k) * dt));
  for (const RobotTrack& r : tr.robots) ts.insert(ts.end(), r.t.begin(), r.t.end());
  for (const ObjectTrack& o : tr.objects) {
    ts.insert(ts.end(), o.t.begin(), o.t.end());
    for (const Carried& c : o.carried) {
      ts.push_back(c.from);
      ts.push_back(c.to);
    }
  }
  std::sort(ts.begin(), ts.end());
  ts.erase(std::unique(ts.begin(), ts.end()), ts.end());
  while (!ts.empty() && ts.back() > d) ts.pop_back();
  if (ts.empty()) ts.push_back(0);
  return ts;
}

}  // namespace

ReplayResult replay(const collision::Checker& checker, const Trajectory& tr, double dt,
                    double tol) {
  if (!(dt > 0)) throw std::invalid_argument("replay: dt must be positive");
  const World& w = checker.world();
  const int nr = static_cast<int>(w.robots.size());
  const int no = static_cast<int>(w.objects.size());
  const std::vector<ContactAllowance> contacts = handling_contacts(w, tr, tol);
  // Object tracks by object (a trajectory may hold them in any order, or not at all).
  std::vector<const ObjectTrack*> track(no, nullptr);
  for (const ObjectTrack& ot : tr.objects)
    if (ot.object >= 0 && ot.object < no) track[ot.object] = &ot;

  ReplayResult res;
  WorldState prev;
  std::vector<int> prev_holder;
  std::vector<Pose> links;
  bool first = true;
  for (const double t : instants(tr, dt)) {
    ++res.instants;
    const WorldState s = sample(w, tr, t);
    std::vector<int> holder(no, -1);
    for (int o = 0; o < no; ++o)
      if (track[o]) holder[o] = carrier(*track[o], t);
    bool changed = first || holder != prev_holder;
    for (int r = 0; !changed && r < nr; ++r) changed = s.robots[r] != prev.robots[r];
    for (int o = 0; !changed && o < no; ++o)
      changed = s.objects[o].matrix() != prev.objects[o].matrix();
    if (!changed) continue;

    // Who carries what, and where the free objects rest.
    std::vector<RobotAt> robots(nr);
    for (int r = 0; r < nr; ++r) {
      robots[r].composition.robot = r;
      robots[r].q = s.robots[r];
      world::forward_kinematics(w.robots[r], s.robots[r], links);
      for (int o = 0; o < no; ++o)
        if (holder[o] == r)
          robots[r].composition.attachments.push_back(
              {o, 0, -1, links[0].inverse() * s.objects[o]});
    }
    std::vector<ObjectAt> free;
    for (int o = 0; o < no; ++o)
      if (holder[o] < 0)
        free.push_back({o, s.objects[o], support_of(w, o, s.objects[o], s.objects)});

    auto fail = [&](const collision::CollisionReport& rep) {
      res.valid = false;
      res.time = t;
      res.report = rep;
      res.message = rep.describe(w);
      return res;
    };
    for (int r = 0; r < nr; ++r) {
      Query q;
      q.composition = robots[r].composition;
      q.q = robots[r].q;
      q.objects = free;
      for (int k = r + 1; k < nr; ++k) q.robots.push_back(robots[k]);
      q.contacts = contacts;
      q.contact_tolerance = tol;
      collision::CollisionReport rep;
      ++res.checks;
      if (!checker.valid(q, &rep)) return fail(rep);
    }
    for (std::size_t i = 0; i < free.size(); ++i) {
      const int o = free[i].object;
      if (!first && prev_holder[o] < 0 && s.objects[o].matrix() == prev.objects[o].matrix())
        continue;  // pairs of unchanged objects were checked before
      std::vector<ObjectAt> others;
      for (std::size_t k = 0; k < free.size(); ++k)
        if (k != i) others.push_back(free[k]);
      collision::CollisionReport rep;
      ++res.checks;
      if (!checker.object_valid(free[i], others, &rep, tol)) return fail(rep);
    }
    prev = s;
    prev_holder = holder;
    first = false;
  }
  return res;
}

double replay_step(const World& w, const Trajectory& tr, double resolution) {
  if (!(resolution > 0)) throw std::invalid_argument("replay_step: resolution must be positive");
  double v = 0;
  for (const RobotTrack& rt : tr.robots) {
    if (rt.robot < 0) continue;
    const world::SweptMetric metric(w.robots[rt.robot]);
    // Where it holds objects on its links (Carried with a link), those are part of it: its
    // metric then has their reach (one metric for all of them, the largest reach per link).
    Composition held{rt.robot, {}};
    std::vector<const Carried*> spans;
    for (const ObjectTrack& ot : tr.objects)
      for (const Carried& c : ot.carried)
        if (c.robot == rt.robot && c.link >= 0 && ot.object >= 0) {
          held.attachments.push_back({ot.object, c.link, -1, c.offset});
          spans.push_back(&c);
        }
    const std::vector<double> extra = world::attachment_reach(w, held);
    const world::SweptMetric holding(w.robots[rt.robot], &extra);
    for (std::size_t i = 1; i < rt.t.size(); ++i) {
      const double span = rt.t[i] - rt.t[i - 1];
      if (!(span > 0)) continue;
      const bool holds = std::any_of(spans.begin(), spans.end(), [&](const Carried* c) {
        return c->from < rt.t[i] && rt.t[i - 1] < c->to;
      });
      v = std::max(v, (holds ? holding : metric)(rt.q[i - 1], rt.q[i]) / span);
    }
  }
  for (const ObjectTrack& ot : tr.objects) {
    if (ot.object < 0) continue;
    const double radius = object_radius(w.objects[ot.object]);
    for (std::size_t i = 1; i < ot.t.size(); ++i) {
      const double span = ot.t[i] - ot.t[i - 1];
      if (span <= 0) continue;
      const Eigen::Vector3d d = ot.pose[i].translation() - ot.pose[i - 1].translation();
      const double angle =
          Eigen::AngleAxisd(ot.pose[i - 1].linear().transpose() * ot.pose[i].linear()).angle();
      v = std::max(v, (d.norm() + std::abs(angle) * radius) / span);
    }
  }
  const double d = tr.duration();
  if (v <= 0) return d > 0 ? d : 1.0;
  return std::max(resolution / v, d / 1e6);
}

}  // namespace asymov::trajectory
