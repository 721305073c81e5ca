#include "perception/silhouette_fit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tandem::perception {
namespace {

/** The mask's pixels as a bounding box and the foot: the middle of its lowest rows. */
struct MaskShape {
  int u0 = 0, v0 = 0, u1 = -1, v1 = -1;
  int area = 0;
  double foot_u = 0, foot_v = 0;
};

MaskShape ShapeOf(const Image<uint8_t>& mask) {
  MaskShape s;
  s.u0 = mask.width();
  s.v0 = mask.height();
  for (int v = 0; v < mask.height(); ++v) {
    for (int u = 0; u < mask.width(); ++u) {
      if (mask.at(u, v) < 128) continue;
      ++s.area;
      s.u0 = std::min(s.u0, u);
      s.u1 = std::max(s.u1, u);
      s.v0 = std::min(s.v0, v);
      s.v1 = std::max(s.v1, v);
    }
  }
  if (s.area == 0) return s;
  // The lowest 3 rows' pixels: their mean column is the foot.
  double su = 0;
  int n = 0;
  for (int v = std::max(s.v0, s.v1 - 2); v <= s.v1; ++v) {
    for (int u = s.u0; u <= s.u1; ++u) {
      if (mask.at(u, v) < 128) continue;
      su += u;
      ++n;
    }
  }
  s.foot_u = su / std::max(1, n);
  s.foot_v = s.v1 + 0.5;  // the lower edge of the lowest row
  return s;
}

/** Where the ray through pixel (u, v) meets the plane; nullopt when it does not (in front). */
std::optional<Eigen::Vector3d> RayOnPlane(const Snapshot& snap, double u, double v,
                                          const SupportPlane& s) {
  const Eigen::Vector3d o = snap.X_WC.translation();
  const Eigen::Vector3d d = snap.X_WC.linear() * snap.intrinsics.Backproject(u, v, 1.0);
  const double denom = s.normal_W.dot(d);
  if (std::abs(denom) < 1e-9) return std::nullopt;
  const double t = (s.offset_m - s.normal_W.dot(o)) / denom;
  if (!(t > 0)) return std::nullopt;
  return o + t * d;
}

/** Projects the model's samples and counts overlap with the mask in its (grown) box. */
class SilhouetteScorer {
 public:
  SilhouetteScorer(const Snapshot& snap, const Image<uint8_t>& mask, const MaskShape& shape)
      : snap_(snap), mask_(mask), shape_(shape), X_CW_(snap.X_WC.inverse()) {
    const int m = 40;  // the model may stick out of the mask's box this far, px
    bu0_ = std::max(0, shape.u0 - m);
    bv0_ = std::max(0, shape.v0 - m);
    bu1_ = std::min(mask.width() - 1, shape.u1 + m);
    bv1_ = std::min(mask.height() - 1, shape.v1 + m);
    bw_ = bu1_ - bu0_ + 1;
    bh_ = bv1_ - bv0_ + 1;
    drawn_.assign(static_cast<size_t>(bw_) * bh_, 0);
  }

  double Iou(const PointModel& model, const Eigen::Isometry3d& X_WO) {
    std::fill(drawn_.begin(), drawn_.end(), 0);
    const Eigen::Isometry3d X_CO = X_CW_ * X_WO;
    const CameraIntrinsics& k = snap_.intrinsics;
    int outside = 0;  // drawn pixels beyond the grown box: all count as misses
    for (const auto& p_O : model.points_O) {
      const Eigen::Vector3d p = X_CO * p_O.cast<double>();
      if (p.z() < 0.05) continue;
      const int u = static_cast<int>(std::floor(k.fx_px * p.x() / p.z() + k.cx_px));
      const int v = static_cast<int>(std::floor(k.fy_px * p.y() / p.z() + k.cy_px));
      for (int dv = -1; dv <= 1; ++dv) {
        for (int du = -1; du <= 1; ++du) {
          const int x = u + du - bu0_, y = v + dv - bv0_;
          if (x < 0 || y < 0 || x >= bw_ || y >= bh_) {
            ++outside;
            continue;
          }
          drawn_[static_cast<size_t>(y) * bw_ + x] = 1;
        }
      }
    }
    int inter = 0, drawn = 0;
    for (int y = 0; y < bh_; ++y) {
      for (int x = 0; x < bw_; ++x) {
        if (!drawn_[static_cast<size_t>(y) * bw_ + x]) continue;
        ++drawn;
        if (mask_.at(x + bu0_, y + bv0_) >= 128) ++inter;
      }
    }
    const int uni = drawn + shape_.area - inter + (outside > 0 ? outside / 9 : 0);
    return uni > 0 ? static_cast<double>(inter) / uni : 0.0;
  }

 private:
  const Snapshot& snap_;
  const Image<uint8_t>& mask_;
  const MaskShape& shape_;
  Eigen::Isometry3d X_CW_;
  int bu0_ = 0, bv0_ = 0, bu1_ = 0, bv1_ = 0, bw_ = 0, bh_ = 0;
  std::vector<uint8_t> drawn_;
};

/** The model upright on the plane, its base centre at c_W, turned by yaw about the normal. */
Eigen::Isometry3d Stood(const PointModel& m, const SupportPlane& s, const Eigen::Vector3d& c_W,
                        double yaw) {
  const Eigen::Vector3d n = s.normal_W.normalized();
  const Eigen::Quaterniond up = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), n);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (up * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())).toRotationMatrix();
  const Eigen::Vector3f mid = m.bounds_O.center();
  const Eigen::Vector3d base_O(mid.x(), mid.y(), m.base_z_m);
  X.translation() = c_W - X.linear() * base_O;
  return X;
}

/** Radius of the model's footprint about its bounds' centre (the base's nearest edge). */
double BaseRadius(const PointModel& m) {
  const Eigen::Vector3f mid = m.bounds_O.center();
  double r = 0;
  for (const auto& p : m.points_O) {
    if (p.z() > m.base_z_m + 0.005) continue;
    r = std::max(r, std::hypot(double{p.x() - mid.x()}, double{p.y() - mid.y()}));
  }
  return r;
}

}  // namespace

void SilhouetteFitParams::Validate() const {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("SilhouetteFitParams." + what);
  };
  if (!(min_iou > 0 && min_iou <= 1)) fail("min_iou = " + std::to_string(min_iou) + ": (0, 1]");
  if (!(search_m > 0)) fail("search_m = " + std::to_string(search_m) + ": > 0");
  if (yaw_steps < 1) fail("yaw_steps = " + std::to_string(yaw_steps) + ": >= 1");
}

double SilhouetteIou(const Snapshot& snapshot, const Image<uint8_t>& mask, const PointModel& model,
                     const Eigen::Isometry3d& X_WO) {
  const MaskShape shape = ShapeOf(mask);
  SilhouetteScorer scorer(snapshot, mask, shape);
  return scorer.Iou(model, X_WO);
}

ObjectFit FitSilhouette(const Snapshot& snapshot, const Image<uint8_t>& mask,
                        const SupportPlane& support, const std::vector<PointModel>& models,
                        const SilhouetteFitParams& params) {
  params.Validate();
  if (mask.width() != snapshot.intrinsics.width || mask.height() != snapshot.intrinsics.height) {
    throw std::invalid_argument("mask: " + std::to_string(mask.width()) + "x" +
                                std::to_string(mask.height()) + " is not the snapshot's size");
  }
  ObjectFit fit;
  const MaskShape shape = ShapeOf(mask);
  if (shape.area == 0) throw std::invalid_argument("mask: no object pixel");
  const auto foot = RayOnPlane(snapshot, shape.foot_u, shape.foot_v, support);
  if (!foot) {
    fit.message = "the mask's lowest row does not meet the support plane";
    return fit;
  }
  // Away from the camera, along the plane: the base's centre lies behind its nearest edge.
  const Eigen::Vector3d n = support.normal_W.normalized();
  Eigen::Vector3d away = *foot - snapshot.X_WC.translation();
  away -= away.dot(n) * n;
  away.normalize();
  const Eigen::Vector3d side = n.cross(away);
  SilhouetteScorer scorer(snapshot, mask, shape);
  for (const PointModel& m : models) {
    const Eigen::Vector3d c0 = *foot + BaseRadius(m) * away;
    const int yaws = m.symmetry == ModelSymmetry::kRotationalZ ? 1 : params.yaw_steps;
    ModelFitScore best;
    best.model = m.name;
    auto search = [&](const Eigen::Vector3d& centre, double half, double step, double yaw0,
                      double yaw_half, int yaw_n) {
      for (double a = -half; a <= half + 1e-9; a += step) {
        for (double b = -half; b <= half + 1e-9; b += step) {
          for (int y = 0; y < yaw_n; ++y) {
            const double yaw = yaw_n == 1 ? yaw0 : yaw0 - yaw_half + 2 * yaw_half * y / yaw_n;
            const Eigen::Isometry3d X = Stood(m, support, centre + a * away + b * side, yaw);
            const double iou = scorer.Iou(m, X);
            if (iou > best.fitness) {
              best.fitness = iou;
              best.X_WO = X;
            }
          }
        }
      }
    };
    // Coarse (1 cm, every yaw), then fine (3 mm, +- one yaw step) around the best.
    search(c0, params.search_m, 0.01, 0.0, M_PI, yaws);
    const Eigen::Vector3d c1 =
        best.X_WO * Eigen::Vector3d(m.bounds_O.center().x(), m.bounds_O.center().y(), m.base_z_m);
    const double yaw1 = std::atan2(best.X_WO.linear()(1, 0), best.X_WO.linear()(0, 0));
    search(c1, 0.009, 0.003, yaw1, yaws == 1 ? 0.0 : M_PI / yaws, yaws == 1 ? 1 : 3);
    best.inlier_fraction = best.coverage = best.fitness;
    fit.scores.push_back(best);
  }
  std::sort(fit.scores.begin(), fit.scores.end(),
            [](const ModelFitScore& a, const ModelFitScore& b) { return a.fitness > b.fitness; });
  fit.support_found = true;
  fit.support_normal_W = support.normal_W;
  fit.support_offset_m = support.offset_m;
  if (fit.scores.empty()) {
    fit.message = "there are no models to fit";
    return fit;
  }
  fit.best = fit.scores.front();
  for (size_t i = 0; i < models.size(); ++i) {
    if (models[i].name == fit.best.model) fit.model_index = static_cast<int>(i);
  }
  if (fit.best.fitness >= params.min_iou) {
    fit.status = ObjectFitStatus::kOk;
  } else {
    fit.message = "no model's silhouette matches the selection (best '" + fit.best.model +
                  "': IoU " + std::to_string(fit.best.fitness).substr(0, 5) + " < " +
                  std::to_string(params.min_iou).substr(0, 4) + ")";
  }
  return fit;
}

}  // namespace tandem::perception
