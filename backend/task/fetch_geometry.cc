// Paper 002's fetch: what the operator names (ObjectQuery), the planning world of a segmented
// table, and the params' checks. The stages themselves are in fetch_back.cc.
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "scene/mesh.h"
#include "task/fetch_back.h"
#include "task/internal_fetch.h"

namespace tandem::task {
namespace {

bool IsColor(const std::string& w) {
  const auto& names = perception::ColorNames();
  return std::find(names.begin(), names.end(), w) != names.end();
}

std::string ColorList() {
  std::string out;
  for (const auto& c : perception::ColorNames()) out += (out.empty() ? "" : ", ") + c;
  return out;
}

void Require(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("FetchParams.") + field + ": " + what);
}

}  // namespace

bool ObjectQuery::Matches(const perception::TableObject& o) const {
  return (!row || *row == o.row) && (color.empty() || color == o.color) &&
         (kind.empty() || kind == o.kind);
}

std::string ObjectQuery::Describe() const {
  std::string s;
  const auto add = [&](const std::string& w) { s += (s.empty() ? "" : " ") + w; };
  if (row) add(perception::RowName(*row));
  if (!color.empty()) add(color);
  add(kind.empty() ? "object" : kind);
  return row || !color.empty() || !kind.empty() ? s : "any object";
}

std::optional<ObjectQuery> ParseObjectQuery(const std::string& text, std::string* error) {
  std::string spaced = text;
  std::replace_if(
      spaced.begin(), spaced.end(), [](char c) { return c == '_' || c == '-'; }, ' ');
  std::istringstream in(spaced);
  ObjectQuery q;
  int words = 0;
  const auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return std::nullopt;
  };
  for (std::string w; in >> w;) {
    std::transform(w.begin(), w.end(), w.begin(), [](unsigned char c) { return std::tolower(c); });
    if (w == "row" || w == "the" || w == "object") continue;
    ++words;
    if (w == "grey") w = "gray";
    if (w == "boxes") w = "box";
    if (w == "bottles") w = "bottle";
    if (w == "front" || w == "back") {
      q.row = w == "front" ? perception::TableRow::kFront : perception::TableRow::kBack;
    } else if (IsColor(w)) {
      q.color = w;
    } else if (w == "box" || w == "bottle") {
      q.kind = w;
    } else {
      return fail("'" + w + "' is not a row (front, back), a color (" + ColorList() +
                  ") or a kind (box, bottle)");
    }
  }
  if (words == 0) return fail("empty: name a row, a color or a kind (\"back red bottle\")");
  return q;
}

void FetchParams::Validate() const {
  table.Validate();
  neck.Validate();
  Require(std::abs(top_offset_at_min_m) <= 0.3 && std::abs(top_offset_at_max_m) <= 0.3,
          "top_offset_at_min_m", "the top offsets must be within +-0.3 m");
  Require(top_min_depth_m >= 0 && top_min_depth_m < finger_reach_m, "top_min_depth_m",
          "must be in [0, finger_reach_m)");
  Require(finger_reach_m > 0 && finger_reach_m <= 0.2, "finger_reach_m", "must be in (0, 0.2] m");
  Require(side_height_fraction > 0 && side_height_fraction < 1, "side_height_fraction",
          "must be in (0, 1)");
  Require(side_min_height_m >= 0 && side_min_height_m <= 0.3, "side_min_height_m",
          "must be in [0, 0.3] m");
  Require(opening_m > 0 && opening_m <= 0.3, "opening_m", "must be in (0, 0.3] m");
  Require(place_edge_margin_m >= 0 && place_edge_margin_m <= 0.5, "place_edge_margin_m",
          "must be in [0, 0.5] m");
  Require(place_step_m >= 0.005 && place_step_m <= 0.5, "place_step_m",
          "must be in [0.005, 0.5] m");
  Require(place_clearance_m >= 0 && place_clearance_m <= 0.5, "place_clearance_m",
          "must be in [0, 0.5] m");
  Require(corridor_m >= 0 && corridor_m <= 1, "corridor_m", "must be in [0, 1] m");
  Require(line_of_sight_m > 0 && line_of_sight_m <= 0.5, "line_of_sight_m",
          "must be in (0, 0.5] m");
  Require(base_front_m >= 0 && base_front_m <= 2, "base_front_m", "must be in [0, 2] m");
  Require(table_standoff_m >= 0 && table_standoff_m <= 1, "table_standoff_m",
          "must be in [0, 1] m");
  Require(max_approach_m >= 0 && max_approach_m <= 3, "max_approach_m", "must be in [0, 3] m");
  Require(table_thickness_m > 0 && table_thickness_m <= 0.5, "table_thickness_m",
          "must be in (0, 0.5] m");
}

PlanningWorld PlanningWorldFromTable(const perception::TableScene& scene,
                                     const scene::RobotPlacement& robot, double table_thickness_m) {
  PlanningWorld w;
  w.scene.name = "segmented table";
  w.scene.robot = robot;
  w.scene.table.size_m = Eigen::Vector2d::Zero();
  if (!scene.table_found) return w;
  const Eigen::AlignedBox2d& top = scene.seen_top_T;
  if (!top.isEmpty()) {
    scene::Table& t = w.scene.table;
    t.size_m = top.sizes();
    t.thickness_m = table_thickness_m;
    const Eigen::Vector2d c = top.center();
    t.X_WT = scene.X_WT * Eigen::Translation3d(c.x(), c.y(), 0);
    t.height_m = t.X_WT.translation().z();
    t.label = static_cast<uint16_t>(scene.objects.size() + 1);
    w.has_support = true;
  }
  for (const auto& o : scene.objects) {
    scene::SceneObject so;
    so.name = "perceived_" + std::to_string(o.id);
    so.mesh_uri = "segmented_box";
    const Eigen::Vector3f size(static_cast<float>(std::max(0.01, o.length_m)),
                               static_cast<float>(std::max(0.01, o.width_m)),
                               static_cast<float>(std::max(0.01, o.height_m)));
    scene::TriMesh box = scene::MakeBox(size);
    box.Transform(Eigen::Isometry3f(Eigen::Translation3f(0, 0, 0.5f * size.z())),
                  Eigen::Vector3f::Ones());
    so.mesh = std::make_shared<const scene::TriMesh>(std::move(box));
    so.X_WO = internal::FootprintPose(scene, o);
    so.label = static_cast<uint16_t>(w.scene.objects.size() + 1);
    w.scene.objects.push_back(std::move(so));
    w.object_ids.push_back(o.id);
    w.models.push_back("segmented_box");
    w.grasps_O.emplace_back();
  }
  return w;
}

namespace internal {

Eigen::Isometry3d FootprintPose(const perception::TableScene& scene,
                                const perception::TableObject& o) {
  const double yaw = std::atan2(o.axis_T.y(), o.axis_T.x());
  return scene.X_WT * Eigen::Translation3d(o.footprint_center_T.x(), o.footprint_center_T.y(), 0) *
         Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
}

Eigen::Isometry3d TopGrasp(const perception::TableScene& scene, const perception::TableObject& o,
                           double table_height_m, const FetchParams& p) {
  const double span = p.neck.table_max_m - p.neck.table_min_m;
  const double t = std::clamp((table_height_m - p.neck.table_min_m) / span, 0.0, 1.0);
  const double offset = p.top_offset_at_min_m + t * (p.top_offset_at_max_m - p.top_offset_at_min_m);
  // The centroid's height above the table plus the offset, kept where the fingers hold the top.
  const double z = std::clamp(o.centroid_T.z() + offset, o.height_m - p.finger_reach_m,
                              o.height_m - p.top_min_depth_m);
  const Eigen::Isometry3d X_WO = FootprintPose(scene, o);
  // Tool x down (the approach), y across the footprint's narrow side (the closing).
  Eigen::Matrix3d R;
  const Eigen::Vector3d x = -Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();  // O's y: the footprint's minor axis
  R << x, y, x.cross(y);
  Eigen::Isometry3d X_OG = Eigen::Isometry3d::Identity();
  X_OG.linear() = R;
  X_OG.translation() = Eigen::Vector3d(0, 0, std::max(0.01, z));
  return X_WO * X_OG;
}

Eigen::Isometry3d SideGrasp(const perception::TableScene& scene, const perception::TableObject& o,
                            const Eigen::Vector3d& shoulder_W, const FetchParams& p) {
  const Eigen::Isometry3d X_WO = FootprintPose(scene, o);
  const double z = std::max(p.side_min_height_m, p.side_height_fraction * o.height_m);
  const Eigen::Vector3d up = scene.X_WT.linear().col(2);
  const Eigen::Vector3d c_W = X_WO * Eigen::Vector3d(0, 0, std::min(z, o.height_m - 0.01));
  Eigen::Vector3d x = c_W - shoulder_W;
  x -= x.dot(up) * up;  // horizontal, from the shoulder to the object
  if (x.norm() < 1e-6) x = scene.X_WT.linear().col(0);
  x.normalize();
  const Eigen::Vector3d y = up.cross(x);
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.linear() << x, y, x.cross(y);
  X_WG.translation() = c_W;
  return X_WG;
}

std::vector<Eigen::Vector2d> FreePlaces(const perception::TableScene& scene,
                                        const perception::TableObject& moved,
                                        const perception::TableObject& target,
                                        const FetchParams& p) {
  std::vector<Eigen::Vector2d> out;
  const Eigen::AlignedBox2d& top = scene.seen_top_T;
  if (top.isEmpty()) return out;
  const double x = top.min().x() + p.place_edge_margin_m;
  const double half = 0.5 * std::max(moved.length_m, moved.width_m);
  std::vector<std::pair<double, double>> ys;  // (preference, y)
  for (double y = top.min().y() + p.place_edge_margin_m; y <= top.max().y() - p.place_edge_margin_m;
       y += p.place_step_m) {
    if (std::abs(y - target.footprint_center_T.y()) < p.corridor_m) continue;
    bool clear = true;
    for (const auto& o : scene.objects) {
      if (o.id == moved.id) continue;
      const double r = 0.5 * std::max(o.length_m, o.width_m);
      clear = clear && (Eigen::Vector2d(x, y) - o.footprint_center_T).norm() >=
                           p.place_clearance_m + r + half;
    }
    if (!clear) continue;
    // The arm is on the robot's right: right of the moved object first, nearest first.
    const double dy = y - moved.footprint_center_T.y();
    ys.emplace_back(dy < 0 ? -dy : 10 + dy, y);
  }
  std::sort(ys.begin(), ys.end());
  for (const auto& [pref, y] : ys) {
    const Eigen::Vector3d p_W = scene.X_WT * Eigen::Vector3d(x, y, 0);
    out.push_back(p_W.head<2>());
  }
  return out;
}

}  // namespace internal
}  // namespace tandem::task
