#include "grasp/grasp_types.h"

#include <stdexcept>
#include <string>

namespace tandem::grasp {
namespace {

void Require(bool ok, const char* field, double value, const char* limit) {
  if (!ok) {
    throw std::invalid_argument(std::string(field) + " = " + std::to_string(value) + ", must be " +
                                limit);
  }
}

}  // namespace

void GripperParams::Validate() const {
  Require(max_opening_m > 0 && max_opening_m <= 1, "GripperParams.max_opening_m", max_opening_m,
          "in (0, 1]");
  Require(finger_depth_m > 0, "GripperParams.finger_depth_m", finger_depth_m, "> 0");
  Require(finger_thickness_m > 0, "GripperParams.finger_thickness_m", finger_thickness_m, "> 0");
  Require(finger_width_m > 0, "GripperParams.finger_width_m", finger_width_m, "> 0");
  Require(tip_offset_m >= 0 && tip_offset_m < finger_depth_m, "GripperParams.tip_offset_m",
          tip_offset_m, "in [0, finger_depth_m)");
  Require(palm_size_m.minCoeff() > 0, "GripperParams.palm_size_m (smallest)",
          palm_size_m.minCoeff(), "> 0");
  Require(friction_coefficient > 0, "GripperParams.friction_coefficient", friction_coefficient,
          "> 0");
}

void GraspSearchParams::Validate() const {
  Require(sample_spacing_m > 0 && sample_spacing_m <= 0.01, "GraspSearchParams.sample_spacing_m",
          sample_spacing_m, "in (0, 0.01]");
  Require(side_yaws >= 1, "GraspSearchParams.side_yaws", side_yaws, ">= 1");
  Require(side_height_step_m > 0, "GraspSearchParams.side_height_step_m", side_height_step_m,
          "> 0");
  Require(top_yaws >= 1, "GraspSearchParams.top_yaws", top_yaws, ">= 1");
  Require(rim_positions >= 1, "GraspSearchParams.rim_positions", rim_positions, ">= 1");
  for (double t : rim_tilts_deg) {
    Require(t >= 0 && t < 90, "GraspSearchParams.rim_tilts_deg[]", t, "in [0, 90)");
  }
  Require(edge_positions >= 1, "GraspSearchParams.edge_positions", edge_positions, ">= 1");
  for (double t : edge_tilts_deg) {
    Require(t >= 0 && t < 90, "GraspSearchParams.edge_tilts_deg[]", t, "in [0, 90)");
  }
  Require(edge_clearance_m >= 0, "GraspSearchParams.edge_clearance_m", edge_clearance_m, ">= 0");
  Require(pregrasp_clearance_m >= 0, "GraspSearchParams.pregrasp_clearance_m", pregrasp_clearance_m,
          ">= 0");
  Require(min_clearance_m >= 0, "GraspSearchParams.min_clearance_m", min_clearance_m, ">= 0");
  Require(support_clearance_m >= 0, "GraspSearchParams.support_clearance_m", support_clearance_m,
          ">= 0");
  Require(max_per_kind >= 1, "GraspSearchParams.max_per_kind", max_per_kind, ">= 1");
}

}  // namespace tandem::grasp
