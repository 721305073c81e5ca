#include "scene/natural_objects.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace tandem::scene {
namespace {

/** Portable uniform numbers from the 64-bit Mersenne twister (std distributions are not). */
class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}
  double Uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(engine_() >> 11) * 0x1.0p-53;
  }
  int Int(int lo, int hi) { return lo + static_cast<int>(engine_() % (hi - lo + 1)); }
  bool Chance(double p) { return Uniform(0, 1) < p; }
  /** A direction uniformly on the unit sphere. */
  Eigen::Vector3d Direction() {
    const double z = Uniform(-1, 1), a = Uniform(0, 2 * M_PI), r = std::sqrt(1 - z * z);
    return {r * std::cos(a), r * std::sin(a), z};
  }

 private:
  std::mt19937_64 engine_;
};

/** Seeds of different kinds (and the size draw) stay independent for one seed value. */
uint64_t StreamSeed(NaturalKind kind, uint32_t seed) {
  return (static_cast<uint64_t>(seed) + 1) * 0x9E3779B97F4A7C15ull ^
         (static_cast<uint64_t>(kind) + 1) * 0xC2B2AE3D27D4EB4Full;
}

/** A half-space n . p <= h (n unit, h > 0 so that the origin is inside). */
struct Plane {
  Eigen::Vector3d n;
  double h;
};

/** Low-frequency bumps: sum of a few random sinusoids of a point (relative amplitude). */
struct Bumps {
  struct Wave {
    Eigen::Vector3d w;
    double phase, amplitude;
  };
  std::vector<Wave> waves;

  double operator()(const Eigen::Vector3d& p) const {
    double s = 0;
    for (const Wave& k : waves) s += k.amplitude * std::sin(k.w.dot(p) + k.phase);
    return s;
  }
};

/** `count` waves of spatial frequency in [f_lo, f_hi] (rad per unit), amplitudes summing to amp. */
Bumps MakeBumps(Rng& rng, int count, double f_lo, double f_hi, double amp,
                const Eigen::Vector3d& axis_weight = Eigen::Vector3d::Ones()) {
  Bumps b;
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector3d w =
        rng.Uniform(f_lo, f_hi) * rng.Direction().cwiseProduct(axis_weight).normalized();
    b.waves.push_back({w, rng.Uniform(0, 2 * M_PI), amp / count * rng.Uniform(0.5, 1.5)});
  }
  return b;
}

/**
 * The surface of the box [-H, H] with cells[i] quads along axis i, vertices shared along the
 * box's edges (so the mesh is closed by index), triangles counter-clockwise seen from outside.
 */
TriMesh BoxGrid(const Eigen::Vector3d& H, const Eigen::Vector3i& cells) {
  TriMesh m;
  const Eigen::Vector3i n = cells;
  std::vector<int> index((n.x() + 1) * (n.y() + 1) * (n.z() + 1), -1);
  auto vertex = [&](const Eigen::Vector3i& g) -> uint32_t {
    int& slot = index[(g.z() * (n.y() + 1) + g.y()) * (n.x() + 1) + g.x()];
    if (slot < 0) {
      slot = static_cast<int>(m.positions.size());
      const Eigen::Vector3d p =
          -H + 2 * H.cwiseProduct(g.cast<double>().cwiseQuotient(n.cast<double>()));
      m.positions.push_back(p.cast<float>());
    }
    return static_cast<uint32_t>(slot);
  };
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      for (int i = 0; i < n[u]; ++i) {
        for (int j = 0; j < n[v]; ++j) {
          Eigen::Vector3i g[4];
          const int du[4] = {0, 1, 1, 0}, dv[4] = {0, 0, 1, 1};
          uint32_t id[4];
          for (int k = 0; k < 4; ++k) {
            g[k][axis] = side * n[axis];
            g[k][u] = i + du[k];
            g[k][v] = j + dv[k];
            id[k] = vertex(g[k]);
          }
          // (u, v, axis) is right-handed: (0, 1, 2) is counter-clockwise seen from +axis.
          if (side == 1) {
            m.indices.insert(m.indices.end(), {id[0], id[1], id[2], id[0], id[2], id[3]});
          } else {
            m.indices.insert(m.indices.end(), {id[0], id[2], id[1], id[0], id[3], id[2]});
          }
        }
      }
    }
  }
  return m;
}

/** Cells along each side for a grid spacing of about cell_m (2..48 per side). */
Eigen::Vector3i Cells(const Eigen::Vector3d& H, double cell_m) {
  Eigen::Vector3i c;
  for (int i = 0; i < 3; ++i) {
    c[i] = std::clamp(static_cast<int>(std::lround(2 * H[i] / cell_m)), 2, 48);
  }
  return c;
}

/**
 * Moves every vertex of a box grid along its ray from the origin to radius(direction), so the
 * surface becomes the star-shaped body the radius describes. The mesh keeps its topology and,
 * since every triangle keeps its orientation about the origin, its outward winding.
 */
template <typename RadiusFn>
void ShapeRadially(TriMesh& m, RadiusFn radius) {
  for (Eigen::Vector3f& p : m.positions) {
    const Eigen::Vector3d d = p.cast<double>().normalized();
    const double r = radius(d);
    p = (r * d).cast<float>();
  }
}

/** Distance from the origin along unit d to the boundary of the planes' intersection. */
double PlanesRadius(const std::vector<Plane>& planes, const Eigen::Vector3d& d, double r_max) {
  double r = r_max;
  for (const Plane& pl : planes) {
    const double c = pl.n.dot(d);
    if (c > 1e-9) r = std::min(r, pl.h / c);
  }
  return r;
}

/** The six faces of the box [-H, H]. */
std::vector<Plane> BoxPlanes(const Eigen::Vector3d& H) {
  std::vector<Plane> planes;
  for (int i = 0; i < 3; ++i) {
    for (const double s : {-1.0, 1.0}) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[i] = s;
      planes.push_back({n, H[i]});
    }
  }
  return planes;
}

/** A cut of depth `depth` (m, measured along n) off the box corner/edge in direction `signs`. */
Plane CornerCut(const Eigen::Vector3d& H, const Eigen::Vector3d& signs, Rng& rng, double depth) {
  Eigen::Vector3d n = signs;
  for (int i = 0; i < 3; ++i) n[i] *= rng.Uniform(0.6, 1.4);
  n.normalize();
  const Eigen::Vector3d corner = signs.cwiseProduct(H);
  return {n, n.dot(corner) - depth};
}

/** A lumpy, flattened, faceted stone: ellipsoid cut by 3-6 planes, radial bumps. */
TriMesh Rock(Rng& rng, double size_m) {
  const Eigen::Vector3d a(0.5, 0.5 * rng.Uniform(0.6, 0.9), 0.5 * rng.Uniform(0.4, 0.7));
  std::vector<Plane> planes;
  const int cuts = rng.Int(3, 6);
  for (int k = 0; k < cuts; ++k) {
    const Eigen::Vector3d n = rng.Direction();
    // Support distance of the ellipsoid along n, then cut 10-30 % of it away.
    const double support = std::sqrt(n.cwiseProduct(a).squaredNorm());
    planes.push_back({n, support * rng.Uniform(0.7, 0.9)});
  }
  // A flat-ish underside so that most rocks rest on a face, as quarry rubble does.
  planes.push_back({Eigen::Vector3d(0, 0, -1), a.z() * rng.Uniform(0.75, 0.95)});
  const Bumps bumps = MakeBumps(rng, 5, 1.5, 3.5, 0.07);
  const Bumps grain = MakeBumps(rng, 6, 6.0, 10.0, 0.015);
  TriMesh m = BoxGrid(a, Cells(a, std::max(size_m / 16, 0.003) / size_m));
  ShapeRadially(m, [&](const Eigen::Vector3d& d) {
    const double r_ellipsoid = 1 / d.cwiseQuotient(a).norm();
    return PlanesRadius(planes, d, r_ellipsoid) * (1 + bumps(d) + grain(d));
  });
  return m;
}

/** A brick or fragment: a box, often broken off obliquely, chipped corners, bevelled edges. */
TriMesh Brick(Rng& rng, double size_m) {
  const Eigen::Vector3d H(0.5, 0.5 * rng.Uniform(0.45, 0.65), 0.5 * rng.Uniform(0.3, 0.45));
  std::vector<Plane> planes = BoxPlanes(H);
  if (rng.Chance(0.6)) {
    // The broken end of a fragment: an oblique face across the long axis.
    const double s = rng.Chance(0.5) ? 1.0 : -1.0;
    const Eigen::Vector3d n =
        Eigen::Vector3d(s, rng.Uniform(-0.35, 0.35), rng.Uniform(-0.35, 0.35)).normalized();
    planes.push_back({n, H.x() * rng.Uniform(0.55, 0.85)});
  }
  const int chips = rng.Int(1, 4);
  for (int k = 0; k < chips; ++k) {
    const Eigen::Vector3d signs(rng.Chance(0.5) ? 1 : -1, rng.Chance(0.5) ? 1 : -1,
                                rng.Chance(0.5) ? 1 : -1);
    planes.push_back(CornerCut(H, signs, rng, H.minCoeff() * rng.Uniform(0.3, 0.9)));
  }
  const int bevels = rng.Int(0, 3);
  for (int k = 0; k < bevels; ++k) {
    // An edge along one axis: zero that axis' sign.
    Eigen::Vector3d signs(rng.Chance(0.5) ? 1 : -1, rng.Chance(0.5) ? 1 : -1,
                          rng.Chance(0.5) ? 1 : -1);
    signs[rng.Int(0, 2)] = 0;
    planes.push_back(CornerCut(H, signs, rng, H.minCoeff() * rng.Uniform(0.1, 0.35)));
  }
  const Bumps bumps = MakeBumps(rng, 6, 4.0, 9.0, 0.012);
  TriMesh m = BoxGrid(H, Cells(H, std::clamp(size_m / 18, 0.003, 0.006) / size_m));
  ShapeRadially(
      m, [&](const Eigen::Vector3d& d) { return PlanesRadius(planes, d, 10.0) * (1 + bumps(d)); });
  return m;
}

/**
 * A split piece of wood, long axis x, length 1: a squarish split billet or a half / quarter
 * log (round back polygonised with 24 planes), oblique saw ends, grooves along the grain.
 */
TriMesh Wood(Rng& rng, double size_m) {
  // Cross-section 2.5-5 cm whatever the length (a gripper's reach), never over 60 % of it.
  const double width_m = std::min(rng.Uniform(0.025, 0.05), 0.6 * size_m);
  const double w = width_m / size_m;
  std::vector<Plane> planes;
  Eigen::Vector3d H;
  const int form = rng.Int(0, 2);  // 0 billet, 1 half log, 2 quarter log
  if (form == 0) {
    H = Eigen::Vector3d(0.5, 0.5 * w, 0.5 * w * rng.Uniform(0.6, 0.95));
    planes = BoxPlanes(H);
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector3d signs(0, rng.Chance(0.5) ? 1 : -1, rng.Chance(0.5) ? 1 : -1);
      planes.push_back(CornerCut(H, signs, rng, H.z() * rng.Uniform(0.2, 0.6)));
    }
  } else {
    // Log of radius r split along its axis (z up from the split face; a quarter log is also
    // split at y), the split faces just past the axis. Planes are written about the axis
    // point o and moved to the bounding box's center, the origin of the radial shaping.
    const double r = (form == 1 ? 0.5 : 0.7) * w;
    const double flat = r * rng.Uniform(0.08, 0.2);
    const double arc = form == 1 ? M_PI : M_PI / 2;
    const double c = 0.5 * (r - flat);
    const Eigen::Vector3d o(0, form == 1 ? 0.0 : -c, -c);
    H = Eigen::Vector3d(0.5, form == 1 ? r : 0.5 * (r + flat), 0.5 * (r + flat));
    auto about_axis = [&](const Eigen::Vector3d& n, double h) {
      planes.push_back({n, h + n.dot(o)});
    };
    for (int k = 0; k <= 24; ++k) {
      const double t = arc * k / 24;
      about_axis(Eigen::Vector3d(0, std::cos(t), std::sin(t)), r);
    }
    about_axis(Eigen::Vector3d(0, 0, -1), flat);
    if (form == 2) {
      about_axis(Eigen::Vector3d(0, -1, 0), flat);
    }
  }
  for (const double s : {-1.0, 1.0}) {
    // Saw or break at either end, a few degrees off square.
    const Eigen::Vector3d n =
        Eigen::Vector3d(s, rng.Uniform(-0.15, 0.15), rng.Uniform(-0.15, 0.15)).normalized();
    planes.push_back({n, 0.5 * rng.Uniform(0.9, 1.0)});
  }
  // Grooves along the grain: waves varying across y and z only, relative to the width.
  const Bumps bark = MakeBumps(rng, 6, 12.0 / w, 30.0 / w, 0.03, Eigen::Vector3d(0.05, 1, 1));
  TriMesh m = BoxGrid(H, Cells(H, std::clamp(size_m / 30, 0.003, 0.007) / size_m));
  ShapeRadially(m, [&](const Eigen::Vector3d& d) {
    // Bumps in proportion to the cross-section, not to the distance, so the ends are not
    // pitted deeper than the sides; the smallest radius is about w / 4, the bumps 3 % of w.
    const double r = PlanesRadius(planes, d, 10.0);
    return r + w * bark(r * d);
  });
  return m;
}

Eigen::Vector4f Look(NaturalKind kind, Rng& rng) {
  static const Eigen::Vector3f kRock[] = {
      {0.50f, 0.50f, 0.48f}, {0.52f, 0.46f, 0.38f}, {0.36f, 0.35f, 0.34f}, {0.66f, 0.59f, 0.47f}};
  static const Eigen::Vector3f kBrick[] = {
      {0.62f, 0.27f, 0.18f}, {0.72f, 0.40f, 0.26f}, {0.50f, 0.21f, 0.16f}};
  static const Eigen::Vector3f kWood[] = {
      {0.72f, 0.56f, 0.36f}, {0.58f, 0.43f, 0.27f}, {0.55f, 0.50f, 0.42f}};
  Eigen::Vector3f base = kRock[0];
  switch (kind) {
    case NaturalKind::kRock:
      base = kRock[rng.Int(0, 3)];
      break;
    case NaturalKind::kBrick:
      base = kBrick[rng.Int(0, 2)];
      break;
    case NaturalKind::kWood:
      base = kWood[rng.Int(0, 2)];
      break;
  }
  const float shade = static_cast<float>(rng.Uniform(0.88, 1.12));
  Eigen::Vector3f c = base * shade;
  for (int i = 0; i < 3; ++i)
    c[i] = std::clamp(c[i] + static_cast<float>(rng.Uniform(-0.03, 0.03)), 0.f, 1.f);
  return {c.x(), c.y(), c.z(), 1.0f};
}

}  // namespace

const char* NaturalKindName(NaturalKind kind) {
  switch (kind) {
    case NaturalKind::kBrick:
      return "brick";
    case NaturalKind::kWood:
      return "wood";
    default:
      return "rock";
  }
}

std::optional<NaturalKind> NaturalKindFromName(const std::string& name) {
  for (const NaturalKind k : {NaturalKind::kRock, NaturalKind::kBrick, NaturalKind::kWood}) {
    if (name == NaturalKindName(k)) return k;
  }
  return std::nullopt;
}

std::vector<std::string> NaturalKindNames() { return {"rock", "brick", "wood"}; }

SizeRange NaturalSizeRange(NaturalKind kind) {
  switch (kind) {
    case NaturalKind::kBrick:
      return {0.045, 0.085};
    case NaturalKind::kWood:
      return {0.08, 0.20};
    default:
      return {0.04, 0.08};
  }
}

double NaturalDensity(NaturalKind kind) {
  switch (kind) {
    case NaturalKind::kBrick:
      return 1900;
    case NaturalKind::kWood:
      return 550;
    default:
      return 2600;
  }
}

double EnclosedVolume(const TriMesh& mesh) {
  double v = 0;
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const Eigen::Vector3d a = mesh.positions[mesh.indices[t]].cast<double>();
    const Eigen::Vector3d b = mesh.positions[mesh.indices[t + 1]].cast<double>();
    const Eigen::Vector3d c = mesh.positions[mesh.indices[t + 2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

NaturalObject MakeNaturalObject(const NaturalObjectSpec& spec) {
  Rng rng(StreamSeed(spec.kind, spec.seed));
  const SizeRange range = NaturalSizeRange(spec.kind);
  // Drawn even when given, so that the rest of the stream is the same either way.
  const double drawn = rng.Uniform(range.lo_m, range.hi_m);
  const double size_m = spec.size_m.value_or(drawn);
  if (!(size_m >= kNaturalMinSize_m && size_m <= kNaturalMaxSize_m)) {
    throw std::invalid_argument("natural object size_m = " + std::to_string(size_m) +
                                " is outside [" + std::to_string(kNaturalMinSize_m) + ", " +
                                std::to_string(kNaturalMaxSize_m) + "] m");
  }
  NaturalObject o;
  switch (spec.kind) {
    case NaturalKind::kRock:
      o.mesh = Rock(rng, size_m);
      break;
    case NaturalKind::kBrick:
      o.mesh = Brick(rng, size_m);
      break;
    case NaturalKind::kWood:
      o.mesh = Wood(rng, size_m);
      break;
  }
  // Exact size: the longest side of the bounds is size_m; frame at the base's center.
  const Eigen::AlignedBox3f b = o.mesh.Bounds();
  const float s = static_cast<float>(size_m) / b.sizes().maxCoeff();
  const Eigen::Vector3f base(b.center().x(), b.center().y(), b.min().z());
  for (Eigen::Vector3f& p : o.mesh.positions) p = (p - base) * s;
  o.mesh.ComputeNormals();
  o.mesh.Validate(NaturalUri(spec));
  o.volume_m3 = EnclosedVolume(o.mesh);
  o.density_kg_per_m3 = NaturalDensity(spec.kind);
  o.mass_kg = o.volume_m3 * o.density_kg_per_m3;
  o.rgba = Look(spec.kind, rng);
  o.name = std::string(NaturalKindName(spec.kind)) + "_" + std::to_string(spec.seed);
  return o;
}

bool IsNaturalUri(const std::string& uri) { return uri.starts_with(kNaturalUriPrefix); }

namespace {

[[noreturn]] void UriFail(const std::string& uri, const std::string& problem) {
  throw std::invalid_argument("natural object URI '" + uri + "': " + problem +
                              " (form: natural:<rock|brick|wood>?seed=<n>[&size_m=<m>])");
}

}  // namespace

NaturalObjectSpec ParseNaturalUri(const std::string& uri) {
  if (!IsNaturalUri(uri)) UriFail(uri, "does not start with 'natural:'");
  const std::string rest = uri.substr(std::string_view(kNaturalUriPrefix).size());
  const size_t q = rest.find('?');
  const std::string kind_name = rest.substr(0, q);
  NaturalObjectSpec spec;
  const auto kind = NaturalKindFromName(kind_name);
  if (!kind) UriFail(uri, "unknown kind '" + kind_name + "' (known: rock, brick, wood)");
  spec.kind = *kind;
  bool have_seed = false, have_size = false;
  const std::string query = q == std::string::npos ? "" : rest.substr(q + 1);
  size_t start = 0;
  while (q != std::string::npos && start <= query.size()) {
    const size_t amp = std::min(query.find('&', start), query.size());
    const std::string item = query.substr(start, amp - start);
    start = amp + 1;
    const size_t eq = item.find('=');
    if (eq == std::string::npos) UriFail(uri, "parameter '" + item + "' has no '=<value>'");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    const char* first = value.data();
    const char* last = value.data() + value.size();
    if (key == "seed") {
      if (have_seed) UriFail(uri, "seed given twice");
      uint64_t seed = 0;
      const auto [end, ec] = std::from_chars(first, last, seed);
      if (ec != std::errc() || end != last || value.empty() ||
          seed > std::numeric_limits<uint32_t>::max()) {
        UriFail(uri, "seed '" + value + "' is not an integer in [0, 4294967295]");
      }
      spec.seed = static_cast<uint32_t>(seed);
      have_seed = true;
    } else if (key == "size_m") {
      if (have_size) UriFail(uri, "size_m given twice");
      double size = 0;
      const auto [end, ec] = std::from_chars(first, last, size);
      if (ec != std::errc() || end != last || value.empty()) {
        UriFail(uri, "size_m '" + value + "' is not a number");
      }
      if (!(size >= kNaturalMinSize_m && size <= kNaturalMaxSize_m)) {
        UriFail(uri, "size_m " + value + " is outside [0.02, 0.3] m");
      }
      spec.size_m = size;
      have_size = true;
    } else {
      UriFail(uri, "unknown parameter '" + key + "' (known: seed, size_m)");
    }
  }
  if (!have_seed) UriFail(uri, "needs seed=<n>");
  return spec;
}

std::string NaturalUri(const NaturalObjectSpec& spec) {
  std::string uri = std::string(kNaturalUriPrefix) + NaturalKindName(spec.kind) +
                    "?seed=" + std::to_string(spec.seed);
  if (spec.size_m) {
    char buf[32];
    const auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), *spec.size_m);
    uri += "&size_m=" + std::string(buf, ec == std::errc() ? end : buf);
  }
  return uri;
}

}  // namespace tandem::scene
