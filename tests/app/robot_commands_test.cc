// `tandem pick` and `tandem plan` called as main calls them: bad input is a UsageError naming
// the option (main turns it into exit code 2 with the usage), --list-objects prints the scene's
// objects, and a plan between two joint vectors of a URDF prints a solved path.
#include "app/robot_commands.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app/cli_args.h"
#include "scene/world.h"

namespace tandem::app {
namespace {

/** The message of the UsageError `f` throws, or "" when it throws none. */
template <typename F>
std::string UsageMessage(F f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotCommandsTest, PickListsTheDefaultScenesObjects) {
  testing::internal::CaptureStdout();
  EXPECT_EQ(RunPick({"--list-objects"}), 0);
  const std::string out = testing::internal::GetCapturedStdout();
  std::string expected;
  for (const auto& o : scene::LoadSceneFile(scene::DefaultScenePath()).objects) {
    expected += o.name + "\n";
  }
  EXPECT_EQ(out, expected);
}

TEST(RobotCommandsTest, PickRejectsBadInputNamingTheOption) {
  std::string m = UsageMessage([] { RunPick({"--object", "teapot"}); });
  EXPECT_NE(m.find("--object"), std::string::npos) << m;
  EXPECT_NE(m.find("teapot"), std::string::npos) << m;
  EXPECT_NE(m.find("soup_can"), std::string::npos) << m;  // lists the objects there are
  m = UsageMessage([] { RunPick({"--object", "soup_can", "--grasp", "100000"}); });
  EXPECT_NE(m.find("--grasp"), std::string::npos) << m;
  m = UsageMessage([] { RunPick({"--object", "soup_can", "--grasp", "-1"}); });
  EXPECT_NE(m.find("--grasp"), std::string::npos) << m;
  m = UsageMessage([] { RunPick({"--object", "soup_can", "--place", "0.5"}); });
  EXPECT_NE(m.find("--place"), std::string::npos) << m;
  m = UsageMessage([] { RunPick({}); });
  EXPECT_NE(m.find("--object"), std::string::npos) << m;
  m = UsageMessage([] { RunPick({"--objekt", "soup_can"}); });
  EXPECT_NE(m.find("objekt"), std::string::npos) << m;
  EXPECT_THROW(RunPick({"--scene", "/no/such/scene.json", "--list-objects"}), std::exception);
}

const std::string kArm = std::string(TANDEM_SOURCE_DIR) + "/robots/tandem_arm/urdf/tandem_arm.urdf";

TEST(RobotCommandsTest, PlanBetweenTwoJointVectorsOfAUrdf) {
  testing::internal::CaptureStdout();
  const int rc = RunPlan({kArm, "--base", "base_link", "--tip", "gripper_tool_frame", "--from",
                          "0,0,0,-0.5,0,0,0", "--to", "1.0,-0.2,0.5,-1.2,0.4,0.6,1.0", "--planner",
                          "rrt", "--seed", "2"});
  const std::string out = testing::internal::GetCapturedStdout();
  ASSERT_EQ(rc, 0) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["status"], "solved");
  EXPECT_EQ(j["planner"], "RRT");
  EXPECT_TRUE(j["self_collision_only"].get<bool>());
  ASSERT_EQ(j["joints"].size(), 7u);
  ASSERT_GE(j["path"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["path"].back()[3].get<double>(), -1.2);
  EXPECT_GT(j["duration_s"].get<double>(), 0.0);
}

TEST(RobotCommandsTest, PlanRejectsBadInputNamingTheOption) {
  const std::vector<std::string> chain = {kArm, "--base", "base_link", "--tip",
                                          "gripper_tool_frame"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = chain;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  std::string m = UsageMessage([&] { RunPlan(with({"--from", "0,0", "--to", "0,0,0,0,0,0,0"})); });
  EXPECT_NE(m.find("--from"), std::string::npos) << m;
  m = UsageMessage([&] { RunPlan(with({"--from", "0,0,0,x,0,0,0", "--to", "0,0,0,0,0,0,0"})); });
  EXPECT_NE(m.find("--from"), std::string::npos) << m;
  m = UsageMessage([&] {
    RunPlan(with({"--from", "0,0,0,0,0,0,0", "--to", "0,0,0,0,0,0,0", "--planner", "astar"}));
  });
  EXPECT_NE(m.find("--planner"), std::string::npos) << m;
  m = UsageMessage([&] {
    RunPlan({kArm, "--from", "0", "--to", "0", "--base", "nowhere_link", "--tip",
             "gripper_tool_frame"});
  });
  EXPECT_NE(m.find("nowhere_link"), std::string::npos) << m;
  m = UsageMessage([&] { RunPlan({"--from", "0", "--to", "0"}); });
  EXPECT_NE(m.find("URDF"), std::string::npos) << m;
}

}  // namespace
}  // namespace tandem::app
