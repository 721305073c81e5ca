// PickRunner::Impl's pick stages: the grasp candidates and the approach, the lift and its
// check, carry and place, release-retreat-home, and the judge of the outcome (physics).
#include <algorithm>
#include <cmath>
#include <set>

#include "grasp/grasp_cache.h"
#include "scene/kinematics.h"
#include "task/internal_pick_runner.h"

namespace tandem::task {

using internal::Candidate;
using internal::Clock;
using planning::ContactMode;
using planning::PickStage;

std::vector<Candidate> PickRunner::Impl::Candidates(const PickRequest& r,
                                                    std::string& error) const {
  if (r.X_WG) return {{*r.X_WG, r.opening_m, -1, "explicit"}};
  const scene::Scene& ps = PlanScene();
  const int t = PlanTarget();
  auto& list = planning_grasps[t];
  // An object's grasps are its model's, named by the model (the grasp cache's key).
  const std::string& name = planning.models[t];
  if (!list) {
    auto it = model_grasps.find(name);
    if (it == model_grasps.end()) {
      const grasp::GraspCache cache(p.grasp_cache_dir, p.grasp);
      it = model_grasps.emplace(name, cache.Get(*ps.objects[t].mesh, name)).first;
    }
    list = it->second;
  }
  const int n = static_cast<int>(list->size());
  if (r.grasp_index && (*r.grasp_index < 0 || *r.grasp_index >= n)) {
    error = "grasp: index " + std::to_string(*r.grasp_index) + " is out of range: '" + name +
            "' has " + std::to_string(n) + " grasps (0.." + std::to_string(n - 1) + ")";
    return {};
  }
  const Eigen::Isometry3d X_WO = ps.objects[t].X_WO;
  std::vector<Candidate> out;
  for (int i = 0; i < n; ++i) {
    if (r.grasp_index && i != *r.grasp_index) continue;
    const auto& g = (*list)[i];
    out.push_back({X_WO * g.X_OG, g.pregrasp_opening_m, i, g.kind});
  }
  if (out.empty()) error = "grasp: '" + name + "' has no grasps";
  return out;
}

bool PickRunner::Impl::SelectAndApproach(const PickRequest& r, int min_index,
                                         planning::GraspApproachPlan& plan, Candidate& used) {
  const auto t0 = Clock::now();
  std::string error;
  std::vector<Candidate> cands = Candidates(r, error);
  std::erase_if(cands, [&](const Candidate& c) { return c.index >= 0 && c.index < min_index; });
  if (cands.empty() && error.empty()) {
    error = "grasp: no candidate of '" + planning.models[PlanTarget()] + "' left to try";
  }
  if (cands.empty()) {
    out->status = PickStatus::kNoGrasps;
    out->reason = error;
    out->select_s = SecondsSince(t0);
    return false;
  }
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
  out->select_s += SecondsSince(t0);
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
  const auto lift = planner->PlanLinear(PickStage::kLift, Now(), {0, 0, p.plan.lift_m},
                                        ContactMode::kTouchTarget, Validity(), cancel);
  if (PlanFailed(lift) || !Execute(lift)) return false;
  // The robot's own check decides (Holding); the judge's (physics: the object up and in both
  // fingers) is the outcome's.
  out->lifted = target >= 0 && judge->ObjectLifted(target, p.lift_success_m);
  if (Holding()) return true;
  const double finger_m = Now()[finger_q];
  const double load_N = io->WristWrench().force_N.norm();
  Stage(PickStage::kLift).status = StageStatus::kGraspFailed;
  out->status = PickStatus::kGraspFailed;
  out->reason = "lift: the fingers closed to " + internal::Num(2e3 * finger_m) + " mm and the " +
                "wrist carries " + internal::Num(load_N) + " N: nothing in the hand";
  Stage(PickStage::kLift).reason = out->reason;
  return false;
}

bool PickRunner::Impl::CarryAndPlace(const Eigen::Vector3d& p_W_target) {
  // The object where physics holds it: its pose in the hand, carried with the palm.
  const std::vector<double> q = Now();
  const auto X_WL = scene::ForwardKinematics(*robot, q, placement.X_WB);
  // Where the hand closed on it, carried up with the hand since.
  const Eigen::Isometry3d X_WO = planner->ToolPose(q) * X_GO_held;
  const Eigen::Isometry3d X_WG = planner->ToolPose(q);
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
  const Eigen::Isometry3d X_WO2 = BelievedTargetPose();
  const Eigen::Isometry3d X_place2 = planning::PlacePose(
      Lowest(p_W_target, X_WO2), X_WO2, X_WG2.inverse() * X_WO2, p.plan.place_clearance_m);
  const Eigen::Vector3d d = X_place2.translation() - X_WG2.translation();
  const auto lower =
      planner->PlanLinear(PickStage::kLower, q2, d, ContactMode::kCarrying, Validity(), cancel);
  return !PlanFailed(lower) && Execute(lower);
}

bool PickRunner::Impl::ReleaseRetreatHome(double open_finger_m) {
  stage = PickStage::kRelease;
  if (attached) {
    // The robot puts the object down where it believes it holds it: the planning world's pose.
    const Eigen::Isometry3d X_WO = BelievedTargetPose();
    planning.scene.objects[plan_target].X_WO = X_WO;
    if (out) out->X_WO_released = X_WO;
    checker->DetachObject(plan_target);
    attached = false;
    checker->SetObjectPose(plan_target, X_WO);
  }
  if (!MoveGripper(open_finger_m)) return false;
  ApplyMode(ContactMode::kTouchTarget);
  stage = PickStage::kRetreat;
  const std::vector<double> q = Now();
  const Eigen::Vector3d back = -p.plan.retreat_m * planner->ToolPose(q).linear().col(0);
  const auto retreat = planner->PlanLinear(PickStage::kRetreat, q, back, ContactMode::kTouchTarget,
                                           Validity(), cancel);
  if (PlanFailed(retreat) || !Execute(retreat)) return false;
  stage = PickStage::kHome;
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
  if (target < 0) {  // the fit stood where no object is: nothing was lifted or placed
    if (out->status == PickStatus::kSuccess) {
      out->status = PickStatus::kGraspFailed;
      out->reason = "judge: no object within 10 cm of the perceived one";
    }
    return;
  }
  const bool in_hand = judge->ObjectTouchesLink(target, p.sim.left_finger_link) ||
                       judge->ObjectTouchesLink(target, p.sim.right_finger_link);
  for (int i = 0; i < judge->object_count(); ++i) {
    if (i == target && in_hand) continue;
    if ((judge->ObjectToppled(i) && !toppled0[i]) || (judge->ObjectFellOffTable(i) && !fell0[i])) {
      out->major_collisions.push_back(judge->ObjectName(i));
    }
  }
  const Eigen::Vector3d p_WO = judge->ObjectPositions()[target];
  out->upright = !judge->ObjectToppled(target);
  if (!out->lifted && out->status == PickStatus::kSuccess) {
    // The hand held something, but the judge saw the target stay down.
    out->status = PickStatus::kGraspFailed;
    out->reason = "judge: the fingers held something, but the object was not lifted";
    return;
  }
  if (!placing) return;
  out->place_error_m = (p_WO - p_W_target).head<2>().norm();
  const bool on_table = std::abs(p_WO.z() - p_W_target.z()) < 0.02;
  out->placed = out->place_error_m <= p.place_tolerance_m && on_table && !in_hand &&
                (out->upright || !out->started_upright);
  if (!out->placed && out->status == PickStatus::kSuccess) {
    out->status = PickStatus::kPlaceFailed;
    out->reason = "place: the object ended " + std::to_string(out->place_error_m * 100) +
                  " cm from the target" + (on_table ? "" : ", not resting on the table") +
                  (in_hand ? ", still in the hand" : "") +
                  (out->upright || !out->started_upright ? "" : ", toppled");
    // The job ends failed at the stage that went wrong (issue 10, item 2), not with every stage
    // "done": the release when the object stayed in the hand, else the lowering.
    const std::string at = PickStageName(in_hand ? PickStage::kRelease : PickStage::kLower);
    for (auto& st : out->stages) {
      if (st.name != at) continue;
      st.status = StageStatus::kPlaceFailed;
      st.reason = out->reason;
    }
  }
}

}  // namespace tandem::task
