#pragma once
/** @file Meshes of household objects at real-world size (paper 000 Fig. 4, paper 002 rows). */

#include <string>
#include <vector>

#include "scene/mesh.h"

namespace tandem::scene {

/**
 * Names of the built-in objects: the eight of paper 000's Fig. 4 (red_glass, coffee_cup,
 * saucer, white_bowl, wine_glass, soup_can, wood_bowl, coffee_creamer) and the boxes and
 * bottles of paper 002's rows (cereal_box, juice_box, water_bottle, wine_bottle, ...).
 */
std::vector<std::string> BuiltinObjectNames();

/**
 * The mesh of a built-in object, in meters, its frame O at the center of its base with z up
 * (so placing it at a table's height stands it on the table). Deterministic.
 * Throws std::invalid_argument listing the known names for an unknown one.
 */
TriMesh MakeBuiltinObject(const std::string& name);

/** Suggested color and material of a built-in object ("translucent" for glasses). */
struct BuiltinLook {
  float r, g, b, a;
  bool translucent;
  double mass_kg;
};
BuiltinLook BuiltinObjectLook(const std::string& name);

}  // namespace tandem::scene
