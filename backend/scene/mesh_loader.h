#pragma once
/** @file Loading meshes from files with assimp, and resolving package:// URIs. */

#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "scene/mesh.h"

namespace tandem::scene {

/**
 * Resolves mesh URIs as URDFs write them: `package://<pkg>/<rel>`, `file://<abs>`, absolute
 * and relative paths (relative to `base_dir`). A package is found as a folder named <pkg>
 * under, or equal to the last component of, one of the search paths; an explicit mapping
 * (pkg -> folder) wins. Paths in TANDEM_PACKAGE_PATH (colon-separated) are searched too.
 */
class PackageResolver {
 public:
  void AddSearchPath(const std::filesystem::path& dir);
  void MapPackage(const std::string& package, const std::filesystem::path& dir);
  /** Throws std::runtime_error naming the URI and the places looked in if not found. */
  std::filesystem::path Resolve(const std::string& uri,
                                const std::filesystem::path& base_dir) const;
  const std::vector<std::filesystem::path>& search_paths() const { return search_paths_; }

 private:
  std::vector<std::filesystem::path> search_paths_;
  std::map<std::string, std::filesystem::path> packages_;
};

/**
 * Loads every mesh of a file (STL, DAE, OBJ, PLY, ...) into one TriMesh in meters.
 * COLLADA's <unit> is honoured (assimp applies it); `scale` multiplies on top (URDF's
 * mesh scale). Vertex colors are ignored; the first diffuse texture is loaded if present.
 * Throws std::runtime_error naming the path and assimp's error when it cannot be read.
 */
TriMesh LoadMeshFile(const std::filesystem::path& path,
                     const Eigen::Vector3f& scale = Eigen::Vector3f::Ones());

/**
 * A thread-safe cache of loaded meshes keyed by (canonical path, scale), so a robot with
 * many links sharing a file loads it once.
 */
class MeshCache {
 public:
  MeshPtr Load(const std::filesystem::path& path,
               const Eigen::Vector3f& scale = Eigen::Vector3f::Ones());

 private:
  std::mutex mu_;
  std::map<std::string, MeshPtr> meshes_;
};

}  // namespace tandem::scene
