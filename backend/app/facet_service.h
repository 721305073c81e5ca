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

#include "app/compliant_action.h"
#include "perception/facets.h"
#include "scene/robot_model.h"
#include "scene/world.h"
#include "sensor/snapshot.h"

namespace tandem::app {

/** A bad facet request; `field` names the JSON field (HTTP 400, or 404 for kNotFound). */
class FacetError : public std::runtime_error {
 public:
  enum class Kind { kBadInput, kNotFound, kInfeasible };
  FacetError(Kind kind, const std::string& message, std::string field)
      : std::runtime_error(message), kind_(kind), field_(std::move(field)) {}
  Kind kind() const { return kind_; }
  const std::string& field() const { return field_; }

 private:
  Kind kind_;
  std::string field_;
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
};

/**
 * Detects and keeps facet sets. Thread-safe: detection runs on the caller's thread (the HTTP
 * handler's), the sets are shared immutable records.
 */
class FacetService {
 public:
  using SnapshotLookup =
      std::function<std::shared_ptr<const sensor::Snapshot>(const std::string& id)>;

  FacetService(SnapshotLookup snapshots, FacetServiceParams params,
               perception::ReachCheck reach = {});

  /**
   * Detects facets in snapshot `snapshot_id`. Throws FacetError kNotFound ("snapshot_id"),
   * kBadInput (a snapshot without depth; support points without depth or collinear, field
   * "support_points_px"; parameters out of range, their field).
   */
  std::shared_ptr<const FacetRecord> Detect(const std::string& snapshot_id,
                                            const FacetDetectOptions& options = {});
  /** A kept set, or nullptr. */
  std::shared_ptr<const FacetRecord> Find(const std::string& id) const;
  /** A snapshot by id (the lookup), or nullptr. */
  std::shared_ptr<const sensor::Snapshot> FindSnapshot(const std::string& id) const;
  const FacetServiceParams& params() const { return params_; }

 private:
  SnapshotLookup snapshots_;
  FacetServiceParams params_;
  perception::ReachCheck reach_;
  mutable std::mutex mu_;
  std::map<std::string, std::shared_ptr<const FacetRecord>> records_;  // guarded
  int counter_ = 0;                                                    // guarded
};

/**
 * The compliant request for `action` ("grasp", "push", "pull") on facet `facet_id` of
 * `record`: its COG, principal axis, top height and the record's support; `drop_W` for
 * grasps. Throws FacetError kNotFound (field "facet.id"), kBadInput ("action"), kInfeasible
 * ("action", the facet action's reason) when the facet does not offer the action.
 */
CompliantRequest RequestForFacet(const FacetRecord& record, int facet_id, const std::string& action,
                                 const std::optional<Eigen::Vector3d>& drop_W);

/**
 * The compliant request for an operator's pixel (u, v) of `snapshot` where no facet need be
 * (paper 001, section 8): the point under the pixel (median depth of a 5x5 window), the
 * support's normal, no axis (the controller chooses), top height = the point's height above
 * the support. Throws FacetError kBadInput ("pixel": outside the image, or no depth there,
 * or the point not above the support) or ("action").
 */
CompliantRequest RequestForPixel(const sensor::Snapshot& snapshot, int u, int v,
                                 const std::string& action,
                                 const perception::SupportSurface& support,
                                 const std::optional<Eigen::Vector3d>& drop_W);

/**
 * Where grasped objects are let go: 10 cm above the middle of the scene's bin, and at least
 * 10 cm above the table top (a drop point low over a floor bin folds the arm onto itself);
 * none when the scene has no bin.
 */
std::optional<Eigen::Vector3d> BinDropPoint(const scene::Scene& scene);

/** The table top of a scene as the support plane (source "table"). */
perception::SupportSurface TableSupport(const scene::Scene& scene);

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
