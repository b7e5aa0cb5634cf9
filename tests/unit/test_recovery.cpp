// The editor's crash recovery of unsaved work (ui/editor/world_edit.hpp) and the limits of its
// own files (settings, scripts): no GL, no window.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "editor/script.hpp"
#include "editor/settings.hpp"
#include "editor/world_edit.hpp"
#include "temp_dir.hpp"
#include "world/scenario.hpp"

namespace fs = std::filesystem;
using namespace asymov;
using namespace asymov::ui;

namespace {

using test::TempDir;

const char* kWorld = R"(name: tiny
robots:
  - name: bot
    base: planar
    bounds: {x: [-5, 5], y: [-5, 5]}
    links:
      - name: body
        shapes: [{box: [0.5, 0.5, 0.5]}]
objects:
  - name: crate
    pose: {xyz: [1, 0, 0.25]}
    shapes: [{box: [0.5, 0.5, 0.5]}]
)";

world::World tiny_world(const TempDir& t) {
  world::MeshCache meshes;
  auto r = world::parse_world(kWorld, t.path("world.yaml"), meshes);
  if (auto* d = std::get_if<world::Diagnostics>(&r)) throw std::runtime_error(d->front().str());
  return std::get<world::World>(r);
}

}  // namespace

TEST(Recovery, UnsavedEditsSurviveASessionThatDied) {
  TempDir t("asymov-recovery");
  const world::World w = tiny_world(t);
  const std::string wf = t.file("world.yaml", kWorld);
  const std::string dir = t.path("recovery");
  WorldEdits e;
  world::Pose p = world::Pose::Identity();
  p.translation() = Eigen::Vector3d(2, -1, 0.25);
  p.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  e.objects[0] = p;
  e.robots[0] = {1, 2, 0.3};
  {
    RecoveryKeeper k(dir);
    k.update(&w, wf, e, {{t.path("problem.pddl"), "(define (problem x))"}}, 10.0);
    ASSERT_TRUE(fs::exists(recovery_file(dir, wf)));
    // The session dies here: no remove().
  }
  RecoveryKeeper next(dir);
  std::string err;
  const auto r = next.take(wf, err);
  ASSERT_TRUE(r) << err;
  EXPECT_TRUE(err.empty()) << err;
  WorldEdits back;
  EXPECT_EQ(apply_recovery(*r, w, back), 2);
  ASSERT_EQ(back.objects.count(0), 1u);
  EXPECT_TRUE(back.objects[0].isApprox(p, 1e-12));
  EXPECT_EQ(back.robots[0], (world::Config{1, 2, 0.3}));
  ASSERT_EQ(r->docs.size(), 1u);
  EXPECT_EQ(r->docs[0].second, "(define (problem x))");
  // Once per session and world.
  EXPECT_FALSE(next.take(wf, err));
}

TEST(Recovery, TheFileIsRemovedWhenNothingIsUnsavedOrOnANormalQuit) {
  TempDir t("asymov-recovery");
  const world::World w = tiny_world(t);
  const std::string wf = t.file("world.yaml", kWorld);
  const std::string dir = t.path("recovery");
  RecoveryKeeper k(dir);
  WorldEdits e;
  e.robots[0] = {0, 0, 1};
  k.update(&w, wf, e, {}, 1.0);
  ASSERT_TRUE(fs::exists(recovery_file(dir, wf)));
  e.clear();
  k.update(&w, wf, e, {}, 1.2);  // throttled: not yet
  EXPECT_TRUE(fs::exists(recovery_file(dir, wf)));
  k.update(&w, wf, e, {}, 1.6);
  EXPECT_FALSE(fs::exists(recovery_file(dir, wf)));
  e.robots[0] = {0, 0, 1};
  k.update(&w, wf, e, {}, 2.5);
  ASSERT_TRUE(fs::exists(recovery_file(dir, wf)));
  k.remove();
  EXPECT_FALSE(fs::exists(recovery_file(dir, wf)));
  EXPECT_FALSE(RecoveryKeeper().enabled());  // headless: no folder, nothing written
}

TEST(Recovery, BrokenOrHostileRecoveryFilesAreIgnored) {
  TempDir t("asymov-recovery");
  const world::World w = tiny_world(t);
  const std::string wf = t.file("world.yaml", kWorld);
  std::string err;
  EXPECT_FALSE(read_recovery(t.file("a.json", "not json"), err));
  EXPECT_NE(err.find("not a recovery file"), std::string::npos) << err;
  // Non-finite, huge or misshapen values are dropped; unknown names do not apply.
  const std::string abs = fs::absolute(wf).lexically_normal().string();
  const auto r =
      read_recovery(t.file("b.json", R"({"schema": "asymov-recovery/1", "world_file": ")" + abs +
                                         R"(", "objects": {"crate": [1e300, 0, 0, 0, 0, 0, 1],
                             "ghost": [0, 0, 0, 0, 0, 0, 1]},
                           "robots": {"bot": [0, 0], "other": [1, 2, 3]}})"),
                    err);
  ASSERT_TRUE(r) << err;
  WorldEdits e;
  EXPECT_EQ(apply_recovery(*r, w, e), 0);  // crate too far, bot of the wrong dof, ghost unknown
  EXPECT_TRUE(e.empty());
}

TEST(EditorLimits, SettingsAreClampedAndBounded) {
  TempDir t("asymov-recovery");
  std::string err;
  Settings s =
      load_settings(t.file("s.json", R"({"left_width": 1e300, "step_n": -5, "timeline_speed": 1e9,
                          "camera": {"scenario": "x", "eye": [1e300, 0, 0], "target": [0, 0, 0],
                                     "fov": 1e9}})"),
                    err);
  EXPECT_TRUE(err.empty()) << err;
  EXPECT_EQ(s.left_width, 2000.0f);
  EXPECT_EQ(s.step_n, 1);
  EXPECT_EQ(s.timeline_speed, 8.0f);
  EXPECT_FALSE(s.camera_saved);  // an eye at 1e300 is no camera
  EXPECT_LE(s.camera_fov, 179.0f);
  // Over 1 MiB: the defaults, and a message naming the file and the limit.
  const std::string big =
      t.file("big.json", "{\"recent\": [\"" + std::string(2 << 20, 'a') + "\"]}");
  s = load_settings(big, err);
  EXPECT_NE(err.find("over the limit of 1 MiB"), std::string::npos) << err;
  EXPECT_TRUE(s.recent.empty());
}

TEST(EditorLimits, ScriptNumbersAreFiniteAndBounded) {
  for (const char* bad : {"scrub nan", "scrub inf", "move-object crate 1e300 0 0", "run -inf",
                          "run-steps 99999999999999", "frames 100000000"}) {
    const auto r = parse_script(bad);
    ASSERT_TRUE(std::holds_alternative<std::string>(r)) << bad;
    EXPECT_NE(std::get<std::string>(r).find("--do: command 1"), std::string::npos)
        << std::get<std::string>(r);
  }
  EXPECT_TRUE(std::holds_alternative<std::vector<ScriptCommand>>(
      parse_script("scrub 30; move-object crate 1 2 0.25 0.5; frames 10")));
}
