#pragma once
/**
 * @file Natural objects (rocks, bricks and brick fragments, wood pieces) of random size and
 * shape, the debris of paper 001's experiments, as watertight meshes with a mass and a color.
 *
 * Mesh URI (scene files and the page name them this way):
 *
 *     natural:<kind>?seed=<n>[&size_m=<s>]
 *
 * kind is rock, brick or wood; seed an integer in [0, 2^32); size_m the object's longest
 * side in meters, in [0.02, 0.30] (default: drawn from the seed in the kind's range, see
 * NaturalSizeRange). Parameters may come in any order; unknown ones are errors. The same URI
 * always gives the same mesh. Example: "natural:rock?seed=3&size_m=0.06"; default object
 * name "rock_3".
 */

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scene/mesh.h"

namespace tandem::scene {

/** What a natural object is made of; decides its shape family, density and color. */
enum class NaturalKind {
  kRock,   ///< a flattened, faceted lump (ellipsoid cut by a few planes, low-frequency bumps)
  kBrick,  ///< a brick or brick fragment: a box with chipped corners and bevelled edges
  kWood,   ///< a split piece of wood: an elongated box or a half / quarter log, uneven faces
};

/** "rock", "brick", "wood". */
const char* NaturalKindName(NaturalKind kind);
/** The kind of a name; std::nullopt for an unknown one. */
std::optional<NaturalKind> NaturalKindFromName(const std::string& name);
/** All kinds' names in enum order, for error messages and the page. */
std::vector<std::string> NaturalKindNames();

/** What to generate: the parsed form of a natural: URI. */
struct NaturalObjectSpec {
  NaturalKind kind = NaturalKind::kRock;
  uint32_t seed = 0;
  /** Longest side, m; std::nullopt = drawn from the seed within NaturalSizeRange(kind). */
  std::optional<double> size_m;
};

/** Range of the longest side drawn when a spec gives no size, m: [lo, hi]. */
struct SizeRange {
  double lo_m, hi_m;
};
/** rock 0.04-0.08, brick 0.045-0.085 (fragments to nearly whole half bricks), wood 0.08-0.20. */
SizeRange NaturalSizeRange(NaturalKind kind);
/** Limits of an explicit size_m in a URI or spec, m. */
inline constexpr double kNaturalMinSize_m = 0.02;
inline constexpr double kNaturalMaxSize_m = 0.30;

/** Density used for the mass, kg/m^3: rock 2600, brick 1900, wood 550. */
double NaturalDensity(NaturalKind kind);

/** A generated object: its mesh in its frame O and its physical and visual properties. */
struct NaturalObject {
  /**
   * Closed, consistently wound triangle mesh (every edge shared by exactly two triangles,
   * counter-clockwise seen from outside, vertex normals outward), frame O at the center of
   * its bounding box's base with z up, like the built-in objects: placed at the table's
   * height it rests on the table.
   */
  TriMesh mesh;
  double volume_m3 = 0;
  double density_kg_per_m3 = 0;
  /** volume_m3 * density_kg_per_m3. */
  double mass_kg = 0;
  Eigen::Vector4f rgba{0.5f, 0.5f, 0.5f, 1.0f};
  /** "<kind>_<seed>", e.g. "rock_3". */
  std::string name;
};

/**
 * Generates the object of `spec`; deterministic (the same spec gives the same bytes on one
 * platform: its own integer RNG, no std distributions). Throws std::invalid_argument for a
 * size_m outside [kNaturalMinSize_m, kNaturalMaxSize_m].
 */
NaturalObject MakeNaturalObject(const NaturalObjectSpec& spec);

/** The URI prefix, "natural:". */
inline constexpr const char* kNaturalUriPrefix = "natural:";
/** True if uri starts with "natural:". */
bool IsNaturalUri(const std::string& uri);
/**
 * Parses "natural:<kind>?seed=<n>[&size_m=<s>]". Throws std::invalid_argument naming the
 * part that is wrong (unknown kind with the known ones, missing or non-integer seed, size
 * out of range, unknown or repeated parameter).
 */
NaturalObjectSpec ParseNaturalUri(const std::string& uri);
/** The URI of a spec (size_m written with enough digits to read back the same mesh). */
std::string NaturalUri(const NaturalObjectSpec& spec);

/** Volume enclosed by a closed, outward-wound mesh, m^3 (divergence theorem). */
double EnclosedVolume(const TriMesh& mesh);

}  // namespace tandem::scene
