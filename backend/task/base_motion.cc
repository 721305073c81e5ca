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

std::optional<planning::BasePath> PickRunner::Impl::PlanReachDrive(DriveOutcome& d) {
  // The target's grasps where the planning world has it, the fingers pre-shaped as for the first.
  PickRequest pick;
  pick.perceived_object = planning.object_ids[plan_target];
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
                q, PlanScene().table, BelievedTargetPose().translation(), X_WG, Validity(), cancel,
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
  const double sim0 = io->time_s();
  const bool ran = path.status != planning::BasePathStatus::kCancelled &&
                   (path.trajectory.duration_s() == 0 || Follow(base->space(), path.trajectory));
  d.sim_time_s = io->time_s() - sim0;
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
  ApplyMode(ContactMode::kFree);
  std::optional<planning::BasePath> path;
  if (r.base) {
    d.target = *r.base;
    path = base->PlanPath(Now(), *r.base, Validity(), cancel);
  } else {
    path = PlanReachDrive(d);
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

bool PickRunner::Impl::DriveForPick(PickOutcome& o) {
  DriveRequest r;
  r.reach_perceived = planning.object_ids[plan_target];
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
  if (request.base.has_value() == request.reach_perceived.has_value()) {
    d.status = DriveStatus::kInvalidRequest;
    d.reason = "drive: give exactly one of base (x, y, theta) and reach_perceived";
    return d;
  }
  if (request.base && !(std::isfinite(request.base->x_m) && std::isfinite(request.base->y_m) &&
                        std::isfinite(request.base->theta_rad))) {
    d.status = DriveStatus::kInvalidRequest;
    d.reason = "base: x_m, y_m and theta_rad must be finite numbers";
    return d;
  }
  m.UseTarget(request.reach_perceived);
  if (request.reach_perceived && m.plan_target < 0) {
    d.status = DriveStatus::kUnknownObject;
    d.reason = "reach_perceived: no object " + std::to_string(*request.reach_perceived) +
               " in the planning world";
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
  if (!p_W.allFinite()) {
    HeadOutcome h;
    h.status = HeadStatus::kInvalidRequest;
    h.reason = "p_W: the point must have finite coordinates";
    return h;
  }
  if (impl_->head_space.size() > 0) Settle();
  return impl_->HeadMotion(cancel, progress, [&](Impl& m, HeadOutcome& h) { m.TurnHead(p_W, h); });
}

HeadOutcome PickRunner::SetHead(double pan_rad, double tilt_rad, const CancelToken& cancel,
                                const std::function<void(const PickProgress&)>& progress) {
  if (!std::isfinite(pan_rad) || !std::isfinite(tilt_rad)) {
    HeadOutcome h;
    h.status = HeadStatus::kInvalidRequest;
    h.reason = std::string(std::isfinite(pan_rad) ? "tilt_rad" : "pan_rad") + ": must be finite";
    return h;
  }
  if (impl_->head_space.size() > 0) Settle();
  return impl_->HeadMotion(cancel, progress, [&](Impl& m, HeadOutcome& h) {
    const planning::JointSpace& hs = m.head_space;
    const double p = std::clamp(pan_rad, hs.lower[0], hs.upper[0]);
    const double t = std::clamp(tilt_rad, hs.lower[1], hs.upper[1]);
    const bool clamped = p != pan_rad || t != tilt_rad;
    if (clamped) {
      h.reason = "head: clamped to the joint limits (pan " + std::to_string(p) + ", tilt " +
                 std::to_string(t) + " rad)";
    }
    m.MoveHeadTo(p, t, !clamped, h);
  });
}

HeadOutcome PickRunner::Impl::HeadMotion(
    const CancelToken& cancel_token, const std::function<void(const PickProgress&)>& on_progress,
    const std::function<void(Impl&, HeadOutcome&)>& move) {
  const auto t0 = Clock::now();
  HeadOutcome h;
  if (head_space.size() == 0) {
    h.status = HeadStatus::kInvalidRequest;
    h.reason = "head: the robot has no " + p.head.pan_joint + " and " + p.head.tilt_joint +
               " or no camera link " + placement.camera_frame;
    return h;
  }
  out = nullptr;
  UseTarget(std::nullopt);
  cancel = cancel_token;
  progress = on_progress;
  touching.clear();
  std::vector<MinorCollision> head_contacts;
  contacts = &head_contacts;
  activity = "head";
  const double sim0 = io->time_s();
  move(*this, h);
  h.sim_time_s = io->time_s() - sim0;
  h.wall_s = SecondsSince(t0);
  activity.clear();
  contacts = nullptr;
  return h;
}

void PickRunner::Impl::TurnHead(const Eigen::Vector3d& p_W, HeadOutcome& h) {
  const planning::HeadAim aim = planning::HeadAnglesToLookAt(*robot, Now(), placement.X_WB,
                                                             placement.camera_frame, p_W, p.head);
  h.error_rad = aim.error_rad;
  h.reason = aim.reason;
  if (aim.status == planning::HeadAimStatus::kUnreachable) {
    h.status = HeadStatus::kUnreachable;
    const std::vector<double> q = head_space.Extract(Now());
    h.pan_rad = q[0];
    h.tilt_rad = q[1];
    return;
  }
  MoveHeadTo(aim.pan_rad, aim.tilt_rad, aim.ok(), h);
}

void PickRunner::Impl::MoveHeadTo(double pan_rad, double tilt_rad, bool exact, HeadOutcome& h) {
  const std::vector<std::vector<double>> path = {head_space.Extract(Now()), {pan_rad, tilt_rad}};
  const auto trajectory = planning::Trajectory::FromPath(head_space, path, p.head_speed_scale);
  if (!Follow(head_space, trajectory)) {
    h.status = HeadStatus::kCancelled;
    h.reason = "cancelled while the head turned";
  } else {
    h.status = exact ? HeadStatus::kDone : HeadStatus::kOutOfLimits;
  }
  const std::vector<double> q = head_space.Extract(Now());
  h.pan_rad = q[0];
  h.tilt_rad = q[1];
}

bool PickRunner::Impl::LookFirst(PickOutcome& o) {
  const int t = PlanTarget();
  if (!look.unknown_fraction || !look.look || head_space.size() == 0 || t < 0) return true;
  // Where the arm will move for this pick: around the target, from its foot to above its top.
  const scene::SceneObject& obj = PlanScene().objects[t];
  Eigen::AlignedBox3d box;
  for (const auto& v : obj.mesh->positions) box.extend(obj.X_WO * v.cast<double>());
  const Eigen::Vector3d grow(p.look_margin_m, p.look_margin_m, 0.0);
  const Eigen::Vector3d min_W = box.min() - grow;
  const Eigen::Vector3d max_W = box.max() + grow + Eigen::Vector3d(0, 0, p.look_above_m);
  LookOutcome l;
  l.unknown_before = look.unknown_fraction(min_W, max_W);
  if (l.unknown_before <= p.look_unknown_fraction) {
    o.look = l;
    return true;
  }
  // Unknown: the head turns to the region and the robot takes a frame before it moves there.
  const auto t0 = Clock::now();
  const double sim0 = io->time_s();
  activity = "look";
  TurnHead(0.5 * (min_W + max_W), l.head);
  l.head.sim_time_s = io->time_s() - sim0;
  l.head.wall_s = SecondsSince(t0);
  activity.clear();
  if (l.head.status == HeadStatus::kCancelled) {
    o.look = l;
    return false;
  }
  const int id = planning.object_ids[t];
  if (std::optional<PlanningWorld> w = look.look(Now()); w && w->FindId(id) >= 0) {
    owner->SetPlanningWorld(std::move(*w));
    UseTarget(id);
    l.looked = true;
    l.unknown_after = look.unknown_fraction(min_W, max_W);
  }
  o.look = l;
  return true;
}

std::vector<double> PickRunner::joint_positions() const { return impl_->Now(); }

planning::BasePose PickRunner::base_pose() const {
  return impl_->base ? Wrapped(impl_->base->Pose(impl_->Now())) : planning::BasePose{};
}

}  // namespace tandem::task
