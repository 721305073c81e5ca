#include "scene/internal_json_field.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tandem::scene::internal {
namespace {

std::string Brief(const nlohmann::json& v) {
  std::string s = v.dump();
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

double DegToRad(double d) { return d * M_PI / 180.0; }

}  // namespace

void JsonField::Fail(const std::string& problem) const {
  throw std::invalid_argument(what_ + ": " + (path_.empty() ? "(top level)" : path_) + ": " +
                              problem);
}

void JsonField::RequireObject(std::initializer_list<const char*> known) const {
  if (!value_.is_object()) {
    Fail("expected an object, got " + Brief(value_));
  }
  for (const auto& [key, v] : value_.items()) {
    bool ok = false;
    for (const char* k : known) {
      ok |= key == k;
    }
    if (!ok) {
      FailUnknownKey(key, known);
    }
  }
}

void JsonField::FailUnknownKey(const std::string& key,
                               std::initializer_list<const char*> known) const {
  std::string msg = "unknown key '" + key + "' (known: ";
  for (const char* k : known) {
    msg += msg.back() == ' ' ? "" : ", ";
    msg += k;
  }
  Fail(msg + ")");
}

JsonField JsonField::Get(const char* key) const {
  const std::string child = path_.empty() ? key : path_ + "." + key;
  if (!value_.is_object() || !value_.contains(key)) {
    JsonField(value_, child, what_).Fail("is missing");
  }
  return JsonField(value_.at(key), child, what_);
}

std::vector<JsonField> JsonField::Items() const {
  if (!value_.is_array()) {
    Fail("expected an array, got " + Brief(value_));
  }
  std::vector<JsonField> out;
  for (size_t i = 0; i < value_.size(); ++i) {
    out.emplace_back(value_[i], path_ + "[" + std::to_string(i) + "]", what_);
  }
  return out;
}

double JsonField::Number() const {
  if (!value_.is_number()) {
    Fail("expected a number, got " + Brief(value_));
  }
  return value_.get<double>();
}

double JsonField::NumberIn(double lo, double hi) const {
  const double v = Number();
  if (!(v >= lo && v <= hi)) {
    std::ostringstream os;
    os << v << " is outside [" << lo << ", " << hi << "]";
    Fail(os.str());
  }
  return v;
}

bool JsonField::Bool() const {
  if (!value_.is_boolean()) Fail(std::string("must be true or false, got ") + value_.type_name());
  return value_.get<bool>();
}

std::string JsonField::String() const {
  if (!value_.is_string()) {
    Fail("expected a string, got " + Brief(value_));
  }
  return value_.get<std::string>();
}

Eigen::VectorXd JsonField::Numbers(int n) const {
  if (!value_.is_array() || static_cast<int>(value_.size()) != n) {
    Fail("expected an array of " + std::to_string(n) + " numbers, got " + Brief(value_));
  }
  Eigen::VectorXd out(n);
  for (int i = 0; i < n; ++i) {
    out[i] = Items()[i].Number();
  }
  return out;
}

Eigen::Vector4f JsonField::Rgba() const {
  const Eigen::VectorXd c = Numbers(4);
  for (int i = 0; i < 4; ++i) {
    if (!(c[i] >= 0 && c[i] <= 1)) {
      Fail("rgba component " + std::to_string(i) + " is outside [0, 1]");
    }
  }
  return c.cast<float>();
}

Eigen::Isometry3d JsonField::Pose() const {
  RequireObject({"xyz", "rpy_deg", "yaw_deg"});
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (Has("xyz")) {
    X.translation() = Get("xyz").Numbers(3);
  }
  if (Has("rpy_deg") && Has("yaw_deg")) {
    Fail("give either 'rpy_deg' or 'yaw_deg', not both");
  }
  if (Has("rpy_deg")) {
    const Eigen::Vector3d rpy = Get("rpy_deg").Numbers(3);
    X.linear() = RotationFromRpy(rpy.unaryExpr(&DegToRad));
  } else if (Has("yaw_deg")) {
    X.linear() = RotationFromRpy({0, 0, DegToRad(Get("yaw_deg").Number())});
  }
  return X;
}

Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  if (std::abs(R(2, 0)) > 1 - 1e-12) {
    // Gimbal lock: roll and yaw share an axis; put it all in yaw.
    return {0, pitch, std::atan2(-R(0, 1), R(1, 1))};
  }
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

}  // namespace tandem::scene::internal
