#pragma once
/**
 * @file The robot subcommands `tandem pick` and `tandem plan` (issue 4), with their usage
 * texts, for main.cc's command table.
 */

#include <string>
#include <vector>

namespace tandem::app {

/** Usage of `tandem pick`. */
extern const char* const kPickUsage;
/** Usage of `tandem plan`. */
extern const char* const kPlanUsage;

/**
 * `tandem pick`: a headless pick and place in physics; prints the outcome JSON. Exit 0 on
 * success, 1 when the pick failed (the JSON says why), 2 (UsageError) for bad options, an
 * unknown object or a grasp index out of range.
 */
int RunPick(const std::vector<std::string>& args);

/**
 * `tandem plan`: plans between two joint vectors of any URDF and prints the path JSON. Exit 0
 * when solved, 1 when not (the JSON says why), 2 (UsageError) for bad options.
 */
int RunPlan(const std::vector<std::string>& args);

}  // namespace tandem::app
