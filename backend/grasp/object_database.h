#pragma once
/**
 * @file The object database of model fitting (paper 000, sec. IV: "matches those points to an
 * object model. The model includes pre-computed grasps"): one model per distinct mesh, each
 * with a point model sampled from its surface (what perception::FitObject matches) and its
 * grasps, generated once per mesh. grasp consumes perception's fits: a fit's model_index
 * names models()[i] and point_models()[i].
 */

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "grasp/grasp_cache.h"
#include "grasp/grasp_types.h"
#include "perception/point_model.h"
#include "scene/mesh.h"
#include "scene/world.h"

namespace tandem::grasp {

/** How each model is prepared. */
struct ObjectModelParams {
  /** Spacing of the point model's surface samples, meters. [0.0005, 0.02]. */
  double point_spacing_m = 0.0025;
  /** Seed of the surface sampling. */
  uint64_t seed = 7;
  /**
   * A model counts as rotationally symmetric about z when its samples, turned by each of a few
   * yaws, all lie within this distance of the surface (nearest sample), meters. > 0.
   */
  double symmetry_tolerance_m = 0.0015;

  /** Throws std::invalid_argument naming the first field out of range. */
  void Validate() const;
};

/**
 * One object model, in its own frame O. Models stand upright: z_O up, the support plane at
 * z_O = the mesh's lowest point (0 for scene::MakeBuiltinObject meshes). Its surface samples
 * and symmetry are the database's point_models() entry of the same index. Immutable once
 * built.
 */
struct ObjectModel {
  std::string name;      ///< unique in the database, e.g. "coffee_cup"
  std::string mesh_uri;  ///< where the mesh came from ("builtin:coffee_cup", a file path)
  scene::MeshPtr mesh;   ///< in O, meters
  std::vector<GraspCandidate> grasps;  ///< X_OG in O, best first (GenerateGrasps)
};

/** How an ObjectDatabase is built. */
struct ObjectDatabaseParams {
  ObjectModelParams model;
  GraspParams grasp;
  /** Folder of the grasp files (GraspCache); empty = generate grasps every time. */
  std::filesystem::path grasp_cache_dir;
};

/**
 * The models fitting may choose from. Built once (immutable afterwards, so it can be shared
 * by concurrent fits without locks). Building samples each mesh and fetches its grasps from
 * the cache (generating and storing them for a new mesh), which takes ~0.1-1 s per new mesh.
 */
class ObjectDatabase {
 public:
  explicit ObjectDatabase(ObjectDatabaseParams params = {});

  /**
   * Adds a model for `mesh` (in its frame O, meters). Throws std::invalid_argument naming
   * the model for a duplicate name, a null or empty mesh, or a mesh without area.
   */
  const ObjectModel& Add(const std::string& name, const std::string& mesh_uri, scene::MeshPtr mesh);

  /**
   * One model per distinct mesh of the scene's objects (same mesh URI and scale = the same
   * model), named after the mesh ("builtin:coffee_cup" -> "coffee_cup", a file -> its stem;
   * a suffix "_2", ... keeps names unique).
   */
  static ObjectDatabase FromScene(const scene::Scene& scene, ObjectDatabaseParams params = {});

  /**
   * Models from a list of entries: a built-in object name ("coffee_cup", or
   * "builtin:coffee_cup") or a mesh file (e.g. a YCB textured.obj; named after the file's
   * folder when its stem is generic like "textured" or "nontextured"). Throws
   * std::invalid_argument naming the entry that is neither.
   */
  static ObjectDatabase FromEntries(const std::vector<std::string>& entries,
                                    ObjectDatabaseParams params = {});

  const std::vector<ObjectModel>& models() const { return models_; }
  /**
   * The models' surface samples, normals and symmetries, what perception::FitObject chooses
   * from: point_models()[i] is models()[i] (same name).
   */
  const std::vector<perception::PointModel>& point_models() const { return point_models_; }
  size_t size() const { return models_.size(); }
  /** The model named `name`, or nullptr. */
  const ObjectModel* Find(const std::string& name) const;
  const ObjectDatabaseParams& params() const { return params_; }
  /** How many models' grasps came from the cache files (the rest were generated). */
  int grasp_cache_hits() const { return cache_hits_; }

 private:
  ObjectDatabaseParams params_;
  GraspCache cache_;
  std::vector<ObjectModel> models_;
  std::vector<perception::PointModel> point_models_;
  int cache_hits_ = 0;
};

}  // namespace tandem::grasp
