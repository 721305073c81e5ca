// Paper 002's FSO / FTO / RO scenes (Fig. 10) for the Doro robot.
#include "experiment/doro_scenes.h"

#include <algorithm>
#include <array>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>

#include "scene/object_generator.h"

namespace tandem::experiment {
namespace {

struct Color {
  const char* name;
  Eigen::Vector4f rgba;
};

// The paper covered its objects in six colors.
const std::array<Color, 6> kColors = {{{"red", {0.85f, 0.12f, 0.10f, 1}},
                                       {"green", {0.15f, 0.65f, 0.20f, 1}},
                                       {"blue", {0.12f, 0.25f, 0.85f, 1}},
                                       {"yellow", {0.95f, 0.85f, 0.12f, 1}},
                                       {"orange", {0.95f, 0.50f, 0.08f, 1}},
                                       {"purple", {0.55f, 0.20f, 0.75f, 1}}}};

// Heights of the short and tall objects, m: the builtin juice box (0.105 m) and water bottle
// (0.21 m), scaled in z.
constexpr double kShortM = 0.115, kTallM = 0.22;
constexpr double kBoxM = 0.105, kBottleM = 0.21;

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// One object standing on the table at (x, y) of the table frame.
scene::SceneObject Object(const scene::Table& table, const std::string& row, const Color& color,
                          bool box, double height_m, double x, double y) {
  scene::SceneObject o;
  const std::string builtin = box ? "juice_box" : "water_bottle";
  o.name = row + "_" + color.name + (box ? "_box" : "_bottle");
  o.mesh_uri = "builtin:" + builtin;
  o.scale = box ? Eigen::Vector3d(1.2, 1.0, height_m / kBoxM)
                : Eigen::Vector3d(1.0, 1.0, height_m / kBottleM);
  scene::TriMesh mesh = scene::MakeBuiltinObject(builtin);
  mesh.Transform(Eigen::Isometry3f::Identity(), o.scale.cast<float>());
  const double bottom = mesh.Bounds().min().z();
  o.mesh = std::make_shared<const scene::TriMesh>(std::move(mesh));
  o.X_WO = table.X_WT * Eigen::Translation3d(x, y, -bottom);
  o.mass_kg = box ? 0.25 : 0.3;
  o.rgba = color.rgba;
  o.material = scene::Material::kOpaque;
  return o;
}

}  // namespace

const char* ConfigurationName(RowConfiguration c) {
  switch (c) {
    case RowConfiguration::kFso:
      return "FSO";
    case RowConfiguration::kFto:
      return "FTO";
    case RowConfiguration::kRo:
      return "RO";
  }
  return "?";
}

scene::Scene MakeDoroScene(const DoroSceneSpec& spec) {
  if (!(spec.table_height_m >= 0.5 && spec.table_height_m <= 1.2)) {
    std::ostringstream os;
    os << "DoroSceneSpec.table_height_m = " << spec.table_height_m << ": must be in [0.5, 1.2] m";
    throw std::invalid_argument(os.str());
  }
  scene::Scene sc =
      scene::LoadSceneFile(scene::DefaultScenePath().parent_path() / "doro_rows.json");
  sc.name = std::string("doro_") + ConfigurationName(spec.configuration);
  sc.table.X_WT.translation().z() += spec.table_height_m - sc.table.height_m;
  sc.table.height_m = spec.table_height_m;
  sc.objects.clear();
  std::mt19937_64 rng(spec.seed);
  std::array<int, 6> order = {0, 1, 2, 3, 4, 5};
  std::shuffle(order.begin(), order.end(), rng);
  for (int row = 0; row < 2; ++row) {
    const bool front = row == 0;
    for (int col = 0; col < 3; ++col) {
      const bool box = (rng() & 1) != 0;
      double h = kShortM;
      switch (spec.configuration) {
        case RowConfiguration::kFso:
          h = front ? kShortM : kTallM;
          break;
        case RowConfiguration::kFto:
          h = front ? kTallM : kShortM;
          break;
        case RowConfiguration::kRo:
          h = Uniform(rng, kShortM, kTallM);
          break;
      }
      // Back objects stand in line behind the front ones (the paper's third strategy finds the
      // target on the front object's line of sight).
      const double y = spec.column_spacing_m * (1 - col) + Uniform(rng, -0.02, 0.02);
      const double x = (front ? spec.front_x_m : spec.back_x_m) + Uniform(rng, -0.015, 0.015);
      sc.objects.push_back(Object(sc.table, front ? "front" : "back",
                                  kColors[static_cast<size_t>(order[3 * row + col])], box, h, x,
                                  y));
    }
  }
  for (size_t i = 0; i < sc.objects.size(); ++i) sc.objects[i].label = static_cast<uint16_t>(i + 1);
  sc.table.label = static_cast<uint16_t>(sc.objects.size() + 1);
  return sc;
}

}  // namespace tandem::experiment
