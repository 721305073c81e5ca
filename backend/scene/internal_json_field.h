#pragma once
/**
 * @file A JSON value with its path in the document ("objects[2].pose.xyz"), so that every
 * error in a scene file names the file, the field and the problem.
 */

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace tandem::scene::internal {

class JsonField {
 public:
  JsonField(const nlohmann::json& value, std::string path, const std::string& what)
      : value_(value), path_(std::move(path)), what_(what) {}

  /** Throws std::invalid_argument "<what>: <path>: <problem>". */
  [[noreturn]] void Fail(const std::string& problem) const;

  const nlohmann::json& value() const { return value_; }
  const std::string& path() const { return path_; }
  bool Has(const char* key) const { return value_.contains(key); }

  /** Requires an object whose keys are all in `known` (catches typos). */
  void RequireObject(std::initializer_list<const char*> known) const;
  /** The member `key`; throws if missing. */
  JsonField Get(const char* key) const;
  /** Elements of an array. */
  std::vector<JsonField> Items() const;

  double Number() const;
  /** A number in [lo, hi]. */
  double NumberIn(double lo, double hi) const;
  std::string String() const;
  /** A boolean; fails naming the path for another type. */
  bool Bool() const;
  /** An array of exactly n numbers. */
  Eigen::VectorXd Numbers(int n) const;
  /** An array of 4 numbers in [0, 1]. */
  Eigen::Vector4f Rgba() const;
  /** {"xyz": [3], "rpy_deg": [3] | "yaw_deg": d}: R = Rz(yaw) Ry(pitch) Rx(roll) as URDF. */
  Eigen::Isometry3d Pose() const;

 private:
  [[noreturn]] void FailUnknownKey(const std::string& key,
                                   std::initializer_list<const char*> known) const;

  const nlohmann::json& value_;
  std::string path_;
  const std::string& what_;
};

/** URDF-convention rotation from roll, pitch, yaw in radians. */
Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy_rad);
/** Inverse of RotationFromRpy (pitch in [-pi/2, pi/2]). */
Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R);

}  // namespace tandem::scene::internal
