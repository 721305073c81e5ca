// The robot executor over the default scene's physics: one job at a time, stage and
// progress reported, confirm-first jobs plan a preview and run the previewed grasp, the
// e-stop stops motion within one control tick and refuses jobs until released, a cancelled
// job leaves the robot where a next job can start from.
#include "task/robot_executor.h"

#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <set>

#include "../test_utilities/default_world.h"
#include "experiment/oracle_world.h"
#include "scene/scene_robot.h"

namespace tandem::task {

void PrintTo(JobState s, std::ostream* os) { *os << JobStateName(s); }

namespace {

using Loaded = tandem::testing::DefaultWorld;
Loaded LoadDefault() { return Loaded::Load(); }

// A pick job of scene object `name` planned on the oracle (experiment/oracle_world.h): the
// truth of a runner of the same scene, settled as the executor's.
void OracleJob(const Loaded& w, JobRequest& r, const std::string& name) {
  task::PickRunner runner(w.scene, *w.robot, w.q_home);
  r.pick.perceived_object = experiment::OraclePick(runner, name).value().perceived_object;
  r.planning = std::make_shared<const task::PlanningWorld>(runner.planning_world());
  r.model = name;
}

/** Records what the executor reports, and lets a test wait for a condition on it. */
struct Recorder {
  std::mutex mu;
  std::condition_variable cv;
  std::vector<JobInfo> updates;
  std::set<std::string> running_at_once;  // ids seen running while another was running
  std::string running;
  std::atomic<int> world_calls{0};
  WorldState last_world;

  RobotExecutor::JobCallback JobFn() {
    return [this](const JobInfo& j) {
      std::lock_guard<std::mutex> lock(mu);
      if (j.state == JobState::kRunning) {
        if (!running.empty() && running != j.id) running_at_once.insert(j.id);
        running = j.id;
      } else if (running == j.id) {
        running.clear();
      }
      updates.push_back(j);
      cv.notify_all();
    };
  }
  RobotExecutor::WorldCallback WorldFn() {
    return [this](const WorldState& w) {
      std::lock_guard<std::mutex> lock(mu);
      last_world = w;
      ++world_calls;
      cv.notify_all();
    };
  }
  /** Waits (up to 120 s) until some update of job `id` satisfies `pred`. */
  bool WaitFor(const std::string& id, const std::function<bool(const JobInfo&)>& pred) {
    std::unique_lock<std::mutex> lock(mu);
    return cv.wait_for(lock, std::chrono::seconds(120), [&] {
      for (const auto& u : updates) {
        if (u.id == id && pred(u)) return true;
      }
      return false;
    });
  }
};

RobotExecutorParams FastParams() {
  RobotExecutorParams p;
  p.sim_speed = 0;  // as fast as physics runs
  return p;
}

TEST(RobotExecutorTest, PickRunsReportsStagesAndTheWorldShowsTheObjectMoved) {
  const Loaded w = LoadDefault();
  Recorder rec;
  RobotExecutor ex(w.scene, *w.robot, w.q_home, FastParams(), rec.JobFn(), rec.WorldFn());
  JobRequest r;
  OracleJob(w, r, "soup_can");
  r.pick.place_xy_W = Eigen::Vector2d(0.55, -0.20);
  const JobInfo queued = ex.Submit(r);
  EXPECT_EQ(queued.state, JobState::kQueued);
  ASSERT_TRUE(ex.WaitIdle(300));
  const auto done = ex.Find(queued.id);
  ASSERT_TRUE(done);
  ASSERT_EQ(done->state, JobState::kDone) << done->message;
  ASSERT_TRUE(done->outcome);
  EXPECT_TRUE(done->outcome->lifted);
  EXPECT_TRUE(done->outcome->placed);
  EXPECT_DOUBLE_EQ(done->progress, 1.0);
  EXPECT_GT(done->finished_unix_ms, 0);
  // Stages arrived in execution order, progress never went back.
  std::vector<std::string> stages;
  double last_progress = 0;
  for (const auto& u : rec.updates) {
    if (u.id != queued.id || u.stage.empty()) continue;
    if (stages.empty() || stages.back() != u.stage) stages.push_back(u.stage);
    EXPECT_GE(u.progress, last_progress);
    last_progress = u.progress;
  }
  const std::vector<std::string> expected = {"pregrasp", "approach", "close",   "lift", "carry",
                                             "lower",    "release",  "retreat", "home"};
  EXPECT_EQ(stages, expected);
  // The published world is the physics world: the can stands at the place target.
  const int can = 2;
  ASSERT_EQ(w.scene.objects[can].name, "soup_can");
  const Eigen::Vector3d p = ex.World().X_WO[can].translation();
  EXPECT_NEAR(p.x(), 0.55, 0.03);
  EXPECT_NEAR(p.y(), -0.20, 0.03);
  EXPECT_GT(rec.world_calls.load(), 10);
}

TEST(RobotExecutorTest, ConfirmFirstPreviewsThenRunsThePreviewedGraspAndCancelLeavesItStill) {
  const Loaded w = LoadDefault();
  Recorder rec;
  RobotExecutor ex(w.scene, *w.robot, w.q_home, FastParams(), rec.JobFn(), rec.WorldFn());
  JobRequest r;
  OracleJob(w, r, "coffee_cup");
  r.confirm_first = true;
  // A preview that is cancelled: the robot never moves.
  const JobInfo a = ex.Submit(r);
  ASSERT_TRUE(rec.WaitFor(
      a.id, [](const JobInfo& j) { return j.state == JobState::kAwaitingConfirmation; }));
  const std::vector<double> q_before = ex.World().q;
  auto pa = ex.Find(a.id);
  ASSERT_TRUE(pa && pa->preview);
  EXPECT_TRUE(pa->preview->ok()) << pa->preview->reason;
  ASSERT_GE(pa->preview->tool_path_W.size(), 5u);
  // The path ends above the cup (the lift), and passes within 2 cm of the grasp.
  const Eigen::Vector3d cup = w.scene.objects[1].X_WO.translation();
  ASSERT_EQ(w.scene.objects[1].name, "coffee_cup");
  EXPECT_LT((pa->preview->tool_path_W.back() - cup).head<2>().norm(), 0.12);
  double nearest = 1e9;
  for (const auto& p : pa->preview->tool_path_W) {
    nearest = std::min(nearest, (p - pa->preview->X_WG.translation()).norm());
  }
  EXPECT_LT(nearest, 0.02);
  EXPECT_THROW(ex.Confirm("job-9999"), ServiceError);
  ex.Cancel(a.id);
  ASSERT_TRUE(ex.WaitIdle(60));
  EXPECT_EQ(ex.Find(a.id)->state, JobState::kCancelled);
  EXPECT_EQ(ex.World().q, q_before);
  // Confirmed: the previewed grasp is the one that runs.
  const JobInfo b = ex.Submit(r);
  ASSERT_TRUE(rec.WaitFor(
      b.id, [](const JobInfo& j) { return j.state == JobState::kAwaitingConfirmation; }));
  const int previewed = ex.Find(b.id)->preview->grasp_index;
  EXPECT_EQ(ex.Confirm(b.id).state, JobState::kRunning);
  try {
    ex.Confirm(b.id);
    ADD_FAILURE() << "a running job was confirmed twice";
  } catch (const ServiceError& e) {
    EXPECT_EQ(e.code(), "bad_state");
  }
  ASSERT_TRUE(ex.WaitIdle(300));
  const auto done = ex.Find(b.id);
  ASSERT_EQ(done->state, JobState::kDone) << done->message;
  EXPECT_EQ(done->outcome->grasp_index, previewed);
  EXPECT_TRUE(done->outcome->lifted);
  EXPECT_THROW(ex.Cancel(b.id), ServiceError);  // terminal
}

TEST(RobotExecutorTest, EStopStopsWithinOneTickRefusesJobsAndCancelledRobotCanPickAgain) {
  const Loaded w = LoadDefault();
  Recorder rec;
  RobotExecutorParams params = FastParams();
  params.world_rate_hz = 1e6;  // every control tick publishes: the test counts ticks
  RobotExecutor ex(w.scene, *w.robot, w.q_home, params, rec.JobFn(), rec.WorldFn());
  JobRequest r;
  OracleJob(w, r, "soup_can");
  const JobInfo a = ex.Submit(r);
  const JobInfo queued = ex.Submit(r);  // waits behind a
  ASSERT_TRUE(rec.WaitFor(
      a.id, [](const JobInfo& j) { return j.stage == "pregrasp" && j.progress > 0.03; }));
  const int ticks_before = rec.world_calls.load();
  ex.EngageEStop("test e-stop");
  const int ticks_at_stop = rec.world_calls.load();
  ASSERT_TRUE(ex.WaitIdle(60));
  // At most the tick in flight when the e-stop came, then the one final state publish.
  EXPECT_LE(rec.world_calls.load() - ticks_at_stop, 2) << "ticks before: " << ticks_before;
  EXPECT_EQ(ex.Find(a.id)->state, JobState::kCancelled);
  EXPECT_EQ(ex.Find(a.id)->message, "test e-stop");
  EXPECT_EQ(ex.Find(queued.id)->state, JobState::kCancelled);
  EXPECT_TRUE(ex.estop_engaged());
  try {
    ex.Submit(r);
    ADD_FAILURE() << "a job was accepted under the e-stop";
  } catch (const ServiceError& e) {
    EXPECT_EQ(e.code(), "estop_engaged");
  }
  // Stopped means still: the arm holds where it stopped.
  const std::vector<double> q_stop = ex.World().q;
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(ex.World().q, q_stop);
  // Released, the next job starts from where the arm stopped and picks the can.
  ex.ReleaseEStop();
  const JobInfo c = ex.Submit(r);
  ASSERT_TRUE(ex.WaitIdle(300));
  const auto done = ex.Find(c.id);
  ASSERT_EQ(done->state, JobState::kDone) << done->message;
  EXPECT_TRUE(done->outcome->lifted);
  EXPECT_TRUE(rec.running_at_once.empty()) << "two jobs ran at once";
}

TEST(RobotExecutorTest, BadRequestsAreRefusedNamingTheField) {
  const Loaded w = LoadDefault();
  RobotExecutorParams params = FastParams();
  params.max_queued = 1;
  Recorder rec;
  RobotExecutor ex(w.scene, *w.robot, w.q_home, params, rec.JobFn());
  JobRequest r;
  try {
    ex.Submit(r);  // names no object
    ADD_FAILURE() << "a pick of no object accepted";
  } catch (const ServiceError& e) {
    EXPECT_EQ(e.code(), "invalid_field");
    EXPECT_EQ(e.field(), "perceived_object");
  }
  OracleJob(w, r, "soup_can");
  r.pick.perceived_object = 4711;
  try {
    ex.Submit(r);
    ADD_FAILURE() << "an object outside the job's planning world accepted";
  } catch (const ServiceError& e) {
    EXPECT_EQ(e.field(), "perceived_object");
    EXPECT_NE(std::string(e.what()).find("4711"), std::string::npos) << e.what();
  }
  OracleJob(w, r, "soup_can");
  r.confirm_first = true;  // holds the robot while awaiting
  const JobInfo holding = ex.Submit(r);
  ASSERT_TRUE(rec.WaitFor(
      holding.id, [](const JobInfo& j) { return j.state == JobState::kAwaitingConfirmation; }));
  r.confirm_first = false;
  ex.Submit(r);  // one queued: the most
  try {
    ex.Submit(r);
    ADD_FAILURE() << "queue over max_queued accepted";
  } catch (const ServiceError& e) {
    EXPECT_EQ(e.code(), "queue_full");
  }
  RobotExecutorParams bad;
  bad.max_queued = 0;
  EXPECT_THROW(RobotExecutor(w.scene, *w.robot, w.q_home, bad), std::invalid_argument);
}

}  // namespace
}  // namespace tandem::task
