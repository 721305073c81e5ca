#pragma once
/**
 * @file Model fitting for selections (issue 3, item 2): the FitHook that turns a selection's
 * mask into the fitted object and its grasps in the world, over the object database of the
 * workstation's scene.
 */

#include <filesystem>
#include <memory>

#include "app/selection_fit.h"
#include "app/workstation.h"
#include "grasp/object_database.h"
#include "perception/object_fitter.h"

namespace tandem::app {

/**
 * The fit in the selection's terms: status "ok" / "no_fit" (or "error" for a cancelled fit,
 * whose answer is superseded anyway), the model's name, X_WO, the fitness, and the model's
 * grasps moved into the world (X_WG = X_WO X_OG, approach_W = R_WO approach_O), best first.
 * Only an ok fit carries grasps.
 */
SelectionFit ToSelectionFit(const perception::ObjectFit& fit, const grasp::ObjectDatabase& db);

/** The share of the mask's pixels (255) that have depth in `snapshot` (0 for an empty mask). */
double DepthCoverage(const Snapshot& snapshot, const Image<uint8_t>& mask);

/**
 * What the operator can do about a failed fit, appended to its message (issue 9, item 8): with
 * little depth under the mask (coverage < 0.6: glass, shiny or dark surfaces) refining the
 * mask does not help; with depth, a mask that misses part of the object or takes in the table
 * can be refined, and a clean one of an object the database lacks fits nothing.
 */
std::string NoFitAdvice(const std::string& message, double depth_coverage);

/**
 * A FitHook over `db` (shared: the hook may outlive its maker and run on several threads at
 * once; the database is immutable).
 */
FitHook MakeFitHook(std::shared_ptr<const grasp::ObjectDatabase> db,
                    perception::ObjectFitParams params = {});

/**
 * The folder grasp files are kept in for `workstation`: <store data dir>/grasps with a store,
 * else <system temp>/tandem-grasps (the files are keyed by mesh and parameters, so sharing
 * them is safe).
 */
std::filesystem::path GraspCacheDir(const Workstation& workstation);

/**
 * A FitHook over the database of the workstation's scene objects (ObjectDatabase::FromScene),
 * built on the first fit (so the server starts at once; that first fit waits for it: about
 * 0.5 s per mesh whose grasps are not cached yet). The scene must outlive the hook.
 */
FitHook MakeSceneFitHook(const Workstation& workstation);

}  // namespace tandem::app
