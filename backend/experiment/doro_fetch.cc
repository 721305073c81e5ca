// Paper 002's fetch run headless on the simulated Doro and its simulated head camera.
#include "experiment/doro_fetch.h"

#include <cmath>

#include "scene/kinematics.h"
#include "scene/scene_robot.h"
#include "sensor/head_camera.h"
#include "sim/ground_truth.h"
#include "task/pick_runner.h"

namespace tandem::experiment {

std::optional<task::FetchRequest> OperatorRequest(const scene::Scene& scene,
                                                  const std::string& name, std::string* error) {
  const scene::SceneObject* target = nullptr;
  for (const auto& o : scene.objects) {
    if (o.name == name) target = &o;
  }
  if (!target) {
    if (error) {
      *error = "no object '" + name + "' in the scene (objects:";
      for (const auto& o : scene.objects) *error += " " + o.name;
      *error += ")";
    }
    return std::nullopt;
  }
  task::FetchRequest r;
  const auto q = task::ParseObjectQuery(name, error);
  if (!q) return std::nullopt;
  r.target = *q;
  // The front object nearest to it sideways: what hides it from the robot's camera.
  const Eigen::Isometry3d X_TW = scene.table.X_WT.inverse();
  const double y = (X_TW * target->X_WO.translation()).y();
  const scene::SceneObject* front = nullptr;
  for (const auto& o : scene.objects) {
    if (o.name.rfind("front_", 0) != 0) continue;
    const double dy = std::abs((X_TW * o.X_WO.translation()).y() - y);
    if (!front || dy < std::abs((X_TW * front->X_WO.translation()).y() - y)) front = &o;
  }
  if (front && front != target) r.behind = task::ParseObjectQuery(front->name, nullptr);
  return r;
}

task::FetchOutcome RunDoroFetch(const scene::Scene& scene, const task::FetchRequest& request,
                                const DoroFetchParams& params, render::RenderThread& render,
                                const CancelToken& cancel,
                                const std::function<void(const task::FetchProgress&)>& progress) {
  return RunDoroFetch(scene, scene::LoadPlacedRobot(scene.robot), request, params, render, cancel,
                      progress);
}

task::FetchOutcome RunDoroFetch(const scene::Scene& scene, const scene::RobotModel& robot,
                                const task::FetchRequest& request, const DoroFetchParams& params,
                                render::RenderThread& render, const CancelToken& cancel,
                                const std::function<void(const task::FetchProgress&)>& progress) {
  const std::vector<double> q_home = scene::InitialJointPositions(robot, scene.robot);
  task::PickRunner runner(scene, robot, q_home, task::PickRunnerParamsFor(robot));
  runner.Settle();
  const sensor::HeadCamera camera(scene, robot, render, sensor::RgbdCameraParams::Kinect());
  uint64_t frame = 0;
  // The simulated sensor: the head camera renders the physics state as it stands.
  const task::FrameSource frames = [&](const std::vector<double>& q) -> std::optional<Snapshot> {
    return camera.Capture(q, sim::TrueObjectPoses(runner.world()), params.noise,
                          params.noise_seed + 7919 * frame++);
  };
  task::FetchBack fetch(runner, frames, params.fetch);
  return fetch.Run(request, cancel, progress);
}

}  // namespace tandem::experiment
