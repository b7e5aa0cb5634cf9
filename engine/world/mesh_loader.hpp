// Meshes through assimp, read the way OMPL.app reads them (../shared/benchmarks/omplapp):
// every mesh's vertices are transformed by the product of its node's transforms from the root
// (Triangulate + JoinIdenticalVertices; never PreTransformVertices). Only the formats we
// document are accepted, by extension: STL, OBJ, DAE, glTF/GLB, PLY. assimp's logger is global
// state: this file is the one place that touches it (it never attaches one), and each load
// uses its own Importer, so loads are safe from two threads.
#pragma once

#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <variant>

#include "common/diagnostic.hpp"
#include "world/world.hpp"

namespace asymov::world {

/// Largest mesh file accepted (a documented limit; larger files get ExitCode::InputTooLarge).
inline constexpr std::uintmax_t kMaxMeshFileBytes = 256ull << 20;

/// Loads one mesh file. The diagnostic names `path`; callers wrap it with the location of the
/// document that named the file.
std::variant<std::shared_ptr<const TriMesh>, Diagnostic> load_mesh(const std::string& path);

/// True when the extension is one we read.
bool is_supported_mesh(const std::string& path);

/// Loads each file once per cache (keyed by canonical path), failures included. Thread-safe:
/// a thread asking for a file another thread is loading waits for that load and gets the
/// same mesh.
class MeshCache {
 public:
  using Result = std::variant<std::shared_ptr<const TriMesh>, Diagnostic>;
  Result get(const std::string& path);

 private:
  std::mutex mu_;
  std::map<std::string, std::shared_future<Result>> meshes_;
};

}  // namespace asymov::world
