#include "planning/base_placement.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "common/stopwatch.h"
#include "scene/kinematics.h"

namespace tandem::planning {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPi = std::numbers::pi;

void Demand(bool ok, const char* field, double value, const char* limit) {
  if (!ok) {
    throw std::invalid_argument(std::string("BasePlacementParams.") + field + " = " +
                                std::to_string(value) + " must be " + limit);
  }
}

std::string FormatPose(const BasePose& p) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "(x %.3f m, y %.3f m, theta %.3f rad)", p.x_m, p.y_m,
                WrapAngle(p.theta_rad));
  return buf;
}

std::vector<double> AsVector(const BasePose& p) { return {p.x_m, p.y_m, p.theta_rad}; }

BasePose Lerp(const BasePose& a, const BasePose& b, double t) {
  return {a.x_m + t * (b.x_m - a.x_m), a.y_m + t * (b.y_m - a.y_m),
          a.theta_rad + t * (b.theta_rad - a.theta_rad)};
}

/** Yaw of a rotation about (roughly) z: the heading of its x axis in the xy plane. */
double Yaw(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

}  // namespace

double WrapAngle(double angle_rad) {
  double a = std::fmod(angle_rad + kPi, 2 * kPi);
  if (a < 0) a += 2 * kPi;
  return a - kPi;
}

const char* BasePathStatusName(BasePathStatus status) {
  switch (status) {
    case BasePathStatus::kClear:
      return "clear";
    case BasePathStatus::kBlocked:
      return "blocked";
    case BasePathStatus::kCancelled:
      return "cancelled";
  }
  return "?";
}

const char* BasePlacementStatusName(BasePlacementStatus status) {
  switch (status) {
    case BasePlacementStatus::kFound:
      return "found";
    case BasePlacementStatus::kUnreachable:
      return "unreachable";
    case BasePlacementStatus::kCancelled:
      return "cancelled";
  }
  return "?";
}

void BasePlacementParams::Validate() const {
  if (base_joints.size() != 3) {
    throw std::invalid_argument("BasePlacementParams.base_joints has " +
                                std::to_string(base_joints.size()) +
                                " names; it needs 3 (x, y, theta)");
  }
  if (edge_distances_m.empty() || lateral_offsets_m.empty() || yaw_offsets_rad.empty()) {
    throw std::invalid_argument(
        "BasePlacementParams: edge_distances_m, lateral_offsets_m and yaw_offsets_rad must not "
        "be empty");
  }
  for (const double d : edge_distances_m) Demand(d > 0, "edge_distances_m[]", d, "> 0");
  Demand(max_edge_distance_m > 0, "max_edge_distance_m", max_edge_distance_m, "> 0");
  Demand(max_scored_candidates >= 1, "max_scored_candidates", max_scored_candidates, ">= 1");
  Demand(max_grasps >= 1, "max_grasps", max_grasps, ">= 1");
  Demand(enough_grasps >= 1, "enough_grasps", enough_grasps, ">= 1");
  Demand(max_reach_m > 0, "max_reach_m", max_reach_m, "> 0");
  Demand(approach_offset_m >= 0, "approach_offset_m", approach_offset_m, ">= 0");
  Demand(lift_m >= 0, "lift_m", lift_m, ">= 0");
  Demand(cartesian_step_m > 0, "cartesian_step_m", cartesian_step_m, "> 0");
  Demand(max_cartesian_joint_step_rad > 0, "max_cartesian_joint_step_rad",
         max_cartesian_joint_step_rad, "> 0");
  Demand(reach_padding_m >= 0, "reach_padding_m", reach_padding_m, ">= 0");
  Demand(timeout_s > 0, "timeout_s", timeout_s, "> 0");
  Demand(drive_padding_m >= 0, "drive_padding_m", drive_padding_m, ">= 0");
  Demand(check_step_m > 0, "check_step_m", check_step_m, "> 0");
  Demand(check_step_rad > 0, "check_step_rad", check_step_rad, "> 0");
  Demand(turn_cost_m_per_rad >= 0, "turn_cost_m_per_rad", turn_cost_m_per_rad, ">= 0");
  Demand(speed_scale > 0 && speed_scale <= 1, "speed_scale", speed_scale, "in (0, 1]");
}

BasePlanner::BasePlanner(const scene::RobotModel& robot, const Eigen::Isometry3d& X_WB,
                         BasePlacementParams params)
    : robot_(&robot),
      X_WB_(X_WB),
      yaw_WB_(Yaw(X_WB.linear())),
      params_((params.Validate(), std::move(params))),
      space_(MakeJointSpace(robot, params_.base_joints)),
      chain_(robot, params_.chain_base_link, params_.tool_link),
      linear_chain_(robot, params_.linear_chain_base_link, params_.tool_link) {
  // A base pose means (x, y, theta) of the root frame only when the joints are exactly that.
  const Eigen::Vector3d axes[3] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                   Eigen::Vector3d::UnitZ()};
  for (int i = 0; i < 3; ++i) {
    const auto& j = robot.joints()[*robot.FindJoint(params_.base_joints[i])];
    const bool type_ok =
        i < 2 ? j.type == scene::JointType::kPrismatic
              : (j.type == scene::JointType::kRevolute || j.type == scene::JointType::kContinuous);
    if (!type_ok || !j.X_PJ.linear().isIdentity(1e-9) || !j.axis_J.isApprox(axes[i], 1e-9)) {
      throw std::invalid_argument("BasePlacementParams.base_joints[" + std::to_string(i) + "]: '" +
                                  j.name + "' is not a " + (i < 2 ? "prismatic" : "revolute") +
                                  " joint along the " + "xyz"[i] + " axis of its parent");
    }
  }
  for (const int qi : chain_.q_indices()) {
    if (std::find(space_.q_indices.begin(), space_.q_indices.end(), qi) != space_.q_indices.end()) {
      throw std::invalid_argument("BasePlacementParams.chain_base_link: the chain " +
                                  params_.chain_base_link + " -> " + params_.tool_link +
                                  " moves a base joint");
    }
  }
}

BasePose BasePlanner::Pose(const std::vector<double>& q_full) const {
  const std::vector<double> b = space_.Extract(q_full);
  return {b[0], b[1], b[2]};
}

void BasePlanner::SetPose(const BasePose& pose, std::vector<double>& q_full) const {
  space_.Insert(AsVector(pose), q_full);
}

double BasePlanner::TravelCost(const BasePose& a, const BasePose& b) const {
  return std::hypot(b.x_m - a.x_m, b.y_m - a.y_m) +
         params_.turn_cost_m_per_rad * std::abs(WrapAngle(b.theta_rad - a.theta_rad));
}

std::vector<BasePose> BasePlanner::Candidates(const scene::Table& table,
                                              const Eigen::Vector3d& p_WO,
                                              const BasePose& from) const {
  const Eigen::Vector3d p_TO = table.X_WT.inverse() * p_WO;
  const Eigen::Vector2d half = 0.5 * table.size_m;
  const Eigen::Isometry3d X_BW = X_WB_.inverse();
  const Eigen::Vector2d normals[4] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  std::vector<BasePose> out;
  for (const Eigen::Vector2d& n_T : normals) {
    const double half_n = std::abs(n_T.dot(half));
    const double to_edge = half_n - n_T.dot(p_TO.head<2>());
    if (to_edge > params_.max_edge_distance_m) continue;
    const Eigen::Vector2d foot_T = p_TO.head<2>() + to_edge * n_T;
    const Eigen::Vector2d t_T(-n_T.y(), n_T.x());
    for (const double d : params_.edge_distances_m) {
      for (const double l : params_.lateral_offsets_m) {
        const Eigen::Vector2d c_T = foot_T + d * n_T + l * t_T;
        const Eigen::Vector3d c_W = table.X_WT * Eigen::Vector3d(c_T.x(), c_T.y(), 0);
        const double heading_W = std::atan2(p_WO.y() - c_W.y(), p_WO.x() - c_W.x());
        Eigen::Vector3d c_B = X_BW * Eigen::Vector3d(c_W.x(), c_W.y(), X_WB_.translation().z());
        for (const double yaw : params_.yaw_offsets_rad) {
          out.push_back({c_B.x(), c_B.y(), WrapAngle(heading_W + yaw - yaw_WB_)});
        }
      }
    }
  }
  std::stable_sort(out.begin(), out.end(), [&](const BasePose& a, const BasePose& b) {
    return TravelCost(from, a) < TravelCost(from, b);
  });
  return out;
}

int BasePlanner::CountReachable(const std::vector<double>& q_full,
                                const std::vector<Eigen::Isometry3d>& grasps_W,
                                const StageValidityFn& valid, const CancelToken& cancel) const {
  const BasePlacementParams& p = params_;
  const Eigen::Vector3d p_W_chain =
      scene::ForwardKinematics(*robot_, q_full, X_WB_)[chain_.base_link()].translation();
  const auto grasp_ok = [&](const std::vector<double>& q) {
    return valid(q, ContactMode::kTouchTarget, p.reach_padding_m);
  };
  int count = 0;
  const int n = std::min(static_cast<int>(grasps_W.size()), p.max_grasps);
  for (int i = 0; i < n && count < p.enough_grasps && !cancel.cancelled(); ++i) {
    // Out of the arm's reach for any joint values: no IK needed to know.
    if ((grasps_W[i].translation() - p_W_chain).norm() > p.max_reach_m) continue;
    // The pick's seeds, so that the same grasp solution is found.
    const IkResult g = SolveIk(chain_, grasps_W[i], q_full, p.ik, X_WB_, grasp_ok, cancel);
    if (g.status != IkStatus::kSolved) continue;
    const Eigen::Vector3d back_W = -p.approach_offset_m * grasps_W[i].linear().col(0);
    if (!StraightLineValid(g.q, grasps_W[i], back_W, ContactMode::kTouchTarget, valid)) continue;
    std::vector<double> q_pre = g.q;
    if (p.approach_offset_m > 0) {
      const IkResult r =
          SolveIk(linear_chain_, PregraspPose(grasps_W[i], p.approach_offset_m), g.q, p.ik, X_WB_);
      q_pre = r.q;
      if (r.status != IkStatus::kSolved || !valid(q_pre, ContactMode::kFree, p.reach_padding_m)) {
        continue;
      }
    }
    if (!StraightLineValid(g.q, grasps_W[i], {0, 0, p.lift_m}, ContactMode::kTouchTarget, valid)) {
      continue;
    }
    ++count;
  }
  return count;
}

bool BasePlanner::StraightLineValid(std::vector<double> q, const Eigen::Isometry3d& X_WG0,
                                    const Eigen::Vector3d& d_W, ContactMode mode,
                                    const StageValidityFn& valid) const {
  if (d_W.norm() == 0) return true;
  const int n = std::max(1, static_cast<int>(std::ceil(d_W.norm() / params_.cartesian_step_m)));
  IkParams ik = params_.ik;
  ik.num_seeds = 1;  // continuity: each waypoint from the previous one, as the pick runs it
  for (int k = 1; k <= n; ++k) {
    Eigen::Isometry3d X = X_WG0;
    X.translation() += d_W * (static_cast<double>(k) / n);
    const IkResult r = SolveIk(linear_chain_, X, q, ik, X_WB_);
    if (r.status != IkStatus::kSolved) return false;
    for (const int qi : linear_chain_.q_indices()) {
      if (std::abs(r.q[qi] - q[qi]) > params_.max_cartesian_joint_step_rad) return false;
    }
    if (!valid(r.q, mode, params_.reach_padding_m)) return false;
    q = r.q;
  }
  return true;
}

bool BasePlanner::CheckPolyline(const std::vector<double>& q_start,
                                const std::vector<BasePose>& poses, const StageValidityFn& valid,
                                const CancelToken& cancel, BasePath& out) const {
  const double pad = params_.drive_padding_m;
  std::vector<double> q = q_start;
  out.path = {AsVector(poses.front())};
  SetPose(poses.front(), q);
  ++out.checks;
  if (!valid(q, ContactMode::kFree, pad)) {
    out.status = BasePathStatus::kBlocked;
    out.q_blocked = q;
    out.free_fraction = 0;
    out.reason = "the start pose " + FormatPose(poses.front()) + " is in collision";
    return false;
  }
  double total = 0;
  for (size_t i = 0; i + 1 < poses.size(); ++i) total += TravelCost(poses[i], poses[i + 1]);
  double done = 0;
  for (size_t i = 0; i + 1 < poses.size(); ++i) {
    const BasePose& a = poses[i];
    const BasePose& b = poses[i + 1];
    const double dist = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
    const double turn = std::abs(b.theta_rad - a.theta_rad);
    if (dist == 0 && turn == 0) continue;
    const int n = std::max(1, static_cast<int>(std::ceil(std::max(dist / params_.check_step_m,
                                                                  turn / params_.check_step_rad))));
    BasePose last = a;
    for (int k = 1; k <= n; ++k) {
      if (cancel.cancelled()) {
        out.status = BasePathStatus::kCancelled;
        out.reason = "cancelled while checking the base path";
        return false;
      }
      const double t = static_cast<double>(k) / n;
      const BasePose s = Lerp(a, b, t);
      SetPose(s, q);
      ++out.checks;
      if (!valid(q, ContactMode::kFree, pad)) {
        out.status = BasePathStatus::kBlocked;
        out.q_blocked = q;
        if (k > 1) out.path.push_back(AsVector(last));
        const double seg = TravelCost(a, b);
        out.free_fraction = total > 0 ? (done + seg * (k - 1) / n) / total : 0;
        out.reason = "the robot collides at " + FormatPose(s) + " (padding " +
                     std::to_string(pad).substr(0, 5) + " m)";
        return false;
      }
      last = s;
    }
    done += TravelCost(a, b);
    out.path.push_back(AsVector(b));
  }
  out.status = BasePathStatus::kClear;
  out.free_fraction = 1;
  return true;
}

BasePath BasePlanner::PlanPath(const std::vector<double>& q_start, const BasePose& goal,
                               const StageValidityFn& valid, const CancelToken& cancel) const {
  const BasePose s = Pose(q_start);
  BasePose g = goal;
  g.theta_rad = s.theta_rad + WrapAngle(goal.theta_rad - s.theta_rad);
  const auto finish = [&](BasePath& path, const char* method) {
    path.method = path.ok() ? method : "";
    path.trajectory = Trajectory::FromPath(space_, path.path, params_.speed_scale);
    return path;
  };
  BasePath straight;
  if (CheckPolyline(q_start, {s, g}, valid, cancel, straight)) return finish(straight, "straight");
  if (straight.status == BasePathStatus::kCancelled || straight.free_fraction == 0) {
    return finish(straight, "");
  }
  // Turning in place first sweeps less: the arm at the side swings wide in a diagonal drive.
  std::vector<double> headings = {s.theta_rad, g.theta_rad};
  const double dx = g.x_m - s.x_m, dy = g.y_m - s.y_m;
  if (std::hypot(dx, dy) > 1e-6) {
    headings.push_back(std::atan2(dy, dx));
    headings.push_back(std::atan2(dy, dx) + kPi);
  }
  int checks = straight.checks;
  for (const double h : headings) {
    const double hh = s.theta_rad + WrapAngle(h - s.theta_rad);
    const BasePose turned{s.x_m, s.y_m, hh};
    const BasePose driven{g.x_m, g.y_m, hh};
    const BasePose end{g.x_m, g.y_m, hh + WrapAngle(g.theta_rad - hh)};
    BasePath rdr;
    const bool ok = CheckPolyline(q_start, {s, turned, driven, end}, valid, cancel, rdr);
    checks += rdr.checks;
    if (ok) {
      rdr.checks = checks;
      return finish(rdr, "rotate_drive_rotate");
    }
    if (rdr.status == BasePathStatus::kCancelled) return finish(rdr, "");
  }
  straight.checks = checks;
  straight.reason =
      "every base path to " + FormatPose(g) +
      " collides (straight and rotate-drive-rotate); the straight one: " + straight.reason;
  return finish(straight, "");
}

BasePlacement BasePlanner::FindPlacement(const std::vector<double>& q_start,
                                         const scene::Table& table, const Eigen::Vector3d& p_WO,
                                         const std::vector<Eigen::Isometry3d>& grasps_W,
                                         const StageValidityFn& valid, const CancelToken& cancel,
                                         const ReachFn& reach) const {
  const auto t0 = Clock::now();
  BasePlacement out;
  const BasePose from = Pose(q_start);
  std::vector<BasePose> cands = Candidates(table, p_WO, from);
  cands.insert(cands.begin(), from);
  out.candidates = static_cast<int>(cands.size());
  int valid_poses = 0, clear_paths = 0;
  bool timed_out = false;
  for (size_t i = 0; i < cands.size() && out.scored < params_.max_scored_candidates; ++i) {
    if (cancel.cancelled()) break;
    if (SecondsSince(t0) > params_.timeout_s) {
      timed_out = true;
      break;
    }
    std::vector<double> q = q_start;
    SetPose(cands[i], q);
    // Where it stands it stands: the current pose needs neither clearance nor a path.
    const bool here = i == 0;
    if (!here && !valid(q, ContactMode::kFree, params_.drive_padding_m)) continue;
    ++valid_poses;
    BasePath path;
    if (!here) {
      path = PlanPath(q_start, cands[i], valid, cancel);
      if (!path.ok()) continue;
    } else {
      path.status = BasePathStatus::kClear;
      path.free_fraction = 1;
      path.path = {AsVector(from)};
      path.method = "straight";
      path.trajectory = Trajectory::FromPath(space_, path.path, params_.speed_scale);
    }
    ++clear_paths;
    ++out.scored;
    const int n = reach ? reach(q) : CountReachable(q, grasps_W, valid, cancel);
    if (n <= out.grasps_reachable) continue;
    out.status = BasePlacementStatus::kFound;
    out.pose = cands[i];
    out.grasps_reachable = n;
    out.path = std::move(path);
    // Where it stands, any reachable grasp will do: no drive for a marginally better pose.
    if (n >= params_.enough_grasps || (here && n > 0)) break;
  }
  out.time_s = SecondsSince(t0);
  if (cancel.cancelled()) {
    out.status = BasePlacementStatus::kCancelled;
    out.reason = "cancelled during the base placement search";
  } else if (!out.ok()) {
    out.reason = "no base pose reaches a grasp of the object: " + std::to_string(out.candidates) +
                 " candidates, " + std::to_string(valid_poses) + " collision free, " +
                 std::to_string(clear_paths) + " with a clear path, " + std::to_string(out.scored) +
                 " checked by IK (" +
                 std::to_string(std::min<int>(params_.max_grasps, grasps_W.size())) +
                 " grasps each)" + (timed_out ? "; the search ran out of time" : "");
  }
  return out;
}

const char* HeadAimStatusName(HeadAimStatus status) {
  switch (status) {
    case HeadAimStatus::kAimed:
      return "aimed";
    case HeadAimStatus::kOutOfLimits:
      return "out_of_limits";
    case HeadAimStatus::kUnreachable:
      return "unreachable";
  }
  return "?";
}

namespace {

/** A revolute joint of the head: its q index, limits and whether it has any. */
struct HeadJoint {
  int joint = -1;
  int q = -1;
  double lower = 0, upper = 0;
  bool limited = true;
};

HeadJoint FindHeadJoint(const scene::RobotModel& robot, const std::string& name,
                        const char* field) {
  const auto j = robot.FindJoint(name);
  if (!j) throw std::invalid_argument(std::string("HeadAimParams.") + field + ": no joint " + name);
  const scene::Joint& joint = robot.joints()[*j];
  if ((joint.type != scene::JointType::kRevolute && joint.type != scene::JointType::kContinuous) ||
      joint.q_index < 0) {
    throw std::invalid_argument(std::string("HeadAimParams.") + field + ": '" + name +
                                "' is not a revolute joint with a position of its own");
  }
  return {*j, joint.q_index, joint.lower, joint.upper, joint.type == scene::JointType::kRevolute};
}

/** The signed angle about unit axis a that turns u's projection onto v's, or 0 if degenerate. */
double AngleAbout(const Eigen::Vector3d& a, const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  const Eigen::Vector3d up = u - a.dot(u) * a;
  const Eigen::Vector3d vp = v - a.dot(v) * a;
  if (up.norm() < 1e-9 || vp.norm() < 1e-9) return 0;
  return std::atan2(a.dot(up.cross(vp)), up.dot(vp));
}

}  // namespace

HeadAim HeadAnglesToLookAt(const scene::RobotModel& robot, const std::vector<double>& q_full,
                           const Eigen::Isometry3d& X_WB, const std::string& camera_link,
                           const Eigen::Vector3d& p_W, const HeadAimParams& params) {
  const auto cam = robot.FindLink(camera_link);
  if (!cam) throw std::invalid_argument("camera_link: no link " + camera_link);
  if (!(params.tolerance_rad > 0) || params.max_iterations < 1 ||
      !(params.view_axis_C.norm() > 0)) {
    throw std::invalid_argument(
        "HeadAimParams: tolerance_rad must be > 0, max_iterations >= 1 and view_axis_C non-zero");
  }
  const HeadJoint joints[2] = {FindHeadJoint(robot, params.pan_joint, "pan_joint"),
                               FindHeadJoint(robot, params.tilt_joint, "tilt_joint")};
  const Eigen::Vector3d v_C = params.view_axis_C.normalized();
  std::vector<double> q = q_full;
  HeadAim out;
  bool clamped[2] = {false, false};
  const auto error = [&](const std::vector<Eigen::Isometry3d>& X_WL, Eigen::Vector3d* v_W,
                         Eigen::Vector3d* d_W) {
    const Eigen::Isometry3d& X_WC = X_WL[*cam];
    *v_W = X_WC.linear() * v_C;
    *d_W = p_W - X_WC.translation();
    return d_W->norm() < 1e-6 ? kPi : std::acos(std::clamp(v_W->dot(d_W->normalized()), -1.0, 1.0));
  };
  Eigen::Vector3d v_W, d_W;
  for (int it = 0; it < params.max_iterations; ++it) {
    for (int k = 0; k < 2; ++k) {
      const HeadJoint& h = joints[k];
      const auto X_WL = scene::ForwardKinematics(robot, q, X_WB);
      error(X_WL, &v_W, &d_W);
      const scene::Joint& joint = robot.joints()[h.joint];
      const Eigen::Vector3d a_W =
          (X_WL[joint.parent_link].linear() * joint.X_PJ.linear() * joint.axis_J).normalized();
      double value = q[h.q] + AngleAbout(a_W, v_W, d_W);
      if (!h.limited) value = WrapAngle(value);
      clamped[k] = h.limited && (value < h.lower || value > h.upper);
      q[h.q] = h.limited ? std::clamp(value, h.lower, h.upper) : value;
    }
    out.error_rad = error(scene::ForwardKinematics(robot, q, X_WB), &v_W, &d_W);
    if (out.error_rad <= params.tolerance_rad) break;
  }
  out.pan_rad = q[joints[0].q];
  out.tilt_rad = q[joints[1].q];
  char buf[160];
  if (out.error_rad <= params.tolerance_rad) {
    out.status = HeadAimStatus::kAimed;
  } else if (clamped[0] || clamped[1]) {
    out.status = HeadAimStatus::kOutOfLimits;
    std::snprintf(buf, sizeof(buf), "the point needs %s beyond its limits; aimed %.3f rad off",
                  clamped[0] ? params.pan_joint.c_str() : params.tilt_joint.c_str(), out.error_rad);
    out.reason = buf;
  } else {
    out.status = HeadAimStatus::kUnreachable;
    std::snprintf(buf, sizeof(buf),
                  "no pan and tilt aim %s at the point (%.3f rad off after %d iterations)",
                  camera_link.c_str(), out.error_rad, params.max_iterations);
    out.reason = buf;
  }
  return out;
}

}  // namespace tandem::planning
