#pragma once
/** @file The world: a table, objects and a robot, loaded from a scene file (JSON). */

#include <Eigen/Geometry>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scene/mesh.h"
#include "scene/mesh_loader.h"
#include "scene/robot_model.h"

namespace tandem::scene {

/** How an object's surface looks and what a depth sensor makes of it. */
enum class Material {
  kOpaque,       ///< diffuse color, full depth
  kTranslucent,  ///< blended color (alpha = rgba[3]); structured light mostly misses it
  kTextured,     ///< color from the mesh's texture
};

/** One rigid object on the table. */
struct SceneObject {
  std::string name;      // unique in the scene, e.g. "coffee_cup"
  std::string mesh_uri;  // "builtin:coffee_cup", "natural:rock?seed=3", a path or package:// URI
  MeshPtr mesh;          // loaded from mesh_uri, in the object frame O
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  // applied to mesh_uri's file at load
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  double mass_kg = 0.2;
  Eigen::Vector4f rgba{0.8f, 0.8f, 0.8f, 1.0f};
  Material material = Material::kOpaque;
  /** Label in rendered label images: 1-based index of the object in Scene::objects. */
  uint16_t label = 0;
  /**
   * Honesty checks of the simulator (issue 12): an invisible object is in physics but the
   * camera does not see it; a non-physical one is seen but physics does not have it (nothing
   * touches it and it does not fall). Scene files: "visible": false, "physical": false.
   */
  bool visible = true;
  bool physical = true;
};

/** A table: a top of size_m (x, y) and thickness at height_m (top surface), on four legs. */
struct Table {
  Eigen::Vector2d size_m{1.2, 0.8};
  double height_m = 0.75;
  double thickness_m = 0.04;
  /** Pose of the center of the top surface; z is set from height_m. */
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  Eigen::Vector4f rgba{0.55f, 0.42f, 0.30f, 1.0f};
  /** Label of the table in label images (after all objects). */
  uint16_t label = 0;
  /**
   * Look of the top surface: "plain" (rgba) or "gravel" (a generated gravel texture, the
   * visually confusing background of paper 001's experiments; seeded by surface_seed).
   */
  std::string surface = "plain";
  uint32_t surface_seed = 1;
};

/**
 * An open box, fixed in the world, that cleared objects are dropped into (paper 001, Fig. 9):
 * a floor and four walls, static in physics, drawn like the table (label: none).
 */
struct Bin {
  /** Center of the bin's floor (its outside bottom) in the world, m. */
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  double yaw_rad = 0;
  /** Outside size x, y and wall height z, m; wall (and floor) thickness, m. */
  Eigen::Vector3d size_m{0.30, 0.30, 0.20};
  double wall_m = 0.01;
  Eigen::Vector4f rgba{0.25f, 0.35f, 0.55f, 1.0f};
  /** True if p_W lies inside the bin's walls (x, y) and below its rim (z). */
  bool Contains(const Eigen::Vector3d& p_W) const;
};

/**
 * A pile of natural objects to be dropped onto the table (scene file key "pile", paper 001's
 * cluttered table). Parsing generates Scene::objects [first_object, first_object + count)
 * from it, above the table at staggered heights and random orientations, not touching each
 * other; sim::SettlePile (backend/sim/pile.h) drops them in physics and then clears
 * Scene::pile. SceneToJson writes the objects as plain objects and no "pile" key.
 */
struct Pile {
  int count = 8;
  /** Object k gets natural-object seed seed * 100 + k (mod 2^32); kinds and poses too. */
  uint32_t seed = 1;
  /** Kinds drawn from (NaturalKindName: "rock", "brick", "wood"). */
  std::vector<std::string> kinds{"rock", "brick", "wood"};
  /** Center of the drop region in the table frame T, m, and its radius, m. */
  Eigen::Vector2d xy_T = Eigen::Vector2d::Zero();
  double radius_m = 0.12;
  /** Index in Scene::objects of the pile's first object. */
  size_t first_object = 0;
};

/** Where the robot stands and how its joints are set. */
struct RobotPlacement {
  std::filesystem::path urdf;  // resolved, absolute
  std::vector<std::filesystem::path> package_paths;
  /** package name -> its folder (resolved, absolute), for package://name/... outside the search
   * path (e.g. example-robot-data in ../shared/data, whose folder has another name). */
  std::map<std::string, std::filesystem::path> packages;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  std::map<std::string, double> joint_positions;           // rad / m by joint name
  std::string camera_frame = "head_camera_optical_frame";  // link the sensor is mounted on
};

/** A loaded scene file: immutable geometry plus the initial state. */
struct Scene {
  std::string name;
  std::filesystem::path source;  // the file it was read from, or empty
  Table table;
  std::vector<SceneObject> objects;
  RobotPlacement robot;
  /** Where cleared objects go; none in most scenes. */
  std::optional<Bin> bin;
  /** Set while a pile's objects hang where they were spawned (not yet settled). */
  std::optional<Pile> pile;
  /** Floor extent for rendering (square, centered at the origin), meters. */
  double floor_size_m = 8.0;
};

/**
 * Reads a scene file. Relative paths inside it resolve against the file's folder (and
 * ../shared/data-style paths work as written). Throws std::invalid_argument naming the file,
 * the JSON path of the field (e.g. "objects[2].pose.xyz") and the problem.
 */
Scene LoadSceneFile(const std::filesystem::path& path, MeshCache* cache = nullptr);
/** As LoadSceneFile for JSON text; `base_dir` anchors relative paths. */
Scene ParseScene(const std::string& json_text, const std::filesystem::path& base_dir,
                 MeshCache* cache = nullptr, const std::string& what = "<scene>");
/** Serialises a scene back to the file format (meshes by URI). */
std::string SceneToJson(const Scene& scene);

/** The default scene's file (robots/../scenes/default.json) found from the source tree. */
std::filesystem::path DefaultScenePath();
/** The folder holding robots/ and scenes/: TANDEM_HOME, or found from the executable. */
std::filesystem::path ResourceRoot();

}  // namespace tandem::scene
