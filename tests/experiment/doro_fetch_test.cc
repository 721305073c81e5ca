// Paper 002's fetch from the back row (issue 14, items 6 and 9), headless and as a robot job: the
// robot measures the table, sets its neck, segments the rows and fetches the named object by each
// strategy, deciding on its simulated head camera alone; physics judges. The truth (object names)
// only scores.
#include "experiment/doro_fetch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "experiment/doro_scenes.h"
#include "render/render_thread.h"
#include "scene/kinematics.h"
#include "scene/scene_robot.h"
#include "sensor/head_camera.h"
#include "task/robot_executor.h"

namespace tandem::experiment {
namespace {

std::vector<std::string> Names(const task::FetchOutcome& o) {
  std::vector<std::string> n;
  for (const auto& s : o.stages) n.push_back(s.name);
  return n;
}

std::string BackObject(const scene::Scene& sc, int k) {
  int seen = 0;
  for (const auto& o : sc.objects) {
    if (o.name.rfind("back_", 0) == 0 && seen++ == k) return o.name;
  }
  return "";
}

TEST(ObjectQuery, ParsesWhatTheOperatorSaysAndRefusesTheRest) {
  std::string error;
  const auto q = task::ParseObjectQuery("back_red_bottle", &error);
  ASSERT_TRUE(q.has_value()) << error;
  EXPECT_EQ(q->row, perception::TableRow::kBack);
  EXPECT_EQ(q->color, "red");
  EXPECT_EQ(q->kind, "bottle");
  EXPECT_EQ(q->Describe(), "back red bottle");
  const auto spoken = task::ParseObjectQuery("the front row Blue boxes", &error);
  ASSERT_TRUE(spoken.has_value()) << error;
  EXPECT_EQ(spoken->Describe(), "front blue box");
  EXPECT_FALSE(task::ParseObjectQuery("back red teapot", &error).has_value());
  EXPECT_NE(error.find("'teapot'"), std::string::npos) << error;
  EXPECT_FALSE(task::ParseObjectQuery("  ", &error).has_value());
  perception::TableObject o;
  o.row = perception::TableRow::kBack;
  o.color = "red";
  o.kind = "bottle";
  EXPECT_TRUE(q->Matches(o));
  o.kind = "box";
  EXPECT_FALSE(q->Matches(o));
}

class DoroFetch : public ::testing::Test {
 protected:
  render::RenderThread render{render::RendererParams{}};
};

// Strategy 1 at 70 cm: drive up, turn, top grasp over the front row.
TEST_F(DoroFetch, TheFirstStrategyTopGraspsABackObjectOnALowTable) {
  const scene::Scene sc = MakeDoroScene({0.70, RowConfiguration::kFso, 1});
  const std::string name = BackObject(sc, 0);
  std::string error;
  auto request = OperatorRequest(sc, name, &error);
  ASSERT_TRUE(request.has_value()) << error;
  const task::FetchOutcome o = RunDoroFetch(sc, *request, {}, render);
  EXPECT_TRUE(o.success()) << task::StatusName(o.status) << ": " << o.reason;
  EXPECT_TRUE(o.strategy_auto);
  EXPECT_EQ(o.strategy, 1) << "eq. (1) at 70 cm";
  ASSERT_TRUE(o.table_height_m.has_value());
  EXPECT_NEAR(*o.table_height_m, 0.70, 0.01);
  EXPECT_NEAR(*o.neck_angle_rad, perception::NeckAngle(*o.table_height_m, {}), 1e-12);
  EXPECT_EQ(Names(o),
            (std::vector<std::string>{"search", "neck", "select", "approach", "rotate", "pick"}));
  ASSERT_TRUE(o.approach.has_value());
  EXPECT_GT(o.approach->distance_m, 0.1) << "the back row is out of reach from where it looked";
  EXPECT_EQ(o.object, name) << "the judge: it lifted what the operator named";
  ASSERT_TRUE(o.pick.has_value());
  EXPECT_EQ(o.pick->grasp_kind, "explicit");
}

// Strategy 2 at 80 cm: the front object in the way goes to the near edge, then a side grasp.
TEST_F(DoroFetch, TheSecondStrategyMovesTheBlockerAwayThenSideGraspsTheTarget) {
  const scene::Scene sc = MakeDoroScene({0.80, RowConfiguration::kFso, 1});
  const std::string name = BackObject(sc, 0);
  auto request = OperatorRequest(sc, name, nullptr).value();
  const task::FetchOutcome o = RunDoroFetch(sc, request, {}, render);
  EXPECT_TRUE(o.success()) << task::StatusName(o.status) << ": " << o.reason;
  EXPECT_EQ(o.strategy, 2);
  EXPECT_EQ(Names(o), (std::vector<std::string>{"search", "neck", "select", "remove", "pick"}));
  ASSERT_TRUE(o.removal.has_value());
  EXPECT_TRUE(o.removal->lifted);
  EXPECT_EQ(o.removal->object.rfind("front_", 0), 0u) << o.removal->object;
  EXPECT_NE(o.blocker_id, 0);
  EXPECT_EQ(o.object, name);
}

// Strategy 3 at 100 cm with tall objects in front: the target is hidden; the operator names the
// front object it stands behind, and the robot finds the target after moving that away.
TEST_F(DoroFetch, TheThirdStrategyFindsAHiddenTargetBehindTheRemovedObject) {
  const scene::Scene sc = MakeDoroScene({1.00, RowConfiguration::kFto, 2});
  const std::string name = BackObject(sc, 1);
  auto request = OperatorRequest(sc, name, nullptr).value();
  ASSERT_TRUE(request.behind.has_value());
  const task::FetchOutcome o = RunDoroFetch(sc, request, {}, render);
  EXPECT_TRUE(o.success()) << task::StatusName(o.status) << ": " << o.reason;
  EXPECT_EQ(o.strategy, 3);
  for (const auto& ob : o.scene.objects) {
    EXPECT_FALSE(request.target.Matches(ob)) << "the target was hidden in the first view";
  }
  ASSERT_TRUE(o.rescene.has_value());
  EXPECT_EQ(Names(o),
            (std::vector<std::string>{"search", "neck", "select", "remove", "resegment", "pick"}));
  EXPECT_EQ(o.object, name);
}

// The e-stop's path: a cancel during the removal stops the robot within its motion.
TEST_F(DoroFetch, ACancelDuringAStageStopsTheFetchThere) {
  const scene::Scene sc = MakeDoroScene({0.80, RowConfiguration::kFso, 1});
  auto request = OperatorRequest(sc, BackObject(sc, 0), nullptr).value();
  const CancelToken cancel = CancelToken::Make();
  int ticks = 0;
  const task::FetchOutcome o =
      RunDoroFetch(sc, request, {}, render, cancel, [&](const task::FetchProgress& p) {
        EXPECT_LT(p.stage_index, p.stage_count);
        if (p.stage == "remove" && !p.motion.label.empty() && ++ticks == 30) cancel.Cancel();
      });
  EXPECT_EQ(o.status, task::FetchStatus::kCancelled) << o.reason;
  ASSERT_FALSE(o.stages.empty());
  EXPECT_EQ(o.stages.back().name, "remove");
  EXPECT_EQ(o.stages.back().status, task::PhaseStatus::kCancelled);
  EXPECT_FALSE(o.pick.has_value()) << "nothing runs after the cancel";
  EXPECT_FALSE(o.lifted);
}

TEST_F(DoroFetch, BadRequestsAndTablesOutOfRangeAreOutcomes) {
  const scene::Scene sc = MakeDoroScene({0.80, RowConfiguration::kRo, 3});
  task::FetchRequest bad = OperatorRequest(sc, BackObject(sc, 0), nullptr).value();
  bad.strategy = 4;
  const task::FetchOutcome o = RunDoroFetch(sc, bad, {}, render);
  EXPECT_EQ(o.status, task::FetchStatus::kInvalidRequest);
  EXPECT_NE(o.reason.find("strategy"), std::string::npos);
  // A 1.05 m table: eq. (1) has no strategy for it.
  const scene::Scene high = MakeDoroScene({1.05, RowConfiguration::kRo, 3});
  const task::FetchOutcome h =
      RunDoroFetch(high, OperatorRequest(high, BackObject(high, 0), nullptr).value(), {}, render);
  EXPECT_EQ(h.status, task::FetchStatus::kOutOfRange) << h.reason;
  EXPECT_FALSE(h.removal.has_value());
  // Something nobody put on the table.
  task::FetchRequest none;
  none.target = task::ParseObjectQuery("back pink bottle", nullptr).value();
  const task::FetchOutcome n = RunDoroFetch(sc, none, {}, render);
  EXPECT_EQ(n.status, task::FetchStatus::kTargetNotFound);
  EXPECT_NE(n.reason.find("back pink bottle"), std::string::npos) << n.reason;
}

}  // namespace
}  // namespace tandem::experiment

namespace tandem::experiment {
namespace {

// The fetch as a robot job (issue 14, item 6): the executor runs it with its stages as the
// job's, and the e-stop stops it within its motion.
class DoroFetchJob : public ::testing::Test {
 protected:
  void Start(const scene::Scene& sc) {
    robot_ = std::make_unique<scene::RobotModel>(scene::LoadPlacedRobot(sc.robot));
    camera_ = std::make_unique<sensor::HeadCamera>(sc, *robot_, render_,
                                                   sensor::RgbdCameraParams::Kinect());
    task::RobotExecutorParams p;
    p.runner = task::PickRunnerParamsFor(*robot_);
    p.sim_speed = 0;
    ex_ = std::make_unique<task::RobotExecutor>(
        sc, *robot_, scene::InitialJointPositions(*robot_, sc.robot), p,
        [this](const task::JobInfo& j) {
          const std::lock_guard<std::mutex> lock(mu_);
          stages_seen_.push_back(j.stage);
        },
        [this](const task::WorldState& w) {
          const std::lock_guard<std::mutex> lock(mu_);
          X_WO_ = w.X_WO;  // the simulated sensor's feed
        });
    ex_->SetFrames([this](const std::vector<double>& q) -> std::optional<Snapshot> {
      std::vector<Eigen::Isometry3d> X;
      {
        const std::lock_guard<std::mutex> lock(mu_);
        X = X_WO_;
      }
      return camera_->Capture(q, X, /*noise=*/true, ++frames_);
    });
  }
  render::RenderThread render_{render::RendererParams{}};
  std::unique_ptr<scene::RobotModel> robot_;
  std::unique_ptr<sensor::HeadCamera> camera_;
  std::unique_ptr<task::RobotExecutor> ex_;
  std::mutex mu_;
  std::vector<Eigen::Isometry3d> X_WO_;
  std::vector<std::string> stages_seen_;
  uint64_t frames_ = 0;
};

TEST_F(DoroFetchJob, RunsAsAJobWithTheStrategysStages) {
  const scene::Scene sc = MakeDoroScene({0.80, RowConfiguration::kFso, 1});
  Start(sc);
  task::JobRequest r;
  r.fetch = OperatorRequest(sc, BackObject(sc, 0), nullptr).value();
  r.origin = "test";
  const task::JobInfo queued = ex_->Submit(r);
  EXPECT_EQ(std::string(task::JobKindName(queued.request)), "fetch");
  ASSERT_TRUE(ex_->WaitIdle(300));
  const task::JobInfo j = ex_->Find(queued.id).value();
  ASSERT_TRUE(j.fetch_outcome.has_value());
  EXPECT_EQ(j.state, task::JobState::kDone) << j.message;
  EXPECT_EQ(j.fetch_outcome->object, BackObject(sc, 0));
  EXPECT_EQ(j.stages, (std::vector<std::string>{"search", "neck", "select", "remove", "pick"}))
      << "strategy 2's stages once eq. (1) chose it";
  EXPECT_DOUBLE_EQ(j.progress, 1.0);
  const std::lock_guard<std::mutex> lock(mu_);
  for (const std::string s : {"search", "neck", "remove", "pick"}) {
    EXPECT_NE(std::find(stages_seen_.begin(), stages_seen_.end(), s), stages_seen_.end()) << s;
  }
  task::JobRequest bad = r;
  bad.fetch->strategy = 5;
  EXPECT_THROW(ex_->Submit(bad), ServiceError);
}

TEST_F(DoroFetchJob, TheEStopStopsAFetchDuringTheRemoval) {
  const scene::Scene sc = MakeDoroScene({0.80, RowConfiguration::kFso, 1});
  Start(sc);
  task::JobRequest r;
  r.fetch = OperatorRequest(sc, BackObject(sc, 0), nullptr).value();
  const task::JobInfo queued = ex_->Submit(r);
  bool stopped = false;
  for (int k = 0; k < 20000 && !stopped; ++k) {
    const auto j = ex_->Find(queued.id);
    if (j && j->stage == "remove" && j->progress > 0.65) {
      ex_->EngageEStop("test e-stop");
      stopped = true;
    }
    if (j && task::IsTerminal(j->state)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(stopped) << "the job never reached the removal";
  const uint64_t commands = ex_->robot_commands();
  ASSERT_TRUE(ex_->WaitIdle(60));
  const task::JobInfo j = ex_->Find(queued.id).value();
  EXPECT_EQ(j.state, task::JobState::kCancelled);
  EXPECT_EQ(j.stage, "remove");
  ASSERT_TRUE(j.fetch_outcome.has_value());
  EXPECT_FALSE(j.fetch_outcome->pick.has_value()) << "nothing ran after the e-stop";
  EXPECT_LE(ex_->robot_commands(), commands + 2) << "no motion after the stop";
  EXPECT_THROW(ex_->Submit(r), ServiceError) << "refused while the e-stop is engaged";
}

}  // namespace
}  // namespace tandem::experiment
