#include "scene/object_generator.h"

#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>

namespace tandem::scene {
namespace {

using Profile = std::vector<Eigen::Vector2f>;
constexpr int kSegments = 32;

/** A quarter-ellipse arc in (r, z) from (r0, z0) bulging to (r1, z1), `n` steps. */
void AppendArc(Profile& p, float r0, float z0, float r1, float z1, int n, bool reverse) {
  for (int i = 0; i <= n; ++i) {
    const float t = static_cast<float>(M_PI / 2 * (reverse ? n - i : i) / n);
    p.emplace_back(r0 + (r1 - r0) * std::sin(t), z0 + (z1 - z0) * (1 - std::cos(t)));
  }
}

/** An open vessel: outer profile up to the rim, then the inner profile back down. */
TriMesh Bowl(float foot_r, float rim_r, float height, float wall, float base) {
  Profile p{{0, 0}, {foot_r, 0}, {foot_r + 0.001f, 0.005f}};
  AppendArc(p, foot_r + 0.001f, 0.005f, rim_r, height, 8, false);
  AppendArc(p, foot_r - wall, base, rim_r - wall, height, 8, true);
  p.emplace_back(0.f, base);
  return MakeLathe(p, kSegments);
}

/**
 * A torus segment in the x-z plane (a cup handle): tube of radius `tube` around an arc of
 * radius `major` centered at `center`, from angle a0 to a1 (rad, from +x towards +z).
 */
TriMesh TorusSegment(const Eigen::Vector3f& center, float major, float tube, float a0, float a1) {
  constexpr int kArc = 16, kTube = 10;
  TriMesh m;
  for (int i = 0; i <= kArc; ++i) {
    const float a = a0 + (a1 - a0) * i / kArc;
    const Eigen::Vector3f radial(std::cos(a), 0, std::sin(a));
    for (int k = 0; k < kTube; ++k) {
      const float b = static_cast<float>(2 * M_PI * k / kTube);
      const Eigen::Vector3f n = std::cos(b) * radial + std::sin(b) * Eigen::Vector3f::UnitY();
      m.positions.push_back(center + major * radial + tube * n);
      m.normals.push_back(n);
    }
  }
  for (int i = 0; i < kArc; ++i) {
    for (int k = 0; k < kTube; ++k) {
      const uint32_t a = i * kTube + k, b = i * kTube + (k + 1) % kTube;
      const uint32_t c = a + kTube, d = b + kTube;
      // Counter-clockwise seen from outside: (a, c, d) with the arc going towards +z.
      m.indices.insert(m.indices.end(), {a, d, c, a, b, d});
    }
  }
  return m;
}

/** A box standing on z = 0, centered in x and y. */
TriMesh StandingBox(float x, float y, float z, float z0 = 0) {
  TriMesh m = MakeBox(Eigen::Vector3f(x, y, z));
  m.Transform(Eigen::Isometry3f(Eigen::Translation3f(0, 0, z0 + z / 2)));
  return m;
}

/** The gable roof of a milk carton: ridge along y at z0 + rise, eaves at x = +-w/2. */
TriMesh Gable(float w, float d, float z0, float rise) {
  TriMesh m;
  const float hx = w / 2, hy = d / 2;
  auto face = [&](std::initializer_list<Eigen::Vector3f> corners) {
    const uint32_t s = static_cast<uint32_t>(m.positions.size());
    m.positions.insert(m.positions.end(), corners);
    for (uint32_t k = 1; k + 1 < corners.size(); ++k) {
      m.indices.insert(m.indices.end(), {s, s + k, s + k + 1});
    }
  };
  const Eigen::Vector3f ridge_l(0, -hy, z0 + rise), ridge_r(0, hy, z0 + rise);
  face({{hx, -hy, z0}, {hx, hy, z0}, ridge_r, ridge_l});    // +x slope
  face({{-hx, hy, z0}, {-hx, -hy, z0}, ridge_l, ridge_r});  // -x slope
  face({{-hx, -hy, z0}, {hx, -hy, z0}, ridge_l});           // -y gable end
  face({{hx, hy, z0}, {-hx, hy, z0}, ridge_r});             // +y gable end
  // Flat shading: split vertices are already per face, so face normals are vertex normals.
  m.ComputeNormals();
  return m;
}

/** A soup can label: red over white with a gold band, silver rims top and bottom rows. */
std::shared_ptr<const ImageRgb8> CanLabel() {
  auto img = std::make_shared<ImageRgb8>(256, 128, 3);
  for (int v = 0; v < img->height(); ++v) {
    uint8_t r = 200, g = 20, b = 25;  // red upper half
    if (v < 6 || v >= 122) {
      r = 190, g = 190, b = 195;  // silver rims
    } else if (v >= 62 && v < 68) {
      r = 212, g = 175, b = 55;  // gold band
    } else if (v >= 68) {
      r = 240, g = 238, b = 230;  // white lower half
    }
    for (int u = 0; u < img->width(); ++u) {
      img->at(u, v, 0) = r;
      img->at(u, v, 1) = g;
      img->at(u, v, 2) = b;
    }
  }
  return img;
}

TriMesh SoupCan() {
  constexpr float r = 0.033f, h = 0.101f;
  // The side is its own band so that its uvs wrap the whole label once around.
  TriMesh side = MakeLathe({{r, 0.002f}, {r, h - 0.002f}}, kSegments);
  TriMesh ends = MakeLathe({{0, 0}, {r - 0.001f, 0}, {r, 0.002f}}, kSegments);
  ends.Append(MakeLathe({{r, h - 0.002f}, {r - 0.001f, h}, {0, h}}, kSegments));
  for (auto& uv : ends.uvs) {
    uv = Eigen::Vector2f(0.5f, 0.99f);  // the silver bottom rows
  }
  side.Append(ends);
  side.texture = CanLabel();
  return side;
}

TriMesh CoffeeCup() {
  TriMesh cup = MakeLathe({{0, 0},
                           {0.030f, 0},
                           {0.032f, 0.004f},
                           {0.041f, 0.095f},
                           {0.037f, 0.095f},
                           {0.029f, 0.008f},
                           {0, 0.008f}},
                          kSegments);
  TriMesh handle = TorusSegment({0.040f, 0, 0.050f}, 0.022f, 0.005f, static_cast<float>(-M_PI / 2),
                                static_cast<float>(M_PI / 2));
  cup.uvs.clear();
  cup.Append(handle);
  return cup;
}

TriMesh MilkCarton() {
  TriMesh m = StandingBox(0.07f, 0.07f, 0.195f);
  m.uvs.clear();
  m.Append(Gable(0.07f, 0.07f, 0.195f, 0.040f));
  TriMesh fin = StandingBox(0.004f, 0.07f, 0.012f, 0.233f);
  fin.uvs.clear();
  m.Append(fin);
  return m;
}

/** A red tumbler: a tapered glass with a thick base. */
TriMesh RedGlass() {
  return MakeLathe({{0, 0},
                    {0.034f, 0},
                    {0.036f, 0.002f},
                    {0.040f, 0.120f},
                    {0.037f, 0.120f},
                    {0.033f, 0.008f},
                    {0, 0.008f}},
                   kSegments);
}

/** A saucer: a foot ring, then a shallow rim rising outward. */
TriMesh Saucer() {
  return MakeLathe({{0, 0},
                    {0.045f, 0},
                    {0.047f, 0.004f},
                    {0.075f, 0.016f},
                    {0.075f, 0.018f},
                    {0.072f, 0.018f},
                    {0.045f, 0.008f},
                    {0, 0.008f}},
                   kSegments);
}

/** A wine glass: foot, thin stem, then the bowl's outer and inner walls. */
TriMesh WineGlass() {
  return MakeLathe({{0, 0},
                    {0.037f, 0},
                    {0.037f, 0.003f},
                    {0.010f, 0.006f},
                    {0.0045f, 0.012f},
                    {0.0045f, 0.090f},
                    {0.012f, 0.098f},
                    {0.025f, 0.105f},
                    {0.035f, 0.115f},
                    {0.041f, 0.130f},
                    {0.042f, 0.150f},
                    {0.040f, 0.170f},
                    {0.037f, 0.190f},
                    {0.034f, 0.205f},
                    {0.0325f, 0.205f},
                    {0.0355f, 0.190f},
                    {0.0385f, 0.170f},
                    {0.0405f, 0.150f},
                    {0.0395f, 0.130f},
                    {0.0335f, 0.116f},
                    {0.023f, 0.107f},
                    {0.010f, 0.101f},
                    {0, 0.100f}},
                   kSegments);
}

/** A coffee creamer bottle: a cylinder with a shoulder and a cap. */
TriMesh CoffeeCreamer() {
  return MakeLathe({{0, 0},
                    {0.034f, 0},
                    {0.035f, 0.002f},
                    {0.035f, 0.085f},
                    {0.030f, 0.095f},
                    {0.025f, 0.100f},
                    {0.027f, 0.100f},
                    {0.027f, 0.120f},
                    {0, 0.120f}},
                   kSegments);
}

/** A water bottle: a cylinder, shoulder, neck and cap. */
TriMesh WaterBottle() {
  return MakeLathe({{0, 0},
                    {0.031f, 0},
                    {0.0325f, 0.003f},
                    {0.0325f, 0.150f},
                    {0.028f, 0.170f},
                    {0.016f, 0.185f},
                    {0.014f, 0.190f},
                    {0.015f, 0.190f},
                    {0.015f, 0.210f},
                    {0, 0.210f}},
                   kSegments);
}

/** A wine bottle: a cylinder, shoulder, long neck and lip. */
TriMesh WineBottle() {
  return MakeLathe({{0, 0},
                    {0.036f, 0},
                    {0.037f, 0.003f},
                    {0.037f, 0.200f},
                    {0.030f, 0.225f},
                    {0.016f, 0.245f},
                    {0.0145f, 0.250f},
                    {0.0145f, 0.290f},
                    {0.0155f, 0.292f},
                    {0.0155f, 0.300f},
                    {0, 0.300f}},
                   kSegments);
}

using Maker = std::function<TriMesh()>;

const std::map<std::string, Maker>& Makers() {
  static const std::map<std::string, Maker> makers = {
      {"red_glass", RedGlass},
      {"coffee_cup", CoffeeCup},
      {"saucer", Saucer},
      {"white_bowl", [] { return Bowl(0.035f, 0.075f, 0.065f, 0.004f, 0.010f); }},
      {"wine_glass", WineGlass},
      {"soup_can", SoupCan},
      {"wood_bowl", [] { return Bowl(0.050f, 0.100f, 0.080f, 0.007f, 0.012f); }},
      {"coffee_creamer", CoffeeCreamer},
      {"cereal_box", [] { return StandingBox(0.07f, 0.19f, 0.28f); }},
      {"juice_box", [] { return StandingBox(0.04f, 0.063f, 0.105f); }},
      {"water_bottle", WaterBottle},
      {"wine_bottle", WineBottle},
      {"milk_carton", MilkCarton},
  };
  return makers;
}

}  // namespace

std::vector<std::string> BuiltinObjectNames() {
  // Paper 000's Fig. 4 first, in its order, then paper 002's rows.
  return {"red_glass",    "coffee_cup",  "saucer",         "white_bowl", "wine_glass",
          "soup_can",     "wood_bowl",   "coffee_creamer", "cereal_box", "juice_box",
          "water_bottle", "wine_bottle", "milk_carton"};
}

namespace {

[[noreturn]] void ThrowUnknown(const std::string& name) {
  std::string known;
  for (const auto& n : BuiltinObjectNames()) {
    known += (known.empty() ? "" : ", ") + n;
  }
  throw std::invalid_argument("unknown built-in object '" + name + "' (known: " + known + ")");
}

}  // namespace

TriMesh MakeBuiltinObject(const std::string& name) {
  const auto& makers = Makers();
  const auto it = makers.find(name);
  if (it == makers.end()) {
    ThrowUnknown(name);
  }
  TriMesh m = it->second();
  m.Validate("builtin:" + name);
  return m;
}

BuiltinLook BuiltinObjectLook(const std::string& name) {
  static const std::map<std::string, BuiltinLook> looks = {
      {"red_glass", {0.80f, 0.08f, 0.10f, 0.45f, true, 0.25}},
      {"coffee_cup", {0.95f, 0.95f, 0.93f, 1, false, 0.30}},
      {"saucer", {0.95f, 0.95f, 0.93f, 1, false, 0.20}},
      {"white_bowl", {0.97f, 0.97f, 0.97f, 1, false, 0.35}},
      {"wine_glass", {0.85f, 0.90f, 0.95f, 0.25f, true, 0.15}},
      {"soup_can", {0.78f, 0.10f, 0.10f, 1, false, 0.35}},
      {"wood_bowl", {0.55f, 0.35f, 0.18f, 1, false, 0.30}},
      {"coffee_creamer", {0.93f, 0.90f, 0.82f, 1, false, 0.45}},
      {"cereal_box", {0.92f, 0.62f, 0.12f, 1, false, 0.50}},
      {"juice_box", {0.25f, 0.62f, 0.20f, 1, false, 0.25}},
      {"water_bottle", {0.60f, 0.80f, 0.95f, 0.35f, true, 0.52}},
      {"wine_bottle", {0.10f, 0.30f, 0.15f, 1, false, 1.20}},
      {"milk_carton", {0.95f, 0.95f, 0.98f, 1, false, 1.05}},
  };
  const auto it = looks.find(name);
  if (it == looks.end()) {
    ThrowUnknown(name);
  }
  return it->second;
}

}  // namespace tandem::scene
