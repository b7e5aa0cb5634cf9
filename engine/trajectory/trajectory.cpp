#include "trajectory/trajectory.hpp"

#include "common/text_limits.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace asymov::trajectory {

namespace {

template <class V, class Interp>
V at_time(const std::vector<double>& ts, const std::vector<V>& vs, double t, Interp&& interp) {
  if (t <= ts.front()) return vs.front();
  if (t >= ts.back()) return vs.back();
  const auto it = std::upper_bound(ts.begin(), ts.end(), t);
  const std::size_t i = static_cast<std::size_t>(it - ts.begin());  // ts[i-1] <= t < ts[i]
  const double span = ts[i] - ts[i - 1];
  const double s = span > 0 ? (t - ts[i - 1]) / span : 1.0;
  return interp(vs[i - 1], vs[i], s);
}

void put(std::ostringstream& o, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", std::abs(v) < 1e-12 ? 0.0 : v);
  o << buf;
}

/// [x, y, z, qw, qx, qy, qz], qw >= 0.
void put(std::ostringstream& o, const Pose& pose) {
  const Eigen::Vector3d p = pose.translation();
  Eigen::Quaterniond q(pose.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const double v[7] = {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()};
  o << "[";
  for (int k = 0; k < 7; ++k) {
    if (k) o << ", ";
    put(o, v[k]);
  }
  o << "]";
}

// --- reading (yaml-cpp parses JSON and keeps line/column marks) -------------------------------

struct Bad {
  YAML::Mark mark;
  std::string message;
};
[[noreturn]] void fail(const YAML::Node& n, std::string msg) {
  throw Bad{n.Mark(), std::move(msg)};
}

// By value: assigning to a kept YAML::Node would rebind the node it held (yaml-cpp's
// operator= writes through), throw InvalidNode for a missing key and keep every document alive.
YAML::Node need(const YAML::Node& map, const char* key, const char* what) {
  YAML::Node found = map[key];
  if (!found) fail(map, std::string("missing '") + key + "'; expected " + what);
  return found;
}

double number(const YAML::Node& n, const char* what) {
  if (!n.IsScalar()) fail(n, std::string("expected a number for ") + what);
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(n, std::string("expected a number for ") + what + ", got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) fail(n, std::string("expected a finite number for ") + what);
  if (std::abs(v) > 1e6)  // README "Limits": numbers of a plan file
    fail(n, std::string("expected a number within +-1e6 (the limit) for ") + what + ", got " +
                n.Scalar());
  return v;
}

std::vector<double> numbers(const YAML::Node& n, const char* what, std::size_t size = 0) {
  if (!n.IsSequence()) fail(n, std::string("expected a list of numbers for ") + what);
  if (size && n.size() != size)
    fail(n, std::string("expected ") + std::to_string(size) + " numbers for " + what + ", got " +
                std::to_string(n.size()));
  std::vector<double> out;
  out.reserve(n.size());
  for (const auto& x : n) out.push_back(number(x, what));
  return out;
}

std::vector<double> times(const YAML::Node& n) {
  std::vector<double> t = numbers(n, "the track's times 't'");
  if (t.empty()) fail(n, "expected at least one time in 't'");
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i] < t[i - 1]) fail(n[i], "times must not decrease; expected a value >= the previous");
  return t;
}

/// [x, y, z, qw, qx, qy, qz]
Pose pose_of(const YAML::Node& p) {
  const std::vector<double> v = numbers(p, "a pose [x, y, z, qw, qx, qy, qz]", 7);
  Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  if (std::abs(q.norm() - 1) > 1e-3) fail(p, "expected a unit quaternion (qw, qx, qy, qz)");
  Pose pose = Pose::Identity();
  pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  pose.linear() = q.normalized().toRotationMatrix();
  return pose;
}

PlanFile parse_root(const YAML::Node& root, const world::World& w) {
  PlanFile pf;
  if (!root.IsMap())  // an empty document has no mark: its error is at 1:1
    throw Bad{root.Mark().is_null() ? YAML::Mark() : root.Mark(),
              "expected a JSON object at the top level"};
  const YAML::Node schema = need(root, "schema", "\"asymov-plan/2\"");
  if (!schema.IsScalar() ||
      (schema.Scalar() != "asymov-plan/1" && schema.Scalar() != "asymov-plan/2"))
    fail(schema, "unknown plan schema; expected \"asymov-plan/2\" (or \"asymov-plan/1\")");
  pf.schema = schema.Scalar();
  if (const YAML::Node n = root["scenario"]) pf.scenario = n.IsScalar() ? n.Scalar() : "";
  if (const YAML::Node n = root["status"]) pf.status = n.IsScalar() ? n.Scalar() : "";
  if (const YAML::Node n = root["duration_s"]) pf.duration_s = number(n, "'duration_s'");
  if (const YAML::Node plan = root["plan"]) {
    if (!plan.IsSequence()) fail(plan, "expected a list of actions for 'plan'");
    for (const auto& a : plan) {
      if (!a.IsMap()) fail(a, "expected an object {action, start, end}");
      PlannedAction pa;
      pa.line = a.Mark().line + 1;
      pa.col = a.Mark().column + 1;
      const YAML::Node act = need(a, "action", "the ground action as text");
      if (!act.IsScalar()) fail(act, "expected a string for 'action'");
      pa.action = act.Scalar();
      pa.start = number(need(a, "start", "a time in seconds"), "'start'");
      pa.end = number(need(a, "end", "a time in seconds"), "'end'");
      if (pa.end < pa.start) fail(a, "'end' is before 'start'; expected start <= end");
      pf.plan.push_back(std::move(pa));
    }
  }
  pf.trajectory = standing(w);
  const YAML::Node tr = root["trajectories"];
  if (!tr) return pf;
  if (!tr.IsMap()) fail(tr, "expected an object {robots, objects} for 'trajectories'");
  if (const YAML::Node robots = tr["robots"]) {
    if (!robots.IsSequence()) fail(robots, "expected a list of robot tracks");
    for (const auto& r : robots) {
      if (!r.IsMap()) fail(r, "expected an object {name, t, q}");
      const YAML::Node name = need(r, "name", "a robot name");
      const int id = name.IsScalar() ? w.robot_index(name.Scalar()) : -1;
      if (id < 0)
        fail(name, "unknown robot '" + (name.IsScalar() ? name.Scalar() : "") +
                       "'; expected a robot of the world");
      RobotTrack rt;
      rt.robot = id;
      rt.t = times(need(r, "t", "a list of times"));
      const YAML::Node qs = need(r, "q", "a list of configurations");
      if (!qs.IsSequence() || qs.size() != rt.t.size())
        fail(qs, "expected one configuration per time (" + std::to_string(rt.t.size()) + ")");
      const std::size_t dof = world::home_config(w.robots[id]).size();
      for (const auto& q : qs) {
        Config c = numbers(q, "a configuration", dof);
        const std::string err = world::check_bounds(w.robots[id], c);
        if (!err.empty()) fail(q, err);
        rt.q.push_back(std::move(c));
      }
      pf.trajectory.robots[id] = std::move(rt);
    }
  }
  if (const YAML::Node objects = tr["objects"]) {
    if (!objects.IsSequence()) fail(objects, "expected a list of object tracks");
    for (const auto& o : objects) {
      if (!o.IsMap()) fail(o, "expected an object {name, t, pose}");
      const YAML::Node name = need(o, "name", "an object name");
      const int id = name.IsScalar() ? w.object_index(name.Scalar()) : -1;
      if (id < 0)
        fail(name, "unknown object '" + (name.IsScalar() ? name.Scalar() : "") +
                       "'; expected an object of the world");
      ObjectTrack ot;
      ot.object = id;
      ot.t = times(need(o, "t", "a list of times"));
      const YAML::Node ps = need(o, "pose", "a list of poses");
      if (!ps.IsSequence() || ps.size() != ot.t.size())
        fail(ps, "expected one pose per time (" + std::to_string(ot.t.size()) + ")");
      for (const auto& p : ps) ot.pose.push_back(pose_of(p));
      if (const YAML::Node cs = o["carried"]) {
        if (!cs.IsSequence()) fail(cs, "expected a list of {robot, from, to} for 'carried'");
        for (const auto& c : cs) {
          if (!c.IsMap()) fail(c, "expected an object {robot, from, to}");
          const YAML::Node rn = need(c, "robot", "the name of the robot that holds the object");
          Carried k;
          k.robot = rn.IsScalar() ? w.robot_index(rn.Scalar()) : -1;
          if (k.robot < 0)
            fail(rn, "unknown robot '" + (rn.IsScalar() ? rn.Scalar() : "") +
                         "'; expected a robot of the world");
          k.from = number(need(c, "from", "a time in seconds"), "'from'");
          k.to = number(need(c, "to", "a time in seconds"), "'to'");
          if (k.to < k.from) fail(c, "'to' is before 'from'; expected from <= to");
          const YAML::Node ln = c["link"], off = c["offset"];
          if (ln || off) {
            if (!ln) fail(c, "an 'offset' without a 'link'; expected both or neither");
            if (!off) fail(c, "a 'link' without an 'offset'; expected both or neither");
            const world::Robot& robot = w.robots[static_cast<std::size_t>(k.robot)];
            for (std::size_t l = 0; ln.IsScalar() && l < robot.links.size(); ++l)
              if (robot.links[l].name == ln.Scalar()) k.link = static_cast<int>(l);
            if (k.link < 0)
              fail(ln, "unknown link '" + (ln.IsScalar() ? ln.Scalar() : "") +
                           "'; expected a link of robot '" + robot.name + "'");
            k.offset = pose_of(off);
          }
          if (!ot.carried.empty() && k.from < ot.carried.back().to)
            fail(c,
                 "carried intervals overlap or are out of order; expected 'from' >= the "
                 "previous interval's 'to'");
          ot.carried.push_back(k);
        }
      }
      pf.trajectory.objects[id] = std::move(ot);
    }
  }
  return pf;
}

}  // namespace

Pose interpolate_pose(const Pose& a, const Pose& b, double s) {
  Pose p = Pose::Identity();
  p.translation() = (1 - s) * a.translation() + s * b.translation();
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  p.linear() = qa.slerp(s, qb).normalized().toRotationMatrix();
  return p;
}

double Trajectory::duration() const {
  double d = 0;
  for (const auto& r : robots)
    if (!r.t.empty()) d = std::max(d, r.t.back());
  for (const auto& o : objects)
    if (!o.t.empty()) d = std::max(d, o.t.back());
  return d;
}

WorldState initial_state(const world::World& w) {
  WorldState s;
  for (const auto& r : w.robots) s.robots.push_back(r.initial);
  for (const auto& o : w.objects) s.objects.push_back(o.initial);
  return s;
}

Trajectory standing(const world::World& w) {
  Trajectory tr;
  const WorldState s = initial_state(w);
  for (std::size_t i = 0; i < w.robots.size(); ++i)
    tr.robots.push_back({static_cast<int>(i), {0.0}, {s.robots[i]}});
  for (std::size_t i = 0; i < w.objects.size(); ++i)
    tr.objects.push_back({static_cast<int>(i), {0.0}, {s.objects[i]}, {}});
  return tr;
}

WorldState sample(const world::World& w, const Trajectory& tr, double t) {
  WorldState s = initial_state(w);
  for (const auto& r : tr.robots) {
    if (r.robot < 0 || r.t.empty()) continue;
    const world::Robot& robot = w.robots[r.robot];
    s.robots[r.robot] = at_time(r.t, r.q, t, [&](const Config& a, const Config& b, double u) {
      return world::interpolate(robot, a, b, u);
    });
  }
  std::vector<Pose> links;  // of robot `fk`, at its configuration at t
  int fk = -1;
  for (const auto& o : tr.objects) {
    if (o.object < 0 || o.t.empty()) continue;
    const Carried* c = held_on_link(o, t);
    if (c == nullptr || c->robot < 0 || c->robot >= static_cast<int>(w.robots.size())) {
      s.objects[o.object] = at_time(o.t, o.pose, t, interpolate_pose);
      continue;
    }
    if (fk != c->robot) {
      world::forward_kinematics(w.robots[c->robot], s.robots[c->robot], links);
      fk = c->robot;
    }
    s.objects[o.object] = links.at(static_cast<std::size_t>(c->link)) * c->offset;
  }
  return s;
}

int carrier(const ObjectTrack& o, double t) {
  for (const Carried& c : o.carried)
    if (c.from <= t && t <= c.to) return c.robot;
  return -1;
}

const Carried* held_on_link(const ObjectTrack& o, double t) {
  for (const Carried& c : o.carried)
    if (c.link >= 0 && c.from < t && t < c.to) return &c;
  return nullptr;
}

std::string trajectories_json(const world::World& w, const Trajectory& tr) {
  std::ostringstream o;
  o << "{\"robots\": [";
  bool first = true;
  for (const auto& r : tr.robots) {
    if (r.robot < 0) continue;
    o << (first ? "" : ", ") << "{\"name\": \"" << w.robots[r.robot].name << "\", \"t\": [";
    first = false;
    for (std::size_t i = 0; i < r.t.size(); ++i) {
      if (i) o << ", ";
      put(o, r.t[i]);
    }
    o << "], \"q\": [";
    for (std::size_t i = 0; i < r.q.size(); ++i) {
      o << (i ? ", [" : "[");
      for (std::size_t k = 0; k < r.q[i].size(); ++k) {
        if (k) o << ", ";
        put(o, r.q[i][k]);
      }
      o << "]";
    }
    o << "]}";
  }
  o << "], \"objects\": [";
  first = true;
  for (const auto& ob : tr.objects) {
    if (ob.object < 0) continue;
    o << (first ? "" : ", ") << "{\"name\": \"" << w.objects[ob.object].name << "\", \"t\": [";
    first = false;
    for (std::size_t i = 0; i < ob.t.size(); ++i) {
      if (i) o << ", ";
      put(o, ob.t[i]);
    }
    o << "], \"pose\": [";
    for (std::size_t i = 0; i < ob.pose.size(); ++i) {
      if (i) o << ", ";
      put(o, ob.pose[i]);
    }
    o << "]";
    if (!ob.carried.empty()) {
      o << ", \"carried\": [";
      for (std::size_t i = 0; i < ob.carried.size(); ++i) {
        const Carried& c = ob.carried[i];
        o << (i ? ", " : "") << "{\"robot\": \"" << w.robots.at(c.robot).name << "\", \"from\": ";
        put(o, c.from);
        o << ", \"to\": ";
        put(o, c.to);
        if (c.link >= 0) {
          o << ", \"link\": \"" << w.robots.at(c.robot).links.at(c.link).name << "\", \"offset\": ";
          put(o, c.offset);
        }
        o << "}";
      }
      o << "]";
    }
    o << "}";
  }
  o << "]}";
  return o.str();
}

std::variant<PlanFile, Diagnostic> parse_plan(const std::string& text, const std::string& file,
                                              const world::World& w) {
  if (auto d = yaml_over_limits(text, file)) return *d;
  try {
    const YAML::Node root = YAML::Load(text);
    return parse_root(root, w);
  } catch (const Bad& b) {
    return Diagnostic::at(Diagnostic::Kind::Syntax, file, b.mark.line + 1, b.mark.column + 1,
                          b.message);
  } catch (const YAML::Exception& e) {
    return Diagnostic::at(Diagnostic::Kind::Syntax, file, e.mark.line + 1, e.mark.column + 1,
                          "not valid JSON: " + e.msg + "; expected a plan file (asymov-plan/2)");
  }
}

std::variant<PlanFile, Diagnostic> read_plan(const std::string& path, const world::World& w) {
  Diagnostic d;
  auto text = read_text_limited(path, kMaxYamlBytes, d);  // README "Limits"
  if (!text) {
    if (d.kind == Diagnostic::Kind::Io)
      d.message = "cannot open the plan file; expected a readable JSON file";
    return d;
  }
  return parse_plan(*text, path, w);
}

}  // namespace asymov::trajectory
