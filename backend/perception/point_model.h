#pragma once
/**
 * @file A model that model fitting (object_fitter.h) chooses from: a named set of surface
 * samples with normals, in the model's own frame. A plain value; where the samples come from
 * (a mesh, an object database with its grasps) is the caller's business
 * (grasp::ObjectDatabase builds one per mesh).
 */

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace tandem::perception {

/** Which rotations leave a model's surface unchanged (so pose errors ignore them). */
enum class ModelSymmetry {
  kNone,         ///< every rotation changes the surface (e.g. a cup with a handle)
  kRotationalZ,  ///< any rotation about the model's z axis (a surface of revolution)
};

/** "none" or "rotational_z". */
const char* SymmetryName(ModelSymmetry symmetry);

/**
 * One candidate model, in its own frame O. Models stand upright: z_O up, the support plane at
 * z_O = base_z_m (the surface's lowest point).
 */
struct PointModel {
  std::string name;                        ///< unique among the models of one fit
  std::vector<Eigen::Vector3f> points_O;   ///< surface samples, ~point_spacing_m apart
  std::vector<Eigen::Vector3f> normals_O;  ///< unit surface normals of points_O
  /** Spacing of points_O, meters (sets the visibility test's cell size). > 0. */
  double point_spacing_m = 0.0025;
  Eigen::AlignedBox3f bounds_O;  ///< of the surface
  double base_z_m = 0;           ///< bounds_O.min().z()
  ModelSymmetry symmetry = ModelSymmetry::kNone;

  /**
   * Throws std::invalid_argument naming the model when it has no points, points_O and
   * normals_O differ in size, point_spacing_m is not > 0 or bounds_O is empty.
   */
  void Validate() const;
};

}  // namespace tandem::perception
