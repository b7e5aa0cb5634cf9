// Timed trajectories, the plan file, coordination with timing and the geometric replay, on the
// lanes world (tests/data/hybrid/lanes/world.yaml: three planar robots with a lifting plate, a
// crate on a stand, a wall) and on small tracks written by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "collision/collision.hpp"
#include "trajectory/coordinate.hpp"
#include "trajectory/replay.hpp"
#include "trajectory/trajectory.hpp"
#include "world/composition.hpp"
#include "world/kinematics.hpp"
#include "world/scenario.hpp"

namespace asymov::trajectory {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kA = 0, kB = 1, kC = 2, kCrate = 0;

std::string lanes_file() {
  return std::string(ASYMOV_TEST_DATA) + "/hybrid/lanes/world.yaml";
}

/// The lanes world with its collision model, loaded once per test.
class Lanes : public ::testing::Test {
 protected:
  void SetUp() override {
    world::MeshCache meshes;
    auto r = world::load_world(lanes_file(), meshes);
    ASSERT_TRUE(std::holds_alternative<world::World>(r));
    w_ = std::make_unique<world::World>(std::move(std::get<world::World>(r)));
    model_ = std::make_unique<collision::CollisionModel>(*w_);
    checker_ = std::make_unique<collision::Checker>(*model_);
  }
  const world::World& w() const { return *w_; }
  const collision::Checker& checker() const { return *checker_; }

  StepMotion motion(int robot, std::vector<Config> path, world::Composition c = {}) const {
    if (c.robot < 0) c.robot = robot;
    return {robot, std::move(c), std::move(path)};
  }
  PlanStep step(std::string action, std::vector<StepMotion> motions, std::vector<int> after = {},
                std::vector<StepChange> changes = {}) const {
    PlanStep s;
    s.action = std::move(action);
    s.motions = std::move(motions);
    s.changes = std::move(changes);
    s.after = std::move(after);
    return s;
  }
  /// Robot r's plate holding the crate at its current pose, with the robot at q.
  world::Composition holding(int r, const Config& q, const Pose& crate) const {
    const std::vector<Pose> links = world::forward_kinematics(w().robots[r], q);
    world::Composition c;
    c.robot = r;
    c.attachments.push_back({kCrate, 1, -1, links[1].inverse() * crate});
    return c;
  }
  /// The crate's pose when robot r holds it with composition c at q.
  Pose crate_at(const world::Composition& c, const Config& q) const {
    std::vector<Pose> links = world::forward_kinematics(w().robots[c.robot], q), att;
    world::attachment_poses(c, links, att);
    return att[0];
  }

  /// a takes the crate from the stand, carries it (turning a quarter turn), puts it on the
  /// floor and backs off.
  std::vector<PlanStep> pick_and_place() const {
    const Config grasp{-0.56, 3, 0, 0.61};
    const world::Composition c = holding(kA, grasp, w().objects[kCrate].initial);
    const std::vector<Config> carry{grasp,
                                    {-0.56, 3, 0, 0.7},
                                    {-0.56, 1, 0, 0.7},
                                    {1.5, 1, kPi / 2, 0.7},
                                    {1.5, 1, kPi / 2, 0.11}};
    StepChange attach{StepChange::Kind::Attach, kCrate, kA, Pose::Identity()};
    StepChange detach{StepChange::Kind::Detach, kCrate, kA, crate_at(c, carry.back())};
    return {step("(approach a)", {motion(kA, {w().robots[kA].initial, grasp})}, {}, {attach}),
            step("(carry a)", {motion(kA, carry, c)}, {0}, {detach}),
            step("(retreat a)", {motion(kA, {carry.back(), {1.5, 0.2, kPi / 2, 0.11}})}, {1})};
  }

 private:
  std::unique_ptr<world::World> w_;
  std::unique_ptr<collision::CollisionModel> model_;
  std::unique_ptr<collision::Checker> checker_;
};

Pose at(double x, double y, double z, double yaw = 0) {
  Pose p = Pose::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return p;
}

double yaw_of(const Pose& p) {
  return std::atan2(p.linear()(1, 0), p.linear()(0, 0));
}

// --- sample() ---------------------------------------------------------------------------------

TEST_F(Lanes, SampleInterpolatesRobotsAndObjectsAndClampsOutside) {
  Trajectory tr = standing(w());
  tr.robots[kA] = {kA, {1, 3}, {{-3, 3, 0, 0.2}, {-1, 3, kPi / 2, 0.6}}};
  tr.objects[kCrate] = {kCrate, {0, 2}, {at(0, 3, 0.5), at(2, 3, 0.7, kPi / 2)}, {}};
  EXPECT_DOUBLE_EQ(tr.duration(), 3);

  const WorldState before = sample(w(), tr, -1);
  EXPECT_EQ(before.robots[kA], (Config{-3, 3, 0, 0.2}));
  EXPECT_EQ(before.robots[kB], w().robots[kB].initial);  // no motion: its initial state
  const WorldState mid = sample(w(), tr, 2);
  EXPECT_NEAR(mid.robots[kA][0], -2, 1e-12);
  EXPECT_NEAR(mid.robots[kA][2], kPi / 4, 1e-12);
  EXPECT_NEAR(mid.robots[kA][3], 0.4, 1e-12);
  const WorldState obj = sample(w(), tr, 1);
  EXPECT_TRUE(obj.objects[kCrate].translation().isApprox(Eigen::Vector3d(1, 3, 0.6), 1e-12));
  EXPECT_NEAR(yaw_of(obj.objects[kCrate]), kPi / 4, 1e-9);  // slerped
  const WorldState after = sample(w(), tr, 10);
  EXPECT_EQ(after.robots[kA], (Config{-1, 3, kPi / 2, 0.6}));
  EXPECT_TRUE(after.objects[kCrate].isApprox(at(2, 3, 0.7, kPi / 2), 1e-12));
}

TEST(Carrier, ClosedIntervals) {
  ObjectTrack o;
  o.carried = {{1, 2, 4, -1, Pose::Identity()}, {0, 4, 5, 1, Pose::Identity()}};
  EXPECT_EQ(carrier(o, 1.9), -1);
  EXPECT_EQ(carrier(o, 2), 1);
  EXPECT_EQ(carrier(o, 3), 1);
  EXPECT_EQ(carrier(o, 4.5), 0);
  EXPECT_EQ(carrier(o, 5.1), -1);
  // On a link only strictly inside an interval that knows its link.
  EXPECT_EQ(held_on_link(o, 3), nullptr);
  EXPECT_EQ(held_on_link(o, 4), nullptr);
  EXPECT_EQ(held_on_link(o, 4.5), &o.carried[1]);
  EXPECT_EQ(held_on_link(o, 5), nullptr);
}

// --- the plan file ----------------------------------------------------------------------------

std::string plan_json(const world::World& w, const Coordinated& c) {
  std::string s =
      "{\"schema\": \"asymov-plan/2\", \"scenario\": \"lanes\", \"status\": \"solved\",\n";
  s += " \"plan\": [\n";
  for (std::size_t i = 0; i < c.schedule.size(); ++i) {
    s += std::string(i ? ",\n" : "") + "  {\"action\": \"" + c.schedule[i].action +
         "\", \"start\": " + std::to_string(c.schedule[i].start) +
         ", \"end\": " + std::to_string(c.schedule[i].end) + "}";
  }
  s += "],\n \"trajectories\": " + trajectories_json(w, c.trajectory) + "}\n";
  return s;
}

TEST_F(Lanes, PlanFileRoundTrip) {
  const Coordinated c = coordinate(checker(), pick_and_place());
  const std::string text = plan_json(w(), c);
  auto read = parse_plan(text, "plan.json", w());
  ASSERT_TRUE(std::holds_alternative<PlanFile>(read)) << std::get<Diagnostic>(read).str();
  const PlanFile& pf = std::get<PlanFile>(read);
  EXPECT_EQ(pf.status, "solved");
  ASSERT_EQ(pf.plan.size(), 3u);
  EXPECT_EQ(pf.plan[1].action, "(carry a)");
  EXPECT_EQ(pf.plan[1].line, 4);  // where the action's object is
  EXPECT_EQ(pf.plan[1].col, 3);
  const Trajectory& a = c.trajectory;
  const Trajectory& b = pf.trajectory;
  ASSERT_EQ(b.robots.size(), a.robots.size());
  for (std::size_t r = 0; r < a.robots.size(); ++r) {
    ASSERT_EQ(b.robots[r].t.size(), a.robots[r].t.size());
    for (std::size_t i = 0; i < a.robots[r].t.size(); ++i) {
      EXPECT_NEAR(b.robots[r].t[i], a.robots[r].t[i], 1e-6);
      for (std::size_t k = 0; k < a.robots[r].q[i].size(); ++k)
        EXPECT_NEAR(b.robots[r].q[i][k], a.robots[r].q[i][k], 1e-7);
    }
  }
  const ObjectTrack& oa = a.objects[kCrate];
  const ObjectTrack& ob = b.objects[kCrate];
  ASSERT_EQ(ob.t.size(), oa.t.size());
  for (std::size_t i = 0; i < oa.t.size(); ++i)
    EXPECT_TRUE(ob.pose[i].isApprox(oa.pose[i], 1e-7)) << i;
  ASSERT_EQ(ob.carried.size(), 1u);
  EXPECT_EQ(ob.carried[0].robot, kA);
  EXPECT_NEAR(ob.carried[0].from, oa.carried[0].from, 1e-6);
  EXPECT_NEAR(ob.carried[0].to, oa.carried[0].to, 1e-6);
  EXPECT_EQ(ob.carried[0].link, 1);  // the plate
  EXPECT_TRUE(ob.carried[0].offset.isApprox(oa.carried[0].offset, 1e-7));
  // The file's world is the memory's at every instant, the carried crate's too.
  for (int k = 0; k <= 100; ++k) {
    const double t = a.duration() * k / 100.0;
    const WorldState sa = sample(w(), a, t), sb = sample(w(), b, t);
    EXPECT_TRUE(sb.objects[kCrate].isApprox(sa.objects[kCrate], 1e-6)) << t;
  }
  // Written again, it reads the same (the schema's numbers are stable).
  Coordinated again;
  again.trajectory = pf.trajectory;
  for (const auto& p : pf.plan) again.schedule.push_back(p);
  auto r2 = parse_plan(plan_json(w(), again), "plan.json", w());
  ASSERT_TRUE(std::holds_alternative<PlanFile>(r2));
  EXPECT_EQ(trajectories_json(w(), std::get<PlanFile>(r2).trajectory),
            trajectories_json(w(), pf.trajectory));
}

TEST_F(Lanes, RobotTracksKeepTheWaypointsAndTheMiddleOfBigTurns) {
  // Between two samples a robot moves as interpolate() makes it, so its track keeps only the
  // motion's waypoints — and, where the base turns by more than a quarter turn, one sample
  // half-way: a half turn from π to 0 goes the way interpolate() takes (round through -π/2),
  // in the plan file too, whose 8 decimals of π would send it the other way.
  const Config start = w().robots[kA].initial;
  const std::vector<Config> path{start, {0.5, 1, kPi, 0.7}, {0.5, 1, 0, 0.7}};
  const Coordinated c = coordinate(checker(), {step("(turn a)", {motion(kA, path)})});
  const RobotTrack& tr = c.trajectory.robots[kA];
  EXPECT_LT(tr.t.size(), 8u) << "dense samples in the track";
  double t1 = -1, t2 = -1;  // when the robot reaches the last two waypoints
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    if (tr.q[i] == path[1]) t1 = tr.t[i];
    if (tr.q[i] == path[2] && t2 < 0) t2 = tr.t[i];
  }
  ASSERT_GT(t1, 0);
  ASSERT_GT(t2, t1);
  int inside = 0;
  for (std::size_t i = 0; i < tr.t.size(); ++i)
    if (tr.t[i] > t1 && tr.t[i] < t2) {
      ++inside;
      EXPECT_NEAR(tr.q[i][2], -kPi / 2, 0.1);
    }
  EXPECT_EQ(inside, 1);
  const double mid = 0.5 * (t1 + t2);
  const Config q = sample(w(), c.trajectory, mid).robots[kA];
  EXPECT_NEAR(q[0], 0.5, 1e-9);
  EXPECT_NEAR(q[1], 1, 1e-9);
  EXPECT_NEAR(q[2], -kPi / 2, 0.05);
  // Through the plan file.
  auto read = parse_plan(plan_json(w(), c), "plan.json", w());
  ASSERT_TRUE(std::holds_alternative<PlanFile>(read)) << std::get<Diagnostic>(read).str();
  const Trajectory& back = std::get<PlanFile>(read).trajectory;
  for (double u : {0.25, 0.5, 0.75}) {
    const double t = t1 + u * (t2 - t1);
    const double yaw_mem = sample(w(), c.trajectory, t).robots[kA][2];
    const double yaw_file = sample(w(), back, t).robots[kA][2];
    EXPECT_NEAR(std::remainder(yaw_file - yaw_mem, 2 * kPi), 0, 1e-6) << u;
  }
  EXPECT_LT(sample(w(), back, t1 + 0.25 * (t2 - t1)).robots[kA][2], -kPi / 2);
}

/// The message of a plan text that must not load.
std::string error_of(const world::World& w, const std::string& text) {
  auto r = parse_plan(text, "bad.json", w);
  if (std::holds_alternative<PlanFile>(r)) return "loaded";
  return std::get<Diagnostic>(r).str();
}

TEST_F(Lanes, PlanFileErrorsAreLocated) {
  EXPECT_EQ(error_of(w(), "{\"schema\": \"asymov-plan/3\"}"),
            "bad.json:1:12: unknown plan schema; expected \"asymov-plan/2\" (or "
            "\"asymov-plan/1\")");
  EXPECT_EQ(error_of(w(), "[1, 2]"), "bad.json:1:1: expected a JSON object at the top level");
  const std::string head = "{\"schema\": \"asymov-plan/1\",\n \"trajectories\": {\"robots\": [\n";
  EXPECT_EQ(error_of(w(), head + "  {\"name\": \"zed\", \"t\": [0], \"q\": [[0, 0, 0, 0]]}]}}"),
            "bad.json:3:12: unknown robot 'zed'; expected a robot of the world");
  EXPECT_EQ(error_of(w(), head + "  {\"name\": \"a\", \"t\": [0], \"q\": [[0, 0, 0]]}]}}"),
            "bad.json:3:33: expected 4 numbers for a configuration, got 3");
  EXPECT_EQ(error_of(w(), head + "  {\"name\": \"a\", \"t\": [0, 2, 1],\n"
                                 "   \"q\": [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]]}]}}"),
            "bad.json:3:29: times must not decrease; expected a value >= the previous");
  EXPECT_NE(error_of(w(), head + "  {\"name\": \"a\", \"t\": [0], \"q\": [[0, 0, 0, 9]]}]}}")
                .find("bad.json:3:33: "),
            std::string::npos);  // lift 9 is out of bounds
  const std::string obj =
      "{\"schema\": \"asymov-plan/1\",\n \"trajectories\": {\"objects\": [\n"
      "  {\"name\": \"crate\", \"t\": [0], \"pose\": [[0, 3, 0.5, 1, 0, 0, 0]],\n";
  EXPECT_EQ(error_of(w(), obj + "   \"carried\": [{\"robot\": \"z\", \"from\": 0, \"to\": 1}]}]}}"),
            "bad.json:4:26: unknown robot 'z'; expected a robot of the world");
  EXPECT_EQ(error_of(w(), obj + "   \"carried\": [{\"robot\": \"a\", \"from\": 0, \"to\": 2},\n"
                                "                {\"robot\": \"b\", \"from\": 1, \"to\": 3}]}]}}"),
            "bad.json:5:17: carried intervals overlap or are out of order; expected 'from' >= "
            "the previous interval's 'to'");
  EXPECT_EQ(error_of(w(), obj + "   \"carried\": [{\"robot\": \"a\", \"from\": 2, \"to\": 1}]}]}}"),
            "bad.json:4:16: 'to' is before 'from'; expected from <= to");
  const std::string held = obj + "   \"carried\": [{\"robot\": \"a\", \"from\": 0, \"to\": 1";
  EXPECT_EQ(error_of(w(), held + ", \"link\": \"mast\",\n \"offset\": [0, 0, 0, 1, 0, 0, 0]}]}]}}"),
            "bad.json:4:59: unknown link 'mast'; expected a link of robot 'a'");
  EXPECT_EQ(error_of(w(), held + ", \"link\": \"forks\"}]}]}}"),
            "bad.json:4:16: a 'link' without an 'offset'; expected both or neither");
  EXPECT_EQ(error_of(w(), held + ", \"offset\": [0, 0, 0, 1, 0, 0, 0]}]}]}}"),
            "bad.json:4:16: an 'offset' without a 'link'; expected both or neither");
  EXPECT_EQ(error_of(w(), held + ", \"link\": \"forks\", \"offset\": [0, 0, 0, 2, 0, 0, 0]}]}]}}"),
            "bad.json:4:78: expected a unit quaternion (qw, qx, qy, qz)");
  EXPECT_EQ(error_of(w(), held + ", \"link\": \"forks\", \"offset\": [0, 0, 0, 1, 0, 0, 0]}]}]}}"),
            "loaded");
  const std::string not_json = error_of(w(), "{\"schema\": \"asymov-plan/1\",\n \"plan\": [}");
  EXPECT_EQ(not_json.rfind("bad.json:2:", 0), 0u) << not_json;
  EXPECT_NE(not_json.find("not valid JSON"), std::string::npos) << not_json;
}

TEST_F(Lanes, HeldObjectsFollowTheirLinkOrTheirRecordedPoses) {
  // a stands still holding the crate; the track records the crate at two poses 1 m apart. In a
  // schema-1 file (no link) those poses are followed; with the link and an offset the crate
  // stays on the plate, strictly inside the interval, and the recorded poses hold at its ends.
  const std::string head =
      "\"trajectories\": {\"robots\": [{\"name\": \"a\", \"t\": [0, 2], \"q\": [[0, 0, 0, "
      "0.7], [0, 0, 0, 0.7]]}],\n \"objects\": [{\"name\": \"crate\", \"t\": [0, 2],\n"
      "   \"pose\": [[0, 0, 1, 1, 0, 0, 0], [1, 0, 1, 1, 0, 0, 0]],\n"
      "   \"carried\": [{\"robot\": \"a\", \"from\": 0, \"to\": 2";
  auto read = [&](const std::string& schema, const std::string& hold) {
    auto r = parse_plan("{\"schema\": \"asymov-plan/" + schema + "\",\n " + head + hold + "}]}]}}",
                        "plan.json", w());
    EXPECT_TRUE(std::holds_alternative<PlanFile>(r)) << std::get<Diagnostic>(r).str();
    return std::get<PlanFile>(r).trajectory;
  };
  const Trajectory recorded = read("1", "");
  EXPECT_TRUE(sample(w(), recorded, 1)
                  .objects[kCrate]
                  .translation()
                  .isApprox(Eigen::Vector3d(0.5, 0, 1), 1e-12));
  const Trajectory on_link =
      read("2", ", \"link\": \"forks\", \"offset\": [0.5, 0, 0.1, 1, 0, 0, 0]");
  const std::vector<Pose> links = world::forward_kinematics(w().robots[kA], {0, 0, 0, 0.7});
  Pose offset = Pose::Identity();
  offset.translation() = Eigen::Vector3d(0.5, 0, 0.1);
  for (double t : {0.5, 1.0, 1.5})
    EXPECT_TRUE(sample(w(), on_link, t).objects[kCrate].isApprox(links[1] * offset, 1e-12)) << t;
  EXPECT_TRUE(sample(w(), on_link, 0).objects[kCrate].isApprox(at(0, 0, 1), 1e-12));
  EXPECT_TRUE(sample(w(), on_link, 2).objects[kCrate].isApprox(at(1, 0, 1), 1e-12));
}

TEST_F(Lanes, MissingPlanFileIsAnIoError) {
  auto r = read_plan("no/such/plan.json", w());
  ASSERT_TRUE(std::holds_alternative<Diagnostic>(r));
  EXPECT_EQ(std::get<Diagnostic>(r).exit_code(), ExitCode::MissingFile);
}

// --- coordination -----------------------------------------------------------------------------

TEST_F(Lanes, RobotsFarApartRunInParallel) {
  const auto steps = std::vector<PlanStep>{
      step("(goto a)", {motion(kA, {{-3, 3, 0, 0.61}, {-3, 1.5, 0, 0.61}})}),
      step("(goto b)", {motion(kB, {{3, -3, kPi / 2, 0}, {3, -1.5, kPi / 2, 0}})})};
  const Coordinated c = coordinate(checker(), steps);
  ASSERT_EQ(c.schedule.size(), 2u);
  EXPECT_EQ(c.schedule[0].start, 0);
  EXPECT_EQ(c.schedule[1].start, 0);
  EXPECT_NEAR(c.schedule[0].end, 1.5 / 0.5, 1e-12);  // swept distance / speed
  EXPECT_EQ(c.parallel_steps, 1);
  EXPECT_EQ(c.checks, 0) << "apart all along (their bounds): no synchronised check is needed";
  EXPECT_NEAR(c.trajectory.duration(), 3, 1e-12);
  EXPECT_NEAR(sample(w(), c.trajectory, 1.5).robots[kB][1], -2.25, 1e-9);

  CoordinationOptions sequential;
  sequential.parallel = false;
  const Coordinated s = coordinate(checker(), steps, sequential);
  EXPECT_NEAR(s.schedule[1].start, 3, 1e-12);
  EXPECT_EQ(s.parallel_steps, 0);
}

TEST_F(Lanes, CrossingMotionsAreSerialised) {
  const auto steps = std::vector<PlanStep>{
      step("(goto a)", {motion(kA, {{-3, 3, 0, 0.61}, {-3, -4.5, 0, 0.61}})}),
      step("(goto b)", {motion(kB, {{3, -3, kPi / 2, 0}, {-4.5, -3, kPi / 2, 0}})})};
  const Coordinated c = coordinate(checker(), steps);
  EXPECT_EQ(c.schedule[0].start, 0);
  EXPECT_NEAR(c.schedule[1].start, c.schedule[0].end, 1e-12);
  EXPECT_NEAR(c.schedule[1].start, 15, 1e-12);
  EXPECT_EQ(c.parallel_steps, 0);
  EXPECT_GT(c.checks, 0);  // their bounds meet: the instants are checked
  // b stands at its start while a crosses.
  EXPECT_EQ(sample(w(), c.trajectory, 10).robots[kB], (Config{3, -3, kPi / 2, 0}));
}

// The two start 8.5 m apart and meet only after 12 s: the instants before they can touch are
// skipped (time advancement on the bodies' boxes), the meeting is still found.
TEST_F(Lanes, RobotsThatMeetLateAreSerialisedWithoutCheckingTheInstantsBefore) {
  const auto steps = std::vector<PlanStep>{
      step("(goto a)", {motion(kA, {{-3, 3, 0, 0.61}, {-3, -4.5, 0, 0.61}})}),
      step("(goto b)", {motion(kB, {{3, -3, kPi / 2, 0}, {-4.5, -3, kPi / 2, 0}})})};
  const Coordinated c = coordinate(checker(), steps);
  EXPECT_NEAR(c.schedule[1].start, c.schedule[0].end, 1e-12);
  const CoordinationOptions o;
  const int instants = static_cast<int>(std::ceil(c.schedule[0].end / (o.resolution / o.speed)));
  EXPECT_GT(c.checks, 0);
  EXPECT_LT(c.checks, instants / 2) << "the first 12 s hold no instant where they can touch";
  // From farther away, and so later at the crossing, or nearer and sooner: whether they run
  // together or not, the coordinated trajectory holds no collision.
  for (double x : {3.5, 4.0, 4.5, 5.0, 2.0, 1.0}) {
    auto other = steps;
    other[1].motions[0].path.front() = {x, -3, kPi / 2, 0};
    const Coordinated o2 = coordinate(checker(), other);
    const ReplayResult r = replay(checker(), o2.trajectory, replay_step(w(), o2.trajectory, 0.01));
    EXPECT_TRUE(r.valid) << "b from x = " << x << ": " << r.message << " at t = " << r.time;
  }
}

TEST_F(Lanes, StepsApartBodyByBodyAreNotCheckedInstantByInstant) {
  // a and b run along the west and east sides in one step, c down the middle in another: the
  // bounds of the first step's bodies together hold c all along, but c stays 2 m from each
  // of them, so the instants need no check, and c runs beside them.
  const auto steps = std::vector<PlanStep>{
      step("(sides a b)", {motion(kA, {{-3, 3, 0, 0.61}, {-3, -3, 0, 0.61}}),
                           motion(kB, {{3, -3, kPi / 2, 0}, {3, 1.5, kPi / 2, 0}})}),
      step("(middle c)", {motion(kC, {{0.5, 2.45, kPi, 0}, {0.5, -3, kPi, 0}})})};
  const Coordinated c = coordinate(checker(), steps);
  EXPECT_EQ(c.schedule[1].start, 0.0);
  EXPECT_EQ(c.parallel_steps, 1);
  EXPECT_EQ(c.checks, 0);
  // Nearer (c's hand 2 cm from a's path): now each instant the boxes meet is checked.
  auto near = steps;
  near[1].motions[0].path = {{-2.07, 2.45, kPi, 0}, {-2.07, -3, kPi, 0}};
  near[1].motions[0].path.insert(near[1].motions[0].path.begin(), {0.5, 2.45, kPi, 0});
  const Coordinated n = coordinate(checker(), near);
  EXPECT_GT(n.checks, 0);
}

TEST_F(Lanes, AStepThatEndsOnAnEarlierStepsWayWaitsForIt) {
  // b comes later in plan order, is clear of a while both move, but stops where a passes
  // afterwards: it may not start before a is through.
  const auto steps =
      std::vector<PlanStep>{step("(goto a)", {motion(kA, {{-3, 3, 0, 0.61}, {-3, -4.5, 0, 0.61}})}),
                            step("(goto b)", {motion(kB, {{0, -3, kPi, 0}, {-3, -3, kPi, 0}})})};
  const Coordinated c = coordinate(checker(), steps);
  EXPECT_EQ(c.schedule[0].start, 0);
  EXPECT_NEAR(c.schedule[1].start, c.schedule[0].end, 1e-12);
  EXPECT_EQ(c.parallel_steps, 0);
  const ReplayResult r = replay(checker(), c.trajectory, replay_step(w(), c.trajectory, 0.01));
  EXPECT_TRUE(r.valid) << r.message << " at t = " << r.time;
}

TEST_F(Lanes, CausalOrderIsRespected) {
  const auto steps = std::vector<PlanStep>{
      step("(goto a)", {motion(kA, {{-3, 3, 0, 0.61}, {-3, 1.5, 0, 0.61}})}),
      step("(goto b)", {motion(kB, {{3, -3, kPi / 2, 0}, {3, -1.5, kPi / 2, 0}})}, {0}),
      // Unordered and far from both: starts with the step before it in plan order.
      step("(back a)", {motion(kA, {{-3, 1.5, 0, 0.61}, {-3, 2, 0, 0.61}})}, {0})};
  const Coordinated c = coordinate(checker(), steps);
  EXPECT_NEAR(c.schedule[1].start, c.schedule[0].end, 1e-12);
  EXPECT_NEAR(c.schedule[2].start, c.schedule[1].start, 1e-12);
  EXPECT_EQ(c.parallel_steps, 1);
}

TEST_F(Lanes, SameRobotNeverRunsTwoStepsAtOnce) {
  const auto steps = std::vector<PlanStep>{
      step("(goto a)", {motion(kA, {{-3, 3, 0, 0.61}, {-3, 1.5, 0, 0.61}})}),
      step("(goto a again)", {motion(kA, {{-3, 1.5, 0, 0.61}, {-3, 1, 0, 0.61}})})};
  const Coordinated c = coordinate(checker(), steps);
  EXPECT_NEAR(c.schedule[1].start, c.schedule[0].end, 1e-12);
  const RobotTrack& t = c.trajectory.robots[kA];
  for (std::size_t i = 1; i < t.t.size(); ++i) EXPECT_GE(t.t[i], t.t[i - 1]);
}

TEST_F(Lanes, CarriedObjectFollowsTheForks) {
  const std::vector<PlanStep> steps = pick_and_place();
  const Coordinated c = coordinate(checker(), steps);
  ASSERT_EQ(c.schedule.size(), 3u);
  const double e0 = c.schedule[0].end, e1 = c.schedule[1].end;
  EXPECT_NEAR(c.schedule[1].start, e0, 1e-12);
  const ObjectTrack& crate = c.trajectory.objects[kCrate];
  ASSERT_EQ(crate.carried.size(), 1u);
  EXPECT_EQ(crate.carried[0].robot, kA);
  EXPECT_NEAR(crate.carried[0].from, e0, 1e-12);
  EXPECT_NEAR(crate.carried[0].to, e1, 1e-12);

  // While a approaches, the crate stays on the stand.
  EXPECT_TRUE(sample(w(), c.trajectory, 0.5 * e0)
                  .objects[kCrate]
                  .isApprox(w().objects[kCrate].initial, 1e-12));
  // While carried, it is where the plate holds it, at every instant: its track keeps where
  // the carrying motion begins and ends, the interval the plate and the offset.
  EXPECT_EQ(crate.carried[0].link, 1);
  EXPECT_LT(crate.t.size(), 10u) << "dense samples in the carried crate's track";
  const world::Composition& hold = steps[1].motions[0].composition;
  EXPECT_TRUE(crate.carried[0].offset.isApprox(hold.attachments[0].transform, 1e-12));
  for (int k = 0; k <= 200; ++k) {
    const double t = e0 + (e1 - e0) * k / 200.0;
    const WorldState s = sample(w(), c.trajectory, t);
    EXPECT_TRUE(s.objects[kCrate].isApprox(crate_at(hold, s.robots[kA]), 1e-12)) << t;
  }
  // It turned with the robot, and rests where it was put.
  const Pose put = steps[1].changes[0].pose;
  const WorldState end = sample(w(), c.trajectory, c.trajectory.duration());
  EXPECT_TRUE(end.objects[kCrate].isApprox(put, 1e-9));
  EXPECT_NEAR(yaw_of(put), kPi / 2, 1e-9);
  EXPECT_NEAR(put.translation().z(), 0, 1e-9);
  EXPECT_EQ(end.robots[kA], (Config{1.5, 0.2, kPi / 2, 0.11}));
}

TEST_F(Lanes, ACarriedObjectIsPartOfItsCarrier) {
  // c, parked with its plate low and pointing west just south of the stand, raises its plate to
  // lift 0.6 and lowers it again: the plate (z 0.69 - 0.71 at the top) passes through the band
  // the carried crate sweeps (z 0.59 - 0.79) but stays under a's plate (0.79 - 0.81). So c's
  // wave, unordered, must wait for the carry when a holds the crate, and need not otherwise.
  auto plan = [&](bool with_crate) {
    const Config grasp{-0.56, 3, 0, 0.61};
    const world::Composition c =
        with_crate ? holding(kA, grasp, w().objects[kCrate].initial) : world::Composition{kA, {}};
    const std::vector<Config> carry{
        grasp, {-0.56, 3, 0, 0.7}, {-0.56, -2, 0, 0.7}, {-0.56, -2, 0, 0.11}};
    std::vector<StepChange> attach, detach;
    if (with_crate) {
      attach.push_back({StepChange::Kind::Attach, kCrate, kA, Pose::Identity()});
      detach.push_back({StepChange::Kind::Detach, kCrate, kA, crate_at(c, carry.back())});
    }
    const Config park = w().robots[kC].initial;
    Config up = park;
    up[3] = 0.6;
    return std::vector<PlanStep>{
        step("(approach a)", {motion(kA, {w().robots[kA].initial, grasp})}, {}, attach),
        step("(carry a)", {motion(kA, carry, c)}, {0}, detach),
        step("(wave c)", {motion(kC, {park, up, park})})};
  };
  const Coordinated with = coordinate(checker(), plan(true));
  EXPECT_NEAR(with.schedule[2].start, with.schedule[1].end, 1e-12);
  EXPECT_EQ(with.parallel_steps, 0);
  const ReplayResult r =
      replay(checker(), with.trajectory, replay_step(w(), with.trajectory, 0.01));
  EXPECT_TRUE(r.valid) << r.message << " at t = " << r.time;

  const Coordinated without = coordinate(checker(), plan(false));
  EXPECT_NEAR(without.schedule[2].start, without.schedule[1].start, 1e-12);
  EXPECT_EQ(without.parallel_steps, 1);

  // Run together regardless (as a schedule that ignored the crate would), they collide.
  Trajectory naive = with.trajectory;
  RobotTrack& wave = naive.robots[kC];
  const double shift = with.schedule[1].start - with.schedule[2].start;
  for (double& t : wave.t)
    if (t > 0) t += shift;
  const ReplayResult bad = replay(checker(), naive, replay_step(w(), naive, 0.01));
  ASSERT_FALSE(bad.valid);
  EXPECT_EQ(bad.message, "object 'crate' collides with link 'c/forks'");  // a's side first
  EXPECT_GT(bad.time, with.schedule[1].start);
  EXPECT_LT(bad.time, with.schedule[1].start + 2);
}

TEST_F(Lanes, CoordinationIsDeterministic) {
  const Coordinated a = coordinate(checker(), pick_and_place());
  const Coordinated b = coordinate(checker(), pick_and_place());
  EXPECT_EQ(trajectories_json(w(), a.trajectory), trajectories_json(w(), b.trajectory));
  EXPECT_EQ(a.checks, b.checks);
}

TEST_F(Lanes, MoveSlidesAnObjectOverItsStep) {
  PlanStep s = step("(push crate)", {});
  s.duration = 4;
  s.changes.push_back({StepChange::Kind::Move, kCrate, -1, at(0, 3.05, 0.5)});
  const Coordinated c = coordinate(checker(), {s});
  EXPECT_NEAR(c.schedule[0].end, 4, 1e-12);
  EXPECT_TRUE(sample(w(), c.trajectory, 2)
                  .objects[kCrate]
                  .translation()
                  .isApprox(Eigen::Vector3d(0, 3.025, 0.5), 1e-12));
  EXPECT_TRUE(c.trajectory.objects[kCrate].carried.empty());
}

TEST_F(Lanes, AnObjectSlidingStraightIsBoundedAllAlongItsSlide) {
  // The crate pushed along the stand (a translation) while a runs down the west side, 3 m
  // away: the hull of the crate's two ends holds it all along, so the steps are apart with no
  // instant checked, and run at once.
  PlanStep push = step("(push crate)", {});
  push.duration = 4;
  push.changes.push_back({StepChange::Kind::Move, kCrate, -1, at(0, 3.05, 0.5)});
  const auto steps = std::vector<PlanStep>{
      push, step("(goto a)", {motion(kA, {{-3, 3, 0, 0.61}, {-3, -3, 0, 0.61}})})};
  const Coordinated c = coordinate(checker(), steps);
  EXPECT_EQ(c.schedule[1].start, 0.0);
  EXPECT_EQ(c.parallel_steps, 1);
  EXPECT_EQ(c.checks, 0);
  // Turning as it slides, it is checked instant by instant (and still clear of a).
  auto turning = steps;
  turning[0].changes[0].pose = at(0, 3.05, 0.5, 0.3);
  const Coordinated t = coordinate(checker(), turning);
  EXPECT_EQ(t.schedule[1].start, 0.0);
  EXPECT_GT(t.checks, 0);
  // Its plate across the crate's way, b waits for the push to end.
  auto across = steps;
  across[1] = step("(cross b)", {motion(kB, {{-2, 3.05, 0, 0.5}, {2, 3.05, 0, 0.5}})});
  const Coordinated x = coordinate(checker(), across);
  EXPECT_NEAR(x.schedule[1].start, x.schedule[0].end, 1e-12);
  EXPECT_GT(x.checks, 0);
}

// --- replay -----------------------------------------------------------------------------------

TEST_F(Lanes, ReplayPassesCoordinatedPlans) {
  for (const auto& steps :
       {pick_and_place(),
        std::vector<PlanStep>{
            step("(goto a)", {motion(kA, {{-3, 3, 0, 0.61}, {-3, -4.5, 0, 0.61}})}),
            step("(goto b)", {motion(kB, {{3, -3, kPi / 2, 0}, {-4.5, -3, kPi / 2, 0}})})}}) {
    const Coordinated c = coordinate(checker(), steps);
    const double dt = replay_step(w(), c.trajectory, 0.01);
    EXPECT_LE(dt, 0.01 / 0.5 + 1e-9);  // at least the coordination's speed
    EXPECT_GT(dt, 0.002);
    const ReplayResult r = replay(checker(), c.trajectory, dt);
    EXPECT_TRUE(r.valid) << r.message << " at t = " << r.time;
    EXPECT_GT(r.instants, static_cast<int>(c.trajectory.duration() / dt));
  }
}

TEST_F(Lanes, ReplayFindsRobotsThatMeet) {
  // The crossing motions of CrossingMotionsAreSerialised, both from t = 0 (as a naive
  // schedule would have them): the bodies meet when both are near (-3, -3), at t ≈ 11.2 s.
  Trajectory tr = standing(w());
  tr.robots[kA] = {kA, {0, 15}, {{-3, 3, 0, 0.61}, {-3, -4.5, 0, 0.61}}};
  tr.robots[kB] = {kB, {0, 15}, {{3, -3, kPi / 2, 0}, {-4.5, -3, kPi / 2, 0}}};
  const ReplayResult r = replay(checker(), tr, replay_step(w(), tr, 0.01));
  ASSERT_FALSE(r.valid);
  EXPECT_GT(r.time, 11.0);
  EXPECT_LT(r.time, 11.3);
  EXPECT_EQ(r.report.a.kind, world::BodyRef::Kind::Link);
  EXPECT_EQ(r.report.b.kind, world::BodyRef::Kind::Link);
  EXPECT_EQ(r.message, "link 'a/body' collides with link 'b/body'");
}

TEST_F(Lanes, ReplaySeesWhatRobotsCarry) {
  // a carries the crate towards the stand: at lift 0.55 the crate's bottom (z 0.44) is below
  // the stand's top (0.5) and hits it first (the plate and the robot pass clear); at lift 0.7
  // it passes over.
  // Either way a track may hold it: its poses recorded all along (a schema-1 file), or the
  // plate's link and the offset, with only the ends recorded.
  for (const bool on_link : {false, true})
    for (const double lift : {0.55, 0.7}) {
      const Config q0{-2, 3, 0, lift}, q1{-0.6, 3, 0, lift};
      const world::Composition c = holding(kA, q0, at(-2 + 0.56, 3, lift - 0.11));
      Trajectory tr = standing(w());
      tr.robots[kA] = {kA, {0, 2.8}, {q0, q1}};
      ObjectTrack& o = tr.objects[kCrate];
      o.t.clear();
      o.pose.clear();
      const int n = on_link ? 1 : 70;
      for (int k = 0; k <= n; ++k) {
        const double s = static_cast<double>(k) / n;
        o.t.push_back(2.8 * s);
        o.pose.push_back(crate_at(c, world::interpolate(w().robots[kA], q0, q1, s)));
      }
      o.carried = {
          {kA, 0, 2.8, on_link ? 1 : -1, on_link ? c.attachments[0].transform : Pose::Identity()}};
      SCOPED_TRACE(on_link ? "on its link" : "recorded poses");
      const ReplayResult r = replay(checker(), tr, replay_step(w(), tr, 0.005));
      if (lift < 0.6) {
        ASSERT_FALSE(r.valid);
        EXPECT_EQ(r.message, "object 'crate' collides with static body 'stand'");
        // The crate's front face (robot x + 0.66) reaches the stand (x -0.2) at robot x -0.86.
        EXPECT_NEAR(r.time, 2.8 * (-0.86 + 2) / 1.4, 0.03);
      } else {
        EXPECT_TRUE(r.valid) << r.message << " at t = " << r.time;
      }
    }
}

TEST_F(Lanes, ReplayStepCountsWhatARobotHoldsOnALink) {
  // a turns a quarter turn on the spot holding the crate on its plate, 0.56 m ahead: the crate
  // sweeps faster than the robot's own bodies, and the step must follow it, though its track
  // records only where the turn begins and ends.
  const Config q0{0, 0, 0, 0.7}, q1{0, 0, kPi / 2, 0.7};
  const world::Composition c = holding(kA, q0, at(0.56, 0, 0.59));
  Trajectory tr = standing(w());
  tr.robots[kA] = {kA, {0, 1}, {q0, q1}};
  tr.objects[kCrate] = {kCrate, {0, 1}, {crate_at(c, q0), crate_at(c, q1)}, {}};
  const double alone = replay_step(w(), tr, 0.01);
  tr.objects[kCrate].carried = {{kA, 0, 1, 1, c.attachments[0].transform}};
  const double holding_it = replay_step(w(), tr, 0.01);
  EXPECT_LT(holding_it, alone);
  // No point of the crate moves more than 0.01 between two instants of that step.
  const double h = holding_it;
  for (double t = 0; t + h <= 1; t += h) {
    const Pose a = sample(w(), tr, t).objects[kCrate], b = sample(w(), tr, t + h).objects[kCrate];
    EXPECT_LE((a.translation() - b.translation()).norm(), 0.01 + 1e-9) << t;
  }
}

TEST_F(Lanes, ReplayFindsARobotInAnObjectAndAnObjectInTheStand) {
  // a drives east with its plate (z 0.59 - 0.61) through the crate (0.5 - 0.7): the plate's
  // tip (x + 0.71) meets the crate (x -0.1) at x = -0.81, before a's body meets the stand.
  Trajectory tr = standing(w());
  tr.robots[kA] = {kA, {0, 10}, {{-3, 3, 0, 0.5}, {2, 3, 0, 0.5}}};
  ReplayResult r = replay(checker(), tr, replay_step(w(), tr, 0.01));
  ASSERT_FALSE(r.valid);
  EXPECT_EQ(r.message, "link 'a/forks' collides with object 'crate'");
  EXPECT_NEAR(r.time, 10 * (-0.81 + 3) / 5, 0.03);

  // A resting object that slides into the stand's side.
  Trajectory slide = standing(w());
  slide.objects[kCrate] = {kCrate, {0, 1}, {at(0, 3, 0.5), at(0, 3, 0.3)}, {}};
  r = replay(checker(), slide, replay_step(w(), slide, 0.01));
  ASSERT_FALSE(r.valid);
  EXPECT_EQ(r.message, "object 'crate' collides with static body 'stand'");
  EXPECT_GT(r.time, 0);
}

}  // namespace
}  // namespace asymov::trajectory
