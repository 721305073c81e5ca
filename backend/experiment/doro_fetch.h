#pragma once
/**
 * @file Paper 002's fetch run headless (`tandem fetch-back`, the doro experiment, tests): the
 * scene's robot in physics with its head camera rendering the physics state (the simulated
 * sensor, Kinect noise), and task::FetchBack deciding on nothing but those frames. The
 * simulated operator's request comes from the truth: the target's name says its row, color
 * and kind ("back_red_bottle"), and the front object standing in its column is what the
 * operator names for the third strategy (a human who can see the table).
 */

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "common/cancel.h"
#include "render/render_thread.h"
#include "scene/robot_model.h"
#include "scene/world.h"
#include "task/fetch_back.h"

namespace tandem::experiment {

/** How a headless fetch runs. */
struct DoroFetchParams {
  task::FetchParams fetch;
  /** Kinect depth noise on the frames (and the seed of its first frame). */
  bool noise = true;
  uint32_t noise_seed = 1;
};

/**
 * The simulated operator's request for scene object `name` (row, color and kind from its name;
 * `behind`: the front object nearest to it sideways); nullopt and *error when the scene has no
 * such object or its name does not say them.
 */
std::optional<task::FetchRequest> OperatorRequest(const scene::Scene& scene,
                                                  const std::string& name, std::string* error);

/**
 * Runs one fetch on a fresh physics world of `scene` with `render` (shared across runs) as the
 * camera's renderer. `progress` and `cancel` go to FetchBack::Run.
 */
task::FetchOutcome RunDoroFetch(
    const scene::Scene& scene, const task::FetchRequest& request, const DoroFetchParams& params,
    render::RenderThread& render, const CancelToken& cancel = {},
    const std::function<void(const task::FetchProgress&)>& progress = {});
/** The same with the scene's robot loaded already (LoadPlacedRobot(scene.robot)): loops load it
 * once. */
task::FetchOutcome RunDoroFetch(
    const scene::Scene& scene, const scene::RobotModel& robot, const task::FetchRequest& request,
    const DoroFetchParams& params, render::RenderThread& render, const CancelToken& cancel = {},
    const std::function<void(const task::FetchProgress&)>& progress = {});

}  // namespace tandem::experiment
