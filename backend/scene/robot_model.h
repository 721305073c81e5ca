#pragma once
/** @file A robot loaded from URDF: links, joints and visual geometry (the immutable model). */

#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "scene/mesh.h"
#include "scene/mesh_loader.h"

namespace tandem::scene {

enum class JointType { kFixed, kRevolute, kContinuous, kPrismatic, kFloating, kPlanar };

/** A visual shape attached to a link, posed at X_LG in the link frame L. */
struct VisualGeometry {
  MeshPtr mesh;  // primitives are tessellated at load time, so every shape is a mesh
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();
  Eigen::Vector4f rgba{0.7f, 0.7f, 0.7f, 1.0f};
  std::string source;  // "box", "cylinder", "sphere" or the mesh file, for display
};

struct Link {
  std::string name;
  int parent_joint = -1;  // index into RobotModel::joints, -1 for the root
  std::vector<VisualGeometry> visuals;
  std::vector<VisualGeometry> collisions;
  double mass_kg = 0;
  bool has_inertia = false;
};

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  // joint frame in the parent link
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();
  double lower = 0, upper = 0;  // rad or m; equal for continuous/fixed
  double velocity_limit = 0, effort_limit = 0;
  /** Index into RobotModel's position vector, or -1 for fixed and mimic joints. */
  int q_index = -1;
  /** Mimic: position = multiplier * q(mimic_joint) + offset. */
  int mimic_joint = -1;
  double mimic_multiplier = 1, mimic_offset = 0;
};

/** Options for loading a URDF. */
struct RobotLoadOptions {
  PackageResolver resolver;
  bool load_collision = true;
  /** When false, a missing or unreadable mesh is a warning and the visual is dropped. */
  bool strict_meshes = false;
};

/**
 * The immutable robot model. Joints and links are in topological order (parents first).
 * Movable non-mimic joints get consecutive q indices in that order: `positions` vectors
 * used with this model have num_positions() entries.
 */
class RobotModel {
 public:
  /**
   * Parses a URDF file with urdfdom and loads its meshes. Throws std::runtime_error naming
   * the file (and element, where urdfdom tells it) when it cannot be parsed. Warnings
   * (missing inertia, unknown mesh, ...) are collected in warnings().
   */
  static RobotModel LoadUrdfFile(const std::filesystem::path& path,
                                 const RobotLoadOptions& options = {}, MeshCache* cache = nullptr);
  /** As LoadUrdfFile for URDF text; relative mesh paths resolve against base_dir. */
  static RobotModel LoadUrdfString(const std::string& xml, const std::filesystem::path& base_dir,
                                   const RobotLoadOptions& options = {},
                                   MeshCache* cache = nullptr);

  const std::string& name() const { return name_; }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  int num_positions() const { return num_positions_; }
  /** Index of a link / joint by name, or nullopt. */
  std::optional<int> FindLink(const std::string& name) const;
  std::optional<int> FindJoint(const std::string& name) const;
  /** Joint index -> q index for each position, in q order. */
  std::vector<int> PositionJoints() const;
  /** Zero positions, clamped into the joint limits. */
  std::vector<double> DefaultPositions() const;
  size_t TotalVisualTriangles() const;

 private:
  friend class internal_RobotBuilder;
  std::string name_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<std::string> warnings_;
  int num_positions_ = 0;
};

}  // namespace tandem::scene
