#include "app/pick_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <utility>

#include "app/internal_pick_runner.h"
#include "common/check.h"
#include "grasp/grasp_cache.h"
#include "scene/kinematics.h"
#include "sim/collision_checker.h"

namespace tandem::app {
namespace {

using internal::Candidate;
using internal::Clock;
using internal::Since;
using planning::ContactMode;
using planning::PickStage;

std::string StatusOf(planning::StagePlanStatus s) {
  return s == planning::StagePlanStatus::kPlanned ? "done" : planning::StagePlanStatusName(s);
}

planning::BasePose Wrapped(planning::BasePose b) {
  b.theta_rad = planning::WrapAngle(b.theta_rad);
  return b;
}

bool HasJoints(const scene::RobotModel& robot, const std::vector<std::string>& names) {
  return std::all_of(names.begin(), names.end(),
                     [&](const std::string& n) { return robot.FindJoint(n).has_value(); });
}

nlohmann::json BaseJson(const planning::BasePose& b) {
  return {{"x_m", b.x_m}, {"y_m", b.y_m}, {"theta_rad", planning::WrapAngle(b.theta_rad)}};
}

nlohmann::json DriveJson(const DriveOutcome& d) {
  nlohmann::json contacts = nlohmann::json::array();
  for (const auto& c : d.contacts) {
    contacts.push_back({{"link", c.link}, {"body", c.body}, {"time_s", c.time_s}});
  }
  return {{"status", d.status},
          {"success", d.success()},
          {"reason", d.reason},
          {"method", d.method},
          {"target", BaseJson(d.target)},
          {"base", BaseJson(d.base)},
          {"distance_m", d.distance_m},
          {"turn_rad", d.turn_rad},
          {"grasps_reachable", d.grasps_reachable},
          {"contacts", contacts},
          {"plan_ms", 1e3 * d.plan_s},
          {"sim_time_s", d.sim_time_s},
          {"wall_s", d.wall_s}};
}

}  // namespace

void PickRunner::Impl::ApplyMode(ContactMode m, const Eigen::Isometry3d& X_PO) {
  if (target < 0) {  // a drive to an explicit pose: no object the hand may touch
    mode = m;
    return;
  }
  const bool touch = m != ContactMode::kFree;
  for (const auto& link : p.gripper_links) checker->SetContactAllowed(target, link, touch);
  if (m == ContactMode::kCarrying && !attached) {
    checker->AttachObject(target, p.carry_link, X_PO);
    attached = true;
  } else if (m != ContactMode::kCarrying && attached) {
    checker->DetachObject(target);
    attached = false;
  }
  mode = m;
}

void PickRunner::Impl::SyncChecker() {
  const auto poses = world->ObjectPoses();
  for (size_t i = 0; i < poses.size(); ++i) checker->SetObjectPose(static_cast<int>(i), poses[i]);
}

planning::StageValidityFn PickRunner::Impl::Validity() {
  return [this](const std::vector<double>& q, ContactMode m, double padding_m) {
    // Carrying needs the object's pose in the hand, so it is set up before planning starts;
    // the other modes are switched here.
    if (m != mode && m != ContactMode::kCarrying) ApplyMode(m);
    return !checker->InCollision(q, padding_m);
  };
}

void PickRunner::Impl::RecordContacts() {
  std::set<std::pair<std::string, std::string>> now;
  const std::string* target_name = target >= 0 ? &scene.objects[target].name : nullptr;
  for (const auto& c : world->RobotContacts()) {
    if (target_name && c.body == *target_name) continue;
    std::pair<std::string, std::string> key{c.link, c.body};
    if (baseline_contacts.count(key)) continue;
    if (!touching.count(key) && contacts) {
      contacts->push_back({c.link, c.body, Label(), world->time_s()});
    }
    now.insert(std::move(key));
  }
  touching = std::move(now);
}

bool PickRunner::Impl::Tick(const std::vector<double>& q_cmd) {
  if (cancel.cancelled()) {
    // Freeze: the arm is commanded to stay where it is at this tick.
    world->SetJointTargets(world->joint_positions());
    return false;
  }
  world->SetJointTargets(q_cmd);
  world->Step(p.tick_s);
  RecordContacts();
  return true;
}

bool PickRunner::Impl::Follow(const planning::JointSpace& space,
                              const planning::Trajectory& trajectory) {
  const double duration = trajectory.duration_s();
  std::vector<double> q = Now();
  for (double t = p.tick_s; t < duration + p.hold_s + 0.5 * p.tick_s; t += p.tick_s) {
    space.Insert(trajectory.Sample(std::min(t, duration)).q, q);
    if (!Tick(q)) return false;
    if (progress) {
      progress({stage, std::min(1.0, t / std::max(duration, 1e-9)), world->time_s(), Label(),
                recovering});
    }
  }
  return true;
}

bool PickRunner::Impl::Execute(const planning::StagePlan& plan) {
  StageOutcome& so = Stage(plan.stage);
  stage = plan.stage;
  so.method = plan.method;
  so.plan_s = plan.ik_time_s + plan.plan_time_s;
  so.waypoints = static_cast<int>(plan.path.size());
  const auto t0 = Clock::now();
  const double sim0 = world->time_s();
  if (!Follow(planner->space(), plan.trajectory)) {
    so.status = "cancelled";
    so.reason = "cancelled during the motion";
    so.execute_s = world->time_s() - sim0;
    so.wall_s = Since(t0);
    return false;
  }
  so.status = "done";
  so.execute_s = world->time_s() - sim0;
  so.wall_s = Since(t0);
  so.object_p_W = world->ObjectPoses()[target].translation();
  return true;
}

bool PickRunner::Impl::MoveGripper(double finger_m) {
  const auto t0 = Clock::now();
  const double sim0 = world->time_s();
  StageOutcome& so = Stage(stage);
  if (so.method.empty()) so.method = "gripper";
  world->SetGripperTarget(finger_m);
  const std::vector<double> q = Now();
  double last = world->joint_positions()[finger_q];
  int still = 0;
  // Done when the fingers reach the command or stop (the force limit) for a few ticks.
  while (world->time_s() - sim0 < p.gripper_timeout_s && still < 6) {
    if (!Tick(q)) {
      so.status = "cancelled";
      so.reason = "cancelled while the gripper moved";
      return false;
    }
    const double f = world->joint_positions()[finger_q];
    still = std::abs(f - last) < 1e-5 ? still + 1 : 0;
    last = f;
    if (progress)
      progress({stage, (world->time_s() - sim0) / p.gripper_timeout_s, world->time_s(), Label(),
                recovering});
  }
  so.status = "done";
  so.execute_s += world->time_s() - sim0;  // adds to a motion's time when it waits after one
  so.wall_s += Since(t0);
  so.object_p_W = world->ObjectPoses()[target].translation();
  return true;
}

bool PickRunner::Impl::PlanFailed(const planning::StagePlan& plan) {
  if (plan.ok()) return false;
  StageOutcome& so = Stage(plan.stage);
  so.status = StatusOf(plan.status);
  so.reason = plan.reason;
  so.method = plan.method;
  so.plan_s = plan.ik_time_s + plan.plan_time_s;
  if (!plan.q_blocked.empty()) {
    // Name what the straight motion ran into.
    ApplyMode(plan.mode == ContactMode::kCarrying ? mode : plan.mode);
    sim::CollisionReport report;
    checker->InCollision(plan.q_blocked, p.plan.linear_padding_m, &report);
    for (const auto& pair : report.pairs) so.reason += " [" + pair.a + " - " + pair.b + "]";
  }
  out->status = so.status;
  out->reason = std::string(PickStageName(plan.stage)) + ": " + so.reason;
  return true;
}

std::vector<Candidate> PickRunner::Impl::Candidates(const PickRequest& r,
                                                    std::string& error) const {
  if (r.X_WG) return {{*r.X_WG, r.opening_m, -1, "explicit"}};
  auto& list = grasps[target];
  if (!list) {
    const grasp::GraspCache cache(p.grasp_cache_dir, p.grasp);
    list = cache.Get(*scene.objects[target].mesh, scene.objects[target].name);
  }
  const int n = static_cast<int>(list->size());
  if (r.grasp_index && (*r.grasp_index < 0 || *r.grasp_index >= n)) {
    error = "grasp: index " + std::to_string(*r.grasp_index) + " is out of range: '" +
            scene.objects[target].name + "' has " + std::to_string(n) + " grasps (0.." +
            std::to_string(n - 1) + ")";
    return {};
  }
  const Eigen::Isometry3d X_WO = r.X_WO_perceived.value_or(world->ObjectPoses()[target]);
  std::vector<Candidate> out;
  for (int i = 0; i < n; ++i) {
    if (r.grasp_index && i != *r.grasp_index) continue;
    const auto& g = (*list)[i];
    out.push_back({X_WO * g.X_OG, g.pregrasp_opening_m, i, g.kind});
  }
  if (out.empty()) error = "grasp: '" + scene.objects[target].name + "' has no grasps";
  return out;
}

bool PickRunner::Impl::SelectAndApproach(const PickRequest& r, int min_index,
                                         planning::GraspApproachPlan& plan, Candidate& used) {
  const auto t0 = Clock::now();
  std::string error;
  std::vector<Candidate> cands = Candidates(r, error);
  std::erase_if(cands, [&](const Candidate& c) { return c.index >= 0 && c.index < min_index; });
  if (cands.empty() && error.empty()) {
    error = "grasp: no candidate of '" + scene.objects[target].name + "' left to try";
  }
  if (cands.empty()) {
    out->status = "no_grasps";
    out->reason = error;
    out->select_s = Since(t0);
    return false;
  }
  SyncChecker();
  ApplyMode(ContactMode::kFree);
  // Best first until one is reachable and plannable (paper 003: filters applied in rank order).
  for (const Candidate& c : cands) {
    ++out->grasps_tried;
    std::vector<double> q = Now();
    q[finger_q] = std::min(finger_upper, 0.5 * c.opening_m);
    plan = planner->PlanGraspApproach(q, c.X_WG, Validity(), cancel);
    used = c;
    if (plan.ok() || cancel.cancelled()) break;
  }
  out->select_s += Since(t0);
  out->grasp_index = used.index;
  out->grasp_kind = used.kind;
  if (PlanFailed(plan.approach) || PlanFailed(plan.pregrasp)) {
    if (out->grasps_tried > 1) {
      out->reason = "none of " + std::to_string(out->grasps_tried) +
                    " grasps is reachable and plannable; the last: " + out->reason;
    }
    return false;
  }
  return true;
}

bool PickRunner::Impl::LiftAndCheck() {
  stage = PickStage::kLift;
  SyncChecker();
  const auto lift = planner->PlanLinear(PickStage::kLift, Now(), {0, 0, p.plan.lift_m},
                                        ContactMode::kTouchTarget, Validity(), cancel);
  if (PlanFailed(lift) || !Execute(lift)) return false;
  out->lifted = world->ObjectLifted(target, p.lift_success_m);
  if (!out->lifted) {
    const double dz =
        world->ObjectPoses()[target].translation().z() - scene.table.X_WT.translation().z();
    Stage(PickStage::kLift).status = "grasp_failed";
    out->status = "grasp_failed";
    out->reason = "lift: the object is " + std::to_string(dz * 100).substr(0, 5) +
                  " cm above the table, fingers touching it: left " +
                  (world->ObjectTouchesLink(target, p.sim.left_finger_link) ? "yes" : "no") +
                  ", right " +
                  (world->ObjectTouchesLink(target, p.sim.right_finger_link) ? "yes" : "no");
    Stage(PickStage::kLift).reason = out->reason;
  }
  return out->lifted;
}

bool PickRunner::Impl::CarryAndPlace(const Eigen::Vector3d& p_W_target) {
  // The object where physics holds it: its pose in the hand, carried with the palm.
  const std::vector<double> q = Now();
  const auto X_WL = scene::ForwardKinematics(*robot, q, scene.robot.X_WB);
  const Eigen::Isometry3d X_WO = world->ObjectPoses()[target];
  const Eigen::Isometry3d X_WG = planner->ToolPose(q);
  SyncChecker();
  ApplyMode(ContactMode::kCarrying, X_WL[carry_link].inverse() * X_WO);
  const Eigen::Isometry3d X_place = planning::PlacePose(
      Lowest(p_W_target, X_WO), X_WO, X_WG.inverse() * X_WO, p.plan.place_clearance_m);
  Eigen::Isometry3d X_above = X_place;
  X_above.translation().z() += p.plan.lift_m;
  stage = PickStage::kCarry;
  const auto carry = planner->PlanToPose(PickStage::kCarry, q, X_above, ContactMode::kCarrying,
                                         Validity(), cancel);
  if (PlanFailed(carry) || !Execute(carry)) return false;
  stage = PickStage::kLower;
  // Aim the lowering with the object where it now sits in the hand (it may have shifted).
  const std::vector<double> q2 = Now();
  const Eigen::Isometry3d X_WG2 = planner->ToolPose(q2);
  const Eigen::Isometry3d X_WO2 = world->ObjectPoses()[target];
  const Eigen::Isometry3d X_place2 = planning::PlacePose(
      Lowest(p_W_target, X_WO2), X_WO2, X_WG2.inverse() * X_WO2, p.plan.place_clearance_m);
  const Eigen::Vector3d d = X_place2.translation() - X_WG2.translation();
  const auto lower =
      planner->PlanLinear(PickStage::kLower, q2, d, ContactMode::kCarrying, Validity(), cancel);
  return !PlanFailed(lower) && Execute(lower);
}

bool PickRunner::Impl::ReleaseRetreatHome(double open_finger_m) {
  stage = PickStage::kRelease;
  if (!MoveGripper(open_finger_m)) return false;
  SyncChecker();
  ApplyMode(ContactMode::kTouchTarget);
  stage = PickStage::kRetreat;
  const std::vector<double> q = Now();
  const Eigen::Vector3d back = -p.plan.retreat_m * planner->ToolPose(q).linear().col(0);
  const auto retreat = planner->PlanLinear(PickStage::kRetreat, q, back, ContactMode::kTouchTarget,
                                           Validity(), cancel);
  if (PlanFailed(retreat) || !Execute(retreat)) return false;
  stage = PickStage::kHome;
  SyncChecker();
  ApplyMode(ContactMode::kFree);
  std::vector<double> home = Now();
  planner->space().Insert(planner->space().Extract(q_home), home);
  // A released object that leans on a finger must not make the way home an invalid start.
  const ContactMode home_mode = checker->InCollision(Now(), p.plan.linear_padding_m)
                                    ? ContactMode::kTouchTarget
                                    : ContactMode::kFree;
  const auto go_home =
      planner->PlanToJoints(PickStage::kHome, Now(), home, home_mode, Validity(), cancel);
  return !PlanFailed(go_home) && Execute(go_home);
}

void PickRunner::Impl::Judge(const Eigen::Vector3d& p_W_target, bool placing,
                             const std::vector<bool>& toppled0, const std::vector<bool>& fell0) {
  const bool in_hand = world->ObjectTouchesLink(target, p.sim.left_finger_link) ||
                       world->ObjectTouchesLink(target, p.sim.right_finger_link);
  for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i) {
    if (i == target && in_hand) continue;
    if ((world->ObjectToppled(i) && !toppled0[i]) || (world->ObjectFellOffTable(i) && !fell0[i])) {
      out->major_collisions.push_back(scene.objects[i].name);
    }
  }
  const Eigen::Vector3d p_WO = world->ObjectPoses()[target].translation();
  out->upright = !world->ObjectToppled(target);
  if (!placing) return;
  out->place_error_m = (p_WO - p_W_target).head<2>().norm();
  const bool on_table = std::abs(p_WO.z() - p_W_target.z()) < 0.02;
  out->placed = out->place_error_m <= p.place_tolerance_m && on_table && !in_hand &&
                (out->upright || !out->started_upright);
  if (!out->placed && out->status == "success") {
    out->status = "place_failed";
    out->reason = "place: the object ended " + std::to_string(out->place_error_m * 100) +
                  " cm from the target" + (on_table ? "" : ", not resting on the table") +
                  (in_hand ? ", still in the hand" : "") +
                  (out->upright || !out->started_upright ? "" : ", toppled");
    // The job ends failed at the stage that went wrong (issue 10, item 2), not with every stage
    // "done": the release when the object stayed in the hand, else the lowering.
    const std::string at = PickStageName(in_hand ? PickStage::kRelease : PickStage::kLower);
    for (auto& st : out->stages) {
      if (st.name != at) continue;
      st.status = "place_failed";
      st.reason = out->reason;
    }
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
  planning::BasePath path;
  if (r.base) {
    d.target = *r.base;
    path = base->PlanPath(Now(), *r.base, Validity(), cancel);
  } else {
    // The grasps where physics holds the object, the fingers pre-shaped as for the first.
    PickRequest pick;
    pick.object = scene.objects[target].name;
    pick.X_WO_perceived = r.X_WO_perceived;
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
                  q, scene.table,
                  r.X_WO_perceived.value_or(world->ObjectPoses()[target]).translation(), X_WG,
                  Validity(), cancel, [&](const std::vector<double>& q_at) {
                    // The pick's own planning from the candidate pose: IK
                    // at the grasp, approach, lift, and the free path there.
                    int n = 0;
                    const int most = std::min<int>(cands.size(), 48);
                    for (int i = 0; i < most && n < p.base.enough_grasps; ++i) {
                      if (cancel.cancelled()) break;
                      std::vector<double> qs = q_at;
                      qs[finger_q] = std::min(finger_upper, 0.5 * cands[i].opening_m);
                      n += planner->PlanGraspApproach(qs, cands[i].X_WG, Validity(), cancel).ok()
                               ? 1
                               : 0;
                    }
                    return n;
                  });
    d.grasps_reachable = placement.grasps_reachable;
    if (!placement.ok()) {
      d.status = cancel.cancelled() ? "cancelled" : "unreachable";
      d.reason = cands.empty() ? error : placement.reason;
    } else {
      d.target = placement.pose;
      // Checked again from the robot as it stands (the search pre-shaped the fingers).
      ApplyMode(ContactMode::kFree);
      path = base->PlanPath(Now(), placement.pose, Validity(), cancel);
    }
  }
  d.plan_s = Since(t0);
  d.method = path.method;
  if (d.status.empty()) {
    const double sim0 = world->time_s();
    const bool ran = path.status != planning::BasePathStatus::kCancelled &&
                     (path.trajectory.duration_s() == 0 || Follow(base->space(), path.trajectory));
    d.sim_time_s = world->time_s() - sim0;
    if (!ran || cancel.cancelled()) {
      d.status = "cancelled";
      d.reason = "cancelled while the base drove";
    } else if (!path.ok()) {
      d.status = "blocked";
      d.reason = path.reason;
      sim::CollisionReport report;
      checker->InCollision(path.q_blocked, p.base.drive_padding_m, &report);
      for (const auto& pair : report.pairs) d.reason += " [" + pair.a + " - " + pair.b + "]";
      d.reason += "; stopped at its last free state";
    } else {
      d.status = "done";
    }
  }
  const planning::BasePose end = base->Pose(Now());
  d.base = Wrapped(end);
  d.distance_m = std::hypot(end.x_m - start.x_m, end.y_m - start.y_m);
  d.turn_rad = std::abs(planning::WrapAngle(end.theta_rad - start.theta_rad));
  d.wall_s = Since(t0);
  activity.clear();
  contacts = outer;
  return d;
}

bool PickRunner::Impl::DriveForPick(PickOutcome& o,
                                    const std::optional<Eigen::Isometry3d>& X_WO_perceived) {
  DriveRequest r;
  r.reach_object = scene.objects[target].name;
  r.X_WO_perceived = X_WO_perceived;
  DriveOutcome d = DriveTo(r);
  o.minor_collisions.insert(o.minor_collisions.end(), d.contacts.begin(), d.contacts.end());
  o.drove = d.distance_m > 0 || d.turn_rad > 0;
  o.drive = d;
  if (d.success()) return true;
  o.status = d.status == "cancelled" ? "cancelled" : "unreachable";
  o.reason = "drive: " + d.reason;
  return false;
}

PickRunner::PickRunner(const scene::Scene& scene, const scene::RobotModel& robot,
                       const std::vector<double>& q_home, PickRunnerParams params)
    : impl_(std::make_unique<Impl>()) {
  if (!(params.tick_s > 0) || !(params.settle_s >= 0) || !(params.gripper_timeout_s > 0) ||
      !(params.hold_s >= 0)) {
    throw std::invalid_argument(
        "PickRunnerParams: tick_s and gripper_timeout_s must be > 0, settle_s and hold_s >= 0");
  }
  if (!(params.head_speed_scale > 0 && params.head_speed_scale <= 1)) {
    throw std::invalid_argument("PickRunnerParams.head_speed_scale = " +
                                std::to_string(params.head_speed_scale) + " must be in (0, 1]");
  }
  Impl& m = *impl_;
  m.scene = scene;
  m.robot = &robot;
  m.q_home = q_home;
  m.p = std::move(params);
  m.world = std::make_unique<sim::SimWorld>(m.scene, robot, q_home, m.p.sim);
  m.checker = std::make_unique<sim::CollisionChecker>(m.scene, robot,
                                                      std::vector<std::vector<double>>{q_home});
  m.planner = std::make_unique<planning::PickPlacePlanner>(robot, scene.robot.X_WB, m.p.plan);
  const auto j = robot.FindJoint(m.p.sim.finger_joint);
  m.finger_q = robot.joints()[*j].q_index;  // SimWorld checked the finger links; the joint:
  if (m.finger_q < 0) {
    throw std::invalid_argument("PickRunner: finger joint '" + m.p.sim.finger_joint +
                                "' has no position of its own");
  }
  m.finger_upper = robot.joints()[*j].upper;
  const auto carry = robot.FindLink(m.p.carry_link);
  if (!carry) throw std::invalid_argument("PickRunnerParams.carry_link: no link " + m.p.carry_link);
  m.carry_link = *carry;
  m.grasps.resize(scene.objects.size());
  // A robot without a base or a head (an arm on a table) still picks; Drive and PointHead
  // then say why they cannot.
  if (HasJoints(robot, m.p.base.base_joints)) {
    m.base = std::make_unique<planning::BasePlanner>(robot, scene.robot.X_WB, m.p.base);
  }
  if (HasJoints(robot, {m.p.head.pan_joint, m.p.head.tilt_joint}) &&
      robot.FindLink(scene.robot.camera_frame)) {
    m.head_space = planning::MakeJointSpace(robot, {m.p.head.pan_joint, m.p.head.tilt_joint});
  }
}

PickRunner::~PickRunner() = default;

PickRunnerParams PickRunnerParamsFor(const scene::RobotModel& robot, PickRunnerParams params) {
  std::erase_if(params.plan.arm_joints,
                [&](const std::string& j) { return !robot.FindJoint(j).has_value(); });
  if (!robot.FindLink(params.plan.linear_chain_base_link)) {
    params.plan.linear_chain_base_link = params.plan.chain_base_link;
  }
  return params;
}

void PickRunner::ResetObject(int index, const Eigen::Isometry3d& X_WO) {
  TANDEM_DEMAND(index >= 0 && index < static_cast<int>(impl_->scene.objects.size()));
  impl_->world->SetObjectPose(index, X_WO);
  impl_->world->Settle(impl_->p.settle_s);
}

int PickRunner::FindObject(const std::string& name) const {
  for (size_t i = 0; i < impl_->scene.objects.size(); ++i) {
    if (impl_->scene.objects[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<grasp::GraspCandidate> PickRunner::Grasps(int index) const {
  Impl& m = *impl_;
  TANDEM_DEMAND(index >= 0 && index < static_cast<int>(m.scene.objects.size()));
  auto& list = m.grasps[index];
  if (!list) {
    const grasp::GraspCache cache(m.p.grasp_cache_dir, m.p.grasp);
    list = cache.Get(*m.scene.objects[index].mesh, m.scene.objects[index].name);
  }
  return *list;
}

const sim::SimWorld& PickRunner::world() const { return *impl_->world; }
const scene::Scene& PickRunner::scene() const { return impl_->scene; }

void PickRunner::Settle() {
  Impl& m = *impl_;
  if (m.settled) return;
  m.world->Settle(m.p.settle_s);
  for (const auto& c : m.world->RobotContacts()) m.baseline_contacts.insert({c.link, c.body});
  m.settled = true;
}

PickPreview PickRunner::Preview(const PickRequest& request, const CancelToken& cancel) {
  Impl& m = *impl_;
  const auto t0 = Clock::now();
  PickPreview pv;
  pv.object = request.object;
  m.target = FindObject(request.object);
  if (m.target < 0) {
    pv.status = "unknown_object";
    pv.reason = "object: no object '" + request.object + "' in scene '" + m.scene.name + "'";
    return pv;
  }
  Settle();
  PickOutcome out;  // SelectAndApproach reports into an outcome; only its status is kept
  for (const PickStage s : planning::kPickStages) {
    StageOutcome so;
    so.name = PickStageName(s);
    out.stages.push_back(so);
  }
  out.status = "planned";
  m.out = &out;
  m.cancel = cancel;
  m.planner->set_seed(request.seed);  // plans as Run will
  planning::GraspApproachPlan plan;
  Candidate used;
  const bool ok = m.SelectAndApproach(request, 0, plan, used);
  m.out = nullptr;
  if (!ok && request.drive_if_needed && m.base && !cancel.cancelled() &&
      (out.status == "unreachable" || out.status == "planning_failed")) {
    // As Run does: the base drives near the object, then the pick is planned from there.
    pv.status = "planned";
    pv.drive_first = true;
    pv.reason = "no grasp plans from where the base stands (" + out.reason +
                "): the base drives near the object first";
    pv.grasps_tried = out.grasps_tried;
    pv.plan_s = Since(t0);
    return pv;
  }
  pv.status = ok ? "planned" : (cancel.cancelled() ? "cancelled" : out.status);
  pv.reason = out.reason;
  pv.grasp_index = used.index;
  pv.grasp_kind = used.kind;
  pv.grasps_tried = out.grasps_tried;
  pv.X_WG = used.X_WG;
  if (ok) {
    const auto& space = m.planner->space();
    const std::vector<double> q0 = m.Now();
    for (const planning::StagePlan* sp : {&plan.pregrasp, &plan.approach, &plan.lift}) {
      const double d = sp->trajectory.duration_s();
      const int n = std::max(2, static_cast<int>(std::ceil(d / 0.1)) + 1);
      for (int i = 0; i < n; ++i) {
        std::vector<double> q = q0;
        space.Insert(sp->trajectory.Sample(d * i / (n - 1)).q, q);
        const Eigen::Vector3d p = m.planner->ToolPose(q).translation();
        if (pv.tool_path_W.empty() || (p - pv.tool_path_W.back()).norm() >= 0.02 || i == n - 1) {
          pv.tool_path_W.push_back(p);
        }
      }
    }
    pv.q_pregrasp = plan.pregrasp.q_end;
    pv.q_grasp = plan.approach.q_end;
  }
  pv.plan_s = Since(t0);
  return pv;
}

PickOutcome PickRunner::Run(const PickRequest& request, const CancelToken& cancel,
                            const std::function<void(const PickProgress&)>& progress) {
  Impl& m = *impl_;
  const auto t0 = Clock::now();
  PickOutcome out;
  out.object = request.object;
  for (const PickStage s : planning::kPickStages) {
    StageOutcome so;
    so.name = PickStageName(s);
    out.stages.push_back(so);
  }
  m.out = &out;
  m.cancel = cancel;
  m.progress = progress;
  m.planner->set_seed(request.seed);
  m.contacts = &out.minor_collisions;
  m.activity.clear();
  m.target = FindObject(request.object);
  if (m.target < 0) {
    std::string names;
    for (const auto& o : m.scene.objects) names += (names.empty() ? "" : ", ") + o.name;
    out.status = "unknown_object";
    out.reason = "object: no object '" + request.object + "' in scene '" + m.scene.name +
                 "' (objects: " + names + ")";
    return out;
  }
  Settle();
  m.touching.clear();
  const double sim0 = m.world->time_s();
  const int n = static_cast<int>(m.scene.objects.size());
  std::vector<bool> toppled0(n), fell0(n);
  for (int i = 0; i < n; ++i) {
    toppled0[i] = m.world->ObjectToppled(i);
    fell0[i] = m.world->ObjectFellOffTable(i);
  }
  out.started_upright = !toppled0[m.target];
  const Eigen::Vector3d p_W0 = m.world->ObjectPoses()[m.target].translation();
  const Eigen::Vector2d xy = request.place_xy_W.value_or(p_W0.head<2>());
  const Eigen::Vector3d p_W_target(xy.x(), xy.y(), p_W0.z());
  out.place_target_xy_W = xy;

  const int max_attempts = request.X_WG || request.grasp_index || request.X_WO_perceived
                               ? 1
                               : std::max(1, m.p.max_grasp_attempts);
  bool placing = false;
  int min_index = 0;
  std::vector<StageOutcome> last_stages;  // of the last failed attempt, while a retry plans
  Candidate last;
  bool drove = false;
  for (int attempt = 1;; ++attempt) {
    out.status = "success";
    planning::GraspApproachPlan approach;
    Candidate used;
    bool ok = m.SelectAndApproach(request, min_index, approach, used);
    if (!ok && attempt == 1 && !drove && request.drive_if_needed && m.base && !cancel.cancelled() &&
        (out.status == "unreachable" || out.status == "planning_failed")) {
      // No grasp plans from where the base stands (the back row): drive, then plan again.
      drove = true;
      out.grasps_tried = 0;
      out.reason.clear();
      for (auto& so : out.stages) {
        StageOutcome fresh;
        fresh.name = so.name;
        so = fresh;
      }
      if (!m.DriveForPick(out, request.X_WO_perceived)) break;
      --attempt;
      continue;
    }
    if (!ok && attempt > 1 && !cancel.cancelled()) {
      // No further grasp to try: the pick failed at the last executed grasp's lift.
      out.status = "grasp_failed";
      out.reason = out.failed_attempts.back() + "; no further grasp: " + out.reason;
      out.failed_attempts.pop_back();
      out.stages = std::move(last_stages);
      out.grasp_index = last.index;
      out.grasp_kind = last.kind;
      out.lifted = false;
    }
    if (!ok) break;
    const double open_m = std::min(m.finger_upper, 0.5 * used.opening_m);
    m.stage = PickStage::kPregrasp;
    m.world->SetGripperTarget(open_m);
    ok = m.Execute(approach.pregrasp) && m.MoveGripper(0.5 * used.opening_m);
    ok = ok && m.Execute(approach.approach);
    m.stage = PickStage::kClose;
    ok = ok && m.MoveGripper(0.0);
    const bool lifted = ok && m.LiftAndCheck();
    if (lifted) {
      placing = true;
      if (m.CarryAndPlace(p_W_target)) m.ReleaseRetreatHome(open_m);
      break;
    }
    if (!ok || out.status != "grasp_failed") break;
    // Let go of whatever the fingers touch and go home, so a retry or the next job starts clean.
    const bool home = m.ReleaseRetreatHome(open_m);
    if (!home || attempt >= max_attempts || cancel.cancelled() || used.index < 0) break;
    out.failed_attempts.push_back("grasp " + std::to_string(used.index) + " (" + used.kind +
                                  "): " + out.reason);
    min_index = used.index + 1;
    out.reason.clear();
    last_stages = out.stages;
    last = used;
    for (auto& so : out.stages) {
      StageOutcome fresh;
      fresh.name = so.name;
      so = fresh;
    }
  }
  if (cancel.cancelled()) {
    out.status = "cancelled";
    out.reason = std::string("cancelled during ") +
                 (out.drive && out.drive->status == "cancelled" ? "drive" : PickStageName(m.stage));
  } else {
    m.world->Settle(m.p.settle_s);
  }
  m.Judge(p_W_target, placing && out.status == "success", toppled0, fell0);
  if (m.attached) m.ApplyMode(ContactMode::kFree);
  if (m.base) out.base = Wrapped(m.base->Pose(m.Now()));
  out.sim_time_s = m.world->time_s() - sim0;
  out.wall_s = Since(t0);
  m.out = nullptr;
  m.contacts = nullptr;
  return out;
}

DriveOutcome PickRunner::Drive(const DriveRequest& request, const CancelToken& cancel,
                               const std::function<void(const PickProgress&)>& progress) {
  Impl& m = *impl_;
  DriveOutcome d;
  d.target = request.base.value_or(planning::BasePose{});
  if (!m.base) {
    d.status = "invalid_request";
    d.reason = "drive: the robot has no base joints (PickRunnerParams.base.base_joints)";
    return d;
  }
  d.base = Wrapped(m.base->Pose(m.Now()));
  if (request.base.has_value() == !request.reach_object.empty()) {
    d.status = "invalid_request";
    d.reason = "drive: give exactly one of base (x, y, theta) and reach_object";
    return d;
  }
  if (request.base && !(std::isfinite(request.base->x_m) && std::isfinite(request.base->y_m) &&
                        std::isfinite(request.base->theta_rad))) {
    d.status = "invalid_request";
    d.reason = "base: x_m, y_m and theta_rad must be finite numbers";
    return d;
  }
  m.target = request.base ? -1 : FindObject(request.reach_object);
  if (!request.base && m.target < 0) {
    d.status = "unknown_object";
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
    h.status = "invalid_request";
    h.reason = "head: the robot has no " + m.p.head.pan_joint + " and " + m.p.head.tilt_joint +
               " or no camera link " + m.scene.robot.camera_frame;
    return h;
  }
  if (!p_W.allFinite()) {
    h.status = "invalid_request";
    h.reason = "p_W: the point must have finite coordinates";
    return h;
  }
  m.out = nullptr;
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
    h.status = "unreachable";
  } else {
    const std::vector<std::vector<double>> path = {m.head_space.Extract(m.Now()),
                                                   {aim.pan_rad, aim.tilt_rad}};
    const auto trajectory =
        planning::Trajectory::FromPath(m.head_space, path, m.p.head_speed_scale);
    if (!m.Follow(m.head_space, trajectory)) {
      h.status = "cancelled";
      h.reason = "cancelled while the head turned";
    } else {
      h.status = aim.ok() ? "done" : "out_of_limits";
    }
  }
  const std::vector<double> q = m.head_space.Extract(m.Now());
  h.pan_rad = q[0];
  h.tilt_rad = q[1];
  h.sim_time_s = m.world->time_s() - sim0;
  h.wall_s = Since(t0);
  m.activity.clear();
  m.contacts = nullptr;
  return h;
}

planning::BasePose PickRunner::base_pose() const {
  return impl_->base ? Wrapped(impl_->base->Pose(impl_->Now())) : planning::BasePose{};
}

std::string DriveOutcomeToJson(const DriveOutcome& d) { return DriveJson(d).dump(2); }

std::string PickOutcomeToJson(const PickOutcome& o) {
  nlohmann::json j;
  j["object"] = o.object;
  j["status"] = o.status;
  j["reason"] = o.reason;
  j["success"] = o.success();
  j["lifted"] = o.lifted;
  j["placed"] = o.placed;
  j["upright"] = o.upright;
  j["started_upright"] = o.started_upright;
  j["place_target_xy_m"] = {o.place_target_xy_W.x(), o.place_target_xy_W.y()};
  if (o.place_error_m >= 0) j["place_error_m"] = o.place_error_m;
  j["grasp"] = {{"index", o.grasp_index}, {"kind", o.grasp_kind}, {"tried", o.grasps_tried}};
  j["failed_attempts"] = o.failed_attempts;
  nlohmann::json minor = nlohmann::json::array();
  for (const auto& c : o.minor_collisions) {
    minor.push_back({{"link", c.link}, {"body", c.body}, {"stage", c.stage}, {"time_s", c.time_s}});
  }
  j["collisions"] = {{"minor", o.minor_collisions.size()},
                     {"major", o.major_collisions.size()},
                     {"minor_contacts", minor},
                     {"major_objects", o.major_collisions}};
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& s : o.stages) {
    stages.push_back({{"name", s.name},
                      {"status", s.status},
                      {"reason", s.reason},
                      {"method", s.method},
                      {"plan_ms", 1e3 * s.plan_s},
                      {"execute_s", s.execute_s},
                      {"wall_ms", 1e3 * s.wall_s},
                      {"waypoints", s.waypoints},
                      {"object_xyz_m", {s.object_p_W.x(), s.object_p_W.y(), s.object_p_W.z()}}});
  }
  j["stages"] = stages;
  j["drove"] = o.drove;
  j["base"] = BaseJson(o.base);
  if (o.drive) j["drive"] = DriveJson(*o.drive);
  j["select_ms"] = 1e3 * o.select_s;
  j["sim_time_s"] = o.sim_time_s;
  j["wall_s"] = o.wall_s;
  return j.dump(2);
}

}  // namespace tandem::app
