#include "scene/mesh_loader.h"

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "common/image_io.h"
#include "common/log.h"

namespace tandem::scene {
namespace fs = std::filesystem;

namespace {

constexpr std::string_view kPackagePrefix = "package://";
constexpr std::string_view kFilePrefix = "file://";

std::vector<fs::path> SplitPathList(const char* list) {
  std::vector<fs::path> out;
  if (list == nullptr) {
    return out;
  }
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ':')) {
    if (!item.empty()) {
      out.emplace_back(item);
    }
  }
  return out;
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

}  // namespace

void PackageResolver::AddSearchPath(const fs::path& dir) { search_paths_.push_back(dir); }

void PackageResolver::MapPackage(const std::string& package, const fs::path& dir) {
  packages_[package] = dir;
}

fs::path PackageResolver::Resolve(const std::string& uri, const fs::path& base_dir) const {
  if (uri.empty()) {
    throw std::runtime_error("mesh URI is empty");
  }
  std::vector<fs::path> tried;
  auto found = [&](const fs::path& p) {
    tried.push_back(p);
    std::error_code ec;
    return fs::is_regular_file(p, ec);
  };
  if (uri.starts_with(kPackagePrefix)) {
    const std::string rest = uri.substr(kPackagePrefix.size());
    const size_t slash = rest.find('/');
    const std::string pkg = rest.substr(0, slash);
    const std::string rel = slash == std::string::npos ? "" : rest.substr(slash + 1);
    if (auto it = packages_.find(pkg); it != packages_.end() && found(it->second / rel)) {
      return fs::absolute(it->second / rel).lexically_normal();
    }
    std::vector<fs::path> dirs = search_paths_;
    for (auto& d : SplitPathList(std::getenv("TANDEM_PACKAGE_PATH"))) {
      dirs.push_back(d);
    }
    for (const fs::path& d : dirs) {
      // A search path may be the package folder itself or a folder holding it.
      const fs::path norm = d.lexically_normal();
      const fs::path last = norm.has_filename() ? norm.filename() : norm.parent_path().filename();
      if (last == pkg && found(d / rel)) {
        return fs::absolute(d / rel).lexically_normal();
      }
      if (found(d / pkg / rel)) {
        return fs::absolute(d / pkg / rel).lexically_normal();
      }
    }
  } else {
    fs::path p =
        uri.starts_with(kFilePrefix) ? fs::path(uri.substr(kFilePrefix.size())) : fs::path(uri);
    if (p.is_relative()) {
      p = base_dir / p;
    }
    if (found(p)) {
      return fs::absolute(p).lexically_normal();
    }
  }
  std::ostringstream msg;
  msg << "cannot resolve '" << uri << "': looked in";
  if (tried.empty()) {
    msg << " no place (no search path names package; set TANDEM_PACKAGE_PATH)";
  }
  for (const auto& t : tried) {
    msg << " " << t.string();
  }
  throw std::runtime_error(msg.str());
}

namespace {

/** Appends the triangles of one assimp mesh (already pre-transformed) to `out`. */
void AppendAiMesh(const aiMesh& am, bool want_uvs, TriMesh& out) {
  const uint32_t base = static_cast<uint32_t>(out.positions.size());
  for (unsigned v = 0; v < am.mNumVertices; ++v) {
    const aiVector3D& p = am.mVertices[v];
    out.positions.emplace_back(p.x, p.y, p.z);
    if (am.HasNormals()) {
      const aiVector3D& n = am.mNormals[v];
      out.normals.emplace_back(n.x, n.y, n.z);
    } else {
      out.normals.emplace_back(0.f, 0.f, 1.f);
    }
    if (want_uvs) {
      out.uvs.emplace_back(am.mTextureCoords[0][v].x, am.mTextureCoords[0][v].y);
    }
  }
  for (unsigned f = 0; f < am.mNumFaces; ++f) {
    const aiFace& face = am.mFaces[f];
    if (face.mNumIndices != 3) {
      continue;  // points and lines have no surface
    }
    for (int k = 0; k < 3; ++k) {
      out.indices.push_back(base + face.mIndices[k]);
    }
  }
}

/** Path of the first diffuse texture of the materials used by the scene's meshes, if any. */
std::optional<fs::path> FirstDiffuseTexture(const aiScene& s, const fs::path& dir) {
  for (unsigned m = 0; m < s.mNumMeshes; ++m) {
    const aiMaterial* mat = s.mMaterials[s.mMeshes[m]->mMaterialIndex];
    aiString tex;
    if (mat->GetTextureCount(aiTextureType_DIFFUSE) > 0 &&
        mat->GetTexture(aiTextureType_DIFFUSE, 0, &tex) == AI_SUCCESS && tex.length > 0 &&
        tex.C_Str()[0] != '*') {  // '*n' names an embedded texture, which we do not read
      return dir / fs::path(tex.C_Str());
    }
  }
  return std::nullopt;
}

/** Loads the texture if the file exists; a missing texture (YCB's) is not an error. */
void AttachTexture(const aiScene& s, const fs::path& path, TriMesh& mesh) {
  const auto tex = FirstDiffuseTexture(s, path.parent_path());
  if (!tex || mesh.uvs.empty()) {
    return;
  }
  std::error_code ec;
  if (!fs::is_regular_file(*tex, ec)) {
    TANDEM_LOG(kDebug, path.string() << ": texture " << tex->string() << " not found; untextured");
    return;
  }
  try {
    mesh.texture = std::make_shared<const ImageRgb8>(ReadColorImage(*tex));
  } catch (const std::exception& e) {
    TANDEM_LOG(kWarning, path.string() << ": texture not read: " << e.what());
  }
}

/** Explains a failed import; a file of points only gets its own message. */
[[noreturn]] void ThrowUnreadable(const fs::path& path, const std::string& assimp_error) {
  // assimp rejects a point-only file under PreTransformVertices ("orphaned meshes"), so
  // read it again raw to tell the caller what it is.
  Assimp::Importer raw;
  if (const aiScene* s = raw.ReadFile(path.string(), 0); s != nullptr) {
    size_t vertices = 0, triangles = 0;
    for (unsigned m = 0; m < s->mNumMeshes; ++m) {
      vertices += s->mMeshes[m]->mNumVertices;
      for (unsigned f = 0; f < s->mMeshes[m]->mNumFaces; ++f) {
        triangles += s->mMeshes[m]->mFaces[f].mNumIndices >= 3;
      }
    }
    if (triangles == 0) {
      throw std::runtime_error("cannot use mesh " + path.string() + ": it has " +
                               std::to_string(vertices) +
                               " vertices but no triangles (a point cloud?)");
    }
  }
  throw std::runtime_error("cannot read mesh " + path.string() + ": " + assimp_error);
}

}  // namespace

TriMesh LoadMeshFile(const fs::path& path, const Eigen::Vector3f& scale) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw std::runtime_error("cannot read mesh " + path.string() + ": no such file");
  }
  Assimp::Importer importer;
  const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                         aiProcess_GenSmoothNormals | aiProcess_PreTransformVertices |
                         aiProcess_FlipUVs;  // our v = 0 is the image's top row
  const aiScene* s = importer.ReadFile(path.string(), flags);
  if (s == nullptr || s->mRootNode == nullptr) {
    ThrowUnreadable(path, importer.GetErrorString());
  }
  bool all_uvs = s->mNumMeshes > 0;
  for (unsigned m = 0; m < s->mNumMeshes; ++m) {
    all_uvs &= s->mMeshes[m]->HasTextureCoords(0);
  }
  TriMesh mesh;
  for (unsigned m = 0; m < s->mNumMeshes; ++m) {
    AppendAiMesh(*s->mMeshes[m], all_uvs, mesh);
  }
  if (mesh.indices.empty()) {
    throw std::runtime_error("cannot use mesh " + path.string() + ": it has " +
                             std::to_string(mesh.positions.size()) +
                             " vertices but no triangles (a point cloud?)");
  }
  // assimp turns COLLADA into its own y-up convention; URDF meshes are z-up, so undo that
  // rotation (a Z_UP file comes back as written, a Y_UP file is stood upright).
  if (Lower(path.extension().string()) == ".dae") {
    mesh.Transform(Eigen::Isometry3f(
        Eigen::AngleAxisf(static_cast<float>(M_PI / 2), Eigen::Vector3f::UnitX())));
  }
  if (scale != Eigen::Vector3f::Ones()) {
    mesh.Transform(Eigen::Isometry3f::Identity(), scale);
  }
  AttachTexture(*s, path, mesh);
  mesh.Validate(path.string());
  return mesh;
}

MeshPtr MeshCache::Load(const fs::path& path, const Eigen::Vector3f& scale) {
  std::error_code ec;
  fs::path canon = fs::weakly_canonical(path, ec);
  if (ec) {
    canon = fs::absolute(path);
  }
  std::ostringstream key;
  key << canon.string() << '|' << scale.x() << ',' << scale.y() << ',' << scale.z();
  {
    std::lock_guard lock(mu_);
    if (auto it = meshes_.find(key.str()); it != meshes_.end()) {
      return it->second;
    }
  }
  // Load outside the lock so that a slow file does not block other threads; a race only
  // costs a duplicate load, and the first one stored wins.
  auto mesh = std::make_shared<const TriMesh>(LoadMeshFile(canon, scale));
  std::lock_guard lock(mu_);
  return meshes_.emplace(key.str(), std::move(mesh)).first->second;
}

}  // namespace tandem::scene
