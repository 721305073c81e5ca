#include "app/selection_fitter.h"

#include <mutex>

#include "store/store.h"

namespace tandem::app {

SelectionFit ToSelectionFit(const perception::ObjectFit& fit,
                            const perception::ObjectDatabase& db) {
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
  const perception::ObjectModel& model = db.models()[static_cast<size_t>(fit.model_index)];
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

FitHook MakeFitHook(std::shared_ptr<const perception::ObjectDatabase> db,
                    perception::ObjectFitParams params) {
  params.Validate();
  return [db = std::move(db), params](const sensor::Snapshot& snapshot, const Image<uint8_t>& mask,
                                      const CancelToken& cancel) -> std::optional<SelectionFit> {
    return ToSelectionFit(perception::FitObject(snapshot, mask, *db, params, cancel), *db);
  };
}

std::filesystem::path GraspCacheDir(const Workstation& workstation) {
  if (workstation.store() != nullptr) return workstation.store()->data_dir() / "grasps";
  return std::filesystem::temp_directory_path() / "tandem-grasps";
}

FitHook MakeSceneFitHook(const Workstation& workstation) {
  // shared_ptr: every copy of the hook shares the one database, built once.
  struct Lazy {
    std::once_flag once;
    std::shared_ptr<const perception::ObjectDatabase> db;
  };
  auto lazy = std::make_shared<Lazy>();
  const scene::Scene* scene = &workstation.scene();
  perception::ObjectDatabaseParams params;
  params.grasp_cache_dir = GraspCacheDir(workstation);
  return [lazy, scene, params](const sensor::Snapshot& snapshot, const Image<uint8_t>& mask,
                               const CancelToken& cancel) -> std::optional<SelectionFit> {
    std::call_once(lazy->once, [&] {
      lazy->db = std::make_shared<const perception::ObjectDatabase>(
          perception::ObjectDatabase::FromScene(*scene, params));
    });
    return ToSelectionFit(perception::FitObject(snapshot, mask, *lazy->db, {}, cancel), *lazy->db);
  };
}

}  // namespace tandem::app
