// The whole pick judged (issue 10, item 2): for every object of the default scene and three
// planning seeds, a fresh physics world picks it and puts it back, and the pick counts only
// when the object was lifted, placed within 3 cm of where it stood, released (no finger
// touching it after the release), with no major collision (nothing toppled or fell) and no
// neighbour moved more than 1 cm. Each object has floors of lifted and of whole picks out of
// its three seeds, the figures of the README's pick table. ctest runs the binary once, in
// shuffled order (--gtest_shuffle), and PickOutcomeOrder repeats a pick after three others to
// show that what ran before does not change it.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "../test_utilities/default_world.h"
#include "experiment/oracle_world.h"
#include "sim/ground_truth.h"
#include "task/pick_runner.h"

namespace tandem::task {
namespace {

using Loaded = tandem::testing::DefaultWorld;

constexpr uint64_t kSeeds[] = {1, 2, 3};
constexpr double kNeighbourMoveM = 0.01;

/** Of the three seeds: picks that lifted the object (paper 000's criterion), and whole ones. */
struct Floor {
  int lifted = 3;
  int whole = 3;
};

/**
 * What each object must reach, the README's pick table ("Picking it"); below 3, the failure
 * that the missing seeds show. Raise them as picks improve; lower only with a reason.
 */
const std::map<std::string, Floor>& Floors() {
  static const std::map<std::string, Floor> kFloors = {
      {"soup_can", {3, 3}},
      // Since the pick carries the object where the hand closed on it (the robot's belief, no
      // longer physics' pose re-read on the way; issue 12), a slip in the hand is a place miss:
      {"white_bowl", {3, 2}},      // seed 2 sets it down 12.9 cm off
      {"coffee_creamer", {3, 2}},  // seed 1 sets it down 8.4 cm off
      // seed 1: held by its edge the saucer swings in the hand; set down where the robot
      // believes it hangs, it stays on the fingers.
      {"saucer", {3, 2}},
      {"red_glass", {3, 2}},   // seed 1 sets it down 4.1 cm from where it stood
      {"coffee_cup", {3, 2}},  // seed 1: the cup hangs on a finger at the release
      {"wood_bowl", {3, 1}},   // seeds 2, 3: no IK for the carry pose after the drive
      {"wine_glass", {3, 0}},  // stays wedged between the opened fingers at the release
  };
  return kFloors;
}

/** One pick judged as a whole: what failed, empty when it all held. */
struct Judged {
  PickOutcome outcome;
  std::vector<std::string> failures;
  double neighbour_move_m = 0;  ///< the largest move of another object, m
  std::vector<Eigen::Isometry3d> final_poses;
};

Judged PickAndJudge(const Loaded& w, const std::string& name, uint64_t seed) {
  PickRunner runner(w.scene, *w.robot, w.q_home);  // a fresh world per pick
  const int target = experiment::OracleObjectIndex(runner, name);
  EXPECT_GE(target, 0) << name;
  const auto before = sim::TrueObjectPoses(runner.world());
  PickRequest request;
  request.perceived_object = experiment::OraclePick(runner, name).value().perceived_object;
  request.drive_if_needed = true;  // the back row is beyond reach from where the base stands
  request.seed = seed;
  Judged j;
  j.outcome = runner.Run(request);
  const PickOutcome& o = j.outcome;
  const sim::SimWorld& world = runner.world();
  j.final_poses = sim::TrueObjectPoses(world);
  if (!o.success())
    j.failures.push_back(std::string("status ") + task::StatusName(o.status) + ": " + o.reason);
  if (!o.lifted) j.failures.push_back("not lifted");
  if (!o.placed || !(o.place_error_m >= 0 && o.place_error_m <= 0.03)) {
    j.failures.push_back("placed " + std::to_string(o.place_error_m) + " m from its target");
  }
  for (const char* finger : {"gripper_left_finger_link", "gripper_right_finger_link"}) {
    if (world.ObjectTouchesLink(target, finger)) {
      j.failures.push_back(std::string("still touching ") + finger + " after the release");
    }
  }
  for (const auto& m : o.major_collisions) j.failures.push_back("major collision: " + m);
  for (size_t k = 0; k < before.size(); ++k) {
    if (static_cast<int>(k) == target) continue;
    const double d = (j.final_poses[k].translation() - before[k].translation()).norm();
    j.neighbour_move_m = std::max(j.neighbour_move_m, d);
    if (d > kNeighbourMoveM) {
      j.failures.push_back(w.scene.objects[k].name + " moved " + std::to_string(100 * d) + " cm");
    }
  }
  // A failed pick says where: never every stage done beside a failure.
  if (!o.success()) {
    bool marked = false;
    for (const auto& s : o.stages)
      marked = marked ||
               (s.status != task::StageStatus::kDone && s.status != task::StageStatus::kSkipped);
    if (!marked) j.failures.push_back("failed with every stage 'done'");
  }
  return j;
}

class PickOutcomeTest : public ::testing::TestWithParam<std::string> {};

TEST_P(PickOutcomeTest, PickedPlacedAndReleasedWithoutDisturbingTheTable) {
  const Loaded w = Loaded::Load();
  const std::string& name = GetParam();
  int whole = 0, lifted = 0;
  for (const uint64_t seed : kSeeds) {
    const Judged j = PickAndJudge(w, name, seed);
    const PickOutcome& o = j.outcome;
    std::printf(
        "%-15s seed %llu  %-12s grasp %d (%s, %d tried) place %.1f mm, neighbours "
        "<= %.1f mm, sim %.1f s wall %.1f s%s\n",
        name.c_str(), static_cast<unsigned long long>(seed), task::StatusName(o.status),
        o.grasp_index, o.grasp_kind.c_str(), o.grasps_tried, 1e3 * o.place_error_m,
        1e3 * j.neighbour_move_m, o.sim_time_s, o.wall_s, j.failures.empty() ? "  WHOLE" : "");
    for (const auto& f : j.failures) std::printf("    - %s\n", f.c_str());
    whole += j.failures.empty() ? 1 : 0;
    lifted += o.lifted ? 1 : 0;
  }
  const Floor floor = Floors().at(name);
  std::printf("%s: lifted %d, whole %d of %zu (floors %d, %d)\n", name.c_str(), lifted, whole,
              std::size(kSeeds), floor.lifted, floor.whole);
  EXPECT_GE(lifted, floor.lifted) << name << ": lifted in " << lifted << " of "
                                  << std::size(kSeeds);
  EXPECT_GE(whole, floor.whole) << name << ": " << whole << " whole picks of " << std::size(kSeeds);
}

INSTANTIATE_TEST_SUITE_P(DefaultScene, PickOutcomeTest,
                         ::testing::Values("red_glass", "coffee_cup", "soup_can", "wine_glass",
                                           "white_bowl", "saucer", "wood_bowl", "coffee_creamer"),
                         [](const auto& info) { return info.param; });

// Issue 10, item 5: a pick with the same seed from the same physics state plans and runs the
// same way whatever ran in the process before it (OMPL's global RNG no longer feeds the plans).
TEST(PickOutcomeOrder, APickIsTheSameAfterOtherPicks) {
  const Loaded w = Loaded::Load();
  const Judged first = PickAndJudge(w, "coffee_cup", 2);
  PickAndJudge(w, "soup_can", 1);
  PickAndJudge(w, "saucer", 3);
  const Judged again = PickAndJudge(w, "coffee_cup", 2);
  EXPECT_EQ(again.outcome.status, first.outcome.status);
  EXPECT_EQ(again.outcome.grasp_index, first.outcome.grasp_index);
  ASSERT_EQ(again.outcome.stages.size(), first.outcome.stages.size());
  for (size_t i = 0; i < first.outcome.stages.size(); ++i) {
    EXPECT_EQ(again.outcome.stages[i].waypoints, first.outcome.stages[i].waypoints)
        << first.outcome.stages[i].name;
    EXPECT_EQ(again.outcome.stages[i].method, first.outcome.stages[i].method);
  }
  // Same plans in a deterministic physics world: the object ends where it ended before.
  const int cup = 1;
  ASSERT_EQ(w.scene.objects[cup].name, "coffee_cup");
  EXPECT_LT((again.final_poses[cup].translation() - first.final_poses[cup].translation()).norm(),
            1e-6);
}

}  // namespace
}  // namespace tandem::task
