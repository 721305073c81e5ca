#include "app/workstation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "common/image_io.h"
#include "common/log.h"
#include "common/service_error.h"
#include "common/stopwatch.h"
#include "planning/base_placement.h"
#include "scene/body_boxes.h"
#include "scene/kinematics.h"
#include "scene/scene_robot.h"
#include "sensor/snapshot_io.h"
#include "sim/pile.h"

namespace tandem::app {
namespace {

using Clock = std::chrono::steady_clock;

int64_t NowUnixMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string PoseJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  std::ostringstream os;
  os.precision(9);
  os << "{\"xyz\":[" << X.translation().x() << "," << X.translation().y() << ","
     << X.translation().z() << "],\"quat_wxyz\":[" << q.w() << "," << q.x() << "," << q.y() << ","
     << q.z() << "]}";
  return os.str();
}

std::string IntrinsicsJson(const CameraIntrinsics& k) {
  std::ostringstream os;
  os.precision(9);
  os << "{\"width\":" << k.width << ",\"height\":" << k.height << ",\"fx_px\":" << k.fx_px
     << ",\"fy_px\":" << k.fy_px << ",\"cx_px\":" << k.cx_px << ",\"cy_px\":" << k.cy_px << "}";
  return os.str();
}

void CheckRange(const char* field, double value, double lo, double hi) {
  if (!std::isfinite(value) || value < lo || value > hi) {
    std::ostringstream os;
    os << field << " = " << value << " is out of range [" << lo << ", " << hi << "]";
    throw std::invalid_argument(os.str());
  }
}

}  // namespace

Workstation::Workstation(const WorkstationParams& params) : params_(params) {
  const auto scene_path =
      params_.scene_path.empty() ? scene::DefaultScenePath() : params_.scene_path;
  scene_ = scene::LoadSceneFile(scene_path, &mesh_cache_);

  robot_ = std::make_unique<scene::RobotModel>(scene::LoadPlacedRobot(scene_.robot, &mesh_cache_));
  for (const auto& w : robot_->warnings()) TANDEM_LOG(kWarning, robot_->name() << ": " << w);

  q_ = scene::InitialJointPositions(*robot_, scene_.robot);
  if (scene_.pile) {
    // A pile is dropped once, here, so that every later view and the robot's physics start
    // from where it came to rest (deterministic for the scene file).
    const sim::PileOutcome pile = sim::SettlePile(scene_, *robot_, q_);
    TANDEM_LOG(kInfo, scene_.name << ": pile settled in " << pile.settle_s << " s, "
                                  << scene_.objects.size() << " objects on the table, "
                                  << pile.removed.size() << " fell off");
  }
  for (const auto& obj : scene_.objects) X_WO_.push_back(obj.X_WO);
  path_marker_ = std::make_shared<scene::TriMesh>(scene::MakeSphere(0.008f, 10, 6));
  cog_marker_ = std::make_shared<scene::TriMesh>(scene::MakeSphere(0.02f, 14, 8));
  axis_marker_ = std::make_shared<scene::TriMesh>(scene::MakeSphere(0.01f, 10, 6));
  auto q_index = [&](const char* joint) -> std::optional<int> {
    const auto j = robot_->FindJoint(joint);
    if (!j || robot_->joints()[*j].q_index < 0) return std::nullopt;
    return robot_->joints()[*j].q_index;
  };
  head_pan_q_ = q_index("head_pan_joint");
  head_tilt_q_ = q_index("head_tilt_joint");
  render::RendererParams render_params;
  render_params.platform = params_.egl_platform;
  render_ = std::make_unique<render::RenderThread>(render_params);
  try {
    camera_ = std::make_unique<sensor::HeadCamera>(scene_, *robot_, *render_, params_.camera);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(scene_path.string() + ": " + e.what());
  }
  if (params_.replay_path) {
    recorded_ = std::make_unique<sensor::RecordedSource>(*params_.replay_path);
    for (const auto& s : recorded_->skipped()) TANDEM_LOG(kWarning, "replay: skipped " << s);
  }
  id_prefix_ = "snap-" + std::to_string(NowUnixMs()) + "-";
  TANDEM_LOG(kInfo, "scene '" << scene_.name << "': " << scene_.objects.size() << " objects, robot "
                              << robot_->name() << " (" << robot_->TotalVisualTriangles()
                              << " triangles), renderer " << render_->device_description());
}

Workstation::~Workstation() = default;

std::vector<double> Workstation::joint_positions() const {
  std::lock_guard<std::mutex> lock(mu_);
  return q_;
}

HeadState Workstation::head() const {
  HeadState h;
  if (!head_pan_q_ || !head_tilt_q_) return h;
  h.available = true;
  const auto& joints = robot_->joints();
  for (const auto& j : joints) {
    if (j.q_index == *head_pan_q_) {
      h.pan_lower_rad = j.lower;
      h.pan_upper_rad = j.upper;
    }
    if (j.q_index == *head_tilt_q_) {
      h.tilt_lower_rad = j.lower;
      h.tilt_upper_rad = j.upper;
    }
  }
  std::lock_guard<std::mutex> lock(mu_);
  h.pan_rad = q_[*head_pan_q_];
  h.tilt_rad = q_[*head_tilt_q_];
  return h;
}

HeadState Workstation::SetHead(double pan_rad, double tilt_rad) {
  HeadState h = head();
  if (!h.available)
    throw std::invalid_argument("head: robot " + robot_->name() + " has no pan/tilt head");
  CheckRange("pan_rad", pan_rad, h.pan_lower_rad, h.pan_upper_rad);
  CheckRange("tilt_rad", tilt_rad, h.tilt_lower_rad, h.tilt_upper_rad);
  {
    std::lock_guard<std::mutex> lock(mu_);
    q_[*head_pan_q_] = pan_rad;
    q_[*head_tilt_q_] = tilt_rad;
  }
  return head();
}

Workstation::LookAtResult Workstation::LookAt(const Eigen::Vector3d& p_W) {
  if (!head_pan_q_ || !head_tilt_q_) throw std::invalid_argument("head: this robot has no head");
  const planning::HeadAim aim = planning::HeadAnglesToLookAt(
      *robot_, joint_positions(), scene_.robot.X_WB, scene_.robot.camera_frame, p_W);
  if (aim.status == planning::HeadAimStatus::kUnreachable) {
    throw std::invalid_argument("look_at_m: " + aim.reason);
  }
  LookAtResult r;
  r.head = SetHead(aim.pan_rad, aim.tilt_rad);
  r.status = planning::HeadAimStatusName(aim.status);
  r.error_rad = aim.error_rad;
  return r;
}

Eigen::Isometry3d Workstation::CameraPose() const {
  const std::vector<double> q = joint_positions();
  return camera_->Pose(q);
}

void Workstation::SetWorldState(const std::vector<double>& q,
                                const std::vector<Eigen::Isometry3d>& X_WO) {
  std::lock_guard<std::mutex> lock(mu_);
  if (q.size() != q_.size() || X_WO.size() != X_WO_.size()) {
    throw std::invalid_argument("SetWorldState: " + std::to_string(q.size()) + " positions and " +
                                std::to_string(X_WO.size()) + " object poses for a robot of " +
                                std::to_string(q_.size()) + " and a scene of " +
                                std::to_string(X_WO_.size()));
  }
  for (size_t i = 0; i < q.size(); ++i) {
    const int k = static_cast<int>(i);
    if (k == head_pan_q_ || k == head_tilt_q_) continue;  // the operator's
    q_[i] = q[i];
  }
  X_WO_ = X_WO;
}

std::vector<Eigen::Isometry3d> Workstation::object_poses() const {
  std::lock_guard<std::mutex> lock(mu_);
  return X_WO_;
}

void Workstation::SetPlanOverlay(std::optional<PlanOverlay> overlay) {
  if (overlay && !overlay->q_ghost.empty() &&
      static_cast<int>(overlay->q_ghost.size()) != robot_->num_positions()) {
    throw std::invalid_argument("SetPlanOverlay: q_ghost has " +
                                std::to_string(overlay->q_ghost.size()) + " positions, the robot " +
                                std::to_string(robot_->num_positions()));
  }
  std::lock_guard<std::mutex> lock(mu_);
  overlay_ = std::move(overlay);
}

std::vector<FacetAxesOverlay> Workstation::RobotFrames() const {
  std::vector<FacetAxesOverlay> frames;
  const auto add = [&frames](const Eigen::Isometry3d& X, double length_m) {
    frames.push_back({X.translation(), X.linear(), length_m, false});
  };
  add(Eigen::Isometry3d::Identity(), 0.3);
  const std::vector<double> q = joint_positions();
  const auto X_WL = scene::ForwardKinematics(*robot_, q, scene_.robot.X_WB);
  for (const char* link : {"base_link", "gripper_tool_frame", "gripper_palm_link"}) {
    if (const auto i = robot_->FindLink(link)) {
      add(X_WL[*i], 0.15);
      if (std::string(link) == "gripper_tool_frame") break;  // the tool, or else the palm
    }
  }
  add(CameraPose(), 0.12);
  return frames;
}

std::vector<render::DrawItem> Workstation::CurrentDrawList(
    bool with_overlay, const std::vector<FacetAxesOverlay>& all_axes) const {
  std::vector<double> q;
  std::vector<Eigen::Isometry3d> X_WO;
  std::optional<PlanOverlay> overlay;
  {
    std::lock_guard<std::mutex> lock(mu_);
    q = q_;
    X_WO = X_WO_;
    if (with_overlay) overlay = overlay_;
  }
  std::vector<render::DrawItem> items = camera_->DrawList(q, X_WO);
  if (overlay) {
    // Blended items after the opaque ones: the ghost arm where it grasps, the path in amber.
    if (!overlay->q_ghost.empty()) {
      const size_t first = items.size();
      render::AppendRobotDrawItems(
          *robot_, scene::ForwardKinematics(*robot_, overlay->q_ghost, scene_.robot.X_WB), 0,
          items);
      for (size_t i = first; i < items.size(); ++i) {
        items[i].rgba = Eigen::Vector4f(0.35f, 0.75f, 1.0f, 0.35f);
        items[i].textured = false;
      }
    }
    for (const Eigen::Vector3d& p : overlay->tool_path_W) {
      render::DrawItem d;
      d.mesh = path_marker_;
      d.X_WM = Eigen::Translation3d(p) * Eigen::Isometry3d::Identity();
      d.rgba = Eigen::Vector4f(1.0f, 0.72f, 0.1f, 1.0f);
      items.push_back(d);
    }
  }
  for (const FacetAxesOverlay& axes : all_axes) {
    // The axes as chains of small spheres (the renderer draws meshes, not lines).
    if (axes.mark_origin) {
      render::DrawItem c;
      c.mesh = cog_marker_;
      c.X_WM = Eigen::Translation3d(axes.cog_W) * Eigen::Isometry3d::Identity();
      c.rgba = Eigen::Vector4f(0.9f, 0.1f, 0.1f, 1.0f);
      items.push_back(c);
    }
    const Eigen::Vector4f colors[3] = {
        {0.95f, 0.15f, 0.15f, 1.0f}, {0.15f, 0.85f, 0.2f, 1.0f}, {0.2f, 0.35f, 1.0f, 1.0f}};
    for (int k = 0; k < 3; ++k) {
      const int steps = 10;
      for (int i = 1; i <= steps; ++i) {
        render::DrawItem d;
        d.mesh = axis_marker_;
        d.X_WM = Eigen::Translation3d(axes.cog_W + axes.axes_W.col(k).normalized() *
                                                       (axes.length_m * i / steps)) *
                 Eigen::Isometry3d::Identity();
        d.rgba = colors[k];
        items.push_back(d);
      }
    }
  }
  return items;
}

std::string Workstation::NextSnapshotId() {
  std::lock_guard<std::mutex> lock(mu_);
  char buf[16];
  std::snprintf(buf, sizeof buf, "%04llu", static_cast<unsigned long long>(++snapshot_counter_));
  return id_prefix_ + buf;
}

std::shared_ptr<const Snapshot> Workstation::TakeSnapshot(
    bool noise, const std::optional<std::string>& session_id, SnapshotTiming* timing) {
  const std::string id = NextSnapshotId();
  Snapshot snap;
  if (recorded_) {
    const auto t0 = Clock::now();
    {
      std::lock_guard<std::mutex> lock(recorded_mu_);
      snap = recorded_->Next();
    }
    if (timing != nullptr) timing->capture.total_ms = MsSince(t0);
  } else {
    uint64_t seed;
    {
      std::lock_guard<std::mutex> lock(mu_);
      seed = params_.seed + snapshot_counter_;
    }
    snap = camera_->Capture(CurrentDrawList(), CameraPose(), noise, seed,
                            timing != nullptr ? &timing->capture : nullptr);
  }
  snap.id = id;
  auto shared = std::make_shared<const Snapshot>(std::move(snap));
  const auto t_persist = Clock::now();
  Persist(*shared, session_id);
  if (timing != nullptr) timing->persist_ms = MsSince(t_persist);
  std::lock_guard<std::mutex> lock(mu_);
  pending_world_.emplace_back(shared, recorded_ ? std::vector<double>{} : q_);
  while (static_cast<int>(pending_world_.size()) > kPendingWorldFrames) pending_world_.pop_front();
  snapshots_.push_front(shared);
  while (static_cast<int>(snapshots_.size()) > params_.memory_snapshots) snapshots_.pop_back();
  return shared;
}

void Workstation::IntegratePending() {
  std::deque<std::pair<std::shared_ptr<const Snapshot>, std::vector<double>>> pending;
  {
    std::lock_guard<std::mutex> lock(mu_);
    pending.swap(pending_world_);
  }
  if (!world_model_) world_model_ = std::make_unique<perception::WorldModel>();
  for (const auto& [snap, q] : pending) {
    // A recorded frame's camera is not on this robot: nothing of it to filter out.
    const auto body = q.empty() ? std::vector<OrientedBox>{}
                                : scene::RobotBodyBoxes(*robot_, q, scene_.robot.X_WB, 0.02);
    world_last_ = world_model_->Update(*snap, body);
    ++world_frames_;
  }
}

Workstation::PerceivedWorld Workstation::Perceived() {
  std::lock_guard<std::mutex> world_lock(world_mu_);
  IntegratePending();
  PerceivedWorld out;
  out.supports = world_model_->supports();
  out.objects = world_model_->objects();
  out.occupied_voxels = world_model_->OccupiedVoxelCount();
  out.known_voxels = world_model_->KnownVoxels();
  out.voxel_m = world_model_->params().voxel_m;
  out.snapshots = world_frames_;
  out.last_update = world_last_;
  return out;
}

std::shared_ptr<const grasp::ObjectDatabase> Workstation::Models() const {
  std::call_once(models_once_, [this] {
    grasp::ObjectDatabaseParams params;
    params.grasp_cache_dir = params_.store != nullptr
                                 ? params_.store->data_dir() / "grasps"
                                 : std::filesystem::temp_directory_path() / "tandem-grasps";
    models_ = std::make_shared<const grasp::ObjectDatabase>(
        grasp::ObjectDatabase::FromScene(scene_, params));
  });
  return models_;
}

int Workstation::AddFitLocked(const grasp::ObjectDatabase& models, const std::string& model,
                              const Eigen::Isometry3d& X_WO, double fitness,
                              const std::string& snapshot_id) {
  const grasp::ObjectModel* m = models.Find(model);
  if (m == nullptr) {
    throw ServiceError(ErrorKind::kInfeasible, "model",
                       "the object database has no model '" + model + "'", "unknown_model");
  }
  IntegratePending();
  for (const auto& o : std::vector<perception::PerceivedObject>(world_model_->objects())) {
    if (o.model == model && (o.X_WO.translation() - X_WO.translation()).norm() < 0.05) {
      world_model_->RemoveObject(o.id);
    }
  }
  return world_model_->AddObject(task::PerceivedFit(*m, X_WO, fitness, snapshot_id));
}

int Workstation::AddFit(const std::string& model, const Eigen::Isometry3d& X_WO, double fitness,
                        const std::string& snapshot_id) {
  const auto models = Models();
  std::lock_guard<std::mutex> world_lock(world_mu_);
  return AddFitLocked(*models, model, X_WO, fitness, snapshot_id);
}

Workstation::PerceivedTarget Workstation::PerceiveFit(const std::string& model,
                                                      const Eigen::Isometry3d& X_WO, double fitness,
                                                      const std::string& snapshot_id) {
  const auto models = Models();
  std::lock_guard<std::mutex> world_lock(world_mu_);
  PerceivedTarget t;
  t.id = AddFitLocked(*models, model, X_WO, fitness, snapshot_id);
  t.world = std::make_shared<const task::PlanningWorld>(
      task::PlanningWorldFrom(*world_model_, *models, scene_.robot));
  return t;
}

std::shared_ptr<const task::PlanningWorld> Workstation::PlanningWorldNow() {
  const auto models = Models();
  std::lock_guard<std::mutex> world_lock(world_mu_);
  IntegratePending();
  return std::make_shared<const task::PlanningWorld>(
      task::PlanningWorldFrom(*world_model_, *models, scene_.robot));
}

double Workstation::UnknownFraction(const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W) {
  std::lock_guard<std::mutex> world_lock(world_mu_);
  IntegratePending();
  return world_model_->UnknownFraction(min_W, max_W);
}

bool Workstation::MoveObject(int id, const Eigen::Isometry3d& X_WO) {
  std::lock_guard<std::mutex> world_lock(world_mu_);
  return world_model_ && world_model_->MoveObject(id, X_WO);
}

bool Workstation::ForgetObject(int id) {
  std::lock_guard<std::mutex> world_lock(world_mu_);
  return world_model_ && world_model_->RemoveObject(id);
}

void Workstation::Persist(const Snapshot& snap, const std::optional<std::string>& session_id) {
  if (params_.store == nullptr) return;
  // Files first, record last: a record always points at complete files.
  sensor::WriteSnapshotFiles(snap, params_.store->SnapshotDir(snap.id));
  store::SnapshotRecord rec;
  rec.id = snap.id;
  rec.session_id = session_id;
  rec.time_unix_ms = snap.time_unix_ms;
  rec.source = snap.source;
  rec.width = snap.intrinsics.width;
  rec.height = snap.intrinsics.height;
  rec.intrinsics_json = IntrinsicsJson(snap.intrinsics);
  rec.X_WC_json = PoseJson(snap.X_WC);
  rec.files_dir = store::Store::SnapshotFilesDir(snap.id);
  params_.store->RecordSnapshot(rec);
}

std::shared_ptr<const Snapshot> Workstation::FindSnapshot(const std::string& id) const {
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (const auto& s : snapshots_) {
      if (s->id == id) return s;
    }
  }
  if (params_.store == nullptr) return nullptr;
  const auto rec = params_.store->GetSnapshot(id);
  if (!rec) return nullptr;
  return std::make_shared<const Snapshot>(
      sensor::ReadSnapshotFiles(params_.store->data_dir() / rec->files_dir));
}

std::optional<std::vector<SnapshotSummary>> Workstation::ListSnapshots(
    int limit, const std::optional<std::string>& before) const {
  std::vector<SnapshotSummary> out;  // newest first, reversed at the end
  if (params_.store != nullptr) {
    store::SnapshotPageQuery q;
    q.limit = limit;
    q.before = before;
    const auto page = params_.store->ListSnapshotPage(q);
    if (!page) return std::nullopt;
    for (const auto& r : *page) out.push_back({r.id, r.time_unix_ms, r.source, r.width, r.height});
  } else {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = snapshots_.begin();  // newest first
    if (before) {
      it = std::find_if(it, snapshots_.end(), [&](const auto& s) { return s->id == *before; });
      if (it == snapshots_.end()) return std::nullopt;
      ++it;
    }
    for (; it != snapshots_.end() && static_cast<int>(out.size()) < limit; ++it) {
      const auto& s = **it;
      out.push_back({s.id, s.time_unix_ms, s.source, s.intrinsics.width, s.intrinsics.height});
    }
  }
  std::reverse(out.begin(), out.end());
  return out;
}

std::vector<uint8_t> Workstation::RenderViewJpeg(const OrbitViewRequest& request,
                                                 FrameTiming* timing) {
  CheckRange("azimuth_deg", request.azimuth_deg, -3600, 3600);
  CheckRange("elevation_deg", request.elevation_deg, -89, 89);
  CheckRange("distance_m", request.distance_m, 0.2, 20);
  CheckRange("width", request.width, 64, 1920);
  CheckRange("height", request.height, 48, 1440);
  CheckRange("quality", request.jpeg_quality, 1, 100);
  const auto t0 = Clock::now();
  const Eigen::Vector3d target = request.target_W.value_or(scene_.table.X_WT.translation());
  render::RenderRequest rr;
  rr.camera.intrinsics =
      CameraIntrinsics::FromHorizontalFov(request.width, request.height, 55.0 * M_PI / 180);
  rr.camera.X_WC = OrbitPose(target, request.azimuth_deg * M_PI / 180,
                             request.elevation_deg * M_PI / 180, request.distance_m);
  rr.camera.near_m = 0.02;
  rr.camera.far_m = 50;
  rr.want_depth = false;
  rr.want_labels = false;
  std::vector<FacetAxesOverlay> axes;
  if (request.facet_axes) axes.push_back(*request.facet_axes);
  if (request.robot_frames) {
    for (const auto& f : RobotFrames()) axes.push_back(f);
  }
  return RenderJpeg(rr, request.jpeg_quality, t0, timing, /*with_overlay=*/true, axes);
}

std::vector<uint8_t> Workstation::RenderLiveJpeg(int jpeg_quality, FrameTiming* timing) {
  const auto t0 = Clock::now();
  if (recorded_) {
    Snapshot snap;
    {
      std::lock_guard<std::mutex> lock(recorded_mu_);
      snap = recorded_->Load(0);
    }
    std::vector<uint8_t> jpeg = EncodeJpeg(snap.color, jpeg_quality);
    if (timing != nullptr) timing->total_ms = MsSince(t0);
    return jpeg;
  }
  render::RenderRequest rr;
  rr.camera.intrinsics = camera_->params().intrinsics;
  rr.camera.X_WC = CameraPose();
  rr.camera.near_m = camera_->params().near_m;
  rr.camera.far_m = camera_->params().far_m;
  rr.want_depth = false;
  rr.want_labels = false;
  return RenderJpeg(rr, jpeg_quality, t0, timing);
}

std::vector<uint8_t> Workstation::RenderJpeg(const render::RenderRequest& request, int quality,
                                             std::chrono::steady_clock::time_point t0,
                                             FrameTiming* timing, bool with_overlay,
                                             const std::vector<FacetAxesOverlay>& axes) {
  const std::vector<render::DrawItem> items = CurrentDrawList(with_overlay, axes);
  struct Result {
    std::vector<uint8_t> jpeg;
    render::RenderTiming timing;
    double encode_ms = 0;
  };
  // Encode on the render thread, from an output buffer it keeps: one hop and no image copy.
  Result result = render_
                      ->Submit([&](render::Renderer& r) {
                        thread_local render::RenderOutput out;
                        r.Render(items, request, out);
                        const auto t_enc = Clock::now();
                        Result res{EncodeJpeg(out.color, quality), r.last_timing()};
                        res.encode_ms = MsSince(t_enc);
                        return res;
                      })
                      .get();
  if (timing != nullptr) {
    timing->render_ms = result.timing.draw_ms;
    timing->readback_ms = result.timing.readback_ms;
    timing->encode_ms = result.encode_ms;
    timing->total_ms = MsSince(t0);
  }
  return std::move(result.jpeg);
}

}  // namespace tandem::app
