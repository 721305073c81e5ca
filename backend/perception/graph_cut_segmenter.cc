#include "perception/graph_cut_segmenter.h"

#include <chrono>
#include <cmath>
#include <optional>

#include "common/stopwatch.h"
#include "perception/internal_graph_level.h"
#include "perception/internal_validate.h"

namespace tandem::perception {

using internal::GraphLevel;

namespace {

using Clock = std::chrono::steady_clock;

bool SameRect(const PixelRect& a, const PixelRect& b) {
  return a.x == b.x && a.y == b.y && a.width == b.width && a.height == b.height;
}

bool AnyBackgroundStroke(const SegmentationRequest& request) {
  for (const Stroke& s : request.strokes) {
    if (s.label == StrokeLabel::kBackground) return true;
  }
  return false;
}

// Block size that brings `area` pixels down to about `target_px` graph pixels (1 if 0).
int ScaleFor(double area, int target_px) {
  return target_px > 0 ? std::max(1, static_cast<int>(std::ceil(std::sqrt(area / target_px)))) : 1;
}

enum class Outcome { kOk, kCancelled, kEmpty };

// What the first of a run of GrabCut iterations does before its cut: nothing (the models fit
// the labels), learn (the component assignments are current), or assign and learn.
enum class FirstStep { kCut, kLearn, kAssignAndLearn };

}  // namespace

struct SegmentationSession::State {
  ImageRgb8 color;
  DepthImage depth;
  SegmentationParams params;
  internal::DepthRange range;
  // The support under the current rectangle (range modes), fitted when the rectangle changes.
  internal::SupportPlane plane;
  internal::CrossingMap crossing;
  // `fine` holds the complete solution of `last` (labels, models, residual graph).
  bool valid = false;
  SegmentationRequest last;
  internal::GraphRegion region;
  GraphLevel coarse, fine;
  internal::Models models;
  // The strokes rasterised into fine.hard (also after a cancelled refinement).
  std::vector<Stroke> painted;
  // A refinement answered before its model iterations (defer_refine_model_iterations), or a
  // first mask before its full-resolution level (defer_fine_level: fine_pending; that level
  // is `last`'s, at fine_scale and fine_boundary_scale).
  bool polish_pending = false;
  bool fine_pending = false;
  double fine_boundary_scale = 1.0;
  int fine_scale = 1;
  PixelRect coarse_graph;  // the coarse level's graph rectangle (full-resolution pixels)
  Image<uint8_t> mask;
  SegmentationStats* stats = nullptr;

  SegmentationResult Segment(const SegmentationRequest& request, const CancelToken& cancel);
  std::optional<SegmentationResult> Polish(const CancelToken& cancel);
  // The model iterations a refinement left (polish_pending), on `fine`.
  Outcome RunPolish(const CancelToken& cancel) {
    if (fine_pending) {
      const Outcome o = FineLevel(last, fine_boundary_scale, cancel);
      if (o != Outcome::kCancelled) polish_pending = fine_pending = false;
      if (o != Outcome::kOk) valid = false;
      return o;
    }
    polish_pending = false;
    return Iterate(&fine, params.refine_model_iterations, FirstStep::kLearn, cancel);
  }
  // The full-resolution level of a first mask, from the coarse level's labels and models.
  Outcome FineLevel(const SegmentationRequest& request, double boundary_scale,
                    const CancelToken& cancel) {
    PrepareLevel(request, region, fine_scale, boundary_scale, &fine);
    UpsampleLabels(coarse, &fine);
    return Iterate(&fine, params.fine_iterations, FirstStep::kAssignAndLearn, cancel);
  }
  // The level the answer comes from: the coarse one while the fine one is pending.
  const GraphLevel& answering() const { return fine_pending ? coarse : fine; }
  // The answer's mask, energy and status after an uncancelled outcome `o`.
  void Answer(Outcome o, SegmentationResult* result);
  // boundary_scale multiplies gamma of eq. (1): 1, or less on a retry after an empty mask.
  Outcome Initialise(const SegmentationRequest& request, double boundary_scale,
                     const CancelToken& cancel);
  void FitDepthCues(const SegmentationRequest& request);
  Outcome Refine(const SegmentationRequest& request, const CancelToken& cancel);
  void PrepareLevel(const SegmentationRequest& request, const internal::GraphRegion& region,
                    int scale, double boundary_scale, GraphLevel* level);
  Outcome Iterate(GraphLevel* level, int iterations, FirstStep first, const CancelToken& cancel);
  Outcome Cut(GraphLevel* level, const CancelToken& cancel, size_t* changed);
  void UpsampleLabels(const GraphLevel& from, GraphLevel* to) const;
  void WriteMask();
  // A rectangle over the whole frame (and no background stroke) is taken in from the frame's
  // border by params.frame_border_fraction of its shorter side: that band is the background.
  SegmentationRequest WithFrameBorder(const SegmentationRequest& request) const {
    const PixelRect& r = request.rect;
    const bool whole = r.x == 0 && r.y == 0 && r.width == color.width() &&
                       r.height == color.height() && !AnyBackgroundStroke(request);
    const int b = static_cast<int>(
        std::lround(params.frame_border_fraction * std::min(color.width(), color.height())));
    if (!whole || b < 1 || 2 * b >= std::min(color.width(), color.height())) return request;
    SegmentationRequest inset = request;
    inset.rect = {b, b, color.width() - 2 * b, color.height() - 2 * b};
    return inset;
  }
  bool AnyForeground() const {
    for (uint8_t f : answering().fg) {
      if (f) return true;
    }
    return false;
  }
};

void SegmentationSession::State::PrepareLevel(const SegmentationRequest& request,
                                              const internal::GraphRegion& level_region, int scale,
                                              double boundary_scale, GraphLevel* level) {
  const auto t0 = Clock::now();
  internal::BuildLevel(color, depth, level_region, request, scale, level);
  internal::SampleOutside(color, depth, level_region.graph, params, level);
  internal::ComputeDepthCues(plane, crossing, params, level);
  internal::ClearSeedBias(level, nullptr);
  internal::AddSeedBias(request.strokes, 0, params, level, nullptr);
  internal::BuildBoundaryTerms(
      boundary_scale * (level->use_range ? params.range_smoothness : params.smoothness),
      params.depth_led_boundary, level);
  stats->prepare_ms += MsSince(t0);
}

Outcome SegmentationSession::State::Cut(GraphLevel* level, const CancelToken& cancel,
                                        size_t* changed) {
  auto t0 = Clock::now();
  internal::SetTerminals(level);
  stats->model_ms += MsSince(t0);
  t0 = Clock::now();
  const bool done = level->graph.Solve(cancel);
  stats->flow_ms += MsSince(t0);
  if (!done) return Outcome::kCancelled;
  *changed = 0;
  for (int y = 0; y < level->height; ++y) {
    for (int x = 0; x < level->width; ++x) {
      uint8_t& fg = level->fg[static_cast<size_t>(y) * level->width + x];
      const uint8_t now = level->graph.IsSource(x, y) ? 1 : 0;
      *changed += now != fg;
      fg = now;
    }
  }
  stats->flow = level->graph.flow();
  return Outcome::kOk;
}

// GrabCut iterations: learn the models from the labels, recompute the regional terms, cut.
Outcome SegmentationSession::State::Iterate(GraphLevel* level, int iterations, FirstStep first,
                                            const CancelToken& cancel) {
  for (int it = 0; it < iterations; ++it) {
    if (cancel.cancelled()) return Outcome::kCancelled;
    const auto t0 = Clock::now();
    if (it == 0 && first == FirstStep::kAssignAndLearn)
      internal::ComputeRegional(models, params, level);
    if ((it > 0 || first != FirstStep::kCut) &&
        !internal::LearnModels(params, range, *level, &models)) {
      return Outcome::kEmpty;
    }
    internal::ComputeRegional(models, params, level);
    stats->model_ms += MsSince(t0);
    size_t changed = 0;
    const Outcome o = Cut(level, cancel, &changed);
    if (o != Outcome::kOk) return o;
    ++stats->iterations;
    if (changed <= params.convergence_fraction * static_cast<double>(level->size())) break;
  }
  return Outcome::kOk;
}

void SegmentationSession::State::UpsampleLabels(const GraphLevel& from, GraphLevel* to) const {
  for (int y = 0; y < to->height; ++y) {
    const int v = to->y0 + y * to->scale + to->scale / 2;
    const int cy = std::min(from.height - 1, std::max(0, (v - from.y0) / from.scale));
    for (int x = 0; x < to->width; ++x) {
      const size_t i = static_cast<size_t>(y) * to->width + x;
      if (to->hard[i] != internal::kSoft) continue;
      const int u = to->x0 + x * to->scale + to->scale / 2;
      const int cx = std::min(from.width - 1, std::max(0, (u - from.x0) / from.scale));
      to->fg[i] = from.fg[static_cast<size_t>(cy) * from.width + cx];
    }
  }
}

// The support plane and the surfaces above it, for a new rectangle or mode (range modes).
void SegmentationSession::State::FitDepthCues(const SegmentationRequest& request) {
  const auto t0 = Clock::now();
  plane = request.mode != SegmentationMode::kColor && params.support_weight > 0.0
              ? internal::FitSupportPlane(depth, request.rect)
              : internal::SupportPlane{};
  crossing = params.crossing_weight > 0.0
                 ? internal::FindCrossingSurfaces(depth, plane, request.rect, params)
                 : internal::CrossingMap{};
  stats->prepare_ms += MsSince(t0);
}

Outcome SegmentationSession::State::Initialise(const SegmentationRequest& request,
                                               double boundary_scale, const CancelToken& cancel) {
  valid = false;
  const PixelRect u = internal::ComputeRegion(color, request, 1).unknown;
  const double area = static_cast<double>(u.width) * u.height;
  fine_pending = false;
  fine_scale = ScaleFor(area, params.fine_max_px);
  const int scale = std::max(fine_scale, ScaleFor(area, params.coarse_target_px));
  region = internal::ComputeRegion(color, request, fine_scale);
  painted = request.strokes;
  GraphLevel* first = scale > fine_scale ? &coarse : &fine;
  const internal::GraphRegion first_region =
      scale > fine_scale ? internal::ComputeRegion(color, request, scale) : region;
  coarse_graph = first_region.graph;
  // Color + range starts from range's first labels (params.color_range_starts_with_range).
  const bool rf =
      params.color_range_starts_with_range && request.mode == SegmentationMode::kColorRange;
  SegmentationRequest first_request = request;
  if (rf) first_request.mode = SegmentationMode::kRange;
  PrepareLevel(first_request, first_region, scale, boundary_scale, first);
  if (plane.valid) internal::StartWithoutSupport(first);
  const auto t0 = Clock::now();
  internal::InitModels(params, range, first, &models);
  stats->model_ms += MsSince(t0);
  Outcome o = models.fg_color.empty() ? Outcome::kEmpty
                                      : Iterate(first, params.iterations, FirstStep::kCut, cancel);
  if (rf && o == Outcome::kOk && first == &fine) {
    // No coarse level: the same one again in color + range (only its boundary terms differ).
    const auto t1 = Clock::now();
    fine.mode = request.mode;
    internal::BuildBoundaryTerms(boundary_scale * params.range_smoothness,
                                 params.depth_led_boundary, &fine);
    stats->prepare_ms += MsSince(t1);
    o = Iterate(&fine, params.fine_iterations, FirstStep::kAssignAndLearn, cancel);
  }
  if (o != Outcome::kOk || first == &fine) {
    valid = o == Outcome::kOk;
    return o;
  }
  if (params.defer_fine_level) {
    fine_pending = polish_pending = valid = true;  // `last` becomes `request` when answered
    fine_boundary_scale = boundary_scale;
    return o;
  }
  o = FineLevel(request, boundary_scale, cancel);
  if (o == Outcome::kOk) valid = true;
  return o;
}

Outcome SegmentationSession::State::Refine(const SegmentationRequest& request,
                                           const CancelToken& cancel) {
  stats->refined = true;
  auto t0 = Clock::now();
  const size_t before = painted.size();
  std::optional<std::vector<int>> added =
      internal::PaintAddedStrokes(painted, request.strokes, &fine);
  std::vector<int> changed =
      added ? std::move(*added) : internal::RasterizeHard(region, request.strokes, &fine);
  painted = request.strokes;
  // The strokes' geodesic reach (seed_radius_px): only the appended strokes' when the others
  // stay, otherwise all of them again.
  if (!added) internal::ClearSeedBias(&fine, &changed);
  internal::AddSeedBias(request.strokes, added ? before : 0, params, &fine, &changed);
  stats->prepare_ms += MsSince(t0);
  t0 = Clock::now();
  for (int i : changed) internal::SetTerminal(i, &fine);
  stats->model_ms += MsSince(t0);
  t0 = Clock::now();
  if (!fine.graph.Solve(cancel)) return Outcome::kCancelled;
  stats->flow_ms += MsSince(t0);
  for (int y = 0; y < fine.height; ++y) {
    for (int x = 0; x < fine.width; ++x) {
      fine.fg[static_cast<size_t>(y) * fine.width + x] = fine.graph.IsSource(x, y) ? 1 : 0;
    }
  }
  stats->flow = fine.graph.flow();
  if (params.refine_model_iterations == 0) return Outcome::kOk;
  // The component assignments of the last ComputeRegional are those of the current models.
  polish_pending = true;
  if (params.defer_refine_model_iterations) return Outcome::kOk;
  return RunPolish(cancel);
}

void SegmentationSession::State::WriteMask() {
  mask.Resize(color.width(), color.height(), 1, 0);
  const GraphLevel& level = answering();
  const PixelRect& graph = fine_pending ? coarse_graph : region.graph;
  const int s = level.scale;
  const int u_end = std::min(color.width(), graph.x + graph.width);
  const int v_end = std::min(color.height(), graph.y + graph.height);
  for (int y = 0; y < level.height; ++y) {
    for (int x = 0; x < level.width; ++x) {
      if (!level.fg[static_cast<size_t>(y) * level.width + x]) continue;
      const int u0 = level.x0 + x * s, v0 = level.y0 + y * s;
      for (int v = v0; v < std::min(v0 + s, v_end); ++v) {
        for (int u = u0; u < std::min(u0 + s, u_end); ++u) mask.at(u, v) = 255;
      }
    }
  }
}

SegmentationResult SegmentationSession::State::Segment(const SegmentationRequest& asked,
                                                       const CancelToken& cancel) {
  const auto t0 = Clock::now();
  internal::ValidateRequest(asked, color.width(), color.height(), !depth.empty());
  SegmentationResult result;
  stats = &result.stats;
  const SegmentationRequest request = WithFrameBorder(asked);
  const internal::GraphRegion new_region = internal::ComputeRegion(color, request, 1);
  const PixelRect& u = new_region.unknown;
  if (u.width == color.width() && u.height == color.height() && !AnyBackgroundStroke(request)) {
    result.status = SegmentationStatus::kNoBackground;
    result.mask.Resize(color.width(), color.height(), 1, 0);
    return result;
  }
  const bool refine = valid && request.mode == last.mode && SameRect(request.rect, last.rect) &&
                      SameRect(new_region.unknown, region.unknown);
  Outcome o = Outcome::kOk;
  if (refine) {
    // The previous refinement's model iterations first, as if it had run them itself.
    if (polish_pending) o = RunPolish(cancel);
    if (o == Outcome::kOk) o = Refine(request, cancel);
  } else {
    polish_pending = fine_pending = false;
    FitDepthCues(request);
    // The operator boxed something: an empty first mask (the boundary term outweighing a small
    // object's regional evidence, GrabCut's shrinking bias) is retried with a weaker boundary.
    o = Initialise(request, 1.0, cancel);
    for (double scale : params.empty_retry_boundary_scales) {
      if (o == Outcome::kCancelled || (o != Outcome::kEmpty && AnyForeground())) break;
      o = Initialise(request, scale, cancel);
    }
  }
  if (o == Outcome::kCancelled) {
    result.status = SegmentationStatus::kCancelled;
    result.mask = mask.empty() ? Image<uint8_t>(color.width(), color.height(), 1, 0) : mask;
    result.stats.total_ms = MsSince(t0);
    return result;
  }
  last = request;
  Answer(o, &result);
  result.stats.total_ms = MsSince(t0);
  stats = nullptr;
  return result;
}

void SegmentationSession::State::Answer(Outcome o, SegmentationResult* result) {
  WriteMask();
  result->mask = mask;
  const GraphLevel& level = answering();
  result->stats.energy = internal::Energy(level);
  result->stats.graph_width = level.width;
  result->stats.graph_height = level.height;
  result->status = (o == Outcome::kEmpty || !AnyForeground()) ? SegmentationStatus::kEmpty
                                                              : SegmentationStatus::kOk;
}

std::optional<SegmentationResult> SegmentationSession::State::Polish(const CancelToken& cancel) {
  if (!polish_pending || !valid) return std::nullopt;
  const auto t0 = Clock::now();
  SegmentationResult result;
  stats = &result.stats;
  result.stats.refined = !fine_pending;  // a first mask's full-resolution level is no refinement
  const Outcome o = RunPolish(cancel);
  if (o == Outcome::kCancelled) {
    result.status = SegmentationStatus::kCancelled;
    result.mask = mask;
  } else {
    Answer(o, &result);
  }
  result.stats.total_ms = MsSince(t0);
  stats = nullptr;
  return result;
}

SegmentationSession::SegmentationSession(ImageRgb8 color, DepthImage depth_m,
                                         SegmentationParams params)
    : state_(std::make_unique<State>()) {
  internal::ValidateImages(color, depth_m);
  ValidateParams(params);
  state_->color = std::move(color);
  state_->depth = std::move(depth_m);
  state_->params = params;
  state_->range = internal::FindDepthRange(state_->depth);
}

SegmentationSession::~SegmentationSession() = default;
SegmentationSession::SegmentationSession(SegmentationSession&&) noexcept = default;
SegmentationSession& SegmentationSession::operator=(SegmentationSession&&) noexcept = default;

SegmentationResult SegmentationSession::Segment(const SegmentationRequest& request,
                                                const CancelToken& cancel) {
  return state_->Segment(request, cancel);
}

std::optional<SegmentationResult> SegmentationSession::Polish(const CancelToken& cancel) {
  return state_->Polish(cancel);
}

bool SegmentationSession::polish_pending() const { return state_->polish_pending && state_->valid; }

const ImageRgb8& SegmentationSession::color() const { return state_->color; }
const DepthImage& SegmentationSession::depth_m() const { return state_->depth; }
const SegmentationParams& SegmentationSession::params() const { return state_->params; }

SegmentationResult SegmentImage(const ImageRgb8& color, const DepthImage& depth_m,
                                const SegmentationRequest& request,
                                const SegmentationParams& params, const CancelToken& cancel) {
  SegmentationSession session(color, depth_m, params);
  return session.Segment(request, cancel);
}

}  // namespace tandem::perception
