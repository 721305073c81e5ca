// SceneToJson: a scene written back as a scene file (poses as xyz + rpy in degrees, rounded so
// that writing a parsed file again is stable; a pile's objects as plain objects).
#include <cmath>

#include "scene/internal_json_field.h"
#include "scene/world.h"

namespace tandem::scene {

using nlohmann::json;

namespace {

double RadToDeg(double r) { return r * 180.0 / M_PI; }

/** Rounds to `step` and turns -0 into 0, so that writing a parsed file again is stable. */
double Canonical(double v, double step) { return std::round(v / step) * step + 0.0; }

json PoseToJson(const Eigen::Isometry3d& X) {
  const Eigen::Vector3d t = X.translation().unaryExpr([](double v) { return Canonical(v, 1e-12); });
  const Eigen::Vector3d rpy = internal::RpyFromRotation(X.linear()).unaryExpr([](double r) {
    return Canonical(RadToDeg(r), 1e-9);
  });
  return {{"xyz", {t.x(), t.y(), t.z()}}, {"rpy_deg", {rpy.x(), rpy.y(), rpy.z()}}};
}

json RgbaToJson(const Eigen::Vector4f& c) { return {c[0], c[1], c[2], c[3]}; }

const char* MaterialName(Material m) {
  switch (m) {
    case Material::kTranslucent:
      return "translucent";
    case Material::kTextured:
      return "textured";
    default:
      return "opaque";
  }
}

json ObjectToJson(const SceneObject& o) {
  json j = {
      {"name", o.name},       {"mesh", o.mesh_uri},         {"pose", PoseToJson(o.X_WO)},
      {"mass_kg", o.mass_kg}, {"rgba", RgbaToJson(o.rgba)}, {"material", MaterialName(o.material)}};
  if (o.scale != Eigen::Vector3d::Ones()) {
    j["scale"] = {o.scale.x(), o.scale.y(), o.scale.z()};
  }
  if (!o.visible) j["visible"] = false;
  if (!o.physical) j["physical"] = false;
  return j;
}

json RobotToJson(const RobotPlacement& r) {
  json paths = json::array();
  for (const auto& p : r.package_paths) {
    paths.push_back(p.string());
  }
  json packages = json::object();
  for (const auto& [name, dir] : r.packages) packages[name] = dir.string();
  json joints = json::object();
  for (const auto& [name, v] : r.joint_positions) {
    joints[name] = v;
  }
  return {{"urdf", r.urdf.string()}, {"package_paths", paths},
          {"packages", packages},    {"base_pose", PoseToJson(r.X_WB)},
          {"joints", joints},        {"camera_frame", r.camera_frame}};
}

}  // namespace

std::string SceneToJson(const Scene& scene) {
  const Table& t = scene.table;
  const Eigen::Vector3d x_axis = t.X_WT.linear().col(0);
  json table = {{"size_m", {t.size_m.x(), t.size_m.y()}},
                {"height_m", t.height_m},
                {"thickness_m", t.thickness_m},
                {"pose",
                 {{"xy", {t.X_WT.translation().x(), t.X_WT.translation().y()}},
                  {"yaw_deg", Canonical(RadToDeg(std::atan2(x_axis.y(), x_axis.x())), 1e-9)}}},
                {"rgba", RgbaToJson(t.rgba)},
                {"surface", t.surface},
                {"surface_seed", t.surface_seed}};
  json objects = json::array();
  for (const auto& o : scene.objects) {
    objects.push_back(ObjectToJson(o));
  }
  json doc = {{"name", scene.name},
              {"floor_size_m", scene.floor_size_m},
              {"table", table},
              {"objects", objects}};
  if (scene.bin) {
    const Bin& b = *scene.bin;
    doc["bin"] = {{"xyz", {b.p_W.x(), b.p_W.y(), b.p_W.z()}},
                  {"yaw_deg", Canonical(RadToDeg(b.yaw_rad), 1e-9)},
                  {"size_m", {b.size_m.x(), b.size_m.y(), b.size_m.z()}},
                  {"wall_m", b.wall_m},
                  {"rgba", RgbaToJson(b.rgba)}};
  }
  if (!scene.robot.urdf.empty()) {
    doc["robot"] = RobotToJson(scene.robot);
  }
  return doc.dump(2) + "\n";
}

}  // namespace tandem::scene
