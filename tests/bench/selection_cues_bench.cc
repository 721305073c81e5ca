// Selection cues benchmark (issue 3, item 5): IoU of the graph-cut segmenter with color only,
// range only and color + range, with the same rectangle and the same strokes for each mode,
//  (a) on rendered tabletop scenes whose objects are colored like the table (render + sensor
//      stack with its depth noise; ground truth from the label image), and
//  (b) on the labelled real Kinect clouds of shared/data/mosd-tabletop (organized ones only).
// The rectangle is the object's ground-truth bounding box plus a margin. The strokes are the
// standard click simulator's (a disc at the centre of the largest error region) run on the
// color-only result, then replayed unchanged in every mode. Prints tables; asserts nothing.
//
// (c) NoC@85 / NoC@90 per mode on mOSD with the shared simulated operator (--noc N strokes at
//     most, 0 = skip).
// (d) The organized PCL recorded frames of shared/data/pcl-organized-rgbd (no labels ship with
//     them): rectangles and object outlines drawn by hand in tests/bench/data/pcl_frames.json,
//     the outline filled being the truth. --export-pcl DIR writes their color images with a
//     coordinate grid to draw more on; --pcl-only runs this table alone.
//
//   build/tests/bench/selection_cues_bench [--mosd DIR] [--clicks N] [--margin PX] [--noc N]
//       [--smoothness GAMMA] [--range-smoothness GAMMA] [--set key=value]... [--dump DIR
//       [--dump-zoom]]
//       [--pcl DIR] [--pcl-spec JSON] [--pcl-only] [--export-pcl DIR]
#include <malloc.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "../test_utilities/shared_data.h"
#include "../test_utilities/truth_masks.h"
#include "common/camera.h"
#include "common/image_io.h"
#include "perception/graph_cut_segmenter.h"
#include "perception/simulated_operator.h"
#include "render/draw_list.h"
#include "render/render_thread.h"
#include "scene/world.h"
#include "segmentation_param_keys.h"
#include "sensor/internal_pcl.h"
#include "sensor/simulated_camera.h"

namespace {

namespace tp = tandem::perception;
using tandem::DepthImage;
using tandem::ImageRgb8;
using tandem::testing::TruthIou;

struct Options {
  std::string mosd = TANDEM_SHARED_DATA_DIR "/mosd-tabletop";
  int clicks = 3;
  int margin_px = 10;
  int noc_max = 20;  // --noc N: strokes allowed per object in the NoC table (0 = no table)
  std::string dump;  // --dump DIR: one PNG per case, the three modes' first masks side by side
  bool dump_zoom = false;  // --dump-zoom: the dumped panels cropped around the rectangle
  std::string pcl = TANDEM_SHARED_DATA_DIR "/pcl-organized-rgbd";
  std::string pcl_spec = TANDEM_SOURCE_DIR "/tests/bench/data/pcl_frames.json";
  bool pcl_only = false;  // --pcl-only: only the PCL frames' table
  tp::SegmentationParams params;
};

// One object to select: the image, its depth and the object's ground-truth mask (1 = object).
struct Case {
  std::string name;
  ImageRgb8 color;
  DepthImage depth_m;
  std::vector<uint8_t> truth;
  // A rectangle drawn by hand (PCL frames); without one, the truth's box plus the margin.
  std::optional<tp::PixelRect> rect;
};

constexpr tp::SegmentationMode kModes[3] = {
    tp::SegmentationMode::kColor, tp::SegmentationMode::kRange, tp::SegmentationMode::kColorRange};

// The click simulator: the pixel farthest (chamfer distance) inside the larger of the false
// negative and false positive regions; a foreground stroke for a missed object pixel.
tp::Stroke NextClick(const tandem::Image<uint8_t>& mask, const std::vector<uint8_t>& truth, int w,
                     int h) {
  tp::Stroke best;
  int best_d = -1;
  for (int k = 0; k < 2; ++k) {
    std::vector<int> d(truth.size(), 0);
    auto error = [&](int u, int v) {
      const size_t i = static_cast<size_t>(v) * w + u;
      const bool p = mask.vector()[i] != 0, t = truth[i] != 0;
      return k == 0 ? (t && !p) : (p && !t);
    };
    constexpr int kBig = 1 << 20;
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        if (!error(u, v)) continue;
        int m = kBig;
        m = std::min(m, u > 0 ? d[v * w + u - 1] + 1 : 1);
        m = std::min(m, v > 0 ? d[(v - 1) * w + u] + 1 : 1);
        d[v * w + u] = m;
      }
    }
    for (int v = h - 1; v >= 0; --v) {
      for (int u = w - 1; u >= 0; --u) {
        if (!error(u, v)) continue;
        int& m = d[v * w + u];
        m = std::min(m, u + 1 < w ? d[v * w + u + 1] + 1 : 1);
        m = std::min(m, v + 1 < h ? d[(v + 1) * w + u] + 1 : 1);
        if (m > best_d) {
          best_d = m;
          best.label = k == 0 ? tp::StrokeLabel::kForeground : tp::StrokeLabel::kBackground;
          best.radius_px = 5.0;
          best.points_px = {Eigen::Vector2d(u, v)};
        }
      }
    }
  }
  return best;
}

struct Row {
  std::array<double, 3> rect_iou{}, stroke_iou{};
  std::array<double, 3> first_ms{};  // the first mask's SegmentationStats::total_ms
};

// The color image with `mask` tinted green, the truth's pixels tinted red where missed, and
// the rectangle drawn, into `out` at column offset `x0`.
void DrawPanel(const Case& c, const tandem::Image<uint8_t>& mask, const tp::PixelRect& r, int x0,
               ImageRgb8* out) {
  const int w = c.color.width(), h = c.color.height();
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      const uint8_t* px = &c.color.at(u, v);
      uint8_t* o = &out->at(x0 + u, v);
      const bool p = mask.vector()[i] != 0, t = c.truth[i] != 0;
      for (int k = 0; k < 3; ++k) o[k] = px[k];
      if (p) o[1] = static_cast<uint8_t>(std::min(255, px[1] / 2 + 128));
      if (p && !t) o[2] = 255;
      if (t && !p) o[0] = 255;
      if (c.depth_m.at(u, v) <= 0.0f) o[0] = o[1] = o[2] = static_cast<uint8_t>(o[0] / 3);
      const bool edge = ((u == r.x || u == r.x + r.width - 1) && v >= r.y && v < r.y + r.height) ||
                        ((v == r.y || v == r.y + r.height - 1) && u >= r.x && u < r.x + r.width);
      if (edge) o[0] = o[1] = o[2] = 255;
    }
  }
}

// The three panels cropped to the rectangle and half its size around it, scaled up by a whole
// factor to about 360 px high (--dump-zoom).
ImageRgb8 ZoomPanels(const ImageRgb8& panels, const tp::PixelRect& r, int w, int h) {
  const int x0 = std::max(0, r.x - r.width / 2), x1 = std::min(w, r.x + r.width + r.width / 2);
  const int y0 = std::max(0, r.y - r.height / 2), y1 = std::min(h, r.y + r.height + r.height / 2);
  const int cw = x1 - x0, ch = y1 - y0, s = std::max(1, 360 / std::max(1, ch));
  ImageRgb8 out;
  out.Resize(3 * cw * s, ch * s, 3, 0);
  for (int m = 0; m < 3; ++m) {
    for (int v = 0; v < ch * s; ++v) {
      for (int u = 0; u < cw * s; ++u) {
        const uint8_t* px = &panels.at(m * w + x0 + u / s, y0 + v / s);
        uint8_t* q = &out.at(m * cw * s + u, v);
        for (int k = 0; k < 3; ++k) q[k] = px[k];
      }
    }
  }
  return out;
}

Row RunCase(const Case& c, const Options& o) {
  const int w = c.color.width(), h = c.color.height();
  tp::SegmentationRequest req;
  req.rect = c.rect ? *c.rect : tandem::testing::TruthBoxPlus(c.truth, w, h, o.margin_px);
  // Strokes from the color-only session, then the same request in every mode.
  {
    tp::SegmentationSession s(c.color, c.depth_m, o.params);
    tp::SegmentationResult r = s.Segment(req);
    for (int k = 0; k < o.clicks; ++k) {
      tp::Stroke click = NextClick(r.mask, c.truth, w, h);
      if (click.points_px.empty()) break;  // no error left
      req.strokes.push_back(std::move(click));
      r = s.Segment(req);
    }
  }
  Row row;
  ImageRgb8 panels;
  for (int m = 0; m < 3; ++m) {
    tp::SegmentationSession s(c.color, c.depth_m, o.params);
    tp::SegmentationRequest q = req;
    q.mode = kModes[m];
    q.strokes.clear();
    const tp::SegmentationResult first = s.Segment(q);
    row.rect_iou[m] = TruthIou(first.mask, c.truth);
    row.first_ms[m] = first.stats.total_ms;
    if (!o.dump.empty()) {
      if (m == 0) panels.Resize(3 * w, h, 3, 0);
      DrawPanel(c, first.mask, q.rect, m * w, &panels);
    }
    for (const tp::Stroke& st : req.strokes) {
      q.strokes.push_back(st);
      const tp::SegmentationResult r = s.Segment(q);
      if (q.strokes.size() == req.strokes.size()) row.stroke_iou[m] = TruthIou(r.mask, c.truth);
    }
    if (req.strokes.empty()) row.stroke_iou[m] = row.rect_iou[m];
  }
  if (!o.dump.empty()) {
    std::string name = c.name;
    std::replace(name.begin(), name.end(), '/', '_');
    // The rectangle in the name, for `tandem segment --rect`.
    name += "_rect_" + std::to_string(req.rect.x) + "," + std::to_string(req.rect.y) + "," +
            std::to_string(req.rect.width) + "," + std::to_string(req.rect.height);
    tandem::WriteFileBytes(
        std::filesystem::path(o.dump) / (name + ".png"),
        tandem::EncodePng(o.dump_zoom ? ZoomPanels(panels, req.rect, w, h) : panels));
  }
  return row;
}

void Table(const char* title, const std::vector<Case>& cases, const Options& o) {
  const bool by_hand = !cases.empty() && cases.front().rect.has_value();
  const std::string rect =
      by_hand ? "drawn by hand" : "ground-truth box + " + std::to_string(o.margin_px) + " px";
  std::printf("\n## %s: IoU, rectangle %s; then + %d clicks (same for every mode)\n", title,
              rect.c_str(), o.clicks);
  std::printf("%-28s | %6s %6s %6s | %6s %6s %6s\n", "object", "color", "range", "c+r", "color",
              "range", "c+r");
  Row sum;
  for (const Case& c : cases) {
    const Row r = RunCase(c, o);
    std::printf("%-28s | %6.3f %6.3f %6.3f | %6.3f %6.3f %6.3f\n", c.name.c_str(), r.rect_iou[0],
                r.rect_iou[1], r.rect_iou[2], r.stroke_iou[0], r.stroke_iou[1], r.stroke_iou[2]);
    for (int m = 0; m < 3; ++m) {
      sum.rect_iou[m] += r.rect_iou[m];
      sum.stroke_iou[m] += r.stroke_iou[m];
      sum.first_ms[m] += r.first_ms[m];
    }
    std::fflush(stdout);
  }
  const double n = std::max<size_t>(1, cases.size());
  std::printf("%-28s | %6.3f %6.3f %6.3f | %6.3f %6.3f %6.3f\n", "MEAN", sum.rect_iou[0] / n,
              sum.rect_iou[1] / n, sum.rect_iou[2] / n, sum.stroke_iou[0] / n,
              sum.stroke_iou[1] / n, sum.stroke_iou[2] / n);
  std::printf("%-28s | %6.1f %6.1f %6.1f |\n", "mean first mask ms", sum.first_ms[0] / n,
              sum.first_ms[1] / n, sum.first_ms[2] / n);
}

// NoC@85 / NoC@90 per mode with the shared simulated operator (perception/simulated_operator.h:
// the rectangle = truth box + the margin, no jitter; a disc stroke at the interior-most pixel
// of the larger error region, radius 6 px cut to the region). An object that does not reach
// the IoU within `noc_max` strokes counts noc_max.
void NocTable(const char* title, const std::vector<Case>& cases, const Options& o) {
  std::printf("\n## %s: NoC@85 / NoC@90, simulated operator, rectangle = box + %d px, at most %d\n",
              title, o.margin_px, o.noc_max);
  std::printf("%-28s | %6s %6s %6s | %6s %6s %6s\n", "object", "color", "range", "c+r", "color",
              "range", "c+r");
  std::array<double, 3> sum85{}, sum90{};
  for (const Case& c : cases) {
    const int w = c.color.width(), h = c.color.height();
    tandem::Image<uint8_t> truth(w, h, 1, 0);
    for (size_t i = 0; i < c.truth.size(); ++i) truth.vector()[i] = c.truth[i] ? 255 : 0;
    std::array<int, 3> n85{}, n90{};
    for (int m = 0; m < 3; ++m) {
      tp::SimulatedOperatorParams op;
      op.box_margin_px = o.margin_px;
      op.box_jitter_px = 0;
      op.target_iou = 0.90;
      op.max_strokes = o.noc_max;
      tp::SegmentationSession session(c.color, c.depth_m, o.params);
      const tp::SimulatedSelection sel = tp::SimulateSelection(session, truth, kModes[m], op, 1);
      n85[m] = n90[m] = o.noc_max;
      for (size_t k = 0; k < sel.iou_trace.size(); ++k) {
        if (sel.iou_trace[k] >= 0.85 && n85[m] == o.noc_max) n85[m] = static_cast<int>(k);
        if (sel.iou_trace[k] >= 0.90 && n90[m] == o.noc_max) n90[m] = static_cast<int>(k);
      }
      sum85[m] += n85[m];
      sum90[m] += n90[m];
    }
    std::printf("%-28s | %6d %6d %6d | %6d %6d %6d\n", c.name.c_str(), n85[0], n85[1], n85[2],
                n90[0], n90[1], n90[2]);
  }
  const double n = std::max<size_t>(1, cases.size());
  std::printf("%-28s | %6.2f %6.2f %6.2f | %6.2f %6.2f %6.2f\n", "MEAN NoC@85 | NoC@90",
              sum85[0] / n, sum85[1] / n, sum85[2] / n, sum90[0] / n, sum90[1] / n, sum90[2] / n);
}

// Tabletop scenes whose objects are painted in (nearly) the table's wood color.
constexpr const char* kScenes[] = {
    R"({"name": "boxes", "table": {"size_m": [0.8, 1.2], "height_m": 0.75,
        "pose": {"xy": [0.85, 0.0], "yaw_deg": 0}, "rgba": [0.55, 0.42, 0.30, 1]},
      "objects": [
        {"name": "cereal_box", "mesh": "builtin:cereal_box", "rgba": [0.57, 0.43, 0.31, 1],
         "on_table": {"xy": [0.05, 0.18], "yaw_deg": 20}},
        {"name": "juice_box", "mesh": "builtin:juice_box", "rgba": [0.53, 0.41, 0.29, 1],
         "on_table": {"xy": [-0.10, -0.15], "yaw_deg": -30}}]})",
    R"({"name": "bowls", "table": {"size_m": [0.8, 1.2], "height_m": 0.75,
        "pose": {"xy": [0.85, 0.0], "yaw_deg": 0}, "rgba": [0.55, 0.42, 0.30, 1]},
      "objects": [
        {"name": "wood_bowl", "mesh": "builtin:wood_bowl", "rgba": [0.55, 0.42, 0.30, 1],
         "on_table": {"xy": [0.0, 0.20]}},
        {"name": "white_bowl", "mesh": "builtin:white_bowl", "rgba": [0.58, 0.44, 0.32, 1],
         "on_table": {"xy": [-0.05, -0.05]}},
        {"name": "soup_can", "mesh": "builtin:soup_can", "rgba": [0.52, 0.40, 0.28, 1],
         "on_table": {"xy": [-0.12, -0.28]}}]})",
    R"({"name": "cups", "table": {"size_m": [0.8, 1.2], "height_m": 0.75,
        "pose": {"xy": [0.85, 0.0], "yaw_deg": 0}, "rgba": [0.55, 0.42, 0.30, 1]},
      "objects": [
        {"name": "coffee_cup", "mesh": "builtin:coffee_cup", "rgba": [0.56, 0.43, 0.31, 1],
         "on_table": {"xy": [-0.10, 0.20], "yaw_deg": -60}},
        {"name": "coffee_creamer", "mesh": "builtin:coffee_creamer",
         "rgba": [0.54, 0.41, 0.30, 1], "on_table": {"xy": [-0.15, -0.05]}},
        {"name": "saucer", "mesh": "builtin:saucer", "rgba": [0.55, 0.43, 0.30, 1],
         "on_table": {"xy": [0.05, -0.25]}}]})",
};

std::vector<Case> RenderedCases() {
  tandem::render::RenderThread render;
  const tandem::sensor::RgbdCameraParams params = tandem::sensor::RgbdCameraParams::Kinect();
  tandem::sensor::SimulatedRgbdCamera camera(render, params);
  // A head camera's view: 0.7 m in front of the table's near edge, 0.7 m above its top.
  const Eigen::Isometry3d X_WC =
      tandem::LookAt(Eigen::Vector3d(0.15, 0.0, 1.45), Eigen::Vector3d(0.85, 0.0, 0.78));
  std::vector<Case> cases;
  uint64_t seed = 1;
  for (const char* json : kScenes) {
    const tandem::scene::Scene scene = tandem::scene::ParseScene(json, ".");
    std::vector<std::string> names(1, "");
    for (const auto& obj : scene.objects) {
      names.resize(std::max<size_t>(names.size(), obj.label + 1));
      names[obj.label] = obj.name;
    }
    names.resize(std::max<size_t>(names.size(), scene.table.label + 1));
    const std::vector<bool> translucent(names.size(), false);
    const auto items = tandem::render::BuildSceneDrawList(scene, nullptr, nullptr);
    const tandem::Snapshot snap = camera.Capture(items, X_WC, translucent, names, true, seed++);
    for (const auto& obj : scene.objects) {
      Case c{scene.name + "/" + obj.name, snap.color, snap.depth_m, {}, std::nullopt};
      c.truth.resize(snap.labels->vector().size());
      for (size_t i = 0; i < c.truth.size(); ++i)
        c.truth[i] = snap.labels->vector()[i] == obj.label;
      if (std::count(c.truth.begin(), c.truth.end(), 1) < 50) {
        std::printf("(skipped %s: under 50 visible pixels)\n", c.name.c_str());
        continue;
      }
      cases.push_back(std::move(c));
    }
  }
  return cases;
}

// mOSD: labels 1-9 table, 10k..10k+9 parts of object k (k >= 2); organized clouds only.
template <typename Cloud>
void ColorAndDepth(const Cloud& cloud, ImageRgb8* color, DepthImage* depth) {
  const int w = cloud.width, h = cloud.height;
  color->Resize(w, h, 3, 0);
  depth->Resize(w, h, 1, 0.0f);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const auto& p = cloud.at(u, v);
      uint8_t* px = &color->at(u, v);
      px[0] = p.r, px[1] = p.g, px[2] = p.b;
      if (p.valid() && p.z > 0.0f) depth->at(u, v) = p.z;
    }
  }
}

// Even-odd fill of a polygon at pixel centres into a w x h mask (1 inside).
std::vector<uint8_t> FillPolygon(const std::vector<Eigen::Vector2d>& poly, int w, int h) {
  std::vector<uint8_t> mask(static_cast<size_t>(w) * h, 0);
  for (int v = 0; v < h; ++v) {
    std::vector<double> xs;
    for (size_t k = 0; k < poly.size(); ++k) {
      const Eigen::Vector2d& a = poly[k];
      const Eigen::Vector2d& b = poly[(k + 1) % poly.size()];
      if ((a.y() <= v) == (b.y() <= v)) continue;
      xs.push_back(a.x() + (v - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
    }
    std::sort(xs.begin(), xs.end());
    for (size_t k = 0; k + 1 < xs.size(); k += 2) {
      const int u0 = std::max(0, static_cast<int>(std::ceil(xs[k])));
      const int u1 = std::min(w - 1, static_cast<int>(std::floor(xs[k + 1])));
      for (int u = u0; u <= u1; ++u) mask[static_cast<size_t>(v) * w + u] = 1;
    }
  }
  return mask;
}

// The PCL frames with the rectangles and outlines drawn by hand in tests/bench/data/
// pcl_frames.json (no labels ship with them; the outline is the truth, README there).
std::vector<Case> PclCases(const Options& o) {
  const std::vector<uint8_t> text = tandem::ReadFileBytes(o.pcl_spec);
  const nlohmann::json spec = nlohmann::json::parse(text.begin(), text.end());
  std::vector<Case> cases;
  for (const auto& f : spec.at("frames")) {
    const std::filesystem::path file =
        std::filesystem::path(o.pcl) / f.at("file").get<std::string>();
    const auto frame = tandem::sensor::internal::ReadOrganizedPcd(file);
    ImageRgb8 color;
    DepthImage depth;
    ColorAndDepth(frame.cloud, &color, &depth);
    for (const auto& obj : f.at("objects")) {
      Case c{file.stem().string() + "/" + obj.at("name").get<std::string>(),
             color,
             depth,
             {},
             std::nullopt};
      const auto r = obj.at("rect");
      c.rect = tp::PixelRect{r.at(0), r.at(1), r.at(2), r.at(3)};
      std::vector<Eigen::Vector2d> poly;
      for (const auto& p : obj.at("outline")) poly.emplace_back(p.at(0), p.at(1));
      c.truth = FillPolygon(poly, color.width(), color.height());
      for (const auto& hole : obj.value("holes", nlohmann::json::array())) {
        std::vector<Eigen::Vector2d> h;
        for (const auto& p : hole) h.emplace_back(p.at(0), p.at(1));
        const std::vector<uint8_t> out = FillPolygon(h, color.width(), color.height());
        for (size_t i = 0; i < out.size(); ++i) c.truth[i] &= !out[i];
      }
      cases.push_back(std::move(c));
    }
  }
  return cases;
}

// --export-pcl DIR: each organized PCL frame's color as PNG with a grid every 20 px (every
// 100 px brighter), to read coordinates off when drawing rectangles and outlines.
void ExportPcl(const Options& o, const std::string& dir) {
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> files = tandem::testing::FilesWithExtension(o.pcl, ".pcd");
  for (const auto& f : tandem::testing::FilesWithExtension(
           std::filesystem::path(o.pcl) / "grabber_sequences" / "pcd", ".pcd"))
    files.push_back(f);
  for (const auto& f : files) {
    if (tandem::sensor::internal::ReadPcdHeader(f).height <= 1) continue;
    ImageRgb8 color;
    DepthImage depth;
    ColorAndDepth(tandem::sensor::internal::ReadOrganizedPcd(f).cloud, &color, &depth);
    for (int v = 0; v < color.height(); ++v) {
      for (int u = 0; u < color.width(); ++u) {
        if (u % 20 != 0 && v % 20 != 0) continue;
        const uint8_t g = (u % 100 == 0 || v % 100 == 0) ? 255 : 160;
        uint8_t* px = &color.at(u, v);
        px[0] = g, px[1] = px[1] / 2, px[2] = g;
      }
    }
    tandem::WriteFileBytes(std::filesystem::path(dir) / (f.stem().string() + ".png"),
                           tandem::EncodePng(color));
    std::printf("wrote %s\n", (std::filesystem::path(dir) / (f.stem().string() + ".png")).c_str());
  }
}

std::vector<Case> MosdCases(const Options& o) {
  const std::vector<std::filesystem::path> files =
      tandem::testing::FilesWithExtension(o.mosd, ".pcd");
  std::vector<Case> cases;
  for (const auto& f : files) {
    const auto header = tandem::sensor::internal::ReadPcdHeader(f);
    if (header.height <= 1) {
      std::printf("(skipped %s: unorganized, %dx%d)\n", f.filename().c_str(), header.width,
                  header.height);
      continue;
    }
    const auto frame = tandem::sensor::internal::ReadOrganizedPcd(f);
    ImageRgb8 color;
    DepthImage depth;
    ColorAndDepth(frame.cloud, &color, &depth);
    std::vector<int> objects;
    for (uint16_t l : frame.labels->vector()) {
      if (l >= 20 && std::find(objects.begin(), objects.end(), l / 10) == objects.end())
        objects.push_back(l / 10);
    }
    std::sort(objects.begin(), objects.end());
    for (int k : objects) {
      Case c{f.stem().string() + "/object" + std::to_string(k - 1), color, depth, {}, std::nullopt};
      c.truth.resize(frame.labels->vector().size());
      for (size_t i = 0; i < c.truth.size(); ++i) c.truth[i] = frame.labels->vector()[i] / 10 == k;
      if (std::count(c.truth.begin(), c.truth.end(), 1) < 50) continue;
      cases.push_back(std::move(c));
    }
  }
  return cases;
}

}  // namespace

int main(int argc, char** argv) {
  // The same allocator settings as the app (backend/app/main.cc).
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--mosd" && i + 1 < argc) {
      o.mosd = argv[++i];
    } else if (a == "--clicks" && i + 1 < argc) {
      o.clicks = std::stoi(argv[++i]);
    } else if (a == "--margin" && i + 1 < argc) {
      o.margin_px = std::stoi(argv[++i]);
    } else if (a == "--smoothness" && i + 1 < argc) {
      o.params.smoothness = std::stod(argv[++i]);
    } else if (a == "--range-smoothness" && i + 1 < argc) {
      o.params.range_smoothness = std::stod(argv[++i]);
    } else if (a == "--noc" && i + 1 < argc) {
      o.noc_max = std::stoi(argv[++i]);
    } else if (a == "--pcl" && i + 1 < argc) {
      o.pcl = argv[++i];
    } else if (a == "--pcl-spec" && i + 1 < argc) {
      o.pcl_spec = argv[++i];
    } else if (a == "--pcl-only") {
      o.pcl_only = true;
    } else if (a == "--export-pcl" && i + 1 < argc) {
      ExportPcl(o, argv[++i]);
      return 0;
    } else if (a == "--dump-zoom") {
      o.dump_zoom = true;
    } else if (a == "--dump" && i + 1 < argc) {
      o.dump = argv[++i];
      std::filesystem::create_directories(o.dump);
    } else if (a == "--set" && i + 1 < argc) {
      const std::string kv = argv[++i];
      const size_t eq = kv.find('=');
      if (eq == std::string::npos ||
          !tandem::bench::SetSegmentationParam(&o.params, kv.substr(0, eq),
                                               std::stod(kv.substr(eq + 1)))) {
        std::fprintf(stderr, "--set %s: not key=value of a SegmentationParams field\n", kv.c_str());
        return 2;
      }
    } else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  setvbuf(stdout, nullptr, _IOLBF, 0);
  std::printf("# selection_cues_bench: color vs range vs color+range\n");
  if (!o.pcl_only) {
    Table("Rendered scenes, objects colored like the table (Kinect model, depth noise on)",
          RenderedCases(), o);
    const std::vector<Case> mosd = MosdCases(o);
    Table("mosd-tabletop (real Kinect clouds, per-point labels)", mosd, o);
    if (o.noc_max > 0) NocTable("mosd-tabletop", mosd, o);
  }
  Table("PCL recorded frames (outlines drawn by hand are the truth, tests/bench/data)", PclCases(o),
        o);
  return 0;
}
