#include "planning/joint_space_planner.h"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "common/stopwatch.h"

namespace tandem::planning {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// The RNGs of a plan (the samplers, the planner's own, the path simplifier's) are seeded from
// PlanParams::seed, so a plan depends on its inputs and seed and not on the plans before it.
// OMPL's process-wide generator, which seeds every RNG we cannot reach (BIT*'s implicit
// graph, KPIECE1's random projection, GNAT's pivot choice, which changes speed and not
// results), gets a fixed seed too.
const bool kOmplSeeded = [] {
  ompl::RNG::setSeed(20261215u);
  return true;
}();
using Clock = std::chrono::steady_clock;

/** OMPL's uniform sampler with a per-instance seed instead of the process-wide one. */
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, uint32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

/** A seed for one of a plan's RNGs: `seed` mixed with the stream's number. */
uint32_t StreamSeed(uint64_t seed, uint32_t stream) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1u);  // splitmix64
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return static_cast<uint32_t>(z ^ (z >> 31));
}

/** An OMPL planner whose own RNG (goal bias, PRM's expansion, KPIECE's cell choice) is seeded. */
template <class Planner>
class SeededPlanner : public Planner {
 public:
  SeededPlanner(const ob::SpaceInformationPtr& si, uint32_t seed) : Planner(si) {
    this->rng_.setLocalSeed(seed);
  }
};

/** OMPL's path simplifier with its RNG (which shortcut to try) seeded instead of process-wide. */
class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, uint32_t seed) : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

std::shared_ptr<ob::RealVectorStateSpace> MakeSpace(const JointSpace& space, uint64_t seed) {
  auto ss = std::make_shared<ob::RealVectorStateSpace>(space.size());
  ob::RealVectorBounds bounds(space.size());
  for (int i = 0; i < space.size(); ++i) {
    bounds.setLow(i, space.lower[i]);
    bounds.setHigh(i, space.upper[i]);
  }
  ss->setBounds(bounds);
  // Each sampler the planner allocates gets its own seed derived from ours.
  auto counter = std::make_shared<uint32_t>(0);
  ss->setStateSamplerAllocator([seed, counter](const ob::StateSpace* s) {
    const uint32_t local = StreamSeed(seed, 3u + (*counter)++);
    return std::make_shared<SeededSampler>(s, local);
  });
  return ss;
}

const std::vector<std::string>& PlannerNames() {
  static const std::vector<std::string> kNames = {"RRTConnect", "RRT",     "PRM",    "LazyPRM",
                                                  "BITstar",    "KPIECE1", "RRTstar"};
  return kNames;
}

ob::PlannerPtr MakePlanner(const std::string& name, const ob::SpaceInformationPtr& si,
                           uint64_t seed) {
  const uint32_t s = StreamSeed(seed, 1);
  if (name == "RRTConnect") return std::make_shared<SeededPlanner<og::RRTConnect>>(si, s);
  if (name == "RRT") return std::make_shared<SeededPlanner<og::RRT>>(si, s);
  if (name == "PRM") return std::make_shared<SeededPlanner<og::PRM>>(si, s);
  // LazyPRM and BIT* keep no RNG of their own that a subclass can reach.
  if (name == "LazyPRM") return std::make_shared<og::LazyPRM>(si);
  // k-nearest BIT* (its default) must be named kBITstar, or OMPL warns on every query.
  if (name == "BITstar") return std::make_shared<og::BITstar>(si, "kBITstar");
  if (name == "KPIECE1") return std::make_shared<SeededPlanner<og::KPIECE1>>(si, s);
  if (name == "RRTstar") return std::make_shared<SeededPlanner<og::RRTstar>>(si, s);
  throw std::invalid_argument("PlanParams.planner = '" + name +
                              "' is not one of RRTConnect, RRT, PRM, LazyPRM, BITstar, KPIECE1, "
                              "RRTstar");
}

void CheckSizes(const JointSpace& space, const std::vector<double>& start,
                const std::vector<double>& goal) {
  space.Validate();
  if (static_cast<int>(start.size()) != space.size() ||
      static_cast<int>(goal.size()) != space.size()) {
    throw std::invalid_argument("PlanJointPath: start has " + std::to_string(start.size()) +
                                " and goal " + std::to_string(goal.size()) +
                                " entries, the joint space " + std::to_string(space.size()));
  }
}

void ValidateParams(const PlanParams& p) {
  if (!(p.timeout_s > 0)) {
    throw std::invalid_argument("PlanParams.timeout_s = " + std::to_string(p.timeout_s) +
                                " must be > 0");
  }
  if (!(p.longest_valid_segment_fraction > 0 && p.longest_valid_segment_fraction <= 1)) {
    throw std::invalid_argument("PlanParams.longest_valid_segment_fraction = " +
                                std::to_string(p.longest_valid_segment_fraction) +
                                " must be in (0, 1]");
  }
  if (!(p.simplify_time_s >= 0)) {
    throw std::invalid_argument(
        "PlanParams.simplify_time_s = " + std::to_string(p.simplify_time_s) + " must be >= 0");
  }
}

/** The first variable outside its bounds, as text, or empty. */
std::string OutOfBounds(const JointSpace& space, const std::vector<double>& q) {
  for (int i = 0; i < space.size(); ++i) {
    if (q[i] < space.lower[i] || q[i] > space.upper[i]) {
      std::ostringstream os;
      os << space.names[i] << " = " << q[i] << " outside [" << space.lower[i] << ", "
         << space.upper[i] << "]";
      return os.str();
    }
  }
  return {};
}

/** Space information with the validity check wired in, counting calls. */
ob::SpaceInformationPtr MakeSpaceInformation(const JointSpace& space, const ValidityFn& validity,
                                             double fraction, uint64_t seed, long* checks) {
  auto si = std::make_shared<ob::SpaceInformation>(MakeSpace(space, seed));
  const int n = space.size();
  si->setStateValidityChecker([validity, n, checks](const ob::State* s) {
    thread_local std::vector<double> q;
    q.resize(n);
    const auto* rv = s->as<ob::RealVectorStateSpace::StateType>();
    for (int i = 0; i < n; ++i) q[i] = rv->values[i];
    ++*checks;
    return validity(q);
  });
  si->setStateValidityCheckingResolution(fraction);
  si->setup();
  return si;
}

void SetState(ob::ScopedState<ob::RealVectorStateSpace>& s, const std::vector<double>& q) {
  for (size_t i = 0; i < q.size(); ++i) s[i] = q[i];
}

/** Start/goal checks before planning, so the status names which one is at fault. */
bool CheckEndpoints(const JointSpace& space, const std::vector<double>& start,
                    const std::vector<double>& goal, const ValidityFn& validity, PlanResult& r) {
  if (const auto why = OutOfBounds(space, start); !why.empty()) {
    r = {PlanStatus::kInvalidStart, "start out of bounds: " + why, {}, 0, 0, 0, 0};
  } else if (!validity(start)) {
    r = {PlanStatus::kInvalidStart,
         "start state is in collision (validity check failed)",
         {},
         0,
         0,
         0,
         0};
  } else if (const auto gwhy = OutOfBounds(space, goal); !gwhy.empty()) {
    r = {PlanStatus::kInvalidGoal, "goal out of bounds: " + gwhy, {}, 0, 0, 0, 0};
  } else if (!validity(goal)) {
    r = {PlanStatus::kInvalidGoal,
         "goal state is in collision (validity check failed)",
         {},
         0,
         0,
         0,
         0};
  } else {
    return true;
  }
  return false;
}

/** PlanJointPath for a start inside the space's bounds (the checks, OMPL, the shortcuts). */
PlanResult PlanInRange(const JointSpace& space, const std::vector<double>& start,
                       const std::vector<double>& goal, const ValidityFn& validity,
                       const PlanParams& params, const CancelToken& cancel);

}  // namespace

const char* PlanStatusName(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSolved:
      return "solved";
    case PlanStatus::kTimeout:
      return "timeout";
    case PlanStatus::kInvalidStart:
      return "invalid_start";
    case PlanStatus::kInvalidGoal:
      return "invalid_goal";
    case PlanStatus::kNoSolution:
      return "no_solution";
    case PlanStatus::kCancelled:
      return "cancelled";
  }
  return "unknown";
}

PlanResult PlanJointPath(const JointSpace& space, const std::vector<double>& start,
                         const std::vector<double>& goal, const ValidityFn& validity,
                         const PlanParams& params, const CancelToken& cancel) {
  CheckSizes(space, start, goal);
  // A continuous joint may start whole turns outside its range (where a straight line through
  // +-pi left it): plan from the same angle inside the range, then shift the path back by those
  // turns, so that it starts where the joint is and never spins it round.
  std::vector<double> turns(start.size(), 0.0);
  std::vector<double> inside = start;
  bool shifted = false;
  for (int j = 0; j < space.size(); ++j) {
    if (!space.IsContinuous(j)) continue;
    const size_t k = static_cast<size_t>(j);
    inside[k] = std::remainder(start[k], 2 * std::numbers::pi);
    turns[k] = start[k] - inside[k];
    shifted = shifted || turns[k] != 0;
  }
  if (!shifted) return PlanInRange(space, start, goal, validity, params, cancel);
  PlanResult r = PlanInRange(space, inside, goal, validity, params, cancel);
  for (auto& q : r.path) {
    for (size_t k = 0; k < q.size(); ++k) q[k] += turns[k];
  }
  return r;
}

namespace {

PlanResult PlanInRange(const JointSpace& space, const std::vector<double>& start,
                       const std::vector<double>& goal, const ValidityFn& validity,
                       const PlanParams& params, const CancelToken& cancel) {
  ValidateParams(params);
  if (std::find(PlannerNames().begin(), PlannerNames().end(), params.planner) ==
      PlannerNames().end()) {
    MakePlanner(params.planner, nullptr, 0);  // throws, naming the known planners
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  PlanResult r;
  if (!CheckEndpoints(space, start, goal, validity, r)) return r;

  long checks = 0;
  auto si = MakeSpaceInformation(space, validity, params.longest_valid_segment_fraction,
                                 params.seed, &checks);
  auto space_ptr = si->getStateSpace();
  ob::ScopedState<ob::RealVectorStateSpace> s(space_ptr), g(space_ptr);
  SetState(s, start);
  SetState(g, goal);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(s, g);
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  if (!params.optimize) {
    objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
  }
  pdef->setOptimizationObjective(objective);
  auto planner = MakePlanner(params.planner, si, params.seed);
  planner->setProblemDefinition(pdef);
  planner->setup();

  const auto t0 = Clock::now();
  const ob::PlannerTerminationCondition ptc = ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(params.timeout_s),
      ob::PlannerTerminationCondition([&cancel] { return cancel.cancelled(); }));
  const ob::PlannerStatus status = planner->solve(ptc);
  r.planning_time_s = SecondsSince(t0);
  r.validity_checks = checks;
  if (cancel.cancelled()) {
    r.status = PlanStatus::kCancelled;
    r.reason = "cancelled after " + std::to_string(r.planning_time_s) + " s";
    return r;
  }
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    const bool timed_out = r.planning_time_s >= params.timeout_s;
    r.status = timed_out ? PlanStatus::kTimeout : PlanStatus::kNoSolution;
    r.reason = params.planner + " returned " + status.asString() + " after " +
               std::to_string(r.planning_time_s) + " s (budget " +
               std::to_string(params.timeout_s) + " s, " + std::to_string(checks) +
               " validity checks)";
    return r;
  }

  auto& path = *pdef->getSolutionPath()->as<og::PathGeometric>();
  r.raw_waypoints = static_cast<int>(path.getStateCount());
  const auto t1 = Clock::now();
  if (params.simplify) {
    // Shortcuts only: OMPL's full simplify() ends with B-spline smoothing, which adds
    // waypoints (each one a stop in our rest-to-rest timing) and cost ~60 ms a query here.
    SeededSimplifier simplifier(si, StreamSeed(params.seed, 2));
    const double left = std::max(0.0, params.timeout_s - r.planning_time_s);
    const ob::PlannerTerminationCondition sptc =
        ob::timedPlannerTerminationCondition(left + params.simplify_time_s);
    simplifier.reduceVertices(path);
    if (!sptc) simplifier.shortcutPath(path);
    if (!sptc) simplifier.reduceVertices(path);
    if (!sptc) simplifier.collapseCloseVertices(path);
  }
  r.simplify_time_s = SecondsSince(t1);
  for (size_t i = 0; i < path.getStateCount(); ++i) {
    const auto* rv = path.getState(i)->as<ob::RealVectorStateSpace::StateType>();
    r.path.emplace_back(rv->values, rv->values + space.size());
  }
  r.validity_checks = checks;
  r.status = PlanStatus::kSolved;
  r.reason = params.planner + " solved in " + std::to_string(r.planning_time_s) + " s, " +
             std::to_string(r.raw_waypoints) + " -> " + std::to_string(r.path.size()) +
             " waypoints";
  return r;
}

}  // namespace

bool MotionValidAtResolution(const JointSpace& space, const std::vector<double>& a,
                             const std::vector<double>& b, const ValidityFn& validity,
                             double longest_valid_segment_fraction) {
  CheckSizes(space, a, b);
  long checks = 0;
  auto si = MakeSpaceInformation(space, validity, longest_valid_segment_fraction, 0, &checks);
  ob::ScopedState<ob::RealVectorStateSpace> s(si->getStateSpace()), g(si->getStateSpace());
  SetState(s, a);
  SetState(g, b);
  return si->isValid(s.get()) && si->checkMotion(s.get(), g.get());
}

}  // namespace tandem::planning
