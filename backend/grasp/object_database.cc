#include "grasp/object_database.h"

#include <cmath>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include "grasp/grasp_generator.h"
#include "grasp/surface_sampler.h"
#include "scene/mesh_loader.h"
#include "scene/object_generator.h"

namespace tandem::grasp {
namespace {

using perception::ModelSymmetry;

namespace fs = std::filesystem;
constexpr std::string_view kBuiltin = "builtin:";

// Samples within `cell_m` of each other fall into the same or a neighbouring cell.
class PointHash {
 public:
  PointHash(const std::vector<Eigen::Vector3f>& points, float cell_m) : cell_(cell_m) {
    for (const auto& p : points) cells_.emplace(Key(Cell(p)), 0).first->second++;
  }
  bool HasNear(const Eigen::Vector3f& p) const {
    const Eigen::Vector3i c = Cell(p);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (cells_.count(Key(c + Eigen::Vector3i(dx, dy, dz))) != 0) return true;
    return false;
  }

 private:
  Eigen::Vector3i Cell(const Eigen::Vector3f& p) const {
    return (p / cell_).array().floor().cast<int>();
  }
  static uint64_t Key(const Eigen::Vector3i& c) {
    return (uint64_t(uint32_t(c.x()) & 0x1fffff) << 42) |
           (uint64_t(uint32_t(c.y()) & 0x1fffff) << 21) | uint64_t(uint32_t(c.z()) & 0x1fffff);
  }
  float cell_;
  std::unordered_map<uint64_t, int> cells_;
};

// A surface of revolution about the vertical axis through the bounds' center maps its samples
// onto itself under any yaw; a handle or a box corner does not. A few odd yaws, and a small
// fraction of strays allowed for the facets of a lathe with finitely many segments.
ModelSymmetry DetectSymmetry(const std::vector<Eigen::Vector3f>& points,
                             const Eigen::AlignedBox3f& bounds, const ObjectModelParams& p) {
  const float cell = static_cast<float>(std::max(p.symmetry_tolerance_m, 2 * p.point_spacing_m));
  const PointHash hash(points, cell);
  const Eigen::Vector3f axis(bounds.center().x(), bounds.center().y(), 0);
  for (const double yaw_deg : {23.0, 67.0, 131.0, 197.0}) {
    const Eigen::Matrix3f R =
        Eigen::AngleAxisf(static_cast<float>(yaw_deg * M_PI / 180), Eigen::Vector3f::UnitZ())
            .toRotationMatrix();
    size_t stray = 0;
    for (const auto& q : points) stray += hash.HasNear(axis + R * (q - axis)) ? 0 : 1;
    if (stray > points.size() / 200) return ModelSymmetry::kNone;
  }
  return ModelSymmetry::kRotationalZ;
}

std::string NameOfUri(const std::string& uri) {
  if (uri.starts_with(kBuiltin)) return uri.substr(kBuiltin.size());
  const fs::path path(uri);
  std::string stem = path.stem().string();
  // YCB folders hold <object>/google_16k/textured.obj: the object's name is a folder up.
  for (const char* generic : {"textured", "nontextured", "model", "mesh", "textured_simple"}) {
    if (stem == generic) {
      for (fs::path dir = path.parent_path(); !dir.empty(); dir = dir.parent_path()) {
        std::string d = dir.filename().string();
        if (d != "google_16k" && d != "google_64k" && d != "poisson" && d != "tsdf" &&
            d != "meshes" && !d.empty())
          return d;
        if (dir == dir.parent_path()) break;
      }
    }
  }
  return stem;
}

std::string UniqueName(const std::string& base, const std::set<std::string>& taken) {
  if (!taken.contains(base)) return base;
  for (int k = 2;; ++k) {
    std::string name = base + "_" + std::to_string(k);
    if (!taken.contains(name)) return name;
  }
}

}  // namespace

void ObjectModelParams::Validate() const {
  if (!(point_spacing_m >= 0.0005 && point_spacing_m <= 0.02))
    throw std::invalid_argument("point_spacing_m = " + std::to_string(point_spacing_m) +
                                " m is outside [0.0005, 0.02]");
  if (!(symmetry_tolerance_m > 0))
    throw std::invalid_argument("symmetry_tolerance_m = " + std::to_string(symmetry_tolerance_m) +
                                " m must be > 0");
}

ObjectDatabase::ObjectDatabase(ObjectDatabaseParams params)
    : params_(std::move(params)), cache_(params_.grasp_cache_dir, params_.grasp) {
  params_.model.Validate();
  params_.grasp.Validate();
}

const ObjectModel& ObjectDatabase::Add(const std::string& name, const std::string& mesh_uri,
                                       scene::MeshPtr mesh) {
  if (name.empty()) throw std::invalid_argument("object model: empty name");
  if (Find(name) != nullptr)
    throw std::invalid_argument("object model '" + name + "': the name is taken");
  if (mesh == nullptr || mesh->triangle_count() == 0)
    throw std::invalid_argument("object model '" + name + "': no mesh (" + mesh_uri + ")");
  mesh->Validate("object model '" + name + "'");
  perception::PointModel pm;
  pm.name = name;
  pm.point_spacing_m = params_.model.point_spacing_m;
  pm.bounds_O = mesh->Bounds();
  pm.base_z_m = pm.bounds_O.min().z();
  SurfaceSamples samples;
  try {
    samples = SampleSurface(*mesh, params_.model.point_spacing_m, params_.model.seed);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("object model '" + name + "': " + e.what());
  }
  pm.points_O = std::move(samples.points);
  pm.normals_O = std::move(samples.normals);
  pm.symmetry = DetectSymmetry(pm.points_O, pm.bounds_O, params_.model);
  ObjectModel m;
  m.name = name;
  m.mesh_uri = mesh_uri;
  GraspCacheOutcome outcome = GraspCacheOutcome::kGenerated;
  m.grasps = cache_.Get(*mesh, name, &outcome);
  cache_hits_ += outcome == GraspCacheOutcome::kHit ? 1 : 0;
  m.mesh = std::move(mesh);
  point_models_.push_back(std::move(pm));
  models_.push_back(std::move(m));
  return models_.back();
}

const ObjectModel* ObjectDatabase::Find(const std::string& name) const {
  for (const auto& m : models_)
    if (m.name == name) return &m;
  return nullptr;
}

ObjectDatabase ObjectDatabase::FromScene(const scene::Scene& scene, ObjectDatabaseParams params) {
  ObjectDatabase db(std::move(params));
  std::set<std::string> seen_meshes, names;
  for (const auto& o : scene.objects) {
    const std::string key = o.mesh_uri + "|" + std::to_string(o.scale.x()) + "," +
                            std::to_string(o.scale.y()) + "," + std::to_string(o.scale.z());
    if (!seen_meshes.insert(key).second) continue;
    const std::string name = UniqueName(NameOfUri(o.mesh_uri), names);
    names.insert(name);
    db.Add(name, o.mesh_uri, o.mesh);
  }
  return db;
}

ObjectDatabase ObjectDatabase::FromEntries(const std::vector<std::string>& entries,
                                           ObjectDatabaseParams params) {
  ObjectDatabase db(std::move(params));
  const std::vector<std::string> builtin = scene::BuiltinObjectNames();
  std::set<std::string> names;
  for (const auto& entry : entries) {
    std::string uri = entry;
    scene::MeshPtr mesh;
    const std::string bare = entry.starts_with(kBuiltin) ? entry.substr(kBuiltin.size()) : entry;
    if (std::find(builtin.begin(), builtin.end(), bare) != builtin.end()) {
      uri = std::string(kBuiltin) + bare;
      mesh = std::make_shared<const scene::TriMesh>(scene::MakeBuiltinObject(bare));
    } else if (fs::is_regular_file(entry)) {
      mesh = std::make_shared<const scene::TriMesh>(scene::LoadMeshFile(entry));
    } else {
      std::string known;
      for (const auto& n : builtin) {
        if (!known.empty()) known += ", ";
        known += n;
      }
      std::string message = "model '" + entry;
      message += "' is neither a mesh file nor a built-in object (" + known + ")";
      throw std::invalid_argument(message);
    }
    const std::string name = UniqueName(NameOfUri(uri), names);
    names.insert(name);
    db.Add(name, uri, std::move(mesh));
  }
  return db;
}

}  // namespace tandem::grasp
