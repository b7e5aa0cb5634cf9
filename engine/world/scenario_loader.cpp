// Scenario and world YAML loaders (format: assets/README.md).
//
// Errors inside one item (a body, a robot, an object, ...) are thrown as LoadError, caught at
// the item boundary and collected, so one run reports every broken item. Nothing escapes:
// the public functions return a whole value or the list of diagnostics.
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <set>
#include <sstream>
#include <tuple>

#include "common/text_limits.hpp"
#include "world/kinematics.hpp"
#include "world/omplapp.hpp"
#include "world/scenario.hpp"
#include "world/urdf_loader.hpp"

namespace asymov::world {

namespace fs = std::filesystem;

namespace {

/// Numbers in a world or scenario (positions, sizes, bounds, angles, ...) lie within this
/// (documented): 1000 km, far beyond any scene, and far from overflowing what is computed from
/// them.
constexpr double kMaxMagnitude = 1e6;
/// Errors collected from one file before the rest is skipped (a file of a million broken items
/// must not print a million lines).
constexpr std::size_t kMaxErrors = 100;

struct LoadError {
  YAML::Mark mark;
  std::string message;
  Diagnostic::Kind kind = Diagnostic::Kind::Syntax;
};

[[noreturn]] void fail(const YAML::Node& n, std::string msg,
                       Diagnostic::Kind k = Diagnostic::Kind::Syntax) {
  throw LoadError{n.Mark(), std::move(msg), k};
}

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  return "a map";
}

class Reader {
 public:
  Reader(std::string file, MeshCache& meshes) : file_(std::move(file)), meshes_(meshes) {
    dir_ = fs::path(file_).parent_path();
  }

  Diagnostics errors;
  const std::string& file() const { return file_; }

  void report(const YAML::Mark& m, std::string msg, Diagnostic::Kind k) {
    if (errors.size() > kMaxErrors) return;
    if (errors.size() == kMaxErrors) {
      errors.push_back(Diagnostic::at(k, file_, m.is_null() ? 0 : m.line + 1,
                                      m.is_null() ? 0 : m.column + 1,
                                      "too many errors (" + std::to_string(kMaxErrors) +
                                          "); the rest of the file is not checked"));
      return;
    }
    errors.push_back(Diagnostic::at(k, file_, m.is_null() ? 0 : m.line + 1,
                                    m.is_null() ? 0 : m.column + 1, std::move(msg)));
  }
  void report(const LoadError& e) { report(e.mark, e.message, e.kind); }

  /// Runs one item's parse, collecting its error instead of stopping the whole load.
  template <class F>
  bool item(F&& f) {
    if (errors.size() > kMaxErrors) return false;
    try {
      f();
      return true;
    } catch (const LoadError& e) {
      report(e);
    } catch (const YAML::Exception& e) {
      report(e.mark, std::string("malformed YAML: ") + e.msg, Diagnostic::Kind::Syntax);
    }
    return false;
  }

  // ---------------------------------------------------------------- scalars and shapes
  static void keys(const YAML::Node& n, std::initializer_list<const char*> allowed,
                   const char* what) {
    if (!n.IsMap()) fail(n, std::string("expected a map for ") + what + ", got " + describe(n));
    std::set<std::string> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string k = it->first.Scalar();
      // yaml-cpp keeps one of two equal keys silently: a repeated key is always a mistake.
      if (!seen.insert(k).second)
        fail(it->first, "key '" + k + "' repeated in " + what + "; each key may appear once");
      bool ok = false;
      for (const char* a : allowed) ok = ok || k == a;
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        fail(it->first, "unknown key '" + k + "' in " + what + "; expected one of: " + list);
      }
    }
  }

  static const YAML::Node req(const YAML::Node& n, const char* key, const char* what) {
    const YAML::Node v = n[key];
    if (!v.IsDefined() || v.IsNull())
      fail(n, std::string(what) + " has no '" + key + "'; expected '" + key + ": ...'");
    return v;
  }

  static double num(const YAML::Node& n, const char* what, double max_magnitude = kMaxMagnitude) {
    if (!n.IsScalar())
      fail(n, std::string("expected a number for ") + what + ", got " + describe(n));
    const std::string& s = n.Scalar();
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    // YAML spells NaN and infinity .nan / .inf (any case, signed); strtod does not read them.
    std::string lower = s;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const bool yaml_special =
        lower == ".nan" || lower == ".inf" || lower == "-.inf" || lower == "+.inf";
    if (yaml_special || (!s.empty() && end == s.c_str() + s.size() && !std::isfinite(v)))
      fail(n, std::string(what) + " is " + s + "; expected a finite number");
    if (s.empty() || end != s.c_str() + s.size())
      fail(n, std::string("expected a number for ") + what + ", got '" + s + "'");
    if (std::abs(v) > max_magnitude)
      fail(n,
           std::string(what) + " is " + s + "; expected a number within +-" +
               (max_magnitude == kMaxMagnitude ? std::string("1e6")
                                               : std::to_string(max_magnitude)) +
               " (the limit)",
           Diagnostic::Kind::Limit);
    return v;
  }
  static double positive(const YAML::Node& n, const char* what) {
    const double v = num(n, what);
    if (v <= 0) fail(n, std::string(what) + " is " + n.Scalar() + "; expected a positive number");
    return v;
  }
  static std::string str(const YAML::Node& n, const char* what) {
    if (!n.IsScalar() || n.Scalar().empty())
      fail(n, std::string("expected a name for ") + what + ", got " + describe(n));
    return n.Scalar();
  }
  static std::vector<double> nums(const YAML::Node& n, std::size_t count, const char* what) {
    if (!n.IsSequence() || (count && n.size() != count))
      fail(n, std::string("expected a list of ") + (count ? std::to_string(count) + " " : "") +
                  "numbers for " + what + ", got " + describe(n) +
                  (n.IsSequence() ? " of " + std::to_string(n.size()) : ""));
    std::vector<double> v;
    for (const auto& e : n) v.push_back(num(e, what));
    return v;
  }
  static Eigen::Vector3d vec3(const YAML::Node& n, const char* what) {
    const auto v = nums(n, 3, what);
    return {v[0], v[1], v[2]};
  }
  static std::pair<double, double> range(const YAML::Node& n, const char* what) {
    const auto v = nums(n, 2, what);
    if (v[0] > v[1])
      fail(n, std::string(what) + " [" + n[0].Scalar() + ", " + n[1].Scalar() +
                  "] is reversed; expected [lower, upper] with lower <= upper");
    return {v[0], v[1]};
  }

  /// {min: [x, y], max: [x, y]} with min <= max.
  static std::pair<Eigen::Vector2d, Eigen::Vector2d> region(const YAML::Node& r, const char* what) {
    keys(r, {"min", "max"}, what);
    const auto lo = nums(req(r, "min", "a region"), 2, "region min");
    const auto hi = nums(req(r, "max", "a region"), 2, "region max");
    if (lo[0] > hi[0] || lo[1] > hi[1]) fail(r, "region min exceeds max; expected min <= max");
    return {{lo[0], lo[1]}, {hi[0], hi[1]}};
  }

  /// {xyz: [..], rpy: [..] | quat: [x, y, z, w] | axis_angle: [ax, ay, az, angle]}
  static Pose pose(const YAML::Node& n, const char* what) {
    keys(n, {"xyz", "rpy", "quat", "axis_angle"}, what);
    Pose p = Pose::Identity();
    if (n["xyz"]) p.translation() = vec3(n["xyz"], "xyz");
    const int rots = (n["rpy"] ? 1 : 0) + (n["quat"] ? 1 : 0) + (n["axis_angle"] ? 1 : 0);
    if (rots > 1) fail(n, std::string(what) + " gives more than one of rpy, quat, axis_angle");
    if (n["rpy"]) {
      const Eigen::Vector3d r = vec3(n["rpy"], "rpy");
      // URDF convention: fixed-axis roll about x, then pitch about y, then yaw about z.
      p.linear() = (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
                       .toRotationMatrix();
    } else if (n["quat"]) {
      const auto q = nums(n["quat"], 4, "quat");
      Eigen::Quaterniond o(q[3], q[0], q[1], q[2]);
      if (o.norm() < 1e-9) fail(n["quat"], "quat is zero; expected [x, y, z, w] of unit length");
      p.linear() = o.normalized().toRotationMatrix();
    } else if (n["axis_angle"]) {
      const auto a = nums(n["axis_angle"], 4, "axis_angle");
      Eigen::Vector3d ax(a[0], a[1], a[2]);
      if (ax.norm() < 1e-9) fail(n["axis_angle"], "axis_angle has a zero axis");
      p.linear() = Eigen::AngleAxisd(a[3], ax.normalized()).toRotationMatrix();
    }
    return p;
  }

  static Rgba color(const YAML::Node& n) {
    const auto v = nums(n, 0, "color");
    if (v.size() != 3 && v.size() != 4)
      fail(n, "expected color [r, g, b] or [r, g, b, a] with components in [0, 1]");
    for (double c : v)
      if (c < 0 || c > 1) fail(n, "color components must lie in [0, 1]");
    return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]),
            v.size() == 4 ? static_cast<float>(v[3]) : 1.0f};
  }

  std::string resolve(const std::string& rel) const {
    fs::path p(rel);
    if (p.is_relative()) p = dir_ / p;
    return p.lexically_normal().string();
  }

  /// One shape: {box: [x, y, z] | cylinder: {radius, length} | sphere: r | capsule: {radius,
  /// length} | mesh: FILE, scale: s | [sx, sy, sz], pose: ..., color: ...}
  Geom geom(const YAML::Node& n) {
    keys(n, {"box", "cylinder", "sphere", "capsule", "mesh", "scale", "pose", "color"}, "a shape");
    Geom g;
    int kinds = 0;
    if (const auto b = n["box"]) {
      ++kinds;
      const auto v = nums(b, 3, "box size");
      for (int i = 0; i < 3; ++i)
        if (v[i] <= 0)
          fail(b[i], "box size " + b[i].Scalar() + " is not positive; expected sizes > 0");
      g.shape = Box{{v[0], v[1], v[2]}};
    }
    auto radius_length = [&](const YAML::Node& c, const char* what) {
      keys(c, {"radius", "length"}, what);
      return std::pair(positive(req(c, "radius", what), "radius"),
                       positive(req(c, "length", what), "length"));
    };
    if (const auto c = n["cylinder"]) {
      ++kinds;
      auto [r, l] = radius_length(c, "cylinder");
      g.shape = Cylinder{r, l};
    }
    if (const auto c = n["capsule"]) {
      ++kinds;
      auto [r, l] = radius_length(c, "capsule");
      g.shape = Capsule{r, l};
    }
    if (const auto s = n["sphere"]) {
      ++kinds;
      g.shape = Sphere{positive(s.IsMap() ? req(s, "radius", "sphere") : s, "sphere radius")};
    }
    if (const auto m = n["mesh"]) {
      ++kinds;
      Mesh mesh;
      const std::string path = resolve(str(m, "mesh"));
      auto r = meshes_.get(path);
      if (auto* d = std::get_if<Diagnostic>(&r))
        fail(m, "cannot load mesh '" + m.Scalar() + "': " + d->str(), d->kind);
      mesh.mesh = std::get<std::shared_ptr<const TriMesh>>(r);
      place_triangles(m, mesh.mesh->triangles.size());
      if (const auto s = n["scale"]) {
        if (s.IsScalar()) {
          mesh.scale = Eigen::Vector3d::Constant(positive(s, "scale"));
        } else {
          mesh.scale = vec3(s, "scale");
          if ((mesh.scale.array() <= 0).any()) fail(s, "scale components must be positive");
        }
      }
      g.shape = mesh;
    } else if (n["scale"]) {
      fail(n["scale"], "'scale' applies to meshes only");
    }
    if (kinds != 1)
      fail(n, "a shape needs exactly one of box, cylinder, sphere, capsule, mesh; got " +
                  std::to_string(kinds));
    if (n["pose"]) g.origin = pose(n["pose"], "shape pose");
    if (n["color"]) g.color = color(n["color"]);
    return g;
  }

  std::vector<Geom> geoms(const YAML::Node& n, const char* what) {
    if (!n.IsSequence() || n.size() == 0)
      fail(n, std::string("expected a non-empty list of shapes for ") + what);
    std::vector<Geom> out;
    for (const auto& e : n) out.push_back(geom(e));
    return out;
  }

  /// `shapes:` (collision and visual) plus optional `visual:` (drawn only).
  void body_shapes(const YAML::Node& n, const char* what, std::vector<Geom>& collision,
                   std::vector<Geom>& visual) {
    const YAML::Node s = n["shapes"];
    if (!s && !n["visual"])
      fail(n, std::string(what) + " has no 'shapes'; expected 'shapes: [ {box: ...}, ... ]'");
    if (s) collision = geoms(s, what);
    if (n["visual"]) visual = geoms(n["visual"], what);
  }

  MeshCache& meshes() { return meshes_; }
  const fs::path& dir() const { return dir_; }

  /// Counts the triangles of a mesh the world places at `n` against the world's limit.
  void place_triangles(const YAML::Node& n, std::uint64_t triangles) {
    world_triangles_ += triangles;
    if (auto over = world_triangles_over(world_triangles_, meshes_.limits()))
      fail(n, *over, Diagnostic::Kind::Limit);
  }

 private:
  std::string file_;
  fs::path dir_;
  MeshCache& meshes_;
  std::uint64_t world_triangles_ = 0;
};

// ------------------------------------------------------------------------------ robots
Robot inline_robot(Reader& rd, const YAML::Node& n, const std::string& name, BaseType base) {
  Robot r;
  r.name = name;
  r.base = base;
  const YAML::Node links = Reader::req(n, "links", "an inline robot");
  if (!links.IsSequence() || links.size() == 0) fail(links, "expected a non-empty list of links");
  std::map<std::string, YAML::Node> link_nodes;
  for (const auto& ln : links) {
    Reader::keys(ln, {"name", "shapes", "visual"}, "a link");
    Link l;
    l.name = Reader::str(Reader::req(ln, "name", "a link"), "link name");
    if (r.link_index(l.name) >= 0) fail(ln["name"], "link '" + l.name + "' is defined twice");
    if (ln["shapes"] || ln["visual"]) rd.body_shapes(ln, "a link", l.collision, l.visual);
    r.links.push_back(std::move(l));
  }
  std::vector<bool> has_parent(r.links.size(), false);
  if (const YAML::Node js = n["joints"]) {
    if (!js.IsSequence()) fail(js, "expected a list of joints");
    for (const auto& jn : js) {
      Reader::keys(jn, {"name", "type", "parent", "child", "origin", "axis", "limits"}, "a joint");
      Joint j;
      j.name = Reader::str(Reader::req(jn, "name", "a joint"), "joint name");
      for (const Joint& o : r.joints)
        if (o.name == j.name) fail(jn["name"], "joint '" + j.name + "' is defined twice");
      const std::string type = Reader::str(Reader::req(jn, "type", "a joint"), "joint type");
      if (type == "revolute")
        j.type = JointType::Revolute;
      else if (type == "prismatic")
        j.type = JointType::Prismatic;
      else if (type == "fixed")
        j.type = JointType::Fixed;
      else
        fail(jn["type"],
             "unknown joint type '" + type + "'; expected revolute, prismatic or fixed");
      auto link_of = [&](const char* key) {
        const YAML::Node v = Reader::req(jn, key, "a joint");
        const std::string ln = Reader::str(v, key);
        const int i = r.link_index(ln);
        if (i < 0) fail(v, "unknown link '" + ln + "' in robot '" + name + "'");
        return i;
      };
      j.parent = link_of("parent");
      j.child = link_of("child");
      if (j.child == 0)
        fail(jn["child"], "the first link is the base; it cannot be a joint's child");
      if (has_parent[j.child])
        fail(jn["child"], "link '" + r.links[j.child].name + "' already has a parent joint");
      has_parent[j.child] = true;
      if (jn["origin"]) j.origin = Reader::pose(jn["origin"], "joint origin");
      if (jn["axis"]) {
        j.axis = Reader::vec3(jn["axis"], "joint axis");
        if (j.axis.norm() < 1e-9) fail(jn["axis"], "joint axis is zero; expected a direction");
        j.axis.normalize();
      }
      if (j.type != JointType::Fixed) {
        auto [lo, hi] = Reader::range(Reader::req(jn, "limits", "a moving joint"), "joint limits");
        j.lower = lo;
        j.upper = hi;
      }
      r.joints.push_back(j);
    }
  }
  for (std::size_t l = 1; l < r.links.size(); ++l)
    if (!has_parent[l])
      fail(links[l],
           "link '" + r.links[l].name +
               "' is not connected by a joint; expected a joint with child: " + r.links[l].name);
  // Order joints so that each parent is placed before its child; renumber links likewise.
  std::vector<int> order{0}, new_index(r.links.size(), -1);
  new_index[0] = 0;
  std::vector<Joint> sorted;
  for (std::size_t k = 0; k < order.size(); ++k)
    for (const Joint& j : r.joints)
      if (j.parent == order[k]) {
        if (new_index[j.child] >= 0)
          fail(n["joints"], "the joints of robot '" + name + "' form a cycle");
        new_index[j.child] = static_cast<int>(order.size());
        order.push_back(j.child);
        sorted.push_back(j);
      }
  if (order.size() != r.links.size())
    fail(n["joints"],
         "the joints of robot '" + name + "' do not form a tree rooted at the first link");
  std::vector<Link> links_sorted;
  for (int l : order) links_sorted.push_back(std::move(r.links[l]));
  for (Joint& j : sorted) {
    j.parent = new_index[j.parent];
    j.child = new_index[j.child];
  }
  r.links = std::move(links_sorted);
  r.joints = std::move(sorted);
  return r;
}

Robot robot(Reader& rd, const YAML::Node& n) {
  Reader::keys(n,
               {"name", "base", "base_origin", "bounds", "initial", "links", "joints", "urdf",
                "search_path"},
               "a robot");
  const std::string name = Reader::str(Reader::req(n, "name", "a robot"), "robot name");
  BaseType base = BaseType::Planar;
  if (const auto b = n["base"]) {
    const std::string s = Reader::str(b, "base");
    if (s == "fixed")
      base = BaseType::Fixed;
    else if (s == "planar")
      base = BaseType::Planar;
    else if (s == "free")
      base = BaseType::Free;
    else
      fail(b, "unknown base type '" + s + "'; expected fixed, planar or free");
  }
  Robot r;
  if (const auto u = n["urdf"]) {
    if (n["links"] || n["joints"])
      fail(n, "a robot has either 'urdf' or 'links'/'joints', not both");
    UrdfOptions opts;
    opts.base = base;
    if (const auto sp = n["search_path"]) {
      if (!sp.IsSequence()) fail(sp, "expected a list of folders for search_path");
      for (const auto& d : sp) opts.search_path.push_back(rd.resolve(Reader::str(d, "folder")));
    }
    auto res = load_urdf(rd.resolve(Reader::str(u, "urdf")), opts, rd.meshes());
    if (auto* errs = std::get_if<std::vector<Diagnostic>>(&res)) {
      std::string all;
      for (const auto& d : *errs) all += "\n  " + d.str();
      fail(u, "cannot load URDF '" + u.Scalar() + "':" + all,
           errs->empty() ? Diagnostic::Kind::Syntax : errs->front().kind);
    }
    r = std::move(std::get<Robot>(res));
    r.name = name;
    std::uint64_t triangles = 0;
    for (const Link& l : r.links)
      for (const auto* gs : {&l.collision, &l.visual})
        for (const Geom& g : *gs)
          if (const auto* m = std::get_if<Mesh>(&g.shape)) triangles += m->mesh->triangles.size();
    rd.place_triangles(u, triangles);
  } else {
    r = inline_robot(rd, n, name, base);
  }
  if (n["base_origin"]) r.base_origin = Reader::pose(n["base_origin"], "base_origin");
  if (const auto b = n["bounds"]) {
    Reader::keys(b, {"x", "y", "z"}, "bounds");
    for (int i = 0; i < 3; ++i) {
      const char* k = i == 0 ? "x" : i == 1 ? "y" : "z";
      if (b[k]) {
        auto [lo, hi] = Reader::range(b[k], k);
        r.position_min[i] = lo;
        r.position_max[i] = hi;
      } else if (i < (base == BaseType::Planar ? 2 : base == BaseType::Free ? 3 : 0)) {
        fail(b, std::string("bounds has no '") + k + "'; expected " + k + ": [lower, upper]");
      }
    }
  } else if (base != BaseType::Fixed) {
    fail(n, "robot '" + name +
                "' has a moving base but no 'bounds'; expected bounds: {x: [lo, hi], y: [lo, hi]" +
                (base == BaseType::Free ? ", z: [lo, hi]}" : "}"));
  }
  if (const auto q = n["initial"]) {
    r.initial = Reader::nums(q, static_cast<std::size_t>(r.dof()), "initial configuration");
    normalize(r, r.initial);
    const std::string why = check_bounds(r, r.initial);
    if (!why.empty()) fail(q, "initial configuration: " + why);
  } else {
    r.initial = home_config(r);
  }
  return r;
}

// ------------------------------------------------------------------------------ world
struct Pending {  // references resolved once every name is known
  YAML::Node node;
  int object;
};

void support(const YAML::Node& n, int object, World& w) {
  Reader::keys(n, {"name", "frame", "region", "radius", "body"}, "a support");
  Support s;
  s.name = Reader::str(Reader::req(n, "name", "a support"), "support name");
  if (w.support_index(s.name) >= 0) fail(n["name"], "support '" + s.name + "' is defined twice");
  s.object = object;
  if (const auto b = n["body"]) {
    if (object >= 0) fail(b, "a support carried by an object cannot name a static body");
    s.body = w.static_index(Reader::str(b, "support body"));
    if (s.body < 0) fail(b, "unknown static body '" + b.Scalar() + "'");
  }
  if (n["frame"]) s.frame = Reader::pose(n["frame"], "support frame");
  if (n["radius"] && n["region"]) fail(n, "a support has either 'region' or 'radius', not both");
  if (n["radius"]) {
    s.radius = Reader::positive(n["radius"], "support radius");
  } else {
    std::tie(s.min, s.max) =
        Reader::region(Reader::req(n, "region", "a support"), "a support region");
  }
  w.supports.push_back(s);
}

BodyRef body_ref(const World& w, const YAML::Node& n) {
  const std::string s = Reader::str(n, "a body name");
  const auto slash = s.find('/');
  if (slash != std::string::npos) {
    const int r = w.robot_index(s.substr(0, slash));
    if (r < 0) fail(n, "unknown robot '" + s.substr(0, slash) + "' in '" + s + "'");
    const int l = w.robots[r].link_index(s.substr(slash + 1));
    if (l < 0)
      fail(n, "robot '" + w.robots[r].name + "' has no link '" + s.substr(slash + 1) + "'");
    return {BodyRef::Kind::Link, r, l};
  }
  if (int o = w.object_index(s); o >= 0) return {BodyRef::Kind::Object, o, -1};
  if (int b = w.static_index(s); b >= 0) return {BodyRef::Kind::Static, b, -1};
  fail(n, "unknown body '" + s + "'; expected a static body, an object or ROBOT/LINK");
}

/// Names are unique across static bodies, robots and objects (they share one namespace in
/// allowed_collisions and the links file); a clash is reported at the second name.
class NameRegistry {
 public:
  void add(Reader& rd, const YAML::Node& name_node, const char* what) {
    const std::string n = name_node.Scalar();
    auto [it, fresh] = seen_.emplace(n, std::make_pair(std::string(what), name_node.Mark()));
    if (!fresh)
      rd.report(name_node.Mark(),
                "name '" + n + "' is already used by a " + it->second.first + " (line " +
                    std::to_string(it->second.second.line + 1) + "); names must be unique",
                Diagnostic::Kind::Syntax);
  }

 private:
  std::map<std::string, std::pair<std::string, YAML::Mark>> seen_;
};

World world_from(Reader& rd, const YAML::Node& root) {
  World w;
  NameRegistry names;
  rd.item([&] {
    Reader::keys(root,
                 {"name", "static", "robots", "objects", "supports", "zones", "allowed_collisions"},
                 "the world");
  });
  if (root["name"]) rd.item([&] { w.name = Reader::str(root["name"], "world name"); });
  auto list = [&](const char* key) {
    const YAML::Node l = root[key];
    if (l && !l.IsSequence()) {
      rd.report(l.Mark(), std::string("expected a list for '") + key + "'",
                Diagnostic::Kind::Syntax);
      return YAML::Node();
    }
    return l;
  };
  if (const auto l = list("static"))
    for (const auto& n : l)
      rd.item([&] {
        Reader::keys(n, {"name", "pose", "shapes", "visual"}, "a static body");
        StaticBody b;
        b.name = Reader::str(Reader::req(n, "name", "a static body"), "body name");
        names.add(rd, n["name"], "static body");
        if (n["pose"]) b.pose = Reader::pose(n["pose"], "body pose");
        rd.body_shapes(n, "a static body", b.collision, b.visual);
        w.statics.push_back(std::move(b));
      });
  if (const auto l = list("robots"))
    for (const auto& n : l)
      rd.item([&] {
        w.robots.push_back(robot(rd, n));
        names.add(rd, n["name"], "robot");
      });
  std::vector<Pending> grasps, placements;
  if (const auto l = list("objects"))
    for (const auto& n : l)
      rd.item([&] {
        Reader::keys(
            n, {"name", "pose", "shapes", "visual", "grasps", "placements", "supports", "symmetry"},
            "an object");
        Object o;
        o.name = Reader::str(Reader::req(n, "name", "an object"), "object name");
        names.add(rd, n["name"], "object");
        if (n["pose"]) o.initial = Reader::pose(n["pose"], "object pose");
        if (const auto sy = n["symmetry"]) {
          const double v = Reader::num(sy, "object symmetry");
          if (v < 1 || v > 64 || v != std::floor(v))
            fail(sy,
                 "expected a whole number from 1 to 64 for 'symmetry' (rotations about z "
                 "that leave the object the same)");
          o.symmetry = static_cast<int>(v);
        }
        rd.body_shapes(n, "an object", o.collision, o.visual);
        if (o.collision.empty()) fail(n, "object '" + o.name + "' has no collision shapes");
        const int idx = static_cast<int>(w.objects.size());
        w.objects.push_back(std::move(o));
        for (const char* k : {"grasps", "placements", "supports"})
          if (n[k] && !n[k].IsSequence())
            fail(n[k], std::string("expected a list for '") + k + "'");
        if (n["grasps"])
          for (const auto& g : n["grasps"]) grasps.push_back({g, idx});
        if (n["placements"])
          for (const auto& p : n["placements"]) placements.push_back({p, idx});
        if (n["supports"])
          for (const auto& s : n["supports"]) rd.item([&] { support(s, idx, w); });
      });
  if (const auto l = list("supports"))
    for (const auto& n : l) rd.item([&] { support(n, -1, w); });
  if (const auto l = list("zones"))
    for (const auto& n : l)
      rd.item([&] {
        Reader::keys(n, {"name", "frame", "region"}, "a zone");
        Zone z;
        z.name = Reader::str(Reader::req(n, "name", "a zone"), "zone name");
        if (w.zone_index(z.name) >= 0) fail(n["name"], "zone '" + z.name + "' is defined twice");
        if (n["frame"]) z.frame = Reader::pose(n["frame"], "zone frame");
        std::tie(z.min, z.max) =
            Reader::region(Reader::req(n, "region", "a zone"), "a zone region");
        w.zones.push_back(z);
      });
  if (w.support_index("floor") < 0) {
    Support floor;
    floor.name = "floor";
    floor.min = {-1e3, -1e3};
    floor.max = {1e3, 1e3};
    w.supports.push_back(floor);
  }
  for (const Pending& p : grasps)
    rd.item([&] {
      const YAML::Node& n = p.node;
      Reader::keys(n, {"name", "robot", "robots", "link", "pose", "family", "approach", "lift"},
                   "a grasp");
      Grasp g;
      g.name = Reader::str(Reader::req(n, "name", "a grasp"), "grasp name");
      g.object = p.object;
      if (n["pose"]) g.base = Reader::pose(n["pose"], "grasp pose");
      if (n["approach"]) g.approach = Reader::vec3(n["approach"], "grasp approach");
      if (const auto l = n["lift"]) {
        g.lift = Reader::num(l, "grasp lift");
        if (g.lift < 0 || g.lift > 10) fail(l, "expected a lift from 0 to 10 metres");
      }
      if (const auto f = n["family"]) {
        Reader::keys(f, {"type", "axis", "range"}, "a grasp family");
        const std::string t = Reader::str(Reader::req(f, "type", "a grasp family"), "family type");
        if (t == "rotation")
          g.kind = Grasp::Kind::Rotation;
        else if (t == "translation")
          g.kind = Grasp::Kind::Translation;
        else
          fail(f["type"], "unknown grasp family '" + t + "'; expected rotation or translation");
        if (f["axis"]) {
          g.axis = Reader::vec3(f["axis"], "family axis");
          if (g.axis.norm() < 1e-9) fail(f["axis"], "family axis is zero; expected a direction");
          g.axis.normalize();
        }
        auto [lo, hi] = Reader::range(Reader::req(f, "range", "a grasp family"), "family range");
        g.lower = lo;
        g.upper = hi;
      }
      std::vector<YAML::Node> robots;
      if (n["robot"] && n["robots"]) fail(n, "a grasp has either 'robot' or 'robots', not both");
      if (n["robot"])
        robots.push_back(n["robot"]);
      else if (const auto rs = Reader::req(n, "robots", "a grasp"); rs.IsSequence())
        for (const auto& r : rs) robots.push_back(r);
      else
        fail(rs, "expected a list of robot names for 'robots'");
      const YAML::Node ln = Reader::req(n, "link", "a grasp");
      for (const auto& rn : robots) {
        g.robot = w.robot_index(Reader::str(rn, "robot name"));
        if (g.robot < 0)
          fail(rn, "unknown robot '" + rn.Scalar() + "' in a grasp of '" +
                       w.objects[p.object].name + "'");
        g.link = w.robots[g.robot].link_index(Reader::str(ln, "link name"));
        if (g.link < 0) fail(ln, "robot '" + rn.Scalar() + "' has no link '" + ln.Scalar() + "'");
        w.grasps.push_back(g);
      }
    });
  for (const Pending& p : placements)
    rd.item([&] {
      const YAML::Node& n = p.node;
      Reader::keys(n, {"name", "support", "supports", "rest", "rotation"}, "a placement");
      Placement pl;
      pl.object = p.object;
      if (n["name"]) pl.name = Reader::str(n["name"], "placement name");
      if (n["rest"]) pl.rest = Reader::pose(n["rest"], "placement rest");
      if (const auto r = n["rotation"]) {
        const std::string s = Reader::str(r, "rotation");
        if (s != "free" && s != "fixed")
          fail(r, "unknown rotation '" + s + "'; expected free or fixed");
        pl.free_rotation = s == "free";
      }
      std::vector<YAML::Node> sups;
      if (n["support"] && n["supports"])
        fail(n, "a placement has either 'support' or 'supports', not both");
      if (n["support"])
        sups.push_back(n["support"]);
      else if (const auto ss = Reader::req(n, "supports", "a placement"); ss.IsSequence())
        for (const auto& s : ss) sups.push_back(s);
      else
        fail(ss, "expected a list of support names for 'supports'");
      for (const auto& sn : sups) {
        pl.support = w.support_index(Reader::str(sn, "support name"));
        if (pl.support < 0) fail(sn, "unknown support '" + sn.Scalar() + "'");
        if (w.supports[pl.support].object == p.object)
          fail(sn, "object '" + w.objects[p.object].name + "' cannot rest on its own support");
        if (pl.name.empty() || sups.size() > 1) pl.name = w.supports[pl.support].name;
        w.placements.push_back(pl);
      }
    });
  if (const auto l = list("allowed_collisions"))
    for (const auto& n : l)
      rd.item([&] {
        if (!n.IsSequence() || n.size() != 2) fail(n, "expected a pair [BODY, BODY]");
        w.allowed_collisions.emplace_back(body_ref(w, n[0]), body_ref(w, n[1]));
      });
  return w;
}

std::variant<std::string, Diagnostic> read_text(const std::string& path) {
  Diagnostic d;
  // Capped while reading too: /dev/zero or a pipe has no size to check up front.
  auto read = read_text_limited(path, kMaxYamlBytes, d);
  if (!read) {
    if (d.message == "is a directory, expected a file")
      d.message = "is a directory, expected a YAML file";
    return d;
  }
  d.file = path;
  std::string text = std::move(*read);
  if (const auto nul = text.find('\0'); nul != std::string::npos) {
    d.kind = Diagnostic::Kind::Syntax;
    const auto nl = text.rfind('\n', nul);
    d.line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + nul, '\n'));
    d.col = static_cast<int>(nl == std::string::npos ? nul + 1 : nul - nl);
    d.message = "binary data; expected a YAML text file";
    return d;
  }
  return text;
}

std::optional<YAML::Node> parse_yaml(Reader& rd, const std::string& text) {
  if (auto d = yaml_over_limits(text, rd.file())) {
    rd.errors.push_back(*d);
    return std::nullopt;
  }
  try {
    YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) {
      // An empty document has no mark: its error is at 1:1.
      rd.report(root.Mark().is_null() ? YAML::Mark() : root.Mark(),
                "expected a YAML map at the top level, got " + describe(root),
                Diagnostic::Kind::Syntax);
      return std::nullopt;
    }
    return root;
  } catch (const YAML::DeepRecursion& e) {
    rd.report(e.mark,
              "YAML nested deeper than " + std::to_string(e.depth() - 1) +
                  " levels (yaml-cpp's limit); expected flatter YAML",
              Diagnostic::Kind::Limit);
    return std::nullopt;
  } catch (const YAML::Exception& e) {
    rd.report(e.mark, "malformed YAML: " + e.msg, Diagnostic::Kind::Syntax);
    return std::nullopt;
  }
}

}  // namespace

std::variant<World, Diagnostics> parse_world(const std::string& text, const std::string& file,
                                             MeshCache& meshes) {
  Reader rd(file, meshes);
  auto root = parse_yaml(rd, text);
  if (!root) return rd.errors;
  World w = world_from(rd, *root);
  if (!rd.errors.empty()) return rd.errors;
  return w;
}

std::variant<World, Diagnostics> load_world(const std::string& path, MeshCache& meshes) {
  auto text = read_text(path);
  if (auto* d = std::get_if<Diagnostic>(&text)) return Diagnostics{*d};
  return parse_world(std::get<std::string>(text), path, meshes);
}

std::variant<Scenario, Diagnostics> load_scenario(const std::string& path, MeshCache& meshes) {
  if (fs::path(path).extension() == ".cfg") return load_omplapp(path, meshes);
  auto text = read_text(path);
  if (auto* d = std::get_if<Diagnostic>(&text)) return Diagnostics{*d};
  Reader rd(path, meshes);
  auto root = parse_yaml(rd, std::get<std::string>(text));
  if (!root) return rd.errors;
  Scenario sc;
  sc.file = path;
  if (!(*root)["world"] && ((*root)["static"] || (*root)["robots"] || (*root)["objects"])) {
    sc.world_file = path;
    sc.world = world_from(rd, *root);
    sc.name = sc.world.name.empty() ? fs::path(path).stem().string() : sc.world.name;
    if (!rd.errors.empty()) return rd.errors;
    return sc;
  }
  const YAML::Node& n = *root;
  rd.item([&] {
    Reader::keys(
        n, {"name", "world", "domain", "problem", "links", "planner", "camera", "description"},
        "a scenario");
  });
  rd.item([&] {
    sc.name = n["name"] ? Reader::str(n["name"], "scenario name")
                        : fs::path(path).parent_path().filename().string();
  });
  auto file_key = [&](const char* key, std::string& out, bool required) {
    rd.item([&] {
      const YAML::Node v = n[key];
      if (!v) {
        if (required)
          fail(n, std::string("scenario has no '") + key + "'; expected '" + key + ": FILE'");
        return;
      }
      out = rd.resolve(Reader::str(v, key));
      std::error_code ec;
      if (!fs::is_regular_file(out, ec))
        fail(v, std::string(key) + " file '" + v.Scalar() + "' not found (looked for " + out + ")",
             Diagnostic::Kind::Io);
    });
  };
  file_key("world", sc.world_file, true);
  file_key("domain", sc.domain_file, false);
  file_key("problem", sc.problem_file, false);
  file_key("links", sc.links_file, false);
  if (const auto p = n["planner"])
    rd.item([&] {
      Reader::keys(p, {"seed", "heuristic", "strategy"}, "planner defaults");
      if (p["seed"]) {
        // An integer read as one (a double would round seeds past 2^53).
        const YAML::Node sn = p["seed"];
        const std::string s = sn.IsScalar() ? sn.Scalar() : std::string();
        std::uint64_t v = 0;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (s.empty() || ec != std::errc() || end != s.data() + s.size())
          fail(sn, "seed must be a non-negative integer, got " + describe(sn) +
                       "; expected a whole number from 0 to 18446744073709551615");
        sc.planner.seed = v;
      }
      if (p["heuristic"]) {
        sc.planner.heuristic = Reader::str(p["heuristic"], "heuristic");
        if (sc.planner.heuristic != "hybrid" && sc.planner.heuristic != "symbolic" &&
            sc.planner.heuristic != "relaxed" && sc.planner.heuristic != "none")
          fail(p["heuristic"], "unknown heuristic '" + sc.planner.heuristic +
                                   "'; expected hybrid, symbolic, relaxed or none");
      }
      if (p["strategy"]) {
        sc.planner.strategy = Reader::str(p["strategy"], "strategy");
        if (sc.planner.strategy != "plan-guided" && sc.planner.strategy != "uniform")
          fail(p["strategy"],
               "unknown strategy '" + sc.planner.strategy + "'; expected plan-guided or uniform");
      }
    });
  if (const auto c = n["camera"])
    rd.item([&] {
      Reader::keys(c, {"eye", "target", "up", "fov"}, "the camera");
      if (c["eye"]) sc.camera.eye = Reader::vec3(c["eye"], "camera eye");
      if (c["target"]) sc.camera.target = Reader::vec3(c["target"], "camera target");
      if (c["up"]) sc.camera.up = Reader::vec3(c["up"], "camera up");
      if (c["fov"]) {
        sc.camera.fov_deg = Reader::num(c["fov"], "camera fov");
        if (sc.camera.fov_deg <= 1 || sc.camera.fov_deg >= 179)
          fail(c["fov"], "camera fov must lie in (1, 179) degrees");
      }
      if ((sc.camera.eye - sc.camera.target).norm() < 1e-9)
        fail(c, "camera eye and target coincide");
    });
  if (!sc.world_file.empty()) {
    auto w = load_world(sc.world_file, meshes);
    if (auto* errs = std::get_if<Diagnostics>(&w)) {
      for (auto& d : *errs) rd.errors.push_back(std::move(d));
    } else {
      sc.world = std::move(std::get<World>(w));
    }
  }
  if (!rd.errors.empty()) return rd.errors;
  return sc;
}

}  // namespace asymov::world
