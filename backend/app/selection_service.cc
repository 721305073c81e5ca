#include "app/selection_service.h"

#include <chrono>
#include <future>
#include <limits>
#include <utility>

#include "common/log.h"
#include "common/stopwatch.h"
#include "perception/graph_cut_segmenter.h"

namespace tandem::app {
namespace {

using Clock = std::chrono::steady_clock;
using perception::SegmentationMode;
using perception::SegmentationStatus;
using perception::Stroke;

int64_t NowUnixMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

bool HasValidDepth(const DepthImage& depth) {
  for (float d : depth.vector()) {
    if (d > 0) return true;
  }
  return false;
}

void RequireDepthFor(SegmentationMode mode, bool has_depth, const std::string& snapshot_id) {
  if (mode == SegmentationMode::kColor || has_depth) return;
  throw ServiceError(ErrorKind::kBadInput, "mode",
                     std::string("mode: \"") + ModeName(mode) + "\" needs depth, and snapshot '" +
                         snapshot_id + "' has no valid depth; use \"color\"");
}

// Area and bounding box of the nonzero pixels.
void Measure(const Image<uint8_t>& mask, int64_t* area,
             std::optional<perception::PixelRect>* bbox) {
  int x0 = mask.width(), y0 = mask.height(), x1 = -1, y1 = -1;
  *area = 0;
  for (int v = 0; v < mask.height(); ++v) {
    const uint8_t* row = mask.data() + static_cast<size_t>(v) * mask.width();
    for (int u = 0; u < mask.width(); ++u) {
      if (!row[u]) continue;
      ++*area;
      x0 = std::min(x0, u);
      x1 = std::max(x1, u);
      y0 = std::min(y0, v);
      y1 = std::max(y1, v);
    }
  }
  if (*area > 0) *bbox = perception::PixelRect{x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

// Polishes and fits yield to the answers (and, on the same machine, to the browser).
constexpr int kBackgroundNice = 10;

// Calls a listener if there is one; what it throws is logged, never passed to the worker.
template <typename Listener, typename Event>
void Tell(const Listener& listener, const Event& event, const std::string& id, const char* what) {
  if (!listener) return;
  try {
    listener(event);
  } catch (const std::exception& e) {
    TANDEM_LOG(kWarning, "selection " << id << ": " << what << " listener failed: " << e.what());
  }
}

void CheckParams(const SelectionServiceParams& p) {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("SelectionServiceParams." + what);
  };
  require(p.max_history >= 1, "max_history must be >= 1");
  require(p.max_selections >= 1, "max_selections must be >= 1");
  require(p.worker_threads >= 1 && p.worker_threads <= 64, "worker_threads must be in [1, 64]");
  require(p.fit_threads >= 1 && p.fit_threads <= 64, "fit_threads must be in [1, 64]");
  require(p.limits.max_strokes >= 0, "limits.max_strokes must be >= 0");
  require(p.limits.max_points_per_stroke >= 1, "limits.max_points_per_stroke must be >= 1");
  require(p.limits.max_radius_px >= 0, "limits.max_radius_px must be >= 0");
  perception::ValidateParams(p.segmentation);
}

}  // namespace

// What one segmentation of one document produced; kept in the history for undo/redo.
struct SelectionService::Computed {
  SegmentationStatus status = SegmentationStatus::kOk;
  std::shared_ptr<const Image<uint8_t>> mask;
  int64_t area_px = 0;
  std::optional<perception::PixelRect> bbox;
  std::shared_ptr<const Outline> outline;
  perception::SegmentationStats stats;
  SelectionTiming timing;
  bool polish_pending = false;  // the session's model iterations follow (StartPolish)
  bool polished = false;        // the answer after them
};

// One state of the document; `computed`, `fit_done` and `fit` are guarded by Selection::mu.
struct SelectionService::Entry {
  Entry(SegmentationMode mode_in, std::vector<Stroke> strokes_in)
      : mode(mode_in), strokes(std::move(strokes_in)) {}

  SegmentationMode mode = SegmentationMode::kColor;
  std::vector<Stroke> strokes;
  std::shared_ptr<const Computed> computed;
  bool fit_done = false;            // an uncancelled fit finished (its result may be nullopt)
  std::optional<SelectionFit> fit;  // when fit_done
};

struct SelectionService::Selection {
  Selection(std::string id_in, std::shared_ptr<const Snapshot> snap,
            const perception::PixelRect& rect_in, perception::SegmentationSession session_in)
      : id(std::move(id_in)),
        snapshot(std::move(snap)),
        rect(rect_in),
        has_depth(HasValidDepth(snapshot->depth_m)),
        session(std::move(session_in)) {}

  const std::string id;
  const std::shared_ptr<const Snapshot> snapshot;
  const perception::PixelRect rect;
  const bool has_depth;
  uint64_t last_used = 0;  // guarded by the service's mu_

  std::mutex mu;  // guards the members below, up to session_mu
  std::vector<std::shared_ptr<Entry>> history;
  size_t cursor = 0;
  int revision = 0;
  CancelToken running;
  std::optional<SelectionResult> latest;

  std::mutex session_mu;  // one segmentation at a time
  perception::SegmentationSession session;

  int width() const { return snapshot->color.width(); }
  int height() const { return snapshot->color.height(); }
  const Entry& current() const { return *history[cursor]; }
};

SelectionService::SelectionService(SnapshotLookup lookup, SelectionServiceParams params,
                                   FitHook fit, FitListener on_fit, PolishListener on_polish)
    : lookup_(std::move(lookup)),
      params_((CheckParams(params), std::move(params))),
      fit_(std::move(fit)),
      on_fit_(std::move(on_fit)),
      on_polish_(std::move(on_polish)),
      id_prefix_("sel-" + std::to_string(NowUnixMs()) + "-"),
      worker_(params_.worker_threads),
      polish_worker_(1, kBackgroundNice),
      fit_worker_(params_.fit_threads, kBackgroundNice) {
  if (!params_.record_dir.empty())
    recorder_ = std::make_unique<SelectionRecorder>(params_.record_dir);
}

SelectionService::~SelectionService() {
  // Queued fits would otherwise each run to the end before the workers join.
  std::lock_guard<std::mutex> lock(mu_);
  for (auto& [id, sel] : selections_) {
    std::lock_guard<std::mutex> sel_lock(sel->mu);
    sel->running.Cancel();
  }
}

std::shared_ptr<SelectionService::Selection> SelectionService::Find(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  const auto it = selections_.find(id);
  if (it == selections_.end()) {
    throw ServiceError(ErrorKind::kNotFound, "id",
                       "id: no selection '" + id + "' (unknown, or forgotten after " +
                           std::to_string(params_.max_selections) + " newer ones)");
  }
  it->second->last_used = ++clock_;
  return it->second;
}

void SelectionService::Keep(const std::shared_ptr<Selection>& selection) {
  std::lock_guard<std::mutex> lock(mu_);
  while (selections_.size() >= static_cast<size_t>(params_.max_selections)) {
    auto oldest = selections_.begin();
    for (auto it = selections_.begin(); it != selections_.end(); ++it) {
      if (it->second->last_used < oldest->second->last_used) oldest = it;
    }
    {
      std::lock_guard<std::mutex> sel_lock(oldest->second->mu);
      oldest->second->running.Cancel();
    }
    selections_.erase(oldest);
  }
  selection->last_used = ++clock_;
  selections_.emplace(selection->id, selection);
}

SelectionResult SelectionService::Start(const std::string& snapshot_id,
                                        const perception::PixelRect& rect,
                                        std::optional<SegmentationMode> requested_mode,
                                        std::vector<Stroke> strokes) {
  const auto t0 = Clock::now();
  auto snap = lookup_(snapshot_id);
  if (!snap) {
    throw ServiceError(ErrorKind::kNotFound, "id", "id: no snapshot '" + snapshot_id + "'");
  }
  const int w = snap->color.width(), h = snap->color.height();
  ValidateRect(rect, w, h);
  if (strokes.size() > static_cast<size_t>(params_.limits.max_strokes)) {
    throw ServiceError(ErrorKind::kTooLarge, "strokes",
                       "strokes: " + std::to_string(strokes.size()) +
                           " strokes exceed the limit of " +
                           std::to_string(params_.limits.max_strokes));
  }
  for (size_t i = 0; i < strokes.size(); ++i) {
    ValidateStroke(strokes[i], "strokes[" + std::to_string(i) + "].", w, h);
  }
  const bool has_depth = HasValidDepth(snap->depth_m);
  const SegmentationMode mode =
      requested_mode.value_or(has_depth ? SegmentationMode::kColorRange : SegmentationMode::kColor);
  RequireDepthFor(mode, has_depth, snapshot_id);
  perception::SegmentationParams seg = params_.segmentation;
  if (params_.polish_after_answer) {
    seg.defer_refine_model_iterations = true;
    seg.defer_fine_level = true;
  }
  perception::SegmentationSession session(snap->color, has_depth ? snap->depth_m : DepthImage{},
                                          seg);
  std::string id;
  {
    std::lock_guard<std::mutex> lock(mu_);
    char buf[16];
    std::snprintf(buf, sizeof buf, "%04llu", static_cast<unsigned long long>(++counter_));
    id = id_prefix_ + buf;
  }
  auto sel = std::make_shared<Selection>(id, std::move(snap), rect, std::move(session));
  SelectionResult result = Run(sel, "start", t0, [&](Selection& s) {
    s.history.push_back(std::make_shared<Entry>(Entry{mode, std::move(strokes)}));
  });
  if (result.status == SegmentationStatus::kNoBackground) {
    throw ServiceError(ErrorKind::kInfeasible, "rect",
                       "rect: covers the whole " + std::to_string(w) + "x" + std::to_string(h) +
                           " image and no stroke marks background, so nothing is known to be "
                           "background; leave a margin or add a \"bg\" stroke",
                       "no_background");
  }
  Keep(sel);
  return result;
}

SelectionResult SelectionService::Apply(const std::string& selection_id, const char* operation,
                                        const Mutation& mutate) {
  const auto t0 = Clock::now();
  return Run(Find(selection_id), operation, t0, mutate);
}

// Changes the document and bumps the revision under one lock (so operations apply in call
// order), cancels the older segmentation, then answers from the history or segments anew.
SelectionResult SelectionService::Run(const std::shared_ptr<Selection>& sel, const char* operation,
                                      Clock::time_point t0, const Mutation& mutate) {
  std::shared_ptr<Entry> entry;
  std::shared_ptr<const Computed> computed;
  CancelToken token = CancelToken::Make();
  int revision = 0;
  {
    std::lock_guard<std::mutex> lock(sel->mu);
    mutate(*sel);
    revision = ++sel->revision;
    sel->running.Cancel();
    sel->running = token;
    entry = sel->history[sel->cursor];
    computed = entry->computed;
  }
  const bool from_history = computed != nullptr;
  double queue_ms = 0;
  if (!from_history) computed = Compute(sel, entry, revision, token, &queue_ms);
  SelectionResult result;
  {
    std::lock_guard<std::mutex> lock(sel->mu);
    if (sel->revision != revision) {
      throw ServiceError(ErrorKind::kConflict, "",
                         "selection " + sel->id + ": revision " + std::to_string(revision) +
                             " was superseded by revision " + std::to_string(sel->revision),
                         "superseded");
    }
    result = Answer(*sel, *computed, operation);
    result.revision = revision;
    result.from_history = from_history;
    if (from_history) {
      const double fit_ms = result.timing.fit_ms;
      result.timing = SelectionTiming{};
      result.timing.fit_ms = fit_ms;
    }
    result.timing.queue_ms = queue_ms;
    result.timing.total_ms = MsSince(t0);
    result.polishing = computed->polish_pending && !from_history;
    sel->latest = result;
  }
  Record(result);
  if (result.polishing) {
    StartPolish(sel, entry, revision, std::move(token));
  } else if (result.fit && result.fit->status == "pending") {
    StartFit(sel, entry, std::move(computed), revision, std::move(token));
  }
  return result;
}

// Segments `entry` on the worker and waits. The job skips work that is already stale: a newer
// revision means this answer would be superseded anyway.
std::shared_ptr<const SelectionService::Computed> SelectionService::Compute(
    const std::shared_ptr<Selection>& sel, const std::shared_ptr<Entry>& entry, int revision,
    const CancelToken& cancel, double* queue_ms) {
  auto promise = std::make_shared<std::promise<std::shared_ptr<const Computed>>>();
  auto future = promise->get_future();
  const auto posted = Clock::now();
  const auto superseded = [sel, revision] {
    return ServiceError(ErrorKind::kConflict, "",
                        "selection " + sel->id + ": revision " + std::to_string(revision) +
                            " was superseded by a newer request",
                        "superseded");
  };
  worker_.Post([sel, entry, revision, cancel, promise, posted, queue_ms, superseded] {
    try {
      std::lock_guard<std::mutex> session_lock(sel->session_mu);
      *queue_ms = MsSince(posted);
      perception::SegmentationRequest request;
      {
        std::lock_guard<std::mutex> lock(sel->mu);
        if (sel->revision != revision) throw superseded();
        request = {sel->rect, entry->strokes, entry->mode};
      }
      perception::SegmentationResult segmented = sel->session.Segment(request, cancel);
      if (segmented.status == SegmentationStatus::kCancelled) throw superseded();
      auto computed = Finish(std::move(segmented));
      computed->polish_pending = sel->session.polish_pending();
      if (cancel.cancelled()) throw superseded();
      {
        std::lock_guard<std::mutex> lock(sel->mu);
        entry->computed = computed;
      }
      promise->set_value(std::move(computed));
    } catch (...) {
      promise->set_exception(std::current_exception());
    }
  });
  return future.get();
}

std::shared_ptr<SelectionService::Computed> SelectionService::Finish(
    perception::SegmentationResult segmented) {
  auto c = std::make_shared<Computed>();
  c->status = segmented.status;
  c->stats = segmented.stats;
  c->timing.segment_ms = segmented.stats.total_ms;
  auto t0 = Clock::now();
  auto mask = std::make_shared<Image<uint8_t>>(std::move(segmented.mask));
  Measure(*mask, &c->area_px, &c->bbox);
  c->outline = std::make_shared<Outline>(TraceOutline(*mask));
  c->mask = std::move(mask);
  c->timing.outline_ms = MsSince(t0);
  return c;
}

// Queues the polish of `entry` (answered at `revision` with `polishing`) on the worker: the
// session's deferred model iterations. Their answer replaces the entry's and the latest one
// only while `cancel` has not fired (checked under Selection::mu, as for the fit), then the
// fit starts on the polished mask. Cancelled before it runs, the session keeps it pending and
// runs it before the next cut.
void SelectionService::StartPolish(const std::shared_ptr<Selection>& sel,
                                   const std::shared_ptr<Entry>& entry, int revision,
                                   CancelToken cancel) {
  polish_worker_.Post([this, sel, entry, revision, cancel = std::move(cancel)] {
    std::shared_ptr<Computed> computed;
    {
      std::lock_guard<std::mutex> session_lock(sel->session_mu);
      if (cancel.cancelled()) return;
      std::optional<perception::SegmentationResult> polished = sel->session.Polish(cancel);
      if (!polished || polished->status == SegmentationStatus::kCancelled) return;
      computed = Finish(std::move(*polished));
    }
    computed->polished = true;
    SelectionResult result;
    {
      std::lock_guard<std::mutex> lock(sel->mu);
      if (cancel.cancelled() || sel->revision != revision) return;
      entry->computed = computed;
      const std::string operation = sel->latest ? sel->latest->operation : "stroke";
      result = Answer(*sel, *computed, operation.c_str());
      result.revision = revision;
      sel->latest = result;
    }
    Record(result, "polish");
    Tell(on_polish_, result, sel->id, "polish");
    if (result.fit && result.fit->status == "pending") {
      StartFit(sel, entry, std::move(computed), revision, cancel);
    }
  });
}

// Queues the fit of `entry` (answered at `revision` with fit "pending"). It stores its result
// only while `cancel` has not fired: checked under Selection::mu, where every newer operation
// fires it, so an uncancelled result is still the selection's latest revision.
void SelectionService::StartFit(const std::shared_ptr<Selection>& sel,
                                const std::shared_ptr<Entry>& entry,
                                std::shared_ptr<const Computed> computed, int revision,
                                CancelToken cancel) {
  fit_worker_.Post(
      [this, sel, entry, computed = std::move(computed), revision, cancel = std::move(cancel)] {
        if (cancel.cancelled()) return;
        std::optional<SelectionFit> fit = RunFit(*sel, *computed, cancel);
        SelectionFitEvent event{sel->id, sel->snapshot->id, revision, fit};
        {
          std::lock_guard<std::mutex> lock(sel->mu);
          if (cancel.cancelled()) return;
          entry->fit_done = true;
          entry->fit = fit;
          if (sel->latest && sel->latest->revision == revision) {
            sel->latest->fit = fit;
            sel->latest->timing.fit_ms = fit ? fit->fit_ms : 0;
          }
        }
        Tell(on_fit_, event, sel->id, "fit");
      });
}

// Calls the hook; an exception becomes status "error". Runs on the fit pool.
std::optional<SelectionFit> SelectionService::RunFit(const Selection& sel, const Computed& c,
                                                     const CancelToken& cancel) const {
  const auto t0 = Clock::now();
  std::optional<SelectionFit> fit;
  try {
    fit = fit_(*sel.snapshot, *c.mask, cancel);
  } catch (const std::exception& e) {
    TANDEM_LOG(kWarning, "selection " << sel.id << ": fit failed: " << e.what());
    fit = SelectionFit{};
    fit->status = "error";
    fit->message = e.what();
  }
  if (fit) fit->fit_ms = MsSince(t0);
  return fit;
}

SelectionResult SelectionService::Answer(const Selection& sel, const Computed& c,
                                         const char* operation) const {
  SelectionResult r;
  r.id = sel.id;
  r.snapshot_id = sel.snapshot->id;
  r.operation = operation;
  r.rect = sel.rect;
  r.mode = sel.current().mode;
  r.strokes = sel.current().strokes;
  r.can_undo = sel.cursor > 0;
  r.can_redo = sel.cursor + 1 < sel.history.size();
  r.status = c.status;
  r.mask = c.mask;
  r.area_px = c.area_px;
  r.bbox = c.bbox;
  r.outline = c.outline;
  r.stats = c.stats;
  r.timing = c.timing;
  r.polished = c.polished;
  const Entry& e = sel.current();
  if (!fit_ || c.status != SegmentationStatus::kOk) {
    r.fit = std::nullopt;
  } else if (e.fit_done) {
    r.fit = e.fit;
    r.timing.fit_ms = e.fit ? e.fit->fit_ms : 0;
  } else {
    r.fit = SelectionFit{};
    r.fit->status = "pending";
  }
  return r;
}

void SelectionService::Record(const SelectionResult& r, const char* operation) {
  if (!recorder_) return;
  SelectionRecord rec;
  rec.selection_id = r.id;
  rec.snapshot_id = r.snapshot_id;
  rec.revision = r.revision;
  rec.operation = operation != nullptr ? operation : r.operation;
  rec.time_unix_ms = NowUnixMs();
  rec.rect_json = RectJson(r.rect).dump();
  rec.strokes_json = StrokesJson(r.strokes).dump();
  rec.mode = ModeName(r.mode);
  rec.status = StatusName(r.status);
  rec.area_px = r.area_px;
  rec.timings_json = TimingJson(r.timing, r.stats).dump();
  recorder_->Record(rec);
}

std::vector<SelectionRecord> SelectionService::Records(const std::string& selection_id) {
  return recorder_ ? recorder_->List(selection_id) : std::vector<SelectionRecord>{};
}

// --- Operations ----------------------------------------------------------------------------

namespace {

template <typename EntryT>
void Push(std::vector<std::shared_ptr<EntryT>>* history, size_t* cursor, EntryT entry,
          int max_history) {
  history->resize(*cursor + 1);
  history->push_back(std::make_shared<EntryT>(std::move(entry)));
  *cursor = history->size() - 1;
  while (history->size() > static_cast<size_t>(max_history)) {
    history->erase(history->begin());
    --*cursor;
  }
}

}  // namespace

SelectionResult SelectionService::AddStroke(const std::string& id, Stroke stroke) {
  return Apply(id, "stroke", [&](Selection& s) {
    ValidateStroke(stroke, "", s.width(), s.height());
    if (stroke.points_px.size() > static_cast<size_t>(params_.limits.max_points_per_stroke)) {
      throw ServiceError(ErrorKind::kTooLarge, "points",
                         "points: " + std::to_string(stroke.points_px.size()) +
                             " points exceed the limit of " +
                             std::to_string(params_.limits.max_points_per_stroke));
    }
    Entry next{s.current().mode, s.current().strokes};
    if (next.strokes.size() >= static_cast<size_t>(params_.limits.max_strokes)) {
      throw ServiceError(ErrorKind::kTooLarge, "strokes",
                         "strokes: the selection has " + std::to_string(next.strokes.size()) +
                             " strokes, the limit is " +
                             std::to_string(params_.limits.max_strokes) +
                             "; clear or undo some first");
    }
    next.strokes.push_back(std::move(stroke));
    Push(&s.history, &s.cursor, std::move(next), params_.max_history);
  });
}

SelectionResult SelectionService::Undo(const std::string& id) {
  return Apply(id, "undo", [&](Selection& s) {
    if (s.cursor == 0) {
      throw ServiceError(ErrorKind::kConflict, "", "selection " + s.id + ": nothing to undo",
                         "nothing_to_undo");
    }
    --s.cursor;
  });
}

SelectionResult SelectionService::Redo(const std::string& id) {
  return Apply(id, "redo", [&](Selection& s) {
    if (s.cursor + 1 >= s.history.size()) {
      throw ServiceError(ErrorKind::kConflict, "", "selection " + s.id + ": nothing to redo",
                         "nothing_to_redo");
    }
    ++s.cursor;
  });
}

SelectionResult SelectionService::ClearStrokes(const std::string& id) {
  return Apply(id, "clear", [&](Selection& s) {
    Push(&s.history, &s.cursor, Entry{s.current().mode, {}}, params_.max_history);
  });
}

SelectionResult SelectionService::SetMode(const std::string& id, SegmentationMode mode) {
  return Apply(id, "mode", [&](Selection& s) {
    RequireDepthFor(mode, s.has_depth, s.snapshot->id);
    Push(&s.history, &s.cursor, Entry{mode, s.current().strokes}, params_.max_history);
  });
}

SelectionResult SelectionService::Get(const std::string& id) {
  const auto sel = Find(id);
  std::lock_guard<std::mutex> lock(sel->mu);
  TANDEM_DEMAND(sel->latest.has_value());
  return *sel->latest;
}

}  // namespace tandem::app
