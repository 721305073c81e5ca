#include <cmath>
#include <cstdio>
#include <iostream>

#include "app/cli_args.h"
#include "app/commands.h"
#include "common/image_io.h"
#include "render/draw_list.h"
#include "render/render_thread.h"
#include "scene/kinematics.h"
#include "scene/robot_model.h"

namespace tandem::app {
namespace {

const char* JointTypeName(scene::JointType t) {
  switch (t) {
    case scene::JointType::kFixed:
      return "fixed";
    case scene::JointType::kRevolute:
      return "revolute";
    case scene::JointType::kContinuous:
      return "continuous";
    case scene::JointType::kPrismatic:
      return "prismatic";
    case scene::JointType::kFloating:
      return "floating";
    case scene::JointType::kPlanar:
      return "planar";
  }
  return "?";
}

void PrintModel(const scene::RobotModel& model, const std::vector<Eigen::Isometry3d>& X_WL) {
  std::printf("robot %s: %zu links, %zu joints, %d positions, %zu visual triangles\n",
              model.name().c_str(), model.links().size(), model.joints().size(),
              model.num_positions(), model.TotalVisualTriangles());
  std::printf("joints:\n");
  for (const auto& j : model.joints()) {
    std::printf("  %-32s %-10s %s -> %s", j.name.c_str(), JointTypeName(j.type),
                model.links()[j.parent_link].name.c_str(),
                model.links()[j.child_link].name.c_str());
    if (j.q_index >= 0) std::printf("  q[%d] in [%g, %g]", j.q_index, j.lower, j.upper);
    if (j.mimic_joint >= 0) std::printf("  mimics %s", model.joints()[j.mimic_joint].name.c_str());
    std::printf("\n");
  }
  std::printf("links (world position at the given joint values, m):\n");
  for (size_t i = 0; i < model.links().size(); ++i) {
    const auto& p = X_WL[i].translation();
    std::printf("  %-32s %2zu visuals  [% .4f % .4f % .4f]\n", model.links()[i].name.c_str(),
                model.links()[i].visuals.size(), p.x(), p.y(), p.z());
  }
  for (const auto& w : model.warnings()) std::printf("warning: %s\n", w.c_str());
}

// Frames the robot's visual geometry: an orbit camera at a distance that fits its bounds.
render::RenderRequest FramingView(const std::vector<render::DrawItem>& items, int w, int h) {
  Eigen::AlignedBox3d box;
  for (const auto& it : items) {
    const auto b = it.mesh->Bounds();
    for (int c = 0; c < 8; ++c)
      box.extend(it.X_WM *
                 b.corner(static_cast<Eigen::AlignedBox3f::CornerType>(c)).cast<double>());
  }
  if (box.isEmpty()) box.extend(Eigen::Vector3d::Zero());
  const double radius = std::max(0.1, 0.5 * box.diagonal().norm());
  const double fov = 45.0 * M_PI / 180;
  render::RenderRequest rr;
  rr.camera.intrinsics = CameraIntrinsics::FromHorizontalFov(w, h, fov);
  const double fit = radius / std::sin(0.5 * std::min(fov, rr.camera.intrinsics.fov_y_rad()));
  rr.camera.X_WC = OrbitPose(box.center(), 35 * M_PI / 180, 20 * M_PI / 180, 1.05 * fit);
  rr.camera.near_m = 0.01;
  rr.camera.far_m = 10 * fit;
  rr.want_depth = rr.want_labels = false;
  return rr;
}

}  // namespace

int RunRobot(const std::vector<std::string>& argv) {
  CliArgs args;
  args.Option("package-path", true)
      .Option("render")
      .Option("width")
      .Option("height")
      .Option("joint", true)
      .Option("package", true)
      .Flag("strict");
  args.Parse(argv);
  if (args.positional().size() != 1) throw UsageError("expected exactly one URDF file");
  scene::RobotLoadOptions options;
  for (const auto& dir : args.GetAll("package-path")) options.resolver.AddSearchPath(dir);
  for (const auto& spec : args.GetAll("package")) {
    const size_t eq = spec.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UsageError("--package expects NAME=DIR, got '" + spec + "'");
    options.resolver.MapPackage(spec.substr(0, eq), spec.substr(eq + 1));
  }
  options.strict_meshes = args.Has("strict");
  const auto model = scene::RobotModel::LoadUrdfFile(args.positional()[0], options);

  std::vector<double> q = model.DefaultPositions();
  for (const auto& spec : args.GetAll("joint")) {
    const size_t eq = spec.find('=');
    if (eq == std::string::npos) throw UsageError("--joint expects NAME=VALUE, got '" + spec + "'");
    char* end = nullptr;
    const double v = std::strtod(spec.c_str() + eq + 1, &end);
    if (*end != '\0') throw UsageError("--joint " + spec + ": value is not a number");
    scene::SetJointPosition(model, spec.substr(0, eq), v, q);
  }
  const auto X_WL = scene::ForwardKinematics(model, q);
  PrintModel(model, X_WL);

  if (const auto png = args.Get("render")) {
    std::vector<render::DrawItem> items;
    render::AppendRobotDrawItems(model, X_WL, 1, items);
    const auto rr = FramingView(items, args.GetInt("width", 800, 64, 4096),
                                args.GetInt("height", 600, 48, 4096));
    render::RenderThread rt;
    render::RenderOutput out;
    rt.Submit([&](render::Renderer& r) { r.Render(items, rr, out); }).get();
    WriteFileBytes(*png, EncodePng(out.color, 6));
    std::printf("rendered %zu visuals to %s (%dx%d) with %s\n", items.size(), png->c_str(),
                out.color.width(), out.color.height(), rt.device_description().c_str());
  }
  return kExitOk;
}

}  // namespace tandem::app
