// IK round-trips FK on the authored arm and on the Panda; the Jacobian matches finite
// differences of FK; unreachable and timed-out queries are statuses.
#include "planning/ik.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "../test_utilities/default_world.h"
#include "scene/kinematics.h"

namespace tandem::planning {
namespace {

namespace fs = std::filesystem;

scene::RobotModel LoadPanda() {
  const fs::path dir = fs::path(TANDEM_SHARED_DATA_DIR) / "robots-example-robot-data";
  scene::RobotLoadOptions options;
  options.resolver.MapPackage("example-robot-data", dir);
  return scene::RobotModel::LoadUrdfFile(dir / "robots/panda_description/urdf/panda.urdf", options);
}

double RotationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle();
}

/** FK of random joint vectors as targets; IK from `seed_q` must reproduce each pose. */
void RoundTrip(const KinematicChain& chain, const std::vector<double>& seed_q, int n,
               uint64_t seed) {
  std::mt19937_64 rng(seed);
  int solved = 0;
  long iterations = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    std::vector<double> q = seed_q;
    std::vector<double> qc(chain.num_variables());
    for (int k = 0; k < chain.num_variables(); ++k) {
      qc[k] = std::uniform_real_distribution<double>(chain.lower()[k], chain.upper()[k])(rng);
    }
    chain.Insert(qc, q);
    const auto X_WT = scene::ForwardKinematics(chain.model(), q)[chain.tip_link()];
    IkParams params;
    params.seed = static_cast<uint64_t>(i);
    params.timeout_s = 0.5;  // generous for sanitizer builds; typical queries take < 2 ms
    const IkResult r = SolveIk(chain, X_WT, seed_q, params);
    iterations += r.iterations;
    if (r.status != IkStatus::kSolved) continue;
    const auto X_WS = scene::ForwardKinematics(chain.model(), r.q)[chain.tip_link()];
    EXPECT_LT((X_WS.translation() - X_WT.translation()).norm(), 1e-3);
    EXPECT_LT(RotationError(X_WS, X_WT), 0.01);
    for (int k = 0; k < chain.num_variables(); ++k) {
      const double v = r.q[chain.q_indices()[k]];
      if (!chain.is_continuous()[k]) {
        EXPECT_GE(v, chain.lower()[k] - 1e-12);
        EXPECT_LE(v, chain.upper()[k] + 1e-12);
      }
    }
    ++solved;
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / n;
  std::printf("%s: %d of %d solved, %.2f ms and %.1f iterations a query\n",
              chain.model().name().c_str(), solved, n, ms, static_cast<double>(iterations) / n);
  EXPECT_GE(solved, static_cast<int>(std::ceil(0.98 * n))) << solved << " of " << n;
}

TEST(IkTest, RoundTripsFkOnTheTandemArm) {
  const auto w = testing::DefaultWorld::Load();
  const KinematicChain chain(*w.robot, "torso_lift_link", "gripper_tool_frame");
  EXPECT_EQ(chain.num_variables(), 7);
  RoundTrip(chain, w.q_home, 60, 1);
}

TEST(IkTest, RoundTripsFkOnThePanda) {
  const scene::RobotModel panda = LoadPanda();
  const KinematicChain chain(panda, "panda_link0", "panda_hand_tcp");
  EXPECT_EQ(chain.num_variables(), 7);
  RoundTrip(chain, panda.DefaultPositions(), 60, 2);
}

TEST(IkTest, JacobianMatchesFiniteDifferencesOfFk) {
  const auto w = testing::DefaultWorld::Load();
  // The whole mobile chain: base x, y, theta (prismatic and continuous), torso, arm.
  const KinematicChain chain(*w.robot, "world_link", "gripper_tool_frame");
  ASSERT_EQ(chain.num_variables(), 11);
  std::vector<double> q = w.q_home;
  const auto X = scene::ForwardKinematics(*w.robot, q);
  const Eigen::MatrixXd J = chain.Jacobian(X);
  const double h = 1e-6;
  for (int k = 0; k < chain.num_variables(); ++k) {
    std::vector<double> qp = q;
    qp[chain.q_indices()[k]] += h;
    const auto Xp = scene::ForwardKinematics(*w.robot, qp)[chain.tip_link()];
    const auto& X0 = X[chain.tip_link()];
    const Eigen::Vector3d v = (Xp.translation() - X0.translation()) / h;
    const Eigen::AngleAxisd aa(Xp.linear() * X0.linear().transpose());
    const Eigen::Vector3d omega = aa.angle() * aa.axis() / h;
    EXPECT_LT((J.block<3, 1>(0, k) - v).norm(), 1e-5) << k;
    EXPECT_LT((J.block<3, 1>(3, k) - omega).norm(), 1e-5) << k;
  }
}

TEST(IkTest, FarTargetIsUnreachableWithTheBestResidual) {
  const auto w = testing::DefaultWorld::Load();
  const KinematicChain chain(*w.robot, "torso_lift_link", "gripper_tool_frame");
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  X_WT.translation() = Eigen::Vector3d(2.5, 0, 1.0);  // the arm reaches ~0.93 m
  IkParams params;
  params.num_seeds = 5;
  params.timeout_s = 5;
  const IkResult r = SolveIk(chain, X_WT, w.q_home, params);
  EXPECT_EQ(r.status, IkStatus::kUnreachable);
  EXPECT_STREQ(IkStatusName(r.status), "unreachable");
  EXPECT_EQ(r.seeds_tried, 5);
  EXPECT_GT(r.position_error_m, 1.0);
  EXPECT_LT(r.position_error_m, 2.0);  // stretched towards it
}

TEST(IkTest, TinyBudgetTimesOutAndAcceptCanRejectEverySolution) {
  const auto w = testing::DefaultWorld::Load();
  const KinematicChain chain(*w.robot, "torso_lift_link", "gripper_tool_frame");
  const auto X_WT = scene::LinkPose(*w.robot, w.q_home, "gripper_tool_frame") *
                    Eigen::Translation3d(0.1, 0.05, 0);
  IkParams params;
  params.timeout_s = 1e-7;
  EXPECT_EQ(SolveIk(chain, X_WT, w.q_home, params).status, IkStatus::kTimeout);
  params.timeout_s = 5;
  params.num_seeds = 3;
  const IkResult r = SolveIk(chain, X_WT, w.q_home, params, Eigen::Isometry3d::Identity(),
                             [](const std::vector<double>&) { return false; });
  EXPECT_EQ(r.status, IkStatus::kUnreachable);
  EXPECT_LT(r.position_error_m, 1e-3);  // it did converge; the caller rejected it
  EXPECT_THROW(SolveIk(chain, X_WT, {1.0, 2.0}), std::invalid_argument);
  params.num_seeds = 0;
  EXPECT_THROW(SolveIk(chain, X_WT, w.q_home, params), std::invalid_argument);
}

}  // namespace
}  // namespace tandem::planning
