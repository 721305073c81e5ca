#pragma once
/** @file Turning a scene (floor, table, objects, robot) into the renderer's draw items. */

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "common/image.h"
#include "render/renderer.h"
#include "scene/mesh.h"
#include "scene/robot_model.h"
#include "scene/world.h"

namespace tandem::render {

/** What to draw of a scene and how the parts without their own colors look. */
struct DrawListOptions {
  bool include_floor = true;
  bool include_table = true;
  /** The scene's bin (Scene::bin), when it has one: a floor and four walls, label 0. */
  bool include_bin = true;
  bool include_objects = true;
  bool include_robot = true;
  /** Label of every robot visual in label images; 0 (default) = "no object". */
  uint16_t robot_label = 0;
  Eigen::Vector4f floor_rgba{0.78f, 0.78f, 0.76f, 1.0f};
  /** Floor slab thickness, m (> 0); its top surface is the plane z = 0 of the world. */
  double floor_thickness_m = 0.02;
  /** Square table legs' side, m (> 0); legs are inset by one leg width from the corners. */
  double table_leg_width_m = 0.05;
  /**
   * Opacity of Material::kTranslucent objects whose rgba[3] is 1 (an alpha below 1 in the
   * scene file is used as given). 0..1; glass in paper 000 is mostly see-through.
   */
  float translucent_alpha = 0.35f;
};

/**
 * The scene's own meshes (floor slab, table top and one leg), built once per scene so that
 * draw lists are cheap to rebuild every frame. Cheap to copy (shared, immutable meshes).
 */
struct SceneGeometry {
  scene::MeshPtr floor;      // centered at its own origin
  scene::MeshPtr table_top;  // centered at its own origin; textured when the surface is gravel
  scene::MeshPtr table_leg;  // centered; nullptr when the table has no room for legs
  /** The bin's floor, its two walls across x and its two along x; nullptr without a bin. */
  scene::MeshPtr bin_floor, bin_wall_x, bin_wall_y;
};

/**
 * A gravel texture: many small pebbles (grey, brown and beige, 3-12 px across, each shaded
 * as a dome lit from the top left and casting a soft shadow) on dark grit, tileable, RGB8
 * of size_px x size_px (the visually confusing background of paper 001's experiments; at
 * 1024 px over a 0.8-1.2 m table a pebble is a few millimetres). Deterministic in seed.
 * Generated once per (seed, size_px) and cached for the process (thread-safe); ~0.25 s at
 * 1024 px. Throws std::invalid_argument for size_px outside [16, 4096].
 */
std::shared_ptr<const ImageRgb8> GravelTexture(uint32_t seed, int size_px = 1024);

/**
 * Builds the floor and table meshes for `scene`. Throws std::invalid_argument naming the
 * field if a size is not positive (table.size_m, table.thickness_m, floor_size_m, options).
 */
SceneGeometry BuildSceneGeometry(const scene::Scene& scene, const DrawListOptions& options = {});

/**
 * Draw items for one frame, in world coordinates:
 *  - the floor (label 0), a slab whose top is z = 0;
 *  - the table top (its top surface at table.X_WT) and four legs down to z = 0 (table.label);
 *    the top textured with GravelTexture(table.surface_seed) when table.surface is "gravel";
 *  - the bin (Scene::bin) as five boxes, a floor and four walls, in bin.rgba (label 0);
 *  - each object with a mesh at X_WO: its label and rgba; kTextured samples the mesh's
 *    texture (falls back to rgba without one), kTranslucent is blended, kOpaque has alpha 1;
 *  - the robot's visuals at X_WL[link] * X_LG (options.robot_label), when robot is given.
 * `geometry` is reused when given (from BuildSceneGeometry for this scene), else built here.
 * Throws std::invalid_argument if robot is given without X_WL or X_WL's size differs from
 * robot->links().size().
 */
std::vector<DrawItem> BuildSceneDrawList(const scene::Scene& scene, const scene::RobotModel* robot,
                                         const std::vector<Eigen::Isometry3d>* X_WL,
                                         const DrawListOptions& options = {},
                                         const SceneGeometry* geometry = nullptr);

/**
 * Appends the robot's visual geometry at link poses X_WL (one per link, ForwardKinematics'
 * order), with `label`. Throws std::invalid_argument on a size mismatch.
 */
void AppendRobotDrawItems(const scene::RobotModel& robot,
                          const std::vector<Eigen::Isometry3d>& X_WL, uint16_t label,
                          std::vector<DrawItem>& items);

}  // namespace tandem::render
