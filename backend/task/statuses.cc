#include "task/statuses.h"

namespace tandem::task {

const char* StatusName(PickStatus status) {
  switch (status) {
    case PickStatus::kSuccess:
      return "success";
    case PickStatus::kPlanned:
      return "planned";
    case PickStatus::kUnknownObject:
      return "unknown_object";
    case PickStatus::kNoGrasps:
      return "no_grasps";
    case PickStatus::kUnreachable:
      return "unreachable";
    case PickStatus::kPlanningFailed:
      return "planning_failed";
    case PickStatus::kGraspFailed:
      return "grasp_failed";
    case PickStatus::kPlaceFailed:
      return "place_failed";
    case PickStatus::kCancelled:
      return "cancelled";
    case PickStatus::kInvalidRequest:
      return "invalid_request";
  }
  return "?";
}

const char* StatusName(StageStatus status) {
  switch (status) {
    case StageStatus::kDone:
      return "done";
    case StageStatus::kSkipped:
      return "skipped";
    case StageStatus::kUnreachable:
      return "unreachable";
    case StageStatus::kPlanningFailed:
      return "planning_failed";
    case StageStatus::kGraspFailed:
      return "grasp_failed";
    case StageStatus::kPlaceFailed:
      return "place_failed";
    case StageStatus::kCancelled:
      return "cancelled";
  }
  return "?";
}

const char* StatusName(DriveStatus status) {
  switch (status) {
    case DriveStatus::kDone:
      return "done";
    case DriveStatus::kUnreachable:
      return "unreachable";
    case DriveStatus::kBlocked:
      return "blocked";
    case DriveStatus::kCancelled:
      return "cancelled";
    case DriveStatus::kUnknownObject:
      return "unknown_object";
    case DriveStatus::kInvalidRequest:
      return "invalid_request";
  }
  return "?";
}

const char* StatusName(HeadStatus status) {
  switch (status) {
    case HeadStatus::kDone:
      return "done";
    case HeadStatus::kOutOfLimits:
      return "out_of_limits";
    case HeadStatus::kUnreachable:
      return "unreachable";
    case HeadStatus::kCancelled:
      return "cancelled";
    case HeadStatus::kInvalidRequest:
      return "invalid_request";
  }
  return "?";
}

const char* StatusName(CompliantStatus status) {
  switch (status) {
    case CompliantStatus::kSuccess:
      return "success";
    case CompliantStatus::kUnreachable:
      return "unreachable";
    case CompliantStatus::kNoContact:
      return "no_contact";
    case CompliantStatus::kGraspFailed:
      return "grasp_failed";
    case CompliantStatus::kNothingMoved:
      return "nothing_moved";
    case CompliantStatus::kCancelled:
      return "cancelled";
    case CompliantStatus::kInvalidRequest:
      return "invalid_request";
    case CompliantStatus::kFailed:
      return "failed";
  }
  return "?";
}

const char* StatusName(PhaseStatus status) {
  switch (status) {
    case PhaseStatus::kDone:
      return "done";
    case PhaseStatus::kSkipped:
      return "skipped";
    case PhaseStatus::kFailed:
      return "failed";
    case PhaseStatus::kCancelled:
      return "cancelled";
  }
  return "?";
}

const char* StatusName(MotionStatus status) {
  switch (status) {
    case MotionStatus::kSuccess:
      return "success";
    case MotionStatus::kBlocked:
      return "blocked";
    case MotionStatus::kAtLimit:
      return "at_limit";
    case MotionStatus::kCancelled:
      return "cancelled";
    case MotionStatus::kInvalidRequest:
      return "invalid_request";
  }
  return "?";
}

}  // namespace tandem::task
