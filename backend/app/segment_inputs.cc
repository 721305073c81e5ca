#include "app/segment_inputs.h"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "app/selection_wire.h"
#include "common/image_io.h"
#include "sensor/recorded_source.h"
#include "sensor/snapshot_io.h"

namespace tandem::app {
namespace {

using nlohmann::json;
using perception::SegmentationMode;

// The frame from --snapshot, --cloud [--color], --color --depth --intrinsics, or --color.
Snapshot LoadFrame(const CliArgs& args) {
  const auto color_path = args.Get("color");
  Snapshot s;
  if (args.Has("snapshot")) {
    if (args.Has("cloud") || args.Has("depth") || args.Has("intrinsics") || color_path)
      throw UsageError("--snapshot DIR replaces --color, --depth, --intrinsics and --cloud");
    s = sensor::ReadSnapshotFiles(*args.Get("snapshot"));
  } else if (args.Has("cloud")) {
    if (args.Has("depth") || args.Has("intrinsics"))
      throw UsageError("--cloud replaces --depth and --intrinsics; give one or the other");
    s = sensor::LoadOrganizedPcd(*args.Get("cloud"));
    if (color_path) s.color = ReadColorImage(*color_path);
  } else if (args.Has("depth")) {
    if (!color_path || !args.Has("intrinsics"))
      throw UsageError("--depth needs --color and --intrinsics JSON");
    s = sensor::LoadRgbdFrame(*color_path, *args.Get("depth"), *args.Get("intrinsics"));
  } else {
    if (!color_path) throw UsageError("--color IMG (or --cloud PCD, --snapshot DIR) is required");
    if (args.Has("intrinsics")) throw UsageError("--intrinsics needs --depth");
    s.color = ReadColorImage(*color_path);
  }
  const auto& color = s.color;
  const auto& depth = s.depth_m;
  if (!depth.empty() && (depth.width() != color.width() || depth.height() != color.height())) {
    throw UsageError("--color: the image is " + std::to_string(color.width()) + "x" +
                     std::to_string(color.height()) + " but the depth is " +
                     std::to_string(depth.width()) + "x" + std::to_string(depth.height()));
  }
  return s;
}

perception::PixelRect ParseRectArg(const std::string& text, int width, int height) {
  perception::PixelRect r;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d,%d,%d,%d%c", &r.x, &r.y, &r.width, &r.height, &tail) != 4)
    throw UsageError("--rect: '" + text + "' is not x,y,width,height in pixels");
  try {
    ValidateRect(r, width, height);
  } catch (const ServiceError& e) {
    throw UsageError(std::string("--") + e.what());
  }
  return r;
}

std::vector<perception::Stroke> LoadStrokes(const std::string& path, int width, int height) {
  const std::vector<uint8_t> bytes = ReadFileBytes(path);
  json value;
  try {
    value = json::parse(bytes.begin(), bytes.end());
  } catch (const json::parse_error& e) {
    throw std::runtime_error(path + ": not JSON: " + e.what());
  }
  try {
    auto strokes = ParseStrokes(value, "strokes", SelectionLimits{});
    for (size_t i = 0; i < strokes.size(); ++i)
      ValidateStroke(strokes[i], "strokes[" + std::to_string(i) + "].", width, height);
    return strokes;
  } catch (const ServiceError& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

bool AnyDepth(const DepthImage& depth) {
  for (float d : depth.vector()) {
    if (d > 0) return true;
  }
  return false;
}

}  // namespace

void AddSegmentOptions(CliArgs& args) {
  args.Option("snapshot").Option("color").Option("depth").Option("intrinsics").Option("cloud");
  args.Option("rect").Option("strokes").Option("mode");
}

SegmentInputs LoadSegmentInputs(const CliArgs& args, bool rect_required) {
  if (rect_required && !args.Has("rect")) throw UsageError("--rect x,y,width,height is required");
  SegmentInputs in;
  in.frame = LoadFrame(args);
  if (!AnyDepth(in.frame.depth_m)) in.frame.depth_m = DepthImage{};
  const int width = in.frame.color.width(), height = in.frame.color.height();
  auto& request = in.request;
  if (auto rect = args.Get("rect")) request.rect = ParseRectArg(*rect, width, height);
  if (auto path = args.Get("strokes")) request.strokes = LoadStrokes(*path, width, height);
  request.mode =
      in.frame.depth_m.empty() ? SegmentationMode::kColor : SegmentationMode::kColorRange;
  if (auto mode = args.Get("mode")) {
    try {
      request.mode = ParseMode(json(*mode), "--mode");
    } catch (const ServiceError& e) {
      throw UsageError(e.what());
    }
    if (request.mode != SegmentationMode::kColor && in.frame.depth_m.empty())
      throw UsageError("--mode " + *mode +
                       " needs depth: give --depth/--intrinsics, --cloud or --snapshot");
  }
  return in;
}

}  // namespace tandem::app
