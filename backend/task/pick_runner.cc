#include "task/pick_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <stdexcept>
#include <utility>

#include "common/check.h"
#include "grasp/grasp_cache.h"
#include "scene/kinematics.h"
#include "sim/collision_checker.h"
#include "sim/outcome_judge.h"
#include "task/internal_pick_runner.h"

namespace tandem::task {
namespace {

using internal::Candidate;
using internal::Clock;
using internal::Wrapped;
using planning::ContactMode;
using planning::PickStage;

bool HasJoints(const scene::RobotModel& robot, const std::vector<std::string>& names) {
  return std::all_of(names.begin(), names.end(),
                     [&](const std::string& n) { return robot.FindJoint(n).has_value(); });
}

}  // namespace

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
  m.owner = this;
  m.sim_scene = scene;
  m.placement = scene.robot;
  m.robot = &robot;
  m.q_home = q_home;
  m.p = std::move(params);
  m.world = std::make_unique<sim::SimWorld>(m.sim_scene, robot, q_home, m.p.sim);
  m.io = m.world.get();
  m.judge = std::make_unique<sim::OutcomeJudge>(*m.world, m.sim_scene);
  m.planner = std::make_unique<planning::PickPlacePlanner>(robot, m.placement.X_WB, m.p.plan);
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
  // A robot without a base or a head (an arm on a table) still picks; Drive and PointHead
  // then say why they cannot.
  if (HasJoints(robot, m.p.base.base_joints)) {
    m.base = std::make_unique<planning::BasePlanner>(robot, m.placement.X_WB, m.p.base);
  }
  if (HasJoints(robot, {m.p.head.pan_joint, m.p.head.tilt_joint}) &&
      robot.FindLink(scene.robot.camera_frame)) {
    m.head_space = planning::MakeJointSpace(robot, {m.p.head.pan_joint, m.p.head.tilt_joint});
  }
  // Until the first SetPlanningWorld the robot knows of nothing around it.
  PlanningWorld empty;
  empty.scene.robot = m.placement;
  SetPlanningWorld(std::move(empty));
}

PickRunner::~PickRunner() = default;

std::vector<std::string> ChainJoints(const scene::RobotModel& robot, const std::string& base,
                                     const std::string& tool) {
  std::vector<std::string> out;
  const auto base_link = robot.FindLink(base);
  std::optional<int> link = robot.FindLink(tool);
  if (!base_link || !link) return out;
  while (*link != *base_link) {
    const int j = robot.links()[static_cast<size_t>(*link)].parent_joint;
    if (j < 0) return {};  // the tool does not hang below the base
    const scene::Joint& joint = robot.joints()[static_cast<size_t>(j)];
    if (joint.q_index >= 0) out.insert(out.begin(), joint.name);
    link = joint.parent_link;
  }
  return out;
}

PickRunnerParams PickRunnerParamsFor(const scene::RobotModel& robot, PickRunnerParams params) {
  std::erase_if(params.plan.arm_joints,
                [&](const std::string& j) { return !robot.FindJoint(j).has_value(); });
  // Another arm (paper 002's Jaco): the movable joints between the chain's base and the tool.
  if (params.plan.arm_joints.empty()) {
    params.plan.arm_joints = ChainJoints(robot, params.plan.chain_base_link, params.plan.tool_link);
    params.plan.continuous_range_rad = 2 * M_PI;  // its joints turn on through +-pi
  }
  if (!robot.FindLink(params.plan.linear_chain_base_link)) {
    params.plan.linear_chain_base_link = params.plan.chain_base_link;
  }
  if (!robot.FindLink(params.base.linear_chain_base_link)) {
    params.base.linear_chain_base_link = params.base.chain_base_link;
  }
  return params;
}

void PickRunner::ResetObject(int index, const Eigen::Isometry3d& X_WO) {
  TANDEM_DEMAND(index >= 0 && index < impl_->judge->object_count());
  impl_->world->SetObjectPose(index, X_WO);
  impl_->world->Settle(impl_->p.settle_s);
}

void PickRunner::SetPlanningWorld(PlanningWorld world) {
  Impl& m = *impl_;
  sim::CollisionCheckerParams cp;
  cp.include_table = world.has_support;
  cp.table_legs = world.support_legs;
  m.UseTarget(std::nullopt);
  m.planning_checker = std::make_unique<sim::CollisionChecker>(
      world.scene, *m.robot, std::vector<std::vector<double>>{m.q_home}, cp);
  m.planning_checker->SetOccupancy(world.voxels_W, world.voxel_m);
  m.checker = m.planning_checker.get();
  m.planning_grasps.assign(world.scene.objects.size(), std::nullopt);
  for (size_t i = 0; i < world.grasps_O.size() && i < m.planning_grasps.size(); ++i) {
    if (!world.grasps_O[i].empty()) m.planning_grasps[i] = world.grasps_O[i];
  }
  m.planning = std::move(world);
}

const PlanningWorld& PickRunner::planning_world() const { return impl_->planning; }

void PickRunner::SetLook(LookHooks hooks) { impl_->look = std::move(hooks); }

void PickRunner::SetReperceive(std::function<std::optional<PlanningWorld>()> reperceive) {
  impl_->reperceive = std::move(reperceive);
}

void PickRunner::Impl::UseTarget(std::optional<int> perceived_id) {
  if (attached) ApplyMode(ContactMode::kFree);
  plan_target = perceived_id ? planning.FindId(*perceived_id) : -1;
  // The judge names the object the robot went for (the nearest within 10 cm), to score it.
  target = plan_target >= 0
               ? judge->ObjectNear(planning.scene.objects[plan_target].X_WO.translation(), 0.10)
               : -1;
}

Eigen::Isometry3d PickRunner::Impl::BelievedTargetPose() const {
  if (attached) return planner->ToolPose(Now()) * X_GO_held;
  return planning.scene.objects[plan_target].X_WO;
}

const sim::SimWorld& PickRunner::world() const { return *impl_->world; }
const scene::Scene& PickRunner::scene() const { return impl_->sim_scene; }
const PickRunnerParams& PickRunner::params() const { return impl_->p; }
const scene::RobotModel& PickRunner::robot() const { return *impl_->robot; }

void PickRunner::Settle() {
  Impl& m = *impl_;
  if (m.settled) return;
  m.world->Settle(m.p.settle_s);
  for (const auto& c : m.judge->RobotContacts()) m.baseline_contacts.insert({c.link, c.body});
  m.settled = true;
}

PickPreview PickRunner::Preview(const PickRequest& request, const CancelToken& cancel) {
  Impl& m = *impl_;
  const auto t0 = Clock::now();
  PickPreview pv;
  if (!m.Target(request, pv.status, pv.reason)) return pv;
  pv.object = m.planning.models[m.plan_target];
  Settle();
  PickOutcome out;  // SelectAndApproach reports into an outcome; only its status is kept
  for (const PickStage s : planning::kPickStages) {
    StageOutcome so;
    so.name = PickStageName(s);
    out.stages.push_back(so);
  }
  out.status = PickStatus::kPlanned;
  m.out = &out;
  m.cancel = cancel;
  m.planner->set_seed(request.seed);  // plans as Run will
  planning::GraspApproachPlan plan;
  Candidate used;
  const bool ok = m.SelectAndApproach(request, 0, plan, used);
  m.out = nullptr;
  if (!ok && request.drive_if_needed && m.base && !cancel.cancelled() &&
      (out.status == PickStatus::kUnreachable || out.status == PickStatus::kPlanningFailed)) {
    // As Run does: the base drives near the object, then the pick is planned from there.
    pv.status = PickStatus::kPlanned;
    pv.drive_first = true;
    pv.reason = "no grasp plans from where the base stands (" + out.reason +
                "): the base drives near the object first";
    pv.grasps_tried = out.grasps_tried;
    pv.plan_s = SecondsSince(t0);
    return pv;
  }
  pv.status =
      ok ? PickStatus::kPlanned : (cancel.cancelled() ? PickStatus::kCancelled : out.status);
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
  pv.plan_s = SecondsSince(t0);
  return pv;
}

bool PickRunner::Impl::Target(const PickRequest& r, PickStatus& status, std::string& reason) {
  UseTarget(r.perceived_object);
  if (plan_target >= 0) return true;
  status = PickStatus::kUnknownObject;
  reason = !r.perceived_object
               ? std::string("perceived_object: required (the planning world's object id)")
               : "perceived_object: no object " + std::to_string(*r.perceived_object) +
                     " in the planning world (" + std::to_string(planning.object_ids.size()) +
                     " objects)";
  return false;
}

void PickRunner::Impl::Reperceive(int id) {
  if (!reperceive) return;
  std::optional<PlanningWorld> w = reperceive();
  if (!w || w->FindId(id) < 0) return;  // the target not seen again: retry on what it knew
  owner->SetPlanningWorld(std::move(*w));
  UseTarget(id);
}

void PickRunner::Impl::ResetStages() const {
  for (auto& so : out->stages) {
    StageOutcome fresh;
    fresh.name = so.name;
    so = fresh;
  }
}

bool PickRunner::Impl::ExecuteGrasp(const Candidate& used,
                                    const planning::GraspApproachPlan& approach,
                                    const Eigen::Vector3d& p_W_target, bool& lifted) {
  const double open_m = std::min(finger_upper, 0.5 * used.opening_m);
  stage = PickStage::kPregrasp;
  io->SetGripperTarget(open_m);
  bool ok = Execute(approach.pregrasp) && MoveGripper(0.5 * used.opening_m);
  ok = ok && Execute(approach.approach);
  stage = PickStage::kClose;
  ok = ok && MoveGripper(0.0);
  if (ok) X_GO_held = planner->ToolPose(Now()).inverse() * BelievedTargetPose();
  lifted = ok && LiftAndCheck();
  if (lifted) {
    if (CarryAndPlace(p_W_target)) ReleaseRetreatHome(open_m);
    return true;
  }
  if (!ok || out->status != PickStatus::kGraspFailed) return false;
  // Let go of whatever the fingers touch and go home, so a retry or the next job starts clean.
  return ReleaseRetreatHome(open_m);
}

bool PickRunner::Impl::Attempts(const PickRequest& request, const Eigen::Vector3d& p_W_target) {
  PickOutcome& o = *out;
  const int max_attempts = request.X_WG || request.grasp_index || request.single_attempt
                               ? 1
                               : std::max(1, p.max_grasp_attempts);
  int min_index = 0;
  std::vector<StageOutcome> last_stages;  // of the last failed attempt, while a retry plans
  Candidate last;
  bool drove = false;
  for (int attempt = 1;; ++attempt) {
    o.status = PickStatus::kSuccess;
    planning::GraspApproachPlan approach;
    Candidate used;
    const bool ok = SelectAndApproach(request, min_index, approach, used);
    if (!ok && attempt == 1 && !drove && request.drive_if_needed && base && !cancel.cancelled() &&
        (o.status == PickStatus::kUnreachable || o.status == PickStatus::kPlanningFailed)) {
      // No grasp plans from where the base stands (the back row): drive, then plan again.
      drove = true;
      o.grasps_tried = 0;
      o.reason.clear();
      ResetStages();
      if (!DriveForPick(o)) return false;
      --attempt;
      continue;
    }
    if (!ok && attempt > 1 && !cancel.cancelled()) {
      // No further grasp to try: the pick failed at the last executed grasp's lift.
      o.status = PickStatus::kGraspFailed;
      o.reason = o.failed_attempts.back() + "; no further grasp: " + o.reason;
      o.failed_attempts.pop_back();
      o.stages = std::move(last_stages);
      o.grasp_index = last.index;
      o.grasp_kind = last.kind;
      o.lifted = false;
    }
    if (!ok) return false;
    bool lifted = false;
    const bool home = ExecuteGrasp(used, approach, p_W_target, lifted);
    if (lifted) return true;
    if (!home || attempt >= max_attempts || cancel.cancelled() || used.index < 0) return false;
    o.failed_attempts.push_back("grasp " + std::to_string(used.index) + " (" + used.kind +
                                "): " + o.reason);
    min_index = used.index + 1;
    o.reason.clear();
    last_stages = o.stages;
    last = used;
    ResetStages();
    Reperceive(*request.perceived_object);
  }
}

PickOutcome PickRunner::Run(const PickRequest& request, const CancelToken& cancel,
                            const std::function<void(const PickProgress&)>& progress) {
  Impl& m = *impl_;
  const auto t0 = Clock::now();
  PickOutcome out;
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
  if (!m.Target(request, out.status, out.reason)) return out;
  out.model = m.planning.models[m.plan_target];
  if (m.target >= 0) out.object = m.judge->ObjectName(m.target);
  Settle();
  m.touching.clear();
  const double sim0 = m.io->time_s();
  const int n = m.judge->object_count();
  std::vector<bool> toppled0(n), fell0(n);
  for (int i = 0; i < n; ++i) {
    toppled0[i] = m.judge->ObjectToppled(i);
    fell0[i] = m.judge->ObjectFellOffTable(i);
  }
  out.started_upright = m.target < 0 || !toppled0[m.target];
  const Eigen::Vector3d p_W0 = m.BelievedTargetPose().translation();
  const Eigen::Vector2d xy = request.place_xy_W.value_or(p_W0.head<2>());
  const Eigen::Vector3d p_W_target(xy.x(), xy.y(), p_W0.z());
  out.place_target_xy_W = xy;

  const bool placing = m.LookFirst(out) && m.Attempts(request, p_W_target);
  if (cancel.cancelled()) {
    out.status = PickStatus::kCancelled;
    out.reason =
        std::string("cancelled during ") +
        (out.drive && out.drive->status == DriveStatus::kCancelled ? "drive"
                                                                   : PickStageName(m.stage));
  } else {
    m.world->Settle(m.p.settle_s);  // the simulator lets things come to rest for the judge
  }
  m.Judge(p_W_target, placing && out.status == PickStatus::kSuccess, toppled0, fell0);
  if (m.attached) m.ApplyMode(ContactMode::kFree);
  if (m.base) out.base = Wrapped(m.base->Pose(m.Now()));
  out.sim_time_s = m.io->time_s() - sim0;
  out.wall_s = SecondsSince(t0);
  m.out = nullptr;
  m.contacts = nullptr;
  return out;
}

}  // namespace tandem::task
