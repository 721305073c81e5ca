#include "app/selection_wire.h"

#include <cmath>
#include <sstream>

namespace tandem::app {
namespace {

using nlohmann::json;
using perception::PixelRect;
using perception::SegmentationMode;
using perception::SegmentationStatus;
using perception::Stroke;
using perception::StrokeLabel;

[[noreturn]] void Bad(const std::string& field, const std::string& message) {
  throw ServiceError(ErrorKind::kBadInput, field, field + ": " + message);
}

int RequireInt(const json& object, const std::string& key, const std::string& field) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number()) Bad(field, "needs an integer number of pixels");
  const double v = it->get<double>();
  if (!std::isfinite(v) || v != std::floor(v) || std::abs(v) > 1e8) {
    Bad(field, it->dump() + " is not an integer in [-1e8, 1e8]");
  }
  return static_cast<int>(v);
}

std::string Size(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

Eigen::Vector2d ParsePoint(const json& p, const std::string& field) {
  if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
    Bad(field, "needs [x, y] in pixels, got " + p.dump().substr(0, 40));
  }
  Eigen::Vector2d xy(p[0].get<double>(), p[1].get<double>());
  if (!xy.allFinite()) Bad(field, "needs finite coordinates");
  return xy;
}

}  // namespace

PixelRect ParseRect(const json& value, const std::string& field) {
  if (!value.is_object()) Bad(field, "needs {x, y, width, height} in pixels");
  PixelRect r;
  r.x = RequireInt(value, "x", field + ".x");
  r.y = RequireInt(value, "y", field + ".y");
  r.width = RequireInt(value, "width", field + ".width");
  r.height = RequireInt(value, "height", field + ".height");
  return r;
}

SegmentationMode ParseMode(const json& value, const std::string& field) {
  if (value.is_string()) {
    const std::string s = value.get<std::string>();
    if (s == "color") return SegmentationMode::kColor;
    if (s == "range") return SegmentationMode::kRange;
    if (s == "color+range") return SegmentationMode::kColorRange;
  }
  Bad(field, value.dump().substr(0, 40) + " is not one of \"color\", \"range\", \"color+range\"");
}

Stroke ParseStroke(const json& value, const std::string& prefix, const SelectionLimits& limits) {
  if (!value.is_object())
    Bad(prefix.empty() ? "body" : prefix.substr(0, prefix.size() - 1),
        "needs {label, radius_px, points}");
  Stroke s;
  const auto label = value.find("label");
  if (label == value.end() || !label->is_string() || (*label != "fg" && *label != "bg")) {
    Bad(prefix + "label", "needs \"fg\" (object) or \"bg\" (background)");
  }
  s.label = *label == "fg" ? StrokeLabel::kForeground : StrokeLabel::kBackground;
  const auto radius = value.find("radius_px");
  if (radius == value.end() || !radius->is_number()) Bad(prefix + "radius_px", "needs a number");
  s.radius_px = radius->get<double>();
  if (!(s.radius_px >= 0 && s.radius_px <= limits.max_radius_px)) {
    std::ostringstream os;
    os << s.radius_px << " is outside [0, " << limits.max_radius_px << "]";
    Bad(prefix + "radius_px", os.str());
  }
  const auto points = value.find("points");
  if (points == value.end() || !points->is_array() || points->empty()) {
    Bad(prefix + "points", "needs a non-empty list of [x, y]");
  }
  if (points->size() > static_cast<size_t>(limits.max_points_per_stroke)) {
    throw ServiceError(ErrorKind::kTooLarge, prefix + "points",
                       prefix + "points: " + std::to_string(points->size()) +
                           " points exceed the limit of " +
                           std::to_string(limits.max_points_per_stroke) + " per stroke");
  }
  s.points_px.reserve(points->size());
  for (size_t k = 0; k < points->size(); ++k) {
    s.points_px.push_back(ParsePoint((*points)[k], prefix + "points[" + std::to_string(k) + "]"));
  }
  return s;
}

std::vector<Stroke> ParseStrokes(const json& value, const std::string& field,
                                 const SelectionLimits& limits) {
  if (value.is_null()) return {};
  if (!value.is_array()) Bad(field, "needs a list of strokes");
  if (value.size() > static_cast<size_t>(limits.max_strokes)) {
    throw ServiceError(ErrorKind::kTooLarge, field,
                       field + ": " + std::to_string(value.size()) +
                           " strokes exceed the limit of " + std::to_string(limits.max_strokes));
  }
  std::vector<Stroke> out;
  for (size_t i = 0; i < value.size(); ++i) {
    out.push_back(ParseStroke(value[i], field + "[" + std::to_string(i) + "].", limits));
  }
  return out;
}

void ValidateRect(const PixelRect& r, int width, int height) {
  if (r.width <= 0 || r.height <= 0 || r.x < 0 || r.y < 0 || r.x > width - r.width ||
      r.y > height - r.height) {
    std::ostringstream os;
    os << "{x: " << r.x << ", y: " << r.y << ", width: " << r.width << ", height: " << r.height
       << "} needs width, height >= 1 and to lie inside the " << Size(width, height)
       << " image (x + width <= " << width << ", y + height <= " << height << ")";
    Bad("rect", os.str());
  }
}

void ValidateStroke(const Stroke& stroke, const std::string& prefix, int width, int height) {
  for (size_t k = 0; k < stroke.points_px.size(); ++k) {
    const Eigen::Vector2d& p = stroke.points_px[k];
    if (!(p.x() >= 0.0 && p.y() >= 0.0 && p.x() <= width - 1.0 && p.y() <= height - 1.0)) {
      std::ostringstream os;
      os << "point " << k << " (" << p.x() << ", " << p.y() << ") is outside the "
         << Size(width, height) << " image ([0, " << width - 1 << "] x [0, " << height - 1 << "])";
      Bad(prefix + "points", os.str());
    }
  }
}

const char* ModeName(SegmentationMode mode) {
  switch (mode) {
    case SegmentationMode::kColor:
      return "color";
    case SegmentationMode::kRange:
      return "range";
    case SegmentationMode::kColorRange:
      return "color+range";
  }
  return "color";
}

const char* StatusName(SegmentationStatus status) {
  switch (status) {
    case SegmentationStatus::kOk:
      return "ok";
    case SegmentationStatus::kCancelled:
      return "cancelled";
    case SegmentationStatus::kNoBackground:
      return "no_background";
    case SegmentationStatus::kEmpty:
      return "empty";
  }
  return "ok";
}

json TimingJson(const SelectionTiming& t, const perception::SegmentationStats& stats) {
  return {{"queue", t.queue_ms},   {"prepare", stats.prepare_ms}, {"model", stats.model_ms},
          {"flow", stats.flow_ms}, {"segment", t.segment_ms},     {"outline", t.outline_ms},
          {"fit", t.fit_ms},       {"total", t.total_ms}};
}

json RectJson(const PixelRect& r) {
  return {{"x", r.x}, {"y", r.y}, {"width", r.width}, {"height", r.height}};
}

json StrokesJson(const std::vector<Stroke>& strokes) {
  json out = json::array();
  for (const Stroke& s : strokes) {
    json points = json::array();
    for (const auto& p : s.points_px) points.push_back({p.x(), p.y()});
    out.push_back({{"label", s.label == StrokeLabel::kForeground ? "fg" : "bg"},
                   {"radius_px", s.radius_px},
                   {"points", std::move(points)}});
  }
  return out;
}

json OutlineJson(const Outline& outline) {
  json rings = json::array();
  for (const OutlineRing& ring : outline.rings) {
    json points = json::array();
    for (const auto& p : ring.points) points.push_back({p.x(), p.y()});
    rings.push_back({{"hole", ring.hole}, {"points", std::move(points)}});
  }
  return rings;
}

json WirePoseJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return {{"xyz", {X.translation().x(), X.translation().y(), X.translation().z()}},
          {"quat_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

json FitJson(const std::optional<SelectionFit>& fit) {
  if (!fit) return nullptr;
  if (fit->status == "pending") return {{"status", "pending"}};
  json grasps = json::array();
  for (const SelectionGrasp& g : fit->grasps) {
    grasps.push_back({{"X_WG", WirePoseJson(g.X_WG)},
                      {"approach", {g.approach_W.x(), g.approach_W.y(), g.approach_W.z()}},
                      {"width_m", g.width_m},
                      {"score", g.score},
                      {"kind", g.kind}});
  }
  json out = {{"status", fit->status},           {"model", fit->model},
              {"X_WO", WirePoseJson(fit->X_WO)}, {"fitness", fit->fitness},
              {"grasps", std::move(grasps)},     {"fit_ms", fit->fit_ms}};
  if (!fit->message.empty()) out["message"] = fit->message;
  return out;
}

}  // namespace tandem::app
