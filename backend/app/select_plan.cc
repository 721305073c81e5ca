#include "app/select_plan.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "app/wire_geometry.h"
#include "common/stopwatch.h"
#include "perception/facets.h"
#include "perception/world_model.h"
#include "planning/pick_place.h"
#include "scene/scene_robot.h"
#include "scene/world.h"
#include "sim/collision_checker.h"
#include "task/pick_runner.h"
#include "task/planning_world.h"

namespace tandem::app {
namespace {

using nlohmann::json;

json PoseOf(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return {{"xyz", Vector3Json(X.translation())}, {"quat_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

/**
 * The arm behind the hull's point nearest the camera, facing the object: kReach_m from the
 * object (where tandem_arm grasps table-top objects best: arm_table.json's rows), and at least
 * 10 cm behind the edge.
 */
constexpr double kReach_m = 0.55;
ArmPose DefaultArmPose(const perception::PerceivedSupport& table, const Eigen::Vector3d& camera_W,
                       const Eigen::Vector3d& object_W) {
  Eigen::Vector2d edge = table.centroid_W.head<2>();
  double best = std::numeric_limits<double>::infinity();
  // The hull's boundary, sampled every 1 cm, nearest the camera's foot.
  for (size_t i = 0; i < table.hull_W.size(); ++i) {
    const Eigen::Vector2d a = table.hull_W[i].head<2>();
    const Eigen::Vector2d b = table.hull_W[(i + 1) % table.hull_W.size()].head<2>();
    const int n = std::max(1, static_cast<int>((b - a).norm() / 0.01));
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / n);
      const double d = (p - camera_W.head<2>()).norm();
      if (d < best) {
        best = d;
        edge = p;
      }
    }
  }
  Eigen::Vector2d toward = object_W.head<2>() - edge;
  if (toward.norm() < 1e-6) toward = (table.centroid_W.head<2>() - edge);
  toward.normalize();
  ArmPose pose;
  const double standoff = std::max(0.10, kReach_m - (object_W.head<2>() - edge).norm());
  const Eigen::Vector2d base = edge - standoff * toward;
  pose.x_m = base.x();
  pose.y_m = base.y();
  pose.z_m = table.height_m - kArmTableHeight_m;
  pose.yaw_rad = std::atan2(toward.y(), toward.x());
  return pose;
}

json StageJson(const planning::StagePlan& s) {
  return {{"stage", planning::PickStageName(s.stage)},
          {"status", planning::StagePlanStatusName(s.status)},
          {"method", s.method},
          {"reason", s.reason},
          {"waypoints", s.path.size()},
          {"duration_s", s.trajectory.duration_s()},
          {"q_end", s.q_end}};
}

/**
 * The fixed arm's grasp of world object `id` (model `m` at X_WO): each of its grasps, best
 * first, until one plans against `world` alone; the plan (or why none) into `out`. Returns the
 * grasps tried.
 */
int PlanArmGrasp(const task::PlanningWorld& world, const scene::RobotModel& robot,
                 const scene::RobotPlacement& placement, const std::vector<double>& q_home,
                 const grasp::ObjectModel& m, const Eigen::Isometry3d& X_WO, int id, json& out) {
  sim::CollisionCheckerParams cp;
  cp.include_floor = false;  // the frame's floor, if any, is in its voxels
  cp.table_legs = false;
  sim::CollisionChecker checker(world.scene, robot, {q_home}, cp);
  checker.SetOccupancy(world.voxels_W, world.voxel_m);
  const int target = world.FindId(id);
  const task::PickRunnerParams rp = task::PickRunnerParamsFor(robot);
  planning::PickPlacePlanner planner(robot, placement.X_WB, rp.plan);
  planning::ContactMode mode = planning::ContactMode::kFree;
  const auto valid = [&](const std::vector<double>& q, planning::ContactMode want, double pad) {
    if (want != mode) {
      for (const auto& link : rp.gripper_links)
        checker.SetContactAllowed(target, link, want != planning::ContactMode::kFree);
      mode = want;
    }
    return !checker.InCollision(q, pad);
  };
  const int finger_q = robot.joints()[*robot.FindJoint(rp.sim.finger_joint)].q_index;
  sim::CollisionReport start;
  if (checker.InCollision(q_home, 0.0, &start)) {
    out["status"] = "invalid_start";
    out["reason"] = "the arm at home touches the perceived world (" + start.pairs.front().a +
                    " - " + start.pairs.front().b + "): give --robot-pose";
    return 0;
  }
  out["status"] = "unreachable";
  int tried = 0;
  for (size_t i = 0; i < m.grasps.size(); ++i) {
    const auto& g = m.grasps[i];
    std::vector<double> q = q_home;
    q[finger_q] = 0.5 * g.pregrasp_opening_m;
    const Eigen::Isometry3d X_WG = X_WO * g.X_OG;
    ++tried;
    const planning::GraspApproachPlan plan = planner.PlanGraspApproach(q, X_WG, valid);
    if (!plan.ok()) {
      const planning::StagePlan& bad = !plan.pregrasp.ok()   ? plan.pregrasp
                                       : !plan.approach.ok() ? plan.approach
                                                             : plan.lift;
      out["reason"] = "none of " + std::to_string(tried) +
                      " grasps plans; the last: " + planning::PickStageName(bad.stage) + ": " +
                      bad.reason;
      continue;
    }
    out["status"] = "planned";
    out.erase("reason");
    out["grasp"] = {{"index", i},
                    {"kind", g.kind},
                    {"pose", PoseOf(X_WG)},
                    {"opening_m", g.pregrasp_opening_m}};
    out["stages"] = {StageJson(plan.pregrasp), StageJson(plan.approach), StageJson(plan.lift)};
    json path = json::array();
    for (const planning::StagePlan* sp : {&plan.pregrasp, &plan.approach, &plan.lift}) {
      const double d = sp->trajectory.duration_s();
      for (int k = 0; k <= 10; ++k) {
        std::vector<double> qk = q_home;
        planner.space().Insert(sp->trajectory.Sample(d * k / 10).q, qk);
        path.push_back(Vector3Json(planner.ToolPose(qk).translation()));
      }
    }
    out["tool_path_m"] = path;
    break;
  }
  return tried;
}

}  // namespace

std::optional<Eigen::Isometry3d> LevelledCamera(const Snapshot& frame) {
  const auto plane =
      perception::FitSupportPlane(frame.cloud_C, Eigen::Isometry3d::Identity(), 0.01, 2000);
  if (!plane) return std::nullopt;
  // The plane in C: n . p + d = 0, n toward the camera (the origin).
  const Eigen::Vector3d n = plane->n_W.normalized();
  Eigen::Vector3d x = Eigen::Vector3d::UnitZ() - n.z() * n;  // the view along the plane
  if (x.norm() < 1e-6) x = n.unitOrthogonal();
  x.normalize();
  const Eigen::Vector3d y = n.cross(x);
  const Eigen::Vector3d foot = -plane->Height(Eigen::Vector3d::Zero()) * n;  // under the camera
  Eigen::Isometry3d X_CW = Eigen::Isometry3d::Identity();
  X_CW.linear().col(0) = x;
  X_CW.linear().col(1) = y;
  X_CW.linear().col(2) = n;
  X_CW.translation() = foot - kArmTableHeight_m * n;
  return X_CW.inverse();
}

json PlanSelectedGrasp(const Snapshot& frame, const perception::ObjectFit& fit,
                       const grasp::ObjectDatabase& db, const std::optional<ArmPose>& pose) {
  const Stopwatch total;
  json out;
  // The world model of the frame (its camera is on no robot: nothing to filter out).
  perception::WorldModel model;
  const perception::WorldModelUpdate up = model.Update(frame);
  if (model.supports().empty()) {
    throw std::runtime_error("the frame shows no support plane to plan on");
  }
  const grasp::ObjectModel& m = db.models()[fit.model_index];
  const int id = model.AddObject(task::PerceivedFit(m, fit.best.X_WO, fit.best.fitness, frame.id));
  const perception::PerceivedSupport* table = &model.supports().front();
  for (const auto& s : model.supports()) {
    if (s.height_m > table->height_m) table = &s;
  }
  const ArmPose arm =
      pose.value_or(DefaultArmPose(*table, frame.X_WC.translation(), fit.best.X_WO.translation()));
  out["robot_pose"] = {{"x_m", arm.x_m},
                       {"y_m", arm.y_m},
                       {"z_m", arm.z_m},
                       {"yaw_rad", arm.yaw_rad},
                       {"default", !pose.has_value()}};

  // The fixed arm as arm_table.json mounts it, standing where `arm` says.
  scene::Scene arm_scene =
      scene::LoadSceneFile(scene::ResourceRoot() / "scenes" / "arm_table.json");
  scene::RobotPlacement placement = arm_scene.robot;
  placement.X_WB = Eigen::Translation3d(arm.x_m, arm.y_m, arm.z_m) *
                   Eigen::AngleAxisd(arm.yaw_rad, Eigen::Vector3d::UnitZ());
  const scene::RobotModel robot = scene::LoadPlacedRobot(placement);
  const std::vector<double> q_home = scene::InitialJointPositions(robot, placement);
  const task::PlanningWorld world = task::PlanningWorldFrom(model, db, placement);
  out["world"] = {{"support_height_m", table->height_m},
                  {"support_extent_m", {table->extent_m.x(), table->extent_m.y()}},
                  {"points", up.points},
                  {"occupied_voxels", world.voxels_W.size()},
                  {"objects", world.scene.objects.size()}};
  const int tried = PlanArmGrasp(world, robot, placement, q_home, m, fit.best.X_WO, id, out);
  out["grasps_tried"] = tried;
  out["plan_ms"] = total.ms();
  return out;
}

}  // namespace tandem::app
