// `tandem table`: the table of unknown height, its objects and their rows (paper 002).
#include "app/table_command.h"

#include <cstdio>
#include <filesystem>

#include "app/cli_args.h"
#include "app/commands.h"
#include "app/label_overlay.h"
#include "app/segment_inputs.h"
#include "common/image_io.h"

namespace tandem::app {

const char* const kTableUsage =
    "tandem table (--snapshot DIR | --cloud PCD | --color IMG --depth PNG --intrinsics JSON)\n"
    "             [--base-frame auto|world|camera (auto)] [--target ID] [--out DIR]\n"
    "Paper 002's perception of one organized frame: the table is the largest horizontal plane\n"
    "(PCL organized multi-plane segmentation), its height the mean height of its inliers; the\n"
    "objects on it are organized Euclidean components of 1500-10000 points (at 640x480) with\n"
    "centroid, size, mean color and color name, in a front and a back row. Prints JSON:\n"
    "table_height_m, table_inliers, neck_angle_rad (eq. 2), strategy (eq. 1), objects (id,\n"
    "row, color, kind (box or bottle), centroid_m, footprint_center_m, size_m, points, bbox)\n"
    "and, with --target, the front object that\n"
    "blocks it. --base-frame world: the frame's X_WC places the camera over a floor at z = 0\n"
    "(a simulated snapshot; auto picks it for those); camera: a recorded frame, up is the\n"
    "camera's -y and there is no table height. --out writes labels.png (16-bit object ids)\n"
    "and objects.png. Exit 0 with a table, 1 without one (the JSON says why) or for an\n"
    "unreadable input, 2 for bad options.";

namespace {

namespace fs = std::filesystem;

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

ImageRgb8 ObjectsOverGray(const ImageRgb8& color, const perception::TableScene& t) {
  std::vector<perception::TableRow> row(t.objects.size() + 1, perception::TableRow::kFront);
  for (const auto& o : t.objects) row[static_cast<size_t>(o.id)] = o.row;
  return TintLabelsOverGray(color, t.labels, [&](int id) {
    const bool back = id < static_cast<int>(row.size()) &&
                      row[static_cast<size_t>(id)] == perception::TableRow::kBack;
    return back ? LabelTint{{255, 140, 20}, 0.6} : LabelTint{{40, 120, 255}, 0.6};
  });
}

nlohmann::json TableObjectJson(const perception::TableObject& o) {
  return {{"id", o.id},
          {"row", perception::RowName(o.row)},
          {"color", o.color},
          {"kind", o.kind},
          {"top_width_ratio", o.top_width_ratio},
          {"mean_rgb", Vec(o.mean_rgb)},
          {"centroid_m", Vec(o.centroid_W)},
          {"forward_m", o.forward_m},
          {"footprint_center_m", Vec(o.footprint_center_W)},
          {"size_m", {{"height", o.height_m}, {"length", o.length_m}, {"width", o.width_m}}},
          {"points", o.points},
          {"bbox", {o.bbox[0], o.bbox[1], o.bbox[2], o.bbox[3]}}};
}

nlohmann::json TableSceneJson(const perception::TableScene& t,
                              const perception::NeckAngleParams& neck) {
  nlohmann::json objects = nlohmann::json::array();
  for (const auto& o : t.objects) {
    objects.push_back(TableObjectJson(o));
  }
  nlohmann::json j = {
      {"table_found", t.table_found},
      {"table_height_m", nullptr},
      {"neck_angle_rad", nullptr},
      {"strategy", nullptr},
      {"table_inliers", t.table_inliers},
      {"camera_above_table_m", t.camera_above_table_m},
      {"planes", t.planes_found},
      {"rejected",
       {{"too_small", t.too_small}, {"too_large", t.too_large}, {"off_table", t.off_table}}},
      {"objects", objects},
      {"row_split_m", nullptr},
      {"timing_ms",
       {{"normals", t.normals_ms},
        {"planes", t.planes_ms},
        {"objects", t.objects_ms},
        {"total", t.total_ms}}}};
  if (!t.table_found) j["reason"] = t.reason;
  if (t.table_found) {
    const Eigen::Vector4d& p = t.plane_W;
    j["plane"] = {p[0], p[1], p[2], p[3]};
  }
  if (t.table_height_m) {
    j["table_height_m"] = *t.table_height_m;
    j["neck_angle_rad"] = perception::NeckAngle(*t.table_height_m, neck);
    if (const auto s = perception::ChooseStrategy(*t.table_height_m)) j["strategy"] = *s;
  }
  if (t.row_split_m) j["row_split_m"] = *t.row_split_m;
  return j;
}

int RunTableCommand(const std::vector<std::string>& argv) {
  CliArgs args;
  args.Option("snapshot").Option("color").Option("depth").Option("intrinsics").Option("cloud");
  args.Option("base-frame").Option("target").Option("out");
  args.Parse(argv);
  if (!args.positional().empty())
    throw UsageError("unexpected argument '" + args.positional()[0] + "'");
  if (!args.Has("cloud") && !args.Has("depth") && !args.Has("snapshot"))
    throw UsageError(
        "the table needs depth: give --snapshot DIR, --cloud PCD or --color --depth "
        "--intrinsics");
  const std::string base = args.GetOr("base-frame", "auto");
  if (base != "auto" && base != "world" && base != "camera")
    throw UsageError("--base-frame: '" + base + "' is not auto, world or camera");
  const Snapshot frame = LoadSegmentInputs(args, /*rect_required=*/false).frame;
  if (frame.depth_m.empty())
    throw std::runtime_error("the frame has no valid depth reading: no table to find");
  const bool world = base == "world" || (base == "auto" && frame.source == "sim");
  const perception::TableScene t = perception::AnalyseTable(frame, world, {});
  nlohmann::json j = TableSceneJson(t, {});
  if (args.Has("target")) {
    const int target = args.GetInt("target", 0, 1, 65535);
    bool known = false;
    for (const auto& o : t.objects) known = known || o.id == target;
    if (!known) {
      throw UsageError("--target " + std::to_string(target) + ": no such object (" +
                       std::to_string(t.objects.size()) + " found)");
    }
    const auto b = perception::BlockingObject(t, target);
    j["target"] = target;
    j["blocking"] = b ? nlohmann::json(*b) : nlohmann::json(nullptr);
  }
  if (args.Has("out")) {
    const fs::path out = *args.Get("out");
    fs::create_directories(out);
    WriteFileBytes(out / "labels.png", EncodePng16(t.labels));
    WriteFileBytes(out / "objects.png", EncodePng(ObjectsOverGray(frame.color, t)));
    WriteFileText(out / "table.json", j.dump(2) + "\n");
  }
  std::printf("%s\n", j.dump(2).c_str());
  return t.table_found ? kExitOk : kExitFailure;
}

}  // namespace tandem::app
