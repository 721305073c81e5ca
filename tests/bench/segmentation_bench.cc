// Segmentation benchmark (issue 3, item 5): accuracy on the GrabCut benchmark (error rate with
// the rectangle alone, NoC@85 / NoC@90 with the standard click simulator) and speed of the
// first mask and of a refinement after one stroke at 640x480 and 2448x2050, for Tandem's
// graph-cut segmenter and cv::grabCut in the same run, plus the max-flow comparison against
// OpenCV's GCGraph. Prints tables; asserts nothing.
//
//   build/tests/bench/segmentation_bench [--data DIR] [--images N] [--no-grabcut]
//       [--no-accuracy] [--no-speed] [--no-clicks] [--set key=value]...
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/imgproc/detail/gcgraph.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "perception/graph_cut_segmenter.h"
#include "perception/internal_graph_level.h"
#include "perception/simulated_operator.h"

namespace {

using Clock = std::chrono::steady_clock;
namespace tp = tandem::perception;

double Ms(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Options {
  std::string data = TANDEM_SHARED_DATA_DIR "/grabcut-msrc";
  int images = 1000;
  bool grabcut = true, accuracy = true, speed = true, clicks = true;
  double click_radius_px = 5.0;
  int max_clicks = 20;
  tp::SegmentationParams params;
};

void SetParam(Options* o, const std::string& kv) {
  const size_t eq = kv.find('=');
  const std::string k = kv.substr(0, eq);
  const double v = std::stod(kv.substr(eq + 1));
  tp::SegmentationParams& p = o->params;
  if (k == "smoothness")
    p.smoothness = v;
  else if (k == "iterations")
    p.iterations = static_cast<int>(v);
  else if (k == "coarse_target_px")
    p.coarse_target_px = static_cast<int>(v);
  else if (k == "fine_max_px")
    p.fine_max_px = static_cast<int>(v);
  else if (k == "fine_iterations")
    p.fine_iterations = static_cast<int>(v);
  else if (k == "refine_model_iterations")
    p.refine_model_iterations = static_cast<int>(v);
  else if (k == "color_variance_floor")
    p.color_variance_floor = v;
  else if (k == "gmm_components")
    p.gmm_components = static_cast<int>(v);
  else if (k == "convergence_fraction")
    p.convergence_fraction = v;
  else if (k == "max_background_samples")
    p.max_background_samples = static_cast<int>(v);
  else if (k == "color_mixture_cost")
    p.color_mixture_cost = v != 0;
  else if (k == "background_band")
    p.background_band = v;
  else if (k == "far_background_weight")
    p.far_background_weight = v;
  else if (k == "click_radius_px")
    o->click_radius_px = v;
  else
    std::fprintf(stderr, "unknown --set key %s\n", k.c_str());
}

struct Sample {
  std::string name;
  cv::Mat bgr, gt, trimap;  // gt: 0 / 128 (ignored) / 255
  cv::Rect rect;
};

std::vector<Sample> LoadSamples(const Options& o) {
  std::ifstream csv(o.data + "/manifest.csv");
  std::string line;
  std::getline(csv, line);
  std::vector<Sample> out;
  while (std::getline(csv, line) && static_cast<int>(out.size()) < o.images) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    Sample s;
    s.name = f[0];
    s.bgr = cv::imread(o.data + "/images/" + f[1], cv::IMREAD_COLOR);
    s.gt = cv::imread(o.data + "/gt/" + f[0] + ".png", cv::IMREAD_GRAYSCALE);
    s.trimap = cv::imread(o.data + "/rect/" + f[0] + ".png", cv::IMREAD_GRAYSCALE);
    const int x0 = std::stoi(f[8]), y0 = std::stoi(f[9]), x1 = std::stoi(f[10]),
              y1 = std::stoi(f[11]);
    s.rect = cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
    // A whole-image rectangle leaves no background (issue 3): shrink it by one pixel a side.
    if (s.rect.width == s.bgr.cols && s.rect.height == s.bgr.rows) {
      s.rect = cv::Rect(1, 1, s.bgr.cols - 2, s.bgr.rows - 2);
    }
    out.push_back(std::move(s));
  }
  return out;
}

tandem::ImageRgb8 ToRgb(const cv::Mat& bgr) {
  tandem::ImageRgb8 img(bgr.cols, bgr.rows, 3);
  cv::Mat rgb(bgr.rows, bgr.cols, CV_8UC3, img.data());
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return img;
}

cv::Mat ToMat(const tandem::Image<uint8_t>& mask) {
  return cv::Mat(mask.height(), mask.width(), CV_8UC1, const_cast<uint8_t*>(mask.data())).clone();
}

// Error rate (% of the trimap's unknown pixels mislabelled, ground truth 128 ignored) and IoU.
void Score(const cv::Mat& pred, const Sample& s, double* error_pct, double* iou) {
  size_t wrong = 0, unknown = 0, inter = 0, uni = 0;
  for (int v = 0; v < pred.rows; ++v) {
    for (int u = 0; u < pred.cols; ++u) {
      const uint8_t g = s.gt.at<uint8_t>(v, u);
      if (g == 128) continue;
      const bool p = pred.at<uint8_t>(v, u) != 0, t = g == 255;
      if (s.trimap.at<uint8_t>(v, u) == 128) {
        ++unknown;
        wrong += p != t;
      }
      inter += p && t;
      uni += p || t;
    }
  }
  *error_pct = unknown ? 100.0 * wrong / unknown : 0.0;
  *iou = uni ? static_cast<double>(inter) / uni : 1.0;
}

struct Click {
  cv::Point at;
  bool foreground = true;
};

tandem::Image<uint8_t> ToImage(const cv::Mat& gray) {
  tandem::Image<uint8_t> img(gray.cols, gray.rows, 1);
  for (int v = 0; v < gray.rows; ++v)
    std::memcpy(&img.at(0, v), gray.ptr<uint8_t>(v), static_cast<size_t>(gray.cols));
  return img;
}

// The standard simulator (perception/simulated_operator.h, shared with `tandem experiment`):
// the interior-most point of the larger of the false-negative and false-positive regions;
// ground truth 128 counts as neither. nullopt when no pixel is wrong.
std::optional<Click> NextClick(const cv::Mat& pred, const cv::Mat& gt, tp::ClickSimulator& sim) {
  const std::optional<tp::Correction> c = sim.Next(ToImage(pred), ToImage(gt));
  if (!c) return std::nullopt;
  return Click{cv::Point(c->u, c->v), c->label == tp::StrokeLabel::kForeground};
}

struct MethodResult {
  double error_pct = 0, iou = 0, first_ms = 0;
  int noc85 = 0, noc90 = 0;
};

void RecordNoc(double iou, int clicks, MethodResult* r, bool* got85, bool* got90) {
  if (!*got85 && iou >= 0.85) {
    r->noc85 = clicks;
    *got85 = true;
  }
  if (!*got90 && iou >= 0.90) {
    r->noc90 = clicks;
    *got90 = true;
  }
}

MethodResult RunOurs(const Sample& s, const Options& o) {
  MethodResult r;
  const auto t0 = Clock::now();
  tp::SegmentationSession session(ToRgb(s.bgr), {}, o.params);
  tp::SegmentationRequest req;
  req.rect = {s.rect.x, s.rect.y, s.rect.width, s.rect.height};
  tp::SegmentationResult res = session.Segment(req);
  r.first_ms = Ms(t0);
  cv::Mat pred = ToMat(res.mask);
  Score(pred, s, &r.error_pct, &r.iou);
  bool got85 = false, got90 = false;
  RecordNoc(r.iou, 0, &r, &got85, &got90);
  tp::ClickSimulator sim;
  for (int c = 1; c <= o.max_clicks && o.clicks && !(got85 && got90); ++c) {
    const std::optional<Click> next = NextClick(pred, s.gt, sim);
    if (!next) break;
    const Click k = *next;
    req.strokes.push_back(
        {k.foreground ? tp::StrokeLabel::kForeground : tp::StrokeLabel::kBackground,
         o.click_radius_px,
         {Eigen::Vector2d(k.at.x, k.at.y)}});
    res = session.Segment(req);
    pred = ToMat(res.mask);
    double err, iou;
    Score(pred, s, &err, &iou);
    RecordNoc(iou, c, &r, &got85, &got90);
  }
  if (!got85) r.noc85 = o.max_clicks;
  if (!got90) r.noc90 = o.max_clicks;
  return r;
}

cv::Mat GrabCutPred(const cv::Mat& mask) {
  return ((mask == cv::GC_FGD) | (mask == cv::GC_PR_FGD));
}

MethodResult RunGrabCut(const Sample& s, const Options& o) {
  MethodResult r;
  cv::Mat mask(s.bgr.size(), CV_8UC1, cv::Scalar(cv::GC_BGD)), bgd, fgd;
  const auto t0 = Clock::now();
  cv::grabCut(s.bgr, mask, s.rect, bgd, fgd, 5, cv::GC_INIT_WITH_RECT);
  r.first_ms = Ms(t0);
  cv::Mat pred = GrabCutPred(mask);
  Score(pred, s, &r.error_pct, &r.iou);
  bool got85 = false, got90 = false;
  RecordNoc(r.iou, 0, &r, &got85, &got90);
  tp::ClickSimulator sim;
  for (int c = 1; c <= o.max_clicks && o.clicks && !(got85 && got90); ++c) {
    const std::optional<Click> next = NextClick(pred, s.gt, sim);
    if (!next) break;
    const Click k = *next;
    cv::circle(mask, k.at, static_cast<int>(o.click_radius_px),
               k.foreground ? cv::GC_FGD : cv::GC_BGD, -1);
    cv::grabCut(s.bgr, mask, s.rect, bgd, fgd, 1, cv::GC_EVAL);
    pred = GrabCutPred(mask);
    double err, iou;
    Score(pred, s, &err, &iou);
    RecordNoc(iou, c, &r, &got85, &got90);
  }
  if (!got85) r.noc85 = o.max_clicks;
  if (!got90) r.noc90 = o.max_clicks;
  return r;
}

void AccuracyTable(const std::vector<Sample>& samples, const Options& o) {
  std::printf(
      "\n## Accuracy on GrabCut (%zu images): rectangle only, then clicks (disc r=%.0f px, max "
      "%d)\n",
      samples.size(), o.click_radius_px, o.max_clicks);
  std::printf("%-10s %9s | %7s %6s %5s %5s %7s | %7s %6s %5s %5s %7s\n", "image", "size", "err%",
              "IoU", "NoC85", "NoC90", "ms", "gc err%", "gc IoU", "NoC85", "NoC90", "gc ms");
  MethodResult sum_o, sum_g;
  for (const Sample& s : samples) {
    const MethodResult a = RunOurs(s, o);
    const MethodResult b = o.grabcut ? RunGrabCut(s, o) : MethodResult{};
    std::printf("%-10s %4dx%-4d | %7.2f %6.3f %5d %5d %7.1f | %7.2f %6.3f %5d %5d %7.1f\n",
                s.name.c_str(), s.bgr.cols, s.bgr.rows, a.error_pct, a.iou, a.noc85, a.noc90,
                a.first_ms, b.error_pct, b.iou, b.noc85, b.noc90, b.first_ms);
    for (auto [sum, r] : {std::pair{&sum_o, &a}, std::pair{&sum_g, &b}}) {
      sum->error_pct += r->error_pct;
      sum->iou += r->iou;
      sum->noc85 += r->noc85;
      sum->noc90 += r->noc90;
      sum->first_ms += r->first_ms;
    }
    std::fflush(stdout);
  }
  const double n = static_cast<double>(samples.size());
  std::printf("%-10s %9s | %7.2f %6.3f %5.2f %5.2f %7.1f | %7.2f %6.3f %5.2f %5.2f %7.1f\n", "MEAN",
              "", sum_o.error_pct / n, sum_o.iou / n, sum_o.noc85 / n, sum_o.noc90 / n,
              sum_o.first_ms / n, sum_g.error_pct / n, sum_g.iou / n, sum_g.noc85 / n,
              sum_g.noc90 / n, sum_g.first_ms / n);
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// First mask and refinement after one stroke (the simulator's first click), ours vs grabCut.
void SpeedRow(const Sample& base, double scale, int reps, const Options& o) {
  Sample s = base;
  if (scale != 1.0) {
    cv::resize(base.bgr, s.bgr, cv::Size(2448, 2050), 0, 0, cv::INTER_LINEAR);
    cv::resize(base.gt, s.gt, s.bgr.size(), 0, 0, cv::INTER_NEAREST);
    const double sx = 2448.0 / base.bgr.cols, sy = 2050.0 / base.bgr.rows;
    s.rect = cv::Rect(int(base.rect.x * sx), int(base.rect.y * sy), int(base.rect.width * sx),
                      int(base.rect.height * sy));
  }
  const tandem::ImageRgb8 rgb = ToRgb(s.bgr);
  tp::SegmentationRequest req;
  req.rect = {s.rect.x, s.rect.y, s.rect.width, s.rect.height};
  std::vector<double> first, refine;
  Click click;
  tp::ClickSimulator sim;
  tp::SegmentationStats st1, st2;
  for (int r = 0; r < reps; ++r) {
    auto t0 = Clock::now();
    tp::SegmentationSession session(rgb, {}, o.params);
    tp::SegmentationResult res = session.Segment(req);
    first.push_back(Ms(t0));
    st1 = res.stats;
    click = NextClick(ToMat(res.mask), s.gt, sim).value_or(Click{});
    tp::SegmentationRequest r2 = req;
    r2.strokes.push_back(
        {click.foreground ? tp::StrokeLabel::kForeground : tp::StrokeLabel::kBackground,
         o.click_radius_px * scale,
         {Eigen::Vector2d(click.at.x, click.at.y)}});
    t0 = Clock::now();
    res = session.Segment(r2);
    refine.push_back(Ms(t0));
    st2 = res.stats;
  }
  std::vector<double> gc5, gc1;
  for (int r = 0; r < (!o.grabcut ? 0 : scale == 1.0 ? reps : 1); ++r) {
    cv::Mat mask(s.bgr.size(), CV_8UC1, cv::Scalar(cv::GC_BGD)), bgd, fgd;
    auto t0 = Clock::now();
    cv::grabCut(s.bgr, mask, s.rect, bgd, fgd, 5, cv::GC_INIT_WITH_RECT);
    gc5.push_back(Ms(t0));
    cv::circle(mask, click.at, static_cast<int>(o.click_radius_px * scale),
               click.foreground ? cv::GC_FGD : cv::GC_BGD, -1);
    t0 = Clock::now();
    cv::grabCut(s.bgr, mask, s.rect, bgd, fgd, 1, cv::GC_EVAL);
    gc1.push_back(Ms(t0));
  }
  if (gc5.empty()) gc5 = gc1 = {0.0};
  const double f = Median(first), rf = Median(refine), g5 = Median(gc5), g1 = Median(gc1);
  std::printf(
      "%4dx%-4d %-9s | %8.1f %8.1f | %9.1f %9.1f | %6.1fx %6.1fx | %2d it, prep %.0f model %.0f "
      "flow %.0f; refine prep %.1f model %.1f flow %.1f\n",
      s.bgr.cols, s.bgr.rows, base.name.c_str(), f, rf, g5, g1, g5 / f, g1 / rf, st1.iterations,
      st1.prepare_ms, st1.model_ms, st1.flow_ms, st2.prepare_ms, st2.model_ms, st2.flow_ms);
  std::fflush(stdout);
}

void SpeedTable(const std::vector<Sample>& samples, const Options& o) {
  std::printf(
      "\n## Speed (median ms; grabCut at 2448x2050 once): first mask = rect -> mask; refine = one "
      "stroke\n");
  std::printf("%-19s | %8s %8s | %9s %9s | %7s %7s | ours breakdown\n", "size image", "first",
              "refine", "gc 5 it", "gc 1 it", "x first", "x refine");
  for (const Sample& s : samples) {
    if (s.bgr.cols != 640 || s.bgr.rows != 480) continue;
    SpeedRow(s, 1.0, 5, o);
    SpeedRow(s, 2448.0 / 640.0, 1, o);
    break;
  }
}

// Same graph (first full-resolution cut of a rectangle) in Tandem's grid solver and GCGraph.
void MaxFlowTable(const std::vector<Sample>& samples, const Options& o) {
  std::printf("\n## Max-flow on the first full-resolution cut (same capacities)\n");
  std::printf("%-10s %9s | %9s %9s %9s | %9s %9s %9s | %12s %12s %6s\n", "image", "graph",
              "grid set", "grid flow", "grid dyn", "gc build", "gc flow", "gc total", "grid value",
              "gc value", "diff px");
  for (const Sample& s : samples) {
    if (s.bgr.cols * s.bgr.rows < 640 * 480) continue;
    namespace ti = tp::internal;
    const tandem::ImageRgb8 rgb = ToRgb(s.bgr);
    tp::SegmentationRequest req;
    req.rect = {s.rect.x, s.rect.y, s.rect.width, s.rect.height};
    const ti::GraphRegion region = ti::ComputeRegion(rgb, req, 1);
    ti::GraphLevel level;
    ti::Models models;
    ti::BuildLevel(rgb, {}, region, req, 1, &level);
    ti::SampleOutside(rgb, {}, region.graph, o.params, &level);
    auto t0 = Clock::now();
    ti::BuildBoundaryTerms(o.params.smoothness, &level);
    ti::InitModels(o.params, {}, &level, &models);
    ti::ComputeRegional(models, o.params.color_mixture_cost, &level);
    t0 = Clock::now();
    ti::BuildBoundaryTerms(o.params.smoothness, &level);
    for (size_t i = 0; i < level.size(); ++i) ti::SetTerminal(static_cast<int>(i), &level);
    const double grid_set = Ms(t0);
    t0 = Clock::now();
    level.graph.Solve({});
    const double grid_flow = Ms(t0);
    const double grid_value = level.graph.flow();
    std::vector<uint8_t> grid_label(level.size());
    for (int y = 0; y < level.height; ++y)
      for (int x = 0; x < level.width; ++x)
        grid_label[y * level.width + x] = level.graph.IsSource(x, y);
    // GCGraph on the same capacities.
    t0 = Clock::now();
    cv::detail::GCGraph<double> gc(static_cast<unsigned>(level.size()),
                                   static_cast<unsigned>(8 * level.size()));
    for (size_t i = 0; i < level.size(); ++i) gc.addVtx();
    for (int y = 0; y < level.height; ++y) {
      for (int x = 0; x < level.width; ++x) {
        const int i = y * level.width + x;
        const float net = level.graph.terminal_net(x, y);
        gc.addTermWeights(i, std::max(0.0f, net), std::max(0.0f, -net));
        for (int k = 0; k < 4; ++k) {
          const int d = 4 + k;
          const int qx = x + ti::GridMaxFlow::kDx[d], qy = y + ti::GridMaxFlow::kDy[d];
          if (qx < 0 || qy < 0 || qx >= level.width || qy >= level.height) continue;
          const double w = level.nlink[4 * i + k];
          gc.addEdges(i, qy * level.width + qx, w, w);
        }
      }
    }
    const double gc_build = Ms(t0);
    t0 = Clock::now();
    const double gc_value = gc.maxFlow();
    const double gc_flow = Ms(t0);
    size_t diff = 0;
    for (size_t i = 0; i < level.size(); ++i)
      diff += gc.inSourceSegment(static_cast<int>(i)) != (grid_label[i] != 0);
    // Dynamic: relearn the models, change every terminal link, push only the new flow.
    for (size_t i = 0; i < level.size(); ++i) level.fg[i] = grid_label[i];
    ti::LearnModels(o.params, {}, level, &models);
    ti::ComputeRegional(models, o.params.color_mixture_cost, &level);
    for (size_t i = 0; i < level.size(); ++i) ti::SetTerminal(static_cast<int>(i), &level);
    t0 = Clock::now();
    level.graph.Solve({});
    const double grid_dyn = Ms(t0);
    // direct terminal flow min(source, sink) is not in GCGraph's value; compare the augmentations.
    std::printf("%-10s %4dx%-4d | %9.1f %9.1f %9.1f | %9.1f %9.1f %9.1f | %12.1f %12.1f %6zu\n",
                s.name.c_str(), level.width, level.height, grid_set, grid_flow, grid_dyn, gc_build,
                gc_flow, gc_build + gc_flow, grid_value, gc_value, diff);
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Same allocator settings for both sides: keep large blocks instead of returning them.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  Options o;
  bool maxflow = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--data" && i + 1 < argc)
      o.data = argv[++i];
    else if (a == "--images" && i + 1 < argc)
      o.images = std::stoi(argv[++i]);
    else if (a == "--no-grabcut")
      o.grabcut = false;
    else if (a == "--no-accuracy")
      o.accuracy = false;
    else if (a == "--no-speed")
      o.speed = false;
    else if (a == "--no-clicks")
      o.clicks = false;
    else if (a == "--no-maxflow")
      maxflow = false;
    else if (a == "--set" && i + 1 < argc)
      SetParam(&o, argv[++i]);
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  const std::vector<Sample> samples = LoadSamples(o);
  std::printf("# segmentation_bench: %zu GrabCut images from %s\n", samples.size(), o.data.c_str());
  if (maxflow) MaxFlowTable(samples, o);
  if (o.speed) SpeedTable(samples, o);
  if (o.accuracy) AccuracyTable(samples, o);
  return 0;
}
