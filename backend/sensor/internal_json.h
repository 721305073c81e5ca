#pragma once
/** @file JSON forms of intrinsics and poses shared by the recorded source and snapshot files. */

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string>

#include "common/camera.h"

namespace tandem::sensor::internal {

/** {"width", "height", "fx_px", "fy_px", "cx_px", "cy_px"}. */
nlohmann::json IntrinsicsToJson(const CameraIntrinsics& intrinsics);
/**
 * Reads and validates intrinsics; `where` (a file name) prefixes every error, which names the
 * missing or bad field. Throws std::runtime_error.
 */
CameraIntrinsics IntrinsicsFromJson(const nlohmann::json& j, const std::string& where);

/** {"xyz": [x, y, z], "quat_wxyz": [w, x, y, z]}. */
nlohmann::json PoseToJson(const Eigen::Isometry3d& X_AB);
/** The inverse of PoseToJson; the quaternion is normalised. Throws std::runtime_error. */
Eigen::Isometry3d PoseFromJson(const nlohmann::json& j, const std::string& where);

/** Parses text as JSON; a syntax error becomes std::runtime_error naming `where`. */
nlohmann::json ParseJson(const std::string& text, const std::string& where);

}  // namespace tandem::sensor::internal
