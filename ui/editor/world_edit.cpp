#include "editor/world_edit.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "common/atomic_write.hpp"
#include "common/text_limits.hpp"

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

// ------------------------------------------------------------------ crash recovery

namespace {

std::string absolute_path(const std::string& f) {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::absolute(f, ec);
  return ec ? f : p.lexically_normal().string();
}

bool finite_within(const nlohmann::json& a, std::size_t n) {
  if (!a.is_array() || (n && a.size() != n) || a.size() > 4096) return false;
  for (const auto& x : a)
    if (!x.is_number() || !std::isfinite(x.get<double>()) || std::abs(x.get<double>()) > 1e6)
      return false;
  return true;
}

}  // namespace

std::string recovery_file(const std::string& dir, const std::string& world_file) {
  // FNV-1a of the absolute path: one file per world, a name any file system takes.
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : absolute_path(world_file)) h = (h ^ c) * 1099511628211ull;
  char name[32];
  std::snprintf(name, sizeof name, "%016llx.json", static_cast<unsigned long long>(h));
  return (std::filesystem::path(dir) / name).string();
}

std::string recovery_json(const world::World& w, const std::string& world_file, const WorldEdits& e,
                          const std::vector<std::pair<std::string, std::string>>& docs) {
  nlohmann::json j;
  j["schema"] = "asymov-recovery/1";
  j["world_file"] = absolute_path(world_file);
  nlohmann::json objects = nlohmann::json::object(), robots = nlohmann::json::object();
  for (const auto& [i, p] : e.objects) {
    if (i < 0 || i >= static_cast<int>(w.objects.size())) continue;
    const Eigen::Quaterniond q(p.linear());
    objects[w.objects[static_cast<std::size_t>(i)].name] = {
        p.translation().x(), p.translation().y(), p.translation().z(), q.x(), q.y(), q.z(), q.w()};
  }
  for (const auto& [i, q] : e.robots)
    if (i >= 0 && i < static_cast<int>(w.robots.size()))
      robots[w.robots[static_cast<std::size_t>(i)].name] = q;
  j["objects"] = objects;
  j["robots"] = robots;
  nlohmann::json d = nlohmann::json::array();
  for (const auto& [path, text] : docs) d.push_back({{"path", path}, {"text", text}});
  j["docs"] = d;
  return j.dump(1) + "\n";
}

std::optional<Recovery> read_recovery(const std::string& path, std::string& error) {
  Diagnostic d;
  const auto text = read_text_limited(path, 64u << 20, d);
  if (!text) {
    error = d.str();
    return std::nullopt;
  }
  const nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.value("schema", "") != "asymov-recovery/1" ||
      !j.contains("world_file") || !j["world_file"].is_string()) {
    error = path + ": not a recovery file (asymov-recovery/1)";
    return std::nullopt;
  }
  Recovery r;
  r.world_file = j["world_file"].get<std::string>();
  if (const auto o = j.find("objects"); o != j.end() && o->is_object())
    for (const auto& [name, v] : o->items()) {
      if (!finite_within(v, 7)) continue;
      const Eigen::Quaterniond q(v[6].get<double>(), v[3].get<double>(), v[4].get<double>(),
                                 v[5].get<double>());
      if (q.norm() < 1e-6) continue;
      world::Pose p = world::Pose::Identity();
      p.translation() = Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
      p.linear() = q.normalized().toRotationMatrix();
      r.objects[name] = p;
    }
  if (const auto o = j.find("robots"); o != j.end() && o->is_object())
    for (const auto& [name, v] : o->items())
      if (finite_within(v, 0)) r.robots[name] = v.get<world::Config>();
  if (const auto o = j.find("docs"); o != j.end() && o->is_array())
    for (const auto& doc : *o)
      if (doc.is_object() && doc.contains("path") && doc["path"].is_string() &&
          doc.contains("text") && doc["text"].is_string())
        r.docs.emplace_back(doc["path"].get<std::string>(), doc["text"].get<std::string>());
  return r;
}

int apply_recovery(const Recovery& r, const world::World& w, WorldEdits& e) {
  int n = 0;
  for (const auto& [name, p] : r.objects)
    if (const int i = w.object_index(name); i >= 0) {
      e.objects[i] = p;
      ++n;
    }
  for (const auto& [name, q] : r.robots)
    if (const int i = w.robot_index(name);
        i >= 0 && static_cast<int>(q.size()) == w.robots[static_cast<std::size_t>(i)].dof()) {
      e.robots[i] = q;
      ++n;
    }
  if (n) ++e.version;
  return n;
}

void RecoveryKeeper::update(const world::World* w, const std::string& world_file,
                            const WorldEdits& e,
                            const std::vector<std::pair<std::string, std::string>>& docs,
                            double now) {
  if (!due(now)) return;
  last_ = now;
  const std::string file = w ? recovery_file(dir_, world_file) : std::string();
  if (file != file_) remove();  // another world: the old file is not needed any more
  if (!w || (e.empty() && docs.empty())) {
    remove();
    return;
  }
  const std::string text = recovery_json(*w, world_file, e, docs);
  if (file == file_ && text == written_) return;
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  std::string error;
  if (!write_file_atomic(file, text, error)) {
    std::fprintf(stderr, "asymov edit: recovery file not written: %s\n", error.c_str());
    return;
  }
  file_ = file;
  written_ = text;
}

std::optional<Recovery> RecoveryKeeper::take(const std::string& world_file, std::string& error) {
  if (!enabled()) return std::nullopt;
  const std::string file = recovery_file(dir_, world_file);
  if (std::find(taken_.begin(), taken_.end(), file) != taken_.end()) return std::nullopt;
  taken_.push_back(file);
  std::error_code ec;
  if (file == file_ || !std::filesystem::exists(file, ec)) return std::nullopt;
  auto r = read_recovery(file, error);
  if (r && r->world_file != absolute_path(world_file)) return std::nullopt;  // a hash collision
  return r;
}

void RecoveryKeeper::remove() {
  if (file_.empty()) return;
  std::error_code ec;
  std::filesystem::remove(file_, ec);
  file_.clear();
  written_.clear();
}

}  // namespace asymov::ui
