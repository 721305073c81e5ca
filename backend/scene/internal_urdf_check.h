#pragma once
/**
 * @file A light structural check of URDF text with TinyXML (which urdfdom itself uses), so
 * that errors name the element and attribute at fault. urdfdom only returns null and prints
 * to the console; this check runs first and explains most of what urdfdom would reject.
 */

#include <map>
#include <string>
#include <vector>

namespace tandem::scene::internal {

/** Names found in a URDF, in document order, for ordering and for callers' validation. */
struct UrdfOutline {
  std::string robot_name;
  std::vector<std::string> links;
  std::vector<std::string> joints;
  std::map<std::string, std::string> joint_types;  // joint name -> type attribute
};

/**
 * Checks well-formedness, the <robot> root, names of links and joints (present, unique),
 * joint types, parent/child links and mimic targets that exist, numeric attributes of
 * origins, axes, limits, geometry and colors, and a tree with one root.
 * Throws std::runtime_error "<what>:<line>: joint 'j2': parent link 'foo' not found".
 */
UrdfOutline CheckUrdf(const std::string& xml, const std::string& what);

}  // namespace tandem::scene::internal
