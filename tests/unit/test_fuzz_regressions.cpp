// Replays every input of tests/data/fuzz/TARGET/ through the fuzz harness of TARGET
// (tests/fuzz/harness.cpp, built here without libFuzzer or sanitizers): each must end as a
// parse or a clean, located error — the harness aborts otherwise. Then the inputs the fuzzers
// found, one by one, with the error they must give now.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../fuzz/harness.hpp"
#include "hybrid/model.hpp"
#include "trajectory/trajectory.hpp"
#include "world/scenario.hpp"

namespace fs = std::filesystem;
using namespace asymov;

namespace {

const std::string kFuzzData = std::string(ASYMOV_TEST_DATA) + "/fuzz";

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string fuzz_input(const std::string& rel) {
  return read(kFuzzData + "/" + rel);
}

const world::World& forklifts() {
  static const world::World w = [] {
    world::MeshCache meshes;
    auto sc = world::load_scenario(
        std::string(ASYMOV_SOURCE_DIR) + "/assets/scenarios/forklifts-blocked/scenario.yaml",
        meshes);
    return std::get<world::Scenario>(sc).world;
  }();
  return w;
}

std::string links_error(const std::string& rel) {
  auto r = hybrid::parse_links(fuzz_input(rel), "l.yaml", forklifts());
  const auto* ds = std::get_if<std::vector<Diagnostic>>(&r);
  return ds && !ds->empty() ? (*ds)[0].str() : "(no error)";
}

std::string plan_error(const std::string& rel) {
  auto r = trajectory::parse_plan(fuzz_input(rel), "p.json", forklifts());
  const auto* d = std::get_if<Diagnostic>(&r);
  return d ? d->str() : "(no error)";
}

}  // namespace

TEST(FuzzRegressions, EveryInputReplaysCleanly) {
  int replayed = 0;
  for (const auto& t : fuzz::targets()) {
    const fs::path dir = kFuzzData + "/" + t;
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir)) {
      if (!e.is_regular_file()) continue;
      SCOPED_TRACE(e.path().string());
      ASSERT_TRUE(fuzz::run(t, read(e.path())));  // aborts on a broken contract
      ++replayed;
    }
  }
  EXPECT_GT(replayed, 0) << "no input under " << kFuzzData;
  for (const auto& e : fs::directory_iterator(kFuzzData)) {
    if (!e.is_directory()) continue;
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == "cli" || fuzz::run(name, "")) << "unknown target folder " << name;
  }
}

// Found by fuzz_links_yaml: a missing key read as an unlocated "invalid node" (yaml-cpp's
// exception for reading the mark of a missing node).
TEST(FuzzRegressions, LinksMissingKeyIsLocated) {
  EXPECT_EQ(links_error("links_yaml/composition-without-robot.yaml"),
            "l.yaml:2:5: missing 'robot'; expected the composition's world robot");
  EXPECT_EQ(links_error("links_yaml/fact-without-fact.yaml"),
            "l.yaml:2:5: missing 'fact'; expected a fact such as \"(door-open)\"");
}

// Found by fuzz_plan_json: need() assigned to a kept YAML::Node, which throws InvalidNode for a
// missing key (unlocated "invalid node") and rebinds the node it held before.
TEST(FuzzRegressions, PlanMissingKeyIsLocated) {
  EXPECT_EQ(plan_error("plan_json/action-without-action.json"),
            "p.json:2:11: missing 'action'; expected the ground action as text");
  EXPECT_EQ(plan_error("plan_json/second-action-without-start.json"),
            "p.json:3:11: missing 'start'; expected a time in seconds");
}

// Found by fuzz_world_yaml / fuzz_plan_json / fuzz_scenario_yaml: an empty document had no
// location; a NUL byte in a scenario neither.
TEST(FuzzRegressions, EmptyAndBinaryInputsAreLocated) {
  EXPECT_EQ(plan_error("plan_json/empty.json"),
            "p.json:1:1: expected a JSON object at the top level");
  world::MeshCache meshes;
  auto w = world::parse_world("", "w.yaml", meshes);
  ASSERT_TRUE(std::holds_alternative<world::Diagnostics>(w));
  EXPECT_EQ(std::get<world::Diagnostics>(w)[0].str(),
            "w.yaml:1:1: expected a YAML map at the top level, got nothing");
  const std::string nul = kFuzzData + "/scenario_yaml/nul-byte.yaml";
  auto s = world::load_scenario(nul, meshes);
  ASSERT_TRUE(std::holds_alternative<world::Diagnostics>(s));
  EXPECT_EQ(std::get<world::Diagnostics>(s)[0].str(),
            nul + ":2:9: binary data; expected a YAML text file");
}
