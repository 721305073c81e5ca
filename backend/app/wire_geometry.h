#pragma once
/** @file Geometry values as the wire writes them: a 3-vector as [x, y, z]. */

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace tandem::app {

inline nlohmann::json Vector3Json(const Eigen::Vector3d& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}

}  // namespace tandem::app
