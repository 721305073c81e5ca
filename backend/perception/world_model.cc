// The perceived world model: supports from RANSAC planes with their inlier hull
// (cv::convexHull), fitted objects, and the rest as an OctoMap occupancy tree with free space
// cleared along the camera rays, and a distance field over it (DynamicEDT3D) for collision
// checks. The only file that includes OctoMap.
#include "perception/world_model.h"

#include <dynamicEDT3D/dynamicEDTOctomap.h>
#include <octomap/OcTree.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "common/stopwatch.h"
#include "perception/internal_facet_steps.h"

namespace tandem::perception {
namespace {

// A point in the plane's own 2D frame (u, v along two axes orthogonal to n).
struct PlaneFrame {
  Eigen::Vector3d origin, u, v, n;
  explicit PlaneFrame(const SupportSurface& s) : n(s.n_W.normalized()) {
    origin = -s.d * n;  // the plane's point nearest the world origin
    u = n.unitOrthogonal();
    v = n.cross(u);
  }
  Eigen::Vector2d To(const Eigen::Vector3d& p) const {
    return {(p - origin).dot(u), (p - origin).dot(v)};
  }
  Eigen::Vector3d From(const Eigen::Vector2d& q) const { return origin + q.x() * u + q.y() * v; }
};

// The support of `plane` from its inliers (in the plane's frame): hull, centroid, extents.
PerceivedSupport SupportFromInliers(const SupportSurface& plane,
                                    const std::vector<Eigen::Vector3d>& inliers_W,
                                    const std::string& snapshot_id) {
  PerceivedSupport s;
  s.plane = plane;
  s.inliers = static_cast<int>(inliers_W.size());
  s.snapshot_id = snapshot_id;
  const PlaneFrame f(plane);
  std::vector<cv::Point2f> pts;
  pts.reserve(inliers_W.size());
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : inliers_W) {
    const Eigen::Vector2d q = f.To(p);
    pts.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.y()));
    mean += q;
  }
  if (pts.size() < 3) return s;
  mean /= static_cast<double>(pts.size());
  std::vector<cv::Point2f> hull;
  cv::convexHull(pts, hull, /*clockwise=*/false);
  for (const auto& h : hull) s.hull_W.push_back(f.From({h.x, h.y}));
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : pts) {
    const Eigen::Vector2d d = Eigen::Vector2d(p.x, p.y) - mean;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Eigen::Vector2d a0 = eig.eigenvectors().col(1), a1 = eig.eigenvectors().col(0);
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e9), hi = -lo;
  for (const auto& h : hull) {
    const Eigen::Vector2d d = Eigen::Vector2d(h.x, h.y) - mean;
    const Eigen::Vector2d c(d.dot(a0), d.dot(a1));
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  s.extent_m = hi - lo;
  const Eigen::Vector2d center = mean + 0.5 * (lo.x() + hi.x()) * a0 + 0.5 * (lo.y() + hi.y()) * a1;
  s.centroid_W = f.From(center);
  s.height_m = s.centroid_W.z();
  return s;
}

// Two RANSAC supports are the same surface when their normals agree within ~5 degrees and
// their offsets within 2 cm.
bool SamePlane(const SupportSurface& a, const SupportSurface& b) {
  return a.n_W.normalized().dot(b.n_W.normalized()) > std::cos(5.0 * M_PI / 180) &&
         std::abs(a.d - b.d) < 0.02;
}

}  // namespace

bool PerceivedSupport::OverHull(const Eigen::Vector3d& p_W, double margin_m) const {
  if (hull_W.size() < 3) return plane.source == "operator";
  const PlaneFrame f(plane);
  const Eigen::Vector2d q = f.To(p_W);
  // Inside a counter-clockwise convex polygon grown by margin: left of (or within margin of)
  // every edge.
  for (size_t i = 0; i < hull_W.size(); ++i) {
    const Eigen::Vector2d a = f.To(hull_W[i]), b = f.To(hull_W[(i + 1) % hull_W.size()]);
    const Eigen::Vector2d e = b - a;
    const double len = e.norm();
    if (len < 1e-9) continue;
    const double left = (e.x() * (q - a).y() - e.y() * (q - a).x()) / len;
    if (left < -margin_m) return false;
  }
  return true;
}

bool PerceivedObject::Explains(const Eigen::Vector3d& p_W, double margin_m) const {
  const Eigen::Vector3d p = X_WO.inverse() * p_W;
  return (p.array() >= box_min_O.array() - margin_m).all() &&
         (p.array() <= box_max_O.array() + margin_m).all();
}

void WorldModelParams::Validate() const {
  auto range = [](const char* field, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi)) {
      throw std::invalid_argument(std::string("WorldModelParams.") + field + " = " +
                                  std::to_string(v) + " is outside [" + std::to_string(lo) + ", " +
                                  std::to_string(hi) + "]");
    }
  };
  range("voxel_m", voxel_m, 0.005, 0.05);
  range("max_range_m", max_range_m, 0.1, 20);
  range("pixel_stride", pixel_stride, 1, 8);
  range("plane_distance_m", plane_distance_m, 0.001, 0.05);
  range("plane_min_inliers", plane_min_inliers, 10, 1e7);
  range("explained_margin_m", explained_margin_m, 0, 0.1);
  range("free_height_m", free_height_m, 0, 5);
  range("max_distance_m", max_distance_m, 0.05, 1);
  range("field_margin_m", field_margin_m, 0, 2);
  range("field_height_m", field_height_m, 0.1, 3);
}

struct WorldModel::Occupancy3d {
  explicit Occupancy3d(double resolution) : tree(resolution) { tree.enableChangeDetection(true); }
  /**
   * Forgets leaves: barely free (log-odds -0.01), so the next frame that sees something there
   * decides. (OctoMap's deleteNode asserts on pruned leaves, hence no deletion.)
   */
  void Forget(const std::vector<octomap::OcTreeNode*>& leaves) {
    for (octomap::OcTreeNode* n : leaves) n->setLogOdds(-0.01f);
    tree.updateInnerOccupancy();
    field.reset();  // edits in place escape the change detection: rebuild the field
  }
  octomap::OcTree tree;
  /** The distance field over the support, and the support's plane it was built for. */
  std::unique_ptr<DynamicEDTOctomap> field;
  SupportSurface field_plane;
  Eigen::AlignedBox3d field_box;
};

WorldModel::WorldModel(const WorldModelParams& params) : params_(params) {
  params_.Validate();
  occupancy_ = std::make_unique<Occupancy3d>(params_.voxel_m);
}

WorldModel::~WorldModel() = default;

namespace {

// Self-filter boxes with their inverse pose and bounding sphere, computed once per update.
struct FilterBox {
  Eigen::Isometry3d X_BW;
  Eigen::Vector3d half, center;
  double radius2;
  bool Contains(const Eigen::Vector3d& p_W) const {
    return (p_W - center).squaredNorm() <= radius2 &&
           ((X_BW * p_W).cwiseAbs().array() <= half.array()).all();
  }
};

}  // namespace

std::vector<Eigen::Vector3d> WorldModel::TakePoints(const Snapshot& snap,
                                                    const std::vector<OrientedBox>& body,
                                                    Image<float>& points_C,
                                                    WorldModelUpdate& up) const {
  const int stride = params_.pixel_stride;
  const int w = snap.depth_m.width(), h = snap.depth_m.height();
  std::vector<FilterBox> boxes;
  boxes.reserve(body.size());
  for (const OrientedBox& b : body) {
    boxes.push_back(
        {b.X_WB.inverse(), b.half_extents_m, b.X_WB.translation(), b.half_extents_m.squaredNorm()});
  }
  points_C = Image<float>((w + stride - 1) / stride, (h + stride - 1) / stride, 3, 0.0f);
  std::vector<Eigen::Vector3d> world;
  world.reserve(static_cast<size_t>(points_C.width()) * points_C.height());
  for (int v = 0; v < h; v += stride) {
    for (int u = 0; u < w; u += stride) {
      const float z = snap.depth_m.at(u, v);
      if (!(z > 0) || z > params_.max_range_m) continue;
      const Eigen::Vector3d p_C = snap.intrinsics.Backproject(u, v, z);
      const Eigen::Vector3d p_W = snap.X_WC * p_C;
      ++up.points;
      if (std::any_of(boxes.begin(), boxes.end(),
                      [&](const FilterBox& b) { return b.Contains(p_W); })) {
        ++up.self_filtered;
        continue;
      }
      for (int c = 0; c < 3; ++c)
        points_C.at(u / stride, v / stride, c) = static_cast<float>(p_C[c]);
      world.push_back(p_W);
    }
  }
  return world;
}

void WorldModel::UpdateSupports(const Image<float>& points_C,
                                const std::vector<Eigen::Vector3d>& world, const Snapshot& snap,
                                WorldModelUpdate& up) {
  const auto plane = internal::FitPlaneRansac(points_C, snap.X_WC, params_.plane_distance_m,
                                              params_.plane_min_inliers);
  if (!plane) return;
  std::vector<Eigen::Vector3d> inliers;
  for (const auto& p : world) {
    if (std::abs(plane->Height(p)) < params_.plane_distance_m) inliers.push_back(p);
  }
  SupportSurface ransac = *plane;
  ransac.source = "ransac";
  PerceivedSupport s = SupportFromInliers(ransac, inliers, snap.id);
  const auto same = std::find_if(supports_.begin(), supports_.end(), [&](const auto& o) {
    return o.plane.source == "operator" || SamePlane(o.plane, ransac);
  });
  if (same == supports_.end()) {
    supports_.push_back(std::move(s));
  } else if (same->plane.source != "operator") {
    *same = std::move(s);
  }
  up.support_found = true;
}

bool WorldModel::Explained(const Eigen::Vector3d& p, WorldModelUpdate& up) const {
  const double margin = params_.explained_margin_m;
  for (const auto& s : supports_) {
    if (std::abs(s.plane.Height(p)) < margin && s.OverHull(p, margin)) {
      ++up.on_supports;
      return true;
    }
  }
  for (const auto& obj : objects_) {
    if (obj.Explains(p, margin)) {
      ++up.on_objects;
      return true;
    }
  }
  return false;
}

void WorldModel::InsertOccupancy(const std::vector<Eigen::Vector3d>& world,
                                 const Eigen::Vector3d& o, const PerceivedSupport* support,
                                 WorldModelUpdate& up) {
  octomap::OcTree& tree = occupancy_->tree;
  const octomap::point3d origin(static_cast<float>(o.x()), static_cast<float>(o.y()),
                                static_cast<float>(o.z()));
  octomap::Pointcloud scan;
  scan.reserve(world.size());
  octomap::KeySet occupied;
  for (const auto& p : world) {
    scan.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
    if (Explained(p, up)) continue;
    octomap::OcTreeKey key;
    if (tree.coordToKeyChecked(p.x(), p.y(), p.z(), key)) occupied.insert(key);
    ++up.occupied;
  }
  octomap::KeySet free_cells, ends;
  tree.computeDiscreteUpdate(scan, origin, free_cells, ends, params_.max_range_m);
  for (const auto& key : free_cells) {
    if (occupied.count(key)) continue;
    if (support != nullptr && params_.free_height_m > 0) {
      const octomap::point3d c = tree.keyToCoord(key);
      if (support->plane.Height(Eigen::Vector3d(c.x(), c.y(), c.z())) > params_.free_height_m)
        continue;
    }
    tree.updateNode(key, false, /*lazy_eval=*/true);
  }
  for (const auto& key : occupied) tree.updateNode(key, true, /*lazy_eval=*/true);
  tree.updateInnerOccupancy();
}

WorldModelUpdate WorldModel::Update(const Snapshot& snap, const std::vector<OrientedBox>& body) {
  const Stopwatch total;
  WorldModelUpdate up;
  if (snap.depth_m.empty()) return up;
  up.objects_forgotten = ForgetSeenThrough(snap);
  Stopwatch sw;
  Image<float> points_C;
  const std::vector<Eigen::Vector3d> world = TakePoints(snap, body, points_C, up);
  up.self_filter_ms = sw.ms();
  sw = Stopwatch();
  UpdateSupports(points_C, world, snap, up);
  up.planes_ms = sw.ms();
  sw = Stopwatch();
  // Free space is recorded over the frame's support (the highest one seen in it).
  const PerceivedSupport* support = nullptr;
  for (const auto& s : supports_) {
    if (up.support_found && (support == nullptr || s.height_m > support->height_m)) support = &s;
  }
  InsertOccupancy(world, snap.X_WC.translation(), support, up);
  last_camera_W_ = snap.X_WC.translation();
  up.occupancy_ms = sw.ms();
  sw = Stopwatch();
  RefreshField();
  up.field_ms = sw.ms();
  up.total_ms = total.ms();
  return up;
}

void WorldModel::SetOperatorSupport(const SupportSurface& plane, const std::string& snapshot_id) {
  PerceivedSupport s;
  s.plane = plane;
  s.plane.source = "operator";
  s.snapshot_id = snapshot_id;
  s.centroid_W = -plane.d * plane.n_W.normalized();
  s.height_m = s.centroid_W.z();
  supports_.erase(std::remove_if(supports_.begin(), supports_.end(),
                                 [&](const auto& o) {
                                   return o.plane.source == "operator" || SamePlane(o.plane, plane);
                                 }),
                  supports_.end());
  supports_.push_back(std::move(s));
}

std::optional<PerceivedSupport> WorldModel::SupportUnder(const Eigen::Vector3d& p_W) const {
  std::optional<PerceivedSupport> best;
  for (const auto& s : supports_) {
    if (s.plane.Height(p_W) < -params_.explained_margin_m || !s.OverHull(p_W)) continue;
    if (!best || s.height_m > best->height_m) best = s;
  }
  return best;
}

int WorldModel::AddObject(PerceivedObject object) {
  object.id = next_object_id_++;
  // What the object explains is no longer an obstacle of unknown shape.
  std::vector<octomap::OcTreeNode*> explained;
  for (auto it = occupancy_->tree.begin_leafs(), end = occupancy_->tree.end_leafs(); it != end;
       ++it) {
    if (!occupancy_->tree.isNodeOccupied(*it)) continue;
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    if (object.Explains(c, params_.explained_margin_m)) explained.push_back(&*it);
  }
  occupancy_->Forget(explained);
  RefreshField();
  objects_.push_back(std::move(object));
  return objects_.back().id;
}

int WorldModel::ForgetSeenThrough(const Snapshot& snap) {
  const Eigen::Isometry3d X_CW = snap.X_WC.inverse();
  const CameraIntrinsics& k = snap.intrinsics;
  const auto seen_through = [&](const PerceivedObject& o) {
    const Eigen::Vector3d half = 0.5 * (o.box_max_O - o.box_min_O);
    const Eigen::Vector3d mid = 0.5 * (o.box_max_O + o.box_min_O);
    const double reach = half.norm();
    // The box's centre and four points around it at mid height: each must be in view, have
    // a reading, and read beyond the whole box.
    for (const auto& d_O :
         {Eigen::Vector3d::Zero().eval(), Eigen::Vector3d(0.5 * half.x(), 0, 0),
          Eigen::Vector3d(-0.5 * half.x(), 0, 0), Eigen::Vector3d(0, 0.5 * half.y(), 0),
          Eigen::Vector3d(0, -0.5 * half.y(), 0)}) {
      const Eigen::Vector3d c = X_CW * (o.X_WO * (mid + d_O));
      if (c.z() < 0.1) return false;
      const int u = static_cast<int>(std::lround(k.fx_px * c.x() / c.z() + k.cx_px));
      const int v = static_cast<int>(std::lround(k.fy_px * c.y() / c.z() + k.cy_px));
      if (u < 0 || v < 0 || u >= snap.depth_m.width() || v >= snap.depth_m.height()) return false;
      const float d = snap.depth_m.at(u, v);
      if (!(d > 0) || d < c.z() + reach + 0.02) return false;
    }
    return true;
  };
  return static_cast<int>(std::erase_if(objects_, seen_through));
}

bool WorldModel::MoveObject(int id, const Eigen::Isometry3d& X_WO) {
  for (auto& o : objects_) {
    if (o.id != id) continue;
    o.X_WO = X_WO;
    return true;
  }
  return false;
}

bool WorldModel::RemoveObject(int id) {
  const auto it =
      std::find_if(objects_.begin(), objects_.end(), [id](const auto& o) { return o.id == id; });
  if (it == objects_.end()) return false;
  objects_.erase(it);
  return true;
}

Occupancy WorldModel::At(const Eigen::Vector3d& p_W) const {
  const octomap::OcTreeNode* n = occupancy_->tree.search(p_W.x(), p_W.y(), p_W.z());
  if (n == nullptr) return Occupancy::kUnknown;
  return occupancy_->tree.isNodeOccupied(n) ? Occupancy::kOccupied : Occupancy::kFree;
}

double WorldModel::UnknownFraction(const Eigen::Vector3d& min_W,
                                   const Eigen::Vector3d& max_W) const {
  const double step = params_.voxel_m;
  long total = 0, unknown = 0;
  for (double x = min_W.x() + 0.5 * step; x < max_W.x(); x += step) {
    for (double y = min_W.y() + 0.5 * step; y < max_W.y(); y += step) {
      for (double z = min_W.z() + 0.5 * step; z < max_W.z(); z += step) {
        ++total;
        unknown += At({x, y, z}) == Occupancy::kUnknown ? 1 : 0;
      }
    }
  }
  return total == 0 ? 1.0 : static_cast<double>(unknown) / static_cast<double>(total);
}

bool WorldModel::SphereHitsOccupied(const Eigen::Vector3d& c, double r) const {
  const octomap::OcTree& tree = occupancy_->tree;
  const double grow = r + 0.5 * params_.voxel_m;
  const octomap::point3d lo(static_cast<float>(c.x() - grow), static_cast<float>(c.y() - grow),
                            static_cast<float>(c.z() - grow));
  const octomap::point3d hi(static_cast<float>(c.x() + grow), static_cast<float>(c.y() + grow),
                            static_cast<float>(c.z() + grow));
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const Eigen::Vector3d v(it.getX(), it.getY(), it.getZ());
    if ((v - c).norm() <= grow) return true;
  }
  return false;
}

void WorldModel::ClearBox(const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W) {
  octomap::OcTree& tree = occupancy_->tree;
  std::vector<octomap::OcTreeNode*> leaves;
  const octomap::point3d lo(static_cast<float>(min_W.x()), static_cast<float>(min_W.y()),
                            static_cast<float>(min_W.z()));
  const octomap::point3d hi(static_cast<float>(max_W.x()), static_cast<float>(max_W.y()),
                            static_cast<float>(max_W.z()));
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it) {
    if (tree.isNodeOccupied(*it)) leaves.push_back(&*it);
  }
  occupancy_->Forget(leaves);
  RefreshField();
}

void WorldModel::RefreshField() {
  Occupancy3d& o = *occupancy_;
  const PerceivedSupport* top = nullptr;
  for (const auto& s : supports_) {
    if (s.hull_W.size() >= 3 && (top == nullptr || s.height_m > top->height_m)) top = &s;
  }
  if (top == nullptr) {
    o.field.reset();
    return;
  }
  const bool same = o.field && SamePlane(o.field_plane, top->plane);
  if (!same) {
    Eigen::AlignedBox3d box;
    for (const auto& p : top->hull_W) box.extend(p);
    const double m = params_.field_margin_m;
    box.min() -= Eigen::Vector3d(m, m, 0.05);
    box.max() += Eigen::Vector3d(m, m, params_.field_height_m);
    const auto f = [](const Eigen::Vector3d& p) {
      return octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()),
                              static_cast<float>(p.z()));
    };
    o.field = std::make_unique<DynamicEDTOctomap>(static_cast<float>(params_.max_distance_m),
                                                  &o.tree, f(box.min()), f(box.max()),
                                                  /*treatUnknownAsOccupied=*/false);
    o.field_plane = top->plane;
    o.field_box = box;
  }
  o.field->update(true);
  o.tree.resetChangeDetection();
}

double WorldModel::ObstacleDistance(const Eigen::Vector3d& p_W) const {
  const Occupancy3d& o = *occupancy_;
  if (!o.field || !o.field_box.contains(p_W)) return params_.max_distance_m;
  const float d = o.field->getDistance(octomap::point3d(
      static_cast<float>(p_W.x()), static_cast<float>(p_W.y()), static_cast<float>(p_W.z())));
  return d < 0 ? params_.max_distance_m : std::min<double>(d, params_.max_distance_m);
}

bool WorldModel::SpheresHitObstacles(const std::vector<Sphere>& spheres, double padding_m) const {
  return std::any_of(spheres.begin(), spheres.end(), [&](const Sphere& s) {
    const double r = s.radius_m + padding_m;
    // A support is solid below its plane (within its hull); a fitted object is its box.
    for (const auto& sup : supports_) {
      if (sup.plane.Height(s.center_W) < r && sup.OverHull(s.center_W, r)) return true;
    }
    for (const auto& obj : objects_) {
      if (obj.Explains(s.center_W, r)) return true;
    }
    return ObstacleDistance(s.center_W) < r;
  });
}

std::vector<Eigen::Vector3d> WorldModel::OccupiedVoxels() const {
  std::vector<Eigen::Vector3d> out;
  const octomap::OcTree& tree = occupancy_->tree;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (tree.isNodeOccupied(*it)) out.emplace_back(it.getX(), it.getY(), it.getZ());
  }
  return out;
}

size_t WorldModel::OccupiedVoxelCount() const {
  size_t n = 0;
  const octomap::OcTree& tree = occupancy_->tree;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
    n += tree.isNodeOccupied(*it) ? 1 : 0;
  return n;
}

size_t WorldModel::KnownVoxels() const { return occupancy_->tree.getNumLeafNodes(); }

}  // namespace tandem::perception
