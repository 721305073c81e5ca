#pragma once
/**
 * @file The workstation: one scene, one robot, one sensor (simulated or recorded), the
 * render thread, and the snapshots taken so far. Everything the HTTP routes and the CLI
 * commands do goes through here, in domain types; routes.cc converts to and from JSON.
 */

#include <Eigen/Geometry>
#include <chrono>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "common/snapshot.h"
#include "grasp/object_database.h"
#include "perception/world_model.h"
#include "render/draw_list.h"
#include "render/render_thread.h"
#include "scene/robot_model.h"
#include "scene/world.h"
#include "sensor/head_camera.h"
#include "sensor/recorded_source.h"
#include "sensor/simulated_camera.h"
#include "store/store.h"
#include "task/planning_world.h"

namespace tandem::app {

struct WorkstationParams {
  std::filesystem::path scene_path;  ///< empty = scene::DefaultScenePath()
  /** Replay recorded frames (an organized PCD, or a folder of frames) instead of simulating. */
  std::optional<std::filesystem::path> replay_path;
  sensor::RgbdCameraParams camera = sensor::RgbdCameraParams::Kinect();
  /** Persist snapshots and requests here; nullptr = keep snapshots in memory only. */
  store::Store* store = nullptr;
  uint64_t seed = 1;  ///< snapshot k uses seed + k for its depth noise
  std::string egl_platform = "auto";
  /** Snapshots kept in memory (older ones are read back from the store's files). */
  int memory_snapshots = 8;
};

/** The head's pan/tilt and their limits, rad. available = the robot has both joints. */
struct HeadState {
  bool available = false;
  double pan_rad = 0, tilt_rad = 0;
  double pan_lower_rad = 0, pan_upper_rad = 0;
  double tilt_lower_rad = 0, tilt_upper_rad = 0;
};

/**
 * Axes drawn in the 3D view: a facet's COG and principal axes (paper 001, Fig. 5), or a frame
 * of the world or the robot (issue 9, item 7).
 */
struct FacetAxesOverlay {
  Eigen::Vector3d cog_W = Eigen::Vector3d::Zero();
  /** Principal, secondary, tertiary axes (columns), drawn red, green, blue. */
  Eigen::Matrix3d axes_W = Eigen::Matrix3d::Identity();
  double length_m = 0.12;
  /** A red sphere at cog_W (a facet's COG); frames have none. */
  bool mark_origin = true;
};

/** A free view of robot and scene from an orbit around `target_W`. */
struct OrbitViewRequest {
  /** Draws this facet's COG (a red sphere) and axes. */
  std::optional<FacetAxesOverlay> facet_axes;
  /** Draws the world's frame and the robot's base, tool and camera frames as axes. */
  bool robot_frames = false;
  double azimuth_deg = 200;   ///< about world z, from +x
  double elevation_deg = 35;  ///< above the horizontal, in (-89, 89)
  double distance_m = 2.6;    ///< (0.2, 20]
  int width = 640, height = 480;
  std::optional<Eigen::Vector3d> target_W;  ///< default: the table's center
  int jpeg_quality = 80;
};

/** Where the time of one rendered JPEG frame went, milliseconds. */
struct FrameTiming {
  double render_ms = 0, readback_ms = 0, encode_ms = 0, total_ms = 0;
};

/** What a list of snapshots shows of each, without loading its images. */
struct SnapshotSummary {
  std::string id;
  int64_t time_unix_ms = 0;
  std::string source;
  int width = 0, height = 0;
};

/** Snapshot cost broken down, milliseconds (CaptureTiming plus persistence). */
struct SnapshotTiming {
  sensor::CaptureTiming capture;
  double persist_ms = 0;
};

/**
 * A planned motion drawn in the 3D view (never in camera images) while the operator decides:
 * the tool's path as a chain of small spheres and the robot, translucent, where it grasps.
 */
struct PlanOverlay {
  std::vector<Eigen::Vector3d> tool_path_W;
  std::vector<double> q_ghost;  ///< full positions (model order); empty = no ghost robot
};

/**
 * Thread-safe: any HTTP handler thread may call any method. Rendering is serialised on the
 * one render thread; robot state is guarded by a mutex and copied out.
 */
class Workstation {
 public:
  /** Loads the scene and robot, starts the render thread. Throws with the file and field. */
  explicit Workstation(const WorkstationParams& params);
  ~Workstation();

  const scene::Scene& scene() const { return scene_; }
  const scene::RobotModel& robot() const { return *robot_; }
  const sensor::RgbdCameraParams& camera() const { return camera_->params(); }
  bool replaying() const { return recorded_ != nullptr; }
  const std::string& renderer_description() const { return render_->device_description(); }
  /** The store snapshots and requests go to; nullptr when kept in memory only. */
  store::Store* store() const { return params_.store; }

  std::vector<double> joint_positions() const;
  HeadState head() const;
  /**
   * Moves the head. Throws std::invalid_argument naming "pan_rad" or "tilt_rad" and the
   * limits when out of range, or "head" when the robot has none.
   */
  HeadState SetHead(double pan_rad, double tilt_rad);
  /**
   * The robot's world as physics holds it (the robot executor calls this while the robot
   * moves): joint positions and object poses. The head's pan and tilt stay the operator's
   * (SetHead). Throws std::invalid_argument on a size mismatch.
   */
  void SetWorldState(const std::vector<double>& q, const std::vector<Eigen::Isometry3d>& X_WO);
  /** Object poses now, scene order (the scene file's until physics reports). */
  std::vector<Eigen::Isometry3d> object_poses() const;
  /** Shows (or with nullopt clears) a plan in the 3D view. */
  void SetPlanOverlay(std::optional<PlanOverlay> overlay);
  /**
   * Points the head at p_W (world): planning::HeadAnglesToLookAt from the joints now, then
   * SetHead. `status` is "aimed", or "out_of_limits" (the head turned as far as it goes;
   * error_rad says how far off it looks). Throws std::invalid_argument "look_at_m" for a
   * point the head cannot aim at (on its axes, inside it), "head" without a head.
   */
  struct LookAtResult {
    HeadState head;
    std::string status;
    double error_rad = 0;
  };
  LookAtResult LookAt(const Eigen::Vector3d& p_W);
  /** Pose of the head camera's optical frame in the world now. */
  Eigen::Isometry3d CameraPose() const;

  /**
   * Takes a snapshot (rendered, or the next recorded frame), stores it (files + record when
   * a store is set) and returns it. `session_id` is recorded with it.
   */
  std::shared_ptr<const Snapshot> TakeSnapshot(bool noise,
                                               const std::optional<std::string>& session_id,
                                               SnapshotTiming* timing = nullptr);
  /** A snapshot by id from memory or the store's files; nullptr if unknown. */
  std::shared_ptr<const Snapshot> FindSnapshot(const std::string& id) const;
  /**
   * The latest `limit` snapshots taken (kept in the store, or in memory), oldest first; with
   * `before`, the latest `limit` taken before that one (one page back). Reads only that page
   * from the store. nullopt when `before` names no kept snapshot.
   */
  std::optional<std::vector<SnapshotSummary>> ListSnapshots(
      int limit, const std::optional<std::string>& before = std::nullopt) const;

  /** What the robot perceived (issue 12): its world model after the snapshots taken. */
  struct PerceivedWorld {
    std::vector<perception::PerceivedSupport> supports;
    std::vector<perception::PerceivedObject> objects;
    size_t occupied_voxels = 0, known_voxels = 0;
    double voxel_m = 0;
    int snapshots = 0;  ///< integrated so far
    std::optional<perception::WorldModelUpdate> last_update;
  };
  /**
   * Integrates the snapshots taken since the last call into the world model (with the
   * robot's body at the joints of each capture filtered out) and returns its state. Lazy, so
   * a snapshot costs no more; at most kPendingWorldFrames wait (older ones are skipped).
   */
  PerceivedWorld Perceived();
  static constexpr int kPendingWorldFrames = 8;

  /**
   * The object models that fits and picks use: the scene's objects as a model database
   * (ObjectDatabase::FromScene; meshes and grasps, never poses), built on the first call.
   */
  std::shared_ptr<const grasp::ObjectDatabase> Models() const;
  /** A fit in the world model, and the planning world a pick of it plans on. */
  struct PerceivedTarget {
    int id = -1;
    std::shared_ptr<const task::PlanningWorld> world;
  };
  /**
   * Adds a selection's fit (model at X_WO, from snapshot_id) to the world model after the
   * snapshots taken so far, replacing an earlier fit of the same model within 5 cm (the
   * operator selected it again), and returns the planning world (task::PlanningWorldFrom).
   * Throws ServiceError kInfeasible naming "model" when the database has no such model.
   */
  PerceivedTarget PerceiveFit(const std::string& model, const Eigen::Isometry3d& X_WO,
                              double fitness, const std::string& snapshot_id);
  /**
   * The planning world of the world model now (task::PlanningWorldFrom), after the snapshots
   * taken so far: what a job of a perceived object or a compliant action plans on.
   */
  std::shared_ptr<const task::PlanningWorld> PlanningWorldNow();
  /**
   * The fraction of the box (world corners) the world model has not seen, after the
   * snapshots taken so far (perception::WorldModel::UnknownFraction).
   */
  double UnknownFraction(const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W);
  /** PerceiveFit without the planning world (a selection's fit as it arrives); its id. */
  int AddFit(const std::string& model, const Eigen::Isometry3d& X_WO, double fitness,
             const std::string& snapshot_id);
  /** Moves a fit to where the robot put it (a pick's release); false for an unknown id. */
  bool MoveObject(int id, const Eigen::Isometry3d& X_WO);
  /** Removes a wrong fit from the world model (the operator's call); false for an unknown id. */
  bool ForgetObject(int id);

  /** JPEG of a free orbit view. Throws std::invalid_argument naming the bad field. */
  std::vector<uint8_t> RenderViewJpeg(const OrbitViewRequest& request,
                                      FrameTiming* timing = nullptr);
  /** JPEG of the head camera's color image now (live view; no depth, no labels). */
  std::vector<uint8_t> RenderLiveJpeg(int jpeg_quality, FrameTiming* timing = nullptr);

  /**
   * Draw items of the current state (scene with the objects where physics holds them, robot
   * at its joint positions); `with_overlay` adds the plan overlay (3D view only).
   */
  std::vector<render::DrawItem> CurrentDrawList(
      bool with_overlay = false, const std::vector<FacetAxesOverlay>& axes = {}) const;
  /** The world's frame and the robot's base, tool and camera frames now (RenderViewJpeg). */
  std::vector<FacetAxesOverlay> RobotFrames() const;

 private:
  std::vector<uint8_t> RenderJpeg(const render::RenderRequest& request, int quality,
                                  std::chrono::steady_clock::time_point t0, FrameTiming* timing,
                                  bool with_overlay = false,
                                  const std::vector<FacetAxesOverlay>& axes = {});
  std::string NextSnapshotId();
  /** Integrates pending snapshots into world_model_ (world_mu_ held). */
  void IntegratePending();
  /** AddFit with world_mu_ held. */
  int AddFitLocked(const grasp::ObjectDatabase& models, const std::string& model,
                   const Eigen::Isometry3d& X_WO, double fitness, const std::string& snapshot_id);
  void Persist(const Snapshot& snap, const std::optional<std::string>& session_id);

  WorkstationParams params_;
  scene::MeshCache mesh_cache_;
  scene::Scene scene_;
  std::unique_ptr<scene::RobotModel> robot_;
  std::optional<int> head_pan_q_, head_tilt_q_;

  std::unique_ptr<render::RenderThread> render_;
  std::unique_ptr<sensor::HeadCamera> camera_;
  std::unique_ptr<sensor::RecordedSource> recorded_;
  std::mutex recorded_mu_;  // RecordedSource::Next is not reentrant with Load

  mutable std::mutex mu_;
  std::vector<double> q_;                // guarded by mu_
  std::vector<Eigen::Isometry3d> X_WO_;  // guarded by mu_
  std::optional<PlanOverlay> overlay_;   // guarded by mu_
  scene::MeshPtr path_marker_;           // sphere drawn along an overlay's tool path
  scene::MeshPtr cog_marker_;            // sphere at a facet's COG
  scene::MeshPtr axis_marker_;           // spheres along a facet's axes
  std::deque<std::shared_ptr<const Snapshot>> snapshots_;  // newest first, guarded
  /** Snapshots not yet in the world model, with the joints at capture (guarded by mu_). */
  std::deque<std::pair<std::shared_ptr<const Snapshot>, std::vector<double>>> pending_world_;
  std::mutex world_mu_;  // the world model (taken before mu_, never inside it)
  std::unique_ptr<perception::WorldModel> world_model_;
  int world_frames_ = 0;
  std::optional<perception::WorldModelUpdate> world_last_;
  mutable std::once_flag models_once_;
  mutable std::shared_ptr<const grasp::ObjectDatabase> models_;
  uint64_t snapshot_counter_ = 0;  // guarded
  std::string id_prefix_;
};

}  // namespace tandem::app
