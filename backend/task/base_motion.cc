// PickRunner's base and head: drives of the holonomic base (to a pose, or to where an object
// can be grasped), the drive before a pick, and head motions that look at a point.
#include <algorithm>
#include <cmath>

#include "scene/kinematics.h"
#include "task/internal_pick_runner.h"

namespace tandem::task {

using internal::Candidate;
using internal::Clock;
using internal::Wrapped;
using planning::ContactMode;

int PickRunner::Impl::ReachableGrasps(const std::vector<Candidate>& cands,
                                      const std::vector<double>& q_at) {
  // The pick's own planning from the candidate pose: IK at the grasp, approach, lift, and the
  // free path there.
  int n = 0;
  const int most = std::min<int>(cands.size(), 48);
  for (int i = 0; i < most && n < p.base.enough_grasps; ++i) {
    if (cancel.cancelled()) break;
    std::vector<double> qs = q_at;
    qs[finger_q] = std::min(finger_upper, 0.5 * cands[i].opening_m);
    n += planner->PlanGraspApproach(qs, cands[i].X_WG, Validity(), cancel).ok() ? 1 : 0;
  }
  return n;
}

std::optional<planning::BasePath> PickRunner::Impl::PlanReachDrive(const DriveRequest& r,
                                                                   DriveOutcome& d) {
  // The grasps where physics holds the object, the fingers pre-shaped as for the first.
  PickRequest pick;
  if (perceived) {
    pick.perceived_object = planning->object_ids[plan_target];
  } else {
    pick.object = scene.objects[target].name;
    pick.X_WO_perceived = r.X_WO_perceived;
  }
  std::string error;
  const std::vector<Candidate> cands = Candidates(pick, error);
  std::vector<Eigen::Isometry3d> X_WG;
  X_WG.reserve(cands.size());
  for (const Candidate& c : cands) X_WG.push_back(c.X_WG);
  std::vector<double> q = Now();
  if (!cands.empty()) q[finger_q] = std::min(finger_upper, 0.5 * cands.front().opening_m);
  const planning::BasePlacement placement =
      cands.empty()
          ? planning::BasePlacement{}
          : base->FindPlacement(
                q, PlanScene().table,
                (r.X_WO_perceived && !perceived ? *r.X_WO_perceived : BelievedTargetPose())
                    .translation(),
                X_WG, Validity(), cancel,
                [&](const std::vector<double>& q_at) { return ReachableGrasps(cands, q_at); });
  d.grasps_reachable = placement.grasps_reachable;
  if (!placement.ok()) {
    d.status = cancel.cancelled() ? DriveStatus::kCancelled : DriveStatus::kUnreachable;
    d.reason = cands.empty() ? error : placement.reason;
    return std::nullopt;
  }
  d.target = placement.pose;
  // Checked again from the robot as it stands (the search pre-shaped the fingers).
  ApplyMode(ContactMode::kFree);
  return base->PlanPath(Now(), placement.pose, Validity(), cancel);
}

void PickRunner::Impl::FollowDrive(const planning::BasePath& path, DriveOutcome& d) {
  const double sim0 = world->time_s();
  const bool ran = path.status != planning::BasePathStatus::kCancelled &&
                   (path.trajectory.duration_s() == 0 || Follow(base->space(), path.trajectory));
  d.sim_time_s = world->time_s() - sim0;
  if (!ran || cancel.cancelled()) {
    d.status = DriveStatus::kCancelled;
    d.reason = "cancelled while the base drove";
  } else if (!path.ok()) {
    d.status = DriveStatus::kBlocked;
    d.reason = path.reason;
    sim::CollisionReport report;
    checker->InCollision(path.q_blocked, p.base.drive_padding_m, &report);
    for (const auto& pair : report.pairs) d.reason += " [" + pair.a + " - " + pair.b + "]";
    d.reason += "; stopped at its last free state";
  } else {
    d.status = DriveStatus::kDone;
  }
}

DriveOutcome PickRunner::Impl::DriveTo(const DriveRequest& r) {
  const auto t0 = Clock::now();
  DriveOutcome d;
  std::vector<MinorCollision>* outer = contacts;
  contacts = &d.contacts;
  activity = "drive";
  const planning::BasePose start = base->Pose(Now());
  d.base = Wrapped(start);
  SyncChecker();
  ApplyMode(ContactMode::kFree);
  std::optional<planning::BasePath> path;
  if (r.base) {
    d.target = *r.base;
    path = base->PlanPath(Now(), *r.base, Validity(), cancel);
  } else {
    path = PlanReachDrive(r, d);
  }
  d.plan_s = SecondsSince(t0);
  if (path) {
    d.method = path->method;
    FollowDrive(*path, d);
  }
  const planning::BasePose end = base->Pose(Now());
  d.base = Wrapped(end);
  d.distance_m = std::hypot(end.x_m - start.x_m, end.y_m - start.y_m);
  d.turn_rad = std::abs(planning::WrapAngle(end.theta_rad - start.theta_rad));
  d.wall_s = SecondsSince(t0);
  activity.clear();
  contacts = outer;
  return d;
}

bool PickRunner::Impl::DriveForPick(PickOutcome& o,
                                    const std::optional<Eigen::Isometry3d>& X_WO_perceived) {
  DriveRequest r;
  if (perceived) {
    r.reach_perceived = planning->object_ids[plan_target];
  } else {
    r.reach_object = scene.objects[target].name;
    r.X_WO_perceived = X_WO_perceived;
  }
  DriveOutcome d = DriveTo(r);
  o.minor_collisions.insert(o.minor_collisions.end(), d.contacts.begin(), d.contacts.end());
  o.drove = d.distance_m > 0 || d.turn_rad > 0;
  o.drive = d;
  if (d.success()) return true;
  o.status =
      d.status == DriveStatus::kCancelled ? PickStatus::kCancelled : PickStatus::kUnreachable;
  o.reason = "drive: " + d.reason;
  return false;
}

DriveOutcome PickRunner::Drive(const DriveRequest& request, const CancelToken& cancel,
                               const std::function<void(const PickProgress&)>& progress) {
  Impl& m = *impl_;
  DriveOutcome d;
  d.target = request.base.value_or(planning::BasePose{});
  if (!m.base) {
    d.status = DriveStatus::kInvalidRequest;
    d.reason = "drive: the robot has no base joints (PickRunnerParams.base.base_joints)";
    return d;
  }
  d.base = Wrapped(m.base->Pose(m.Now()));
  const int targets = (request.base ? 1 : 0) + (request.reach_object.empty() ? 0 : 1) +
                      (request.reach_perceived ? 1 : 0);
  if (targets != 1) {
    d.status = DriveStatus::kInvalidRequest;
    d.reason = "drive: give exactly one of base (x, y, theta), reach_object and reach_perceived";
    return d;
  }
  if (request.base && !(std::isfinite(request.base->x_m) && std::isfinite(request.base->y_m) &&
                        std::isfinite(request.base->theta_rad))) {
    d.status = DriveStatus::kInvalidRequest;
    d.reason = "base: x_m, y_m and theta_rad must be finite numbers";
    return d;
  }
  if (request.reach_perceived) {
    if (!m.planning || m.planning->FindId(*request.reach_perceived) < 0) {
      d.status = DriveStatus::kUnknownObject;
      d.reason = "reach_perceived: no perceived object " +
                 std::to_string(*request.reach_perceived) + " in the planning world";
      return d;
    }
    m.UsePlanning(request.reach_perceived);
  } else {
    m.UsePlanning(std::nullopt);
    m.target = request.base ? -1 : FindObject(request.reach_object);
  }
  if (!request.base && !request.reach_perceived && m.target < 0) {
    d.status = DriveStatus::kUnknownObject;
    d.reason =
        "reach_object: no object '" + request.reach_object + "' in scene '" + m.scene.name + "'";
    return d;
  }
  m.out = nullptr;
  m.cancel = cancel;
  m.progress = progress;
  Settle();
  m.touching.clear();
  return m.DriveTo(request);
}

HeadOutcome PickRunner::PointHead(const Eigen::Vector3d& p_W, const CancelToken& cancel,
                                  const std::function<void(const PickProgress&)>& progress) {
  Impl& m = *impl_;
  const auto t0 = Clock::now();
  HeadOutcome h;
  if (m.head_space.size() == 0) {
    h.status = HeadStatus::kInvalidRequest;
    h.reason = "head: the robot has no " + m.p.head.pan_joint + " and " + m.p.head.tilt_joint +
               " or no camera link " + m.scene.robot.camera_frame;
    return h;
  }
  if (!p_W.allFinite()) {
    h.status = HeadStatus::kInvalidRequest;
    h.reason = "p_W: the point must have finite coordinates";
    return h;
  }
  m.out = nullptr;
  m.UsePlanning(std::nullopt);
  m.target = -1;
  m.cancel = cancel;
  m.progress = progress;
  Settle();
  m.touching.clear();
  std::vector<MinorCollision> contacts;
  m.contacts = &contacts;
  m.activity = "head";
  const planning::HeadAim aim = planning::HeadAnglesToLookAt(
      *m.robot, m.Now(), m.scene.robot.X_WB, m.scene.robot.camera_frame, p_W, m.p.head);
  h.error_rad = aim.error_rad;
  h.reason = aim.reason;
  const double sim0 = m.world->time_s();
  if (aim.status == planning::HeadAimStatus::kUnreachable) {
    h.status = HeadStatus::kUnreachable;
  } else {
    const std::vector<std::vector<double>> path = {m.head_space.Extract(m.Now()),
                                                   {aim.pan_rad, aim.tilt_rad}};
    const auto trajectory =
        planning::Trajectory::FromPath(m.head_space, path, m.p.head_speed_scale);
    if (!m.Follow(m.head_space, trajectory)) {
      h.status = HeadStatus::kCancelled;
      h.reason = "cancelled while the head turned";
    } else {
      h.status = aim.ok() ? HeadStatus::kDone : HeadStatus::kOutOfLimits;
    }
  }
  const std::vector<double> q = m.head_space.Extract(m.Now());
  h.pan_rad = q[0];
  h.tilt_rad = q[1];
  h.sim_time_s = m.world->time_s() - sim0;
  h.wall_s = SecondsSince(t0);
  m.activity.clear();
  m.contacts = nullptr;
  return h;
}

planning::BasePose PickRunner::base_pose() const {
  return impl_->base ? Wrapped(impl_->base->Pose(impl_->Now())) : planning::BasePose{};
}

}  // namespace tandem::task
