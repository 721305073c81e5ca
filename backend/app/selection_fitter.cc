#include "app/selection_fitter.h"

#include <cstdio>
#include <mutex>
#include <string>

#include "store/store.h"

namespace tandem::app {

SelectionFit ToSelectionFit(const perception::ObjectFit& fit, const grasp::ObjectDatabase& db) {
  SelectionFit out;
  switch (fit.status) {
    case perception::ObjectFitStatus::kOk:
      out.status = "ok";
      break;
    case perception::ObjectFitStatus::kNoFit:
      out.status = "no_fit";
      break;
    case perception::ObjectFitStatus::kCancelled:
      out.status = "error";
      out.message = "cancelled";
      return out;
  }
  out.message = fit.message;
  out.fitness = fit.best.fitness;
  if (fit.status != perception::ObjectFitStatus::kOk || fit.model_index < 0) return out;
  const grasp::ObjectModel& model = db.models()[static_cast<size_t>(fit.model_index)];
  out.model = model.name;
  out.X_WO = fit.best.X_WO;
  out.grasps.reserve(model.grasps.size());
  for (const auto& g : model.grasps) {
    SelectionGrasp w;
    w.X_WG = fit.best.X_WO * g.X_OG;
    w.approach_W = fit.best.X_WO.linear() * g.approach_O();
    w.width_m = g.width_m;
    w.score = g.score;
    w.kind = g.kind;
    out.grasps.push_back(w);
  }
  return out;
}

double DepthCoverage(const Snapshot& snapshot, const Image<uint8_t>& mask) {
  const auto& depth = snapshot.depth_m;
  if (mask.width() != depth.width() || mask.height() != depth.height()) return 0;
  size_t in = 0, seen = 0;
  for (int v = 0; v < mask.height(); ++v) {
    for (int u = 0; u < mask.width(); ++u) {
      if (mask.at(u, v) == 0) continue;
      ++in;
      if (depth.at(u, v) > 0) ++seen;
    }
  }
  return in == 0 ? 0 : static_cast<double>(seen) / static_cast<double>(in);
}

std::string NoFitAdvice(const std::string& message, double depth_coverage) {
  char pct[16];
  std::snprintf(pct, sizeof pct, "%.0f %%", 100 * depth_coverage);
  if (depth_coverage < 0.6) {
    return message + "; only " + pct +
           " of the mask has depth (glass, shiny or dark surfaces return little): refining the "
           "mask will not help";
  }
  return message +
         "; refine the mask if it misses part of the object or takes in the table (a clean mask "
         "of an object the database lacks fits nothing)";
}

namespace {

/** The fit of one selection, with advice when it failed. */
SelectionFit FitSelection(const Snapshot& snapshot, const Image<uint8_t>& mask,
                          const grasp::ObjectDatabase& db,
                          const perception::ObjectFitParams& params, const CancelToken& cancel) {
  SelectionFit out =
      ToSelectionFit(perception::FitObject(snapshot, mask, db.point_models(), params, cancel), db);
  if (out.status == "no_fit") out.message = NoFitAdvice(out.message, DepthCoverage(snapshot, mask));
  return out;
}

}  // namespace

FitHook MakeFitHook(std::shared_ptr<const grasp::ObjectDatabase> db,
                    perception::ObjectFitParams params) {
  params.Validate();
  return [db = std::move(db), params](const Snapshot& snapshot, const Image<uint8_t>& mask,
                                      const CancelToken& cancel) -> std::optional<SelectionFit> {
    return FitSelection(snapshot, mask, *db, params, cancel);
  };
}

std::filesystem::path GraspCacheDir(const Workstation& workstation) {
  if (workstation.store() != nullptr) return workstation.store()->data_dir() / "grasps";
  return std::filesystem::temp_directory_path() / "tandem-grasps";
}

FitHook MakeSceneFitHook(const Workstation& workstation) {
  // The workstation's one database (Workstation::Models), built on the first fit.
  const Workstation* ws = &workstation;
  return [ws](const Snapshot& snapshot, const Image<uint8_t>& mask,
              const CancelToken& cancel) -> std::optional<SelectionFit> {
    return FitSelection(snapshot, mask, *ws->Models(), {}, cancel);
  };
}

}  // namespace tandem::app
