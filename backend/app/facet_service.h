#pragma once
/**
 * @file Facets of snapshots (paper 001, section 4) as the workstation serves them: detection
 * on a stored snapshot, the facet sets kept by id with their images, the reach test that
 * decides which actions are offered, and the compliant requests a facet or an operator's
 * pixel turns into (section 5, and the "act here" of section 8).
 */

#include <Eigen/Geometry>
#include <array>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/task_names.h"
#include "common/service_error.h"
#include "common/snapshot.h"
#include "perception/facets.h"
#include "scene/robot_model.h"
#include "scene/world.h"

namespace tandem::app {

/** The support's top as a rectangle: where objects to act on can lie (world). */
struct WorkArea {
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();  ///< its center, z up
  Eigen::Vector2d size_m = Eigen::Vector2d::Zero();        ///< along the frame's x and y
  /** Facets taller than this above the support are not objects on it (a wall, the robot), m. */
  double max_top_height_m = 0.30;
};

/** One detection, kept for the page and for jobs: immutable once made. */
struct FacetRecord {
  std::string id;  ///< "facets-0001", ...
  std::string snapshot_id;
  int width = 0, height = 0;
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  perception::FacetSet set;
  perception::FacetImages images;
  /** The scene object most of each facet's pixels show (simulated frames), "" if none. */
  std::vector<std::string> objects;
  /** Each facet's display color (facets[k - 1]). */
  std::vector<Eigen::Vector3i> colors;
  /** RGBA: each facet in its color (alpha 150) over transparency; support facets left out. */
  Image<uint8_t> colored;
  /** The work area the reasons below were judged against (none: only "above the support"). */
  std::optional<WorkArea> work_area;
  /**
   * Per facet (facets[k - 1]): "" when it lies in the work area (on the support's top, within
   * the arm's reach), else why not ("the support", "below the support", "off the table top",
   * "out of reach"). The page hides the others unless asked (issue 9, item 8).
   */
  std::vector<std::string> work_area_reasons;
  /**
   * Per facet: how many points of the other facets in the work area lie where a grasp's
   * fingers go down (FingerConflicts), and the facet most of them belong to (0: none). A
   * crowded facet's grasp closes on its neighbour: the fingers cannot reach down around it.
   */
  std::vector<int> finger_conflicts;
  std::vector<int> crowded_by;
};

/** Options of one detection request. */
struct FacetDetectOptions {
  /** Three pixels the operator marked on the support (paper 001, 5.1); none = the default. */
  std::optional<std::array<Eigen::Vector2i, 3>> support_points_px;
  std::optional<double> depth_jump_m;
  std::optional<int> min_facet_px;
};

struct FacetServiceParams {
  perception::FacetParams detection;
  perception::FacetAnalysisParams analysis;
  perception::FacetActionParams actions;
  /** The support when the operator marks none: the table top (sim); none = RANSAC. */
  std::optional<perception::SupportSurface> default_support;
  /** Facet sets kept (oldest dropped). */
  int keep = 16;
  /**
   * A fixed work area; none (the default) = the one perceived in each set (PerceivedWorkArea:
   * the support facets' extent), so no scene truth decides what the page hides.
   */
  std::optional<WorkArea> work_area;
  /** Whether to perceive the work area when work_area is unset (false: everything above the
   * support). */
  bool perceive_work_area = true;
  /**
   * A facet of a new set takes the id of a facet of the previous set seen from the same camera
   * pose when their COGs lie this close and their normals within 25 degrees, m (>= 0; 0 =
   * ids in detection order). Facet ids stay the same across snapshots of a still scene.
   */
  double same_facet_m = 0.015;
  /** Clearance beside a facet's grasp width that the fingers need, each side, m (FingerConflicts).
   */
  double finger_margin_m = 0.02;
  /** Room beyond the fingers' outer faces for where the hand really goes (m, >= 0). */
  double finger_clearance_m = 0.015;
  /**
   * How far below a facet's top the fingertips must reach to hold it, m: neighbours lower
   * than that do not stop them (> 0).
   */
  double grip_depth_m = 0.015;
  /**
   * A grasp whose fingers land on this many points of other facets or more is not offered
   * (its reason names the neighbour: grasp that first, or pull this one out); 0 = never.
   */
  int crowded_points = 20;
};

/**
 * Detects and keeps facet sets. Thread-safe: detection runs on the caller's thread (the HTTP
 * handler's), the sets are shared immutable records.
 */
class FacetService {
 public:
  using SnapshotLookup = std::function<std::shared_ptr<const Snapshot>(const std::string& id)>;

  FacetService(SnapshotLookup snapshots, FacetServiceParams params,
               perception::ReachCheck reach = {});

  /**
   * Detects facets in snapshot `snapshot_id`. Throws ServiceError kNotFound ("snapshot_id"),
   * kBadInput (a snapshot without depth; support points without depth or collinear, field
   * "support_points_px"; parameters out of range, their field).
   */
  std::shared_ptr<const FacetRecord> Detect(const std::string& snapshot_id,
                                            const FacetDetectOptions& options = {});
  /** A kept set, or nullptr. */
  std::shared_ptr<const FacetRecord> Find(const std::string& id) const;
  /** A snapshot by id (the lookup), or nullptr. */
  std::shared_ptr<const Snapshot> FindSnapshot(const std::string& id) const;
  const FacetServiceParams& params() const { return params_; }

 private:
  SnapshotLookup snapshots_;
  FacetServiceParams params_;
  perception::ReachCheck reach_;
  mutable std::mutex mu_;
  std::map<std::string, std::shared_ptr<const FacetRecord>> records_;  // guarded
  int counter_ = 0;                                                    // guarded
  std::shared_ptr<const FacetRecord> last_;  // guarded: the newest set, for stable ids
};

/**
 * Why facet `f` is out of `area` ("" when it is in): the support itself, below or barely above
 * the support, taller than the area allows, or with its COG off the rectangle. Reach is not
 * judged here (the facet's actions say it).
 */
std::string OffWorkArea(const perception::Facet& f, const std::optional<WorkArea>& area);

/** Where a grasp's fingers would land on other facets: how many points, and whose most. */
struct FingerRoom {
  int points = 0;
  int facet = 0;  ///< the facet with most of those points; 0 when none
};

/**
 * How many points of `others` lie where the fingers of a grasp of f go down: two boxes beside
 * the facet across its principal axis, from its grasp width plus `margin_m` outward by a
 * finger's thickness (2 cm) plus `clearance_m`, and a finger's width plus a margin (5 cm) along the
 * axis, at least 1 cm above the support and no lower than `grip_depth_m` below f's top. Zero: the
 * fingers straddle f without landing on a neighbour.
 */
FingerRoom FingerConflicts(const perception::Facet& f,
                           const std::vector<const perception::Facet*>& others,
                           const perception::SupportSurface& support, double margin_m,
                           double clearance_m = 0, double grip_depth_m = 1.0);

/**
 * The support's top as perceived in `set`: the rectangle, in the support plane and along the
 * principal axes of the support facets' points, that holds those points (shrunk by nothing,
 * grown by `margin_m`). None when the set has fewer than 100 support points.
 */
std::optional<WorkArea> PerceivedWorkArea(const perception::FacetSet& set, double margin_m = 0.01);

/**
 * The compliant request for `action` ("grasp", "push", "pull") on facet `facet_id` of
 * `record`: its COG, principal axis, top height and the record's support; `drop_W` for
 * grasps. Throws ServiceError kNotFound (field "facet.id"), kBadInput ("action"), kConflict
 * "action_infeasible" ("action", the facet action's reason) when the facet does not offer the
 * action.
 */
CompliantRequest RequestForFacet(const FacetRecord& record, int facet_id, const std::string& action,
                                 const std::optional<Eigen::Vector3d>& drop_W);

/**
 * The compliant request for an operator's pixel (u, v) of `snapshot` where no facet need be
 * (paper 001, section 8): the point under the pixel (median depth of a 5x5 window), the
 * support's normal, no axis (the controller chooses), top height = the point's height above
 * the support. Throws ServiceError kBadInput ("pixel": outside the image, or no depth there,
 * or the point not above the support) or ("action").
 */
CompliantRequest RequestForPixel(const Snapshot& snapshot, int u, int v, const std::string& action,
                                 const perception::SupportSurface& support,
                                 const std::optional<Eigen::Vector3d>& drop_W);

/**
 * Where grasped objects are let go: 10 cm above the middle of the scene's bin, and at least
 * 10 cm above the table top (a drop point low over a floor bin folds the arm onto itself);
 * none when the scene has no bin.
 */
std::optional<Eigen::Vector3d> BinDropPoint(const scene::Scene& scene);

/**
 * A reach test for AssessActions on `robot` at the scene's placement: IK (no collision
 * checks) of the action's launch pose, hand above the facet pointing down along -n. Thread-safe.
 * The robot model must outlive it.
 */
perception::ReachCheck MakeReachCheck(const scene::Scene& scene, const scene::RobotModel& robot,
                                      const std::vector<double>& q_seed);

/**
 * The launch pose of a compliant action on the tool frame G (x out of the gripper, fingers
 * closing along y): x along -n, the fingers closing across the principal axis (or across the
 * line from the robot at p_W_base when the request has none), above target_W by the
 * request's top height (over the support) plus `clearance_m`; push / pull stand off the
 * target by `standoff_m` on the robot's side / the far side.
 */
Eigen::Isometry3d LaunchPose(const CompliantRequest& request, const Eigen::Vector3d& p_W_base,
                             double clearance_m = 0.06, double standoff_m = 0.06);

}  // namespace tandem::app
