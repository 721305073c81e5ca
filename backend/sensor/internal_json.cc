#include "sensor/internal_json.h"

#include <stdexcept>

namespace tandem::sensor::internal {
namespace {

[[noreturn]] void Fail(const std::string& where, const std::string& field, const std::string& why) {
  throw std::runtime_error(where + ": field \"" + field + "\" " + why);
}

double Number(const nlohmann::json& j, const std::string& field, const std::string& where) {
  if (!j.is_object() || !j.contains(field)) {
    Fail(where, field, "is missing");
  }
  if (!j[field].is_number()) {
    Fail(where, field, "is not a number: " + j[field].dump());
  }
  return j[field].get<double>();
}

template <int N>
Eigen::Matrix<double, N, 1> Vector(const nlohmann::json& j, const std::string& field,
                                   const std::string& where) {
  if (!j.is_object() || !j.contains(field)) {
    Fail(where, field, "is missing");
  }
  const nlohmann::json& a = j[field];
  if (!a.is_array() || a.size() != N) {
    Fail(where, field, "must be an array of " + std::to_string(N) + " numbers, got " + a.dump());
  }
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) {
    if (!a[i].is_number()) {
      Fail(where, field, "has a non-number: " + a.dump());
    }
    out[i] = a[i].get<double>();
  }
  return out;
}

}  // namespace

nlohmann::json IntrinsicsToJson(const CameraIntrinsics& k) {
  return {{"width", k.width}, {"height", k.height}, {"fx_px", k.fx_px},
          {"fy_px", k.fy_px}, {"cx_px", k.cx_px},   {"cy_px", k.cy_px}};
}

CameraIntrinsics IntrinsicsFromJson(const nlohmann::json& j, const std::string& where) {
  CameraIntrinsics k;
  const double width = Number(j, "width", where), height = Number(j, "height", where);
  if (width != static_cast<int>(width) || width <= 0) {
    Fail(where, "width", "must be a positive integer");
  }
  if (height != static_cast<int>(height) || height <= 0) {
    Fail(where, "height", "must be a positive integer");
  }
  k.width = static_cast<int>(width);
  k.height = static_cast<int>(height);
  k.fx_px = Number(j, "fx_px", where);
  k.fy_px = Number(j, "fy_px", where);
  k.cx_px = Number(j, "cx_px", where);
  k.cy_px = Number(j, "cy_px", where);
  try {
    k.Validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(where + ": " + e.what());
  }
  return k;
}

nlohmann::json PoseToJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.rotation());
  const Eigen::Vector3d p = X.translation();
  return {{"xyz", {p.x(), p.y(), p.z()}}, {"quat_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

Eigen::Isometry3d PoseFromJson(const nlohmann::json& j, const std::string& where) {
  const Eigen::Vector3d xyz = Vector<3>(j, "xyz", where);
  const Eigen::Vector4d wxyz = Vector<4>(j, "quat_wxyz", where);
  if (wxyz.norm() < 1e-9) {
    Fail(where, "quat_wxyz", "has zero norm");
  }
  Eigen::Quaterniond q(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
  q.normalize();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = xyz;
  return X;
}

nlohmann::json ParseJson(const std::string& text, const std::string& where) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(where + ": invalid JSON: " + e.what());
  }
}

}  // namespace tandem::sensor::internal
