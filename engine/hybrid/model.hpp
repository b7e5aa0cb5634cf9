// The link between symbolic and geometric (seed §3, DESIGN.md "Inputs"): the links file and
// the binding of a ground PDDL task to a world.
//
// The links file (YAML, assets/README.md "Links files") says
// * `bodies`: which world robot or object each PDDL robot / obj stands for (a PDDL object named
//   like a world robot or object needs no entry);
// * `compositions`: each composed robot — robot + object + grasp (and the grasp family's
//   parameter) — matching the problem's `(compose ?r ?o ?c)` facts;
// * `positions`: the geometric meaning of specific positions other than `init` — supports an
//   object must rest on, a zone a robot's base must stand in, or an exact configuration;
// * `facts`: the geometric effect of purely symbolic facts — while `(door-open)` holds, the
//   door object rests on support `door-open` (or is absent); otherwise at its initial pose.
//
// The special predicates are §3's: compose, belongs-to, is-specific-pos, path, connection, on.
// §4.2 writes three of them differently; they are accepted as aliases: `(link ?p1 ?p2)` for
// connection, `(composed ?c ?r ?o)` for compose (the composed robot first) and the road type
// `grasp` for grasp-placement.
//
// bind() gives every ground operator its geometric meaning from the `on` facts it deletes and
// adds and the static special facts of the problem — never from its name:
// * one `on` moved from p1 to p2 with (path p1 p2): a motion in the entity's roadmap;
// * with (connection p1 p2) and the same entity: a switch of roadmap at one configuration;
// * `on` of ?r and ?o deleted, `on` of ?c added, (compose ?r ?o ?c): a composition (pick);
// * `on` of ?c deleted, `on` of ?r and ?o added: a decomposition (place);
// * no `on` change: a symbolic action, with the geometric effects of the facts it changes;
// * an operator whose `on` facts pair a robot with a position of another (typing cannot rule
//   such bindings out) has no geometric meaning and is never applicable (Impossible).
#pragma once

#include <map>
#include <string>
#include <variant>
#include <vector>

#include "common/diagnostic.hpp"
#include "pddl/ast.hpp"
#include "roadmap/roadmap.hpp"
#include "task/ground_task.hpp"
#include "world/composition.hpp"
#include "world/world.hpp"

namespace asymov::hybrid {

using Diagnostics = std::vector<Diagnostic>;
using roadmap::RoadType;

/// Geometric meaning of one position, from the links file.
struct PositionSpec {
  enum class Kind { Supports, Zone, Config, Absent };
  Kind kind = Kind::Supports;
  std::vector<int> supports;  ///< Supports: world support indices
  int zone = -1;              ///< Zone: world zone index
  world::Config config;       ///< Config
  int line = 0, col = 0;
};

struct Links {
  std::string file;
  struct Body {
    int robot = -1, object = -1;
    int line = 0, col = 0;
  };
  std::map<std::string, Body> bodies;  ///< PDDL name (lower case) -> world body
  struct Composition {
    std::string name;  ///< PDDL name (lower case)
    int robot = -1, object = -1, grasp = -1;
    double t = 0;  ///< grasp family parameter
    int line = 0, col = 0;
  };
  std::vector<Composition> compositions;
  std::map<std::string, PositionSpec> positions;  ///< PDDL position name -> meaning
  struct FactEffect {
    std::string predicate;  ///< lower case
    std::vector<std::string> args;
    int object = -1;
    int support = -1;  ///< rests there while the fact holds; -1 with absent
    bool absent = false;
    int line = 0, col = 0;
  };
  std::vector<FactEffect> facts;
  /// The meta-description of a basic problem (`asymov gen-pddl`): where each world body must
  /// end, keyed by world name (objects: supports; robots: a zone or a configuration).
  std::map<std::string, PositionSpec> goals;
};

/// Reads a links file against its world; every error is located (file:line:col).
std::variant<Links, Diagnostics> load_links(const std::string& path, const world::World& w);
std::variant<Links, Diagnostics> parse_links(const std::string& text, const std::string& file,
                                             const world::World& w);

/// `asymov gen-pddl` (seed §3, §6): the PDDL domain and problem of a *basic* problem — only
/// geometric constraints, goto / pick / place over the special predicates — and the links that
/// tie them to the world, generated from the world and the links' `goals`. Every robot and
/// every object some robot can grasp takes part; each (robot, object) grasp pair is a
/// composition. Positions: for a robot its init, a free transit position and, per object and
/// object position, the transit configurations that grasp it there; for an object its init,
/// its goal (if any) and "placed" (any stable placement); for a composition one grasp∩placement
/// position per object position and a transfer position.
struct GeneratedPddl {
  std::string domain, problem, links;
};
std::variant<GeneratedPddl, Diagnostics> generate_basic(const world::World& w, const Links& meta,
                                                        const std::string& name);

/// A PDDL robot / obj: a world robot, a world object, or a composed robot.
struct Entity {
  enum class Kind { Robot, Object, Composite };
  std::string name;
  Kind kind = Kind::Robot;
  int robot = -1;      ///< world robot (Robot, Composite)
  int object = -1;     ///< world object (Object, Composite)
  int composite = -1;  ///< Composite: index into Model::composites
};

struct Composite {
  std::string name;
  int entity = -1;
  int robot_entity = -1, object_entity = -1;
  int robot = -1, object = -1, grasp = -1;
  double t = 0;
  world::Composition composition;
};

struct Position {
  std::string name;
  int entity = -1;  ///< from (belongs-to ?p ?r ?type)
  RoadType road = RoadType::Transit;
  std::string specific;  ///< the is-specific-pos type ("init", "goal", "key-position", ...), or ""
  enum class Spec { Any, Init, Supports, Zone, Config };
  Spec spec = Spec::Any;
  std::vector<int> supports;
  int zone = -1;
  world::Config config;
  /// Robot transit positions: the grasp∩placement positions they connect to (their nodes are
  /// the robot part of those). Grasp∩placement positions: the object positions they connect
  /// to (where the carried object rests).
  std::vector<int> grasp_links;
};

struct OpGeom {
  enum class Kind { Symbolic, Motion, Switch, Compose, Decompose, Impossible };
  Kind kind = Kind::Symbolic;
  int entity = -1;         ///< Motion / Switch: who moves
  int from = -1, to = -1;  ///< Motion / Switch: positions
  int composite = -1;      ///< Compose / Decompose
  int robot_pos = -1, object_pos = -1, comp_pos = -1;
  std::vector<int> fact_changes;  ///< ground facts with geometric effects it adds or deletes
};

struct FactGeom {
  int fact = -1;  ///< ground fact id
  int object = -1;
  int support = -1;
  bool absent = false;
};

struct Model {
  Links links;
  std::vector<Entity> entities;
  std::vector<Composite> composites;
  std::vector<Position> positions;
  std::vector<OpGeom> ops;                 ///< per ground operator
  std::vector<std::pair<int, int>> on_of;  ///< per ground fact: (entity, position) or (-1, -1)
  std::vector<FactGeom> fact_effects;
  /// World objects no PDDL object stands for (obstacles that never move but by fact effects).
  std::vector<int> unbound_objects;

  int entity_of_robot(int robot) const;
  int entity_of_object(int object) const;
};

/// Binds a ground task to a world through the links: checks that every special predicate of
/// the problem refers to something the links (or the world, by name) define; errors are located
/// in the problem or the links file.
std::variant<Model, Diagnostics> bind(const pddl::Domain& domain, const pddl::Problem& problem,
                                      const task::GroundTask& task, const world::World& w,
                                      Links links);

}  // namespace asymov::hybrid
