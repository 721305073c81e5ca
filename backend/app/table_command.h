#pragma once
/** @file `tandem table`: table height, neck angle, objects and rows of one frame (paper 002). */

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/image.h"
#include "perception/table_scene.h"

namespace tandem::app {

extern const char* const kTableUsage;

/** One object of a TableScene: id, row, color, kind, centroid, footprint centre, size, points,
 * box. */
nlohmann::json TableObjectJson(const perception::TableObject& o);

/** The JSON of a TableScene (with eq. (2)'s neck angle and eq. (1)'s strategy when the height is
 * known). */
nlohmann::json TableSceneJson(const perception::TableScene& t,
                              const perception::NeckAngleParams& neck);

/** The frame in gray with each object tinted by its row (front blue, back orange). */
ImageRgb8 ObjectsOverGray(const ImageRgb8& color, const perception::TableScene& t);

int RunTableCommand(const std::vector<std::string>& args);

}  // namespace tandem::app
