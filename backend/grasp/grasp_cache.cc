#include "grasp/grasp_cache.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>

#include "grasp/grasp_generator.h"

namespace tandem::grasp {
namespace {

constexpr int kFormatVersion = 2;

class Fnv1a {
 public:
  void Bytes(const void* data, size_t n) {
    const auto* p = static_cast<const uint8_t*>(data);
    for (size_t i = 0; i < n; ++i) {
      h_ = (h_ ^ p[i]) * 0x100000001b3ull;
    }
  }
  template <typename T>
  void Value(const T& v) {
    Bytes(&v, sizeof(v));
  }
  uint64_t value() const { return h_; }

 private:
  uint64_t h_ = 0xcbf29ce484222325ull;
};

std::string Hex16(uint64_t key) {
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(key));
  return buf;
}

nlohmann::json GraspToJson(const GraspCandidate& g) {
  nlohmann::json m = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) m.push_back(g.X_OG.matrix()(r, c));
  }
  return {{"kind", g.kind},
          {"width_m", g.width_m},
          {"pregrasp_opening_m", g.pregrasp_opening_m},
          {"score", g.score},
          {"X_OG_3x4", m}};
}

GraspCandidate GraspFromJson(const nlohmann::json& j) {
  GraspCandidate g;
  g.kind = j.at("kind").get<std::string>();
  g.width_m = j.at("width_m").get<double>();
  g.pregrasp_opening_m = j.at("pregrasp_opening_m").get<double>();
  g.score = j.at("score").get<double>();
  const auto& m = j.at("X_OG_3x4");
  if (!m.is_array() || m.size() != 12) throw std::invalid_argument("X_OG_3x4 needs 12 numbers");
  g.X_OG.setIdentity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c)
      g.X_OG.matrix()(r, c) =
          m.at(static_cast<size_t>(r) * 4 + static_cast<size_t>(c)).get<double>();
  }
  return g;
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteAtomically(const std::filesystem::path& path, const std::string& text) {
  // Unique across processes (pid) and threads (a counter): two writers never share a temp file.
  static std::atomic<uint64_t> counter{0};
  const std::filesystem::path tmp = path.string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                                    std::to_string(counter.fetch_add(1));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out.flush()) {
      throw std::runtime_error("GraspCache: cannot write " + tmp.string() + ": " +
                               std::strerror(errno));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("GraspCache: cannot rename into " + path.string() + ": " +
                             ec.message());
  }
}

}  // namespace

uint64_t GraspKey(const scene::TriMesh& mesh_O, const GraspParams& params) {
  Fnv1a h;
  h.Value(kFormatVersion);
  h.Value(mesh_O.positions.size());
  for (const auto& p : mesh_O.positions) h.Bytes(p.data(), 3 * sizeof(float));
  h.Value(mesh_O.indices.size());
  h.Bytes(mesh_O.indices.data(), mesh_O.indices.size() * sizeof(uint32_t));
  const GripperParams& g = params.gripper;
  for (double v :
       {g.max_opening_m, g.finger_depth_m, g.finger_thickness_m, g.finger_width_m, g.tip_offset_m,
        g.palm_size_m.x(), g.palm_size_m.y(), g.palm_size_m.z(), g.friction_coefficient}) {
    h.Value(v);
  }
  const GraspSearchParams& s = params.search;
  for (double v : {s.sample_spacing_m, s.side_height_step_m, s.pregrasp_clearance_m,
                   s.min_clearance_m, s.support_clearance_m, s.edge_clearance_m}) {
    h.Value(v);
  }
  for (int v : {s.side_yaws, s.top_yaws, s.rim_positions, s.edge_positions, s.max_per_kind}) {
    h.Value(v);
  }
  for (const std::vector<double>* tilts : {&s.rim_tilts_deg, &s.edge_tilts_deg}) {
    h.Value(tilts->size());
    for (double t : *tilts) h.Value(t);
  }
  h.Value(params.seed);
  return h.value();
}

std::string GraspsToJson(const std::vector<GraspCandidate>& grasps, uint64_t key,
                         const std::string& name) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& g : grasps) list.push_back(GraspToJson(g));
  const nlohmann::json j = {{"format", "tandem-grasps"},
                            {"version", kFormatVersion},
                            {"key", Hex16(key)},
                            {"name", name},
                            {"frame",
                             "X_OG: gripper tool frame G (x approach, y closing) in "
                             "object frame O, meters"},
                            {"grasps", list}};
  return j.dump(1);
}

std::vector<GraspCandidate> GraspsFromJson(const std::string& text, uint64_t expected_key,
                                           const std::string& what) {
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    if (j.at("format") != "tandem-grasps" || j.at("version") != kFormatVersion) {
      throw std::invalid_argument("format/version is not tandem-grasps " +
                                  std::to_string(kFormatVersion));
    }
    if (j.at("key").get<std::string>() != Hex16(expected_key)) {
      throw std::invalid_argument("key " + j.at("key").get<std::string>() +
                                  " != " + Hex16(expected_key));
    }
    std::vector<GraspCandidate> out;
    for (const auto& g : j.at("grasps")) out.push_back(GraspFromJson(g));
    return out;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(what + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(what + ": " + e.what());
  }
}

GraspCache::GraspCache(std::filesystem::path dir, GraspParams params)
    : dir_(std::move(dir)), params_(std::move(params)) {
  params_.Validate();
  if (dir_.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec)
    throw std::runtime_error("GraspCache: cannot create " + dir_.string() + ": " + ec.message());
}

std::filesystem::path GraspCache::PathFor(const scene::TriMesh& mesh_O) const {
  if (dir_.empty()) return {};
  return dir_ / ("grasps-" + Hex16(GraspKey(mesh_O, params_)) + ".json");
}

std::vector<GraspCandidate> GraspCache::Get(const scene::TriMesh& mesh_O, const std::string& name,
                                            GraspCacheOutcome* outcome) const {
  const uint64_t key = GraspKey(mesh_O, params_);
  const std::filesystem::path path = PathFor(mesh_O);
  if (!path.empty()) {
    const std::string text = ReadFile(path);
    if (!text.empty()) {
      try {
        auto grasps = GraspsFromJson(text, key, path.string());
        if (outcome) *outcome = GraspCacheOutcome::kHit;
        return grasps;
      } catch (const std::invalid_argument&) {
        // A damaged or foreign file: regenerate and replace it below.
      }
    }
  }
  std::vector<GraspCandidate> grasps = GenerateGrasps(mesh_O, params_);
  if (!path.empty()) WriteAtomically(path, GraspsToJson(grasps, key, name));
  if (outcome) *outcome = GraspCacheOutcome::kGenerated;
  return grasps;
}

}  // namespace tandem::grasp
