#include "scene/world.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <random>
#include <set>
#include <stdexcept>

#include "common/image_io.h"
#include "scene/internal_json_field.h"
#include "scene/internal_urdf_check.h"
#include "scene/natural_objects.h"
#include "scene/object_generator.h"

namespace tandem::scene {
namespace fs = std::filesystem;
using internal::JsonField;
using nlohmann::json;

namespace {

constexpr std::string_view kBuiltin = "builtin:";

double DegToRad(double d) { return d * M_PI / 180.0; }

/** Shared state of one parse: where relative paths start and how meshes load. */
struct ParseContext {
  fs::path base_dir;
  MeshCache& cache;
  PackageResolver resolver;
};

/** A non-negative integer that fits a uint32_t. */
uint32_t Seed(const JsonField& f) {
  const double v = f.NumberIn(0, 4294967295.0);
  if (v != std::floor(v)) {
    f.Fail("must be an integer");
  }
  return static_cast<uint32_t>(v);
}

Table ParseTable(const JsonField& f) {
  f.RequireObject({"size_m", "height_m", "thickness_m", "pose", "rgba", "surface", "surface_seed"});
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
  if (f.Has("surface")) {
    t.surface = f.Get("surface").String();
    if (t.surface != "plain" && t.surface != "gravel") {
      f.Get("surface").Fail("unknown surface '" + t.surface + "' (known: plain, gravel)");
    }
  }
  if (f.Has("surface_seed")) {
    t.surface_seed = Seed(f.Get("surface_seed"));
  }
  return t;
}

/** Where an open box of outside size `size` and wall `wall` stands (see Bin). */
Bin ParseBin(const JsonField& f) {
  f.RequireObject({"xyz", "yaw_deg", "size_m", "wall_m", "rgba"});
  Bin b;
  b.p_W = f.Get("xyz").Numbers(3);
  if (f.Has("yaw_deg")) {
    b.yaw_rad = DegToRad(f.Get("yaw_deg").Number());
  }
  if (f.Has("size_m")) {
    const JsonField s = f.Get("size_m");
    b.size_m = s.Numbers(3);
    if (!(b.size_m.minCoeff() >= 0.02 && b.size_m.maxCoeff() <= 2)) {
      s.Fail("sides must be in [0.02, 2] m");
    }
  }
  if (f.Has("wall_m")) {
    b.wall_m = f.Get("wall_m").NumberIn(0.001, 0.1);
  }
  if (!(2 * b.wall_m < b.size_m.head<2>().minCoeff() && b.wall_m < b.size_m.z())) {
    f.Get(f.Has("wall_m") ? "wall_m" : "size_m")
        .Fail("walls of " + std::to_string(b.wall_m) + " m leave no room inside " +
              std::to_string(b.size_m.x()) + " x " + std::to_string(b.size_m.y()) + " x " +
              std::to_string(b.size_m.z()) + " m");
  }
  if (f.Has("rgba")) {
    b.rgba = f.Get("rgba").Rgba();
  }
  return b;
}

Eigen::Vector3d ParseScale(const JsonField& f) {
  Eigen::Vector3d s =
      f.value().is_number() ? Eigen::Vector3d::Constant(f.Number()) : Eigen::Vector3d(f.Numbers(3));
  if (!(s.minCoeff() > 0)) {
    f.Fail("scale factors must be > 0");
  }
  return s;
}

/** Generates a natural object's mesh (scaled by o.scale) with its mass and color into o. */
void SetNaturalMesh(const NaturalObjectSpec& spec, SceneObject& o) {
  NaturalObject n = MakeNaturalObject(spec);
  if (o.scale != Eigen::Vector3d::Ones()) {
    n.mesh.Transform(Eigen::Isometry3f::Identity(), o.scale.cast<float>());
    n.mass_kg = EnclosedVolume(n.mesh) * n.density_kg_per_m3;
  }
  o.mesh = std::make_shared<const TriMesh>(std::move(n.mesh));
  o.rgba = n.rgba;
  o.mass_kg = n.mass_kg;
  o.material = Material::kOpaque;
  o.name = n.name;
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
  } else if (IsNaturalUri(o.mesh_uri)) {
    try {
      SetNaturalMesh(ParseNaturalUri(o.mesh_uri), o);
    } catch (const std::invalid_argument& e) {
      mesh_field.Fail(e.what());
    }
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
  f.RequireObject({"name", "mesh", "scale", "pose", "on_table", "mass_kg", "rgba", "material",
                   "visible", "physical"});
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
  } else if (o.mesh_uri.starts_with(kBuiltin)) {
    o.name = o.mesh_uri.substr(kBuiltin.size());
  } else if (!IsNaturalUri(o.mesh_uri)) {  // natural objects are named by SetNaturalMesh
    o.name = fs::path(o.mesh_uri).stem().string();
  }
  if (f.Has("pose") == f.Has("on_table")) {
    f.Fail("give exactly one of 'pose' and 'on_table'");
  }
  o.X_WO = f.Has("pose") ? f.Get("pose").Pose() : OnTable(f.Get("on_table"), table, *o.mesh);
  if (f.Has("mass_kg")) {
    o.mass_kg = f.Get("mass_kg").NumberIn(1e-4, 100.0);
  }
  if (f.Has("rgba")) {
    o.rgba = f.Get("rgba").Rgba();
  }
  if (f.Has("material")) {
    o.material = ParseMaterial(f.Get("material"), o);
  }
  if (f.Has("visible")) o.visible = f.Get("visible").Bool();
  if (f.Has("physical")) o.physical = f.Get("physical").Bool();
  if (!o.visible && !o.physical) f.Fail("an object neither visible nor physical is not there");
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
  f.RequireObject({"urdf", "package_paths", "packages", "base_pose", "joints", "camera_frame"});
  RobotPlacement r;
  if (f.Has("packages")) {
    const JsonField packages = f.Get("packages");
    if (!packages.value().is_object()) {
      packages.Fail("expected an object of package name: folder");
    }
    for (const auto& item : packages.value().items()) {
      const std::string& name = item.key();
      const JsonField p = packages.Get(name.c_str());
      fs::path dir = p.String();
      if (dir.is_relative()) dir = ctx.base_dir / dir;
      std::error_code ec;
      if (!fs::is_directory(dir, ec)) p.Fail("folder " + dir.string() + " does not exist");
      dir = fs::absolute(dir).lexically_normal();
      r.packages[name] = dir;
      ctx.resolver.MapPackage(name, dir);
    }
  }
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

/** Portable uniform numbers (std distributions differ between standard libraries). */
double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/** A rotation drawn uniformly (Shoemake's quaternion from three uniform numbers). */
Eigen::Matrix3d RandomRotation(std::mt19937_64& rng) {
  const double u1 = Uniform(rng, 0, 1), u2 = Uniform(rng, 0, 2 * M_PI),
               u3 = Uniform(rng, 0, 2 * M_PI);
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  return Eigen::Quaterniond(a * std::cos(u2), a * std::sin(u2), b * std::cos(u3), b * std::sin(u3))
      .normalized()
      .toRotationMatrix();
}

Pile ParsePileSpec(const JsonField& f, const Table& table) {
  f.RequireObject({"count", "seed", "kinds", "xy", "radius_m"});
  Pile p;
  if (f.Has("count")) {
    const double n = f.Get("count").NumberIn(1, 50);
    if (n != std::floor(n)) {
      f.Get("count").Fail("must be an integer");
    }
    p.count = static_cast<int>(n);
  }
  if (f.Has("seed")) {
    p.seed = Seed(f.Get("seed"));
  }
  if (f.Has("kinds")) {
    const JsonField kinds = f.Get("kinds");
    p.kinds.clear();
    for (const JsonField& k : kinds.Items()) {
      const std::string name = k.String();
      if (!NaturalKindFromName(name)) {
        k.Fail("unknown kind '" + name + "' (known: rock, brick, wood)");
      }
      p.kinds.push_back(name);
    }
    if (p.kinds.empty()) {
      kinds.Fail("is empty; name at least one of rock, brick, wood");
    }
  }
  if (f.Has("xy")) {
    p.xy_T = f.Get("xy").Numbers(2);
  }
  if (f.Has("radius_m")) {
    p.radius_m = f.Get("radius_m").NumberIn(0.02, 2.0);
  }
  const Eigen::Vector2d reach = p.xy_T.cwiseAbs() + Eigen::Vector2d::Constant(p.radius_m);
  if ((reach - table.size_m / 2).maxCoeff() > 1e-9) {
    // The radius is to blame when the disc fits nowhere on the top, else where it is put.
    const bool radius_too_big = p.radius_m > table.size_m.minCoeff() / 2;
    f.Get(radius_too_big || !f.Has("xy") ? "radius_m" : "xy")
        .Fail("the drop region (center (" + std::to_string(p.xy_T.x()) + ", " +
              std::to_string(p.xy_T.y()) + "), radius " + std::to_string(p.radius_m) +
              " m) is not inside the table top (half sizes " +
              std::to_string(table.size_m.x() / 2) + " x " + std::to_string(table.size_m.y() / 2) +
              " m)");
  }
  return p;
}

/**
 * Generates the pile's objects and spawns them above the table: each at the lowest height in
 * one of 40 random spots of the drop disc where its bounding sphere clears the table and every
 * earlier object's by 1 cm (plus 0-2 cm, so that they land one after another), turned at random.
 */
void SpawnPile(Pile& pile, Scene& scene) {
  constexpr double kGap_m = 0.01;
  std::mt19937_64 rng(static_cast<uint64_t>(pile.seed) * 0x9E3779B97F4A7C15ull + 0x5111e);
  struct Placed {
    Eigen::Vector3d c_T;
    double r;
  };
  std::vector<Placed> placed;
  pile.first_object = scene.objects.size();
  const size_t kind_offset = rng() % pile.kinds.size();
  for (size_t k = 0; k < static_cast<size_t>(pile.count); ++k) {
    // Round robin from a random start: every kind is in a pile of at least as many objects.
    const std::string& kind = pile.kinds[(k + kind_offset) % pile.kinds.size()];
    NaturalObjectSpec spec{*NaturalKindFromName(kind),
                           static_cast<uint32_t>(pile.seed * 100u + static_cast<uint32_t>(k)),
                           std::nullopt};
    SceneObject o;
    o.mesh_uri = NaturalUri(spec);
    SetNaturalMesh(spec, o);
    const Eigen::Vector3d c_O = o.mesh->Bounds().center().cast<double>();
    double r = 0;
    for (const Eigen::Vector3f& p : o.mesh->positions) {
      r = std::max(r, (p.cast<double>() - c_O).norm());
    }
    const double disc = std::max(0.0, pile.radius_m - r);
    std::optional<Eigen::Vector3d> best;
    for (int attempt = 0; attempt < 40; ++attempt) {
      const double rho = disc * std::sqrt(Uniform(rng, 0, 1)), phi = Uniform(rng, 0, 2 * M_PI);
      Eigen::Vector3d c(pile.xy_T.x() + rho * std::cos(phi), pile.xy_T.y() + rho * std::sin(phi),
                        r + kGap_m);
      for (const Placed& q : placed) {
        const double reach = r + q.r + kGap_m;
        const double d = (c - q.c_T).head<2>().norm();
        if (d < reach) {
          c.z() = std::max(c.z(), q.c_T.z() + std::sqrt(reach * reach - d * d));
        }
      }
      if (!best || c.z() < best->z()) {
        best = c;
      }
    }
    best->z() += Uniform(rng, 0, 0.02);
    placed.push_back({*best, r});
    const Eigen::Matrix3d R = RandomRotation(rng);
    o.X_WO = scene.table.X_WT * Eigen::Translation3d(*best) * Eigen::Isometry3d(R) *
             Eigen::Translation3d(-c_O);
    scene.objects.push_back(std::move(o));
  }
}

/** Appends the pile's objects, named uniquely after the objects already there. */
void ParsePile(const JsonField& f, Scene& scene) {
  Pile pile = ParsePileSpec(f, scene.table);
  SpawnPile(pile, scene);
  std::set<std::string> names;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    SceneObject& o = scene.objects[i];
    const std::string stem = o.name;
    for (int k = 2; i >= pile.first_object && names.count(o.name); ++k) {
      o.name = stem + "_" + std::to_string(k);
    }
    names.insert(o.name);
    o.label = static_cast<uint16_t>(i + 1);
  }
  scene.pile = std::move(pile);
}

}  // namespace

bool Bin::Contains(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d p_B = Eigen::AngleAxisd(-yaw_rad, Eigen::Vector3d::UnitZ()) * (p - p_W);
  const Eigen::Vector2d inner = 0.5 * size_m.head<2>() - Eigen::Vector2d::Constant(wall_m);
  return std::abs(p_B.x()) < inner.x() && std::abs(p_B.y()) < inner.y() && p_B.z() >= 0 &&
         p_B.z() <= size_m.z();
}

Scene ParseScene(const std::string& json_text, const fs::path& base_dir, MeshCache* cache,
                 const std::string& what) {
  json doc;
  try {
    doc = json::parse(json_text);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(what + ": not valid JSON: " + e.what());
  }
  const JsonField root(doc, "", what);
  root.RequireObject({"name", "floor_size_m", "table", "objects", "pile", "bin", "robot"});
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
  if (root.Has("pile")) {
    ParsePile(root.Get("pile"), scene);
  }
  if (root.Has("bin")) {
    scene.bin = ParseBin(root.Get("bin"));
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

}  // namespace tandem::scene
