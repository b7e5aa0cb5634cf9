#include "hybrid/model.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "common/text_limits.hpp"
#include "world/kinematics.hpp"

namespace asymov::hybrid {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

struct Bad {
  YAML::Mark mark;
  std::string message;
};
[[noreturn]] void fail(const YAML::Node& n, std::string msg) {
  throw Bad{n.Mark(), std::move(msg)};
}

std::string str(const YAML::Node& n, const char* what) {
  if (!n || !n.IsScalar()) fail(n, std::string("expected a name for ") + what);
  return n.Scalar();
}

/// The scalar `map[key]`; a missing key is an error located at the map.
std::string str_key(const YAML::Node& map, const char* key, const char* what) {
  const YAML::Node n = map[key];
  if (!n) fail(map, std::string("missing '") + key + "'; expected " + what);
  return str(n, what);
}

void keys(const YAML::Node& n, std::initializer_list<const char*> allowed, const char* what) {
  if (!n.IsMap()) fail(n, std::string("expected a map for ") + what);
  for (const auto& kv : n) {
    const std::string k = kv.first.Scalar();
    bool ok = false;
    for (const char* a : allowed) ok = ok || k == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(kv.first, "unknown key '" + k + "' in " + what + "; expected one of: " + list);
    }
  }
}

/// "(pred a b)" -> predicate and args, lower case.
bool parse_fact(const std::string& text, std::string& pred, std::vector<std::string>& args) {
  std::string t = lower(text);
  const auto a = t.find('('), b = t.rfind(')');
  if (a == std::string::npos || b == std::string::npos || b < a) return false;
  std::istringstream in(t.substr(a + 1, b - a - 1));
  std::string w;
  if (!(in >> pred)) return false;
  while (in >> w) args.push_back(w);
  return pred.find_first_of("()") == std::string::npos;
}

Diagnostic diag_at(const std::string& file, const YAML::Mark& m, std::string msg) {
  return Diagnostic::at(Diagnostic::Kind::Syntax, file, m.line + 1, m.column + 1, std::move(msg));
}

}  // namespace

std::variant<Links, Diagnostics> parse_links(const std::string& text, const std::string& file,
                                             const world::World& w) {
  Links L;
  L.file = file;
  Diagnostics errs;
  YAML::Node root;
  if (auto d = yaml_over_limits(text, file)) return Diagnostics{*d};
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return Diagnostics{
        diag_at(file, e.mark, "not valid YAML: " + e.msg + "; expected a links file")};
  }
  auto item = [&](auto&& f) {
    try {
      f();
    } catch (const Bad& b) {
      errs.push_back(diag_at(file, b.mark, b.message));
    } catch (const YAML::Exception& e) {
      errs.push_back(diag_at(file, e.mark, e.msg));
    }
  };
  if (root.IsNull()) return L;  // an empty links file: every name matches the world's
  item([&] {
    keys(root, {"bodies", "compositions", "positions", "facts", "goals"}, "a links file");
  });
  if (!errs.empty()) return errs;
  if (const YAML::Node b = root["bodies"]; b && !b.IsNull()) {
    item([&] {
      if (!b.IsMap()) fail(b, "expected a map PDDL-name: world robot or object for 'bodies'");
    });
    if (b.IsMap())
      for (const auto& kv : b)
        item([&] {
          Links::Body body;
          const std::string target = str(kv.second, "a world robot or object");
          body.robot = w.robot_index(target);
          body.object = w.object_index(target);
          body.line = kv.first.Mark().line + 1;
          body.col = kv.first.Mark().column + 1;
          if (body.robot < 0 && body.object < 0)
            fail(kv.second, "unknown world body '" + target + "'; expected a robot or object of " +
                                "the world");
          L.bodies[lower(kv.first.Scalar())] = body;
        });
  }
  if (const YAML::Node cs = root["compositions"]; cs && !cs.IsNull()) {
    item([&] {
      if (!cs.IsSequence()) fail(cs, "expected a list of compositions");
    });
    if (cs.IsSequence())
      for (const auto& c : cs)
        item([&] {
          keys(c, {"name", "robot", "object", "grasp", "t"}, "a composition");
          Links::Composition comp;
          comp.name = lower(str_key(c, "name", "the composed robot's PDDL name"));
          comp.line = c.Mark().line + 1;
          comp.col = c.Mark().column + 1;
          const std::string rn = str_key(c, "robot", "the composition's world robot");
          comp.robot = w.robot_index(rn);
          if (comp.robot < 0)
            fail(c["robot"], "unknown robot '" + rn + "'; expected a world robot");
          const std::string on = str_key(c, "object", "the composition's world object");
          comp.object = w.object_index(on);
          if (comp.object < 0)
            fail(c["object"], "unknown object '" + on + "'; expected a world object");
          const std::string gn = c["grasp"] ? str(c["grasp"], "a grasp name") : "";
          for (int g = 0; g < static_cast<int>(w.grasps.size()); ++g) {
            const world::Grasp& gr = w.grasps[g];
            if (gr.object == comp.object && gr.robot == comp.robot &&
                (gn.empty() || gr.name == gn)) {
              comp.grasp = g;
              break;
            }
          }
          if (comp.grasp < 0)
            fail(c["grasp"] ? c["grasp"] : c,
                 "object '" + on + "' has no grasp" + (gn.empty() ? "" : " '" + gn + "'") +
                     " by robot '" + rn + "'; expected a grasp of the world file");
          const world::Grasp& gr = w.grasps[comp.grasp];
          comp.t = 0.5 * (gr.lower + gr.upper);
          if (const YAML::Node t = c["t"]) {
            try {
              comp.t = t.as<double>();
            } catch (const YAML::Exception&) {
              fail(t, "expected a number for the grasp parameter 't'");
            }
            if (!(comp.t >= gr.lower - 1e-9 && comp.t <= gr.upper + 1e-9))
              fail(t, "grasp parameter out of the family's range [" + std::to_string(gr.lower) +
                          ", " + std::to_string(gr.upper) + "]");
          }
          for (const auto& o : L.compositions)
            if (o.name == comp.name)
              fail(c["name"], "composition '" + comp.name + "' is defined twice");
          L.compositions.push_back(comp);
        });
  }
  auto spec_map = [&](const char* section, std::map<std::string, PositionSpec>& into) {
    if (const YAML::Node ps = root[section]; ps && !ps.IsNull()) {
      item([&] {
        if (!ps.IsMap())
          fail(ps, std::string("expected a map name: meaning for '") + section + "'");
      });
      if (ps.IsMap())
        for (const auto& kv : ps)
          item([&] {
            const YAML::Node& v = kv.second;
            keys(v, {"supports", "support", "zone", "config", "absent"}, "a position's meaning");
            PositionSpec spec;
            spec.line = kv.first.Mark().line + 1;
            spec.col = kv.first.Mark().column + 1;
            int kinds = 0;
            if (const YAML::Node s = v["support"] ? v["support"] : v["supports"]) {
              ++kinds;
              spec.kind = PositionSpec::Kind::Supports;
              std::vector<YAML::Node> names;
              if (s.IsSequence())
                for (const auto& x : s) names.push_back(x);
              else
                names.push_back(s);
              for (const auto& x : names) {
                const std::string n = str(x, "a support name");
                const int id = w.support_index(n);
                if (id < 0) fail(x, "unknown support '" + n + "'; expected a support of the world");
                spec.supports.push_back(id);
              }
            }
            if (const YAML::Node z = v["zone"]) {
              ++kinds;
              spec.kind = PositionSpec::Kind::Zone;
              const std::string n = str(z, "a zone name");
              spec.zone = w.zone_index(n);
              if (spec.zone < 0) fail(z, "unknown zone '" + n + "'; expected a zone of the world");
            }
            if (const YAML::Node q = v["config"]) {
              ++kinds;
              spec.kind = PositionSpec::Kind::Config;
              if (!q.IsSequence()) fail(q, "expected a list of numbers for 'config'");
              for (const auto& x : q) {
                try {
                  spec.config.push_back(x.as<double>());
                } catch (const YAML::Exception&) {
                  fail(x, "expected a number in 'config'");
                }
                if (!std::isfinite(spec.config.back())) fail(x, "expected a finite number");
              }
            }
            if (kinds != 1)
              fail(v, "a position's meaning needs exactly one of 'supports', 'zone' or 'config'");
            into[lower(kv.first.Scalar())] = spec;
          });
    }
  };
  spec_map("positions", L.positions);
  spec_map("goals", L.goals);
  if (const YAML::Node fs = root["facts"]; fs && !fs.IsNull()) {
    item([&] {
      if (!fs.IsSequence()) fail(fs, "expected a list of fact effects for 'facts'");
    });
    if (fs.IsSequence())
      for (const auto& f : fs)
        item([&] {
          keys(f, {"fact", "object", "support", "absent"}, "a fact effect");
          Links::FactEffect fe;
          fe.line = f.Mark().line + 1;
          fe.col = f.Mark().column + 1;
          const std::string fact_text = str_key(f, "fact", "a fact such as \"(door-open)\"");
          if (!parse_fact(fact_text, fe.predicate, fe.args))
            fail(f["fact"], "malformed fact '" + fact_text + "'; expected \"(predicate arg ...)\"");
          const std::string on = str_key(f, "object", "the world object the fact moves");
          fe.object = w.object_index(on);
          if (fe.object < 0)
            fail(f["object"], "unknown object '" + on + "'; expected a world object");
          if (const YAML::Node a = f["absent"]) fe.absent = a.as<bool>();
          if (const YAML::Node s = f["support"]) {
            const std::string sn = str(s, "a support name");
            fe.support = w.support_index(sn);
            if (fe.support < 0) fail(s, "unknown support '" + sn + "'; expected a world support");
          }
          if (fe.absent == (fe.support >= 0))
            fail(f, "a fact effect needs exactly one of 'support: NAME' or 'absent: true'");
          L.facts.push_back(fe);
        });
  }
  if (!errs.empty()) return errs;
  return L;
}

std::variant<Links, Diagnostics> load_links(const std::string& path, const world::World& w) {
  Diagnostic d;
  auto text = read_text_limited(path, kMaxYamlBytes, d);  // README "Limits"
  if (!text) {
    if (d.kind == Diagnostic::Kind::Io)
      d.message = "cannot open the links file; expected a readable YAML file";
    return Diagnostics{d};
  }
  return parse_links(*text, path, w);
}

int Model::entity_of_robot(int robot) const {
  for (int i = 0; i < static_cast<int>(entities.size()); ++i)
    if (entities[i].kind == Entity::Kind::Robot && entities[i].robot == robot) return i;
  return -1;
}
int Model::entity_of_object(int object) const {
  for (int i = 0; i < static_cast<int>(entities.size()); ++i)
    if (entities[i].kind == Entity::Kind::Object && entities[i].object == object) return i;
  return -1;
}

namespace {

/// The special predicates, aliases folded: the canonical name and the argument order.
struct Special {
  std::string name;               ///< canonical
  std::vector<std::string> args;  ///< canonical order
};
bool special(const std::string& pred, const std::vector<std::string>& args, Special& out) {
  out.args = args;
  if (pred == "compose" || pred == "composed") {
    if (args.size() != 3) return false;
    out.name = "compose";
    if (pred == "composed") out.args = {args[1], args[2], args[0]};  // §4.2: (composed c r o)
    return true;
  }
  if (pred == "connection" || pred == "link") {
    out.name = "connection";
    return args.size() == 2;
  }
  if (pred == "belongs-to" || pred == "is-specific-pos" || pred == "path" || pred == "on") {
    out.name = pred;
    return true;
  }
  return false;
}

}  // namespace

std::variant<Model, Diagnostics> bind(const pddl::Domain& domain, const pddl::Problem& problem,
                                      const task::GroundTask& task, const world::World& w,
                                      Links links) {
  Model m;
  Diagnostics errs;
  const std::string& pfile = problem.file;
  // Errors about ground facts or operators point at the init atom they come from, or at the
  // problem's first line when there is none.
  auto err_at = [&](const pddl::Loc& loc, std::string msg) {
    const int line = loc.line > 0 ? loc.line : 1, col = loc.line > 0 ? loc.col : 1;
    errs.push_back(Diagnostic::at(Diagnostic::Kind::Syntax, pfile, line, col, std::move(msg)));
  };
  auto atom_loc = [&](const std::string& pred, const std::vector<std::string>& args) {
    for (const auto& a : problem.init)
      if (a.predicate == pred && a.args == args) return a.loc;
    for (const auto& a : problem.init)
      for (const auto& x : a.args)
        if (!args.empty() && x == args[0]) return a.loc;
    return pddl::Loc{};
  };
  auto links_err = [&](int line, int col, std::string msg) {
    errs.push_back(Diagnostic::at(Diagnostic::Kind::Syntax, links.file, line, col, std::move(msg)));
  };
  std::map<std::string, int> entity_ix, position_ix;
  auto entity = [&](const std::string& name, const pddl::Loc& loc) -> int {
    if (auto it = entity_ix.find(name); it != entity_ix.end()) return it->second;
    Entity e;
    e.name = name;
    bool found = false;
    for (int c = 0; c < static_cast<int>(links.compositions.size()); ++c)
      if (links.compositions[c].name == name) {
        e.kind = Entity::Kind::Composite;
        e.robot = links.compositions[c].robot;
        e.object = links.compositions[c].object;
        Composite comp;
        comp.name = name;
        comp.robot = e.robot;
        comp.object = e.object;
        comp.grasp = links.compositions[c].grasp;
        comp.t = links.compositions[c].t;
        comp.composition.robot = e.robot;
        comp.composition.grasp(w, comp.grasp, comp.t);
        comp.entity = static_cast<int>(m.entities.size());
        e.composite = static_cast<int>(m.composites.size());
        m.composites.push_back(comp);
        found = true;
        break;
      }
    if (!found) {
      int robot = -1, object = -1;
      if (auto it = links.bodies.find(name); it != links.bodies.end()) {
        robot = it->second.robot;
        object = it->second.object;
      } else {
        robot = w.robot_index(name);
        object = w.object_index(name);
      }
      if (robot >= 0) {
        e.kind = Entity::Kind::Robot;
        e.robot = robot;
      } else if (object >= 0) {
        e.kind = Entity::Kind::Object;
        e.object = object;
      } else {
        err_at(loc, "'" + name + "' is neither a world robot or object nor a composition of " +
                        (links.file.empty() ? std::string("the links file") : links.file) +
                        "; expected a 'bodies' or 'compositions' entry for it");
        return -1;
      }
    }
    const int id = static_cast<int>(m.entities.size());
    m.entities.push_back(e);
    entity_ix[name] = id;
    return id;
  };
  std::set<std::string> position_objects;
  for (const auto& o : problem.objects) position_objects.insert(o.name);
  for (const auto& c : domain.constants) position_objects.insert(c.name);
  auto position = [&](const std::string& name) -> int {
    if (auto it = position_ix.find(name); it != position_ix.end()) return it->second;
    Position p;
    p.name = name;
    const int id = static_cast<int>(m.positions.size());
    m.positions.push_back(p);
    position_ix[name] = id;
    return id;
  };

  // 1. Static special facts of the problem.
  std::set<std::pair<int, int>> paths, connections;
  struct ComposeFact {
    int r, o, c;
  };
  std::vector<ComposeFact> composes;
  std::map<int, pddl::Loc> belongs_loc;
  for (const auto& a : problem.init) {
    Special sp;
    if (!special(a.predicate, a.args, sp)) continue;
    const auto& g = sp.args;
    if (sp.name == "compose") {
      const int r = entity(g[0], a.loc), o = entity(g[1], a.loc), c = entity(g[2], a.loc);
      if (r < 0 || o < 0 || c < 0) continue;
      const Entity &er = m.entities[r], &eo = m.entities[o], &ec = m.entities[c];
      if (ec.kind != Entity::Kind::Composite || er.kind != Entity::Kind::Robot ||
          eo.kind != Entity::Kind::Object || ec.robot != er.robot || ec.object != eo.object) {
        err_at(a.loc, "(compose " + g[0] + " " + g[1] + " " + g[2] +
                          ") does not match the links: expected a composition of robot '" + g[0] +
                          "' and object '" + g[1] + "' named '" + g[2] + "'");
        continue;
      }
      Composite& comp = m.composites[ec.composite];
      comp.robot_entity = r;
      comp.object_entity = o;
      composes.push_back({r, o, c});
    } else if (sp.name == "belongs-to") {
      if (g.size() != 3) continue;
      const int e = entity(g[1], a.loc);
      if (e < 0) continue;
      const int p = position(g[0]);
      Position& pos = m.positions[p];
      std::string t = g[2];
      if (t == "transit")
        pos.road = RoadType::Transit;
      else if (t == "transfer")
        pos.road = RoadType::Transfer;
      else if (t == "grasp-placement" || t == "grasp" || t == "grasp-placement-road")
        pos.road = RoadType::GraspPlacement;
      else {
        err_at(a.loc,
               "unknown road type '" + t + "'; expected transit, transfer or grasp-placement");
        continue;
      }
      if (pos.entity >= 0 && pos.entity != e) {
        err_at(a.loc, "position '" + g[0] + "' belongs to two robots ('" +
                          m.entities[pos.entity].name + "' and '" + g[1] +
                          "'); expected one (belongs-to) per position");
        continue;
      }
      if (m.entities[e].kind != Entity::Kind::Composite && pos.road != RoadType::Transit &&
          m.entities[e].kind == Entity::Kind::Robot) {
        err_at(a.loc, "a robot alone has only a transit roadmap; '" + t +
                          "' positions belong to composed robots");
        continue;
      }
      pos.entity = e;
      belongs_loc[p] = a.loc;
    } else if (sp.name == "is-specific-pos") {
      if (g.size() != 2) continue;
      const int p = position(g[0]);
      m.positions[p].specific = g[1];
      belongs_loc.emplace(p, a.loc);
    } else if (sp.name == "path" || sp.name == "connection") {
      if (g.size() != 2) continue;
      const int p1 = position(g[0]), p2 = position(g[1]);
      (sp.name == "path" ? paths : connections).insert({p1, p2});
    }
  }
  // 2. Meanings of specific positions.
  for (auto& [name, spec] : links.positions) {
    auto it = position_ix.find(name);
    if (it == position_ix.end()) {
      links_err(spec.line, spec.col,
                "position '" + name +
                    "' is not a position of the problem; expected a name "
                    "used in its (belongs-to ...) facts");
      continue;
    }
    Position& p = m.positions[it->second];
    switch (spec.kind) {
      case PositionSpec::Kind::Supports:
        p.spec = Position::Spec::Supports;
        p.supports = spec.supports;
        break;
      case PositionSpec::Kind::Zone:
        p.spec = Position::Spec::Zone;
        p.zone = spec.zone;
        break;
      case PositionSpec::Kind::Config:
        p.spec = Position::Spec::Config;
        p.config = spec.config;
        break;
      case PositionSpec::Kind::Absent:
        break;
    }
  }
  for (int i = 0; i < static_cast<int>(m.positions.size()); ++i) {
    Position& p = m.positions[i];
    const pddl::Loc loc = belongs_loc.count(i) ? belongs_loc[i] : pddl::Loc{};
    if (p.entity < 0) {
      err_at(loc, "position '" + p.name + "' has no (belongs-to " + p.name +
                      " ?robot ?road-type) fact; expected one");
      continue;
    }
    if (p.specific == "init") {
      if (p.spec != Position::Spec::Any)
        err_at(loc, "position '" + p.name +
                        "' is the init position and also has a meaning in the links file; "
                        "expected one of them");
      p.spec = Position::Spec::Init;
    } else if (!p.specific.empty() && p.spec == Position::Spec::Any) {
      err_at(loc, "position '" + p.name + "' is specific (" + p.specific +
                      ") but the links file gives it no geometric meaning; expected a "
                      "'positions: " +
                      p.name + ": {supports|zone|config: ...}' entry");
    }
    const Entity& e = m.entities[p.entity];
    if (p.spec == Position::Spec::Zone && e.kind == Entity::Kind::Object)
      err_at(loc, "position '" + p.name + "' of object '" + e.name +
                      "' has a zone; expected supports for an object's position");
    if (p.spec == Position::Spec::Config) {
      const std::string why = world::check_bounds(w.robots.at(e.robot), p.config);
      if (e.kind == Entity::Kind::Object || !why.empty())
        err_at(loc, "position '" + p.name + "': the links' configuration is not one of '" + e.name +
                        "': " + (why.empty() ? "objects have no configuration" : why));
    }
  }
  // Grasp links: a robot transit position connected to a grasp∩placement position of one of
  // its compositions; a grasp∩placement position connected to its object's positions.
  for (const auto& [a, b] : connections) {
    for (auto [x, y] : {std::pair{a, b}, std::pair{b, a}}) {
      Position &px = m.positions[x], &py = m.positions[y];
      if (px.entity < 0 || py.entity < 0) continue;
      const Entity &ex = m.entities[px.entity], &ey = m.entities[py.entity];
      if (py.road != RoadType::GraspPlacement || ey.kind != Entity::Kind::Composite) continue;
      const bool robot_part = ex.kind == Entity::Kind::Robot && ex.robot == ey.robot;
      const bool object_part = ex.kind == Entity::Kind::Object && ex.object == ey.object;
      if (robot_part &&
          std::find(px.grasp_links.begin(), px.grasp_links.end(), y) == px.grasp_links.end())
        px.grasp_links.push_back(y);
      if (object_part &&
          std::find(py.grasp_links.begin(), py.grasp_links.end(), x) == py.grasp_links.end())
        py.grasp_links.push_back(x);
    }
  }
  for (auto& p : m.positions) std::sort(p.grasp_links.begin(), p.grasp_links.end());

  // 3. Ground facts: `on` facts and facts with geometric effects.
  m.on_of.assign(task.facts.size(), {-1, -1});
  std::vector<char> mismatched(task.facts.size(), 0);
  for (int f = 0; f < static_cast<int>(task.facts.size()); ++f) {
    std::string pred;
    std::vector<std::string> args;
    if (!parse_fact(task.facts[f], pred, args)) continue;
    if (pred == "on" && args.size() == 2) {
      auto e = entity_ix.find(args[0]);
      auto p = position_ix.find(args[1]);
      if (e == entity_ix.end()) {
        err_at(atom_loc(pred, args),
               "'" + args[0] + "' in (on " + args[0] + " " + args[1] +
                   ") is no robot the problem's compose/belongs-to facts define");
        continue;
      }
      if (p == position_ix.end()) {
        err_at(atom_loc(pred, args), "'" + args[1] + "' in (on " + args[0] + " " + args[1] +
                                         ") has no (belongs-to ...) fact; expected a position");
        continue;
      }
      if (m.positions[p->second].entity != e->second) {
        mismatched[f] = 1;  // a type-correct but meaningless binding
        continue;
      }
      m.on_of[f] = {e->second, p->second};
    }
    for (const auto& fe : links.facts)
      if (fe.predicate == pred && fe.args == args)
        m.fact_effects.push_back({f, fe.object, fe.support, fe.absent});
  }
  for (const auto& fe : links.facts) {
    bool declared = false;
    for (const auto& p : domain.predicates) declared = declared || p.name == fe.predicate;
    if (!declared)
      links_err(fe.line, fe.col,
                "fact effect on '" + fe.predicate +
                    "', which the domain does not declare; expected a predicate "
                    "of the domain");
  }
  // Entities that must start somewhere: every robot and object of the problem.
  std::vector<int> starts(m.entities.size(), 0);
  for (int f : task.init)
    if (m.on_of[f].first >= 0) ++starts[m.on_of[f].first];
  for (int e = 0; e < static_cast<int>(m.entities.size()); ++e) {
    if (starts[e] > 1)
      err_at(atom_loc("on", {m.entities[e].name}),
             "'" + m.entities[e].name +
                 "' is on two positions in the initial state; "
                 "expected one (on ...) fact per robot");
    if (m.entities[e].kind != Entity::Kind::Composite && starts[e] == 0)
      err_at(atom_loc("on", {m.entities[e].name}),
             "'" + m.entities[e].name + "' has no initial (on " + m.entities[e].name +
                 " ?p) fact; expected one");
  }
  for (int o = 0; o < static_cast<int>(w.objects.size()); ++o)
    if (m.entity_of_object(o) < 0) m.unbound_objects.push_back(o);

  // 4. Operators.
  auto is_path = [&](int a, int b) { return paths.count({a, b}) > 0; };
  auto is_conn = [&](int a, int b) { return connections.count({a, b}) > 0; };
  m.ops.resize(task.ops.size());
  for (int i = 0; i < static_cast<int>(task.ops.size()); ++i) {
    const task::Operator& op = task.ops[i];
    OpGeom& g = m.ops[i];
    std::vector<std::pair<int, int>> del, add;
    bool meaningless = false;
    for (const std::vector<int>* fs : {&op.pre, &op.add, &op.del})
      for (int f : *fs) meaningless = meaningless || mismatched[f];
    if (meaningless) {
      g.kind = OpGeom::Kind::Impossible;
      continue;
    }
    for (int f : op.del)
      if (m.on_of[f].first >= 0) del.push_back(m.on_of[f]);
    for (int f : op.add)
      if (m.on_of[f].first >= 0) add.push_back(m.on_of[f]);
    for (const auto& fg : m.fact_effects)
      if (std::count(op.add.begin(), op.add.end(), fg.fact) ||
          std::count(op.del.begin(), op.del.end(), fg.fact))
        g.fact_changes.push_back(fg.fact);
    if (!op.cond.empty())
      for (const auto& ce : op.cond)
        for (int f : ce.add)
          if (m.on_of[f].first >= 0)
            err_at({},
                   "operator " + op.name +
                       " changes (on ...) under a condition; expected unconditional on-effects");
    if (del.empty() && add.empty()) continue;  // symbolic
    auto bad = [&](const std::string& why) {
      err_at({}, "operator " + op.name + ": " + why +
                     "; expected a motion ((path p1 p2)), a switch ((connection p1 p2)), a "
                     "composition or a decomposition (compose)");
    };
    if (del.size() == 1 && add.size() == 1 && del[0].first == add[0].first) {
      g.entity = del[0].first;
      g.from = del[0].second;
      g.to = add[0].second;
      if (is_path(g.from, g.to))
        g.kind = OpGeom::Kind::Motion;
      else if (is_conn(g.from, g.to))
        g.kind = OpGeom::Kind::Switch;
      else
        bad("moves '" + m.entities[g.entity].name + "' from " + m.positions[g.from].name + " to " +
            m.positions[g.to].name + " with neither (path ...) nor (connection ...) between them");
      continue;
    }
    auto composite_of = [&](int r, int o, int c) {
      for (const auto& cf : composes)
        if (cf.r == r && cf.o == o && cf.c == c) return m.entities[c].composite;
      return -1;
    };
    if (del.size() == 2 && add.size() == 1) {
      for (int k = 0; k < 2; ++k) {
        const int c = composite_of(del[k].first, del[1 - k].first, add[0].first);
        if (c >= 0) {
          g.kind = OpGeom::Kind::Compose;
          g.composite = c;
          g.robot_pos = del[k].second;
          g.object_pos = del[1 - k].second;
          g.comp_pos = add[0].second;
        }
      }
      if (g.kind != OpGeom::Kind::Compose) bad("takes two robots into one without a (compose ...)");
      continue;
    }
    if (del.size() == 1 && add.size() == 2) {
      for (int k = 0; k < 2; ++k) {
        const int c = composite_of(add[k].first, add[1 - k].first, del[0].first);
        if (c >= 0) {
          g.kind = OpGeom::Kind::Decompose;
          g.composite = c;
          g.robot_pos = add[k].second;
          g.object_pos = add[1 - k].second;
          g.comp_pos = del[0].second;
        }
      }
      if (g.kind != OpGeom::Kind::Decompose) bad("splits a robot in two without a (compose ...)");
      continue;
    }
    bad("changes " + std::to_string(del.size()) + " and adds " + std::to_string(add.size()) +
        " (on ...) facts");
  }
  if (!errs.empty()) return errs;
  m.links = std::move(links);
  return m;
}

}  // namespace asymov::hybrid
