#include "render/draw_list.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <random>
#include <stdexcept>
#include <string>

namespace tandem::render {
namespace {

void DemandPositive(double value, const char* field) {
  if (!(value > 0)) {
    throw std::invalid_argument(std::string(field) + " = " + std::to_string(value) +
                                " must be > 0");
  }
}

scene::MeshPtr Box(double x, double y, double z) {
  return std::make_shared<const scene::TriMesh>(scene::MakeBox(
      Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z))));
}

/** Portable uniform numbers (std distributions differ between standard libraries). */
class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}
  float Uniform(float lo, float hi) {
    return lo + (hi - lo) * static_cast<float>(static_cast<double>(engine_() >> 11) * 0x1.0p-53);
  }

 private:
  std::mt19937_64 engine_;
};

/** Per-pixel grit between the pebbles: a hash of the pixel, in [-1, 1]. */
float Grit(uint32_t x, uint32_t y, uint32_t seed) {
  uint32_t h = x * 0x8da6b343u ^ y * 0xd8163841u ^ seed * 0xcb1ab31fu;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return static_cast<float>(h & 0xffff) / 32767.5f - 1.0f;
}

/** The look of one pebble: an ellipse with axes a, b (px) turned by angle, and a color. */
struct Pebble {
  float cx, cy, a, b, angle;
  Eigen::Vector3f rgb;
};

Pebble RandomPebble(Rng& rng, int size) {
  static const Eigen::Vector3f kPalette[] = {
      {0.62f, 0.61f, 0.58f},  // light grey
      {0.45f, 0.44f, 0.43f},  // grey
      {0.30f, 0.29f, 0.29f},  // dark grey
      {0.56f, 0.47f, 0.38f},  // brown
      {0.70f, 0.63f, 0.52f},  // beige
      {0.42f, 0.34f, 0.28f},  // dark brown
      {0.78f, 0.76f, 0.72f},  // white quartz
  };
  Pebble p;
  p.cx = rng.Uniform(0, static_cast<float>(size));
  p.cy = rng.Uniform(0, static_cast<float>(size));
  // Sizes in proportion to the texture (3-12 px at 1024).
  const float scale = static_cast<float>(size) / 1024.0f;
  const float r = scale * 3.0f * std::pow(4.0f, rng.Uniform(0, 1));
  p.a = r * rng.Uniform(1.0f, 1.6f);
  p.b = r * rng.Uniform(0.7f, 1.0f);
  p.angle = rng.Uniform(0, static_cast<float>(M_PI));
  const int k = std::min(6, static_cast<int>(rng.Uniform(0, 7)));
  p.rgb = kPalette[k] * rng.Uniform(0.85f, 1.15f) + Eigen::Vector3f(rng.Uniform(-0.03f, 0.03f),
                                                                    rng.Uniform(-0.03f, 0.03f),
                                                                    rng.Uniform(-0.03f, 0.03f));
  return p;
}

/**
 * Paints one pebble into the float image (wrapping at the edges, so the texture tiles):
 * a shadow offset down-right, then the dome, lit from the top left with Lambert and a little
 * gloss.
 */
void PaintPebble(const Pebble& p, int size, std::vector<Eigen::Vector3f>& rgb) {
  const float c = std::cos(p.angle), s = std::sin(p.angle);
  // Half extents of the rotated ellipse's bounding box.
  const float ex = std::sqrt(p.a * p.a * c * c + p.b * p.b * s * s) + 1.0f;
  const float ey = std::sqrt(p.a * p.a * s * s + p.b * p.b * c * c) + 1.0f;
  const Eigen::Vector3f light = Eigen::Vector3f(-0.45f, -0.55f, 0.70f).normalized();
  const Eigen::Vector3f half = (light + Eigen::Vector3f::UnitZ()).normalized();
  const float shadow_dx = 0.25f * p.b + 0.5f, shadow_dy = 0.3f * p.b + 0.5f;
  for (int pass = 0; pass < 2; ++pass) {
    const float ox = pass == 0 ? shadow_dx : 0, oy = pass == 0 ? shadow_dy : 0;
    const int x0 = static_cast<int>(std::floor(p.cx + ox - ex));
    const int y0 = static_cast<int>(std::floor(p.cy + oy - ey));
    const int x1 = static_cast<int>(std::ceil(p.cx + ox + ex));
    const int y1 = static_cast<int>(std::ceil(p.cy + oy + ey));
    const float ia = 1.0f / p.a, ib = 1.0f / p.b;
    for (int y = y0; y <= y1; ++y) {
      Eigen::Vector3f* row = rgb.data() + static_cast<size_t>((y % size + size) % size) * size;
      const float dy = y + 0.5f - p.cy - oy;
      for (int x = x0; x <= x1; ++x) {
        const float dx = x + 0.5f - p.cx - ox;
        const float u = (c * dx + s * dy) * ia, v = (-s * dx + c * dy) * ib;
        const float d2 = u * u + v * v;
        if (d2 >= 1.0f) continue;
        Eigen::Vector3f& out = row[x < 0 ? x + size : (x >= size ? x - size : x)];
        if (pass == 0) {
          out *= 0.55f + 0.45f * d2;  // soft contact shadow
          continue;
        }
        // The dome's normal in image axes (x right, y down, z towards the viewer).
        const Eigen::Vector3f n =
            Eigen::Vector3f((c * u * ia - s * v * ib) * p.b, (s * u * ia + c * v * ib) * p.b,
                            std::sqrt(1.0f - d2))
                .normalized();
        const float lambert = std::max(0.0f, n.dot(light));
        const float g = std::max(0.0f, n.dot(half));
        const float g2 = g * g, g4 = g2 * g2, g8 = g4 * g4, g16 = g8 * g8;
        const float gloss = g16 * g8;
        out = p.rgb * (0.30f + 0.80f * lambert) + Eigen::Vector3f::Constant(0.12f * gloss);
      }
    }
  }
}

std::shared_ptr<const ImageRgb8> MakeGravel(uint32_t seed, int size) {
  Rng rng(static_cast<uint64_t>(seed) * 0x9E3779B97F4A7C15ull + 0x67a7e1ull);
  std::vector<Eigen::Vector3f> rgb(static_cast<size_t>(size) * size);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const float g = 1.0f + 0.25f * Grit(static_cast<uint32_t>(x), static_cast<uint32_t>(y), seed);
      rgb[static_cast<size_t>(y) * size + x] = Eigen::Vector3f(0.22f, 0.20f, 0.18f) * g;
    }
  }
  // Enough pebbles to cover the grit about twice over (mean area ~ 80 px^2 at 1024 px).
  const int count =
      static_cast<int>(2.2 * size * size / (80.0 * (size / 1024.0) * (size / 1024.0)));
  for (int k = 0; k < count; ++k) {
    PaintPebble(RandomPebble(rng, size), size, rgb);
  }
  auto image = std::make_shared<ImageRgb8>(size, size, 3);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const float g =
          1.0f + 0.06f * Grit(static_cast<uint32_t>(x), static_cast<uint32_t>(y), seed + 1);
      const Eigen::Vector3f c = rgb[static_cast<size_t>(y) * size + x] * g;
      for (int ch = 0; ch < 3; ++ch) {
        image->at(x, y, ch) = static_cast<uint8_t>(std::clamp(c[ch] * 255.0f + 0.5f, 0.0f, 255.0f));
      }
    }
  }
  return image;
}

/** Legs below the top: the top's underside is at height_m - thickness_m above the floor. */
double LegLength(const scene::Table& table) { return table.height_m - table.thickness_m; }

void AppendTable(const scene::Table& table, const SceneGeometry& geometry,
                 const DrawListOptions& options, std::vector<DrawItem>& items) {
  const Eigen::Isometry3d& X_WT = table.X_WT;
  DrawItem top{geometry.table_top, X_WT * Eigen::Translation3d(0, 0, -0.5 * table.thickness_m),
               table.rgba, geometry.table_top->texture != nullptr, table.label};
  items.push_back(top);
  if (!geometry.table_leg) {
    return;
  }
  const double inset = options.table_leg_width_m;
  const double hx = std::max(0.0, 0.5 * table.size_m.x() - inset);
  const double hy = std::max(0.0, 0.5 * table.size_m.y() - inset);
  const double z = -table.thickness_m - 0.5 * LegLength(table);
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      items.push_back({geometry.table_leg, X_WT * Eigen::Translation3d(sx * hx, sy * hy, z),
                       table.rgba, false, table.label});
    }
  }
}

/** The bin's five boxes at their poses in the bin frame (floor center at its origin). */
void AppendBin(const scene::Bin& bin, const SceneGeometry& geometry, std::vector<DrawItem>& items) {
  if (!geometry.bin_floor) {
    return;
  }
  const Eigen::Isometry3d X_WB =
      Eigen::Translation3d(bin.p_W) * Eigen::AngleAxisd(bin.yaw_rad, Eigen::Vector3d::UnitZ());
  const double w = bin.wall_m, hx = 0.5 * bin.size_m.x(), hy = 0.5 * bin.size_m.y();
  const double wall_z = w + 0.5 * (bin.size_m.z() - w);
  auto add = [&](const scene::MeshPtr& mesh, double x, double y, double z) {
    items.push_back({mesh, X_WB * Eigen::Translation3d(x, y, z), bin.rgba, false, 0});
  };
  add(geometry.bin_floor, 0, 0, 0.5 * w);
  add(geometry.bin_wall_x, hx - 0.5 * w, 0, wall_z);
  add(geometry.bin_wall_x, -(hx - 0.5 * w), 0, wall_z);
  add(geometry.bin_wall_y, 0, hy - 0.5 * w, wall_z);
  add(geometry.bin_wall_y, 0, -(hy - 0.5 * w), wall_z);
}

DrawItem ObjectItem(const scene::SceneObject& object, const DrawListOptions& options) {
  DrawItem item{object.mesh, object.X_WO, object.rgba, false, object.label};
  switch (object.material) {
    case scene::Material::kOpaque:
      item.rgba.w() = 1.0f;
      break;
    case scene::Material::kTranslucent:
      if (item.rgba.w() >= 1.0f) {
        item.rgba.w() = options.translucent_alpha;
      }
      break;
    case scene::Material::kTextured:
      item.textured = object.mesh->texture != nullptr;
      item.rgba.w() = 1.0f;
      break;
  }
  return item;
}

}  // namespace

std::shared_ptr<const ImageRgb8> GravelTexture(uint32_t seed, int size_px) {
  if (size_px < 16 || size_px > 4096) {
    throw std::invalid_argument("GravelTexture: size_px = " + std::to_string(size_px) +
                                " is outside [16, 4096]");
  }
  // Process-wide: a 1024 px texture takes tens of ms and 3 MB, and every renderer of a
  // scene with the same seed shows the same gravel.
  static std::mutex mu;
  static std::map<std::pair<uint32_t, int>, std::shared_ptr<const ImageRgb8>> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto& slot = cache[{seed, size_px}];
  if (!slot) {
    slot = MakeGravel(seed, size_px);
  }
  return slot;
}

SceneGeometry BuildSceneGeometry(const scene::Scene& scene, const DrawListOptions& options) {
  DemandPositive(scene.floor_size_m, "scene.floor_size_m");
  DemandPositive(options.floor_thickness_m, "DrawListOptions.floor_thickness_m");
  DemandPositive(options.table_leg_width_m, "DrawListOptions.table_leg_width_m");
  const scene::Table& table = scene.table;
  DemandPositive(table.size_m.x(), "table.size_m.x");
  DemandPositive(table.size_m.y(), "table.size_m.y");
  DemandPositive(table.thickness_m, "table.thickness_m");
  SceneGeometry g;
  g.floor = Box(scene.floor_size_m, scene.floor_size_m, options.floor_thickness_m);
  if (table.surface == "gravel") {
    scene::TriMesh top = scene::MakeBox(Eigen::Vector3f(static_cast<float>(table.size_m.x()),
                                                        static_cast<float>(table.size_m.y()),
                                                        static_cast<float>(table.thickness_m)));
    top.texture = GravelTexture(table.surface_seed);
    g.table_top = std::make_shared<const scene::TriMesh>(std::move(top));
  } else {
    g.table_top = Box(table.size_m.x(), table.size_m.y(), table.thickness_m);
  }
  if (scene.bin) {
    const scene::Bin& bin = *scene.bin;
    const double w = bin.wall_m, wall_h = bin.size_m.z() - w;
    DemandPositive(w, "bin.wall_m");
    DemandPositive(wall_h, "bin.size_m.z - bin.wall_m");
    DemandPositive(bin.size_m.x() - 2 * w, "bin.size_m.x - 2 bin.wall_m");
    DemandPositive(bin.size_m.y() - 2 * w, "bin.size_m.y - 2 bin.wall_m");
    g.bin_floor = Box(bin.size_m.x(), bin.size_m.y(), w);
    g.bin_wall_x = Box(w, bin.size_m.y(), wall_h);
    g.bin_wall_y = Box(bin.size_m.x() - 2 * w, w, wall_h);
  }
  if (LegLength(table) > 0) {
    g.table_leg = Box(options.table_leg_width_m, options.table_leg_width_m, LegLength(table));
  }
  return g;
}

void AppendRobotDrawItems(const scene::RobotModel& robot,
                          const std::vector<Eigen::Isometry3d>& X_WL, uint16_t label,
                          std::vector<DrawItem>& items) {
  const std::vector<scene::Link>& links = robot.links();
  if (X_WL.size() != links.size()) {
    throw std::invalid_argument("X_WL has " + std::to_string(X_WL.size()) + " poses for " +
                                std::to_string(links.size()) + " links of robot '" + robot.name() +
                                "'");
  }
  for (size_t i = 0; i < links.size(); ++i) {
    for (const scene::VisualGeometry& visual : links[i].visuals) {
      if (!visual.mesh) {
        continue;
      }
      items.push_back({visual.mesh, X_WL[i] * visual.X_LG, visual.rgba, false, label});
    }
  }
}

std::vector<DrawItem> BuildSceneDrawList(const scene::Scene& scene, const scene::RobotModel* robot,
                                         const std::vector<Eigen::Isometry3d>* X_WL,
                                         const DrawListOptions& options,
                                         const SceneGeometry* geometry) {
  if (robot != nullptr && options.include_robot && X_WL == nullptr) {
    throw std::invalid_argument("BuildSceneDrawList: a robot needs its link poses X_WL");
  }
  SceneGeometry built;
  if (geometry == nullptr &&
      (options.include_floor || options.include_table || (options.include_bin && scene.bin))) {
    built = BuildSceneGeometry(scene, options);
    geometry = &built;
  }
  std::vector<DrawItem> items;
  items.reserve(6 + scene.objects.size() + (robot != nullptr ? 4 * robot->links().size() : 0));
  if (options.include_floor) {
    // Top surface at z = 0 whatever thickness the cached slab was built with.
    const double top_z = geometry->floor->Bounds().max().z();
    items.push_back({geometry->floor, Eigen::Isometry3d(Eigen::Translation3d(0, 0, -top_z)),
                     options.floor_rgba, false, 0});
  }
  if (options.include_table) {
    AppendTable(scene.table, *geometry, options, items);
  }
  if (options.include_bin && scene.bin) {
    if (geometry->bin_floor == nullptr) {
      throw std::invalid_argument(
          "BuildSceneDrawList: the scene has a bin but `geometry` was built without one");
    }
    AppendBin(*scene.bin, *geometry, items);
  }
  if (options.include_objects) {
    for (const scene::SceneObject& object : scene.objects) {
      // An invisible object (a simulator honesty check) is in physics only.
      if (object.mesh && object.visible) {
        items.push_back(ObjectItem(object, options));
      }
    }
  }
  if (robot != nullptr && options.include_robot) {
    AppendRobotDrawItems(*robot, *X_WL, options.robot_label, items);
  }
  return items;
}

}  // namespace tandem::render
