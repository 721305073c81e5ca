// `tandem segment`: one graph-cut selection (paper 000, sec. V) on files, mask PNG out.
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/cli_args.h"
#include "app/commands.h"
#include "app/segment_inputs.h"
#include "app/selection_outline.h"
#include "app/selection_wire.h"
#include "common/image_io.h"
#include "common/stopwatch.h"
#include "perception/graph_cut_segmenter.h"

namespace tandem::app {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

}  // namespace

int RunSegment(const std::vector<std::string>& argv) {
  const auto t0 = Clock::now();
  CliArgs args;
  AddSegmentOptions(args);
  args.Option("out");
  args.Parse(argv);
  if (!args.positional().empty())
    throw UsageError("unexpected argument '" + args.positional()[0] + "'");
  if (!args.Has("out")) throw UsageError("--out MASK.png is required");

  SegmentInputs in = LoadSegmentInputs(args);
  const ImageRgb8& color = in.frame.color;
  const DepthImage& depth = in.frame.depth_m;
  const perception::SegmentationRequest& request = in.request;
  const double load_ms = MsSince(t0);

  const perception::SegmentationResult result = perception::SegmentImage(color, depth, request);
  if (result.status == perception::SegmentationStatus::kNoBackground) {
    throw std::runtime_error(
        "--rect covers the whole image and no \"bg\" stroke marks "
        "background (status no_background); leave a margin of 1 px");
  }
  auto t1 = Clock::now();
  const Outline outline = TraceOutline(result.mask);
  int64_t area = 0;
  for (uint8_t m : result.mask.vector()) area += m != 0;
  const double outline_ms = MsSince(t1);
  t1 = Clock::now();
  WriteFileBytes(*args.Get("out"), EncodePng(result.mask));
  const double write_ms = MsSince(t1);

  const auto& st = result.stats;
  const json summary = {{"status", StatusName(result.status)},
                        {"out", *args.Get("out")},
                        {"width", color.width()},
                        {"height", color.height()},
                        {"has_depth", !depth.empty()},
                        {"mode", ModeName(request.mode)},
                        {"rect", RectJson(request.rect)},
                        {"strokes", request.strokes.size()},
                        {"area_px", area},
                        {"outline_rings", outline.rings.size()},
                        {"iterations", st.iterations},
                        {"timing_ms",
                         {{"load", load_ms},
                          {"prepare", st.prepare_ms},
                          {"model", st.model_ms},
                          {"flow", st.flow_ms},
                          {"segment", st.total_ms},
                          {"outline", outline_ms},
                          {"write", write_ms},
                          {"total", MsSince(t0)}}}};
  std::cout << summary.dump(2) << std::endl;
  return kExitOk;
}

}  // namespace tandem::app
