// Paper 002's fetch from the back row: the stages of FetchBack::Run (search, neck, select,
// rotate or remove, resegment, pick), each a motion of the PickRunner judged by physics.
#include "task/fetch_back.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/stopwatch.h"
#include "scene/kinematics.h"
#include "task/internal_fetch.h"

namespace tandem::task {
namespace {

using perception::TableObject;
using perception::TableRow;
using perception::TableScene;

const TableObject* FindObject(const TableScene& s, int id) {
  for (const auto& o : s.objects) {
    if (o.id == id) return &o;
  }
  return nullptr;
}

/** One fetch: its state across the stages. */
class FetchRun {
 public:
  FetchRun(PickRunner& runner, const FrameSource& frames, const FetchParams& p,
           const FetchRequest& request, const CancelToken& cancel,
           const std::function<void(const FetchProgress&)>& progress)
      : runner_(runner),
        frames_(frames),
        p_(p),
        r_(request),
        cancel_(cancel),
        progress_(progress),
        stage_count_(static_cast<int>(FetchStages(request).size())) {}

  FetchOutcome Go();

 private:
  /** Runs one stage: `body` returns false with o_.status and o_.reason set when the fetch ends. */
  bool Stage(const std::string& name, const std::function<bool()>& body);
  /** A frame at the robot's joints now, analysed; nullopt (o_ set) when none came. */
  std::optional<TableScene> Look();
  bool Search();
  bool Neck();
  bool Select();
  bool Approach();
  bool Rotate();
  /** Runs a base drive to `target` (stage `what`); its contacts join the fetch's. */
  bool DriveBase(const planning::BasePose& target, const char* what,
                 std::optional<DriveOutcome>& slot);
  /** The base's frame in the world (its joints on the robot's placement). */
  Eigen::Isometry3d BaseFrame() const;
  bool Remove();
  bool Resegment();
  bool Pick();
  /** Runs a pick of `id` planned on `world` with grasp X_WG; the contacts join the fetch's. */
  PickOutcome RunPick(PlanningWorld world, int id, const Eigen::Isometry3d& X_WG,
                      std::optional<Eigen::Vector2d> place_xy_W);
  PlanningWorld WorldOf(const TableScene& scene) const {
    return PlanningWorldFromTable(scene, runner_.scene().robot, p_.table_thickness_m);
  }
  bool Fail(FetchStatus status, const std::string& reason) {
    o_.status = status;
    o_.reason = reason;
    return false;
  }
  std::function<void(const PickProgress&)> MotionProgress();
  Eigen::Vector3d Shoulder() const;

  PickRunner& runner_;
  const FrameSource& frames_;
  const FetchParams& p_;
  const FetchRequest& r_;
  CancelToken cancel_;
  const std::function<void(const FetchProgress&)>& progress_;
  FetchOutcome o_;
  std::string stage_;
  int stage_index_ = 0;
  int stage_count_;  ///< FetchStages of the request, then of the chosen strategy
};

std::function<void(const PickProgress&)> FetchRun::MotionProgress() {
  if (!progress_) return {};
  return [this](const PickProgress& m) {
    progress_({stage_, stage_index_, stage_count_, o_.strategy, m});
  };
}

bool FetchRun::Stage(const std::string& name, const std::function<bool()>& body) {
  if (cancel_.cancelled()) return Fail(FetchStatus::kCancelled, "cancelled before " + name);
  stage_ = name;
  if (progress_) progress_({stage_, stage_index_, stage_count_, o_.strategy, {}});
  FetchStage st;
  st.name = name;
  const auto t0 = SteadyClock::now();
  const double sim0 = runner_.world().time_s();
  const bool ok = body();
  st.wall_s = SecondsSince(t0);
  st.sim_time_s = runner_.world().time_s() - sim0;
  if (!ok && cancel_.cancelled()) {
    o_.status = FetchStatus::kCancelled;
    if (o_.reason.empty()) o_.reason = "cancelled during " + name;
  }
  st.status = ok                                     ? PhaseStatus::kDone
              : o_.status == FetchStatus::kCancelled ? PhaseStatus::kCancelled
                                                     : PhaseStatus::kFailed;
  if (!ok) st.reason = o_.reason;
  o_.stages.push_back(std::move(st));
  ++stage_index_;
  return ok;
}

std::optional<TableScene> FetchRun::Look() {
  const std::optional<Snapshot> snap = frames_(runner_.joint_positions());
  if (!snap) {
    Fail(FetchStatus::kNoTable, "no frame came from the camera");
    return std::nullopt;
  }
  return perception::AnalyseTable(*snap, /*has_base_frame=*/true, p_.table);
}

bool FetchRun::Search() {
  o_.search_tilt_rad = p_.neck.search_tilt_rad;
  const HeadOutcome h = runner_.SetHead(0, p_.neck.search_tilt_rad, cancel_, MotionProgress());
  if (h.status == HeadStatus::kCancelled) return Fail(FetchStatus::kCancelled, h.reason);
  const std::optional<TableScene> t = Look();
  if (!t) return false;
  if (!t->table_found || !t->table_height_m) {
    return Fail(FetchStatus::kNoTable, "search frame: " + t->reason);
  }
  o_.table_height_m = t->table_height_m;
  o_.table_inliers = t->table_inliers;
  return true;
}

bool FetchRun::Neck() {
  o_.neck_angle_rad = perception::NeckAngle(*o_.table_height_m, p_.neck);
  const HeadOutcome h = runner_.SetHead(0, *o_.neck_angle_rad, cancel_, MotionProgress());
  if (h.status == HeadStatus::kCancelled) return Fail(FetchStatus::kCancelled, h.reason);
  std::optional<TableScene> t = Look();
  if (!t) return false;
  if (!t->table_found) return Fail(FetchStatus::kNoTable, "neck frame: " + t->reason);
  o_.scene = std::move(*t);
  return true;
}

bool FetchRun::Select() {
  const TableScene& s = o_.scene;
  std::vector<const TableObject*> matches;
  for (const auto& ob : s.objects) {
    if (r_.target.Matches(ob)) matches.push_back(&ob);
  }
  const bool seen = !matches.empty();
  if (r_.strategy) {
    o_.strategy = *r_.strategy;
  } else {
    const std::optional<int> s_auto = perception::ChooseStrategy(*o_.table_height_m);
    if (!s_auto) {
      return Fail(FetchStatus::kOutOfRange, "eq. (1) has no strategy for a table of " +
                                                std::to_string(*o_.table_height_m) +
                                                " m (it covers up to 1.00 m)");
    }
    o_.strategy_auto = true;
    // The third strategy is the one for a hidden target (section 5.4), whatever the height.
    o_.strategy = !seen && r_.behind ? 3 : *s_auto;
  }
  FetchRequest chosen = r_;
  chosen.strategy = o_.strategy;
  stage_count_ = static_cast<int>(FetchStages(chosen).size());
  runner_.SetPlanningWorld(WorldOf(s));  // what the base drives plan against
  if (seen) o_.target_id = matches.front()->id;
  if (o_.strategy == 3 && !seen) {
    if (!r_.behind) {
      return Fail(FetchStatus::kTargetNotFound, "no " + r_.target.Describe() +
                                                    " in view, and no front object named to look "
                                                    "behind (FetchRequest::behind)");
    }
    for (const auto& ob : s.objects) {
      if (ob.row == TableRow::kFront && r_.behind->Matches(ob)) {
        o_.blocker_id = ob.id;
        break;
      }
    }
    if (o_.blocker_id == 0) {
      return Fail(FetchStatus::kTargetNotFound,
                  "no " + r_.behind->Describe() + " in the front row to look behind");
    }
    return true;
  }
  if (!seen) {
    return Fail(FetchStatus::kTargetNotFound, "no " + r_.target.Describe() + " in view (" +
                                                  std::to_string(s.objects.size()) +
                                                  " objects seen)");
  }
  if (o_.strategy >= 2) o_.blocker_id = perception::BlockingObject(s, o_.target_id).value_or(0);
  return true;
}

Eigen::Vector3d FetchRun::Shoulder() const {
  const scene::RobotModel& robot = runner_.robot();
  const std::vector<double> q = runner_.joint_positions();
  const auto& joints = runner_.params().plan.arm_joints;
  const std::optional<int> j = joints.empty() ? std::nullopt : robot.FindJoint(joints.front());
  const Eigen::Isometry3d& X_WB = runner_.scene().robot.X_WB;
  if (!j) return X_WB.translation();
  const auto poses = scene::ForwardKinematics(robot, q, X_WB);
  return poses[static_cast<size_t>(robot.joints()[static_cast<size_t>(*j)].child_link)]
      .translation();
}

Eigen::Isometry3d FetchRun::BaseFrame() const {
  const planning::BasePose b = runner_.base_pose();
  return runner_.scene().robot.X_WB * Eigen::Translation3d(b.x_m, b.y_m, 0) *
         Eigen::AngleAxisd(b.theta_rad, Eigen::Vector3d::UnitZ());
}

bool FetchRun::DriveBase(const planning::BasePose& target, const char* what,
                         std::optional<DriveOutcome>& slot) {
  DriveRequest d;
  d.base = target;
  slot = runner_.Drive(d, cancel_, MotionProgress());
  for (const auto& c : slot->contacts) o_.minor_collisions.push_back(c);
  if (slot->status == DriveStatus::kCancelled) return Fail(FetchStatus::kCancelled, slot->reason);
  if (!slot->success())
    return Fail(FetchStatus::kPickFailed, std::string(what) + ": " + slot->reason);
  return true;
}

bool FetchRun::Approach() {
  // Straight ahead until the base's front is table_standoff_m from the seen top's near edge.
  const TableScene& s = o_.scene;
  if (s.seen_top_T.isEmpty()) return true;
  const Eigen::Isometry3d X_WB = BaseFrame();
  const Eigen::Vector3d ahead = X_WB.linear().col(0);
  double near = 1e9;  // the nearest seen corner of the top, along the base's heading
  for (const auto corner : {Eigen::AlignedBox2d::BottomLeft, Eigen::AlignedBox2d::BottomRight,
                            Eigen::AlignedBox2d::TopLeft, Eigen::AlignedBox2d::TopRight}) {
    const Eigen::Vector2d c = s.seen_top_T.corner(corner);
    const Eigen::Vector3d c_W = s.X_WT * Eigen::Vector3d(c.x(), c.y(), 0);
    near = std::min(near, (c_W - X_WB.translation()).dot(ahead));
  }
  const double d = std::clamp(near - p_.base_front_m - p_.table_standoff_m, 0.0, p_.max_approach_m);
  if (d < 0.005) return true;
  const planning::BasePose b = runner_.base_pose();
  // BasePose is in the model-root frame, whose heading is the base's at theta.
  return DriveBase(
      {b.x_m + d * std::cos(b.theta_rad), b.y_m + d * std::sin(b.theta_rad), b.theta_rad},
      "approach", o_.approach);
}

bool FetchRun::Rotate() {
  // Turn the base about its centre so that the target lies straight ahead of the shoulder
  // (the arm is mounted off the centre line): in the base frame, the target's y after the
  // turn equals the shoulder's.
  const TableObject& t = *FindObject(o_.scene, o_.target_id);
  const Eigen::Isometry3d X_BW = BaseFrame().inverse();
  const Eigen::Vector3d t_B = X_BW * t.footprint_center_W;
  const Eigen::Vector3d s_B = X_BW * Shoulder();
  const double rho = t_B.head<2>().norm();
  if (rho <= std::abs(s_B.y()) + 1e-3) return true;  // nothing to turn to
  const double phi = std::atan2(t_B.y(), t_B.x()) - std::asin(s_B.y() / rho);
  const planning::BasePose b = runner_.base_pose();
  return DriveBase({b.x_m, b.y_m, b.theta_rad + phi}, "rotate", o_.rotate);
}

PickOutcome FetchRun::RunPick(PlanningWorld world, int id, const Eigen::Isometry3d& X_WG,
                              std::optional<Eigen::Vector2d> place_xy_W) {
  runner_.SetPlanningWorld(std::move(world));
  PickRequest pr;
  pr.perceived_object = id;
  pr.X_WG = X_WG;
  pr.opening_m = p_.opening_m;
  pr.single_attempt = true;
  pr.place_xy_W = place_xy_W;
  pr.seed = r_.seed;
  PickOutcome out = runner_.Run(pr, cancel_, MotionProgress());
  for (const auto& c : out.minor_collisions) o_.minor_collisions.push_back(c);
  for (const auto& m : out.major_collisions) o_.major_collisions.push_back(m);
  return out;
}

bool FetchRun::Remove() {
  if (o_.blocker_id == 0) return true;  // nothing in front of it
  const TableObject& b = *FindObject(o_.scene, o_.blocker_id);
  const TableObject* t = FindObject(o_.scene, o_.target_id);
  const std::vector<Eigen::Vector2d> places = internal::FreePlaces(o_.scene, b, t ? *t : b, p_);
  if (places.empty()) {
    return Fail(FetchStatus::kRemovalFailed,
                "no free place on the table's near edge for the " + b.color + " " + b.kind);
  }
  o_.removal = RunPick(WorldOf(o_.scene), b.id, internal::SideGrasp(o_.scene, b, Shoulder(), p_),
                       places.front());
  if (o_.removal->status == PickStatus::kCancelled) {
    return Fail(FetchStatus::kCancelled, o_.removal->reason);
  }
  // The robot goes on once it has let go of the object where it planned to: whether it then
  // stood or toppled is the judge's to say (a major collision), not something the robot saw.
  const PickStatus st = o_.removal->status;
  // The pick's judge already counts a target it knocked over among its major collisions: the
  // toppled put-down is one collision, not two.
  const auto& counted = o_.removal->major_collisions;
  if (st == PickStatus::kPlaceFailed && !o_.removal->upright &&
      std::find(counted.begin(), counted.end(), o_.removal->object) == counted.end()) {
    o_.major_collisions.push_back(o_.removal->object + " (put down, toppled)");
  }
  if (st != PickStatus::kSuccess && st != PickStatus::kPlaceFailed) {
    return Fail(FetchStatus::kRemovalFailed,
                std::string(StatusName(o_.removal->status)) + ": " + o_.removal->reason);
  }
  return true;
}

bool FetchRun::Resegment() {
  std::optional<TableScene> t = Look();
  if (!t) return false;
  if (!t->table_found) return Fail(FetchStatus::kNoTable, "after the removal: " + t->reason);
  // The target stands on the removed object's line of sight: the back object nearest to its
  // sideways position (the paper uses the y axis), within line_of_sight_m.
  const TableObject& b = *FindObject(o_.scene, o_.blocker_id);
  const TableObject* best = nullptr;
  for (const auto& ob : t->objects) {
    const double dy = std::abs(ob.footprint_center_T.y() - b.footprint_center_T.y());
    if (ob.forward_m <= b.forward_m || dy > p_.line_of_sight_m) continue;
    if (!best || dy < std::abs(best->footprint_center_T.y() - b.footprint_center_T.y())) best = &ob;
  }
  o_.rescene = std::move(*t);
  if (!best) {
    return Fail(
        FetchStatus::kTargetNotFound,
        "after the removal, nothing stands behind where the " + b.color + " " + b.kind + " stood");
  }
  o_.target_id = best->id;
  return true;
}

bool FetchRun::Pick() {
  const TableScene& s = o_.rescene ? *o_.rescene : o_.scene;
  const TableObject& t = *FindObject(s, o_.target_id);
  const Eigen::Isometry3d X_WG = o_.strategy == 1 ? internal::TopGrasp(s, t, *o_.table_height_m, p_)
                                                  : internal::SideGrasp(s, t, Shoulder(), p_);
  // Strategy 2 plans on the first segmentation with the removed object where the removal put it
  // (the runner's world after that pick); 3 on the new segmentation.
  PlanningWorld world = o_.strategy == 2 && o_.removal ? runner_.planning_world() : WorldOf(s);
  o_.pick = RunPick(std::move(world), t.id, X_WG, std::nullopt);
  o_.lifted = o_.pick->lifted;
  o_.placed = o_.pick->placed;
  o_.object = o_.pick->lifted ? o_.pick->object : "";
  if (o_.pick->status == PickStatus::kCancelled)
    return Fail(FetchStatus::kCancelled, o_.pick->reason);
  if (!o_.pick->lifted) {
    return Fail(FetchStatus::kPickFailed,
                std::string(StatusName(o_.pick->status)) + ": " + o_.pick->reason);
  }
  if (!o_.pick->success()) o_.reason = "lifted; then " + o_.pick->reason;
  return true;
}

FetchOutcome FetchRun::Go() {
  const auto t0 = SteadyClock::now();
  const double sim0 = runner_.world().time_s();
  o_.status = FetchStatus::kSuccess;
  bool ok = Stage("search", [&] { return Search(); }) && Stage("neck", [&] { return Neck(); }) &&
            Stage("select", [&] { return Select(); });
  // Strategy 1 reaches over the front row from above: the base drives up to the table and turns
  // (Fig. 7a, b). The side grasps of 2 and 3 need the room between the robot and the front row.
  if (ok && o_.strategy == 1) ok = Stage("approach", [&] { return Approach(); });
  if (ok && o_.strategy == 1) ok = Stage("rotate", [&] { return Rotate(); });
  if (ok && o_.strategy >= 2) ok = Stage("remove", [&] { return Remove(); });
  if (ok && o_.strategy == 3 && o_.removal) ok = Stage("resegment", [&] { return Resegment(); });
  if (ok) ok = Stage("pick", [&] { return Pick(); });
  o_.wall_s = SecondsSince(t0);
  o_.sim_time_s = runner_.world().time_s() - sim0;
  return o_;
}

}  // namespace

const char* StatusName(FetchStatus status) {
  switch (status) {
    case FetchStatus::kSuccess:
      return "success";
    case FetchStatus::kNoTable:
      return "no_table";
    case FetchStatus::kOutOfRange:
      return "out_of_range";
    case FetchStatus::kTargetNotFound:
      return "target_not_found";
    case FetchStatus::kRemovalFailed:
      return "removal_failed";
    case FetchStatus::kPickFailed:
      return "pick_failed";
    case FetchStatus::kCancelled:
      return "cancelled";
    case FetchStatus::kInvalidRequest:
      return "invalid_request";
  }
  return "?";
}

std::vector<std::string> FetchStages(const FetchRequest& request) {
  std::vector<std::string> s = {"search", "neck", "select"};
  const int k = request.strategy.value_or(3);
  if (k == 1) {
    s.insert(s.end(), {"approach", "rotate"});
  } else {
    s.push_back("remove");
    if (k == 3) s.push_back("resegment");
  }
  s.push_back("pick");
  return s;
}

FetchBack::FetchBack(PickRunner& runner, FrameSource frames, const FetchParams& params)
    : runner_(runner), frames_(std::move(frames)), params_(params) {
  params_.Validate();
  if (!frames_) throw std::invalid_argument("FetchBack: the frame source is empty");
}

FetchOutcome FetchBack::Run(const FetchRequest& request, const CancelToken& cancel,
                            const std::function<void(const FetchProgress&)>& progress) {
  if (request.strategy && (*request.strategy < 1 || *request.strategy > 3)) {
    FetchOutcome o;
    o.status = FetchStatus::kInvalidRequest;
    o.reason = "strategy: " + std::to_string(*request.strategy) + " is not 1, 2 or 3";
    return o;
  }
  FetchRun run(runner_, frames_, params_, request, cancel, progress);
  return run.Go();
}

}  // namespace tandem::task
