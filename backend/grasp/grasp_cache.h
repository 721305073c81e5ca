#pragma once
/** @file Grasps generated once per mesh and kept as JSON files (paper 000: "pre-computed"). */

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "grasp/grasp_types.h"
#include "scene/mesh.h"

namespace tandem::grasp {

/**
 * 64-bit FNV-1a key of everything the grasps of a mesh depend on: its positions and
 * indices (bit-exact), every field of `params`, and the file format version. Equal meshes
 * get equal keys in every process; any change of geometry or parameters a new one.
 */
uint64_t GraspKey(const scene::TriMesh& mesh_O, const GraspParams& params);

/** What GraspCache::Get did. */
enum class GraspCacheOutcome {
  kHit,        ///< read from the cache file
  kGenerated,  ///< not there (or unreadable, or no folder): generated, and written if a folder
};

/**
 * Generates the grasps of a mesh on first use and stores them in `<dir>/grasps-<key>.json`
 * (key = GraspKey in 16 hex digits), so each mesh is processed once, across runs. The file
 * holds the 3x4 pose matrices with round-trip precision, so a hit returns exactly the
 * grasps that were generated. Writes go to a temporary file renamed into place, so
 * concurrent processes never read a partial file. An unreadable or mismatched file counts
 * as missing and is rewritten. An empty `dir` disables the files (always generates).
 * Thread-safe for concurrent Get calls (no mutable state).
 */
class GraspCache {
 public:
  /** Creates `dir` if needed; throws std::runtime_error naming it if that fails. */
  explicit GraspCache(std::filesystem::path dir, GraspParams params = {});

  /**
   * The grasps of `mesh_O` (see GenerateGrasps). `name` is recorded in the file for people
   * reading it. Throws std::runtime_error naming the file when it cannot be written.
   */
  std::vector<GraspCandidate> Get(const scene::TriMesh& mesh_O, const std::string& name = "",
                                  GraspCacheOutcome* outcome = nullptr) const;

  /** The file that holds (or will hold) the grasps of `mesh_O`; empty without a folder. */
  std::filesystem::path PathFor(const scene::TriMesh& mesh_O) const;

  const std::filesystem::path& dir() const { return dir_; }
  const GraspParams& params() const { return params_; }

 private:
  std::filesystem::path dir_;
  GraspParams params_;
};

/** Grasps as the cache's JSON text (format "tandem-grasps", version 1). */
std::string GraspsToJson(const std::vector<GraspCandidate>& grasps, uint64_t key,
                         const std::string& name);
/**
 * Parses GraspsToJson's text. Throws std::invalid_argument naming `what` and the field for
 * a malformed file, or when its key is not `expected_key`.
 */
std::vector<GraspCandidate> GraspsFromJson(const std::string& text, uint64_t expected_key,
                                           const std::string& what);

}  // namespace tandem::grasp
