#pragma once
/**
 * @file Interactive object selection sessions (paper 000, sections IV-V; issue 3, item 3):
 * one per rectangle on a snapshot, refined by strokes, with undo/redo, segmenting on a small
 * worker pool so that HTTP threads never wait on each other's graph cuts.
 */

#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "app/selection_fit.h"
#include "app/selection_outline.h"
#include "app/selection_record.h"
#include "app/selection_wire.h"
#include "app/selection_worker.h"
#include "common/snapshot.h"
#include "perception/segmentation_params.h"
#include "perception/segmentation_types.h"

namespace tandem::app {

/** Parameters of SelectionService. */
struct SelectionServiceParams {
  SelectionLimits limits;
  /** Undo steps kept per selection; older ones are forgotten. >= 1. */
  int max_history = 100;
  /** Selections kept; creating one more forgets the least recently used. >= 1. */
  int max_selections = 32;
  /** Segmentation worker threads (selections segment in parallel, each one at a time). */
  int worker_threads = 2;
  /**
   * Model-fit threads, apart from the segmentation workers so that a fit (0.3-1 s) never
   * queues a stroke's segmentation; one leaves the other cores to segmentation. [1, 64].
   */
  int fit_threads = 1;
  perception::SegmentationParams segmentation;
  /**
   * A refinement answers after its cut with the new stroke, and its model iterations follow
   * on the worker as a polish (perception::SegmentationSession::Polish): a second answer of
   * the same revision, then the fit. A new rectangle likewise answers from its coarse level
   * and polishes at full resolution. false = each answer waits for them (as
   * segmentation.defer_refine_model_iterations and defer_fine_level say).
   */
  bool polish_after_answer = true;
  /** Record each answer in <data_dir>/tandem.sqlite's `selections` table; empty = don't. */
  std::filesystem::path record_dir;
};

/** One answer: the selection's state after an operation, and its segmentation. */
struct SelectionResult {
  std::string id;  ///< "sel-..."
  std::string snapshot_id;
  int revision = 0;       ///< 1 after start, +1 per operation (undo and redo included)
  std::string operation;  ///< "start", "stroke", "undo", "redo", "clear", "mode"
  perception::PixelRect rect;
  perception::SegmentationMode mode = perception::SegmentationMode::kColor;
  std::vector<perception::Stroke> strokes;  ///< the strokes in effect, oldest first
  bool can_undo = false, can_redo = false;
  perception::SegmentationStatus status = perception::SegmentationStatus::kOk;
  /** The snapshot's size, 255 = object. Shared with the selection's undo history. */
  std::shared_ptr<const Image<uint8_t>> mask;
  int64_t area_px = 0;
  std::optional<perception::PixelRect> bbox;  ///< of the mask; none when empty
  std::shared_ptr<const Outline> outline;
  perception::SegmentationStats stats;
  /** True when undo/redo answered from the history without segmenting again. */
  bool from_history = false;
  /** True when this answer's model iterations run after it: a polished answer follows. */
  bool polishing = false;
  /** True for that polished answer (same revision and operation, told to the listener). */
  bool polished = false;
  /** Segmentation only: timing.fit_ms is the stored fit's time (0 while pending). */
  SelectionTiming timing;
  /**
   * null without a FitHook or when the status is not ok; status "pending" while the fit of
   * this revision runs in the background (SelectionFitEvent and Get() bring the result).
   */
  std::optional<SelectionFit> fit;
};

/** A background fit finished for one revision of a selection. */
struct SelectionFitEvent {
  std::string id;
  std::string snapshot_id;
  int revision = 0;
  std::optional<SelectionFit> fit;  ///< nullopt: the hook attempted none
};

/** Told about each finished fit, on a fit thread; must be thread-safe and not block long. */
using FitListener = std::function<void(const SelectionFitEvent& event)>;

/** Told about each polished answer, on a segmentation worker; thread-safe, quick. */
using PolishListener = std::function<void(const SelectionResult& polished)>;

/** Finds a snapshot by id; nullptr when unknown. Must be thread-safe. */
using SnapshotLookup =
    std::function<std::shared_ptr<const Snapshot>(const std::string& snapshot_id)>;

/**
 * Selection sessions over snapshots. Each operation changes the selection's document (mode +
 * strokes) at once, in call order, then segments it on the worker. Supersede rule: a newer
 * operation on the same selection cancels the segmentation of an older one still running
 * (CancelToken); the older call then throws ServiceError kConflict "superseded" (HTTP 409
 * "superseded") while its change stays in the document, so the newer answer includes it.
 * Undo and redo step through the history of documents; each entry keeps its computed answer,
 * so undo restores the previous mask exactly and without segmenting. A refinement reuses the
 * segmenter's models, graph and flow (perception::SegmentationSession).
 *
 * Model fit: answers do not wait for the FitHook. An answer whose document has no stored fit
 * yet carries fit "pending" and queues the fit on the fit pool; the next operation on the
 * selection cancels it (the same CancelToken as its segmentation). A fit that finishes
 * uncancelled is stored with its history entry (undo/redo onto it answer with it; onto an
 * entry whose fit was cancelled they answer "pending" and fit again), shows in Get(), and is
 * passed to the FitListener.
 *
 * Polish (params.polish_after_answer): a refinement answers with `polishing` set after its cut
 * with the new strokes (a new rectangle after its coarse level); its model iterations (the
 * full-resolution level) then run on the worker, their mask becomes the
 * history entry's and Get()'s answer (`polished`), goes to the PolishListener, and the fit
 * starts on it. A newer operation cancels a polish not yet run; the session runs it before
 * that operation's own cut, so the masks do not depend on whether it ran in between.
 *
 * Errors: ServiceError with the field (kBadInput, kTooLarge, kNotFound, kConflict
 * "superseded" / "nothing_to_undo" / "nothing_to_redo", kInfeasible "no_background");
 * std::runtime_error for a broken environment. Threading: every method may be called from any
 * thread.
 */
class SelectionService {
 public:
  /** Throws std::invalid_argument naming a params field out of range. */
  SelectionService(SnapshotLookup lookup, SelectionServiceParams params = {}, FitHook fit = {},
                   FitListener on_fit = {}, PolishListener on_polish = {});
  ~SelectionService();
  SelectionService(const SelectionService&) = delete;
  SelectionService& operator=(const SelectionService&) = delete;

  /**
   * Starts a selection on a snapshot with a rectangle (outside = background), a mode and
   * optional strokes. `mode` nullopt: color+range when the snapshot has valid depth, else
   * color. Throws kUnknownSnapshot, kBadInput (rect, strokes, mode without depth),
   * kTooLarge, or kNoBackground (the selection is then not kept).
   */
  SelectionResult Start(const std::string& snapshot_id, const perception::PixelRect& rect,
                        std::optional<perception::SegmentationMode> mode,
                        std::vector<perception::Stroke> strokes = {});
  /** Adds a stroke. Throws kUnknownSelection, kBadInput, kTooLarge, kSuperseded. */
  SelectionResult AddStroke(const std::string& selection_id, perception::Stroke stroke);
  /** Steps back one operation. Throws kNothingToUndo, kUnknownSelection, kSuperseded. */
  SelectionResult Undo(const std::string& selection_id);
  /** Re-applies an undone operation. Throws kNothingToRedo, kUnknownSelection, kSuperseded. */
  SelectionResult Redo(const std::string& selection_id);
  /** Removes every stroke (undoable). */
  SelectionResult ClearStrokes(const std::string& selection_id);
  /** Switches the energy's cues (undoable). Range modes need depth: kBadInput "mode". */
  SelectionResult SetMode(const std::string& selection_id, perception::SegmentationMode mode);
  /** The latest completed answer, with its fit once done. Throws kUnknownSelection. */
  SelectionResult Get(const std::string& selection_id);

  /** Rows recorded so far (empty without record_dir); for tests and tools. */
  std::vector<SelectionRecord> Records(const std::string& selection_id = "");

 private:
  struct Selection;
  struct Entry;
  struct Computed;
  using Mutation = std::function<void(Selection& selection)>;

  SelectionResult Apply(const std::string& selection_id, const char* operation,
                        const Mutation& mutate);
  SelectionResult Run(const std::shared_ptr<Selection>& selection, const char* operation,
                      std::chrono::steady_clock::time_point t0, const Mutation& mutate);
  std::shared_ptr<const Computed> Compute(const std::shared_ptr<Selection>& selection,
                                          const std::shared_ptr<Entry>& entry, int revision,
                                          const CancelToken& cancel, double* queue_ms);
  static std::shared_ptr<Computed> Finish(perception::SegmentationResult segmented);
  SelectionResult Answer(const Selection& selection, const Computed& computed,
                         const char* operation) const;
  void StartPolish(const std::shared_ptr<Selection>& selection, const std::shared_ptr<Entry>& entry,
                   int revision, CancelToken cancel);
  void StartFit(const std::shared_ptr<Selection>& selection, const std::shared_ptr<Entry>& entry,
                std::shared_ptr<const Computed> computed, int revision, CancelToken cancel);
  std::optional<SelectionFit> RunFit(const Selection& selection, const Computed& computed,
                                     const CancelToken& cancel) const;
  std::shared_ptr<Selection> Find(const std::string& selection_id);
  void Keep(const std::shared_ptr<Selection>& selection);
  // A row for `result`; `operation` overrides its operation ("polish").
  void Record(const SelectionResult& result, const char* operation = nullptr);

  SnapshotLookup lookup_;
  SelectionServiceParams params_;
  FitHook fit_;
  FitListener on_fit_;
  PolishListener on_polish_;
  std::unique_ptr<SelectionRecorder> recorder_;
  std::string id_prefix_;

  std::mutex mu_;
  std::map<std::string, std::shared_ptr<Selection>> selections_;  // guarded by mu_
  uint64_t counter_ = 0;                                          // guarded by mu_
  uint64_t clock_ = 0;  // guarded by mu_; last-use stamps for eviction

  // Last members: their destructors run the queued jobs (which use the members above) and
  // join; ~SelectionService cancels every selection first, so queued fits end at once.
  SelectionWorker worker_;
  SelectionWorker polish_worker_;
  SelectionWorker fit_worker_;
};

}  // namespace tandem::app
