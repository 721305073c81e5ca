// Natural objects (rocks, bricks, wood): closed outward meshes at real scale with mass from
// density, deterministic per seed; their URI; the scene file's pile, bin and table surface.
#include "scene/natural_objects.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>

#include "mesh_checks.h"
#include "scene/world.h"

namespace tandem::scene {
namespace {

constexpr NaturalKind kKinds[] = {NaturalKind::kRock, NaturalKind::kBrick, NaturalKind::kWood};

TEST(NaturalObjectsTest, EveryKindIsClosedOutwardAndRealisticallySized) {
  for (const NaturalKind kind : kKinds) {
    const SizeRange range = NaturalSizeRange(kind);
    for (uint32_t seed = 0; seed < 25; ++seed) {
      SCOPED_TRACE(std::string(NaturalKindName(kind)) + " seed " + std::to_string(seed));
      const NaturalObject o = MakeNaturalObject({kind, seed, std::nullopt});
      const TriMesh& m = o.mesh;
      EXPECT_NO_THROW(m.Validate("natural"));
      EXPECT_TRUE(testing::IsClosed(m));
      EXPECT_GT(testing::NormalAgreement(m), 0.99);
      EXPECT_LE(m.triangle_count(), 6000u);
      const Eigen::AlignedBox3f b = m.Bounds();
      Eigen::Vector3f sides = b.sizes();
      std::sort(sides.data(), sides.data() + 3);
      EXPECT_GE(sides[2], range.lo_m - 1e-6);
      EXPECT_LE(sides[2], range.hi_m + 1e-6);
      // The 9 cm parallel gripper closes across the second-longest side (wood across its width).
      EXPECT_LT(sides[1], kind == NaturalKind::kWood ? 0.06f : 0.08f) << b.sizes().transpose();
      EXPECT_GT(sides[0], 0.01f);
      // Frame at the center of the base, like the built-in objects.
      EXPECT_NEAR(b.min().z(), 0.0f, 1e-6f);
      EXPECT_LT(b.center().head<2>().norm(), 1e-5f);
      // Mass = density x enclosed volume; and the body fills a good part of its box
      // (convex-ish lumps and fragments, not slivers).
      const double volume = testing::SignedVolume(m);
      EXPECT_NEAR(o.volume_m3, volume, 1e-12);
      EXPECT_NEAR(o.mass_kg, volume * NaturalDensity(kind), 1e-9);
      EXPECT_GT(volume / (b.sizes().prod()), 0.35);
      EXPECT_EQ(o.name, std::string(NaturalKindName(kind)) + "_" + std::to_string(seed));
      EXPECT_EQ(o.rgba[3], 1.0f);
    }
  }
  EXPECT_DOUBLE_EQ(NaturalDensity(NaturalKind::kRock), 2600);
  EXPECT_DOUBLE_EQ(NaturalDensity(NaturalKind::kBrick), 1900);
  EXPECT_DOUBLE_EQ(NaturalDensity(NaturalKind::kWood), 550);
}

TEST(NaturalObjectsTest, MassesAreThoseOfRealDebris) {
  // A 6 cm rock: a few hundred grams at 2600 kg/m^3 (a 6 x 4.5 x 3.3 cm ellipsoid is 120 g,
  // its box 230 g); a 20 cm wood piece 50-300 g.
  const NaturalObject rock = MakeNaturalObject({NaturalKind::kRock, 4, 0.06});
  EXPECT_GT(rock.mass_kg, 0.03);
  EXPECT_LT(rock.mass_kg, 0.3);
  const NaturalObject wood = MakeNaturalObject({NaturalKind::kWood, 4, 0.20});
  EXPECT_GT(wood.mass_kg, 0.03);
  EXPECT_LT(wood.mass_kg, 0.3);
}

TEST(NaturalObjectsTest, SameSeedSameMeshOtherSeedOtherMesh) {
  for (const NaturalKind kind : kKinds) {
    const NaturalObject a = MakeNaturalObject({kind, 11, std::nullopt});
    const NaturalObject b = MakeNaturalObject({kind, 11, std::nullopt});
    ASSERT_EQ(a.mesh.positions.size(), b.mesh.positions.size());
    EXPECT_EQ(a.mesh.indices, b.mesh.indices);
    for (size_t i = 0; i < a.mesh.positions.size(); ++i) {
      ASSERT_EQ(a.mesh.positions[i], b.mesh.positions[i]);
    }
    EXPECT_EQ(a.rgba, b.rgba);
    const NaturalObject c = MakeNaturalObject({kind, 12, std::nullopt});
    EXPECT_GT((a.mesh.Bounds().sizes() - c.mesh.Bounds().sizes()).cwiseAbs().maxCoeff(), 1e-3f)
        << NaturalKindName(kind);
    EXPECT_NE(a.mass_kg, c.mass_kg);
  }
}

TEST(NaturalObjectsTest, ExplicitSizeIsTheLongestSide) {
  for (const NaturalKind kind : kKinds) {
    for (const double size : {0.03, 0.05, 0.12}) {
      const NaturalObject o = MakeNaturalObject({kind, 2, size});
      EXPECT_NEAR(o.mesh.Bounds().sizes().maxCoeff(), size, 1e-6);
      EXPECT_TRUE(testing::IsClosed(o.mesh));
    }
  }
  EXPECT_THROW(MakeNaturalObject({NaturalKind::kRock, 2, 0.5}), std::invalid_argument);
  EXPECT_THROW(MakeNaturalObject({NaturalKind::kRock, 2, 0.0}), std::invalid_argument);
}

TEST(NaturalObjectsTest, UriParsesAndReportsWhatIsWrong) {
  const NaturalObjectSpec s = ParseNaturalUri("natural:rock?seed=3&size_m=0.06");
  EXPECT_EQ(s.kind, NaturalKind::kRock);
  EXPECT_EQ(s.seed, 3u);
  ASSERT_TRUE(s.size_m.has_value());
  EXPECT_DOUBLE_EQ(*s.size_m, 0.06);
  const NaturalObjectSpec t = ParseNaturalUri("natural:wood?size_m=0.15&seed=4294967295");
  EXPECT_EQ(t.kind, NaturalKind::kWood);
  EXPECT_EQ(t.seed, 4294967295u);
  EXPECT_FALSE(ParseNaturalUri("natural:brick?seed=0").size_m.has_value());
  for (const NaturalObjectSpec& spec :
       {s, t, NaturalObjectSpec{NaturalKind::kBrick, 9, std::nullopt},
        NaturalObjectSpec{NaturalKind::kRock, 1, 0.1 / 3}}) {
    const NaturalObjectSpec back = ParseNaturalUri(NaturalUri(spec));
    EXPECT_EQ(back.kind, spec.kind);
    EXPECT_EQ(back.seed, spec.seed);
    EXPECT_EQ(back.size_m, spec.size_m);
  }
  EXPECT_TRUE(IsNaturalUri("natural:rock?seed=1"));
  EXPECT_FALSE(IsNaturalUri("builtin:saucer"));
  const std::pair<const char*, const char*> bad[] = {
      {"natural:pebble?seed=1", "unknown kind 'pebble'"},
      {"natural:rock", "needs seed"},
      {"natural:rock?size_m=0.05", "needs seed"},
      {"natural:rock?seed=x", "seed 'x'"},
      {"natural:rock?seed=-1", "seed '-1'"},
      {"natural:rock?seed=4294967296", "seed '4294967296'"},
      {"natural:rock?seed=1.5", "seed '1.5'"},
      {"natural:rock?seed=1&size_m=0.9", "outside"},
      {"natural:rock?seed=1&size_m=abc", "size_m 'abc'"},
      {"natural:rock?seed=1&seed=2", "seed given twice"},
      {"natural:rock?seed=1&color=red", "unknown parameter 'color'"},
      {"natural:rock?seed", "has no '=<value>'"},
      {"builtin:rock", "does not start"},
  };
  for (const auto& [uri, message] : bad) {
    try {
      ParseNaturalUri(uri);
      ADD_FAILURE() << uri << " parsed";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(uri), std::string::npos) << e.what();
    }
  }
}

// --- scene files: natural objects, pile, bin, table surface ---

constexpr const char* kRubble = R"({
  "table": {"size_m": [0.8, 1.0], "pose": {"xy": [0.65, 0]}, "surface": "gravel",
            "surface_seed": 4},
  "objects": [
    {"mesh": "natural:rock?seed=3&size_m=0.06", "on_table": {"xy": [0.2, 0.3]}},
    {"mesh": "natural:brick?seed=2", "on_table": {"xy": [0.2, -0.3]}, "mass_kg": 0.5}
  ],
  "pile": {"count": 8, "seed": 7, "kinds": ["rock", "brick", "wood"], "xy": [-0.05, 0],
           "radius_m": 0.12},
  "bin": {"xyz": [0.45, -0.65, 0], "yaw_deg": 30, "size_m": [0.3, 0.25, 0.2], "wall_m": 0.01,
          "rgba": [0.2, 0.3, 0.6, 1]}
})";

/** The scene with `patch` applied to the JSON (a key replaced at the top level or one below). */
std::string Patched(const std::string& top, const std::string& key, const std::string& value) {
  nlohmann::json doc = nlohmann::json::parse(kRubble);
  if (key.empty()) {
    doc[top] = nlohmann::json::parse(value);
  } else {
    doc[top][key] = nlohmann::json::parse(value);
  }
  return doc.dump();
}

std::string ParseError(const std::string& text) {
  try {
    ParseScene(text, ".", nullptr, "t");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(parsed)";
}

TEST(NaturalSceneTest, NaturalObjectsAndTheirDefaults) {
  const Scene s = ParseScene(kRubble, ".", nullptr, "rubble");
  ASSERT_EQ(s.objects.size(), 10u);
  const SceneObject& rock = s.objects[0];
  EXPECT_EQ(rock.name, "rock_3");
  const NaturalObject expected = MakeNaturalObject({NaturalKind::kRock, 3, 0.06});
  EXPECT_NEAR(rock.mass_kg, expected.mass_kg, 1e-12);
  EXPECT_EQ(rock.rgba, expected.rgba);
  EXPECT_EQ(rock.material, Material::kOpaque);
  EXPECT_NEAR(rock.X_WO.translation().z(), s.table.height_m, 1e-9);  // stands on the top
  EXPECT_EQ(s.objects[1].name, "brick_2");
  EXPECT_DOUBLE_EQ(s.objects[1].mass_kg, 0.5);  // the file's mass wins
  EXPECT_EQ(s.table.surface, "gravel");
  EXPECT_EQ(s.table.surface_seed, 4u);
}

TEST(NaturalSceneTest, PileSpawnsAboveTheTableApartAndDeterministic) {
  const Scene a = ParseScene(kRubble, ".", nullptr, "a");
  ASSERT_TRUE(a.pile.has_value());
  EXPECT_EQ(a.pile->first_object, 2u);
  EXPECT_EQ(a.pile->count, 8);
  std::set<std::string> names, kinds;
  struct Sphere {
    Eigen::Vector3d c;
    double r;
  };
  std::vector<Sphere> spheres;
  const Eigen::Vector3d center_W = a.table.X_WT * Eigen::Vector3d(-0.05, 0, 0);
  for (size_t i = 2; i < a.objects.size(); ++i) {
    const SceneObject& o = a.objects[i];
    SCOPED_TRACE(o.name);
    EXPECT_TRUE(IsNaturalUri(o.mesh_uri));
    EXPECT_EQ(o.label, i + 1);
    names.insert(o.name);
    kinds.insert(o.name.substr(0, o.name.find('_')));
    // Every vertex above the table top, and the bounding sphere inside the drop disc.
    double min_z = 1e9, r = 0;
    const Eigen::Vector3d c_O = o.mesh->Bounds().center().cast<double>();
    for (const Eigen::Vector3f& p : o.mesh->positions) {
      min_z = std::min(min_z, (o.X_WO * p.cast<double>()).z());
      r = std::max(r, (p.cast<double>() - c_O).norm());
    }
    EXPECT_GT(min_z, a.table.height_m + 0.005);
    const Eigen::Vector3d c = o.X_WO * c_O;
    EXPECT_LE((c - center_W).head<2>().norm(), 0.12 + 1e-9);
    EXPECT_LT(c.z(), a.table.height_m + 0.5);  // dropped from a modest height
    spheres.push_back({c, r});
    // Not lying flat in its own frame: the orientation is random.
    EXPECT_LT(o.X_WO.linear().col(2).z(), 0.9999);
  }
  EXPECT_EQ(names.size(), 8u);
  EXPECT_EQ(kinds.size(), 3u);
  for (size_t i = 0; i < spheres.size(); ++i) {
    for (size_t j = i + 1; j < spheres.size(); ++j) {
      EXPECT_GE((spheres[i].c - spheres[j].c).norm(), spheres[i].r + spheres[j].r) << i << j;
    }
  }
  EXPECT_EQ(a.table.label, 11);
  const Scene b = ParseScene(kRubble, ".", nullptr, "b");
  for (size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].name, b.objects[i].name);
    EXPECT_TRUE(a.objects[i].X_WO.isApprox(b.objects[i].X_WO, 0));
  }
  const Scene c = ParseScene(Patched("pile", "seed", "8"), ".", nullptr, "c");
  EXPECT_NE(a.objects[2].name, c.objects[2].name);
  EXPECT_FALSE(a.objects[5].X_WO.isApprox(c.objects[5].X_WO, 1e-3));
}

TEST(NaturalSceneTest, BinContainsItsInsideOnly) {
  const Scene s = ParseScene(kRubble, ".", nullptr, "s");
  ASSERT_TRUE(s.bin.has_value());
  const Bin& bin = *s.bin;
  EXPECT_NEAR(bin.yaw_rad, M_PI / 6, 1e-12);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(bin.yaw_rad, Eigen::Vector3d::UnitZ()).matrix();
  auto at = [&](double x, double y, double z) -> Eigen::Vector3d {
    return bin.p_W + R * Eigen::Vector3d(x, y, z);
  };
  EXPECT_TRUE(bin.Contains(at(0, 0, 0.05)));
  EXPECT_TRUE(bin.Contains(at(0.13, 0.11, 0.19)));  // inner corner (0.14, 0.115)
  EXPECT_FALSE(bin.Contains(at(0.145, 0, 0.05)));   // in the +x wall
  EXPECT_FALSE(bin.Contains(at(0, 0.12, 0.05)));    // in the +y wall
  EXPECT_FALSE(bin.Contains(at(0, 0, 0.21)));       // above the rim
  EXPECT_FALSE(bin.Contains(at(0, 0, -0.01)));      // under the floor
  // Unrotated, (0.13, 0.11) in the bin frame would be outside in world x (yaw matters).
  EXPECT_FALSE(bin.Contains(bin.p_W + Eigen::Vector3d(0.0, 0.14, 0.05)));
}

TEST(NaturalSceneTest, WritesBinAndSurfaceBackAndReadsTheSameScene) {
  const Scene a = ParseScene(kRubble, ".", nullptr, "a");
  const std::string json = SceneToJson(a);
  const Scene b = ParseScene(json, ".", nullptr, "b");
  EXPECT_EQ(SceneToJson(b), json);
  EXPECT_FALSE(b.pile.has_value());  // the pile's objects are written as objects
  ASSERT_EQ(b.objects.size(), a.objects.size());
  for (size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].name, b.objects[i].name);
    EXPECT_EQ(a.objects[i].mesh_uri, b.objects[i].mesh_uri);
    EXPECT_TRUE(a.objects[i].X_WO.isApprox(b.objects[i].X_WO, 1e-9));
    EXPECT_NEAR(a.objects[i].mass_kg, b.objects[i].mass_kg, 1e-12);
  }
  ASSERT_TRUE(b.bin.has_value());
  EXPECT_TRUE(b.bin->p_W.isApprox(a.bin->p_W));
  EXPECT_NEAR(b.bin->yaw_rad, a.bin->yaw_rad, 1e-9);
  EXPECT_TRUE(b.bin->size_m.isApprox(a.bin->size_m));
  EXPECT_EQ(b.bin->rgba, a.bin->rgba);
  EXPECT_EQ(b.table.surface, "gravel");
  EXPECT_EQ(b.table.surface_seed, 4u);
}

TEST(NaturalSceneTest, BadFieldsAreNamed) {
  const std::pair<std::string, std::string> bad[] = {
      {Patched("table", "surface", R"("sand")"), "table.surface: unknown surface 'sand'"},
      {Patched("table", "surface_seed", "-2"), "table.surface_seed"},
      {Patched("table", "surface_seed", "1.5"), "table.surface_seed: must be an integer"},
      {Patched("pile", "kinds", R"(["rock", "glass"])"), "pile.kinds[1]: unknown kind 'glass'"},
      {Patched("pile", "kinds", "[]"), "pile.kinds: is empty"},
      {Patched("pile", "count", "0"), "pile.count"},
      {Patched("pile", "count", "2.5"), "pile.count: must be an integer"},
      {Patched("pile", "radius_m", "0.5"), "pile.radius_m: the drop region"},
      {Patched("pile", "xy", "[0.35, 0]"), "pile.xy: the drop region"},
      {Patched("pile", "colour", "1"), "pile"},
      {Patched("bin", "wall_m", "0.2"), "bin.wall_m"},
      {Patched("bin", "size_m", "[0.3, 0.3]"), "bin.size_m"},
      {Patched("bin", "size_m", "[0.3, 0.3, 5]"), "bin.size_m: sides must be in"},
      {Patched("bin", "", R"({"size_m": [0.3, 0.3, 0.2]})"), "bin"},
      {Patched("objects", "", R"([{"mesh": "natural:rock?seed=q", "on_table": {"xy": [0, 0]}}])"),
       "objects[0].mesh: natural object URI 'natural:rock?seed=q': seed 'q'"},
  };
  for (const auto& [text, message] : bad) {
    const std::string error = ParseError(text);
    EXPECT_NE(error.find(message), std::string::npos) << error;
  }
}

}  // namespace
}  // namespace tandem::scene
