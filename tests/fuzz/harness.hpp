// The fuzz harnesses: one function per reader, fed the raw bytes of one input. Shared by the
// libFuzzer targets (fuzz_<reader>.cpp, ASYMOV_FUZZ=ON) and by the regression replay of
// tests/data/fuzz/ in the normal build (tests/unit/test_fuzz_regressions.cpp), so a crashing
// input replays through exactly the code that found it.
//
// Each harness checks the readers' contract and calls std::abort() when it is broken: an input
// either parses or comes back as a non-empty list of diagnostics, each with a message, and each
// about the input itself located at a line >= 1. No harness reads a file outside its own
// temporary folder: text that names files (meshes, URDFs, a world) has every '/' and '\' replaced
// by '_', so every name resolves inside that folder, which holds two tiny meshes and nothing
// else.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace asymov::fuzz {

/// The targets, by name (`pddl_domain`, ... — the folder names under tests/data/fuzz/).
const std::vector<std::string>& targets();

/// Runs the harness `target` on `data`; false when there is no such target.
bool run(const std::string& target, std::string_view data);

void pddl_domain(std::string_view data);
/// A domain and a problem separated by kProblemSeparator; without it, the problem against the
/// forklifts domain of assets/.
void pddl_problem(std::string_view data);
void world_yaml(std::string_view data);
void scenario_yaml(std::string_view data);
/// A links file against the forklifts-blocked world (then bound to its domain and problem).
void links_yaml(std::string_view data);
void omplapp_cfg(std::string_view data);
/// A plan file against the forklifts-blocked world.
void plan_json(std::string_view data);
/// The mesh loading path that is ours (assimp's importers are not fuzzed: they run in the
/// importer process, whose crash is a diagnostic). The first byte chooses: even, the rest is a
/// mesh file named by kMeshNames[byte / 2 % size] (extension and size filtering, the pipe
/// from the importer process); odd, the rest is the importer process's reply itself
/// (world::detail::read_importer_reply). A mesh that comes back must hold the loader's
/// promises (triangles, indices in range, finite vertices within +-1e6, counts within the
/// limits); it is then scaled into a world (by the second byte) and its collision model built.
void mesh_file(std::string_view data);
inline constexpr const char* kMeshNames[] = {
    "m.obj", "m.stl", "m.ply", "m.dae", "m.gltf", "m.glb", "M.OBJ", "m.Stl",
    "m.3ds", "m.txt", "m",     ".obj",  "m.obj.", "m.fbx", "m.x",   "m.blend"};

/// A PDDL comment line: what comes before it is the domain, after it the problem.
inline constexpr std::string_view kProblemSeparator = "\n;;@@problem@@\n";

}  // namespace asymov::fuzz
