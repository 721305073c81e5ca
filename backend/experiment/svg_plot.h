#pragma once
/**
 * @file Bar charts as SVG text, for the experiments' reports: groups of bars (one per series),
 * a y axis with ticks, a legend; no browser and no library needed to make them.
 */

#include <string>
#include <vector>

namespace tandem::experiment {

struct BarGroup {
  std::string label;           ///< under the group ("70 cm FSO")
  std::vector<double> values;  ///< one per series; a negative value draws no bar ("-")
};

struct BarChart {
  std::string title;
  std::string y_label;
  std::vector<std::string> series;  ///< legend, in the order of BarGroup::values
  std::vector<BarGroup> groups;
  double y_max = 0;  ///< 0 = the largest value (at least 1)
};

/** The chart as a standalone SVG document. */
std::string BarChartSvg(const BarChart& chart);

}  // namespace tandem::experiment
