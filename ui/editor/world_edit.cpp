#include "editor/world_edit.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace asymov::ui {

trajectory::WorldState edited_initial_state(const world::World& w, const WorldEdits& e) {
  trajectory::WorldState s = trajectory::initial_state(w);
  for (const auto& [i, p] : e.objects)
    if (i >= 0 && i < static_cast<int>(s.objects.size()))
      s.objects[static_cast<std::size_t>(i)] = p;
  for (const auto& [i, q] : e.robots)
    if (i >= 0 && i < static_cast<int>(s.robots.size())) s.robots[static_cast<std::size_t>(i)] = q;
  return s;
}

std::vector<std::string> validate_edits(const collision::Checker& checker, const WorldEdits& e) {
  std::vector<std::string> out;
  const world::World& w = checker.world();
  const trajectory::WorldState s = edited_initial_state(w, e);
  std::vector<collision::ObjectAt> objects;
  for (std::size_t i = 0; i < w.objects.size(); ++i) {
    collision::ObjectAt o;
    o.object = static_cast<int>(i);
    o.pose = s.objects[i];
    const int pl = w.resting_placement(o.object, o.pose, s.objects, 0.01);
    o.support = pl >= 0 ? w.placements[static_cast<std::size_t>(pl)].support : -1;
    objects.push_back(o);
  }
  for (const auto& [oi, pose] : e.objects) {
    (void)pose;
    std::vector<collision::ObjectAt> others;
    for (const auto& o : objects)
      if (o.object != oi) others.push_back(o);
    collision::CollisionReport rep;
    if (!checker.object_valid(objects[static_cast<std::size_t>(oi)], others, &rep))
      out.push_back(w.objects[static_cast<std::size_t>(oi)].name + ": " + rep.describe(w));
    else if (objects[static_cast<std::size_t>(oi)].support < 0)
      out.push_back(w.objects[static_cast<std::size_t>(oi)].name +
                    ": rests on no support (not a stable placement)");
  }
  // Robots against everything, the edited objects included.
  for (std::size_t r = 0; r < w.robots.size(); ++r) {
    const bool edited = e.robots.count(static_cast<int>(r)) > 0;
    if (!edited && e.objects.empty()) continue;
    collision::Query q = collision::query_for(static_cast<int>(r), s.robots[r]);
    q.objects = objects;
    for (std::size_t o = 0; o < w.robots.size(); ++o) {
      if (o == r) continue;
      collision::RobotAt ra;
      ra.composition.robot = static_cast<int>(o);
      ra.q = s.robots[o];
      q.robots.push_back(ra);
    }
    collision::CollisionReport rep;
    if (!checker.valid(q, &rep)) out.push_back(w.robots[r].name + ": " + rep.describe(w));
  }
  return out;
}

void pose_xyz_yaw(const world::Pose& p, double xyz[3], double& yaw) {
  for (int i = 0; i < 3; ++i) xyz[i] = p.translation()[i];
  const Eigen::Matrix3d R = p.rotation();
  yaw = std::atan2(R(1, 0), R(0, 0));
}

world::Pose with_xyz_yaw(const world::Pose& like, const double xyz[3], double yaw) {
  double old_xyz[3], old_yaw = 0;
  pose_xyz_yaw(like, old_xyz, old_yaw);
  // like = Rz(old_yaw) * tilt: keep the tilt, replace the yaw.
  const Eigen::Matrix3d tilt =
      Eigen::AngleAxisd(-old_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * like.rotation();
  world::Pose p = world::Pose::Identity();
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * tilt;
  p.translation() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  return p;
}

namespace {

std::string num(double v) {
  if (std::abs(v) < 5e-10) v = 0;
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string pose_text(const world::Pose& p) {
  // URDF rpy (roll about x, then pitch about y, then yaw about z): R = Rz(y) Ry(p) Rx(r).
  const Eigen::Matrix3d R = p.rotation();
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const Eigen::Vector3d t = p.translation();
  std::string s = "{xyz: [" + num(t.x()) + ", " + num(t.y()) + ", " + num(t.z()) + "]";
  if (std::abs(roll) > 1e-9 || std::abs(pitch) > 1e-9 || std::abs(yaw) > 1e-9)
    s += ", rpy: [" + num(roll) + ", " + num(pitch) + ", " + num(yaw) + "]";
  return s + "}";
}

std::string config_text(const world::Config& q) {
  std::string s = "[";
  for (std::size_t i = 0; i < q.size(); ++i) s += (i ? ", " : "") + num(q[i]);
  return s + "]";
}

/// Offset of the end of a flow collection starting at `pos` ('[' or '{'), past the closer.
std::size_t flow_end(const std::string& t, std::size_t pos) {
  int depth = 0;
  char quote = 0;
  for (std::size_t i = pos; i < t.size(); ++i) {
    const char c = t[i];
    if (quote) {
      if (c == quote) quote = 0;
      continue;
    }
    if (c == '"' || c == '\'')
      quote = c;
    else if (c == '[' || c == '{')
      ++depth;
    else if (c == ']' || c == '}') {
      if (--depth == 0) return i + 1;
    }
  }
  return std::string::npos;
}

struct Replacement {
  std::size_t from, to;
  std::string text;
};

/// Where the value of `key` in map `node` is, as a replacement span, or an insertion after the
/// `name:` line. False when the file's shape is unexpected.
bool value_span(const std::string& t, const YAML::Node& node, const std::string& key,
                const std::string& value, Replacement& r, std::string& error) {
  YAML::Node key_node, name_key;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (k == key) key_node = it->first;
    if (k == "name") name_key = it->first;
  }
  if (key_node) {
    const YAML::Node v = node[key];
    const std::size_t pos = static_cast<std::size_t>(v.Mark().pos);
    if (pos < t.size() && (t[pos] == '[' || t[pos] == '{')) {
      const std::size_t end = flow_end(t, pos);
      if (end == std::string::npos) {
        error = "unterminated flow value of '" + key + "'";
        return false;
      }
      r = {pos, end, value};
      return true;
    }
    // Block style: the value runs over the following lines indented deeper than the key.
    const int key_col = key_node.Mark().column;
    std::size_t colon = t.find(':', static_cast<std::size_t>(key_node.Mark().pos));
    if (colon == std::string::npos) {
      error = "no ':' after '" + key + "'";
      return false;
    }
    std::size_t line_end = t.find('\n', colon);
    std::size_t end = line_end == std::string::npos ? t.size() : line_end + 1;
    while (end < t.size()) {
      std::size_t next = t.find('\n', end);
      if (next == std::string::npos) next = t.size();
      const std::string line = t.substr(end, next - end);
      const std::size_t first = line.find_first_not_of(' ');
      if (first != std::string::npos && line[first] != '#' && static_cast<int>(first) <= key_col)
        break;
      end = next + (next < t.size() ? 1 : 0);
    }
    r = {colon + 1, end, " " + value + "\n"};
    return true;
  }
  if (!name_key) {
    error = "no 'name' key to insert '" + key + "' after";
    return false;
  }
  const std::size_t eol = t.find('\n', static_cast<std::size_t>(name_key.Mark().pos));
  const std::size_t at = eol == std::string::npos ? t.size() : eol;
  // Built by appends: GCC 12's -Wrestrict misfires on "literal" + std::string here.
  std::string line(1, '\n');
  line.append(static_cast<std::size_t>(name_key.Mark().column), ' ');
  line.append(key).append(": ").append(value);
  r = {at, at, std::move(line)};
  return true;
}

}  // namespace

bool patch_world_yaml(const std::string& text, const std::string& file, const world::World& w,
                      const WorldEdits& e, std::string& out, std::string& error) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& ex) {
    error = file + ":" + std::to_string(ex.mark.line + 1) + ": " + ex.msg;
    return false;
  }
  std::vector<Replacement> reps;
  const auto find = [&](const char* section, const std::string& name, YAML::Node& found) {
    const YAML::Node list = root[section];
    if (!list || !list.IsSequence()) return false;
    for (const YAML::Node& n : list)
      if (n.IsMap() && n["name"] && n["name"].Scalar() == name) {
        found = n;
        return true;
      }
    return false;
  };
  for (const auto& [i, pose] : e.objects) {
    const std::string& name = w.objects[static_cast<std::size_t>(i)].name;
    YAML::Node n;
    Replacement r{};
    std::string why;
    if (!find("objects", name, n) || !value_span(text, n, "pose", pose_text(pose), r, why)) {
      error = file + ": cannot write object '" + name + "' back" + (why.empty() ? "" : ": " + why);
      return false;
    }
    reps.push_back(r);
  }
  for (const auto& [i, q] : e.robots) {
    const std::string& name = w.robots[static_cast<std::size_t>(i)].name;
    YAML::Node n;
    Replacement r{};
    std::string why;
    if (!find("robots", name, n) || !value_span(text, n, "initial", config_text(q), r, why)) {
      error = file + ": cannot write robot '" + name + "' back" + (why.empty() ? "" : ": " + why);
      return false;
    }
    reps.push_back(r);
  }
  std::sort(reps.begin(), reps.end(),
            [](const Replacement& a, const Replacement& b) { return a.from > b.from; });
  for (std::size_t k = 1; k < reps.size(); ++k)
    if (reps[k].to > reps[k - 1].from) {
      error = file + ": edited values overlap (an anchor shared by two bodies?)";
      return false;
    }
  out = text;
  for (const Replacement& r : reps) out.replace(r.from, r.to - r.from, r.text);
  return true;
}

}  // namespace asymov::ui
