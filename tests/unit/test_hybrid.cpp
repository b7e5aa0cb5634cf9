// The hybrid planner: links files, the binding of PDDL to the world (special predicates and
// their aliases), the search on the paper's scenarios (both solutions of problems 1 and 2,
// re-instantiation), determinism, no-plan endings, name independence, collision-free replays.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "hybrid/model.hpp"
#include "hybrid/planner.hpp"
#include "hybrid/problem.hpp"
#include "trajectory/replay.hpp"

namespace {

using namespace asymov;
namespace fs = std::filesystem;

std::string asset_dir(const std::string& scenario) {
  return std::string(ASYMOV_SOURCE_DIR) + "/assets/scenarios/" + scenario;
}
std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

/// Every occurrence of `from` replaced by `to` (plain text: GCC 12's std::regex trips
/// -Wmaybe-uninitialized under the sanitizer build's -O1).
std::string replace_all(std::string t, const std::string& from, const std::string& to) {
  for (std::size_t i = t.find(from); i != std::string::npos; i = t.find(from, i + to.size()))
    t.replace(i, from.size(), to);
  return t;
}
/// Each line for which `f` returns nothing is dropped; otherwise replaced by what it returns.
std::string map_lines(const std::string& t,
                      const std::function<std::optional<std::string>(const std::string&)>& f) {
  std::istringstream in(t);
  std::string line, out;
  while (std::getline(in, line))
    if (auto r = f(line)) out += *r + "\n";
  return out;
}

/// A copy of a scenario folder in a fresh temporary folder, with `edit` applied to each file.
fs::path copy_scenario(const std::string& scenario, const std::string& tag,
                       const std::function<std::string(const std::string&, std::string)>& edit) {
  const fs::path dst =
      fs::temp_directory_path() / ("asymov-hybrid-" + tag + "-" + std::to_string(::getpid()));
  fs::remove_all(dst);
  fs::create_directories(dst);
  for (const auto& f : fs::directory_iterator(asset_dir(scenario)))
    write(dst / f.path().filename(), edit(f.path().filename().string(), read(f.path())));
  return dst;
}

std::unique_ptr<hybrid::Problem> load(const std::string& file) {
  auto r = hybrid::load_problem(file);
  if (auto* ds = std::get_if<hybrid::Diagnostics>(&r)) {
    for (const auto& d : *ds) ADD_FAILURE() << d.str();
    return nullptr;
  }
  return std::move(std::get<std::unique_ptr<hybrid::Problem>>(r));
}

struct Outcome {
  hybrid::Status status;
  int steps;
  std::vector<std::string> plan;
  hybrid::PlanResult result;
  int reinstantiations = 0;
  std::vector<hybrid::StateInfo> states;
};
Outcome plan(const hybrid::Problem& p, std::uint64_t seed, int max_steps = 4000,
             hybrid::Heuristic h = hybrid::Heuristic::Hybrid, bool learning = true) {
  hybrid::PlannerOptions o;
  o.seed = seed;
  o.heuristic = h;
  o.learning = learning;
  hybrid::Planner planner(p.task, p.model, *p.checker, o);
  Outcome r;
  r.status = planner.run(max_steps);
  r.steps = planner.counters().steps;
  r.plan = planner.plan_actions();
  r.result = planner.post_process();
  r.reinstantiations = planner.counters().reinstantiations;
  r.states = planner.states();
  return r;
}
bool mentions(const std::vector<std::string>& plan, const std::string& s) {
  for (const auto& a : plan)
    if (a.find(s) != std::string::npos) return true;
  return false;
}

// ------------------------------------------------------------------------------ links files

TEST(Links, ErrorsAreLocated) {
  world::MeshCache meshes;
  auto sc = world::load_scenario(asset_dir("forklifts-blocked") + "/scenario.yaml", meshes);
  const auto& w = std::get<world::Scenario>(sc).world;
  const std::string text =
      "compositions:\n"
      "  - {name: c1, robot: forklift-1, object: flat-box, grasp: nope}\n"
      "positions:\n"
      "  p1: {supports: [no-such-support]}\n"
      "  p2: {config: [0, 0, 0, 0], supports: [floor]}\n"
      "facts:\n"
      "  - {fact: (door-open), object: ghost, support: floor}\n"
      "bogus: 1\n";
  auto r = hybrid::parse_links(text, "links.yaml", w);
  ASSERT_TRUE(std::holds_alternative<hybrid::Diagnostics>(r));
  const auto& ds = std::get<hybrid::Diagnostics>(r);
  ASSERT_EQ(ds.size(), 1u);  // the unknown top-level key stops the reading
  EXPECT_EQ(ds[0].line, 8);
  EXPECT_NE(ds[0].message.find("unknown key 'bogus'"), std::string::npos);
  auto r2 = hybrid::parse_links(text.substr(0, text.rfind("bogus")), "links.yaml", w);
  const auto& d2 = std::get<hybrid::Diagnostics>(r2);
  ASSERT_EQ(d2.size(), 4u);
  EXPECT_EQ(d2[0].line, 2);
  EXPECT_NE(d2[0].message.find("no grasp 'nope'"), std::string::npos);
  EXPECT_EQ(d2[1].line, 4);
  EXPECT_NE(d2[1].message.find("unknown support 'no-such-support'"), std::string::npos);
  EXPECT_EQ(d2[2].line, 5);
  EXPECT_NE(d2[2].message.find("exactly one of"), std::string::npos);
  EXPECT_EQ(d2[3].line, 7);
  EXPECT_NE(d2[3].message.find("unknown object 'ghost'"), std::string::npos);
  for (const auto& d : d2) EXPECT_GT(d.col, 0);
}

TEST(Links, BindingErrorsNameTheFileAndLine) {
  // A composition of the wrong robot, and a specific position without a meaning.
  const fs::path dir =
      copy_scenario("forklifts-blocked", "bind", [](const std::string& f, std::string t) {
        if (f == "links.yaml") {
          t = replace_all(t, "name: forklift-1-carry-flat-box, robot: forklift-1",
                          "name: forklift-1-carry-flat-box, robot: forklift-2");
          t = replace_all(t, "  flat-box-goal: {supports: [table-left]}\n", "");
        }
        return t;
      });
  auto r = hybrid::load_problem((dir / "scenario.yaml").string());
  ASSERT_TRUE(std::holds_alternative<hybrid::Diagnostics>(r));
  const auto& ds = std::get<hybrid::Diagnostics>(r);
  bool compose = false, meaning = false;
  for (const auto& d : ds) {
    EXPECT_NE(d.file.find("problem.pddl"), std::string::npos) << d.str();
    EXPECT_GT(d.line, 0) << d.str();
    compose = compose || d.message.find("does not match the links") != std::string::npos;
    meaning = meaning || d.message.find("gives it no geometric meaning") != std::string::npos;
  }
  EXPECT_TRUE(compose);
  EXPECT_TRUE(meaning);
  fs::remove_all(dir);
}

TEST(Links, PaperAliasesAreAccepted) {
  // §4.2 writes (link p1 p2), (composed c r o) and the road type grasp.
  const fs::path dir =
      copy_scenario("forklifts-blocked", "alias", [](const std::string& f, std::string t) {
        if (f == "domain.pddl") {
          t = replace_all(t, "(connection ", "(link ");
          t = replace_all(t, "(compose ?r1 - robot ?r2 - robot ?r3 - robot)",
                          "(composed ?r3 - robot ?r1 - robot ?r2 - robot)");
          t = replace_all(t, "(compose ?r ?o ?c)", "(composed ?c ?r ?o)");
          t = replace_all(t, "grasp-placement", "grasp");
        }
        if (f == "problem.pddl") {
          t = replace_all(t, "(connection ", "(link ");
          t = replace_all(t, " grasp-placement)", " grasp)");
          // (compose r o c) -> (composed c r o)
          t = map_lines(t, [](const std::string& line) -> std::optional<std::string> {
            const std::size_t k = line.find("(compose ");
            if (k == std::string::npos) return line;
            std::istringstream w(line.substr(k + 9));
            std::string r, o, c;
            w >> r >> o >> c;
            c.pop_back();  // ')'
            return line.substr(0, k) + "(composed " + c + " " + r + " " + o + ")";
          });
        }
        return t;
      });
  auto aliased = load((dir / "scenario.yaml").string());
  auto canonical = load(asset_dir("forklifts-blocked") + "/scenario.yaml");
  ASSERT_TRUE(aliased && canonical);
  auto kinds = [](const hybrid::Model& m) {
    std::map<int, int> k;
    for (const auto& o : m.ops) ++k[static_cast<int>(o.kind)];
    return k;
  };
  EXPECT_EQ(kinds(aliased->model), kinds(canonical->model));
  EXPECT_EQ(aliased->model.composites.size(), 4u);
  fs::remove_all(dir);
}

// -------------------------------------------------------------------- special predicates

TEST(Semantics, OperatorsTakeTheirMeaningFromTheSpecialPredicates) {
  auto p = load(asset_dir("forklifts-door") + "/scenario.yaml");
  ASSERT_TRUE(p);
  std::map<hybrid::OpGeom::Kind, int> k;
  for (const auto& o : p->model.ops) ++k[o.kind];
  EXPECT_GT(k[hybrid::OpGeom::Kind::Motion], 0);     // (path p1 p2)
  EXPECT_GT(k[hybrid::OpGeom::Kind::Compose], 0);    // pick: (compose r o c) + connection
  EXPECT_GT(k[hybrid::OpGeom::Kind::Decompose], 0);  // place
  EXPECT_GT(k[hybrid::OpGeom::Kind::Symbolic], 0);   // get-the-key, open-door
  EXPECT_EQ(k[hybrid::OpGeom::Kind::Impossible], 0);
  // (door-open) moves the door body; nothing symbolic encodes the passage.
  ASSERT_EQ(p->model.fact_effects.size(), 1u);
  EXPECT_EQ(p->scenario.world.objects[p->model.fact_effects[0].object].name, "door");
  for (const auto& f : p->task.facts) EXPECT_EQ(f.find("passage"), std::string::npos);
  // Zones give key-position and door-position their meaning.
  int zones = 0;
  for (const auto& pos : p->model.positions) zones += pos.spec == hybrid::Position::Spec::Zone;
  EXPECT_EQ(zones, 4);
}

TEST(Semantics, MotionsWaitOnTheRoadmapsAndLearningEnablesThem) {
  // From empty roadmaps nothing the plan needs is connected: the first step learns, and the
  // actions it could not do are pending, not failed.
  auto p = load(asset_dir("forklifts-blocked") + "/scenario.yaml");
  ASSERT_TRUE(p);
  hybrid::PlannerOptions o;
  hybrid::Planner planner(p->task, p->model, *p->checker, o);
  std::vector<std::string> events;
  planner.set_event_sink([&](const std::string& e) { events.push_back(e); });
  for (int i = 0; i < 30 && planner.status() == hybrid::Status::Running; ++i) planner.step();
  bool pending = false, learned = false, added = false, reenabled = false;
  for (const auto& e : events) {
    EXPECT_NE(e.find("\"schema\": \"asymov-trace/1\""), std::string::npos);
    pending = pending || e.find("\"status\": \"pending\"") != std::string::npos;
    learned = learned || e.find("\"event\": \"learning\"") != std::string::npos;
    added = added || e.find("\"event\": \"state-added\"") != std::string::npos;
    reenabled = reenabled || e.find("\"event\": \"pending-reenabled\"") != std::string::npos;
  }
  EXPECT_TRUE(pending);
  EXPECT_TRUE(learned);
  EXPECT_TRUE(added);
  EXPECT_TRUE(reenabled);
  EXPECT_GT(planner.counters().learning_steps, 0);
}

/// A run with static roadmaps and the symbolic heuristic, seed 1: its status, every trace
/// event and the plan's actions.
struct TracedRun {
  hybrid::Status status = hybrid::Status::Running;
  std::vector<std::string> events, plan;
};
TracedRun traced_static_symbolic(const hybrid::Problem& p) {
  hybrid::PlannerOptions o;
  o.seed = 1;
  o.heuristic = hybrid::Heuristic::Symbolic;
  o.learning = false;
  hybrid::Planner planner(p.task, p.model, *p.checker, o);
  TracedRun r;
  planner.set_event_sink([&](const std::string& e) { r.events.push_back(e); });
  r.status = planner.run(4000);
  r.plan = planner.plan_actions();
  return r;
}

TEST(Semantics, ABodyAFactRemovesTeachesTheHeuristicThatFact) {
  // Problem 2: the closed door blocks a motion geometrically; the door is absent while
  // (door-open) holds (links `facts:`). The failed validation makes (door-open) a learned
  // condition of that ground motion in the heuristic's copy of the task: the motion is then
  // evaluated as needing it, and a symbolic action whose effects already hold (opening an open
  // door) is a duplicate that never costs a step.
  auto p = load(asset_dir("forklifts-door") + "/scenario.yaml");
  ASSERT_TRUE(p);
  const TracedRun run = traced_static_symbolic(*p);
  ASSERT_EQ(run.status, hybrid::Status::Solved);
  const std::vector<std::string>& events = run.events;
  const auto field = [](const std::string& e, std::size_t from) {
    const auto a = e.find("\"action\": \"", from) + 11;
    return e.substr(a, e.find('"', a) - a);
  };
  std::set<std::string> learned, needing;
  for (const auto& e : events) {
    if (e.find("\"event\": \"condition-learned\"") != std::string::npos) {
      // (door-open), or (static roadmaps) a robot that must leave where it stands first.
      EXPECT_TRUE(e.find("\"needs\": \"(door-open)\"") != std::string::npos ||
                  e.find("\"needs\": \"(not (on forklift-") != std::string::npos)
          << e;
      if (e.find("\"needs\": \"(door-open)\"") != std::string::npos) learned.insert(field(e, 0));
    }
    if (e.find("\"event\": \"actions-evaluated\"") != std::string::npos)
      for (auto at = e.find("\"status\": \"needs (door-open)\""); at != std::string::npos;
           at = e.find("\"status\": \"needs (door-open)\"", at + 1))
        needing.insert(field(e, e.rfind("{\"action\": ", at)));
    // No step is spent on an action that changes nothing.
    if (e.find("\"event\": \"duplicate\"") != std::string::npos) {
      EXPECT_EQ(e.find("(open-door"), std::string::npos) << e;
      EXPECT_EQ(e.find("(get-the-key"), std::string::npos) << e;
    }
  }
  EXPECT_FALSE(learned.empty());
  EXPECT_FALSE(needing.empty()) << "no learned motion was evaluated as needing the fact";
  for (const auto& a : needing) EXPECT_TRUE(learned.count(a)) << a << " needs a fact never learned";
  EXPECT_TRUE(mentions(run.plan, "(open-door"));
}

TEST(Semantics, TheObjectAMotionGoesToGraspIsPlacedElsewhereNotMovedAsABlocker) {
  // Problem 2, static roadmaps, no heuristic: the way to the flat-box's grasp, where an
  // earlier step put it, is found blocked with the flat-box itself among the blocking bodies
  // (it stands where its grasp cannot be approached). Moved out of the way as a blocker, it
  // would take the grasps the motion goes to with it; it is given another placement instead
  // (`as: placement`). So no body is re-instantiated both as a blocker and as a placement for
  // one failed validation. (The blocker attempts re-validated the history for 12 candidates
  // each: on Hanoi P0bis, with static roadmaps, seed 6 took 1 801 steps and 190 s, sampling
  // grasps on every place of a disc it tried, its transit roadmaps grown 40-fold.)
  auto p = load(asset_dir("forklifts-door") + "/scenario.yaml");
  ASSERT_TRUE(p);
  const auto text = [](const std::string& e, const std::string& key) {
    const auto at = e.find("\"" + key + "\": \"");
    if (at == std::string::npos) return std::string();
    const auto from = at + key.size() + 5;
    return e.substr(from, e.find('"', from) - from);
  };
  int placements = 0, blockers = 0;
  for (std::uint64_t seed : {1u, 2u}) {
    hybrid::PlannerOptions o;
    o.seed = seed;
    o.heuristic = hybrid::Heuristic::None;
    o.learning = false;
    hybrid::Planner planner(p->task, p->model, *p->checker, o);
    std::vector<std::string> events;
    planner.set_event_sink([&](const std::string& e) { events.push_back(e); });
    ASSERT_EQ(planner.run(4000), hybrid::Status::Solved) << "seed " << seed;
    std::set<std::string> as_blocker, as_placement;  // since the last failed validation
    for (const auto& e : events) {
      if (e.find("\"event\": \"validation-failed\"") != std::string::npos) {
        as_blocker.clear();
        as_placement.clear();
        continue;
      }
      if (e.find("\"event\": \"reinstantiat") == std::string::npos) continue;
      const std::string body = text(e, "body"), as = text(e, "as");
      ASSERT_TRUE(as == "blocker" || as == "placement") << e;
      (as == "blocker" ? as_blocker : as_placement).insert(body);
      (as == "blocker" ? blockers : placements) += 1;
      EXPECT_FALSE(as_blocker.count(body) && as_placement.count(body))
          << "seed " << seed << ": " << body
          << " moved as a blocker of the way to its grasp: " << e;
    }
  }
  std::printf("%d placements and %d blockers re-instantiated\n", placements, blockers);
  EXPECT_GT(placements, 0);
  EXPECT_GT(blockers, 0);
}

TEST(Semantics, ABodyThatCannotBeMovedOffTheWayMustLeaveFirst) {
  // Problem 1, static roadmaps: the big-box blocks the passage and no other placement of it (it
  // has not moved) clears the way. The motion learns "not (on big-box big-box-init)" in the
  // heuristic's copy of the task, so the symbolic plan length counts moving the big-box first;
  // the motion is evaluated as needing it until the big-box has left.
  auto p = load(asset_dir("forklifts-blocked") + "/scenario.yaml");
  ASSERT_TRUE(p);
  const TracedRun run = traced_static_symbolic(*p);
  ASSERT_EQ(run.status, hybrid::Status::Solved);
  const std::vector<std::string>& events = run.events;
  int learned = 0, needing = 0;
  for (const auto& e : events) {
    if (e.find("\"event\": \"condition-learned\"") != std::string::npos &&
        e.find("\"needs\": \"(not (on big-box big-box-init))\"") != std::string::npos)
      ++learned;
    if (e.find("\"event\": \"actions-evaluated\"") != std::string::npos &&
        e.find("\"status\": \"needs (not (on big-box big-box-init))\"") != std::string::npos)
      ++needing;
  }
  EXPECT_GT(learned, 0);
  EXPECT_GT(needing, 0);
  EXPECT_TRUE(mentions(run.plan, "(pick forklift-1 big-box"));
}

// ------------------------------------------------------------------------ the paper's table

/// Which of §6's solutions a forklifts plan is: the flat-box handed over through the window
/// (both forklifts carried it), the door opened with the key, or the big-box moved.
std::string kind(const std::vector<std::string>& plan) {
  if (mentions(plan, "forklift-1-carry-flat-box") && mentions(plan, "forklift-2-carry-flat-box"))
    return "hand-over";
  if (mentions(plan, "(open-door")) return "key+door";
  if (mentions(plan, "big-box")) return "big-box moved";
  return "other";
}

// Seeds are fixed (runs are deterministic); `asymov bench paper` shows how often each
// solution comes across seeds. Without a heuristic (h = 0) the search finds both solutions of
// each problem across seeds; the symbolic heuristic goes straight to the big-box (problem 1)
// and key+door (problem 2) ones.
TEST(Paper, Problem1BothSolutionsAndTheyReplayWithoutCollision) {
  auto p = load(asset_dir("forklifts-blocked") + "/scenario.yaml");
  ASSERT_TRUE(p);
  std::set<std::string> kinds;
  for (std::uint64_t seed : {3u, 4u}) {
    const Outcome r = plan(*p, seed, 3000, hybrid::Heuristic::None, false);
    ASSERT_EQ(r.status, hybrid::Status::Solved) << "seed " << seed;
    kinds.insert(kind(r.plan));
    // Validation found the way blocked and adapted by re-instantiating earlier positions:
    // some state of the tree was reached only with a revised history (§4.3, §6).
    EXPECT_GT(r.reinstantiations, 0) << "seed " << seed;
    int revised = 0;
    for (const auto& st : r.states) revised += st.revision > 0;
    EXPECT_GT(revised, 0) << "seed " << seed;
    std::string actions;
    for (const auto& a : r.plan) actions += a + "\n";
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + kind(r.plan) + "\n" + actions);
    const auto rep = trajectory::replay(*p->checker, r.result.coordinated.trajectory, 0.05);
    EXPECT_TRUE(rep.valid) << "seed " << seed << ": " << rep.message;
  }
  std::string found;
  for (const auto& k : kinds) found += k + "; ";
  EXPECT_EQ(kinds, (std::set<std::string>{"big-box moved", "hand-over"})) << found;
}

TEST(Paper, HanoiWithStaticRoadmapsSamplesEveryNewPlaceOfAMovedDisc) {
  // Static roadmaps: a disc's top is a support that moves with the disc, so each new place of
  // a disc gets its own grasp∩placement samples when a position first asks for it. Those
  // places differ in translation only (the discs keep their rotation); they were once keyed
  // by the rotation alone, so only a disc's first new place was sampled (the goal stack needs
  // disc-2 on disc-3 where disc-3 has moved). And the forks backed out of a stack only as far
  // as the two largest radii, so a disc lifted off disc-3 stood touching it where the lift
  // joins the roadmap. Both seeds ended with no plan with either defect.
  auto p = load(asset_dir("hanoi-p0") + "/scenario.yaml");
  ASSERT_TRUE(p);
  for (std::uint64_t seed : {1u, 4u}) {
    const Outcome r = plan(*p, seed, 2000, hybrid::Heuristic::Symbolic, false);
    ASSERT_EQ(r.status, hybrid::Status::Solved) << "seed " << seed;
    EXPECT_TRUE(mentions(r.plan, "(place forklift-1-carry-disc-2")) << "seed " << seed;
    const auto rep = trajectory::replay(*p->checker, r.result.coordinated.trajectory, 0.05);
    EXPECT_TRUE(rep.valid) << "seed " << seed << ": " << rep.message;
  }
}

TEST(Paper, HanoiReinstantiationKeepsPlacementsOnAMovedDiscWithoutSamplingThere) {
  // Static roadmaps: re-instantiating a disc on which a later step put another re-validates
  // that later placement at the same place relative to the moved disc, instead of sampling 60
  // placements on each candidate place tried, all kept in the roadmaps. Hanoi P0bis seed 5 grew
  // its transit roadmaps from 5 617 nodes to 167 309 that way and took 2 614 steps and 122 s;
  // its roadmaps now stay within a few times their static size.
  auto p = load(asset_dir("hanoi-p0bis") + "/scenario.yaml");
  ASSERT_TRUE(p);
  hybrid::PlannerOptions o;
  o.seed = 5;
  o.heuristic = hybrid::Heuristic::Symbolic;
  o.learning = false;
  hybrid::Planner planner(p->task, p->model, *p->checker, o);
  planner.prepare();
  std::vector<int> built;
  for (const auto& rm : planner.roadmaps()) built.push_back(rm.node_count());
  ASSERT_EQ(planner.run(2400), hybrid::Status::Solved);
  const auto names = planner.roadmap_names();
  for (std::size_t i = 0; i < built.size(); ++i) {
    EXPECT_LT(planner.roadmaps()[i].node_count(), 3 * built[i]) << names[i];
    std::printf("%s: %d -> %d nodes\n", names[i].c_str(), built[i],
                planner.roadmaps()[i].node_count());
  }
  const auto rep =
      trajectory::replay(*p->checker, planner.post_process().coordinated.trajectory, 0.05);
  EXPECT_TRUE(rep.valid) << rep.message;
}

TEST(PostProcessing, GrazingEdgesAreCutAndThePlansReplayWithoutCollision) {
  // Roadmap edges are checked at the motion-check resolution: between two checked
  // configurations a corner can graze a table for a few millimetres. The search checks the
  // edges of the paths it finds continuously against the static world, post-processing the
  // plan's edges against the standing bodies too, and both route round those that fail. These
  // runs produced such plans before (problem 2, symbolic, seed 4: a chassis through table-left;
  // problem 1, none, seed 10: forks touching the big-box at a grasp configuration it leaves
  // without taking it).
  auto p2 = load(asset_dir("forklifts-door") + "/scenario.yaml");
  auto p1 = load(asset_dir("forklifts-blocked") + "/scenario.yaml");
  ASSERT_TRUE(p1 && p2);
  int cut = 0;
  for (auto [p, seed, h] : {std::tuple{p2.get(), 4u, hybrid::Heuristic::Symbolic},
                            std::tuple{p1.get(), 10u, hybrid::Heuristic::None},
                            std::tuple{p2.get(), 3u, hybrid::Heuristic::None}}) {
    hybrid::PlannerOptions o;
    o.seed = seed;
    o.heuristic = h;
    o.learning = false;
    hybrid::Planner planner(p->task, p->model, *p->checker, o);
    ASSERT_EQ(planner.run(4000), hybrid::Status::Solved) << "seed " << seed;
    const hybrid::PlanResult res = planner.post_process();
    cut += planner.counters().edges_cut + planner.counters().search_edges_cut;
    const auto rep = trajectory::replay(*p->checker, res.coordinated.trajectory, 0.05);
    EXPECT_TRUE(rep.valid) << "seed " << seed << ": " << rep.message;
  }
  EXPECT_GT(cut, 0);
}

TEST(Paper, Problem2HandOverAndKeyDoor) {
  auto p = load(asset_dir("forklifts-door") + "/scenario.yaml");
  ASSERT_TRUE(p);
  std::set<std::string> kinds;
  for (std::uint64_t seed : {2u, 13u}) {
    const Outcome r = plan(*p, seed, 3000, hybrid::Heuristic::None, false);
    ASSERT_EQ(r.status, hybrid::Status::Solved) << "seed " << seed;
    kinds.insert(kind(r.plan));
    if (mentions(r.plan, "(open-door")) {
      EXPECT_TRUE(mentions(r.plan, "(get-the-key")) << "the door opens only with the key";
    }
    const auto rep = trajectory::replay(*p->checker, r.result.coordinated.trajectory, 0.05);
    EXPECT_TRUE(rep.valid) << "seed " << seed << ": " << rep.message;
  }
  std::string found;
  for (const auto& k : kinds) found += k + "; ";
  EXPECT_EQ(kinds, (std::set<std::string>{"hand-over", "key+door"})) << found;
}

TEST(Paper, WindowClosedLeavesOnlyKeyAndDoor) {
  const fs::path dir =
      copy_scenario("forklifts-door", "window", [](const std::string& f, std::string t) {
        if (f == "world.yaml")
          t = replace_all(
              t, "  - name: wall\n    shapes:\n",
              "  - name: wall\n    shapes:\n"
              "      - {box: [0.2, 0.8, 0.8], pose: {xyz: [0, 1.4, 1.2]}}   # walled up\n");
        return t;
      });
  auto p = load((dir / "scenario.yaml").string());
  ASSERT_TRUE(p);
  int solved = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Outcome r = plan(*p, seed, 4000, hybrid::Heuristic::Symbolic, false);
    if (r.status != hybrid::Status::Solved) continue;
    ++solved;
    EXPECT_TRUE(mentions(r.plan, "(open-door")) << "seed " << seed;
  }
  EXPECT_GT(solved, 0);
  fs::remove_all(dir);
}

TEST(Paper, SameSeedSameStepsAndPlan) {
  auto p = load(asset_dir("forklifts-blocked") + "/scenario.yaml");
  ASSERT_TRUE(p);
  const Outcome a = plan(*p, 7), b = plan(*p, 7);
  ASSERT_EQ(a.status, hybrid::Status::Solved);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.plan, b.plan);
  ASSERT_EQ(a.result.coordinated.schedule.size(), b.result.coordinated.schedule.size());
  for (std::size_t i = 0; i < a.result.coordinated.schedule.size(); ++i)
    EXPECT_DOUBLE_EQ(a.result.coordinated.schedule[i].end, b.result.coordinated.schedule[i].end);
}

TEST(Paper, UnsolvableVariantEndsWithNoPlan) {
  // Nothing connects the flat-box to its goal position: symbolically unsolvable.
  const fs::path dir =
      copy_scenario("forklifts-blocked", "unsolvable", [](const std::string& f, std::string t) {
        if (f == "problem.pddl")
          t = map_lines(t, [](const std::string& line) -> std::optional<std::string> {
            const bool drop = line.find("(connection ") != std::string::npos &&
                              line.find("-at-goal flat-box-goal)") != std::string::npos;
            return drop ? std::nullopt : std::optional<std::string>(line);
          });
        return t;
      });
  auto p = load((dir / "scenario.yaml").string());
  ASSERT_TRUE(p);
  const Outcome r = plan(*p, 1, 200);
  EXPECT_EQ(r.status, hybrid::Status::NoPlan);
  EXPECT_LT(r.steps, 5);
  fs::remove_all(dir);
}

TEST(Paper, PermutedNamesGiveTheSameSteps) {
  // Every PDDL and world name changed (robots, objects, positions, actions, tables): the
  // planner decides on structure, never on names.
  const std::vector<std::pair<std::string, std::string>> ren = {
      {"forklift-1", "truck-north"}, {"forklift-2", "truck-south"},
      {"flat-box", "crate-a"},       {"big-box", "crate-b"},
      {"table-left", "bench-w"},     {"table-right", "bench-e"},
      {"goto", "move-to"},           {"pick", "take"},
      {"place", "put-down"},         {"-carry-", "-holding-"}};
  const fs::path dir =
      copy_scenario("forklifts-blocked", "names", [&](const std::string& f, std::string t) {
        for (const auto& [a, b] : ren) {
          const bool action = a == "goto" || a == "pick" || a == "place";
          if (action && f != "domain.pddl") continue;
          t = action ? replace_all(t, "(:action " + a + "\n", "(:action " + b + "\n")
                     : replace_all(t, a, b);
        }
        return t;
      });
  auto renamed = load((dir / "scenario.yaml").string());
  auto original = load(asset_dir("forklifts-blocked") + "/scenario.yaml");
  ASSERT_TRUE(renamed && original);
  const Outcome a = plan(*original, 3, 4000, hybrid::Heuristic::Symbolic, false);
  const Outcome b = plan(*renamed, 3, 4000, hybrid::Heuristic::Symbolic, false);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.plan.size(), b.plan.size());
  fs::remove_all(dir);
}

}  // namespace
