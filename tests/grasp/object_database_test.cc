// The object database: one point model and grasp list per distinct mesh, the point models'
// symmetry, unique names, and the index pairing of models() and point_models() that a fit's
// model_index relies on.
#include "grasp/object_database.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace tandem::grasp {
namespace {

namespace fs = std::filesystem;
using perception::ModelSymmetry;

const std::vector<std::string> kHousehold = {"red_glass",  "coffee_cup",    "saucer",
                                             "white_bowl", "wine_glass",    "soup_can",
                                             "wood_bowl",  "coffee_creamer"};

const ObjectDatabase& Database() {
  static const ObjectDatabase db = [] {
    ObjectDatabaseParams p;
    p.grasp_cache_dir = fs::temp_directory_path() / "tandem_object_database_test_grasps";
    return ObjectDatabase::FromEntries(kHousehold, p);
  }();
  return db;
}

TEST(ObjectDatabase, SymmetryAndGrasps) {
  const ObjectDatabase& db = Database();
  ASSERT_EQ(db.size(), kHousehold.size());
  ASSERT_EQ(db.point_models().size(), db.size());
  for (size_t i = 0; i < db.size(); ++i) {
    const ObjectModel& m = db.models()[i];
    const perception::PointModel& pm = db.point_models()[i];
    EXPECT_EQ(pm.name, m.name);
    EXPECT_NO_THROW(pm.Validate()) << m.name;
    EXPECT_FALSE(pm.points_O.empty()) << m.name;
    EXPECT_EQ(pm.points_O.size(), pm.normals_O.size()) << m.name;
    EXPECT_DOUBLE_EQ(pm.point_spacing_m, db.params().model.point_spacing_m);
    EXPECT_FALSE(m.grasps.empty()) << m.name;
    EXPECT_NEAR(pm.base_z_m, 0.0, 1e-6) << m.name;
    // Only the cup (its handle) is not a surface of revolution.
    EXPECT_EQ(pm.symmetry,
              m.name == "coffee_cup" ? ModelSymmetry::kNone : ModelSymmetry::kRotationalZ)
        << m.name;
  }
  const ObjectDatabase boxes = ObjectDatabase::FromEntries({"builtin:cereal_box"});
  EXPECT_EQ(boxes.point_models()[0].symmetry, ModelSymmetry::kNone);
  EXPECT_EQ(boxes.models()[0].name, "cereal_box");
  EXPECT_THROW(ObjectDatabase::FromEntries({"no_such_object"}), std::invalid_argument);
  // A second entry of one mesh gets its own name.
  EXPECT_NE(
      ObjectDatabase::FromEntries({"soup_can", "soup_can"}, Database().params()).Find("soup_can_2"),
      nullptr);
}

}  // namespace
}  // namespace tandem::grasp
