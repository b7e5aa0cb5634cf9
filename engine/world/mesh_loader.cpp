#include "world/mesh_loader.hpp"

#include <assimp/BaseImporter.h>
#include <assimp/importerdesc.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <new>
#include <optional>
#include <sstream>
#include <system_error>
#include <vector>

#include "common/env_number.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define ASYMOV_MESH_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define ASYMOV_MESH_SANITIZED 1
#endif
#endif

namespace asymov::world {

namespace fs = std::filesystem;

namespace {

using Result = std::variant<std::shared_ptr<const TriMesh>, Diagnostic>;

std::string lower_ext(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

Diagnostic io_error(const std::string& path, const std::string& msg,
                    Diagnostic::Kind k = Diagnostic::Kind::Io) {
  return Diagnostic::at(k, path, 0, 0, msg);
}

std::string count_str(std::uint64_t n) {
  // Built by appends: an insert here trips GCC 12's -Wrestrict false positive.
  const std::string d = std::to_string(n);
  std::string s;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (i > 0 && (d.size() - i) % 3 == 0) s += ' ';
    s += d[i];
  }
  return s;
}

/// Leaves only the importers that list `ext` (no dot) among their extensions, so a file that
/// its extension's importer does not recognise fails instead of reaching another one.
void restrict_importers(Assimp::Importer& imp, const std::string& ext) {
  std::vector<Assimp::BaseImporter*> others;
  for (std::size_t i = 0; i < imp.GetImporterCount(); ++i) {
    const aiImporterDesc* d = imp.GetImporterInfo(i);
    bool lists = false;
    if (d && d->mFileExtensions) {
      std::istringstream words(d->mFileExtensions);
      for (std::string w; words >> w;) {
        std::transform(w.begin(), w.end(), w.begin(),
                       [](unsigned char c) { return std::tolower(c); });
        lists = lists || w == ext;
      }
    }
    if (!lists) others.push_back(imp.GetImporter(i));
  }
  // Unregistered importers are ours to delete (the Importer deletes only registered ones).
  for (Assimp::BaseImporter* o : others)
    if (o && imp.UnregisterLoader(o) == aiReturn_SUCCESS) delete o;
}

/// The nodes of the hierarchy with their transform products from the root (the OMPL.app
/// convention; see the header), depth-first, without recursion: a deep hierarchy cannot
/// exhaust the stack.
template <class F>
void walk(const aiScene* sc, F&& f) {
  std::vector<std::pair<const aiNode*, aiMatrix4x4>> stack{{sc->mRootNode, aiMatrix4x4()}};
  while (!stack.empty()) {
    auto [node, parent] = stack.back();
    stack.pop_back();
    const aiMatrix4x4 m = parent * node->mTransformation;
    if (!f(node, m)) return;
    for (unsigned c = node->mNumChildren; c-- > 0;) stack.emplace_back(node->mChildren[c], m);
  }
}

/// The import itself, in whichever process runs it.
Result import_here(const std::string& path, const MeshLimits& lim) {
  Assimp::Importer imp;
  restrict_importers(imp, lower_ext(path).substr(1));
  // Drop what we never use so that broken normals or UVs cannot fail a load.
  imp.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TEXCOORDS |
                                                     aiComponent_COLORS |
                                                     aiComponent_TANGENTS_AND_BITANGENTS);
  // Read without post-processing first: the counts are checked before Triangulate and
  // JoinIdenticalVertices build anything (a file may declare ten million faces).
  const aiScene* sc = imp.ReadFile(path, 0);
  const auto read_failed = [&] {
    const std::string why = imp.GetErrorString();
    // assimp catches std::bad_alloc itself and reports it as a failed read.
    if (why.find("bad_alloc") != std::string::npos) throw std::bad_alloc();
    return io_error(path, "cannot read mesh: " + why, Diagnostic::Kind::Syntax);
  };
  if (!sc || !sc->mRootNode) return read_failed();
  const auto over = [&](std::uint64_t v, std::uint64_t t) -> std::optional<Diagnostic> {
    if (t > lim.max_triangles)
      return io_error(path,
                      "mesh has more than " + count_str(lim.max_triangles) +
                          " triangles (the limit; ASYMOV_MESH_MAX_TRIANGLES); expected a "
                          "simplified collision mesh",
                      Diagnostic::Kind::Limit);
    if (v > lim.max_vertices())
      return io_error(path,
                      "mesh has more than " + count_str(lim.max_vertices()) +
                          " vertices (3x the triangle limit); expected a simplified collision "
                          "mesh",
                      Diagnostic::Kind::Limit);
    return std::nullopt;
  };
  {
    std::uint64_t v = 0, t = 0;
    for (unsigned i = 0; i < sc->mNumMeshes; ++i)
      if (const aiMesh* m = sc->mMeshes[i]) {
        v += m->mNumVertices;
        t += m->mNumFaces;
      }
    if (auto d = over(v, t)) return *d;
  }
  sc = imp.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                               aiProcess_RemoveComponent | aiProcess_ValidateDataStructure);
  if (!sc || !sc->mRootNode) return read_failed();
  // Counts first, before anything is copied (a mesh referenced by several nodes counts each
  // time it is placed).
  std::uint64_t verts = 0, tris = 0;
  walk(sc, [&](const aiNode* node, const aiMatrix4x4&) {
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      const aiMesh* mesh = sc->mMeshes[node->mMeshes[i]];
      verts += mesh->mNumVertices;
      tris += mesh->mNumFaces;
    }
    return verts <= lim.max_vertices() && tris <= lim.max_triangles;
  });
  if (auto d = over(verts, tris)) return *d;
  auto out = std::make_shared<TriMesh>();
  bool bad_index = false;
  out->source = path;
  out->vertices.reserve(verts);
  out->triangles.reserve(tris);
  walk(sc, [&](const aiNode* node, const aiMatrix4x4& m) {
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      const aiMesh* mesh = sc->mMeshes[node->mMeshes[i]];
      const auto base = static_cast<std::uint32_t>(out->vertices.size());
      for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
        const aiVector3D p = m * mesh->mVertices[v];
        out->vertices.emplace_back(p.x, p.y, p.z);
      }
      for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
        const aiFace& face = mesh->mFaces[f];
        if (face.mNumIndices != 3) continue;  // points and lines left by Triangulate
        // ValidateDataStructure checks this; so do we, in process as in the parent.
        if (face.mIndices[0] >= mesh->mNumVertices || face.mIndices[1] >= mesh->mNumVertices ||
            face.mIndices[2] >= mesh->mNumVertices) {
          bad_index = true;
          return false;
        }
        out->triangles.push_back(
            {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
      }
    }
    return true;
  });
  if (bad_index)
    return io_error(path, "mesh has a face with a vertex out of range", Diagnostic::Kind::Syntax);
  if (out->triangles.empty())
    return io_error(path, "mesh has no triangles", Diagnostic::Kind::Syntax);
  for (const auto& v : out->vertices) {
    if (!v.allFinite())
      return io_error(path, "mesh has a vertex that is not a finite number",
                      Diagnostic::Kind::Syntax);
    if (v.cwiseAbs().maxCoeff() > kMaxMeshCoordinate)
      return io_error(path,
                      "mesh has a vertex coordinate beyond +-1e6 (the limit); expected a mesh "
                      "in metres, or a scale",
                      Diagnostic::Kind::Limit);
  }
  return std::shared_ptr<const TriMesh>(std::move(out));
}

// ------------------------------------------------------------------ the importer process
// The child writes one Header, then either `message_bytes` of message or the vertices
// (3 doubles each) and the triangles (3 uint32 each).
constexpr std::uint32_t kMagic = 0x4d534831;  // "MSH1"
enum class Status : std::uint32_t { Mesh = 0, Error = 1, OutOfMemory = 2 };
struct Header {
  std::uint32_t magic = kMagic;
  Status status = Status::Mesh;
  std::uint32_t kind = 0;  // Diagnostic::Kind of an Error
  std::uint32_t pad = 0;
  std::uint64_t vertices = 0, triangles = 0, message_bytes = 0;
};
static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double));
static_assert(sizeof(std::array<std::uint32_t, 3>) == 3 * sizeof(std::uint32_t));

bool write_all(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

[[noreturn]] void child_main(const std::string& path, const MeshLimits& lim, int fd) {
  // Only the import runs here: no crash handler of the parent's (the editor's autosave), no
  // descriptor of the parent's but the pipe (so no other load's pipe is held open), no core.
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGPIPE, SIGTERM, SIGINT})
    ::signal(sig, SIG_DFL);
  if (fd > 3) ::close_range(3, static_cast<unsigned>(fd - 1), 0);
  ::close_range(static_cast<unsigned>(fd + 1), ~0u, 0);
  struct rlimit core {
    0, 0
  };
  ::setrlimit(RLIMIT_CORE, &core);
#ifndef ASYMOV_MESH_SANITIZED
  // The limit is on top of what the process already maps (the editor maps a GL driver).
  if (lim.importer_memory_mb > 0 && lim.importer_memory_mb < (1ull << 40)) {
    rlim_t mapped = 0;
    if (const int sfd = ::open("/proc/self/statm", O_RDONLY | O_CLOEXEC); sfd >= 0) {
      char buf[64] = {};
      if (::read(sfd, buf, sizeof buf - 1) > 0)
        mapped = static_cast<rlim_t>(std::strtoull(buf, nullptr, 10)) *
                 static_cast<rlim_t>(::sysconf(_SC_PAGESIZE));
      ::close(sfd);
    }
    struct rlimit as {};
    const rlim_t want = mapped + (static_cast<rlim_t>(lim.importer_memory_mb) << 20);
    if (::getrlimit(RLIMIT_AS, &as) == 0 && (as.rlim_cur == RLIM_INFINITY || as.rlim_cur > want)) {
      as.rlim_cur = want;
      ::setrlimit(RLIMIT_AS, &as);
    }
  }
#endif
  if (const char* c = std::getenv("ASYMOV_TEST_MESH_IMPORTER_CRASH");
      c && *c && path.find(c) != std::string::npos)
    ::raise(SIGSEGV);
  if (const char* c = std::getenv("ASYMOV_TEST_MESH_IMPORTER_HANG");
      c && *c && path.find(c) != std::string::npos)
    for (;;) ::pause();
  Header h;
  std::string message;
  std::shared_ptr<const TriMesh> mesh;
  try {
    Result r = import_here(path, lim);
    if (auto* d = std::get_if<Diagnostic>(&r)) {
      h.status = Status::Error;
      h.kind = static_cast<std::uint32_t>(d->kind);
      message = d->message;
    } else {
      mesh = std::get<std::shared_ptr<const TriMesh>>(r);
    }
  } catch (const std::bad_alloc&) {
    h.status = Status::OutOfMemory;
  } catch (const std::exception& e) {
    h.status = Status::Error;
    message = std::string("cannot read mesh: ") + e.what();
  }
  bool ok;
  if (mesh) {
    h.vertices = mesh->vertices.size();
    h.triangles = mesh->triangles.size();
    ok = write_all(fd, &h, sizeof h) &&
         write_all(fd, mesh->vertices.data(), mesh->vertices.size() * sizeof(Eigen::Vector3d)) &&
         write_all(fd, mesh->triangles.data(),
                   mesh->triangles.size() * sizeof(std::array<std::uint32_t, 3>));
  } else {
    h.message_bytes = message.size();
    ok = write_all(fd, &h, sizeof h) && write_all(fd, message.data(), message.size());
  }
  ::_exit(ok ? 0 : 3);
}

/// Reads exactly n bytes before `deadline`; false on end of file, error or timeout (`timed_out`
/// says which).
bool read_all(int fd, void* data, std::size_t n,
              const std::optional<std::chrono::steady_clock::time_point>& deadline,
              bool& timed_out) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    int wait_ms = -1;
    if (deadline) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                            *deadline - std::chrono::steady_clock::now())
                            .count();
      if (left <= 0) {
        timed_out = true;
        return false;
      }
      wait_ms = static_cast<int>(std::min<long long>(left, 1 << 30));
    }
    pollfd pfd{fd, POLLIN, 0};
    const int pr = ::poll(&pfd, 1, wait_ms);
    if (pr < 0 && errno == EINTR) continue;
    if (pr < 0) return false;
    if (pr == 0) continue;  // the deadline is checked above
    const ssize_t r = ::read(fd, p, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    p += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

std::string seconds(double s) {
  std::ostringstream o;
  o << s;
  return o.str();
}

std::string signal_name(int sig) {
  const char* abbrev = ::sigabbrev_np(sig);
  return "signal " + std::to_string(sig) + (abbrev ? std::string(", SIG") + abbrev : "");
}

/// The parent's side of the pipe: reads the child's reply from `fd` (until `deadline`). A
/// result that arrived is in `result`; `broken` says what was wrong with one that did not.
void read_reply(int fd, const std::string& path, const MeshLimits& lim,
                const std::optional<std::chrono::steady_clock::time_point>& deadline,
                bool& timed_out, std::optional<Result>& result, std::string& broken) {
  Header h;
  if (read_all(fd, &h, sizeof h, deadline, timed_out)) {
    if (h.magic != kMagic) {
      broken = "the mesh importer sent something unexpected";
    } else if (h.status == Status::OutOfMemory) {
      result =
          io_error(path,
                   "the mesh importer needed more than " + std::to_string(lim.importer_memory_mb) +
                       " MiB (the limit; ASYMOV_MESH_IMPORT_MEMORY_MB); expected a smaller "
                       "mesh",
                   Diagnostic::Kind::Limit);
    } else if (h.status == Status::Error) {
      std::string msg(std::min<std::uint64_t>(h.message_bytes, 1 << 16), '\0');
      if (h.message_bytes > msg.size() ||
          !read_all(fd, msg.data(), msg.size(), deadline, timed_out))
        broken = "the mesh importer's message was cut off";
      else if (msg.empty())
        broken = "the mesh importer sent an error without a message";
      else
        result =
            io_error(path, msg, static_cast<Diagnostic::Kind>(std::min<std::uint32_t>(h.kind, 3)));
    } else if (h.vertices > lim.max_vertices() || h.triangles > lim.max_triangles) {
      broken = "the mesh importer sent more than the limits allow";
    } else {
      auto mesh = std::make_shared<TriMesh>();
      mesh->source = path;
      mesh->vertices.resize(h.vertices);
      mesh->triangles.resize(h.triangles);
      if (!read_all(fd, mesh->vertices.data(), h.vertices * sizeof(Eigen::Vector3d), deadline,
                    timed_out) ||
          !read_all(fd, mesh->triangles.data(), h.triangles * sizeof(std::array<std::uint32_t, 3>),
                    deadline, timed_out)) {
        broken = "the mesh importer's triangles were cut off";
      } else {
        for (const auto& t : mesh->triangles)
          if (t[0] >= h.vertices || t[1] >= h.vertices || t[2] >= h.vertices)
            broken = "the mesh importer sent a triangle with a vertex out of range";
        for (const auto& v : mesh->vertices)
          if (!v.allFinite() || v.cwiseAbs().maxCoeff() > kMaxMeshCoordinate)
            broken = "the mesh importer sent a vertex that is not finite or beyond +-1e6";
        if (mesh->triangles.empty()) broken = "the mesh importer sent no triangles";
        if (broken.empty()) result = std::shared_ptr<const TriMesh>(std::move(mesh));
      }
    }
  }
}

Result import_isolated(const std::string& path, const MeshLimits& lim) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    return io_error(path, std::string("cannot start the mesh importer: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    return io_error(path, std::string("cannot start the mesh importer: ") + std::strerror(e));
  }
  if (pid == 0) {
    ::close(fds[0]);
    child_main(path, lim, fds[1]);
  }
  ::close(fds[1]);
  std::optional<std::chrono::steady_clock::time_point> deadline;
  if (lim.importer_timeout_s > 0 && lim.importer_timeout_s < 1e7)
    deadline = std::chrono::steady_clock::now() +
               std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                   std::chrono::duration<double>(lim.importer_timeout_s));
  bool timed_out = false;
  std::optional<Result> result;
  std::string broken;  // what was wrong with a result that arrived
  read_reply(fds[0], path, lim, deadline, timed_out, result, broken);
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  pid_t w;
  do {
    w = ::waitpid(pid, &status, 0);
  } while (w < 0 && errno == EINTR);
  if (timed_out)
    return io_error(path,
                    "the mesh importer did not finish within " + seconds(lim.importer_timeout_s) +
                        " s (the limit; ASYMOV_MESH_IMPORT_TIMEOUT_S); expected a smaller mesh",
                    Diagnostic::Kind::Limit);
  if (w == pid && WIFSIGNALED(status))
    return io_error(path,
                    "the mesh importer crashed (" + signal_name(WTERMSIG(status)) +
                        "); the file is broken or uses what assimp cannot read",
                    Diagnostic::Kind::Syntax);
  if (result) return *result;
  if (w == pid && WIFEXITED(status) && WEXITSTATUS(status) != 0)
    return io_error(path,
                    "the mesh importer stopped without a result (exit status " +
                        std::to_string(WEXITSTATUS(status)) + ")",
                    Diagnostic::Kind::Syntax);
  return io_error(path, broken.empty() ? "the mesh importer stopped without a result" : broken,
                  Diagnostic::Kind::Syntax);
}

}  // namespace

Result detail::read_importer_reply(int fd, const std::string& path, const MeshLimits& limits) {
  bool timed_out = false;
  std::optional<Result> result;
  std::string broken;
  read_reply(fd, path, limits, std::nullopt, timed_out, result, broken);
  if (result) return *result;
  return io_error(path, broken.empty() ? "the mesh importer stopped without a result" : broken,
                  Diagnostic::Kind::Syntax);
}

MeshLimits default_mesh_limits() {
  MeshLimits l;
  env_number("ASYMOV_MESH_MAX_TRIANGLES", l.max_triangles, 0);
  // Vertex indices are 32-bit: 3 x 2^30 vertices still fit.
  l.max_triangles = std::min<std::uint64_t>(l.max_triangles, 1ull << 30);
  env_number("ASYMOV_MESH_MAX_WORLD_TRIANGLES", l.max_world_triangles, 0);
  env_number("ASYMOV_MESH_IMPORT_MEMORY_MB", l.importer_memory_mb, 0);
  env_number("ASYMOV_MESH_IMPORT_TIMEOUT_S", l.importer_timeout_s, 0);
  if (const char* s = std::getenv("ASYMOV_MESH_IMPORT_INPROCESS"); s && std::strcmp(s, "1") == 0)
    l.isolate = false;
  return l;
}

std::optional<std::string> world_triangles_over(std::uint64_t total, const MeshLimits& limits) {
  if (total <= limits.max_world_triangles) return std::nullopt;
  return "the world's meshes have more than " + count_str(limits.max_world_triangles) +
         " triangles in all by here (the limit; --max-world-triangles, "
         "ASYMOV_MESH_MAX_WORLD_TRIANGLES); expected fewer or simplified meshes";
}

bool is_supported_mesh(const std::string& path) {
  const std::string e = lower_ext(path);
  return e == ".stl" || e == ".obj" || e == ".dae" || e == ".gltf" || e == ".glb" || e == ".ply";
}

std::variant<std::shared_ptr<const TriMesh>, Diagnostic> load_mesh(const std::string& path,
                                                                   const MeshLimits& limits) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return io_error(path, "mesh file not found");
  if (fs::is_directory(path, ec)) return io_error(path, "is a directory, expected a mesh file");
  if (!is_supported_mesh(path))
    return io_error(path,
                    "unsupported mesh format '" + lower_ext(path) +
                        "'; expected .stl, .obj, .dae, .gltf, .glb or .ply",
                    Diagnostic::Kind::Unsupported);
  const auto size = fs::file_size(path, ec);
  if (ec) return io_error(path, "cannot read mesh file: " + ec.message());
  if (size > kMaxMeshFileBytes)
    return io_error(path,
                    "mesh file is " + std::to_string(size >> 20) + " MiB, over the limit of " +
                        std::to_string(kMaxMeshFileBytes >> 20) + " MiB",
                    Diagnostic::Kind::Limit);
  if (size == 0) return io_error(path, "mesh file is empty", Diagnostic::Kind::Syntax);
  if (limits.isolate) return import_isolated(path, limits);
  try {
    return import_here(path, limits);
  } catch (const std::bad_alloc&) {
    return io_error(path, "out of memory while importing the mesh", Diagnostic::Kind::Limit);
  }
}

MeshCache::Result MeshCache::get(const std::string& path) {
  std::error_code ec;
  fs::path canon = fs::weakly_canonical(path, ec);
  const std::string key = ec ? path : canon.string();
  std::promise<Result> promise;
  std::shared_future<Result> future;
  bool mine = false;
  {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = meshes_.find(key);
    if (it == meshes_.end()) {
      future = promise.get_future().share();
      meshes_.emplace(key, future);
      mine = true;
    } else {
      future = it->second;
    }
  }
  // The load runs outside the lock, so different files load in parallel.
  if (mine) {
    try {
      promise.set_value(load_mesh(path, limits_));
    } catch (...) {  // out of memory: the waiters get the same exception
      promise.set_exception(std::current_exception());
    }
  }
  return future.get();
}

}  // namespace asymov::world
