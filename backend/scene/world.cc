#include "scene/world.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <set>
#include <stdexcept>

#include "common/image_io.h"
#include "scene/internal_json_field.h"
#include "scene/internal_urdf_check.h"
#include "scene/object_generator.h"

namespace tandem::scene {
namespace fs = std::filesystem;
using internal::JsonField;
using nlohmann::json;

namespace {

constexpr std::string_view kBuiltin = "builtin:";

double RadToDeg(double r) { return r * 180.0 / M_PI; }
double DegToRad(double d) { return d * M_PI / 180.0; }

/** Shared state of one parse: where relative paths start and how meshes load. */
struct ParseContext {
  fs::path base_dir;
  MeshCache& cache;
  PackageResolver resolver;
};

Table ParseTable(const JsonField& f) {
  f.RequireObject({"size_m", "height_m", "thickness_m", "pose", "rgba"});
  Table t;
  if (f.Has("size_m")) {
    const JsonField s = f.Get("size_m");
    t.size_m = s.Numbers(2);
    if (!(t.size_m.minCoeff() > 0.05 && t.size_m.maxCoeff() <= 10)) {
      s.Fail("sides must be in (0.05, 10] m");
    }
  }
  if (f.Has("height_m")) {
    t.height_m = f.Get("height_m").NumberIn(0.0, 3.0);
  }
  if (f.Has("thickness_m")) {
    t.thickness_m = f.Get("thickness_m").NumberIn(0.005, 0.5);
  }
  if (t.thickness_m > t.height_m && t.height_m > 0) {
    f.Get("thickness_m").Fail("is more than height_m");
  }
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double yaw_deg = 0;
  if (f.Has("pose")) {
    const JsonField p = f.Get("pose");
    p.RequireObject({"xy", "yaw_deg"});
    if (p.Has("xy")) {
      xy = p.Get("xy").Numbers(2);
    }
    if (p.Has("yaw_deg")) {
      yaw_deg = p.Get("yaw_deg").Number();
    }
  }
  t.X_WT = Eigen::Translation3d(xy.x(), xy.y(), t.height_m) *
           Eigen::AngleAxisd(DegToRad(yaw_deg), Eigen::Vector3d::UnitZ());
  if (f.Has("rgba")) {
    t.rgba = f.Get("rgba").Rgba();
  }
  return t;
}

Eigen::Vector3d ParseScale(const JsonField& f) {
  Eigen::Vector3d s =
      f.value().is_number() ? Eigen::Vector3d::Constant(f.Number()) : Eigen::Vector3d(f.Numbers(3));
  if (!(s.minCoeff() > 0)) {
    f.Fail("scale factors must be > 0");
  }
  return s;
}

/** Loads the object's mesh and fills in the built-in look where the file does not say. */
void LoadObjectMesh(const JsonField& mesh_field, ParseContext& ctx, SceneObject& o) {
  o.mesh_uri = mesh_field.String();
  const Eigen::Vector3f scale = o.scale.cast<float>();
  if (o.mesh_uri.starts_with(kBuiltin)) {
    const std::string name = o.mesh_uri.substr(kBuiltin.size());
    try {
      TriMesh m = MakeBuiltinObject(name);
      if (scale != Eigen::Vector3f::Ones()) {
        m.Transform(Eigen::Isometry3f::Identity(), scale);
      }
      o.mesh = std::make_shared<const TriMesh>(std::move(m));
    } catch (const std::invalid_argument& e) {
      mesh_field.Fail(e.what());
    }
    const BuiltinLook look = BuiltinObjectLook(name);
    o.rgba = Eigen::Vector4f(look.r, look.g, look.b, look.a);
    o.mass_kg = look.mass_kg;
    o.material = look.translucent ? Material::kTranslucent : Material::kOpaque;
  } else {
    try {
      o.mesh = ctx.cache.Load(ctx.resolver.Resolve(o.mesh_uri, ctx.base_dir), scale);
    } catch (const std::runtime_error& e) {
      mesh_field.Fail(e.what());
    }
  }
  if (o.mesh->texture && o.material == Material::kOpaque) {
    o.material = Material::kTextured;
  }
}

Material ParseMaterial(const JsonField& f, const SceneObject& o) {
  const std::string m = f.String();
  if (m == "opaque") {
    return Material::kOpaque;
  }
  if (m == "translucent") {
    return Material::kTranslucent;
  }
  if (m == "textured") {
    if (!o.mesh->texture) {
      f.Fail("'textured' but mesh '" + o.mesh_uri + "' has no texture");
    }
    return Material::kTextured;
  }
  f.Fail("unknown material '" + m + "' (known: opaque, translucent, textured)");
}

/** Stands the object on the table top: xy in the table frame T, z from the mesh's lowest point. */
Eigen::Isometry3d OnTable(const JsonField& f, const Table& table, const TriMesh& mesh) {
  f.RequireObject({"xy", "yaw_deg"});
  const JsonField xy_field = f.Get("xy");
  const Eigen::Vector2d xy = xy_field.Numbers(2);
  if ((xy.cwiseAbs() - table.size_m / 2).maxCoeff() > 0) {
    xy_field.Fail("(" + std::to_string(xy.x()) + ", " + std::to_string(xy.y()) +
                  ") is off the table top (half sizes " + std::to_string(table.size_m.x() / 2) +
                  " x " + std::to_string(table.size_m.y() / 2) + " m)");
  }
  const double yaw = f.Has("yaw_deg") ? DegToRad(f.Get("yaw_deg").Number()) : 0.0;
  // A yaw leaves the lowest point's height unchanged.
  const double min_z = mesh.Bounds().min().z();
  return table.X_WT * Eigen::Translation3d(xy.x(), xy.y(), -min_z) *
         Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
}

SceneObject ParseObject(const JsonField& f, const Table& table, ParseContext& ctx) {
  f.RequireObject({"name", "mesh", "scale", "pose", "on_table", "mass_kg", "rgba", "material"});
  SceneObject o;
  if (f.Has("scale")) {
    o.scale = ParseScale(f.Get("scale"));
  }
  LoadObjectMesh(f.Get("mesh"), ctx, o);
  if (f.Has("name")) {
    o.name = f.Get("name").String();
    if (o.name.empty()) {
      f.Get("name").Fail("is empty");
    }
  } else {
    o.name = o.mesh_uri.starts_with(kBuiltin) ? o.mesh_uri.substr(kBuiltin.size())
                                              : fs::path(o.mesh_uri).stem().string();
  }
  if (f.Has("pose") == f.Has("on_table")) {
    f.Fail("give exactly one of 'pose' and 'on_table'");
  }
  o.X_WO = f.Has("pose") ? f.Get("pose").Pose() : OnTable(f.Get("on_table"), table, *o.mesh);
  if (f.Has("mass_kg")) {
    o.mass_kg = f.Get("mass_kg").NumberIn(1e-3, 100.0);
  }
  if (f.Has("rgba")) {
    o.rgba = f.Get("rgba").Rgba();
  }
  if (f.Has("material")) {
    o.material = ParseMaterial(f.Get("material"), o);
  }
  return o;
}

fs::path ResolveFile(const JsonField& f, const ParseContext& ctx) {
  try {
    return ctx.resolver.Resolve(f.String(), ctx.base_dir);
  } catch (const std::runtime_error& e) {
    f.Fail(e.what());
  }
}

/** Checks joint names and the camera frame against the URDF (structure only, no meshes). */
void CheckAgainstUrdf(const JsonField& f, const RobotPlacement& r) {
  const std::vector<uint8_t> bytes = ReadFileBytes(r.urdf);
  internal::UrdfOutline outline;
  try {
    outline = internal::CheckUrdf(std::string(bytes.begin(), bytes.end()), r.urdf.string());
  } catch (const std::runtime_error& e) {
    f.Get("urdf").Fail(e.what());
  }
  for (const auto& [joint, value] : r.joint_positions) {
    const auto it = outline.joint_types.find(joint);
    const JsonField jf = f.Get("joints").Get(joint.c_str());
    if (it == outline.joint_types.end()) {
      jf.Fail("robot '" + outline.robot_name + "' has no such joint");
    }
    if (it->second == "fixed" || it->second == "floating" || it->second == "planar") {
      jf.Fail("joint is " + it->second + " and has no position");
    }
  }
  const auto& links = outline.links;
  if (std::find(links.begin(), links.end(), r.camera_frame) == links.end()) {
    const std::string problem =
        "robot '" + outline.robot_name + "' has no link '" + r.camera_frame + "'";
    if (f.Has("camera_frame")) {
      f.Get("camera_frame").Fail(problem);
    }
    f.Fail(problem + " (the default camera_frame); set camera_frame");
  }
}

RobotPlacement ParseRobot(const JsonField& f, ParseContext& ctx) {
  f.RequireObject({"urdf", "package_paths", "base_pose", "joints", "camera_frame"});
  RobotPlacement r;
  if (f.Has("package_paths")) {
    for (const JsonField& p : f.Get("package_paths").Items()) {
      fs::path dir = p.String();
      if (dir.is_relative()) {
        dir = ctx.base_dir / dir;
      }
      std::error_code ec;
      if (!fs::is_directory(dir, ec)) {
        p.Fail("folder " + dir.string() + " does not exist");
      }
      dir = fs::absolute(dir).lexically_normal();
      r.package_paths.push_back(dir);
      ctx.resolver.AddSearchPath(dir);
    }
  }
  r.urdf = ResolveFile(f.Get("urdf"), ctx);
  if (f.Has("base_pose")) {
    r.X_WB = f.Get("base_pose").Pose();
  }
  if (f.Has("joints")) {
    const JsonField joints = f.Get("joints");
    if (!joints.value().is_object()) {
      joints.Fail("expected an object of joint name: value");
    }
    for (const auto& [name, v] : joints.value().items()) {
      r.joint_positions[name] = joints.Get(name.c_str()).Number();
    }
  }
  if (f.Has("camera_frame")) {
    r.camera_frame = f.Get("camera_frame").String();
  }
  CheckAgainstUrdf(f, r);
  return r;
}

void ParseObjects(const JsonField& f, ParseContext& ctx, Scene& scene) {
  std::set<std::string> names;
  for (const JsonField& item : f.Items()) {
    SceneObject o = ParseObject(item, scene.table, ctx);
    if (!item.Has("name")) {
      // Derived names get a suffix to stay unique: two soup cans are soup_can and soup_can_2.
      const std::string stem = o.name;
      for (int k = 2; names.count(o.name); ++k) {
        o.name = stem + "_" + std::to_string(k);
      }
    }
    if (!names.insert(o.name).second) {
      item.Get("name").Fail("'" + o.name + "' is used twice");
    }
    o.label = static_cast<uint16_t>(scene.objects.size() + 1);
    scene.objects.push_back(std::move(o));
  }
}

}  // namespace

Scene ParseScene(const std::string& json_text, const fs::path& base_dir, MeshCache* cache,
                 const std::string& what) {
  json doc;
  try {
    doc = json::parse(json_text);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(what + ": not valid JSON: " + e.what());
  }
  const JsonField root(doc, "", what);
  root.RequireObject({"name", "floor_size_m", "table", "objects", "robot"});
  MeshCache local_cache;
  ParseContext ctx{fs::absolute(base_dir), cache ? *cache : local_cache, {}};
  Scene scene;
  scene.name = root.Has("name") ? root.Get("name").String() : "scene";
  if (root.Has("floor_size_m")) {
    scene.floor_size_m = root.Get("floor_size_m").NumberIn(1.0, 100.0);
  }
  // The robot first: its package paths also resolve package:// object meshes.
  if (root.Has("robot")) {
    scene.robot = ParseRobot(root.Get("robot"), ctx);
  }
  if (root.Has("table")) {
    scene.table = ParseTable(root.Get("table"));
  }
  if (root.Has("objects")) {
    ParseObjects(root.Get("objects"), ctx, scene);
  }
  scene.table.label = static_cast<uint16_t>(scene.objects.size() + 1);
  return scene;
}

Scene LoadSceneFile(const fs::path& path, MeshCache* cache) {
  std::vector<uint8_t> bytes;
  try {
    bytes = ReadFileBytes(path);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(path.string() + ": cannot read scene file: " + e.what());
  }
  Scene scene = ParseScene(std::string(bytes.begin(), bytes.end()),
                           fs::absolute(path).parent_path(), cache, path.string());
  scene.source = fs::absolute(path).lexically_normal();
  return scene;
}

namespace {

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
  return j;
}

json RobotToJson(const RobotPlacement& r) {
  json paths = json::array();
  for (const auto& p : r.package_paths) {
    paths.push_back(p.string());
  }
  json joints = json::object();
  for (const auto& [name, v] : r.joint_positions) {
    joints[name] = v;
  }
  return {{"urdf", r.urdf.string()},
          {"package_paths", paths},
          {"base_pose", PoseToJson(r.X_WB)},
          {"joints", joints},
          {"camera_frame", r.camera_frame}};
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
                {"rgba", RgbaToJson(t.rgba)}};
  json objects = json::array();
  for (const auto& o : scene.objects) {
    objects.push_back(ObjectToJson(o));
  }
  json doc = {{"name", scene.name},
              {"floor_size_m", scene.floor_size_m},
              {"table", table},
              {"objects", objects}};
  if (!scene.robot.urdf.empty()) {
    doc["robot"] = RobotToJson(scene.robot);
  }
  return doc.dump(2) + "\n";
}

namespace {

bool HoldsResources(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir / "robots", ec) && fs::is_directory(dir / "scenes", ec);
}

std::optional<fs::path> FindUpwards(fs::path dir) {
  for (; !dir.empty(); dir = dir.parent_path()) {
    if (HoldsResources(dir)) {
      return dir;
    }
    if (dir == dir.root_path()) {
      break;
    }
  }
  return std::nullopt;
}

}  // namespace

fs::path ResourceRoot() {
  if (const char* home = std::getenv("TANDEM_HOME"); home != nullptr && *home != '\0') {
    if (!HoldsResources(home)) {
      throw std::runtime_error(std::string("TANDEM_HOME=") + home +
                               " does not hold robots/ and scenes/");
    }
    return fs::absolute(home).lexically_normal();
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    if (auto root = FindUpwards(exe.parent_path())) {
      return *root;
    }
  }
  if (auto root = FindUpwards(fs::current_path())) {
    return *root;
  }
  throw std::runtime_error(
      "cannot find the folder holding robots/ and scenes/ (looked upwards from the executable " +
      exe.string() + " and the current folder); set TANDEM_HOME");
}

fs::path DefaultScenePath() { return ResourceRoot() / "scenes" / "default.json"; }

}  // namespace tandem::scene
