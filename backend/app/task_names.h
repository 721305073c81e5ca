#pragma once
/**
 * @file The task module's names as app uses them: app wires the task module (runners, the
 * robot executor and its jobs) to HTTP, the command line and the experiments.
 */

#include "task/compliant_action.h"
#include "task/motion_request.h"
#include "task/pick_runner.h"
#include "task/robot_executor.h"

namespace tandem::app {

using task::CompliantOutcome;
using task::CompliantParams;
using task::CompliantPhase;
using task::CompliantRequest;
using task::DriveOutcome;
using task::DriveRequest;
using task::HeadOutcome;
using task::IsTerminal;
using task::JobInfo;
using task::JobKindName;
using task::JobRequest;
using task::JobState;
using task::JobStateName;
using task::MinorCollision;
using task::MotionKindName;
using task::MotionOutcome;
using task::MotionParams;
using task::MotionRequest;
using task::PickOutcome;
using task::PickPreview;
using task::PickProgress;
using task::PickRequest;
using task::PickRunner;
using task::PickRunnerParams;
using task::PickRunnerParamsFor;
using task::RobotExecutor;
using task::RobotExecutorParams;
using task::StageOutcome;
using task::StatusName;
using task::WorldState;

}  // namespace tandem::app
