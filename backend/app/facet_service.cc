#include "app/facet_service.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "planning/ik.h"
#include "planning/kinematic_chain.h"
#include "sensor/false_color.h"

namespace tandem::app {
namespace {

using perception::Facet;
using perception::SupportSurface;
// The scene object under most of each facet's pixels (labels of simulated frames).
std::vector<std::string> FacetObjects(const Snapshot& snap, const FacetRecord& rec) {
  std::vector<std::string> out(rec.set.facets.size());
  if (!snap.labels) return out;
  std::vector<std::map<uint16_t, int>> counts(rec.set.facets.size());
  const LabelImage& facets = rec.images.labels;
  for (int v = 0; v < facets.height(); ++v) {
    for (int u = 0; u < facets.width(); ++u) {
      const uint16_t k = facets.at(u, v);
      if (k == 0 || k > counts.size()) continue;
      ++counts[k - 1][snap.labels->at(u, v)];
    }
  }
  for (size_t i = 0; i < counts.size(); ++i) {
    int best = 0;
    uint16_t label = 0;
    for (const auto& [l, n] : counts[i]) {
      if (n > best) best = n, label = l;
    }
    if (label > 0 && label < snap.label_names.size() && 2 * best > rec.set.facets[i].pixel_count)
      out[i] = snap.label_names[label];
    if (out[i] == "table") out[i].clear();
  }
  return out;
}

void Colorize(FacetRecord& rec) {
  const LabelImage& labels = rec.images.labels;
  rec.colors.clear();
  for (size_t k = 0; k < rec.set.facets.size(); ++k) {
    uint8_t rgb[3];
    sensor::LabelColor(static_cast<uint16_t>(k + 1), rgb);  // the label view's palette
    rec.colors.emplace_back(rgb[0], rgb[1], rgb[2]);
  }
  rec.colored.Resize(labels.width(), labels.height(), 4, 0);
  for (int v = 0; v < labels.height(); ++v) {
    for (int u = 0; u < labels.width(); ++u) {
      const uint16_t k = labels.at(u, v);
      if (k == 0 || k > rec.set.facets.size() || rec.set.facets[k - 1].is_support) continue;
      const Eigen::Vector3i& c = rec.colors[k - 1];
      for (int ch = 0; ch < 3; ++ch) rec.colored.at(u, v, ch) = static_cast<uint8_t>(c[ch]);
      rec.colored.at(u, v, 3) = 150;
    }
  }
}

// Renumbers `set` (and its label image) so that a facet that matches one of `previous` (COG
// within same_m, normals within 25 degrees) keeps that facet's id; the others take the ids
// left, in detection order. facets[k - 1] keeps id k.
void KeepIds(perception::FacetSet& set, LabelImage& labels, const perception::FacetSet& previous,
             double same_m) {
  const size_t n = set.facets.size();
  std::vector<int> new_id(n, 0);  // by detection index, 1-based ids
  std::vector<bool> taken(n + 1, false);
  for (size_t i = 0; i < n; ++i) {
    const Facet& f = set.facets[i];
    double best = same_m;
    int id = 0;
    for (const Facet& g : previous.facets) {
      if (g.id < 1 || static_cast<size_t>(g.id) > n || taken[g.id] || g.is_support != f.is_support)
        continue;
      const double d = (g.cog_W - f.cog_W).norm();
      if (d <= best && g.normal_W.dot(f.normal_W) > std::cos(25 * M_PI / 180)) best = d, id = g.id;
    }
    if (id > 0) {
      new_id[i] = id;
      taken[id] = true;
    }
  }
  int next = 1;
  for (size_t i = 0; i < n; ++i) {
    if (new_id[i] > 0) continue;
    while (taken[next]) ++next;
    new_id[i] = next;
    taken[next] = true;
  }
  std::vector<Facet> sorted(n);
  for (size_t i = 0; i < n; ++i) {
    sorted[new_id[i] - 1] = std::move(set.facets[i]);
    sorted[new_id[i] - 1].id = new_id[i];
  }
  set.facets = std::move(sorted);
  for (int v = 0; v < labels.height(); ++v) {
    for (int u = 0; u < labels.width(); ++u) {
      uint16_t& k = labels.at(u, v);
      if (k > 0 && k <= n) k = static_cast<uint16_t>(new_id[k - 1]);
    }
  }
}

// The world point under pixel (u, v): median depth of the valid pixels of a 5x5 window.
std::optional<Eigen::Vector3d> PointAt(const Snapshot& snap, int u, int v) {
  std::vector<float> z;
  for (int dv = -2; dv <= 2; ++dv) {
    for (int du = -2; du <= 2; ++du) {
      if (!snap.depth_m.Contains(u + du, v + dv)) continue;
      const float d = snap.depth_m.at(u + du, v + dv);
      if (d > 0 && std::isfinite(d)) z.push_back(d);
    }
  }
  if (z.size() < 3) return std::nullopt;
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  return snap.X_WC * snap.intrinsics.Backproject(u, v, z[z.size() / 2]);
}

const char* const kActions[] = {"grasp", "push", "pull"};

void CheckAction(const std::string& action) {
  if (std::find(std::begin(kActions), std::end(kActions), action) == std::end(kActions)) {
    throw ServiceError(ErrorKind::kBadInput, "action",
                       "action must be \"grasp\", \"push\" or \"pull\", not \"" + action + "\"");
  }
}

// The detection parameters with the request's overrides; kBadInput naming the overridden field
// when they are out of range.
perception::FacetParams DetectionParams(const perception::FacetParams& base,
                                        const FacetDetectOptions& options) {
  perception::FacetParams fp = base;
  if (options.depth_jump_m) fp.depth_jump_m = *options.depth_jump_m;
  if (options.min_facet_px) fp.min_facet_px = *options.min_facet_px;
  try {
    fp.Validate();
  } catch (const std::invalid_argument& e) {
    throw ServiceError(ErrorKind::kBadInput, options.depth_jump_m ? "depth_jump_m" : "min_facet_px",
                       e.what());
  }
  return fp;
}

// The support through the three pixels the operator marked; kBadInput "support_points_px" when
// one has no depth or they do not make a plane.
SupportSurface OperatorSupport(const Snapshot& snap, const std::array<Eigen::Vector2i, 3>& px3) {
  std::array<Eigen::Vector3d, 3> p;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2i& px = px3[i];
    const auto q = PointAt(snap, px.x(), px.y());
    if (!q) {
      throw ServiceError(ErrorKind::kBadInput, "support_points_px",
                         "support_points_px[" + std::to_string(i) + "] (" + std::to_string(px.x()) +
                             ", " + std::to_string(px.y()) +
                             ") has no depth: mark the support where the sensor sees it");
    }
    p[i] = *q;
  }
  try {
    SupportSurface support =
        perception::SupportFromPoints(p[0], p[1], p[2], snap.X_WC.translation());
    support.source = "operator";
    return support;
  } catch (const std::invalid_argument& e) {
    throw ServiceError(ErrorKind::kBadInput, "support_points_px", e.what());
  }
}

// Whether two camera poses are the same view (within 1 mm and 1e-3 rad).
bool SameView(const Eigen::Isometry3d& X_WC_a, const Eigen::Isometry3d& X_WC_b) {
  return (X_WC_a.translation() - X_WC_b.translation()).norm() < 1e-3 &&
         Eigen::AngleAxisd(X_WC_a.linear().transpose() * X_WC_b.linear()).angle() < 1e-3;
}

// rec.work_area_reasons: why each facet is off the work area, or out of the arm's reach when
// every action is refused for reach ("" when it is in).
void JudgeWorkArea(FacetRecord& rec) {
  for (const Facet& f : rec.set.facets) {
    std::string why = OffWorkArea(f, rec.work_area);
    if (why.empty() && !f.actions.empty() &&
        std::none_of(f.actions.begin(), f.actions.end(),
                     [](const auto& a) { return a.feasible; }) &&
        std::all_of(f.actions.begin(), f.actions.end(),
                    [](const auto& a) { return a.reason.find("reach") != std::string::npos; })) {
      why = "out of the arm's reach";
    }
    rec.work_area_reasons.push_back(why);
  }
}

// Room for the fingers, among the facets of the work area (what the clearing task ranks by):
// rec.finger_conflicts and rec.crowded_by, and a crowded facet's grasp refused.
void JudgeFingerRoom(FacetRecord& rec, const FacetServiceParams& params) {
  std::vector<const Facet*> in_area;
  for (size_t i = 0; i < rec.set.facets.size(); ++i)
    if (rec.work_area_reasons[i].empty()) in_area.push_back(&rec.set.facets[i]);
  for (Facet& f : rec.set.facets) {
    const FingerRoom room =
        rec.work_area_reasons[f.id - 1].empty()
            ? FingerConflicts(f, in_area, rec.set.support, params.finger_margin_m,
                              params.finger_clearance_m, params.grip_depth_m)
            : FingerRoom{};
    rec.finger_conflicts.push_back(room.points);
    rec.crowded_by.push_back(room.facet);
    // A finger would come down on the neighbour: the grasp closes on it, not on f (issue 9,
    // item 5: the operator's grasps that failed where the clearing task's, top down, did not).
    if (params.crowded_points > 0 && room.points >= params.crowded_points) {
      for (auto& a : f.actions) {
        if (a.kind != "grasp" || !a.feasible) continue;
        a.feasible = false;
        a.reason = "facet " + std::to_string(room.facet) +
                   " stands where a finger must go down: grasp it first, or pull this one out";
      }
    }
  }
}

}  // namespace

FacetService::FacetService(SnapshotLookup snapshots, FacetServiceParams params,
                           perception::ReachCheck reach)
    : snapshots_(std::move(snapshots)), params_(std::move(params)), reach_(std::move(reach)) {
  params_.detection.Validate();
}

std::shared_ptr<const FacetRecord> FacetService::Detect(const std::string& snapshot_id,
                                                        const FacetDetectOptions& options) {
  const auto snap = snapshots_(snapshot_id);
  if (!snap)
    throw ServiceError(ErrorKind::kNotFound, "snapshot_id", "no snapshot '" + snapshot_id + "'");
  if (snap->depth_m.empty()) {
    throw ServiceError(ErrorKind::kBadInput, "snapshot_id",
                       "snapshot " + snapshot_id + " has no depth: facets need it");
  }
  const perception::FacetParams fp = DetectionParams(params_.detection, options);
  std::optional<SupportSurface> support = params_.default_support;
  if (options.support_points_px) support = OperatorSupport(*snap, *options.support_points_px);
  auto rec = std::make_shared<FacetRecord>();
  rec->snapshot_id = snapshot_id;
  rec->width = snap->depth_m.width();
  rec->height = snap->depth_m.height();
  rec->intrinsics = snap->intrinsics;
  rec->X_WC = snap->X_WC;
  rec->set = perception::DetectFacets(snap->depth_m, snap->intrinsics, snap->X_WC, fp, rec->images,
                                      support, params_.analysis);
  std::shared_ptr<const FacetRecord> previous;
  {
    std::lock_guard<std::mutex> lock(mu_);
    previous = last_;
  }
  // The same view (the head has not moved): facets keep their ids.
  if (previous && params_.same_facet_m > 0 && SameView(previous->X_WC, rec->X_WC))
    KeepIds(rec->set, rec->images.labels, previous->set, params_.same_facet_m);
  perception::AssessActions(rec->set.facets, params_.actions, reach_);
  rec->objects = FacetObjects(*snap, *rec);
  rec->work_area = params_.work_area;
  if (!rec->work_area && params_.perceive_work_area) rec->work_area = PerceivedWorkArea(rec->set);
  JudgeWorkArea(*rec);
  JudgeFingerRoom(*rec, params_);
  Colorize(*rec);
  std::lock_guard<std::mutex> lock(mu_);
  last_ = rec;
  char id[24];
  std::snprintf(id, sizeof id, "facets-%04d", ++counter_);
  rec->id = id;
  records_[rec->id] = rec;
  while (static_cast<int>(records_.size()) > params_.keep) records_.erase(records_.begin());
  return rec;
}

std::string OffWorkArea(const Facet& f, const std::optional<WorkArea>& area) {
  if (f.is_support) return "the support surface";
  if (f.cog_height_m < 0.005) return "below the support surface";
  if (!area) return "";
  if (f.top_height_m > area->max_top_height_m) return "taller than objects on the support";
  const Eigen::Vector3d p_T = area->X_WT.inverse() * f.cog_W;
  if (std::abs(p_T.x()) > 0.5 * area->size_m.x() || std::abs(p_T.y()) > 0.5 * area->size_m.y()) {
    return "off the support's top";
  }
  return "";
}

std::shared_ptr<const FacetRecord> FacetService::Find(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mu_);
  const auto it = records_.find(id);
  return it == records_.end() ? nullptr : it->second;
}

std::shared_ptr<const Snapshot> FacetService::FindSnapshot(const std::string& id) const {
  return snapshots_(id);
}

CompliantRequest RequestForFacet(const FacetRecord& record, int facet_id, const std::string& action,
                                 const std::optional<Eigen::Vector3d>& drop_W) {
  CheckAction(action);
  if (facet_id < 1 || facet_id > static_cast<int>(record.set.facets.size())) {
    throw ServiceError(ErrorKind::kNotFound, "facet.id",
                       "facet.id " + std::to_string(facet_id) + " is not in " + record.id +
                           " (1.." + std::to_string(record.set.facets.size()) + ")");
  }
  const Facet& f = record.set.facets[facet_id - 1];
  const auto it = std::find_if(f.actions.begin(), f.actions.end(),
                               [&](const perception::FacetAction& a) { return a.kind == action; });
  if (it == f.actions.end() || !it->feasible) {
    const std::string why = it == f.actions.end()
                                ? (f.is_support ? "it is the support surface" : "none assessed")
                                : it->reason;
    throw ServiceError(ErrorKind::kConflict, "action",
                       "facet " + std::to_string(facet_id) + " offers no " + action + ": " + why,
                       "action_infeasible");
  }
  CompliantRequest r;
  r.action = action;
  r.target_W = f.cog_W;
  r.axis_W = f.axes_W.col(0);
  r.support_n_W = record.set.support.n_W;
  r.support_d = record.set.support.d;
  r.top_height_m = f.top_height_m;
  r.grasp_width_m = f.grasp_width_m;  // the pre-shape opens to it plus a margin
  if (action == "grasp") r.drop_W = drop_W;
  r.origin = "facet:" + record.id + ":" + std::to_string(facet_id);
  return r;
}

CompliantRequest RequestForPixel(const Snapshot& snapshot, int u, int v, const std::string& action,
                                 const SupportSurface& support,
                                 const std::optional<Eigen::Vector3d>& drop_W) {
  CheckAction(action);
  const std::string where = "(" + std::to_string(u) + ", " + std::to_string(v) + ")";
  if (!snapshot.depth_m.Contains(u, v)) {
    throw ServiceError(ErrorKind::kBadInput, "pixel",
                       "pixel " + where + " is outside the " +
                           std::to_string(snapshot.depth_m.width()) + "x" +
                           std::to_string(snapshot.depth_m.height()) + " snapshot");
  }
  const auto p = PointAt(snapshot, u, v);
  if (!p) {
    throw ServiceError(ErrorKind::kBadInput, "pixel",
                       "pixel " + where + " has no depth: choose a point the sensor sees");
  }
  const double h = support.Height(*p);
  if (h < 0.005) {
    throw ServiceError(ErrorKind::kBadInput, "pixel",
                       "pixel " + where + " is on the support surface (" +
                           std::to_string(static_cast<int>(std::round(h * 1000))) +
                           " mm above it): choose a point on an object");
  }
  CompliantRequest r;
  r.action = action;
  r.target_W = *p;
  r.support_n_W = support.n_W;
  r.support_d = support.d;
  r.top_height_m = h;
  if (action == "grasp") r.drop_W = drop_W;
  r.origin = "pixel:" + snapshot.id + ":" + std::to_string(u) + "," + std::to_string(v);
  return r;
}

std::optional<Eigen::Vector3d> BinDropPoint(const scene::Scene& scene) {
  if (!scene.bin) return std::nullopt;
  Eigen::Vector3d drop = scene.bin->p_W;
  drop.z() =
      std::max(scene.bin->p_W.z() + scene.bin->size_m.z(), scene.table.X_WT.translation().z()) +
      0.10;
  return drop;
}

Eigen::Isometry3d LaunchPose(const CompliantRequest& r, const Eigen::Vector3d& p_W_base,
                             double clearance_m, double standoff_m) {
  const Eigen::Vector3d n = r.support_n_W.normalized();
  auto in_plane = [&](const Eigen::Vector3d& a) { return (a - a.dot(n) * n); };
  Eigen::Vector3d out = in_plane(r.target_W - p_W_base);  // from the robot to the target
  if (out.norm() < 1e-6) out = in_plane(Eigen::Vector3d::UnitX());
  out.normalize();
  Eigen::Vector3d axis = in_plane(r.axis_W);
  if (axis.norm() < 1e-6) axis = n.cross(out);  // none given: fingers close along `out`
  axis.normalize();
  const Eigen::Vector3d x = -n;
  const Eigen::Vector3d y = (r.action == "grasp" ? n.cross(axis) : n.cross(out)).normalized();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = y;
  X.linear().col(2) = x.cross(y);
  const double height_now = n.dot(r.target_W) + r.support_d;
  Eigen::Vector3d p = r.target_W + n * (r.top_height_m - height_now + clearance_m);
  if (r.action == "push") p -= out * standoff_m;
  if (r.action == "pull") p += out * standoff_m;
  X.translation() = p;
  return X;
}

perception::ReachCheck MakeReachCheck(const scene::Scene& scene, const scene::RobotModel& robot,
                                      const std::vector<double>& q_seed) {
  const std::string base =
      robot.FindLink("base_link") ? std::string("base_link") : robot.links()[0].name;
  auto chain = std::make_shared<const planning::KinematicChain>(robot, base, "gripper_tool_frame");
  const Eigen::Isometry3d X_WB = scene.robot.X_WB;
  return [chain, X_WB, q_seed](const std::string& kind, const Facet& f) -> std::string {
    CompliantRequest r;
    r.action = kind;
    r.target_W = f.cog_W;
    r.axis_W = f.axes_W.col(0);
    // The support is not known here; the facet's own heights place the launch pose.
    r.support_n_W = Eigen::Vector3d::UnitZ();
    r.support_d = f.cog_height_m - f.cog_W.z();
    r.top_height_m = f.top_height_m;
    const Eigen::Isometry3d X_WG = LaunchPose(r, X_WB.translation());
    planning::IkParams ik;
    ik.position_tolerance_m = 0.005;
    ik.rotation_tolerance_rad = 0.05;
    ik.num_seeds = 8;
    ik.timeout_s = 0.05;
    const planning::IkResult res = planning::SolveIk(*chain, X_WG, q_seed, ik, X_WB);
    if (res.status == planning::IkStatus::kSolved) return "";
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "the arm cannot reach the launch pose above (%.2f, %.2f, %.2f) m",
                  X_WG.translation().x(), X_WG.translation().y(), X_WG.translation().z());
    return buf;
  };
}

FingerRoom FingerConflicts(const Facet& f, const std::vector<const Facet*>& others,
                           const perception::SupportSurface& support, double margin_m,
                           double clearance_m, double grip_depth_m) {
  const Eigen::Vector3d n = support.n_W;
  Eigen::Vector3d axis = f.axes_W.col(0) - f.axes_W.col(0).dot(n) * n;
  if (axis.squaredNorm() < 1e-12) return {};
  axis.normalize();
  const Eigen::Vector3d across = n.cross(axis);
  const double inner = 0.5 * f.grasp_width_m + margin_m - 0.005;
  const double outer = 0.5 * f.grasp_width_m + margin_m + 0.02 + clearance_m;
  // A neighbour lower than where the fingertips must reach to hold f does not stop them.
  const double floor_m = std::max(0.01, f.top_height_m - grip_depth_m);
  FingerRoom room;
  int most = 0;
  for (const Facet* g : others) {
    if (g == &f || g->id == f.id) continue;
    int count = 0;
    for (const auto& p : g->points_W) {
      const Eigen::Vector3d d = p.cast<double>() - f.cog_W;
      if (support.Height(p.cast<double>()) < floor_m) continue;
      const double a = std::abs(d.dot(axis)), c = std::abs(d.dot(across));
      if (a < 0.025 && c > inner && c < outer) ++count;
    }
    room.points += count;
    if (count > most) most = count, room.facet = g->id;
  }
  return room;
}

std::optional<WorkArea> PerceivedWorkArea(const perception::FacetSet& set, double margin_m) {
  const Eigen::Vector3d n = set.support.n_W.normalized();
  // A frame in the support plane: x any direction in it, y = n x x.
  Eigen::Vector3d ex = n.unitOrthogonal();
  std::vector<Eigen::Vector2d> uv;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  size_t count = 0;
  for (const Facet& f : set.facets) {
    if (!f.is_support) continue;
    for (const auto& p : f.points_W) origin += p.cast<double>();
    count += f.points_W.size();
  }
  if (count < 100) return std::nullopt;
  origin /= static_cast<double>(count);
  origin -= set.support.Height(origin) * n;  // onto the plane
  const Eigen::Vector3d ey = n.cross(ex);
  uv.reserve(count);
  for (const Facet& f : set.facets) {
    if (!f.is_support) continue;
    for (const auto& p : f.points_W) {
      const Eigen::Vector3d d = p.cast<double>() - origin;
      uv.emplace_back(d.dot(ex), d.dot(ey));
    }
  }
  // Principal axes of the points in the plane: the top's edges for a rectangular table.
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& q : uv) cov += q * q.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Eigen::Vector2d a = eig.eigenvectors().col(1), b(-a.y(), a.x());
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e9), hi = -lo;
  for (const auto& q : uv) {
    const Eigen::Vector2d r(q.dot(a), q.dot(b));
    lo = lo.cwiseMin(r);
    hi = hi.cwiseMax(r);
  }
  WorkArea area;
  const Eigen::Vector3d ax = a.x() * ex + a.y() * ey, bx = b.x() * ex + b.y() * ey;
  area.X_WT.linear().col(0) = ax;
  area.X_WT.linear().col(1) = bx;
  area.X_WT.linear().col(2) = n;
  const Eigen::Vector2d mid = 0.5 * (lo + hi);
  area.X_WT.translation() = origin + mid.x() * ax + mid.y() * bx;
  area.size_m = (hi - lo) + Eigen::Vector2d::Constant(2 * margin_m);
  return area;
}

}  // namespace tandem::app
