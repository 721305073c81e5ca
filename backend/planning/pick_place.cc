#include "planning/pick_place.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "common/stopwatch.h"
#include "planning/path_check.h"
#include "scene/kinematics.h"

namespace tandem::planning {
namespace {

using Clock = std::chrono::steady_clock;

void DemandPositive(double value, const char* field) {
  if (!(value > 0)) {
    throw std::invalid_argument(std::string("PickPlaceParams.") + field + " = " +
                                std::to_string(value) + " must be > 0");
  }
}

void DemandNonNegative(double value, const char* field) {
  if (!(value >= 0)) {
    throw std::invalid_argument(std::string("PickPlaceParams.") + field + " = " +
                                std::to_string(value) + " must be >= 0");
  }
}

void DemandScale(double value, const char* field) {
  if (!(value > 0 && value <= 1)) {
    throw std::invalid_argument(std::string("PickPlaceParams.") + field + " = " +
                                std::to_string(value) + " must be in (0, 1]");
  }
}

}  // namespace

const char* PickStageName(PickStage stage) {
  switch (stage) {
    case PickStage::kPregrasp:
      return "pregrasp";
    case PickStage::kApproach:
      return "approach";
    case PickStage::kClose:
      return "close";
    case PickStage::kLift:
      return "lift";
    case PickStage::kCarry:
      return "carry";
    case PickStage::kLower:
      return "lower";
    case PickStage::kRelease:
      return "release";
    case PickStage::kRetreat:
      return "retreat";
    case PickStage::kHome:
      return "home";
  }
  return "?";
}

const char* StagePlanStatusName(StagePlanStatus status) {
  switch (status) {
    case StagePlanStatus::kPlanned:
      return "planned";
    case StagePlanStatus::kUnreachable:
      return "unreachable";
    case StagePlanStatus::kPlanningFailed:
      return "planning_failed";
    case StagePlanStatus::kCancelled:
      return "cancelled";
  }
  return "?";
}

void PickPlaceParams::Validate() const {
  if (arm_joints.empty()) throw std::invalid_argument("PickPlaceParams.arm_joints is empty");
  if (!(continuous_range_rad >= 3.14159 && continuous_range_rad <= 4 * std::numbers::pi)) {
    throw std::invalid_argument("PickPlaceParams.continuous_range_rad = " +
                                std::to_string(continuous_range_rad) + ": must be in [pi, 4 pi]");
  }
  DemandPositive(approach_offset_m, "approach_offset_m");
  DemandPositive(lift_m, "lift_m");
  DemandPositive(retreat_m, "retreat_m");
  DemandNonNegative(place_clearance_m, "place_clearance_m");
  DemandPositive(cartesian_step_m, "cartesian_step_m");
  DemandPositive(max_cartesian_joint_step_rad, "max_cartesian_joint_step_rad");
  DemandNonNegative(transit_padding_m, "transit_padding_m");
  DemandNonNegative(linear_padding_m, "linear_padding_m");
  DemandScale(transit_speed_scale, "transit_speed_scale");
  DemandScale(linear_speed_scale, "linear_speed_scale");
  DemandPositive(recheck_step_rad, "recheck_step_rad");
}

Eigen::Isometry3d PregraspPose(const Eigen::Isometry3d& X_WG, double offset_m) {
  return X_WG * Eigen::Translation3d(-offset_m, 0, 0);
}

Eigen::Isometry3d PlacePose(const Eigen::Vector3d& p_W_target, const Eigen::Isometry3d& X_WO_now,
                            const Eigen::Isometry3d& X_GO, double clearance_m) {
  Eigen::Isometry3d X_WO_place = X_WO_now;
  X_WO_place.translation() = p_W_target + Eigen::Vector3d(0, 0, clearance_m);
  return X_WO_place * X_GO.inverse();
}

PickPlacePlanner::PickPlacePlanner(const scene::RobotModel& robot, const Eigen::Isometry3d& X_WB,
                                   PickPlaceParams params)
    : robot_(&robot),
      X_WB_(X_WB),
      params_(std::move(params)),
      space_(MakeJointSpace(robot, params_.arm_joints, params_.continuous_range_rad)),
      chain_(robot, params_.chain_base_link, params_.tool_link),
      linear_chain_(robot, params_.linear_chain_base_link, params_.tool_link) {
  params_.Validate();
  tool_link_ = chain_.tip_link();
  // IK moves the chain variables and the planner the space's: they must be the same joints.
  std::vector<int> a = chain_.q_indices(), b = space_.q_indices;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  if (a != b) {
    throw std::invalid_argument("PickPlaceParams: the chain " + params_.chain_base_link + " -> " +
                                params_.tool_link + " does not move exactly arm_joints");
  }
  for (const int qi : linear_chain_.q_indices()) {
    if (!std::binary_search(b.begin(), b.end(), qi)) {
      throw std::invalid_argument("PickPlaceParams: the chain " + params_.linear_chain_base_link +
                                  " -> " + params_.tool_link + " moves joints outside arm_joints");
    }
  }
}

Eigen::Isometry3d PickPlacePlanner::ToolPose(const std::vector<double>& q_full) const {
  return scene::ForwardKinematics(*robot_, q_full, X_WB_)[tool_link_];
}

IkResult PickPlacePlanner::Solve(const Eigen::Isometry3d& X_WG, const std::vector<double>& q_seed,
                                 ContactMode mode, double padding_m, const StageValidityFn& valid,
                                 uint64_t seed, const CancelToken& cancel) const {
  IkParams ik = params_.ik;
  ik.seed = seed;
  return SolveIk(
      chain_, X_WG, q_seed, ik, X_WB_,
      [&](const std::vector<double>& q) { return valid(q, mode, padding_m); }, cancel);
}

std::vector<std::vector<double>> PickPlacePlanner::CartesianPath(
    const std::vector<double>& q_start, const Eigen::Vector3d& d_W, ContactMode mode,
    const StageValidityFn& valid, std::string& reason, std::vector<double>* q_blocked) const {
  const double pad = params_.linear_padding_m;
  const Eigen::Isometry3d X0 = ToolPose(q_start);
  const int n = std::max(1, static_cast<int>(std::ceil(d_W.norm() / params_.cartesian_step_m)));
  std::vector<std::vector<double>> path = {space_.Extract(q_start)};
  std::vector<double> q = q_start;
  IkParams ik = params_.ik;
  ik.num_seeds = 1;  // continuity: each waypoint from the previous one, no random restarts
  for (int k = 1; k <= n; ++k) {
    Eigen::Isometry3d X = X0;
    X.translation() += d_W * (static_cast<double>(k) / n);
    const IkResult r = SolveIk(linear_chain_, X, q, ik, X_WB_);
    if (r.status != IkStatus::kSolved) {
      reason = "IK " + std::string(IkStatusName(r.status)) + " at " + std::to_string(k) + "/" +
               std::to_string(n) + " of the straight line";
      return {};
    }
    std::vector<double> qs = space_.Extract(r.q);
    for (int j = 0; j < space_.size(); ++j) {
      // IK wraps a continuous joint into [-pi, pi]; along the line it turns on past +-pi.
      if (space_.IsContinuous(j)) {
        qs[j] = path.back()[j] + std::remainder(qs[j] - path.back()[j], 2 * std::numbers::pi);
      }
      if (std::abs(qs[j] - path.back()[j]) > params_.max_cartesian_joint_step_rad) {
        reason = "joint " + space_.names[j] + " jumps " + std::to_string(qs[j] - path.back()[j]) +
                 " rad between straight-line waypoints";
        return {};
      }
    }
    q = r.q;
    path.push_back(std::move(qs));
  }
  std::vector<double> scratch = q_start;
  const ValidityFn space_valid = [&](const std::vector<double>& qs) {
    space_.Insert(qs, scratch);
    return valid(scratch, mode, pad);
  };
  if (const auto v = DenselyCheck(path, space_valid, params_.recheck_step_rad)) {
    reason = "the straight line collides on segment " + std::to_string(v->segment);
    if (q_blocked) {
      *q_blocked = q_start;
      space_.Insert(v->q, *q_blocked);
    }
    return {};
  }
  return path;
}

void PickPlacePlanner::Finish(StagePlan& plan, const std::vector<double>& q_start,
                              double speed_scale) const {
  plan.status = StagePlanStatus::kPlanned;
  plan.trajectory = Trajectory::FromPath(space_, plan.path, speed_scale);
  plan.q_end = q_start;
  space_.Insert(plan.path.back(), plan.q_end);
}

StagePlan PickPlacePlanner::PlanToJoints(PickStage stage, const std::vector<double>& q_start,
                                         const std::vector<double>& q_goal, ContactMode mode,
                                         const StageValidityFn& valid, const CancelToken& cancel) {
  StagePlan plan;
  plan.stage = stage;
  plan.mode = mode;
  plan.method = params_.plan.planner;
  std::vector<double> scratch = q_start;
  // A start closer than the transit padding (just after a straight motion) plans at the
  // straight motions' padding instead of failing as an invalid start.
  double pad = params_.transit_padding_m;
  if (!valid(q_start, mode, pad)) pad = params_.linear_padding_m;
  const ValidityFn space_valid = [&](const std::vector<double>& qs) {
    space_.Insert(qs, scratch);
    return valid(scratch, mode, pad);
  };
  const auto t0 = Clock::now();
  const PlanResult r = PlanJointPath(space_, space_.Extract(q_start), space_.Extract(q_goal),
                                     space_valid, params_.plan, cancel);
  plan.plan_time_s = SecondsSince(t0);
  plan.reason = r.reason;
  if (r.status == PlanStatus::kCancelled) {
    plan.status = StagePlanStatus::kCancelled;
    return plan;
  }
  if (r.status != PlanStatus::kSolved) {
    plan.status = StagePlanStatus::kPlanningFailed;
    plan.reason = std::string(PlanStatusName(r.status)) + ": " + r.reason;
    return plan;
  }
  plan.path = r.path;
  Finish(plan, q_start, params_.transit_speed_scale);
  return plan;
}

StagePlan PickPlacePlanner::PlanToPose(PickStage stage, const std::vector<double>& q_start,
                                       const Eigen::Isometry3d& X_WG, ContactMode mode,
                                       const StageValidityFn& valid, const CancelToken& cancel) {
  const auto t0 = Clock::now();
  const IkResult ik =
      Solve(X_WG, q_start, mode, params_.transit_padding_m, valid, params_.ik.seed, cancel);
  const double ik_s = SecondsSince(t0);
  if (ik.status != IkStatus::kSolved) {
    StagePlan plan;
    plan.stage = stage;
    plan.ik_time_s = ik_s;
    plan.status = cancel.cancelled() ? StagePlanStatus::kCancelled : StagePlanStatus::kUnreachable;
    plan.reason = std::string("no collision-free IK solution of the ") + PickStageName(stage) +
                  " pose (" + IkStatusName(ik.status) + ", " + std::to_string(ik.seeds_tried) +
                  " seeds)";
    return plan;
  }
  StagePlan plan = PlanToJoints(stage, q_start, ik.q, mode, valid, cancel);
  plan.ik_time_s = ik_s;
  return plan;
}

StagePlan PickPlacePlanner::PlanLinear(PickStage stage, const std::vector<double>& q_start,
                                       const Eigen::Vector3d& d_W, ContactMode mode,
                                       const StageValidityFn& valid, const CancelToken& cancel) {
  const auto t0 = Clock::now();
  std::string why;
  StagePlan plan;
  plan.stage = stage;
  plan.mode = mode;
  auto path = CartesianPath(q_start, d_W, mode, valid, why, &plan.q_blocked);
  plan.ik_time_s = SecondsSince(t0);
  if (!path.empty()) {
    plan.method = "cartesian";
    plan.path = std::move(path);
    Finish(plan, q_start, params_.linear_speed_scale);
    return plan;
  }
  // The straight line broke (a joint limit, a wrist flip): plan a free path to its end instead.
  Eigen::Isometry3d X_goal = ToolPose(q_start);
  X_goal.translation() += d_W;
  const IkResult ik =
      Solve(X_goal, q_start, mode, params_.linear_padding_m, valid, params_.ik.seed, cancel);
  if (ik.status != IkStatus::kSolved) {
    plan.status = cancel.cancelled() ? StagePlanStatus::kCancelled : StagePlanStatus::kUnreachable;
    plan.reason = why + "; no collision-free IK solution at its end";
    return plan;
  }
  StagePlan free = PlanToJoints(stage, q_start, ik.q, mode, valid, cancel);
  free.q_blocked = plan.q_blocked;
  free.ik_time_s = SecondsSince(t0) - free.plan_time_s;
  free.reason = why + "; " + free.reason;
  if (free.ok()) {
    free.trajectory = Trajectory::FromPath(space_, free.path, params_.linear_speed_scale);
  }
  return free;
}

GraspApproachPlan PickPlacePlanner::PlanGraspApproach(const std::vector<double>& q_start,
                                                      const Eigen::Isometry3d& X_WG,
                                                      const StageValidityFn& valid,
                                                      const CancelToken& cancel) {
  GraspApproachPlan out;
  out.approach.stage = PickStage::kApproach;
  out.pregrasp.stage = PickStage::kPregrasp;
  out.pregrasp.status = StagePlanStatus::kPlanningFailed;
  out.pregrasp.reason = "not planned: the approach failed";
  const Eigen::Vector3d back_W = -params_.approach_offset_m * X_WG.linear().col(0);
  const auto t0 = Clock::now();
  // A few IK solutions at the grasp: the first may sit at a limit the approach line leaves.
  constexpr int kGraspSolutions = 3;
  for (int attempt = 0; attempt < kGraspSolutions; ++attempt) {
    const IkResult ik = Solve(X_WG, q_start, ContactMode::kTouchTarget, params_.linear_padding_m,
                              valid, params_.ik.seed + static_cast<uint64_t>(attempt), cancel);
    if (ik.status != IkStatus::kSolved) {
      out.approach.status =
          cancel.cancelled() ? StagePlanStatus::kCancelled : StagePlanStatus::kUnreachable;
      out.approach.reason = std::string("no collision-free IK solution at the grasp (") +
                            IkStatusName(ik.status) + ")";
      break;
    }
    std::string why;
    auto path =
        CartesianPath(ik.q, back_W, ContactMode::kTouchTarget, valid, why, &out.approach.q_blocked);
    if (path.empty()) {
      out.approach.status = StagePlanStatus::kUnreachable;
      out.approach.reason = "approach line from the grasp back to the pre-grasp: " + why;
      continue;
    }
    std::reverse(path.begin(), path.end());
    std::vector<double> q_grasp = q_start;
    space_.Insert(path.back(), q_grasp);
    out.lift = PlanLinear(PickStage::kLift, q_grasp, {0, 0, params_.lift_m},
                          ContactMode::kTouchTarget, valid, cancel);
    if (!out.lift.ok()) {
      out.approach.status = StagePlanStatus::kUnreachable;
      out.approach.reason = "the lift from the grasp: " + out.lift.reason;
      continue;
    }
    std::vector<double> q_pre = q_start;
    space_.Insert(path.front(), q_pre);
    if (!valid(q_pre, ContactMode::kFree, params_.linear_padding_m)) {
      out.approach.status = StagePlanStatus::kUnreachable;
      out.approach.reason = "the pre-grasp pose collides";
      continue;
    }
    out.approach = StagePlan{};
    out.approach.stage = PickStage::kApproach;
    out.approach.method = "cartesian";
    out.approach.path = std::move(path);
    out.approach.ik_time_s = SecondsSince(t0);
    Finish(out.approach, q_pre, params_.linear_speed_scale);
    out.pregrasp =
        PlanToJoints(PickStage::kPregrasp, q_start, q_pre, ContactMode::kFree, valid, cancel);
    out.pregrasp.ik_time_s = out.approach.ik_time_s;
    if (out.pregrasp.ok() || out.pregrasp.status == StagePlanStatus::kCancelled) break;
  }
  if (!out.approach.ok()) out.approach.ik_time_s = SecondsSince(t0);
  return out;
}

}  // namespace tandem::planning
