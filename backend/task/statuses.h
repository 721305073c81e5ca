#pragma once
/**
 * @file How each part of an execution ended, as typed values: a pick and its stages, a drive,
 * a head motion, a compliant action and its phases, a recovery motion. StatusName gives the
 * word the API, the job records and the reports use ("success", "place_failed", ...); those
 * words are part of the wire format and never change meaning. operator<< prints the word
 * (test failures, logs).
 */

#include <ostream>

namespace tandem::task {

/** A pick's end (PickOutcome), or what a pick would do (PickPreview). */
enum class PickStatus {
  kSuccess,         ///< "success": lifted, and placed when a place ran
  kPlanned,         ///< "planned": a preview whose grasp and path were found (previews only)
  kUnknownObject,   ///< "unknown_object"
  kNoGrasps,        ///< "no_grasps": the object's model has none
  kUnreachable,     ///< "unreachable": no grasp could be planned (or no drive reaches one)
  kPlanningFailed,  ///< "planning_failed": a later stage could not be planned
  kGraspFailed,     ///< "grasp_failed": nothing in the hand after the lift
  kPlaceFailed,     ///< "place_failed": the release or the lowering of the place failed
  kCancelled,       ///< "cancelled"
  kInvalidRequest,  ///< "invalid_request": the field in the reason
};

/** One stage of a pick (StageOutcome). */
enum class StageStatus {
  kDone,            ///< "done"
  kSkipped,         ///< "skipped": not reached
  kUnreachable,     ///< "unreachable"
  kPlanningFailed,  ///< "planning_failed"
  kGraspFailed,     ///< "grasp_failed"
  kPlaceFailed,     ///< "place_failed"
  kCancelled,       ///< "cancelled"
};

/** A drive of the base (DriveOutcome). */
enum class DriveStatus {
  kDone,            ///< "done": at the target
  kUnreachable,     ///< "unreachable": no base pose reaches the object; the base did not move
  kBlocked,         ///< "blocked": stopped at the last collision-free state of the path
  kCancelled,       ///< "cancelled"
  kUnknownObject,   ///< "unknown_object"
  kInvalidRequest,  ///< "invalid_request"
};

/** A head motion (HeadOutcome). */
enum class HeadStatus {
  kDone,            ///< "done": the camera looks at the point
  kOutOfLimits,     ///< "out_of_limits": turned as far as the limits allow
  kUnreachable,     ///< "unreachable": no aim exists; the head did not move
  kCancelled,       ///< "cancelled"
  kInvalidRequest,  ///< "invalid_request"
};

/** A compliant grasp, push or pull (CompliantOutcome). */
enum class CompliantStatus {
  kSuccess,         ///< "success"
  kUnreachable,     ///< "unreachable": no IK / no path to the launch pose
  kNoContact,       ///< "no_contact": the guarded move reached its limit without force
  kGraspFailed,     ///< "grasp_failed": nothing in the hand after closing and lifting
  kNothingMoved,    ///< "nothing_moved": a push or pull that moved nothing 3 cm
  kCancelled,       ///< "cancelled"
  kInvalidRequest,  ///< "invalid_request"
  kFailed,          ///< "failed": ended without a cause (a defect; the reason says how far)
};

/** One phase of a compliant action (CompliantPhase). */
enum class PhaseStatus {
  kDone,       ///< "done"
  kSkipped,    ///< "skipped": not reached
  kFailed,     ///< "failed"
  kCancelled,  ///< "cancelled"
};

/** A recovery motion (MotionOutcome). */
enum class MotionStatus {
  kSuccess,         ///< "success"
  kBlocked,         ///< "blocked": stopped short before a collision, or no path home
  kAtLimit,         ///< "at_limit": a jog clipped to the joint's limit
  kCancelled,       ///< "cancelled"
  kInvalidRequest,  ///< "invalid_request"
};

const char* StatusName(PickStatus status);
const char* StatusName(StageStatus status);
const char* StatusName(DriveStatus status);
const char* StatusName(HeadStatus status);
const char* StatusName(CompliantStatus status);
const char* StatusName(PhaseStatus status);
const char* StatusName(MotionStatus status);

inline std::ostream& operator<<(std::ostream& os, PickStatus s) { return os << StatusName(s); }
inline std::ostream& operator<<(std::ostream& os, StageStatus s) { return os << StatusName(s); }
inline std::ostream& operator<<(std::ostream& os, DriveStatus s) { return os << StatusName(s); }
inline std::ostream& operator<<(std::ostream& os, HeadStatus s) { return os << StatusName(s); }
inline std::ostream& operator<<(std::ostream& os, CompliantStatus s) { return os << StatusName(s); }
inline std::ostream& operator<<(std::ostream& os, PhaseStatus s) { return os << StatusName(s); }
inline std::ostream& operator<<(std::ostream& os, MotionStatus s) { return os << StatusName(s); }

}  // namespace tandem::task
