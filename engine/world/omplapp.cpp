#include "world/omplapp.hpp"

#include "common/text_limits.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace asymov::world {

namespace fs = std::filesystem;

namespace {

Diagnostic diag(const std::string& file, int line, int col, std::string msg,
                Diagnostic::Kind k = Diagnostic::Kind::Syntax) {
  return Diagnostic::at(k, file, line, col, std::move(msg));
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

bool parse_double(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  // Finite and within +-1e6 (the world loaders' documented limit on numbers).
  return end == s.c_str() + s.size() && std::isfinite(out) && std::abs(out) <= 1e6;
}

struct Entry {
  std::string value;
  int line, col;
};

const std::set<std::string>& problem_keys() {
  static const std::set<std::string> k = [] {
    std::set<std::string> s{"name", "robot", "world", "objective", "objective.threshold"};
    for (const char* p : {"start", "goal"})
      for (const char* c : {".x", ".y", ".z", ".theta", ".axis.x", ".axis.y", ".axis.z"})
        s.insert(std::string(p) + c);
    for (const char* p : {"volume.min", "volume.max"})
      for (const char* c : {".x", ".y", ".z"}) s.insert(std::string(p) + c);
    return s;
  }();
  return k;
}

}  // namespace

std::variant<Scenario, Diagnostics> load_omplapp(const std::string& cfg, MeshCache& meshes) {
  Diagnostic d;
  auto text = read_text_limited(cfg, kMaxCfgBytes, d);
  if (!text) {
    if (d.message == "is a directory, expected a file")
      d.message = "is a directory, expected a .cfg file";
    return Diagnostics{d};
  }
  return parse_omplapp(*text, cfg, meshes);
}

std::variant<Scenario, Diagnostics> parse_omplapp(const std::string& text, const std::string& cfg,
                                                  MeshCache& meshes) {
  Diagnostics errs;
  std::istringstream in(text);
  std::map<std::string, Entry> problem;
  std::string line, section;
  bool saw_problem = false;
  int problem_line = 0;
  for (int ln = 1; std::getline(in, line); ++ln) {
    if (line.find('\0') != std::string::npos) {
      errs.push_back(diag(cfg, ln, 1, "binary data; expected an INI text file"));
      break;
    }
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#' || t[0] == ';') continue;
    const int col = static_cast<int>(line.find_first_not_of(" \t")) + 1;
    if (t[0] == '[') {
      if (t.back() != ']') {
        errs.push_back(diag(cfg, ln, col, "unterminated section header; expected '[name]'"));
        continue;
      }
      section = trim(t.substr(1, t.size() - 2));
      if (section == "problem") {
        if (saw_problem) errs.push_back(diag(cfg, ln, col, "section [problem] appears twice"));
        saw_problem = true;
        problem_line = ln;
      }
      continue;
    }
    if (section != "problem") continue;  // other sections: whatever OMPL.app accepts
    const auto eq = t.find('=');
    if (eq == std::string::npos) {
      errs.push_back(diag(cfg, ln, col, "expected 'key = value' in [problem]"));
      continue;
    }
    const std::string key = trim(t.substr(0, eq));
    std::string value = trim(t.substr(eq + 1));
    if (const auto hash = value.find('#'); hash != std::string::npos)
      value = trim(value.substr(0, hash));
    if (!problem_keys().count(key)) {
      errs.push_back(diag(cfg, ln, col,
                          "unknown key '" + key +
                              "' in [problem]; expected name, robot, world, start.*, goal.*, "
                              "volume.min.*, volume.max.*"));
      continue;
    }
    if (problem.count(key)) {
      errs.push_back(diag(cfg, ln, col,
                          "key '" + key + "' repeated in [problem] (first at line " +
                              std::to_string(problem[key].line) + ")"));
      continue;
    }
    problem[key] = {value, ln, static_cast<int>(line.find('=')) + 2};
  }
  if (!saw_problem && errs.empty())
    errs.push_back(diag(cfg, 1, 1, "no [problem] section; expected an OMPL.app problem file"));
  if (!errs.empty()) return errs;

  auto need = [&](const std::string& key) -> const Entry* {
    auto it = problem.find(key);
    if (it == problem.end()) {
      errs.push_back(diag(cfg, problem_line, 1,
                          "[problem] has no '" + key + "'; expected '" + key + " = ...'"));
      return nullptr;
    }
    return &it->second;
  };
  auto number = [&](const std::string& key) {
    double v = 0;
    if (const Entry* e = need(key); e && !parse_double(e->value, v))
      errs.push_back(diag(
          cfg, e->line, e->col,
          "'" + key + "' = '" + e->value + "' is not a finite number within +-1e6 (the limit)"));
    return v;
  };
  auto state = [&](const std::string& p) {
    const double x = number(p + ".x"), y = number(p + ".y"), z = number(p + ".z"),
                 th = number(p + ".theta");
    Eigen::Vector3d axis(number(p + ".axis.x"), number(p + ".axis.y"), number(p + ".axis.z"));
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    if (axis.norm() > 1e-12)
      q = Eigen::Quaterniond(Eigen::AngleAxisd(th, axis.normalized()));
    else if (th != 0 && problem.count(p + ".axis.x"))
      errs.push_back(diag(cfg, problem[p + ".axis.x"].line, 1,
                          p + ".axis is zero but " + p + ".theta is not"));
    return std::vector<double>{x, y, z, q.x(), q.y(), q.z(), q.w()};
  };
  Scenario sc;
  sc.file = cfg;
  sc.world_file = cfg;
  if (problem.count("name"))
    sc.name = problem["name"].value;
  else
    sc.name = fs::path(cfg).stem().string();
  sc.start = state("start");
  sc.goal = state("goal");
  Eigen::Vector3d lo, hi;
  for (int i = 0; i < 3; ++i) {
    const std::string c(1, "xyz"[i]);
    lo[i] = number("volume.min." + c);
    hi[i] = number("volume.max." + c);
    if (lo[i] > hi[i] && problem.count("volume.min." + c))
      errs.push_back(diag(cfg, problem["volume.min." + c].line, 1,
                          "volume.min." + c + " exceeds volume.max." + c));
  }
  const fs::path dir = fs::path(cfg).parent_path();
  auto mesh = [&](const char* key) -> std::shared_ptr<const TriMesh> {
    const Entry* e = need(key);
    if (!e) return nullptr;
    const std::string p = (dir / e->value).lexically_normal().string();
    auto r = meshes.get(p);
    if (auto* d = std::get_if<Diagnostic>(&r)) {
      errs.push_back(diag(cfg, e->line, e->col,
                          std::string(key) + " mesh '" + e->value + "': " + d->str(), d->kind));
      return nullptr;
    }
    return std::get<std::shared_ptr<const TriMesh>>(r);
  };
  auto robot_mesh = mesh("robot");
  auto env_mesh = mesh("world");
  if (robot_mesh && env_mesh)
    if (auto over = world_triangles_over(robot_mesh->triangles.size() + env_mesh->triangles.size(),
                                         meshes.limits())) {
      const Entry* e = need("world");
      errs.push_back(diag(cfg, e->line, e->col, *over, Diagnostic::Kind::Limit));
    }
  if (!errs.empty()) return errs;

  // The OMPL.app convention: the robot is re-centred on the mean of its vertices.
  auto centred = std::make_shared<TriMesh>(*robot_mesh);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : centred->vertices) mean += v;
  mean /= static_cast<double>(centred->vertices.size());
  for (auto& v : centred->vertices) v -= mean;

  World& w = sc.world;
  w.name = sc.name;
  StaticBody env;
  env.name = "environment";
  env.collision.push_back({Mesh{env_mesh, {1, 1, 1}}, Pose::Identity(), {0.75f, 0.75f, 0.8f, 1}});
  w.statics.push_back(env);
  Robot r;
  r.name = "robot";
  r.base = BaseType::Free;
  r.position_min = lo;
  r.position_max = hi;
  Link l;
  l.name = "body";
  l.collision.push_back({Mesh{centred, {1, 1, 1}}, Pose::Identity(), {0.9f, 0.5f, 0.2f, 1}});
  r.links.push_back(l);
  r.initial = sc.start;
  w.robots.push_back(r);
  return sc;
}

std::variant<std::vector<std::vector<double>>, Diagnostics> load_omplapp_path(
    const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec))
    return Diagnostics{
        diag(path, 0, 0, "is a directory, expected a path file", Diagnostic::Kind::Io)};
  Diagnostic rd;
  auto text = read_text_limited(path, kMaxCfgBytes, rd);
  if (!text) return Diagnostics{rd};
  std::istringstream in(*text);
  std::vector<std::vector<double>> states;
  Diagnostics errs;
  std::string line;
  for (int ln = 1; std::getline(in, line); ++ln) {
    if (line.find('\0') != std::string::npos) {
      errs.push_back(diag(path, ln, 1, "binary data; expected a text path file"));
      break;
    }
    if (trim(line).empty()) continue;
    std::vector<double> s;
    std::size_t pos = 0;
    bool bad = false;
    while (true) {
      pos = line.find_first_not_of(" \t\r", pos);
      if (pos == std::string::npos) break;
      const auto end = line.find_first_of(" \t\r", pos);
      const std::string tok =
          line.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
      double v;
      if (!parse_double(tok, v)) {
        errs.push_back(diag(path, ln, static_cast<int>(pos) + 1,
                            "'" + tok + "' is not a finite number within +-1e6 (the limit)"));
        bad = true;
        break;
      }
      s.push_back(v);
      if (end == std::string::npos) break;
      pos = end;
    }
    if (bad) continue;
    if (s.size() != 7) {
      errs.push_back(diag(
          path, ln, 1, "expected 7 numbers 'x y z qx qy qz qw', got " + std::to_string(s.size())));
      continue;
    }
    const double n = std::sqrt(s[3] * s[3] + s[4] * s[4] + s[5] * s[5] + s[6] * s[6]);
    if (std::abs(n - 1) > 1e-3) {
      errs.push_back(diag(path, ln, 1,
                          "quaternion has length " + std::to_string(n) + "; expected unit length"));
      continue;
    }
    for (int i = 3; i < 7; ++i) s[i] /= n;
    states.push_back(std::move(s));
  }
  if (errs.empty() && states.empty()) errs.push_back(diag(path, 1, 1, "path file has no states"));
  if (!errs.empty()) return errs;
  return states;
}

}  // namespace asymov::world
