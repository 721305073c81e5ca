#include "planning/ik.h"

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "scene/kinematics.h"

namespace tandem::planning {
namespace {

using Clock = std::chrono::steady_clock;

/** Regularisation added to Sugihara's E so that the step stays bounded at zero error (m^2). */
constexpr double kLambdaBar = 1e-4;

void DemandPositive(double value, const char* field) {
  if (!(value > 0)) {
    throw std::invalid_argument(std::string("IkParams.") + field + " = " + std::to_string(value) +
                                " must be > 0");
  }
}

void Validate(const KinematicChain& chain, const std::vector<double>& q_seed, const IkParams& p) {
  DemandPositive(p.position_tolerance_m, "position_tolerance_m");
  DemandPositive(p.rotation_tolerance_rad, "rotation_tolerance_rad");
  DemandPositive(p.timeout_s, "timeout_s");
  DemandPositive(p.rotation_weight_m_per_rad, "rotation_weight_m_per_rad");
  DemandPositive(p.max_step, "max_step");
  if (p.num_seeds < 1 || p.max_iterations < 1) {
    throw std::invalid_argument("IkParams: num_seeds = " + std::to_string(p.num_seeds) +
                                " and max_iterations = " + std::to_string(p.max_iterations) +
                                " must be >= 1");
  }
  if (static_cast<int>(q_seed.size()) != chain.model().num_positions()) {
    throw std::invalid_argument("SolveIk: q_seed has " + std::to_string(q_seed.size()) +
                                " entries, robot '" + chain.model().name() + "' " +
                                std::to_string(chain.model().num_positions()));
  }
}

/** Puts chain variables back into their range: wrap continuous joints, clamp the others. */
void Limit(const KinematicChain& chain, std::vector<double>& q) {
  for (int i = 0; i < chain.num_variables(); ++i) {
    if (chain.is_continuous()[i]) {
      q[i] = std::remainder(q[i], 2 * std::numbers::pi);
    } else {
      q[i] = std::clamp(q[i], chain.lower()[i], chain.upper()[i]);
    }
  }
}

/** Tip pose error in world: [p_target - p; w * log(R_target R^T)]. */
Eigen::Matrix<double, 6, 1> PoseError(const Eigen::Isometry3d& X_WT, const Eigen::Isometry3d& X_WG,
                                      double w) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = X_WG.translation() - X_WT.translation();
  const Eigen::AngleAxisd aa(X_WG.linear() * X_WT.linear().transpose());
  e.tail<3>() = w * aa.angle() * aa.axis();
  return e;
}

struct SeedOutcome {
  std::vector<double> q_chain;
  double position_error_m = 0, rotation_error_rad = 0;
  bool converged = false;
  int iterations = 0;
};

/** Levenberg-Marquardt iterations from one seed; stops early on convergence or the deadline. */
SeedOutcome Descend(const KinematicChain& chain, const Eigen::Isometry3d& X_WG,
                    std::vector<double> q_full, std::vector<double> q, const IkParams& p,
                    const Eigen::Isometry3d& X_WB, Clock::time_point deadline) {
  const double w = p.rotation_weight_m_per_rad;
  const int n = chain.num_variables();
  SeedOutcome out;
  for (int it = 0;; ++it) {
    chain.Insert(q, q_full);
    const auto X_WL = scene::ForwardKinematics(chain.model(), q_full, X_WB);
    const auto e = PoseError(X_WL[chain.tip_link()], X_WG, w);
    out = {q, e.head<3>().norm(), e.tail<3>().norm() / w, false, it};
    out.converged = out.position_error_m <= p.position_tolerance_m &&
                    out.rotation_error_rad <= p.rotation_tolerance_rad;
    if (out.converged || it >= p.max_iterations || Clock::now() > deadline) return out;
    Eigen::MatrixXd J = chain.Jacobian(X_WL);
    J.bottomRows<3>() *= w;
    const double lambda = 0.5 * e.squaredNorm() + kLambdaBar;
    const Eigen::MatrixXd H = J.transpose() * J + lambda * Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd dq = H.ldlt().solve(J.transpose() * e);
    const double largest = dq.cwiseAbs().maxCoeff();
    if (largest > p.max_step) dq *= p.max_step / largest;
    for (int i = 0; i < n; ++i) q[i] += dq[i];
    Limit(chain, q);
  }
}

std::vector<double> RandomSeed(const KinematicChain& chain, std::mt19937_64& rng) {
  std::vector<double> q(chain.num_variables());
  for (int i = 0; i < chain.num_variables(); ++i) {
    q[i] = std::uniform_real_distribution<double>(chain.lower()[i], chain.upper()[i])(rng);
  }
  return q;
}

}  // namespace

const char* IkStatusName(IkStatus status) {
  switch (status) {
    case IkStatus::kSolved:
      return "solved";
    case IkStatus::kUnreachable:
      return "unreachable";
    case IkStatus::kTimeout:
      return "timeout";
  }
  return "unknown";
}

IkResult SolveIk(const KinematicChain& chain, const Eigen::Isometry3d& X_WT_target,
                 const std::vector<double>& q_seed, const IkParams& params,
                 const Eigen::Isometry3d& X_WB,
                 const std::function<bool(const std::vector<double>&)>& accept,
                 const CancelToken& cancel) {
  Validate(chain, q_seed, params);
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(params.timeout_s));
  std::mt19937_64 rng(params.seed);
  IkResult result;
  result.q = q_seed;
  double best = std::numeric_limits<double>::infinity();
  const double w = params.rotation_weight_m_per_rad;
  for (int s = 0; s < params.num_seeds; ++s) {
    if (Clock::now() > deadline || cancel.cancelled()) {
      result.status = IkStatus::kTimeout;
      return result;
    }
    std::vector<double> q0 = s == 0 ? chain.Extract(q_seed) : RandomSeed(chain, rng);
    Limit(chain, q0);
    const SeedOutcome o = Descend(chain, X_WT_target, q_seed, q0, params, X_WB, deadline);
    ++result.seeds_tried;
    result.iterations += o.iterations;
    std::vector<double> q_full = q_seed;
    chain.Insert(o.q_chain, q_full);
    const bool accepted = o.converged && (!accept || accept(q_full));
    const double residual = std::hypot(o.position_error_m, w * o.rotation_error_rad);
    if (accepted || residual < best) {
      best = residual;
      result.q = q_full;
      result.position_error_m = o.position_error_m;
      result.rotation_error_rad = o.rotation_error_rad;
    }
    if (accepted) {
      result.status = IkStatus::kSolved;
      return result;
    }
  }
  result.status = Clock::now() > deadline ? IkStatus::kTimeout : IkStatus::kUnreachable;
  return result;
}

}  // namespace tandem::planning
