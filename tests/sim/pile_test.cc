// A pile of natural objects dropped onto the gravel table of scenes/rubble.json comes to rest
// on the table, deterministically; an object dropped beside the table is removed and named.
#include "sim/pile.h"

#include <gtest/gtest.h>

#include "planning/ik.h"
#include "scene/kinematics.h"
#include "scene/scene_robot.h"

namespace tandem::sim {
namespace {

struct Loaded {
  scene::Scene scene;
  std::unique_ptr<scene::RobotModel> robot;
  std::vector<double> q;
};

Loaded Load(const scene::Scene& s) {
  Loaded l{s, std::make_unique<scene::RobotModel>(scene::LoadPlacedRobot(s.robot)), {}};
  l.q = scene::InitialJointPositions(*l.robot, s.robot);
  return l;
}

/** World z of the object's lowest vertex. */
double LowestZ(const scene::SceneObject& o) {
  double z = 1e9;
  for (const Eigen::Vector3f& p : o.mesh->positions) {
    z = std::min(z, (o.X_WO * p.cast<double>()).z());
  }
  return z;
}

TEST(PileTest, RubblePileSettlesOnTheTable) {
  const scene::Scene spawned =
      scene::LoadSceneFile(scene::ResourceRoot() / "scenes" / "rubble.json");
  ASSERT_TRUE(spawned.pile.has_value());
  ASSERT_EQ(spawned.pile->count, 8);
  const size_t first = spawned.pile->first_object;
  Loaded a = Load(spawned);
  const PileOutcome outcome = SettlePile(a.scene, *a.robot, a.q);
  EXPECT_TRUE(outcome.at_rest) << outcome.settle_s;
  EXPECT_TRUE(outcome.removed.empty()) << outcome.removed.front();
  ASSERT_EQ(a.scene.objects.size(), spawned.objects.size());
  EXPECT_FALSE(a.scene.pile.has_value());
  const scene::Table& t = a.scene.table;
  const double top = t.height_m;
  for (size_t i = 0; i < a.scene.objects.size(); ++i) {
    const scene::SceneObject& o = a.scene.objects[i];
    SCOPED_TRACE(o.name);
    EXPECT_EQ(o.name, spawned.objects[i].name);
    // On the table: nothing under its top (1 mm hull margin, a little penetration), over its
    // footprint, and resting low (on the top or on another object), not hovering.
    const double low = LowestZ(o);
    EXPECT_GT(low, top - 0.003);
    EXPECT_LT(low, top + 0.08);
    const Eigen::Vector3d c_T = t.X_WT.inverse() * o.X_WO.translation();
    EXPECT_LT(std::abs(c_T.x()), t.size_m.x() / 2);
    EXPECT_LT(std::abs(c_T.y()), t.size_m.y() / 2);
    if (i >= first) {
      // Dropped: it came down from where it was spawned.
      EXPECT_LT(o.X_WO.translation().z(), spawned.objects[i].X_WO.translation().z() - 0.005);
    }
  }
  // Deterministic: a second world from the same spawned scene lands the same way.
  Loaded b = Load(spawned);
  const PileOutcome again = SettlePile(b.scene, *b.robot, b.q);
  EXPECT_EQ(again.settle_s, outcome.settle_s);
  for (size_t i = 0; i < a.scene.objects.size(); ++i) {
    EXPECT_TRUE(a.scene.objects[i].X_WO.isApprox(b.scene.objects[i].X_WO, 1e-12))
        << a.scene.objects[i].name;
  }
}

TEST(PileTest, RubbleBinAndPileAreWithinTheArmsReach) {
  // The gripper pointing straight down (tool x = -z) over the pile's disc, 5 cm above the
  // table, and 12 cm above the bin's rim, so that the arm can pick there and drop here.
  const scene::Scene s = scene::LoadSceneFile(scene::ResourceRoot() / "scenes" / "rubble.json");
  ASSERT_TRUE(s.bin.has_value() && s.pile.has_value());
  Loaded l = Load(s);
  const planning::KinematicChain chain(*l.robot, "base_link", "gripper_tool_frame");
  Eigen::Matrix3d down;
  down << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  std::vector<Eigen::Vector3d> targets;
  const Eigen::Vector2d c = s.pile->xy_T;
  for (const Eigen::Vector2d& d :
       {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(-1, 0), Eigen::Vector2d(0, 1),
        Eigen::Vector2d(0, -1)}) {
    const Eigen::Vector2d xy = c + s.pile->radius_m * d;
    targets.push_back(s.table.X_WT * Eigen::Vector3d(xy.x(), xy.y(), 0.05));
  }
  const Eigen::Vector3d bin_top = s.bin->p_W + Eigen::Vector3d(0, 0, s.bin->size_m.z() + 0.12);
  targets.push_back(bin_top);
  EXPECT_LT(s.bin->p_W.z() + s.bin->size_m.z(), s.table.height_m);  // rim below the table top
  planning::IkParams ik;
  ik.timeout_s = 5.0;  // seeds decide, not load
  ik.num_seeds = 60;
  for (const Eigen::Vector3d& p : targets) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = down;
    X.translation() = p;
    const planning::IkResult r = planning::SolveIk(chain, X, l.q, ik, s.robot.X_WB);
    EXPECT_EQ(r.status, planning::IkStatus::kSolved) << p.transpose();
  }
}

TEST(PileTest, ObjectsThatMissTheTableAreRemovedAndNamed) {
  // A rock released 5 cm beyond the table's +x edge, another over the table.
  const std::string text = R"({
    "table": {"size_m": [0.8, 1.0], "pose": {"xy": [0.65, 0]}},
    "objects": [
      {"name": "off", "mesh": "natural:rock?seed=1&size_m=0.05",
       "pose": {"xyz": [1.10, 0.0, 0.80]}},
      {"name": "on", "mesh": "natural:brick?seed=2", "pose": {"xyz": [0.55, 0.0, 0.80]}}
    ],
    "robot": {
      "urdf": "../robots/tandem_arm/urdf/tandem_arm.urdf",
      "package_paths": ["../robots"],
      "joints": {"shoulder_pan_joint": 1.57, "elbow_flex_joint": -2.0},
      "camera_frame": "camera_optical_frame"
    }
  })";
  Loaded l = Load(scene::ParseScene(text, scene::ResourceRoot() / "scenes", nullptr, "t"));
  const PileOutcome outcome = SettlePile(l.scene, *l.robot, l.q);
  ASSERT_EQ(outcome.removed.size(), 1u);
  EXPECT_EQ(outcome.removed[0], "off");
  ASSERT_EQ(l.scene.objects.size(), 1u);
  EXPECT_EQ(l.scene.objects[0].name, "on");
  EXPECT_EQ(l.scene.objects[0].label, 1);
  EXPECT_EQ(l.scene.table.label, 2);
  EXPECT_NEAR(LowestZ(l.scene.objects[0]), l.scene.table.height_m, 0.003);
  PileParams bad;
  bad.max_s = 0;
  EXPECT_THROW(SettlePile(l.scene, *l.robot, l.q, bad), std::invalid_argument);
}

}  // namespace
}  // namespace tandem::sim
