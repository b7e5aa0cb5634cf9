// Meshes through assimp, read the way OMPL.app reads them (../shared/benchmarks/omplapp):
// every mesh's vertices are transformed by the product of its node's transforms from the root
// (Triangulate + JoinIdenticalVertices; never PreTransformVertices). Only the formats we
// document are accepted: STL, OBJ, DAE, glTF/GLB, PLY — by extension, and the import runs
// with only the importers of that extension registered (assimp would otherwise try its ~40
// others on a file its extension's importer does not recognise).
//
// assimp's importers are not ours to fix, so by default a mesh is imported in a child process
// (fork, no exec) with its address space limited (MeshLimits::importer_memory_mb) and its time
// bounded (importer_timeout_s); it sends the triangles back over a pipe. A crash, an
// out-of-memory or a hang inside assimp becomes a Diagnostic (`FILE: the mesh importer crashed
// (signal 11, SIGSEGV)`) and the calling process — the editor with unsaved edits — goes on.
// The child closes every inherited descriptor but its pipe, runs nothing but the import and
// leaves with _exit. Counts are checked in the child before anything is copied and again in
// the parent before anything is allocated: a mesh over the triangle or vertex limit never
// reaches the collision models.
//
// assimp's logger is global state: this file is the one place that touches it (it never
// attaches one), and each load uses its own Importer, so loads are safe from two threads.
//
// Test hooks, honoured in the child process only (never in process): when
// ASYMOV_TEST_MESH_IMPORTER_CRASH is set, the child importing a file whose path contains its
// value raises SIGSEGV; ASYMOV_TEST_MESH_IMPORTER_HANG likewise makes it wait forever.
#pragma once

#include <algorithm>
#include <cstdint>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <variant>

#include "common/diagnostic.hpp"
#include "world/world.hpp"

namespace asymov::world {

/// Largest mesh file accepted (a documented limit; larger files get ExitCode::InputTooLarge).
inline constexpr std::uintmax_t kMaxMeshFileBytes = 256ull << 20;
/// Largest vertex coordinate accepted, in the file's units (documented).
inline constexpr double kMaxMeshCoordinate = 1e6;

/// The documented limits of a mesh import (README "Limits"). Defaults, overridden by the
/// environment in default_mesh_limits(): ASYMOV_MESH_MAX_TRIANGLES,
/// ASYMOV_MESH_MAX_WORLD_TRIANGLES, ASYMOV_MESH_IMPORT_MEMORY_MB, ASYMOV_MESH_IMPORT_TIMEOUT_S,
/// ASYMOV_MESH_IMPORT_INPROCESS=1.
struct MeshLimits {
  /// Triangles in one mesh file; vertices may be 3x as many. ~400 bytes per triangle once the
  /// collision model is built: the default keeps one mesh under ~1 GB.
  std::uint64_t max_triangles = 2'000'000;
  /// Triangles of all the meshes one world places together (each shape that names a mesh,
  /// collision or visual, URDF links and OMPL.app meshes included), checked by the world
  /// loaders at the shape that passes it.
  std::uint64_t max_world_triangles = 5'000'000;
  /// Address space the importer process may add to what it inherits, in MiB (0: no limit).
  /// Not applied under ASan or TSan, whose shadow memory needs more.
  std::uint64_t importer_memory_mb = 4096;
  /// Wall-clock time of one import before the importer is killed (0: no limit).
  double importer_timeout_s = 120;
  /// Import in a child process (true) or in this process (false: for debugging in gdb).
  bool isolate = true;

  /// Vertex indices are 32-bit.
  std::uint64_t max_vertices() const {
    return std::min<std::uint64_t>(3 * max_triangles, 0xffffffffull);
  }
};

/// The defaults with the environment's overrides (a malformed value is ignored).
MeshLimits default_mesh_limits();

/// Loads one mesh file. The diagnostic names `path`; callers wrap it with the location of the
/// document that named the file.
std::variant<std::shared_ptr<const TriMesh>, Diagnostic> load_mesh(
    const std::string& path, const MeshLimits& limits = default_mesh_limits());

/// The message when `total` triangles placed in one world are over the world limit; nothing
/// when they are not. The world loaders add it at the shape that passed the limit.
std::optional<std::string> world_triangles_over(std::uint64_t total, const MeshLimits& limits);

/// True when the extension is one we read.
bool is_supported_mesh(const std::string& path);

namespace detail {
/// The parent's side of the importer process's pipe: decodes a reply read from `fd` to its end
/// (a header, then a message or the vertices and triangles) into a mesh checked against
/// `limits` (counts, vertex indices, finite vertices), or a diagnostic. For the fuzz target
/// (tests/fuzz/fuzz_mesh_file.cpp); load_mesh uses it with the child's pipe.
std::variant<std::shared_ptr<const TriMesh>, Diagnostic> read_importer_reply(
    int fd, const std::string& path, const MeshLimits& limits);
}  // namespace detail

/// Loads each file once per cache (keyed by canonical path), failures included. Thread-safe:
/// a thread asking for a file another thread is loading waits for that load and gets the
/// same mesh.
class MeshCache {
 public:
  using Result = std::variant<std::shared_ptr<const TriMesh>, Diagnostic>;
  MeshCache() : limits_(default_mesh_limits()) {}
  explicit MeshCache(const MeshLimits& limits) : limits_(limits) {}
  Result get(const std::string& path);
  const MeshLimits& limits() const { return limits_; }

 private:
  MeshLimits limits_;
  std::mutex mu_;
  std::map<std::string, std::shared_future<Result>> meshes_;
};

}  // namespace asymov::world
