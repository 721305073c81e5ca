#include "render/draw_list.h"

#include <algorithm>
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

/** Legs below the top: the top's underside is at height_m - thickness_m above the floor. */
double LegLength(const scene::Table& table) { return table.height_m - table.thickness_m; }

void AppendTable(const scene::Table& table, const SceneGeometry& geometry,
                 const DrawListOptions& options, std::vector<DrawItem>& items) {
  const Eigen::Isometry3d& X_WT = table.X_WT;
  DrawItem top{geometry.table_top, X_WT * Eigen::Translation3d(0, 0, -0.5 * table.thickness_m),
               table.rgba, false, table.label};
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
  g.table_top = Box(table.size_m.x(), table.size_m.y(), table.thickness_m);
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
  if (geometry == nullptr && (options.include_floor || options.include_table)) {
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
  if (options.include_objects) {
    for (const scene::SceneObject& object : scene.objects) {
      if (object.mesh) {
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
