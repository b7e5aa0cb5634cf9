#include "world/mesh_loader.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <system_error>

namespace asymov::world {

namespace fs = std::filesystem;

namespace {

std::string lower_ext(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

Diagnostic io_error(const std::string& path, const std::string& msg,
                    Diagnostic::Kind k = Diagnostic::Kind::Io) {
  return Diagnostic::at(k, path, 0, 0, msg);
}

// Walks the node hierarchy, applying each node's transform product from the root (the
// OMPL.app convention; see the header).
void gather(const aiScene* sc, const aiNode* node, const aiMatrix4x4& parent, TriMesh& out) {
  const aiMatrix4x4 m = parent * node->mTransformation;
  for (unsigned i = 0; i < node->mNumMeshes; ++i) {
    const aiMesh* mesh = sc->mMeshes[node->mMeshes[i]];
    const auto base = static_cast<std::uint32_t>(out.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = m * mesh->mVertices[v];
      out.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by Triangulate
      out.triangles.push_back(
          {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) gather(sc, node->mChildren[c], m, out);
}

}  // namespace

bool is_supported_mesh(const std::string& path) {
  const std::string e = lower_ext(path);
  return e == ".stl" || e == ".obj" || e == ".dae" || e == ".gltf" || e == ".glb" || e == ".ply";
}

std::variant<std::shared_ptr<const TriMesh>, Diagnostic> load_mesh(const std::string& path) {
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

  Assimp::Importer imp;
  // Drop what we never use so that broken normals or UVs cannot fail a load.
  imp.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TEXCOORDS |
                                                     aiComponent_COLORS |
                                                     aiComponent_TANGENTS_AND_BITANGENTS);
  const aiScene* sc =
      imp.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                             aiProcess_RemoveComponent | aiProcess_ValidateDataStructure);
  if (!sc || !sc->mRootNode)
    return io_error(path, std::string("cannot read mesh: ") + imp.GetErrorString(),
                    Diagnostic::Kind::Syntax);
  auto mesh = std::make_shared<TriMesh>();
  mesh->source = path;
  gather(sc, sc->mRootNode, aiMatrix4x4(), *mesh);
  if (mesh->triangles.empty())
    return io_error(path, "mesh has no triangles", Diagnostic::Kind::Syntax);
  for (const auto& v : mesh->vertices)
    if (!v.allFinite())
      return io_error(path, "mesh has a vertex that is not a finite number",
                      Diagnostic::Kind::Syntax);
  return std::shared_ptr<const TriMesh>(std::move(mesh));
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
      promise.set_value(load_mesh(path));
    } catch (...) {  // out of memory: the waiters get the same exception
      promise.set_exception(std::current_exception());
    }
  }
  return future.get();
}

}  // namespace asymov::world
