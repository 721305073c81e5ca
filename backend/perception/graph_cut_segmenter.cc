#include "perception/graph_cut_segmenter.h"

#include <chrono>
#include <cmath>

#include "perception/internal_graph_level.h"
#include "perception/internal_validate.h"

namespace tandem::perception {

using internal::GraphLevel;

namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

bool SameRect(const PixelRect& a, const PixelRect& b) {
  return a.x == b.x && a.y == b.y && a.width == b.width && a.height == b.height;
}

bool AnyBackgroundStroke(const SegmentationRequest& request) {
  for (const Stroke& s : request.strokes) {
    if (s.label == StrokeLabel::kBackground) return true;
  }
  return false;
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
  // `fine` holds the complete solution of `last` (labels, models, residual graph).
  bool valid = false;
  SegmentationRequest last;
  internal::GraphRegion region;
  GraphLevel coarse, fine;
  internal::Models models;
  Image<uint8_t> mask;
  SegmentationStats* stats = nullptr;

  SegmentationResult Segment(const SegmentationRequest& request, const CancelToken& cancel);
  Outcome Initialise(const SegmentationRequest& request, const CancelToken& cancel);
  Outcome Refine(const SegmentationRequest& request, const CancelToken& cancel);
  void PrepareLevel(const SegmentationRequest& request, const internal::GraphRegion& region,
                    int scale, GraphLevel* level);
  Outcome Iterate(GraphLevel* level, int iterations, FirstStep first, const CancelToken& cancel);
  Outcome Cut(GraphLevel* level, const CancelToken& cancel, size_t* changed);
  void UpsampleLabels(const GraphLevel& from, GraphLevel* to) const;
  void WriteMask();
};

void SegmentationSession::State::PrepareLevel(const SegmentationRequest& request,
                                              const internal::GraphRegion& level_region, int scale,
                                              GraphLevel* level) {
  const auto t0 = Clock::now();
  internal::BuildLevel(color, depth, level_region, request, scale, level);
  internal::SampleOutside(color, depth, level_region.graph, params.max_background_samples, level);
  internal::BuildBoundaryTerms(params.smoothness, level);
  stats->prepare_ms += MsSince(t0);
}

Outcome SegmentationSession::State::Cut(GraphLevel* level, const CancelToken& cancel,
                                        size_t* changed) {
  auto t0 = Clock::now();
  for (size_t i = 0; i < level->size(); ++i) internal::SetTerminal(static_cast<int>(i), level);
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
      internal::ComputeRegional(models, params.color_mixture_cost, level);
    if ((it > 0 || first != FirstStep::kCut) &&
        !internal::LearnModels(params, range, *level, &models)) {
      return Outcome::kEmpty;
    }
    internal::ComputeRegional(models, params.color_mixture_cost, level);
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
    const int cy = std::min(from.height - 1, std::max(0, (to->y0 + y - from.y0) / from.scale));
    for (int x = 0; x < to->width; ++x) {
      const size_t i = static_cast<size_t>(y) * to->width + x;
      if (to->hard[i] != internal::kSoft) continue;
      const int cx = std::min(from.width - 1, std::max(0, (to->x0 + x - from.x0) / from.scale));
      to->fg[i] = from.fg[static_cast<size_t>(cy) * from.width + cx];
    }
  }
}

Outcome SegmentationSession::State::Initialise(const SegmentationRequest& request,
                                               const CancelToken& cancel) {
  valid = false;
  region = internal::ComputeRegion(color, request, 1);
  const double area = static_cast<double>(region.unknown.width) * region.unknown.height;
  const int scale =
      params.coarse_target_px > 0
          ? std::max(1, static_cast<int>(std::ceil(std::sqrt(area / params.coarse_target_px))))
          : 1;
  FirstStep fine_first = FirstStep::kCut;
  int fine_iterations = params.iterations;
  if (scale > 1) {
    PrepareLevel(request, internal::ComputeRegion(color, request, scale), scale, &coarse);
    const auto t0 = Clock::now();
    internal::InitModels(params, range, &coarse, &models);
    stats->model_ms += MsSince(t0);
    const Outcome o = Iterate(&coarse, params.iterations, FirstStep::kCut, cancel);
    if (o != Outcome::kOk) return o;
    fine_first = FirstStep::kAssignAndLearn;
    fine_iterations = params.fine_iterations;
  }
  PrepareLevel(request, region, 1, &fine);
  if (scale > 1) {
    UpsampleLabels(coarse, &fine);
  } else {
    const auto t0 = Clock::now();
    internal::InitModels(params, range, &fine, &models);
    stats->model_ms += MsSince(t0);
  }
  if (models.fg_color.empty()) return Outcome::kEmpty;
  const Outcome o = Iterate(&fine, fine_iterations, fine_first, cancel);
  if (o == Outcome::kOk) valid = true;
  return o;
}

Outcome SegmentationSession::State::Refine(const SegmentationRequest& request,
                                           const CancelToken& cancel) {
  stats->refined = true;
  auto t0 = Clock::now();
  const std::vector<int> changed_hard = internal::RasterizeHard(region, request.strokes, &fine);
  stats->prepare_ms += MsSince(t0);
  t0 = Clock::now();
  for (int i : changed_hard) internal::SetTerminal(i, &fine);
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
  return Iterate(&fine, params.refine_model_iterations, FirstStep::kLearn, cancel);
}

void SegmentationSession::State::WriteMask() {
  mask.Resize(color.width(), color.height(), 1, 0);
  for (int y = 0; y < fine.height; ++y) {
    for (int x = 0; x < fine.width; ++x) {
      if (fine.fg[static_cast<size_t>(y) * fine.width + x]) mask.at(fine.x0 + x, fine.y0 + y) = 255;
    }
  }
}

SegmentationResult SegmentationSession::State::Segment(const SegmentationRequest& request,
                                                       const CancelToken& cancel) {
  const auto t0 = Clock::now();
  internal::ValidateRequest(request, color.width(), color.height(), !depth.empty());
  SegmentationResult result;
  stats = &result.stats;
  const internal::GraphRegion new_region = internal::ComputeRegion(color, request, 1);
  const PixelRect& u = new_region.unknown;
  if (u.width == color.width() && u.height == color.height() && !AnyBackgroundStroke(request)) {
    result.status = SegmentationStatus::kNoBackground;
    result.mask.Resize(color.width(), color.height(), 1, 0);
    return result;
  }
  const bool refine = valid && request.mode == last.mode && SameRect(request.rect, last.rect) &&
                      SameRect(new_region.unknown, region.unknown);
  const Outcome o = refine ? Refine(request, cancel) : Initialise(request, cancel);
  if (o == Outcome::kCancelled) {
    result.status = SegmentationStatus::kCancelled;
    result.mask = mask.empty() ? Image<uint8_t>(color.width(), color.height(), 1, 0) : mask;
    result.stats.total_ms = MsSince(t0);
    return result;
  }
  last = request;
  WriteMask();
  result.mask = mask;
  result.stats.energy = internal::Energy(fine);
  result.stats.graph_width = fine.width;
  result.stats.graph_height = fine.height;
  bool any = false;
  for (uint8_t f : fine.fg) any = any || f;
  result.status =
      (o == Outcome::kEmpty || !any) ? SegmentationStatus::kEmpty : SegmentationStatus::kOk;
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
