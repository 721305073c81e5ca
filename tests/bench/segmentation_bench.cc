// Segmentation benchmark (issues 3 and 10): Tandem's graph-cut segmenter against cv::grabCut
// (the OpenCV it links, 4.6 here) in one process, under the same malloc settings, OpenCV held
// to one thread as ours runs on one. Prints tables; asserts nothing (the README's figures are
// guarded by tests/perception/grabcut_figures_test.cc).
//
// Accuracy, on the GrabCut images of ../shared/data/grabcut-msrc (34), each with its
// manifest rectangle (a whole-image rectangle shrunk by 1 px a side, else nothing is
// background): error rate = % of the rect trimap's unknown pixels mislabelled (ground truth
// 128 ignored), IoU (128 ignored), NoC@85 / NoC@90 = clicks until IoU >= 0.85 / 0.90 (20
// when not reached in 20). A click is a disc of radius 5 px at the point
// perception::ClickSimulator picks; ours adds it as a stroke (a refinement), cv::grabCut gets
// it drawn into its mask as GC_FGD / GC_BGD and runs its click refinement. cv::theRNG() (the
// seed of grabCut's k-means) is reset before every grabCut initialisation, so an image's
// result does not depend on what ran before it.
//  1. Per image: ours with the given params (defaults + --set) against cv::grabCut with 5
//     iterations, a click refined by 1 iteration GC_EVAL.
//  2. Split (the default; --no-split skips it): image names sorted, alternate: A = positions
//     0, 2, 4, ... (the tuning half), B = positions 1, 3, 5, ... (held out). Tuned on A only:
//     ours: the grid smoothness {30, 40, 50, 70} x background_band {0.05, 0.1, 0.15, 0.2} x
//       far_background_weight {0.05, 0.1, 0.2} by mean rect-only error (ties: the earlier
//       point), then refine_model_iterations {0, 1, 2} by mean NoC@90 (ties: NoC@85, then the
//       earlier). coarse_target_px is left out: it buys accuracy with time, so an accuracy-only
//       grid would take its slowest value.
//     cv::grabCut: iterCount {1, 2, 3, 5, 8, 10} by mean rect-only error, read off one run per
//       image: GC_INIT_WITH_RECT with 1 iteration, then 9 single GC_EVAL iterations (an
//       iteration depends only on the mask and the GMMs, so after k of them the mask is that
//       of a fresh call with iterCount k); then the click refinement {GC_EVAL 1 it, GC_EVAL 2
//       it, GC_EVAL_FREEZE_MODEL 1 it} by mean NoC@90 (same ties). iterCount and mode are all
//       cv::grabCut exposes: K = 5 components, gamma = 50 and lambda = 9 gamma are constants
//       in its source.
//     Then means on B (held out), on all images and on A (the tuning set, which flatters the
//     tuned rows) of: ours as given, ours tuned on A, grabCut 5 it, grabCut tuned on A.
//
// Speed: first mask (rect -> mask in a new session) and refinement (one stroke: the
// simulator's first click on ours' first mask with the given params, or, when that mask has
// no wrong pixel, a foreground click at the object's interior-most point; the same click in
// every row, radius 5 px x width / 640), each the median of the same number of runs in every
// row: --reps (5) at 640x480 (the first 640x480 image, banana2), --large-reps (3) at
// 2448x2050. Rows: ours as given (coarse-to-fine: model iterations on block means of about
// coarse_target_px graph pixels, then the final cut, which is on 2x2 block means only when
// the rectangle's graph exceeds fine_max_px = 2^20 px); ours with fine_max_px = 0 (final cut
// at full resolution); ours with coarse_target_px = 0 as well (every iteration at full
// resolution); ours as the page's server runs it (defer_fine_level: a new rectangle answers
// from the coarse level, the full-resolution level follows as its polish;
// defer_refine_model_iterations: the refinement answers after its cut with the stroke, its
// model iteration follows as a polish; each polish timed apart); cv::grabCut 5 it + 1 it GC_EVAL on
// the whole image at full resolution; and at 2448x2050 the same on the image's 2x2 block means
// (rectangle and click halved; the time includes the averaging and the 2x upsampling of the mask).
// IoU: the first mask against the truth at full resolution. The 2448x2050 image: --large DIR (or a
// PNG with labels16.png beside it) written by
//     build/backend/app/tandem snapshot --prosilica --out /tmp/seg_large
// (the default scene through paper 000's 5 MP camera, RgbdCameraParams::Prosilica5Mp:
// 2448x2050, 45 deg horizontal FOV; the color is rendered without noise. `--width 2448
// --height 2050` would keep the 58 deg Kinect-like FOV, objects then smaller). The object is
// --large-object NAME, else the largest labelled one (not the table) whose label touches no
// image border; its rectangle is the box of its label in labels16.png grown by 16 px a side
// (ground truth, fine for a benchmark's input rectangle), or --large-rect x,y,w,h; the same
// label is the truth for the click and the IoU. Without --large: banana2 linearly upscaled
// to 2448x2050, printed as an UPSCALE.
//
// Max-flow: the first full-resolution cut of each >= 640x480 image in Tandem's grid solver
// and in OpenCV's GCGraph on the same capacities (set-up and flow times, flow values, pixels
// that differ), and the grid's re-solve after every terminal link changed.
//
//   build/tests/bench/segmentation_bench [--data DIR] [--images N] [--no-grabcut]
//       [--no-accuracy] [--no-split] [--no-speed] [--no-clicks] [--no-maxflow] [--no-variants]
//       [--reps N]
//       [--large DIR|PNG] [--large-object NAME] [--large-rect x,y,w,h] [--large-reps N]
//       [--set key=value]...
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/imgproc/detail/gcgraph.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/stopwatch.h"
#include "perception/graph_cut_segmenter.h"
#include "perception/internal_graph_level.h"
#include "perception/simulated_operator.h"
#include "segmentation_param_keys.h"

namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;
namespace tp = tandem::perception;

struct Options {
  std::string data = TANDEM_SHARED_DATA_DIR "/grabcut-msrc";
  int images = 1000;
  bool grabcut = true, accuracy = true, split = true, speed = true, clicks = true;
  bool variants = true;  // the full-resolution rows of the speed table
  double click_radius_px = 5.0;
  int max_clicks = 20;
  int reps = 5, large_reps = 3;
  std::string large, large_object;
  std::optional<cv::Rect> large_rect;
  tp::SegmentationParams params;
};

void SetParam(Options* o, const std::string& kv) {
  const size_t eq = kv.find('=');
  const std::string k = kv.substr(0, eq);
  const double v = std::stod(kv.substr(eq + 1));
  if (k == "click_radius_px")
    o->click_radius_px = v;
  else if (!tandem::bench::SetSegmentationParam(&o->params, k, v))
    std::fprintf(stderr, "unknown --set key %s\n", k.c_str());
}

struct Sample {
  std::string name;
  cv::Mat bgr, gt, trimap;  // gt: 0 / 128 (ignored) / 255; trimap empty for a snapshot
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

// IoU of `pred` (non-zero = object) against `gt` (255 object, 0 background, 128 ignored).
double IoU(const cv::Mat& pred, const cv::Mat& gt) {
  size_t inter = 0, uni = 0;
  for (int v = 0; v < pred.rows; ++v) {
    for (int u = 0; u < pred.cols; ++u) {
      const uint8_t g = gt.at<uint8_t>(v, u);
      if (g == 128) continue;
      const bool p = pred.at<uint8_t>(v, u) != 0, t = g == 255;
      inter += p && t;
      uni += p || t;
    }
  }
  return uni ? static_cast<double>(inter) / static_cast<double>(uni) : 1.0;
}

// Error rate (% of the trimap's unknown pixels mislabelled, ground truth 128 ignored) and IoU.
void Score(const cv::Mat& pred, const Sample& s, double* error_pct, double* iou) {
  size_t wrong = 0, unknown = 0;
  for (int v = 0; v < pred.rows; ++v) {
    for (int u = 0; u < pred.cols; ++u) {
      const uint8_t g = s.gt.at<uint8_t>(v, u);
      if (g == 128 || s.trimap.at<uint8_t>(v, u) != 128) continue;
      ++unknown;
      wrong += (pred.at<uint8_t>(v, u) != 0) != (g == 255);
    }
  }
  *error_pct = unknown ? 100.0 * static_cast<double>(wrong) / static_cast<double>(unknown) : 0.0;
  *iou = IoU(pred, s.gt);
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

// Clicks until IoU >= 0.85 and 0.90 (max_clicks when not reached). `add` applies a click,
// stores the new prediction and returns its IoU.
template <typename AddClick>
void CountClicks(const Sample& s, cv::Mat pred, double iou, const Options& o, AddClick add,
                 MethodResult* r) {
  r->noc85 = iou >= 0.85 ? 0 : o.max_clicks;
  r->noc90 = iou >= 0.90 ? 0 : o.max_clicks;
  tp::ClickSimulator sim;
  for (int c = 1; c <= o.max_clicks && (r->noc85 == o.max_clicks || r->noc90 == o.max_clicks);
       ++c) {
    const std::optional<Click> next = NextClick(pred, s.gt, sim);
    if (!next) break;
    iou = add(*next, &pred);
    if (iou >= 0.85 && r->noc85 == o.max_clicks) r->noc85 = c;
    if (iou >= 0.90 && r->noc90 == o.max_clicks) r->noc90 = c;
  }
}

MethodResult RunOurs(const Sample& s, const tp::SegmentationParams& params, const Options& o,
                     bool clicks) {
  MethodResult r;
  const auto t0 = Clock::now();
  tp::SegmentationSession session(ToRgb(s.bgr), {}, params);
  tp::SegmentationRequest req;
  req.rect = {s.rect.x, s.rect.y, s.rect.width, s.rect.height};
  tp::SegmentationResult res = session.Segment(req);
  r.first_ms = tandem::MsSince(t0);
  const cv::Mat pred = ToMat(res.mask);
  Score(pred, s, &r.error_pct, &r.iou);
  if (!clicks) return r;
  CountClicks(
      s, pred, r.iou, o,
      [&](const Click& k, cv::Mat* p) {
        req.strokes.push_back(
            {k.foreground ? tp::StrokeLabel::kForeground : tp::StrokeLabel::kBackground,
             o.click_radius_px,
             {Eigen::Vector2d(k.at.x, k.at.y)}});
        *p = ToMat(session.Segment(req).mask);
        return IoU(*p, s.gt);
      },
      &r);
  return r;
}

// cv::grabCut's settings: iterCount of the rectangle, and how a click is refined.
struct GrabCutSettings {
  int iterations = 5;
  int refine_mode = cv::GC_EVAL;  // or cv::GC_EVAL_FREEZE_MODEL (keeps the GMMs)
  int refine_iterations = 1;

  std::string Describe() const {
    return std::to_string(iterations) + " it, click: " + std::to_string(refine_iterations) +
           " it " + (refine_mode == cv::GC_EVAL ? "GC_EVAL" : "FREEZE_MODEL");
  }
};

cv::Mat GrabCutPred(const cv::Mat& mask) {
  return ((mask == cv::GC_FGD) | (mask == cv::GC_PR_FGD));
}

// cv::grabCut's initialisation draws k-means seeds from cv::theRNG(): reset it first.
void GrabCutInit(const cv::Mat& bgr, const cv::Rect& rect, int iterations, cv::Mat* mask,
                 cv::Mat* bgd, cv::Mat* fgd) {
  cv::theRNG() = cv::RNG();
  *mask = cv::Mat(bgr.size(), CV_8UC1, cv::Scalar(cv::GC_BGD));
  cv::grabCut(bgr, *mask, rect, *bgd, *fgd, iterations, cv::GC_INIT_WITH_RECT);
}

MethodResult RunGrabCut(const Sample& s, const GrabCutSettings& g, const Options& o, bool clicks) {
  MethodResult r;
  cv::Mat mask, bgd, fgd;
  const auto t0 = Clock::now();
  GrabCutInit(s.bgr, s.rect, g.iterations, &mask, &bgd, &fgd);
  r.first_ms = tandem::MsSince(t0);
  const cv::Mat pred = GrabCutPred(mask);
  Score(pred, s, &r.error_pct, &r.iou);
  if (!clicks) return r;
  CountClicks(
      s, pred, r.iou, o,
      [&](const Click& k, cv::Mat* p) {
        cv::circle(mask, k.at, static_cast<int>(o.click_radius_px),
                   k.foreground ? cv::GC_FGD : cv::GC_BGD, -1);
        cv::grabCut(s.bgr, mask, s.rect, bgd, fgd, g.refine_iterations, g.refine_mode);
        *p = GrabCutPred(mask);
        return IoU(*p, s.gt);
      },
      &r);
  return r;
}

// Rect-only error after 1..max_iterations grabCut iterations: one initialisation with one
// iteration, then one GC_EVAL iteration at a time (see the header: equals fresh calls).
std::vector<double> GrabCutErrorByIterations(const Sample& s, int max_iterations) {
  std::vector<double> err;
  cv::Mat mask, bgd, fgd;
  GrabCutInit(s.bgr, s.rect, 1, &mask, &bgd, &fgd);
  for (int it = 1; it <= max_iterations; ++it) {
    if (it > 1) cv::grabCut(s.bgr, mask, s.rect, bgd, fgd, 1, cv::GC_EVAL);
    double e, iou;
    Score(GrabCutPred(mask), s, &e, &iou);
    err.push_back(e);
  }
  return err;
}

void AddTo(const MethodResult& r, MethodResult* sum) {
  sum->error_pct += r.error_pct;
  sum->iou += r.iou;
  sum->noc85 += r.noc85;
  sum->noc90 += r.noc90;
  sum->first_ms += r.first_ms;
}

// Means over `idx` of per-image results (NoC as a mean, so doubles).
struct Mean {
  double error_pct = 0, iou = 0, noc85 = 0, noc90 = 0, first_ms = 0;
};

Mean MeanOf(const std::vector<MethodResult>& r, const std::vector<size_t>& idx) {
  MethodResult sum;
  for (size_t i : idx) AddTo(r[i], &sum);
  const double n = std::max<double>(1.0, static_cast<double>(idx.size()));
  return {sum.error_pct / n, sum.iou / n, sum.noc85 / n, sum.noc90 / n, sum.first_ms / n};
}

void PerImageTable(const std::vector<Sample>& samples, const Options& o,
                   const std::vector<MethodResult>& ours, const std::vector<MethodResult>& gc) {
  std::printf(
      "\n## Accuracy on GrabCut (%zu images): rectangle only, then clicks (disc r=%.0f px, max "
      "%d); ours as given vs cv::grabCut 5 it (1 it GC_EVAL a click)\n",
      samples.size(), o.click_radius_px, o.max_clicks);
  std::printf("%-10s %9s | %7s %6s %5s %5s %7s | %7s %6s %5s %5s %7s\n", "image", "size", "err%",
              "IoU", "NoC85", "NoC90", "ms", "gc err%", "gc IoU", "NoC85", "NoC90", "gc ms");
  for (size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    const MethodResult& a = ours[i];
    const MethodResult& b = gc[i];
    std::printf("%-10s %4dx%-4d | %7.2f %6.3f %5d %5d %7.1f | %7.2f %6.3f %5d %5d %7.1f\n",
                s.name.c_str(), s.bgr.cols, s.bgr.rows, a.error_pct, a.iou, a.noc85, a.noc90,
                a.first_ms, b.error_pct, b.iou, b.noc85, b.noc90, b.first_ms);
  }
  std::vector<size_t> all(samples.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  const Mean a = MeanOf(ours, all), b = MeanOf(gc, all);
  std::printf("%-10s %9s | %7.2f %6.3f %5.2f %5.2f %7.1f | %7.2f %6.3f %5.2f %5.2f %7.1f\n", "MEAN",
              "", a.error_pct, a.iou, a.noc85, a.noc90, a.first_ms, b.error_pct, b.iou, b.noc85,
              b.noc90, b.first_ms);
  std::fflush(stdout);
}

// Our grid (see the header): the three parameters with the largest measured effect on the
// rect-only error (backend/perception/README.md) that do not trade time for accuracy.
constexpr double kSmoothness[] = {30, 40, 50, 70};
constexpr double kBand[] = {0.05, 0.1, 0.15, 0.2};
constexpr double kFarWeight[] = {0.05, 0.1, 0.2};
constexpr int kRefineModelIterations[] = {0, 1, 2};
constexpr int kGrabCutIterations[] = {1, 2, 3, 5, 8, 10};

std::string Describe(const tp::SegmentationParams& p) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "gamma %g, band %g, far %g, refine it %d", p.smoothness,
                p.background_band, p.far_background_weight, p.refine_model_iterations);
  return buf;
}

// Mean over `idx` of one method run on every sample of it.
template <typename Run>
Mean MeanRun(const std::vector<Sample>& samples, const std::vector<size_t>& idx, Run run) {
  std::vector<MethodResult> r(samples.size());
  for (size_t i : idx) r[i] = run(samples[i]);
  return MeanOf(r, idx);
}

tp::SegmentationParams TuneOurs(const std::vector<Sample>& samples, const std::vector<size_t>& a,
                                const Options& o) {
  std::printf("\n### Tuning ours on A: mean rect-only error %% per grid point\n");
  tp::SegmentationParams best = o.params;
  double best_err = 1e9;
  const auto t0 = Clock::now();
  for (double gamma : kSmoothness) {
    std::printf("gamma %-3g:", gamma);
    for (double band : kBand) {
      for (double far : kFarWeight) {
        tp::SegmentationParams p = o.params;
        p.smoothness = gamma;
        p.background_band = band;
        p.far_background_weight = far;
        const Mean m =
            MeanRun(samples, a, [&](const Sample& s) { return RunOurs(s, p, o, false); });
        std::printf(" b%.2g/f%.2g %.2f", band, far, m.error_pct);
        if (m.error_pct < best_err) best_err = m.error_pct, best = p;
      }
    }
    std::printf("\n");
    std::fflush(stdout);
  }
  std::printf("best: %s -> %.2f %% (%.0f s)\n", Describe(best).c_str(), best_err,
              tandem::MsSince(t0) / 1000);
  if (!o.clicks) return best;
  std::printf("refine_model_iterations by NoC@85 / NoC@90 on A:");
  double best85 = 1e9, best90 = 1e9;
  tp::SegmentationParams chosen = best;
  for (int it : kRefineModelIterations) {
    tp::SegmentationParams p = best;
    p.refine_model_iterations = it;
    const Mean m = MeanRun(samples, a, [&](const Sample& s) { return RunOurs(s, p, o, true); });
    std::printf("  %d: %.2f / %.2f", it, m.noc85, m.noc90);
    if (m.noc90 < best90 || (m.noc90 == best90 && m.noc85 < best85)) {
      best85 = m.noc85, best90 = m.noc90, chosen = p;
    }
  }
  std::printf("\nours tuned on A: %s (%.0f s in all)\n", Describe(chosen).c_str(),
              tandem::MsSince(t0) / 1000);
  std::fflush(stdout);
  return chosen;
}

GrabCutSettings TuneGrabCut(const std::vector<Sample>& samples, const std::vector<size_t>& a,
                            const Options& o) {
  const auto t0 = Clock::now();
  constexpr int kMax = kGrabCutIterations[std::size(kGrabCutIterations) - 1];
  std::vector<double> sum(kMax, 0.0);
  for (size_t i : a) {
    const std::vector<double> e = GrabCutErrorByIterations(samples[i], kMax);
    for (int k = 0; k < kMax; ++k) sum[k] += e[k];
  }
  GrabCutSettings best;
  double best_err = 1e9;
  std::printf("\n### Tuning cv::grabCut on A: mean rect-only error %% by iterCount:");
  for (int it : kGrabCutIterations) {
    const double e = sum[it - 1] / static_cast<double>(a.size());
    std::printf("  %d: %.2f", it, e);
    if (e < best_err) best_err = e, best.iterations = it;
  }
  std::printf("\n");
  if (!o.clicks) return best;
  std::printf("click refinement by NoC@85 / NoC@90 on A:");
  const GrabCutSettings kRefine[] = {{best.iterations, cv::GC_EVAL, 1},
                                     {best.iterations, cv::GC_EVAL, 2},
                                     {best.iterations, cv::GC_EVAL_FREEZE_MODEL, 1}};
  double best85 = 1e9, best90 = 1e9;
  GrabCutSettings chosen = best;
  for (const GrabCutSettings& g : kRefine) {
    const Mean m = MeanRun(samples, a, [&](const Sample& s) { return RunGrabCut(s, g, o, true); });
    std::printf("  %d it %s: %.2f / %.2f", g.refine_iterations,
                g.refine_mode == cv::GC_EVAL ? "GC_EVAL" : "FREEZE_MODEL", m.noc85, m.noc90);
    std::fflush(stdout);
    if (m.noc90 < best90 || (m.noc90 == best90 && m.noc85 < best85)) {
      best85 = m.noc85, best90 = m.noc90, chosen = g;
    }
  }
  std::printf("\ncv::grabCut tuned on A: %s (%.0f s)\n", chosen.Describe().c_str(),
              tandem::MsSince(t0) / 1000);
  std::fflush(stdout);
  return chosen;
}

void AccuracyTables(const std::vector<Sample>& samples, const Options& o) {
  std::vector<MethodResult> ours(samples.size()), gc(samples.size());
  for (size_t i = 0; i < samples.size(); ++i) {
    ours[i] = RunOurs(samples[i], o.params, o, o.clicks);
    if (o.grabcut) gc[i] = RunGrabCut(samples[i], GrabCutSettings{}, o, o.clicks);
  }
  PerImageTable(samples, o, ours, gc);
  if (!o.split) return;

  // Names sorted, alternate: A (tuning) at even positions, B (held out) at odd ones.
  std::vector<size_t> order(samples.size()), a, b, all;
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](size_t x, size_t y) { return samples[x].name < samples[y].name; });
  for (size_t k = 0; k < order.size(); ++k) (k % 2 == 0 ? a : b).push_back(order[k]);
  all = order;
  std::printf("\n## Tune / report split (names sorted, alternate)\nA, tuning (%zu):", a.size());
  for (size_t i : a) std::printf(" %s", samples[i].name.c_str());
  std::printf("\nB, held out (%zu):", b.size());
  for (size_t i : b) std::printf(" %s", samples[i].name.c_str());
  std::printf("\n");

  const tp::SegmentationParams tuned = TuneOurs(samples, a, o);
  std::vector<MethodResult> ours_tuned(samples.size()), gc_tuned(samples.size());
  for (size_t i = 0; i < samples.size(); ++i)
    ours_tuned[i] = RunOurs(samples[i], tuned, o, o.clicks);
  GrabCutSettings gc_settings;
  if (o.grabcut) {
    gc_settings = TuneGrabCut(samples, a, o);
    for (size_t i = 0; i < samples.size(); ++i)
      gc_tuned[i] = RunGrabCut(samples[i], gc_settings, o, o.clicks);
  }

  struct Row {
    std::string method, settings;
    const std::vector<MethodResult>* r;
  };
  std::vector<Row> rows = {{"ours, as given", Describe(o.params), &ours},
                           {"ours, tuned on A", Describe(tuned), &ours_tuned}};
  if (o.grabcut) {
    rows.push_back({"cv::grabCut, default", GrabCutSettings{}.Describe(), &gc});
    rows.push_back({"cv::grabCut, tuned on A", gc_settings.Describe(), &gc_tuned});
  }
  std::printf(
      "\n## Accuracy by set: B = held out (the fair figure), all = the %zu images, A = the "
      "tuning set (flatters the tuned rows)%s\n",
      samples.size(), o.clicks ? "" : "; NoC not measured (--no-clicks)");
  std::printf("%-9s %-24s %-42s | %7s %6s %6s %6s %8s\n", "set", "method", "settings", "err%",
              "IoU", "NoC85", "NoC90", "first ms");
  const std::pair<const char*, const std::vector<size_t>*> sets[] = {
      {"B (held)", &b}, {"all", &all}, {"A (tune)", &a}};
  for (const auto& [name, idx] : sets) {
    for (const Row& row : rows) {
      const Mean m = MeanOf(*row.r, *idx);
      std::printf("%-9s %-24s %-42s | %7.2f %6.3f %6.2f %6.2f %8.1f\n", name, row.method.c_str(),
                  row.settings.c_str(), m.error_pct, m.iou, m.noc85, m.noc90, m.first_ms);
    }
  }
  std::fflush(stdout);
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// 2x2 block means (a partial block at an odd edge averages the pixels it has), as the
// segmenter's final level does for a graph above fine_max_px.
cv::Mat BlockMean2(const cv::Mat& bgr) {
  cv::Mat out((bgr.rows + 1) / 2, (bgr.cols + 1) / 2, CV_8UC3);
  for (int y = 0; y < out.rows; ++y) {
    for (int x = 0; x < out.cols; ++x) {
      int sum[3] = {0, 0, 0}, n = 0;
      for (int v = 2 * y; v < std::min(2 * y + 2, bgr.rows); ++v) {
        for (int u = 2 * x; u < std::min(2 * x + 2, bgr.cols); ++u, ++n) {
          const cv::Vec3b& p = bgr.at<cv::Vec3b>(v, u);
          for (int c = 0; c < 3; ++c) sum[c] += p[c];
        }
      }
      for (int c = 0; c < 3; ++c)
        out.at<cv::Vec3b>(y, x)[c] = static_cast<uint8_t>((sum[c] + n / 2) / n);
    }
  }
  return out;
}

cv::Mat Upsample2(const cv::Mat& half, cv::Size size) {
  cv::Mat out(size, CV_8UC1);
  for (int v = 0; v < size.height; ++v)
    for (int u = 0; u < size.width; ++u) out.at<uint8_t>(v, u) = half.at<uint8_t>(v / 2, u / 2);
  return out;
}

struct Timing {
  std::vector<double> first, refine;
  std::vector<double> polish;        // a deferred refinement's polish (empty when none ran)
  std::vector<double> first_polish;  // a deferred first mask's full-resolution level
  double iou = 0;
  std::string note;
};

void PrintTiming(const char* size, const std::string& row, const Timing& t, double ours_first,
                 double ours_refine) {
  const double f = Median(t.first), r = Median(t.refine);
  // The minimum too: on a shared machine it is the steadier figure for comparing builds.
  const double f_min = *std::min_element(t.first.begin(), t.first.end());
  const double r_min = *std::min_element(t.refine.begin(), t.refine.end());
  std::printf("%-9s %-44s | %9.1f %9.1f | %6.1fx %6.1fx | %5.3f | %zu | min %.1f / %.1f; %s\n",
              size, row.c_str(), f, r, f / ours_first, r / ours_refine, t.iou, t.first.size(),
              f_min, r_min, t.note.c_str());
  std::fflush(stdout);
}

tp::Stroke ToStroke(const Click& k, double radius_px) {
  return {k.foreground ? tp::StrokeLabel::kForeground : tp::StrokeLabel::kBackground,
          radius_px,
          {Eigen::Vector2d(k.at.x, k.at.y)}};
}

Timing TimeOurs(const Sample& s, const tp::SegmentationParams& p, const Click& click,
                double radius_px, int reps) {
  const tandem::ImageRgb8 rgb = ToRgb(s.bgr);
  tp::SegmentationRequest req;
  req.rect = {s.rect.x, s.rect.y, s.rect.width, s.rect.height};
  tp::SegmentationRequest with_stroke = req;
  with_stroke.strokes.push_back(ToStroke(click, radius_px));
  Timing t;
  for (int r = 0; r < reps; ++r) {
    auto t0 = Clock::now();
    tp::SegmentationSession session(rgb, {}, p);
    const tp::SegmentationResult first = session.Segment(req);
    t.first.push_back(tandem::MsSince(t0));
    // defer_fine_level: the full-resolution level follows as the first mask's polish.
    t0 = Clock::now();
    if (session.Polish()) t.first_polish.push_back(tandem::MsSince(t0));
    t0 = Clock::now();
    const tp::SegmentationResult refined = session.Segment(with_stroke);
    t.refine.push_back(tandem::MsSince(t0));
    t0 = Clock::now();
    if (session.Polish()) t.polish.push_back(tandem::MsSince(t0));
    if (r > 0) continue;
    t.iou = IoU(ToMat(first.mask), s.gt);
    const tp::SegmentationStats& st = first.stats;
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "graph %dx%d, %d it, prep %.0f model %.0f flow %.0f; refine prep %.1f model "
                  "%.1f flow %.1f",
                  st.graph_width, st.graph_height, st.iterations, st.prepare_ms, st.model_ms,
                  st.flow_ms, refined.stats.prepare_ms, refined.stats.model_ms,
                  refined.stats.flow_ms);
    t.note = buf;
  }
  return t;
}

// cv::grabCut 5 it then one click refined by 1 it GC_EVAL, on the image (block 1) or on its
// 2x2 block means (block 2: rectangle and click mapped down, the mask mapped back up).
Timing TimeGrabCut(const Sample& s, const Click& click, double radius_px, int block, int reps) {
  Timing t;
  cv::Rect rect = s.rect;
  if (block == 2) {
    const int x0 = s.rect.x / 2, y0 = s.rect.y / 2, x1 = (s.rect.x + s.rect.width - 1) / 2,
              y1 = (s.rect.y + s.rect.height - 1) / 2;
    rect = cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
  }
  for (int r = 0; r < reps; ++r) {
    cv::Mat mask, bgd, fgd;
    auto t0 = Clock::now();
    const cv::Mat img = block == 2 ? BlockMean2(s.bgr) : s.bgr;
    GrabCutInit(img, rect, 5, &mask, &bgd, &fgd);
    cv::Mat pred = block == 2 ? Upsample2(GrabCutPred(mask), s.bgr.size()) : GrabCutPred(mask);
    t.first.push_back(tandem::MsSince(t0));
    if (r == 0) t.iou = IoU(pred, s.gt);
    t0 = Clock::now();
    cv::circle(mask, click.at / block, static_cast<int>(radius_px / block),
               click.foreground ? cv::GC_FGD : cv::GC_BGD, -1);
    cv::grabCut(img, mask, rect, bgd, fgd, 1, cv::GC_EVAL);
    pred = block == 2 ? Upsample2(GrabCutPred(mask), s.bgr.size()) : GrabCutPred(mask);
    t.refine.push_back(tandem::MsSince(t0));
  }
  if (block == 2) {
    t.note = "on 2x2 block means, " + std::to_string((s.bgr.cols + 1) / 2) + "x" +
             std::to_string((s.bgr.rows + 1) / 2) + ", mask upsampled 2x";
  } else {
    t.note = "whole image, " + std::to_string(s.bgr.cols) + "x" + std::to_string(s.bgr.rows);
  }
  return t;
}

// The 2448x2050 input: a `tandem snapshot` folder (or its color.png), see the header.
Sample LoadLarge(const Options& o) {
  const fs::path arg = o.large;
  const fs::path dir = fs::is_directory(arg) ? arg : arg.parent_path();
  const fs::path color = fs::is_directory(arg) ? dir / "color.png" : arg;
  Sample s;
  s.bgr = cv::imread(color.string(), cv::IMREAD_COLOR);
  if (s.bgr.empty()) throw std::runtime_error("--large: cannot read " + color.string());
  const cv::Mat labels = cv::imread((dir / "labels16.png").string(), cv::IMREAD_UNCHANGED);
  if (labels.empty() || labels.type() != CV_16UC1 || labels.size() != s.bgr.size()) {
    throw std::runtime_error("--large: needs " + (dir / "labels16.png").string() +
                             " (16-bit labels of the color's size, as `tandem snapshot` writes)");
  }
  std::vector<std::string> names;
  if (std::ifstream in(dir / "snapshot.json"); in) {
    names = nlohmann::json::parse(in).value("label_names", std::vector<std::string>{});
  }
  auto name_of = [&](int id) {
    return id < static_cast<int>(names.size()) ? names[id] : "label " + std::to_string(id);
  };
  // Per label: pixel count, box, and whether it touches the image border.
  struct Box {
    int px = 0, x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
  };
  std::vector<Box> boxes(65536);
  for (int v = 0; v < labels.rows; ++v) {
    for (int u = 0; u < labels.cols; ++u) {
      Box& b = boxes[labels.at<uint16_t>(v, u)];
      ++b.px;
      b.x0 = std::min(b.x0, u), b.y0 = std::min(b.y0, v);
      b.x1 = std::max(b.x1, u), b.y1 = std::max(b.y1, v);
    }
  }
  int id = -1;
  for (int k = 1; k < static_cast<int>(boxes.size()); ++k) {
    const Box& b = boxes[k];
    if (b.px == 0) continue;
    if (!o.large_object.empty()) {
      if (name_of(k) == o.large_object) id = k;
      continue;
    }
    const bool border =
        b.x0 == 0 || b.y0 == 0 || b.x1 == labels.cols - 1 || b.y1 == labels.rows - 1;
    if (name_of(k) != "table" && !border && (id < 0 || b.px > boxes[id].px)) id = k;
  }
  if (id < 0) {
    throw std::runtime_error(
        "--large: no object " +
        (o.large_object.empty() ? std::string("off the image border") : "named " + o.large_object) +
        " in " + (dir / "labels16.png").string());
  }
  s.name = name_of(id);
  s.gt = cv::Mat(labels.size(), CV_8UC1);
  for (int v = 0; v < labels.rows; ++v)
    for (int u = 0; u < labels.cols; ++u)
      s.gt.at<uint8_t>(v, u) = labels.at<uint16_t>(v, u) == id ? 255 : 0;
  constexpr int kMarginPx = 16;
  const Box& b = boxes[id];
  const int x0 = std::max(0, b.x0 - kMarginPx), y0 = std::max(0, b.y0 - kMarginPx);
  const int x1 = std::min(s.bgr.cols - 1, b.x1 + kMarginPx);
  const int y1 = std::min(s.bgr.rows - 1, b.y1 + kMarginPx);
  s.rect = o.large_rect.value_or(cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1));
  std::printf(
      "2448x2050 input: %s (%dx%d), object '%s' (label %d, %d px), rectangle %d,%d %dx%d %s\n",
      color.string().c_str(), s.bgr.cols, s.bgr.rows, s.name.c_str(), id, b.px, s.rect.x, s.rect.y,
      s.rect.width, s.rect.height,
      o.large_rect ? "(--large-rect)" : "(label box + 16 px: ground truth)");
  return s;
}

// The old stand-in: a 640x480 sample linearly upscaled (no detail a 5 MP camera would add).
Sample Upscale(const Sample& base) {
  Sample s = base;
  cv::resize(base.bgr, s.bgr, cv::Size(2448, 2050), 0, 0, cv::INTER_LINEAR);
  cv::resize(base.gt, s.gt, s.bgr.size(), 0, 0, cv::INTER_NEAREST);
  const double sx = 2448.0 / base.bgr.cols, sy = 2050.0 / base.bgr.rows;
  s.rect =
      cv::Rect(static_cast<int>(base.rect.x * sx), static_cast<int>(base.rect.y * sy),
               static_cast<int>(base.rect.width * sx), static_cast<int>(base.rect.height * sy));
  std::printf(
      "\n*** 2448x2050 = UPSCALE: %s linearly upscaled from %dx%d (no --large given). For a native "
      "frame: build/backend/app/tandem snapshot --prosilica --out DIR, then --large DIR ***\n",
      base.name.c_str(), base.bgr.cols, base.bgr.rows);
  return s;
}

// Every row of one image size, the same click and the same number of runs each.
void SpeedRows(const char* size, const Sample& s, int reps, const Options& o) {
  const double radius_px = o.click_radius_px * s.bgr.cols / 640.0;
  // The click: the simulator's first correction of ours' first mask; when that mask has no
  // wrong pixel, a foreground click at the object's interior-most point (the correction of
  // an empty mask), which still makes the refinement do its work.
  std::optional<Click> click;
  const char* click_from = "the first correction of ours' first mask";
  {
    tp::SegmentationSession session(ToRgb(s.bgr), {}, o.params);
    tp::SegmentationRequest req;
    req.rect = {s.rect.x, s.rect.y, s.rect.width, s.rect.height};
    tp::ClickSimulator sim;
    click = NextClick(ToMat(session.Segment(req).mask), s.gt, sim);
    if (!click) {
      click = NextClick(cv::Mat::zeros(s.bgr.size(), CV_8UC1), s.gt, sim);
      click_from = "ours' first mask is exact: the object's interior-most point";
    }
  }
  std::printf(
      "%-9s %s: rectangle %d,%d %dx%d; click %s at %d,%d r=%.0f px (%s); median of %d each\n", size,
      s.name.c_str(), s.rect.x, s.rect.y, s.rect.width, s.rect.height,
      click->foreground ? "fg" : "bg", click->at.x, click->at.y, radius_px, click_from, reps);
  tp::SegmentationParams full_final = o.params, full_all = o.params;
  full_final.fine_max_px = 0;
  full_all.fine_max_px = 0;
  full_all.coarse_target_px = 0;
  const Timing ours = TimeOurs(s, o.params, *click, radius_px, reps);
  const double f = Median(ours.first), r = Median(ours.refine);
  PrintTiming(size, "ours as given (coarse-to-fine)", ours, f, r);
  // The page's server answers a refinement after its cut with the stroke and polishes it with
  // the model iteration while the operator looks (defer_refine_model_iterations).
  // A new rectangle likewise answers from the coarse level, the full-resolution level its
  // polish (defer_fine_level); IoU is then the coarse answer's.
  tp::SegmentationParams deferred = o.params;
  deferred.defer_refine_model_iterations = true;
  deferred.defer_fine_level = true;
  Timing page = TimeOurs(s, deferred, *click, radius_px, reps);
  if (!page.first_polish.empty()) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "; first's polish %.1f ms", Median(page.first_polish));
    page.note += buf;
  }
  if (!page.polish.empty()) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "; refine's polish %.1f ms", Median(page.polish));
    page.note += buf;
  }
  PrintTiming(size, "ours, the page's: answer, then polish", page, f, r);
  if (o.variants) {
    PrintTiming(size, "ours, final cut at full res (fine_max_px 0)",
                TimeOurs(s, full_final, *click, radius_px, reps), f, r);
    PrintTiming(size, "ours, every iteration at full res",
                TimeOurs(s, full_all, *click, radius_px, reps), f, r);
  }
  if (!o.grabcut) return;
  const Timing gc = TimeGrabCut(s, *click, radius_px, 1, reps);
  PrintTiming(size, "cv::grabCut 5 it + 1 it, full res", gc, f, r);
  std::printf("%-9s cv::grabCut full res over the page's answers: first %.1fx, refine %.1fx\n",
              size, Median(gc.first) / Median(page.first), Median(gc.refine) / Median(page.refine));
  if (s.bgr.cols * s.bgr.rows > 640 * 480) {
    PrintTiming(size, "cv::grabCut 5 it + 1 it, 2x2 block means",
                TimeGrabCut(s, *click, radius_px, 2, reps), f, r);
  }
}

void SpeedTable(const std::vector<Sample>& samples, const Options& o) {
  std::printf(
      "\n## Speed, ms (median of N runs, the same N in every row of a size): first = rect -> mask "
      "in a new session, refine = one stroke; x = ratio to ours as given; IoU of the first "
      "mask\n");
  std::printf("%-9s %-44s | %9s %9s | %7s %7s | %5s | %s | %s\n", "size", "method", "first",
              "refine", "x first", "x refine", "IoU", "N", "notes");
  const Sample* base = nullptr;
  for (const Sample& s : samples) {
    if (s.bgr.cols == 640 && s.bgr.rows == 480) {
      base = &s;
      break;
    }
  }
  if (base) SpeedRows("640x480", *base, o.reps, o);
  if (!o.large.empty()) {
    SpeedRows("2448x2050", LoadLarge(o), o.large_reps, o);
  } else if (base) {
    SpeedRows("2448x2050", Upscale(*base), o.large_reps, o);
    std::printf("*** the 2448x2050 rows above are on an UPSCALED image ***\n");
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
    ti::BuildBoundaryTerms(o.params.smoothness, o.params.depth_led_boundary, &level);
    ti::InitModels(o.params, {}, &level, &models);
    ti::ComputeRegional(models, o.params, &level);
    t0 = Clock::now();
    ti::BuildBoundaryTerms(o.params.smoothness, o.params.depth_led_boundary, &level);
    for (size_t i = 0; i < level.size(); ++i) ti::SetTerminal(static_cast<int>(i), &level);
    const double grid_set = tandem::MsSince(t0);
    t0 = Clock::now();
    level.graph.Solve({});
    const double grid_flow = tandem::MsSince(t0);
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
    const double gc_build = tandem::MsSince(t0);
    t0 = Clock::now();
    const double gc_value = gc.maxFlow();
    const double gc_flow = tandem::MsSince(t0);
    size_t diff = 0;
    for (size_t i = 0; i < level.size(); ++i)
      diff += gc.inSourceSegment(static_cast<int>(i)) != (grid_label[i] != 0);
    // Dynamic: relearn the models, change every terminal link, push only the new flow.
    for (size_t i = 0; i < level.size(); ++i) level.fg[i] = grid_label[i];
    ti::LearnModels(o.params, {}, level, &models);
    ti::ComputeRegional(models, o.params, &level);
    for (size_t i = 0; i < level.size(); ++i) ti::SetTerminal(static_cast<int>(i), &level);
    t0 = Clock::now();
    level.graph.Solve({});
    const double grid_dyn = tandem::MsSince(t0);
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
  // Ours runs on one thread; so does OpenCV (cv::grabCut's k-means would use a pool).
  cv::setNumThreads(1);
  Options o;
  bool maxflow = true;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      const bool has_value = i + 1 < argc;
      if (a == "--data" && has_value)
        o.data = argv[++i];
      else if (a == "--images" && has_value)
        o.images = std::stoi(argv[++i]);
      else if (a == "--no-grabcut")
        o.grabcut = false;
      else if (a == "--no-accuracy")
        o.accuracy = false;
      else if (a == "--no-split")
        o.split = false;
      else if (a == "--split")
        o.split = true;
      else if (a == "--no-speed")
        o.speed = false;
      else if (a == "--no-clicks")
        o.clicks = false;
      else if (a == "--no-variants")
        o.variants = false;
      else if (a == "--no-maxflow")
        maxflow = false;
      else if (a == "--reps" && has_value)
        o.reps = std::max(1, std::stoi(argv[++i]));
      else if (a == "--large" && has_value)
        o.large = argv[++i];
      else if (a == "--large-object" && has_value)
        o.large_object = argv[++i];
      else if (a == "--large-reps" && has_value)
        o.large_reps = std::max(1, std::stoi(argv[++i]));
      else if (a == "--large-rect" && has_value) {
        int x, y, w, h;
        if (std::sscanf(argv[++i], "%d,%d,%d,%d", &x, &y, &w, &h) != 4 || w <= 0 || h <= 0) {
          std::fprintf(stderr, "--large-rect wants x,y,w,h\n");
          return 2;
        }
        o.large_rect = cv::Rect(x, y, w, h);
      } else if (a == "--set" && has_value)
        SetParam(&o, argv[++i]);
      else {
        std::fprintf(stderr, "unknown argument %s\n", a.c_str());
        return 2;
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bad argument value: %s\n", e.what());
    return 2;
  }
  try {
    const std::vector<Sample> samples = LoadSamples(o);
    std::printf("# segmentation_bench: %zu GrabCut images from %s\n", samples.size(),
                o.data.c_str());
    if (maxflow) MaxFlowTable(samples, o);
    if (o.speed) SpeedTable(samples, o);
    if (o.accuracy) AccuracyTables(samples, o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "segmentation_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
