// Recovery after a stop and job state that matches what happened (issue 9, items 4-6), on the
// fixed-base arm in physics: home, gripper and joint jog motions (limits and collisions
// checked, the arm never driven into the table), a compliant grasp that fails its lift ends
// the job "failed at lift" with its recovery moves reported as such, and a compliant action
// asked with confirm_first plans its launch and waits for Confirm like a pick.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <mutex>

#include "../test_utilities/arm_world.h"
#include "task/pick_runner.h"
#include "task/robot_executor.h"

namespace tandem::task {

void PrintTo(JobState s, std::ostream* os) { *os << JobStateName(s); }

namespace {

using testing::Alone;
using testing::ArmWorld;
using testing::Box;
using testing::LoadArm;
using testing::TableTop;

/** The index of joint `name` in the model's position vector. */
int QIndex(const scene::RobotModel& robot, const std::string& name) {
  const auto j = robot.FindJoint(name);
  return j ? robot.joints()[*j].q_index : -1;
}

/** The robot touches the table or an object (physics' contacts, the support's force). */
bool Touching(const PickRunner& r) {
  return !r.world().RobotContacts().empty() || r.world().support_force_N() > 0.5;
}

MotionRequest Jog(const std::string& joint, double delta) {
  MotionRequest m;
  m.kind = MotionRequest::Kind::kJog;
  m.joint = joint;
  m.delta = delta;
  return m;
}

/** The arm's table with nothing on it: what a jog may touch is the table and the arm itself. */
scene::Scene Bare(const ArmWorld& w) {
  scene::Scene s = w.scene;
  s.objects.clear();
  return s;
}

TEST(RecoveryTest, JogMovesOneJointSlowlyWithinItsLimitsAndHomeBringsTheArmBack) {
  const ArmWorld w = LoadArm();
  PickRunner runner(Bare(w), *w.robot, w.q_home, PickRunnerParamsFor(*w.robot));
  runner.Settle();
  ASSERT_FALSE(Touching(runner));
  const std::vector<std::string> joints = runner.JogJoints();
  ASSERT_GE(joints.size(), 6u);
  const std::string joint = "shoulder_pan_joint";
  const int qi = QIndex(*w.robot, joint);
  ASSERT_GE(qi, 0);
  const double q0 = runner.world().joint_positions()[qi];
  double fastest = 0, last = q0, last_t = runner.world().time_s();
  const MotionOutcome o = runner.RunMotion(Jog(joint, 0.3), {}, [&](const PickProgress& p) {
    EXPECT_EQ(p.label, "jog");
    const double q = runner.world().joint_positions()[qi];
    const double dt = p.sim_time_s - last_t;
    if (dt > 0) fastest = std::max(fastest, std::abs(q - last) / dt);
    last = q;
    last_t = p.sim_time_s;
  });
  EXPECT_EQ(o.status, task::MotionStatus::kSuccess) << o.reason;
  EXPECT_NEAR(runner.world().joint_positions()[qi] - q0, 0.3, 0.01);
  EXPECT_NEAR(o.moved, 0.3, 0.01);
  // Slowly: about MotionParams::jog_speed (0.25 rad/s), never at the URDF's 2 rad/s.
  EXPECT_LT(fastest, 0.5);
  EXPECT_GT(o.sim_time_s, 1.0);
  // The other joints held still.
  for (const auto& name : joints) {
    if (name == joint) continue;
    const int k = QIndex(*w.robot, name);
    EXPECT_NEAR(runner.world().joint_positions()[k], w.q_home[k], 0.02) << name;
  }
  // Past the limit: clipped there; at the limit: refused with the limit named.
  const MotionOutcome to_limit = runner.RunMotion(Jog("elbow_flex_joint", 0.5));
  EXPECT_EQ(to_limit.status, task::MotionStatus::kSuccess) << to_limit.reason;
  const int ei = QIndex(*w.robot, "elbow_flex_joint");
  if (std::abs(runner.world().joint_positions()[ei]) < 1e-3) {
    const MotionOutcome at = runner.RunMotion(Jog("elbow_flex_joint", 0.1));
    EXPECT_EQ(at.status, task::MotionStatus::kAtLimit) << at.reason;
    EXPECT_NE(at.reason.find("upper limit"), std::string::npos) << at.reason;
  }
  EXPECT_EQ(runner.RunMotion(Jog("no_such_joint", 0.1)).status,
            task::MotionStatus::kInvalidRequest);
  EXPECT_EQ(runner.RunMotion(Jog(joint, 2.0)).status, task::MotionStatus::kInvalidRequest);
  // Home: every planning joint back at the home pose, nothing touched.
  MotionRequest home;
  home.kind = MotionRequest::Kind::kHome;
  const MotionOutcome h = runner.RunMotion(home);
  EXPECT_EQ(h.status, task::MotionStatus::kSuccess) << h.reason;
  for (const auto& name : joints) {
    const int k = QIndex(*w.robot, name);
    EXPECT_NEAR(runner.world().joint_positions()[k], w.q_home[k], 0.02) << name;
  }
  EXPECT_FALSE(Touching(runner));
}

TEST(RecoveryTest, AJogNeverDrivesTheArmIntoTheTable) {
  const ArmWorld w = LoadArm();
  // Every joint both ways, 0.5 rad at a time until it stops: a jog that would collide stops
  // before it ("blocked", naming what it would hit) and leaves the arm touching nothing.
  int blocked = 0;
  for (const std::string joint : {"shoulder_lift_joint", "elbow_flex_joint", "wrist_flex_joint"}) {
    for (const double sign : {1.0, -1.0}) {
      PickRunner runner(Bare(w), *w.robot, w.q_home, PickRunnerParamsFor(*w.robot));
      runner.Settle();
      ASSERT_FALSE(Touching(runner));
      for (int i = 0; i < 6; ++i) {
        const MotionOutcome o = runner.RunMotion(Jog(joint, 0.5 * sign));
        SCOPED_TRACE(joint + " " + std::to_string(sign) + " #" + std::to_string(i) + ": " +
                     task::StatusName(o.status) + " " + o.reason);
        std::printf("%-20s %+.1f #%d: %-8s %s\n", joint.c_str(), 0.5 * sign, i,
                    task::StatusName(o.status), o.reason.c_str());
        EXPECT_FALSE(Touching(runner));
        if (o.status == task::MotionStatus::kBlocked) {
          ++blocked;
          EXPECT_NE(o.reason.find(" - "), std::string::npos);
        }
        if (o.status != task::MotionStatus::kSuccess) break;
      }
    }
  }
  EXPECT_GE(blocked, 1) << "no jog reached the table: the check was never exercised";
}

TEST(RecoveryTest, GripperOpensAndCloses) {
  const ArmWorld w = LoadArm();
  PickRunner runner(w.scene, *w.robot, w.q_home, PickRunnerParamsFor(*w.robot));
  const int fi = QIndex(*w.robot, "gripper_left_finger_joint");
  MotionRequest g;
  g.kind = MotionRequest::Kind::kGripper;
  g.open = false;
  EXPECT_EQ(runner.RunMotion(g).status, task::MotionStatus::kSuccess);
  EXPECT_LT(runner.world().joint_positions()[fi], 0.003);
  g.open = true;
  EXPECT_EQ(runner.RunMotion(g).status, task::MotionStatus::kSuccess);
  EXPECT_GT(runner.world().joint_positions()[fi], 0.04);
}

/** Collects the executor's reports. */
struct Jobs {
  std::mutex mu;
  std::condition_variable cv;
  std::vector<JobInfo> updates;
  RobotExecutor::JobCallback Fn() {
    return [this](const JobInfo& j) {
      std::lock_guard<std::mutex> lock(mu);
      updates.push_back(j);
      cv.notify_all();
    };
  }
  /** The first update of `id` with `pred`, waiting up to 240 s; nullopt on timeout. */
  std::optional<JobInfo> WaitFor(const std::string& id,
                                 const std::function<bool(const JobInfo&)>& pred) {
    std::unique_lock<std::mutex> lock(mu);
    std::optional<JobInfo> got;
    cv.wait_for(lock, std::chrono::seconds(240), [&] {
      for (const auto& u : updates) {
        if (u.id == id && pred(u)) {
          got = u;
          return true;
        }
      }
      return false;
    });
    return got;
  }
};

RobotExecutorParams Fast() {
  RobotExecutorParams p;
  p.sim_speed = 0;
  return p;
}

TEST(RecoveryTest, AGraspThatFailsItsLiftEndsTheJobAtTheLiftWithItsRecoveryReported) {
  const ArmWorld w = LoadArm();
  // Nothing under the hand: the fingers close on air, the lift finds nothing held.
  scene::Scene s = w.scene;
  s.objects.clear();
  Jobs jobs;
  RobotExecutor ex(s, *w.robot, w.q_home, Fast(), jobs.Fn());
  JobRequest r;
  r.compliant.emplace();
  r.compliant->action = "grasp";
  r.compliant->target_W = {0.55, 0.05, TableTop(s) + 0.03};
  r.compliant->support_d = -TableTop(s);
  r.compliant->top_height_m = 0.03;
  r.compliant->grasp_width_m = 0.04;
  const JobInfo queued = ex.Submit(r);
  EXPECT_EQ(queued.stages,
            (std::vector<std::string>{"launch", "guarded_move", "close", "lift", "home"}));
  const auto end = jobs.WaitFor(queued.id, [](const JobInfo& j) { return IsTerminal(j.state); });
  ASSERT_TRUE(end);
  ASSERT_TRUE(end->compliant_outcome);
  EXPECT_EQ(end->state, JobState::kFailed) << end->message;
  EXPECT_EQ(end->compliant_outcome->status, task::CompliantStatus::kGraspFailed)
      << end->compliant_outcome->reason;
  EXPECT_EQ(end->stage, "lift");
  EXPECT_EQ(end->failed_stage, "lift");
  EXPECT_EQ(end->recovered, (std::vector<std::string>{"release", "retreat", "home"}));
  EXPECT_LT(end->progress, 0.85) << "recovery moves must not advance the progress";
  EXPECT_TRUE(end->recovery_stage.empty());
  // While it recovered, the job said so and kept the stage where it failed.
  bool saw_recovery = false;
  int64_t seq = 0;
  {
    std::lock_guard<std::mutex> lock(jobs.mu);
    for (const auto& u : jobs.updates) {
      EXPECT_GT(u.seq, seq) << "every report is numbered after the one before";
      seq = u.seq;
      if (!u.recovery_stage.empty()) {
        saw_recovery = true;
        EXPECT_EQ(u.failed_stage, "lift");
        EXPECT_EQ(u.stage, "lift");
        EXPECT_EQ(u.state, JobState::kRunning);
      }
    }
  }
  EXPECT_TRUE(saw_recovery);
}

TEST(RecoveryTest, AConfirmFirstCompliantActionPlansItsLaunchAndWaitsForConfirm) {
  const ArmWorld w = LoadArm();
  const scene::Scene s = Alone(w.scene, Box({0.05f, 0.07f, 0.05f}, 0.2), 0.55, 0.05, 0.3);
  Jobs jobs;
  RobotExecutor ex(s, *w.robot, w.q_home, Fast(), jobs.Fn());
  JobRequest r;
  r.compliant.emplace();
  r.compliant->action = "push";
  r.compliant->target_W = {0.55, 0.05, TableTop(s) + 0.05};
  r.compliant->support_d = -TableTop(s);
  r.compliant->top_height_m = 0.05;
  r.confirm_first = true;
  const JobInfo queued = ex.Submit(r);
  const auto awaiting = jobs.WaitFor(queued.id, [](const JobInfo& j) {
    return j.state == JobState::kAwaitingConfirmation || IsTerminal(j.state);
  });
  ASSERT_TRUE(awaiting);
  ASSERT_EQ(awaiting->state, JobState::kAwaitingConfirmation) << awaiting->message;
  ASSERT_TRUE(awaiting->preview);
  EXPECT_EQ(awaiting->preview->status, task::PickStatus::kPlanned);
  EXPECT_EQ(awaiting->preview->grasp_kind, "push");
  // The path goes to the launch pose, then down and along the push (12 cm) at table height.
  const auto& path = awaiting->preview->tool_path_W;
  ASSERT_GE(path.size(), 5u);
  EXPECT_NEAR(path.back().z(), TableTop(s), 0.03);
  EXPECT_EQ(awaiting->preview->q_grasp.size(), w.q_home.size());
  // Nothing moved while it waits.
  const WorldState before = ex.World();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(ex.World().q, before.q);
  ex.Confirm(queued.id);
  const auto end = jobs.WaitFor(queued.id, [](const JobInfo& j) { return IsTerminal(j.state); });
  ASSERT_TRUE(end);
  ASSERT_TRUE(end->compliant_outcome);
  EXPECT_EQ(end->state, JobState::kDone) << end->message;
  EXPECT_GE(end->compliant_outcome->object_moved_m, 0.03);
}

TEST(RecoveryTest, MotionJobsAreRefusedWhileTheEStopIsEngagedAndRunAfterRelease) {
  const ArmWorld w = LoadArm();
  Jobs jobs;
  RobotExecutor ex(w.scene, *w.robot, w.q_home, Fast(), jobs.Fn());
  JobRequest r;
  r.motion = MotionRequest{};  // home
  ex.EngageEStop("test");
  try {
    ex.Submit(r);
    ADD_FAILURE() << "a motion job was accepted while the e-stop is engaged";
  } catch (const ServiceError& e) {
    EXPECT_EQ(e.code(), "estop_engaged");
  }
  ex.ReleaseEStop();
  const JobInfo queued = ex.Submit(r);
  EXPECT_EQ(queued.stages, std::vector<std::string>{"home"});
  const auto end = jobs.WaitFor(queued.id, [](const JobInfo& j) { return IsTerminal(j.state); });
  ASSERT_TRUE(end);
  EXPECT_EQ(end->state, JobState::kDone) << end->message;
  ASSERT_TRUE(end->motion_outcome);
  EXPECT_EQ(end->motion_outcome->kind, "home");
}

}  // namespace
}  // namespace tandem::task
