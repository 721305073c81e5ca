#pragma once
/**
 * @file Paper 002's scenes (section 6, Fig. 10): the Doro robot before a table of a given height
 * with six box and bottle objects in six colors, three in a front row and three in a back row
 * behind them, in the FSO (short objects in front), FTO (tall objects in front) and RO (random
 * sizes) configurations. Object names carry the truth ("back_red_bottle"): for the judge and
 * the simulated operator only.
 */

#include <cstdint>
#include <string>

#include "scene/world.h"

namespace tandem::experiment {

enum class RowConfiguration { kFso, kFto, kRo };

/** "FSO", "FTO", "RO". */
const char* ConfigurationName(RowConfiguration c);

struct DoroSceneSpec {
  double table_height_m = 0.80;
  RowConfiguration configuration = RowConfiguration::kFso;
  /** Seeds the colors' order, the kinds (box or bottle), the RO heights and a +-2 cm jitter. */
  uint64_t seed = 1;
  /** Row positions in the table frame (x toward the far edge), m. */
  double front_x_m = -0.14, back_x_m = 0.10;
  /** The three columns' y in the table frame, m. */
  double column_spacing_m = 0.2;
};

/**
 * The scene: scenes/doro_rows.json's robot and table at the spec's height, with the spec's six
 * objects. Throws std::invalid_argument for a table height outside [0.5, 1.2] m.
 */
scene::Scene MakeDoroScene(const DoroSceneSpec& spec);

}  // namespace tandem::experiment
