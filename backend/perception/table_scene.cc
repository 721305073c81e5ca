// Table height, objects and rows (paper 002); the PCL steps are in internal_table_pcl.cc.
#include "perception/table_scene.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "common/stopwatch.h"
#include "perception/internal_table_pcl.h"

namespace tandem::perception {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr long kVgaPixels = 640L * 480L;

template <typename T>
void RequireRange(const char* owner, const char* field, T value, T lo, T hi, const char* what) {
  if (!(value >= lo && value <= hi)) {
    std::ostringstream os;
    os << owner << "." << field << " = " << value << ": must be " << what;
    throw std::invalid_argument(os.str());
  }
}

// Andrew's monotone chain: the convex hull of `p`, counter-clockwise.
std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (p.size() < 3) return p;
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// Whether q lies inside the counter-clockwise convex polygon grown by margin.
bool InsideHull(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& q, double margin) {
  if (hull.size() < 3) return false;
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d e = hull[(i + 1) % hull.size()] - a;
    const double len = e.norm();
    if (len <= 0) continue;
    // Signed distance to the left of a->b (inside is left for counter-clockwise).
    const double left = (e.x() * (q.y() - a.y()) - e.y() * (q.x() - a.x())) / len;
    if (left < -margin) return false;
  }
  return true;
}

// The value at fraction f of sorted v (nearest rank).
double Quantile(std::vector<double>& v, double f) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(f * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

// The box from the 2nd to the 98th percentile of the points' x and of their y (noise and mixed
// pixels at the edges do not count).
Eigen::AlignedBox2d PercentileBox(const std::vector<Eigen::Vector2d>& xy) {
  std::vector<double> xs, ys;
  xs.reserve(xy.size());
  ys.reserve(xy.size());
  for (const auto& q : xy) {
    xs.push_back(q.x());
    ys.push_back(q.y());
  }
  return {Eigen::Vector2d(Quantile(xs, 0.02), Quantile(ys, 0.02)),
          Eigen::Vector2d(Quantile(xs, 0.98), Quantile(ys, 0.98))};
}

// Rows: 1-D 2-means over the sorted forward distances (the split with the least within-row sum
// of squares); two rows only when the gap at that split is at least min_gap.
std::optional<double> SplitRows(std::vector<double> d, double min_gap) {
  if (d.size() < 2) return std::nullopt;
  std::sort(d.begin(), d.end());
  const size_t n = d.size();
  std::vector<double> s(n + 1, 0.0), s2(n + 1, 0.0);
  for (size_t i = 0; i < n; ++i) {
    s[i + 1] = s[i] + d[i];
    s2[i + 1] = s2[i] + d[i] * d[i];
  }
  const auto sse = [&](size_t a, size_t b) {  // [a, b)
    const double m = static_cast<double>(b - a);
    const double sum = s[b] - s[a];
    return (s2[b] - s2[a]) - sum * sum / m;
  };
  size_t best = 0;
  double best_cost = 0;
  for (size_t k = 1; k < n; ++k) {
    const double c = sse(0, k) + sse(k, n);
    if (best == 0 || c < best_cost) {
      best = k;
      best_cost = c;
    }
  }
  if (d[best] - d[best - 1] < min_gap) return std::nullopt;
  return 0.5 * (d[best] + d[best - 1]);
}

// The frame's organized cloud (built into `built` when the snapshot has none); throws for a
// frame that is not organized at its intrinsics' size.
const OrganizedCloud& OrganizedFrame(const Snapshot& snap, OrganizedCloud* built) {
  const CameraIntrinsics& k = snap.intrinsics;
  const OrganizedCloud* cloud = &snap.cloud_C;
  if (cloud->points.empty()) {
    BuildOrganizedCloud(snap.color, snap.depth_m, k, *built);
    cloud = built;
  }
  if (cloud->height < 2 || cloud->width != k.width || cloud->height != k.height) {
    std::ostringstream os;
    os << "AnalyseTable: the frame must be organized and " << k.width << "x" << k.height
       << " (its cloud is " << cloud->width << "x" << cloud->height << ")";
    throw std::invalid_argument(os.str());
  }
  return *cloud;
}

// The largest plane whose normal is within the tolerance of up (the world's z with a base
// frame, else the camera's -y); null when none is.
const internal::OrganizedPlane* LargestLevelPlane(const internal::OrganizedPlanes& planes,
                                                  const Eigen::Isometry3d& X_WC,
                                                  bool has_base_frame,
                                                  const TableSceneParams& params) {
  const Eigen::Vector3d up_C =
      has_base_frame ? Eigen::Vector3d(X_WC.linear().transpose() * Eigen::Vector3d::UnitZ())
                     : Eigen::Vector3d(0, -1, 0);
  const double tolerance =
      (has_base_frame ? params.max_table_tilt_deg : params.camera_up_tolerance_deg) * kDeg;
  const internal::OrganizedPlane* table = nullptr;
  for (const auto& p : planes.planes) {
    const double angle = std::acos(std::clamp(p.coeff_C.head<3>().dot(up_C), -1.0, 1.0));
    if (angle > tolerance) continue;
    // The plane's height at the camera's foot: the camera's height less its distance above it.
    if (has_base_frame && X_WC.translation().z() - p.coeff_C[3] < params.min_table_height_m) {
      continue;
    }
    if (table == nullptr || p.inliers.size() > table->inliers.size()) table = &p;
  }
  return table;
}

// The table frame T in C: z the plane's normal, x the optical axis along the plane, origin the
// camera's foot on it.
Eigen::Isometry3d TableFrame(const Eigen::Vector4d& plane_C) {
  const Eigen::Vector3d n = plane_C.head<3>();
  Eigen::Vector3d x = Eigen::Vector3d::UnitZ() - n * n.z();
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX() - n * n.x();
  x.normalize();
  Eigen::Isometry3d X_CT = Eigen::Isometry3d::Identity();
  X_CT.linear().col(0) = x;
  X_CT.linear().col(1) = n.cross(x);
  X_CT.linear().col(2) = n;
  X_CT.translation() = -plane_C[3] * n;
  return X_CT;
}

// Marks the table's inliers, returns their mean z in the world and the hull and percentile box
// of (a quarter of) them in T's plane.
double MeasureTable(const OrganizedCloud& cloud, const internal::OrganizedPlane& table,
                    const Eigen::Isometry3d& X_WC, const Eigen::Isometry3d& X_CT,
                    std::vector<uint8_t>* on_table, std::vector<Eigen::Vector2d>* hull,
                    Eigen::AlignedBox2d* seen_T) {
  const Eigen::Isometry3d X_TC = X_CT.inverse();
  double z_sum = 0;
  std::vector<Eigen::Vector2d> xy;
  xy.reserve(table.inliers.size() / 4 + 1);
  for (size_t j = 0; j < table.inliers.size(); ++j) {
    const int i = table.inliers[j];
    (*on_table)[static_cast<size_t>(i)] = 1;
    const PointXyzRgb& p = cloud.points[static_cast<size_t>(i)];
    const Eigen::Vector3d p_C(p.x, p.y, p.z);
    z_sum += (X_WC * p_C).z();
    if (j % 4 == 0) xy.push_back((X_TC * p_C).head<2>());
  }
  if (!xy.empty()) *seen_T = PercentileBox(xy);
  *hull = ConvexHull(std::move(xy));
  return z_sum / static_cast<double>(std::max<size_t>(1, table.inliers.size()));
}

// The valid points between min and max height above the plane that are not its inliers.
std::vector<uint8_t> PointsAbove(const OrganizedCloud& cloud, const Eigen::Vector4d& plane_C,
                                 const std::vector<uint8_t>& on_table,
                                 const TableSceneParams& params) {
  std::vector<uint8_t> keep(cloud.points.size(), 0);
  for (size_t i = 0; i < keep.size(); ++i) {
    const PointXyzRgb& p = cloud.points[i];
    if (!p.valid() || on_table[i]) continue;
    const double above = plane_C[0] * p.x + plane_C[1] * p.y + plane_C[2] * p.z + plane_C[3];
    keep[i] = above > params.min_height_above_table_m && above < params.max_height_above_table_m;
  }
  return keep;
}

// The lateral (T's y) extent, 2nd to 98th percentile, of the points whose height is in [lo, hi);
// 0 with fewer than 8 such points.
double LateralExtent(const std::vector<Eigen::Vector2d>& xy, const std::vector<double>& z,
                     double lo, double hi) {
  std::vector<double> ys;
  for (size_t i = 0; i < xy.size(); ++i) {
    if (z[i] >= lo && z[i] < hi) ys.push_back(xy[i].y());
  }
  return ys.size() < 8 ? 0.0 : Quantile(ys, 0.98) - Quantile(ys, 0.02);
}

// The footprint's centre (as deep as wide, from the nearest seen point) and the kind by the
// top tenth's width against the middle's. `z` is each point's height above the table, in xy's
// order.
void MeasureShape(const std::vector<Eigen::Vector2d>& xy, const std::vector<double>& z,
                  double height, double bottle_top_ratio, TableObject* o) {
  const Eigen::AlignedBox2d box = PercentileBox(xy);
  const double y0 = box.min().y(), y1 = box.max().y();
  o->footprint_center_T = {box.min().x() + 0.5 * (y1 - y0), 0.5 * (y0 + y1)};
  const double middle = LateralExtent(xy, z, 0.35 * height, 0.65 * height);
  const double top = LateralExtent(xy, z, 0.9 * height, height + 1.0);
  o->top_width_ratio = middle > 0 ? top / middle : 1.0;
  o->kind = o->top_width_ratio < bottle_top_ratio ? "bottle" : "box";
}

// Centroid, size (top height; the footprint's extents along its principal axes between the 2nd
// and 98th percentiles, so noise and mixed pixels do not count), color and box of one component.
TableObject MeasureObject(const OrganizedCloud& cloud, const std::vector<int>& c,
                          const Eigen::Isometry3d& X_WC, const Eigen::Isometry3d& X_CT,
                          double bottle_top_ratio) {
  const Eigen::Isometry3d X_TC = X_CT.inverse();
  const int w = cloud.width;
  TableObject o;
  o.points = static_cast<int>(c.size());
  Eigen::Vector3d sum_C = Eigen::Vector3d::Zero(), rgb = Eigen::Vector3d::Zero();
  std::vector<double> tops;
  std::vector<Eigen::Vector2d> xy;
  tops.reserve(c.size());
  xy.reserve(c.size());
  int u0 = w, v0 = cloud.height, u1 = -1, v1 = -1;
  for (const int i : c) {
    const PointXyzRgb& p = cloud.points[static_cast<size_t>(i)];
    const Eigen::Vector3d p_C(p.x, p.y, p.z);
    sum_C += p_C;
    rgb += Eigen::Vector3d(p.r, p.g, p.b);
    const Eigen::Vector3d p_T = X_TC * p_C;
    tops.push_back(p_T.z());
    xy.push_back(p_T.head<2>());
    u0 = std::min(u0, i % w);
    v0 = std::min(v0, i / w);
    u1 = std::max(u1, i % w);
    v1 = std::max(v1, i / w);
  }
  const double n = static_cast<double>(c.size());
  o.centroid_W = X_WC * (sum_C / n);
  o.centroid_T = X_TC * (sum_C / n);
  o.forward_m = o.centroid_T.x();
  o.mean_rgb = rgb / n;
  o.color = ColorName(o.mean_rgb);
  std::vector<double> sorted_tops = tops;  // Quantile reorders; MeasureShape pairs tops with xy
  o.height_m = Quantile(sorted_tops, 0.98);
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (const auto& q : xy) m += q;
  m /= n;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& q : xy) cov += (q - m) * (q - m).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov / n);
  o.axis_T = es.eigenvectors().col(1);
  const Eigen::Vector2d minor = es.eigenvectors().col(0);
  std::vector<double> p0, p1;
  p0.reserve(xy.size());
  p1.reserve(xy.size());
  for (const auto& q : xy) {
    p0.push_back((q - m).dot(o.axis_T));
    p1.push_back((q - m).dot(minor));
  }
  o.length_m = Quantile(p0, 0.98) - Quantile(p0, 0.02);
  o.width_m = Quantile(p1, 0.98) - Quantile(p1, 0.02);
  if (o.width_m > o.length_m) std::swap(o.length_m, o.width_m);
  MeasureShape(xy, tops, o.height_m, bottle_top_ratio, &o);
  o.footprint_center_W =
      X_WC * X_CT * Eigen::Vector3d(o.footprint_center_T.x(), o.footprint_center_T.y(), 0);
  o.bbox[0] = u0;
  o.bbox[1] = v0;
  o.bbox[2] = u1 - u0 + 1;
  o.bbox[3] = v1 - v0 + 1;
  return o;
}

// Rows by the 2-means split of the forward distances, then ids front to back, left (+y) to
// right, and the label image.
void AssignRowsAndIds(std::vector<std::pair<TableObject, const std::vector<int>*>> found,
                      const TableSceneParams& params, TableScene* out) {
  std::vector<double> forward;
  forward.reserve(found.size());
  for (const auto& f : found) forward.push_back(f.first.forward_m);
  out->row_split_m = SplitRows(forward, params.min_row_gap_m);
  for (auto& f : found) {
    const bool back = out->row_split_m && f.first.forward_m > *out->row_split_m;
    f.first.row = back ? TableRow::kBack : TableRow::kFront;
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
    if (a.first.row != b.first.row) return a.first.row == TableRow::kFront;
    return a.first.centroid_T.y() > b.first.centroid_T.y();
  });
  const int w = out->labels.width();
  for (size_t j = 0; j < found.size(); ++j) {
    TableObject& o = found[j].first;
    o.id = static_cast<int>(j + 1);
    for (const int i : *found[j].second)
      out->labels.at(i % w, i / w, 0) = static_cast<uint16_t>(o.id);
    out->objects.push_back(std::move(o));
  }
}

// A component's point count as at reference_depth_m: each point counts (z / z_ref)^2, the
// area it stands for relative to a point at z_ref (0: each point counts 1).
int EffectivePoints(const OrganizedCloud& cloud, const std::vector<int>& c, double z_ref) {
  if (z_ref <= 0) return static_cast<int>(c.size());
  double n = 0;
  for (const int i : c) {
    const double z = cloud.points[static_cast<size_t>(i)].z / z_ref;
    n += z * z;
  }
  return static_cast<int>(std::lround(n));
}

// Every stride-th point in both directions (the top-left of each stride x stride cell).
const OrganizedCloud& Subsample(const OrganizedCloud& cloud, int stride, OrganizedCloud* out) {
  out->width = cloud.width / stride;
  out->height = cloud.height / stride;
  out->points.resize(static_cast<size_t>(out->width) * out->height);
  for (int v = 0; v < out->height; ++v) {
    for (int u = 0; u < out->width; ++u) {
      out->points[static_cast<size_t>(v) * out->width + u] = cloud.at(u * stride, v * stride);
    }
  }
  return *out;
}

struct FullResolution {
  int table_inliers = 0;
  std::vector<std::vector<int>> components;  ///< full-resolution pixel indices
};

// The table's and the components' full-resolution pixels: those whose cell is the table's (and
// lie within the plane's distance) or a component's (and lie in the height window above it).
FullResolution ToFullResolution(const OrganizedCloud& cloud, const OrganizedCloud& coarse,
                                int stride, const std::vector<uint8_t>& on_table,
                                const std::vector<std::vector<int>>& components,
                                const Eigen::Vector4d& plane_C, const TableSceneParams& params) {
  FullResolution out;
  out.components.resize(components.size());
  std::vector<int> cell_component(coarse.points.size(), -1);
  for (size_t k = 0; k < components.size(); ++k) {
    for (const int i : components[k]) cell_component[static_cast<size_t>(i)] = static_cast<int>(k);
  }
  for (int v = 0; v < coarse.height * stride; ++v) {
    for (int u = 0; u < coarse.width * stride; ++u) {
      const PointXyzRgb& p = cloud.at(u, v);
      if (!p.valid()) continue;
      const size_t cell = static_cast<size_t>(v / stride) * coarse.width + u / stride;
      const double above = plane_C[0] * p.x + plane_C[1] * p.y + plane_C[2] * p.z + plane_C[3];
      if (on_table[cell]) {
        out.table_inliers += std::abs(above) <= params.plane_distance_threshold_m;
      } else if (cell_component[cell] >= 0 && above > params.min_height_above_table_m &&
                 above < params.max_height_above_table_m) {
        out.components[static_cast<size_t>(cell_component[cell])].push_back(v * cloud.width + u);
      }
    }
  }
  return out;
}

}  // namespace

void TableSceneParams::Validate() const {
  const char* o = "TableSceneParams";
  RequireRange(o, "plane_min_inliers", plane_min_inliers, 10, 1 << 24, "in [10, 2^24]");
  RequireRange(o, "plane_angular_threshold_deg", plane_angular_threshold_deg, 0.1, 45.0,
               "in [0.1, 45] deg");
  RequireRange(o, "plane_distance_threshold_m", plane_distance_threshold_m, 1e-4, 0.5,
               "in [0.0001, 0.5] m");
  RequireRange(o, "max_table_tilt_deg", max_table_tilt_deg, 0.0, 60.0, "in [0, 60] deg");
  RequireRange(o, "min_table_height_m", min_table_height_m, 0.0, 3.0, "in [0, 3] m");
  RequireRange(o, "camera_up_tolerance_deg", camera_up_tolerance_deg, 0.0, 90.0, "in [0, 90] deg");
  RequireRange(o, "normal_depth_change_factor", normal_depth_change_factor, 1e-4, 1.0,
               "in [0.0001, 1]");
  RequireRange(o, "normal_smoothing_px", normal_smoothing_px, 1.0, 100.0, "in [1, 100] px");
  RequireRange(o, "cluster_distance_m", cluster_distance_m, 1e-4, 0.5, "in [0.0001, 0.5] m");
  RequireRange(o, "min_object_points", min_object_points, 1, 1 << 24, "in [1, 2^24]");
  RequireRange(o, "max_object_points", max_object_points, min_object_points, 1 << 24,
               "in [min_object_points, 2^24]");
  RequireRange(o, "min_height_above_table_m", min_height_above_table_m, 0.0, 0.5, "in [0, 0.5] m");
  RequireRange(o, "max_height_above_table_m", max_height_above_table_m,
               min_height_above_table_m + 1e-3, 5.0, "above min_height_above_table_m, <= 5 m");
  RequireRange(o, "table_margin_m", table_margin_m, 0.0, 1.0, "in [0, 1] m");
  RequireRange(o, "min_row_gap_m", min_row_gap_m, 0.0, 2.0, "in [0, 2] m");
  RequireRange(o, "stride", stride, 1, 4, "in [1, 4]");
  RequireRange(o, "reference_depth_m", reference_depth_m, 0.0, 10.0, "in [0, 10] m");
  RequireRange(o, "bottle_top_ratio", bottle_top_ratio, 1e-3, 1.0, "in (0, 1]");
}

void NeckAngleParams::Validate() const {
  const char* o = "NeckAngleParams";
  RequireRange(o, "table_min_m", table_min_m, 0.0, 3.0, "in [0, 3] m");
  RequireRange(o, "table_max_m", table_max_m, table_min_m + 1e-3, 3.0, "above table_min_m, <= 3 m");
  RequireRange(o, "angle_at_min_rad", angle_at_min_rad, -M_PI, M_PI, "in [-pi, pi]");
  RequireRange(o, "angle_at_max_rad", angle_at_max_rad, -M_PI, M_PI, "in [-pi, pi]");
  RequireRange(o, "search_tilt_rad", search_tilt_rad, -M_PI, M_PI, "in [-pi, pi]");
}

int ScaledPoints(int count_at_vga, long pixels) {
  const double s = static_cast<double>(pixels) / static_cast<double>(kVgaPixels);
  return std::max(1, static_cast<int>(std::lround(count_at_vga * s)));
}

const char* RowName(TableRow row) { return row == TableRow::kFront ? "front" : "back"; }

const std::vector<std::string>& ColorNames() {
  static const std::vector<std::string> names = {"red",   "orange", "yellow", "green",
                                                 "blue",  "purple", "pink",   "brown",
                                                 "white", "gray",   "black"};
  return names;
}

std::string ColorName(const Eigen::Vector3d& rgb) {
  const double r = rgb.x() / 255.0, g = rgb.y() / 255.0, b = rgb.z() / 255.0;
  const double mx = std::max({r, g, b}), mn = std::min({r, g, b});
  const double v = mx, s = mx > 0 ? (mx - mn) / mx : 0.0;
  if (v < 0.18) return "black";
  if (s < 0.22) return v > 0.72 ? "white" : "gray";
  double h = 0;
  if (mx == r) {
    h = 60.0 * std::fmod((g - b) / (mx - mn), 6.0);
  } else if (mx == g) {
    h = 60.0 * ((b - r) / (mx - mn) + 2.0);
  } else {
    h = 60.0 * ((r - g) / (mx - mn) + 4.0);
  }
  if (h < 0) h += 360.0;
  if (h < 15 || h >= 340) return v < 0.4 && s < 0.7 ? "brown" : "red";
  if (h < 42) return v < 0.45 || s < 0.45 ? "brown" : "orange";
  if (h < 70) return "yellow";
  if (h < 165) return "green";
  if (h < 255) return "blue";
  if (h < 290) return "purple";
  return "pink";
}

double NeckAngle(double table_height_m, const NeckAngleParams& p) {
  p.Validate();
  const double t = std::clamp(table_height_m, p.table_min_m, p.table_max_m);
  return p.angle_at_min_rad + (t - p.table_min_m) * (p.angle_at_max_rad - p.angle_at_min_rad) /
                                  (p.table_max_m - p.table_min_m);
}

std::optional<int> ChooseStrategy(double table_height_m) {
  if (table_height_m < 0.77) return 1;
  if (table_height_m < 0.87) return 2;
  if (table_height_m <= 1.01) return 3;
  return std::nullopt;
}

std::optional<int> BlockingObject(const TableScene& scene, int target_id) {
  const TableObject* target = nullptr;
  for (const auto& o : scene.objects) {
    if (o.id == target_id) target = &o;
  }
  if (target == nullptr || target->row != TableRow::kBack) return std::nullopt;
  std::optional<int> best;
  double best_d = 0;
  for (const auto& o : scene.objects) {
    if (o.row != TableRow::kFront) continue;
    const double d = (o.centroid_T.head<2>() - target->centroid_T.head<2>()).norm();
    if (!best || d < best_d) {
      best = o.id;
      best_d = d;
    }
  }
  return best;
}

TableScene AnalyseTable(const Snapshot& snap, bool has_base_frame, const TableSceneParams& params) {
  params.Validate();
  Stopwatch total;
  TableScene out;
  out.has_base_frame = has_base_frame;
  OrganizedCloud built;
  const OrganizedCloud& cloud = OrganizedFrame(snap, &built);
  const int w = cloud.width, h = cloud.height;
  out.labels.Resize(w, h, 1, 0);
  // Planes and components run on every `stride`-th pixel; the objects are measured at full
  // resolution after.
  const int stride = params.stride;
  OrganizedCloud small_cloud;
  const OrganizedCloud& coarse = stride > 1 ? Subsample(cloud, stride, &small_cloud) : cloud;
  const long pixels = static_cast<long>(coarse.width) * coarse.height * stride * stride;
  const int min_inliers = ScaledPoints(params.plane_min_inliers, pixels) / (stride * stride);
  const internal::OrganizedPlanes planes =
      internal::FindOrganizedPlanes(coarse, params, std::max(3, min_inliers));
  out.normals_ms = planes.normals_ms;
  out.planes_ms = planes.planes_ms;
  out.planes_found = static_cast<int>(planes.planes.size());
  const internal::OrganizedPlane* table =
      LargestLevelPlane(planes, snap.X_WC, has_base_frame, params);
  if (table == nullptr) {
    std::ostringstream os;
    os << "no horizontal plane: " << planes.planes.size() << " plane(s) of at least "
       << min_inliers * stride * stride << " points, none within "
       << (has_base_frame ? params.max_table_tilt_deg : params.camera_up_tolerance_deg)
       << " deg of up" << (has_base_frame ? " and above the floor" : "");
    out.reason = os.str();
    out.total_ms = total.ms();
    return out;
  }
  out.table_found = true;
  out.camera_above_table_m = table->coeff_C[3];
  const Eigen::Isometry3d X_CT = TableFrame(table->coeff_C);
  out.X_WT = snap.X_WC * X_CT;
  const Eigen::Vector3d n_W = snap.X_WC.linear() * table->coeff_C.head<3>();
  out.plane_W << n_W, -n_W.dot(out.X_WT.translation());

  std::vector<uint8_t> on_table(coarse.points.size(), 0);
  std::vector<Eigen::Vector2d> hull;
  const double mean_z_W =
      MeasureTable(coarse, *table, snap.X_WC, X_CT, &on_table, &hull, &out.seen_top_T);
  if (has_base_frame) out.table_height_m = mean_z_W;

  Stopwatch objects_clock;
  // Components of at least a tenth of the smallest object are counted when rejected.
  const int min_points =
      std::max(1, ScaledPoints(params.min_object_points, pixels) / (stride * stride));
  const int max_points =
      std::max(1, ScaledPoints(params.max_object_points, pixels) / (stride * stride));
  std::vector<std::vector<int>> components = internal::EuclideanComponents(
      coarse, PointsAbove(coarse, table->coeff_C, on_table, params),
      params.cluster_distance_m * stride, std::max(1, min_points / 10), 1 << 30);
  std::erase_if(components, [&](const std::vector<int>& c) {
    const int n = EffectivePoints(coarse, c, params.reference_depth_m);
    out.too_small += n < min_points;
    out.too_large += n > max_points;
    return n < min_points || n > max_points;
  });
  const FullResolution full =
      ToFullResolution(cloud, coarse, stride, on_table, components, table->coeff_C, params);
  out.table_inliers = full.table_inliers;
  std::vector<std::pair<TableObject, const std::vector<int>*>> found;
  for (const auto& c : full.components) {
    if (c.empty()) continue;
    TableObject o = MeasureObject(cloud, c, snap.X_WC, X_CT, params.bottle_top_ratio);
    if (InsideHull(hull, o.centroid_T.head<2>(), params.table_margin_m)) {
      found.emplace_back(o, &c);
    } else {
      ++out.off_table;
    }
  }
  AssignRowsAndIds(std::move(found), params, &out);
  out.objects_ms = objects_clock.ms();
  out.total_ms = total.ms();
  return out;
}

}  // namespace tandem::perception
