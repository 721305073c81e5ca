// `tandem facets`: facets, their COG, axes and actions (paper 001, section 4) of one frame.
#include "app/facets_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/cli_args.h"
#include "app/commands.h"
#include "app/label_overlay.h"
#include "app/segment_inputs.h"
#include "app/wire_facets.h"
#include "common/image_io.h"
#include "common/stopwatch.h"
#include "perception/facets.h"

namespace tandem::app {

const char* const kFacetsUsage =
    "tandem facets (--cloud PCD | --color IMG --depth PNG --intrinsics JSON | --snapshot DIR)\n"
    "              --out DIR [--depth-jump-m X (0.02)] [--min-facet-px N (200)]\n"
    "              [--normals pca|pcl (pca)]\n"
    "Facet detection of paper 001 (section 4) on an organized RGB-D frame: depth\n"
    "discontinuities, surface normals, their overlay, mean shift, regions. Writes to DIR\n"
    "depth_edges.png, normals.png, overlay.png, mean_shift.png, facets_color.png,\n"
    "facets.png (16-bit labels, 0 = no facet, k = facet k) and facets.json (per facet id,\n"
    "pixel count, COG, axes, extents, actions). Prints a one-line summary. Exit 0 on\n"
    "success, 1 for an unreadable or unorganized input, 2 for bad options.";

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// A distinct, reproducible color per facet id (golden-ratio hue steps).
void FacetColor(int id, uint8_t rgb[3]) {
  const double h = std::fmod(id * 0.618033988749895, 1.0) * 6.0;
  const int sector = static_cast<int>(h);
  const double f = h - sector, s = 0.75, v = 1.0;
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  const double table[6][3] = {{v, t, p}, {q, v, p}, {p, v, t}, {p, q, v}, {t, p, v}, {v, p, q}};
  for (int c = 0; c < 3; ++c) rgb[c] = static_cast<uint8_t>(255 * table[sector % 6][c]);
}

// Each facet tinted in its color over the gray image (support facets fainter), a white dot
// with a dark ring at each projected COG.
ImageRgb8 FacetsOverGray(const ImageRgb8& color, const perception::FacetImages& images,
                         const perception::FacetSet& set, const CameraIntrinsics& k,
                         const Eigen::Isometry3d& X_WC) {
  ImageRgb8 out = TintLabelsOverGray(color, images.labels, [&](int id) {
    LabelTint t;
    FacetColor(id, t.rgb);
    t.alpha = set.facets[static_cast<size_t>(id - 1)].is_support ? 0.25 : 0.6;
    return t;
  });
  for (const perception::Facet& f : set.facets) {
    if (f.is_support || f.points_W.empty()) continue;
    const Eigen::Vector3d p_C = X_WC.inverse() * f.cog_W;
    if (p_C.z() <= 0) continue;
    const Eigen::Vector2d px = k.Project(p_C);
    for (int dv = -3; dv <= 3; ++dv) {
      for (int du = -3; du <= 3; ++du) {
        const int u = static_cast<int>(std::lround(px.x())) + du;
        const int v = static_cast<int>(std::lround(px.y())) + dv;
        const int r2 = du * du + dv * dv;
        if (!out.Contains(u, v) || r2 > 9) continue;
        const uint8_t value = r2 <= 4 ? 255 : 0;
        for (int c = 0; c < 3; ++c) out.at(u, v, c) = value;
      }
    }
  }
  return out;
}

perception::FacetParams ParamsFromArgs(const CliArgs& args) {
  perception::FacetParams p;
  p.depth_jump_m = args.GetDouble("depth-jump-m", p.depth_jump_m, 1e-4, 10.0);
  p.min_facet_px = args.GetInt("min-facet-px", p.min_facet_px, 1, 1 << 24);
  const std::string normals = args.GetOr("normals", "pca");
  if (normals == "pca")
    p.normal_method = perception::NormalMethod::kPcaWindow;
  else if (normals == "pcl")
    p.normal_method = perception::NormalMethod::kPclIntegralImage;
  else
    throw UsageError("--normals: '" + normals + "' is not pca or pcl");
  return p;
}

}  // namespace

int RunFacetsCommand(const std::vector<std::string>& argv) {
  const auto t0 = Clock::now();
  CliArgs args;
  args.Option("snapshot").Option("color").Option("depth").Option("intrinsics").Option("cloud");
  args.Option("out").Option("depth-jump-m").Option("min-facet-px").Option("normals");
  args.Parse(argv);
  if (!args.positional().empty())
    throw UsageError("unexpected argument '" + args.positional()[0] + "'");
  if (!args.Has("out")) throw UsageError("--out DIR is required");
  if (!args.Has("cloud") && !args.Has("depth") && !args.Has("snapshot"))
    throw UsageError(
        "facets need depth: give --cloud PCD, --color --depth --intrinsics or "
        "--snapshot DIR");
  const perception::FacetParams params = ParamsFromArgs(args);
  const Snapshot frame = LoadSegmentInputs(args, /*rect_required=*/false).frame;
  if (frame.depth_m.empty())
    throw std::runtime_error("the frame has no valid depth reading: nothing to find facets in");

  perception::FacetImages images;
  perception::FacetSet set =
      perception::DetectFacets(frame.depth_m, frame.intrinsics, frame.X_WC, params, images);
  perception::AssessActions(set.facets, {});

  const fs::path out = *args.Get("out");
  fs::create_directories(out);
  WriteFileBytes(out / "depth_edges.png", EncodePng(images.depth_edges));
  WriteFileBytes(out / "normals.png", EncodePng(images.normals_rgb));
  WriteFileBytes(out / "overlay.png", EncodePng(images.overlay));
  WriteFileBytes(out / "mean_shift.png", EncodePng(images.mean_shift));
  WriteFileBytes(out / "facets_color.png",
                 EncodePng(FacetsOverGray(frame.color, images, set, frame.intrinsics, frame.X_WC)));
  WriteFileBytes(out / "facets.png", EncodePng16(images.labels));
  WriteFileText(out / "facets.json", FacetSetJson(set).dump(2) + "\n");

  int support = 0, graspable = 0;
  for (const perception::Facet& f : set.facets) {
    support += f.is_support;
    graspable += std::any_of(f.actions.begin(), f.actions.end(),
                             [](const auto& a) { return a.kind == "grasp" && a.feasible; });
  }
  const double total_ms = MsSince(t0);
  std::printf(
      "%zu facets (%d support, %d graspable) in %dx%d, detection %.1f ms, total %.1f ms"
      " -> %s\n",
      set.facets.size(), support, graspable, frame.intrinsics.width, frame.intrinsics.height,
      set.timings.total_ms(), total_ms, out.c_str());
  return kExitOk;
}

}  // namespace tandem::app
